import copy

import mujoco
import numpy as np

from realgap.spec import ModelSpec
from realgap.sim.replay import Replayer
from realgap.sim.scene import load_model


def test_scene_is_panda_class():
    m = load_model("door")
    assert [m.joint(i).name for i in range(7)] == [f"joint{i}" for i in range(1, 8)]
    # published inertial parameters (Gaz et al. 2019), e.g. link 4
    assert abs(m.body("link4").mass[0] - 3.587895) < 1e-6
    assert m.opt.timestep == 0.001


def test_every_tab51_parameter_changes_its_own_simulation(droid_params, demo_a):
    """Each free element lands in the MjModel of exactly the simulation that sampled it."""
    spec = ModelSpec.from_dict(droid_params["model"])
    rep = Replayer(spec, demo_a, nthread=1)
    base = rep.models(spec.mean()[None])[0]
    for k, name in enumerate(spec.free_names):
        x = spec.mean().copy()
        x[k] += 0.5 * spec.std()[k]
        m = rep.models(x[None])[0]
        changed = [f for f in ("body_mass", "dof_damping", "dof_frictionloss", "jnt_stiffness", "geom_friction")
                   if not np.array_equal(getattr(m, f), getattr(base, f))]
        assert changed, f"{name} did not change the model"
    rep.close()


def test_batched_replay_matches_plain_mj_step(droid_params, demo_a):
    """The rollout path against a plain Python loop of mj_step on the same model (reference)."""
    spec = ModelSpec.from_dict(droid_params["model"])
    rep = Replayer(spec, demo_a, nthread=2)
    X = spec.sample(np.random.default_rng(0), 3)
    sig = rep.simulate(X)
    m = rep.models(X[1:2])[0]
    d = mujoco.MjData(m)
    mujoco.mj_setState(m, d, rep.initial_state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    tau = np.empty((300, 7))
    adr = m.sensor("tau1").adr[0]
    for k in range(300):
        d.ctrl[:] = rep.ctrl[k]
        mujoco.mj_step(m, d)
        tau[k] = d.sensordata[adr:adr + 7]
    np.testing.assert_allclose(sig["tau"][1, :300], tau, atol=1e-9)
    rep.close()


def test_demo_opens_the_door_in_the_nominal_model(droid_params, demo_a):
    spec = ModelSpec.from_dict(droid_params["model"])
    rep = Replayer(spec, demo_a)
    sig = rep.simulate(spec.mean()[None])
    rep.close()
    assert np.rad2deg(sig["door_angle"][0, -1, 0]) > 30.0
    assert np.linalg.norm(sig["knob_offset"][0, -1]) < 0.02  # still holding the knob
