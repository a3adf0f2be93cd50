"""MLflow conventions: one run per stage execution, tagged with pipeline, stage and git commit.

The default store is a SQLite file at the project root, by absolute path (MLflow 3 refuses the
old ./mlruns file store); MLFLOW_TRACKING_URI overrides it. REALGAP_MLFLOW=0 switches tracking off.

A stage run also records the md5 of every input its dvc.yaml entry declares, hashed when the run
starts the way DVC hashes them (so they match the stage's dvc.lock entry once DVC writes it, and
say what the stage really read even if the lock is rewritten later).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import subprocess
from collections.abc import Mapping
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


def md5_path(path: str | Path) -> str:
    """md5 of a file, or DVC's `<md5>.dir` of a directory (md5 of its sorted JSON listing of
    relpath and md5 per file); "missing" when the path does not exist."""
    path = Path(path)
    if path.is_file():
        return _md5_file(path)
    if not path.is_dir():
        return "missing"
    entries = sorted(({"md5": _md5_file(f), "relpath": f.relative_to(path).as_posix()}
                      for f in path.rglob("*") if f.is_file()), key=lambda e: e["relpath"])
    return hashlib.md5(json.dumps(entries, sort_keys=True).encode()).hexdigest() + ".dir"


def _md5_file(path: Path) -> str:
    h = hashlib.md5()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _out_paths(stages: dict) -> list[str]:
    out = []
    for st in stages.values():
        for entry in (st.get("outs") or []) + (st.get("metrics") or []) + (st.get("plots") or []):
            out.append(next(iter(entry)) if isinstance(entry, dict) else entry)
    return out


def stage_inputs(stage: str, root: str | Path | None = None, data: bool | None = None) -> dict[str, str]:
    """md5 of each dep path (`dep:<path>`) and declared param (`param:<key>`, md5 of its JSON) of
    `stage` in dvc.yaml, as they are now; {} when dvc.yaml has no such stage.

    Deps that are other stages' outputs are hashed only under DVC (`data`, default: DVC_STAGE is
    set): a flow or test run writes its data elsewhere, so the project's files would mislead.
    """
    import yaml

    from realgap.params import declared_params

    root = Path(root or os.environ.get("DVC_ROOT") or project_root())
    dvc_yaml = root / "dvc.yaml"
    stages = (yaml.safe_load(dvc_yaml.read_text()) or {}).get("stages", {}) if dvc_yaml.exists() else {}
    if stage not in stages:
        return {}
    if data is None:
        data = bool(os.environ.get("DVC_STAGE"))
    outs = _out_paths(stages)
    params = yaml.safe_load((root / "params.yaml").read_text()) or {}
    inputs = {}
    for dep in stages[stage].get("deps") or []:
        is_data = any(dep == o or dep.startswith(o.rstrip("/") + "/") for o in outs)
        if data or not is_data:
            inputs[f"dep:{dep}"] = md5_path(root / dep)
    for key in declared_params(stage, dvc_yaml):
        node = params
        for part in key.split("."):
            node = node.get(part) if isinstance(node, dict) else None
        inputs[f"param:{key}"] = hashlib.md5(json.dumps(node, sort_keys=True).encode()).hexdigest()
    return inputs


def inputs_digest(inputs: dict[str, str]) -> str:
    return hashlib.md5(json.dumps(inputs, sort_keys=True).encode()).hexdigest() if inputs else "none"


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
    tags = {"pipeline": pipeline, "stage": stage, "git_commit": git_commit()}
    if not nested:  # hashed now, before the stage writes anything or DVC rewrites dvc.lock
        inputs = stage_inputs(stage)
        tags.update({"dvc_inputs_md5": inputs_digest(inputs), **{f"dvc.{k}": v for k, v in inputs.items()}})
    with mlflow.start_run(run_name=run_name or stage, nested=nested, tags=tags):
        run = _Run(mlflow)
        if params:
            run.log_params(params)
        yield run


def _flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, Mapping):  # dicts and params views
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


GAP_EXPERIMENT = "gap-loop"


def log_revision(spec, data: str, rmse: float, command: str, extra: dict | None = None,
                 background: bool = True) -> None:
    """One MLflow run per model revision seen by compare/diagnose/identify: its effects and error.

    Importing MLflow and opening its store costs about 2 s, more than many commands themselves, so
    the command only spools the record (a small JSON file) and a detached process writes it;
    `revisions()` (`realgap history`) writes whatever is still spooled before it reads.
    """
    if not enabled():
        return
    import time

    from realgap.io import atomic_write_json

    record = {"time_ms": int(time.time() * 1000), "command": command, "model": spec.source, "data": str(data),
              "effects": ",".join(sorted(spec.effects)), "git_commit": git_commit(), "spec": spec.to_dict(),
              "metrics": {"rmse": float(rmse), **{k: float(v) for k, v in (extra or {}).items()}}}
    spool = _spool()
    atomic_write_json(spool / f"{time.time_ns()}-{os.getpid()}.json", record)
    if not background:
        flush_pending()
        return
    import subprocess
    import sys

    # through a shell that returns at once: the writer is nobody's child, so it never lingers as a
    # zombie (whose pid would look like a live claim); its errors go to a log beside the spool
    log = spool.parent.parent / "flush.log"
    code = "from realgap.tracking import flush_pending; flush_pending()"
    subprocess.run(["/bin/sh", "-c", 'exec "$0" -c "$1" </dev/null >>"$2" 2>&1 &', sys.executable, code, str(log)],
                   env={**os.environ, "MLFLOW_TRACKING_URI": tracking_uri()}, check=False)


def _spool() -> Path:
    """Where records wait for the store: one folder per tracking URI, beside the project."""
    key = hashlib.md5(tracking_uri().encode()).hexdigest()[:12]
    d = project_root() / ".realgap" / "pending" / key
    d.mkdir(parents=True, exist_ok=True)
    return d


def flush_pending(wait: float = 120.0) -> int:
    """Write every spooled revision to the MLflow store; return how many this call wrote.

    One writer at a time, under an exclusive lock on the spool: MLflow creating a fresh SQLite
    store from two processes at once corrupts it. The lock dies with its process, so a writer
    that crashed blocks nobody; a reader that takes the lock after a writer sees all it wrote.
    """
    import fcntl
    import time

    spool = _spool()
    with open(spool.parent / f"{spool.name}.lock", "w") as lock:
        deadline = time.monotonic() + wait
        while True:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() > deadline:
                    return 0
                time.sleep(0.05)
        client = exp_id = None
        written = 0
        for f in sorted(spool.glob("*.json")):
            try:
                rec = json.loads(f.read_text())
            except ValueError:  # not a record (a truncated file): kept aside, never retried
                f.rename(spool.parent / f"{f.name}.unreadable")
                continue
            if client is None:
                client, exp_id = _revision_store()
            _write_revision(client, exp_id, rec)
            f.unlink()
            written += 1
        return written


def _revision_store():
    from mlflow.tracking import MlflowClient

    client = MlflowClient(tracking_uri())
    exp = client.get_experiment_by_name(GAP_EXPERIMENT)
    return client, exp.experiment_id if exp is not None else client.create_experiment(GAP_EXPERIMENT)


def _write_revision(client, exp_id: str, rec: dict) -> None:
    """One run, its tags and metrics in one batch, the spec as an artefact; timed when the command ran."""
    from mlflow.entities import Metric, RunTag

    tags = {"pipeline": "gap", "stage": rec["command"], "git_commit": rec["git_commit"], "model": rec["model"],
            "data": rec["data"], "effects": rec["effects"]}
    run = client.create_run(exp_id, start_time=rec["time_ms"], run_name=f"{rec['command']}:{rec['model']}")
    t = rec["time_ms"]
    client.log_batch(run.info.run_id, metrics=[Metric(k, v, t, 0) for k, v in rec["metrics"].items()],
                     tags=[RunTag(k, str(v)) for k, v in tags.items()])
    client.log_dict(run.info.run_id, rec["spec"], "model_spec.yaml")
    client.set_terminated(run.info.run_id, end_time=t)


CHANNEL_METRIC = "rmse_"  # metrics rmse_<channel>: the error of one channel of the fitted group


def revisions(model: str | None = None, specs: bool = False) -> list[dict]:
    """Model revisions in time order: when, command, effects, rmse and, where the command recorded
    it, the RMSE of each channel (optionally for one model). `specs`: also each revision's model
    spec (its artefact; None where it cannot be read)."""
    import math

    import mlflow

    flush_pending()  # what commands spooled and the background writer has not stored yet

    mlflow.set_tracking_uri(tracking_uri())
    exp = mlflow.get_experiment_by_name(GAP_EXPERIMENT)
    if exp is None:
        return []
    runs = mlflow.search_runs([exp.experiment_id], order_by=["attributes.start_time ASC"])
    per_channel = [c for c in runs.columns if c.startswith("metrics." + CHANNEL_METRIC)]
    out = []
    for _, r in runs.iterrows():
        if model and r.get("tags.model") != model:
            continue
        channels = {c[len("metrics." + CHANNEL_METRIC):]: float(r[c]) for c in per_channel
                    if r[c] is not None and not math.isnan(r[c])}
        rev = {"time": str(r["start_time"]), "command": r.get("tags.stage"), "model": r.get("tags.model"),
               "data": r.get("tags.data"), "effects": r.get("tags.effects") or "", "rmse": r.get("metrics.rmse"),
               "rmse_per_channel": channels}
        if specs:
            rev["spec"] = _revision_spec(r["artifact_uri"])
        out.append(rev)
    return out


def _revision_spec(artifact_uri: str) -> dict | None:
    """A revision's model spec artefact; None where it cannot be read (the revision is still listed)."""
    from urllib.parse import unquote, urlparse

    import yaml

    u = urlparse(artifact_uri)
    try:
        if u.scheme in ("", "file"):  # a local store: read the file (MLflow's download prints a progress bar)
            return yaml.safe_load((Path(unquote(u.path)) / "model_spec.yaml").read_text())
        import mlflow

        return mlflow.artifacts.load_dict(f"{artifact_uri}/model_spec.yaml")
    except Exception:  # noqa: BLE001
        return None
