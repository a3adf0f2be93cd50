"""DVC stage tactile-train: TD3 students of B1-B5 and the proposed method, buffers seeded with the expert's transitions."""

from _common import ROOT, folder, params

from realgap.tactile.student_stage import stage_train

if __name__ == "__main__":
    stage_train(params("tactile-train"), ROOT / "data/tactile/calibration", ROOT / "data/tactile/indent",
                ROOT / "models/tactile/omega.npz", ROOT / "models/tactile_encoders/encoders.pt",
                ROOT / "data/tactile/expert/transitions.npz", folder("models", "tactile_student"),
                folder("reports", "tactile"))
