"""DVC stage bottleneck-execute: every method on trials x repetitions per task, and the reality run.

Without flags, the stage as dvc.yaml runs it. `--seed N --out DIR` runs the same episodes' design
on another evaluation seed (objects, starts, wiggles; the estimators stay those of params.yaml's
seed) into DIR, for a check apart from the default test seed; `bottleneck_evaluate.py --data DIR
--out DIR2` then scores it.
"""

import argparse
from pathlib import Path

from _common import ROOT, elsewhere, folder, params

from realgap.bottleneck.pipeline import stage_execute

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, help="evaluation seed instead of bottleneck.seed (with --out)")
    ap.add_argument("--out", type=Path, help="output folder (default data/bottleneck/execute)")
    a = ap.parse_args()
    out = elsewhere(ap, a, "seed")
    p = params("bottleneck-execute")
    if a.seed is not None:
        p = {**p, "seed": a.seed}
    stage_execute(p, ROOT / "data/bottleneck/demo", ROOT / "models/bottleneck/estimators",
                  ROOT / "models/bottleneck/ppo", out or folder("data", "bottleneck", "execute"),
                  explore_dir=ROOT / "data/bottleneck/explore")
