"""A real-robot-like log made here: one long excitation trial, irregular sample times, Stribeck-
shaped friction, centre-of-mass offsets and inertia errors, torque-sensor offsets, and the gap
loop on it from the command line.

The log is the arm stand-in (`realgap.gap.reality.Reality` executing `realgap.sim.excitation`)
simulated without noise at 1 kHz, read at jittered times (each sample up to 0.4 ms early or late,
as a non-real-time logger records), and only then given white sensor noise, so the noise that
the floor must recover is exactly the task's default (tau 0.05 N·m). Its friction is MuJoCo's
soft friction constraint (`joint_stribeck`: rising smoothly over a velocity scale to its Coulomb
level), which the arm's inverse-dynamics catalogue does not have: reality holds an effect the
model can only approximate (by Coulomb friction), as a real arm's does.
"""

import dataclasses
import json

import numpy as np
import pandas as pd
import pytest
from scipy.interpolate import CubicSpline
from typer.testing import CliRunner

from realgap.cli import app
from realgap.effects import library as lib
from realgap.gap.noise import noise_floor_of
from realgap.gap.reality import Noise, Reality
from realgap.measurements import MeasurementError, Measurements, read_measurements, validate, write_measurements
from realgap.sim.excitation import ExcitationConfig, make_excitation
from realgap.sim.modes import comparison_mode
from realgap.sim.scene import load_model
from realgap.gap.identify import IdentifyConfig, identify
from realgap.spec import ModelSpec, add_effect, plain_spec, with_values
from realgap.tasks import get_task, register, unregister

runner = CliRunner()

TAU_NOISE = 0.05  # N·m, the task's default torque noise
ARM = get_task("arm")


def _link_values(param: str, offsets: dict[int, float]) -> str:
    """`link_inertia.PARAM=...`: the published value of every link, offset on the links given (1 = link1)."""
    v = np.array(ARM.effect("link_inertia").param(param).nominal)
    for link, d in offsets.items():
        v[link - 1] += d
    return f"link_inertia.{param}=" + ",".join(f"{x:.9g}" for x in v)


# What the owner of a real arm would not have in the model: friction decreasing towards the wrist
# (soft, Stribeck-like), the centres of mass of links 3 and 6 off by 3 and 2 cm, the second moments
# of links 2 and 4 off by a factor e^(+-0.4) along one axis, and torque-sensor offsets of either
# sign. Chosen once, before the loop was run on it; not tuned.
HIDDEN = ["joint_stribeck.frictionloss=0.6,0.5,0.5,0.4,0.3,0.3,0.2", "joint_stribeck.timeconst=0.02",
          _link_values("com_x", {3: 0.03, 6: -0.02}), _link_values("d1", {4: 0.2}), _link_values("d3", {2: -0.2}),
          "sensor_bias.bias=0.2,-0.3,0.15,0.25,-0.1,0.1,0.05"]
# reality's arm: the arm task's catalogue plus the forward-simulation friction it lacks
REALITY = dataclasses.replace(ARM, name="arm_reality", variants={}, unavailable={},
                              effects=ARM.effects + (lib.stribeck("joint_stribeck", ARM.joints),))


def jittered(m: Measurements, jitter: float, rng, noise: dict[str, float]) -> Measurements:
    """The noiseless measurements `m` read at jittered times (uniform in +-jitter of a step), then
    given white noise per signal group: what a logger without real-time guarantees records."""
    task = get_task(m.task)
    frames = []
    for k in m.trials:
        d = m.data[m.data["trial"] == k]
        t = d["t"].to_numpy()
        dt = float(np.median(np.diff(t)))
        tj = t[1:-1] + rng.uniform(-jitter, jitter, len(t) - 2) * dt  # ends stay: no extrapolation
        tj = np.concatenate([t[:1], tj, t[-1:]])
        out = {"t": tj, "trial": np.full(len(tj), k)}
        for g in task.groups:
            for c in g.channels:
                if c in d:
                    x = CubicSpline(t, d[c].to_numpy())(tj)
                    out[c] = x + rng.normal(0.0, noise.get(g.name, 0.0), len(x)) if g.kind == "measured" else x
        frames.append(pd.DataFrame(out))
    return Measurements(pd.concat(frames, ignore_index=True), task=m.task, source="sim-jittered",
                        sample_rate=None, info={"jitter": jitter})


def real_log(hidden=(), duration=30.0, jitter=0.4, seed=11, excitation_seeds=None, durations=None) -> Measurements:
    """One trial per excitation seed (default: `seed`), each its own motion of its own duration
    (default: `duration` each), all in one log."""
    register(REALITY, replace=True)
    try:
        spec = with_values(ModelSpec(REALITY.name, {}), list(hidden))
        trials = []
        seeds = excitation_seeds or [seed]
        for k, (ex, dur) in enumerate(zip(seeds, durations or [duration] * len(seeds))):
            cmd = make_excitation(load_model(ARM), ExcitationConfig(duration=dur, seed=ex), joints=ARM.joints)
            m = Reality(spec, noise=Noise(tau=0.0, q=0.0, dq=0.0), seed=seed).measure(cmd, n_trials=1)
            trials.append(m.data.assign(trial=k))
    finally:
        unregister(REALITY.name)
    quiet = Measurements(pd.concat(trials, ignore_index=True), task=ARM.name, source="sim-reality")
    return validate(jittered(quiet, jitter, np.random.default_rng(seed), ARM.noise()))


def test_irregular_log_passes_validation_and_inverse_dynamics_matches_the_torque():
    m = real_log(duration=6.0, seed=5)
    steps = np.diff(m.data["t"].to_numpy())
    assert steps.min() < 0.0007 and steps.max() > 0.0013  # really irregular
    assert m.sample_rate == pytest.approx(1000.0, rel=0.01)  # from the median step
    mode = comparison_mode(m)
    assert mode.motion.layout == "single" and "irregular sampling" in mode.motion.notes[0]
    spec = plain_spec("arm")
    sim = mode.simulator(spec).simulate(spec.mean()[None])["tau"][0]
    real = mode.observed.tau[0]
    # the model sees the resampled, filtered motion; the residual is the sensor noise
    err = float(np.sqrt(((real - sim) ** 2).mean()))
    assert err < 1.15 * TAU_NOISE, f"residual {err:.4f} N·m on a noise of {TAU_NOISE}"
    nf = noise_floor_of(mode.observed.tau, mode.observed.t)
    assert nf.method == "high_pass" and nf.sigma == pytest.approx(TAU_NOISE, rel=0.1)


def test_bad_sampling_is_refused_with_file_column_and_expectation(tmp_path):
    m = real_log(duration=3.0, seed=6)
    gap = m.data.copy()
    gap.loc[1500:, "t"] += 0.05  # a 50 ms dropout
    with pytest.raises(MeasurementError, match=r"log\.csv: column 't': gap of 0\.05.* s in trial 0.*at most 10x"):
        validate(Measurements(gap, task="arm"), path="log.csv")
    back = m.data.copy()
    back.loc[1500, "t"] = back.loc[1498, "t"]  # time going backwards
    with pytest.raises(MeasurementError, match="column 't': time not strictly increasing"):
        validate(Measurements(back, task="arm"), path="log.csv")
    with pytest.raises(MeasurementError, match="column 't': sample_rate 500 Hz disagrees"):
        validate(Measurements(m.data, task="arm", sample_rate=500.0), path="log.csv")
    # a CSV round trip of an irregular log keeps it valid (no sample_rate line needed)
    path = tmp_path / "log.csv"
    write_measurements(m, path)
    assert read_measurements(path).sample_rate == pytest.approx(m.sample_rate)


def _cli(*args):
    r = runner.invoke(app, [str(a) for a in args])
    return r.exit_code, r.output


def _json(*args):
    code, out = _cli(*args, "--json")
    assert code == 0, out
    return json.loads(out[out.index("{"):])


@pytest.mark.slow
def test_gap_loop_from_the_cli_on_a_single_trial_irregular_log(tmp_path):
    """compare -> (diagnose -> effects add -> identify) at most 3 times on the log, as a robot
    owner would run it, until diagnose finds only noise left. The log (10 s) and the CMA-ES
    budget (5 generations, used only where something nonlinear is left) are test budgets."""
    data, model = tmp_path / "log.parquet", tmp_path / "M0.yaml"
    m = real_log(HIDDEN, duration=10.0)
    write_measurements(m, data)
    floor = noise_floor_of(comparison_mode(m).observed.tau, comparison_mode(m).observed.t)
    assert floor.sigma == pytest.approx(TAU_NOISE, rel=0.3)  # the target; measured: within 1 %
    assert _cli("spec", "--task", "arm", "--out", model)[0] == 0
    before = _json("compare", "--model", model, "--data", data)
    assert before["trials"] == 1 and before["rmse"] > 10 * TAU_NOISE
    added, prev = [], before
    for k in range(3):
        d = _json("diagnose", "--model", model, "--data", data)
        assert d["noise_floor"] == pytest.approx(TAU_NOISE, rel=0.3)
        if d["verdict"] == "noise":
            break
        lead = next(e["effect"] for e in d["ranking"] if e["effect"] != "current_parameters")
        added.append(lead)
        assert _cli("effects", "add", lead, "--model", model)[0] == 0
        nxt = tmp_path / f"M{k + 1}.yaml"
        _json("identify", "--model", model, "--data", data, "--max-iter", 5, "--out", nxt)
        model = nxt
    after = _json("compare", "--model", model, "--data", data)
    # the inertial errors, the friction (Coulomb: the catalogue's stand-in for the soft friction) and
    # the sensor offsets: the three effects that are there, and nothing else
    assert sorted(added) == ["joint_friction", "link_inertia", "sensor_bias"], added
    assert after["rmse"] <= 0.4 * before["rmse"], (before["rmse"], after["rmse"], added)
    assert after["rmse"] <= 1.3 * floor.sigma, (after["rmse"], floor.sigma, added)


def test_different_excitations_in_one_file_identify_one_model_together():
    """Three trials, each a different excitation, in one file: each trial is its own motion (no
    mean motion), and one spec fits them all to the noise. (Trials of unequal lengths and rates:
    tests/test_unequal_trials.py.)"""
    m = real_log(HIDDEN, excitation_seeds=[1, 2, 3], duration=4.0)
    mode = comparison_mode(m)
    assert mode.motion.layout == "separate" and sorted(np.unique(mode.motion.trial)) == [0, 1, 2]
    spec = plain_spec("arm")
    for name in ("link_inertia", "joint_friction", "sensor_bias"):
        spec = add_effect(spec, name)
    res = identify(spec, m, IdentifyConfig(max_iter=5), progress=False)
    floor = noise_floor_of(mode.observed.tau, mode.observed.t).sigma
    assert res.linear and res.trace == []  # every element linear: no CMA-ES
    resid = mode.observed.tau[0] - mode.mean_signal(res.spec)
    per_trial = [float(np.sqrt((resid[mode.motion.trial == k] ** 2).mean())) for k in range(3)]
    assert float(np.sqrt((resid**2).mean())) <= 1.3 * floor, (per_trial, floor)
    assert max(per_trial) <= 1.3 * floor, (per_trial, floor)


def test_compare_from_the_cli_flags_a_channel_that_got_worse(tmp_path):
    """`compare --previous`: per-channel error before and after a revision; a channel that rose is
    flagged with its likely reason, in the text and in --json."""
    data, m0, m1 = tmp_path / "log.parquet", tmp_path / "M0.yaml", tmp_path / "M1.yaml"
    write_measurements(real_log(["sensor_bias.bias=0.3"], duration=3.0, seed=7), data)
    plain_spec("arm").save(m0)
    # the offsets found on every joint but the third, where it is set the wrong way
    with_values(plain_spec("arm"), ["sensor_bias.bias=0.3,0.3,-0.2,0.3,0.3,0.3,0.3"]).save(m1)
    r = _json("compare", "--model", m1, "--data", data, "--previous", m0)
    assert [w["channel"] for w in r["worse_channels"]] == ["tau3"] and "sensor_bias" in r["worse_channels"][0]["reason"]
    assert r["per_channel_change"]["tau1"]["change"] < -0.5
    code, out = _cli("compare", "--model", m1, "--data", data, "--previous", m0)
    assert code == 0 and "WORSE: tau3" in out and "tau1:" in out.split("previous revision -> this one")[1]
    # the report shows the same
    page = tmp_path / "r.html"
    assert _cli("report", "--model", m1, "--data", data, "--previous", m0, "--no-diagnose", "--out", page)[0] == 0
    assert "tau3 got worse" in page.read_text() and "previous revision" in page.read_text()
