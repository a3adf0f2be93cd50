"""DVC stage sewing-evaluate: metrics over the trials (reports/sewing/metrics.json), Fig. 3.6, 3.7."""

from _common import ROOT, folder, params

from realgap.sewing.report import stage_evaluate

if __name__ == "__main__":
    stage_evaluate(params("sewing-evaluate"), ROOT / "data/sewing/smoothed", ROOT / "data/sewing/align",
                   ROOT / "data/sewing/space", ROOT / "models/sewing", folder("reports", "sewing"))
