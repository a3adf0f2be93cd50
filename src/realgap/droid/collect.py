"""droid-demo and droid-measure: the demonstrations (Fig. 5.3) and their replays in each hidden reality."""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from realgap import tracking
from realgap.droid.datasets import PIPELINE, VALIDATION, datasets
from realgap.gap.reality import Noise, Reality, reality_spec
from realgap.io import atomic_write_json
from realgap.measurements import write_measurements
from realgap.sim.demo import DemoConfig, load_command, make_demo, save_command


@dataclass(frozen=True)
class MeasureConfig:
    """params.yaml `droid.measure`: how each hidden reality is measured."""

    n_trials: int
    variants: list
    noise: dict
    trial_jitter: float = 0.0

    def __post_init__(self):
        where = "params.yaml: field 'droid.measure"
        if isinstance(self.n_trials, bool) or not isinstance(self.n_trials, int) or self.n_trials < 1:
            raise ValueError(f"{where}.n_trials': expected an integer >= 1, got {self.n_trials!r}")
        if not isinstance(self.variants, list) or not self.variants or not all(isinstance(v, str) for v in self.variants):
            raise ValueError(f"{where}.variants': expected a non-empty list of reality variants, got {self.variants!r}")
        if VALIDATION in self.variants:
            raise ValueError(f"{where}.variants': '{VALIDATION}' is the validation dataset the stage adds itself")
        if not isinstance(self.noise, dict):
            raise ValueError(f"{where}.noise': expected a mapping of signal group to std, got {self.noise!r}")
        if not self.trial_jitter >= 0:
            raise ValueError(f"{where}.trial_jitter': expected a number >= 0, got {self.trial_jitter!r}")

    @classmethod
    def from_params(cls, d) -> "MeasureConfig":
        known = [f.name for f in fields(cls)]
        unknown = sorted(set(d) - set(known))
        if unknown:
            raise ValueError(f"params.yaml: field 'droid.measure.{unknown[0]}': unknown; expected one of {', '.join(known)}")
        return cls(**{k: d[k] for k in d})


def stage_demo(p: dict, out_dir: Path) -> dict[str, Path]:
    """Demonstrations from the two start poses (Fig. 5.3)."""
    d = p["demo"]
    out = {}
    with tracking.stage_run(PIPELINE, "droid-demo", d) as run:
        for pose in (d["start_pose"], d["validation_pose"]):
            cfg = DemoConfig(start_pose=pose, open_angle_deg=d["open_angle_deg"], rate=d["rate"])
            path = Path(out_dir) / f"demo_{pose}.parquet"
            save_command(make_demo(cfg), path, info={"start_pose": pose})
            out[pose] = path
        run.log_metrics({"duration_s": float(load_command(out[d["start_pose"]]).t[-1])})
    return out


def stage_measure(p: dict, demo_dir: Path, out_dir: Path) -> dict[str, Path]:
    """Replay the demonstrations N times in each hidden reality; write measurements + hidden truth."""
    mp, dp = p["measure"], p["demo"]
    cfg = MeasureConfig.from_params(mp)
    out_dir = Path(out_dir)
    truth, out = {}, {}
    with tracking.stage_run(PIPELINE, "droid-measure", mp) as run:
        for k, name in enumerate(datasets(p)):
            variant, pose = ("door", dp["validation_pose"]) if name == VALIDATION else (name, dp["start_pose"])
            reality = Reality(reality_spec(variant), Noise(**cfg.noise), cfg.trial_jitter, seed=p["seed"] + 100 + k)
            m = reality.measure(load_command(Path(demo_dir) / f"demo_{pose}.parquet"), n_trials=cfg.n_trials)
            m.info.update({"variant": variant, "start_pose": pose})
            path = out_dir / f"{name}.parquet"
            write_measurements(m, path)
            out[name] = path
            truth[name] = reality.hidden_values()
            run.log_metric(f"{name}.door_angle_final_deg", float(np.rad2deg(m.array("door_angle")[:, -1, 0].mean())))
        # The truth is kept apart from the measurements: nothing that identifies ever reads it.
        atomic_write_json(out_dir / "reality_truth.json", truth)
    return out
