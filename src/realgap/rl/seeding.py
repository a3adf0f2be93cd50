"""Seed an off-policy learner's replay buffer with demonstration transitions before it learns
(thesis §6.2.4: the expert's {o, a, o', r, d} go into the student's TD3 buffer).

Use it through `realgap.rl.algorithms.train(..., replay_seed=replay_seed(transitions))`, or call
`seed_buffer(model, ...)` on any SB3 off-policy model. Actions are given in the environment's
units and scaled to the policy's [-1, 1] as SB3 stores its own (TD3, SAC, DDPG do).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Callable

import numpy as np

FIELDS = ("obs", "actions", "rewards", "next_obs", "dones")


def _checked(obs, actions, rewards, next_obs, dones, timeouts, buffer) -> tuple[np.ndarray, ...]:
    obs, next_obs = np.asarray(obs, np.float32), np.asarray(next_obs, np.float32)
    actions = np.asarray(actions, np.float32)
    rewards, dones = np.asarray(rewards, np.float32).ravel(), np.asarray(dones, bool).ravel()
    timeouts = np.zeros_like(dones) if timeouts is None else np.asarray(timeouts, bool).ravel()
    n = len(obs)
    want = {"obs": (n, *buffer.obs_shape), "next_obs": (n, *buffer.obs_shape), "actions": (n, buffer.action_dim),
            "rewards": (n,), "dones": (n,), "timeouts": (n,)}
    got = {"obs": obs.shape, "next_obs": next_obs.shape, "actions": actions.shape, "rewards": rewards.shape,
           "dones": dones.shape, "timeouts": timeouts.shape}
    for k in want:
        if got[k] != want[k]:
            raise ValueError(f"replay seeding: {k} has shape {got[k]}; expected {want[k]} (the learner's spaces)")
    for k, v in (("obs", obs), ("next_obs", next_obs), ("actions", actions), ("rewards", rewards)):
        if not np.all(np.isfinite(v)):
            raise ValueError(f"replay seeding: {k} holds NaN or inf; expected finite transitions")
    return obs, actions, rewards, next_obs, dones, timeouts


def seed_buffer(model, obs, actions, rewards, next_obs, dones, timeouts=None) -> int:
    """Put transitions (n, ·) into `model.replay_buffer`; returns the number of buffer rows used.

    `timeouts` marks episodes cut by a time limit (not terminal: the learner bootstraps there).
    SB3 stores one row per step of its n_envs environments and samples any environment's column
    of a filled row, so transitions go in rows of n_envs; an incomplete last row is completed with
    the first transitions again (at most n_envs - 1 repeated).
    """
    buf = getattr(model, "replay_buffer", None)
    if buf is None or not hasattr(buf, "add"):
        raise ValueError(f"replay seeding: {type(model).__name__} has no replay buffer (an off-policy algorithm has)")
    if getattr(buf, "optimize_memory_usage", False):
        raise ValueError("replay seeding: optimize_memory_usage buffers keep next_obs in the next row; "
                         "expected a buffer with next_observations")
    obs, actions, rewards, next_obs, dones, timeouts = _checked(obs, actions, rewards, next_obs, dones, timeouts, buf)
    scaled = model.policy.scale_action(actions) if hasattr(model.policy, "scale_action") else actions
    k = buf.n_envs
    idx = np.arange(-(-len(obs) // k) * k) % len(obs)  # rows of k, the last completed from the start
    for row in idx.reshape(-1, k):
        buf.add(obs[row], next_obs[row], scaled[row], rewards[row], dones[row],
                [{"TimeLimit.truncated": bool(t)} for t in timeouts[row]])
    return len(idx) // k


def replay_seed(transitions: dict, timeouts_key: str | None = None) -> Callable:
    """The `replay_seed` hook of `realgap.rl.algorithms.train` for a dict with FIELDS (and, by
    `timeouts_key`, an array saying which `dones` are time limits)."""
    missing = [f for f in FIELDS if f not in transitions]
    if missing:
        raise ValueError(f"replay seeding: transitions lack {missing}; expected {', '.join(FIELDS)}")

    def hook(model) -> None:
        seed_buffer(model, *(transitions[f] for f in FIELDS),
                    timeouts=None if timeouts_key is None else transitions[timeouts_key])

    return hook


def imitate(model, obs, actions, epochs: int, batch_size: int = 64, lr: float = 1e-3, seed: int = 0) -> list[float]:
    """Behaviour cloning of a deterministic actor (TD3, DDPG) on demonstrations: MSE between the
    actor's [-1, 1] output and the demonstrated actions scaled as SB3 scales its own; the target
    actor is then set to the result. -> the loss per epoch. Off-policy learning from a seeded buffer
    alone starts from a random actor that the first updates would follow; the thesis's student
    "first imitated the expert", then improved by itself."""
    import torch as th

    actor = getattr(model, "actor", None)
    if actor is None or not hasattr(model, "actor_target"):
        raise ValueError(f"imitation: {type(model).__name__} has no deterministic actor (TD3 and DDPG have)")
    X = th.as_tensor(np.asarray(obs, np.float32))
    Y = th.as_tensor(np.asarray(model.policy.scale_action(np.asarray(actions, np.float32)), np.float32))
    opt = th.optim.Adam(actor.parameters(), lr=lr)
    g = th.Generator().manual_seed(seed)
    losses = []
    for _ in range(epochs):
        perm, total = th.randperm(len(X), generator=g), 0.0
        for i in range(0, len(X), batch_size):
            idx = perm[i:i + batch_size]
            loss = th.nn.functional.mse_loss(actor(X[idx]), Y[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * len(idx)
        losses.append(total / len(X))
    model.actor_target.load_state_dict(actor.state_dict())
    return losses


def evaluate_critic(model, steps: int, batch_size: int = 256) -> list[float]:
    """TD3's critic updates alone (clipped double-Q targets of the current actor, target smoothing,
    Polyak targets) on the replay buffer: the critic learns the imitated actor's values before the
    actor follows its gradient. -> the loss per step."""
    from stable_baselines3.common.utils import polyak_update

    if not hasattr(model, "critic_target") or not hasattr(model, "target_policy_noise"):
        raise ValueError(f"critic evaluation: {type(model).__name__} is not TD3")
    losses = []
    for _ in range(steps):
        losses.append(float(_critic_step(model, model.replay_buffer.sample(batch_size))))
        polyak_update(model.critic.parameters(), model.critic_target.parameters(), model.tau)
    return losses


def _critic_step(model, data):
    """One TD3 critic update on a replay batch (clipped double-Q target with target policy
    smoothing), as SB3's TD3.train does it. -> the loss, detached."""
    import torch as th
    import torch.nn.functional as F

    with th.no_grad():
        noise = (th.randn_like(data.actions) * model.target_policy_noise).clamp(
            -model.target_noise_clip, model.target_noise_clip)
        nxt = (model.actor_target(data.next_observations) + noise).clamp(-1, 1)
        q = th.min(th.cat(model.critic_target(data.next_observations, nxt), dim=1), dim=1, keepdim=True)[0]
        target = data.rewards + (1 - data.dones) * model.gamma * q
    loss = sum(F.mse_loss(c, target) for c in model.critic(data.observations, data.actions))
    model.critic.optimizer.zero_grad()
    loss.backward()
    model.critic.optimizer.step()
    return loss.detach()


@lru_cache(maxsize=1)
def td3bc_class():
    """SB3's TD3 whose actor loss keeps the demonstrations (TD3+BC, Fujimoto & Gu 2021):
    −α·Q(s, π(s)) / mean|Q| on the replay batch + ‖π(s_d) − a_d‖² on a batch of demonstrations
    (`set_demonstrations`; the buffer also holds the learner's own transitions, which are not
    cloned). α small makes the fine-tuning BC-dominated: TD3 may improve the imitation but cannot
    walk away from it. Without demonstrations it is TD3. A saved model loads as plain TD3."""
    import torch as th
    import torch.nn.functional as F
    from stable_baselines3 import TD3
    from stable_baselines3.common.utils import polyak_update

    class TD3BC(TD3):
        bc_alpha: float = 2.5
        _demos = None

        def set_demonstrations(self, obs, actions, alpha: float, seed: int = 0) -> None:
            self.bc_alpha = float(alpha)
            self._demos = (th.as_tensor(np.asarray(obs, np.float32)),
                           th.as_tensor(np.asarray(self.policy.scale_action(np.asarray(actions, np.float32)), np.float32)))
            self._demo_rng = th.Generator().manual_seed(seed)

        def _excluded_save_params(self) -> list[str]:
            return super()._excluded_save_params() + ["_demos", "_demo_rng"]

        def train(self, gradient_steps: int, batch_size: int = 100) -> None:
            if self._demos is None:
                return super().train(gradient_steps, batch_size)
            self.policy.set_training_mode(True)
            self._update_learning_rate([self.actor.optimizer, self.critic.optimizer])
            X, Y = self._demos
            for _ in range(gradient_steps):
                self._n_updates += 1
                data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)
                _critic_step(self, data)
                if self._n_updates % self.policy_delay == 0:
                    q = self.critic.q1_forward(data.observations, self.actor(data.observations))
                    idx = th.randint(len(X), (batch_size,), generator=self._demo_rng)
                    actor_loss = (-self.bc_alpha * q.mean() / q.abs().mean().detach().clamp_min(1e-6)
                                  + F.mse_loss(self.actor(X[idx]), Y[idx]))
                    self.actor.optimizer.zero_grad()
                    actor_loss.backward()
                    self.actor.optimizer.step()
                    polyak_update(self.critic.parameters(), self.critic_target.parameters(), self.tau)
                    polyak_update(self.actor.parameters(), self.actor_target.parameters(), self.tau)

    return TD3BC
