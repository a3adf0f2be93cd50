"""The task registry, at the bottom of the stack: a task is a scene, signal groups, a comparison
mode, a catalogue of effects, a plain spec and reality variants (see `realgap tasks`).

Add a task: write one module that builds a `Task` (see `door.py`, `arm.py`) and `register` it,
here for the tasks shipped with realgap or from your own code before using it.
"""

from __future__ import annotations

from realgap.tasks.base import SignalGroup, Task, resolve

_REGISTRY: dict[str, Task] = {}
DEFAULT = "door"  # the droid pipeline's task: default of `realgap measure` and `realgap spec`


def register(task: Task, replace: bool = False) -> Task:
    if task.name in _REGISTRY and not replace and _REGISTRY[task.name] is not task:
        raise ValueError(f"task {task.name!r} is already registered (pass replace=True to redefine it)")
    _REGISTRY[task.name] = task
    return task


def unregister(name: str) -> None:
    _REGISTRY.pop(name, None)


def get_task(name) -> Task:
    if isinstance(name, Task):
        return name
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise KeyError(f"unknown task {name!r}; expected one of {', '.join(_REGISTRY)}") from None


def names() -> list[str]:
    return list(_REGISTRY)


def all_tasks() -> list[Task]:
    return list(_REGISTRY.values())


def variant_task(variant: str) -> Task:
    """The task whose reality stand-in has this variant."""
    for t in _REGISTRY.values():
        if variant in t.variants:
            return t
    known = ", ".join(f"{v} ({t.name})" for t in _REGISTRY.values() for v in t.variants)
    raise KeyError(f"unknown reality variant {variant!r}; expected one of {known}")


# Modules of realgap.tasks that define the shipped tasks; each exposes TASK (or TASKS, a tuple).
_BUILTIN_MODULES = ("door", "arm", "sewing", "bottleneck", "taxel", "grasp")


def _builtin() -> None:
    from importlib import import_module

    for name in _BUILTIN_MODULES:
        mod = import_module(f"realgap.tasks.{name}")
        for task in getattr(mod, "TASKS", None) or (mod.TASK,):
            register(task)


_builtin()

__all__ = ["DEFAULT", "SignalGroup", "Task", "all_tasks", "get_task", "names", "register", "resolve",
           "unregister", "variant_task"]
