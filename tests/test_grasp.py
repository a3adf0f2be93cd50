"""Task grasp: the hand scene with the instrumented fingertips, the cost Eq. 6.2, the expert stage."""

import json
from importlib import resources

import mujoco
import numpy as np
import pytest

from realgap.rl.mppi import advance
from realgap.tactile import grasp as G
from realgap.tactile import grasp_scene as GS
from realgap.tactile import grasp_stage as ST
from realgap.tactile.grasp_cost import GraspCost, Layout, reward
from realgap.tasks import get_task


def test_task_is_registered_and_its_scene_is_the_generator_output():
    task = get_task("grasp")
    assert task.group_names == ["hand", "fingers", "object", "taxel"] and len(task.group("taxel").channels) == 144
    shipped = resources.files("realgap.sim").joinpath("scenes/tactile_hand.xml").read_text()
    assert shipped == GS.shipped_xml(), "regenerate it: python -m realgap.tactile.grasp_scene"
    model = mujoco.MjModel.from_xml_string(shipped)
    sensors = {model.sensor(i).name for i in range(model.nsensor)}
    assert {s for g in task.groups for s in g.sensors} <= sensors
    assert model.nu == 11 and [model.actuator(i).name for i in range(model.nu)] == list(GS.ACTUATORS)
    assert len(GS.TRAIN) == 4 and len(GS.TEST) == 6 and not {o.name for o in GS.TRAIN} & {o.name for o in GS.TEST}


def test_closing_the_fingers_presses_both_pads_and_lifting_lowers_the_cost():
    obj = GS.TRAIN[1]
    model = GS.hand_model(obj)
    data = mujoco.MjData(model)
    L = Layout.of(model)
    a = np.zeros(model.nu)
    a[[GS.ACTUATORS.index(f"{f}_j1") for f in GS.FINGERS]] = -0.35  # open
    s0 = advance(model, data, a, 100)[-1]
    cost = GraspCost(L, s0[L.hand].copy(), s0[L.obj].copy())
    open_terms = cost.terms(s0)
    assert open_terms["tactile"] == 5.0 and np.all(s0[L.index_taxels] == 0)  # no contact: "reads nothing"
    a[[GS.ACTUATORS.index(f"{f}_j1") for f in GS.FINGERS]] = 0.6  # close
    s1 = advance(model, data, a, 300)[-1]
    closed = cost.terms(s1)
    assert (s1[L.index_taxels] > 0.01).sum() >= 5 and (s1[L.thumb_taxels] > 0.01).sum() >= 5
    assert closed["tactile"] < -2.0 and closed["hand"] < open_terms["hand"]
    obj_id = model.geom("object").id  # the object's torsional friction acts in its contacts (condim 4)
    dims = {int(data.contact.dim[i]) for i in range(data.ncon) if obj_id in data.contact.geom[i]}
    assert dims == {4}
    # the expert's rigid-pad planning model takes this state over by joint name and reads the same grasp
    pm = GS.planning_model(obj)
    assert pm.nv == model.nv - 144 and pm.opt.timestep == 2 * GS.TIMESTEP
    pd = G.StateMap(model, pm)(data)
    mujoco.mj_forward(pm, pd)
    Lp = Layout.of(pm)
    for part in ("hand", "obj", "index_tip", "thumb_tip"):
        assert np.allclose(pd.sensordata[getattr(Lp, part)], s1[getattr(L, part)], atol=1e-3)
    assert GraspCost(Lp, s0[L.hand].copy(), s0[L.obj].copy()).terms(pd.sensordata)["tactile"] < -2.0
    a[2] = 0.07  # lift the base 7 cm
    s2 = advance(model, data, a, 600)[-1]
    lifted = cost.terms(s2)
    assert s2[L.obj][2] - s0[L.obj][2] > 0.05  # the grasp holds the object
    assert lifted["lift_object"] < -10.0 and cost(None, s2) < cost(None, s1) < cost(None, s0)
    assert reward(cost(None, s2)) == pytest.approx(5 - cost(None, s2) / 10)


def test_success_needs_the_lift_held_long_enough():
    dt = 0.01
    z = np.r_[np.zeros(50), np.full(101, 0.06), np.zeros(10)]
    assert G.success(z, 0.0, dt, lift=0.05, hold=1.0)
    z[100] = 0.04  # one dip breaks the hold into two halves
    assert not G.success(z, 0.0, dt, lift=0.05, hold=1.0)
    assert not G.success(np.full(200, 0.04), 0.0, dt, lift=0.05, hold=1.0)


def test_bad_inputs_are_refused_clearly(tmp_path):
    with pytest.raises(ValueError, match="test objects.*expected training objects"):
        ST.training_objects(["box_small", "sphere_small"])
    with pytest.raises(KeyError, match="unknown object 'teapot'"):
        GS.get_object("teapot")
    with pytest.raises(ValueError, match="box needs 3 positive sizes"):
        GS.Object("bad", "box", (0.02, 0.02), 0.1)
    with pytest.raises(ValueError, match="lacks parameters.*tc"):
        G.dynamics_from_omega(np.ones((72, 4)), ["mass", "stiffness", "damping", "gap"])
    with pytest.raises(ValueError, match="unknown.*'speed'"):
        ST.episode_from_params({"duration": 1.0, "speed": 2.0})
    bad = tmp_path / "transitions.npz"
    np.savez(bad, obs=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="transitions.npz: missing arrays.*actions"):
        ST.read_transitions(bad)


TINY = {"workers": 1, "expert": {"objects": ["sphere_mid"], "episodes": 2, "seed": 0, "taxel_scale": 0.05,
                                 "planning": {"model": "rigid", "timestep": 0.002, "execution_noise": 0.05},
                                 "mppi": {"samples": 4, "horizon": 2, "temperature": 0.1, "noise": 0.15,
                                          "smoothing": 0.6},
                                 "episode": {"duration": 0.12, "control": 0.04, "vision_error": 0.02, "workspace": 0.03,
                                             "open": -0.35, "lift": 0.05, "hold": 0.1}}}


def test_a_seen_belief_plans_on_the_vision_estimate_until_a_fingertip_touches():
    """Belief "seen": the planner's object sits at the vision estimate and Eq. 6.2 is about it until a
    taxel of the full scene reads a touch; then both are the true ones (and stay so)."""
    obj = GS.get_object("box_small")
    st = G.setup(obj, G.Episode(vision_error=0.02), np.random.default_rng(4))
    pm = GS.planning_model(obj, timestep=0.002)
    q = pm.jnt_qposadr[mujoco.mj_name2id(pm, mujoco.mjtObj.mjOBJ_JOINT, "object")]
    b = G.Belief("seen", st, pm, 0.05)
    shift = st.object_seen[:2] - st.object_true[:2]
    assert np.linalg.norm(shift) > 1e-3
    before = b(st.data).qpos[q:q + 2].copy()
    assert np.allclose(before, st.data.qpos[q:q + 2] + shift) and np.allclose(b.cost.object0, st.object_seen)
    sens = st.data.sensordata.copy()
    sens[st.layout.index_taxels] = 0.0
    b.update(sens)  # nothing touched yet
    assert not b.touched
    sens[st.layout.index_taxels[:2]] = 0.05  # one fingertip's two taxels fully activated
    b.update(sens)
    sens[:] = 0.0
    b.update(sens)  # latched
    assert b.touched and np.allclose(b(st.data).qpos[q:q + 2], st.data.qpos[q:q + 2])
    assert np.allclose(b.cost.object0, st.object_true)
    assert G.Belief("true", st, pm, 0.05).touched
    with pytest.raises(ValueError, match="belief"):
        G.Planning(belief="vision")


@pytest.mark.slow
def test_expert_stage_end_to_end_tiny(tmp_path):
    rep = ST.stage_expert(TINY, None, tmp_path / "data", tmp_path / "reports")
    tr = ST.read_transitions(tmp_path / "data" / "transitions.npz")
    n = 2 * 3
    assert tr["obs"].shape == tr["next_obs"].shape == (n, len(G.STATE_NAMES)) and tr["actions"].shape == (n, 12)
    for e in range(2):  # consecutive transitions chain within an episode; the episode ends done
        k = np.flatnonzero(tr["episode"] == e)
        assert np.array_equal(tr["next_obs"][k[:-1]], tr["obs"][k[1:]]) and tr["dones"][k].tolist() == [0, 0, 1]
    assert np.allclose(tr["rewards"], 5 - tr["costs"] / 10) and np.all(tr["actions"][:, -1] == 0)
    saved = json.loads((tmp_path / "reports" / "expert.json").read_text())
    assert saved["episodes"] == 2 and set(saved["objects"]) == {"sphere_mid"} and saved == json.loads(json.dumps(rep))
    # a failed run (a test object named) leaves the good outputs untouched
    before = (tmp_path / "reports" / "expert.json").read_bytes()
    with pytest.raises(ValueError, match="test objects"):
        ST.stage_expert({**TINY, "expert": {**TINY["expert"], "objects": ["box_tall"]}}, None,
                        tmp_path / "data", tmp_path / "reports")
    assert (tmp_path / "reports" / "expert.json").read_bytes() == before


class _Spaces:
    """A stand-in environment with the student's spaces (the grasp environment is not built yet)."""

    @staticmethod
    def make(low, high, n_obs):
        import gymnasium as gym

        class Env(gym.Env):
            observation_space = gym.spaces.Box(-np.inf, np.inf, (n_obs,), np.float32)
            action_space = gym.spaces.Box(low.astype(np.float32), high.astype(np.float32))

            def reset(self, seed=None, options=None):
                return np.zeros(n_obs, np.float32), {}

            def step(self, action):
                return np.zeros(n_obs, np.float32), 0.0, False, False, {}

        return Env()


def test_td3_buffer_seeding_puts_the_expert_transitions_in_the_buffer():
    from stable_baselines3 import TD3
    from stable_baselines3.common.vec_env import DummyVecEnv

    from realgap.rl.seeding import replay_seed, seed_buffer

    model = GS.hand_model(GS.TRAIN[0])
    low, high = np.r_[model.actuator_ctrlrange[:, 0], 0.0], np.r_[model.actuator_ctrlrange[:, 1], 1.0]
    rng = np.random.default_rng(0)
    n, n_obs = 7, len(G.STATE_NAMES)
    tr = {"obs": rng.normal(size=(n, n_obs)), "actions": rng.uniform(low, high, (n, 12)), "rewards": rng.normal(size=n),
          "next_obs": rng.normal(size=(n, n_obs)), "dones": np.r_[np.zeros(n - 1), 1.0]}
    venv = DummyVecEnv([lambda: _Spaces.make(low, high, n_obs)] * 2)
    td3 = TD3("MlpPolicy", venv, buffer_size=100, learning_starts=0, seed=0, device="cpu",
              policy_kwargs={"net_arch": [8]})
    replay_seed({**tr, "timeouts": tr["dones"]}, timeouts_key="timeouts")(td3)
    buf = td3.replay_buffer
    assert buf.pos == 4  # 7 transitions in rows of 2 environments, the last row completed by the first
    stored = buf.observations[:4].reshape(-1, n_obs)[:n]
    assert np.allclose(stored, tr["obs"])
    assert np.allclose(buf.next_observations[:4].reshape(-1, n_obs)[:n], tr["next_obs"])
    actions = td3.policy.unscale_action(buf.actions[:4].reshape(-1, 12)[:n])
    assert np.allclose(actions, tr["actions"], atol=1e-5) and np.all(np.abs(buf.actions[:4]) <= 1 + 1e-6)
    assert np.allclose(buf.rewards[:4].ravel()[:n], tr["rewards"]) and buf.dones[:4].ravel()[n - 1] == 1
    assert buf.timeouts[:4].ravel()[n - 1] == 1  # a time limit, not a terminal state
    td3.learn(total_timesteps=4)  # the learner then adds its own steps after the expert's
    assert buf.pos == 6 and np.allclose(buf.observations[:4].reshape(-1, n_obs)[:n], tr["obs"])
    with pytest.raises(ValueError, match="actions has shape"):
        seed_buffer(td3, tr["obs"], tr["actions"][:, :11], tr["rewards"], tr["next_obs"], tr["dones"])
