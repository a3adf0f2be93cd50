"""DVC stage droid-train: PPO policies on each method's spec (models/droid_methods) and the generalisation knob positions."""

from _common import ROOT, executing, folder, params

from realgap.droid.training import stage_train

if __name__ == "__main__":
    with executing("droid-train"):
        stage_train(params("droid-train"), ROOT / "models/droid_methods", folder("models", "droid_policies"), folder("reports", "droid"))
