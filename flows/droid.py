"""Prefect flow over the droid stage functions (the same ones `dvc repro` runs).

demo -> measure -> identify -> evaluate -> methods, then the policies: one training task per policy
(Tab. 5.2's three and one per generalisation knob position), `policy.workers` at a time,
each in its own process, then the sim/reality evaluation.

Run once, offline (Prefect starts a temporary local API, ~15 s; outputs under the project):
    .venv/bin/python flows/droid.py
Serve on a schedule (nightly at 02:00; needs `prefect server start` and PREFECT_API_URL):
    .venv/bin/python flows/droid.py --serve --cron "0 2 * * *"
On a Ray cluster (one Ray task per Prefect task; see flows/_runner.py):
    .venv/bin/python flows/droid.py --runner ray --address auto
Paths, not MjModel objects, pass between tasks. Each task hands its stage function the same
params view as `dvc repro` does (dvc.yaml's `params:` list of that stage), so the flow cannot read
what the DVC stage does not declare.
"""

from __future__ import annotations

from pathlib import Path

import yaml
from prefect import flow, task
from prefect.task_runners import ThreadPoolTaskRunner

from realgap import params as params_view
from realgap.io import folder as _dir
from realgap.droid import methods as droid_methods
from realgap.droid import pipeline, training, transfer
from realgap.droid.policy import TrainJob, train_many

ROOT = Path(__file__).resolve().parent.parent


def _view(p: dict, stage: str):
    """The droid section of `p` as `stage` declares it in the project's dvc.yaml."""
    return params_view.pipeline_view(p, stage, ROOT)



@task
def demo(p: dict, root: str) -> str:
    out = _dir(root, "data", "droid", "demo")
    pipeline.stage_demo(_view(p, "droid-demo"), out)
    return str(out)


@task
def measure(p: dict, root: str, demo_dir: str) -> str:
    out = _dir(root, "data", "droid", "measurements")
    pipeline.stage_measure(_view(p, "droid-measure"), Path(demo_dir), out)
    return str(out)


@task
def identify(p: dict, root: str, meas_dir: str) -> str:
    out = _dir(root, "models", "droid")
    pipeline.stage_identify(_view(p, "droid-identify"), Path(meas_dir), out, _dir(root, "reports", "droid"), progress=False)
    return str(out)


@task
def evaluate(p: dict, root: str, meas_dir: str, models_dir: str) -> dict:
    return pipeline.stage_evaluate(_view(p, "droid-evaluate"), Path(meas_dir), Path(models_dir), _dir(root, "reports", "droid"))


@task
def methods(p: dict, root: str, models_dir: str, evaluation: dict) -> str:
    out = _dir(root, "models", "droid_methods")  # `evaluation`: only orders this after evaluate
    droid_methods.stage_methods(_view(p, "droid-methods"), Path(models_dir), _dir(root, "reports", "droid"), out)
    return str(out)


@task
def train_policy(job: TrainJob) -> dict:
    return train_many([job], isolate=True)[0]


@task
def record_and_transfer(p: dict, root: str, methods_dir: str, results: list[dict]) -> dict:
    reports = _dir(root, "reports", "droid")
    training.record_training(_view(p, "droid-train"), results, reports)
    out = transfer.stage_transfer(_view(p, "droid-transfer"), Path(methods_dir), _dir(root, "models", "droid_policies"), reports)
    return out


@flow(name="droid", task_runner=ThreadPoolTaskRunner())
def droid_flow(params_file: str = str(ROOT / "params.yaml"), out_root: str = str(ROOT)) -> dict:
    """The whole droid pipeline, writing under `out_root` (default: the project)."""
    p = yaml.safe_load(Path(params_file).read_text())
    meas = measure(p, out_root, demo(p, out_root))
    models = identify(p, out_root, meas)
    ident = evaluate(p, out_root, meas, models)
    specs = methods(p, out_root, models, ident)
    train_p = _view(p, "droid-train")
    jobs = training.jobs(train_p, Path(specs), _dir(out_root, "models", "droid_policies"))
    w = max(1, train_p["policy"]["workers"])
    results = []
    for k in range(0, len(jobs), w):  # policy.workers trainings at a time, in parallel
        results += [f.result() for f in [train_policy.submit(j) for j in jobs[k:k + w]]]
    return {"identification": ident, **record_and_transfer(p, out_root, specs, results)}


if __name__ == "__main__":
    import _runner

    _runner.main(droid_flow, "droid-nightly", _runner.parser(__doc__, "0 2 * * *").parse_args())
