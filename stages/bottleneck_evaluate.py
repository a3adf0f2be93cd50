"""DVC stage bottleneck-evaluate: Tab. 4.1, metrics.json, Fig. 4.3, 4.4 and the calibration plot."""

from _common import ROOT, folder, params

from realgap.bottleneck.report import stage_evaluate

if __name__ == "__main__":
    stage_evaluate(params("bottleneck-evaluate"), ROOT / "data/bottleneck/execute", folder("reports", "bottleneck"))
