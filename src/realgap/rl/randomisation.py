"""Domain randomisation over any environment whose physics a model spec parameterises.

The environment (or its `unwrapped`) exposes `model_spec` (a ModelSpec) and `set_parameters(x)`
(rebuild the simulation with free elements x; the next reset uses it). At every reset the wrapper
draws x from a spec's distribution, resampled inside physical bounds.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from realgap.spec import ModelSpec


def draw_stream(seed: int) -> np.random.Generator:
    """The parameter draws' random stream of an environment reset with `seed`.

    Apart from the environment's own stream (seeded with `seed` itself) so that randomising the
    physics does not shift its noise; the batched vector env uses the same streams.
    """
    return np.random.default_rng([seed, 1])


def check_same_parameters(spec: ModelSpec, base: ModelSpec) -> None:
    if spec.free_names != base.free_names:
        raise ValueError(f"{spec.source}: free parameters {spec.free_names} differ from the "
                         f"environment's {base.free_names}")


class DomainRandomization(gym.Wrapper):
    """At every reset, draw phi from the spec's distribution (resampled inside physical bounds), or
    with `box` > 0 uniformly over mean +- box std (a stress test's draws, not a training distribution).

    Each environment keeps its own random stream, seeded by the first `reset(seed=...)`
    (stable-baselines3 vector environments seed environment i with seed + i). `set_spec` changes
    the distribution, through `VecEnv.env_method('set_spec', spec)`.
    """

    def __init__(self, env: gym.Env, spec: ModelSpec | None = None, box: float = 0.0):
        inner = env.unwrapped
        if not (isinstance(getattr(inner, "model_spec", None), ModelSpec) and callable(getattr(inner, "set_parameters", None))):
            raise TypeError(f"{type(inner).__name__}: domain randomisation needs an environment with "
                            "`model_spec` (a ModelSpec) and `set_parameters(x)`")
        super().__init__(env)
        self.dr_spec = spec or inner.model_spec
        self.box = float(box)  # > 0: draw uniformly over mean +- box std (ModelSpec.sample_box) instead
        check_same_parameters(self.dr_spec, inner.model_spec)
        self._rng = np.random.default_rng()

    def set_spec(self, spec: ModelSpec) -> None:
        check_same_parameters(spec, self.env.unwrapped.model_spec)
        self.dr_spec = spec

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng = draw_stream(seed)
        if self.dr_spec.free:
            draw = self.dr_spec.sample_box(self._rng, 1, self.box) if self.box > 0 else self.dr_spec.sample(self._rng, 1)
            self.env.unwrapped.set_parameters(draw[0])
        return self.env.reset(seed=seed, options=options)
