"""The `realgap` application object and what every command shares: loading, errors, output."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Close the reality gap between a MuJoCo model and robot measurements.")

DEFAULT_MODEL = "params.yaml:droid.model"


def _fail(msg: str) -> None:
    typer.echo(f"error: {msg}", err=True)
    raise typer.Exit(2)


def _load_spec(model: str):
    from realgap.spec import ModelSpec, SpecError

    path, _, key = model.partition(":")
    try:
        return ModelSpec.load(path, key or None)
    except SpecError as exc:
        _fail(str(exc))


def _params_section(ref: str) -> dict:
    """The dotted section KEY of a YAML file given as FILE:KEY (the whole file without :KEY)."""
    import yaml

    path, _, key = ref.partition(":")
    try:
        d = yaml.safe_load(Path(path).read_text())
    except OSError as exc:
        _fail(f"--params {ref}: cannot read {path} ({exc.strerror})")
    except yaml.YAMLError as exc:
        _fail(f"--params {ref}: {path} is not valid YAML ({exc})")
    for part in filter(None, key.split(".")):
        if not isinstance(d, dict) or part not in d:
            _fail(f"--params {ref}: {path} has no section '{key}'")
        d = d[part]
    if not isinstance(d, dict):
        _fail(f"--params {ref}: section '{key}' is a {type(d).__name__}, expected a mapping")
    return d


def _load_data(path: Path, task: Optional[str] = None):
    """One file, or every file a glob pattern matches read together as one set of trials."""
    from realgap.io import expand
    from realgap.measurements import MeasurementError, read_many

    try:
        return read_many(expand(path), task=task)
    except (MeasurementError, FileNotFoundError) as exc:
        _fail(str(exc))


def _use_ray(ctx: typer.Context, address: Optional[str]) -> Optional[str]:
    """--ray ADDRESS: every batch of this command runs on that Ray cluster (auto, HOST:PORT, local)."""
    if address:
        from realgap import exec as executor

        try:
            executor.set_default(executor.from_config(None, address))
        except (RuntimeError, ConnectionError, ValueError) as exc:
            _fail(f"--ray {address}: {exc}")
        ctx.call_on_close(executor.clear_default)  # when the command ends, however it ends
    return address


def _log_revision(spec, data: Path, m, command: str, extra: dict | None = None, rmse: float | None = None) -> None:
    """Record this model revision and its error against the data (MLflow; see `realgap history`)."""
    from realgap import tracking

    if rmse is None:
        from realgap.gap.compare import compare as run_compare

        rmse = run_compare(spec, m)["rmse"]
    try:
        files = [data] if isinstance(data, (str, Path)) else data  # several --data: one revision of their set
        tracking.log_revision(spec, " + ".join(str(Path(p).resolve()) for p in files), rmse, command, extra)
    except Exception as exc:  # noqa: BLE001 - tracking must never lose the user's result
        typer.echo(f"warning: could not log to MLflow ({exc})", err=True)


def _identify_config(params: Optional[str], max_iter: Optional[int] = None, seed: Optional[int] = None):
    """IdentifyConfig from a params section FILE:KEY holding `identify` and `seed` (IdentifyConfig's
    defaults without one), with --max-iter and --seed laid over it; bad settings fail clearly."""
    from realgap.gap.identify import IdentifyConfig

    section = _params_section(params) if params else {}
    src, _, key = (params or "").partition(":")
    try:
        return IdentifyConfig.from_params(section, where=key, source=src or "<defaults>", max_iter=max_iter, seed=seed)
    except (TypeError, ValueError) as exc:
        _fail(str(exc))


def _spec_and_data(model: str, data: Path):
    """The spec and the measurements, refused together when they are for different tasks or the
    measurements do not suit the task's comparison mode (e.g. arm trials that are different motions)."""
    from realgap.measurements import MeasurementError
    from realgap.sim.modes import comparison_mode

    spec = _load_spec(model)
    m = _load_data(data, task=spec.task)
    if m.task != spec.task:
        _fail(f"{data}: measurements are for task {m.task!r} but the model spec {spec.source} is for {spec.task!r}")
    try:
        comparison_mode(m, where=m.origin or str(data))  # the file(s) read, also for a glob or several --data
    except MeasurementError as exc:
        _fail(str(exc))
    return spec, m


def _emit(obj: dict, as_json: bool, text: str) -> None:
    typer.echo(json.dumps(obj, indent=2) if as_json else text)



effects_app = typer.Typer(no_args_is_help=True, help="The effect catalogue; switch effects on and off in a spec.")
app.add_typer(effects_app, name="effects")
