"""What a task is: a scene, its signal groups, how the model meets the measurements, its effects.

This layer is declarative: it imports only the effect definitions below it. Behaviour that
lives in higher layers (a comparison mode, the stand-in's command) is named by a registry key
or a "module:attribute" path and resolved there, so a new task is one module, not a new path.
"""

from __future__ import annotations

import importlib
import re
from dataclasses import dataclass, field
from typing import Any, Callable

from realgap.effects import Effect

KINDS = ("measured", "command", "sim")


@dataclass(frozen=True)
class SignalGroup:
    """Named channels with one unit, e.g. `tau` = tau1..tau7 [N·m].

    kind: `measured` (a sensor of the robot and of the scene: a column of the measurements),
    `command` (an input the robot was given: a column, not simulated) or `sim` (simulated only,
    e.g. for a cost term; never in a file). `sensors` are the scene's MJCF sensors that produce
    the group, concatenated in order (default: one sensor per channel, named like the channel).
    """

    name: str
    channels: tuple[str, ...]
    unit: str
    kind: str = "measured"
    required: bool = True
    sensors: tuple[str, ...] | None = None
    noise: float = 0.0  # stand-in sensor noise std, in `unit`
    description: str = ""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"signal group {self.name}: kind {self.kind!r}; expected one of {', '.join(KINDS)}")
        if not self.channels:
            raise ValueError(f"signal group {self.name}: needs at least one channel")
        if self.sensors is None:
            object.__setattr__(self, "sensors", tuple(self.channels) if self.kind != "command" else ())


@dataclass(frozen=True)
class Task:
    """One robot task: everything the layers above look up instead of switching on a name."""

    name: str
    description: str  # one line, shown by `realgap tasks`
    scene: str  # "package:relative/path.xml", a file path, or inline MJCF text
    robot: str
    joints: tuple[str, ...]  # the robot's actuated joints, in the order of q, dq, q_cmd
    groups: tuple[SignalGroup, ...]
    effects: tuple[Effect, ...]  # the task's catalogue, in ranking order
    fit: str = "tau"  # the group the comparison fits
    mode: str = "replay"  # comparison mode: a key of realgap.sim.modes.MODES or "module:Class"
    plain: dict = field(default_factory=dict)  # effects of the plain spec (`realgap spec`)
    variants: dict = field(default_factory=dict)  # reality stand-in variant -> hidden effects
    command: str | Callable | None = None  # "module:function"(task, **options) -> the stand-in's Command
    command_options: tuple[str, ...] = ()  # options that function takes (e.g. start_pose)
    settle: bool = False  # the stand-in starts where the controller holds the robot against gravity
    cost_terms: tuple[str, ...] = ()  # extra terms of the identification cost (realgap.gap.cost.TERMS)
    start_qpos: Callable | None = None  # (command, measured groups or None) -> {joint: initial position}
    summary: Callable | None = None  # (measurements) -> {key: value} printed by `realgap measure`
    unavailable: dict = field(default_factory=dict)  # effect name -> why this task cannot have it
    # held-out realities: `base` (a variant) with parameters drawn per seed from `ranges`:
    # {"base": variant, "ranges": {effect: {param: {"low", "high", "scale": "uniform"|"log"|"relative"}}}}
    # (`relative`: a factor in [low, high] on the base's value; `low`/`high` may be per-element lists)
    realities: dict = field(default_factory=dict)
    # candidate extra motions for experiment design (`realgap design`): "module:function"(task, command)
    # -> segments (name, description, command continuing from the end of `command`); None: no candidates
    segments: str | Callable | None = None

    def __post_init__(self):
        names = [g.name for g in self.groups]
        if len(set(names)) != len(names):
            raise ValueError(f"task {self.name}: signal group names repeat: {names}")
        if self.fit not in names:
            raise ValueError(f"task {self.name}: fit group {self.fit!r} is not one of its groups {names}")
        eff = [e.name for e in self.effects]
        if len(set(eff)) != len(eff):
            raise ValueError(f"task {self.name}: effect names repeat: {eff}")
        if self.realities:
            base, ranges = self.realities.get("base"), self.realities.get("ranges", {})
            if base not in self.variants:
                raise ValueError(f"task {self.name}: realities.base {base!r} is not one of its variants")
            for e, params in ranges.items():
                for param, r in params.items():
                    if param not in self.variants[base].get(e, {}):
                        raise ValueError(f"task {self.name}: realities.ranges.{e}.{param}: not set in variant {base}")
                    if r.get("scale", "uniform") not in ("uniform", "log", "relative") or not {"low", "high"} <= set(r):
                        raise ValueError(f"task {self.name}: realities.ranges.{e}.{param}: expected low, high and "
                                         "scale uniform|log|relative")
        for what, d in (("plain spec", self.plain), *((f"variant {k}", v) for k, v in self.variants.items())):
            unknown = set(d) - set(eff)
            if unknown:
                raise ValueError(f"task {self.name}: {what} names effect {sorted(unknown)[0]!r}, not in its catalogue")

    # ---- look-ups -----------------------------------------------------------------------
    def sample_reality(self, seed: int) -> dict:
        """Hidden effects of held-out reality number `seed`: the same seed, the same reality."""
        import copy

        import numpy as np

        if not self.realities:
            raise ValueError(f"task {self.name} has no distribution of held-out realities")
        effects = copy.deepcopy(self.variants[self.realities["base"]])
        rng = np.random.default_rng([int(seed), 0x5EA1])  # the stand-in's own stream, apart from noise seeds
        for eff, params in self.realities["ranges"].items():
            for param, r in params.items():
                base = np.asarray(effects[eff][param]["value"], float)
                lo, hi = (np.broadcast_to(np.asarray(r[k], float), base.shape) for k in ("low", "high"))
                u = rng.random(base.shape)
                scale = r.get("scale", "uniform")
                v = (lo * (hi / lo) ** u if scale == "log" else lo + (hi - lo) * u)
                v = v * base if scale == "relative" else v
                effects[eff][param] = {"value": v.tolist() if v.ndim else float(v)}
        return effects

    @property
    def catalogue(self) -> dict[str, Effect]:
        return {e.name: e for e in self.effects}

    def effect(self, name: str) -> Effect:
        cat = self.catalogue
        if name in cat:
            return cat[name]
        if name in self.unavailable:
            raise KeyError(f"effect {name!r} is not available for task {self.name!r}: {self.unavailable[name]}")
        import difflib

        close = difflib.get_close_matches(name, cat, n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise KeyError(f"unknown effect {name!r} for task {self.name!r}{hint} (known: {', '.join(cat)})")

    def group(self, name: str) -> SignalGroup:
        for g in self.groups:
            if g.name == name:
                return g
        raise KeyError(f"task {self.name!r} has no signal group {name!r}; it has {', '.join(self.group_names)}")

    @property
    def group_names(self) -> list[str]:
        return [g.name for g in self.groups]

    def groups_of(self, *kinds: str) -> list[SignalGroup]:
        return [g for g in self.groups if g.kind in kinds]

    @property
    def columns(self) -> dict[str, str]:
        """Column -> unit of every column a measurements file of this task may hold (t and trial first)."""
        out = {"t": "s", "trial": "1"}
        for g in self.groups_of("measured", "command"):
            out.update({c: g.unit for c in g.channels})
        return out

    @property
    def required_columns(self) -> list[str]:
        return ["t", "trial", *(c for g in self.groups_of("measured", "command") if g.required for c in g.channels)]

    @property
    def optional_columns(self) -> list[str]:
        return [c for g in self.groups_of("measured", "command") if not g.required for c in g.channels]

    def columns_text(self, columns: list[str] | None = None) -> str:
        """Columns in words, numbered runs folded: 't, trial, q1..q7, ..., gripper_cmd'."""
        return fold_columns(self.required_columns + self.optional_columns if columns is None else columns)

    def noise(self) -> dict[str, float]:
        """The stand-in's default sensor noise std per measured group."""
        return {g.name: g.noise for g in self.groups_of("measured")}

    def describe(self) -> dict:
        return {"name": self.name, "description": self.description, "robot": self.robot, "scene": _short(self.scene),
                "mode": self.mode if isinstance(self.mode, str) else repr(self.mode), "fit": self.fit,
                "groups": [{"name": g.name, "kind": g.kind, "unit": g.unit, "channels": list(g.channels),
                            "required": g.required} for g in self.groups],
                "effects": [e.name for e in self.effects], "variants": list(self.variants),
                "cost_terms": list(self.cost_terms)}


def fold_columns(columns) -> str:
    out: list[str] = []
    run: list[str] = []
    prefix = None

    def flush():
        if run:
            out.append(run[0] if len(run) == 1 else f"{run[0]}..{run[-1]}")
            run.clear()

    for c in columns:
        m = re.fullmatch(r"(.*?)(\d+)", c)
        p = m[1] if m else None
        if p is None or p != prefix or not run or int(m[2]) != int(re.fullmatch(r".*?(\d+)", run[-1])[1]) + 1:
            flush()
        prefix = p
        run.append(c)
        if p is None:
            flush()
    flush()
    return ", ".join(out)


def _short(scene: str) -> str:
    return "<inline MJCF>" if scene.lstrip().startswith("<") else scene


def resolve(ref: str | Any) -> Any:
    """A "module:attribute" reference as the object it names (anything else is returned as is)."""
    if not isinstance(ref, str):
        return ref
    mod, sep, attr = ref.partition(":")
    if not sep:
        raise ValueError(f"reference {ref!r}: expected 'module:attribute'")
    obj = importlib.import_module(mod)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj
