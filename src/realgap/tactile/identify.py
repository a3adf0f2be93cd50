"""Per-taxel dynamics identification (thesis §6.2.2): Ω*_i = N(μ*_i, Σ*_i) by CMA-ES, cost Eq. 6.1.

Beyond the thesis's four (mass, stiffness, damping, gap), each taxel has the base contact's time
constant (MuJoCo's contact stiffness is an acceleration) and its read-out saturation F_s: the
model reports F_s (1 - exp(-F/F_s)) of the touch force, so a piezoresistive skin's compression
of large forces is not forced into the dynamics parameters (where it would not extrapolate from
the calibration indenter to others).

Every taxel runs its own CMA-ES (pycma), but all of them advance together: generation g asks
each taxel's strategy for P candidates, and one `mujoco.rollout` call simulates P cells models
(one per population member), each holding one cell per calibration trial with that trial's
taxel set to the member's candidate. So one call covers all taxels × trials × the population.

CMA-ES searches z with θ = exp(log μ_init + s_init · z) (all five parameters are positive and
spread over decades), starting from Ω_init: z ~ N(0, I). Cost Eq. 6.1 per taxel: the mean
absolute difference between simulated and real responses over the taxel's trials, each
normalised by its maximum over those trials, plus w2 Σ f(p_n) with f = exp(2 p/p_max) above the
upper bound and its mirror exp(2 p_min/p) below the lower one (MuJoCo clamps contact time
constants below two timesteps silently, so the lower bound matters as much as the upper).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import cma
import numpy as np

from realgap.tactile import indentation as ind
from realgap.tactile import sensor as S

IDENTIFIED = S.PARAMS + S.READOUT  # the coded vector: dynamics, then read-out
N_PHYS = len(S.PARAMS)


@dataclass(frozen=True)
class Config:
    popsize: int = 10
    elite: int = 5
    generations: int = 25
    sigma0: float = 1.0
    w1: float = 1.0
    w2: float = 1.0
    seed: int = 0
    refine: int = 6  # Levenberg–Marquardt iterations after CMA-ES (0: the CMA-ES mean)
    hierarchical: int = 0  # empirical-Bayes rounds of the sheet prior after the per-taxel fits (0: none)
    threads: int = 2

    @classmethod
    def from_params(cls, p, threads: int = 1) -> "Config":
        keys = ("popsize", "elite", "generations", "sigma0", "w1", "w2", "seed", "refine")
        c = cls(**{k: type(getattr(cls, k))(p[k]) for k in keys}, threads=int(threads),
                hierarchical=int(p["hierarchical"]) if "hierarchical" in p else 0)
        if not 1 <= c.elite <= c.popsize:
            raise ValueError(f"tactile.identify.elite = {c.elite}: expected 1..popsize ({c.popsize})")
        return c


@dataclass(frozen=True)
class Prior:
    """Ω_init in the coded space: log-mean and log-std per parameter, and physical bounds."""

    mean: np.ndarray  # (5,) physical μ_init
    log_std: np.ndarray  # (5,)
    lower: np.ndarray
    upper: np.ndarray

    @classmethod
    def from_params(cls, p) -> "Prior":
        get = lambda key: np.array([float(p[key][k]) for k in IDENTIFIED])  # noqa: E731
        prior = cls(get("mean"), get("log_std"), get("lower"), get("upper"))
        if np.any(prior.lower >= prior.upper) or np.any(prior.lower <= 0):
            raise ValueError("tactile.prior: expected 0 < lower < upper for every parameter")
        return prior

    def decode(self, z: np.ndarray) -> np.ndarray:
        return self.mean * np.exp(self.log_std * np.asarray(z))

    def encode(self, x: np.ndarray) -> np.ndarray:
        return np.log(np.asarray(x) / self.mean) / self.log_std

    def penalty(self, x: np.ndarray) -> np.ndarray:
        """Σ_n f(p_n) of Eq. 6.1 (with the lower-bound mirror), over the last axis."""
        up = np.where(x > self.upper, np.exp(np.minimum(2 * x / self.upper, 50.0)), 0.0)
        lo = np.where(x < self.lower, np.exp(np.minimum(2 * self.lower / np.maximum(x, 1e-30), 50.0)), 0.0)
        return (up + lo).sum(axis=-1)


def normalise(x: np.ndarray, groups: np.ndarray, n_groups: int) -> np.ndarray:
    """Divide responses (..., n_trials, T) by the maximum over each group's trials (a taxel's)."""
    peak = np.zeros(x.shape[:-2] + (n_groups,))
    per_trial = x.max(axis=-1)
    for g in range(n_groups):  # groups are taxels: a loop over 72, not over samples
        sel = groups == g
        if sel.any():
            peak[..., g] = per_trial[..., sel].max(axis=-1)
    return x / np.maximum(peak[..., groups], 1e-12)[..., None]


def cost(sim: np.ndarray, real_norm: np.ndarray, taxel: np.ndarray, n_taxels: int, x: np.ndarray,
         prior: Prior, cfg: Config) -> np.ndarray:
    """Eq. 6.1 per population member and taxel: sim (P, n_trials, T) touch forces, real_norm
    (n_trials, T) normalised, x (P, n_taxels, 5) -> (P, n_taxels)."""
    err = np.abs(normalise(sim, taxel, n_taxels) - real_norm).mean(axis=-1)  # (P, n_trials)
    per_taxel = np.zeros(err.shape[:-1] + (n_taxels,))
    np.add.at(per_taxel, (slice(None), taxel), err)
    counts = np.bincount(taxel, minlength=n_taxels)
    return cfg.w1 * per_taxel / np.maximum(counts, 1) + cfg.w2 * prior.penalty(x)


@dataclass
class Result:
    taxels: np.ndarray  # (k,) identified taxel indices
    mean_z: np.ndarray  # (k, 6) μ*, coded: the CMA-ES mean refined (see refine)
    cov_z: np.ndarray  # (k, 6, 6) CMA-ES covariance σ² C, coded (the thesis's Σ*)
    cov_laplace: np.ndarray  # (k, 6, 6) Laplace posterior at μ*, coded: the per-taxel uncertainty
    cost_init: np.ndarray  # (k,) Eq. 6.1 at μ_init
    cost_final: np.ndarray  # (k,) at μ*
    trace: list  # per generation: mean of the taxels' best costs
    wall: float
    rollout_calls: int
    sheet: dict | None = None  # the hierarchical prior: {"mean": (6,), "cov": (6, 6)} coded, and its rounds

    def mean(self, prior: Prior) -> np.ndarray:
        """μ* in physical units (k, 6)."""
        return prior.decode(self.mean_z)

    def std_z(self) -> np.ndarray:
        """Posterior standard deviations of z (k, 6)."""
        return np.sqrt(np.einsum("kii->ki", self.cov_laplace))

    def log_std(self, prior: Prior) -> np.ndarray:
        """Σ* as standard deviations of log θ (k, 6)."""
        return self.std_z() * prior.log_std


def identify(tips: np.ndarray, real: np.ndarray, taxel: np.ndarray, uv: np.ndarray, prior: Prior,
             cfg: Config, profile: ind.Profile, geo: S.Geometry = S.Geometry(), progress=None) -> Result:
    """Identify the taxels that the trials target.

    tips (n_trials, T, 3), real (n_trials, T) baseline-free response of each trial's own taxel,
    taxel (n_trials,) target taxel index, uv calibrated sheet coordinates.
    """
    t0 = time.perf_counter()
    ids, local = np.unique(taxel, return_inverse=True)
    k = len(ids)
    cells = ind.Cells(tips, ids[local], uv, profile, geo, cfg.threads)
    real_norm = normalise(real[None], local, k)[0]
    opts = {"popsize": cfg.popsize, "CMA_mu": cfg.elite, "maxiter": cfg.generations, "verbose": -9}
    es = [cma.CMAEvolutionStrategy(np.zeros(len(IDENTIFIED)), cfg.sigma0, {**opts, "seed": cfg.seed + 1 + i})
          for i in range(k)]

    def simulate(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # z (P, k, 5) -> sim (P, n_trials, T), x
        x = prior.decode(z)
        force = cells.simulate(x[:, local, :N_PHYS]).transpose(0, 2, 1)  # (P, n_trials, T)
        return S.saturating(force, x[:, local, N_PHYS:]), x

    def run(z: np.ndarray) -> np.ndarray:  # -> costs (P, k)
        sim, x = simulate(z)
        return cost(sim, real_norm, local, k, x, prior, cfg)

    calls = 0
    cost_init = run(np.zeros((1, k, len(IDENTIFIED))))[0]
    calls += 1
    trace = []
    for g in range(cfg.generations):
        Z = np.stack([np.asarray(e.ask()) for e in es], axis=1)  # (P, k, 5)
        J = run(Z)
        calls += 1
        for i, e in enumerate(es):
            e.tell(list(Z[:, i]), J[:, i].tolist())
        trace.append({"generation": g, "best": float(J.min(axis=0).mean()), "mean": float(J.mean())})
        if progress:
            progress(trace[-1])
    cma_z = np.stack([e.mean for e in es])
    cov_z = np.stack([e.sigma ** 2 * e.C for e in es])
    mean_z, cov_post = refine(simulate, cma_z, real_norm, local, k, cfg.refine)
    calls += 2 + cfg.refine
    sheet = None
    for r in range(cfg.hierarchical):
        # empirical Bayes (one EM round each): the sheet's mean and spread from every taxel's posterior,
        # then each taxel again under that prior instead of Ω_init. Directions the responses cannot see
        # keep the spread they had (E[(z-m)(z-m)ᵀ + Σ] does not shrink them); seen ones get the sheet's.
        m_sheet, cov_sheet = sheet_prior(mean_z, cov_post)
        mean_z, cov_post = refine(simulate, mean_z, real_norm, local, k, cfg.refine, prior=(m_sheet, cov_sheet))
        calls += 2 + cfg.refine
        sheet = {"mean": m_sheet, "cov": cov_sheet, "rounds": r + 1}
    cost_final = run(mean_z[None])[0]
    calls += 1
    return Result(ids, mean_z, cov_z, cov_post, cost_init, cost_final, trace, time.perf_counter() - t0, calls,
                  sheet)


def sheet_prior(z: np.ndarray, cov: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """EM update of the sheet's population N(m, S) from per-taxel posteriors N(z_i, Σ_i) (coded):
    m = mean z_i, S = mean[(z_i - m)(z_i - m)ᵀ + Σ_i]."""
    m = z.mean(axis=0)
    d = z - m
    S = (np.einsum("ki,kj->ij", d, d) + cov.sum(axis=0)) / len(z)
    return m, 0.5 * (S + S.T)


def _scaled(sim_norm: np.ndarray, real_norm: np.ndarray, local: np.ndarray, k: int) -> np.ndarray:
    """sim_norm times, per taxel, the least-squares factor onto real_norm: the real maximum is
    one noisy sample, so dividing by it scales a taxel's responses by a random factor that no
    dynamics parameter should chase (the L1 cost of Eq. 6.1 keeps the plain normalisation)."""
    num = np.zeros(sim_norm.shape[:-2] + (k,))
    den = np.zeros_like(num)
    for i in range(k):  # per taxel: sums over its trials and samples
        sel = local == i
        num[..., i] = (sim_norm[..., sel, :] * real_norm[sel]).sum(axis=(-1, -2))
        den[..., i] = (sim_norm[..., sel, :] ** 2).sum(axis=(-1, -2))
    return sim_norm * (num / np.maximum(den, 1e-12))[..., local, None]


def _stencil(simulate, z: np.ndarray, real_norm: np.ndarray, local: np.ndarray, k: int, h):
    """Residuals at z and their central-difference Jacobian (steps h, scalar or (k, 6)), every
    taxel at once: one rollout of 1 + 2·5 population members. -> r (k, n), J (k, n, 5)."""
    d = z.shape[1]
    h = np.broadcast_to(np.asarray(h, float), z.shape)
    dz = np.eye(d)[:, None, :] * h[None]  # (d, k, d)
    sim, _ = simulate(np.concatenate([z[None], z[None] + dz, z[None] - dz]))
    res = _scaled(normalise(sim, local, k), real_norm, local, k) - real_norm  # (1 + 2d, n_trials, T)
    r = np.stack([res[0, local == i].ravel() for i in range(k)])
    J = np.stack([((res[1:1 + d, local == i] - res[1 + d:, local == i]) / (2 * h[i][:, None, None]))
                  .reshape(d, -1).T for i in range(k)])
    return r, J


def refine(simulate, mean_z: np.ndarray, real_norm: np.ndarray, local: np.ndarray, k: int, iters: int,
           h: float = 0.05, prior: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Levenberg–Marquardt from the CMA-ES mean on the normalised residuals with the prior
    N(0, I) of Ω_init, then the Laplace posterior there: (JᵀJ / (s² f) + I)⁻¹, s² the residuals' mean
    square at the CMA-ES mean (noise and misfit together), f the AR(1) factor of their correlation
    in time. Each iteration is one rollout.

    CMA-ES's own σ²C measures its step size, not what the data pin down, and its mean stops
    short of the precision the data allow; this gives both Ω*'s mean and its covariance.
    `prior` (m, S): the coded prior N(m, S) instead of Ω_init's N(0, I) (the hierarchical sheet prior).
    -> (z (k, 6), cov (k, 6, 6)).
    """
    d = mean_z.shape[1]
    eye = np.eye(d)
    m0, P = (np.zeros(d), eye) if prior is None else (prior[0], np.linalg.inv(prior[1]))
    quad = lambda z: np.einsum("ki,ij,kj->k", z - m0, P, z - m0)  # noqa: E731  prior's squared distance
    z = mean_z.copy()
    r, J = _stencil(simulate, z, real_norm, local, k, h)
    s2 = np.maximum((r ** 2).mean(axis=1), 1e-12)[:, None, None]
    F = (r ** 2).sum(axis=1) / s2[:, 0, 0] + quad(z)
    lam = np.full(k, 1e-2)
    for _ in range(iters):
        H = np.einsum("kni,knj->kij", J, J) / s2 + P
        g = np.einsum("kni,kn->ki", J, r) / s2[:, :, 0] + (z - m0) @ P
        step = -np.linalg.solve(H + lam[:, None, None] * np.einsum("kii->ki", H)[:, :, None] * eye, g[..., None])[..., 0]
        r_try, J_try = _stencil(simulate, z + step, real_norm, local, k, h)
        F_try = (r_try ** 2).sum(axis=1) / s2[:, 0, 0] + quad(z + step)
        ok = F_try < F
        z[ok], r[ok], J[ok], F[ok] = z[ok] + step[ok], r_try[ok], J_try[ok], F_try[ok]
        lam = np.where(ok, lam / 3, lam * 4)
    # The responses are not smooth at the scale of a fixed step (contact onsets fall between
    # timesteps), so the final Jacobian is taken again with each parameter's step at its own
    # posterior spread: a secant over the range the posterior claims, not a local slope.
    cov = np.linalg.inv(np.einsum("kni,knj->kij", J, J) / s2 + P)
    r, J = _stencil(simulate, z, real_norm, local, k, np.clip(np.sqrt(np.einsum("kii->ki", cov)), 1e-3, 0.5))
    # Misfit makes neighbouring samples' residuals alike: with lag-1 correlation ρ a residual
    # series carries (1 - ρ)/(1 + ρ) as much information as white noise of the same variance.
    infl = _ar1_inflation(r, real_norm.shape[-1])
    return z, np.linalg.inv(np.einsum("kni,knj->kij", J, J) / (s2 * infl[:, None, None]) + P)


def _ar1_inflation(r: np.ndarray, steps: int) -> np.ndarray:
    """(1 + ρ)/(1 - ρ) per taxel from the lag-1 autocorrelation of its residuals (k, n_trials·steps)
    within trials; 1 for uncorrelated (or anti-correlated) residuals."""
    x = r.reshape(len(r), -1, steps)
    rho = (x[..., 1:] * x[..., :-1]).sum(axis=(1, 2)) / np.maximum((x ** 2).sum(axis=(1, 2)), 1e-30)
    rho = np.clip(rho, 0.0, 0.95)
    return (1 + rho) / (1 - rho)
