"""DVC stage tactile-probe: reality stand-in touches of the measured taxel rows (kinematic calibration input)."""

from _common import folder, params

from realgap.tactile.pipeline import stage_probe

if __name__ == "__main__":
    stage_probe(params("tactile-probe"), folder("data", "tactile", "probe"))
