"""Scenes of the registered tasks, compiled once and copied per use (nothing downloaded)."""

from __future__ import annotations

import copy
from functools import lru_cache
from importlib import resources
from pathlib import Path

import mujoco
import numpy as np

from realgap.tasks import Task, get_task


def compile_scene(scene: str) -> mujoco.MjModel:
    """A task's scene: "package:relative/path.xml" (package data), a file path, or inline MJCF."""
    if scene.lstrip().startswith("<"):
        return mujoco.MjModel.from_xml_string(scene)
    pkg, sep, rel = scene.partition(":")
    if sep and not Path(scene).exists():
        xml = resources.files(pkg).joinpath(rel)
        with resources.as_file(xml) as path:
            return mujoco.MjModel.from_xml_path(str(path))
    return mujoco.MjModel.from_xml_path(scene)


@lru_cache(maxsize=None)
def _compiled(name: str, scene: str) -> mujoco.MjModel:
    return compile_scene(scene)


def load_model(task: str | Task) -> mujoco.MjModel:
    """A fresh copy of the task's compiled scene (callers may modify it)."""
    t = get_task(task)
    return copy.copy(_compiled(t.name, t.scene))


def joint_addresses(model: mujoco.MjModel, joints) -> tuple:
    """(qpos addresses, dof addresses) of the named joints, in order."""
    qpos = np.array([model.joint(j).qposadr[0] for j in joints], dtype=int)
    dof = np.array([model.joint(j).dofadr[0] for j in joints], dtype=int)
    return qpos, dof


def sensor_slices(model: mujoco.MjModel) -> dict[str, slice]:
    """Sensor name -> slice of sensordata."""
    out = {}
    for i in range(model.nsensor):
        s = model.sensor(i)
        out[s.name] = slice(int(s.adr[0]), int(s.adr[0] + s.dim[0]))
    return out


# The Panda's joints, for the door-specific modules (demonstration, environment) that predate the registry.
from realgap.tasks.panda import JOINTS as ARM_JOINTS  # noqa: E402

N_ARM = len(ARM_JOINTS)


@lru_cache(maxsize=None)
def fields_written(task: str, effect: str) -> frozenset[tuple[str, int]]:
    """The MjModel entries (field, flat index) a physics effect of the task writes: found by applying
    it off its nominal to the scene. Two effects that share one overwrite each other, the later in a
    spec's order winning (`ModelSpec.apply`)."""
    t = get_task(task)
    eff = t.effect(effect)
    if eff.kind != "physics":
        return frozenset()
    base = load_model(t)
    model = copy.copy(base)
    vals = {}
    for p in eff.params:
        nom = np.array(p.nominal)
        step = np.maximum(np.maximum(p.spread, 0.1 * np.abs(nom)), 1e-3)
        v = nom + step
        vals[p.name] = np.where(v <= p.upper, v, nom - step).clip(p.lower, p.upper)
    eff.apply(model, vals)
    out = set()
    for name in dir(base):
        a = getattr(base, name, None)
        if isinstance(a, np.ndarray) and a.dtype.kind == "f" and not name.startswith("_"):
            b = getattr(model, name)
            out.update((name, int(i)) for i in np.flatnonzero(a.reshape(-1) != b.reshape(-1)))
    return frozenset(out)
