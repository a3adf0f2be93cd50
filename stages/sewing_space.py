"""DVC stage sewing-space: voxel constraint space, its A* optimum and the agent's action lattice per trial."""

from _common import ROOT, folder, params

from realgap.sewing.pipeline import stage_space

if __name__ == "__main__":
    stage_space(params("sewing-space"), ROOT / "data/sewing/smoothed", ROOT / "data/sewing/align",
                folder("data", "sewing", "space"))
