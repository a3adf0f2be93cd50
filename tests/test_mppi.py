"""MPPI over batched rollouts (realgap.rl.mppi) on a toy task with a known optimum."""

import mujoco
import numpy as np
import pytest

from realgap.rl.mppi import MPPI, MPPIConfig, advance, get_state

# A 1-DoF slide pushed by a bounded motor; the optimum drives x to TARGET and stops there.
SLIDE = """<mujoco><option timestep="0.01"/><worldbody><body><joint name="x" type="slide" axis="1 0 0" damping="0.5"/>
<geom type="sphere" size="0.05" mass="1"/></body></worldbody>
<actuator><motor joint="x" ctrlrange="-1 1"/></actuator>
<sensor><jointpos joint="x"/><jointvel joint="x"/></sensor></mujoco>"""
TARGET = 0.5


def _cost(states, sens, actions):
    return (sens[..., 0] - TARGET) ** 2 + 0.01 * sens[..., 1] ** 2


def _episode(model, policy, steps=40, sub=5):
    data = mujoco.MjData(model)
    total = 0.0
    for _ in range(steps):
        sens = advance(model, data, policy(data), sub)
        total += float(_cost(None, sens[-1], None))
    return total, float(data.qpos[0])


def test_mppi_beats_random_and_zero_actions_with_one_rollout_per_planning_step():
    model = mujoco.MjModel.from_xml_string(SLIDE)
    cfg = MPPIConfig(samples=16, horizon=10, substeps=5, noise=0.5, seed=0)
    with MPPI(model, _cost, cfg) as mppi:
        calls = []
        inner = mppi._pool.rollout
        mppi._pool.rollout = lambda *a, **k: calls.append(1) or inner(*a, **k)
        c_mppi, x_end = _episode(model, mppi.step)
    rng = np.random.default_rng(0)
    c_rand = np.mean([_episode(model, lambda d: rng.uniform(-1, 1, 1))[0] for _ in range(3)])
    c_zero, _ = _episode(model, lambda d: np.zeros(1))
    assert len(calls) == 40  # one batched call per planning step, never one per sample or step
    assert c_mppi < 0.5 * c_rand and c_mppi < 0.5 * c_zero, (c_mppi, c_rand, c_zero)
    assert abs(x_end - TARGET) < 0.05


def test_samples_are_low_pass_filtered_with_the_stated_spread():
    model = mujoco.MjModel.from_xml_string(SLIDE)
    cfg = MPPIConfig(samples=4001, horizon=6, noise=0.1, smoothing=0.8, seed=1)
    mppi = MPPI(model, _cost, cfg)
    e = mppi.samples()[1:, :, 0] / mppi.sigma[0]  # plan is 0, bounds +-1 are 10 sigma away
    mppi.close()
    assert np.allclose(e.std(axis=0), 1.0, atol=0.06)
    lag1 = np.mean([np.corrcoef(e[:, k], e[:, k + 1])[0, 1] for k in range(5)])
    assert abs(lag1 - 0.8) < 0.05


def test_advance_matches_plain_steps():
    """The fast path (one rollout call) against the reference Python loop of mj_step."""
    model = mujoco.MjModel.from_xml_string(SLIDE)
    fast, ref = mujoco.MjData(model), mujoco.MjData(model)
    for a in (0.7, -0.3):
        advance(model, fast, np.array([a]), 25)
        ref.ctrl[:] = a
        for _ in range(25):
            mujoco.mj_step(model, ref)
    assert np.allclose(get_state(model, fast), get_state(model, ref), atol=1e-12)


@pytest.mark.parametrize("field, value, words", [("samples", 1, "samples"), ("temperature", 0.0, "temperature"),
                                                 ("smoothing", 1.0, "smoothing")])
def test_bad_settings_are_refused(field, value, words):
    with pytest.raises(ValueError, match=words):
        MPPIConfig(**{field: value})
    with pytest.raises(ValueError, match="unknown"):
        MPPIConfig.from_params({"samples": 8, "lambda": 1.0})


TWO = """<mujoco><worldbody><body><joint name="x" type="slide" axis="1 0 0"/><joint name="y" type="slide" axis="0 1 0"/>
<joint name="z" type="slide" axis="0 0 1"/><geom type="sphere" size="0.05" mass="1"/></body></worldbody>
<actuator><motor joint="x" ctrlrange="-1 1"/><motor joint="y" ctrlrange="-1 1"/><motor joint="z" ctrlrange="-1 1"/></actuator></mujoco>"""


def test_noise_along_a_basis_moves_its_actuators_together_and_leaves_the_rest():
    model = mujoco.MjModel.from_xml_string(TWO)
    basis = np.array([[1.0], [1.0], [0.0]])  # x and y together, z never
    with MPPI(model, lambda s, d, a: np.zeros(len(a)), MPPIConfig(samples=500, noise=0.1, seed=2), basis=basis) as mppi:
        e = mppi.samples()[1:] / mppi.sigma
    assert np.allclose(e[..., 0], e[..., 1]) and np.all(e[..., 2] == 0)
    assert abs(e[..., 0].std() - 1.0) < 0.05
    with pytest.raises(ValueError, match="one row per actuator"):
        MPPI(model, _cost, MPPIConfig(), basis=np.ones((2, 1)))


def test_flexion_synergy_closes_each_fingers_flexion_joints_together():
    from realgap.tactile import grasp as G
    from realgap.tactile import grasp_scene as GS

    b = G.synergy_basis("flexion")
    assert G.synergy_basis("none") is None and b.shape == (len(GS.ACTUATORS), len(GS.BASE) + len(GS.FINGERS))
    for f, col in zip(GS.FINGERS, b.T[len(GS.BASE):]):
        moved = {a for a, w in zip(GS.ACTUATORS, col) if w}
        assert moved == {f"{f}_j{i}" for i in (1, 2, 3)}
    with pytest.raises(ValueError, match="synergy"):
        G.Planning(synergy="pinch")
