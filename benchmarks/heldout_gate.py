"""Which training check in simulation predicts transfer? Development realities only (issue 12).

    python benchmarks/heldout_gate.py [--realities sample3 sample9 sample10] [--seeds 6] [--runs 30]
           [--box 2.0] [--reuse DIR] [--demo data/droid/demo] [--tag T]

Per development reality: the held-out stages' own measure and identify, DROID w/ DR trained `--seeds`
times with no check (droid.heldout's PPO budget), then every policy scored three ways:
- `--runs` episodes in its own training distribution (the check of sessions 14-26);
- `--runs` episodes drawn uniformly over that distribution's mean +- `--box` std (`Gate.box`);
- its share of `heldout.policy.eval_runs` runs in the reality, exactly as the held-out table runs them.
Both checks use the Gate's episode seeds (3000 + the training seed). `--reuse DIR` scores the policies
of a `heldout_budget.py` work directory instead of training (they were kept by the check then in
params.yaml). Refuses evaluation realities: it informs a setting.
"""

from __future__ import annotations

import argparse
import copy
import json
import tempfile
from pathlib import Path

import numpy as np
from _common import ROOT, development_only, droid_params, environment, write_json

from realgap.droid import heldout
from realgap.droid.env import DoorOpenEnv, make_env
from realgap.droid.policy import Gate, evaluate
from realgap.droid.training import env_config
from realgap.spec import ModelSpec


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--realities", nargs="*", default=["sample3", "sample9", "sample10"])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--box", type=float, default=2.0)
    ap.add_argument("--reuse", type=Path, help="a heldout_budget.py work directory (policies_100000/)")
    ap.add_argument("--demo", type=Path, default=ROOT / "data/droid/demo")
    ap.add_argument("--tag", default="")
    a = ap.parse_args()
    p = droid_params()
    development_only(p, a.realities)
    q = copy.deepcopy(p)
    q["heldout"]["policy"].update(seeds=a.seeds, gate={})
    work = a.reuse or Path(tempfile.mkdtemp(prefix="heldout_gate_"))
    seed0 = Gate().seed
    out = {"seeds": a.seeds, "runs": a.runs, "box": a.box, "reuse": str(a.reuse or ""), "realities": {}}
    for r in a.realities:
        d = work / r
        if a.reuse is None:
            heldout.stage_measure(p, r, a.demo, d / "data")
            heldout.stage_identify(p, r, d / "data", d / "models", d / "reports")
            heldout.stage_train(q, d / "models", d / "policies_100000", ("DROID_DR",))
        pols = heldout.policy_files(q, d / "policies_100000", "DROID_DR")
        spec = ModelSpec.load(d / "models" / "DROID_DR.yaml")
        real = DoorOpenEnv(heldout.hidden_spec(r), env_config(p))
        n = int(p["heldout"]["policy"]["eval_runs"])
        transfer = evaluate(pols, real, n, seed=int(p["seed"]) + 2000).success  # run k: policy k mod seeds
        own, box = make_env(spec, env_config(p)), make_env(spec, env_config(p), box=a.box)
        rows = []
        for k, pol in enumerate(pols):
            s = json.loads(Path(str(pol) + ".curve.json").read_text())["seed"]
            rows.append({"seed": s, "own": float(evaluate(pol, own, a.runs, seed=seed0 + s).success.mean()),
                         "box": float(evaluate(pol, box, a.runs, seed=seed0 + s).success.mean()),
                         "real": float(transfer[k::len(pols)].mean())})
            print(f"{r} policy seed {s}: own distribution {rows[-1]['own']:.2f}, box {rows[-1]['box']:.2f}, "
                  f"reality {rows[-1]['real']:.2f}", flush=True)
        out["realities"][r] = rows
        write_json("heldout_gate" + (f"_{a.tag}" if a.tag else ""), {**out, "environment": environment()})
    every = [x for rows in out["realities"].values() for x in rows]
    bad = [x for x in every if x["real"] < 0.8]
    for key in ("own", "box"):
        print(f"{key}: failing transfers score {sorted(x[key] for x in bad)}, the others at least "
              f"{min((x[key] for x in every if x['real'] >= 0.8), default=float('nan')):.2f}")


if __name__ == "__main__":
    main()
