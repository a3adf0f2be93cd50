"""DVC stage tactile-expert: MPPI expert (privileged state, cost Eq. 6.2) on the training objects -> transitions, success."""

from _common import ROOT, folder, params

from realgap.tactile.grasp_stage import stage_expert

if __name__ == "__main__":
    stage_expert(params("tactile-expert"), ROOT / "models/tactile/omega.npz", folder("data", "tactile", "expert"),
                 folder("reports", "tactile"))
