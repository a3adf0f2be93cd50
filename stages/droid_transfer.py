"""DVC stage droid-transfer: every policy in sim and in reality (Tab. 5.2, Fig. 5.6, §5.3.4)."""

from _common import ROOT, folder, params

from realgap.droid.transfer import stage_transfer

if __name__ == "__main__":
    stage_transfer(params("droid"), ROOT / "models/droid_methods", ROOT / "models/droid_policies", folder("reports", "droid"))
