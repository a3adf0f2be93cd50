"""The level of a measured signal while it rests at the start of a log: a start state for a replay.

A replay starts every scene joint where the measurements say it was. A door's angle rests until
the gripper reaches it, often for a second or more; a fixed 0.1 s average left an error of the
camera's noise / sqrt(100 N) in the start angle, and a grasped door carries that offset through
the whole pull (a persistent torque misfit that the identification absorbed by trading the
door's and knob's masses against the pads' friction). Averaging the whole rest shrinks it by the
square root of the rest's length.
"""

from __future__ import annotations

import numpy as np

FIRST = 100  # samples: the shortest stretch treated as at rest (the rest's first estimate)
WINDOWS = (20, 80, 320)  # samples of the moving averages that detect the end of the rest
K = 5.0  # the moving average leaving the level by K standard errors ends the rest


def noise_per_sample(x: np.ndarray) -> float:
    """One trial's noise std from the first differences of a resting stretch x (N, T) (robust: MAD)."""
    d = np.diff(x, axis=1).ravel()
    return float(np.median(np.abs(d - np.median(d))) / 0.6745 / np.sqrt(2.0)) if d.size else 0.0


def rest_level(x: np.ndarray, first: int = FIRST, windows=WINDOWS, k: float = K) -> tuple[float, int]:
    """(level, samples): the mean of the trials x (N, T) from the first sample until their mean
    first leaves its starting level, and how many samples that rest lasted.

    The rest ends at the start of the first moving average (of any of `windows` samples) further
    than k standard errors from the level. A short window reacts to a jump; a long one to a slow
    start (a door accelerating from rest creeps below a short window's threshold for a tenth of a
    second, and those samples would bias the level): a departing window starts before the motion.
    The level is re-estimated on the rest found and the end searched again."""
    x = np.atleast_2d(np.asarray(x, float))
    n, T = x.shape
    first = max(1, min(first, T))
    m = x.mean(axis=0)
    s = noise_per_sample(x[:, :first])
    level, end = float(m[:first].mean()), first
    if s <= 0.0:
        return level, end
    c = np.concatenate([[0.0], np.cumsum(m)])
    for _ in range(2):
        rest, end = end, T
        for w in (w for w in windows if w < T):
            avg = (c[w:] - c[:-w]) / w  # avg[i]: mean of m[i:i + w]
            # the standard error of the difference: the window's and the level's own
            out = np.flatnonzero(np.abs(avg - level) > k * s * np.sqrt(1.0 / (n * w) + 1.0 / (n * rest)))
            if out.size:
                end = min(end, int(out[0]))
        end = max(end, 1)
        level = float(m[:end].mean())
    return level, end
