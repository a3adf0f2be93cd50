"""The `realgap` command: measure, identify, compare (each with --json), spec, demo."""

from __future__ import annotations

import json
import sys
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
    from realgap.gap.spec import ModelSpec, SpecError

    path, _, key = model.partition(":")
    try:
        return ModelSpec.load(path, key or None)
    except SpecError as exc:
        _fail(str(exc))


def _load_data(path: Path, task: Optional[str] = None):
    from realgap.measurements import MeasurementError, read_measurements

    try:
        return read_measurements(path, task=task)
    except MeasurementError as exc:
        _fail(str(exc))


def _log_revision(spec, data: Path, m, command: str, extra: dict | None = None, rmse: float | None = None) -> None:
    """Record this model revision and its error against the data (MLflow; see `realgap history`)."""
    from realgap import tracking

    if rmse is None:
        from realgap.gap.compare import compare as run_compare

        rmse = run_compare(spec, m)["rmse"]
    try:
        tracking.log_revision(spec, str(Path(data).resolve()), rmse, command, extra)
    except Exception as exc:  # noqa: BLE001 - tracking must never lose the user's result
        typer.echo(f"warning: could not log to MLflow ({exc})", err=True)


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
        comparison_mode(m, where=str(data))
    except MeasurementError as exc:
        _fail(str(exc))
    return spec, m


def _emit(obj: dict, as_json: bool, text: str) -> None:
    typer.echo(json.dumps(obj, indent=2) if as_json else text)


@app.command()
def demo(out: Path = typer.Option(..., help="Parquet file for the command (t, q_cmd1..7, gripper_cmd)"),
         start_pose: str = typer.Option("a", help="start pose: a (Fig. 5.3a) or b"),
         open_angle: float = typer.Option(40.0, help="door opening angle [deg]")):
    """Write the scripted door-opening demonstration q_d."""
    from realgap.sim.demo import DemoConfig, make_demo, save_command

    try:
        cmd = make_demo(DemoConfig(start_pose=start_pose, open_angle_deg=open_angle))
    except ValueError as exc:
        _fail(str(exc))
    save_command(cmd, out, info={"start_pose": start_pose})
    typer.echo(f"wrote {out}: {len(cmd.t)} samples, {cmd.t[-1]:.2f} s")


def _reality_command(task: str, demo_file: Optional[Path], start_pose: str):
    """What the stand-in robot executes: the door demonstration, or the arm's excitation trajectory."""
    from realgap.sim.demo import DemoConfig, load_command, make_demo

    if task == "door":
        return load_command(demo_file) if demo_file else make_demo(DemoConfig(start_pose=start_pose))
    if demo_file:
        raise ValueError("--demo is a door demonstration; task arm executes the built-in excitation trajectory")
    from realgap.sim.excitation import make_excitation
    from realgap.sim.scene import load_model

    return make_excitation(load_model("arm"))


@app.command()
def measure(out: Path = typer.Option(..., help="measurements file to write (.parquet or .csv)"),
            task: str = typer.Option("door", help="door (replayed demonstration) or arm (free-motion excitation)"),
            variant: Optional[str] = typer.Option(None, help="reality: door, door_1spring, door_2spring, plain "
                                                  "(task door; default door), arm (task arm; the default there)"),
            demo_file: Optional[Path] = typer.Option(None, "--demo", help="command file; default: scripted demo"),
            start_pose: str = typer.Option("a", help="start pose of the scripted demo when --demo is not given"),
            trials: int = typer.Option(10, min=1, help="N repetitions of the demonstration or excitation"),
            noise_tau: float = typer.Option(0.05, min=0.0, help="torque sensor noise std [N·m]"),
            effect: list[str] = typer.Option([], "--effect", help="hidden effect NAME=VALUE or NAME.PARAM=VALUE (repeatable)"),
            seed: int = typer.Option(0),
            as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Run the demonstration (door) or an excitation trajectory (arm) in the reality stand-in
    (hidden parameters, hidden effects, noise)."""
    from realgap.gap.reality import VARIANTS, Noise, Reality, reality_spec
    from realgap.gap.spec import TASKS, SpecError, with_values
    from realgap.measurements import write_measurements

    if task not in TASKS:
        _fail(f"--task {task!r}: expected one of {', '.join(TASKS)}")
    variant = variant or task
    if VARIANTS.get(variant, task) != task:
        _fail(f"--variant {variant!r} is a reality of task {VARIANTS[variant]!r}, not {task!r}")
    try:
        spec = with_values(reality_spec(variant), effect)
        cmd = _reality_command(task, demo_file, start_pose)
    except (ValueError, KeyError, SpecError) as exc:
        _fail(str(exc.args[0]) if isinstance(exc, KeyError) else str(exc))
    m = Reality(spec, Noise(tau=noise_tau), seed=seed).measure(cmd, n_trials=trials)
    write_measurements(m, out)
    summary = {"out": str(out), "task": task, "variant": variant, "trials": trials, "samples": len(cmd.t)}
    text = f"wrote {out}: {trials} trials x {len(cmd.t)} samples"
    if task == "door":
        angle = float(m.array("door_angle")[:, -1, 0].mean() * 57.29578)
        summary["door_angle_deg"] = angle
        text += f", door opened to {angle:.1f} deg"
    _emit(summary, as_json, text)


@app.command()
def identify(data: Path = typer.Option(..., help="measurements file"),
             model: str = typer.Option(DEFAULT_MODEL, help="model spec: FILE or FILE:dotted.key"),
             out: Optional[Path] = typer.Option(None, help="write the identified spec here"),
             max_iter: int = typer.Option(40, min=1, help="CMA-ES generation budget"),
             seed: int = typer.Option(0),
             threads: Optional[int] = typer.Option(None, min=1, help="simulation threads (default: all cores)"),
             as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Identify the distribution Phi* of the spec's free parameters (DROID, CMA-ES)."""
    from realgap.gap.identify import IdentifyConfig
    from realgap.gap.identify import identify as run_identify

    spec, m = _spec_and_data(model, data)
    if not spec.free:
        if out:
            spec.save(out)
        _emit({"parameters": [], "mu": {}, "sigma": {}, "cost_init": None, "cost_final": None,
               "message": "nothing to identify: no parameter has a mean and std"}, as_json,
              f"nothing to identify in {spec.source}: every parameter is fixed" + (f"; wrote it unchanged to {out}" if out else ""))
        return
    res = run_identify(spec, m, IdentifyConfig(max_iter=max_iter, seed=seed, nthread=threads), progress=not as_json)
    if out:
        res.spec.save(out)
    s = res.summary()
    _log_revision(res.spec, data, m, "identify", {"cost_init": s["cost_init"], "cost_final": s["cost_final"]})
    lines = [f"cost {s['cost_init']:.4f} -> {s['cost_final']:.4f} N·m ({s['cost_reduction']:.0%} lower) "
             f"in {s['generations']} generations, {s['wall_time_s']:.1f} s; {s['stop_reason']}"]
    lines += [f"  {n:36s} {s['mu'][n]:11.4g} ± {s['sigma'][n]:.3g} {s['units'][n]}" for n in s["parameters"]]
    if out:
        lines.append(f"wrote {out}")
    _emit(s, as_json, "\n".join(lines))


@app.command()
def compare(data: Path = typer.Option(..., help="measurements file"),
            model: str = typer.Option(DEFAULT_MODEL, help="model spec: FILE or FILE:dotted.key"),
            as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Current model vs measurements: torque RMSE per joint and overall (task door: replay of the
    command; task arm: inverse dynamics of the measured motion)."""
    from realgap.gap.compare import compare as run_compare

    spec, m = _spec_and_data(model, data)
    r = run_compare(spec, m)
    _log_revision(spec, data, m, "compare", rmse=r["rmse"])
    text = f"RMSE {r['rmse']:.4f} N·m over {r['trials']} trials ({r['mode'].replace('_', ' ')})\n" + "\n".join(
        f"  {k}: {v:.4f} N·m (NRMSE {r['nrmse_per_channel'][k]:.3f})" for k, v in r["rmse_per_channel"].items())
    text += "\nworst segments:\n" + "\n".join(f"  {s['text']}" for s in r["worst_segments"])
    j = max(r["rmse_per_channel"], key=r["rmse_per_channel"].get)
    c = r["residual_correlation"][j]
    text += f"\nresidual of {j} correlates with: " + ", ".join(f"{k} {v:+.2f}" for k, v in c.items())
    _emit(r, as_json, text)


@app.command()
def diagnose(data: Path = typer.Option(..., help="measurements file"),
             model: str = typer.Option(DEFAULT_MODEL, help="model spec: FILE or FILE:dotted.key"),
             top: int = typer.Option(3, min=1, help="candidates refitted nonlinearly"),
             as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Which catalogued effect is missing: ranked by the share of the squared error it removes."""
    from realgap.gap.diagnose import diagnose as run_diagnose

    spec, m = _spec_and_data(model, data)
    try:
        d = run_diagnose(spec, m, top=top)
    except ValueError as exc:
        _fail(f"{data}: {exc}")
    _log_revision(spec, data, m, "diagnose", rmse=d["rmse"])
    lines = [f"verdict: {d['verdict']}: {d['explanation']}",
             f"RMSE {d['rmse']:.4f} N·m, noise floor {d['noise_floor']:.4f} N·m", "ranking (share of squared error removed):"]
    for e in d["ranking"][:8]:
        fitted = ", ".join(f"{k.split('.', 1)[1]}={v:.4g}±{e['uncertainty'][k]:.2g}" for k, v in list(e["fitted"].items())[:4])
        tie = f"  [ties: {', '.join(e['ties'])}; {e['tell_apart'][0]}]" if e.get("ties") else ""
        lines.append(f"  {e['effect']:20s} {e['predicted_reduction']:6.1%} ({e['method']}) {fitted}{tie}")
    _emit(d, as_json, "\n".join(lines))


@app.command()
def report(data: Path = typer.Option(..., help="measurements file"),
           model: str = typer.Option(DEFAULT_MODEL, help="model spec: FILE or FILE:dotted.key"),
           out: Path = typer.Option(Path("report.html"), help="HTML file to write"),
           with_diagnosis: bool = typer.Option(True, "--diagnose/--no-diagnose", help="include the effect ranking")):
    """A static HTML page: overlays, residual heat-map, effect ranking, error per model revision."""
    from realgap import tracking
    from realgap.gap.compare import compare as run_compare
    from realgap.gap.diagnose import diagnose as run_diagnose
    from realgap.gap.report import render
    from realgap.io import atomic_write_text

    spec, m = _spec_and_data(model, data)
    cmp = run_compare(spec, m)
    diag = run_diagnose(spec, m) if with_diagnosis else None
    revs = tracking.revisions(spec.source) if tracking.enabled() else []
    atomic_write_text(out, render(spec, m, cmp, diag, revs, f"realgap report: {Path(data).name}"))
    typer.echo(f"wrote {out}")


@app.command()
def history(model: Optional[str] = typer.Option(None, help="only revisions of this spec (as given to --model)"),
            as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """The error of every model revision, in order: watch it fall as effects are added."""
    from realgap import tracking

    revs = tracking.revisions(model)
    if as_json:
        typer.echo(json.dumps(revs, indent=2))
        return
    if not revs:
        typer.echo(f"no model revisions recorded in {tracking.tracking_uri()}")
        return
    top = max(r["rmse"] for r in revs if r["rmse"] is not None)
    for k, r in enumerate(revs):
        bar = "#" * int(round(40 * r["rmse"] / top)) if top else ""
        typer.echo(f"{k:3d} {r['time'][:19]} {r['command']:9s} rmse {r['rmse']:.4f} N·m {bar}  [{r['effects']}]")


@app.command()
def spec(task: str = typer.Option("door", help="task: door or arm"),
         out: Optional[Path] = typer.Option(None, help="write here instead of printing")):
    """Print or write the task's plain model spec: the starting point of the gap loop."""
    import yaml

    from realgap.gap.spec import SpecError, plain_spec

    try:
        s = plain_spec(task)
    except SpecError as exc:
        _fail(str(exc))
    if out:
        s.save(out)
        typer.echo(f"wrote {out}")
    else:
        yaml.safe_dump(s.to_dict(), sys.stdout, sort_keys=False)


effects_app = typer.Typer(no_args_is_help=True, help="The effect catalogue; switch effects on and off in a spec.")
app.add_typer(effects_app, name="effects")


@effects_app.command("list")
def effects_list(task: Optional[str] = typer.Option(None, help="only effects for this task"),
                 as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Every catalogued effect: physics, parameters with units, nominal values and bounds."""
    from realgap.effects import CATALOGUE

    rows = [{"name": e.name, "kind": e.kind, "physics": e.physics, "tasks": list(e.tasks),
             "enters": "MjModel fields (physics)" if e.kind == "physics" else "recorded signals (sensor)",
             "params": [{"name": p.name, "unit": p.unit, "nominal": list(p.nominal_for(task)), "bounds": [p.lower, p.upper],
                         "size": p.size} for p in e.params]}
            for e in CATALOGUE.values() if task is None or task in e.tasks]
    if as_json:
        typer.echo(json.dumps(rows, indent=2))
        return
    for r in rows:
        typer.echo(f"{r['name']:16s} {r['kind']:8s} {r['physics']}")
        for p in r["params"]:
            nom = p["nominal"][0] if len(set(p["nominal"])) == 1 else p["nominal"]
            per = f" x{p['size']}" if p["size"] > 1 else ""
            typer.echo(f"{'':26s}{p['name']}{per} [{p['unit']}] nominal {nom}, bounds {p['bounds']}")


def _edit_spec(model: str, edit) -> str:
    """Apply `edit` to the spec at FILE or FILE:section; write back only if it succeeds."""
    from realgap.gap.spec import SpecError
    from realgap.io import atomic_write_text

    path, _, key = model.partition(":")
    spec = _load_spec(model)
    try:
        new = edit(spec)
    except SpecError as exc:
        _fail(str(exc))
    if not key:
        new.save(path)
        return path
    import io

    from ruamel.yaml import YAML

    yml = YAML()  # round-trip: keeps the comments and order of params.yaml
    doc = yml.load(Path(path).read_text())
    node = doc
    parts = key.split(".")
    for part in parts[:-1]:
        node = node[part]
    node[parts[-1]] = new.to_dict()
    buf = io.StringIO()
    yml.dump(doc, buf)
    atomic_write_text(path, buf.getvalue())
    return f"{path}:{key}"


@effects_app.command("add")
def effects_add(name: str = typer.Argument(..., help="effect name (see `realgap effects list`)"),
                model: str = typer.Option(DEFAULT_MODEL, help="spec to edit: FILE or FILE:dotted.key")):
    """Switch an effect on in a model spec, so the next identification fits it."""
    from realgap.gap.spec import add_effect

    where = _edit_spec(model, lambda s: add_effect(s, name))
    typer.echo(f"added {name} to {where}")


@effects_app.command("remove")
def effects_remove(name: str = typer.Argument(..., help="effect name"),
                   model: str = typer.Option(DEFAULT_MODEL, help="spec to edit: FILE or FILE:dotted.key")):
    """Switch an effect off in a model spec."""
    from realgap.gap.spec import remove_effect

    where = _edit_spec(model, lambda s: remove_effect(s, name))
    typer.echo(f"removed {name} from {where}")


if __name__ == "__main__":
    app()
