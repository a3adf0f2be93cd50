"""DVC stage droid-demo: the scripted demonstrations from both start poses."""

from _common import folder, params

from realgap.droid.collect import stage_demo

if __name__ == "__main__":
    stage_demo(params("droid-demo"), folder("data", "droid", "demo"))
