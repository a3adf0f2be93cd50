"""The door-opening environment of the droid pipeline: it lives in `realgap.rl` (registry id `ENV_ID`).

This module keeps the names the droid code and older scripts import.
"""

from __future__ import annotations

from realgap.rl import envs
from realgap.rl.door import FINGER_MAX, SUCCESS_DEG, DoorEnvConfig, DoorOpenEnv, RewardWeights  # noqa: F401
from realgap.rl.randomisation import DomainRandomization  # noqa: F401
from realgap.spec import ModelSpec

ENV_ID = envs.DOOR_ID


def make_env(spec: ModelSpec | None = None, config: DoorEnvConfig | dict | None = None, randomize: bool = True,
             box: float = 0.0):
    """The door environment, wrapped in domain randomisation when the spec has free parameters
    (`box` > 0: uniform draws over mean +- box std, `envs.make`)."""
    return envs.make(ENV_ID, spec, config, randomize, box)
