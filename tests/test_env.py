"""The door-opening Gymnasium environment, its domain randomisation, and the droid policy stages end to end."""

import json

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

from realgap.rl.door import DoorOpenEnv
from realgap.rl.envs import DOOR_ID as ENV_ID
from realgap.rl.randomisation import DomainRandomization
from realgap.gap.reality import reality_spec
from realgap.spec import ModelSpec

@pytest.fixture(scope="module")
def init_spec(fresh_droid_params):
    return ModelSpec.from_dict(fresh_droid_params()["model"], source="params.yaml:droid.model")


def test_registered_env_steps_with_thesis_spaces(init_spec):
    env = gym.make(ENV_ID, spec=init_spec)
    obs, info = env.reset(seed=3)
    assert obs.shape == (24,) and env.action_space.shape == (9,)
    rng = np.random.default_rng(0)
    for _ in range(25):
        obs, r, term, trunc, info = env.step(rng.uniform(-1, 1, 9).astype(np.float32))
        assert np.isfinite(obs).all() and np.isfinite(r)
        assert all(np.isfinite(v) for v in info["reward_terms"].values())
        assert set(info["reward_terms"]) >= {"door", "ori", "slip"}
        if term or trunc:
            obs, info = env.reset()
    env.close()


def test_closing_and_pulling_opens_the_door():
    """A hand-made policy (close the fingers, then move joint targets along the demonstrated pull)
    opens the door: the task is reachable with the action scale and episode length chosen."""
    from realgap.sim.demo import DemoConfig, make_demo

    demo = make_demo(DemoConfig())
    env = DoorOpenEnv(reality_spec("door"), {"start_noise": 0.0, "max_steps": 200})
    env.reset(seed=0)
    # the demonstration's pull phase, resampled at the control rate
    t0 = DemoConfig.hold + DemoConfig.approach + DemoConfig.close
    ts = t0 + np.arange(0, DemoConfig.pull, 0.02)
    path = np.stack([np.interp(ts, demo.t, demo.q_cmd[:, j]) for j in range(7)], 1)
    info = {}
    for k in range(180):
        a = np.zeros(9)
        a[7:] = max(-1.0, 0.75 - 0.2 * k)  # close the fingers over 10 steps
        if k >= 10:  # after the fingers closed, follow the path
            goal = path[min(k - 10, len(path) - 1)]
            a[:7] = np.clip((goal - env.target) / env.cfg.action_scale, -1, 1)
        *_, info = env.step(a)
    assert info["max_angle_deg"] > 30.0 and not info["lost_knob"]


def make_env(spec, config=None):
    return DomainRandomization(DoorOpenEnv(spec, config))


def test_randomisation_changes_each_environment_physics(init_spec):
    venv = DummyVecEnv([lambda: make_env(init_spec) for _ in range(3)])
    venv.seed(11)
    venv.reset()
    x = np.array(venv.env_method("get_parameters"))
    assert x.shape == (3, len(init_spec.free_names))
    assert np.linalg.norm(x[0] - x[1]) > 0 and np.linalg.norm(x[1] - x[2]) > 0  # per-environment streams
    k = init_spec.free_names.index("hinge_damping.damping")
    damping = venv.env_method("physics_value", "dof_damping", "door_hinge")
    np.testing.assert_allclose(damping, x[:, k])  # the sampled value is in the simulated model
    lo, hi = init_spec.bounds()
    assert np.all((x >= lo) & (x <= hi))
    venv.reset()
    assert not np.allclose(np.array(venv.env_method("get_parameters")), x)  # new draw at every reset
    # the setter goes through env_method: a narrow distribution far from Phi_init
    narrow = init_spec.with_distribution(init_spec.mean() * 0.5, np.diag((1e-6 * init_spec.mean()) ** 2))
    venv.env_method("set_spec", narrow)
    venv.reset()
    np.testing.assert_allclose(np.array(venv.env_method("get_parameters")), np.tile(init_spec.mean() * 0.5, (3, 1)),
                               rtol=1e-4)
    venv.close()


def test_same_seed_same_draws(init_spec):
    a, b = DomainRandomization(DoorOpenEnv(init_spec)), DomainRandomization(DoorOpenEnv(init_spec))
    a.reset(seed=5)
    b.reset(seed=5)
    np.testing.assert_array_equal(a.unwrapped.get_parameters(), b.unwrapped.get_parameters())


def test_wrapper_refuses_a_spec_with_other_parameters(init_spec):
    env = DomainRandomization(DoorOpenEnv(init_spec))
    with pytest.raises(ValueError, match="free parameters"):
        env.set_spec(ModelSpec.from_dict({"task": "door", "effects": {"hinge_damping": {"damping": {"mean": 1, "std": 1}}}},
                                         source="other.yaml"))


def test_environment_refuses_other_tasks_and_bad_config(init_spec):
    with pytest.raises(ValueError, match="task 'arm'"):
        DoorOpenEnv(ModelSpec.from_dict({"task": "arm", "effects": {}}, source="arm.yaml"))
    with pytest.raises(ValueError, match="unknown field 'substep'"):
        DoorOpenEnv(init_spec, {"substep": 10})
    with pytest.raises(ValueError, match="512"):
        DoorOpenEnv(init_spec, {"max_steps": 1000})


def test_ppo_learns_to_open_the_door(tmp_path, init_spec):
    """A short PPO run on the fixed mu_init model: the door opens further late in training than early."""
    from realgap.droid.policy import TrainJob, train

    job = TrainJob("mu_init", init_spec.with_fixed(init_spec.mean()).to_dict(), {}, {"total_timesteps": 20480},
                   seed=0, out=str(tmp_path / "p.zip"))
    res = train(job)
    curve = res["curve"]
    assert (tmp_path / "p.zip").exists() and len(curve) >= 10
    early = np.mean([c["angle_mean"] for c in curve[:3]])
    late = curve[-1]["angle_mean"]
    assert late > early + 5.0, (early, late)


def test_tiny_train_and_transfer_stages(tmp_path, droid_params, monkeypatch, stage_view):
    """droid-methods, -train and -transfer end to end on a tiny budget: every output, with the
    documented keys; each stage reads its params through its DVC stage's view (an undeclared key
    fails here) and is one MLflow run."""
    from realgap.droid.methods import stage_methods
    from realgap.droid.training import stage_train
    from realgap.droid.transfer import stage_transfer

    monkeypatch.setenv("REALGAP_MLFLOW", "1")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{tmp_path / 'mlflow.db'}")
    p = json.loads(json.dumps(droid_params))
    # in process, one PPO update each: what is checked here is the stages' outputs, not learning
    # (test_ppo_learns_to_open_the_door), and spawned workers' imports cost more than the training
    p["policy"].update(eval_runs=2, knob_shifts=[-0.05], workers=1, seeds=1)
    p["policy"]["ppo"].update(total_timesteps=256, n_envs=2, n_steps=64, batch_size=64, n_epochs=1)
    models = tmp_path / "models"
    models.mkdir()
    init = ModelSpec.from_dict(p["model"], source="params")
    phi = init.with_distribution(init.mean(), np.diag((0.1 * init.std()) ** 2))  # a stand-in Phi*
    phi.save(models / "phi_door.yaml")
    (tmp_path / "rep").mkdir()
    (tmp_path / "rep" / "evaluate.json").write_text(json.dumps(
        {"datasets": {"door": {"identified": ["hinge_damping.damping", "hinge_friction.frictionloss"]}}}))
    methods = tmp_path / "methods"

    def v(stage):
        return stage_view(p, stage)

    stage_methods(v("droid-methods"), models, tmp_path / "rep", methods)
    train_metrics = stage_train(v("droid-train"), methods, tmp_path / "pol", tmp_path / "rep", progress=False)
    assert set(train_metrics) == {"DR_seed0", "DROID_noDR_seed0", "DROID_DR_seed0", "DROID_DR_cma_seed0",
                                  "DROID_DR_knob-5cm_seed0"}
    out = stage_transfer(v("droid-transfer"), methods, tmp_path / "pol", tmp_path / "rep")
    t = json.loads((tmp_path / "rep" / "transfer.json").read_text())
    assert set(t) == {"DR", "DROID_noDR", "DROID_DR", "DROID_DR_cma"}
    for m in t.values():
        assert {"sim_success", "real_success", "sim_angle_mean", "real_angle_mean", "real_steps_mean"} <= set(m)
        assert m["runs"] == 2 and m["success_gap"] == pytest.approx(m["sim_success"] - m["real_success"])
        assert m["real_success"] * m["runs"] in (0, 1, 2)  # a fraction of the runs
    assert "DROID_DR_knob-5cm" in out["generalisation"]
    for f in ("table_5_2.md", "transfer/fig5_6_angles.png", "transfer/learning_curves.png", "learning_curves.csv"):
        assert (tmp_path / "rep" / f).stat().st_size > 0
    import mlflow

    mlflow.set_tracking_uri(f"sqlite:///{tmp_path / 'mlflow.db'}")
    assert {"droid-methods", "droid-train", "droid-transfer"} <= set(mlflow.search_runs(experiment_names=["droid"])["tags.stage"])


def test_droid_dr_keeps_the_prior_where_the_torques_identify_nothing(init_spec):
    from realgap.droid.methods import prior_where_unidentified

    names = init_spec.free_names
    phi = init_spec.with_distribution(init_spec.mean() * 1.1, np.diag((0.01 * init_spec.std()) ** 2))
    ident = ["hinge_damping.damping", "joint_damping.damping[joint1]"]
    out = prior_where_unidentified(phi, init_spec, ident, widen=3.0)
    for k, n in enumerate(names):
        src, scale = (phi, 1.0) if n in ident else (init_spec, 3.0)
        assert out.mean()[k] == pytest.approx(src.mean()[k]), n
        assert out.std()[k] == pytest.approx(scale * src.std()[k]), n
    with pytest.raises(ValueError, match="unidentified_widen"):
        prior_where_unidentified(phi, init_spec, ident, widen=0.0)


def test_droid_dr_requires_the_widening(tmp_path, droid_params):
    """No silent default: params.yaml's value (3.0) or an error naming the field."""
    from realgap.droid.methods import method_specs, unidentified_widen

    assert unidentified_widen(droid_params) == droid_params["policy"]["unidentified_widen"]
    p = json.loads(json.dumps(droid_params))
    del p["policy"]["unidentified_widen"]
    with pytest.raises(ValueError, match="droid.policy.unidentified_widen' missing"):
        method_specs(p, tmp_path, tmp_path)


def test_method_specs_round_trip_exactly_and_unchanged_inputs_rewrite_identical_files(tmp_path, droid_params, init_spec):
    """droid-train's cache key is models/droid_methods: it must not change unless Phi* or the identified set does."""
    from realgap.droid.methods import METHODS, load_methods, method_specs, stage_methods

    models, rep = tmp_path / "models", tmp_path / "rep"
    models.mkdir(), rep.mkdir()
    rng = np.random.default_rng(1)
    A = rng.normal(size=(len(init_spec.free), len(init_spec.free)))
    cov = (A @ A.T + np.eye(len(A))) * 1e-4 * np.outer(init_spec.std(), init_spec.std())  # correlated, full
    init_spec.with_distribution(init_spec.mean() * 1.07, cov).save(models / "phi_door.yaml")
    evaluation = {"datasets": {"door": {"identified": ["hinge_damping.damping", "hinge_friction.frictionloss"]}}}
    (rep / "evaluate.json").write_text(json.dumps(evaluation))

    stage_methods(droid_params, models, rep, tmp_path / "a")
    loaded, direct = load_methods(tmp_path / "a"), method_specs(droid_params, models, rep)
    for m in METHODS:
        np.testing.assert_array_equal(loaded[m].mean(), direct[m].mean(), err_msg=m)
        np.testing.assert_array_equal(loaded[m].cov(), direct[m].cov(), err_msg=m)
        assert loaded[m].to_dict() == direct[m].to_dict(), m  # what a TrainJob carries
    # another dataset's result changes evaluate.json, not the main dataset's entry
    evaluation["datasets"]["door_poseb"] = {"identified": ["hinge_damping.damping"]}
    (rep / "evaluate.json").write_text(json.dumps(evaluation))
    stage_methods(droid_params, models, rep, tmp_path / "b")
    for m in METHODS:
        assert (tmp_path / "a" / f"{m}.yaml").read_bytes() == (tmp_path / "b" / f"{m}.yaml").read_bytes(), m

    (tmp_path / "b" / "DROID_DR.yaml").unlink()
    with pytest.raises(ValueError, match=r"missing DROID_DR\.yaml.*run droid-methods first"):
        load_methods(tmp_path / "b")


def test_observations_carry_the_specs_sensor_effects(init_spec):
    """An identified sensor bias or delay is what the policy sees, as the replay of measurements applies it."""
    from realgap.spec import with_values

    cfg = {"start_noise": 0.0}
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (12, 9)).astype(np.float32)

    def run(spec):
        env = DoorOpenEnv(spec, cfg)
        obs = [env.reset(seed=0)[0]]
        obs += [env.step(a)[0] for a in actions]
        return np.array(obs, float)

    plain = run(init_spec)
    bias = np.linspace(-3.0, 3.0, 7)
    biased = run(with_values(init_spec, ["sensor_bias.bias=" + ",".join(map(str, bias))]))
    np.testing.assert_allclose(biased[:, :14], plain[:, :14], atol=1e-6)  # the physics is untouched
    shift = (biased - plain)[:, 14:21]  # the torques' offset, in the observation's own scale
    scale = shift[0, -1] / bias[-1]
    assert scale > 0
    np.testing.assert_allclose(shift, np.broadcast_to(bias * scale, (13, 7)), atol=1e-5)

    delayed = run(with_values(init_spec, ["sensor_delay=0.04"]))  # two control steps of 20 ms
    np.testing.assert_allclose(delayed[2:, :21], plain[:-2, :21], atol=1e-6)
    np.testing.assert_allclose(delayed[:2, :7], np.broadcast_to(plain[0, :7], (2, 7)), atol=1e-6)  # first sample held
    np.testing.assert_allclose(delayed[:, 21:], plain[:, 21:], atol=1e-6)  # the camera's knob offset is not delayed
