"""How a model meets the measurements of a task: the comparison mode (named by the task).

* `replay`: PD-track the measured command in the model, as DROID does, and compare the
  simulated signals with the measured ones sample by sample;
* `inverse_dynamics`: free-motion logs of q, dq, tau without contact; the model torque is
  mj_inverse at the measured motion (`realgap.sim.inverse`).

A mode gives the measured signals on the comparison's time grid (`observed`), the group the
comparison fits (the task's `fit`), and builds the simulator of a spec (`simulator(spec)`): an
object with `spec`, `steps`, `simulate(X) -> {group: (B, T, C)}` and `close()`. compare,
diagnose and identify only use these. A task may bring its own mode as "module:Class".
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from realgap.measurements import MeasurementError
from realgap.sim.inverse import ArmMotion, FilterConfig, InverseDynamics, arm_motion
from realgap.sim.replay import Command, Replayer
from realgap.sim.scene import load_model
from realgap.spec import ModelSpec
from realgap.tasks import Task, get_task, resolve


class Simulator(Protocol):
    spec: ModelSpec
    steps: int

    def simulate(self, X: np.ndarray) -> dict[str, np.ndarray]: ...

    def close(self) -> None: ...


@dataclass
class Observed:
    """Measured signals on the comparison's time grid: group -> (N trials, T, channels)."""

    t: np.ndarray  # (T,) s
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    fit: str = "tau"  # the group the comparison fits

    @property
    def y(self) -> np.ndarray:
        """The fitted group (N, T, C)."""
        return self.signals[self.fit]

    def get(self, group: str) -> np.ndarray | None:
        return self.signals.get(group)

    # the joint signals most tasks have, by name
    tau = property(lambda self: self.signals.get("tau"))
    q = property(lambda self: self.signals.get("q"))
    dq = property(lambda self: self.signals.get("dq"))


class Mode:
    """Base of the comparison modes: the task, its fitted group and channel names."""

    name = ""
    observed: Observed

    def __init__(self, m, where: str = "<measurements>"):
        self.task: Task = get_task(m.task)
        self.fit = self.task.fit
        g = self.task.group(self.fit)
        self.channels, self.unit = list(g.channels), g.unit
        check_joint_limits(m, self.task, where)

    def _check(self, spec: ModelSpec) -> None:
        if spec.task != self.task.name:
            raise ValueError(f"{spec.source}: the model spec is for task {spec.task!r} but the measurements are "
                             f"for task {self.task.name!r} ({self.name} mode)")

    def mean_signal(self, spec: ModelSpec, nthread: int | None = None) -> np.ndarray:
        """The fitted group (T, C) of the spec's mean model, on the observed time grid."""
        sim = self.simulator(spec, nthread=nthread)
        try:
            return sim.simulate(spec.mean()[None])[self.fit][0]
        finally:
            sim.close()

    mean_torque = mean_signal


class ReplayMode(Mode):
    name = "replay"

    def __init__(self, m, where: str = "<measurements>"):
        refuse_unequal_trials(m, self.name)
        super().__init__(m, where)
        self.command = Command.from_measurements(m)
        sig = {g.name: m.array(g.name) for g in self.task.groups_of("measured") if all(c in m.data for c in g.channels)}
        self.observed = Observed(m.time(), sig, self.fit)

    def simulator(self, spec: ModelSpec, nthread: int | None = None) -> Replayer:
        self._check(spec)
        return Replayer(spec, self.command, nthread=nthread)


class InverseDynamicsMode(Mode):
    name = "inverse_dynamics"

    def __init__(self, m, where: str = "<measurements>", cfg: FilterConfig = FilterConfig()):
        super().__init__(m, where)
        self.motion: ArmMotion = arm_motion(m, cfg, where)
        mo = self.motion
        self.observed = Observed(mo.t, {"tau": mo.tau, "q": mo.q_trials, "dq": mo.dq_trials}, self.fit)

    def simulator(self, spec: ModelSpec, nthread: int | None = None) -> InverseDynamics:
        self._check(spec)
        return InverseDynamics(spec, self.motion, nthread=nthread)


def refuse_unequal_trials(m, mode: str) -> None:
    """Replay runs the measured command once and compares every trial with it sample by sample:
    the trials must be repetitions of one command, so of one length. (Padding to the longest trial
    would compare a trial with a command it never received.)"""
    n = m.lengths
    k = next((i for i, v in enumerate(n) if v != n[0]), None)
    if k is not None:
        raise MeasurementError(m.trial_source(k), f"{n[k]} samples, but {m.trial_source(0)} has {n[0]}",
                               f"trials of equal length in {mode} mode (repetitions of one command, compared "
                               "with one replay sample by sample); give different motions as separate files to "
                               "compare one at a time", "trial")


LIMIT_MARGIN = 0.2  # rad beyond a joint limit still accepted (noise, backlash, a controller overshoot)


def check_joint_limits(m, task: Task, where: str) -> None:
    """Refuse joint positions outside the scene's joint limits: degrees labelled rad, most often.

    Checks every measured or command group with one channel per joint of `task.joints` in rad."""
    model = load_model(task)
    joints = [model.joint(j) for j in task.joints]
    for g in task.groups:
        if g.unit != "rad" or len(g.channels) != len(joints) or g.kind == "sim":
            continue
        for col, jnt in zip(g.channels, joints):
            if col not in m.data or not model.jnt_limited[jnt.id]:
                continue
            lo, hi = model.jnt_range[jnt.id]
            v = m.data[col].to_numpy()
            bad = (v < lo - LIMIT_MARGIN) | (v > hi + LIMIT_MARGIN)
            if bad.any():
                x = float(v[np.argmax(bad)])
                hint = " (degrees given as radians?)" if np.abs(np.deg2rad(v)).max() <= max(abs(lo), abs(hi)) + LIMIT_MARGIN else ""
                raise MeasurementError(where, f"{int(bad.sum())} samples outside the joint limits of {jnt.name}, "
                                       f"e.g. {x:.4g} rad{hint}", f"values in [{lo:.3f}, {hi:.3f}] rad", column=col)


MODES: dict[str, type[Mode]] = {"replay": ReplayMode, "inverse_dynamics": InverseDynamicsMode}


def comparison_mode(m, where: str = "<measurements>") -> Mode:
    """The mode of the measurements' task; `where` names the file in errors about its contents."""
    task = get_task(m.task)
    cls = MODES.get(task.mode) if isinstance(task.mode, str) and ":" not in task.mode else resolve(task.mode)
    if cls is None:
        raise KeyError(f"task {task.name}: unknown comparison mode {task.mode!r}; expected one of {', '.join(MODES)} "
                       "or 'module:Class'")
    return cls(m, where=where)
