"""DVC stage bottleneck-train: the GP estimator and the MLP baseline per task."""

from _common import ROOT, folder, params

from realgap.bottleneck.pipeline import stage_train

if __name__ == "__main__":
    stage_train(params("bottleneck-train"), ROOT / "data/bottleneck/explore", folder("models", "bottleneck", "estimators"),
                folder("reports", "bottleneck"))
