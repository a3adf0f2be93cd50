"""Shared set-up of the benchmarks: the Tab. 5.1 spec, the demonstration, the measurements."""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import mujoco
import numpy as np

from realgap.gap.reality import Reality
from realgap.gap.spec import ModelSpec
from realgap.sim.demo import DemoConfig, make_demo

ROOT = Path(__file__).resolve().parent.parent
RESULTS = Path(__file__).resolve().parent / "results"

# Thesis Tab. 5.1, Phi_init: used only when the project's params.yaml does not exist (yet).
TAB_5_1 = {
    "task": "door",
    "effects": {
        "door_mass": {"mass": {"mean": 1.144, "std": 0.5}},
        "knob_mass": {"mass": {"mean": 0.199, "std": 0.1}},
        "hinge_friction": {"frictionloss": {"mean": 0.05, "std": 0.025}},
        "hinge_spring": {"stiffness": {"mean": 0.01, "std": 0.005}, "rest_angle": {"value": 0.0}},
        "hinge_damping": {"damping": {"mean": 2.0, "std": 1.0}},
        "joint_damping": {"damping": {"mean": [100, 100, 100, 100, 100, 10, 0.4],
                                      "std": [2, 2, 2, 2, 2, 1, 0.2]}},
        "finger_friction": {"sliding": {"mean": [0.5, 0.5], "std": [0.25, 0.25]},
                            "torsional": {"mean": [0.5, 0.5], "std": [0.25, 0.25]}},
    },
}


def load_spec() -> tuple[ModelSpec, str]:
    """The droid.model spec of params.yaml if present, else Tab. 5.1 built in code."""
    path = ROOT / "params.yaml"
    if path.exists():
        return ModelSpec.load(path, key="droid.model"), f"{path}:droid.model"
    return ModelSpec.from_dict(TAB_5_1, source="Tab. 5.1 (in code)"), "Tab. 5.1 (built in code; no params.yaml)"


def make_data(n_trials: int = 10, nthread: int = 2):
    """The default demonstration and its measurements in the hidden reality."""
    command = make_demo(DemoConfig())
    reality = Reality()
    return command, reality.measure(command, n_trials=n_trials, nthread=nthread), reality


def best_of(fn, repeats: int):
    """(best wall time, last result) over `repeats` calls: the least-disturbed run."""
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def environment() -> dict:
    import os
    return {"mujoco": mujoco.__version__, "numpy": np.__version__, "python": platform.python_version(),
            "cpus": len(os.sched_getaffinity(0)), "machine": platform.machine(),
            "loadavg_1_5_15": os.getloadavg()}  # other jobs on the machine skew wall times


def write_json(name: str, payload: dict) -> Path:
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / f"{name}.json"
    path.write_text(json.dumps(payload, indent=2, default=_plain) + "\n")
    return path


def _plain(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    return str(o)
