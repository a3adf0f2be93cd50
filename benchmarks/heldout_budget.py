"""Does the PPO budget per policy change transfer? Development realities only (issue 12's profile).

    python benchmarks/heldout_budget.py [--realities sample1 sample2] [--steps 100000 200000] [--seeds 6]
           [--demo data/droid/demo] [--tag T]

Per development reality: the held-out stages' own measure and identify (droid.heldout's settings),
then DROID w/ DR trained `--seeds` times at every `--steps` budget (droid.policy's PPO, the held-out
training check, the same training seeds at every budget) and tested `heldout.policy.eval_runs` times
in its simulation and in the reality, with the held-out table's intervals. Refuses evaluation
realities: it informs a setting, so it may only look at development data.
"""

from __future__ import annotations

import argparse
import copy
import tempfile
import time
from pathlib import Path

from _common import ROOT, development_only, droid_params, environment, write_json

from realgap.droid import heldout
from realgap.droid.env import DoorOpenEnv
from realgap.droid.training import env_config
from realgap.spec import ModelSpec


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--realities", nargs="*", default=["sample1", "sample2"])
    ap.add_argument("--steps", type=int, nargs="*", default=[100000, 200000])
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--demo", type=Path, default=ROOT / "data/droid/demo")
    ap.add_argument("--tag", default="")
    a = ap.parse_args()
    p = droid_params()
    development_only(p, a.realities)
    work = Path(tempfile.mkdtemp(prefix="heldout_budget_"))
    out = {"seeds": a.seeds, "steps": a.steps, "realities": {}}
    for r in a.realities:
        t0 = time.perf_counter()
        heldout.stage_measure(p, r, a.demo, work / r / "data")
        ident = heldout.stage_identify(p, r, work / r / "data", work / r / "models", work / r / "reports")
        spec = ModelSpec.load(work / r / "models" / "DROID_DR.yaml")
        real = DoorOpenEnv(heldout.hidden_spec(r), env_config(p))
        row = {"identify_s": time.perf_counter() - t0, "cost_at_mu": ident["cost_at_mu"], "budgets": {}}
        for steps in a.steps:
            q = copy.deepcopy(p)
            q["heldout"]["policy"].update(seeds=a.seeds, total_timesteps=steps)
            t1 = time.perf_counter()
            trained = heldout.stage_train(q, work / r / "models", work / r / f"policies_{steps}", ("DROID_DR",))
            pols = heldout.policy_files(q, work / r / f"policies_{steps}", "DROID_DR")
            cell = {"train_wall_s": time.perf_counter() - t1,
                    "gate": {k: [x["gate_success"] for x in v["gate"]["attempts"]] for k, v in trained.items()},
                    **heldout.transfer_cell(q, pols, spec, real)}
            row["budgets"][str(steps)] = cell
            c = cell["real"]
            print(f"{r} {steps} steps: real {100 * c['rate']:.0f} % Wilson [{100 * c['binomial95'][0]:.0f}, "
                  f"{100 * c['binomial95'][1]:.0f}] seeds [{100 * c['seeds95'][0]:.0f}, {100 * c['seeds95'][1]:.0f}], per seed "
                  f"{[round(10 * x) for x in c['per_seed']]}; sim {100 * cell['sim']['rate']:.0f} %; "
                  f"training {cell['train_wall_s']:.0f} s", flush=True)
        out["realities"][r] = row
        write_json("heldout_budget" + (f"_{a.tag}" if a.tag else ""), {**out, "environment": environment()})


if __name__ == "__main__":
    main()
