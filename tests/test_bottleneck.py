"""The bottleneck pipeline: GP estimator, Eq. 4.4, the impedance controller, files, end to end."""

from __future__ import annotations

import copy
import dataclasses
import json

import numpy as np
import pytest
import yaml

from realgap.bottleneck import data, episodes as ep
from realgap.bottleneck import estimators as es
from realgap.bottleneck.sim import Motion, Scene
from realgap.measurements import MeasurementError
from realgap.params import declared_params, view
from realgap.tracking import project_root

ROOT = project_root()


@pytest.fixture(scope="module")
def params():
    return yaml.safe_load((ROOT / "params.yaml").read_text())


@pytest.fixture(scope="module")
def peg_cfg(params):
    return ep.TaskConfig.from_params({k: v for k, v in params["bottleneck"]["tasks"]["peg"].items() if k != "reality"})


def test_gp_recovers_a_known_function_with_calibrated_variance():
    rng = np.random.default_rng(0)
    f = lambda x: np.c_[np.sin(3 * x[:, 0]), np.cos(2 * x[:, 1]), x[:, 0] * x[:, 1]]  # noqa: E731
    x, xt = rng.uniform(-1, 1, (200, 2)), rng.uniform(-1, 1, (400, 2))
    noise = np.array([0.05, 0.1, 0.02])
    y = f(x) + rng.normal(size=(200, 3)) * noise
    yt = f(xt) + rng.normal(size=(400, 3)) * noise
    gp = es.GPEstimator(steps=1)
    with es.one_thread():  # as the stages run it (torch's default pool oversubscribes 2 shared cores)
        curve = gp.fit(x, y, iters=100, lr=0.1, subset=200)
        mu, sd = gp.predict(xt)
    assert curve[-1] < curve[0]
    rmse = np.sqrt(((mu - f(xt)) ** 2).mean(0))
    assert (rmse < 2 * noise + 0.02).all(), rmse
    inside = (np.abs(mu - yt) < 2 * sd).mean()
    assert 0.9 <= inside <= 0.99, inside


@pytest.fixture(scope="module")
def hetero_gp():
    """A toy GP with input-dependent noise: labels 10x noisier for x > 0; and the constant-noise
    GP's sigma at x = -0.5, 0.5 before the noise model was fitted."""
    rng = np.random.default_rng(2)
    x = rng.uniform(-1, 1, (300, 1))
    noise = np.where(x > 0, 0.1, 0.01)
    y = np.c_[np.sin(2 * x[:, 0])] + rng.normal(size=(300, 1)) * noise
    gp = es.GPEstimator(steps=1)
    with es.one_thread():
        gp.fit(x, y, iters=60, lr=0.1, subset=300)
        _, flat = gp.predict(np.array([[-0.5], [0.5]]))
        gp.fit_noise(iters=60, lr=0.1, subset=300)
    return gp, x, flat


def test_noise_model_tells_a_noisy_region_from_a_quiet_one(hetero_gp):
    """Input-dependent noise (fit_noise): labels 10x noisier for x > 0 get a predictive sigma
    that follows, where the constant-noise GP gives both halves one sigma."""
    gp, _, flat = hetero_gp
    with es.one_thread():
        _, sd = gp.predict(np.array([[-0.5], [0.5]]))
    assert flat[1, 0] / flat[0, 0] < 1.5, flat  # one constant noise
    assert 0.05 < sd[1, 0] < 0.2 and 0.005 < sd[0, 0] < 0.03, sd


def test_active_probing_picks_the_candidate_the_gp_is_least_sure_of(hetero_gp):
    """The toy GP's variance map over its training inputs (as positions relative to the
    bottleneck): among candidates in the quiet and the noisy half, "max_variance" picks the
    noisy one, "min_variance" a quiet one. In the second episode the bottleneck is believed at
    x = 1, so the candidate at 0.5 (noisy in the first) lies in the quiet half and is not picked."""
    from realgap.bottleneck import probing

    gp, x, _ = hetero_gp
    with es.one_thread():
        _, sd = gp.predict(x)
    vmap = probing.VarianceMap(np.c_[x, np.zeros_like(x)], sd[:, 0] ** 2)
    cand = np.array([[[-0.5, 0.0], [0.5, 0.0], [-0.4, 0.0]], [[0.5, 0.0], [1.4, 0.0], [0.4, 0.0]]])  # (B, C, 2)
    mean, std = np.array([[0.0, 0.0], [1.0, 0.0]]), np.full((2, 2), 0.02)
    rng = np.random.default_rng(0)
    assert probing.choose(vmap, cand, mean, std, "max_variance", 8, rng).tolist() == [1, 1]
    assert set(probing.choose(vmap, cand, mean, std, "min_variance", 8, rng).tolist()) <= {0, 2}
    with pytest.raises(ValueError, match="rule"):
        probing.ProbeConfig.from_params({"rule": "largest"})


def test_force_direction_feature_is_the_lateral_force_unit_vector():
    obs = {"pose": np.zeros((1, 2, 3)), "rot": np.zeros((1, 2, 3)),
           "wrench": np.array([[[3.0, 4.0, 9.0, 0, 0, 0], [0.0, -2.0, 1.0, 0, 0, 0]]])}
    f = es.step_features(obs, ("wrench", "force_dir"))
    np.testing.assert_allclose(f[0, :, 6:], [[0.6, 0.8], [0.0, -1.0]])
    with pytest.raises(ValueError, match="unknown"):
        es.step_features(obs, ("pose", "torque"))


def test_eq_4_4_against_a_hand_computed_case():
    mean = np.array([[[1.0, 2.0, 3.0], [3.0, 4.0, 5.0]]])
    std = np.array([[[0.5, 0.5, 0.5], [0.0, 0.5, 1.0]]])
    # x: weights 0.5, 1.0 -> (0.5 + 3) / 1.5; y: equal weights -> 3; z: weights 0.5, 0 -> 3
    np.testing.assert_allclose(es.eq_4_4(mean, std), [[7 / 3, 3.0, 3.0]])
    agg, sd = es.inverse_variance(mean[:, :, 1:], std[:, :, 1:])  # y, z: 1/0.25 each; 1/0.25 and 1/1
    np.testing.assert_allclose(agg, [[3.0, (3 * 4 + 5 * 1) / 5]])
    np.testing.assert_allclose(sd, [[np.sqrt(1 / 8), np.sqrt(1 / 5)]])
    run_mu, run_sd = es.running_inverse_variance(mean[:, :, 1:], std[:, :, 1:])
    np.testing.assert_allclose(run_mu[:, -1], agg)
    np.testing.assert_allclose(run_mu[:, 0], mean[:, 0, 1:])


def test_aggregate_std_accounts_for_correlated_steps():
    std = np.full((1, 100, 1), 0.004)
    mean = np.zeros_like(std)
    _, indep = es.running_inverse_variance(mean, std, 0.0)
    _, shared = es.running_inverse_variance(mean, std, 1.0)
    _, half = es.running_inverse_variance(mean, std, 0.5)
    np.testing.assert_allclose(indep[0, -1], 0.004 / 10)  # sigma / sqrt(N)
    np.testing.assert_allclose(shared[0, :, 0], 0.004)  # a shared error does not average out
    # equicorrelated: Var = sigma^2 (1 + (N - 1) rho) / N; worth N / (1 + (N - 1) rho) independent steps
    np.testing.assert_allclose(half[0, -1], 0.004 * np.sqrt((1 + 99 * 0.5) / 100))
    np.testing.assert_allclose(es.effective_steps(std, 0.5), 100 / (1 + 99 * 0.5))


def test_gp_episode_correlation_finds_errors_shared_within_episodes():
    """Residuals shared by all steps of an episode (its own start) give a high within-episode
    correlation; independent noise gives one near zero."""
    rng = np.random.default_rng(1)
    n_ep, length = 20, 10
    x = rng.uniform(-1, 1, (n_ep * length, 2))
    f = np.c_[np.sin(2 * x[:, 0]), x[:, 1], 0.5 * x[:, 0]]
    shared = np.repeat(rng.normal(size=(n_ep, 3)) * 0.3, length, 0)
    rhos = []
    for y in (f + shared + rng.normal(size=f.shape) * 0.05, f + rng.normal(size=f.shape) * 0.3):
        gp = es.GPEstimator(steps=1)
        with es.one_thread():
            gp.fit(x, y, iters=60, lr=0.1, subset=len(x))
            rhos.append(gp.episode_correlation(length))
    assert (rhos[0] > 0.5).all() and (rhos[1] < 0.2).all(), rhos


def test_history_stacks_the_last_steps_oldest_first():
    x = np.arange(2 * 4 * 1, dtype=float).reshape(2, 4, 1)
    h = es.history(x, 2)
    assert h.shape == (2, 3, 2)
    np.testing.assert_array_equal(h[0], [[0, 1], [1, 2], [2, 3]])
    with pytest.raises(ValueError, match="at least 3"):
        es.history(x[:, :2], 3)


def test_impedance_keeps_contact_force_bounded_at_the_set_stiffness(peg_cfg):
    """The peg pressed onto the flat plate (away from the hole) 1 cm below the surface: once the
    contact's impact has decayed, the wrist force stays near K * 1 cm at each set stiffness
    (compliant, not a hard collision), and the peg rests on the surface instead of pushing through."""
    obj = np.array([[0.46, 0.04, 0.30]])  # hole 4 cm away: the whole Ø 29 mm peg face is on the plate
    above = np.array([[0.46, 0.0, 0.31]])
    for k in (500.0, 1500.0):
        scene = Scene("peg")
        for axis in ("x", "y", "z"):  # the same critically damped law at another stiffness
            a = scene.model.actuator(f"imp_{axis}")
            scale = k / a.gainprm[0]
            a.gainprm[0], a.biasprm[1], a.biasprm[2] = k, -k, a.biasprm[2] * np.sqrt(scale)
        batch = ep.begin(scene, Motion(), peg_cfg, obj, above)
        sens = ep.go(scene, Motion(), batch, np.array([[[0.46, 0.0, 0.29, 0.0]] * 8]))
        fz = (scene.wrench(sens) - batch.tare[:, None])[0, :, 2]
        # the plate carries K * 1 cm and the peg's own weight (the arm's gravity compensation
        # covers the arm and hand; the tare was taken with the impedance holding the peg)
        expected = k * 0.01 + scene.model.body("peg").mass[0] * 9.81
        # the impact peak: the arm's momentum stopped by the contact's own spring-damper (MuJoCo's
        # default 20 ms time constant); it has decayed 120 ms later
        impact = int(np.argmax(fz))
        assert fz[impact] < 120.0, fz[impact]
        after = fz[impact + 60:]
        assert abs(fz[-40:].mean() - expected) < 0.1 * expected, (fz[-40:].mean(), expected)
        assert after.max() < 1.3 * expected, (after.max(), expected)
        assert abs(scene.tcp(sens)[0, -1, 2] - 0.30) < 0.001


def test_a_sliding_peg_drops_into_the_hole_and_stays(peg_cfg):
    """The slide wiggle: touched down 8 mm beside the hole, the peg slides towards a point 8 mm
    past it, drops in on the way and stays in while the target moves on (held against the wall).
    A touch straight above the hole falls in: unstopped, it is redone `touch_retry` off, on the plate."""
    assert peg_cfg.wiggle_mode == "slide" and peg_cfg.touch_retry > peg_cfg.clearance
    scene, motion = Scene("peg"), Motion()
    obj = np.array([[0.46, 0.0, 0.30]] * 2)
    starts = obj + [[-0.008, 0.0, 0.005], [0.0, 0.0, 0.005]]
    no_retry = ep.begin(scene, motion, dataclasses.replace(peg_cfg, touch_retry=0.0), obj[1:], starts[1:])
    assert no_retry.surface[0] < 0.30 - 0.005  # the touch measured the hole's depth, not the surface
    batch = ep.begin(scene, motion, peg_cfg, obj, starts)
    np.testing.assert_allclose(batch.surface, 0.30, atol=0.0005)  # both touches found the plate's surface
    batch = batch.take([0])
    obs = ep.explore(scene, motion, peg_cfg, batch, np.array([[[0.016, 0.0], [0.024, 0.0]]]))
    depth = obs["pose"][0, :, 2] + batch.start[0, 2] - 0.30
    assert (depth < -0.002).all(), depth  # in the hole after the first slide, and after the second
    xy = obs["pose"][0, :, :2] + batch.start[0, :2] - obj[0, :2]
    assert (np.linalg.norm(xy, axis=1) < 0.0025).all(), xy  # within the 2 mm clearance of the axis


def _explore_file(tmp_path, task="peg", label=True, **changes):
    obs = {"pose": np.zeros((2, 5, 3)), "rot": np.zeros((2, 5, 3)), "wrench": np.ones((2, 5, 6))}
    lab = np.array([[0.001, 0.002, -0.01], [0.0, -0.003, -0.012]])
    df = data.to_frame(task, obs, 0.5, lab if label else None)
    for col, (row, value) in changes.items():
        df.loc[row, col] = value
    from realgap.measurements import Measurements, write_measurements

    path = tmp_path / "explore.csv"
    write_measurements(Measurements(df, task=task, source="test", sample_rate=2.0), path) if not changes else \
        df.to_csv(path, index=False)
    return path


def test_exploration_file_round_trip_and_bad_files_refused(tmp_path):
    obs, label, _ = data.read(_explore_file(tmp_path), "peg", need_label=True)
    assert obs["wrench"].shape == (2, 5, 6)
    np.testing.assert_allclose(label[1], [0.0, -0.003, -0.012])
    with pytest.raises(MeasurementError, match=r"column 'b_x'.*no bottleneck label"):
        data.read(_explore_file(tmp_path, label=False), "peg", need_label=True)
    with pytest.raises(MeasurementError, match=r"explore.csv: column 'ft_fz': 1 NaN"):
        data.read(_explore_file(tmp_path, ft_fz=(3, np.nan)), "peg", need_label=False)
    with pytest.raises(MeasurementError, match=r"bottleneck label changes within an episode"):
        data.read(_explore_file(tmp_path, b_x=(2, 0.5)), "peg", need_label=True)


def _tiny(params: dict) -> dict:
    p = copy.deepcopy(params)
    b = p["bottleneck"]
    b["explore"] = {"steps": 40, "per_episode": 20}
    b["train"]["gp"].update(iters=5, subset=60)
    b["train"]["mlp"].update(epochs=20, holdout_episodes=1, grid={"hidden": [8, 16], "lr": [1e-2]})
    b["ppo"] = {"episode_steps": 3, "hyper": {"total_timesteps": 12, "n_envs": 1, "n_steps": 6, "batch_size": 6,
                                               "n_epochs": 1}}
    b["execute"].update(trials=1, repetitions=3, steps=6, adaptive_min_steps=3, reality={"tests": 2, "steps": 4})
    return p


@pytest.mark.slow
def test_tiny_end_to_end(tmp_path, params):
    from realgap.bottleneck import pipeline, report

    p = _tiny(params)

    def v(stage):
        return view(p, declared_params(stage, ROOT / "dvc.yaml"), stage)["bottleneck"]

    d = {k: tmp_path / k for k in ("demo", "explore", "est", "ppo", "execute", "reports")}
    for path in d.values():
        path.mkdir()
    demo = pipeline.stage_demo(v("bottleneck-demo"), d["demo"])
    assert all(x["success"] for x in demo.values())  # the demonstration itself succeeds
    pipeline.stage_explore(v("bottleneck-explore"), d["explore"])
    train = pipeline.stage_train(v("bottleneck-train"), d["explore"], d["est"], d["reports"])
    assert all(t["mlp_mse_last"] < t["mlp_mse_first"] for t in train.values())
    assert all(len(t["mlp_grid"]) == 2 and t["mlp_chosen"]["hidden"] in (8, 16) for t in train.values())
    assert all(0 <= r <= 1 for t in train.values() for r in t["gp"]["episode_correlation"])
    pipeline.stage_ppo(v("bottleneck-ppo"), d["ppo"], d["reports"])
    pipeline.stage_execute(v("bottleneck-execute"), d["demo"], d["est"], d["ppo"], d["execute"], explore_dir=d["explore"])
    m = report.stage_evaluate(v("bottleneck-evaluate"), d["execute"], d["reports"])
    saved = json.loads((d["reports"] / "metrics.json").read_text())
    assert saved == json.loads(json.dumps(m))
    assert set(saved) == {"peg", "door", "reality", "adaptive", "calibration", "active"}  # the issue's + active probing
    assert set(saved["active"]["peg"]) == {"random", "active"}
    assert 3 <= saved["active"]["door"]["active"]["adaptive_steps_mean"] <= 6  # between the minimum and all steps
    assert set(saved["peg"]) == set(report.METHODS)
    assert set(saved["door"]["HD+GP"]) == {"success", "distance_mean", "angle_mean"}
    assert (d["reports"] / "table4_1.md").read_text().count("\n") == len(report.METHODS + report.EXTRA) + 3
    assert (d["reports"] / "figures" / "fig4_4_estimate.png").stat().st_size > 0
