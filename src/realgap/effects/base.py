"""What an effect is: named parameters with units and bounds, and how it enters the model."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import mujoco
import numpy as np


@dataclass(frozen=True)
class Param:
    """One physical parameter of an effect; `size` > 1 for per-joint or per-finger vectors."""

    name: str
    unit: str
    nominal: tuple[float, ...]
    lower: float
    upper: float
    size: int = 1
    labels: tuple[str, ...] = ()  # element names of a vector parameter, e.g. joint1..joint7
    # False for parameters that matter through stick and slip (contact friction): while contacts
    # stick they move the torques only through MuJoCo's soft-contact regularisation, so a
    # gradient-based fit must not chase them.
    smooth: bool = True
    spread: float = 0.0  # prior std given when `effects add` frees the parameter (0: added fixed)

    def __post_init__(self):
        object.__setattr__(self, "nominal", tuple(float(v) for v in self.nominal))
        if len(self.nominal) != self.size:
            raise ValueError(f"param {self.name}: nominal has {len(self.nominal)} values, size is {self.size}")
        if self.labels and len(self.labels) != self.size:
            raise ValueError(f"param {self.name}: {len(self.labels)} labels for size {self.size}")
        if not self.lower < self.upper:
            raise ValueError(f"param {self.name}: lower bound {self.lower} must be below upper {self.upper}")

    def element_names(self, effect: str) -> list[str]:
        """Flat names of the scalar elements, e.g. `joint_damping.damping[joint3]`."""
        if self.size == 1:
            return [f"{effect}.{self.name}"]
        labels = self.labels or tuple(str(i + 1) for i in range(self.size))
        return [f"{effect}.{self.name}[{lab}]" for lab in labels]


# apply(model, values) writes the effect's values into a (copied) MjModel in place.
ModelFn = Callable[[mujoco.MjModel, dict[str, np.ndarray]], None]
# transform(signals, values, dt) returns sensor signals as a real sensor would report them.
SignalFn = Callable[[dict[str, np.ndarray], dict[str, np.ndarray], float], dict[str, np.ndarray]]


@dataclass(frozen=True)
class Effect:
    """A physical or sensor effect of a task's catalogue.

    A physics effect changes MjModel fields (`apply`); a sensor effect changes the recorded
    signals (`transform`). Effects absent from a model spec leave the scene as shipped. A task
    builds its catalogue from the factories of `realgap.effects.library` with its own scene's
    element names, sizes and nominal values.
    """

    name: str
    physics: str  # one line of physics, shown by `realgap effects list`
    params: tuple[Param, ...]
    apply: ModelFn | None = None
    transform: SignalFn | None = None
    notes: str = ""
    # catalogued effects this one can reproduce exactly (a hand payload is a change of the last link's
    # inertial parameters): with it in a spec, no data can show them apart
    contains: tuple[str, ...] = ()
    kind: str = field(init=False)

    def __post_init__(self):
        if (self.apply is None) == (self.transform is None):
            raise ValueError(f"effect {self.name}: give exactly one of apply (physics) or transform (sensor)")
        object.__setattr__(self, "kind", "physics" if self.apply is not None else "sensor")

    def param(self, name: str) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        known = ", ".join(p.name for p in self.params)
        raise KeyError(f"effect {self.name} has no parameter {name!r}; it has: {known}")
