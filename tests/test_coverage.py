"""Honest uncertainty (issue 17, item 4): sigma from the residual's own variance and effective
sample count; parameters the data do not pin down are flagged, their identified combination reported."""

import numpy as np
import pytest

from realgap.gap.uncertainty import autocorr_time, combinations, posterior


def _ar1(rng, n, rho, size=1):
    from scipy.signal import lfilter

    return lfilter([np.sqrt(1 - rho**2)], [1.0, -rho], rng.standard_normal((n, size)), axis=0)


def test_autocorrelation_time_of_white_and_of_correlated_noise():
    rng = np.random.default_rng(0)
    assert autocorr_time(rng.standard_normal(4000)) == pytest.approx(1.0, abs=0.2)
    # AR(1) with rho 0.9: tau = (1 + rho) / (1 - rho) = 19
    assert autocorr_time(_ar1(rng, 20000, 0.9)[:, 0]) == pytest.approx(19.0, rel=0.25)


def test_two_sigma_covers_the_truth_under_autocorrelated_noise_where_white_noise_sigma_does_not():
    """A linear model with smooth regressors and AR(1) residuals: the white-noise Laplace sigma is
    too narrow by sqrt(tau); the effective-sample sigma covers the truth about 95 % of the time."""
    rng = np.random.default_rng(1)
    T, C = 3000, 2
    t = np.linspace(0, 6, T)
    A = np.column_stack([np.sin(t), np.cos(0.7 * t), t / 6]).repeat(C, 0).reshape(T * C, 3)
    truth = np.array([1.0, -0.5, 0.3])
    prior_sd = np.ones(3)
    hit, hit_white = np.zeros(3), np.zeros(3)
    runs = 200
    for _ in range(runs):
        noise = 0.05 * _ar1(rng, T, 0.9, C)
        y = A @ truth + noise.reshape(-1)
        x, *_ = np.linalg.lstsq(A, y, rcond=None)
        r = (y - A @ x).reshape(T, C)
        cov, step, info = posterior(A, r, prior_sd)
        hit += np.abs(x - truth) <= 2 * np.sqrt(np.diag(cov))
        white = np.linalg.inv(A.T @ A / (r**2).mean())
        hit_white += np.abs(x - truth) <= 2 * np.sqrt(np.diag(white))
        assert np.allclose(step, 0.0, atol=1e-6 * np.abs(x).max())  # at the least-squares point
    # each parameter inside 2 sigma: 95 % for exact sigmas; the target is 90 %
    assert np.all(hit / runs >= 0.9), hit / runs
    assert np.all(hit_white / runs <= 0.6), hit_white / runs


def test_collinear_pair_is_reported_as_the_combination_the_data_pin_down():
    # the data see only 2 a + b (e.g. a door's and its knob's mass through the hinge inertia)
    rng = np.random.default_rng(2)
    T = 500
    u = np.sin(np.linspace(0, 8, T))
    J = np.column_stack([2 * u, u, np.cos(np.linspace(0, 8, T))])
    truth = np.array([1.5, 2.0, 0.7])
    y = J @ truth + 0.01 * rng.standard_normal(T)
    x = np.array([2.3, 0.4, 0.0])  # on the ridge 2 a + b = 5.0: any split fits
    x[2] = np.linalg.lstsq(J[:, 2:], y - J[:, :2] @ x[:2], rcond=None)[0][0]
    prior_sd = np.array([0.5, 0.1, 1.0])
    cov, _, _ = posterior(J, (y - J @ x)[:, None], prior_sd)
    sd = np.sqrt(np.diag(cov))
    assert sd[0] > 0.5 * prior_sd[0] and sd[1] > 0.5 * prior_sd[1]  # neither mass is identified alone
    assert sd[2] < 0.1 * prior_sd[2]
    combo = combinations(cov, prior_sd, np.array([0, 1]), ["a", "b"], x, ["kg", "kg"])
    assert len(combo) == 1
    c = combo[0]
    assert c["terms"]["a"] == pytest.approx(1.0) and c["terms"]["b"] == pytest.approx(0.5, rel=1e-3)
    assert abs(c["value"] - (truth[0] + 0.5 * truth[1])) <= 2 * c["sigma"]
    assert c["sigma"] < 0.01


@pytest.mark.slow
def test_identify_flags_door_and_knob_mass_and_reports_their_combination(demo_a):
    """The issue's case: door 1.5 kg, knob 1.98 kg hidden; the torques see the inertia about the
    hinge, not the split. Both masses flagged, the combination holds the truth, the joint dampings
    are identified and inside 2 sigma."""
    from realgap.gap.identify import IdentifyConfig, identify
    from realgap.gap.reality import Reality, reality_spec
    from realgap.spec import plain_spec

    m = Reality(reality_spec("plain"), seed=5).measure(demo_a, n_trials=5)
    res = identify(plain_spec("door"), m, IdentifyConfig(max_iter=4, min_iter=2), progress=False)
    u = res.uncertainty
    assert {"door_mass.mass", "knob_mass.mass"} <= set(u["not_identified"]), u["not_identified"]
    truth = {"door_mass.mass": 1.5, "knob_mass.mass": 1.98}
    combo = [c for c in u["combinations"] if set(c["terms"]) == set(truth)]
    assert combo, u["combinations"]
    c = combo[0]
    assert abs(c["value"] - sum(a * truth[n] for n, a in c["terms"].items())) <= 2 * c["sigma"], c
    damping = [101.35, 100.06, 100.08, 99.61, 99.14, 10.05, 0.83]
    for j, v in enumerate(damping):
        n = f"joint_damping.damping[joint{j + 1}]"
        assert n not in u["not_identified"]
        assert abs(res.summary()["mu"][n] - v) <= 2 * u["sigma"][n], (n, res.summary()["mu"][n], u["sigma"][n])


def test_an_estimate_the_fit_would_still_move_is_flagged_not_converged():
    from realgap.gap.uncertainty import report
    from realgap.spec import plain_spec

    spec = plain_spec("door")
    names = spec.free_names
    sd = 0.01 * spec.std()
    step = np.zeros(len(names))
    k = names.index("hinge_damping.damping")
    step[k] = 3 * sd[k]  # an early stop: the optimum lies 3 sigma further
    u = report(spec, spec.mean(), np.diag(sd**2), step=step)
    assert set(u["not_identified"]) == {"hinge_damping.damping"}
    assert u["not_identified"]["hinge_damping.damping"].startswith("not converged")
    assert u["combinations"] == []


def test_a_misfit_confined_to_a_stretch_of_the_record_enters_sigma_as_a_systematic_term():
    """Inverse dynamics on filtered motion misfits an excitation's fast start-up: the same error
    in every trial, on every channel, in a short stretch; the fit absorbs part of it, where the
    residual no longer shows it. The stretch is found, the estimate without it lies on the truth,
    and that shift enters sigma: the interval holds the truth."""
    from realgap.gap.uncertainty import with_systematic

    rng = np.random.default_rng(3)
    N, T, C = 10, 1000, 2
    t = np.linspace(0, 5, T)
    A = np.column_stack([np.sin(2 * np.pi * 0.4 * t), np.cos(2 * np.pi * 1.0 * t)])
    J = np.einsum("tp,c->tcp", A, np.ones(C)).reshape(T * C, 2)
    truth, prior_sd = np.array([1.0, 0.5]), np.ones(2)
    burst = np.zeros((T, C))
    burst[40:90] = 0.06  # the start-up, on both channels
    for with_burst in (True, False):
        obs = (J @ truth).reshape(T, C)[None] + with_burst * burst[None] + 0.05 * rng.standard_normal((N, T, C))
        x, *_ = np.linalg.lstsq(J, obs.mean(axis=0).reshape(-1), rcond=None)
        resid = obs.mean(axis=0) - (J @ x).reshape(T, C)
        cov, _, _ = posterior(J, resid, prior_sd)
        cov2, shift, bad = with_systematic(J, resid, obs, cov, prior_sd)
        if not with_burst:  # no misfit stretch: nothing is added
            assert not bad.any() and np.array_equal(cov2, cov)
            continue
        sd = np.sqrt(np.diag(cov))
        assert 0.0 < bad.mean() < 0.2 and bad[40:90].mean() > 0.5, bad.mean()
        assert np.all(np.abs(x + shift - truth) <= 2 * sd), (x + shift, truth, sd)
        assert np.abs(x + shift - truth)[0] < 0.5 * np.abs(x - truth)[0]  # the shift removes the bias
        assert np.all(np.diag(cov2) >= np.diag(cov)) and np.all(np.abs(x - truth) <= 2 * np.sqrt(np.diag(cov2)))


class _Block:
    """A toy contact with a known answer: a block of 1 kg pushed by 6 N on a surface with friction mu
    (g = 10). It sticks while mu >= 0.6; below, it slides and its position grows as (6 - 10 mu) t^2 / 2.
    The signal is the position over 1 s (T samples, one channel)."""

    def __init__(self, T=200):
        from types import SimpleNamespace

        from realgap.spec import Element

        e = Element("contact.mu[pad]", "contact", "mu", 0, "1", 0.0, 3.0, 0.5, 0.2, True, smooth=False)
        self.spec = SimpleNamespace(free=[e], free_names=[e.name], bounds=lambda: (np.array([0.0]), np.array([3.0])),
                                    std=lambda: np.array([0.2]))
        self.t = np.linspace(0.0, 1.0, T)

    def simulate(self, X):
        a = np.clip(6.0 - 10.0 * np.asarray(X)[:, 0], 0.0, None)  # m/s^2 while sliding
        return {"tau": (0.5 * a[:, None] * self.t[None] ** 2)[:, :, None]}

    def close(self):
        pass


def _block_range(hidden: float, estimate: float, seed: int, noise: float = 0.002) -> dict:
    """stick_slip_ranges of the toy block recorded at mu `hidden` (white noise), at `estimate`."""
    from realgap.gap.uncertainty import stick_slip_ranges

    toy = _Block()
    observed = toy.simulate(np.array([[hidden]]))["tau"][0] + np.random.default_rng(seed).normal(0.0, noise, (200, 1))
    x = np.array([estimate])
    resid = observed - toy.simulate(x[None])["tau"][0]
    return stick_slip_ranges(toy, x, resid, np.array([noise**2]), np.array([1.0]))["contact.mu[pad]"]


def test_a_contact_that_never_slips_is_bounded_from_below_only():
    """The toy block sticks at its hidden mu = 1.0; an identifier landing at 0.7 (still sticking)
    gets the bound 'mu >= ~0.6', open above, with the hidden value inside, not a sigma around 0.7."""
    r = _block_range(1.0, 0.7, seed=0)
    assert r["open"] == "above" and r["upper"] == 3.0
    assert 0.5 <= r["lower"] <= 0.6 <= 1.0 <= r["upper"]
    assert "from below only" in r["text"]


def test_a_contact_that_slips_gets_a_closed_range_around_the_truth():
    """The same block with mu = 0.3 slides: both sides of the estimate change the signal, the range
    is closed and holds the hidden value."""
    r = _block_range(0.3, 0.3, seed=1)
    assert r["open"] is None and r["lower"] < 0.3 < r["upper"] < 0.6


def test_design_flags_a_record_in_which_the_contact_does_not_slip():
    """design's bound_only: at mu 0.7 the toy block sticks, so raising mu changes nothing and the
    record could bound it from below only; at mu 0.3 it slides and the record sees mu."""
    from types import SimpleNamespace

    from realgap.gap.design import bound_only

    toy = _Block()
    mode = SimpleNamespace(simulator=lambda spec, nthread=None: toy, fit="tau")
    assert bound_only(mode, toy.spec, np.array([0.7]), 0.002**2) == ["contact.mu[pad]"]
    assert bound_only(mode, toy.spec, np.array([0.3]), 0.002**2) == []


def test_slip_coverage_counts_the_truths_under_which_the_contact_slips():
    """The toy block slides below mu 0.6 (pushed at 6 m/s^2 against 10 mu); a record is only informative
    about mu where it slides, so over the truths 0.2, 0.3, 0.7 and 1.0 the contact slips in half."""
    from types import SimpleNamespace

    from realgap.gap.design import slip_coverage

    toy = _Block()
    mode = SimpleNamespace(simulator=lambda spec, nthread=None: toy, fit="tau")
    c = slip_coverage(mode, toy.spec, np.array([[0.2], [0.3], [0.7], [1.0]]), 0.002**2)
    assert c["share"] == 0.5 and c["per_contact"] == {"contact[pad]": 0.5} and c["grasp_lost"] == 0.0
