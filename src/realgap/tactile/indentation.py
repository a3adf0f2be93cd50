"""Indentation trials: planned tip trajectories and their batched simulation.

A trial presses one indenter along the pad's normal at a target point of the sheet: it starts
`lift` above the surface, moves in at `speed` to `depth`, holds, and retracts the same way. The
trajectory a file records is the tip position only; the indenter's orientation (orthogonal to the
fixture at the deepest point) follows from it and the fixture geometry, so a file from a real
skin needs nothing else.

Two simulations, both one `mujoco.rollout` call over a batch:
* `simulate_pad`: the whole sheet, one trial per batch element (each with its own indenter);
* `simulate_cells`: independent taxel cells (see sensor.cells_xml), one model per population
  member, every cell following one small-sphere trial relative to its own taxel's frame.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np
from mujoco import rollout

from realgap.tactile import sensor as S


@dataclass(frozen=True)
class Profile:
    """Timing of one indentation [s, m, m/s] and the acquisition rate [Hz]."""

    duration: float = 0.2
    start: float = 0.02
    lift: float = 3e-4
    speed: float = 0.02  # grasp-like: the finger closes at ~2 cm/s
    hold: float = 0.04
    rate: float = 200.0

    @classmethod
    def from_params(cls, p) -> "Profile":
        return cls(**{k: float(p[k]) for k in ("duration", "start", "lift", "speed", "hold", "rate")})

    def depth(self, t: np.ndarray, depth: float) -> np.ndarray:
        """Indentation below the resting surface [m] (negative above it) at times t."""
        travel = (depth + self.lift) / self.speed
        t1 = self.start + travel
        t2 = t1 + self.hold
        if t2 + travel > self.duration:
            raise ValueError(f"indentation to {depth * 1e3:.2f} mm at {self.speed} m/s does not fit in "
                             f"{self.duration} s; expected a longer duration or a faster speed")
        return np.interp(t, [0, self.start, t1, t2, t2 + travel], [-self.lift, -self.lift, depth, depth, -self.lift])

    def steps(self, geo: S.Geometry) -> tuple[int, int]:
        """(simulation steps, simulation steps per sample)."""
        per = int(round(1.0 / (self.rate * geo.timestep)))
        return int(round(self.duration * self.rate)) * per, per

    def sample_times(self) -> np.ndarray:
        return (np.arange(int(round(self.duration * self.rate))) + 1) / self.rate


def tip_paths(profile: Profile, uv: np.ndarray, depth: np.ndarray, geo: S.Geometry = S.Geometry(),
              sim: bool = False) -> np.ndarray:
    """Tip positions in the pad frame, (n_trials, n_samples, 3) at the sample times (or at every
    simulation step with sim=True), pressing along the fixture normal at sheet points uv (n, 2)."""
    nstep, per = profile.steps(geo)
    t = (np.arange(nstep) + 1) * geo.timestep if sim else profile.sample_times()
    pos, normal = S.surface_pose(np.asarray(uv, float), geo)
    d = np.stack([profile.depth(t, float(x)) for x in np.atleast_1d(depth)])  # (n, T)
    return pos[:, None, :] - normal[:, None, :] * d[:, :, None]


def upsample(tips: np.ndarray, profile: Profile, geo: S.Geometry) -> np.ndarray:
    """Tip paths at the sample times -> at every simulation step (linear; the path is piecewise
    linear, and the first sample's position holds before it)."""
    nstep, _ = profile.steps(geo)
    ts = profile.sample_times()
    t = (np.arange(nstep) + 1) * geo.timestep
    out = np.empty((tips.shape[0], nstep, 3))
    for a in range(3):  # three axes, vectorised over trials by a flat interpolation per axis
        out[:, :, a] = np.array([np.interp(t, ts, tr[:, a]) for tr in tips])
    return out


def tip_angle(tips: np.ndarray, geo: S.Geometry) -> np.ndarray:
    """Fixture angle (about y) at each trial's deepest tip point: the indenter's orientation."""
    pos, normal = S.surface_pose(np.zeros((1, 2)), geo)
    deep = tips[np.arange(len(tips)), np.argmin(_height(tips, geo), axis=1)]
    return np.arctan2(deep[:, 0], deep[:, 2] + geo.radius)


def _height(tips: np.ndarray, geo: S.Geometry) -> np.ndarray:
    return np.linalg.norm(tips[..., [0, 2]] + [0, geo.radius], axis=-1)


# ---- batched simulation ----------------------------------------------------------------------
def _initial_state(model: mujoco.MjModel) -> np.ndarray:
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    return state


MOCAP = mujoco.mjtState.mjSTATE_MOCAP_POS | mujoco.mjtState.mjSTATE_MOCAP_QUAT


def _run(models: list, control: np.ndarray, per: int, threads: int) -> np.ndarray:
    """One rollout; control (nbatch or 1, nstep, nmocap*7) = mocap positions then quaternions.
    Returns the touch sensors at the sample times, (nbatch, n_samples, nsensor)."""
    data = [mujoco.MjData(models[0]) for _ in range(max(1, threads))]
    init = _initial_state(models[0])[None]
    _, sens = rollout.rollout(models if len(models) > 1 else models[0], data, init, control,
                              control_spec=MOCAP)
    return sens[:, per - 1::per, :]


def _quat_y(angle: np.ndarray) -> np.ndarray:
    a = np.asarray(angle, float)
    return np.stack([np.cos(a / 2), 0 * a, np.sin(a / 2), 0 * a], axis=-1)


def simulate_pad(model: mujoco.MjModel, tips: np.ndarray, indenters: list[str], profile: Profile,
                 geo: S.Geometry = S.Geometry(), threads: int = 1) -> np.ndarray:
    """Responses (n_trials, n_samples, N_TAXELS) of a pad model to trials given as sampled tip
    paths (n_trials, n_samples, 3) with one indenter name per trial."""
    nstep, per = profile.steps(geo)
    n = len(tips)
    bad = sorted(set(indenters) - set(S.INDENTERS))
    if bad:
        raise ValueError(f"unknown indenter {bad[0]!r}; expected one of {', '.join(S.INDENTERS)}")
    path = upsample(tips, profile, geo)
    k = len(S.INDENTERS)
    pos = np.zeros((n, nstep, k, 3))
    pos[..., 2] = S.PARK + 0.02 * np.arange(k)  # parked where no taxel is
    quat = np.zeros((n, nstep, k, 4))
    quat[..., 0] = 1.0
    which = np.array([S.INDENTERS.index(i) for i in indenters])
    pos[np.arange(n), :, which] = path
    quat[np.arange(n), :, which] = _quat_y(tip_angle(tips, geo))[:, None, :]
    control = np.concatenate([pos.reshape(n, nstep, -1), quat.reshape(n, nstep, -1)], axis=2)
    return _run([model], control, per, threads)


def cell_control(tips: np.ndarray, taxel: np.ndarray, uv: np.ndarray, profile: Profile,
                 geo: S.Geometry = S.Geometry()) -> np.ndarray:
    """Mocap control of a cells model whose cell j replays trial j relative to taxel[j]'s frame
    (calibrated sheet coordinates uv): the tip expressed in that taxel's (normal = z) frame."""
    path = upsample(tips, profile, geo)  # (n, nstep, 3) in the pad frame
    pos, normal = S.surface_pose(np.asarray(uv)[taxel], geo)
    ang = np.arctan2(normal[:, 0], normal[:, 2])
    c, s = np.cos(ang)[:, None], np.sin(ang)[:, None]
    rel = path - pos[:, None, :]
    # rotate by -angle about y: pad frame -> taxel frame
    local = np.stack([c * rel[..., 0] - s * rel[..., 2], rel[..., 1], s * rel[..., 0] + c * rel[..., 2]], axis=-1)
    org = S.cell_origins(len(tips))
    cell_pos = local + org[:, None, :]
    # the small sphere presses along the taxel's normal: its own orientation is the identity
    n, nstep = cell_pos.shape[:2]
    quat = np.zeros((len(tips), nstep, 4))
    quat[..., 0] = 1.0
    return np.concatenate([cell_pos.transpose(1, 0, 2).reshape(nstep, -1),
                           quat.transpose(1, 0, 2).reshape(nstep, -1)], axis=1)[None]


class Cells:
    """A cells model for a fixed set of trials: simulate many dynamics candidates in one call."""

    def __init__(self, tips: np.ndarray, taxel: np.ndarray, uv: np.ndarray, profile: Profile,
                 geo: S.Geometry = S.Geometry(), threads: int = 1):
        self.n, self.profile, self.geo, self.threads = len(tips), profile, geo, threads
        self.taxel = np.asarray(taxel)
        self.base = mujoco.MjModel.from_xml_string(S.cells_xml(self.n, S.NOMINAL, geo))
        self.fields = S.Fields.of(self.base, self.n, S.NOMINAL.gap)
        self.control = cell_control(tips, self.taxel, uv, profile, geo)
        _, self.per = profile.steps(geo)

    def simulate(self, dyn: np.ndarray) -> np.ndarray:
        """dyn (P, n_cells, 5): one model per population member -> responses (P, n_samples, n_cells)."""
        models = []
        for d in dyn:
            m = copy.copy(self.base)
            S.write_dynamics(m, self.fields, d)
            models.append(m)
        return _run(models, self.control, self.per, self.threads)
