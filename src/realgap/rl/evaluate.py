"""Task-agnostic evaluation: success, return and episode length, plus the env's declared info keys."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np

from realgap.rl.algorithms import load


@dataclass
class Episodes:
    """One entry per run: `success`, `ret`urn, `length` in steps, `info[key]` at each run's last step."""

    success: np.ndarray
    ret: np.ndarray
    length: np.ndarray
    info: dict[str, np.ndarray]

    def summary(self) -> dict:
        out = {"success": float(self.success.mean()), "return_mean": float(self.ret.mean()),
               "length_mean": float(self.length.mean()), "n": int(len(self.success))}
        for k, v in self.info.items():
            if v.dtype.kind in "fiub":
                out[f"{k}_mean"] = float(v.mean())
        return out


def evaluate(policies, env: gym.Env, n_runs: int = 30, seed: int = 0, algorithm: str = "ppo",
             deterministic: bool = True) -> Episodes:
    """Run policies `n_runs` times in `env` (reset with seeds seed..seed+n-1).

    `policies`: SB3 models or paths of saved ones, or one of either; with several (training seeds of
    one method), run k uses policy k mod their number. The env reports `success` in its info; its
    class's `info_keys` name the task-specific numbers recorded.
    """
    many = policies if isinstance(policies, (list, tuple)) else [policies]
    models = [load(p, algorithm) if isinstance(p, (str, Path)) else p for p in many]
    keys = tuple(getattr(env.unwrapped, "info_keys", ()))
    success, ret, length, info = [], [], [], {k: [] for k in keys}
    for k in range(n_runs):
        model = models[k % len(models)]
        obs, last = env.reset(seed=seed + k)
        done, total, steps = False, 0.0, 0
        while not done:
            action, _ = model.predict(obs, deterministic=deterministic)
            obs, r, term, trunc, last = env.step(action)
            done, total, steps = term or trunc, total + float(r), steps + 1
        success.append(bool(last["success"]))
        ret.append(total)
        length.append(steps)
        for key in keys:
            info[key].append(last[key])
    return Episodes(np.array(success, bool), np.array(ret), np.array(length), {k: np.array(v) for k, v in info.items()})
