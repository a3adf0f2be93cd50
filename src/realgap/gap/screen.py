"""Batched Levenberg-Marquardt refits of many candidate models at once.

Every candidate of a diagnosis is a *fit*: a mask over the elements of one augmented spec (the
spec's own parameters plus the candidate's; the other candidates stay at their nominal, i.e.
off). All fits advance together: each iteration's trial steps of every fit are one batched
rollout of the augmented simulator. The Jacobians start from one shared finite-difference
Jacobian and are kept current by Broyden rank-one updates from every trial the fit evaluates
(the trials are simulated anyway), so an iteration costs a few rollouts per fit, not 2p.
Where a candidate moves far from where that Jacobian was taken (a stiff spring seen from
stiffness 0), its own columns are re-differenced once, in one batch for all such fits.

A fit may start from several points (e.g. a spring at 0 and at the linear estimate and beyond):
the starts run one LM step each and the cheapest is kept.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

CHUNK = 48  # rollouts per simulate call: bounds the simulator's per-batch-size buffers
PAD = 4  # batch sizes are padded to a multiple of this, so few buffer sizes are ever allocated


def _chunked(run, X: np.ndarray, group: str) -> np.ndarray:
    """run(rows) -> signals dict, over X in padded chunks: the group flattened, (B, T*C)."""
    out = []
    for k in range(0, len(X), CHUNK):
        part = X[k:k + CHUNK]
        n = len(part)
        pad = (-n) % PAD
        if pad:
            part = np.vstack([part, np.repeat(part[-1:], pad, 0)])
        out.append(run(part)[group][:n].reshape(n, -1))
    return np.vstack(out)


def simulate(sim, X: np.ndarray, group: str) -> np.ndarray:
    """The fitted group for each row of X, flattened: (B, T*C), in chunks of fixed sizes.

    Rows that differ only in sensor elements (a bias, a gain, a delay, backlash: the stencils of
    their Jacobian columns, their refits' trials with the physics held) share one rollout: the
    physics is simulated once per distinct physical row and each row's sensors are applied to it."""
    X = np.atleast_2d(X)
    # identical rows (every fit's start at the shared base point) are simulated once
    uniq, back = np.unique(X, axis=0, return_inverse=True)
    if len(uniq) < len(X):
        return simulate(sim, uniq, group)[np.asarray(back).reshape(-1)]
    spec = sim.spec
    sensors = {e.name for e in spec.sensor_effects()}
    # a replay on its own time grid: sensor effects act on the rollout's samples directly
    if not sensors or not hasattr(sim, "simulate_models") or getattr(sim, "_resample", True):
        return _chunked(sim.simulate, X, group)
    phys = np.array([e.effect not in sensors for e in spec.free])
    _, first, inverse = np.unique(X[:, phys], axis=0, return_index=True, return_inverse=True)
    if len(first) == len(X):
        return _chunked(sim.simulate, X, group)
    from realgap.sim.replay import apply_sensor_effects

    raw = {}
    for k in range(0, len(first), CHUNK):  # physics only (no X: no sensor effects), per distinct row
        rows = X[first[k:k + CHUNK]]
        for g, v in sim.simulate(rows, sensors=False).items():
            raw.setdefault(g, []).append(v)
    raw = {g: np.concatenate(v)[np.asarray(inverse).reshape(-1)] for g, v in raw.items()}
    out = apply_sensor_effects(spec, raw, X, sim.dt)[group]
    return out.reshape(len(X), -1)


def jacobian_columns(sim, x: np.ndarray, cols: list[int], step: np.ndarray, group: str, lo, hi) -> np.ndarray:
    """Central differences of the fitted signal at x for the elements `cols`: (T*C, len(cols))."""
    return jacobians_at(sim, [(x, cols)], step, group, lo, hi)[0]


def jacobians_at(sim, points, step: np.ndarray, group: str, lo, hi) -> list[np.ndarray]:
    """Central-difference Jacobians at several points, every stencil in one batched rollout:
    points = [(x, cols), ...] -> [(T*C, len(cols)), ...]."""
    stencils = [_stencil(x, list(cols), step, lo, hi) for x, cols in points]
    rows = sum(len(X) for X, _ in stencils)
    if not rows:
        return [np.zeros((0, 0)) for _ in points]
    S = simulate(sim, np.vstack([X for X, _ in stencils]), group)
    out, k = [], 0
    for X, h in stencils:
        D = S[k:k + len(X)]
        k += len(X)
        out.append(((D[0::2] - D[1::2]) / h[:, None]).T)
    return out


@dataclass
class Fit:
    """One model of the screen: which elements move, from where."""

    name: str
    mask: np.ndarray  # (P,) bool: the elements this fit moves
    starts: list[np.ndarray]  # full (P,) vectors; elements outside the mask are the base point
    refresh: np.ndarray | None = None  # (P,) bool: columns to re-difference if the fit moved far
    J: np.ndarray | None = None  # its own Jacobian (masked columns) at its first start, instead of the shared one
    # filled by the screen
    x: np.ndarray | None = None
    sim: np.ndarray | None = None
    cost: float = np.inf
    cov: np.ndarray | None = None  # Laplace covariance of the masked elements
    start: int = 0
    history: list[float] = field(default_factory=list)
    group: object = None  # the caller's context (which augmented spec the fit lives in)


class Screen:
    """Shared state of a batched fit: the simulator, target, prior and bounds in element space."""

    def __init__(self, sim, group: str, target: np.ndarray, sigma: float, mu: np.ndarray, sd_prior: np.ndarray,
                 lo: np.ndarray, hi: np.ndarray, step: np.ndarray):
        self.sim, self.group, self.y, self.sigma = sim, group, target.reshape(-1), sigma
        self.mu, self.sd, self.lo, self.hi, self.step = mu, sd_prior, lo, hi, step
        self.steps = len(target)  # time samples of the target (T, C): `opening` cuts along them
        self.w = None  # 0/1 per flattened sample: the part of the record fitted (None: all of it)

    def opening(self, frac: float) -> "Screen":
        """The same screen fitting only the first `frac` of the record (a growing horizon: before an
        event whose timing the parameters shift sharply, a grasp or a hinge sticking, the misfit is
        smooth in them)."""
        out = copy.copy(self)
        keep = np.zeros((self.steps, self.y.size // self.steps))
        keep[: max(1, int(frac * self.steps))] = 1.0
        out.w = keep.reshape(-1)
        return out

    def grow(self, fits: list[Fit], J0: np.ndarray, horizons, iters: int = 5, lambdas=(0.3, 3.0)) -> list[Fit]:
        """A growing horizon: the fits on each opening of `horizons` in turn, each from where the last
        ended with Jacobians differenced there (one batch per opening). An effect that shows only after
        the record's first half (a door-closer spring, once the door moves) and shifts an event in its
        last part (the grasp slipping) is fitted on the part between: smooth, yet seen. Returns the
        fits of the last opening (their `x` is where the whole record's fit should resume)."""
        for k, h in enumerate(horizons):
            if k:
                Js = jacobians_at(self.sim, [(f.x, np.flatnonzero(f.mask)) for f in fits], self.step, self.group,
                                  self.lo, self.hi)
                fits = [Fit(f.name, f.mask, [f.x], J=Jf) for f, Jf in zip(fits, Js)]
            self.opening(h).run(fits, J0, iters=iters, lambdas=lambdas, fresh=True)
        return fits

    def cost(self, s: np.ndarray, x: np.ndarray, mask: np.ndarray) -> float:
        """MAP objective: squared misfit over the noise + the prior on the fit's own elements."""
        r2 = (s - self.y) ** 2 if self.w is None else self.w * (s - self.y) ** 2
        return float(r2.sum() / self.sigma**2 + (((x - self.mu) / self.sd)[mask] ** 2).sum())

    def _system(self, J, s, x, mask):
        """Gauss-Newton normal equations of the masked elements at x: (their indices, H, gradient)."""
        idx = np.flatnonzero(mask)
        Jw = J / self.sigma if self.w is None else J * (self.w / self.sigma)[:, None]
        H = Jw.T @ Jw + np.diag(1.0 / self.sd[idx] ** 2)
        g = Jw.T @ ((s - self.y) / self.sigma) + (x[idx] - self.mu[idx]) / self.sd[idx] ** 2
        return idx, H, g

    def _damped(self, x, system, lam):
        """The step of `system` with damping lam, in physical units, clipped to bounds."""
        idx, H, g = system
        new = x.copy()
        if len(idx):
            new[idx] = np.clip(x[idx] - np.linalg.solve(H + lam * np.diag(np.diag(H)), g), self.lo[idx], self.hi[idx])
        return new

    def _step(self, J, s, x, mask, lam):
        """The damped Gauss-Newton step of the masked elements, in physical units, clipped to bounds."""
        if not mask.any():
            return x.copy(), np.zeros((0, 0))
        system = self._system(J, s, x, mask)
        return self._damped(x, system, lam), system[1]

    def run(self, fits: list[Fit], J0: np.ndarray, iters: int = 5, lambdas=(0.1, 1.0, 10.0),
            lam0: float = 1e-2, fresh: bool = False) -> list[Fit]:
        """Advance every fit `iters` LM iterations; one batched rollout per iteration. With `fresh`,
        every iteration re-differences the active fits' columns at their current point (one more
        batch) instead of relying on Broyden updates: for a flat, curved valley (payload vs masses)."""
        # 1. every start of every fit: its signal, then one LM step from it (two batched rollouts)
        if not fits:
            return fits
        tracks = [(f, k, s) for f in fits for k, s in enumerate(f.starts)]
        S0 = simulate(self.sim, np.array([s for _, _, s in tracks]), self.group)
        own_J = {id(f): (f.J if f.J is not None else J0[:, f.mask]) for f in fits}
        steps = [self._step(own_J[id(f)], S0[i], s, f.mask, lam0)[0] for i, (f, _, s) in enumerate(tracks)]
        S1 = simulate(self.sim, np.array(steps), self.group)
        for i, (f, k, s) in enumerate(tracks):
            for x, sig in ((s, S0[i]), (steps[i], S1[i])):
                c = self.cost(sig, x, f.mask)
                if c < f.cost:
                    f.x, f.sim, f.cost, f.start = x, sig, c, k
        for f in fits:
            f.history.append(f.cost)
        # 2. re-difference the columns of fits that moved far from where J0 was taken
        Js = {id(f): own_J[id(f)].copy() for f in fits}
        far = [f for f in fits if f.refresh is not None and f.refresh.any()
               and np.any(np.abs(f.x - f.starts[0])[f.refresh] > self.sd[f.refresh] / 10.0)]
        if far:
            spans = [np.flatnonzero(f.refresh) for f in far]
            Ds = jacobians_at(self.sim, [(f.x, cols) for f, cols in zip(far, spans)], self.step, self.group,
                              self.lo, self.hi)
            for f, cols, D in zip(far, spans, Ds):
                Js[id(f)][:, np.searchsorted(np.flatnonzero(f.mask), cols)] = D
        # 3. LM iterations: all fits' trial steps in one rollout, Broyden updates from each trial
        lam = {id(f): lam0 for f in fits}
        active = list(fits)
        for _ in range(iters):
            if not active:
                break
            if fresh:
                Ds = jacobians_at(self.sim, [(f.x, np.flatnonzero(f.mask)) for f in active], self.step, self.group,
                                  self.lo, self.hi)
                for f, D in zip(active, Ds):
                    Js[id(f)] = D
            # the normal equations once per fit; one solve per damping tried
            systems = {id(f): self._system(Js[id(f)], f.sim, f.x, f.mask) for f in active}
            trials = [(f, self._damped(f.x, systems[id(f)], lam[id(f)] * m), lam[id(f)] * m)
                      for f in active for m in lambdas]
            S = simulate(self.sim, np.array([x for _, x, _ in trials]), self.group)
            nxt = []
            for f in active:
                mine = [(S[i], x, lm) for i, (g, x, lm) in enumerate(trials) if g is f]
                costs = [self.cost(s, x, f.mask) for s, x, _ in mine]
                b = int(np.argmin(costs))
                s, x, lm = mine[b]
                _broyden(Js[id(f)], x[f.mask] - f.x[f.mask], s - f.sim, self.sd[f.mask])
                if costs[b] < f.cost:
                    improved = (f.cost - costs[b]) > 1e-4 * f.cost
                    f.x, f.sim, f.cost = x, s, costs[b]
                    lam[id(f)] = max(lm / 3.0, 1e-6)
                    if improved:
                        nxt.append(f)
                else:
                    lam[id(f)] = lm * 10.0
                    if lam[id(f)] < 1e4:
                        nxt.append(f)
                f.history.append(f.cost)
            active = nxt
        for f in fits:
            idx = np.flatnonzero(f.mask)
            if not len(idx):
                f.cov = np.zeros((0, 0))
                continue
            Jw = Js[id(f)] / self.sigma
            f.cov = np.linalg.inv(Jw.T @ Jw + np.diag(1.0 / self.sd[idx] ** 2))
        return fits


def _stencil(x, cols, step, lo, hi):
    X = np.repeat(x[None], 2 * len(cols), 0)
    h = np.empty(len(cols))
    for k, j in enumerate(cols):
        up, dn = min(x[j] + step[j], hi[j]), max(x[j] - step[j], lo[j])
        X[2 * k, j], X[2 * k + 1, j] = up, dn
        h[k] = up - dn
    return X, h


def _broyden(J: np.ndarray, dx: np.ndarray, ds: np.ndarray, scale: np.ndarray) -> None:
    """Rank-one secant update of J in place so that J dx = ds, in prior-scaled coordinates (so an
    element in kg and one in N·m/rad are updated alike); skipped for a null step."""
    z = dx / scale
    n = float(z @ z)
    if n > 0:
        J += np.outer(ds - J @ dx, z / (n * scale))
