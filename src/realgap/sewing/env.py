"""The DQN environment of the stitch (thesis §3.2.3, Eq. 3.1), on a precomputed action lattice.

State: the device position relative to the mandrel (the thesis's state) plus what the reward
depends on and a position alone does not say: the step index, the previous move (the smoothness
term needs the previous point) and the geometry of the next action grid (its centre μ̄ₜ₊₁
relative to the device, its half-width σ̄ₜ₊₁, and the mean's direction after it), so one
network generalises over the steps instead of learning each step's geometry from t alone.
Action: one of 126 candidates around μ̄ₜ₊₁. Reward (Eq. 3.1, weighted as in Tab. 3.2):

    r = −w1·ΔΦ/7 − w2·|s′ − s| / ℓ − w3·∠(s − s₋, s′ − s) + bias

ΔΦ: Σ_j |q′_j − q_j| of the IK configurations [rad]; ∠: the angle between consecutive moves
[rad] (0 when a move is zero); ℓ the mean trajectory's step length. The thesis writes ℓ as
|s′_mean − s_mean|, which can be read per step (ℓₜ = |μ̄ₜ₊₁ − μ̄ₜ|, floored at δ: `length_ref:
step`) or as the mean's typical step (ℓ = length of μ̄ / N: `length_ref: tube`, the default). Read
per step, the term's sum Σ|Δs|/ℓₜ is not the trajectory's length but a length weighted by where
μ̄ happens to move slowly: its best path stands still where μ̄ is slow and jumps where μ̄ is fast,
longer than the shortest path and many times jerkier (exact lattice optimum of the return, see
README). With one ℓ for the tube the term sums to w2 · length / ℓ, the "penalty for a longer
trajectory" the thesis states, and keeps its scale (≈ w2 per step along μ̄).

A move that leaves the free voxels or an IK configuration that collides is refused: reward
−`collision_penalty`, the device stays where it was and the step is tried again (the thesis
"restarts the current iteration"), so no state outside the space is ever entered. An episode
ends at μ̄_N or after `max_steps` (Tab. 3.1's 284 steps) attempts.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from realgap.params import config_from_dict
from realgap.rl.envs import SEWING_ID, EnvEntry, register
from realgap.sewing import lattice as lat_mod
from realgap.sewing import reward
from realgap.tasks.sewing import TASK

ENV_ID = SEWING_ID
POS_SCALE, MOVE_SCALE = 0.05, 0.005  # [m]: observation scales


@dataclass(frozen=True)
class SewingEnvConfig:
    lattice: str | None = None  # path of a saved Lattice; None: a small synthetic tube (smoke tests)
    weights: tuple = (1.0, 10.0, 1.0)  # w1, w2, w3
    bias: float = 10.0
    length_ref: str = "tube"  # ℓ of the length term: "tube" (μ̄'s mean step) or "step" (per step, floored)
    ratio_floor: float = 0.002  # [m]: one voxel; keeps the per-step ratio finite where the mean pauses
    collision_penalty: float = 20.0
    max_steps: int = 284  # Tab. 3.1: steps per episode, refused moves included
    reward_scale: float = 1.0  # the learner sees scale * r: same optimal policy, smaller Q-targets

    @classmethod
    def from_dict(cls, d) -> "SewingEnvConfig":
        return config_from_dict(cls, d, "sewing env", weights=lambda w: tuple(float(x) for x in w))

    def __post_init__(self):
        if self.length_ref not in ("tube", "step"):
            raise ValueError(f"sewing env config: field 'length_ref': {self.length_ref!r}; expected 'tube' or 'step'")


def default_config() -> SewingEnvConfig:
    return SewingEnvConfig()


def synthetic_lattice(n: int = 12) -> lat_mod.Lattice:
    """A straight 4 cm tube with a bend, no arm: what the env runs on without a trial's lattice."""
    s = np.linspace(0, 1, n)
    mu = np.zeros((n, 6))
    mu[:, 0], mu[:, 2] = 0.04 * s, 0.01 * np.sin(np.pi * s)
    sigma = np.full((n, 6), 0.004)
    from realgap.sewing.space import build

    space = build(mu[:, :3], sigma[:, :3], [], size=0.002)
    return lat_mod.build(mu, sigma, space, arm=None)


class SewingEnv(gym.Env):
    """One stitch on the lattice; `info["success"]` when the episode reaches μ̄_N."""

    metadata = {"render_modes": []}
    info_keys = ("cart_length", "joint_length", "refused")

    def __init__(self, spec=None, config=None):
        self.model_spec = spec
        self.config = SewingEnvConfig.from_dict(config)
        self.lat = lat_mod.Lattice.load(self.config.lattice) if self.config.lattice else synthetic_lattice()
        self.action_space = gym.spaces.Discrete(lat_mod.N_ACTIONS)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (19,), dtype=np.float32)
        mu = self.lat.mu[:, :3]
        self._ref = length_ref(mu, self.config.length_ref, self.config.ratio_floor)
        self.t = self.i = 0

    def set_parameters(self, x) -> None:  # no physics parameters: the stitch is kinematic
        pass

    def _obs(self) -> np.ndarray:
        lat, t = self.lat, self.t
        p = lat.pos[t, self.i]
        nxt, nxt2 = min(t + 1, lat.n - 1), min(t + 2, lat.n - 1)
        rel = (p - lat.mu[t, :3]) / np.maximum(lat.sigma[t], 1e-9)
        # where the next action grid lies relative to the device, how wide it is, where the mean goes
        ahead = (lat.mu[nxt, :3] - p) / MOVE_SCALE
        width = lat.sigma[nxt] / MOVE_SCALE
        turn = (lat.mu[nxt2, :3] - lat.mu[nxt, :3]) / MOVE_SCALE
        return np.concatenate([p / POS_SCALE, rel, self._move / MOVE_SCALE, [t / (lat.n - 1)],
                               ahead, width, turn]).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t, self.i = 0, lat_mod.N_ACTIONS - 1
        self._move = np.zeros(3)
        self.length = self.joint_length = 0.0
        self.steps = self.refused = 0
        self.path = [self.i]
        return self._obs(), {}

    def step(self, action):
        a, t, lat = int(action), self.t, self.lat
        self.steps += 1
        if not (lat.feasible[t, self.i, a] and not lat.collide[t + 1, a]):
            self.refused += 1
            info = {"success": False, "cart_length": self.length, "joint_length": self.joint_length,
                    "refused": self.refused}
            return self._obs(), -self.config.reward_scale * self.config.collision_penalty, False, self.steps >= self.config.max_steps, info
        p, p2 = lat.pos[t, self.i], lat.pos[t + 1, a]
        move = p2 - p
        dphi = float(np.abs(lat.q[t + 1, a] - lat.q[t, self.i]).sum())
        dist = float(np.linalg.norm(move))
        r = float(reward.eq_3_1(dphi, dist, reward.angle(self._move, move), self._ref[t], self.config.weights,
                                self.config.bias))
        self.t, self.i, self._move = t + 1, a, move
        self.length += dist
        self.joint_length += dphi
        self.path.append(a)
        done = self.t == lat.n - 1
        info = {"success": bool(done), "cart_length": self.length, "joint_length": self.joint_length,
                "refused": self.refused}
        return self._obs(), float(self.config.reward_scale * r), done, not done and self.steps >= self.config.max_steps, info


def length_ref(mu: np.ndarray, mode: str, floor: float) -> np.ndarray:
    """ℓ of the length term at each step of a tube with mean positions mu (N, 3)."""
    step = np.linalg.norm(np.diff(mu, axis=0), axis=1)
    if mode == "tube":
        return np.full(len(step), max(float(step.mean()), 1e-9))
    return np.maximum(step, floor)


# The real entry; realgap.rl.envs holds a lazy one that imports this module on first use.
register(EnvEntry(ENV_ID, TASK.name, default_config, SewingEnv))
