"""DQN on the stitch through the realgap.rl harness, and the greedy roll-out that is the result.

Tab. 3.1: γ 0.99, 200 episodes, mini-batch 32, ε = 0.75·(N_ep − e)/N_ep; the network has two
hidden layers of 400 and 200 ReLU units (SB3's DQN default activation). Training is
`realgap.rl.algorithms.train` with its "dqn" entry, whose config carries the exploration schedule and
the target-network interval. The ε schedule is SB3's linear one over time steps (0.75 -> 0 over the
whole budget), which is the thesis's per-episode schedule when episodes run to the end.
"""

from __future__ import annotations

import numpy as np

from realgap.rl.algorithms import TrainConfig, train
from realgap.sewing import lattice as lat_mod
from realgap.sewing.env import ENV_ID, SewingEnv

ALGORITHM = "dqn"


def hyper(p: dict, n_steps: int) -> dict:
    """SB3 settings from params `sewing.dqn` for a tube of n_steps moves per episode."""
    d = dict(p)
    episodes = int(d.pop("episodes"))
    d.pop("mean_episodes", None)  # the replay buffer's seeding, not an SB3 setting
    d["net_arch"] = tuple(d.get("net_arch", (400, 200)))
    d["total_timesteps"] = episodes * n_steps
    return d


def seed_with_mean(model, env_config: dict, copies: int) -> int:
    """Put `copies` episodes that follow μ̄ (action 125 at every step) into the model's replay buffer,
    one per environment slot: the demonstrations' mean is where the constraint space comes from, so
    it is a legitimate first episode (a demonstration, not the optimum), and it shows the learner
    from the start what reaching μ̄_N is worth. Returns the number of transitions added."""
    env = SewingEnv(None, env_config)
    obs, _ = env.reset(seed=0)
    n_envs, added, done = model.n_envs, 0, False
    while not done:
        nxt, r, term, trunc, info = env.step(lat_mod.N_ACTIONS - 1)
        for _ in range(copies):
            model.replay_buffer.add(np.repeat(obs[None], n_envs, 0), np.repeat(nxt[None], n_envs, 0),
                                    np.full((n_envs, 1), lat_mod.N_ACTIONS - 1), np.full(n_envs, r, np.float32),
                                    np.full(n_envs, term, np.float32), [dict(info) for _ in range(n_envs)])
            added += n_envs
        obs, done = nxt, term or trunc
    return added


def train_trial(lattice_path: str, weights, dqn: dict, seed: int, env: dict | None = None):
    """Train on one trial's lattice; returns (SB3 model, learning curve). `dqn["mean_episodes"]` > 0
    seeds the replay buffer with that many μ̄ episodes per environment (`seed_with_mean`)."""
    lat = lat_mod.Lattice.load(lattice_path)
    env_cfg = {"lattice": str(lattice_path), "weights": list(weights), **(env or {})}
    cfg = TrainConfig(env_id=ENV_ID, spec=None, env=env_cfg, algorithm=ALGORITHM, hyper=hyper(dqn, lat.n - 1),
                      seed=int(seed))
    copies = int(dqn.get("mean_episodes", 0))
    return train(cfg, name=f"sewing seed {seed}",
                 replay_seed=(lambda m: seed_with_mean(m, env_cfg, copies)) if copies > 0 else None)


def greedy(model, env: SewingEnv) -> dict:
    """The optimised trajectory: from μ̄₀ always the highest-Q action among those that stay in the
    space, do not collide and do not lead into a dead end (`Lattice.alive`) (the thesis takes the
    highest-Q action; masking the infeasible ones keeps the roll-out from ending early; how often
    the unmasked choice was infeasible is reported)."""
    import torch

    obs, _ = env.reset(seed=0)
    overridden, ret = 0, 0.0
    q_net = model.q_net
    alive = env.lat.alive()
    done = False
    while not done:
        with torch.no_grad():
            q = q_net(torch.as_tensor(obs[None])).numpy()[0]
        ok = env.lat.allowed(env.t, env.i) & alive[env.t + 1]
        a = int(np.argmax(q))
        if not ok[a]:
            overridden += 1
            a = int(np.argmax(np.where(ok, q, -np.inf)))
        obs, r, term, trunc, info = env.step(a)
        ret += r / env.config.reward_scale
        done = term or trunc
    idx = np.array(env.path)
    return {"index": idx, "pos": env.lat.pos[np.arange(len(idx)), idx], "length": info["cart_length"],
            "joint_length": info["joint_length"], "masked_steps": overridden, "success": info["success"], "return": ret}
