"""Which parameters do the torques identify? Finite-difference sensitivity in one batched rollout.

For each free element j the simulated torque's derivative J_j is taken by central differences
(all 2p variants are one rollout call). With measurement noise s, the Fisher information is
J^T J / s^2; combined with a weak prior (Sigma_init widened by `prior_scale`, as in the
least-squares fit) it gives a posterior spread. An element
counts as identified when that spread is below `shrink` of its scale: the larger of its prior
spread and how far the estimate moved from mu_init (so a narrow, wrong prior, e.g. no spring
where there are two, does not hide a well-measured parameter).
"""

from __future__ import annotations

import numpy as np

from realgap.spec import ModelSpec
from realgap.sim.modes import Simulator


def noise_floor(tau_real: np.ndarray) -> float:
    """Per-sample noise std [N·m] from the spread between repeated trials (N >= 2)."""
    N = tau_real.shape[0]
    if N < 2:
        return float("nan")
    dev = tau_real - tau_real.mean(axis=0, keepdims=True)
    return float(np.sqrt((dev**2).sum() / ((N - 1) * dev[0].size)))


def jacobian(replayer: Simulator, x: np.ndarray, step: np.ndarray, group: str = "tau") -> np.ndarray:
    """d signal / d x, shape (T*C, p), by central differences with per-element `step`."""
    p = len(x)
    lo, hi = replayer.spec.bounds()
    X = np.repeat(x[None], 2 * p, 0)
    h = np.empty(p)
    for j in range(p):
        up, dn = min(x[j] + step[j], hi[j]), max(x[j] - step[j], lo[j])
        X[2 * j, j], X[2 * j + 1, j] = up, dn
        h[j] = up - dn
    sig = replayer.simulate(X)[group]
    D = (sig[0::2] - sig[1::2]) / h[:, None, None]
    return D.reshape(p, -1).T


def identifiability(spec: ModelSpec, replayer: Simulator, x: np.ndarray, sigma_noise: float,
                    shrink: float = 0.25, prior_scale: float = 10.0) -> dict:
    """Per free element: torque sensitivity, prior and posterior std, and whether it is identified."""
    sd0 = spec.std()
    J = jacobian(replayer, x, 0.5 * sd0)  # the step the least-squares fit uses
    info = J.T @ J / sigma_noise**2
    # the weak prior of the least-squares fit: what the data alone pin down
    post = np.linalg.inv(info + np.diag(1.0 / (prior_scale * sd0) ** 2))
    post_sd = np.sqrt(np.diag(post))
    # RMS torque change [N·m] for a one-prior-sigma change of the element
    sens = np.sqrt((J**2).mean(axis=0)) * sd0
    names = spec.free_names
    return {
        "noise_floor": sigma_noise,
        "sensitivity": dict(zip(names, sens.tolist())),
        "prior_sigma": dict(zip(names, sd0.tolist())),
        "posterior_sigma": dict(zip(names, post_sd.tolist())),
        # stick-slip parameters are not identified by a local sensitivity, however large
        "identified": [e.name for e, a, b in zip(spec.free, post_sd, np.maximum(sd0, np.abs(x - spec.mean())))
                       if a < shrink * b and e.smooth],
    }
