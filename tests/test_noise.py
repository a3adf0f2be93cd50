"""The noise floor without repeated trials (`realgap.gap.noise`), checked against known noise."""

import numpy as np
import pytest

from realgap.gap.noise import noise_floor_of
from realgap.gap.reality import Noise, Reality, reality_spec
from realgap.gap.sensitivity import noise_floor
from realgap.sim.excitation import make_excitation
from realgap.sim.modes import comparison_mode
from realgap.sim.scene import load_model
from realgap.spec import with_values


def _band_limited(t, rng, channels=3, f_max=5.0, amp=10.0):
    """Sum of sinusoids below f_max Hz, amplitude ~amp: what a smooth motion's torque looks like."""
    f = rng.uniform(0.2, f_max, (channels, 12))
    ph = rng.uniform(0, 2 * np.pi, (channels, 12))
    return amp * np.sin(2 * np.pi * f[None] * t[:, None, None] + ph[None]).mean(axis=2)


@pytest.mark.parametrize("jitter", [0.0, 0.4])
@pytest.mark.parametrize("sigma", [0.01, 0.05, 0.3])
def test_white_noise_of_known_sigma_on_a_band_limited_signal(sigma, jitter):
    rng = np.random.default_rng(int(sigma * 1000) + int(jitter * 10))
    dt = 0.005  # 200 Hz, the inverse-dynamics comparison grid
    t = np.arange(4000) * dt + rng.uniform(-jitter, jitter, 4000) * dt  # irregular when jitter > 0
    clean = _band_limited(t, rng)
    y = clean + rng.normal(0, sigma, clean.shape)
    nf = noise_floor_of(y[None], t)
    assert nf.method == "high_pass"
    assert nf.sigma == pytest.approx(sigma, rel=0.1)
    assert all(s == pytest.approx(sigma, rel=0.15) for s in nf.per_channel)
    assert 0 < nf.rel_error < 0.1
    # the reported standard error is honest: the estimate is within 4 of them
    assert abs(nf.sigma - sigma) < 4 * nf.rel_error * sigma + 0.02 * sigma


def test_sparse_steps_and_gaps_do_not_inflate_the_estimate():
    rng = np.random.default_rng(0)
    t = np.arange(6000) * 0.005
    t = np.delete(t, np.r_[1000:1040, 3000:3003])  # gaps: the masked samples of a comparison grid
    clean = _band_limited(t, rng) + 1.0 * np.sign(np.sin(2 * np.pi * 0.3 * t))[:, None]  # friction-like steps
    y = clean + rng.normal(0, 0.05, clean.shape)
    nf = noise_floor_of(y[None], t)
    assert nf.sigma == pytest.approx(0.05, rel=0.1)


def test_coloured_noise_is_reported_as_not_white():
    rng = np.random.default_rng(3)
    t = np.arange(4000) * 0.005
    clean = _band_limited(t, rng)
    white = rng.normal(0, 0.05, clean.shape)
    assert not noise_floor_of((clean + white)[None], t).notes
    coloured = white.copy()
    for k in range(1, len(t)):  # AR(1): a sensor with its own low-pass
        coloured[k] = 0.8 * coloured[k - 1] + 0.6 * white[k]
    nf = noise_floor_of((clean + coloured)[None], t)
    assert nf.sigma < 0.8 * coloured.std() and "not look white" in nf.notes[0]


def test_no_noise_gives_a_floor_far_below_the_signal():
    t = np.arange(2000) * 0.005
    nf = noise_floor_of(_band_limited(t, np.random.default_rng(1))[None], t)
    assert nf.sigma < 1e-3


def test_too_short_a_record_says_so():
    nf = noise_floor_of(np.zeros((1, 10, 2)), np.arange(10.0))
    assert not np.isfinite(nf.sigma) and nf.notes


def test_repeated_trials_keep_the_spread_and_it_agrees_with_the_high_pass_estimate():
    """Cross-check on the arm stand-in: 3 repeated trials with friction (stick-slip transients in
    the measured torque) and the default torque noise 0.05 N·m."""
    m = Reality(with_values(reality_spec("arm"), ["joint_friction=0.5"]), noise=Noise(), seed=2).measure(
        make_excitation(load_model("arm")), n_trials=3)
    obs = comparison_mode(m).observed
    nf = noise_floor_of(obs.y, obs.t)
    assert nf.method == "trial_spread" and nf.sigma == noise_floor(obs.y)  # unchanged, bit for bit
    assert nf.cross_check == pytest.approx(nf.sigma, rel=0.05)
    assert nf.sigma == pytest.approx(0.05, rel=0.05)
    single = noise_floor_of(obs.y[:1], obs.t)
    assert single.method == "high_pass" and single.sigma == pytest.approx(nf.sigma, rel=0.1)
    # trials that are not repetitions: their spread is motion, not noise
    assert noise_floor_of(obs.y, obs.t, repeated=False).method == "high_pass"
