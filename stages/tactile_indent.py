"""DVC stage tactile-indent: reality stand-in indentations at the calibrated taxel positions."""

from _common import ROOT, folder, params

from realgap.tactile.pipeline import stage_indent

if __name__ == "__main__":
    stage_indent(params("tactile-indent"), ROOT / "data/tactile/calibration", folder("data", "tactile", "indent"))
