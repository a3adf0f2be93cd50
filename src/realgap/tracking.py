"""MLflow conventions: one run per stage execution, tagged with pipeline, stage and git commit.

The default store is a SQLite file at the project root, by absolute path (MLflow 3 refuses the
old ./mlruns file store); MLFLOW_TRACKING_URI overrides it. REALGAP_MLFLOW=0 switches tracking off.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import subprocess
from pathlib import Path

MARKERS = ("dvc.yaml", "params.yaml", "pyproject.toml")


def project_root(start: Path | None = None) -> Path:
    p = (start or Path.cwd()).resolve()
    for d in (p, *p.parents):
        if any((d / m).exists() for m in MARKERS):
            return d
    return p


def tracking_uri() -> str:
    return os.environ.get("MLFLOW_TRACKING_URI") or f"sqlite:///{project_root() / 'mlflow.db'}"


def enabled() -> bool:
    return os.environ.get("REALGAP_MLFLOW", "1") not in ("0", "false", "no")


def git_commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                              cwd=project_root(), check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _lock_hash(stage: str) -> str:
    lock = project_root() / "dvc.lock"
    if not lock.exists():
        return "none"
    import yaml

    entry = (yaml.safe_load(lock.read_text()) or {}).get("stages", {}).get(stage)
    return hashlib.md5(json.dumps(entry, sort_keys=True).encode()).hexdigest() if entry else "none"


class _NullRun:
    """Stands in for an MLflow run when tracking is off, so callers need no branches."""

    def log_params(self, *_a, **_k): ...
    def log_metric(self, *_a, **_k): ...
    def log_metrics(self, *_a, **_k): ...
    def log_artifact(self, *_a, **_k): ...
    def log_dict(self, *_a, **_k): ...
    def log_figure(self, *_a, **_k): ...


class _Run:
    def __init__(self, mlflow):
        self._m = mlflow

    def log_params(self, params: dict):
        flat = _flatten(params)
        self._m.log_params({k: str(v)[:500] for k, v in flat.items()})

    def log_metric(self, key, value, step=None):
        self._m.log_metric(key, float(value), step=step)

    def log_metrics(self, metrics: dict, step=None):
        self._m.log_metrics({k: float(v) for k, v in metrics.items()}, step=step)

    def log_artifact(self, path, artifact_path=None):
        self._m.log_artifact(str(path), artifact_path)

    def log_dict(self, d, name):
        self._m.log_dict(d, name)

    def log_figure(self, fig, name):
        self._m.log_figure(fig, name)


@contextlib.contextmanager
def stage_run(pipeline: str, stage: str, params: dict | None = None, run_name: str | None = None,
              nested: bool = False):
    """Context manager yielding a run logger (a no-op one when tracking is off)."""
    if not enabled():
        yield _NullRun()
        return
    import mlflow

    mlflow.set_tracking_uri(tracking_uri())
    if not nested:
        mlflow.set_experiment(pipeline)
    tags = {"pipeline": pipeline, "stage": stage, "git_commit": git_commit(), "dvc_lock_hash": _lock_hash(stage)}
    with mlflow.start_run(run_name=run_name or stage, nested=nested, tags=tags):
        run = _Run(mlflow)
        if params:
            run.log_params(params)
        yield run


def _flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


GAP_EXPERIMENT = "gap-loop"


def log_revision(spec, data: str, rmse: float, command: str, extra: dict | None = None) -> None:
    """One MLflow run per model revision seen by compare/diagnose/identify: its effects and error."""
    if not enabled():
        return
    import mlflow

    mlflow.set_tracking_uri(tracking_uri())
    mlflow.set_experiment(GAP_EXPERIMENT)
    tags = {"pipeline": "gap", "stage": command, "git_commit": git_commit(), "model": spec.source,
            "data": str(data), "effects": ",".join(sorted(spec.effects))}
    with mlflow.start_run(run_name=f"{command}:{spec.source}", tags=tags):
        mlflow.log_metric("rmse", float(rmse))
        for k, v in (extra or {}).items():
            mlflow.log_metric(k, float(v))
        mlflow.log_dict(spec.to_dict(), "model_spec.yaml")


def revisions(model: str | None = None) -> list[dict]:
    """Model revisions in time order: when, command, effects, rmse (optionally for one model)."""
    import mlflow

    mlflow.set_tracking_uri(tracking_uri())
    exp = mlflow.get_experiment_by_name(GAP_EXPERIMENT)
    if exp is None:
        return []
    runs = mlflow.search_runs([exp.experiment_id], order_by=["attributes.start_time ASC"])
    out = []
    for _, r in runs.iterrows():
        if model and r.get("tags.model") != model:
            continue
        out.append({"time": str(r["start_time"]), "command": r.get("tags.stage"), "model": r.get("tags.model"),
                    "data": r.get("tags.data"), "effects": r.get("tags.effects") or "", "rmse": r.get("metrics.rmse")})
    return out
