"""Commands of the gap loop: measure, compare, diagnose, identify, report, history, demo."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Optional

import typer

from realgap.cli.common import (DEFAULT_MODEL, _emit, _fail, _identify_config, _log_revision, _spec_and_data, _use_ray,
                                app)


DATA_HELP = ("measurements file, or a glob of files ('logs/*.parquet'); repeat --data for several: all are read "
             "together as one set of trials (of any lengths and sample rates in inverse-dynamics mode)")


def _data(paths: list[Path]) -> Path | list[Path]:
    """--data as given: one file or glob, or the list of several read together."""
    return paths[0] if len(paths) == 1 else list(paths)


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


def _reality_command(task, options: dict):
    """What the stand-in robot executes: the task's command (a demonstration, an excitation ...)."""
    from realgap.tasks import resolve

    given = {k: v for k, v in options.items() if v is not None}
    extra = sorted(set(given) - set(task.command_options))
    if extra:
        flag = "--" + extra[0].replace("_file", "").replace("_", "-")
        takes = ", ".join("--" + o.replace("_file", "").replace("_", "-") for o in task.command_options) or "none"
        raise ValueError(f"{flag}: task {task.name} ({task.description}) takes no such option "
                         f"(its stand-in command's options: {takes})")
    if task.command is None:
        raise ValueError(f"task {task.name} has no stand-in command: measure it on the robot")
    return resolve(task.command)(task, **given)


@app.command()
def measure(out: Path = typer.Option(..., help="measurements file to write (.parquet or .csv)"),
            task: Optional[str] = typer.Option(None, help="task (see `realgap tasks`); default: the variant's task, "
                                               "else door"),
            variant: Optional[str] = typer.Option(None, help="reality variant of the task (see `realgap tasks`; "
                                                  "door: door, door_1spring, door_2spring, plain; arm: arm)"),
            demo_file: Optional[Path] = typer.Option(None, "--demo", help="command file; default: scripted demo"),
            start_pose: Optional[str] = typer.Option(None, help="start pose of the scripted demo when --demo is not "
                                                     "given (door: a or b; default a)"),
            trials: int = typer.Option(10, min=1, help="N repetitions of the demonstration or excitation"),
            noise_tau: Optional[float] = typer.Option(None, min=0.0, help="torque sensor noise std [N·m] "
                                                      "(default: the task's, 0.05 for the arm's sensors)"),
            effect: list[str] = typer.Option([], "--effect", help="hidden effect NAME=VALUE or NAME.PARAM=VALUE (repeatable)"),
            seed: int = typer.Option(0, help="noise seed; with --reality sample also the reality drawn"),
            reality: Optional[str] = typer.Option(None, "--reality", help="sample: a held-out reality drawn by "
                                                  "--seed from the task's documented distribution (README)"),
            as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Run the task's command (door: the demonstration; arm: an excitation trajectory) in the
    reality stand-in (hidden parameters, hidden effects, noise)."""
    from realgap import tasks
    from realgap.gap.reality import Noise, Reality, reality_spec, sampled_reality_spec, variants
    from realgap.measurements import MeasurementError, write_measurements
    from realgap.spec import SpecError, with_values

    from realgap.measurements.io import CSV_SUFFIXES, PARQUET_SUFFIXES

    if out.suffix.lower() not in PARQUET_SUFFIXES + CSV_SUFFIXES:  # before any simulation
        _fail(f"{out}: unsupported file suffix {out.suffix or '(none)'!r}; expected one of "
              f"{', '.join(PARQUET_SUFFIXES + CSV_SUFFIXES)}")
    known = variants()
    if variant is not None and variant not in known:
        _fail(f"--variant {variant!r}: expected one of " + ", ".join(f"{v} (task {t})" for v, t in known.items()))
    name = task or (known[variant] if variant else tasks.DEFAULT)
    try:
        t = tasks.get_task(name)
    except KeyError as exc:
        _fail(f"--task: {exc.args[0]}")
    if reality is not None and variant is not None:
        _fail("--reality sample and --variant both choose the hidden model: give one")
    variant = variant or next(iter(t.variants), None)
    if variant is None:
        _fail(f"task {t.name} has no reality stand-in variant")
    if known[variant] != t.name:
        _fail(f"--variant {variant!r} is a reality of task {known[variant]!r}, not {t.name!r}")
    if noise_tau is not None and "tau" not in t.noise():
        _fail(f"--noise-tau: task {t.name} measures no torque group 'tau'")
    noise = Noise() if noise_tau is None else Noise(tau=noise_tau)
    if reality not in (None, "sample"):
        _fail(f"--reality {reality!r}: expected 'sample' (or give --variant)")
    try:
        hidden = sampled_reality_spec(t, seed) if reality == "sample" else reality_spec(variant)
        spec = with_values(hidden, effect)
        cmd = _reality_command(t, {"start_pose": start_pose, "demo_file": demo_file})
    except (ValueError, KeyError, SpecError) as exc:
        _fail(str(exc.args[0]) if isinstance(exc, KeyError) else str(exc))
    m = Reality(spec, noise, seed=seed).measure(cmd, n_trials=trials)
    try:
        write_measurements(m, out)
    except MeasurementError as exc:
        _fail(str(exc))
    summary = {"out": str(out), "task": t.name, "variant": f"sample/{seed}" if reality else variant,
               "trials": trials, "samples": len(cmd.t)}
    text = f"wrote {out}: {trials} trials x {len(cmd.t)} samples"
    if t.summary is not None:
        extra = t.summary(m)
        text += ", " + extra.pop("text", "")
        summary.update(extra)
    _emit(summary, as_json, text)


@app.command()
def identify(data: list[Path] = typer.Option(..., help=DATA_HELP),
             model: str = typer.Option(DEFAULT_MODEL, help="model spec: FILE or FILE:dotted.key"),
             out: Optional[Path] = typer.Option(None, help="write the identified spec here"),
             params: Optional[str] = typer.Option(None, "--params", help="settings from a params section FILE:KEY "
                                                  "holding `identify` and `seed`, e.g. params.yaml:droid (what the "
                                                  "droid-identify stage uses); default: IdentifyConfig's defaults"),
             max_iter: Optional[int] = typer.Option(None, min=1, help="CMA-ES generation budget (overrides --params; "
                                                    "default 40)"),
             seed: Optional[int] = typer.Option(None, help="overrides --params (default 0)"),
             threads: Optional[int] = typer.Option(None, min=1, help="simulation threads (default: all cores; "
                                                   "results do not depend on it)"),
             point: bool = typer.Option(False, "--point", help="stop at the point estimate (least squares with "
                                        "its sigma), skipping the CMA-ES search for the distribution Phi*"),
             each: bool = typer.Option(False, "--each", help="fleet mode: identify every file --data matches on "
                                       "its own (a glob, e.g. 'logs/*.parquet'); --out is then a folder"),
             ray: Optional[str] = typer.Option(None, "--ray", callback=_use_ray, help="run the batches on a Ray "
                                               "cluster: auto, HOST:PORT, or local (results are identical)"),
             as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Identify the distribution Phi* of the spec's free parameters (DROID, CMA-ES). --data may be
    a glob: its files identify one model together, or each its own with --each."""
    from realgap.gap.identify import identify as run_identify

    cfg = _identify_config(params, max_iter, seed)
    # threads only choose how the batch is spread over cores: they never change a result
    cfg = dataclasses.replace(cfg, nthread=threads, distribution=cfg.distribution and not point)
    data = _data(data)
    if each:
        from realgap.cli.fleet import identify_each

        return identify_each(data, model, out, cfg, as_json)
    spec, m = _spec_and_data(model, data)
    if not spec.free:
        if out:
            spec.save(out)
        _emit({"parameters": [], "mu": {}, "sigma": {}, "cost_init": None, "cost_final": None,
               "message": "nothing to identify: no parameter has a mean and std"}, as_json,
              f"nothing to identify in {spec.source}: every parameter is fixed" + (f"; wrote it unchanged to {out}" if out else ""))
        return
    res = run_identify(spec, m, cfg, progress=not as_json)
    if out:
        res.spec.save(out)
    s = res.summary()
    from realgap.gap.compare import channel_changes, compare as run_compare

    # every channel before and after: a fit of the total error may trade error between channels
    after = run_compare(res.spec, m)
    s["per_channel_change"], s["worse_channels"] = channel_changes(run_compare(spec, m), after)
    # "converged" means the search stopped, not that the model fits: say when it still does not
    s["groups_above_floor"] = {g: after["groups"][g]["ratio"] for g in after["groups_above_floor"]}
    _log_revision(res.spec, data, m, "identify", {"cost_init": s["cost_init"], "cost_final": s["cost_final"],
                                                  **{f"rmse_{c}": v for c, v in after["rmse_per_channel"].items()}},
                  rmse=after["rmse"])
    lines = [f"cost {s['cost_init']:.4f} -> {s['cost_final']:.4f} N·m ({s['cost_reduction']:.0%} lower) "
             f"in {s['generations']} generations, {s['wall_time_s']:.1f} s; {s['stop_reason']}"]
    u = s["uncertainty"]  # sigma: what the data pin down (gap.uncertainty); Phi*'s spread is CMA-ES's
    lines += [f"  {n:36s} {s['mu'][n]:11.4g} ± {u['sigma'][n]:.3g} {s['units'][n]}"
              + (f"  not identified: {u['not_identified'][n]}" if n in u["not_identified"] else "")
              for n in s["parameters"]]
    lines += [f"  identified combination: {c['text']}" for c in u["combinations"]]
    lines.append("  (± is 1 sigma of the Laplace posterior, noise read off the residual; Phi*'s own spread is "
                 "in --json 'sigma')")
    lin = s.get("linear") or {}
    if lin:  # what the log identifies of the linear part (base parameters), not pretending all of it
        lines.append(f"  linear part: regressor rank {lin['rank']} of {lin['parameters']} parameters; "
                     f"{len(lin['identified_alone'])} identified alone (posterior below half the prior), "
                     f"{len(lin['only_in_combination'])} not, {len(lin['no_effect'])} never reach a torque "
                     f"({', '.join(lin['no_effect'][:6])}{', ...' if len(lin['no_effect']) > 6 else ''})")
        lines += [f"    base parameter: {c['text']}" for c in lin["combinations"][:5]]
    lines += [f"WORSE: {w['channel']} {w['before']:.4f} -> {w['after']:.4f} ({w['rise']:+.0%}): {w['reason']}"
              for w in s["worse_channels"]]
    if s["groups_above_floor"]:
        lines.append("still above the noise floor after identification: "
                     + ", ".join(f"{g} {r:.1f}x" for g, r in s["groups_above_floor"].items())
                     + f"; the spec may lack an effect: `realgap diagnose --data ... --model {out or model}` "
                       "ranks the catalogued ones")
    if out:
        lines.append(f"wrote {out}")
    _emit(s, as_json, "\n".join(lines))


@app.command()
def compare(data: list[Path] = typer.Option(..., help=DATA_HELP),
            model: str = typer.Option(DEFAULT_MODEL, help="model spec: FILE or FILE:dotted.key"),
            previous: Optional[str] = typer.Option(None, help="an earlier revision of the spec (FILE or FILE:key): "
                                                   "per-channel error before and after, channels that got worse flagged"),
            as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Current model vs measurements: torque RMSE per joint and overall (task door: replay of the
    command; task arm: inverse dynamics of the measured motion)."""
    from realgap.cli.common import _load_spec
    from realgap.gap.compare import compare as run_compare
    from realgap.gap.noise import NoiseFloor

    data = _data(data)
    spec, m = _spec_and_data(model, data)
    r = run_compare(spec, m, previous=run_compare(_load_spec(previous), m) if previous else None)
    per_channel = {f"rmse_{c}": v for c, v in r["rmse_per_channel"].items()}  # recorded for later per-channel views
    _log_revision(spec, data, m, "compare", per_channel, rmse=r["rmse"])
    u, floor = r["unit"], r["noise_floor"]
    nf = r["noise"]
    floor_text = (f"{NoiseFloor(floor, nf['method'], nf['rel_error']).text(u)}; RMSE {r['rmse'] / floor:.2f}x it"
                  if floor else "noise floor unknown: " + "; ".join(nf["notes"]))
    text = f"RMSE {r['rmse']:.4f} {u} over {r['trials']} trials ({r['mode'].replace('_', ' ')}); {floor_text}\n" + "\n".join(
        f"  {k}: {v:.4f} {u} (NRMSE {r['nrmse_per_channel'][k]:.3f})" for k, v in r["rmse_per_channel"].items())
    text += "".join(f"\nnote: {n}" for n in r["notes"])
    text += "\nevery measured group against its own noise floor:" + "".join(
        f"\n  {g}: RMSE {v['rmse']:.4g} {v['unit']}, " + (f"{v['ratio']:.1f}x its noise floor {v['noise_floor']:.2g} {v['unit']}"
                                                       if v["ratio"] else "noise floor unknown")
        + (" <- above its floor" if g in r["groups_above_floor"] else "") for g, v in r["groups"].items())
    text += "\nworst segments:\n" + "\n".join(f"  {s['text']}" for s in r["worst_segments"])
    j = max(r["rmse_per_channel"], key=r["rmse_per_channel"].get)
    c = r["residual_correlation"][j]
    text += f"\nresidual of {j} correlates with: " + ", ".join(f"{k} {v:+.2f}" for k, v in c.items())
    text += _channel_text(r, u)
    _emit(r, as_json, text)


def _channel_text(r: dict, unit: str) -> str:
    """Per-channel error before -> after a revision, and the channels that got worse with the likely reason."""
    if "per_channel_change" not in r:
        return ""
    text = "\nper channel, previous revision -> this one:\n" + "\n".join(
        f"  {c}: {v['before']:.4f} -> {v['after']:.4f} {unit} ({v['change']:+.0%})" for c, v in r["per_channel_change"].items())
    return text + "".join(f"\nWORSE: {w['channel']} rose {w['rise']:.0%}: {w['reason']}" for w in r["worse_channels"])


@app.command()
def diagnose(data: list[Path] = typer.Option(..., help=DATA_HELP),
             model: str = typer.Option(DEFAULT_MODEL, help="model spec: FILE or FILE:dotted.key"),
             top: int = typer.Option(3, min=1, help="kept for compatibility: every candidate is refitted now"),
             ray: Optional[str] = typer.Option(None, "--ray", callback=_use_ray, help="run the screen's batches on a "
                                               "Ray cluster: auto, HOST:PORT, or local (results are identical)"),
             as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Which catalogued effect is missing: ranked by the share of the squared error it removes."""
    from realgap.gap.diagnose import diagnose as run_diagnose

    data = _data(data)
    spec, m = _spec_and_data(model, data)
    try:
        d = run_diagnose(spec, m, top=top)
    except ValueError as exc:
        _fail(f"{data}: {exc}")
    # a revision's error is the fitted group's (torques), also when another group gave the answer
    _log_revision(spec, data, m, "diagnose", rmse=d.get("fitted_group_diagnosis", d)["rmse"])
    u = d["unit"]
    lines = [f"verdict: {d['verdict']}: {d['explanation']}",
             "measured groups against their own noise floor (spec as given -> after the torques' refit): " + "; ".join(
                 f"{g} {v['ratio']:.1f}x -> {v['after_leader'] / v['noise_floor']:.1f}x" for g, v in d.get("groups", {}).items()
                 if v.get("ratio")),
             f"RMSE {d['rmse']:.4f} {u}, noise floor {d['noise_floor']:.4f} {u} ({d['noise']['method'].replace('_', ' ')}, "
             f"±{d['noise']['rel_error']:.0%})",
             "ranking by refitted error (each candidate refitted with the spec's own parameters; "
             "linear = the first-look estimate):"]
    for e in d["ranking"][:8]:
        fitted = ", ".join(f"{k}={v:.4g}±{e['uncertainty'][k]:.2g}" for k, v in list(e["fitted"].items())[:4])
        tie = f"  [ties: {', '.join(e['ties'])}; {e['tell_apart'][0]}]" if e.get("ties") else ""
        lin = f", linear {e['linear_reduction']:.0%}" if e.get("linear_reduction") is not None else ""
        lines.append(f"  {e['effect']:20s} leaves {e['rmse_after']:.4f} {u} ({e['predicted_reduction']:6.1%} removed{lin}) "
                     f"{fitted}{tie}")
    if d.get("disagreements"):
        lines.append("linear screen vs refit: " + "; ".join(d["disagreements"]))
    if d.get("drift"):
        lines.append("drift (re-identified values far from the catalogue's): " + "; ".join(x["text"] for x in d["drift"]))
    _emit(d, as_json, "\n".join(lines))


@app.command("loop")
def gap_loop(data: list[Path] = typer.Option(..., help=DATA_HELP),
             model: str = typer.Option(DEFAULT_MODEL, help="model spec to start from: FILE or FILE:dotted.key"),
             out: Optional[Path] = typer.Option(None, help="write the final spec here (only once the loop has ended)"),
             steps: int = typer.Option(4, min=1, help="add at most this many effects"),
             swap: bool = typer.Option(True, "--swap/--no-swap", help="at the end, where values still drift, try each "
                                       "added effect's exchange for the one diagnosed without it"),
             as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """The gap loop by itself: diagnose, add the leading effect, re-identify (least squares), until nothing
    is left to add; then the swap pass. Each step is printed as it ends; --out gets the final spec."""
    from realgap.gap.loop import close_gap

    data = _data(data)
    spec, m = _spec_and_data(model, data)

    def show(s):
        if not as_json:
            typer.echo(f"{s.action:5s} {s.leader:20s} {s.verdict:11s} RMSE {s.rmse:.4f} ({s.rmse / s.noise_floor:.2f}x "
                       f"the floor){'; ' + s.note if s.note else ''}")

    try:
        res = close_gap(spec, m, steps=steps, swap=swap, log=show)
    except ValueError as exc:
        _fail(f"{data}: {exc}")
    from realgap.gap.compare import compare as run_compare

    after = run_compare(res.spec, m)
    _log_revision(res.spec, data, m, "loop", rmse=after["rmse"])
    if out:
        res.spec.save(out)
    last = next((s for s in reversed(res.steps) if s.action in ("add", "stop")), None)  # not a swap trial's
    summary = {**res.as_dict(), "rmse_before": run_compare(spec, m)["rmse"], "rmse_after": after["rmse"],
               "noise_floor": after.get("noise_floor"), "out": str(out) if out else None}
    text = (f"added {', '.join(res.added) or 'nothing'}: RMSE {summary['rmse_before']:.4f} -> {after['rmse']:.4f}"
            + (f"; last diagnosis of the forward steps: {last.verdict}: {last.explanation}" if last else "")
            + (f"\nwrote {out}" if out else ""))
    _emit(summary, as_json, text)


@app.command()
def report(data: list[Path] = typer.Option(..., help=DATA_HELP),
           model: str = typer.Option(DEFAULT_MODEL, help="model spec: FILE or FILE:dotted.key"),
           out: Path = typer.Option(Path("report.html"), help="HTML file to write"),
           with_diagnosis: bool = typer.Option(True, "--diagnose/--no-diagnose", help="include the effect ranking"),
           previous: Optional[str] = typer.Option(None, help="an earlier revision of the spec (FILE or FILE:key): "
                                                  "per-channel error before and after, channels that got worse flagged")):
    """A static HTML page: overlays, residual heat-map, effect ranking, error per model revision."""
    from realgap import tracking
    from realgap.gap.compare import compare as run_compare
    from realgap.gap.diagnose import diagnose as run_diagnose
    from realgap.gap.report import render
    from realgap.io import atomic_write_text

    from realgap.cli.common import _load_spec

    data = _data(data)
    spec, m = _spec_and_data(model, data)
    cmp = run_compare(spec, m, previous=run_compare(_load_spec(previous), m) if previous else None)
    diag, notes = None, []
    if with_diagnosis:
        try:
            diag = run_diagnose(spec, m)
        except ValueError as exc:  # e.g. one trial: no noise floor, so no diagnosis
            notes.append(f"No diagnosis: {exc}.")
            typer.echo(f"{data}: {exc}; the report leaves the diagnosis out", err=True)
    # this spec's revisions, each against the revision before it on the same data (any spec file)
    from realgap.gap.revisions import revision_changes

    revs = [r for r in revision_changes(tracking.revisions(specs=True)) if r["model"] == spec.source] \
        if tracking.enabled() else []
    title = "realgap report: " + " + ".join(Path(p).name for p in ([data] if isinstance(data, Path) else data))
    atomic_write_text(out, render(spec, m, cmp, diag, revs, title, notes=tuple(notes)))
    typer.echo(f"wrote {out}")


@app.command()
def history(model: Optional[str] = typer.Option(None, help="only revisions of this spec (as given to --model)"),
            as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """The error of every model revision, in order: watch it fall as effects are added. Where the
    per-channel error was recorded (compare, identify), each channel against the previous revision
    on the same data, and the channels that got worse with the likely reason."""
    from realgap import tracking
    from realgap.gap.revisions import channel_order, revision_changes

    revs = revision_changes(tracking.revisions(model, specs=True))
    if as_json:
        typer.echo(json.dumps(revs, indent=2))
        return
    if not revs:
        typer.echo(f"no model revisions recorded in {tracking.tracking_uri()}")
        return
    top = max(r["rmse"] for r in revs if r["rmse"] is not None)
    for k, r in enumerate(revs):
        bar = "#" * int(round(40 * r["rmse"] / top)) if top else ""
        typer.echo(f"{k:3d} {r['time'][:19]} {r['command']:9s} rmse {r['rmse']:.4f} {bar}  [{r['effects']}]")
        if "per_channel_change" in r:
            ch = r["per_channel_change"]
            typer.echo(f"      per channel against #{r['compared_with']}: " + ", ".join(
                f"{c} {ch[c]['before']:.4f} -> {ch[c]['after']:.4f} ({ch[c]['change']:+.0%})" for c in channel_order(ch)))
        for w in r.get("worse_channels", []):
            typer.echo(f"      WORSE: {w['channel']} rose {w['rise']:.0%}: {w['reason']}")
