"""Current model vs measurements: where the model fails.

Runs the model in the task's comparison mode (replay of the measured command, or inverse
dynamics of a free-motion log) and reports the torque error per channel, the residual over time,
the worst segments in words, and how the residual correlates with state.
"""

from __future__ import annotations

import numpy as np

from realgap.gap.spec import ModelSpec
from realgap.sim.modes import comparison_mode


def _corr(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a - a.mean(), b - b.mean()
    d = np.linalg.norm(a) * np.linalg.norm(b)
    return float(a @ b / d) if d > 0 else 0.0


def worst_segments(t, resid, door, window: float = 0.5, n: int = 3) -> list[dict]:
    """The n (channel, time window) pairs with the largest mean squared residual, in words."""
    dt = float(np.median(np.diff(t)))
    w = max(2, int(round(window / dt)))
    csum = np.cumsum(np.vstack([np.zeros((1, resid.shape[1])), resid**2]), axis=0)
    energy = (csum[w:] - csum[:-w]) / w  # (T-w+1, C): windowed mean squared residual
    out, taken = [], []
    for flat in np.argsort(energy, axis=None)[::-1]:
        i, j = np.unravel_index(flat, energy.shape)
        if any(j == jj and abs(i - ii) < w for ii, jj in taken):
            continue
        taken.append((i, j))
        seg = slice(i, i + w)
        mean = float(resid[seg, j].mean())
        text = f"tau{j + 1}, t = {t[i]:.1f}–{t[i + w - 1]:.1f} s"
        if door is not None:
            text += f", door angle {np.rad2deg(door[seg].min()):.0f}–{np.rad2deg(door[seg].max()):.0f}°"
        text += f", residual mean {mean:+.2f} N·m"
        out.append({"channel": f"tau{j + 1}", "t0": float(t[i]), "t1": float(t[i + w - 1]),
                    "rms": float(np.sqrt(energy[i, j])), "mean": mean, "text": text})
        if len(out) == n:
            break
    return out


def compare(spec: ModelSpec, measurements, nthread: int | None = None) -> dict:
    """Error of the spec's mean model against every trial, and where it lies."""
    mode = comparison_mode(measurements)
    sim = mode.mean_torque(spec, nthread=nthread)
    obs = mode.observed
    real = obs.tau
    err = real - sim[None]
    per = np.sqrt((err**2).mean(axis=(0, 1)))
    scale = real.std(axis=(0, 1))
    t = obs.t
    resid = err.mean(axis=0)  # (T, 7): the systematic part; noise averages out over trials
    q, dq = obs.q.mean(axis=0), obs.dq.mean(axis=0)
    ddq = np.gradient(dq, t, axis=0)
    door = obs.door_angle.mean(axis=0) if obs.door_angle is not None else None
    state = {"position": q, "velocity": dq, "sign of velocity": np.sign(dq), "acceleration": ddq,
             "load (model torque)": sim}
    corr = {f"tau{j + 1}": {k: _corr(resid[:, j], v[:, j]) for k, v in state.items()} for j in range(7)}
    if door is not None:
        for j in range(7):
            corr[f"tau{j + 1}"]["door angle"] = _corr(resid[:, j], door)
    return {
        "rmse": float(np.sqrt((err**2).mean())),
        "rmse_per_channel": {f"tau{j + 1}": float(v) for j, v in enumerate(per)},
        "nrmse_per_channel": {f"tau{j + 1}": float(v / s) if s > 0 else float("nan") for j, (v, s) in enumerate(zip(per, scale))},
        "worst_segments": worst_segments(t, resid, door),
        "residual_correlation": corr,
        "unit": "N·m",
        "mode": mode.name,
        "trials": int(real.shape[0]),
        "samples": int(real.shape[1]),
    }
