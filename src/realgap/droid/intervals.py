"""Uncertainty of a success rate: over the runs (binomial) and over the training seeds.

A policy method's success rate mixes two kinds of chance: which evaluation episodes were drawn and
which policies PPO happened to train. The Wilson interval counts only the first; it treats 30 runs
of 3 policies as 30 independent draws. The hierarchical bootstrap counts both: it resamples the
training seeds, then each chosen seed's own runs, so one seed that failed widens the interval as a
rerun on another machine (another set of policies) would. But a percentile bootstrap has nothing to
resample where every seed scored the same (all 10 of 10): it collapses to a point, although a new
policy could still fail. The seeds interval (`seeds95`) is therefore the hull of the bootstrap and
the Wilson interval over seeds, which treats each policy as one draw (the cluster-level analysis:
sound at 0 and 100 %, and as wide as the seed count warrants). `benchmarks/interval_coverage.py`
measures the three on synthetic policies with a known mean.
"""

from __future__ import annotations

import numpy as np

Z95 = 1.959963984540054


def wilson(successes: float, n: int, z: float = Z95) -> tuple[float, float]:
    """95 % Wilson score interval of a binomial proportion (sound at 0 % and 100 %, unlike the Wald one).
    `successes` may be fractional (a mean of per-seed rates times the seed count)."""
    if n <= 0:
        return float("nan"), float("nan")
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))


def _by_seed(success, policy) -> list[np.ndarray]:
    success, policy = np.asarray(success, float), np.asarray(policy)
    return [success[policy == s] for s in np.unique(policy)]


def bootstrap_replicates(success: np.ndarray, policy: np.ndarray, n_boot: int, rng: np.random.Generator) -> np.ndarray:
    """`n_boot` success rates, each from seeds drawn with replacement and, per drawn seed, its runs drawn
    with replacement (the two stages of a hierarchical bootstrap), all replicates in one array draw."""
    runs = _by_seed(success, policy)
    counts = np.array([len(r) for r in runs])
    table = np.zeros((len(runs), counts.max()))
    for i, r in enumerate(runs):
        table[i, : len(r)] = r
    seeds = rng.integers(len(runs), size=(n_boot, len(runs)))
    n = counts[seeds][..., None]                                   # (B, m, 1) runs of each drawn seed
    picks = np.floor(rng.random((n_boot, len(runs), counts.max())) * n).astype(int)
    used = np.arange(counts.max()) < n                              # the first n_s draws of seed s count
    vals = table[seeds[..., None], picks] * used
    return vals.sum(axis=(1, 2)) / used.sum(axis=(1, 2))


def percentile(replicates: np.ndarray, level: float = 0.95) -> tuple[float, float]:
    a = (1 - level) / 2
    lo, hi = np.quantile(replicates, [a, 1 - a])
    return float(lo), float(hi)


def seeds_wilson(per_seed_rates) -> tuple[float, float]:
    """Wilson interval of the mean over policies with one draw per policy (n = number of seeds)."""
    r = np.asarray(per_seed_rates, float)
    return wilson(float(r.sum()), len(r))


def hull(a, b) -> tuple[float, float]:
    return float(min(a[0], b[0])), float(max(a[1], b[1]))


def seeds_interval(bootstrap95, per_seed_rates) -> tuple[float, float]:
    """The seeds interval: the bootstrap's, widened to the Wilson interval over seeds where it is narrower."""
    return hull(bootstrap95, seeds_wilson(per_seed_rates))


def summarise(success, policy, n_boot: int, seed: int) -> dict:
    """Rate, its binomial interval over runs, its bootstrap interval over seeds and runs, and the
    seeds interval (hull of that bootstrap and the Wilson interval over seeds)."""
    success = np.asarray(success, bool)
    k, n = int(success.sum()), int(len(success))
    reps = bootstrap_replicates(success, policy, n_boot, np.random.default_rng(seed))
    per_seed = [float(r.mean()) for r in _by_seed(success, policy)]
    boot = percentile(reps)
    return {"rate": k / n if n else float("nan"), "successes": k, "runs": n, "binomial95": wilson(k, n),
            "seeds_runs95": boot, "seeds95": seeds_interval(boot, per_seed), "per_seed": per_seed,
            "policies": len(per_seed)}
