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

from realgap.sim.inverse import ArmMotion, FilterConfig, InverseDynamics, arm_motion
from realgap.sim.replay import Command, Replayer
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

    def __init__(self, m):
        self.task: Task = get_task(m.task)
        self.fit = self.task.fit
        g = self.task.group(self.fit)
        self.channels, self.unit = list(g.channels), g.unit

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
        super().__init__(m)
        self.command = Command.from_measurements(m)
        sig = {g.name: m.array(g.name) for g in self.task.groups_of("measured") if all(c in m.data for c in g.channels)}
        self.observed = Observed(m.time(), sig, self.fit)

    def simulator(self, spec: ModelSpec, nthread: int | None = None) -> Replayer:
        self._check(spec)
        return Replayer(spec, self.command, nthread=nthread)


class InverseDynamicsMode(Mode):
    name = "inverse_dynamics"

    def __init__(self, m, where: str = "<measurements>", cfg: FilterConfig = FilterConfig()):
        super().__init__(m)
        self.motion: ArmMotion = arm_motion(m, cfg, where)
        mo = self.motion
        self.observed = Observed(mo.t, {"tau": mo.tau, "q": mo.q_trials, "dq": mo.dq_trials}, self.fit)

    def simulator(self, spec: ModelSpec, nthread: int | None = None) -> InverseDynamics:
        self._check(spec)
        return InverseDynamics(spec, self.motion, nthread=nthread)


MODES: dict[str, type[Mode]] = {"replay": ReplayMode, "inverse_dynamics": InverseDynamicsMode}


def comparison_mode(m, where: str = "<measurements>") -> Mode:
    """The mode of the measurements' task; `where` names the file in errors about its contents."""
    task = get_task(m.task)
    cls = MODES.get(task.mode) if isinstance(task.mode, str) and ":" not in task.mode else resolve(task.mode)
    if cls is None:
        raise KeyError(f"task {task.name}: unknown comparison mode {task.mode!r}; expected one of {', '.join(MODES)} "
                       "or 'module:Class'")
    return cls(m, where=where)
