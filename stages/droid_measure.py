"""DVC stage droid-measure: replay the demonstrations in the hidden realities."""

from _common import ROOT, folder, params

from realgap.droid.collect import stage_measure

if __name__ == "__main__":
    stage_measure(params("droid-measure"), ROOT / "data/droid/demo", folder("data", "droid", "measurements"))
