"""Uncertainty of a success rate: over the runs (binomial) and over the training seeds (bootstrap).

A policy method's success rate mixes two kinds of chance: which evaluation episodes were drawn and
which policies PPO happened to train. The Wilson interval counts only the first; it treats 30 runs
of 3 policies as 30 independent draws. The hierarchical bootstrap counts both: it resamples the
training seeds, then each chosen seed's own runs, so one seed that failed widens the interval as a
rerun on another machine (another set of policies) would.
"""

from __future__ import annotations

import numpy as np

Z95 = 1.959963984540054


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """95 % Wilson score interval of a binomial proportion (sound at 0 % and 100 %, unlike the Wald one)."""
    if n <= 0:
        return float("nan"), float("nan")
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return float(max(0.0, centre - half)), float(min(1.0, centre + half))


def bootstrap_replicates(success: np.ndarray, policy: np.ndarray, n_boot: int, rng: np.random.Generator) -> np.ndarray:
    """`n_boot` success rates, each from seeds drawn with replacement and, per drawn seed, its runs drawn
    with replacement (the two stages of a hierarchical bootstrap)."""
    success, policy = np.asarray(success, float), np.asarray(policy)
    runs = [success[policy == s] for s in np.unique(policy)]
    out = np.empty(n_boot)
    for b in range(n_boot):
        seeds = rng.integers(len(runs), size=len(runs))
        out[b] = np.mean(np.concatenate([rng.choice(runs[s], size=len(runs[s])) for s in seeds]))
    return out


def percentile(replicates: np.ndarray, level: float = 0.95) -> tuple[float, float]:
    a = (1 - level) / 2
    lo, hi = np.quantile(replicates, [a, 1 - a])
    return float(lo), float(hi)


def summarise(success, policy, n_boot: int, seed: int) -> dict:
    """Rate, its binomial interval over runs and its bootstrap interval over seeds and runs."""
    success = np.asarray(success, bool)
    k, n = int(success.sum()), int(len(success))
    reps = bootstrap_replicates(success, policy, n_boot, np.random.default_rng(seed))
    return {"rate": k / n if n else float("nan"), "successes": k, "runs": n, "binomial95": wilson(k, n),
            "seeds_runs95": percentile(reps), "policies": int(len(np.unique(policy)))}
