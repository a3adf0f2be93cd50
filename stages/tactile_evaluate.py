"""DVC stage tactile-evaluate: taxel NRMSE before/after calibration, on a held-out indenter set; Fig. 6.3."""

from _common import ROOT, folder, params

from realgap.tactile.pipeline import stage_evaluate

if __name__ == "__main__":
    stage_evaluate(params("tactile-evaluate"), ROOT / "data/tactile/probe", ROOT / "data/tactile/calibration",
                   ROOT / "data/tactile/indent", ROOT / "models/tactile/omega.npz", folder("reports", "tactile"),
                   ROOT / "reports/tactile/latent.json")
