"""Prefect flow over the bottleneck stage functions (the same ones `dvc repro --glob 'bottleneck-*'` runs).

demo, explore -> train, ppo -> execute -> evaluate.

Run once, offline (Prefect starts a temporary local API, ~15 s; outputs under the project):
    .venv/bin/python flows/bottleneck_flow.py
Serve on a schedule (needs `prefect server start` and PREFECT_API_URL):
    .venv/bin/python flows/bottleneck_flow.py --serve --cron "0 5 * * *"
Each task hands its stage function the params view dvc.yaml declares for that stage.
"""

from __future__ import annotations

from pathlib import Path

import yaml
from prefect import flow, task

from realgap import params as params_view
from realgap.io import folder as _dir
from realgap.bottleneck import pipeline, report

ROOT = Path(__file__).resolve().parent.parent


def _view(p: dict, stage: str):
    """The bottleneck section of `p` as `stage` declares it in the project's dvc.yaml."""
    return params_view.pipeline_view(p, stage, ROOT)



@task
def demo(p, root):
    out = _dir(root, "data", "bottleneck", "demo")
    pipeline.stage_demo(_view(p, "bottleneck-demo"), out)
    return str(out)


@task
def explore(p, root):
    out = _dir(root, "data", "bottleneck", "explore")
    pipeline.stage_explore(_view(p, "bottleneck-explore"), out)
    return str(out)


@task
def train(p, root, explored):
    out = _dir(root, "models", "bottleneck", "estimators")
    pipeline.stage_train(_view(p, "bottleneck-train"), Path(explored), out, _dir(root, "reports", "bottleneck"))
    return str(out)


@task
def ppo(p, root):
    out = _dir(root, "models", "bottleneck", "ppo")
    pipeline.stage_ppo(_view(p, "bottleneck-ppo"), out, _dir(root, "reports", "bottleneck"))
    return str(out)


@task
def execute(p, root, demos, estimators, policies, explored):
    out = _dir(root, "data", "bottleneck", "execute")
    pipeline.stage_execute(_view(p, "bottleneck-execute"), Path(demos), Path(estimators), Path(policies), out,
                           explore_dir=Path(explored))
    return str(out)


@task
def evaluate(p, root, executed):
    return report.stage_evaluate(_view(p, "bottleneck-evaluate"), Path(executed), _dir(root, "reports", "bottleneck"))


@flow(name="bottleneck")
def bottleneck_flow(params_file: str = str(ROOT / "params.yaml"), out_root: str = str(ROOT)) -> dict:
    """The bottleneck pipeline, writing under `out_root` (default: the project)."""
    p = yaml.safe_load(Path(params_file).read_text())
    explored = explore(p, out_root)
    ex = execute(p, out_root, demo(p, out_root), train(p, out_root, explored), ppo(p, out_root), explored)
    return evaluate(p, out_root, ex)


if __name__ == "__main__":
    import _runner

    _runner.main(bottleneck_flow, "bottleneck-nightly", _runner.parser(__doc__, "0 5 * * *").parse_args())
