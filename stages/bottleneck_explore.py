"""DVC stage bottleneck-explore: 1200 steps of self-supervised contact exploration per task."""

from _common import folder, params

from realgap.bottleneck.pipeline import stage_explore

if __name__ == "__main__":
    stage_explore(params("bottleneck-explore"), folder("data", "bottleneck", "explore"))
