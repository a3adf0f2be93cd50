"""Current model vs measurements: replay the measured command and score the torques."""

from __future__ import annotations

import numpy as np

from realgap.gap.spec import ModelSpec
from realgap.sim.replay import Command, Replayer


def compare(spec: ModelSpec, measurements, nthread: int | None = None) -> dict:
    """RMSE per torque channel and overall, of the spec's mean model against every trial."""
    rep = Replayer(spec, Command.from_measurements(measurements), nthread=nthread)
    try:
        sim = rep.simulate(spec.mean()[None])["tau"][0]
    finally:
        rep.close()
    real = measurements.array("tau")
    err = real - sim[None]
    per = np.sqrt((err**2).mean(axis=(0, 1)))
    scale = real.std(axis=(0, 1))
    return {
        "rmse": float(np.sqrt((err**2).mean())),
        "rmse_per_channel": {f"tau{j + 1}": float(v) for j, v in enumerate(per)},
        "nrmse_per_channel": {f"tau{j + 1}": float(v / s) if s > 0 else float("nan") for j, (v, s) in enumerate(zip(per, scale))},
        "unit": "N·m",
        "trials": int(real.shape[0]),
        "samples": int(real.shape[1]),
    }
