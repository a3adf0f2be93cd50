"""Indentation files (the `taxel` task's measurements format) and probe files, validated.

An indentation file is a realgap measurements file of task `taxel` (Parquet or CSV): one trial
per indentation, columns t, trial, taxel1..taxel72, tip_x, tip_y, tip_z, and `info.indenters`
naming each trial's indenter. A probe file (CSV) holds the kinematic calibration touches: row,
col (1-based), repeat, x, y, z [m] in the pad frame. Every problem is one MeasurementError naming
the file, the column or field, and what was expected.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from realgap.io import atomic_path
from realgap.measurements import MeasurementError, Measurements, read_measurements, write_measurements
from realgap.tactile import sensor as S
from realgap.tasks import taxel as T

TASK = "taxel"


@dataclass
class Indentations:
    """Trials of one file: tips (n, T, 3) [m], responses (n, T, 72), one indenter name each."""

    tips: np.ndarray
    responses: np.ndarray
    indenters: list[str]
    rate: float
    info: dict

    def __len__(self) -> int:
        return len(self.indenters)

    def select(self, mask) -> "Indentations":
        mask = np.asarray(mask)
        return Indentations(self.tips[mask], self.responses[mask],
                            [k for k, m in zip(self.indenters, mask) if m], self.rate, self.info)


def indentation_measurements(tips: np.ndarray, responses: np.ndarray, indenters: list[str], rate: float,
                              source: str, info: dict | None = None) -> Measurements:
    """Trials (tips (n, T, 3), responses (n, T, 72), one indenter each) as measurements of task taxel."""
    n, steps, _ = responses.shape
    t = np.tile((np.arange(steps) + 1) / rate, n)
    cols = {"t": t, "trial": np.repeat(np.arange(n), steps)}
    cols.update({c: responses[..., i].ravel() for i, c in enumerate(T.TAXELS)})
    cols.update({c: tips[..., i].ravel() for i, c in enumerate(T.TIP)})
    return Measurements(pd.DataFrame(cols), TASK, source=source, sample_rate=float(rate),
                        info={**(info or {}), "indenters": list(indenters)})


def write_indentations(path, tips: np.ndarray, responses: np.ndarray, indenters: list[str], rate: float,
                       source: str, info: dict | None = None) -> Path:
    write_measurements(indentation_measurements(tips, responses, indenters, rate, source, info), path)
    return Path(path)


def read_indentations(path) -> Indentations:
    """Read, validate (the measurements schema, then the indenters and the tips) and reshape."""
    return indentations_of(read_measurements(path, task=TASK), path)


def indentations_of(m: Measurements, path) -> Indentations:
    """Validated trials of measurements already read (`path` names them in errors)."""
    if m.task != TASK:
        raise MeasurementError(path, f"file is of task {m.task!r}", f"an indentation file of task {TASK!r}")
    names = m.info.get("indenters")
    if not isinstance(names, list):
        raise MeasurementError(path, "metadata info.indenters is missing" if names is None else
                               f"metadata info.indenters is a {type(names).__name__}",
                               f"a list with one indenter name per trial ({', '.join(S.INDENTERS)})")
    if len(names) != m.n_trials:
        raise MeasurementError(path, f"info.indenters names {len(names)} indenters for {m.n_trials} trials",
                               "one indenter name per trial")
    for k, name in enumerate(names):
        if name not in S.INDENTERS:
            raise MeasurementError(path, f"info.indenters[{k}] is {name!r}", f"one of {', '.join(S.INDENTERS)}")
    tips, resp = m.array("tip"), m.array("taxel")
    never = np.flatnonzero(np.min(_height(tips), axis=1) > 0)
    if len(never):
        raise MeasurementError(path, f"trial {int(never[0])}: the tip never reaches the pad surface",
                               "a tip path that presses into the pad (tip_z below the fixture surface)", "tip_z")
    return Indentations(tips, resp, list(names), float(m.sample_rate), dict(m.info))


def _height(tips: np.ndarray, geo: S.Geometry = S.Geometry()) -> np.ndarray:
    """Height of tip points above the fixture surface [m]."""
    return np.linalg.norm(tips[..., [0, 2]] + [0, geo.radius], axis=-1) - geo.radius


# ---- probe files -----------------------------------------------------------------------------
PROBE_COLUMNS = ("row", "col", "repeat", "x", "y", "z")


def write_probes(df: pd.DataFrame, path) -> Path:
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write("# units: row=1, col=1, repeat=1, x=m, y=m, z=m\n")
            df[list(PROBE_COLUMNS)].to_csv(f, index=False, lineterminator="\n", float_format="%.9g")
    return Path(path)


def read_probes(path) -> pd.DataFrame:
    """Probe touches, validated: the columns, finite numbers, rows 1..12 and columns 1..6, every
    measured row complete, at least two rows measured (interpolation needs them)."""
    path = Path(path)
    if not path.is_file():
        raise MeasurementError(path, "file not found", "a probe file (CSV: row, col, repeat, x, y, z)")
    try:
        df = pd.read_csv(path, comment="#")
    except (pd.errors.EmptyDataError, pd.errors.ParserError) as e:
        raise MeasurementError(path, f"cannot read as CSV ({e})", "a header line and one row per touch")
    for c in PROBE_COLUMNS:
        if c not in df:
            raise MeasurementError(path, "missing column", f"columns {', '.join(PROBE_COLUMNS)}", c)
        v = pd.to_numeric(df[c], errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(v)
        if bad.any():
            raise MeasurementError(path, f"non-numeric or non-finite value at row {int(np.argmax(bad))}",
                                   "finite numbers", c)
    for c, hi in (("row", S.ROWS), ("col", S.COLS)):
        v = df[c].to_numpy()
        bad = (v != np.round(v)) | (v < 1) | (v > hi)
        if bad.any():
            raise MeasurementError(path, f"value {v[bad][0].item()!r}", f"integers 1..{hi}", c)
    rows = sorted(int(r) for r in df["row"].unique())
    for r in rows:
        cols = set(df.loc[df["row"] == r, "col"].astype(int))
        if cols != set(range(1, S.COLS + 1)):
            missing = sorted(set(range(1, S.COLS + 1)) - cols)
            raise MeasurementError(path, f"row {r} lacks columns {missing}", f"all {S.COLS} columns of each measured row",
                                   "col")
    if len(rows) < 2:
        raise MeasurementError(path, f"only row(s) {rows} measured", "at least two measured rows to interpolate between",
                               "row")
    return df.astype({"row": int, "col": int})
