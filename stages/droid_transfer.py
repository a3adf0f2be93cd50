"""DVC stage droid-transfer: every policy in sim and in reality (Tab. 5.2, Fig. 5.6, §5.3.4),
and the learning-curve figure of droid-train's curves (drawn here, so a plot change retrains nothing)."""

from _common import ROOT, folder, params

from realgap.droid.transfer import stage_transfer

if __name__ == "__main__":
    reports = folder("reports", "droid")
    stage_transfer(params("droid-transfer"), ROOT / "models/droid_methods", ROOT / "models/droid_policies", reports)
