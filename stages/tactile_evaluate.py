"""DVC stage tactile-evaluate: the students' sim and "real" grasp success on the unseen objects (Tab. 6.1,
Fig. 6.6/6.7), taxel NRMSE before/after calibration on a held-out indenter set (Fig. 6.3); metrics.json."""

from _common import ROOT, folder, params

from realgap.tactile.student_stage import stage_evaluate

if __name__ == "__main__":
    stage_evaluate(params("tactile-evaluate"), ROOT / "data/tactile/probe", ROOT / "data/tactile/calibration",
                   ROOT / "data/tactile/indent", ROOT / "models/tactile/omega.npz", ROOT / "reports/tactile/latent.json",
                   ROOT / "models/tactile_student", ROOT / "models/tactile_encoders/encoders.pt",
                   folder("reports", "tactile"))
