"""The constraint space (thesis §3.2.3): Cartesian space in 2 mm voxels, free inside the tube.

A voxel is free when it meets a box μ̄ₜ ± σ̄ₜ (positions, any t), or when a training
demonstration or the mean trajectory passes through it ("regions enclosed by the demonstrated
trajectories"); everything else is an obstacle. Meeting the box, not only containing its centre,
makes every point of every box free, so no action candidate is ever outside the space.

The limit to measure against: the shortest path through the free voxels from the tube's start to
its end (A*, 26-connected, Euclidean steps), through the slot (the mean's point nearest the slot
frame's origin: a stitch that returns near its start would otherwise have a trivial optimum),
then pulled taut with the same segment check the agent's moves get.
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass

import numpy as np


@dataclass
class VoxelSpace:
    origin: np.ndarray  # world (slot-frame) position of voxel (0, 0, 0)'s lower corner [m]
    size: float  # voxel edge [m]
    free: np.ndarray  # (nx, ny, nz) bool

    def index(self, p) -> np.ndarray:
        return np.floor((np.asarray(p) - self.origin) / self.size).astype(int)

    def centre(self, idx) -> np.ndarray:
        return self.origin + (np.asarray(idx) + 0.5) * self.size

    def is_free(self, p) -> np.ndarray:
        """Whether each point (..., 3) lies in a free voxel (outside the grid: not free)."""
        i = self.index(p)
        inside = np.all((i >= 0) & (i < self.free.shape), axis=-1)
        out = np.zeros(i.shape[:-1], dtype=bool)
        j = i[inside]
        out[inside] = self.free[j[:, 0], j[:, 1], j[:, 2]]
        return out

    def segments_free(self, a, b, spacing: float = 0.5) -> np.ndarray:
        """Whether each segment a->b ((..., 3) each) stays in free voxels, sampled at most every
        `spacing` voxels, ends included. The samples depend on the segment alone, never on the
        others in the batch, so a segment gets the same verdict wherever it is checked."""
        a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
        n_seg = np.maximum(np.ceil(np.linalg.norm(b - a, axis=-1) / (spacing * self.size)), 1.0)
        s = np.minimum(np.arange(int(n_seg.max(initial=1.0)) + 1) / n_seg[..., None], 1.0)
        lo, hi = (a - self.origin) / self.size, (b - self.origin) / self.size
        shape = np.array(self.free.shape)
        if not ((lo >= 0).all() and (hi >= 0).all() and (lo < shape).all() and (hi < shape).all()):
            pts = a[..., None, :] + s[..., None] * (b - a)[..., None, :]
            return self.is_free(pts).all(axis=-1)
        # both ends inside the grid, so every sample is (the grid is a box): flat look-ups only
        flat = np.zeros(s.shape, dtype=np.int64)
        for k, stride in enumerate((shape[1] * shape[2], shape[2], 1)):
            flat += np.floor(lo[..., k, None] + s * (hi - lo)[..., k, None]).astype(np.int64) * stride
        return self.free.ravel()[flat].all(axis=-1)

    def to_npz(self) -> dict:
        return {"origin": self.origin, "size": np.array(self.size), "free": self.free}

    @classmethod
    def from_npz(cls, d) -> "VoxelSpace":
        return cls(np.asarray(d["origin"]), float(d["size"]), np.asarray(d["free"]))


def _mark_boxes(free, origin, size, lo, hi):
    a = np.clip(np.floor((lo - origin) / size).astype(int), 0, np.array(free.shape) - 1)
    b = np.clip(np.floor((hi - origin) / size).astype(int), 0, np.array(free.shape) - 1)
    for (x0, y0, z0), (x1, y1, z1) in zip(a, b):
        free[x0:x1 + 1, y0:y1 + 1, z0:z1 + 1] = True


def _mark_polyline(free, origin, size, pts):
    pts = np.asarray(pts)
    for p, q in zip(pts[:-1], pts[1:]):
        n = int(np.ceil(np.linalg.norm(q - p) / (0.25 * size))) + 1
        seg = p + np.linspace(0, 1, n + 1)[:, None] * (q - p)
        i = np.floor((seg - origin) / size).astype(int)
        free[i[:, 0], i[:, 1], i[:, 2]] = True


def build(mu: np.ndarray, sigma: np.ndarray, demos: list[np.ndarray], size: float = 0.002,
          margin: int = 2) -> VoxelSpace:
    """Voxels free inside μ̄ ± σ̄ (positions, (N, 3) each) and along the demonstrations (each (n_i, 3))."""
    lo, hi = mu - sigma, mu + sigma
    allp = np.vstack([lo, hi, *demos])
    origin = allp.min(0) - margin * size
    shape = np.ceil((allp.max(0) - origin) / size).astype(int) + margin
    free = np.zeros(shape, dtype=bool)
    _mark_boxes(free, origin, size, lo, hi)
    for d in [mu, *demos]:
        _mark_polyline(free, origin, size, d)
    return VoxelSpace(origin, size, free)


_STEPS = np.array([d for d in itertools.product((-1, 0, 1), repeat=3) if any(d)])
_COST = np.linalg.norm(_STEPS, axis=1)


def astar(space: VoxelSpace, start, goal) -> list[tuple]:
    """Shortest 26-connected path of free voxels from voxel `start` to voxel `goal` (index triples)."""
    start, goal = tuple(int(v) for v in start), tuple(int(v) for v in goal)
    shape = space.free.shape
    for name, v in (("start", start), ("goal", goal)):
        if not (all(0 <= v[k] < shape[k] for k in range(3)) and space.free[v]):
            raise ValueError(f"A*: {name} voxel {v} is not free")
    g_best, parent = {start: 0.0}, {start: None}
    gv = np.array(goal)
    heap = [(0.0, 0.0, start)]
    while heap:
        _, g, v = heapq.heappop(heap)
        if v == goal:
            path = [v]
            while parent[path[-1]] is not None:
                path.append(parent[path[-1]])
            return path[::-1]
        if g > g_best[v]:
            continue
        nb = np.array(v) + _STEPS
        ok = np.all((nb >= 0) & (nb < shape), axis=1)
        nb, cost = nb[ok], _COST[ok]
        fr = space.free[nb[:, 0], nb[:, 1], nb[:, 2]]
        for w, c in zip(map(tuple, nb[fr]), cost[fr]):
            ng = g + c
            if ng < g_best.get(w, np.inf):
                g_best[w], parent[w] = ng, v
                heapq.heappush(heap, (ng + float(np.linalg.norm(gv - w)), ng, w))
    raise ValueError("A*: the goal cannot be reached through free voxels")


def shortcut(space: VoxelSpace, pts: np.ndarray) -> np.ndarray:
    """Pull a polyline taut: from each kept point jump to the farthest point in free sight."""
    out, i = [pts[0]], 0
    while i < len(pts) - 1:
        ok = space.segments_free(np.repeat(pts[i][None], len(pts) - i - 1, 0), pts[i + 1:])
        j = i + 1 + int(np.flatnonzero(ok)[-1]) if ok.any() else i + 1
        out.append(pts[j])
        i = j
    return np.array(out)


def path_length(p: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(np.asarray(p), axis=0), axis=1).sum())


def optimum(space: VoxelSpace, mu: np.ndarray) -> dict:
    """The space's shortest start -> slot -> end path: A* on the voxel graph, then pulled taut."""
    via = int(np.argmin(np.linalg.norm(mu, axis=1)))
    legs = []
    for a, b in ((mu[0], mu[via]), (mu[via], mu[-1])):
        vox = astar(space, space.index(a), space.index(b))
        pts = np.vstack([a, space.centre(np.array(vox[1:-1])).reshape(-1, 3), b])
        legs.append((pts, shortcut(space, pts)))
    grid = np.vstack([legs[0][0], legs[1][0][1:]])
    taut = np.vstack([legs[0][1], legs[1][1][1:]])
    return {"grid_path": grid, "path": taut, "grid_length": path_length(grid), "length": path_length(taut),
            "via_index": via}
