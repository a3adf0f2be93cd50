"""Prefect flow over the sewing stage functions (the same ones `dvc repro --glob 'sewing-*'` runs).

collect -> smooth -> align -> space -> train -> evaluate, and the Tab. 3.2 settings (one task
each, one after the other: each already runs `sewing.workers` trainings in parallel) -> table.

Run once, offline (Prefect starts a temporary local API, ~15 s; outputs under the project):
    .venv/bin/python flows/sewing.py
Serve on a schedule (needs `prefect server start` and PREFECT_API_URL):
    .venv/bin/python flows/sewing.py --serve --cron "0 3 * * *"
Each task hands its stage function the params view dvc.yaml declares for that stage.
"""

from __future__ import annotations

from pathlib import Path

import yaml
from prefect import flow, task

from realgap import params as params_view
from realgap.io import folder as _dir
from realgap.sewing import pipeline, report

ROOT = Path(__file__).resolve().parent.parent


def _view(p: dict, stage: str):
    """The sewing section of `p` as `stage` declares it in the project's dvc.yaml."""
    return params_view.pipeline_view(p, stage, ROOT)


def _sensitivity_view(p: dict, key: str):
    do = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]["sewing-sensitivity"]["do"]
    declared = [str(k).replace("${key}", key) for k in do["params"]]
    return params_view.view(p, declared, f"sewing-sensitivity@{key}")["sewing"]



@task
def collect(p, root):
    out = _dir(root, "data", "sewing", "demos")
    pipeline.stage_collect(_view(p, "sewing-collect"), out)
    return str(out)


@task
def smooth(p, root, demos):
    out = _dir(root, "data", "sewing", "smoothed")
    pipeline.stage_smooth(_view(p, "sewing-smooth"), Path(demos), out)
    return str(out)


@task
def align(p, root, smoothed):
    out = _dir(root, "data", "sewing", "align")
    pipeline.stage_align(_view(p, "sewing-align"), Path(smoothed), out, _dir(root, "reports", "sewing", "figures"))
    return str(out)


@task
def space(p, root, smoothed, aligned):
    out = _dir(root, "data", "sewing", "space")
    pipeline.stage_space(_view(p, "sewing-space"), Path(smoothed), Path(aligned), out)
    return str(out)


@task
def train(p, root, space_dir):
    out = _dir(root, "models", "sewing")
    pipeline.stage_train(_view(p, "sewing-train"), Path(space_dir), out, _dir(root, "reports", "sewing"))
    return str(out)


@task
def evaluate(p, root, smoothed, aligned, space_dir, models):
    return report.stage_evaluate(_view(p, "sewing-evaluate"), Path(smoothed), Path(aligned), Path(space_dir),
                                 Path(models), _dir(root, "reports", "sewing"))


@task
def sensitivity(p, root, key, space_dir):
    return report.stage_sensitivity(_sensitivity_view(p, key), key, Path(space_dir),
                                    _dir(root, "reports", "sewing", "sensitivity"))


@task
def table(p, root, done):
    return report.stage_table(_view(p, "sewing-table"), _dir(root, "reports", "sewing", "sensitivity"),
                              _dir(root, "reports", "sewing"))


@flow(name="sewing")
def sewing_flow(params_file: str = str(ROOT / "params.yaml"), out_root: str = str(ROOT),
                with_sensitivity: bool = True) -> dict:
    """The sewing pipeline, writing under `out_root` (default: the project)."""
    p = yaml.safe_load(Path(params_file).read_text())
    sm = smooth(p, out_root, collect(p, out_root))
    al = align(p, out_root, sm)
    sp = space(p, out_root, sm, al)
    result = {"metrics": evaluate(p, out_root, sm, al, sp, train(p, out_root, sp))}
    if with_sensitivity:
        done = [sensitivity(p, out_root, key, sp) for key in p["sewing"]["sensitivity"]["settings"]]
        result["table_3_2"] = table(p, out_root, done)
    return result


if __name__ == "__main__":
    import _runner

    ap = _runner.parser(__doc__, "0 3 * * *")
    ap.add_argument("--no-sensitivity", action="store_true", help="skip Tab. 3.2")
    args = ap.parse_args()
    _runner.main(sewing_flow, "sewing-nightly", args, with_sensitivity=not args.no_sensitivity)
