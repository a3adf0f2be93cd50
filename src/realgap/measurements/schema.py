"""Column schema (from the task's signal groups), the Measurements container and its validation.

One row per sample; simulated and real-robot files share this schema, so every
check here is about the data, never about where it came from.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import re
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from realgap import tasks

# Spellings accepted on read; always written canonically.
UNIT_ALIASES: dict[str, str] = {"Nm": "N·m", "N*m": "N·m", "N.m": "N·m"}


def known_units() -> dict[str, str]:
    """Canonical unit of every column of every registered task ("1" = dimensionless)."""
    out: dict[str, str] = {}
    for task in tasks.all_tasks():
        for col, unit in task.columns.items():
            out.setdefault(col, unit)
    return out


# Words seen in hand-made logs, mapped onto schema names so 'torque1' is caught as 'tau1'.
_SYNONYMS = {"torque": "tau", "effort": "tau", "time": "t", "pos": "q", "position": "q",
             "vel": "dq", "velocity": "dq"}
_CLOSE_CUTOFF = 0.85  # high enough that e.g. 'tau_ext1' or 'door_angle_cmd' stay legal extras
SAMPLE_RATE_TOL = 0.01  # relative mismatch allowed between sample_rate and 1/median(dt)
# Irregular sampling is accepted (real logs jitter; the sample rate is 1/median(dt)), but a step
# longer than this many median steps is a gap in the recording: no filter can bridge it honestly.
MAX_STEP = 10.0


class MeasurementError(ValueError):
    """One problem with a measurement file: which file, which column, what was expected."""

    def __init__(self, file, problem: str, expected: str, column: str | None = None):
        self.file, self.column, self.expected, self.problem = str(file), column, expected, problem
        where = f"column '{column}': " if column is not None else ""
        super().__init__(f"{self.file}: {where}{problem}; expected {expected}")


@dataclass(eq=False)  # == on a DataFrame field would be ambiguous
class Measurements:
    data: pd.DataFrame
    task: str
    robot: str = ""  # "" -> the task's robot
    source: str = "unknown"
    sample_rate: float | None = None  # Hz; None -> inferred from the median dt by validate()
    info: dict = field(default_factory=dict)  # free-form JSON (e.g. hidden sim parameters)
    units: dict[str, str] = field(default_factory=dict)  # missing = canonical ("" for extras)
    origin: str = ""  # where the data were read from, for errors (not written to files)

    def __post_init__(self):
        if not self.robot and self.task in tasks.names():
            self.robot = tasks.get_task(self.task).robot

    @property
    def trials(self) -> list[int]:
        return sorted(int(k) for k in pd.unique(self.data["trial"]))

    @property
    def n_trials(self) -> int:
        return len(self.trials)

    @property
    def lengths(self) -> list[int]:
        """Samples of each trial, in trial order."""
        return [int(n) for n in self.data["trial"].value_counts().sort_index()]

    @property
    def equal_lengths(self) -> bool:
        return len(set(self.lengths)) <= 1

    def trial_source(self, k: int) -> str:
        """Where trial k came from: the file (and its own trial number) when several files were read together."""
        files, per = self.info.get("files"), self.info.get("trials_per_file")
        if isinstance(files, list) and isinstance(per, list) and len(files) == len(per):
            first = 0
            for f, n in zip(files, per):
                if k < first + n:
                    return f"{f}, trial {k - first}" + (f" (trial {k} of the set)" if first else "")
                first += n
        return f"{self.origin or '<measurements>'}, trial {k}"

    def _columns(self, group: str) -> list[str]:
        task = tasks.get_task(self.task)
        cols = list(task.group(group).channels) if group in task.group_names else [group]
        missing = [c for c in cols if c not in self.data]
        if missing:
            raise KeyError(f"no column {missing[0]!r} of signal group {group!r} in the measurements")
        return cols

    def array(self, group: str) -> np.ndarray:
        """The columns of signal group `group` of the task (or the single column `group`) ->
        (n_trials, n_samples, channels); trials of unequal length: see `arrays`."""
        cols = self._columns(group)
        if not self.equal_lengths:
            n = self.lengths
            which = ", ".join(f"trial {k}: {v}" for k, v in enumerate(n[:4])) + (", ..." if len(n) > 4 else "")
            raise MeasurementError(self.origin or "<measurements>",
                                   f"trials of unequal length ({which} samples) cannot be read as one "
                                   "(trials, samples, channels) array",
                                   "trials of equal length here (this use of the data needs repetitions of one motion)",
                                   "trial")
        # Stable sort keeps each trial's sample order even if trials are interleaved.
        d = self.data.sort_values("trial", kind="stable")
        return d[cols].to_numpy(dtype=float).reshape(self.n_trials, -1, len(cols))

    channel = array

    def arrays(self, group: str) -> list[np.ndarray]:
        """Signal group `group` of every trial, (n_samples of the trial, channels) each: trials may differ in length."""
        cols = self._columns(group)
        d = self.data.sort_values("trial", kind="stable")
        values, ends = d[cols].to_numpy(dtype=float), np.cumsum(self.lengths)[:-1]
        return np.split(values, ends)

    def time(self) -> np.ndarray:
        """Sample times of trial 0 (for trials of equal length: the time grid of `array`)."""
        return self.data.loc[self.data["trial"] == self.trials[0], "t"].to_numpy(dtype=float)

    def unit(self, column: str) -> str:
        return self.units.get(column, known_units().get(column, ""))


def _norm(name: str) -> str:
    key = re.sub(r"[^a-z0-9]", "", name.lower())
    m = re.fullmatch(r"([a-z]*)(\d*)", key)
    return _SYNONYMS.get(m[1], m[1]) + m[2] if m else key


def _near_miss(col: str, units: dict[str, str]) -> str | None:
    """Known name that `col` is probably a misspelling of, else None."""
    if col in units:
        return None
    norm_known = {_norm(k): k for k in units}
    if _norm(col) in norm_known:
        return norm_known[_norm(col)]
    close = difflib.get_close_matches(col, list(units), n=1, cutoff=_CLOSE_CUTOFF)
    return close[0] if close else None


def _row_desc(df: pd.DataFrame, i: int) -> str:
    t = df["t"].iloc[i] if "t" in df else None
    return f"row {i}" + (f" (t={t:g} s)" if isinstance(t, (int, float, np.number)) else "")


def validate(m: Measurements, path="<memory>") -> Measurements:
    """Raise MeasurementError for the first problem found; return a copy with the
    sample_rate inferred (if missing) and unit aliases canonicalised."""
    def err(problem, expected, column=None):
        return MeasurementError(path, problem, expected, column)

    df = m.data
    if len(df) == 0:
        raise err("file has zero sample rows", "at least one row per sample")
    if m.task not in tasks.names():
        raise err(f"unknown task {m.task!r}", f"one of {', '.join(tasks.names())}")
    task = tasks.get_task(m.task)
    canon = known_units()
    for key in ("robot", "source"):
        if not isinstance(getattr(m, key), str):
            raise err(f"metadata {key!r} is {getattr(m, key)!r}", "a string")
    if not isinstance(m.info, dict):
        raise err(f"metadata 'info' is a {type(m.info).__name__}", "a dict")

    # Column names: near-misses first, so 'tau_1' is reported as a typo, not 'tau1' missing.
    for col in df.columns:
        if not isinstance(col, str):
            raise err(f"column name {col!r} is not a string", "string column names")
        hit = _near_miss(col, canon)
        if hit is not None:
            raise err(f"found {col!r}, did you mean {hit!r}?", f"{hit!r}", col)
    own = task.columns
    others = [t for t in tasks.all_tasks() if t.name != task.name]
    for col in df.columns:  # e.g. door_angle in a free-motion log: the wrong task, not an extra
        other = [t for t in others if col not in own and col in t.columns]
        if other:
            o = other[0]
            raise err(f"column of task {o.name!r} ({o.description}) in measurements for task "
                      f"{task.name!r} ({task.description})",
                      f"only the columns of task {task.name!r} ({task.columns_text()}), or the file given as task "
                      f"{o.name!r}", col)
    for col in task.required_columns:
        if col not in df:
            fits = [t for t in others if set(t.required_columns) <= set(df.columns)]
            hint = f" (the columns fit task {fits[0].name!r}: {fits[0].description})" if fits else ""
            raise err(f"missing required column for task {task.name!r}{hint}",
                      f"column {col!r} (task {task.name!r} needs {task.columns_text(task.required_columns)})", col)
    canon = {**canon, **own}  # the task's own units win where two tasks share a column name
    known = [c for c in df.columns if c in canon]

    units = {c: UNIT_ALIASES.get(u, u) for c, u in m.units.items()}
    for col in known:
        unit = units.get(col, canon[col])
        if unit != canon[col]:
            raise err(f"found unit {unit!r}" if unit else "no unit given", f"{canon[col]!r}", col)

    for col in known:
        s = df[col]
        if col == "trial":
            if not pd.api.types.is_integer_dtype(s):
                raise err(f"dtype {s.dtype} is not integer", "integer trial ids 0..N-1", col)
        elif not pd.api.types.is_numeric_dtype(s) or pd.api.types.is_bool_dtype(s):
            raise err(f"non-numeric dtype {s.dtype}", "numeric values", col)
    for col in known:
        bad = ~np.isfinite(df[col].to_numpy(dtype=float, na_value=np.nan))
        if bad.any():
            first = int(np.argmax(bad))
            raise err(f"{int(bad.sum())} NaN/inf value(s), first at {_row_desc(df, first)}",
                      "finite numbers", col)

    trial = df["trial"]
    ids = sorted(int(k) for k in pd.unique(trial))
    if ids != list(range(len(ids))):
        raise err(f"trial ids {ids[:5]}{'...' if len(ids) > 5 else ''}",
                  f"consecutive integers 0..{len(ids) - 1}", "trial")
    dt = df.groupby("trial", sort=False)["t"].diff()  # NaN at each trial's first sample
    bad = (dt <= 0).to_numpy()
    if bad.any():
        i = int(np.argmax(bad))
        raise err(f"time not strictly increasing in trial {int(trial.iloc[i])} at "
                  f"{_row_desc(df, i)}, previous t={df['t'].iloc[i] - dt.iloc[i]:g} s",
                  "strictly increasing time within each trial", "t")
    # Trials may differ in length (different excitations of one robot); what needs repetitions of
    # one motion (replay of a command) refuses unequal trials itself.
    counts = trial.value_counts()
    median_dt = float(np.nanmedian(dt)) if (counts > 1).any() else math.nan
    if median_dt > 0:
        # against each trial's own median step: trials may be logged at different rates
        own = dt.groupby(trial, sort=False).transform("median").to_numpy()
        long = (dt.to_numpy() > MAX_STEP * own)
        if long.any():
            i = int(np.argmax(long))
            raise err(f"gap of {dt.iloc[i]:g} s in trial {int(trial.iloc[i])} before {_row_desc(df, i)}, "
                      f"{dt.iloc[i] / own[i]:.0f}x the trial's median time step {own[i]:g} s",
                      f"time steps of at most {MAX_STEP:g}x the median (irregular steps are fine; cut the log "
                      "into trials at gaps)", "t")
    rate = m.sample_rate
    if rate is None:
        if not median_dt > 0:
            raise err("sample_rate missing and cannot be inferred from 1 sample per trial",
                      "sample_rate in the metadata (Hz)")
        rate = 1.0 / median_dt
    else:
        if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not rate > 0 \
                or not math.isfinite(rate):
            raise err(f"sample_rate is {rate!r}", "a positive number of Hz")
        if median_dt > 0 and abs(rate * median_dt - 1.0) > SAMPLE_RATE_TOL:
            raise err(f"sample_rate {rate:g} Hz disagrees with median time step {median_dt:g} s",
                      f"within {SAMPLE_RATE_TOL:.0%} of {1 / median_dt:g} Hz", "t")
    return dataclasses.replace(m, sample_rate=float(rate), units=units, info=dict(m.info))
