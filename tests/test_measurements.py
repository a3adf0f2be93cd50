"""Tests for realgap.measurements: round trips, one test per bad input, atomic writes."""

import json
import re

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from realgap.measurements import MeasurementError, Measurements, read_measurements, validate, write_measurements
from realgap.tasks import get_task

RATE = 1000.0


def make_df(task="door", n_trials=2, n=50, rate=RATE):
    """Tiny synthetic log: n_trials x n samples of all required + optional columns."""
    rng = np.random.default_rng(0)
    t = np.arange(n) / rate
    cols = get_task(task).required_columns + get_task(task).optional_columns
    frames = []
    for k in range(n_trials):
        d = {c: rng.normal(size=n) for c in cols}
        d["t"], d["trial"] = t, np.full(n, k, dtype=np.int64)
        frames.append(pd.DataFrame(d)[cols])
    return pd.concat(frames, ignore_index=True)


def make_m(**kw):
    data = kw.pop("data", None)
    data = make_df(kw.get("task", "door")) if data is None else data
    return Measurements(**{"data": data, "task": "door", "robot": "panda", "source": "sim-reality",
                           "sample_rate": RATE, "info": {"hidden": {"damping": [0.1] * 7}}, **kw})


def err_pattern(path, column, expected):
    """Regex for '<file>: column '<col>': <problem>; expected <expectation>'."""
    col = f"column '{column}': " if column else ""
    return "^" + re.escape(f"{path}: {col}") + ".*" + re.escape(f"; expected {expected}")


# ---------------------------------------------------------------- round trips and helpers

@pytest.mark.parametrize("suffix", [".parquet", ".pq", ".csv"])
def test_round_trip(tmp_path, suffix):
    m = make_m()
    m.data["tau_ext1"] = 1.5  # extra column: not a near-miss, so it is kept with its unit
    m.units = {"tau_ext1": "N·m"}
    path = tmp_path / f"log{suffix}"
    write_measurements(m, path)
    r = read_measurements(path)
    pd.testing.assert_frame_equal(r.data, m.data)
    assert (r.task, r.robot, r.source, r.sample_rate, r.info) == (
        m.task, m.robot, m.source, m.sample_rate, m.info)
    assert r.units == {**get_task("door").columns, "tau_ext1": "N·m"}


@pytest.mark.parametrize("extra", ["tau_ext1", "q1_filtered", "door_angle_cmd", "gripper_width",
                                   "dq_d1", "temperature"])
def test_distinct_extra_columns_are_kept(extra):
    df = make_df()
    df[extra] = 0.0
    assert extra in validate(make_m(data=df)).data


def test_parquet_layout(tmp_path):
    path = tmp_path / "log.parquet"
    write_measurements(make_m(), path)
    schema = pq.read_schema(path)
    assert schema.field("tau1").metadata[b"unit"] == "N·m".encode()
    assert schema.field("q1").metadata[b"unit"] == b"rad"
    meta = json.loads(schema.metadata[b"realgap"])
    assert meta == {"task": "door", "robot": "panda", "source": "sim-reality",
                    "sample_rate": RATE, "info": {"hidden": {"damping": [0.1] * 7}}}


def test_helpers():
    m = make_m()
    assert m.trials == [0, 1] and m.n_trials == 2
    tau = m.array("tau")
    assert tau.shape == (2, 50, 7)
    np.testing.assert_array_equal(tau[1, :, 2], m.data.loc[m.data.trial == 1, "tau3"])
    assert m.channel("q_cmd").shape == (2, 50, 7)
    assert m.array("door_angle").shape == (2, 50, 1)
    np.testing.assert_allclose(m.time(), np.arange(50) / RATE)
    with pytest.raises(KeyError):
        m.array("nope")


def test_interleaved_trials_stack_per_trial():
    m = make_m()
    data = m.data.iloc[np.argsort(np.tile(np.arange(50), 2), kind="stable")]  # t0 k0, t0 k1, ...
    shuffled = make_m(data=data.reset_index(drop=True))
    validate(shuffled)
    np.testing.assert_array_equal(shuffled.array("tau"), m.array("tau"))


def test_arm_task_and_sample_rate_inferred(tmp_path):
    m = make_m(task="arm", sample_rate=None)
    assert set(m.data.columns) == set(get_task("arm").columns)
    assert validate(m).sample_rate == pytest.approx(RATE)
    path = tmp_path / "arm.parquet"
    write_measurements(m, path)
    assert read_measurements(path).sample_rate == pytest.approx(RATE)


def test_csv_header_task_argument_and_unit_aliases(tmp_path):
    path = tmp_path / "real.csv"
    df = make_df("arm")
    with open(path, "w", encoding="utf-8") as f:
        f.write("# robot: fr3\n# source: real\n# date: 2024-05-01\n")
        f.write("# units: tau1=Nm, tau2=N*m, tau3=N.m\n")
        df.to_csv(f, index=False)
    m = read_measurements(path, task="arm")
    assert (m.task, m.robot, m.source) == ("arm", "fr3", "real")
    assert m.sample_rate == pytest.approx(RATE)  # inferred: not in the header
    assert m.info == {"date": "2024-05-01"}
    assert m.units["tau1"] == m.units["tau2"] == m.units["tau3"] == "N·m"


# ---------------------------------------------------------------- bad inputs

@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_empty_file(tmp_path, suffix):
    path = tmp_path / f"empty{suffix}"
    path.write_bytes(b"")
    with pytest.raises(MeasurementError, match=err_pattern(path, None, "at least one row")):
        read_measurements(path, task="door")


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_zero_rows(tmp_path, suffix):
    path = tmp_path / f"zero{suffix}"
    df = make_df().iloc[:0]
    if suffix == ".csv":
        df.to_csv(path, index=False)
    else:
        pq.write_table(pa.Table.from_pandas(df, preserve_index=False), path)
    with pytest.raises(MeasurementError, match=err_pattern(path, None, "at least one row")) as e:
        read_measurements(path, task="door")
    assert "zero sample rows" in str(e.value) and e.value.column is None


def test_unknown_task(tmp_path):
    path = tmp_path / "x.parquet"
    with pytest.raises(MeasurementError, match=err_pattern(path, None, "one of door, arm")):
        write_measurements(make_m(data=make_df(), task="drawer"), path)
    assert not path.exists()


def test_missing_task(tmp_path):
    path = tmp_path / "notask.csv"
    make_df().to_csv(path, index=False)
    with pytest.raises(MeasurementError, match=err_pattern(path, None, "a task, one of")):
        read_measurements(path)
    assert read_measurements(path, task="door").task == "door"


def test_conflicting_task(tmp_path):
    path = tmp_path / "door.parquet"
    write_measurements(make_m(), path)
    with pytest.raises(MeasurementError, match=err_pattern(path, None, "matching tasks")):
        read_measurements(path, task="arm")


def test_unsupported_suffix(tmp_path):
    path = tmp_path / "log.h5"
    with pytest.raises(MeasurementError, match=err_pattern(path, None, "one of .parquet, .pq")):
        read_measurements(path)


def test_missing_required_column(tmp_path):
    path = tmp_path / "x.parquet"
    m = make_m(data=make_df().drop(columns="gripper_cmd"))
    with pytest.raises(MeasurementError,
                       match=err_pattern(path, "gripper_cmd", "column 'gripper_cmd'")) as e:
        write_measurements(m, path)
    assert e.value.column == "gripper_cmd" and "missing required" in str(e.value)


@pytest.mark.parametrize("bad", ["tau_1", "Tau1", "torque1", "TAU 1"])
def test_misnamed_column(tmp_path, bad):
    path = tmp_path / "x.csv"
    make_m(data=make_df().rename(columns={"tau1": bad})).data.to_csv(path, index=False)
    with pytest.raises(MeasurementError, match=err_pattern(path, bad, "'tau1'")) as e:
        read_measurements(path, task="door")
    assert f"found '{bad}', did you mean 'tau1'?" in str(e.value)
    assert (e.value.column, e.value.expected) == (bad, "'tau1'")


def test_misnamed_optional_column():
    m = make_m(data=make_df().rename(columns={"door_angle": "door_angel"}))
    with pytest.raises(MeasurementError, match=err_pattern("<memory>", "door_angel",
                                                           "'door_angle'")):
        validate(m)


@pytest.mark.parametrize("value, what", [(np.nan, "NaN"), (np.inf, "inf"), (-np.inf, "inf")])
def test_non_finite_values(tmp_path, value, what):
    df = make_df()
    df.loc[[55, 60], "q3"] = value  # trial 1, t = 0.005 s
    path = tmp_path / "x.parquet"
    with pytest.raises(MeasurementError, match=err_pattern(path, "q3", "finite numbers")) as e:
        write_measurements(make_m(data=df), path)
    assert "2 NaN/inf value(s), first at row 55 (t=0.005 s)" in str(e.value)


def test_non_numeric_column(tmp_path):
    df = make_df()
    df["dq2"] = df["dq2"].astype(str)
    df.loc[3, "dq2"] = "n/a?"
    path = tmp_path / "x.csv"
    df.to_csv(path, index=False)
    with pytest.raises(MeasurementError, match=err_pattern(path, "dq2", "numeric values")):
        read_measurements(path, task="door")


def test_non_integer_trial():
    df = make_df()
    df["trial"] = df["trial"].astype(float)
    with pytest.raises(MeasurementError, match=err_pattern("<memory>", "trial", "integer trial")):
        validate(make_m(data=df))


def test_trial_ids_not_consecutive():
    df = make_df()
    df.loc[df.trial == 1, "trial"] = 2
    with pytest.raises(MeasurementError, match=err_pattern("<memory>", "trial", "consecutive integers 0..1")):
        validate(make_m(data=df))


def test_time_not_increasing(tmp_path):
    df = make_df()
    df.loc[70, "t"] = df.loc[69, "t"]  # trial 1, sample 20
    path = tmp_path / "x.parquet"
    with pytest.raises(MeasurementError, match=err_pattern(path, "t", "strictly increasing")) as e:
        write_measurements(make_m(data=df), path)
    assert "in trial 1 at row 70 (t=0.019 s)" in str(e.value)


def test_trials_of_unequal_length(tmp_path):
    """Trials may differ in length (different motions); a (trials, samples, channels) array of them
    is refused with the file, and each trial is read on its own."""
    df = make_df().drop(index=99).reset_index(drop=True)
    path = tmp_path / "x.parquet"
    write_measurements(make_m(data=df), path)
    m = read_measurements(path)
    assert m.lengths == [50, 49] and not m.equal_lengths and make_m().equal_lengths
    tau = m.arrays("tau")
    assert [a.shape for a in tau] == [(50, 7), (49, 7)]
    np.testing.assert_array_equal(tau[1][:, 2], df.loc[df.trial == 1, "tau3"])
    with pytest.raises(MeasurementError, match=err_pattern(path, "trial", "trials of equal length")) as e:
        m.array("tau")
    assert "trial 0: 50, trial 1: 49 samples" in str(e.value)


def test_gap_is_judged_against_the_trials_own_step():
    """A trial logged at a tenth of the other's rate is not a gap; a dropout within it still is."""
    fast, slow = make_df(n_trials=1, n=200), make_df(n_trials=1, n=30, rate=RATE / 10)
    df = pd.concat([fast, slow.assign(trial=1)], ignore_index=True)
    validate(make_m(data=df, sample_rate=None))
    df.loc[df.index[-10:], "t"] += 0.2  # 20 steps of the slow trial
    with pytest.raises(MeasurementError, match=err_pattern("<memory>", "t", "time steps of at most 10x")) as e:
        validate(make_m(data=df, sample_rate=None))
    assert "in trial 1" in str(e.value) and "21x the trial's median time step 0.01 s" in str(e.value)


def test_wrong_unit_parquet(tmp_path):
    path = tmp_path / "deg.parquet"
    write_measurements(make_m(), path)
    table = pq.read_table(path)
    i = table.schema.get_field_index("q1")
    table = table.cast(table.schema.set(i, table.schema.field(i).with_metadata({b"unit": b"deg"})))
    pq.write_table(table, path)
    with pytest.raises(MeasurementError, match=err_pattern(path, "q1", "'rad'")) as e:
        read_measurements(path)
    assert "found unit 'deg'" in str(e.value)


def test_wrong_unit_csv(tmp_path):
    path = tmp_path / "deg.csv"
    with open(path, "w", encoding="utf-8") as f:
        f.write("# task: door\n# units: t=ms\n")
        make_df().to_csv(f, index=False)
    with pytest.raises(MeasurementError, match=err_pattern(path, "t", "'s'")):
        read_measurements(path)


def test_missing_unit_parquet(tmp_path):
    path = tmp_path / "plain.parquet"
    make_df().to_parquet(path)  # no unit metadata at all
    with pytest.raises(MeasurementError, match=err_pattern(path, "t", "'s'")) as e:
        read_measurements(path, task="door")
    assert "no unit given" in str(e.value)


def test_sample_rate_inconsistent(tmp_path):
    path = tmp_path / "x.parquet"
    with pytest.raises(MeasurementError, match=err_pattern(path, "t", "within 1% of 1000 Hz")):
        write_measurements(make_m(sample_rate=500.0), path)
    validate(make_m(sample_rate=1005.0))  # within 1 %: fine


@pytest.mark.parametrize("rate", [0.0, -1000.0, float("nan"), "1000"])
def test_sample_rate_invalid(rate):
    with pytest.raises(MeasurementError,
                       match=err_pattern("<memory>", None, "a positive number of Hz")):
        validate(make_m(sample_rate=rate))


def test_sample_rate_not_a_number_in_csv(tmp_path):
    path = tmp_path / "x.csv"
    with open(path, "w", encoding="utf-8") as f:
        f.write("# task: door\n# sample_rate: fast\n")
        make_df().to_csv(f, index=False)
    with pytest.raises(MeasurementError, match=err_pattern(path, None, "a positive number")):
        read_measurements(path)


# ---------------------------------------------------------------- atomic writes

@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_failed_write_keeps_existing_file(tmp_path, monkeypatch, suffix):
    path = tmp_path / f"good{suffix}"
    write_measurements(make_m(), path)
    before = path.read_bytes()

    bad = make_df()
    bad.loc[0, "tau1"] = np.nan
    with pytest.raises(MeasurementError):  # fails validation
        write_measurements(make_m(data=bad), path)
    with pytest.raises(MeasurementError, match="JSON"):  # fails before touching disk
        write_measurements(make_m(info={"x": object()}), path)

    def crash(self_or_table, f, *a, **k):  # write half a file, then die
        f.write(b"partial" if "b" in getattr(f, "mode", "b") else "partial")
        raise OSError("disk full")
    if suffix == ".parquet":
        monkeypatch.setattr(pq, "write_table", crash)
    else:
        monkeypatch.setattr(pd.DataFrame, "to_csv", crash)
    with pytest.raises(OSError, match="disk full"):
        write_measurements(make_m(robot="other"), path)

    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]  # no temp files left
