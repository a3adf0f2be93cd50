"""The MPPI expert (privileged state, params.yaml's tactile.expert) on objects of your choice: what a
student that imitated it perfectly could lift. On the unseen test objects this is a ceiling for
Tab. 6.1's "real" success, measured once for the README; nothing is chosen on it. Seeds from 300000,
apart from the expert's (0+), DAgger's (20000+), development (50000+) and evaluation (100000+) ones.

  .venv/bin/python benchmarks/tactile_expert_ceiling.py --omega models/tactile/omega.npz \
      --objects box_flat box_tall --episodes 8 [--duration 3.0] [--noise 0] [--json benchmarks/results/x.json]
"""

import argparse
import json
import time
from dataclasses import replace
from pathlib import Path

import yaml

from realgap.tactile import grasp as G
from realgap.tactile import grasp_scene as GS
from realgap.tactile.grasp_stage import episode_from_params
from realgap.tactile.student_stage import dagger_expert

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--omega", required=True, help="tactile-identify's omega.npz (the expert's pad dynamics)")
ap.add_argument("--objects", nargs="+", default=[o.name for o in GS.TEST])
ap.add_argument("--episodes", type=int, default=8, help="per object")
ap.add_argument("--duration", type=float, default=None, help="s (default: the expert's episode)")
ap.add_argument("--noise", type=float, default=0.0, help="execution noise (the stage records with its DART noise)")
ap.add_argument("--seed", type=int, default=300000)
ap.add_argument("--json")
a = ap.parse_args()

p = yaml.safe_load(open("params.yaml"))["tactile"]
x = dagger_expert(p, Path(a.omega))  # the expert as tactile-expert builds it: MPPI, planning model, pads
planning = replace(x.planning, execution_noise=a.noise)
ep_p = {**p["expert"]["episode"], **({} if a.duration is None else {"duration": a.duration})}
ep = episode_from_params(ep_p)
t0 = time.perf_counter()
per = {}
for i, name in enumerate(a.objects):
    outs = [G.expert_episode(GS.get_object(name), ep, x.mppi, a.seed + 100 * i + k, x.taxel_scale, x.dyn, planning)
            for k in range(a.episodes)]
    per[name] = {"success": [bool(r.success) for r in outs], "max_lift_m": [round(float(r.max_lift), 4) for r in outs]}
    print(name, f"{sum(per[name]['success'])}/{a.episodes}", per[name]["max_lift_m"], flush=True)
n = sum(sum(v["success"]) for v in per.values())
total = len(a.objects) * a.episodes
print(f"expert success {n}/{total} ({n / total:.0%}) in {time.perf_counter() - t0:.0f} s")
if a.json:
    Path(a.json).write_text(json.dumps({"settings": vars(a), "episode": ep_p, "success": [n, total], "objects": per},
                                       indent=1))
