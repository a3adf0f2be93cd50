"""The trajectory the robot executes: the greedy roll-out's waypoints, smoothed, inside the space.

The roll-out is a sequence of lattice points σ̄/2 ≈ 2 mm apart; a robot does not execute those
corners, and the thesis smooths every demonstration before modelling it. The executed stitch is
therefore the roll-out smoothed with the demonstrations' moving average (`smooth.window`), with
three properties the plain moving average lacks:

* **The ends and the slot stay where the roll-out put them.** The edges are padded by point
  reflection (end values would stop the device at both ends), and a piecewise-linear correction
  between the pinned samples (the first, the last and the roll-out's sample nearest the slot, the
  mandrel frame's origin) moves them back onto the roll-out: the needle still pierces where the
  agent pierced.
* **Every segment stays in the free voxels, by construction.** Each sample is a blend
  x = raw + α·(smooth − raw) of the roll-out and its smoothing. Wherever a segment leaves the free
  voxels (the same check the agent's moves get), α at its two ends drops by `step`, and each drop
  spreads to the neighbours as a ramp back to 1 over `window`/2 samples, so the repair pulls the
  path back towards the roll-out gradually, not in one corner. At α = 0 a sample is the roll-out's
  own point, and the roll-out's segments are all free, so the repair ends, at the latest, there.
  (How `step` and the ramp were chosen: README, "The optimised trajectory".)
* **Collision checked.** Samples whose IK configuration (the sequential IK the demonstrations get)
  collides get the same treatment. The lattice refuses colliding roll-out points, so a roll-out
  point should not collide; if one does under this IK, it is reported in `collides`, not hidden.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from realgap.sewing.space import VoxelSpace
from realgap.sewing.trajectory import moving_average


@dataclass
class Executed:
    pose: np.ndarray  # (n, 6) slot-frame positions and rotation vectors
    q: np.ndarray | None  # (n, 7) joint path (None without an arm)
    alpha: np.ndarray  # (n,) how much of the smoothing each sample kept (1: all, 0: the roll-out)
    segments_free: np.ndarray  # (n-1,) the final check of each segment
    collides: np.ndarray  # (n,) IK configurations in collision (all False without an arm)
    repairs: int  # repair rounds that were needed


def pins(raw_pos: np.ndarray) -> np.ndarray:
    """Samples the smoothing must not move: start, the roll-out's closest approach to the slot, end."""
    return np.unique([0, int(np.argmin(np.linalg.norm(raw_pos, axis=1))), len(raw_pos) - 1])


def pinned_smooth(raw: np.ndarray, window: int) -> np.ndarray:
    """Moving average (point-reflected edges) corrected, piecewise linearly, onto the pinned samples."""
    sm = moving_average(raw, window, pad="reflect")
    at = pins(raw[:, :3])
    k = np.arange(len(raw))
    return sm + np.stack([np.interp(k, at, c) for c in (raw - sm)[at].T], 1)


def _ramp(cap: np.ndarray, width: float) -> np.ndarray:
    """The largest α ≤ 1 with α_i ≤ cap_j + |i − j| / width for every j: each drop spread as a ramp."""
    k = np.arange(len(cap))
    return np.minimum(1.0, (cap[None, :] + np.abs(k[:, None] - k[None, :]) / width).min(axis=1))


def executed(raw: np.ndarray, space: VoxelSpace, window: int, arm=None, step: float = 0.1) -> Executed:
    """The executed stitch for roll-out poses `raw` (n, 6) in the slot frame."""
    raw = np.asarray(raw, dtype=float)
    target = pinned_smooth(raw, window) if window > 1 else raw.copy()
    cap, width = np.ones(len(raw)), max(window / 2.0, 1.0)
    q, hit = None, np.zeros(len(raw), dtype=bool)
    for rounds in range(int(np.ceil(1 / step)) * len(raw) + 1):  # each round lowers some α by `step`
        alpha = _ramp(cap, width)
        x = raw + alpha[:, None] * (target - raw)
        free = space.segments_free(x[:-1, :3], x[1:, :3])
        bad = np.zeros(len(raw), dtype=bool)
        bad[:-1] |= ~free
        bad[1:] |= ~free
        if not bad.any() and arm is not None:
            q, _ = arm.ik_path(x[:, :3], x[:, 3:])
            hit = np.array([arm.collides(c) for c in q])
            bad = hit & (alpha > 0)
        if not bad.any():
            return Executed(x, q, alpha, free, hit, rounds)
        cap[bad] = np.maximum(alpha[bad] - step, 0.0)
    raise RuntimeError("executed: the repair did not end (a roll-out segment outside the free voxels?)")
