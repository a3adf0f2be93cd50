"""Linear identification where the model torque is linear in its parameters (inverse dynamics).

tau(q, dq, ddq) = sum_b Y_b pi_b + armature ddq + damping dq + friction tanh(dq/v) + sensor offset:
linear in every body's standard inertial parameters pi_b (`realgap.effects.inertia`) and in
every element whose effect adds a torque term. So instead of searching, the MAP estimate under
the spec's prior is one regularised, bounded linear least-squares solve:

    min |y - s0 - A dz|^2 / sigma^2 + dz^T P dz,   z = (pi of each inertia-effect body, affine elements)

where A = [Y, C] holds the regressor of the bodies a log-Cholesky inertia effect describes and
the columns C of the other elements (finite differences of the simulator, exact where the torque
is affine in them; each is checked: twice the step must give twice the change). Elements that
fail the check are left to the nonlinear identifier. Where elements multiply each other (a
sensor gain times every other term), the torque at the estimate differs from the linear
prediction: the solve is then repeated, linearised at the estimate (Gauss-Newton passes).
P is the spec's prior: on a
body, the log-Cholesky prior mapped to pi through the Jacobian of the map.

Not every parameter moves the torques: a link's mass at the base joint's axis, a wrist link's
inertia that only appears summed with the next one's. QR with column pivoting of the (column-
normalised) regressor gives its numerical rank and the base parameters: which combinations the
log identifies, instead of pretending all are. The prior holds the rest.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy import linalg
from scipy.optimize import least_squares, lsq_linear

from realgap.effects import inertia as inr
from realgap.spec import ModelSpec

AFFINE_TOL = 1e-6  # relative departure from additivity that still counts as linear
MIN_MASS = 1e-6  # kg: lower bound of a body's mass in the solve
REFINE_EVALS = 50  # trust-region steps of the refinement in log-Cholesky coordinates


@dataclass
class LinearFit:
    x: np.ndarray  # (n_free,) estimate in the spec's element coordinates
    cov: np.ndarray  # (n_free, n_free) posterior covariance there (nonlinear elements: their prior)
    linear: np.ndarray  # (n_free,) bool: identified here
    base: dict  # rank and base parameters of the regressor
    # bodies whose unconstrained linear estimate was not physical or outside the bounds (the
    # refinement in log-Cholesky coordinates then decided their values)
    projected: list[str] = field(default_factory=list)
    rmse_before: float = float("nan")
    rmse_after: float = float("nan")
    wall_time: float = 0.0

    def summary(self, names: list[str]) -> dict:
        return {"linear_elements": [n for n, f in zip(names, self.linear) if f],
                "nonlinear_elements": [n for n, f in zip(names, self.linear) if not f],
                "rmse_before": self.rmse_before, "rmse_after": self.rmse_after, "wall_time_s": self.wall_time,
                "projected": self.projected, **self.base}


def prior_std(spec: ModelSpec) -> np.ndarray:
    """The spec's std, at least the catalogue's spread: an identified spec's narrow sigma must not
    pin a value that a newly added effect needs to move (the same floor `diagnose` uses)."""
    cat = spec.catalogue
    return np.maximum(spec.std(), [cat[e.effect].param(e.param).spread for e in spec.free])


def inertia_blocks(spec: ModelSpec, sim) -> list[tuple[str, int, np.ndarray]]:
    """(body, regressor index, its 10 free element indices in THETA order) of each body that a
    log-Cholesky inertia effect describes with every coordinate free."""
    pos = {(e.effect, e.param, e.index): k for k, e in enumerate(spec.free)}
    out = []
    for eff in spec.physics_effects():
        if tuple(p.name for p in eff.params) != inr.THETA:
            continue
        for i, body in enumerate(eff.params[0].labels or ()):
            idx = [pos.get((eff.name, p, i)) for p in inr.THETA]
            if None not in idx:
                out.append((body, int(np.flatnonzero(sim.bodies == sim.base.body(body).id)[0]), np.array(idx)))
    return out


def _affine_columns(sim, group: str, x0: np.ndarray, sd: np.ndarray, hi, others: np.ndarray,
                    s0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Columns d tau / d x_k of `others` at x0 and whether the torque is affine in each (twice the
    step gives twice the change). Products between elements (a gain times the rest) are left to
    the re-linearisation passes of `linear_fit`."""
    n = len(others)
    if n == 0:
        return np.zeros((s0.size, 0)), np.zeros(0, bool)
    step = 0.5 * sd[others]
    step = np.where(x0[others] + 2 * step <= hi[others], step, -step)  # stay inside the bounds
    X = []
    for k, h in zip(others, step):
        e = np.zeros_like(x0)
        e[k] = h
        X += [x0 + e, x0 + 2 * e]
    S = sim.simulate(np.array(X))[group].reshape(len(X), -1)
    d1 = S[0::2] - s0
    size = np.maximum(np.abs(d1).max(axis=1), np.abs(s0).max())
    ok = np.abs(S[1::2] - s0 - 2 * d1).max(axis=1) <= AFFINE_TOL * size
    return (d1 / step[:, None]).T, ok


def base_parameters(A: np.ndarray, norm: np.ndarray, scale: np.ndarray, names: list[str],
                    post_ratio: np.ndarray) -> dict:
    """What this log identifies: the rank of the regressor and the base parameters.

    `A` is the regressor, or any R with R^T R = A^T A (the Gram matrix's Cholesky factor), in units
    of the noise per prior std of each parameter (column k scaled by `scale`[k] = s_k / sigma;
    `norm` its column norms, exactly zero where a parameter never reaches a torque), so a singular
    value s means the data alone pin that direction to 1/s prior
    stds. A direction counts as identified when s >= sqrt(3) (with the prior: the posterior is at
    most half the prior's width), the same test as for single parameters (`post_ratio`, posterior
    over prior std, < 0.5). QR with column pivoting orders the columns; the first `rank` are
    independent, and every other column is reported as the combination it enters the torques in."""
    seen = norm > 1e-12 * max(float(norm.max()), 1e-300)
    cols = np.flatnonzero(seen)
    # a thin QR first; pivoting on its small triangle finds the same column relations as on A
    R, piv = linalg.qr(np.linalg.qr(A[:, seen], mode="r"), mode="r", pivoting=True)
    sv = np.linalg.svd(R, compute_uv=False) if len(cols) else np.zeros(0)
    rank = int((sv >= np.sqrt(3.0)).sum())
    base, dep = cols[piv[:rank]], cols[piv[rank:]]
    beta = linalg.solve_triangular(R[:rank, :rank], R[:rank, rank:]) if len(dep) and rank else np.zeros((rank, 0))
    combos = []
    for i, b in enumerate(base):  # column d = sum_i beta_id column i: pi_d enters as beta_id s_i / s_d in base i
        terms = [(beta[i, j] * scale[b] / scale[d], names[d]) for j, d in enumerate(dep) if abs(beta[i, j]) > 0.05]
        if terms:
            text = names[b] + "".join(f" {'+' if c >= 0 else '-'} {abs(c):.3g}·{n}" for c, n in terms)
            combos.append({"base": names[b], "with": [n for _, n in terms], "text": text})
    alone = post_ratio < 0.5
    return {"parameters": len(names), "rank": rank, "no_effect": [names[k] for k in np.flatnonzero(~seen)],
            "identified_alone": [n for n, a in zip(names, alone) if a],
            "only_in_combination": [names[k] for k in cols if not alone[k]], "combinations": combos}


def linear_mode(mode) -> bool:
    """Does the comparison mode's simulator have the regressor `linear_fit` solves with (inverse dynamics)?"""
    return mode.name == "inverse_dynamics"


def linear_fit(sim, y: np.ndarray, sigma: float, group: str = "tau", at: np.ndarray | None = None,
               passes: int = 3) -> LinearFit | None:
    """MAP estimate of the spec's linear elements from measurements y (N, T, C); None when the
    simulator has no regressor (replay mode) or nothing of the spec is linear."""
    if not hasattr(sim, "Y") or not getattr(sim, "_fast", False):
        return None
    t0 = time.perf_counter()
    spec: ModelSpec = sim.spec
    xc, sd = spec.mean(), prior_std(spec)  # the prior's centre
    x0 = xc if at is None else np.asarray(at, float)  # where the torque is linearised
    lo, hi = spec.bounds()
    blocks = inertia_blocks(spec, sim)
    theta_idx = np.concatenate([b[2] for b in blocks]) if blocks else np.zeros(0, int)
    others = np.setdiff1d(np.arange(len(x0)), theta_idx)
    s0 = sim.simulate(x0[None])[group][0].reshape(-1)
    C, affine = _affine_columns(sim, group, x0, sd, hi, others, s0)
    aff = others[affine]
    if not blocks and not len(aff):
        return None
    Y = sim.Y
    pi0 = [inr.pi_from_theta(x0[idx]) for _, _, idx in blocks]
    G = [inr.dpi_dtheta(x0[idx]) for _, _, idx in blocks]
    A = np.concatenate([Y[:, :, j].reshape(-1, 10) for _, j, _ in blocks] + [C[:, affine]], axis=1)
    # prior covariance of z: G diag(sd^2) G^T per body, sd^2 per affine element; solved in units of its std
    P = linalg.block_diag(*[g @ np.diag(sd[idx] ** 2) @ g.T for g, (_, _, idx) in zip(G, blocks)],
                          np.diag(sd[aff] ** 2))
    s_z = np.sqrt(np.diag(P))
    Pw = np.linalg.inv(P / np.outer(s_z, s_z))
    w_c = np.concatenate([inr.pi_from_theta(xc[idx]) - p for (_, _, idx), p in zip(blocks, pi0)]
                         + [xc[aff] - x0[aff]]) / s_z  # the prior's centre in these coordinates
    Aw = A
    Aw *= s_z  # in place: A can be large
    b = y.mean(axis=0).reshape(-1) - s0
    gram, atb = Aw.T @ Aw, Aw.T @ b  # the only pass over the data
    H = gram / sigma**2 + Pw
    g = atb / sigma**2 + Pw @ w_c
    lo_w, hi_w = np.full(len(s_z), -np.inf), np.full(len(s_z), np.inf)
    for k, p in enumerate(pi0):
        lo_w[10 * k] = (MIN_MASS - p[0]) / s_z[10 * k]
    na = 10 * len(blocks)
    lo_w[na:], hi_w[na:] = (lo[aff] - x0[aff]) / s_z[na:], (hi[aff] - x0[aff]) / s_z[na:]
    w = linalg.solve(H, g, assume_a="pos")
    if np.any(w < lo_w) or np.any(w > hi_w):  # bounded: the same quadratic as |R w - c|^2 with H = R^T R
        Rh = linalg.cholesky(H)
        w = lsq_linear(Rh, linalg.solve_triangular(Rh, g, trans="T"), bounds=(lo_w, hi_w)).x
    z = w * s_z
    linear = np.zeros(len(x0), bool)
    linear[theta_idx], linear[aff] = True, True
    v_idx = np.concatenate([theta_idx, aff]).astype(int)  # the linear elements, in z's order
    x = x0.copy()
    projected = []
    for k, ((body, _, idx), p) in enumerate(zip(blocks, pi0)):
        th, proj = inr.theta_from_pi(p + z[10 * k:10 * k + 10])
        clipped = (th < lo[idx]) | (th > hi[idx])
        if proj or clipped.any():  # the linear estimate left the physical set or the bounds: say so
            projected.append(body + (" (linear estimate not physical)" if proj else "")
                             + "".join(f" ({spec.free[i].name} clipped to its bounds)" for i in idx[clipped]))
        x[idx] = np.clip(th, lo[idx], hi[idx])
    x[aff] = np.clip(x0[aff] + z[na:], lo[aff], hi[aff])
    # The same data term, |A dz - b|^2 = |R w - c|^2 + const (Gram matrix only), in the spec's own
    # coordinates (log-Cholesky: always physical) and prior, within its bounds: a few Gauss-Newton
    # steps from the linear estimate. Where that estimate was physical they hardly move it.
    Rd = linalg.cholesky(gram + 1e-12 * np.trace(gram) / len(w) * np.eye(len(w)))
    cd = linalg.solve_triangular(Rd, atb, trans="T")

    def z_of(v):
        th = [inr.pi_from_theta(v[10 * k:10 * k + 10]) - p for k, p in enumerate(pi0)]
        return np.concatenate(th + [v[na:] - x0[aff]]) / s_z

    def dz_dv(v):
        D = linalg.block_diag(*[inr.dpi_dtheta(v[10 * k:10 * k + 10]) for k in range(len(pi0))], np.eye(len(aff)))
        return D / s_z[:, None]

    sd_v = sd[v_idx]
    res = lambda v: np.concatenate([(Rd @ z_of(v) - cd) / sigma, (v - xc[v_idx]) / sd_v])  # noqa: E731
    jac = lambda v: np.vstack([Rd @ dz_dv(v) / sigma, np.diag(1.0 / sd_v)])  # noqa: E731
    span = hi[v_idx] - lo[v_idx]
    v = least_squares(res, np.clip(x[v_idx], lo[v_idx] + 1e-9 * span, hi[v_idx] - 1e-9 * span), jac=jac,
                      bounds=(lo[v_idx], hi[v_idx]), method="trf", x_scale=sd_v, max_nfev=REFINE_EVALS,
                      tr_solver="lsmr").x
    x[v_idx] = v
    Jv = jac(v)
    cov = np.diag(sd**2)
    cov[np.ix_(v_idx, v_idx)] = np.linalg.pinv(Jv.T @ Jv)  # Laplace posterior in the spec's coordinates
    w_, V_ = np.linalg.eigh(0.5 * (cov + cov.T))  # symmetric positive semi-definite to the last digit
    cov = (V_ * np.clip(w_, 0.0, None)) @ V_.T
    names = [f"{body}.{p}" for body, _, _ in blocks for p in inr.PI] + [spec.free[k].name for k in aff]
    base = base_parameters(Rd / sigma, np.sqrt(np.diag(gram)) / sigma, s_z / sigma, names,  # Rd^T Rd = Aw^T Aw
                           np.sqrt(np.diag(np.linalg.inv(H))))
    post_sd = np.sqrt(np.diag(cov))
    base["prior_held"] = [e.name for e, f, ps, s in zip(spec.free, linear, post_sd, sd) if f and ps > 0.5 * s]
    yv = y.mean(axis=0).reshape(-1)
    after = float(np.sqrt(((yv - sim.simulate(x[None])[group][0].reshape(-1)) ** 2).mean()))
    predicted = float(np.sqrt(((b - Aw @ z_of(x[v_idx])) ** 2).mean()))
    if abs(after - predicted) > 1e-3 * after and passes > 1:
        # the model is not exactly linear in some element that passed the checks (a sensor gain
        # times the friction, say): linearise again at the estimate, the prior still centred on the spec
        try:
            again = linear_fit(sim, y, sigma, group, at=x, passes=passes - 1)
        except np.linalg.LinAlgError:  # the estimate is where the prior's map to pi is degenerate: it stands
            again = None
        if again is not None and again.rmse_after <= after:
            again.rmse_before, again.wall_time = float(np.sqrt(((yv - s0) ** 2).mean())), time.perf_counter() - t0
            return again
    before = float(np.sqrt(((yv - sim.simulate(xc[None])[group][0].reshape(-1)) ** 2).mean())) if at is not None \
        else float(np.sqrt(((yv - s0) ** 2).mean()))
    return LinearFit(x, cov, linear, base, projected, before, after, time.perf_counter() - t0)
