"""DVC stage sewing-train: DQN per trial (Eq. 3.1, Tab. 3.1), greedy roll-outs."""

from _common import ROOT, folder, params

from realgap.sewing.pipeline import stage_train

if __name__ == "__main__":
    stage_train(params("sewing-train"), ROOT / "data/sewing/space", folder("models", "sewing"),
                folder("reports", "sewing"))
