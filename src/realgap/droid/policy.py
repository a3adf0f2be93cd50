"""PPO training and evaluation of door-opening policies (thesis §5.2.3, §5.3.3).

A training job is plain data (a spec as a dict, configs, a seed, an output path), so jobs can run
in worker processes: the DVC stage and the Prefect flow train several policies at once on the
available cores. Every policy is trained with identical hyper-parameters; only the model spec it
randomises over differs.
"""

from __future__ import annotations

import json
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from realgap.droid.env import DoorEnvConfig, DoorOpenEnv, make_env
from realgap.gap.spec import ModelSpec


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
        d = dict(d or {})
        unknown = set(d) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(f"ppo config: unknown field {sorted(unknown)[0]!r}; expected any of "
                             f"{', '.join(cls.__dataclass_fields__)}")
        return cls(**d)


@dataclass(frozen=True)
class TrainJob:
    name: str
    spec: dict  # ModelSpec.to_dict() of the distribution (or point) trained on
    env: dict = field(default_factory=dict)  # DoorEnvConfig fields
    ppo: dict = field(default_factory=dict)  # PPOConfig fields
    seed: int = 0
    out: str = "policy.zip"


def _load_spec(d: dict, name: str) -> ModelSpec:
    return ModelSpec.from_dict(d, source=f"policy {name}")


def train(job: TrainJob, progress: bool = False) -> dict:
    """Train one policy; write `job.out` (SB3 zip) and `<out>.curve.json`; return the curve."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    cfg = PPOConfig.from_dict(job.ppo)
    torch.set_num_threads(cfg.torch_threads)
    spec = _load_spec(job.spec, job.name)
    env_cfg = DoorEnvConfig.from_dict(job.env)
    venv = VecMonitor(DummyVecEnv([lambda: make_env(spec, env_cfg) for _ in range(cfg.n_envs)]),
                      info_keywords=("success", "max_angle_deg"))
    venv.seed(job.seed)
    curve: list[dict] = []

    class Curve(BaseCallback):
        """Learning curve: per update, mean return, success rate and opening angle of recent episodes."""

        def __init__(self):
            super().__init__()
            self.bar = None
            if progress:
                from tqdm import tqdm
                self.bar = tqdm(total=cfg.total_timesteps, desc=f"train {job.name}", unit="step")

        def _on_step(self) -> bool:
            if self.bar is not None:
                self.bar.update(self.training_env.num_envs)
            return True

        def _on_rollout_end(self) -> None:
            eps = list(self.model.ep_info_buffer)
            if eps:
                curve.append({"timesteps": int(self.num_timesteps),
                              "return_mean": float(np.mean([e["r"] for e in eps])),
                              "success_rate": float(np.mean([e["success"] for e in eps])),
                              "angle_mean": float(np.mean([e["max_angle_deg"] for e in eps])),
                              "wall_s": time.perf_counter() - t0})

        def _on_training_end(self) -> None:
            if self.bar is not None:
                self.bar.close()

    model = PPO("MlpPolicy", venv, learning_rate=cfg.learning_rate, n_steps=cfg.n_steps,
                batch_size=cfg.batch_size, n_epochs=cfg.n_epochs, gamma=cfg.gamma, gae_lambda=cfg.gae_lambda,
                clip_range=cfg.clip_range, ent_coef=cfg.ent_coef, seed=job.seed, device="cpu", verbose=0,
                policy_kwargs=dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=torch.nn.Tanh,
                                   log_std_init=cfg.log_std_init))
    t0 = time.perf_counter()
    model.learn(total_timesteps=cfg.total_timesteps, callback=Curve())
    wall = time.perf_counter() - t0
    out = Path(job.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.stem + ".partial.zip")
    model.save(tmp)
    os.replace(tmp, out)  # a failed run never leaves a half-written policy in place
    result = {"name": job.name, "train_s": wall, "timesteps": int(model.num_timesteps), "curve": curve,
              "seed": job.seed, "env": env_cfg.as_dict(), "ppo": asdict(cfg)}
    Path(str(out) + ".curve.json").write_text(json.dumps(result, indent=1))
    venv.close()
    return result


def train_many(jobs: list[TrainJob], workers: int = 1, progress: bool = False, isolate: bool = False) -> list[dict]:
    """Train jobs in `workers` processes (each PPO is single-threaded).

    `isolate` runs even a single job in its own process, so callers in threads (Prefect tasks)
    train in parallel instead of sharing one interpreter lock.
    """
    if not isolate and (workers <= 1 or len(jobs) <= 1):
        return [train(j, progress=progress) for j in jobs]
    with ProcessPoolExecutor(max_workers=max(1, workers), mp_context=get_context("spawn")) as pool:
        return list(pool.map(train, jobs))


@dataclass
class Rollouts:
    """Outcome of evaluation episodes: one entry per run."""

    max_angle: np.ndarray  # degrees
    steps: np.ndarray  # control steps until the door reached its largest angle
    success: np.ndarray  # bool: door past 30 degrees
    lost: np.ndarray  # bool: the knob left the hand

    def summary(self) -> dict:
        ok = self.success
        return {"success": float(ok.mean()), "angle_mean": float(self.max_angle.mean()),
                "angle_std": float(self.max_angle.std()), "steps_mean": float(self.steps.mean()),
                "steps_std": float(self.steps.std()),
                "deg_per_step": float(self.max_angle.mean() / max(self.steps.mean(), 1e-9)),
                "lost_rate": float(self.lost.mean()), "n": int(len(ok))}


def evaluate(policies: str | Path | list, env: DoorOpenEnv | object, n_runs: int = 30, seed: int = 0) -> Rollouts:
    """Run deterministic policies `n_runs` times in `env` (reset with seeds seed..seed+n-1).

    With several policies (training seeds of one method), run k uses policy k mod their number.
    """
    from stable_baselines3 import PPO

    paths = [policies] if isinstance(policies, (str, Path)) else list(policies)
    models = [PPO.load(str(p), device="cpu") for p in paths]
    angle, steps, success, lost = [], [], [], []
    for k in range(n_runs):
        model = models[k % len(models)]
        obs, info = env.reset(seed=seed + k)
        done = False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, term, trunc, info = env.step(action)
            done = term or trunc
        angle.append(info["max_angle_deg"])
        steps.append(info["steps_to_max"])
        success.append(info["success"])
        lost.append(info["lost_knob"])
    return Rollouts(np.array(angle), np.array(steps), np.array(success, bool), np.array(lost, bool))
