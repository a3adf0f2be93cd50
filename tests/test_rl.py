"""realgap.rl: the env registry, the batched vector env against the plain reference, domain
randomisation over any spec'd env, the algorithm registry, train/evaluate and save/load."""

import re
import tempfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.env_checker import check_env

from realgap.rl import algorithms, envs
from realgap.rl.evaluate import evaluate
from realgap.rl.randomisation import DomainRandomization
from realgap.spec import ModelSpec, with_values

ROOT = Path(__file__).resolve().parent.parent
NOISE = {"q": 1e-4, "dq": 2e-3, "tau": 0.05, "knob_offset": 0.002}


@pytest.fixture(scope="module")
def init_spec(fresh_droid_params):
    p = fresh_droid_params()
    return ModelSpec.from_dict(p["model"], source="params.yaml:droid.model")


@pytest.mark.parametrize("env_id", sorted(envs.REGISTRY))
def test_every_registered_env_passes_sb3_check_env(env_id):
    env = envs.make(env_id)  # the task's plain spec and the entry's default config
    check_env(env, warn=True)
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        obs, r, *_ = env.step(env.action_space.sample())
        assert obs.shape == env.observation_space.shape and np.isfinite(obs).all() and np.isfinite(r)
    assert gym.make(env_id).unwrapped.__class__ is envs.entry(env_id).env_cls


def _run_pair(spec, cfg, n_envs, steps, seed=7):
    """Step the reference (DummyVecEnv over the per-env class) and the batched env with the same actions."""
    ref = envs.make_vec(envs.DOOR_ID, spec, cfg, n_envs, fast=False)
    fast = envs.make_vec(envs.DOOR_ID, spec, cfg, n_envs, fast=True)
    ref.seed(seed), fast.seed(seed)
    np.testing.assert_array_equal(ref.reset(), fast.reset())
    assert ref.reset_infos == fast.reset_infos
    rng, ends = np.random.default_rng(0), 0
    for t in range(steps):
        a = rng.uniform(-1.2, 1.2, (n_envs, 9)).astype(np.float32)
        a[:, 7:] = -1.0 if t % 50 < 25 else a[:, 7:]  # closed fingers half the time: some episodes open the door
        (o1, r1, d1, i1), (o2, r2, d2, i2) = ref.step(a), fast.step(a)
        np.testing.assert_array_equal(o1, o2, err_msg=f"step {t}")
        np.testing.assert_array_equal(r1, r2, err_msg=f"step {t}")
        np.testing.assert_array_equal(d1, d2, err_msg=f"step {t}")
        for a1, a2 in zip(i1, i2):
            np.testing.assert_array_equal(a1.pop("terminal_observation", np.nan), a2.pop("terminal_observation", np.nan))
            assert a1 == a2, t
        assert ref.reset_infos == fast.reset_infos
        ends += int(d1.sum())
    np.testing.assert_array_equal(np.array(ref.env_method("get_parameters")), np.array(fast.env_method("get_parameters")))
    return ends


def test_fast_vector_env_is_bitwise_the_reference_with_randomisation_noise_and_resets(init_spec):
    cfg = {"max_steps": 40, "obs_noise": NOISE}
    ends = _run_pair(init_spec, cfg, n_envs=3, steps=300)
    assert ends >= 20  # terminations (lost knob) and truncations both happened and were reset alike


def test_fast_vector_env_is_bitwise_the_reference_with_sensor_effects(init_spec):
    spec = with_values(init_spec, ["sensor_bias.bias=0.3", "sensor_delay=0.03"])
    assert _run_pair(spec, {"max_steps": 25, "obs_noise": NOISE}, n_envs=2, steps=60) >= 4


def test_fast_vector_env_follows_set_spec(init_spec):
    venv = envs.make_vec(envs.DOOR_ID, init_spec, None, 2, fast=True)
    narrow = init_spec.with_distribution(init_spec.mean() * 0.5, np.diag((1e-6 * init_spec.mean()) ** 2))
    venv.env_method("set_spec", narrow)
    venv.seed(1)
    venv.reset()
    np.testing.assert_allclose(np.array(venv.env_method("get_parameters")), np.tile(init_spec.mean() * 0.5, (2, 1)), rtol=1e-4)
    k = init_spec.free_names.index("hinge_damping.damping")
    np.testing.assert_allclose(venv.env_method("physics_value", "dof_damping", "door_hinge"),
                               np.array(venv.env_method("get_parameters"))[:, k])


class _Spring(gym.Env):
    """A one-parameter env that is not the door: a spec'd env is all the wrapper needs."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (1,), np.float32)
    action_space = gym.spaces.Box(-1, 1, (1,), np.float32)

    def __init__(self, spec):
        self.model_spec, self.applied = spec, []

    def set_parameters(self, x):
        self.applied.append(np.array(x))

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(1, np.float32), {}

    def step(self, action):
        return np.zeros(1, np.float32), 0.0, False, False, {}


def test_domain_randomisation_wraps_any_env_with_a_model_spec():
    spec = ModelSpec.from_dict({"task": "door", "effects": {"hinge_damping": {"damping": {"mean": 1.0, "std": 0.5}}}},
                               source="spring.yaml")
    env = DomainRandomization(_Spring(spec))
    env.reset(seed=3)
    env.reset()
    draws = np.array(env.unwrapped.applied)
    assert draws.shape == (2, 1) and draws[0, 0] != draws[1, 0] and (draws > 0).all()  # inside physical bounds
    again = DomainRandomization(_Spring(spec))
    again.reset(seed=3)
    np.testing.assert_array_equal(again.unwrapped.applied[0], draws[0])
    with pytest.raises(TypeError, match="model_spec"):
        DomainRandomization(gym.make("CartPole-v1"))
    box = DomainRandomization(_Spring(spec), box=2.0)  # the stress check's draws: uniform over 1.0 +- 1.0
    for s in range(200):
        box.reset(seed=s)
    d = np.array(box.unwrapped.applied)[:, 0]
    assert d.min() >= 0.0 and d.max() <= 2.0 and abs(np.mean(d > 1.75) - 0.125) < 0.06


def test_algorithm_registry_offers_ppo_dqn_td3_sac_and_checks_the_action_space(tmp_path):
    assert {"ppo", "dqn", "td3", "sac"} <= set(algorithms.ALGORITHMS)
    with pytest.raises(ValueError, match="'dqn' needs a discrete action space"):
        algorithms.train(algorithms.TrainConfig(algorithm="dqn", hyper={"total_timesteps": 10, "learning_starts": 0,
                                                                        "batch_size": 8, "buffer_size": 100}))
    with pytest.raises(ValueError, match="unknown field 'n_step'"):
        algorithms.TrainConfig(hyper={"n_step": 3}).algo_config()


@pytest.mark.parametrize("name", ["td3", "sac"])
def test_off_policy_algorithms_train_on_the_door(name, tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # where SB3's default logger would make a folder
    cfg = algorithms.TrainConfig(algorithm=name, env={"max_steps": 20},
                                 hyper={"total_timesteps": 60, "learning_starts": 20, "batch_size": 16, "buffer_size": 200})
    model, curve = algorithms.train(cfg)
    assert model.num_timesteps >= 60 and curve and {"return_mean", "length_mean", "success_rate"} <= set(curve[-1])
    assert not list(tmp_path.glob("SB3-*")), "a training left an SB3 log folder in the temp dir"


def _params(model):
    return {k: v.detach().numpy().copy() for k, v in model.policy.state_dict().items()}


def test_ppo_on_the_fast_env_trains_the_reference_policy_and_round_trips_save_load(tmp_path, init_spec):
    hyper = {"total_timesteps": 256, "n_envs": 2, "n_steps": 64, "batch_size": 64, "n_epochs": 2}
    base = dict(spec=init_spec.to_dict(), env={"max_steps": 30}, hyper=hyper, seed=4)
    fast, curve = algorithms.train(algorithms.TrainConfig(**base, fast=True))
    ref, ref_curve = algorithms.train(algorithms.TrainConfig(**base, fast=False))
    for k, v in _params(ref).items():
        np.testing.assert_array_equal(_params(fast)[k], v, err_msg=k)
    strip = [{k: v for k, v in c.items() if k != "wall_s"} for c in curve]
    assert strip == [{k: v for k, v in c.items() if k != "wall_s"} for c in ref_curve] and strip
    assert {"max_angle_deg_mean", "steps_to_max_mean"} <= set(strip[-1])

    path = algorithms.save(fast, tmp_path / "p.zip")
    loaded = algorithms.load(path)
    for k, v in _params(fast).items():
        np.testing.assert_array_equal(_params(loaded)[k], v, err_msg=k)
    env = envs.make(envs.DOOR_ID, init_spec, {"max_steps": 10})
    a, b = evaluate(fast, env, n_runs=2, seed=9), evaluate(str(path), env, n_runs=2, seed=9)
    np.testing.assert_array_equal(a.ret, b.ret)
    assert list(a.info) == list(env.unwrapped.info_keys) and (a.length == 10).all() | a.info["lost_knob"].any()
    assert set(a.summary()) >= {"success", "return_mean", "length_mean", "max_angle_deg_mean"}


def test_rl_imports_no_method_package_nor_gap_nor_cli():
    for f in (ROOT / "src" / "realgap" / "rl").glob("*.py"):
        found = re.findall(r"^\s*(?:from|import) realgap\.(droid|gap|cli|sewing|bottleneck|tactile)\b", f.read_text(), re.M)
        assert not found, (f.name, found)


def test_an_ensemble_acts_as_the_mean_of_its_members_and_refuses_a_missing_one(tmp_path):
    from realgap.rl import ensemble

    class Fixed:  # a policy with one action whatever it sees
        def __init__(self, a):
            self.a = np.asarray(a, np.float32)

        def predict(self, obs, deterministic=True):
            return self.a.copy(), None

    team = ensemble.Ensemble([Fixed([0.0, 1.0]), Fixed([1.0, -1.0]), Fixed([0.5, 3.0])])
    action, _ = team.predict(np.zeros(4), deterministic=True)
    assert np.allclose(action, [0.5, 1.0]) and action.dtype == np.float32 and len(team) == 3
    paths = ensemble.member_paths(tmp_path, "B3", 3)
    assert [p.name for p in paths] == ["B3.zip", "B3.1.zip", "B3.2.zip"]  # member 0 where one student was
    for p in paths[:2]:
        p.write_text("x")
    with pytest.raises(FileNotFoundError, match=r"expected 3 members, missing .*B3\.2\.zip"):
        ensemble.load(tmp_path, "B3", 3, lambda p: Fixed([0.0]))
    assert len(ensemble.load(tmp_path, "B3", 2, lambda p: Fixed([0.0]))) == 2
    with pytest.raises(ValueError, match="at least one"):
        ensemble.Ensemble([])
