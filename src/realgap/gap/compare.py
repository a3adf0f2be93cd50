"""Current model vs measurements: where the model fails.

Runs the model in the task's comparison mode (replay of the measured command, or inverse
dynamics of a free-motion log) and reports the error of the fitted signal group per channel, the residual over time,
the worst segments in words, and how the residual correlates with state.
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np

from realgap.spec import ModelSpec
from realgap.gap.noise import noise_floor_of
from realgap.sim.modes import comparison_mode


def _corr(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a - a.mean(), b - b.mean()
    d = np.linalg.norm(a) * np.linalg.norm(b)
    return float(a @ b / d) if d > 0 else 0.0


def _context_text(name: str, unit: str, seg: np.ndarray) -> str:
    if unit == "rad":
        return f", {name} {np.rad2deg(seg.min()):.0f}–{np.rad2deg(seg.max()):.0f}°"
    return f", {name} {seg.min():.3g}–{seg.max():.3g} {unit}"


def worst_segments(t, resid, channels: list[str], unit: str, context: dict | None = None, window: float = 0.5,
                   n: int = 3) -> list[dict]:
    """The n (channel, time window) pairs with the largest mean squared residual, in words;
    `context` maps a label to (unit, (T,) signal) described over each window (e.g. a door angle)."""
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
        text = f"{channels[j]}, t = {t[i]:.1f}–{t[i + w - 1]:.1f} s"
        for label, (u, sig) in (context or {}).items():
            text += _context_text(label, u, sig[seg])
        text += f", residual mean {mean:+.2f} {unit}"
        out.append({"channel": channels[j], "t0": float(t[i]), "t1": float(t[i + w - 1]),
                    "rms": float(np.sqrt(energy[i, j])), "mean": mean, "text": text})
        if len(out) == n:
            break
    return out


def context_signals(mode) -> dict[str, tuple[str, np.ndarray]]:
    """Single-channel measured groups other than the fitted one (e.g. the door angle): label -> (unit, (T,) mean)."""
    out = {}
    for g in mode.task.groups_of("measured"):
        sig = mode.observed.get(g.name)
        # q and dq are the state the residual is correlated with already
        if g.name not in (mode.fit, "q", "dq") and len(g.channels) == 1 and sig is not None:
            out[g.name.replace("_", " ")] = (g.unit, sig.mean(axis=0)[:, 0])
    return out


WORSE = 0.05  # a channel whose RMSE rose by more than this share against the previous revision is flagged


def channel_changes(previous: dict, current: dict) -> tuple[dict, list[dict]]:
    """Per-channel RMSE before (a previous compare result) and after, and the channels that got
    worse by more than WORSE, with the likely reason: a total-error fit is free to trade error
    between channels, and an effect that does not act on a channel cannot lower it."""
    before, after = previous.get("rmse_per_channel", {}), current["rmse_per_channel"]
    change = {c: {"before": before[c], "after": a, "change": a / before[c] - 1.0 if before[c] > 0 else 0.0}
              for c, a in after.items() if c in before}
    added = sorted(set(current.get("effects", [])) - set(previous.get("effects", [])))
    total_fell = current["rmse"] < previous.get("rmse", np.inf)
    worse = []
    for c, v in change.items():
        if v["change"] > WORSE:
            if added and total_fell:
                why = (f"fitting {', '.join(added)} to the total error moved error onto {c} (a parameter traded "
                       f"between channels, e.g. a load taken off one joint's model and put on another); check "
                       f"the fitted parameters that act on {c}")
            elif added:
                why = f"{', '.join(added)} did not help: the added effect may not reach {c}, or its fit is off"
            else:
                why = f"re-identification moved parameters that {c} shares with other channels"
            worse.append({"channel": c, "before": v["before"], "after": v["after"], "rise": v["change"],
                          "reason": why})
    return change, worse


# groups a comparison mode takes as its input (inverse dynamics runs on the measured motion): not compared
INPUTS = {"inverse_dynamics": ("q", "dq")}
GROUP_OK = 1.3  # a group whose RMSE is within this factor of its own noise floor shows nothing


def compared_groups(mode) -> list[str]:
    """The measured groups the model predicts, fitted group first: each is compared against its own floor."""
    skip = INPUTS.get(mode.name, ())
    others = [g.name for g in mode.task.groups_of("measured")
              if g.name != mode.fit and g.name not in skip and mode.observed.get(g.name) is not None]
    return [mode.fit] + others


def group_view(mode, group: str):
    """The comparison mode with `group` as the fitted group (its channels, unit and observations)."""
    v = copy.copy(mode)
    grp = mode.task.group(group)
    v.fit, v.channels, v.unit = group, list(grp.channels), grp.unit
    v.observed = dataclasses.replace(mode.observed, fit=group)
    return v


def group_errors(mode, signals: dict[str, np.ndarray]) -> dict[str, dict]:
    """Per compared group: RMSE over every trial, per channel, its own noise floor and the ratio.
    `signals` maps a group to the model's (T, channels) signal."""
    out = {}
    for g in compared_groups(mode):
        if g not in signals:
            continue
        real = mode.observed.get(g)
        err = real - signals[g][None]
        nf = noise_floor_of(real, mode.observed.t)
        grp = mode.task.group(g)
        rmse = float(np.sqrt((err**2).mean()))
        floor = nf.sigma if np.isfinite(nf.sigma) and nf.sigma > 0 else None
        out[g] = {"rmse": rmse, "unit": grp.unit, "noise_floor": floor, "noise_method": nf.method,
                  "ratio": rmse / floor if floor else None,
                  "rmse_per_channel": dict(zip(grp.channels, np.sqrt((err**2).mean(axis=(0, 1))).tolist())),
                  "description": grp.description}
    return out


def compare(spec: ModelSpec, measurements, nthread: int | None = None, previous: dict | None = None) -> dict:
    """Error of the spec's mean model against every trial, and where it lies; with `previous` (an
    earlier revision's compare result on the same data), the per-channel change and the channels
    that got worse. `groups`: every measured group the model predicts against its own noise floor."""
    mode = comparison_mode(measurements)
    rep = mode.simulator(spec, nthread=nthread)
    try:
        every = {g: v[0] for g, v in rep.simulate(spec.mean()[None]).items()}
    finally:
        rep.close()
    sim = every[mode.fit]
    obs = mode.observed
    real = obs.y
    err = real - sim[None]
    per = np.sqrt((err**2).mean(axis=(0, 1)))
    scale = real.std(axis=(0, 1))
    t = obs.t
    resid = err.mean(axis=0)  # (T, C): the systematic part; noise averages out over trials
    C, names = resid.shape[1], mode.channels
    state = {"load (model torque)" if mode.unit == "N·m" else "model signal": sim}
    if obs.q is not None and obs.dq is not None and obs.q.shape[-1] == C:  # one channel per joint
        q, dq = obs.q.mean(axis=0), obs.dq.mean(axis=0)
        state = {"position": q, "velocity": dq, "sign of velocity": np.sign(dq),
                 "acceleration": np.gradient(dq, t, axis=0), **state}
    context = context_signals(mode)
    corr = {names[j]: {k: _corr(resid[:, j], v[:, j]) for k, v in state.items()} for j in range(C)}
    for label, (_, sig) in context.items():
        for j in range(C):
            corr[names[j]][label] = _corr(resid[:, j], sig)
    out = {
        "rmse": float(np.sqrt((err**2).mean())),
        "rmse_per_channel": {names[j]: float(v) for j, v in enumerate(per)},
        "nrmse_per_channel": {names[j]: float(v / s) if s > 0 else float("nan") for j, (v, s) in enumerate(zip(per, scale))},
        "worst_segments": worst_segments(t, resid, names, mode.unit, context),
        "residual_correlation": corr,
        "unit": mode.unit,
        "mode": mode.name,
        "trials": int(measurements.n_trials),  # trials laid end to end count as what they are
        "samples": int(real.shape[1]),
        "effects": sorted(spec.effects),
        "notes": list(getattr(getattr(mode, "motion", None), "notes", [])),  # e.g. resampling of an irregular log
    }
    nf = noise_floor_of(real, t)  # spread of repeated trials, else the signal's own high-pass part
    out["noise_floor"] = nf.sigma if np.isfinite(nf.sigma) else None  # NaN is not JSON
    out["noise"] = nf.as_dict()
    out["groups"] = group_errors(mode, every)
    out["groups_above_floor"] = [g for g, v in out["groups"].items() if v["ratio"] and v["ratio"] > GROUP_OK]
    if previous is not None:
        out["per_channel_change"], out["worse_channels"] = channel_changes(previous, out)
    return out
