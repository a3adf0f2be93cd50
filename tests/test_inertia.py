"""Link inertia in log-Cholesky coordinates, the inverse-dynamics regressor, and linear
identification of inertial parameters with base-parameter detection (task `arm`)."""

import dataclasses

import mujoco
import numpy as np
import pytest

from realgap.effects import inertia as inr
from realgap.gap.linear import linear_fit
from realgap.gap.reality import Noise, Reality
from realgap.sim.excitation import ExcitationConfig, make_excitation
from realgap.sim.modes import comparison_mode
from realgap.sim.scene import load_model
from realgap.spec import add_effect, plain_spec, with_values
from realgap.tasks import get_task

ARM = get_task("arm")
EFFECT = ARM.effect("link_inertia")
NOMINAL = np.stack([np.array(EFFECT.param(p).nominal) for p in inr.THETA], axis=1)  # (7 links, 10)


def _values(param: str, offsets: dict[int, float]) -> str:
    """`link_inertia.PARAM=...` with the nominal of every link, offset on the links given (0 = link1)."""
    v = np.array(EFFECT.param(param).nominal)
    for k, d in offsets.items():
        v[k] += d
    return f"link_inertia.{param}=" + ",".join(f"{x:.9g}" for x in v)


def _measure(hidden, duration=4.0, still: tuple[int, ...] = ()):
    """Noise-free stand-in log of the excitation; joints in `still` held at their centre."""
    cmd = make_excitation(load_model(ARM), ExcitationConfig(duration=duration, seed=3), joints=ARM.joints)
    if still:
        q = cmd.q_cmd.copy()
        q[:, list(still)] = q[:1, list(still)]
        cmd = dataclasses.replace(cmd, q_cmd=q)
    spec = with_values(plain_spec("arm"), list(hidden))
    return Reality(spec, noise=Noise(tau=0.0, q=0.0, dq=0.0)).measure(cmd, n_trials=1)


def test_every_log_cholesky_sample_is_a_valid_body_and_the_scene_is_the_nominal():
    rng = np.random.default_rng(0)
    theta = NOMINAL + rng.normal(0.0, 0.5, NOMINAL.shape)
    pi = inr.pi_from_theta(theta)
    assert np.all(np.linalg.eigvalsh(inr.pseudo_inertia(pi)) > 0)  # positive definite pseudo-inertia
    back = np.array([inr.theta_from_pi(p)[0] for p in pi])
    assert np.allclose(back, theta, atol=1e-7)
    model = load_model(ARM)
    links = [model.body(b).id for b in EFFECT.params[0].labels]
    assert np.allclose(inr.pi_from_model(model, links), inr.pi_from_theta(NOMINAL), atol=1e-12)
    # applied through the model: MuJoCo gets principal moments that satisfy the triangle inequality
    EFFECT.apply(model, {p: theta[:, k] for k, p in enumerate(inr.THETA)})
    I = np.sort(model.body_inertia[links], axis=1)
    assert np.all(I[:, 0] + I[:, 1] >= I[:, 2] - 1e-12)
    assert np.allclose(inr.pi_from_model(model, links), pi, atol=1e-10)


def test_the_regressor_torque_is_mj_inverse_for_any_inertial_parameters():
    m = _measure([], duration=2.0)
    mode = comparison_mode(m)
    spec = add_effect(add_effect(plain_spec("arm"), "link_inertia"), "joint_armature")
    sim = mode.simulator(spec)
    X = spec.sample(np.random.default_rng(1), 3)
    fast = sim.simulate(X)["tau"]
    slow = np.stack([sim._loop(model) for model in sim.models(X)])  # the plain per-sample mj_inverse
    assert sim._fast and np.abs(fast - slow).max() < 1e-9 * np.abs(slow).max()


def test_linear_identification_recovers_hidden_com_offsets_noise_free():
    """Torques of the model itself with COM offsets on two links (noise-free and free of filter
    error), identified from the published arm: the offsets come back and the fit is exact."""
    mode = comparison_mode(_measure([]))
    # offsets on links whose first moments the excitation identifies one by one (see the base test)
    truth = with_values(plain_spec("arm"), [_values("com_x", {4: 0.03, 6: -0.02}), _values("com_y", {6: 0.025})])
    y = mode.simulator(truth).simulate(np.zeros((1, 0)))["tau"]
    spec = add_effect(plain_spec("arm"), "link_inertia")
    fit = linear_fit(mode.simulator(spec), y, sigma=1e-4)  # no noise: the data outweigh the prior
    assert fit.linear.all() and fit.rmse_after < 1e-3 * fit.rmse_before, (fit.rmse_before, fit.rmse_after)
    # what the torques determine of an offset COM is the first moment m*c (the mass alone is only
    # identified in combinations), so the first moments are compared
    est = inr.pi_from_theta(np.stack([fit.x[[spec.free_names.index(f"link_inertia.{p}[link{k}]") for p in inr.THETA]]
                                      for k in (5, 7)]))
    true_theta = NOMINAL[[4, 6]].copy()
    true_theta[:, 1] += (0.03, -0.02)
    true_theta[1, 2] += 0.025
    true = inr.pi_from_theta(true_theta)
    assert np.allclose(est[0, 1], true[0, 1], atol=1e-4) and np.allclose(est[1, 1:3], true[1, 1:3], atol=1e-4)
    assert abs(est[0, 1] - inr.pi_from_theta(NOMINAL[4])[1]) > 300 * 1e-4  # the offset is far above the tolerance
    assert {"link5.mcx", "link7.mcx", "link7.mcy"} <= set(fit.base["identified_alone"])


def test_base_parameters_when_one_link_is_not_excited():
    """Joint 1 held still: link 1 then never moves, and its only parameter the torques ever see,
    its inertia about the base axis (through ddq1, summed with the links above), drops out. The
    rank falls and link1.Izz leaves the identified combinations; its mass and first moments act
    along the vertical axis and are never seen, moving or not."""
    spec = add_effect(plain_spec("arm"), "link_inertia")
    base = {}
    for still in ((), (0,)):
        mode = comparison_mode(_measure([], duration=3.0, still=still))
        base[still] = linear_fit(mode.simulator(spec), mode.observed.tau, sigma=0.05).base
    moving, held = base[()], base[(0,)]
    assert held["rank"] < moving["rank"] < moving["parameters"]

    def in_combination(b, name):
        return any(name in (c["base"], *c["with"]) for c in b["combinations"])

    assert in_combination(moving, "link1.Izz")
    assert not in_combination(held, "link1.Izz") and "link1.Izz" not in held["identified_alone"]
    for b in (moving, held):
        assert {"link1.m", "link1.mcx", "link1.mcy", "link1.mcz"} <= set(b["no_effect"])
        assert not in_combination(b, "link1.m")
    assert {"link7.mcx", "link7.mcy"} <= set(moving["identified_alone"])


def test_a_sensor_gain_times_the_rest_is_found_by_relinearising():
    """The torque is affine in a gain and in an offset and friction one at a time, not in their
    products: the linear solve is repeated at its estimate until the model agrees with it."""
    mode = comparison_mode(_measure([], duration=2.0))
    truth = with_values(plain_spec("arm"), ["joint_friction.frictionloss=0.4", "sensor_bias.bias=0.2",
                                            "sensor_gain.gain=1.05"])
    y = mode.simulator(truth).simulate(np.zeros((1, 0)))["tau"]
    spec = plain_spec("arm")
    for name in ("joint_friction", "sensor_bias", "sensor_gain"):
        spec = add_effect(spec, name)
    fit = linear_fit(mode.simulator(spec), y, sigma=1e-3)
    assert fit.linear.all() and fit.rmse_after < 1e-3 * fit.rmse_before, (fit.rmse_before, fit.rmse_after)
    got = dict(zip(spec.free_names, fit.x))
    assert got["sensor_gain.gain[joint2]"] == pytest.approx(1.05, abs=1e-3)
    assert got["joint_friction.frictionloss[joint2]"] == pytest.approx(0.4, abs=1e-2)


def test_least_squares_takes_a_first_step_on_log_cholesky_inertias():
    """The Gauss-Newton step along the inertias' poorly seen directions is tens of prior widths,
    where the exponential map is far from linear: none of the usual dampings lowers the objective
    at the start, and the fit used to stop there with nothing moved. Heavier dampings are tried
    at the start, so a gain the spec lacks, absorbed by every link's inertia, is still fitted."""
    from realgap.gap.leastsq import map_fit

    mode = comparison_mode(_measure([], duration=1.5))
    truth = with_values(plain_spec("arm"), ["sensor_gain.gain=1.16,0.84,1.16,0.84,1.16,0.84,1.16"])
    y = mode.simulator(truth).simulate(np.zeros((1, 0)))["tau"][0]
    spec = add_effect(plain_spec("arm"), "link_inertia")
    x, _, hist = map_fit(mode.simulator(spec), y, 0.05, iters=1)
    assert len(hist) == 2 and hist[1] < 0.95 * hist[0], hist  # before: [792473] and x at the prior
