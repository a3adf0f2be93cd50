"""`realgap design`: the motion to record next, chosen by the information it adds where the data are blind."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from realgap.cli.common import DEFAULT_MODEL, _emit, _fail, _identify_config, _load_spec, _spec_and_data, app


@app.command()
def design(data: Path = typer.Option(..., help="measurements file (the recorded demonstration)"),
           model: str = typer.Option(DEFAULT_MODEL, help="model spec at Phi* (e.g. identify's --out): FILE or FILE:key"),
           command_out: Optional[Path] = typer.Option(None, "--command-out", help="write the recorded command with "
                                                      "the proposed segment appended (a command file for "
                                                      "`realgap measure --demo`, or for the robot)"),
           segment: Optional[str] = typer.Option(None, help="the segment --command-out appends (default: the "
                                                 "first proposal)"),
           rehearse: int = typer.Option(0, min=0, help="rehearse up to this many proposals in simulation before "
                                         "proposing one: simulate each at truths drawn where the data are blind, "
                                         "re-identify from --prior with --params' settings and put first those whose "
                                         "identification recovers them (one identification per draw)"),
           draws: int = typer.Option(2, min=1, help="rehearsal truths per candidate"),
           prior: str = typer.Option(DEFAULT_MODEL, help="with --rehearse: the spec to re-identify from (the one "
                                     "--model was identified from): FILE or FILE:key"),
           params: Optional[str] = typer.Option(None, "--params", help="with --rehearse: identify's settings, as "
                                                "`realgap identify --params` (e.g. params.yaml:droid)"),
           threads: Optional[int] = typer.Option(None, min=1, help="simulation threads (results do not depend on it)"),
           as_json: bool = typer.Option(False, "--json", help="machine-readable output")):
    """Propose the extra motion segment that best identifies the parameters these measurements do not
    (expected Fisher information at the spec's mean), with the predicted sigma after recording it;
    --rehearse checks in simulation that identification on the proposed record recovers what it promises."""
    from realgap.gap.design import command_with, design as run_design
    from realgap.sim.demo import save_command

    spec, m = _spec_and_data(model, data)
    kw = {}
    if rehearse:
        base = _load_spec(prior)
        if base.task != spec.task:
            _fail(f"--prior {prior}: a spec for task {base.task!r}, but --model {model} is for {spec.task!r}")
        kw = {"rehearse": rehearse, "prior": base, "cfg": _identify_config(params), "draws": draws,
              "progress": not as_json}
    try:
        d = run_design(spec, m, nthread=threads, where=str(data), **kw)
    except ValueError as exc:
        _fail(f"{data}: {exc}")
    lines = [f"noise floor {d['noise_floor']:.4g} {d['unit']} per sample, {d['trials']} trials"]
    if d["unidentified"]:
        lines.append("not identified by these measurements (sigma now, prior sigma):")
        lines += [f"  {n:36s} {d['sigma_now'][n]:.3g} ({d['prior_sigma'][n]:.3g}): {d['why'][n]}" for n in d["unidentified"]]
    else:
        lines.append("every free parameter is identified; proposals ranked by information on all of them")
    if not d["proposals"]:
        lines.append(d.get("message", "no candidate segments"))
    if d.get("rehearsal", {}).get("message"):
        lines.append(d["rehearsal"]["message"])
    for k, p in enumerate(d["proposals"], start=1):
        lines.append(f"{k}. {p['segment']} ({p['duration_s']:.1f} s): {p['description']}; "
                     f"+{p['information_gain']:.2f} nats on the unidentified")
        lines += [f"     {n:36s} sigma {d['sigma_now'][n]:.3g} -> {p['sigma_after'][n]:.3g} ({p['shrink'][n]:.1f}x)"
                  for n in (d["unidentified"] or list(p["shrink"]))]
        if p.get("rehearsal"):
            lines.append("     " + rehearsal_text(p["rehearsal"]))
        if (p.get("slip_coverage") or {}).get("share") is not None:
            c = p["slip_coverage"]
            lines.append(f"     contacts slip under {c['share']:.0%} of {c['truths']} plausible truths ("
                         + ", ".join(f"{k} {v:.0%}" for k, v in c["per_contact"].items())
                         + (f"; the grasp is lost under {c['grasp_lost']:.0%}" if c["grasp_lost"] else "") + ")")
        if p.get("bound_only"):
            lines.append(f"     the contact does not slip in this record at the spec's mean: it would bound "
                         f"{', '.join(p['bound_only'])} from below only (their sigma above does not hold)")
    lines += [f"refused: {r['segment']} ({r['description']}): {r['reason']}" for r in d.get("refused", [])]
    if command_out is not None:
        name = segment or (d["proposals"][0]["segment"] if d["proposals"] else None)
        if name is None:
            _fail(f"--command-out: no candidate segment to append for task {d['task']}")
        try:
            cmd = command_with(m, name)
        except ValueError as exc:
            _fail(f"--segment: {exc}")
        save_command(cmd, command_out, info={"appended_segment": name, "source": str(data)})
        d["command_out"] = {"path": str(command_out), "segment": name, "duration_s": float(cmd.t[-1])}
        lines.append(f"wrote {command_out}: the recorded command + {name} ({cmd.t[-1]:.2f} s); record it with "
                     f"`realgap measure --demo {command_out}` or on the robot, then identify on the new file")
    _emit(d, as_json, "\n".join(lines))


def rehearsal_text(r: dict) -> str:
    """One line: how a candidate's rehearsal went."""
    head = (f"rehearsed: identification recovered {r['recovered']} of {r['draws']} simulated truths "
            f"(score {r['score']:.2f}: the share of the unidentified it recovers)")
    fails = [x["why"] for x in r["rehearsals"] if not x["recovered"]]
    return head + (f" ({'; '.join(dict.fromkeys(fails))})" if fails else "")
