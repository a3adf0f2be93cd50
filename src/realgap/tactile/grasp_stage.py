"""Stage function of `tactile-expert`: MPPI expert episodes on the training objects -> transitions
and the expert's simulated success per object (thesis §6.2.4). Pure function of the
`tactile.expert` (+ `tactile.workers`) params and paths, called by the DVC stage and the flow.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from realgap import tracking
from realgap.io import atomic_path, atomic_write_json
from realgap.rl.mppi import MPPIConfig
from realgap.tactile import grasp as G
from realgap.tactile import grasp_scene as GS
from realgap.tactile import sensor as S

PIPELINE = "tactile"
TRANSITIONS = ("obs", "actions", "next_obs", "costs", "rewards", "dones")


def episode_from_params(p) -> G.Episode:
    keys = G.Episode.__dataclass_fields__
    unknown = set(p) - set(keys)
    if unknown:
        raise ValueError(f"tactile.expert.episode: unknown {sorted(unknown)}; expected some of {', '.join(keys)}")
    return G.Episode(**{k: float(v) for k, v in p.items()})


def planning_from_params(p) -> G.Planning:
    keys = G.Planning.__dataclass_fields__
    unknown = set(p or {}) - set(keys)
    if unknown:
        raise ValueError(f"tactile.expert.planning: unknown {sorted(unknown)}; expected some of {', '.join(keys)}")
    return G.Planning(**{k: (str(v) if k in ("model", "synergy", "belief") else float(v)) for k, v in (p or {}).items()})


def training_objects(names) -> list[GS.Object]:
    """The expert's objects: training objects only (its settings are chosen on them, and the unseen
    test objects stay unseen until the evaluation)."""
    test = {o.name for o in GS.TEST}
    bad = [n for n in names if n in test]
    if bad:
        raise ValueError(f"tactile.expert.objects: {bad} are test objects; expected training objects "
                         f"({', '.join(o.name for o in GS.TRAIN)})")
    return [GS.get_object(n) for n in names]


def pad_dynamics(omega_file: Path | None) -> S.Dynamics:
    """The pads' taxels at Ω*'s means (the calibrated sheet) or nominal without an Ω* file."""
    if omega_file is None:
        return S.NOMINAL
    with np.load(omega_file) as d:
        return G.dynamics_from_omega(d["mean"], [str(x) for x in d["params"]])


def write_transitions(path: Path, rollouts: list[G.Rollout], objects: list[str]) -> None:
    arrays = {k: np.concatenate([getattr(r, k) for r in rollouts]) for k in TRANSITIONS}
    episode = np.concatenate([np.full(len(r.costs), i) for i, r in enumerate(rollouts)])
    seen = np.concatenate([np.tile(r.seen, (len(r.costs), 1)) for r in rollouts])  # the student's vision input
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:  # a file object: savez would append .npz to the temporary name
            np.savez_compressed(f, **arrays, episode=episode, episode_object=np.array(objects), object_seen=seen,
                                state_names=np.array(G.STATE_NAMES), action_names=np.array(G.ACTION_NAMES))


def read_transitions(path: Path) -> dict[str, np.ndarray]:
    with np.load(path) as d:
        missing = [k for k in TRANSITIONS if k not in d.files]
        if missing:
            raise ValueError(f"{path}: missing arrays {missing}; expected {', '.join(TRANSITIONS)} "
                             "(tactile-expert's output)")
        return {k: d[k] for k in d.files}


def stage_expert(p, omega_file: Path | None, out_dir: Path, report_dir: Path) -> dict:
    e = p["expert"]
    ep = episode_from_params(e["episode"])
    cfg = MPPIConfig.from_params({**e["mppi"], "nthread": p["workers"]})
    planning = planning_from_params(e.get("planning"))
    objects = training_objects(list(e["objects"]))
    dyn = pad_dynamics(omega_file)
    clamped = int(np.sum(np.asarray(dyn.tc) < 2 * GS.TIMESTEP))
    n_ep, seed, scale = int(e["episodes"]), int(e["seed"]), float(e["taxel_scale"])
    t0 = time.perf_counter()
    logged = {**{f"mppi.{k}": v for k, v in e["mppi"].items()}, **{f"planning.{k}": v for k, v in planning.__dict__.items()},
              "episodes": n_ep,
              "objects": ",".join(o.name for o in objects)}
    with tracking.stage_run(PIPELINE, "tactile-expert", logged) as run:
        rollouts, names, per_object = [], [], {}
        for i, obj in enumerate(objects):
            outs = [G.expert_episode(obj, ep, cfg, seed * 1000 + 100 * i + k, scale, dyn, planning)
                    for k in range(n_ep)]
            rollouts += outs
            names += [obj.name] * n_ep
            per_object[obj.name] = {"success_rate": float(np.mean([r.success for r in outs])),
                                    "success": [r.success for r in outs],
                                    "max_lift_m": [round(r.max_lift, 4) for r in outs],
                                    "mean_cost": float(np.mean([r.costs.mean() for r in outs])),
                                    "wall_s": round(sum(r.wall for r in outs), 1)}
            run.log_metrics({f"success_{obj.name}": per_object[obj.name]["success_rate"]})
        write_transitions(Path(out_dir) / "transitions.npz", rollouts, names)
        plans = sum(r.plan_calls for r in rollouts)
        wall = time.perf_counter() - t0
        report = {"success_rate": float(np.mean([r.success for r in rollouts])), "objects": per_object,
                  "transitions": int(sum(len(r.costs) for r in rollouts)), "episodes": len(rollouts),
                  "planning_steps": plans, "rollout_calls_per_planning_step": 1,
                  "wall_s": round(wall, 1), "s_per_planning_step": round(wall / max(plans, 1), 3),
                  "taxels_tc_below_2_timesteps": clamped,
                  "settings": {"mppi": dict(e["mppi"]), "episode": dict(e["episode"]), "taxel_scale": scale,
                               "planning": planning.__dict__}}
        atomic_write_json(Path(report_dir) / "expert.json", report)
        run.log_metrics({"success_rate": report["success_rate"], "wall_s": wall, "transitions": report["transitions"]})
    return report
