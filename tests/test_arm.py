"""Task `arm`: free-motion logs compared by inverse dynamics; the gap loop names hidden effects."""

import json

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from realgap.cli import app
from realgap.gap.compare import compare
from realgap.gap.diagnose import diagnose
from realgap.gap.identify import IdentifyConfig, identify
from realgap.gap.reality import Noise, Reality, reality_spec
from realgap.spec import ModelSpec, add_effect, plain_spec, with_values
from realgap.measurements import MeasurementError, Measurements, read_measurements, validate, write_measurements
from realgap.sim.excitation import make_excitation
from realgap.sim.modes import comparison_mode
from realgap.sim.scene import load_model

runner = CliRunner()


@pytest.fixture(scope="module")
def excitation():
    return make_excitation(load_model("arm"))


def _measure(excitation, effects=(), noise=Noise(), trials=5, seed=3):
    return Reality(with_values(reality_spec("arm"), list(effects)), noise=noise, seed=seed).measure(
        excitation, n_trials=trials)


def test_inverse_dynamics_reproduces_the_forward_simulated_torque(excitation):
    m = _measure(excitation, noise=Noise(tau=0.0, q=0.0, dq=0.0), trials=2)
    assert m.task == "arm" and "door_angle" not in m.data and "gripper_cmd" not in m.data
    mode = comparison_mode(m)
    spec = plain_spec("arm")
    sim = mode.simulator(spec).simulate(spec.mean()[None])["tau"][0]
    real = mode.observed.tau
    scale = float(real.std())
    err = float(np.sqrt(((real - sim[None]) ** 2).mean()))
    assert scale > 1.0  # the excitation loads the joints
    assert err < 0.01 * scale, f"inverse-dynamics torque off by {err:.4f} N·m (torque scale {scale:.2f} N·m)"


def test_no_hidden_effect_is_noise(excitation):
    d = diagnose(plain_spec("arm"), _measure(excitation))
    assert d["mode"] == "inverse_dynamics"
    assert d["verdict"] == "noise", d["explanation"]


def test_hidden_payload_ranks_first_and_identifying_it_reaches_the_noise_floor(excitation):
    m = _measure(excitation, ["payload=0.5"])
    d = diagnose(plain_spec("arm"), m)
    assert d["ranking"][0]["effect"] == "payload" and d["verdict"] == "explained", d["explanation"]
    res = identify(add_effect(plain_spec("arm"), "payload"), m, IdentifyConfig(max_iter=5), progress=False)
    after = compare(res.spec, m)["rmse"]
    assert after <= 0.2 * d["rmse"] and after <= 1.1 * d["noise_floor"]
    assert res.mu[0] == pytest.approx(0.5, rel=0.05)


@pytest.mark.parametrize("hidden, effect", [("joint_friction=0.5", "joint_friction"),
                                            ("sensor_bias=0.3", "sensor_bias")])
def test_other_hidden_effects_rank_first(excitation, hidden, effect):
    d = diagnose(plain_spec("arm"), _measure(excitation, [hidden]))
    assert d["ranking"][0]["effect"] == effect


def test_trials_of_different_motions_are_separate_trajectories(excitation):
    """Different excitations in one file identify one model together: each trial's inverse
    dynamics at its own motion, laid end to end (no mean motion, no spread as noise floor)."""
    from realgap.sim.excitation import ExcitationConfig
    model = load_model("arm")
    other = make_excitation(model, ExcitationConfig(seed=7))
    quiet = Noise(tau=0.0, q=0.0, dq=0.0)
    a, b = _measure(excitation, noise=quiet, trials=1), _measure(other, noise=quiet, trials=1)
    b.data["trial"] = 1
    m = Measurements(pd.concat([a.data, b.data], ignore_index=True), task="arm", sample_rate=a.sample_rate)
    mode = comparison_mode(m)
    assert mode.motion.layout == "separate" and "different motions" in mode.motion.notes[0]
    single = [comparison_mode(x).observed.tau.shape[1] for x in (a, b)]
    assert mode.observed.tau.shape == (1, sum(single), 7)
    assert np.all(np.diff(mode.observed.t) > 0) and set(mode.motion.trial) == {0, 1}
    spec = plain_spec("arm")
    sim = mode.simulator(spec).simulate(spec.mean()[None])["tau"][0]
    real = mode.observed.tau[0]
    assert np.sqrt(((real - sim) ** 2).mean()) < 0.01 * real.std()


def test_repeated_trials_keep_the_mean_motion_path(excitation):
    """The repeated-trial path is the reference computation, bit for bit: filter every trial,
    trim, decimate, drop stuck samples of the mean motion, average."""
    from scipy import signal

    from realgap.sim.inverse import FilterConfig
    m = _measure(excitation, ["joint_friction=0.5"], trials=3)
    mo = comparison_mode(m).motion
    cfg, rate = FilterConfig(), m.sample_rate
    sos = signal.butter(cfg.order, cfg.cutoff, fs=rate, output="sos")
    keep = np.arange(100, m.array("q").shape[1] - 100, 5)
    dq = signal.sosfiltfilt(sos, m.array("dq"), axis=1)[:, keep]
    moving = np.all(np.abs(dq.mean(0)) >= cfg.stiction_velocity, axis=1)
    assert mo.layout == "repeated" and not mo.notes
    assert np.array_equal(mo.t, m.time()[keep[moving]]) and np.array_equal(mo.dq, dq[:, moving].mean(0))
    assert np.array_equal(mo.tau, m.array("tau")[:, keep[moving]])


def _door_columns(m: Measurements) -> Measurements:
    df = m.data.copy()
    for j in range(1, 8):
        df[f"q_cmd{j}"] = df[f"q{j}"]
    df["gripper_cmd"] = 0.04
    df["door_angle"] = 0.0
    return Measurements(df, task="door", sample_rate=m.sample_rate)


def test_contact_task_columns_are_refused_for_task_arm_and_vice_versa(excitation, tmp_path):
    arm = _measure(excitation, trials=2)
    door = _door_columns(arm)
    with pytest.raises(MeasurementError, match="column 'gripper_cmd'.*task 'door'.*task 'arm'"):
        validate(Measurements(door.data, task="arm"))
    arm_only = Measurements(arm.data.drop(columns=[f"q_cmd{j}" for j in range(1, 8)]), task="door")
    with pytest.raises(MeasurementError, match="missing required column for task 'door'.*fit task 'arm'"):
        validate(arm_only)
    # through the command line: a door file (no task in it) against an arm model, and a tagged door
    # file against an arm model
    spec = tmp_path / "M.yaml"
    assert runner.invoke(app, ["spec", "--task", "arm", "--out", str(spec)]).exit_code == 0
    untagged = tmp_path / "door.csv"
    door.data.to_csv(untagged, index=False)
    r = runner.invoke(app, ["compare", "--model", str(spec), "--data", str(untagged)])
    assert r.exit_code == 2 and "door.csv: column 'gripper_cmd'" in r.output and "free motion" in r.output
    tagged = tmp_path / "door.parquet"
    write_measurements(door, tagged)
    r = runner.invoke(app, ["diagnose", "--model", str(spec), "--data", str(tagged)])
    assert r.exit_code == 2 and "door.parquet" in r.output and "'door'" in r.output


def test_cli_gap_loop_on_an_arm_log(tmp_path):
    data, spec, out = tmp_path / "arm.parquet", tmp_path / "M.yaml", tmp_path / "M2.yaml"
    r = runner.invoke(app, ["measure", "--task", "arm", "--out", str(data), "--trials", "3",
                            "--effect", "payload=0.5", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["task"] == "arm" and read_measurements(data).task == "arm"
    assert runner.invoke(app, ["spec", "--task", "arm", "--out", str(spec)]).exit_code == 0
    r = runner.invoke(app, ["compare", "--model", str(spec), "--data", str(data), "--json"])
    assert r.exit_code == 0, r.output
    cmp = json.loads(r.output)
    assert cmp["mode"] == "inverse_dynamics" and set(cmp["rmse_per_channel"]) == {f"tau{i}" for i in range(1, 8)}
    assert {"rmse", "nrmse_per_channel", "worst_segments", "residual_correlation", "trials", "samples"} <= set(cmp)
    r = runner.invoke(app, ["diagnose", "--model", str(spec), "--data", str(data), "--json"])
    assert r.exit_code == 0, r.output
    diag = json.loads(r.output)
    assert diag["ranking"][0]["effect"] == "payload"
    assert runner.invoke(app, ["effects", "add", "payload", "--model", str(spec)]).exit_code == 0
    r = runner.invoke(app, ["identify", "--model", str(spec), "--data", str(data), "--max-iter", "3",
                            "--out", str(out), "--json"])
    assert r.exit_code == 0, r.output
    fitted = json.loads(r.output)
    assert fitted["cost_final"] < 0.2 * cmp["rmse"]
    assert "tau" not in fitted["groups_above_floor"]  # the payload was what was missing: nothing left to flag
    r = runner.invoke(app, ["compare", "--model", str(out), "--data", str(data), "--json"])
    assert json.loads(r.output)["rmse"] < 0.2 * cmp["rmse"]


def test_arm_compare_json_has_the_door_shape(excitation, demo_a):
    from realgap.gap.reality import Reality as DoorReality

    door = DoorReality(with_values(reality_spec("plain"), []), seed=0).measure(demo_a, n_trials=2)
    arm = _measure(excitation, trials=2)

    def shape(obj, depth=2):  # keys and types two levels down (the door adds a 'door angle' correlation)
        if isinstance(obj, dict):
            return {k: shape(v, depth - 1) for k, v in obj.items()} if depth > 0 else "dict"
        return [shape(obj[0], depth)] if isinstance(obj, list) and obj else type(obj).__name__

    a, b = compare(plain_spec("arm"), arm), compare(plain_spec("door"), door)
    assert a.pop("effects") == [] and b.pop("effects")  # lists of the specs' effects: the arm's plain spec has none
    # every group a task's model predicts, against its floor: the door predicts q, dq and the door
    # angle too, the arm (inverse dynamics of its measured motion) only tau
    ga, gb = a.pop("groups"), b.pop("groups")
    assert set(ga) == {"tau"} and {"tau", "q", "dq", "door_angle"} <= set(gb) and ga["tau"].keys() == gb["tau"].keys()
    assert all(isinstance(g, str) for r in (a, b) for g in r.pop("groups_above_floor"))
    assert shape(a) == shape(b)
    assert a["mode"] == "inverse_dynamics" and b["mode"] == "replay"


def test_a_channel_that_got_worse_is_flagged(excitation):
    m = _measure(excitation, ["sensor_bias=0.3"], trials=2)
    before = compare(plain_spec("arm"), m)
    # the bias found on every joint but the third, where it is set the wrong way
    after = compare(with_values(plain_spec("arm"), ["sensor_bias.bias=0.3,0.3,-0.2,0.3,0.3,0.3,0.3"]), m,
                    previous=before)
    assert after["rmse"] < before["rmse"]
    assert [w["channel"] for w in after["worse_channels"]] == ["tau3"]
    w = after["worse_channels"][0]
    assert w["rise"] > 0.5 and "sensor_bias" in w["reason"] and "traded" in w["reason"]
    assert after["per_channel_change"]["tau1"]["change"] < -0.5
    assert compare(plain_spec("arm"), m, previous=before)["worse_channels"] == []


def test_a_spec_with_link_mass_keeps_it_when_link_inertia_is_a_candidate(excitation):
    """link_inertia writes the links' masses too: screened beside link_mass it would overwrite the spec's
    own masses, and re-identification would fit without them (a refit worse than the spec as given)."""
    m = _measure(excitation, ["link_mass.mass=5.2,0.7,3.4,3.4,1.3,1.6,0.78", "payload=0.3"])
    spec = add_effect(plain_spec("arm"), "link_mass")
    res = identify(spec, m, IdentifyConfig(seed=0), progress=False)
    d = diagnose(res.spec, m)
    cur = next(e for e in d["ranking"] if e["effect"] == "current_parameters")
    assert cur["rmse_after"] <= d["rmse"] + 0.01 * d["noise_floor"], (cur["rmse_after"], d["rmse"])
    top = d["ranking"][0]
    assert top["effect"] == "payload" and top["fitted"]["payload.mass"] == pytest.approx(0.3, rel=0.1), d["explanation"]
    # the refit of every element, the spec's own too: where an identification with payload added can start
    assert set(top["refit"]) == set(add_effect(res.spec, "payload").free_names)
    assert compare(add_effect(res.spec, "payload").with_distribution(
        np.array([top["refit"][n] for n in add_effect(res.spec, "payload").free_names]),
        np.eye(len(top["refit"])) * 1e-12), m)["rmse"] == pytest.approx(top["rmse_after"], rel=0.02)


def test_an_effect_nested_in_the_spec_is_named_and_its_nesting_holds(excitation):
    """link_inertia declares it contains payload and link_mass: their torque columns lie in its span, and
    the diagnosis of a spec with link_inertia says they cannot be told apart. A pair not declared (payload
    in link_mass) is not nested: the check can fail."""
    from realgap.gap.sensitivity import jacobian

    mode = comparison_mode(_measure(excitation, trials=2))
    spec = add_effect(add_effect(add_effect(plain_spec("arm"), "link_inertia"), "payload"), "link_mass")
    sim = mode.simulator(spec)
    try:
        J = jacobian(sim, spec.mean(), 0.5 * spec.std(), "tau")
    finally:
        sim.close()
    of = np.array([e.effect for e in spec.free])

    def unexplained(a, b):  # the share of a's columns outside the span of b's
        A, B = J[:, of == a], J[:, of == b]
        res = A - B @ np.linalg.lstsq(B, A, rcond=None)[0]
        return float(np.linalg.norm(res) / np.linalg.norm(A))

    assert spec.catalogue["link_inertia"].contains == ("link_mass", "payload")
    assert unexplained("payload", "link_inertia") < 1e-3 and unexplained("link_mass", "link_inertia") < 1e-3
    assert unexplained("payload", "link_mass") > 0.1
    d = diagnose(add_effect(plain_spec("arm"), "link_inertia"), _measure(excitation, ["payload=0.3"]))
    assert {(x["effect"], x["in"]) for x in d["nested"]} == {("payload", "link_inertia"), ("link_mass", "link_inertia")}
    assert "payload is contained in link_inertia" in d["explanation"]


def test_link_masses_and_a_payload_together_are_preferred_to_every_inertial_parameter(excitation):
    """Heavier links and a payload at once: only link_inertia (which contains both) fits alone, but the
    two together fit as well, so the diagnosis leads with one of them and names the other."""
    m = _measure(excitation, ["link_mass.mass=5.6,0.7,3.6,3.2,1.4,1.3,0.95", "payload=0.3"])
    d = diagnose(plain_spec("arm"), m)
    by = {e["effect"]: e for e in d["ranking"]}
    assert by["link_inertia"]["rmse_after"] < by["link_mass"]["rmse_after"] - 0.05 * d["noise_floor"]
    lead = d["ranking"][0]
    assert lead["effect"] == "link_mass" and lead["together"]["effects"] == ["link_mass", "payload"], d["explanation"]
    assert lead["together"]["rmse_after"] <= 1.1 * d["noise_floor"]
    assert "link_mass and payload together" in d["explanation"]


def test_cli_loop_adds_two_hidden_effects_and_writes_the_final_spec(tmp_path):
    data, spec, out = tmp_path / "arm.parquet", tmp_path / "M.yaml", tmp_path / "M2.yaml"
    assert runner.invoke(app, ["measure", "--task", "arm", "--out", str(data), "--trials", "3", "--effect",
                               "payload=0.4", "--effect", "sensor_bias=0.3"]).exit_code == 0
    assert runner.invoke(app, ["spec", "--task", "arm", "--out", str(spec)]).exit_code == 0
    r = runner.invoke(app, ["loop", "--data", str(data), "--model", str(spec), "--out", str(out), "--json"])
    assert r.exit_code == 0, r.output
    s = json.loads(r.output)
    assert sorted(s["added"]) == ["payload", "sensor_bias"], s["steps"]
    assert s["rmse_after"] <= 1.1 * s["noise_floor"] < s["rmse_before"]
    assert sorted(ModelSpec.load(out).effects) == ["payload", "sensor_bias"]


def test_loop_swaps_link_inertia_for_the_link_masses_and_payload_it_contains(excitation):
    """Heavier links, a payload and more joint damping: link_inertia leads first (it holds both); the
    swap pass exchanges it for link_mass and payload together, which fit as well with 63 fewer
    parameters. One of them alone does not fit as well, so a one-for-one swap keeps link_inertia."""
    from realgap.gap.loop import close_gap

    m = _measure(excitation, ["link_mass.mass=5.2,0.7,3.4,3.4,1.3,1.6,0.78", "payload=0.3",
                              "joint_damping.damping=1.0"], trials=3, seed=11)
    res = close_gap(plain_spec("arm"), m)
    assert sorted(res.added) == ["joint_damping", "link_mass", "payload"], [(s.action, s.leader, s.note)
                                                                              for s in res.steps]
    assert res.steps[0].leader == "link_inertia"
    swap = [s for s in res.steps if s.action == "swap"]
    assert len(swap) == 1 and swap[0].note.startswith("without link_inertia") and "link_mass instead" in swap[0].note
    assert res.spec.mean()[res.spec.free_names.index("payload.mass")] == pytest.approx(0.3, abs=0.03)
