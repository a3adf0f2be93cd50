"""What a residual looks like, as fractions in [0, 1].

Each pattern is a small set of regressors per channel; its measure is the fraction of the
residual's mean square (over all channels, about zero, not about the mean) that the
least-squares fit of those regressors removes. 1 means the pattern reproduces the residual,
0 that it has nothing of it. These describe; they do not name a catalogued effect.
"""

from __future__ import annotations

import numpy as np

HARMONICS = tuple(range(1, 49))  # per rad of the joint angle: position-periodic ripple (cogging, gears)


def _explained(r: np.ndarray, cols: list[np.ndarray]) -> float:
    """Fraction of |r|^2 removed by the least-squares fit of r by the columns (one channel)."""
    A = np.column_stack(cols)
    keep = np.linalg.norm(A, axis=0) > 0
    if not keep.any() or not r.any():
        return 0.0
    A = A[:, keep] / np.linalg.norm(A[:, keep], axis=0)
    # normal equations: ~100 columns x thousands of samples, solved per channel and pattern (a
    # dense least-squares per call was a tenth of a diagnosis); unit columns keep them conditioned
    coef, *_ = np.linalg.lstsq(A.T @ A, A.T @ r, rcond=None)
    left = r - A @ coef
    return float(np.clip(1.0 - (left @ left) / (r @ r), 0.0, 1.0))


def patterns(resid: np.ndarray, t: np.ndarray, model: np.ndarray, q: np.ndarray | None = None,
             dq: np.ndarray | None = None) -> dict[str, float]:
    """Pattern -> fraction of the residual (T, C) it explains. `model` is the model's own signal
    (T, C): a delay of the measurement looks like its time derivative, a gain like itself."""
    tot = float((resid**2).sum())
    one = np.ones(len(t))
    dmodel = np.gradient(model, t, axis=0)
    per = {"constant offset": lambda j: [one],
           "scaled model signal (load)": lambda j: [model[:, j]],
           "time derivative of the model signal (a delay)": lambda j: [dmodel[:, j]]}
    if q is not None and dq is not None and q.shape[-1] == resid.shape[1]:
        per.update({
            "sign of velocity": lambda j: [np.sign(dq[:, j])],
            "velocity": lambda j: [dq[:, j]],
            "position": lambda j: [q[:, j] - q[:, j].mean()],
            # any phase: sine and cosine of each harmonic together, beyond what an offset and a
            # slope in position explain (over a narrow swing a low harmonic is nearly a line)
            "periodic in position": lambda j: [one, q[:, j]] + [f(k * q[:, j]) for k in HARMONICS
                                                                 for f in (np.sin, np.cos)],
        })
    base = {"periodic in position": lambda j: [one, q[:, j]]}
    out = {}
    for name, cols in per.items():
        removed = 0.0
        for j in range(resid.shape[1]):
            r = resid[:, j]
            f = _explained(r, cols(j)) - (_explained(r, base[name](j)) if name in base else 0.0)
            removed += max(f, 0.0) * float(r @ r)
        out[name] = removed / tot if tot > 0 else 0.0
    return out


def words(resid: np.ndarray, t: np.ndarray, model: np.ndarray, channels: list[str], q=None, dq=None,
          n: int = 3) -> tuple[str, dict[str, float]]:
    """The residual in one sentence (largest channel, the patterns that explain most), and the measures."""
    j = int(np.argmax((resid**2).mean(axis=0)))
    share = float((resid[:, j] ** 2).sum() / max((resid**2).sum(), 1e-300))
    m = patterns(resid, t, model, q, dq)
    best = sorted(m.items(), key=lambda kv: -kv[1])[:n]
    text = (f"residual largest on {channels[j]} ({share:.0%} of it); fraction of the residual explained by: "
            + ", ".join(f"{k} {v:.2f}" for k, v in best))
    return text, m
