"""The sewing pipeline: demonstrations, DTW, the constraint space, the environment, end to end."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import yaml
from gymnasium.utils.env_checker import check_env

from realgap.measurements import MeasurementError
from realgap.params import view
from realgap.sewing import demos, evaluate, execute, kinematics, lattice, pipeline, report, reward, space, trajectory
from realgap.sewing.env import ENV_ID, SewingEnv, length_ref
from realgap.tracking import project_root

ROOT = project_root()


@pytest.fixture(scope="module")
def demo_tables():
    return demos.generate(demos.NoviceConfig(), seed=0)


def _pre(df):
    return trajectory.preprocess(*(df[list(c)].to_numpy() for c in (demos.DEVICE_POS, demos.DEVICE_ROT,
                                                                       demos.MANDREL_POS, demos.MANDREL_ROT)), 10)


def test_generator_matches_the_thesis_setup(demo_tables):
    lengths = [len(d) for d in demo_tables]
    assert len(demo_tables) == 13 and min(lengths) == 87 and max(lengths) == 163
    assert abs(np.mean(lengths) - 120) < 5


def test_frame_change_removes_the_mandrel_pose(demo_tables):
    """The same stitch seen with the mandrel elsewhere gives the same device trajectory in its frame."""
    pos, rot = demos.ideal(np.linspace(0, 1, 50))
    from scipy.spatial.transform import Rotation

    for m_pos, m_rot in (([0.1, 0.2, 0.5], [0.3, -0.2, 1.0]), ([0.0, 0.0, 0.4], [2.0, 0.1, 0.0])):
        r = Rotation.from_rotvec(m_rot)
        d_pos = np.asarray(m_pos) + r.apply(pos)
        d_rot = (r * Rotation.from_rotvec(rot)).as_rotvec()
        p2, r2 = trajectory.to_mandrel_frame(d_pos, d_rot, np.tile(m_pos, (50, 1)), np.tile(m_rot, (50, 1)))
        np.testing.assert_allclose(p2, pos, atol=1e-12)
        np.testing.assert_allclose(r2, rot, atol=1e-9)


def test_dtw_recovers_a_known_warping():
    """A curve and a time-warped copy of it: the copy warped back onto the curve is the curve, and
    the DTW path is the known warp (within a sample)."""
    t = np.linspace(0, 1, 200)
    ref = np.stack([np.sin(2 * np.pi * t), np.cos(3 * t), t ** 2], 1)
    warp = t ** 1.6  # known monotone warp: sample j of the copy is the curve at time warp[j]
    copy = np.stack([np.interp(warp, t, c) for c in ref.T], 1)
    back, path = trajectory.warp_onto(ref, copy)
    np.testing.assert_allclose(back, ref, atol=0.03)
    i, j = np.array(path).T
    assert np.abs(t[i] - warp[j]).max() < 1.0 / 200  # within one sample of the true warp
    # t**1.6 strays up to ~36 samples from the diagonal: a band of 45 still holds the warp
    with_band, _ = trajectory.warp_onto(ref, copy, sakoe_chiba_radius=45)
    np.testing.assert_allclose(with_band, ref, atol=0.03)
    # the pipeline's smoothed warp (window 10, point-reflected ends) still recovers it
    smoothed, _ = trajectory.warp_onto(ref, copy, warp_window=10)
    np.testing.assert_allclose(smoothed, ref, atol=0.03)


def test_point_reflection_keeps_a_moving_signal_moving():
    """End-value padding stops a ramp at its ends; point reflection leaves it a ramp (odd window)."""
    x = np.linspace(0.0, 1.0, 30)[:, None]
    np.testing.assert_allclose(trajectory.moving_average(x, 9, pad="reflect"), x, atol=1e-12)
    edge = trajectory.moving_average(x, 9)
    assert edge[0, 0] > x[1, 0] and edge[-1, 0] < x[-2, 0]
    with pytest.raises(ValueError, match="reflect"):
        trajectory.moving_average(x, 9, pad="mirror")


def _corridor():
    """A one-voxel-wide L-shaped corridor and a path along its centre, 1 mm steps, turning 90°."""
    size = 0.002
    free = np.zeros((24, 24, 3), dtype=bool)
    free[1:22, 1, 1] = True
    free[21, 1:22, 1] = True
    sp = space.VoxelSpace(np.zeros(3), size, free)
    c = sp.centre([1, 1, 1])
    leg1 = c + np.linspace(0, 0.040, 41)[:, None] * [1, 0, 0]
    leg2 = leg1[-1] + np.linspace(0, 0.040, 41)[1:, None] * [0, 1, 0]
    pos = np.vstack([leg1, leg2])
    return sp, np.hstack([pos, np.zeros_like(pos)])


def test_executed_trajectory_never_leaves_the_space():
    """Smoothing cuts the corridor's corner; the executed stitch is smoothed wherever it can be and
    pulled back towards the roll-out where it must, keeps start, slot and end, and stays inside."""
    sp, raw = _corridor()
    assert sp.segments_free(raw[:-1, :3], raw[1:, :3]).all()
    plain = execute.pinned_smooth(raw, 10)
    assert not sp.segments_free(plain[:-1, :3], plain[1:, :3]).all()  # the corner is cut
    x = execute.executed(raw, sp, 10)
    assert x.segments_free.all() and sp.segments_free(x.pose[:-1, :3], x.pose[1:, :3]).all()
    for k in execute.pins(raw[:, :3]):
        np.testing.assert_allclose(x.pose[k], raw[k], atol=1e-12)
    assert x.repairs > 0 and (x.alpha < 1).any() and (x.alpha[20:40] < 1).sum() < 20
    assert np.isclose(x.alpha[:15], 1).all()  # away from the corner the smoothing is untouched
    assert evaluate.jerk(x.pose[:, :3], 20.0) < evaluate.jerk(raw[:, :3], 20.0)


@pytest.fixture(scope="module")
def tube_space_lattice(demo_tables):
    xs = [_pre(d) for d in demo_tables[:5]]
    tube = trajectory.align(xs)
    sigma = np.maximum(tube.sigma, 0.002)
    sp = space.build(tube.mu[:, :3], sigma[:, :3], [x[:, :3] for x in xs])
    lat = lattice.build(tube.mu, sigma, sp, arm=None)
    return xs, tube, sp, lat


def test_every_demonstration_lies_inside_the_space(tube_space_lattice):
    xs, tube, sp, lat = tube_space_lattice
    for x in xs:
        assert sp.is_free(x[:, :3]).all()
    assert sp.is_free(lat.pos.reshape(-1, 3)).all()  # every action candidate too
    assert not sp.is_free(tube.mu[:, :3].max(0) + 0.05)  # far outside: an obstacle


def test_an_action_outside_the_space_is_never_taken(tube_space_lattice, tmp_path):
    _, _, sp, lat = tube_space_lattice
    lat.feasible[5:, :, ::2] = False  # make half the moves leave the space from step 5 on
    path = tmp_path / "lat.npz"
    lat.save(path)
    env = SewingEnv(None, {"lattice": str(path)})
    rng = np.random.default_rng(0)
    for _ in range(3):
        env.reset(seed=0)
        visited, refused, done = [env.lat.pos[0, env.i]], 0, False
        while not done:
            t, i, a = env.t, env.i, int(rng.integers(126))
            _, r, term, trunc, info = env.step(a)
            if not lat.feasible[t, i, a]:
                assert (env.t, env.i) == (t, i) and r < 0  # refused: the device stays
                refused += 1
            else:
                assert sp.segments_free(visited[-1], env.lat.pos[env.t, env.i])
            visited.append(env.lat.pos[env.t, env.i])
            done = term or trunc
        assert refused > 0 and sp.is_free(np.array(visited)).all()


def test_space_optimum_is_never_longer_than_an_agent_path(tube_space_lattice):
    _, tube, sp, lat = tube_space_lattice
    opt = space.optimum(sp, tube.mu[:, :3])
    assert opt["length"] <= opt["grid_length"] + 1e-12
    assert sp.segments_free(opt["path"][:-1], opt["path"][1:]).all()
    dp, idx = lattice.shortest(lat)
    best = min(opt["length"], dp)
    env = SewingEnv(None, {"lattice": None})
    env.lat = lat
    env._ref = length_ref(lat.mu[:, :3], env.config.length_ref, env.config.ratio_floor)
    rng = np.random.default_rng(1)
    for policy in ("mean", "random", "dp"):
        env.reset(seed=0)
        done = False
        while not done:
            ok = lat.allowed(env.t, env.i)
            a = {"mean": 125, "dp": int(idx[env.t + 1]),
                 "random": int(rng.choice(np.flatnonzero(ok)))}[policy]
            _, _, term, trunc, info = env.step(a)
            done = term or trunc
        assert info["success"] and info["cart_length"] >= best - 1e-12, policy
    assert np.isclose(env.length, dp)


def _episode(env, policy) -> tuple[float, dict]:
    env.reset(seed=0)
    total, done = 0.0, False
    while not done:
        _, r, term, trunc, info = env.step(policy(env))
        total, done = total + r, term or trunc
    return total, info


def test_exact_best_return_is_the_envs_return_and_no_policy_beats_it(tube_space_lattice, tmp_path):
    """The dynamic programme over the lattice (the standard the learned roll-out is measured
    against) agrees with the environment's own rewards, and no feasible policy scores higher."""
    _, _, _, lat = tube_space_lattice
    path = tmp_path / "lat.npz"
    lat.save(path)
    rng = np.random.default_rng(2)
    for mode in ("tube", "step"):
        env = SewingEnv(None, {"lattice": str(path), "weights": [1, 10, 1], "length_ref": mode})
        best, idx = reward.best_return(lat, env.config.weights, env._ref, env.config.bias)
        got, info = _episode(env, lambda e: int(idx[e.t + 1]))
        assert info["success"] and np.isclose(got, best)
        for policy in (lambda e: 125, lambda e: int(rng.choice(np.flatnonzero(e.lat.allowed(e.t, e.i))))):
            assert _episode(env, policy)[0] <= best + 1e-9


def test_per_step_length_ratio_rewards_standing_still_where_the_mean_is_slow():
    """Why ℓ is the tube's mean step by default: with ℓₜ per step, the best return on a tube whose
    mean crawls then rushes is longer than the mean itself; with one ℓ it is not."""
    n = 30
    x = np.concatenate([np.linspace(0, 0.004, 15), np.linspace(0.006, 0.06, 15)])  # slow, then fast
    mu = np.zeros((n, 6))
    mu[:, 0], mu[:, 2] = x, 0.004 * np.sin(np.pi * np.arange(n) / (n - 1))
    sigma = np.full((n, 6), 0.003)
    lat = lattice.build(mu, sigma, space.build(mu[:, :3], sigma[:, :3], []), arm=None)
    lengths = {}
    for mode in ("step", "tube"):
        _, idx = reward.best_return(lat, (0, 10, 0), length_ref(mu[:, :3], mode, 0.002), 10.0)
        lengths[mode] = space.path_length(lat.pos[np.arange(n), idx])
    shortest, _ = lattice.shortest(lat)
    assert np.isclose(lengths["tube"], shortest) and lengths["step"] > lengths["tube"] + 1e-4


def test_continuous_warp_is_strictly_increasing_and_keeps_the_ends():
    path = [(0, 0), (1, 0), (2, 0), (3, 1), (3, 2), (4, 3), (5, 3), (6, 4)]
    for window in (1, 3, 10):
        w = trajectory.continuous_warp(path, 7, window)
        assert np.isclose(w[0], 0) and np.isclose(w[-1], 4) and (np.diff(w) > 0).all()


def test_sewing_env_is_in_the_rl_registry_without_importing_the_method_package():
    import subprocess
    import sys

    code = ("import sys; from realgap.rl import envs; assert envs.SEWING_ID in envs.REGISTRY; "
            "assert 'realgap.sewing' not in sys.modules; "
            "assert envs.entry(envs.SEWING_ID).env_cls.__module__ == 'realgap.sewing.env'")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_env_passes_the_gymnasium_checks():
    env = SewingEnv(None, None)
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        obs, r, *_ = env.step(env.action_space.sample())
        assert obs.shape == env.observation_space.shape and np.isfinite(obs).all() and np.isfinite(r)
    from realgap.rl import envs

    assert envs.entry(ENV_ID).env_cls is SewingEnv and env.action_space.n == 126


def test_replay_buffer_seeded_with_the_mean_and_double_dqn_trains():
    """μ̄'s episodes go into the buffer before learning (every action 125, rewards as the env pays
    them); the double-DQN target trains."""
    from realgap.rl.algorithms import TrainConfig, train
    from realgap.sewing import learn

    seen = {}

    def seed(m):
        seen["added"] = learn.seed_with_mean(m, {"lattice": None}, 2)
        seen["actions"] = m.replay_buffer.actions[: m.replay_buffer.pos].copy()
        seen["rewards"] = m.replay_buffer.rewards[: m.replay_buffer.pos].copy()

    hyper = {"total_timesteps": 64, "n_envs": 2, "learning_starts": 16, "batch_size": 8, "buffer_size": 1000,
             "double_q": True}
    model, _ = train(TrainConfig(ENV_ID, None, {}, "dqn", hyper, 0), replay_seed=seed)
    env = SewingEnv(None, None)
    mean_return, _ = _episode(env, lambda e: 125)
    assert seen["added"] == (env.lat.n - 1) * 2 * 2 and (seen["actions"] == 125).all()
    assert np.isclose(seen["rewards"][::2, 0].sum(), mean_return)
    assert model.double_q and model._n_updates > 0


def test_ik_reaches_the_stitch_and_detects_collisions():
    arm = kinematics.Arm.load()
    pos, rot = demos.ideal(np.linspace(0, 1, 30))
    q, err = arm.ik_path(pos, rot)
    assert err.max() < 1e-4 and not any(arm.collides(x) for x in q)
    np.testing.assert_allclose(np.array([arm.tip(x) for x in q]), pos, atol=1e-4)
    low, _ = arm.solve(q[10], *arm.world(pos[10] - [0, 0, 0.09], rot[10]))  # handle inside the mandrel
    assert arm.collides(low)


# ---- bad demonstration files --------------------------------------------------------------
def _write_csv(df, path):
    demos.write_demo(df, path, 20.0)


@pytest.mark.parametrize("damage, column, words", [
    (lambda d: d.drop(columns="device_y"), "device_y", "missing required column"),
    (lambda d: d.drop(columns="mandrel_rz"), "mandrel_rz", "missing required column"),
    (lambda d: d.assign(device_z=d["device_z"].where(d.index != 7)), "device_z", "NaN"),
    (lambda d: d.assign(t=d["t"].where(d.index != 9, 0.1)), "t", "not strictly increasing"),
])
def test_bad_demonstration_files_get_one_clear_error(demo_tables, tmp_path, damage, column, words):
    good = tmp_path / "good.csv"
    _write_csv(demo_tables[0], good)
    demos.read_demo(good)
    bad = tmp_path / "bad.csv"
    text = good.read_text().splitlines()
    header = [ln for ln in text if ln.startswith("#")]
    df = damage(pd.read_csv(good, comment="#"))
    bad.write_text("\n".join(header) + "\n" + df.to_csv(index=False))
    with pytest.raises(MeasurementError) as e:
        demos.read_demo(bad)
    msg = str(e.value)
    assert str(bad) in msg and f"'{column}'" in msg and words in msg and msg.count("expected") == 1


# ---- end to end ---------------------------------------------------------------------------
def _views(params: dict):
    def v(stage):
        from realgap.params import declared_params

        return view(params, declared_params(stage, ROOT / "dvc.yaml"), stage)["sewing"]

    do = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]["sewing-sensitivity"]["do"]

    def vs(key):
        return view(params, [str(k).replace("${key}", key) for k in do["params"]], f"sewing-sensitivity@{key}")["sewing"]

    return v, vs


@pytest.mark.slow
def test_tiny_budget_end_to_end(tmp_path, monkeypatch):
    monkeypatch.setenv("REALGAP_MLFLOW", "0")
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    s = params["sewing"]
    s["demos"].update(n_demos=8, min_steps=30, max_steps=40)
    s["smooth"]["held_out"] = 2
    s["align"].update(n_trials=2, per_trial=3, dba_iter=3)
    s["dqn"].update(episodes=3, learning_starts=20, buffer_size=1000)
    s["workers"] = 1
    s["sensitivity"].update(trials=1, episodes=2, settings={"w111": [1, 1, 1], "w3_0": [1, 1, 0]})
    v, vs = _views(params)
    d = lambda *p: (tmp_path.joinpath(*p).mkdir(parents=True, exist_ok=True), tmp_path.joinpath(*p))[1]  # noqa: E731
    pipeline.stage_collect(v("sewing-collect"), d("demos"))
    split = pipeline.stage_smooth(v("sewing-smooth"), d("demos"), d("smoothed"))
    assert len(split["test"]) == 2 and len(split["train"]) == 6
    pipeline.stage_align(v("sewing-align"), d("smoothed"), d("align"), d("reports", "figures"))
    rows = pipeline.stage_space(v("sewing-space"), d("smoothed"), d("align"), d("space"))
    assert all(r["demos_inside"] for r in rows)
    pipeline.stage_train(v("sewing-train"), d("space"), d("models"), d("reports"))
    out = report.stage_evaluate(v("sewing-evaluate"), d("smoothed"), d("align"), d("space"), d("models"), d("reports"))
    assert set(out) >= {"optimised", "best_demo", "mean_trajectory", "space_optimum"}
    assert set(out["optimised"]) >= {"ctraj_mean", "ctraj_std", "qtraj_mean", "qtraj_std", "smoothness_mean"}
    assert out["optimised"]["segments_free_min"] == 1.0 and out["targets"]["executed_inside_space"]
    executed = np.load(tmp_path / "reports" / "executed.npz")
    assert {"trial_00_pose", "trial_00_q", "trial_01_alpha"} <= set(executed.files)
    assert json.loads((tmp_path / "reports" / "metrics.json").read_text()) == json.loads(json.dumps(out))
    for key, learner in (("w111", "dqn"), ("w3_0", "exact")):  # both learners of Tab. 3.2
        s["sensitivity"]["learner"] = learner
        assert report.stage_sensitivity(vs(key), key, d("space"), d("sens"))["learner"] == learner
    train = json.loads((tmp_path / "reports" / "train.json").read_text())
    assert train["return_gap_mean"] >= -1e-9  # the exact optimum is never beaten by the learned roll-out
    table = report.stage_table(v("sewing-table"), d("sens"), d("reports"))
    assert "Pareto" in table and (tmp_path / "reports" / "figures" / "fig3_7_lengths.png").exists()
