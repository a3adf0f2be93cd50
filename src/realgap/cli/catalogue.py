"""Commands about what a model can be: tasks, plain specs, the effect catalogue and spec edits."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Optional

import typer

from realgap.cli.common import DEFAULT_MODEL, _fail, _load_spec, app, effects_app


@app.command()
def spec(task: Optional[str] = typer.Option(None, help="task (see `realgap tasks`); default: door"),
         out: Optional[Path] = typer.Option(None, help="write here instead of printing")):
    """Print or write the task's plain model spec: the starting point of the gap loop."""
    import yaml

    from realgap.spec import SpecError, plain_spec

    from realgap import tasks

    try:
        s = plain_spec(task or tasks.DEFAULT)
    except SpecError as exc:
        _fail(str(exc))
    if out:
        s.save(out)
        typer.echo(f"wrote {out}")
    else:
        yaml.safe_dump(s.to_dict(), sys.stdout, sort_keys=False)



@effects_app.command("list")
def effects_list(task: Optional[str] = typer.Option(None, help="only effects for this task"),
                 as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Every catalogued effect: physics, parameters with units, nominal values and bounds, per task."""
    from realgap import tasks

    try:
        chosen = [tasks.get_task(task)] if task else tasks.all_tasks()
    except KeyError as exc:
        _fail(f"--task: {exc.args[0]}")
    rows: dict[str, dict] = {}
    for t in chosen:
        for e in t.effects:
            row = rows.setdefault(e.name, {
                "name": e.name, "kind": e.kind, "physics": e.physics, "tasks": [], "notes": e.notes,
                "contains": list(e.contains),
                "enters": "MjModel fields (physics)" if e.kind == "physics" else "recorded signals (sensor)",
                "params": [{"name": p.name, "unit": p.unit, "nominal": list(p.nominal), "bounds": [p.lower, p.upper],
                            "size": p.size} for p in e.params]})
            row["tasks"].append(t.name)
    if as_json:
        typer.echo(json.dumps(list(rows.values()), indent=2))
        return
    for r in rows.values():
        typer.echo(f"{r['name']:16s} {r['kind']:8s} {r['physics']}  [tasks: {', '.join(r['tasks'])}]")
        for p in r["params"]:
            nom = p["nominal"][0] if len(set(p["nominal"])) == 1 else p["nominal"]
            per = f" x{p['size']}" if p["size"] > 1 else ""
            typer.echo(f"{'':26s}{p['name']}{per} [{p['unit']}] nominal {nom}, bounds {p['bounds']}")
        if r["contains"]:
            typer.echo(f"{'':26s}contains {', '.join(r['contains'])}: reproduces them exactly (no data tell them apart)")


@app.command("tasks")
def tasks_list(as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """The registered tasks: scene, signal groups, comparison mode, effects, reality variants."""
    from realgap import tasks
    from realgap.tasks.base import fold_columns

    rows = [t.describe() for t in tasks.all_tasks()]
    if as_json:
        typer.echo(json.dumps(rows, indent=2))
        return
    for r in rows:
        typer.echo(f"{r['name']:10s} {r['description']}  (robot {r['robot']}, mode {r['mode']}, fits {r['fit']})")
        for g in r["groups"]:
            opt = "" if g["required"] or g["kind"] == "sim" else ", optional"
            typer.echo(f"{'':12s}{g['name']:12s} {g['kind']}{opt} [{g['unit']}]: {fold_columns(g['channels'])}")
        typer.echo(f"{'':12s}effects: {', '.join(r['effects'])}")
        typer.echo(f"{'':12s}reality variants: {', '.join(r['variants']) or 'none'}")


def _edit_spec(model: str, edit) -> str:
    """Apply `edit` to the spec at FILE or FILE:section; write back only if it succeeds."""
    from realgap.spec import SpecError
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
    from realgap.spec import add_effect

    where = _edit_spec(model, lambda s: add_effect(s, name))
    typer.echo(f"added {name} to {where}")


@effects_app.command("remove")
def effects_remove(name: str = typer.Argument(..., help="effect name"),
                   model: str = typer.Option(DEFAULT_MODEL, help="spec to edit: FILE or FILE:dotted.key")):
    """Switch an effect off in a model spec."""
    from realgap.spec import remove_effect

    where = _edit_spec(model, lambda s: remove_effect(s, name))
    typer.echo(f"removed {name} from {where}")
