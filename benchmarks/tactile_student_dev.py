"""Development runs of the tactile student on the training objects only (seeds 50000+, or the
expert's own start states with --own): behaviour cloning or TD3+BC on an expert transitions file,
optionally with DAgger rounds after the imitation (--dagger, the expert of params.yaml's
tactile.expert relabelling the student's states), then deterministic episodes in the method's
environment. The evidence tables of README "The TD3 student and Tab. 6.1" come from these runs.
Never point it at a test object.

  .venv/bin/python benchmarks/tactile_student_dev.py --data data/tactile/expert/transitions.npz --root . \
      --duration 3.0 --runs 4 [--alpha 2.5 --steps 200 --critic 200] [--vision 0] [--own] [--real] [--save f.zip | --load f.zip [g.zip ...]]
      [--dagger 2 --dagger-episodes 4 --beta 0.5 --beta-decay 0.5 --refit 30] [--handover 40] [--seed 1] [--smooth 9]
      [--frame relative] [--json benchmarks/results/x.json]
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np
import yaml

from realgap.rl.ensemble import Ensemble
from realgap.tactile import student as ST
from realgap.tactile import student_dagger as DG
from realgap.tactile import student_stage as SS
from realgap.tactile.grasp_stage import read_transitions
from realgap.tactile.student_env import GraspEnv

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--data", required=True, help="tactile-expert's transitions.npz")
ap.add_argument("--root", default=".", help="where models/tactile_student/skins.npz and models/tactile_encoders are")
ap.add_argument("--method", default="B3")
ap.add_argument("--epochs", type=int, default=100)
ap.add_argument("--critic", type=int, default=0)
ap.add_argument("--steps", type=int, default=1, help="TD3 steps after imitation")
ap.add_argument("--alpha", type=float, default=None, help="TD3+BC alpha (default: plain TD3)")
ap.add_argument("--duration", type=float, default=2.0)
ap.add_argument("--vision", type=float, default=0.02)
ap.add_argument("--runs", type=int, default=3)
ap.add_argument("--own", action="store_true", help="the expert's own start states (its seeds 100 i + k)")
ap.add_argument("--real", action="store_true", help="on the stand-in's skin (else the method's training skin)")
ap.add_argument("--filter", help="expert.json: keep its successful episodes only")
ap.add_argument("--save")
ap.add_argument("--load", nargs="+", help="saved students: with several, their actions averaged (an ensemble)")
ap.add_argument("--dagger", type=int, default=0, help="DAgger rounds after the imitation")
ap.add_argument("--dagger-episodes", type=int, default=4)
ap.add_argument("--beta", type=float, default=0.5)
ap.add_argument("--beta-decay", type=float, default=0.5)
ap.add_argument("--refit", type=int, default=30, help="BC epochs on the aggregate after each round")
ap.add_argument("--history", type=int, default=3, help="observation frames")
ap.add_argument("--frame", default="world", help="the action's frame: one of student_env.FRAMES")
ap.add_argument("--smooth", type=int, default=1, help="the expert's targets averaged over this many control steps")
ap.add_argument("--seed", type=int, default=0, help="the student's training seed (its networks, imitation batches)")
ap.add_argument("--handover", type=int, default=None,
                help="K > 0: the expert acts for the first K steps, then the student; K < 0: the student first, then the expert")
ap.add_argument("--json", help="write the settings and results here")
a = ap.parse_args()
t_start = time.perf_counter()

tr = read_transitions(Path(a.data))
objs = list(dict.fromkeys(tr["episode_object"]))  # the expert's order (its seeds 100 i + k)
if a.filter:
    rep = json.loads(Path(a.filter).read_text())["objects"]
    keep = np.isin(tr["episode"], np.flatnonzero([s for o in objs for s in rep[o]["success"]]))
    tr = {k: (v[keep] if getattr(v, "shape", ())[:1] == keep.shape else v) for k, v in tr.items()}
root = Path(a.root)
skins, enc = str(root / "models/tactile_student/skins.npz"), str(root / "models/tactile_encoders/encoders.pt")
ep = {"duration": 2.0, "control": 0.04, "vision_error": 0.02, "workspace": 0.03, "open": -0.35, "lift": 0.05, "hold": 1.0}
base = {"episode": ep, "history": a.history, "noise": {"hand": 1e-3, "fingers": 5e-3}, "taxel_scale": 0.05, "action_frame": a.frame}
cfg = ST.env_config(a.method, {**base, "episode": {**ep, "duration": a.duration}, "objects": objs}, skins, enc)
rep = {}
if a.load:
    model = Ensemble([ST.load(f) for f in a.load])  # one saved student: its own actions
else:
    demos = ST.expert_observations(tr, cfg, 0, a.smooth)
    hyper = {"total_timesteps": a.steps, "learning_starts": 0, "batch_size": 128, "buffer_size": 50000,
             "learning_rate": 3e-4, "gamma": 0.98, "action_noise": 0.1, "net_arch": [256, 256]}
    t = time.perf_counter()
    dc = DG.DaggerConfig(a.dagger, a.dagger_episodes, a.beta, a.beta_decay, a.refit)
    expert = None
    if a.dagger:
        expert = SS.dagger_expert(yaml.safe_load((root / "params.yaml").read_text())["tactile"],
                                  root / "models/tactile/omega.npz")
    model, curve, rep = ST.train(a.method, cfg, demos, ST.StudentConfig(hyper, a.epochs, a.critic, a.seed, a.alpha),
                                 dc, expert)
    rep["train_s"] = round(time.perf_counter() - t, 1)
    print(f"train {rep['train_s']:.0f} s, BC loss {rep['imitation_loss'][-1]:.4f}, {len(demos['obs'])} demos",
          curve[-1:] if curve else "")
    for r in rep["dagger"]:
        print("dagger round", r)
    if a.save:
        ST.save(model, a.save)
env = GraspEnv(None, ST.env_config(a.method, {**base, "episode": {**ep, "duration": a.duration, "vision_error": a.vision},
                                             "objects": objs}, skins, enc, reality=a.real))
handover = None
if a.handover is not None:  # the expert of params.yaml (this repository's), on its MPPI seeds = the episode's
    handover = SS.dagger_expert(yaml.safe_load(Path("params.yaml").read_text())["tactile"], root / "models/tactile/omega.npz")


def student_action(o):
    return model.predict(o, deterministic=True)[0]


def run_episode(seed: int, obj: str):
    obs, _ = env.reset(seed=seed, options={"object": obj})
    done, t, info = False, 0, {}
    if handover is None:
        act = student_action
    else:
        mppi, to_plan = handover.planner(env, seed)

        def act(o):
            expert_turn = t < a.handover if a.handover >= 0 else t >= -a.handover
            # the planner runs along while the student acts first, so it takes over warm-started
            label = DG.expert_label(env, mppi, to_plan) if (expert_turn or a.handover < 0) else None
            return label if expert_turn else student_action(o)
    while not done:
        obs, r, term, trunc, info = env.step(act(obs))
        done, t = term or trunc, t + 1
    if handover is not None:
        mppi.close()
    return bool(info["success"]), round(float(info["max_lift"]), 3)


res, t_eval = {}, time.perf_counter()
for i, obj in enumerate(objs):
    res[obj] = [run_episode(100 * i + k if a.own else 50000 + k, obj) for k in range(a.runs)]
n, total = sum(s for v in res.values() for s, _ in v), sum(map(len, res.values()))
print(f"{vars(a)}\ndevelopment success {n}/{total}", res)
if a.json:
    lo, hi = SS.clopper_pearson(n, total)
    out = {"settings": vars(a), "development_success": [n, total], "ci95": [round(lo, 3), round(hi, 3)], "runs": res,
           "dagger": rep.get("dagger", []), "imitation_loss_last": (rep.get("imitation_loss") or [None])[-1],
           "train_s": rep.get("train_s"), "eval_s": round(time.perf_counter() - t_eval, 1),
           "wall_s": round(time.perf_counter() - t_start, 1)}
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps(out, indent=1))
