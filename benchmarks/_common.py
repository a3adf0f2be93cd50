"""Shared set-up of the benchmarks, read from params.yaml: the droid spec, the demonstration, the measurements."""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import mujoco
import numpy as np

from realgap.gap.reality import Noise, Reality, reality_spec
from realgap.spec import ModelSpec
from realgap.sim.demo import DemoConfig, make_demo

ROOT = Path(__file__).resolve().parent.parent
RESULTS = Path(__file__).resolve().parent / "results"

PARAMS = ROOT / "params.yaml"


def droid_params() -> dict:
    """params.yaml's droid section: the benchmarks measure what the pipeline runs, not a copy of it."""
    import yaml

    if not PARAMS.exists():
        raise SystemExit(f"{PARAMS}: missing; the benchmarks read the droid spec and demo from it")
    return yaml.safe_load(PARAMS.read_text())["droid"]


def development_only(p: dict, realities) -> None:
    """Refuse evaluation realities (droid.heldout's roles): a benchmark that informs a setting may read
    development ones only."""
    from realgap.droid import heldout

    for r in realities:
        if heldout.role(p["heldout"], r) != "development":
            raise SystemExit(f"{r}: an evaluation reality; this benchmark informs a setting and reads development ones only")


def load_spec() -> tuple[ModelSpec, str]:
    """The droid.model spec of params.yaml (thesis Tab. 5.1, Phi_init)."""
    return ModelSpec.load(PARAMS, key="droid.model"), f"{PARAMS}:droid.model"


def make_data(n_trials: int | None = None, nthread: int = 2):
    """The droid demonstration (droid.demo) and its measurements in the hidden 'door' reality with
    droid.measure's noise; `n_trials` defaults to droid.measure.n_trials."""
    p = droid_params()
    d, mp = p["demo"], p["measure"]
    command = make_demo(DemoConfig(start_pose=d["start_pose"], open_angle_deg=d["open_angle_deg"], rate=d["rate"]))
    reality = Reality(reality_spec("door"), Noise(**mp["noise"]), mp["trial_jitter"])
    return command, reality.measure(command, n_trials=n_trials or mp["n_trials"], nthread=nthread), reality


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
    from realgap.io import atomic_write_text

    path = RESULTS / f"{name}.json"
    atomic_write_text(path, json.dumps(payload, indent=2, default=_plain) + "\n")
    return path


def _plain(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    return str(o)


def polish(replayer, observed: np.ndarray, t: np.ndarray, x0: np.ndarray, iters: int) -> tuple[np.ndarray, dict]:
    """A diagnostic beyond identify: `iters` Levenberg-Marquardt iterations from x0 with every element's
    Jacobian trusted, on the trial mean of `observed` (N, T, C); the estimate and its calibrated
    uncertainty (`gap.uncertainty.calibrated`)."""
    from realgap.gap.leastsq import map_fit
    from realgap.gap.noise import noise_floor_of
    from realgap.gap.uncertainty import calibrated

    x, _, _ = map_fit(replayer, observed.mean(axis=0), noise_floor_of(observed, t).sigma, iters, x0=x0,
                      trusted=np.ones(len(x0), bool))
    return x, calibrated(replayer, observed, x)
