"""DVC stage tactile-identify: per-taxel dynamics Omega* by batched CMA-ES (cost Eq. 6.1)."""

from _common import ROOT, folder, params

from realgap.tactile.pipeline import stage_identify

if __name__ == "__main__":
    stage_identify(params("tactile-identify"), ROOT / "data/tactile/calibration", ROOT / "data/tactile/indent",
                   folder("models", "tactile"))
