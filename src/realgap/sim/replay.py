"""Replay a joint-position command with PD control in many model variants at once.

Every variant of a batch (a CMA-ES population, a finite-difference stencil, N reality trials)
is one `mujoco.rollout` call on a thread pool: no Python loop over simulation steps.
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from realgap.gap.spec import ModelSpec
from realgap.sim.scene import N_ARM, load_model, sensor_slices

# Signal groups recorded by the scene's sensors, in channel order.
GROUPS = {
    "tau": [f"tau{i}" for i in range(1, 8)],
    "q": [f"q{i}" for i in range(1, 8)],
    "dq": [f"dq{i}" for i in range(1, 8)],
    "door_angle": ["door_angle"],
    "knob_offset": ["knob_offset"],
}


@dataclass
class Command:
    """What the robot is told to do: joint targets and finger opening over time."""

    t: np.ndarray  # (T,) s, starting at 0
    q_cmd: np.ndarray  # (T, 7) rad
    gripper_cmd: np.ndarray  # (T,) m, opening of each finger
    q0: np.ndarray | None = None  # (7,) initial joint positions; default q_cmd[0]
    door0: float = 0.0

    def __post_init__(self):
        self.t = np.asarray(self.t, float)
        self.q_cmd = np.asarray(self.q_cmd, float)
        self.gripper_cmd = np.asarray(self.gripper_cmd, float)
        if self.q0 is None:
            self.q0 = self.q_cmd[0].copy()

    @classmethod
    def from_measurements(cls, m) -> "Command":
        """The command of a measurements file (identical in every trial); q0 from the measured q."""
        d = m.data[m.data["trial"] == m.trials[0]]
        q0 = m.array("q")[:, 0, :].mean(axis=0)  # the arm sags under gravity from the first sample on
        # The door rests until the gripper reaches it: average its tracked angle over 0.1 s (camera
        # noise), and never start it beyond its closed stop.
        door0 = max(0.0, float(m.array("door_angle")[:, :100, 0].mean())) if "door_angle" in m.data else 0.0
        return cls(t=d["t"].to_numpy() - d["t"].iloc[0], q_cmd=d[[f"q_cmd{i}" for i in range(1, 8)]].to_numpy(),
                   gripper_cmd=d["gripper_cmd"].to_numpy(), q0=q0, door0=door0)


def default_threads() -> int:
    return max(1, min(len(os.sched_getaffinity(0)), 8))


class Replayer:
    """Simulates a spec's task under `command` for batches of free-parameter vectors."""

    def __init__(self, spec: ModelSpec, command: Command, nthread: int | None = None):
        self.spec, self.command = spec, command
        self.base = load_model(spec.task)
        spec.apply(self.base)  # fixed elements and means; free elements overwritten per variant
        self.dt = float(self.base.opt.timestep)
        self.nthread = nthread or default_threads()
        self.nstep = int(round(command.t[-1] / self.dt)) + 1
        t_sim = np.arange(self.nstep) * self.dt
        self.t = t_sim
        # Sample k of a rollout is sensed at t = k*dt with control k applied (mj_step senses first).
        ctrl = np.empty((self.nstep, self.base.nu))
        for j in range(N_ARM):
            ctrl[:, j] = np.interp(t_sim, command.t, command.q_cmd[:, j])
        ctrl[:, N_ARM:] = np.interp(t_sim, command.t, command.gripper_cmd)[:, None]
        self.ctrl = ctrl
        self._slices = sensor_slices(self.base)
        self._spec_state = mujoco.mjtState.mjSTATE_FULLPHYSICS
        self.initial_state = self._initial_state()
        self._resample = not (len(command.t) == self.nstep and np.allclose(command.t, t_sim, atol=1e-9))
        self._pool = mj_rollout.Rollout(nthread=self.nthread)
        self._datas = [mujoco.MjData(self.base) for _ in range(self.nthread)]
        self._scratch = mujoco.MjData(self.base)
        self.steps = 0  # simulated steps so far, over all batches
        self._out: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def _initial_state(self) -> np.ndarray:
        m, d = self.base, mujoco.MjData(self.base)
        d.qpos[:N_ARM] = self.command.q0
        # the door scene's gripper and door; the arm scene has neither
        for name, value in (("finger_left", self.command.gripper_cmd[0]), ("finger_right", self.command.gripper_cmd[0]),
                            ("door_hinge", self.command.door0)):
            if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name) >= 0:
                d.qpos[m.joint(name).qposadr[0]] = value
        mujoco.mj_forward(m, d)
        state = np.empty(mujoco.mj_stateSize(m, self._spec_state))
        mujoco.mj_getState(m, d, state, self._spec_state)
        return state

    def models(self, X: np.ndarray) -> list[mujoco.MjModel]:
        """One MjModel per row of X (free elements of the spec)."""
        return spec_models(self.base, self.spec, X, self._scratch)

    def simulate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """Signals per group, shape (B, T, channels), sampled at the command's times."""
        X = np.atleast_2d(np.asarray(X, float))
        return self.simulate_models(self.models(X), X)

    def simulate_models(self, models: list[mujoco.MjModel], X: np.ndarray | None = None) -> dict[str, np.ndarray]:
        state, sens = self._buffers(len(models))
        self._pool.rollout(models, self._datas, self.initial_state[None, :], self.ctrl[None, :, :],
                           state=state, sensordata=sens)
        self.steps += len(models) * self.nstep
        sig = {g: np.concatenate([sens[:, :, self._slices[n]] for n in names], axis=-1)
               for g, names in GROUPS.items() if all(n in self._slices for n in names)}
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
