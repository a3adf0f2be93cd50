"""Regularised Gauss-Newton (Levenberg-Marquardt) fit of a spec's free elements.

Minimises |tau_sim(x) - mean_n tau_real^n|^2 / s^2 + |(x - mu_init) / sigma_init|^2: the MAP
estimate under the spec's prior. Each iteration is one batched rollout holding the central
differences of the Jacobian and every trial damping at once.
"""

from __future__ import annotations

import numpy as np

from realgap.gap.sensitivity import jacobian
from realgap.sim.replay import Replayer

LAMBDAS = (1e-3, 1e-2, 1e-1, 1.0)


def map_fit(replayer: Replayer, target: np.ndarray, sigma_noise: float, iters: int = 6,
            group: str = "tau", prior_scale: float = 10.0) -> tuple[np.ndarray, np.ndarray, list[float]]:
    """MAP estimate of the free elements, its Laplace covariance, and the objective per iteration.

    The prior is widened by `prior_scale`: it only keeps directions the data do not see at their
    initial values, and does not pull a well-measured parameter back towards a wrong guess.
    """
    spec = replayer.spec
    mu0, sd0 = spec.mean(), spec.std() * prior_scale
    lo, hi = spec.bounds()
    y = target.reshape(-1)

    def objective(sim_flat, x):
        return float(((sim_flat - y) ** 2).sum() / sigma_noise**2 + (((x - mu0) / sd0) ** 2).sum())

    x = mu0.copy()
    f = objective(replayer.simulate(x[None])[group][0].reshape(-1), x)
    history = [f]
    H = np.diag(1.0 / sd0**2)
    for _ in range(iters):
        J = jacobian(replayer, x, 0.05 * sd0, group)
        r = replayer.simulate(x[None])[group][0].reshape(-1) - y
        Jw = J / sigma_noise
        H = Jw.T @ Jw + np.diag(1.0 / sd0**2)
        g = Jw.T @ (r / sigma_noise) + (x - mu0) / sd0**2
        D = np.diag(np.diag(H))
        cands = np.array([np.clip(x - np.linalg.solve(H + lam * D, g), lo, hi) for lam in LAMBDAS])
        sims = replayer.simulate(cands)[group].reshape(len(cands), -1)
        fs = [objective(s, c) for s, c in zip(sims, cands)]
        k = int(np.argmin(fs))
        if fs[k] >= f:
            break
        x, f = cands[k], fs[k]
        history.append(f)
    return x, np.linalg.inv(H), history
