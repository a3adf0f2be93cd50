"""DVC stage sewing-smooth: moving average, mandrel frame, lengths, the held-out split."""

from _common import ROOT, folder, params

from realgap.sewing.pipeline import stage_smooth

if __name__ == "__main__":
    stage_smooth(params("sewing-smooth"), ROOT / "data/sewing/demos", folder("data", "sewing", "smoothed"))
