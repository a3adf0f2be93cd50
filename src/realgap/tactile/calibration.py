"""Kinematic calibration (thesis §6.2.2): where the taxels really are on the pad.

The measured rows (1, 5, 9, 12 in the thesis) are averaged over their repeated touches, mapped
to sheet coordinates (arc length along the rows, position along the axis) on the known fixture,
and every other row is interpolated column by column between its measured neighbours. A sheet
that is shifted, rotated or stretched as a whole is an affine map of the grid in these
coordinates, so linear interpolation between measured rows recovers it up to the probing noise.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from realgap.tactile import sensor as S


def calibrate(probes: pd.DataFrame, geo: S.Geometry = S.Geometry()) -> np.ndarray:
    """Calibrated sheet coordinates (72, 2) from validated probe touches (files.read_probes)."""
    mean = probes.groupby(["row", "col"])[["x", "y", "z"]].mean()
    rows = sorted(int(r) for r in mean.index.get_level_values("row").unique())
    uv = np.empty((S.ROWS, S.COLS, 2))
    measured = np.empty((len(rows), S.COLS, 2))
    for k, r in enumerate(rows):
        pts = mean.loc[r].sort_index()[["x", "y", "z"]].to_numpy()
        measured[k] = S.surface_uv(pts, geo)
    idx = np.arange(1, S.ROWS + 1)
    for c in range(S.COLS):
        for a in range(2):
            uv[:, c, a] = _interp(idx, np.array(rows), measured[:, c, a])
    return uv.reshape(-1, 2)


def _interp(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """Piecewise-linear interpolation that extends the end segments linearly (np.interp would
    hold the end values flat if the first or last row was not measured)."""
    y = np.interp(x, xp, fp)
    lo, hi = x < xp[0], x > xp[-1]
    y[lo] = fp[0] + (x[lo] - xp[0]) * (fp[1] - fp[0]) / (xp[1] - xp[0])
    y[hi] = fp[-1] + (x[hi] - xp[-1]) * (fp[-1] - fp[-2]) / (xp[-1] - xp[-2])
    return y


def position_error(uv: np.ndarray, truth: np.ndarray) -> dict:
    """Distances [m] between sheet coordinates and the true ones: mean and max."""
    d = np.linalg.norm(np.asarray(uv) - np.asarray(truth), axis=1)
    return {"mean": float(d.mean()), "max": float(d.max())}
