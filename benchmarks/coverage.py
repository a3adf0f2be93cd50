"""Coverage of identify's uncertainty: how often does the 2-sigma interval hold the hidden truth?

Each case draws the hidden values of a spec's free parameters from RANGES (wide, documented
ranges: far wider than the specs' priors, so the prior alone cannot cover the truth), measures
10 trials of the task's stand-in command with the default sensor noise, runs `identify` with its
default settings, and records for every free element the estimate, the calibrated sigma
(`gap.uncertainty`), CMA-ES's own spread (Phi*'s sigma) and whether the element was flagged
"not identified"; for every identified combination, its value at the truth.

An element counts as honest when it is flagged, or when |estimate - truth| <= 2 sigma.
Cases: door (plain spec; plain + hinge spring) and arm (link masses + payload + joint damping).
Seeds: the benchmark's cases use seeds from 200 up. Seeds 0-3 (`--dev`) and 100-104 were used
while the method was written (the long Newey-West window of `gap.uncertainty` was added after
door seed 100 fell outside 2 sigma with the short one alone); no case of seeds 200+ was looked at
before the first table was made. The systematic term of `gap.uncertainty` (misfit stretches of
the record, BLOCKS = 16 time blocks) was added after that table showed the arm's joint dampings
outside 2 sigma; its block count was chosen on arm seeds 0-3 and 100-103 (8, 16, 32 and 64 blocks
gave the same coverage there), then the benchmark's seeds were reassessed.
Run:  python benchmarks/coverage.py [--cases 4] [--dev] [--reassess]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
from _common import environment, write_json

from realgap.gap.identify import IdentifyConfig, identify
from realgap.gap.reality import Reality, reality_spec
from realgap.spec import add_effect, plain_spec, with_values
from realgap.sim.demo import DemoConfig, make_demo
from realgap.sim.excitation import stand_in_command
from realgap.tasks import get_task

# hidden-value ranges, uniform per element: (low, high); "x" = relative to the catalogue nominal
RANGES = {
    "door_mass.mass": (0.5, 3.0),
    "knob_mass.mass": (0.05, 2.5),
    "hinge_damping.damping": (0.05, 4.0),
    "hinge_spring.stiffness": (0.2, 3.0),
    "joint_damping.damping": ("x", 0.9, 1.1),  # door: about the scene's 100/10/0.4
    "link_mass.mass": ("x", 0.8, 1.2),
    "payload.mass": (0.0, 1.0),
}
ARM_DAMPING = (0.0, 3.0)  # the arm scene has no joint damping: absolute range there
SETUPS = {"door": [], "door+spring": ["hinge_spring"], "arm": ["link_mass", "payload", "joint_damping"]}


def draw(spec, rng) -> list[str]:
    """--effect assignments for hidden values of every free element of `spec`."""
    out = []
    for ename, params in spec.effects.items():
        for pname, entry in params.items():
            if "mean" not in entry:
                continue
            key = f"{ename}.{pname}"
            nom = np.atleast_1d(np.asarray(spec.catalogue[ename].param(pname).nominal, float))
            r = ARM_DAMPING if (key == "joint_damping.damping" and spec.task == "arm") else RANGES[key]
            v = nom * rng.uniform(r[1], r[2], nom.size) if r[0] == "x" else rng.uniform(r[0], r[1], nom.size)
            out.append(f"{key}=" + ",".join(f"{x:.6g}" for x in v))
    return out


def _setup(setup: str, seed: int, commands: dict, hidden: list[str] | None = None):
    """The setup's spec, the hidden assignments (drawn unless given) and the measurements."""
    task = "arm" if setup == "arm" else "door"
    spec = plain_spec(task)
    for e in SETUPS[setup]:
        spec = add_effect(spec, e)
    hidden = hidden if hidden is not None else draw(spec, np.random.default_rng(seed))
    reality = with_values(reality_spec("plain" if task == "door" else "arm"), hidden)
    return spec, hidden, Reality(reality, seed=seed).measure(commands[task], n_trials=10)


def _rows(spec, hidden, names, mu, sigma_phi, u) -> tuple[list[dict], list[dict]]:
    truth = {e.name: float(v) for e, v in zip(spec.free, _values(with_values(spec, hidden), spec))}
    rows = []
    for k, n in enumerate(names):
        sd, t, x = u["sigma"][n], truth[n], float(mu[k])
        rows.append({"element": n, "truth": t, "estimate": x, "sigma": sd, "sigma_phi": float(sigma_phi[k]),
                     "flagged": n in u["not_identified"], "why": u["not_identified"].get(n, ""),
                     "z": (x - t) / sd if sd > 0 else float("inf"),
                     "z_phi": (x - t) / sigma_phi[k] if sigma_phi[k] > 0 else float("inf")})
    combos = [{"text": c["text"], "truth": float(sum(a * truth[n] for n, a in c["terms"].items())),
               "value": c["value"], "sigma": c["sigma"]} for c in u["combinations"]]
    for c in combos:
        c["z"] = (c["value"] - c["truth"]) / c["sigma"]
    return rows, combos


def case(setup: str, seed: int, commands: dict) -> dict:
    spec, hidden, m = _setup(setup, seed, commands)
    t0 = time.perf_counter()
    res = identify(spec, m, IdentifyConfig(seed=seed), progress=False)
    wall = time.perf_counter() - t0
    rows, combos = _rows(spec, hidden, res.names, res.mu, res.sigma, res.uncertainty)
    return {"setup": setup, "seed": seed, "hidden": hidden, "elements": rows, "combinations": combos,
            "identify_s": wall, "stop_reason": res.stop_reason}


def reassess(c: dict, commands: dict) -> dict:
    """A recorded case's uncertainty recomputed by the current `gap.uncertainty` at its recorded
    estimate, on the same (re-measured, seeded) data: identify is not re-run."""
    from realgap.gap.uncertainty import calibrated
    from realgap.sim.modes import comparison_mode

    spec, hidden, m = _setup(c["setup"], c["seed"], commands, c["hidden"])
    mode = comparison_mode(m)
    rep = mode.simulator(spec)
    try:
        mu = np.array([r["estimate"] for r in c["elements"]])
        u = calibrated(rep, mode.observed.y, mu, mode.fit)
    finally:
        rep.close()
    rows, combos = _rows(spec, hidden, [r["element"] for r in c["elements"]], mu,
                         [r["sigma_phi"] for r in c["elements"]], u)
    return {**c, "elements": rows, "combinations": combos, "reassessed": True}


def _values(fixed, spec) -> list[float]:
    """Values of `spec`'s free elements in `fixed` (the same effects, every value fixed)."""
    out = []
    for e in spec.free:
        v = fixed.effects[e.effect][e.param]["value"]
        out.append(np.atleast_1d(v)[e.index])
    return out


def family(name: str) -> str:
    return name.split("[")[0]


def table(cases: list[dict]) -> list[dict]:
    """Per parameter (family) and setup: elements, flagged, 2-sigma coverage of the rest, and of Phi*'s sigma."""
    out = {}
    for c in cases:
        for r in c["elements"]:
            k = (c["setup"], family(r["element"]))
            d = out.setdefault(k, {"setup": k[0], "parameter": k[1], "n": 0, "flagged": 0, "covered": 0,
                                   "phi_covered": 0})
            d["n"] += 1
            d["flagged"] += r["flagged"]
            d["covered"] += (not r["flagged"]) and abs(r["z"]) <= 2.0
            d["phi_covered"] += abs(r["z_phi"]) <= 2.0
        for cb in c["combinations"]:
            k = (c["setup"], "combination")
            d = out.setdefault(k, {"setup": k[0], "parameter": "identified combinations", "n": 0, "flagged": 0,
                                   "covered": 0, "phi_covered": None})
            d["n"] += 1
            d["covered"] += abs(cb["z"]) <= 2.0
    for d in out.values():
        d["honest"] = (d["flagged"] + d["covered"]) / d["n"]
    return list(out.values())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", type=int, default=4, help="cases per setup")
    ap.add_argument("--setups", nargs="*", default=list(SETUPS))
    ap.add_argument("--dev", action="store_true", help="the development seeds 0-3 instead of the benchmark's")
    ap.add_argument("--reassess", action="store_true", help="recompute the uncertainty of results/coverage.json's "
                    "cases at their recorded estimates with the current code (identify is not re-run)")
    args = ap.parse_args()
    commands = {"door": make_demo(DemoConfig()), "arm": stand_in_command(get_task("arm"))}
    first = 0 if args.dev else 200
    cases = []
    if args.reassess:
        import json

        from _common import RESULTS

        cases = [reassess(c, commands) for c in json.loads((RESULTS / "coverage.json").read_text())["cases"]]
    for setup in args.setups if not args.reassess else []:
        for s in range(args.cases if not args.dev else min(args.cases, 4)):
            c = case(setup, first + s, commands)
            cases.append(c)
            write_json("coverage_partial", {"cases": cases})  # a long run keeps what it has
            bad = [f"{r['element']} (z {r['z']:+.1f})" for r in c["elements"] if not r["flagged"] and abs(r["z"]) > 2]
            print(f"{setup:12s} seed {c['seed']:3d}: identify {c['identify_s']:.0f} s, flagged "
                  f"{sum(r['flagged'] for r in c['elements'])}/{len(c['elements'])}, outside 2 sigma: "
                  f"{', '.join(bad) or '-'}; combinations "
                  + ("; ".join(f"{cb['text']} (truth {cb['truth']:.4g})" for cb in c["combinations"]) or "-"),
                  flush=True)
    rows = table(cases)
    print(f"\n{'setup':12s} {'parameter':28s} {'n':>3s} {'flagged':>7s} {'covered':>7s} {'honest':>6s} {'Phi* 2σ':>7s}")
    for d in rows:
        phi = f"{d['phi_covered'] / d['n']:.0%}" if d["phi_covered"] is not None else "-"
        print(f"{d['setup']:12s} {d['parameter']:28s} {d['n']:3d} {d['flagged']:7d} {d['covered']:7d} "
              f"{d['honest']:6.0%} {phi:>7s}")
    el = [r for c in cases for r in c["elements"]]
    honest = sum(r["flagged"] or abs(r["z"]) <= 2 for r in el) / len(el)
    print(f"\nall elements: {honest:.1%} flagged or within 2 sigma (target >= 90 %); Phi*'s spread alone: "
          f"{sum(abs(r['z_phi']) <= 2 for r in el) / len(el):.1%}; load average {os.getloadavg()}")
    name = "coverage_dev" if args.dev else "coverage_reassessed" if args.reassess else "coverage"
    if not args.reassess and args.setups != list(SETUPS):  # a share of the setups keeps the full record
        name += "_" + "_".join(s.replace("+", "_") for s in args.setups)
    write_json(name, {"cases": cases, "table": rows, "honest": honest, "environment": environment()})


if __name__ == "__main__":
    main()
