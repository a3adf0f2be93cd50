"""Replay a joint-position command with PD control in many model variants at once.

Every variant of a batch (a CMA-ES population, a finite-difference stencil, N reality trials)
is one `mujoco.rollout` call on a thread pool: no Python loop over simulation steps.
"""

from __future__ import annotations

import copy
import os
import uuid
from collections import OrderedDict
from dataclasses import dataclass, field

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from realgap import exec as executor
from realgap.sim.scene import joint_addresses, load_model, sensor_slices
from realgap.spec import ModelSpec
from realgap.tasks import get_task, names as task_names, register

@dataclass
class Command:
    """What the robot is told to do: joint targets (and the finger opening, where it has fingers) over time."""

    t: np.ndarray  # (T,) s, starting at 0
    q_cmd: np.ndarray  # (T, n) rad, one column per actuated joint of the task
    gripper_cmd: np.ndarray | None = None  # (T,) m, opening of each finger
    q0: np.ndarray | None = None  # (n,) initial joint positions; default q_cmd[0]
    start: dict = field(default_factory=dict)  # initial positions of other scene joints (e.g. a door hinge)

    def __post_init__(self):
        self.t = np.asarray(self.t, float)
        self.q_cmd = np.asarray(self.q_cmd, float)
        if self.q_cmd.ndim == 1:
            self.q_cmd = self.q_cmd[:, None]
        if self.gripper_cmd is not None:
            self.gripper_cmd = np.asarray(self.gripper_cmd, float)
        if self.q0 is None:
            self.q0 = self.q_cmd[0].copy()

    @classmethod
    def from_measurements(cls, m) -> "Command":
        """The command of a measurements file (identical in every trial); q0 from the measured q."""
        task = get_task(m.task)
        d = m.data[m.data["trial"] == m.trials[0]]
        q0 = m.array("q")[:, 0, :].mean(axis=0)  # the arm sags under gravity from the first sample on
        grip = d["gripper_cmd"].to_numpy() if "gripper_cmd" in task.group_names else None
        cmd = cls(t=d["t"].to_numpy() - d["t"].iloc[0], q_cmd=d[list(task.group("q_cmd").channels)].to_numpy(),
                  gripper_cmd=grip, q0=q0)
        if task.start_qpos is not None:
            measured = {g.name: m.array(g.name) for g in task.groups_of("measured")
                        if all(c in m.data for c in g.channels)}
            cmd.start = task.start_qpos(cmd, measured)
        return cmd


def default_threads() -> int:
    return max(1, min(len(os.sched_getaffinity(0)), 8))


class Replayer:
    """Simulates a spec's task under `command` for batches of free-parameter vectors."""

    def __init__(self, spec: ModelSpec, command: Command, nthread: int | None = None):
        self.spec, self.command = spec, command
        self.task = get_task(spec.task)
        self.base = load_model(self.task)
        spec.apply(self.base)  # fixed elements and means; free elements overwritten per variant
        self.dt = float(self.base.opt.timestep)
        self.nthread = nthread or default_threads()
        self.nstep = int(round(command.t[-1] / self.dt)) + 1
        t_sim = np.arange(self.nstep) * self.dt
        self.t = t_sim
        # Sample k of a rollout is sensed at t = k*dt with control k applied (mj_step senses first).
        # actuators: one position servo per joint target, then the fingers (if any) on one opening
        n = command.q_cmd.shape[1]
        ctrl = np.empty((self.nstep, self.base.nu))
        for j in range(n):
            ctrl[:, j] = np.interp(t_sim, command.t, command.q_cmd[:, j])
        if self.base.nu > n:
            if command.gripper_cmd is None:
                raise ValueError(f"task {self.task.name}: the scene has {self.base.nu} actuators and the command "
                                 f"drives {n}; expected a gripper_cmd for the rest")
            ctrl[:, n:] = np.interp(t_sim, command.t, command.gripper_cmd)[:, None]
        self.ctrl = ctrl
        self._slices = sensor_slices(self.base)
        # signal groups the scene's sensors record, in channel order
        self.groups = {g.name: list(g.sensors) for g in self.task.groups_of("measured", "sim")
                       if g.sensors and all(n_ in self._slices for n_ in g.sensors)}
        self._spec_state = mujoco.mjtState.mjSTATE_FULLPHYSICS
        self.initial_state = self._initial_state()
        self._resample = not (len(command.t) == self.nstep and np.allclose(command.t, t_sim, atol=1e-9))
        self._pool = mj_rollout.Rollout(nthread=self.nthread)
        self._datas = [mujoco.MjData(self.base) for _ in range(self.nthread)]
        self._scratch = mujoco.MjData(self.base)
        self.steps = 0  # simulated steps so far, over all batches
        self._out: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._shared = None  # (executor, handle of this replayer's recipe on it)

    def _initial_state(self) -> np.ndarray:
        m, d = self.base, mujoco.MjData(self.base)
        d.qpos[joint_addresses(m, self.task.joints)[0]] = self.command.q0
        start = dict(self.task.start_qpos(self.command, None)) if self.task.start_qpos else {}
        start.update(self.command.start)
        for name, value in start.items():  # e.g. the fingers and the door hinge
            d.qpos[m.joint(name).qposadr[0]] = value
        mujoco.mj_forward(m, d)
        state = np.empty(mujoco.mj_stateSize(m, self._spec_state))
        mujoco.mj_getState(m, d, state, self._spec_state)
        return state

    def models(self, X: np.ndarray) -> list[mujoco.MjModel]:
        """One MjModel per row of X (free elements of the spec)."""
        return spec_models(self.base, self.spec, X, self._scratch)

    def simulate(self, X: np.ndarray, sensors: bool = True) -> dict[str, np.ndarray]:
        """Signals per group, shape (B, T, channels), sampled at the command's times.

        `sensors=False` returns the physics only: the scene's sensors without the spec's sensor
        effects (bias, gain, delay, ...), which the caller then applies itself.
        Under a distributed executor (`realgap.exec.use`) the rows go out in chunks, one task per
        chunk; every row is simulated exactly as here, so the result is bit-identical.
        """
        X = np.atleast_2d(np.asarray(X, float))
        ex = executor.current()
        if ex.distributed and len(X) > 1:
            return self._simulate_on(ex, X, sensors)
        return self.simulate_models(self.models(X), X if sensors else None)

    def _simulate_on(self, ex, X: np.ndarray, sensors: bool = True) -> dict[str, np.ndarray]:
        if self._shared is None or self._shared[0] is not ex:
            recipe = (uuid.uuid4().hex, self.spec, self.command, get_task(self.spec.task), ex.threads_per_task)
            self._shared = (ex, ex.share(recipe))
        rows = _simulate_rows if sensors else _simulate_physics_rows
        parts = ex.map(rows, [X[s] for s in ex.chunks(len(X))], shared=self._shared[1])
        self.steps += len(X) * self.nstep
        return {g: np.concatenate([p[g] for p in parts]) for g in parts[0]}

    def simulate_models(self, models: list[mujoco.MjModel], X: np.ndarray | None = None) -> dict[str, np.ndarray]:
        state, sens = self._buffers(len(models))
        self._pool.rollout(models, self._datas, self.initial_state[None, :], self.ctrl[None, :, :],
                           state=state, sensordata=sens)
        self.steps += len(models) * self.nstep
        sig = {g: np.concatenate([sens[:, :, self._slices[n]] for n in names], axis=-1)
               for g, names in self.groups.items()}
        if X is not None and self.spec.sensor_effects():
            sig = apply_sensor_effects(self.spec, sig, X, self.dt)
        if self._resample:
            sig = {g: _interp_time(self.t, v, self.command.t) for g, v in sig.items()}
        return sig

    def _buffers(self, batch: int) -> tuple[np.ndarray, np.ndarray]:
        """Rollout outputs reused across calls of one batch size (tens of MB: allocation shows)."""
        if batch not in self._out:
            self._out[batch] = (np.empty((batch, self.nstep, len(self.initial_state))),
                                np.empty((batch, self.nstep, self.base.nsensordata)))
        return self._out[batch]

    def close(self):
        self._pool.close()


_WORKER_REPLAYERS: OrderedDict = OrderedDict()  # a worker process's replayers, newest last


def _simulate_rows(recipe, X: np.ndarray, sensors: bool = True) -> dict[str, np.ndarray]:
    """A chunk of rows simulated in a worker process (the replayer is built once per recipe)."""
    key, spec, command, task, nthread = recipe
    rep = _WORKER_REPLAYERS.get(key)
    if rep is None:
        if task.name not in task_names():  # a task the user registered in the driver only
            register(task)
        rep = _WORKER_REPLAYERS[key] = Replayer(spec, command, nthread=nthread)
        while len(_WORKER_REPLAYERS) > 4:
            _WORKER_REPLAYERS.popitem(last=False)[1].close()
    with executor.use(executor.LocalExecutor(nthread)):
        return rep.simulate(X, sensors)


def _simulate_physics_rows(recipe, X: np.ndarray) -> dict[str, np.ndarray]:
    """`_simulate_rows` without the spec's sensor effects (`Replayer.simulate(sensors=False)`)."""
    return _simulate_rows(recipe, X, sensors=False)


def spec_models(base: mujoco.MjModel, spec: ModelSpec, X: np.ndarray, scratch: mujoco.MjData) -> list[mujoco.MjModel]:
    """One copy of `base` per row of X with the spec's physics written in (free elements from the row)."""
    out = []
    for x in np.atleast_2d(X):
        m = copy.copy(base)
        spec.apply(m, x)
        mujoco.mj_setConst(m, scratch)  # derived constants (inverse weights) after mass changes
        out.append(m)
    return out


def apply_sensor_effects(spec: ModelSpec, sig: dict[str, np.ndarray], X: np.ndarray, dt: float) -> dict[str, np.ndarray]:
    """Signals (B, T, C) per group as the sensors of each row of X would report them."""
    out = {g: np.array(v) for g, v in sig.items()}  # a copy, also of read-only broadcast views
    for b, x in enumerate(X):
        vals = spec.values(x)
        one = {g: v[b] for g, v in out.items()}
        for eff in spec.sensor_effects():
            one = eff.transform(one, vals[eff.name], dt)
        for g in out:
            out[g][b] = one[g]
    return out


def _interp_time(t_src: np.ndarray, v: np.ndarray, t_dst: np.ndarray) -> np.ndarray:
    """Linear interpolation along axis 1 of (B, T, C) arrays."""
    idx = np.clip(np.searchsorted(t_src, t_dst) - 1, 0, len(t_src) - 2)
    w = ((t_dst - t_src[idx]) / (t_src[idx + 1] - t_src[idx]))[None, :, None]
    return v[:, idx] * (1 - w) + v[:, idx + 1] * w
