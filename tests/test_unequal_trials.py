"""Trials that are not repetitions and differ in length and sampling: several excitations of one
arm, in one file or in several, identify one model together; replay mode refuses them by name.

The logs are the real-robot-like stand-in of tests/test_reallog.py: trial A is 4 s read at
jittered times around 1 kHz, trial B a different excitation of 3 s logged regularly at 500 Hz.
"""

import numpy as np
import pandas as pd
import pytest

from realgap.gap.identify import IdentifyConfig, identify
from realgap.gap.linear import linear_fit
from realgap.gap.noise import noise_floor_of
from realgap.measurements import MeasurementError, Measurements, read_many, validate, write_measurements
from realgap.sim.inverse import InverseDynamics, arm_motion
from realgap.sim.modes import comparison_mode
from realgap.spec import add_effect, plain_spec

from test_reallog import HIDDEN, _cli, _json, real_log

EFFECTS = ("link_inertia", "joint_friction", "sensor_bias")


def _spec():
    spec = plain_spec("arm")
    for name in EFFECTS:
        spec = add_effect(spec, name)
    return spec


@pytest.fixture(scope="module")
def logs() -> tuple[Measurements, Measurements]:
    """A: 4 s, jittered ~1 kHz; B: another excitation, 3 s, regular 500 Hz (every other sample)."""
    a = real_log(HIDDEN, excitation_seeds=[1], duration=4.0)
    b = real_log(HIDDEN, excitation_seeds=[2], duration=3.0, jitter=0.0, seed=12)
    b = validate(Measurements(b.data.iloc[::2].reset_index(drop=True), task="arm", source="sim-500Hz"))
    return a, b


def _one_file(a: Measurements, b: Measurements) -> Measurements:
    data = pd.concat([a.data, b.data.assign(trial=1)], ignore_index=True)
    return validate(Measurements(data, task="arm", source="sim-two-excitations"))


def _stacked(a: Measurements, b: Measurements):
    """The reference: each trial's inverse-dynamics rows made from its own file alone, stacked."""
    ma, mb = arm_motion(a), arm_motion(b)
    mb.t = mb.t + (ma.t[-1] + 1.0 - mb.t[0])  # after A, as the layout of several trials puts it
    stack = {f: np.concatenate([getattr(ma, f), getattr(mb, f)], axis=-2) for f in ("q", "dq", "ddq", "coulomb", "tau")}
    stack["t"] = np.concatenate([ma.t, mb.t])
    return type(ma)(**stack, q_trials=stack["q"][None], dq_trials=stack["dq"][None], cfg=ma.cfg, layout="separate")


def test_unequal_trials_in_one_file_and_in_two_files_identify_the_stacked_model(logs, tmp_path):
    a, b = logs
    assert a.n_trials == b.n_trials == 1 and a.sample_rate == pytest.approx(1000, rel=0.02)
    assert b.sample_rate == pytest.approx(500, rel=1e-6)
    one = _one_file(a, b)
    assert one.lengths == [len(a.data), len(b.data)] and not one.equal_lengths
    write_measurements(a, tmp_path / "a.parquet")
    write_measurements(b, tmp_path / "b.csv")
    write_measurements(one, tmp_path / "both.parquet")  # unequal trials round-trip through a file
    two = read_many([tmp_path / "a.parquet", tmp_path / "b.csv"])
    assert two.lengths == one.lengths and two.trial_source(1).endswith("b.csv, trial 0 (trial 1 of the set)")

    mo_one, mo_two = comparison_mode(one).motion, comparison_mode(two).motion
    assert mo_one.layout == "separate" and "unequal length" in mo_one.notes[0] and " at 500-" in mo_one.notes[0]
    for f in ("t", "q", "dq", "ddq", "coulomb", "tau", "trial"):  # two files: the very rows of one file
        np.testing.assert_array_equal(getattr(mo_two, f), getattr(mo_one, f))
    ref = _stacked(a, b)
    # trial A: the same irregular-trial path alone and in the set; trial B: the uniform grid of the
    # set's path is B's own samples, so its rows match B's regular path to interpolation rounding
    assert len(mo_one.t) == len(ref.t)
    np.testing.assert_allclose(mo_one.ddq, ref.ddq, atol=1e-6 * np.abs(ref.ddq).max())
    np.testing.assert_array_equal(mo_one.tau, ref.tau)

    res = identify(_spec(), one, IdentifyConfig(max_iter=5), progress=False)
    assert res.linear and res.trace == []  # every element linear: one solve, no CMA-ES
    x_one = res.spec.mean()
    floor = noise_floor_of(ref.tau, ref.t).sigma
    assert floor == pytest.approx(noise_floor_of(mo_one.tau, mo_one.t).sigma, rel=1e-3)
    lin = linear_fit(InverseDynamics(_spec(), ref), ref.tau, floor)
    # the same model as from the stacked data, within a tenth of a posterior std in every element
    assert np.all(np.abs(x_one - lin.x) <= 0.1 * np.sqrt(np.diag(lin.cov)) + 1e-9), np.abs(x_one - lin.x).max()

    # one model for both excitations: on each trial about as good as the model identified on that
    # trial alone (no error traded from one trial to the other), and far better than the plain arm
    mode = comparison_mode(one)
    resid = mode.observed.tau[0] - mode.mean_signal(res.spec)
    plain = mode.observed.tau[0] - mode.mean_signal(plain_spec("arm"))
    for k, alone in enumerate((a, b)):
        mo = arm_motion(alone)
        sim = InverseDynamics(_spec(), mo)
        fit = linear_fit(sim, mo.tau, noise_floor_of(mo.tau, mo.t).sigma)
        own = float(np.sqrt(((mo.tau[0] - sim.simulate(fit.x[None])["tau"][0]) ** 2).mean()))
        rms, rms_plain = (float(np.sqrt((r[mo_one.trial == k] ** 2).mean())) for r in (resid, plain))
        assert rms <= 1.1 * own and rms <= 0.2 * rms_plain, (k, rms, own, rms_plain, floor)


def test_unequal_trials_are_refused_by_replay_mode_naming_file_and_trial(tmp_path):
    """The door task replays one measured command: trials of different lengths are not repetitions of it."""
    from test_measurements import make_df

    df = make_df(task="door", n_trials=2, n=60)
    df = df.drop(index=df.index[(df.trial == 1)][-15:]).reset_index(drop=True)
    path = tmp_path / "door.parquet"
    write_measurements(Measurements(df, task="door", sample_rate=1000.0), path)  # a valid file
    m = read_many([path])
    assert m.lengths == [60, 45]
    with pytest.raises(MeasurementError, match=r"door\.parquet, trial 1: column 'trial': 45 samples, but "
                                               r".*door\.parquet, trial 0 has 60; expected trials of equal length "
                                               r"in replay mode"):
        comparison_mode(m)


@pytest.mark.slow
def test_cli_compare_diagnose_identify_report_on_two_files_of_unequal_length(logs, tmp_path):
    """The loop's commands take the two files as `--data a --data b` or as one glob."""
    a, b = logs
    write_measurements(a, tmp_path / "run_a.parquet")
    write_measurements(b, tmp_path / "run_b.csv")
    model, out = tmp_path / "M.yaml", tmp_path / "M1.yaml"
    _spec().save(model)
    both, glob = ["--data", tmp_path / "run_a.parquet", "--data", tmp_path / "run_b.csv"], ["--data", tmp_path / "run_*"]
    before = _json("compare", "--model", model, *both)
    assert before["trials"] == 2 and "unequal length" in before["notes"][0]
    assert _json("compare", "--model", model, *glob)["rmse"] == before["rmse"]
    d = _json("diagnose", "--model", model, *glob)
    assert d["noise"]["method"] == "high_pass" and d["noise_floor"] == pytest.approx(0.05, rel=0.3)
    _json("identify", "--model", model, *both, "--max-iter", 3, "--out", out)
    after = _json("compare", "--model", out, *glob)
    assert after["rmse"] <= 0.4 * before["rmse"] and after["rmse"] <= 1.3 * after["noise_floor"]
    code, text = _cli("report", "--model", out, *both, "--no-diagnose", "--out", tmp_path / "r.html")
    assert code == 0 and "run_a.parquet + run_b.csv" in (tmp_path / "r.html").read_text()
