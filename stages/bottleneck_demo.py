"""DVC stage bottleneck-demo: one demonstration per task from its bottleneck (measurements files)."""

from _common import folder, params

from realgap.bottleneck.pipeline import stage_demo

if __name__ == "__main__":
    stage_demo(params("bottleneck-demo"), folder("data", "bottleneck", "demo"))
