"""Active probing (issue item 5c): the next wiggle where the GP's predictive variance is largest.

Which wiggle that is cannot be known exactly: the variance belongs to the observation a wiggle
produces, and that observation exists only once the wiggle is made. The proxy used here is the
training data as a forward model. Every training step records where the tool was relative to the
bottleneck (pose - label, x-y) and the observation it saw there; the GP's predictive variance on
that step's input window (`VarianceMap`) is what the GP would say of a wiggle to that place.
A candidate wiggle to offset o (from the start) reaches o - b relative to the bottleneck b, and b
is known only through the running inverse-variance aggregate N(m, s^2) (the same one adaptive
stopping reads, with the steps' correlated errors). A candidate's score is the expected variance
over that belief: the mean of the map at o - b for `samples` draws of b. Each step, `candidates`
random wiggles of the random baseline's size (uniform within +-wiggle) are scored and the rule picks one.

Rules: "max_variance" (the issue's: probe where the GP knows least), "min_variance" (probe where
the observation is expected to be most informative, i.e. the step that lowers the aggregate's
variance most: its weight 1/sigma^2 is largest). The first `gp.steps` wiggles, before any
estimate exists, are the random baseline's own.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from realgap.bottleneck import estimators as es

RULES = ("max_variance", "min_variance")


@dataclass(frozen=True)
class ProbeConfig:
    """`bottleneck.execute.active` of params.yaml."""

    rule: str = "max_variance"
    candidates: int = 8  # random candidate wiggles scored per step
    samples: int = 16  # draws of the bottleneck from the running aggregate per candidate

    @classmethod
    def from_params(cls, p: dict) -> "ProbeConfig":
        unknown = set(p) - set(cls.__dataclass_fields__)
        if unknown:
            raise KeyError(f"bottleneck.execute.active: unknown key(s) {sorted(unknown)}; "
                           f"expected {sorted(cls.__dataclass_fields__)}")
        cfg = cls(**p)
        if cfg.rule not in RULES:
            raise ValueError(f"bottleneck.execute.active.rule = {cfg.rule!r}; expected one of {list(RULES)}")
        if int(cfg.candidates) < 1 or int(cfg.samples) < 1:
            raise ValueError(f"bottleneck.execute.active: candidates = {cfg.candidates}, samples = {cfg.samples}; "
                             "expected integers >= 1")
        return cfg


class VarianceMap:
    """The GP's predictive variance (x + y) at each training step, looked up by where the tool was
    relative to the bottleneck: `rel` (n, 2) positions, `var` (n,) [m^2]."""

    def __init__(self, rel: np.ndarray, var: np.ndarray):
        self.tree, self.var = cKDTree(np.asarray(rel, dtype=float).reshape(-1, 2)), np.asarray(var).ravel()

    @classmethod
    def from_training(cls, gp: es.GPEstimator, obs: dict, label: np.ndarray) -> "VarianceMap":
        h = es.history(es.step_features(obs, gp.features), gp.steps)
        _, sd = gp.predict(h)
        rel = es.latest_pose(obs, gp.steps)[..., :2] - label[:, None, :2]
        return cls(rel, (sd[..., :2] ** 2).sum(-1))

    def __call__(self, q: np.ndarray) -> np.ndarray:
        """(..., 2) positions relative to the bottleneck -> (...) the nearest training step's variance."""
        _, j = self.tree.query(q.reshape(-1, 2))
        return self.var[j].reshape(q.shape[:-1])


def choose(vmap: VarianceMap, cand: np.ndarray, mean: np.ndarray, std: np.ndarray, rule: str, samples: int,
           rng: np.random.Generator) -> np.ndarray:
    """Per episode, the candidate (B, C, 2) whose expected variance over the belief b ~ N(mean, std^2)
    (B, 2) is largest (or smallest): -> the index (B,)."""
    b = mean[:, None] + std[:, None] * rng.normal(size=(len(mean), samples, 2))
    score = vmap(cand[:, :, None] - b[:, None]).mean(-1)  # (B, C)
    return score.argmax(1) if rule == "max_variance" else score.argmin(1)


class Prober:
    """The wiggle chooser `episodes.explore` calls before each step: (k, observations so far) -> (B, 2)."""

    def __init__(self, gp: es.GPEstimator, vmap: VarianceMap, cfg: ProbeConfig, wiggle: float,
                 first: np.ndarray, rng: np.random.Generator):
        self.gp, self.vmap, self.cfg, self.wiggle, self.first, self.rng = gp, vmap, cfg, wiggle, first, rng
        self.mu, self.sd = [], []  # the GP's per-step estimates so far, one window per step

    def __call__(self, k: int, obs: list[dict]) -> np.ndarray:
        if k < self.gp.steps:  # no estimate yet: the random baseline's wiggles
            return self.first[:, k]
        newest = {key: np.concatenate([o[key] for o in obs[-self.gp.steps:]], axis=1) for key in obs[0]}
        mu, sd = es.estimates(self.gp, newest)  # the newest window only: (B, 1, 3)
        self.mu.append(mu), self.sd.append(sd)
        run_mu, run_sd = es.running_inverse_variance(np.concatenate(self.mu, 1), np.concatenate(self.sd, 1),
                                                     self.gp.rho)
        n = len(mu)
        cand = self.rng.uniform(-self.wiggle, self.wiggle, size=(n, int(self.cfg.candidates), 2))
        pick = choose(self.vmap, cand, run_mu[:, -1, :2], run_sd[:, -1, :2], self.cfg.rule, int(self.cfg.samples),
                      self.rng)
        return cand[np.arange(n), pick]
