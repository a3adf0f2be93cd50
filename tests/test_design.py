"""Experiment design (realgap.gap.design): the motion to record next, and the blind spots of diagnose.

The toy with a known answer is a pendulum on a position servo, recorded while it hangs still:
a still pendulum shows neither its joint damping (no velocity) nor its bob's mass (no gravity
torque when hanging straight down). Of two candidate segments, holding still longer excites
nothing and a swing excites both; the design step must prefer the swing."""

import dataclasses
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from realgap import tasks
from realgap.cli import app
from realgap.effects import library as lib
from realgap.gap import design as dz
from realgap.gap.reality import Noise, Reality
from realgap.measurements import write_measurements
from realgap.sim.demo import load_command
from realgap.sim.modes import comparison_mode
from realgap.sim.replay import Command
from realgap.sim.segments import Segment
from realgap.spec import ModelSpec, plain_spec, with_values
from test_example_task import PENDULUM

RATE = 1000.0


def hold(task):
    """The recorded command: hang still for 0.8 s."""
    t = np.arange(0, 0.8 + 1e-9, 1 / RATE)
    return Command(t=t, q_cmd=np.zeros_like(t))


def toy_segments(task, command):
    """Two candidates after the command: hold still longer (excites nothing), or swing (excites both)."""
    t = np.arange(0, 1.0 + 1e-9, 1 / RATE)
    q_end = float(command.q_cmd[-1, 0])
    swing = q_end + 0.6 * np.sin(2 * np.pi * 1.0 * t) * np.minimum(1.0, t / 0.2)
    return [Segment("still", "hold still for 1 s", Command(t=t, q_cmd=np.full_like(t, q_end))),
            Segment("swing", "swing the pendulum +-0.6 rad at 1 Hz", Command(t=t, q_cmd=swing))]


# the example task's pendulum (tests/test_example_task.py), with rotor inertia in its catalogue
TOY = dataclasses.replace(
    PENDULUM,
    name="still_pendulum",
    description="a pendulum on a position servo, recorded hanging still",
    effects=PENDULUM.effects[:2] + (
        lib.dof_field("joint_armature", "rotor inertia at the hinge", "dof_armature", "armature", "kg·m²",
                      ("hinge",), (0.0,), 0.0, 1.0, spread=0.02),) + PENDULUM.effects[2:],
    variants={"still_pendulum": PENDULUM.variants["pendulum"]},
    command=hold,
    segments=toy_segments,
)


@pytest.fixture(scope="module")
def toy():
    tasks.register(TOY)
    yield TOY
    tasks.unregister(TOY.name)


def _measure(spec, command, seed=3, trials=5):
    return Reality(spec, Noise(), seed=seed).measure(command, n_trials=trials)


@pytest.fixture(scope="module")
def still(toy):
    """Hanging-still measurements of the toy's reality and the plain model."""
    hidden = ModelSpec(toy.name, toy.variants[toy.name], source="reality:still_pendulum")
    return _measure(hidden, hold(toy)), plain_spec(toy.name), hidden


def test_rank_prefers_information_on_the_unidentified_subset():
    """Linear toy with a known answer: the data see theta1 only; candidate B adds much more about
    theta1, candidate A a little about theta2. D-optimal on {theta2} picks A, and A's predicted
    sigma of theta2 is the closed form 1 / sqrt(a^2 / v + 1 / (10 sd)^2)."""
    v, sd, a = 1e-4, np.array([1.0, 1.0]), 0.05
    now = np.diag([1.0 / v, 0.0])
    after = {"B": now + np.diag([100.0 / v, 0.0]), "A": now + np.diag([0.0, a**2 / v])}
    r = dz.rank(now, after, sd, ["theta1", "theta2"], unidentified=[1])
    assert [c["segment"] for c in r] == ["A", "B"]
    assert r[0]["sigma_after"]["theta2"] == pytest.approx(1.0 / np.sqrt(a**2 / v + 1.0 / 100.0))
    assert r[1]["shrink"]["theta2"] == pytest.approx(1.0) and r[1]["information_gain"] == pytest.approx(0.0, abs=1e-9)


def test_design_prefers_the_motion_that_excites_the_unseen_parameters(still):
    m, spec, _ = still
    d = dz.design(spec, m, nthread=2)
    assert set(d["unidentified"]) == set(spec.free_names)  # hanging still shows neither damping nor mass
    best, other = d["proposals"]
    assert best["segment"] == "swing" and other["segment"] == "still"
    assert best["information_gain"] > 2.0 > abs(other["information_gain"])
    for n in spec.free_names:  # the swing shrinks every sigma, holding still none
        assert best["shrink"][n] > 5.0 and other["shrink"][n] == pytest.approx(1.0, abs=0.05)


def test_recorded_segment_shrinks_the_measured_sigma_as_predicted(still, toy):
    """Record the proposal in the stand-in, re-identify: sigma falls, the truth stays within 2 sigma."""
    from realgap.gap.identify import IdentifyConfig, identify

    m, spec, hidden = still
    d = dz.design(spec, m, nthread=2)
    cmd = dz.command_with(m, d["proposals"][0]["segment"])
    m2 = _measure(hidden, cmd)
    cfg = IdentifyConfig(max_iter=6, popsize=8, elite=3, nthread=2)
    before, after = identify(spec, m, cfg, progress=False), identify(spec, m2, cfg, progress=False)
    truth = {e.name: e.mean for e in hidden.elements()}
    for k, n in enumerate(spec.free_names):
        s0, s1 = before.uncertainty["sigma"][n], after.uncertainty["sigma"][n]
        assert s0 / s1 > 3.0, (n, s0, s1)
        assert abs(after.mu[k] - truth[n]) < 2 * s1, (n, after.mu[k], truth[n], s1)


def test_blind_spots_name_what_the_data_cannot_see(still, toy):
    m, spec, _ = still
    b = dz.blind_spots(spec, comparison_mode(m), nthread=2)
    params = {p["parameter"]: p for p in b["parameters"]}
    assert set(params) == set(spec.free_names)  # neither damping nor mass moves anything at rest
    assert {e["effect"] for e in b["effects"]} == {"joint_friction", "joint_armature"}  # no motion: neither acts
    for entry in [*params.values(), *b["effects"]]:
        assert entry["change"] < dz.BLIND and [x["segment"] for x in entry["expose"]] == ["swing"]


def test_diagnose_lists_its_blind_spots(still, toy):
    """A hidden friction the still data cannot see: the verdict is noise, and diagnose says it is blind there."""
    from realgap.gap.diagnose import diagnose

    _, spec, hidden = still
    m = _measure(with_values(add_friction(hidden), ["joint_friction=0.2"]), hold(toy), seed=4)
    d = diagnose(spec, m, nthread=2)
    assert d["verdict"] == "noise"
    assert "joint_friction" in [e["effect"] for e in d["blind_spots"]["effects"]]
    assert "blind spots" in d["explanation"] and "joint_friction (record `swing`" in d["explanation"]


def test_separation_proposes_the_motion_that_tells_tied_effects_apart(still, toy):
    """Friction and rotor inertia fit still data alike; a swing separates them, holding still does not."""
    m, spec, _ = still
    a = {"effect": "joint_friction", "fitted": {"joint_friction.frictionloss": 0.2}}
    b = {"effect": "joint_armature", "fitted": {"joint_armature.armature": 0.05}}
    best, other = dz.separation(spec, comparison_mode(m), a, b, nthread=2)
    assert best["segment"] == "swing" and best["separation"] > 1.0
    assert best["separation_now"] < dz.BLIND and other["separation"] < dz.BLIND


def add_friction(spec):
    from realgap.spec import add_effect

    return add_effect(spec, "joint_friction")


runner = CliRunner()


def test_design_command_line(still, toy, tmp_path):
    m, spec, _ = still
    data, model, cmd = tmp_path / "m.parquet", tmp_path / "M.yaml", tmp_path / "next.parquet"
    write_measurements(m, data)
    spec.save(model)
    r = runner.invoke(app, ["design", "--data", str(data), "--model", str(model), "--json", "--command-out", str(cmd)])
    assert r.exit_code == 0, r.output
    out = json.loads(r.output)
    assert out["proposals"][0]["segment"] == "swing" and out["command_out"]["segment"] == "swing"
    c = load_command(cmd)
    assert len(c.t) == len(m.time()) + 1001 and np.all(np.diff(c.t) > 0)
    text = runner.invoke(app, ["design", "--data", str(data), "--model", str(model)])
    assert text.exit_code == 0 and "1. swing" in text.output and "not identified" in text.output
    bad = runner.invoke(app, ["design", "--data", str(data), "--model", str(model), "--command-out", str(cmd),
                              "--segment", "cartwheel"])
    assert bad.exit_code == 2 and "cartwheel" in bad.output and "still, swing" in bad.output
    params = tmp_path / "p.yaml"
    params.write_text("toy: {seed: 0, identify: {max_iter: 6, popsize: 8, elite: 3}}\n")
    reh = runner.invoke(app, ["design", "--data", str(data), "--model", str(model), "--rehearse", "2", "--prior",
                              str(model), "--params", f"{params}:toy"])
    assert reh.exit_code == 0, reh.output
    assert "rehearsed: identification recovered 2 of 2 simulated truths" in reh.output
    other = runner.invoke(app, ["design", "--data", str(data), "--model", str(model), "--rehearse", "1", "--prior",
                                "params.yaml:droid.model"])
    assert other.exit_code == 2 and "for task 'door'" in other.output


def test_design_refuses_a_segment_that_loses_the_grasp(demo_a, droid_params):
    """Known answer (README, the 1-spring door of Fig. 5.2d): simulated at that door's values the
    twist's closer pulls the knob out of the pads after the demonstration; on the free door it holds."""
    from realgap.droid import heldout
    from realgap.gap.reality import reality_spec

    spec = ModelSpec.from_dict(droid_params["model"])
    mode = comparison_mode(Reality(reality_spec("door"), seed=0).measure(demo_a, n_trials=1))
    twist = [s for s in dz.segments(mode.task, mode.command) if s.name == "twist"]

    def at(name):
        truth = Reality(heldout.hidden_spec(name)).hidden_values()
        return np.array([truth[n] for n in spec.free_names])

    lost = {name: dz.grasp_lost_at(mode, spec, at(name), twist, nthread=2)["twist"] for name in ("door", "door_1spring")}
    assert lost["door"] is None
    assert lost["door_1spring"] is not None and lost["door_1spring"] > mode.command.t[-1]
    # judged over a distribution: narrow ones about each door's values give the same verdicts, in
    # every draw; design refuses by the share of draws that lose the grasp
    narrow = {name: spec.with_distribution(at(name), np.diag((0.01 * spec.std()) ** 2)) for name in lost}
    risk = {name: dz.grasp_risk(mode, s, twist, nthread=2, n=4)["twist"] for name, s in narrow.items()}
    assert risk["door"]["share"] == 0.0 and risk["door"]["lost_at_s"] is None
    assert risk["door_1spring"]["share"] == 1.0 and risk["door_1spring"]["lost_at_s"] > mode.command.t[-1]


def test_close_segments_let_the_door_back_and_keep_the_grasp(demo_a, droid_params):
    """Known answer on development reality sample 3 (a closer spring): simulated at its hidden
    values, holding the door open (`pause`) lets the spring pull the knob out of the pads, while
    `close` lets the door back to where the demonstration found it and keeps the grasp."""
    from realgap.droid import heldout
    from realgap.gap.reality import reality_spec
    from realgap.sim.segments import CLOSE_S

    spec = ModelSpec.from_dict(droid_params["model"])
    mode = comparison_mode(Reality(reality_spec("door"), seed=0).measure(demo_a, n_trials=1))
    segs = [s for s in dz.segments(mode.task, mode.command) if s.name in ("pause", "close")]
    assert [s.name for s in segs] == ["pause", "close"]
    close = segs[1].command
    assert close.t[-1] == pytest.approx(CLOSE_S + 1.0, abs=2e-3)
    hidden = heldout.hidden_spec("sample3")  # every value fixed, the spring's rest angle too
    lost = dz.grasp_lost_at(mode, hidden, np.zeros(len(hidden.free_names)), segs, nthread=2)
    assert lost["pause"] is not None and lost["close"] is None
    # the door is back at its start: the hinge angle simulated at the nominal values returns near 0
    sim = dz.extended(mode, segs[1]).simulator(spec, nthread=1)
    try:
        angle = sim.simulate(spec.mean()[None])["door_angle"][0, -1, 0]
    finally:
        sim.close()
    assert abs(angle) < np.deg2rad(5.0)


def test_an_eased_squeeze_makes_the_stronger_pad_slip_too(demo_a, droid_params):
    """Known answer on the default door (hidden right pad 1.78 / 1.84 against the left's 0.47 / 1.38):
    at the hidden values the full-squeeze slide leaves the right pad stuck, so its record can bound
    that friction from below only; with the squeeze eased to a quarter both pads slide, and the
    grasp holds. The eased command returns to the demonstration's squeeze at the end."""
    from realgap.gap.reality import reality_spec

    spec = ModelSpec.from_dict(droid_params["model"])
    reality = Reality(reality_spec("door"), seed=0)
    mode = comparison_mode(reality.measure(demo_a, n_trials=1))
    truth = reality.hidden_values()
    x = np.array([truth[n] for n in spec.free_names])
    segs = {s.name: s for s in dz.segments(mode.task, mode.command) if s.name in ("close_slide", "close_slide_loose")}
    s, n = dz._noise(mode)
    right = {"finger_friction.sliding[right]", "finger_friction.torsional[right]"}
    stuck = {k: set(dz.bound_only(dz.extended(mode, seg), spec, x, s**2 / n, nthread=2)) for k, seg in segs.items()}
    assert stuck["close_slide"] == right and stuck["close_slide_loose"] == set()
    assert dz.grasp_lost_at(mode, spec, x, [segs["close_slide_loose"]], nthread=2)["close_slide_loose"] is None
    grip, closed = segs["close_slide_loose"].command.gripper_cmd, demo_a.gripper_cmd[-1]
    assert grip[0] == pytest.approx(closed) and grip[-1] == pytest.approx(closed) and grip.max() > closed


def test_diagnose_proposes_no_motion_that_loses_the_grasp(demo_a, droid_params):
    """On the 1-spring door the twist pulls the knob out of the pads (the test above): the blind
    spots' exposing motions leave it out and name it refused."""
    from realgap.droid import heldout

    spec = ModelSpec.from_dict(droid_params["model"])
    truth = Reality(heldout.hidden_spec("door_1spring")).hidden_values()
    at = np.array([truth[n] for n in spec.free_names])
    narrow = spec.with_distribution(at, np.diag((0.01 * spec.std()) ** 2))
    mode = comparison_mode(Reality(heldout.hidden_spec("door_1spring"), seed=0).measure(demo_a, n_trials=2))
    d = {"ranking": [], "explanation": "", "group": mode.fit}
    dz.annotate_diagnosis(d, narrow, mode, nthread=2)
    b = d["blind_spots"]
    proposed = {e["segment"] for x in b["effects"] + b["parameters"] for e in x["expose"]}
    assert "twist" in b["refused_segments"] and "twist" not in proposed
    assert proposed  # something safe is still proposed


def test_rank_credits_no_information_on_elements_a_candidate_can_only_bound():
    """Two candidates add the same information on element 0; one of them leaves it bounded from one
    side only (a contact that does not slip in it), so the other ranks first."""
    from realgap.gap.design import rank

    now = np.diag([1.0, 1.0])
    after = {"sticks": np.diag([100.0, 1.0]), "slips": np.diag([50.0, 1.0])}
    plain = rank(now, after, np.array([1.0, 1.0]), ["a", "b"], [0])
    assert plain[0]["segment"] == "sticks"
    aware = rank(now, after, np.array([1.0, 1.0]), ["a", "b"], [0], bound={"sticks": [0]})
    assert aware[0]["segment"] == "slips" and aware[1]["information_gain"] < 1e-9


def test_rehearsal_credits_the_record_whose_identification_recovers_its_truth(still, toy):
    """Known answer: rehearsed from the plain model, the swing's identification recovers both truths
    (converged, inside 2 sigma, sigma well below the prior's) and holding still recovers none (its
    sigma stays the prior's); `design(rehearse=)` stops at the swing, the first that recovers all."""
    from realgap.gap import rehearse as rh
    from realgap.gap.identify import IdentifyConfig

    m, spec, _ = still
    cfg = IdentifyConfig(max_iter=6, popsize=8, elite=3, nthread=2)
    names = spec.free_names
    X, drawn = rh.truths(spec, spec, m, names, cfg, n=2)
    assert X.shape == (2, len(names)) and not np.allclose(X[0], X[1])  # drawn where the data are blind
    s, N = dz._noise(comparison_mode(m))
    got = {seg: rh.rehearse(spec, spec, dz.command_with(m, seg), X, names, {"tau": s}, N, cfg)
           for seg in ("swing", "still")}
    assert got["swing"]["recovered"] == 2, [r["why"] for r in got["swing"]["rehearsals"]]
    assert got["still"]["recovered"] == 0 and got["still"]["score"] == 0.0 < got["swing"]["score"] == 1.0
    assert all("prior's" in r["why"] for r in got["still"]["rehearsals"])
    d = dz.design(spec, m, nthread=2, rehearse=2, prior=spec, cfg=cfg, draws=2)
    assert d["proposals"][0]["segment"] == "swing" and d["proposals"][0]["rehearsal"]["share"] == 1.0
    assert "rehearsal" not in d["proposals"][1]  # stopped at the first that recovers every truth


def test_rehearsal_puts_a_candidate_that_recovered_nothing_last():
    from realgap.gap.rehearse import reorder

    props = [{"segment": "a", "rehearsal": {"score": 0.0}}, {"segment": "b", "rehearsal": {"score": 0.5}},
             {"segment": "c"}, {"segment": "d", "rehearsal": {"score": 1.0}}, {"segment": "e", "rehearsal": {"score": 0.5}}]
    assert [p["segment"] for p in reorder(props)] == ["d", "b", "e", "c", "a"]
    # a tie on the score goes to the record whose contacts slip under more of the plausible truths
    props[4]["slip_coverage"] = {"share": 0.9}
    props[1]["slip_coverage"] = {"share": 0.4}
    assert [p["segment"] for p in reorder(props)] == ["d", "e", "b", "c", "a"]


def test_rehearsal_truths_keep_the_grasp_the_recording_kept(demo_a, droid_params):
    """The recorded demonstration held the knob, so a rehearsal truth under which it would have
    slipped out is dropped: with a prior that puts the finger frictions low (0.1 +- 0.05, widened
    3x) some draws lose the grasp, and none of those is kept; the identified elements stay at
    Phi*'s mean."""
    from realgap.gap import rehearse as rh
    from realgap.gap.cost import LOST_DISTANCE, grasp_phase, lost_mask
    from realgap.gap.identify import IdentifyConfig
    from realgap.gap.reality import reality_spec

    spec = ModelSpec.from_dict(droid_params["model"])
    m = Reality(reality_spec("door"), seed=0).measure(demo_a, n_trials=1)
    fr = [n for n in spec.free_names if n.startswith("finger_friction")]
    idx = [spec.free_names.index(n) for n in fr]
    mean, sd = spec.mean(), spec.std()
    mean[idx], sd[idx] = 0.1, 0.05
    low = spec.with_distribution(mean, np.diag(sd**2))
    X, drawn = rh.truths(low, spec, m, fr, IdentifyConfig(nthread=2), n=rh.POOL)
    assert 0 < drawn["grasp_kept"] < rh.POOL and len(X) == drawn["grasp_kept"]
    others = [k for k, n in enumerate(spec.free_names) if n not in fr]
    assert np.allclose(X[:, others], spec.mean()[others])
    mode = comparison_mode(m)
    sim = mode.simulator(spec, nthread=2)
    try:
        offset = sim.simulate(X)["knob_offset"]
    finally:
        sim.close()
    assert not lost_mask(offset, grasp_phase(mode.command.gripper_cmd), LOST_DISTANCE).any()
