"""DVC stage bottleneck-execute: every method on trials x repetitions per task, and the reality run."""

from _common import ROOT, folder, params

from realgap.bottleneck.pipeline import stage_execute

if __name__ == "__main__":
    stage_execute(params("bottleneck-execute"), ROOT / "data/bottleneck/demo", ROOT / "models/bottleneck/estimators",
                  ROOT / "models/bottleneck/ppo", folder("data", "bottleneck", "execute"))
