"""DVC stage bottleneck-evaluate: Tab. 4.1, metrics.json, Fig. 4.3, 4.4 and the calibration plot.

Without flags, the stage as dvc.yaml runs it; `--data DIR --out DIR2` scores another execute
folder (bottleneck_execute.py --seed N --out DIR) into DIR2.
"""

import argparse
from pathlib import Path

from _common import ROOT, elsewhere, folder, params

from realgap.bottleneck.report import stage_evaluate

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, help="execute folder (default data/bottleneck/execute)")
    ap.add_argument("--out", type=Path, help="reports folder (default reports/bottleneck)")
    a = ap.parse_args()
    out = elsewhere(ap, a, "data")
    stage_evaluate(params("bottleneck-evaluate"), a.data or ROOT / "data/bottleneck/execute",
                   out or folder("reports", "bottleneck"))
