"""DVC stage sewing-collect: 13 simulated novice demonstrations (one measurements file each)."""

from _common import folder, params

from realgap.sewing.pipeline import stage_collect

if __name__ == "__main__":
    stage_collect(params("sewing-collect"), folder("data", "sewing", "demos"))
