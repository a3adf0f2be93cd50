"""Environment registry: id -> (default config, env class, batched vector class).

Importing this module registers every entry with Gymnasium too, so that
`gym.make("realgap/DoorOpen-v0", spec=..., config=...)` works; nothing else registers as a side effect.
A new task adds one `register(EnvEntry(...))` line here. An env class takes (spec, config) and
exposes `model_spec`, `set_parameters(x)` (for domain randomisation) and `info_keys` (the
task-specific numbers evaluation reports); a vector class takes (spec, config, num_envs, randomize, nthread).
"""

from __future__ import annotations

import functools
import importlib
from dataclasses import dataclass
from typing import Any, Callable

import gymnasium as gym

from realgap.rl import door
from realgap.rl.randomisation import DomainRandomization
from realgap.spec import ModelSpec, plain_spec
from realgap.tasks import sewing as sewing_task


@dataclass(frozen=True)
class EnvEntry:
    id: str
    task: str  # the task whose plain spec is the default physics
    default_config: Callable[[], Any]
    env_cls: type
    vector_cls: Callable | None = None  # the batched VectorEnv, bitwise equal to env_cls in a DummyVecEnv


REGISTRY: dict[str, EnvEntry] = {}


def register(entry: EnvEntry) -> None:
    REGISTRY[entry.id] = entry
    if entry.id not in gym.registry:
        gym.register(id=entry.id, entry_point=functools.partial(make, entry.id))


@dataclass(frozen=True)
class LazyEnvEntry:
    """An entry whose environment lives in a method package, which rl sits below and may not
    import: `module` is imported on first use and registers the real EnvEntry under the same id."""

    id: str
    task: str
    module: str

    def resolve(self) -> EnvEntry:
        importlib.import_module(self.module)
        real = REGISTRY[self.id]
        if not isinstance(real, EnvEntry):
            raise KeyError(f"environment {self.id!r}: importing {self.module} did not register it")
        return real

    def __getattr__(self, name):
        if name in ("default_config", "env_cls", "vector_cls"):
            return getattr(self.resolve(), name)
        raise AttributeError(name)


def register_lazy(entry: LazyEnvEntry) -> None:
    REGISTRY.setdefault(entry.id, entry)
    if entry.id not in gym.registry:
        gym.register(id=entry.id, entry_point=functools.partial(make, entry.id))


def entry(env_id: str) -> EnvEntry:
    try:
        e = REGISTRY[env_id]
    except KeyError:
        raise KeyError(f"unknown environment {env_id!r}; registered: {', '.join(sorted(REGISTRY))}") from None
    return e.resolve() if isinstance(e, LazyEnvEntry) else e


def make(env_id: str, spec: ModelSpec | None = None, config: Any = None, randomize: bool = True,
         box: float = 0.0) -> gym.Env:
    """One environment, wrapped in domain randomisation when its spec has free parameters (with
    `box` > 0 its draws are uniform over mean +- box std: a stress test's, `DomainRandomization`).

    Default spec: the task's plain model; default config: the entry's `default_config()`.
    """
    e = entry(env_id)
    spec = plain_spec(e.task) if spec is None else spec
    env = e.env_cls(spec, e.default_config() if config is None else config)
    return DomainRandomization(env, box=box) if randomize and spec.free else env


def make_vec(env_id: str, spec: ModelSpec | None = None, config: Any = None, n_envs: int = 4,
             fast: bool = True, randomize: bool = True, nthread: int = 1):
    """A stable-baselines3 VecEnv of n_envs environments: batched when the entry has a vector class
    and `fast`, else a DummyVecEnv over `make` (the reference)."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    from realgap.rl.vector import SB3VecEnv

    e = entry(env_id)
    spec = plain_spec(e.task) if spec is None else spec
    config = e.default_config() if config is None else config
    if fast and e.vector_cls is not None:
        return SB3VecEnv(e.vector_cls(spec, config, n_envs, randomize=randomize, nthread=nthread))
    return DummyVecEnv([functools.partial(make, env_id, spec, config, randomize) for _ in range(n_envs)])


def _door_vector(*args, **kwargs):
    from realgap.rl.door_vector import DoorVectorEnv  # imports stable-baselines3: only when asked for

    return DoorVectorEnv(*args, **kwargs)


DOOR_ID = "realgap/DoorOpen-v0"
register(EnvEntry(DOOR_ID, door.TASK, door.default_config, door.DoorOpenEnv, _door_vector))
SEWING_ID = "realgap/Sewing-v0"
register_lazy(LazyEnvEntry(SEWING_ID, sewing_task.TASK.name, "realgap.sewing.env"))
GRASP_ID = "realgap/TactileGrasp-v0"  # the tactile student's environment (realgap.tactile.student_env)
register_lazy(LazyEnvEntry(GRASP_ID, "grasp", "realgap.tactile.student_env"))
