"""DVC stage droid-identify: CMA-ES identification of Phi* per dataset."""

from _common import ROOT, executing, folder, params

from realgap.droid.identification import stage_identify

if __name__ == "__main__":
    with executing("droid-identify"):
        stage_identify(params("droid-identify"), ROOT / "data/droid/measurements", folder("models", "droid"),
                       folder("reports", "droid"))
