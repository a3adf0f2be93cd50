"""How a model meets the measurements of a task: the comparison mode.

* replay (task door): PD-track the demonstrated command in the model, as DROID does, and compare
  the simulated torques with the measured ones sample by sample;
* inverse dynamics (task arm): free-motion logs of q, dq, tau without contact; the model torque
  is mj_inverse at the measured motion (`realgap.sim.inverse`).

A mode gives the measured signals on the comparison's time grid (`observed`) and builds the
simulator of a spec (`simulator(spec)`): an object with `spec`, `steps`, `simulate(X) -> {group:
(B, T, C)}` and `close()`. compare, diagnose and identify only use these two.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from realgap.gap.spec import ModelSpec
from realgap.sim.inverse import ArmMotion, FilterConfig, InverseDynamics, arm_motion
from realgap.sim.replay import Command, Replayer


class Simulator(Protocol):
    spec: ModelSpec
    steps: int

    def simulate(self, X: np.ndarray) -> dict[str, np.ndarray]: ...

    def close(self) -> None: ...


@dataclass
class Observed:
    """Measured signals on the comparison's time grid."""

    t: np.ndarray  # (T,) s
    tau: np.ndarray  # (N, T, 7) N·m
    q: np.ndarray  # (N, T, 7) rad
    dq: np.ndarray  # (N, T, 7) rad/s
    door_angle: np.ndarray | None = None  # (N, T) rad, door task only


class _Mode:
    name = ""
    task = ""
    observed: Observed

    def _check(self, spec: ModelSpec) -> None:
        if spec.task != self.task:
            raise ValueError(f"{spec.source}: the model spec is for task {spec.task!r} but the measurements are "
                             f"for task {self.task!r} ({self.name} mode)")

    def mean_torque(self, spec: ModelSpec, nthread: int | None = None) -> np.ndarray:
        """Torque (T, 7) of the spec's mean model, on the observed time grid."""
        sim = self.simulator(spec, nthread=nthread)
        try:
            return sim.simulate(spec.mean()[None])["tau"][0]
        finally:
            sim.close()


class ReplayMode(_Mode):
    name, task = "replay", "door"

    def __init__(self, m):
        self.command = Command.from_measurements(m)
        door = m.array("door_angle")[:, :, 0] if "door_angle" in m.data else None
        self.observed = Observed(m.time(), m.array("tau"), m.array("q"), m.array("dq"), door)

    def simulator(self, spec: ModelSpec, nthread: int | None = None) -> Replayer:
        self._check(spec)
        return Replayer(spec, self.command, nthread=nthread)


class InverseDynamicsMode(_Mode):
    name, task = "inverse_dynamics", "arm"

    def __init__(self, m, cfg: FilterConfig = FilterConfig(), where: str = "<measurements>"):
        self.motion: ArmMotion = arm_motion(m, cfg, where)
        mo = self.motion
        self.observed = Observed(mo.t, mo.tau, mo.q_trials, mo.dq_trials)

    def simulator(self, spec: ModelSpec, nthread: int | None = None) -> InverseDynamics:
        self._check(spec)
        return InverseDynamics(spec, self.motion, nthread=nthread)


def comparison_mode(m, where: str = "<measurements>") -> ReplayMode | InverseDynamicsMode:
    """The mode of the measurements' task; `where` names the file in errors about its contents."""
    if m.task == InverseDynamicsMode.task:
        return InverseDynamicsMode(m, where=where)
    return ReplayMode(m)
