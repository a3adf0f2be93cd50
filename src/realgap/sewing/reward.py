"""Eq. 3.1, vectorised, so the environment and the exact lattice optimum use one formula.

    r = −w1·ΔΦ/7 − w2·|s′ − s| / ℓ − w3·∠(s − s₋, s′ − s) + bias

Arrays broadcast: the environment calls it with scalars, `best_return` with whole tables.
"""

from __future__ import annotations

import numpy as np


def angle(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Angle [rad] between moves u and v (..., 3); 0 where either move is zero."""
    u, v = np.asarray(u, float), np.asarray(v, float)
    nu, nv = np.linalg.norm(u, axis=-1), np.linalg.norm(v, axis=-1)
    zero = (nu < 1e-12) | (nv < 1e-12)
    cos = np.einsum("...k,...k->...", u, v) / np.where(zero, 1.0, nu * nv)
    return np.where(zero, 0.0, np.arccos(np.clip(cos, -1.0, 1.0)))


def eq_3_1(dphi, dist, turn, ref, weights, bias: float):
    """The reward of a move: joint change ΔΦ [rad], length [m], turning angle [rad], length scale ℓ [m]."""
    w1, w2, w3 = weights
    return -w1 * np.asarray(dphi) / 7 - w2 * np.asarray(dist) / ref - w3 * np.asarray(turn) + bias


def best_return(lat, weights, ref: np.ndarray, bias: float, gamma: float = 1.0) -> tuple[float, np.ndarray]:
    """The exact best return over the lattice (dynamic programming over (previous, current)
    candidate pairs, since the turning term needs the previous point) of an episode that never
    makes a refused move; returns (return, candidate index per step). The standard against which
    the learned greedy roll-out is measured: no policy in the environment does better."""
    n, k = lat.n, lat.pos.shape[1]
    start = k - 1  # μ̄₀: every candidate of step 0 is μ̄₀; the environment starts on the last one
    value = np.zeros((k, k))  # value[j, i]: best return from step t at i, having come from j
    policy = []
    for t in range(n - 2, -1, -1):
        prev = lat.pos[t - 1] if t > 0 else lat.pos[0, [start]]  # the first move has no predecessor
        into = lat.pos[t][None] - prev[:, None] if t > 0 else np.zeros((1, k, 3))
        move = lat.pos[t + 1][None] - lat.pos[t][:, None]  # (i, a, 3)
        dphi = np.abs(lat.q[t + 1][None] - lat.q[t][:, None]).sum(-1)
        base = eq_3_1(dphi, np.linalg.norm(move, axis=-1), 0.0, ref[t], weights, bias)  # (i, a)
        turn = angle(into[:, :, None], move[None])  # (j, i, a)
        q = base[None] - weights[2] * turn + gamma * value[None]  # next state (i, a)
        q = np.where((lat.feasible[t] & ~lat.collide[t + 1][None])[None], q, -np.inf)
        policy.append(q.argmax(2))
        value = q.max(2)
    policy = policy[::-1]
    idx = [start, int(policy[0][0, start])]
    for t in range(1, n - 1):
        idx.append(int(policy[t][idx[-2], idx[-1]]))
    return float(value[0, start]), np.array(idx)
