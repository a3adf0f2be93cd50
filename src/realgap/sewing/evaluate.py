"""Metrics of a stitch trajectory and the thesis's evaluation protocol (§3.3).

Cartesian length: Σ_t |p_{t+1} − p_t| [m] of the device position in the mandrel frame.
Joint-space length: Σ_t Σ_j |q_{t+1,j} − q_{t,j}| [rad] of the IK joint path of the project's arm
  (L1, the ΔΦ of Eq. 3.1 summed; the thesis does not say which norm).
Smoothness (the thesis never defines it): the integrated squared jerk of the device position,
  S = ∫ |d³p/dt³|² dt ≈ Σ_t |Δ³p_t|² / Δt⁵  [m²/s⁵], third differences at the sample rate
  (20 Hz; one sample per step of the optimised trajectory). Smaller is smoother.
Demonstrations are measured after the moving average and the frame change, as the method sees
them (raw marker noise would dominate their jerk).
"""

from __future__ import annotations

import numpy as np

from realgap.sewing.kinematics import joint_length
from realgap.sewing.space import path_length


def jerk(pos: np.ndarray, rate: float) -> float:
    d3 = np.diff(np.asarray(pos), n=3, axis=0)
    return float((d3 ** 2).sum() * rate ** 5)


def metrics(pos: np.ndarray, q: np.ndarray | None, rate: float) -> dict:
    out = {"ctraj": path_length(pos), "smoothness": jerk(pos, rate)}
    if q is not None:
        out["qtraj"] = joint_length(q)
    return out


def held_out(ctraj: np.ndarray, qtraj: np.ndarray, n: int) -> np.ndarray:
    """Indices of the n best demonstrations: smallest sum of their ranks in Cartesian and joint
    length (ties: Cartesian). The thesis holds out the 3 shortest in both spaces."""
    rc, rq = np.argsort(np.argsort(ctraj)), np.argsort(np.argsort(qtraj))
    return np.lexsort((ctraj, rc + rq))[:n]


def trial_subsets(n_train: int, n_trials: int, per_trial: int, seed: int) -> list[list[int]]:
    """Each trial's demonstrations: `per_trial` of the training ones, drawn without replacement."""
    rng = np.random.default_rng(seed)
    return [sorted(int(i) for i in rng.choice(n_train, per_trial, replace=False)) for _ in range(n_trials)]


def summary(values: list[dict], key: str) -> tuple[float, float]:
    v = np.array([d[key] for d in values], dtype=float)
    return float(v.mean()), float(v.std())


def pareto(points: np.ndarray) -> np.ndarray:
    """Indices of the non-dominated rows of `points` (n, k), every column to be minimised."""
    keep = []
    for i, p in enumerate(points):
        dominated = np.any(np.all(points <= p, axis=1) & np.any(points < p, axis=1))
        if not dominated:
            keep.append(i)
    return np.array(keep, dtype=int)
