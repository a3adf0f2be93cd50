"""Prefect flow over the droid stage functions (the same ones `dvc repro` runs).

Run once, offline (Prefect starts a temporary local API, ~15 s; outputs under the project):
    .venv/bin/python flows/droid.py
Serve on a schedule (nightly at 02:00; needs `prefect server start` and PREFECT_API_URL):
    .venv/bin/python flows/droid.py --serve --cron "0 2 * * *"
Paths, not MjModel objects, pass between tasks.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml
from prefect import flow, task

from realgap.droid import pipeline

ROOT = Path(__file__).resolve().parent.parent


def _dir(root: str, *parts) -> Path:
    p = Path(root).joinpath(*parts)
    p.mkdir(parents=True, exist_ok=True)
    return p


@task
def demo(p: dict, root: str) -> str:
    out = _dir(root, "data", "droid", "demo")
    pipeline.stage_demo(p, out)
    return str(out)


@task
def measure(p: dict, root: str, demo_dir: str) -> str:
    out = _dir(root, "data", "droid", "measurements")
    pipeline.stage_measure(p, Path(demo_dir), out)
    return str(out)


@task
def identify(p: dict, root: str, meas_dir: str) -> str:
    out = _dir(root, "models", "droid")
    pipeline.stage_identify(p, Path(meas_dir), out, _dir(root, "reports", "droid"), progress=False)
    return str(out)


@task
def evaluate(p: dict, root: str, meas_dir: str, models_dir: str) -> dict:
    return pipeline.stage_evaluate(p, Path(meas_dir), Path(models_dir), _dir(root, "reports", "droid"))


@flow(name="droid")
def droid_flow(params_file: str = str(ROOT / "params.yaml"), out_root: str = str(ROOT)) -> dict:
    """demo -> measure -> identify -> evaluate, writing under `out_root` (default: the project)."""
    p = yaml.safe_load(Path(params_file).read_text())["droid"]
    meas = measure(p, out_root, demo(p, out_root))
    return evaluate(p, out_root, meas, identify(p, out_root, meas))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--serve", action="store_true", help="serve the flow on a cron schedule")
    ap.add_argument("--cron", default="0 2 * * *", help="cron schedule for --serve")
    args = ap.parse_args()
    if args.serve:
        droid_flow.serve(name="droid-nightly", cron=args.cron)
    else:
        droid_flow()
