"""Regularised Gauss-Newton (Levenberg-Marquardt) fit of a spec's free elements.

Minimises |tau_sim(x) - mean_n tau_real^n|^2 / s^2 + |(x - mu_init) / sigma_init|^2: the MAP
estimate under the spec's prior. Each iteration is one batched rollout holding the central
differences of the Jacobian and every trial damping at once.
"""

from __future__ import annotations

import numpy as np

from realgap.gap.sensitivity import jacobian
from realgap.sim.modes import Simulator

LAMBDAS = (1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0)
# Tried only when no damping of LAMBDAS lowers the objective at the start: there that is not
# convergence but a Gauss-Newton step trusted too far (log-Cholesky inertias on the arm: the step
# along their poorly seen directions is tens of prior widths, where the exponential map is far
# from linear, and only lambda >= 100 lowers the objective). Later iterations stop as before.
FIRST_STEP_LAMBDAS = (1e2, 1e3, 1e4)


def map_fit(replayer: Simulator, target: np.ndarray, sigma_noise: float, iters: int = 6,
            group: str = "tau", prior_scale: float = 10.0, x0: np.ndarray | None = None,
            trusted: np.ndarray | None = None, tol: float = 0.0,
            J0: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, list[float]]:
    """MAP estimate of the free elements, its Laplace covariance, and the objective per iteration.

    The search starts at `x0` (default: the prior mean). `trusted` is `trusted_elements(...)`,
    passed in when several fits share it. It stops after `iters` iterations, when no damping
    lowers the objective, or when an iteration lowers it by less than `tol` of its value (once the
    fit is at the noise floor, further iterations only trade noise). If no damping lowers the
    objective at the start, heavier dampings (FIRST_STEP_LAMBDAS) are tried first. `J0` is the Jacobian at `x0`
    with the fit's step (0.5 sigma_init) when the caller already has it (`trusted_jacobian`).

    The prior is widened by `prior_scale` for elements whose simulated torques respond smoothly:
    it then only holds directions the data do not see, and does not pull a well-measured
    parameter back towards a wrong initial guess. Elements the catalogue marks as acting through
    stick and slip, or whose finite differences disagree between two step sizes, keep their full
    prior: the data still move them (a slipping grasp changes every torque), but their Jacobian
    is not trusted far from the initial guess.
    """
    spec = replayer.spec
    mu0, sd_init = spec.mean(), spec.std()
    if trusted is None:
        trusted = trusted_elements(replayer, group)
    sd0 = sd_init * np.where(trusted, prior_scale, 1.0)
    lo, hi = spec.bounds()
    y = target.reshape(-1)

    def objective(sim_flat, x):
        return float(((sim_flat - y) ** 2).sum() / sigma_noise**2 + (((x - mu0) / sd0) ** 2).sum())

    x = mu0.copy() if x0 is None else np.clip(np.asarray(x0, float), lo, hi)
    sim = replayer.simulate(x[None])[group][0].reshape(-1)
    f = objective(sim, x)
    history = [f]
    H = np.diag(1.0 / sd0**2)
    for it in range(iters):
        # wide steps average contact chatter
        J = J0 if it == 0 and J0 is not None else jacobian(replayer, x, 0.5 * sd_init, group)
        Jw = J / sigma_noise
        H = Jw.T @ Jw + np.diag(1.0 / sd0**2)
        g = Jw.T @ ((sim - y) / sigma_noise) + (x - mu0) / sd0**2
        D = np.diag(np.diag(H))
        lams = LAMBDAS
        while True:
            cands = np.array([np.clip(x - np.linalg.solve(H + lam * D, g), lo, hi) for lam in lams])
            sims = replayer.simulate(cands)[group].reshape(len(cands), -1)
            fs = [objective(s_, c) for s_, c in zip(sims, cands)]
            k = int(np.argmin(fs))
            if fs[k] < f or it > 0 or lams is FIRST_STEP_LAMBDAS:
                break
            lams = FIRST_STEP_LAMBDAS
        if fs[k] >= f:
            break
        small = f - fs[k] < tol * f
        x, f, sim = cands[k], fs[k], sims[k]
        history.append(f)
        if small:
            break
    return x, np.linalg.inv(H), history


def trusted_elements(replayer: Simulator, group: str = "tau") -> np.ndarray:
    """Free elements whose Jacobian the fit trusts: smooth in the catalogue and in finite differences at mu_init."""
    return trusted_jacobian(replayer, group)[0]


def trusted_jacobian(replayer: Simulator, group: str = "tau") -> tuple[np.ndarray, np.ndarray]:
    """`trusted_elements` and the Jacobian at mu_init with the fit's step (0.5 sigma_init) it was
    judged on: a fit starting at mu_init takes it as its first Jacobian (`map_fit(J0=...)`)."""
    spec = replayer.spec
    smooth, J1 = _smooth_elements(replayer, spec.mean(), spec.std(), group)
    return np.array([e.smooth for e in spec.free]) & smooth, J1


def smooth_elements(replayer: Simulator, x: np.ndarray, sd: np.ndarray, group: str = "tau",
                    tol: float = 0.3) -> np.ndarray:
    """Elements whose central differences at steps 0.5 and 0.25 sigma agree within `tol`."""
    return _smooth_elements(replayer, x, sd, group, tol)[0]


def _smooth_elements(replayer: Simulator, x: np.ndarray, sd: np.ndarray, group: str = "tau",
                     tol: float = 0.3) -> tuple[np.ndarray, np.ndarray]:
    J1 = jacobian(replayer, x, 0.5 * sd, group)
    J2 = jacobian(replayer, x, 0.25 * sd, group)
    n1 = np.linalg.norm(J1, axis=0)
    return np.linalg.norm(J1 - J2, axis=0) <= tol * np.maximum(n1, 1e-12), J1
