"""The gap loop, robust and honest (issue 17): a stiff spring found from either route, drift
reported, residuals described in [0, 1], and the small things a user hits."""

import numpy as np
import pytest
from typer.testing import CliRunner

from realgap.cli import app
from realgap.gap.describe import patterns
from realgap.gap.drift import drifted
from realgap.gap.reality import Reality, reality_spec
from realgap.gap.report import shares
from realgap.measurements import MeasurementError, write_measurements
from realgap.sim.modes import comparison_mode
from realgap.spec import add_effect, plain_spec, with_values

runner = CliRunner()


def _measure(demo, effects=(), trials=5, seed=1):
    return Reality(with_values(reality_spec("plain"), list(effects)), seed=seed).measure(demo, n_trials=trials)


@pytest.mark.slow
def test_stiff_spring_leads_from_the_plain_and_from_the_identified_spec(demo_a):
    """hinge_spring.stiffness=2.0: the plain spec's identification absorbs it into hinge damping;
    diagnose from either spec ranks the spring first on refitted numbers and closes the gap."""
    from realgap.gap.leastsq import map_fit
    from realgap.gap.sensitivity import noise_floor
    from realgap.gap.diagnose import diagnose
    from realgap.sim.replay import Command, Replayer

    m = _measure(demo_a, ["hinge_spring.stiffness=2.0"], seed=4)
    plain = plain_spec("door")
    rep = Replayer(plain, Command.from_measurements(m))
    x, cov, _ = map_fit(rep, m.array("tau").mean(axis=0), noise_floor(m.array("tau")), iters=6)
    rep.close()
    # as `identify --out` writes it: the absorbed values with narrow sigmas
    identified = plain.with_distribution(x, np.diag((0.05 * plain.std()) ** 2))
    for spec in (plain, identified):
        d = diagnose(spec, m)
        top = d["ranking"][0]
        assert top["effect"] == "hinge_spring", [(e["effect"], e["rmse_after"]) for e in d["ranking"][:4]]
        assert top["method"] == "refit" and top["rmse_after"] <= 1.3 * d["noise_floor"]
        assert d["verdict"] == "explained" and f"{top['rmse_after']:.4f}" in d["explanation"]
        assert 1.5 <= top["fitted"]["hinge_spring.stiffness"] <= 2.5


def test_drift_names_published_values_moved_far_and_ignores_an_effects_size():
    spec = add_effect(add_effect(plain_spec("door"), "link_mass"), "payload")
    el = {e.name: e for e in spec.free}
    names = ["link_mass.mass[link1]", "link_mass.mass[link7]", "payload.mass", "hinge_damping.damping"]
    x = np.array([3.60, 0.76, 2.0, 0.0])  # link 1 moved 7 spreads, link 7 not; hinge damping at 0
    d = {e["element"]: e for e in drifted(spec, [el[n] for n in names], x)}
    assert set(d) == {"link_mass.mass[link1]", "hinge_damping.damping"}
    assert d["link_mass.mass[link1]"]["z"] < -3 and "below" in d["link_mass.mass[link1]"]["text"]
    assert d["hinge_damping.damping"]["bound"] == "lower"


def test_residual_patterns_are_fractions_and_name_the_right_shape():
    t = np.linspace(0, 5, 2001)
    q = np.column_stack([0.5 * np.sin(2 * np.pi * 0.4 * t), 0.3 * np.cos(2 * np.pi * 0.7 * t)])
    dq = np.gradient(q, t, axis=0)
    model = np.column_stack([np.sin(t), np.cos(t)]) * 5
    rng = np.random.default_rng(0)
    noise = 0.01 * rng.standard_normal(q.shape)
    for resid, name in ((0.3 + noise, "constant offset"), (0.2 * np.sign(dq) + noise, "sign of velocity"),
                        (0.1 * np.sin(40 * q) + noise, "periodic in position")):
        m = patterns(resid, t, model, q, dq)
        assert all(0.0 <= v <= 1.0 for v in m.values()), m
        assert max(m, key=m.get) == name, m
        assert m[name] > 0.8
    # a constant is not "proportional to velocity"
    assert patterns(0.3 + noise, t, model, q, dq)["velocity"] < 0.2


def test_ranking_chart_shows_each_effects_own_share_and_ties():
    ranking = [{"effect": "payload", "predicted_reduction": 0.99, "ties": ["link_mass"]},
               {"effect": "link_mass", "predicted_reduction": 0.99, "ties": ["payload"]},
               {"effect": "current_parameters", "predicted_reduction": 0.40, "ties": []},
               {"effect": "sensor_bias", "predicted_reduction": 0.45, "ties": []}]
    s = {n: (v, tie) for n, v, tie in shares(ranking)}
    assert s["re-identification"] == (0.40, False)
    assert s["payload"][0] == pytest.approx(0.59) and s["payload"][1] and s["link_mass"][1]
    assert s["sensor_bias"] == (pytest.approx(0.05), False)


def test_joint_positions_in_degrees_are_refused_with_file_and_column(demo_a):
    m = _measure(demo_a, trials=2)
    m.data["q4"] = np.rad2deg(m.data["q4"])
    with pytest.raises(MeasurementError) as exc:
        comparison_mode(m, where="deg.parquet")
    msg = str(exc.value)
    assert "deg.parquet" in msg and "column 'q4'" in msg and "joint limits" in msg and "degrees" in msg


def test_compare_prints_the_noise_floor_and_report_takes_one_trial(demo_a, tmp_path):
    two, one = tmp_path / "two.parquet", tmp_path / "one.parquet"
    write_measurements(_measure(demo_a, trials=2), two)
    write_measurements(_measure(demo_a, trials=1), one)
    r = runner.invoke(app, ["compare", "--data", str(two)])
    assert r.exit_code == 0, r.output
    assert "noise floor 0.0" in r.output
    # one trial: the floor comes from the signal itself, and compare says which estimator it used
    r = runner.invoke(app, ["compare", "--data", str(one)])
    assert r.exit_code == 0 and "(no repeated trials)" in r.output, r.output
    out = tmp_path / "r.html"
    r = runner.invoke(app, ["report", "--data", str(one), "--out", str(out)])
    assert r.exit_code == 0, r.output
    page = out.read_text()
    assert "id='verdict'" in page and "id='overlay'" in page


@pytest.mark.slow
def test_backlash_seen_only_in_joint_positions_is_diagnosed_from_them(demo_a):
    """Encoder backlash 0.02 rad leaves the torques untouched; compare shows the joint positions far
    above their own noise floor, and diagnose names backlash from them."""
    from realgap.gap.compare import compare
    from realgap.gap.diagnose import diagnose

    m = _measure(demo_a, ["backlash=0.02"], trials=5, seed=6)
    c = compare(plain_spec("door"), m)
    assert c["groups"]["q"]["ratio"] > 10 and "q" in c["groups_above_floor"]
    assert c["groups"]["dq"]["ratio"] < 1.3  # the velocity channel carries no play here
    d = diagnose(plain_spec("door"), m)
    assert d["group"] == "q" and d["ranking"][0]["effect"] == "backlash", [e["effect"] for e in d["ranking"][:3]]
    assert d["verdict"] == "explained" and "from q" in d["explanation"]
    assert d["ranking"][0]["rmse_after"] <= 1.3 * d["noise_floor"]
    assert d["fitted_group_diagnosis"]["verdict"] in ("explained", "noise")  # the torques needed no effect
    plays = [v for k, v in d["ranking"][0]["fitted"].items() if k.startswith("backlash.play")]
    assert len(plays) == 7 and 0.015 <= float(np.median(plays)) <= 0.025, plays


@pytest.mark.slow
def test_the_loops_refit_fits_backlash_to_the_joint_positions_that_see_it(demo_a):
    """Backlash added to the spec: the torques do not see its play, so their MAP fit leaves it at the
    prior's 0 (the joint positions then stay far above their floor); `refit` fits it to the joint
    positions, the rest held, from the prior alone."""
    from realgap.gap.compare import compare
    from realgap.gap.loop import refit

    m = _measure(demo_a, ["backlash=0.02"], trials=5, seed=6)
    spec = refit(add_effect(plain_spec("door"), "backlash"), m)
    c = compare(spec, m)
    assert c["groups"]["q"]["ratio"] <= 1.3 and c["groups"]["tau"]["ratio"] <= 1.3, c["groups"]
    plays = [v for n, v in zip(spec.free_names, spec.mean()) if n.startswith("backlash.play")]
    assert len(plays) == 7 and all(0.015 <= p <= 0.025 for p in plays), plays


@pytest.mark.slow
def test_the_loops_refit_works_on_one_long_trial(demo_a):
    """A real robot's log is one trial: no spread between repeats to take a noise floor from. The
    loop's refit judges it as compare does (the signal's own high-pass part) and fits a spring and
    the play of backlash (before: a NaN floor, and the spec refused its NaN means)."""
    from realgap.gap.compare import compare
    from realgap.gap.loop import refit

    m = _measure(demo_a, ["hinge_spring.stiffness=1.0", "backlash=0.02"], trials=1, seed=5)
    spec = refit(add_effect(add_effect(plain_spec("door"), "hinge_spring"), "backlash"), m)
    c = compare(spec, m)
    assert c["groups"]["q"]["ratio"] <= 1.3 and c["groups"]["tau"]["ratio"] <= 1.3, c["groups"]
    fitted = dict(zip(spec.free_names, spec.mean()))
    assert 0.8 <= fitted["hinge_spring.stiffness"] <= 1.2, fitted


def test_the_swap_pass_keeps_a_contained_effect_that_fits_as_well_whatever_the_drift(monkeypatch):
    """joint_stribeck was added; without it the diagnosis leads with joint_friction, which it contains,
    and which fits as well but with more drifted values: the smaller model replaces it. An
    alternative it does not contain (joint_armature), in the same numbers, does not."""
    from types import SimpleNamespace

    import realgap.gap.loop as loop

    def run(alternative):
        monkeypatch.setattr(loop, "comparison_mode", lambda m: SimpleNamespace(fit="tau"))
        monkeypatch.setattr(loop, "_floor", lambda mode, group: 0.05)
        monkeypatch.setattr(loop, "refit", lambda spec, m, start=None: spec)
        monkeypatch.setattr(loop, "_rmse", lambda spec, m: 0.0502)
        # the larger model bends fewer values: its extra freedom absorbs what the smaller shows
        monkeypatch.setattr(loop, "_drift", lambda spec: [{"element": "door_mass.mass"}] * (
            1 if "joint_stribeck" in spec.effects else 2))
        monkeypatch.setattr(loop, "diagnose", lambda spec, m: {
            "ranking": [{"effect": alternative, "rmse_after": 0.0502, "ties": []}], "verdict": "explained",
            "rmse": 0.06, "noise_floor": 0.05, "drift": [], "explanation": ""})
        base = add_effect(plain_spec("door"), "joint_stribeck")
        return loop._swap_pass(loop.LoopResult(base, ["joint_stribeck"]), base, None, lambda s: None)

    res = run("joint_friction")
    assert res.added == ["joint_friction"] and "joint_stribeck" not in res.spec.effects, res.steps[-1].note
    assert "contained in joint_stribeck" in res.steps[-1].note
    res = run("joint_armature")
    assert res.added == ["joint_stribeck"] and "joint_armature" not in res.spec.effects, res.steps[-1].note


@pytest.mark.slow
def test_a_slipping_pad_beside_a_spring_is_found_by_holding_the_pads_apart():
    """One finger pad grips (0.95) while the other slips (0.05) and a 2 N·m/rad spring closes the door.
    With the spring identified, the door's masses sink to their bounds; finger friction held with its
    pads together refits to nominal and ranks behind a joint-armature twin. Holding each pad up, level
    or down finds the slip: finger friction first, closed to the floor."""
    from realgap.gap.diagnose import diagnose
    from realgap.gap.loop import refit
    from realgap.sim.demo import DemoConfig, make_demo

    demo = make_demo(DemoConfig(approach=0.6, pull=1.8))
    pads = ["finger_friction.sliding=0.95,0.05", "finger_friction.torsional=0.95,0.05"]
    m = _measure(demo, pads + ["hinge_spring.stiffness=2.0"], trials=3, seed=3)
    spec = refit(add_effect(plain_spec("door"), "hinge_spring"), m)
    d = diagnose(spec, m)
    top = d["ranking"][0]
    assert top["effect"] == "finger_friction", [(e["effect"], e["rmse_after"]) for e in d["ranking"][:3]]
    assert top["rmse_after"] <= 1.3 * d["noise_floor"]
    sliding = sorted(v for k, v in top["fitted"].items() if "sliding" in k)
    assert sliding[0] < 0.2 and sliding[1] > 0.7, top["fitted"]  # one pad slips, the other grips


class _Valley:
    """A toy simulator: a curved, flat valley (a Rosenbrock residual) as the 'torques' of two elements."""

    class spec:  # noqa: N801  the screen asks a simulator's spec for its sensor effects
        @staticmethod
        def sensor_effects():
            return []

    def simulate(self, X):
        X = np.atleast_2d(X)
        return {"tau": np.stack([10.0 * (X[:, 1] - X[:, 0] ** 2), 1.0 - X[:, 0]], axis=1)[:, None, :]}


def test_fresh_jacobians_follow_a_curved_valley_broyden_updates_do_not_reach():
    """The screen's restart with a fresh Jacobian per iteration (`fresh`) goes further along a curved
    valley than the same iterations with Broyden updates of the start's Jacobian."""
    from realgap.gap.screen import Fit, Screen, jacobian_columns

    sim, x0 = _Valley(), np.array([-1.2, 1.0])
    lo, hi, step = np.full(2, -5.0), np.full(2, 5.0), np.full(2, 1e-3)
    scr = Screen(sim, "tau", np.zeros((1, 2)), 0.1, x0, np.full(2, 1e3), lo, hi, step)
    J0 = jacobian_columns(sim, x0, [0, 1], step, "tau", lo, hi)
    ends = {}
    for fresh in (False, True):
        f = Fit("valley", np.ones(2, bool), [x0.copy()])
        scr.run([f], J0, iters=8, lambdas=(0.3, 3.0), fresh=fresh)
        ends[fresh] = f.cost
    assert ends[True] < 0.75 * ends[False]  # 112 against 196 (deterministic toy)
    assert ends[True] < scr.cost(sim.simulate(x0[None])["tau"].reshape(-1), x0, np.ones(2, bool))


class _Ramp(_Valley):
    """A toy simulator: a ramp of slope x[0] over 20 samples."""

    def simulate(self, X):
        X = np.atleast_2d(X)
        return {"tau": (X[:, :1] * np.linspace(0.0, 1.0, 20)[None])[:, :, None]}


def test_the_screens_opening_fits_the_first_part_of_the_record_only():
    """`Screen.opening(0.5)` fits the record's first half: a tail the model cannot follow (an event
    after the opening) does not bias the slope, which the whole record's fit does."""
    from realgap.gap.screen import Fit, Screen, jacobian_columns

    sim, x0 = _Ramp(), np.array([0.0])
    y = sim.simulate(np.array([[2.0]]))["tau"][0]
    y[10:] += 5.0  # the tail jumps: no slope fits it
    lo, hi, step = np.full(1, -10.0), np.full(1, 10.0), np.full(1, 1e-3)
    scr = Screen(sim, "tau", y, 0.1, x0, np.full(1, 1e3), lo, hi, step)
    J0 = jacobian_columns(sim, x0, [0], step, "tau", lo, hi)
    ends = {}
    for name, s in (("opening", scr.opening(0.5)), ("whole", scr)):
        f = Fit(name, np.ones(1, bool), [x0.copy()])
        s.run([f], J0, iters=5, lambdas=(0.3, 3.0))
        ends[name] = float(f.x[0])
    assert abs(ends["opening"] - 2.0) < 1e-3
    assert ends["whole"] > 4.0  # pulled up by the tail


class _LateRamp(_Valley):
    """A toy door: a ramp of slope x[0] that starts halfway through 40 samples and drops to 0 where it
    passes 1.4 (the grasp slipping: the drop's timing moves with the slope)."""

    def simulate(self, X):
        X = np.atleast_2d(X)
        t = np.linspace(0.0, 1.0, 40)[None]
        ramp = X[:, :1] * np.maximum(0.0, t - 0.5)
        return {"tau": np.where(ramp < 1.4, ramp, 0.0)[:, :, None]}


def test_a_growing_horizon_reaches_an_effect_seen_only_between_the_half_and_an_event():
    """`Screen.grow`: fitted on the first half the slope is unseen; on the whole record the drop
    makes the cost non-convex; the openings 0.5 then 0.75 see the ramp before the drop and land on it."""
    from realgap.gap.screen import Fit, Screen, jacobian_columns

    sim, x0 = _LateRamp(), np.array([0.5])
    y = sim.simulate(np.array([[4.0]]))["tau"][0]  # the drop at t = 0.85
    lo, hi, step = np.full(1, 0.0), np.full(1, 10.0), np.full(1, 1e-3)
    scr = Screen(sim, "tau", y, 0.01, x0, np.full(1, 1e3), lo, hi, step)
    J0 = jacobian_columns(sim, x0, [0], step, "tau", lo, hi)
    ends = {}
    for horizons in ((0.5,), (0.5, 0.75)):
        f, = scr.grow([Fit("ramp", np.ones(1, bool), [x0.copy()])], J0, horizons)
        whole = Fit("ramp", np.ones(1, bool), [f.x], J=jacobian_columns(sim, f.x, [0], step, "tau", lo, hi))
        scr.run([whole], J0, iters=5, lambdas=(0.3, 3.0), fresh=True)
        ends[horizons] = float(whole.x[0])
    assert abs(ends[(0.5, 0.75)] - 4.0) < 1e-2
    assert abs(ends[(0.5,)] - 4.0) > 0.5
