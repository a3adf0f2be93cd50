"""DROID identification (thesis Algorithm 3): CMA-ES over the distribution Phi = N(mu, Sigma).

CMA-ES works on scaled coordinates z = (phi - mu_init) / sigma_init, so every parameter starts
with unit spread whatever its unit. Each generation's population is one batched rollout;
samples outside physical bounds are resampled. The search distribution at the end is Phi*.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import cma
import numpy as np
from tqdm.auto import tqdm

from realgap.gap.cost import LOST_DISTANCE, droid_cost, grasp_phase
from realgap.gap.leastsq import map_fit, trusted_jacobian
from realgap.gap.linear import linear_fit
from realgap.gap.noise import noise_floor_of
from realgap.gap.uncertainty import calibrated, contacts
from realgap.spec import ModelSpec
from realgap.sim.modes import comparison_mode


@dataclass(frozen=True)
class IdentifyConfig:
    popsize: int = 30  # M samples per generation
    elite: int = 5  # x best update mu and Sigma
    max_iter: int = 40  # generation budget
    tol: float = 2e-3  # stop when the best cost improves by less than this fraction ...
    patience: int = 10  # ... over this many generations
    penalty: float = 10.0  # c of Eq. 5.1 when the simulated gripper loses the knob
    lost_distance: float = LOST_DISTANCE  # m between knob and grip site that counts as lost
    max_resample: int = 50
    warm_start: bool = True  # start CMA-ES at the regularised least-squares (MAP) estimate
    warm_iters: int = 10
    # a least-squares fit stops once an iteration lowers its objective by less than this fraction
    # (at the noise floor further iterations only trade noise), and later starts are skipped once
    # one fits to the floor; 0 runs all warm_iters of every start
    ls_tol: float = 1e-3
    # least-squares fits start with the untrusted (stick-slip) elements at mu_init + k sigma_init for
    # each k; the fit with the lowest cost wins (their cost surface has several narrow valleys). An
    # entry may also list one k per contact (`uncertainty.contacts`' order): mirror-image contacts such
    # as two pads leave a swapped valley that a start with both at the same k may fall into
    warm_starts: tuple = (0.0, 2.0)
    sigma0: float = 1.0  # initial CMA-ES step, in units of the per-parameter scale
    min_iter: int = 5  # generations before the noise-floor test may stop the search
    floor_factor: float = 1.1  # converged once the population's mean cost is within this of the noise floor
    # where the model torque is linear in parameters (inverse dynamics: inertial parameters,
    # friction, damping, armature, sensor offsets and gains) solve for them by least squares
    # (gap.linear); CMA-ES then only runs when an element the torque is not affine in is left
    linear: bool = True
    # False: stop at the point estimate (least squares, its sandwich sigma) without the CMA-ES search
    # for the distribution Phi*; Phi*'s covariance is then the least-squares posterior
    distribution: bool = True
    seed: int = 0
    nthread: int | None = None

    def __post_init__(self):
        if self.popsize < 2 or not 1 <= self.elite < self.popsize:
            raise ValueError(f"identify: need popsize >= 2 and 1 <= elite < popsize, got {self.popsize}, {self.elite}")
        if self.max_iter < 1:
            raise ValueError(f"identify.max_iter must be >= 1, got {self.max_iter}")
        object.__setattr__(self, "warm_starts", tuple(tuple(float(x) for x in k) if isinstance(k, (list, tuple))
                                                      else float(k) for k in self.warm_starts))
        if not self.warm_starts:
            raise ValueError("identify.warm_starts must list at least one start (0 = mu_init)")

    @classmethod
    def from_params(cls, section, where: str = "droid", source: str = "params.yaml", **override) -> "IdentifyConfig":
        """From a params section `where` of file `source` holding `identify` (these fields) and `seed`,
        as the droid-identify stage reads it; unknown fields are refused by name. `override` wins
        (e.g. CLI flags)."""
        fields = dict(section["identify"]) if "identify" in section else {}
        unknown = sorted(set(fields) - set(cls.__dataclass_fields__) - {"seed"})
        if unknown:
            prefix = f"{where}.identify" if where else "identify"
            raise ValueError(f"{source}: field '{prefix}.{unknown[0]}': unknown; expected one of "
                             f"{', '.join(k for k in cls.__dataclass_fields__ if k != 'seed')}")
        if "seed" in section:
            fields["seed"] = section["seed"]
        fields.update({k: v for k, v in override.items() if v is not None})
        return cls(**fields)


@dataclass
class IdentifyResult:
    spec: ModelSpec  # input spec with free elements replaced by Phi*
    names: list[str]
    units: list[str]
    mu_init: np.ndarray
    sigma_init: np.ndarray
    mu: np.ndarray
    cov: np.ndarray
    cost_init: float  # mean J over samples of Phi_init
    cost_final: float  # mean J over samples of Phi*
    trace: list[dict] = field(default_factory=list)  # per generation
    steps: int = 0  # simulated steps
    wall_time: float = 0.0
    stop_reason: str = ""
    # what the data pin down (gap.uncertainty): sigma per element, not identified ones, combinations;
    # Phi*'s own spread (cov) is where CMA-ES ended and is what droid trains on, unchanged
    uncertainty: dict = field(default_factory=dict)
    linear: dict = field(default_factory=dict)  # the linear least-squares step: elements, rank, base parameters

    @property
    def sigma(self) -> np.ndarray:
        return np.sqrt(np.diag(self.cov))

    def summary(self) -> dict:
        return {
            "cost_init": self.cost_init,
            "cost_final": self.cost_final,
            "cost_reduction": 1.0 - self.cost_final / self.cost_init if self.cost_init > 0 else 0.0,
            "parameters": self.names,
            "units": dict(zip(self.names, self.units)),
            "mu": dict(zip(self.names, self.mu.tolist())),
            "sigma": dict(zip(self.names, self.sigma.tolist())),
            "mu_init": dict(zip(self.names, self.mu_init.tolist())),
            "sigma_init": dict(zip(self.names, self.sigma_init.tolist())),
            "generations": len(self.trace),
            "steps": self.steps,
            "wall_time_s": self.wall_time,
            "steps_per_s": self.steps / self.wall_time if self.wall_time > 0 else 0.0,
            "stop_reason": self.stop_reason,
            "uncertainty": self.uncertainty,
            "linear": self.linear,
        }


class DroidObjective:
    """J(phi) for batches of physical parameter vectors against N measured trials."""

    def __init__(self, spec: ModelSpec, measurements, cfg: IdentifyConfig):
        self.spec, self.cfg = spec, cfg
        mode = comparison_mode(measurements)  # the task's mode: replay, inverse dynamics, ...
        self.replayer = mode.simulator(spec, nthread=cfg.nthread)
        self.fit = mode.fit
        self.tau_real = mode.observed.y  # the fitted group (joint torques for the droid tasks)
        self.t = mode.observed.t
        # Eq. 5.1's grasp-loss term, for tasks that grasp
        self.phase = (grasp_phase(mode.command.gripper_cmd) if "grip_penalty" in mode.task.cost_terms
                      else np.zeros(self.tau_real.shape[1], bool))

    @property
    def steps(self) -> int:
        return self.replayer.steps

    def __call__(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        sig = self.replayer.simulate(X)
        return droid_cost(sig, self.tau_real, self.phase, self.cfg.penalty, self.cfg.lost_distance, self.fit)

    def close(self):
        self.replayer.close()


def identify(spec: ModelSpec, measurements, cfg: IdentifyConfig = IdentifyConfig(),
             progress: bool = True, on_generation=None) -> IdentifyResult:
    """Identify Phi* for the free elements of `spec` from `measurements`."""
    free = spec.free
    if not free:
        raise ValueError(f"{spec.source}: nothing to identify: no parameter of the spec has a 'mean' and 'std'")
    mu0, sd0 = spec.mean(), spec.std()
    lo, hi = spec.bounds()
    rng = np.random.default_rng(cfg.seed)
    obj = DroidObjective(spec, measurements, cfg)
    t0 = time.perf_counter()
    try:
        cost_init = float(obj(spec.sample(rng, cfg.popsize))[0].mean())
        # repeated trials: their spread; one trial (a real robot's log): the signal's own high-pass part
        floor = noise_floor_of(obj.tau_real, obj.t).sigma
        # CMA-ES coordinates: z = (phi - centre) / scale. Without a warm start, centre and scale
        # are mu_init and sigma_init (the thesis's Phi_init). With one, the centre is the
        # least-squares estimate and each parameter's scale shrinks to 3 Laplace sigmas where the
        # torques pin it down, so every direction moves the cost comparably.
        centre, scale, x_map = mu0.copy(), sd0.copy(), None
        lin = linear_fit(obj.replayer, obj.tau_real, floor, obj.fit) if cfg.linear and np.isfinite(floor) else None
        if lin is not None and lin.linear.all():  # nothing nonlinear: the solve is the identification
            return _linear_result(spec, obj, lin, cost_init, rng, cfg, t0)
        if (cfg.warm_start or not cfg.distribution) and np.isfinite(floor):
            x_map, post, start = (lin.x, lin.cov, 0.0) if lin is not None else _least_squares(obj, floor, cfg)
            centre, scale = x_map, np.minimum(sd0, 3.0 * np.sqrt(np.diag(post)))
            if not cfg.distribution:
                return _point_result(spec, obj, x_map, post, cost_init, rng, cfg, t0, start, lin)
        elif not cfg.distribution:
            raise ValueError("identify: a point estimate (distribution: false) needs a noise floor, and these "
                             "measurements give none (one trial too short to estimate it from its own signal?)")
        es = cma.CMAEvolutionStrategy(np.zeros(len(free)), cfg.sigma0, {
            "popsize": cfg.popsize, "CMA_mu": cfg.elite, "seed": cfg.seed + 1, "maxiter": cfg.max_iter,
            "verbose": -9, "CMA_diagonal": False})
        to_phys = lambda z: centre + scale * np.asarray(z)  # noqa: E731
        feasible = lambda z: bool(np.all((to_phys(z) >= lo) & (to_phys(z) <= hi)))  # noqa: E731
        trace, best_hist, reason = [], [], "budget"
        bar = tqdm(total=cfg.max_iter, desc="identify (CMA-ES)", unit="gen", disable=not progress, leave=False)
        for it in range(cfg.max_iter):
            Z = es.ask()
            for k in range(len(Z)):
                for _ in range(cfg.max_resample):
                    if feasible(Z[k]):
                        break
                    Z[k] = es.ask(1)[0]
                else:
                    Z[k] = (np.clip(to_phys(Z[k]), lo, hi) - centre) / scale
            J, lost = obj(np.array([to_phys(z) for z in Z]))
            es.tell(Z, J.tolist())
            mu, cov = _phys_distribution(es, centre, scale)
            rec = {"iteration": it, "cost_mean": float(J.mean()), "cost_best": float(J.min()),
                   "cost_elite": float(np.sort(J)[: cfg.elite].mean()), "lost": int(lost.sum()),
                   "mu": mu.tolist(), "sigma": np.sqrt(np.diag(cov)).tolist()}
            trace.append(rec)
            best_hist.append(rec["cost_elite"])
            bar.update(1)
            bar.set_postfix(cost=f"{rec['cost_mean']:.3f}", elite=f"{rec['cost_elite']:.3f}")
            if on_generation:
                on_generation(rec)
            if it + 1 >= cfg.min_iter and np.isfinite(floor) and rec["cost_mean"] <= cfg.floor_factor * floor:
                reason = f"converged: mean cost within {cfg.floor_factor:g}x the noise floor {floor:.4f} N·m"
                break
            if len(best_hist) > cfg.patience:
                old = best_hist[-cfg.patience - 1]
                if old - best_hist[-1] < cfg.tol * old:
                    reason = f"converged: elite cost improved < {cfg.tol:.1%} in {cfg.patience} generations"
                    break
            if es.stop():
                reason = "cma: " + ", ".join(es.stop())
                break
        bar.close()
        mu, cov = _phys_distribution(es, centre, scale)
        if x_map is not None:
            # CMA-ES's mean random-walks along weakly sensed directions; keep the least-squares
            # point instead when it reproduces the measurements better.
            J_pts = obj(np.array([mu, x_map]))[0]
            if J_pts[1] < J_pts[0]:
                mu = x_map
                reason += f"; mean: least-squares estimate from start {_start_text(start)} (lower cost than the CMA-ES mean)"
        final_spec = spec.with_distribution(mu, cov)
        unc = calibrated(obj.replayer, obj.tau_real, mu, obj.fit)
        cost_final = float(obj(final_spec.sample(rng, cfg.popsize))[0].mean())
        wall = time.perf_counter() - t0
        return IdentifyResult(final_spec, [e.name for e in free], [e.unit for e in free], mu0, sd0, mu, cov,
                              cost_init, cost_final, trace, obj.steps, wall, reason, unc,
                              lin.summary(spec.free_names) if lin is not None else {})
    finally:
        obj.close()


def _linear_result(spec: ModelSpec, obj: DroidObjective, lin, cost_init: float, rng, cfg: IdentifyConfig,
                   t0: float) -> IdentifyResult:
    """Phi* = the linear least-squares posterior N(x, cov) when every free element is linear."""
    final_spec = spec.with_distribution(lin.x, lin.cov)
    unc = calibrated(obj.replayer, obj.tau_real, lin.x, obj.fit)
    cost_final = float(obj(final_spec.sample(rng, cfg.popsize))[0].mean())
    b = lin.base
    reason = (f"linear least squares ({len(spec.free)} elements, regressor rank {b['rank']} of {b['parameters']}, "
              f"{lin.wall_time:.2f} s); no CMA-ES: nothing nonlinear to search")
    return IdentifyResult(final_spec, spec.free_names, [e.unit for e in spec.free], spec.mean(), spec.std(), lin.x,
                          lin.cov, cost_init, cost_final, [], obj.steps, time.perf_counter() - t0, reason, unc,
                          lin.summary(spec.free_names))


def _point_result(spec: ModelSpec, obj: DroidObjective, x: np.ndarray, cov: np.ndarray, cost_init: float, rng,
                  cfg: IdentifyConfig, t0: float, start: float, lin) -> IdentifyResult:
    """The point estimate x with its least-squares posterior: Phi* without the CMA-ES search."""
    final_spec = spec.with_distribution(x, cov)
    unc = calibrated(obj.replayer, obj.tau_real, x, obj.fit)
    cost_final = float(obj(final_spec.sample(rng, cfg.popsize))[0].mean())
    how = "linear" if lin is not None else f"from start {_start_text(start)}"
    return IdentifyResult(final_spec, spec.free_names, [e.unit for e in spec.free], spec.mean(), spec.std(), x, cov,
                          cost_init, cost_final, [], obj.steps, time.perf_counter() - t0,
                          f"point estimate: least squares {how}; no CMA-ES (distribution: false)", unc,
                          lin.summary(spec.free_names) if lin is not None else {})


def _least_squares(obj: DroidObjective, floor: float, cfg: IdentifyConfig) -> tuple[np.ndarray, np.ndarray, float]:
    """The least-squares fit from the starts of `cfg.warm_starts`: (estimate, Laplace cov, start) of the cheapest.

    Starts are tried in order; once a fit reproduces the trials within `floor_factor` of the noise
    floor no later start can do meaningfully better, so the rest are skipped, unless `ls_tol` is 0
    (the exhaustive fit: every iteration of every start, the cheapest wins)."""
    rep = obj.replayer
    mu0, sd0 = rep.spec.mean(), rep.spec.std()
    lo, hi = rep.spec.bounds()
    trusted, J_mu0 = trusted_jacobian(rep, obj.fit)
    fits, costs = [], []
    for k in cfg.warm_starts:
        x0 = mu0 + _start_offsets(rep.spec, k) * sd0 * ~trusted
        fits.append(map_fit(rep, obj.tau_real.mean(axis=0), floor, cfg.warm_iters, group=obj.fit, x0=x0,
                            trusted=trusted, tol=cfg.ls_tol, J0=J_mu0 if np.array_equal(np.clip(x0, lo, hi), mu0) else None)[:2])
        costs.append(float(obj(fits[-1][0][None])[0][0]))
        if cfg.ls_tol > 0 and costs[-1] <= cfg.floor_factor * floor:
            break
    best = int(np.argmin(costs))
    return fits[best][0], fits[best][1], cfg.warm_starts[best]


def _start_text(k) -> str:
    return "/".join(f"{v:g}" for v in k) if isinstance(k, tuple) else f"{k:g}"


def _start_offsets(spec, k) -> np.ndarray | float:
    """A warm start's offsets in prior sigmas: k for every element, or per contact one k of the list."""
    if not isinstance(k, tuple):
        return k
    groups = contacts(spec)
    if len(k) != len(groups):
        raise ValueError(f"identify.warm_starts: the entry {list(k)} lists {len(k)} offsets; expected one per "
                         f"stick-slip contact of the spec ({len(groups)}: "
                         f"{'; '.join(' + '.join(spec.free_names[j] for j in ks) for ks in groups.values()) or 'none'})")
    out = np.zeros(len(spec.free))
    for v, ks in zip(k, groups.values()):
        out[ks] = v
    return out


def _phys_distribution(es: cma.CMAEvolutionStrategy, mu0: np.ndarray, sd0: np.ndarray):
    """CMA-ES mean and covariance (sigma^2 C) mapped back to physical units."""
    mean = mu0 + sd0 * es.mean
    C = es.sigma**2 * es.C
    return mean, C * np.outer(sd0, sd0)
