"""droid-train: PPO policies on each method's spec and on the generalisation knob positions (§5.3.4)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from realgap import tracking
from realgap.droid.methods import METHODS, PIPELINE, load_methods
from realgap.droid.policy import TrainJob, train_many
from realgap.io import atomic_write_json, atomic_write_text
from realgap.spec import ModelSpec


def groups(p: dict, specs: dict[str, ModelSpec]) -> list[tuple[str, ModelSpec, float]]:
    """(name, spec trained on, knob shift): the methods, then one DROID_DR group per knob position."""
    out = [(m, specs[m], 0.0) for m in METHODS]
    return out + [(f"DROID_DR_knob{d * 100:+.0f}cm", specs["DROID_DR"], float(d)) for d in p["policy"]["knob_shifts"]]


def policy_paths(p: dict, policy_dir: Path, group: str) -> list[Path]:
    return [Path(policy_dir) / f"{group}_seed{s}.zip" for s in range(p["policy"]["seeds"])]


def env_config(p: dict, knob_shift: float = 0.0) -> dict:
    """The environment both training and evaluation use; only the physics differs between them."""
    pp = p["policy"]
    noise = {**{k: p["measure"]["noise"][k] for k in ("q", "dq", "tau")}, "knob_offset": pp["knob_offset_noise"]}
    return {**pp["env"], "obs_noise": noise, "knob_shift": float(knob_shift)}


def jobs(p: dict, methods_dir: Path, out_dir: Path) -> list[TrainJob]:
    """`policy.seeds` trainings per group; every group uses the same seeds (only the spec differs)."""
    pp = p["policy"]
    return [TrainJob(path.stem, spec.to_dict(), env_config(p, shift), pp["ppo"], p["seed"] + s, str(path))
            for name, spec, shift in groups(p, load_methods(methods_dir))
            for s, path in enumerate(policy_paths(p, out_dir, name))]


def stage_train(p: dict, methods_dir: Path, out_dir: Path, reports_dir: Path, progress: bool = True) -> dict:
    """Train every policy (in `policy.workers` processes), then record them."""
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    results = train_many(jobs(p, methods_dir, out_dir), workers=p["policy"]["workers"], progress=progress)
    return record_training(p, results, reports_dir)


def record_training(p: dict, results: list[dict], reports_dir: Path) -> dict:
    """Learning curves to CSV and MLflow (one nested run per policy); train.json metrics. The figure is
    droid-transfer's, so that redrawing it trains nothing."""
    reports_dir = Path(reports_dir)
    reports_dir.mkdir(parents=True, exist_ok=True)
    with tracking.stage_run(PIPELINE, "droid-train", {"policy": p["policy"]}) as parent:
        rows = []
        for r in results:
            with tracking.stage_run(PIPELINE, "droid-train", {"policy": r["name"], "seed": r["seed"]},
                                    run_name=f"train-{r['name']}", nested=True) as run:
                for c in r["curve"]:
                    run.log_metrics({k: c[k] for k in ("return_mean", "success_rate", "angle_mean")}, step=c["timesteps"])
                run.log_metrics({"train_s": r["train_s"]})
            rows += [{"policy": r["name"], **c} for c in r["curve"]]
        curves = pd.DataFrame(rows)
        atomic_write_text(reports_dir / "learning_curves.csv", curves.to_csv(index=False))
        metrics = {r["name"]: {"train_s": r["train_s"], "timesteps": r["timesteps"],
                               "final_success_rate": r["curve"][-1]["success_rate"] if r["curve"] else 0.0}
                   for r in results}
        parent.log_metrics({f"{k}.train_s": v["train_s"] for k, v in metrics.items()})
        atomic_write_json(reports_dir / "train.json", metrics)
    return metrics
