"""Prefect flow over the tactile stage functions (the same ones `dvc repro --glob 'tactile-*'` runs).

probe -> calibrate -> indent -> identify -> encode; identify -> expert (MPPI on task grasp) -> train (the
TD3 students of B1-B5 and the proposed method) -> evaluate (taxel NRMSE, and the students' sim and "real"
grasp success: Tab. 6.1). Without the expert, evaluate covers the taxel model only.

Run once, offline (Prefect starts a temporary local API, ~15 s; outputs under the project):
    .venv/bin/python flows/tactile.py
Serve on a schedule (needs `prefect server start` and PREFECT_API_URL):
    .venv/bin/python flows/tactile.py --serve --cron "0 4 * * *"
Each task hands its stage function the params view dvc.yaml declares for that stage.
"""

from __future__ import annotations

from pathlib import Path

import yaml
from prefect import flow, task

from realgap import params as params_view
from realgap.io import folder as _dir
from realgap.tactile import grasp_stage, pipeline, student_stage

ROOT = Path(__file__).resolve().parent.parent


def _view(p: dict, stage: str):
    """The tactile section of `p` as `stage` declares it in the project's dvc.yaml."""
    return params_view.pipeline_view(p, stage, ROOT)



@task
def probe(p, root):
    out = _dir(root, "data", "tactile", "probe")
    pipeline.stage_probe(_view(p, "tactile-probe"), out)
    return str(out)


@task
def calibrate(root, probe_dir):
    out = _dir(root, "data", "tactile", "calibration")
    pipeline.stage_calibrate(Path(probe_dir) / "probes.csv", out)
    return str(out)


@task
def indent(p, root, calib):
    out = _dir(root, "data", "tactile", "indent")
    pipeline.stage_indent(_view(p, "tactile-indent"), Path(calib), out)
    return str(out)


@task
def identify(p, root, calib, ind):
    out = _dir(root, "models", "tactile")
    pipeline.stage_identify(_view(p, "tactile-identify"), Path(calib), Path(ind), out)
    return str(out / "omega.npz")


@task
def encode(p, root, calib, ind, omega):
    report = _dir(root, "reports", "tactile")
    pipeline.stage_encode(_view(p, "tactile-encode"), Path(calib), Path(ind), Path(omega),
                          _dir(root, "models", "tactile_encoders"), report)
    return str(report / "latent.json")


@task
def evaluate(p, root, probe_dir, calib, ind, omega, latent):
    return pipeline.stage_evaluate(_view(p, "tactile-evaluate"), Path(probe_dir), Path(calib), Path(ind), Path(omega),
                                   _dir(root, "reports", "tactile"), Path(latent))


@task
def expert(p, root, omega):
    out = _dir(root, "data", "tactile", "expert")
    grasp_stage.stage_expert(_view(p, "tactile-expert"), Path(omega), out, _dir(root, "reports", "tactile"))
    return str(out / "transitions.npz")


@task
def train(p, root, calib, ind, omega, encoders, transitions):
    out = _dir(root, "models", "tactile_student")
    student_stage.stage_train(_view(p, "tactile-train"), Path(calib), Path(ind), Path(omega), Path(encoders),
                              Path(transitions), out, _dir(root, "reports", "tactile"))
    return str(out)


@task
def evaluate_students(p, root, probe_dir, calib, ind, omega, latent, students, encoders):
    return student_stage.stage_evaluate(_view(p, "tactile-evaluate"), Path(probe_dir), Path(calib), Path(ind),
                                        Path(omega), Path(latent), Path(students), Path(encoders),
                                        _dir(root, "reports", "tactile"))


@flow(name="tactile")
def tactile_flow(params_file: str = str(ROOT / "params.yaml"), out_root: str = str(ROOT), with_expert: bool = True) -> dict:
    """The tactile pipeline, writing under `out_root` (default: the project); `with_expert=False`
    skips the MPPI expert and the students (the longest stages)."""
    p = yaml.safe_load(Path(params_file).read_text())
    pr = probe(p, out_root)
    cal = calibrate(out_root, pr)
    ind = indent(p, out_root, cal)
    omega = identify(p, out_root, cal, ind)
    latent = encode(p, out_root, cal, ind, omega)
    if not with_expert:
        return evaluate(p, out_root, pr, cal, ind, omega, latent)
    encoders = str(Path(out_root) / "models" / "tactile_encoders" / "encoders.pt")
    students = train(p, out_root, cal, ind, omega, encoders, expert(p, out_root, omega))
    return evaluate_students(p, out_root, pr, cal, ind, omega, latent, students, encoders)


if __name__ == "__main__":
    import _runner

    _runner.main(tactile_flow, "tactile-nightly", _runner.parser(__doc__, "0 4 * * *").parse_args())
