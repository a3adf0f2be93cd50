"""A Gymnasium VectorEnv whose simulations advance together in one `mujoco.batch` call.

`mujoco.batch.Batch` keeps each simulation's full integration state (warm start included) in a row
and runs every simulation on its own MjModel (`set_models`), bit for bit as a loop of `mj_step` over
one MjData per simulation would. The task subclass reads the bound (n, ...) MjData fields and
computes observations and rewards for all simulations at once in numpy.

What this base class owns: the per-simulation models, the random streams (each simulation has the
two streams a `DomainRandomization`-wrapped env of the same seed has, so the batched env draws the
same numbers as the per-environment reference), seeding, same-step autoreset and the
stable-baselines3 adapter (`SB3VecEnv`).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium.vector import AutoresetMode
from mujoco import batch as mj_batch
from stable_baselines3.common.vec_env import VecEnv

from realgap.rl.randomisation import check_same_parameters, draw_stream
from realgap.spec import ModelSpec


class BatchedVectorEnv(gym.vector.VectorEnv):
    """`num_envs` simulations of one task; a subclass implements `_build`, `_reset_sims`, `_step_sims`.

    infos is a dict of (n,) arrays with this step's info of every simulation (for a simulation that
    just ended: its terminal info); `final_obs` holds the terminal observations where `_final_obs`.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, spec: ModelSpec, base: mujoco.MjModel, num_envs: int, single_observation_space: gym.Space,
                 single_action_space: gym.Space, randomize: bool = True, nthread: int = 1):
        if num_envs < 1 or nthread < 1:
            raise ValueError(f"num_envs and nthread must be >= 1, got {num_envs}, {nthread}")
        self.num_envs, self.model_spec = num_envs, spec
        self.single_observation_space, self.single_action_space = single_observation_space, single_action_space
        self.observation_space = gym.vector.utils.batch_space(single_observation_space, num_envs)
        self.action_space = gym.vector.utils.batch_space(single_action_space, num_envs)
        self.dr_spec = spec if randomize and spec.free else None
        self.batch = mj_batch.Batch(base, nsim=num_envs, nthread=nthread)  # nthread counts the caller's thread
        self.x = np.tile(spec.mean(), (num_envs, 1))
        self.models = [self._build(self.x[i]) for i in range(num_envs)]
        self.batch.set_models(self.models)
        self._rng = [np.random.default_rng() for _ in range(num_envs)]  # observation and start noise
        self._dr_rng = [np.random.default_rng() for _ in range(num_envs)]  # parameter draws

    # ---- task hooks -----------------------------------------------------------------------
    def _build(self, x: np.ndarray) -> mujoco.MjModel:
        """The MjModel of one simulation with free parameters x."""
        raise NotImplementedError

    def _reset_sims(self, ids: np.ndarray) -> tuple[np.ndarray, dict]:
        """Start new episodes in simulations `ids` (models already set); their observations and infos."""
        raise NotImplementedError

    def _step_sims(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """One control step of every simulation: obs, rewards, terminated, truncated, infos."""
        raise NotImplementedError

    # ---- parameters -----------------------------------------------------------------------
    def set_spec(self, spec: ModelSpec) -> None:
        """The distribution every simulation draws its parameters from at reset."""
        check_same_parameters(spec, self.model_spec)
        self.dr_spec = spec if spec.free else None

    def get_parameters(self) -> np.ndarray:
        return self.x.copy()

    def set_parameters(self, i: int, x: np.ndarray) -> None:
        self.x[i] = x
        self.models[i] = self._build(self.x[i])
        self.batch.set_models(self.models)

    # ---- gym API --------------------------------------------------------------------------
    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, int) else (seed or [None] * self.num_envs)
        if len(seeds) != self.num_envs:
            raise ValueError(f"reset: {len(seeds)} seeds for {self.num_envs} environments")
        return self._reset(np.arange(self.num_envs), seeds)

    def _reset(self, ids: np.ndarray, seeds: list) -> tuple[np.ndarray, dict]:
        for i, s in zip(ids, seeds):  # the order of draws of DomainRandomization.reset and the env's reset
            if s is not None:
                self._dr_rng[i] = draw_stream(s)
            if self.dr_spec is not None:
                self.x[i] = self.dr_spec.sample(self._dr_rng[i], 1)[0]
                self.models[i] = self._build(self.x[i])
            if s is not None:
                self._rng[i] = np.random.default_rng(s)
        if self.dr_spec is not None:
            self.batch.set_models(self.models)
        return self._reset_sims(ids)

    def step(self, actions):
        obs, rew, term, trunc, infos = self._step_sims(np.asarray(actions))
        done = term | trunc
        if done.any():
            ids = np.flatnonzero(done)
            infos["final_obs"], infos["_final_obs"] = obs.copy(), done
            obs[ids], reset_info = self._reset_sims_unseeded(ids)
            infos["reset_info"] = reset_info
        return obs, rew, term, trunc, infos

    def _reset_sims_unseeded(self, ids: np.ndarray):
        return self._reset(ids, [None] * len(ids))

    def close_extras(self, **kwargs):
        self.batch = None


def info_list(infos: dict, n: int) -> list[dict]:
    """Per-simulation infos as the per-environment env returns them (Python scalars, masked keys left out)."""
    out = [{} for _ in range(n)]
    for k, v in infos.items():
        if k.startswith("_") or k in ("final_obs", "reset_info"):
            continue
        vals = info_list(v, n) if isinstance(v, dict) else v.tolist()
        mask = infos.get("_" + k)
        for i in range(n):
            if mask is None or mask[i]:
                out[i][k] = vals[i]
    return out


class SB3VecEnv(VecEnv):
    """A BatchedVectorEnv as a stable-baselines3 VecEnv, with DummyVecEnv's semantics.

    Same seeding (`seed(s)` makes the next reset seed environment i with s + i), float32 rewards,
    `terminal_observation` and `TimeLimit.truncated` in the infos, same-step autoreset.
    """

    def __init__(self, venv: BatchedVectorEnv):
        self.venv = venv
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)
        self._actions = None

    def reset(self):
        obs, infos = self.venv.reset(seed=list(self._seeds))
        self.reset_infos = info_list(infos, self.num_envs)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self):
        obs, rew, term, trunc, infos = self.venv.step(self._actions)
        done = term | trunc
        out = info_list(infos, self.num_envs)
        for i in range(self.num_envs):
            out[i]["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
        ids = np.flatnonzero(done)
        for i, reset_info in zip(ids, info_list(infos["reset_info"], len(ids)) if len(ids) else []):
            out[i]["terminal_observation"] = infos["final_obs"][i]
            self.reset_infos[i] = reset_info
        return obs, rew.astype(np.float32), done, out

    def close(self) -> None:
        self.venv.close()

    def _indices(self, indices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        return [indices] if isinstance(indices, int) else list(indices)

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        value = getattr(self.venv, attr_name)
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        raise AttributeError(f"SB3VecEnv: attributes of the batched environments are not settable ({attr_name})")

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        """Calls the batched env's method once; a result with one entry per simulation is split."""
        res = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        per_sim = isinstance(res, (list, np.ndarray)) and len(res) == self.num_envs
        return [res[i] if per_sim else res for i in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._indices(indices)]
