"""Trajectory model (thesis §3.2.2): smoothing, the mandrel frame, DTW alignment, mean ± spread.

How pairwise DTW ends in one common length is not said in the thesis. Here the reference is the
DTW barycentre of the demonstrations (DBA, tslearn `dtw_barycenter_averaging`); each demonstration
is aligned to it (`dtw_path`) and sampled along that path taken as a continuous time warp
(`continuous_warp`): where DTW matches one demonstration sample to several reference indices, the
sample is not repeated (a repeated sample is a stop-and-go staircase that makes μ̄ and every
lattice path built on it jerky) but the demonstration is interpolated between its neighbours, and
the warp is smoothed with the demonstrations' moving average window (`warp_window`), padded by
point reflection (end-value padding would slow the aligned demonstration at its ends): a DTW
path is quantised to whole samples, and each kink of a piecewise-linear warp is a sudden change of
speed in the aligned demonstration. The per-index mean over demonstrations is μ̄ and their standard deviation σ̄. The
alignment uses the device positions only (the thesis aligns in Cartesian space); the rotations
follow the same warping.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation


def moving_average(x: np.ndarray, window: int, pad: str = "edge") -> np.ndarray:
    """Centred moving average along axis 0 (length kept). The edges are padded with the end values
    (`pad="edge"`: a signal at rest at its ends, like a tracked demonstration) or by point
    reflection about the end values (`pad="reflect"`: x₋ₖ = 2x₀ − xₖ, which continues a signal
    that is moving at its ends, like a time warp or a lattice path, instead of stopping it)."""
    x = np.asarray(x, dtype=float)
    if window <= 1:
        return x.copy()
    lo, hi = (window - 1) // 2, window // 2
    if pad == "edge":
        head, tail = np.repeat(x[:1], lo, 0), np.repeat(x[-1:], hi, 0)
    elif pad == "reflect":
        if len(x) <= hi:
            raise ValueError(f"moving_average: point reflection needs more than {hi} samples, got {len(x)}")
        head, tail = 2 * x[:1] - x[lo:0:-1], 2 * x[-1:] - x[-2:-2 - hi:-1]
    else:
        raise ValueError(f"moving_average: pad {pad!r}; expected 'edge' or 'reflect'")
    c = np.cumsum(np.vstack([np.zeros((1, x.shape[1])), head, x, tail]), axis=0)
    return (c[window:] - c[:-window]) / window


def to_mandrel_frame(d_pos, d_rot, m_pos, m_rot) -> tuple[np.ndarray, np.ndarray]:
    """Device pose in the mandrel frame at each sample: position (n, 3) and rotation vector (n, 3)."""
    r_m = Rotation.from_rotvec(m_rot)
    pos = r_m.inv().apply(np.asarray(d_pos) - np.asarray(m_pos))
    rot = (r_m.inv() * Rotation.from_rotvec(d_rot)).as_rotvec()
    return pos, _unwrap_rotvec(rot)


def _unwrap_rotvec(rv: np.ndarray) -> np.ndarray:
    """Choose, sample by sample, the rotation vector (θ or θ − 2π about the same axis) nearest the
    previous one, so averaging does not meet jumps at θ = π."""
    out = rv.copy()
    for i in range(1, len(out)):
        th = np.linalg.norm(out[i])
        if th > 1e-9:
            alt = out[i] * (1 - 2 * np.pi / th)
            if np.linalg.norm(alt - out[i - 1]) < np.linalg.norm(out[i] - out[i - 1]):
                out[i] = alt
    return out


def preprocess(d_pos, d_rot, m_pos, m_rot, window: int) -> np.ndarray:
    """Thesis order: smooth the tracked poses, then express the device in the mandrel frame: (n, 6)."""
    sm = [moving_average(a, window) for a in (d_pos, _unwrap_rotvec(np.asarray(d_rot)), m_pos,
                                               _unwrap_rotvec(np.asarray(m_rot)))]
    pos, rot = to_mandrel_frame(*sm)
    return np.hstack([pos, rot])


@dataclass
class Tube:
    """μ̄ and σ̄ per reference index (N, 6), the barycentre, and each demonstration aligned to it."""

    mu: np.ndarray
    sigma: np.ndarray
    barycentre: np.ndarray
    aligned: np.ndarray  # (n_demos, N, 6)
    paths: list  # each demonstration's DTW path to the reference: [(i_ref, j_demo), ...]

    def to_npz(self) -> dict:
        return {"mu": self.mu, "sigma": self.sigma, "barycentre": self.barycentre, "aligned": self.aligned}


def _metric(sakoe_chiba_radius: int | None) -> dict:
    return {} if sakoe_chiba_radius is None else {"global_constraint": "sakoe_chiba",
                                                  "sakoe_chiba_radius": int(sakoe_chiba_radius)}


def continuous_warp(path, n_ref: int, window: int = 1) -> np.ndarray:
    """The DTW path [(i_ref, j_demo), ...] as a strictly increasing warp: the demonstration's
    (fractional) sample index at each reference index. Anchors: at each run of reference indices
    that share one mean matched sample, the run's middle index gets that sample; the warp is linear
    between anchors, then (window > 1) smoothed by a centred moving average (point-reflected ends) and mapped back onto
    the same ends (a moving average of an increasing sequence is increasing)."""
    i, j = np.asarray(path, dtype=float).T
    jbar = np.bincount(i.astype(int), weights=j, minlength=n_ref) / np.bincount(i.astype(int), minlength=n_ref)
    starts = np.flatnonzero(np.r_[True, np.diff(jbar) > 0])
    ends = np.r_[starts[1:], n_ref] - 1
    anchor_i, anchor_j = (starts + ends) / 2.0, jbar[starts]
    anchor_i[0], anchor_i[-1] = 0.0, n_ref - 1.0  # the ends stay matched to the ends
    if len(anchor_i) == 1:  # a demonstration matched entirely to one sample
        return np.full(n_ref, anchor_j[0])
    w = np.interp(np.arange(n_ref), anchor_i, anchor_j)
    if window <= 1 or n_ref < 3:
        return w
    sm = moving_average(w[:, None], window, pad="reflect")[:, 0]  # end values would stop the warp
    return w[0] + (sm - sm[0]) * (w[-1] - w[0]) / (sm[-1] - sm[0])


def warp_onto(ref: np.ndarray, demo: np.ndarray, values: np.ndarray | None = None,
              sakoe_chiba_radius: int | None = None, warp_window: int = 1) -> tuple[np.ndarray, list]:
    """`values` (default: `demo`) of a demonstration on the reference's time index: sampled, by
    linear interpolation, along the DTW path between ref and demo (positions) taken as a continuous
    warp. Returns the warped values and the DTW path."""
    from tslearn.metrics import dtw_path

    path, _ = dtw_path(ref, demo, **_metric(sakoe_chiba_radius))
    values = demo if values is None else values
    w = continuous_warp(path, len(ref), warp_window)
    k = np.arange(len(values))
    return np.stack([np.interp(w, k, c) for c in np.asarray(values, dtype=float).T], 1), path


def align(demos: list[np.ndarray], size: int | None = None, sakoe_chiba_radius: int | None = None,
          max_iter: int = 30, seed: int = 0, warp_window: int = 1) -> Tube:
    """DTW-align preprocessed demonstrations (each (n_i, 6)); reference length `size` (default: the
    mean demonstration length)."""
    from tslearn.barycenters import dtw_barycenter_averaging

    if len(demos) < 2:
        raise ValueError(f"alignment needs at least 2 demonstrations, got {len(demos)}")
    size = int(round(np.mean([len(d) for d in demos]))) if size is None else int(size)
    pos = [np.asarray(d[:, :3], dtype=float) for d in demos]
    # DBA starts from the demonstration closest to the median length, resampled to `size`
    init = pos[int(np.argsort([len(p) for p in pos])[len(pos) // 2])]
    init = np.stack([np.interp(np.linspace(0, len(init) - 1, size), np.arange(len(init)), c) for c in init.T], 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        bary = np.asarray(dtw_barycenter_averaging(pos, barycenter_size=size, init_barycenter=init,
                                                   max_iter=max_iter, metric_params=_metric(sakoe_chiba_radius)))
    aligned, paths = zip(*(warp_onto(bary, p, d, sakoe_chiba_radius, warp_window) for p, d in zip(pos, demos)))
    aligned = np.stack(aligned)
    return Tube(mu=aligned.mean(0), sigma=aligned.std(0), barycentre=bary, aligned=aligned, paths=list(paths))
