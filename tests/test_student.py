"""The tactile student: its environment's observation (latent, history, the real encoder in
reality), the expert's transitions converted to exactly those observations, imitation, one tiny
train + evaluate of two methods, and Tab. 6.1's statistics."""

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from realgap.rl import seeding
from realgap.tactile import encoders as E
from realgap.tactile import grasp as G
from realgap.tactile import sensor as S
from realgap.tactile import student as ST
from realgap.tactile import student_env as SE
from realgap.tactile import student_skin as SK
from realgap.tactile import student_stage as SS

ROOT = Path(__file__).resolve().parent.parent
EPISODE = {"duration": 0.12, "control": 0.04, "hold": 0.04}  # three control steps


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A synthetic skins file (prior from params.yaml, a 'calibrated' skin and a hidden sheet
    around it) and two encoders that differ, so the test can tell which one read a frame."""
    import torch

    d = tmp_path_factory.mktemp("student")
    t = yaml.safe_load((ROOT / "params.yaml").read_text())["tactile"]
    from realgap.tactile import identify as idf
    from realgap.tactile import reality

    prior = idf.Prior.from_params(t["prior"])
    rng = np.random.default_rng(0)
    mu = prior.mean * np.exp(0.1 * rng.standard_normal((S.N_TAXELS, 6)))
    sheet = reality.make_sheet(t["reality"])
    skins = SK.Skins(S.grid_uv(), prior.mean, prior.log_std, prior.lower, prior.upper, S.grid_uv(), mu, np.log(mu),
                     np.tile(np.diag(0.1 * prior.log_std), (S.N_TAXELS, 1, 1)), np.full(S.N_TAXELS, 0.05),
                     np.full(S.N_TAXELS, 0.04), np.full(S.N_TAXELS, 40.0), sheet.uv, sheet.dynamics, sheet.gain,
                     sheet.baseline, sheet.saturation, sheet.noise).save(d / "skins.npz")
    cfg = E.Config(latent=4, hidden=(8,), epochs=1)
    torch.manual_seed(0)
    sim, real = E.encoder(S.N_TAXELS, cfg), E.encoder(S.N_TAXELS, cfg)
    enc = E.save(d / "encoders.pt", cfg, S.N_TAXELS, sim_encoder=sim, real_encoder=real,
                 sim_decoder=E.decoder(S.N_TAXELS, cfg))
    return {"skins": str(skins), "encoders": str(enc), "dir": d}


def _cfg(files, **kw):
    base = {"episode": EPISODE, "objects": ["sphere_mid"], "history": 2, "skins": files["skins"],
            "encoders": files["encoders"], "tactile": "latent"}
    return SE.GraspEnvConfig.from_dict({**base, **kw})


def _closing(env):
    """An action that closes both fingers on the object (the finger joints' flexions up)."""
    a = np.r_[env.data.ctrl.copy(), 0.0]
    a[[4, 5, 6, 8, 9, 10]] += [0.6, 0.6, 0.6, 0.6, 0.6, 0.6]
    return a


@pytest.fixture(scope="module")
def tiny_expert():
    """A two-sample, one-step MPPI on the rigid-pad planning model (its models compiled once here)."""
    from realgap.rl.mppi import MPPIConfig
    from realgap.tactile import student_dagger as DG

    return DG.Expert(MPPIConfig(samples=2, horizon=1, noise=0.1), G.Planning("rigid", 0.002))


def test_the_observation_carries_the_encoders_latent_of_the_current_touch(files):
    for reality, key in ((False, "sim_encoder"), (True, "real_encoder")):
        cfg = _cfg(files, reality=reality, noise={"hand": 0.0, "fingers": 0.0})
        env = SE.GraspEnv(None, cfg)
        assert cfg.obs_dim == 2 * (3 + 8 + 2 * 4) + 3 and env.observation_space.shape == (cfg.obs_dim,)
        env.reset(seed=1)
        a = _closing(env)
        for _ in range(3):
            obs, r, term, trunc, info = env.step(a)
        state = G.observe(env.model, env.data, env.layout)
        force = state[SE.IDX["taxels"]]
        assert force[:72].max() > 0 and force[72:].max() > 0, "the closed fingers touch the object"
        assert trunc and not term and "success" in info and np.isfinite(r)
        # the newest frame's tactile part: both fingertips' frames through the expected encoder
        enc = SE._encoders(files["encoders"])[key]
        if reality:  # the stand-in's counts, baseline removed, over reality's scale (the read-out is noisy)
            frames = np.concatenate([(r_.counts(force[i * 72:(i + 1) * 72]) - r_.baseline) / 40.0
                                     for i, r_ in enumerate(env.readout)])
        else:
            frames = SK.model_frames(force.reshape(2, 72), "calibrated", env._x, env.observer.skins).ravel()
        z = E.encode(enc, frames.reshape(2, 72)).ravel()
        newest = obs[cfg.frame_dim + 11: 2 * cfg.frame_dim]
        tol = 0.05 if reality else 1e-5  # reality: a fresh draw of the read-out noise
        assert np.allclose(newest, z, atol=tol), (reality, newest, z)
        other = E.encode(SE._encoders(files["encoders"])["real_encoder" if not reality else "sim_encoder"],
                         frames.reshape(2, 72)).ravel()
        assert not np.allclose(newest, other, atol=tol)


def test_expert_transitions_become_exactly_the_environments_observations(files):
    """Privileged states recorded along an episode and converted give the env's own observations
    (noise off): the student's seeded buffer holds what its policy will see."""
    cfg = _cfg(files, noise={"hand": 0.0, "fingers": 0.0}, model="calibrated")
    env = SE.GraspEnv(None, cfg)
    obs, _ = env.reset(seed=2)
    seen, a = env.setup_.object_seen.copy(), _closing(env)
    states, seen_obs = [G.observe(env.model, env.data, env.layout)], [obs]
    for _ in range(3):
        o, *_ = env.step(a)
        states.append(G.observe(env.model, env.data, env.layout))
        seen_obs.append(o)
    states = np.array(states)
    tr = {"obs": states[:-1], "next_obs": states[1:], "actions": np.tile(a, (3, 1)), "rewards": np.zeros(3),
          "costs": np.zeros(3), "dones": np.array([0, 0, 1.0]), "episode": np.zeros(3, int),
          "object_seen": np.tile(seen, (3, 1))}
    demos = ST.expert_observations(tr, cfg, seed=0)
    assert np.allclose(demos["obs"], np.array(seen_obs[:-1]), atol=1e-5)
    assert np.allclose(demos["next_obs"], np.array(seen_obs[1:]), atol=1e-5)
    with pytest.raises(ValueError, match="object_seen"):
        ST.expert_observations({k: v for k, v in tr.items() if k != "object_seen"}, cfg, seed=0)


@pytest.mark.parametrize("frame", ["seen", "hand", "relative"])
def test_frame_actions_drive_the_hand_as_the_experts_world_actions_do(files, frame):
    """The expert's world-frame action, converted to the student's frame as its transitions are, puts
    the same controls on the hand; a world-frame policy and one in another frame act alike."""
    world, other = (SE.GraspEnv(None, _cfg(files, action_frame=f)) for f in ("world", frame))
    for env in (world, other):
        env.reset(seed=3)
    a = _closing(world)
    a[:3] += [0.01, -0.02, 0.01]  # move the base off the vision estimate and its start, not only close
    convert = lambda: SE.to_frame(a, other.setup_.object_seen, frame,  # noqa: E731
                                  G.observe(other.model, other.data, other.layout), other.setup_.hand0[2])
    world.step(a)  # a step first, so the hand and fingers are not where they started
    other.step(convert())
    state = G.observe(other.model, other.data, other.layout)
    rel = convert()
    if frame == "seen":
        assert np.allclose(rel[:2], a[:2] - other.setup_.object_seen[:2]) and np.allclose(rel[2:], a[2:])
    else:  # offsets from where the base and (relative) the fingers are now
        assert np.allclose(rel[:3], a[:3] - (state[:3] - [0, 0, other.setup_.hand0[2]]), atol=1e-6)
        assert np.allclose(rel[3:11], a[3:11] - state[3:11] if frame == "relative" else a[3:11], atol=1e-6)
    world.step(a)
    other.step(rel)
    assert np.allclose(world.data.ctrl, other.data.ctrl, atol=1e-6)
    assert np.allclose(world.data.qpos, other.data.qpos, atol=1e-6)
    first = np.r_[state[:2], other.setup_.hand0[2], state[3:]]  # the episode's start height heads its states
    tr = {"obs": np.stack([first, state]), "next_obs": np.stack([state, state]), "actions": np.stack([a, a]),
          "rewards": np.zeros(2), "dones": np.array([0, 1.0]), "episode": np.zeros(2, int),
          "object_seen": np.tile(other.setup_.object_seen, (2, 1))}
    assert np.allclose(ST.expert_observations(tr, _cfg(files, action_frame=frame), 0)["actions"][1], rel, atol=1e-6)
    with pytest.raises(ValueError, match="needs the state"):
        SE.to_frame(a, other.setup_.object_seen, "hand")
    with pytest.raises(ValueError, match="action_frame"):
        _cfg(files, action_frame="tool")


def test_label_smoothing_keeps_the_targets_trend_and_removes_the_plans_jitter(files):
    """A ramp of targets with step-to-step jitter: the centred window returns the ramp inside the
    episode, leaves the ungrasp bit alone, and window 1 is the recording itself."""
    t = np.arange(20, dtype=float)
    ramp = np.outer(t, np.linspace(0.001, 0.011, 11))
    jitter = 0.01 * (-1.0) ** t[:, None] * np.ones((1, 11))
    a = np.c_[ramp + jitter, (t > 15).astype(float)]
    out = ST.smooth_targets(a, 5)
    inner = slice(2, -2)
    assert np.abs(out[inner, :11] - ramp[inner]).max() <= 0.2 * np.abs(jitter).max() + 1e-6  # 1/5 of it stays
    assert np.array_equal(out[:, 11], a[:, 11]) and np.allclose(ST.smooth_targets(a, 1), a)
    cfg = _cfg(files, noise={"hand": 0.0, "fingers": 0.0}, action_frame="world")
    tr = {"obs": np.zeros((20, len(G.STATE_NAMES))), "next_obs": np.zeros((20, len(G.STATE_NAMES))), "actions": a,
          "rewards": np.zeros(20), "dones": (t == 19).astype(float), "episode": np.zeros(20, int),
          "object_seen": np.zeros((20, 3))}
    assert np.allclose(ST.expert_observations(tr, cfg, 0, 5)["actions"], out)
    with pytest.raises(ValueError, match="label_smoothing"):
        ST.expert_observations(tr, cfg, 0, 0)


def test_imitation_brings_the_actor_to_the_demonstrated_actions_and_td3bc_keeps_it():
    import gymnasium as gym
    from stable_baselines3 import TD3

    class Env(gym.Env):  # a bandit whose reward pulls every action to the range's low corner
        observation_space = gym.spaces.Box(-np.inf, np.inf, (3,), np.float32)
        action_space = gym.spaces.Box(np.array([0.0, -2.0], np.float32), np.array([1.0, 2.0], np.float32))

        def reset(self, seed=None, options=None):
            super().reset(seed=seed)
            return self.np_random.normal(size=3).astype(np.float32), {}

        def step(self, action):
            r = -float(np.sum((np.asarray(action) - self.action_space.low) ** 2))
            return self.np_random.normal(size=3).astype(np.float32), r, False, True, {}

    rng = np.random.default_rng(0)
    obs = rng.normal(size=(64, 3)).astype(np.float32)
    acts = np.c_[0.5 + 0.3 * np.tanh(obs[:, 0]), 1.5 * np.tanh(obs[:, 1])]
    import torch

    torch.set_num_threads(1)  # as the stages train (algorithms.OffPolicyConfig.torch_threads)
    errs = {}
    for cls in (TD3, seeding.td3bc_class()):
        model = cls("MlpPolicy", Env(), seed=0, device="cpu", learning_starts=0, buffer_size=200,
                    batch_size=32, learning_rate=3e-3, policy_kwargs={"net_arch": [32, 32]})
        err = lambda: np.mean((model.predict(obs, deterministic=True)[0] - acts) ** 2)  # noqa: E731
        before = err()
        losses = seeding.imitate(model, obs, acts, epochs=150, lr=3e-3)
        assert losses[-1] < 0.1 * losses[0] and err() < 0.1 * before
        for p, q in zip(model.actor.parameters(), model.actor_target.parameters()):
            assert torch.equal(p, q)
        imitated = err()
        if cls is not TD3:
            model.set_demonstrations(obs, acts, alpha=0.1)
        model.learn(total_timesteps=60)  # the reward pulls away from the demonstrations
        errs[cls.__name__] = (imitated, err())
    (_, td3), (imitated, td3bc) = errs["TD3"], errs["TD3BC"]
    assert td3 > 100 * imitated and td3bc < 0.02 * td3, errs  # plain TD3 leaves the imitation; TD3+BC keeps it


def test_tiny_train_and_evaluate_of_two_methods(files, tiny_expert, tmp_path):
    """Demonstrations from three controlled steps, two methods trained for a few steps each (the
    proposed one with two DAgger rounds whose labels join BC, TD3+BC and the buffer), evaluated in
    sim and on the stand-in's skin: the table's numbers follow from the runs."""
    from realgap.tactile import student_dagger as DG

    env = SE.GraspEnv(None, _cfg(files, tactile="none"))
    env.reset(seed=3)
    a = _closing(env)
    states = [G.observe(env.model, env.data, env.layout)]
    for _ in range(3):
        env.step(a)
        states.append(G.observe(env.model, env.data, env.layout))
    states = np.array(states)
    tr = {"obs": states[:-1], "next_obs": states[1:], "actions": np.tile(a, (3, 1)), "rewards": np.full(3, 1.0),
          "costs": np.full(3, 40.0), "dones": np.array([0, 0, 1.0]), "episode": np.zeros(3, int),
          "object_seen": np.tile(env.setup_.object_seen, (3, 1))}
    student = {"methods": ["B1", "proposed"], "objects": ["sphere_mid"], "history": 2,
               "noise": {"hand": 1e-3, "fingers": 5e-3}, "taxel_scale": 0.05, "episode": EPISODE,
               "td3": {"seed": 0, "imitation_epochs": 3, "critic_steps": 2, "bc_alpha": 0.1,
                       "hyper": {"total_timesteps": 6, "learning_starts": 0, "batch_size": 3, "buffer_size": 100,
                                 "action_noise": 0.1, "net_arch": [16, 16]}}}
    sc = ST.StudentConfig.from_params(student["td3"])
    model_dir = tmp_path / "students"
    model_dir.mkdir()
    shutil.copy(files["skins"], model_dir / SS.SKINS)
    dc = DG.DaggerConfig.from_dict({"rounds": 2, "episodes": 2, "beta": 0.5, "refit_epochs": 2})
    for name in student["methods"]:
        cfg = ST.env_config(name, {**SS._base(student), "objects": ["sphere_mid"]}, files["skins"], files["encoders"])
        demos = ST.expert_observations(tr, cfg, 0)
        dagger = name == "proposed"
        model, curve, rep = ST.train(name, cfg, demos, sc, dc if dagger else None, tiny_expert if dagger else None)
        labelled = 12 if dagger else 0  # 2 rounds x 2 episodes x 3 steps
        assert rep["buffer_rows"] == 3 and type(model).__name__ == "TD3BC"
        assert model.replay_buffer.size() == 3 + labelled + 6  # the expert's, the rounds' executed steps, TD3's own
        assert np.allclose(model.replay_buffer.observations[:3, 0], demos["obs"])  # the expert's, first
        X, _ = model._demos  # TD3+BC keeps the aggregate: the expert's demonstrations, then the labelled states
        assert len(X) == 3 + labelled and np.allclose(X[:3].numpy(), demos["obs"])
        assert np.allclose(model.replay_buffer.observations[3:3 + labelled, 0], X[3:].numpy())
        if dagger:
            assert [r["aggregate"] for r in rep["dagger"]] == [9, 15] and [r["beta"] for r in rep["dagger"]] == [0.5, 0.25]
        ST.save(model, model_dir / f"{name}.zip")
        second, _, _ = ST.train(name, cfg, demos, replace(sc, seed=1), None, None)  # the ensemble's member 1
        ST.save(second, model_dir / f"{name}.1.zip")
    with pytest.raises(ValueError, match="need the expert"):
        ST.train("B1", cfg, demos, sc, dc, None)
    p = {"student": {**student, "ensemble": 2}, "evaluate": {"grasp": {"objects": ["sphere_small", "box_flat"], "sim_trials": 1,
                                                    "real_trials": 1, "seed": 100}}}
    res = SS.evaluate_students(p, model_dir, Path(files["encoders"]))
    assert set(res["gap"]) == {"B1", "proposed"}
    for g in res["gap"].values():
        rows = g["objects"]
        assert set(rows) == {"sphere_small", "box_flat"}
        assert all(r["sim"]["n"] == 1 and r["real"]["n"] == 1 for r in rows.values())
        gaps = [abs(r["sim"]["success"] - r["real"]["success"]) for r in rows.values()]
        assert np.isclose(g["mean"], np.mean(gaps)) and np.isclose(g["std"], np.std(gaps))
    from realgap.tactile import figures_grasp

    figs = figures_grasp.fig_6_6_6_7(res["gap"], tmp_path)
    assert all(f.stat().st_size > 1000 for f in figs)


def test_binomial_intervals_and_the_gap_noise_alone_makes():
    lo, hi = SS.clopper_pearson(3, 20)
    assert lo < 3 / 20 < hi and SS.clopper_pearson(0, 20)[0] == 0 and SS.clopper_pearson(20, 20)[1] == 1
    assert hi - lo > SS.clopper_pearson(30, 200)[1] - SS.clopper_pearson(30, 200)[0]  # narrower with more trials
    rng = np.random.default_rng(0)
    mc = np.mean(np.abs(rng.binomial(50, 0.8, 200_000) / 50 - rng.binomial(20, 0.8, 200_000) / 20))
    assert abs(SS.chance_gap(0.8, 50, 20) - mc) < 0.003
    assert SS.chance_gap(0.8, 500, 200) < SS.chance_gap(0.8, 50, 20) and SS.chance_gap(1.0, 50, 20) == 0


def test_bad_settings_are_refused_clearly(files):
    with pytest.raises(ValueError, match="tactile 'latent' needs `encoders`"):
        SE.GraspEnvConfig.from_dict({"tactile": "latent"})
    with pytest.raises(ValueError, match="unknown"):
        SE.GraspEnvConfig.from_dict({"tactil": "raw"})
    with pytest.raises(KeyError, match="unknown method"):
        ST.method("B6")
    with pytest.raises(ValueError, match="unknown"):
        ST.StudentConfig.from_params({"hyper": {"total_timestep": 3}})
    with pytest.raises(ValueError, match="beta"):
        from realgap.tactile import student_dagger as DG

        DG.DaggerConfig.from_dict({"beta": 2})
    with pytest.raises(ValueError, match="bc_alpha must be >= 0"):
        ST.StudentConfig.from_params({"hyper": {}, "bc_alpha": -1})
    for bad in (0, 2.5, True):
        with pytest.raises(ValueError, match="tactile.student.ensemble: expected an integer >= 1"):
            SS.ensemble_size({"ensemble": bad})
    assert SS.ensemble_size({}) == 1
    with pytest.raises(ValueError, match="test objects"):
        SS.stage_train({"student": {"td3": {"hyper": {}}, "objects": ["box_tall"], "methods": ["B1"]}},
                       *(Path("/nonexistent"),) * 7)


def test_dagger_labels_the_students_own_states_with_the_expert(files, tiny_expert, monkeypatch):
    """Every state the student acts in is handed (mapped onto the planning model) to one MPPI step,
    whose action becomes that state's label; β = 0 executes the student's, β = 1 the expert's."""
    from realgap.rl.mppi import MPPI
    from realgap.tactile import student_dagger as DG

    planned, student_states = [], []
    step = MPPI.step

    def spy(self, current):
        planned.append(current.qpos.copy())
        a = step(self, current)
        planned[-1] = (planned[-1], a.copy())
        return a

    monkeypatch.setattr(MPPI, "step", spy)
    env = SE.GraspEnv(None, _cfg(files, tactile="none"))
    own = None

    def act(obs):  # a student that squeezes, recording the full scene's state it acts in
        student_states.append(env.data.qpos.copy())
        return own

    env.reset(seed=5)
    own = _closing(env)
    ep = DG.relabelled_episode(env, act, tiny_expert, "sphere_mid", seed=7, beta=0.0)
    assert len(ep["obs"]) == len(planned) == len(student_states) == 3 and not ep["by_expert"].any()
    to_plan = G.StateMap(env.model, tiny_expert._models["sphere_mid"])
    for (q_plan, a), q_full, label, run in zip(planned, student_states, ep["actions"], ep["executed"]):
        assert np.allclose(q_plan[to_plan.q_plan], q_full[to_plan.q_full])  # the expert saw the student's state
        assert np.allclose(label, np.r_[a, 0.0], atol=1e-6) and np.allclose(run, own)
    assert not np.allclose(ep["actions"], ep["executed"])
    ep1 = DG.relabelled_episode(env, act, tiny_expert, "sphere_mid", seed=7, beta=1.0)
    assert ep1["by_expert"].all() and np.allclose(ep1["executed"], ep1["actions"])

