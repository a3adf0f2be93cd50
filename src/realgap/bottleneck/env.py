"""The PPO baseline's environment: locate the bottleneck by wiggling, without a demonstration.

Observation: the last wiggle's pose relative to the start and tared wrench (12 numbers, as the
estimators see them) and the step fraction. Action: where to wiggle to next (the task's own
motion: a press or a slide in contact), within +-2 wiggle of the start in x and y. Reward exp(-d / 1 cm), d the distance of the pressed point from the bottleneck
(the thesis's exp(-d) with d in centimetres: in metres it is ~1 everywhere). The episode ends
after `episode_steps` presses; success is the task's own criterion during the last press.

Registered with realgap.rl from here (realgap.rl.envs takes classes, and rl sits below this package).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from realgap.bottleneck import episodes as ep
from realgap.bottleneck.estimators import step_features
from realgap.bottleneck.sim import Motion, Scene
from realgap.rl import envs

ENV_ID = "realgap/BottleneckPress-v0"


def default_config() -> dict:
    return {"task": "peg", "task_config": None, "motion": {"segment": 100, "ramp": 50, "press_hold": 1},
            "episode_steps": 20, "spread": True}


class BottleneckEnv(gym.Env):
    info_keys = ("distance",)

    def __init__(self, spec=None, config: dict | None = None):
        c = {**default_config(), **(config or {})}
        if c["task_config"] is None:
            raise ValueError("BottleneckEnv config: 'task_config' missing; expected the task's settings "
                             "(params.yaml bottleneck.tasks.<task>)")
        self.model_spec = spec
        self.cfg = ep.TaskConfig.from_params(c["task_config"])
        self.motion = Motion(**c["motion"])
        self.scene = Scene(c["task"], nthread=1)
        self.n_steps, self.spread = int(c["episode_steps"]), bool(c["spread"])
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (13,), np.float64)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self._rng = np.random.default_rng()

    def set_parameters(self, x) -> None:  # no identified physics: domain randomisation has nothing to set
        pass

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
            self.scene.rng = np.random.default_rng(seed + 1)
        obj = (ep.sample_objects(self.cfg, 1, self._rng) if self.spread
               else np.asarray(self.cfg.object, dtype=float)[None])
        self.b = self.cfg.bottleneck_of(obj)
        self.batch = ep.begin(self.scene, self.motion, self.cfg, obj, ep.sample_starts(self.cfg, self.b, self._rng))
        self.k = 0
        return np.zeros(13), {}

    def step(self, action):
        off = np.clip(np.asarray(action, dtype=float), -1, 1) * 2 * self.cfg.wiggle
        sens = ep.go(self.scene, self.motion, self.batch, ep.wiggle_waypoints(self.batch, self.cfg, off[None, None],
                                                                             self.motion.press_hold))
        obs = step_features(ep.observe(self.scene, self.batch, sens[:, -1:]))[0, 0]
        self.k += 1
        pressed = self.batch.start[0, :2] + off
        d = float(np.linalg.norm(pressed - self.b[0, :2]))
        done = self.k >= self.n_steps
        info = {"distance": d, "success": bool(ep.success(self.cfg, self.scene, sens)[0]) if done else False,
                "pressed": pressed}
        return np.r_[obs, self.k / self.n_steps], float(np.exp(-d / 0.01)), done, False, info


envs.register(envs.EnvEntry(ENV_ID, "peg", default_config, BottleneckEnv))
