"""DQN on the stitch through the realgap.rl harness, and the greedy roll-out that is the result.

Tab. 3.1: γ 0.99, 200 episodes, mini-batch 32, ε = 0.75·(N_ep − e)/N_ep; the network has two
hidden layers of 400 and 200 ReLU units. realgap.rl's off-policy config does not expose DQN's
exploration schedule or target-network interval, so this module registers a DQN entry whose
config adds them (`dqn_sewing`); training itself is `realgap.rl.algorithms.train`. The ε schedule
is SB3's linear one over time steps (0.75 -> 0 over the whole budget), which is the thesis's
per-episode schedule when episodes run to the end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from realgap.rl import algorithms
from realgap.rl.algorithms import Algorithm, OffPolicyConfig, TrainConfig, train
from realgap.sewing import lattice as lat_mod
from realgap.sewing.env import ENV_ID, SewingEnv

ALGORITHM = "dqn_sewing"


@dataclass(frozen=True)
class SewingDQNConfig(OffPolicyConfig):
    exploration_initial_eps: float = 0.75
    exploration_final_eps: float = 0.0
    exploration_fraction: float = 1.0
    target_update_interval: int = 500

    @classmethod
    def from_dict(cls, d) -> "SewingDQNConfig":
        return algorithms._from_dict(cls, d, "sewing dqn")

    def kwargs(self, torch) -> dict:
        kw = super().kwargs(torch)
        kw["policy_kwargs"]["activation_fn"] = torch.nn.ReLU
        return {**kw, "exploration_initial_eps": self.exploration_initial_eps,
                "exploration_final_eps": self.exploration_final_eps,
                "exploration_fraction": self.exploration_fraction,
                "target_update_interval": self.target_update_interval}


algorithms.ALGORITHMS.setdefault(ALGORITHM, Algorithm("DQN", SewingDQNConfig, "discrete"))


def hyper(p: dict, n_steps: int) -> dict:
    """SB3 settings from params `sewing.dqn` for a tube of n_steps moves per episode."""
    d = dict(p)
    episodes = int(d.pop("episodes"))
    d["net_arch"] = tuple(d.get("net_arch", (400, 200)))
    d["total_timesteps"] = episodes * n_steps
    return d


def train_trial(lattice_path: str, weights, dqn: dict, seed: int, env: dict | None = None):
    """Train on one trial's lattice; returns (SB3 model, learning curve)."""
    lat = lat_mod.Lattice.load(lattice_path)
    cfg = TrainConfig(env_id=ENV_ID, spec=None, env={"lattice": str(lattice_path), "weights": list(weights),
                                                      **(env or {})},
                      algorithm=ALGORITHM, hyper=hyper(dqn, lat.n - 1), seed=int(seed))
    return train(cfg, name=f"sewing seed {seed}")


def greedy(model, env: SewingEnv) -> dict:
    """The optimised trajectory: from μ̄₀ always the highest-Q action among those that stay in the
    space and do not collide (the thesis takes the highest-Q action; masking the infeasible ones
    keeps the roll-out from ending early; how often the unmasked choice was infeasible is reported)."""
    import torch

    obs, _ = env.reset(seed=0)
    overridden = 0
    q_net = model.q_net
    done = False
    while not done:
        with torch.no_grad():
            q = q_net(torch.as_tensor(obs[None])).numpy()[0]
        ok = env.lat.allowed(env.t, env.i)
        a = int(np.argmax(q))
        if not ok[a]:
            overridden += 1
            a = int(np.argmax(np.where(ok, q, -np.inf)))
        obs, _, term, trunc, info = env.step(a)
        done = term or trunc
    idx = np.array(env.path)
    return {"index": idx, "pos": env.lat.pos[np.arange(env.lat.n), idx], "length": info["cart_length"],
            "joint_length": info["joint_length"], "masked_steps": overridden, "success": info["success"]}
