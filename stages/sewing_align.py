"""DVC stage sewing-align: DTW (DBA reference) per trial and of all training demonstrations (Fig. 3.4)."""

from _common import ROOT, folder, params

from realgap.sewing.pipeline import stage_align

if __name__ == "__main__":
    stage_align(params("sewing-align"), ROOT / "data/sewing/smoothed", folder("data", "sewing", "align"),
                folder("reports", "sewing", "figures"))
