"""The MJCF scenes shipped with the package (no download at run time)."""

from __future__ import annotations

import copy
from functools import lru_cache
from importlib import resources

import mujoco

SCENE_FILES = {"door": "panda_door.xml", "arm": "panda_arm.xml"}
ARM_JOINTS = tuple(f"joint{i}" for i in range(1, 8))
N_ARM = len(ARM_JOINTS)


@lru_cache(maxsize=None)
def _compiled(task: str) -> mujoco.MjModel:
    try:
        name = SCENE_FILES[task]
    except KeyError:
        raise KeyError(f"unknown task {task!r}; expected one of {', '.join(SCENE_FILES)}") from None
    xml = resources.files("realgap.sim").joinpath("scenes", name)
    with resources.as_file(xml) as path:
        return mujoco.MjModel.from_xml_path(str(path))


def load_model(task: str) -> mujoco.MjModel:
    """A fresh copy of the task's compiled scene (callers may modify it)."""
    return copy.copy(_compiled(task))


def sensor_slices(model: mujoco.MjModel) -> dict[str, slice]:
    """Sensor name -> slice of sensordata."""
    out = {}
    for i in range(model.nsensor):
        s = model.sensor(i)
        out[s.name] = slice(int(s.adr[0]), int(s.adr[0] + s.dim[0]))
    return out
