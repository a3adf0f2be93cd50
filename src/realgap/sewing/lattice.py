"""The agent's action lattice, computed once per trial: every candidate point of every step, its
IK configuration, whether the arm collides there, and which moves stay in the free voxels.

Thesis §3.2.3: at step t the 126 actions are 125 points on a uniform 5×5×5 grid over
μ̄ₜ₊₁ ± σ̄ₜ₊₁ plus μ̄ₜ₊₁ itself (the grid's centre is μ̄ₜ₊₁ too, so two actions coincide; kept
as the thesis counts them). An episode starts at μ̄₀ and ends at μ̄_N: every action of the last
step lands on μ̄_N. The orientation at step t is μ̄ₜ's. Because the agent always stands on a
lattice point, the environment needs no geometry at run time, only these tables.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from realgap.sewing.space import VoxelSpace

GRID = np.array(list(itertools.product(np.linspace(-1, 1, 5), repeat=3)) + [(0.0, 0.0, 0.0)])
N_ACTIONS = len(GRID)  # 126


@dataclass
class Lattice:
    pos: np.ndarray  # (N, 126, 3) candidate positions, slot frame [m]
    mu: np.ndarray  # (N, 6) μ̄ (positions and rotation vectors)
    sigma: np.ndarray  # (N, 3) the position spread the candidates span (floored)
    q: np.ndarray  # (N, 126, 7) IK joint configurations [rad]
    collide: np.ndarray  # (N, 126) the arm collides at that configuration
    feasible: np.ndarray  # (N-1, 126, 126) move from candidate i at t to j at t+1 stays in free voxels
    ik_error: np.ndarray  # (N, 126) IK residual

    @property
    def n(self) -> int:
        return len(self.mu)

    def save(self, path: Path) -> None:
        from realgap.io import atomic_path

        with atomic_path(path) as tmp:
            np.savez_compressed(tmp, **self.__dict__)

    @classmethod
    def load(cls, path) -> "Lattice":
        with np.load(path) as d:
            return cls(**{k: d[k] for k in d.files})

    def allowed(self, t: int, i: int) -> np.ndarray:
        """Actions at step t from candidate i that stay in the space and do not collide."""
        return self.feasible[t, i] & ~self.collide[t + 1]

    def alive(self) -> np.ndarray:
        """(N, 126): whether from candidate i at step t some sequence of allowed moves reaches μ̄_N
        (backwards over the steps); a move onto a dead candidate can only end in refusals."""
        ok = np.ones((self.n, self.pos.shape[1]), dtype=bool)
        for t in range(self.n - 2, -1, -1):
            ok[t] = (self.feasible[t] & ~self.collide[t + 1][None] & ok[t + 1][None]).any(axis=1)
        return ok


def candidates(mu: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    pos = mu[:, None, :3] + GRID[None] * sigma[:, None, :3]
    pos[0], pos[-1] = mu[0, :3], mu[-1, :3]
    return pos


def build(mu: np.ndarray, sigma: np.ndarray, space: VoxelSpace, arm=None, ik_iters: int = 10,
          ik_tol: float = 1e-4) -> Lattice:
    """The lattice of a tube; `arm` (realgap.sewing.kinematics.Arm) None: no IK (joints zero, no
    collisions), for tests and the environment's stand-alone default."""
    n = len(mu)
    pos = candidates(mu, sigma)
    feasible = np.stack([space.segments_free(pos[t][:, None], pos[t + 1][None]) for t in range(n - 1)])
    q = np.zeros((n, N_ACTIONS, 7))
    collide = np.zeros((n, N_ACTIONS), dtype=bool)
    err = np.zeros((n, N_ACTIONS))
    if arm is not None:
        q_mean, _ = arm.ik_path(mu[:, :3], mu[:, 3:])
        for t in range(n):  # each candidate from its step's mean solution: a function of the pose
            pw, rw = arm.world(pos[t], mu[t, 3:])
            q[t], err[t], collide[t] = arm.solve_near(q_mean[t], pw, rw, ik_tol, ik_iters)
    return Lattice(pos, mu, sigma[:, :3], q, collide, feasible, err)


def shortest(lat: Lattice) -> tuple[float, np.ndarray]:
    """Exact shortest Cartesian path over the lattice (dynamic programming): the best length any
    sequence of the agent's actions can reach; returns (length, candidate index per step)."""
    n = lat.n
    d = np.full(N_ACTIONS, np.inf)
    d[:] = 0.0  # step 0: every candidate is μ̄₀
    back = np.zeros((n, N_ACTIONS), dtype=int)
    for t in range(n - 1):
        step = np.linalg.norm(lat.pos[t][:, None] - lat.pos[t + 1][None], axis=-1)
        ok = lat.feasible[t] & ~lat.collide[t + 1][None]
        total = np.where(ok, d[:, None] + step, np.inf)
        back[t + 1] = np.argmin(total, axis=0)
        d = total[back[t + 1], np.arange(N_ACTIONS)]
    j = int(np.argmin(d))
    idx = [j]
    for t in range(n - 1, 0, -1):
        idx.append(int(back[t, idx[-1]]))
    return float(d[j]), np.array(idx[::-1])
