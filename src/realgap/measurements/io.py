"""Read and write measurement files (Parquet or CSV), always through validate()."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from realgap.io import atomic_path

from realgap import tasks

from .schema import MeasurementError, Measurements, validate

PARQUET_SUFFIXES = (".parquet", ".pq")
CSV_SUFFIXES = (".csv",)
_META_KEY = b"realgap"
_UNIT_KEY = b"unit"
_CSV_KEYS = ("task", "robot", "source", "sample_rate")
# pandas >= 3 parses floats round-trip exactly by default (and deprecates the option).
_CSV_FLOAT = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}


def _kind(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix in PARQUET_SUFFIXES:
        return "parquet"
    if suffix in CSV_SUFFIXES:
        return "csv"
    raise MeasurementError(path, f"unsupported file suffix {suffix or '(none)'!r}",
                           f"one of {', '.join(PARQUET_SUFFIXES + CSV_SUFFIXES)}")


def read_measurements(path, task: str | None = None) -> Measurements:
    """Read and validate a file; `task` is used only when the file does not name one."""
    path = Path(path)
    kind = _kind(path)
    if not path.is_file():
        raise MeasurementError(path, "file not found", "an existing measurements file")
    if path.stat().st_size == 0:
        raise MeasurementError(path, "file is empty", "at least one row per sample")
    data, meta, units = _read_parquet(path) if kind == "parquet" else _read_csv(path)

    file_task = meta.pop("task", None)
    if file_task and task and file_task != task:
        raise MeasurementError(path, f"file says task {file_task!r} but task={task!r} was given",
                               "matching tasks (or omit task=)")
    task = file_task or task
    if not task:
        raise MeasurementError(path, "no task in the file and no task= given",
                               f"a task, one of {', '.join(tasks.names())}")
    m = Measurements(data=data, task=task, units=units, origin=str(path),
                     **{k: meta[k] for k in ("robot", "source", "sample_rate", "info") if k in meta})
    return validate(m, path)


def _read_parquet(path: Path):
    try:
        table = pq.read_table(path)
    except Exception as e:  # pyarrow raises several types for corrupt/foreign files
        raise MeasurementError(path, f"cannot read as Parquet ({e})", "a valid Parquet file")
    raw = (table.schema.metadata or {}).get(_META_KEY)
    try:
        meta = json.loads(raw) if raw else {}
    except ValueError as e:
        raise MeasurementError(path, f"file metadata {_META_KEY!r} is not JSON ({e})",
                               "a JSON object with task, robot, source, sample_rate, info")
    if not isinstance(meta, dict):
        raise MeasurementError(path, f"file metadata {_META_KEY!r} is {type(meta).__name__}",
                               "a JSON object")
    # "" marks a missing unit so validate() can report it for known columns.
    units = {f.name: (f.metadata or {}).get(_UNIT_KEY, b"").decode() for f in table.schema}
    return table.to_pandas(), meta, units


def _read_csv(path: Path):
    meta, units = {}, {}
    with open(path, encoding="utf-8", newline="") as f:
        while True:  # leading '# key: value' lines are metadata
            pos = f.tell()
            line = f.readline()
            if not line.startswith("#"):
                f.seek(pos)
                break
            key, sep, value = line[1:].partition(":")
            key, value = key.strip(), value.strip()
            if not sep or not key:
                continue  # plain comment
            if key == "units":
                units.update(_parse_units(path, value))
            elif key == "info":
                try:
                    meta["info"] = {**meta.get("info", {}), **json.loads(value)}
                except (ValueError, TypeError) as e:
                    raise MeasurementError(path, f"'# info:' line is not a JSON object ({e})",
                                           "'# info: {...}' with a JSON object")
            elif key == "sample_rate":
                try:
                    meta[key] = float(value)
                except ValueError:
                    raise MeasurementError(path, f"sample_rate {value!r} is not a number",
                                           "a positive number of Hz")
            elif key in _CSV_KEYS:
                meta[key] = value
            else:  # keep unknown header facts (e.g. date) rather than drop them
                meta.setdefault("info", {}).setdefault(key, value)
        try:
            data = pd.read_csv(f, **_CSV_FLOAT)
        except pd.errors.EmptyDataError:
            raise MeasurementError(path, "file has no header and no rows",
                                   "a header line and one row per sample")
    return data, meta, units


def _parse_units(path: Path, text: str) -> dict[str, str]:
    out = {}
    for item in filter(None, (s.strip() for s in text.split(","))):
        col, sep, unit = item.partition("=")
        if not sep or not col.strip():
            raise MeasurementError(path, f"malformed units entry {item!r}",
                                   "'# units: col=unit, col=unit'")
        out[col.strip()] = unit.strip()
    return out


def write_measurements(m: Measurements, path) -> None:
    """Validate, then write atomically: an existing file is only replaced by a complete one."""
    path = Path(path)
    kind = _kind(path)
    m = validate(m, path)
    units = {c: m.unit(c) for c in m.data.columns}  # canonical for known, as given for extras
    meta = {"task": m.task, "robot": m.robot, "source": m.source,
            "sample_rate": m.sample_rate, "info": m.info}
    try:
        meta_json = json.dumps(meta)
    except (TypeError, ValueError) as e:
        raise MeasurementError(path, f"metadata 'info' is not JSON-serialisable ({e})",
                               "free-form JSON (dicts, lists, str, numbers, bool, None)")

    # realgap.io.atomic_path: a temp file beside `path`, renamed over it only after a complete write.
    with atomic_path(path) as tmp:
        if kind == "parquet":
            table = pa.Table.from_pandas(m.data, preserve_index=False)
            schema = pa.schema(
                [f.with_metadata({_UNIT_KEY: units[f.name].encode()}) for f in table.schema],
                metadata={**(table.schema.metadata or {}), _META_KEY: meta_json.encode()})
            with open(tmp, "wb") as f:
                pq.write_table(table.cast(schema), f)
                f.flush()
                os.fsync(f.fileno())
        else:
            with open(tmp, "w", encoding="utf-8", newline="") as f:
                for key in _CSV_KEYS:
                    f.write(f"# {key}: {meta[key]!r}\n" if key == "sample_rate"
                            else f"# {key}: {meta[key]}\n")
                if m.info:
                    f.write(f"# info: {json.dumps(m.info)}\n")
                f.write("# units: " + ", ".join(f"{c}={u}" for c, u in units.items()) + "\n")
                m.data.to_csv(f, index=False, lineterminator="\n")
                f.flush()
                os.fsync(f.fileno())


def read_many(paths, task: str | None = None) -> Measurements:
    """Several files of one robot and task as one set of trials (trials renumbered in file order):
    e.g. different excitation trajectories logged on different days identify one model together.
    Files may differ in length and sample rate (`sample_rate` of the set: 1/median step of all samples)."""
    paths = [Path(p) for p in paths]
    ms = [read_measurements(p, task=task) for p in paths]
    if len(ms) == 1:
        return ms[0]
    for p, m in zip(paths[1:], ms[1:]):
        for what in ("task", "robot"):
            if getattr(m, what) != getattr(ms[0], what):
                raise MeasurementError(p, f"{what} {getattr(m, what)!r} differs from {paths[0]}'s",
                                       f"{getattr(ms[0], what)!r}: files read together must be of one {what}")
    frames, offset = [], 0
    for m in ms:
        d = m.data.copy()
        codes = {t: offset + i for i, t in enumerate(m.trials)}
        d["trial"] = d["trial"].map(codes).astype(m.data["trial"].dtype)
        offset += len(codes)
        frames.append(d)
    data = pd.concat(frames, ignore_index=True)
    where = " + ".join(str(p) for p in paths)
    out = Measurements(data=data, task=ms[0].task, robot=ms[0].robot, source=where, origin=where,
                       info={"files": [str(p) for p in paths], "trials_per_file": [m.n_trials for m in ms]},
                       units=dict(ms[0].units))
    return validate(out, path=where)
