"""stable-baselines3 algorithm registry and one `train(config) -> (policy, learning curve)`.

An algorithm is a config dataclass (validated, every field a plain value, so a config travels to a
worker process as data) plus how it becomes SB3 constructor arguments. PPO is what the droid
pipeline trains; DQN (discrete action spaces), TD3 and SAC are there for the coming pipelines.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable

import numpy as np

from realgap.io import atomic_path, atomic_write_text
from realgap.params import config_from_dict
from realgap.rl import envs
from realgap.spec import ModelSpec


def _from_dict(cls, d: dict | None, what: str):
    return config_from_dict(cls, d, what)


@dataclass(frozen=True)
class PPOConfig:
    """stable-baselines3 PPO settings; thesis: 2x64 tanh actor and critic, Adam, step size 1e-3."""

    total_timesteps: int = 200_000
    n_envs: int = 4
    n_steps: int = 256  # per environment and update
    batch_size: int = 64
    n_epochs: int = 10
    learning_rate: float = 1e-3
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    log_std_init: float = -0.5
    torch_threads: int = 1  # one per training process: the jobs themselves run in parallel

    @classmethod
    def from_dict(cls, d: dict | None) -> "PPOConfig":
        return _from_dict(cls, d, "ppo")

    def kwargs(self, torch) -> dict:
        return dict(learning_rate=self.learning_rate, n_steps=self.n_steps, batch_size=self.batch_size,
                    n_epochs=self.n_epochs, gamma=self.gamma, gae_lambda=self.gae_lambda, clip_range=self.clip_range,
                    ent_coef=self.ent_coef,
                    policy_kwargs=dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=torch.nn.Tanh,
                                       log_std_init=self.log_std_init))


@dataclass(frozen=True)
class OffPolicyConfig:
    """DQN, TD3 and SAC settings (replay buffer, soft target updates); 2x64 networks like PPO's."""

    total_timesteps: int = 100_000
    n_envs: int = 1
    learning_rate: float = 1e-3
    buffer_size: int = 100_000
    learning_starts: int = 1000
    batch_size: int = 256
    gamma: float = 0.99
    tau: float = 0.005  # DQN: 1.0 is a hard target update every target_update_interval
    train_freq: int = 1
    gradient_steps: int = 1
    net_arch: tuple = (64, 64)
    torch_threads: int = 1
    action_noise: float = 0.0  # TD3/SAC: std of Gaussian exploration noise on the [-1, 1] action; 0: SB3's default

    @classmethod
    def from_dict(cls, d: dict | None) -> "OffPolicyConfig":
        return _from_dict(cls, d, "off-policy")

    def __post_init__(self):
        if self.learning_starts < 0 or self.batch_size < 1 or self.buffer_size < self.batch_size:
            raise ValueError(f"off-policy config: need learning_starts >= 0 and buffer_size >= batch_size >= 1, "
                             f"got {self.learning_starts}, {self.buffer_size}, {self.batch_size}")

    def kwargs(self, torch, n_actions: int | None = None) -> dict:
        out = dict(learning_rate=self.learning_rate, buffer_size=self.buffer_size, learning_starts=self.learning_starts,
                   batch_size=self.batch_size, gamma=self.gamma, tau=self.tau, train_freq=self.train_freq,
                   gradient_steps=self.gradient_steps, policy_kwargs=dict(net_arch=list(self.net_arch)))
        if self.action_noise > 0:  # only when asked for: configs without it build exactly as before
            from stable_baselines3.common.noise import NormalActionNoise

            out["action_noise"] = NormalActionNoise(np.zeros(n_actions), np.full(n_actions, self.action_noise))
        return out


@dataclass(frozen=True)
class DQNConfig(OffPolicyConfig):
    """DQN: the off-policy settings plus its ε-greedy schedule (linear from the initial to the final
    ε over `exploration_fraction` of the budget), its target-network interval [steps] and n-step
    returns; the defaults are stable-baselines3's, so a config without them trains as before."""

    exploration_initial_eps: float = 1.0
    exploration_final_eps: float = 0.05
    exploration_fraction: float = 0.1
    target_update_interval: int = 10_000
    n_steps: int = 1  # n-step TD targets (1: the one-step target)
    double_q: bool = False  # double DQN: the online network picks the next action, the target one values it

    @classmethod
    def from_dict(cls, d: dict | None) -> "DQNConfig":
        return _from_dict(cls, d, "dqn")

    def __post_init__(self):
        super().__post_init__()
        if self.action_noise:
            raise ValueError("dqn config: action_noise is for continuous actions; DQN explores by its epsilon schedule")
        if not (0 <= self.exploration_final_eps <= self.exploration_initial_eps <= 1
                and 0 < self.exploration_fraction <= 1 and self.target_update_interval >= 1 and self.n_steps >= 1):
            raise ValueError("dqn config: need 0 <= exploration_final_eps <= exploration_initial_eps <= 1, "
                             f"0 < exploration_fraction <= 1, target_update_interval >= 1 and n_steps >= 1, got "
                             f"{self.exploration_final_eps}, {self.exploration_initial_eps}, "
                             f"{self.exploration_fraction}, {self.target_update_interval}, {self.n_steps}")

    def kwargs(self, torch) -> dict:
        return {**super().kwargs(torch), "exploration_initial_eps": self.exploration_initial_eps,
                "exploration_final_eps": self.exploration_final_eps,
                "exploration_fraction": self.exploration_fraction,
                "target_update_interval": self.target_update_interval, "n_steps": self.n_steps,
                "double_q": self.double_q}


@lru_cache(maxsize=1)
def _dqn_class():
    """SB3's DQN with an optional double-DQN target (van Hasselt et al. 2016): max over the target
    network's values overestimates when they are noisy; letting the online network choose the action
    the target network values removes most of that bias. `double_q=False` is SB3's DQN unchanged."""
    import torch as th
    import torch.nn.functional as F
    from stable_baselines3 import DQN

    class DoubleDQN(DQN):
        def __init__(self, *args, double_q: bool = False, **kwargs):
            self.double_q = bool(double_q)
            super().__init__(*args, **kwargs)

        def train(self, gradient_steps: int, batch_size: int = 100) -> None:
            if not self.double_q:
                return super().train(gradient_steps, batch_size)
            self.policy.set_training_mode(True)
            self._update_learning_rate(self.policy.optimizer)
            losses = []
            for _ in range(gradient_steps):
                data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)
                discounts = data.discounts if data.discounts is not None else self.gamma
                with th.no_grad():
                    a_next = self.q_net(data.next_observations).argmax(dim=1, keepdim=True)
                    next_q = th.gather(self.q_net_target(data.next_observations), 1, a_next)
                    target = data.rewards + (1 - data.dones) * discounts * next_q
                current = th.gather(self.q_net(data.observations), 1, data.actions.long())
                loss = F.smooth_l1_loss(current, target)
                losses.append(loss.item())
                self.policy.optimizer.zero_grad()
                loss.backward()
                th.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
                self.policy.optimizer.step()
            self._n_updates += gradient_steps
            self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
            self.logger.record("train/loss", np.mean(losses))

    return DoubleDQN


@dataclass(frozen=True)
class Algorithm:
    sb3_class: str  # the class in stable_baselines3
    config: type
    action_space: str  # "box" or "discrete": what the algorithm can act in

    def cls(self):
        import stable_baselines3

        if self.sb3_class == "DQN":  # SB3's DQN, optionally with the double-DQN target
            return _dqn_class()
        if self.sb3_class == "TD3BC":  # TD3 whose actor loss keeps demonstrations (realgap.rl.seeding)
            from realgap.rl.seeding import td3bc_class

            return td3bc_class()
        return getattr(stable_baselines3, self.sb3_class)


ALGORITHMS: dict[str, Algorithm] = {
    "ppo": Algorithm("PPO", PPOConfig, "any"),
    "dqn": Algorithm("DQN", DQNConfig, "discrete"),
    "td3": Algorithm("TD3", OffPolicyConfig, "box"),
    "td3bc": Algorithm("TD3BC", OffPolicyConfig, "box"),
    "sac": Algorithm("SAC", OffPolicyConfig, "box"),
}


def algorithm(name: str) -> Algorithm:
    try:
        return ALGORITHMS[name]
    except KeyError:
        raise KeyError(f"unknown algorithm {name!r}; expected one of {', '.join(ALGORITHMS)}") from None


@dataclass(frozen=True)
class TrainConfig:
    """One training: environment, physics (a spec as a dict, or the task's plain spec), algorithm, seed."""

    env_id: str = envs.DOOR_ID
    spec: dict | None = None  # ModelSpec.to_dict() of the distribution (or point) trained on
    env: dict = field(default_factory=dict)  # the env's config fields (default: its default_config())
    algorithm: str = "ppo"
    hyper: dict = field(default_factory=dict)  # the algorithm's config fields
    seed: int = 0
    fast: bool = True  # the batched vector env when the environment has one (bitwise the same episodes)

    def algo_config(self):
        return algorithm(self.algorithm).config.from_dict(self.hyper)


def _check_action_space(name: str, space) -> None:
    import gymnasium as gym

    want = algorithm(name).action_space
    if (want == "discrete" and not isinstance(space, gym.spaces.Discrete)) or (
            want == "box" and not isinstance(space, gym.spaces.Box)):
        raise ValueError(f"algorithm {name!r} needs a {want} action space; the environment's is {space}")


def train(config: TrainConfig, progress: Callable[[int], Any] | None = None, name: str = "policy",
          checkpoint: str | Path | None = None, checkpoint_every: int = 0,
          replay_seed: Callable[[Any], None] | None = None):
    """Train one policy; return (SB3 model, learning curve).

    The curve has one entry per rollout (for off-policy algorithms: per `train_freq` collection), over
    the recent episodes: timesteps, return_mean, length_mean, success_rate, `<key>_mean` for each
    numeric info key the env declares, wall_s. `progress(n)` is called with the number of steps taken at each step.

    With `checkpoint`, the model and its curve are saved there (atomically) every `checkpoint_every`
    steps, and a training that finds one resumes from it instead of starting from zero (a worker
    killed mid-training loses at most `checkpoint_every` steps). A resumed policy is a valid
    training of the same budget but not bitwise the uninterrupted one: the environments restart.

    `replay_seed(model)` (off-policy algorithms) is called on a new model before it learns, e.g. to
    put demonstration transitions into its replay buffer; a resumed model already holds them.
    """
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import VecMonitor

    algo, cfg = algorithm(config.algorithm), config.algo_config()
    torch.set_num_threads(cfg.torch_threads)
    entry = envs.entry(config.env_id)
    spec = None if config.spec is None else ModelSpec.from_dict(config.spec, source=f"policy {name}")
    keys = ("success",) + tuple(getattr(entry.env_cls, "info_keys", ()))
    venv = VecMonitor(envs.make_vec(config.env_id, spec, config.env or None, cfg.n_envs, fast=config.fast),
                      info_keywords=keys)
    _check_action_space(config.algorithm, venv.action_space)
    venv.seed(config.seed)
    curve: list[dict] = []

    class Curve(BaseCallback):
        def _on_step(self) -> bool:
            if progress is not None:
                progress(self.training_env.num_envs)
            return True

        def _on_rollout_end(self) -> None:
            eps = list(self.model.ep_info_buffer)
            if eps:
                row = {"timesteps": int(self.num_timesteps), "return_mean": float(np.mean([e["r"] for e in eps])),
                       "length_mean": float(np.mean([e["l"] for e in eps])),
                       "success_rate": float(np.mean([e["success"] for e in eps]))}
                row.update({f"{k}_mean": float(np.mean([e[k] for e in eps])) for k in keys[1:]
                            if isinstance(eps[0][k], (int, float, np.number))})
                curve.append({**row, "wall_s": time.perf_counter() - t0})

    ckpt = Path(checkpoint) if checkpoint else None
    saved = {"timesteps": 0}
    done = 0
    digest = hashlib.md5(json.dumps(asdict(config), sort_keys=True, default=str).encode()).hexdigest()
    state = _checkpoint_state(ckpt, digest)
    if state is not None:  # a checkpoint of this very training: resume it
        model = algo.cls().load(str(ckpt), env=venv, device="cpu")
        curve[:] = state["curve"]
        done = saved["timesteps"] = int(model.num_timesteps)
    else:
        extra = ({"n_actions": int(np.prod(venv.action_space.shape))}
                 if getattr(cfg, "action_noise", 0) > 0 else {})  # the noise needs the action's size
        model = algo.cls()("MlpPolicy", venv, seed=config.seed, device="cpu", verbose=0, **cfg.kwargs(torch, **extra))
        if replay_seed is not None:
            replay_seed(model)
    # SB3's default logger makes an empty tempdir/SB3-<time> folder per training even at verbose 0;
    # the curve above is the record, so the logger gets no outputs and no folder
    from stable_baselines3.common.logger import Logger

    model.set_logger(Logger(folder=None, output_formats=[]))

    class Checkpoint(BaseCallback):
        def _on_rollout_end(self) -> None:
            if self.num_timesteps - saved["timesteps"] >= checkpoint_every:
                save(self.model, ckpt)
                atomic_write_text(ckpt.with_suffix(".json"), json.dumps({"config_md5": digest, "curve": curve}))
                saved["timesteps"] = self.num_timesteps

        def _on_step(self) -> bool:
            return True

    callbacks = [Curve()] + ([Checkpoint()] if ckpt is not None and checkpoint_every > 0 else [])
    t0 = time.perf_counter()
    if cfg.total_timesteps > done:
        model.learn(total_timesteps=cfg.total_timesteps - done, callback=callbacks, reset_num_timesteps=done == 0)
    venv.close()
    return model, curve


def _checkpoint_state(ckpt: Path | None, digest: str) -> dict | None:
    """The saved curve of a checkpoint of the training with this config digest (else None: a
    checkpoint of other settings, e.g. left by an interrupted run before params changed, is ignored)."""
    if ckpt is None or not ckpt.exists() or not ckpt.with_suffix(".json").exists():
        return None
    try:
        state = json.loads(ckpt.with_suffix(".json").read_text())
    except ValueError:
        return None
    return state if state.get("config_md5") == digest else None


def save(model, path: str | Path) -> Path:
    """Write an SB3 zip atomically: a failed run never leaves a half-written policy in place."""
    out = Path(path)
    with atomic_path(out) as tmp:  # removed again if save fails
        model.save(tmp)
    return out


def load(path: str | Path, algorithm_name: str = "ppo"):
    return algorithm(algorithm_name).cls().load(str(path), device="cpu")
