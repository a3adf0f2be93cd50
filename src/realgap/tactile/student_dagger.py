"""DAgger for the tactile student (Ross, Gordon & Bagnell 2011): the MPPI expert relabels the states
the student visits.

Behaviour cloning fits the expert's actions on the expert's own states, but a student that drifts
from them meets states no demonstration covers. After the BC phase, each round rolls the student out
in its own training environment (its skin, its randomisation) on the training objects and, at every
visited state, asks the expert what it would do there: ONE MPPI planning step from that state on the
expert's rigid-pad planning model (the full scene's state mapped by joint name, as the expert plans;
one batched `mujoco.rollout` call over the samples). The planner runs alongside the episode, so its
plan, shifted each step, warm-starts the next visited state's step, as in the expert's own episodes;
the first step starts from the open hand's controls, as the expert does. With probability β the
expert's action is executed instead of the student's (β decays over the rounds: β_i = β·decay^i).
The labelled states join the demonstrations (aggregation), the executed transitions join the replay
buffer (they are the environment's own), and BC is re-fitted on the aggregate.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from realgap.params import config_from_dict
from realgap.rl import seeding
from realgap.rl.mppi import MPPI, MPPIConfig
from realgap.tactile import grasp as G
from realgap.tactile import grasp_scene as GS
from realgap.tactile import sensor as S
from realgap.tactile import student_env as SE

FIELDS = ("obs", "actions", "rewards", "next_obs", "dones")


@dataclass(frozen=True)
class DaggerConfig:
    rounds: int = 0  # 0: BC only (no relabelling)
    episodes: int = 4  # student episodes per round, the training objects in turn
    beta: float = 0.5  # round 0's probability that a step executes the expert's action
    beta_decay: float = 0.5  # β of round i: beta · beta_decay^i
    refit_epochs: int = 30  # BC epochs on the aggregate after each round (from the current actor)
    seed: int = 20000  # episode seeds seed + 1000 · round + k: apart from the expert's, development's, evaluation's

    def __post_init__(self):
        if self.rounds < 0 or self.episodes < 1 or self.refit_epochs < 0:
            raise ValueError(f"tactile.student.dagger: expected rounds >= 0, episodes >= 1, refit_epochs >= 0, got {self}")
        if not (0 <= self.beta <= 1 and 0 <= self.beta_decay <= 1):
            raise ValueError(f"tactile.student.dagger: beta and beta_decay must lie in [0, 1], got {self}")

    @classmethod
    def from_dict(cls, d) -> "DaggerConfig":
        return config_from_dict(cls, d or {}, "tactile.student.dagger", rounds=int, episodes=int, beta=float,
                                beta_decay=float, refit_epochs=int, seed=int)

    def beta_of(self, i: int) -> float:
        return self.beta * self.beta_decay ** i


@dataclass
class Expert:
    """The MPPI expert as tactile-expert runs it: its sampling settings, planning model and pads."""

    mppi: MPPIConfig
    planning: G.Planning
    dyn: S.Dynamics = S.NOMINAL
    taxel_scale: float = 0.05

    def __post_init__(self):
        self._models: dict = {}

    def planner(self, env, seed: int):
        """An MPPI planner for the episode `env` has just reset, Eq. 6.2 about this episode's start,
        and `to_plan(data)`: the env's full scene as the planner sees it (the planning model, the
        expert's belief of the object's place)."""
        name = env.object_name
        if self.planning.model == "rigid":
            if name not in self._models:
                self._models[name] = GS.planning_model(GS.get_object(name), self.dyn, self.planning.timestep)
            pm = self._models[name]
        else:
            pm = env.model
        belief = G.Belief(self.planning.belief, env.setup_, pm, self.taxel_scale)
        cfg = replace(self.mppi, substeps=int(round(env.ep.control / pm.opt.timestep)), seed=seed)
        mppi = MPPI(pm, belief.cost, cfg, nominal=env.data.ctrl.copy(), basis=G.synergy_basis(self.planning.synergy))
        return mppi, lambda d: belief.plan_state(mppi, d)


def expert_label(env, mppi: MPPI, to_plan) -> np.ndarray:
    """The expert's action at `env`'s current state (one planning step of `mppi`), in the env's action
    frame, with the ungrasp bit the expert never sets."""
    return SE.to_frame(np.r_[mppi.step(to_plan(env.data)), 0.0], env.setup_.object_seen, env.cfg.action_frame,
                       G.observe(env.model, env.data, env.layout), env.setup_.hand0[2])


def relabelled_episode(env, act, expert: Expert, obj: str, seed: int, beta: float) -> dict:
    """One episode of the student (`act(obs) -> action`) in `env`, every visited state labelled by
    the expert, the expert's action executed with probability `beta`. -> arrays: obs, actions (the
    expert's labels, ungrasp bit 0), executed, rewards, next_obs, dones, by_expert (the executed
    action was the expert's); success, max_lift."""
    obs, _ = env.reset(seed=seed, options={"object": obj})
    coin = np.random.default_rng([seed, 2])
    rec = {k: [] for k in ("obs", "actions", "executed", "rewards", "next_obs", "dones", "by_expert")}
    mppi, to_plan = expert.planner(env, seed)
    done, info = False, {}
    with mppi:
        while not done:
            label = expert_label(env, mppi, to_plan)
            use = coin.random() < beta
            run = label if use else np.asarray(act(obs), float)
            nxt, r, term, trunc, info = env.step(run)
            done = term or trunc
            for k, v in zip(rec, (obs, label, run, r, nxt, done, use)):
                rec[k].append(v)
            obs = nxt
    out = {k: np.asarray(v, bool if k in ("dones", "by_expert") else np.float32) for k, v in rec.items()}
    return {**out, "success": bool(info.get("success", False)), "max_lift": float(info.get("max_lift", 0.0))}


def run(model, env, demos: dict, objects, expert: Expert, dc: DaggerConfig, seed: int = 0) -> tuple[dict, list[dict]]:
    """DAgger rounds on `model` (an SB3 TD3 with a seeded buffer, already imitating `demos`):
    roll out, relabel, aggregate, add the executed transitions to the buffer, re-fit BC.
    -> (the aggregated demonstrations, one report per round)."""
    agg = {k: np.asarray(demos[k]) for k in FIELDS}
    act = lambda o: model.predict(o, deterministic=True)[0]  # noqa: E731
    rounds = []
    for i in range(dc.rounds):
        t0, beta = time.perf_counter(), dc.beta_of(i)
        eps = [relabelled_episode(env, act, expert, objects[k % len(objects)], dc.seed + 1000 * i + k, beta)
               for k in range(dc.episodes)]
        new = {k: np.concatenate([e[k] for e in eps]) for k in (*FIELDS, "executed", "by_expert")}
        rows = seeding.seed_buffer(model, new["obs"], new["executed"], new["rewards"], new["next_obs"], new["dones"],
                                   timeouts=new["dones"])
        agg = {k: np.concatenate([agg[k], new[k]]) for k in FIELDS}
        t1 = time.perf_counter()
        loss = seeding.imitate(model, agg["obs"], agg["actions"], dc.refit_epochs, seed=seed + i + 1)
        own = ~new["by_expert"]  # the student's own actions beside the expert's labels, on [-1, 1]
        gap = np.abs(model.policy.scale_action(new["executed"][own]) - model.policy.scale_action(new["actions"][own]))
        rounds.append({"round": i, "beta": beta, "episodes": len(eps), "labelled": int(len(new["obs"])),
                       "aggregate": int(len(agg["obs"])), "buffer_rows": rows,
                       # rollouts on training seeds with the mixed policy: what the round visited, not a test
                       "rollout_success": int(sum(e["success"] for e in eps)),
                       "rollout_max_lift_m": [round(e["max_lift"], 4) for e in eps],
                       "expert_steps": int(new["by_expert"].sum()),
                       "student_vs_label_mean_abs": round(float(gap.mean()), 4) if own.any() else None,
                       "refit_loss": [round(loss[0], 5), round(loss[-1], 5)] if loss else [],
                       "rollout_s": round(t1 - t0, 1), "refit_s": round(time.perf_counter() - t1, 1)})
    return agg, rounds
