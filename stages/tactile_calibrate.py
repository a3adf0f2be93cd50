"""DVC stage tactile-calibrate: kinematic calibration, measured rows averaged, the others interpolated."""

from _common import ROOT, folder

from realgap.tactile.pipeline import stage_calibrate

if __name__ == "__main__":
    stage_calibrate(ROOT / "data/tactile/probe/probes.csv",
                    folder("data", "tactile", "calibration"))
