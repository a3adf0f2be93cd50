"""DVC stage droid-evaluate: Tab. 5.1, Fig. 5.4/5.5 and the checks against the hidden truth."""

from _common import ROOT, folder, params

from realgap.droid.evaluation import stage_evaluate

if __name__ == "__main__":
    stage_evaluate(params("droid-evaluate"), ROOT / "data/droid/measurements", ROOT / "models/droid",
                   folder("reports", "droid"))
