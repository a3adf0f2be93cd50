"""Size sweep of the hidden-effect suite (issue 17, item 8): every catalogued effect of a task at
three sizes, from both routes; three-effect mixtures; realities outside the catalogue.

Sizes are set by RMSE, not by value: for each effect the reality's noiseless signals are
simulated (one batch) with the effect at a log grid of multiples of its catalogue spread, and the
multiples that move a measured group by 3, 10 and 30 of its noise floors (the task's sensor noise;
the group the effect shows most in: torques, or the joint positions for backlash) are
interpolated. A multi-element effect (per joint) gets the same multiple on every element; its
sign follows a fixed pattern (+, -, +, ...) for effects that are not one-sided. Where the
catalogue's bound stops an effect short of a size, the row records the size reached
(`effect_size`).
Routes: `plain` diagnoses the plain spec at its prior; `identified` first fits the plain spec
(least squares, as identify's warm start) and diagnoses that spec with narrow sigmas, as
`identify --out` writes it (the arm's plain spec has no free parameter: one route).
"found" = the hidden effect ranks first or tied first; "closed" = its refit in the screen (the
effect added and every parameter of the spec refitted with it by Levenberg-Marquardt) leaves
<= 1.3x the noise floor of the group that answered.
Mixtures: three effects drawn at random (numpy seed MIX_SEED) from the task's candidates, each at
10x; the loop diagnoses, adds the leader, re-identifies, up to 4 times; "all added" = every
hidden effect (or a tied twin) added; a twin added in an effect's place must come with a drift
warning. Outside the catalogue: gravity tilted 3 deg, the door hinge's axis tilted 5 deg, a
cogging ripple 0.3 sin(40 q2) N·m on joint 2's torque; the verdict must be `unexplained` and
the explanation must say the cause may lie outside the catalogue.

Profiles (`--profile`):
  quick   hinge_spring, sensor_delay, joint_friction (door), payload, joint_damping (arm) at 10x,
          seed 0: about 8 min on 2 cores
  fit     every effect x 3 sizes x both routes, mixtures and outside cases, 1 seed, 5 trials,
          the door demonstration shortened to 3.4 s (approach 0.6 s, pull 1.8 s; the arm's
          excitation stays 5 s): door 72 + arm 24 single-effect diagnoses, about 35 s each on
          the door under load: ~1.5 h on 2 cores
  full    the same with 3 seeds, 10 trials x the default 5 s demonstration: ~3x the cases at
          ~1.5x the time each: about 7 h on 2 cores
Run:  python benchmarks/hidden_effect_sweep.py --profile fit [--tasks door arm] [--parts single mix outside]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import time

import numpy as np
from _common import environment, write_json

from realgap.gap.compare import compare
from realgap.gap.diagnose import EXPLAINED_OK, candidates, diagnose
from realgap.gap.loop import close_gap, refit
from realgap.gap.reality import Reality, reality_spec
from realgap.sim.modes import comparison_mode
from realgap.spec import add_effect, plain_spec, with_values

SIZES = (3.0, 10.0, 30.0)  # target RMSE of the effect alone, in noise floors
GRID = np.geomspace(0.01, 1000.0, 31)  # multiples of the catalogue spread tried when sizing
VARIANT = {"door": "plain", "arm": "arm"}
MIX_SEED, N_MIX, MIX_SIZE, MIX_STEPS = 0, 3, 10.0, 4
PROFILES = {
    "quick": dict(effects={"door": ["hinge_spring", "sensor_delay", "joint_friction"], "arm": ["payload", "joint_damping"]},
                  sizes=(10.0,), seeds=(0,), trials=10, short=False, mixtures=0, outside=False),
    "fit": dict(effects=None, sizes=SIZES, seeds=(0,), trials=5, short=True, mixtures=N_MIX, outside=True),
    "full": dict(effects=None, sizes=SIZES, seeds=(0, 1, 2), trials=10, short=False, mixtures=N_MIX, outside=True),
}


def _command(task: str, short: bool = False):
    if task == "arm":
        from realgap.sim.excitation import ExcitationConfig, make_excitation
        from realgap.sim.scene import load_model

        return make_excitation(load_model("arm"), ExcitationConfig())
    from realgap.sim.demo import DemoConfig, make_demo

    return make_demo(DemoConfig(approach=0.6, pull=1.8) if short else DemoConfig())


def _direction(spec, effect: str) -> np.ndarray:
    """Per free element of `effect`: the sign of the hidden change (one-sided effects go up)."""
    out = []
    for e in spec.free:
        if e.effect == effect:
            one_sided = e.mean - e.lower < 1e-9
            out.append(1.0 if one_sided or e.index % 2 == 0 else -1.0)
    return np.array(out)


def size_values(task: str, effect: str, m_probe, sizes=SIZES) -> list[tuple[list[str], float]]:
    """(`--effect` assignments, size reached in noise floors) per target size (see module doc)."""
    base = reality_spec(VARIANT[task])
    spec = add_effect(base, effect)
    mode = comparison_mode(m_probe)
    sim = mode.simulator(spec)
    own = np.array([e.effect == effect for e in spec.free])
    sd, d, (lo, hi) = spec.std(), _direction(spec, effect), spec.bounds()

    def rows(mult):
        X = np.repeat(spec.mean()[None], len(mult), 0)
        X[:, own] = np.clip(X[:, own] + np.asarray(mult)[:, None] * sd[own] * d, lo[own], hi[own])
        return X

    def ratios(X):  # per measured group and row: the RMS change in the group's own noise floors
        S = sim.simulate(np.vstack([spec.mean()[None], X]))
        floors = {g.name: g.noise for g in spec.task_def.groups if g.kind == "measured" and g.name in S}
        return {g: np.sqrt(((S[g][1:] - S[g][0]) ** 2).mean(axis=(1, 2))) / f for g, f in floors.items()}

    try:
        grid = ratios(rows(GRID))
        # the fitted group (torques), unless the effect cannot reach the smallest size there (backlash)
        group = mode.fit if grid[mode.fit].max() >= min(sizes) else max(grid, key=lambda g: grid[g].max())
        ratio = lambda X: ratios(X)[group]  # noqa: E731
        r = np.maximum.accumulate(grid[group])
        mult = [float(np.exp(np.interp(np.log(k), np.log(r + 1e-12), np.log(GRID)))) for k in sizes]
        reached = ratio(rows(mult))
        out = []
        for a, X, k in zip(mult, rows(mult), reached):
            vals = spec.values(X)[effect]
            out.append(([f"{effect}.{p}={','.join(f'{v:.6g}' for v in np.atleast_1d(arr))}" for p, arr in vals.items()
                         if any(e.param == p for e in spec.free if e.effect == effect)], float(k)))
        return out
    finally:
        sim.close()


class Sweep:
    def __init__(self, profile: str, name: str):
        self.p, self.name = PROFILES[profile], name
        self.rows, self.mixtures, self.outside, self.t0 = [], [], [], time.perf_counter()

    def save(self):
        write_json(self.name, {"rows": self.rows, "mixtures": self.mixtures, "outside": self.outside,
                               "summary": summary(self.rows, self.mixtures, self.outside), "environment": environment(),
                               "wall_s": time.perf_counter() - self.t0})

    def single(self, task, cmd, probe):
        plain = plain_spec(task)
        for effect in self.p["effects"][task] if self.p["effects"] else candidates(plain):
            for size, (hidden, reached) in zip(self.p["sizes"], size_values(task, effect, probe, self.p["sizes"])):
                for seed in self.p["seeds"]:
                    m = Reality(with_values(reality_spec(VARIANT[task]), hidden), seed=100 + seed).measure(
                        cmd, n_trials=self.p["trials"])
                    routes = {"plain": plain} | ({"identified": refit(plain, m)} if plain.free else {})
                    for route, spec in routes.items():
                        if route not in self.p.get("routes", routes):
                            continue
                        t0 = time.perf_counter()
                        d = diagnose(spec, m)
                        dt = time.perf_counter() - t0
                        top = d["ranking"][0]
                        mine = next(e for e in d["ranking"] if e["effect"] == effect)
                        row = {"task": task, "effect": effect, "size": size, "effect_size": reached, "hidden": hidden,
                               "trials": self.p["trials"], "short": self.p["short"],
                               "seed": seed, "route": route, "group": d["group"], "rmse": d["rmse"],
                               "noise_floor": d["noise_floor"], "top": top["effect"], "ties": top["ties"],
                               "found": top["effect"] == effect or effect in top["ties"],
                               "closed": mine["rmse_after"] <= EXPLAINED_OK * d["noise_floor"],
                               "rmse_after": mine["rmse_after"], "top_rmse_after": top["rmse_after"],
                               "linear_first": d["linear_first"], "verdict": d["verdict"],
                               "drift": [x["text"] for x in d["drift"]], "seconds": dt}
                        self.rows.append(row)
                        self.save()
                        print(f"{task:4s} {effect:15s} {size:4.0f}x (reached {reached:5.1f}x) seed {seed} {route:10s} "
                              f"{d['group']:3s} rmse {d['rmse'] / d['noise_floor']:5.1f}x top {top['effect']:15s} "
                              f"{'OK ' if row['found'] else 'MISS'} after {mine['rmse_after'] / d['noise_floor']:.2f}x "
                              f"{d['verdict']:11s} {dt:.0f} s", flush=True)

    def mixture(self, task, cmd, probe):
        mix_seed = self.p.get("mix_seed", MIX_SEED)
        rng = np.random.default_rng(mix_seed)
        pool = candidates(plain_spec(task))
        for k in range(self.p["mixtures"]):
            effects = sorted(rng.choice(pool, 3, replace=False).tolist())
            if self.p.get("mixes") is not None and k not in self.p["mixes"]:
                continue  # drawn all the same: mixture k is the same three effects in every share
            hidden = sum((size_values(task, e, probe, (MIX_SIZE,))[0][0] for e in effects), [])
            for seed in self.p["seeds"]:
                m = Reality(with_values(reality_spec(VARIANT[task]), hidden), seed=200 + 10 * k + seed + 1000 * mix_seed).measure(
                    cmd, n_trials=self.p["trials"])
                t0 = time.perf_counter()
                res = close_gap(plain_spec(task), m, steps=MIX_STEPS)
                steps, added = [x.as_dict() for x in res.steps], res.added
                found = [e for e in effects if e in added or any(e in s["ties"] for s in steps if s["leader"] in added)]
                # hidden effects an added one reproduces exactly (a payload inside link_inertia): no data can add them
                cat = plain_spec(task).catalogue
                within = [e for e in effects if e not in found and any(e in cat[a].contains for a in added)]
                twins = [a for a in added if a not in effects]
                warned = all(any(s["drift"] for s in steps if s["leader"] == t and s["action"] in ("add", "swap"))
                             for t in twins)
                row = {"task": task, "hidden_effects": effects, "hidden": hidden, "seed": seed, "mix_seed": mix_seed,
                       "added": added,
                       "found": found, "all_added": len(found) == 3, "nested": within,
                       "all_covered": len(found) + len(within) == 3, "twins": twins, "twins_warned": warned,
                       # the final model against every measured group's own floor (a swap trial's step is another model's)
                       "final_verdict": next(s["verdict"] for s in reversed(steps) if s["action"] in ("add", "stop")),
                       "final_groups": {g: v["ratio"] for g, v in compare(res.spec, m)["groups"].items()},
                       "steps": steps, "seconds": time.perf_counter() - t0}
                row["final_rmse_ratio"] = row["final_groups"][comparison_mode(m).fit]
                self.mixtures.append(row)
                self.save()
                print(f"{task:4s} mixture {'+'.join(effects)} seed {seed}: added {added}, found {len(found)}/3, "
                      f"twins {twins} (warned {warned}), final {steps[-1]['verdict']} "
                      f"{row['final_rmse_ratio']:.2f}x, {row['seconds']:.0f} s", flush=True)

    def outside_catalogue(self, task, cmd):
        plain = plain_spec(task)
        for case, change in OUTSIDE[task].items():
            for seed in self.p["seeds"]:
                with change() as after:
                    m = Reality(reality_spec(VARIANT[task]), seed=300 + seed).measure(cmd, n_trials=self.p["trials"])
                after(m)
                routes = {"plain": plain} | ({"identified": refit(plain, m)} if plain.free else {})
                for route, spec in routes.items():
                    if route not in self.p.get("routes", routes):
                        continue
                    t0 = time.perf_counter()
                    d = diagnose(spec, m)
                    ok = d["verdict"] == "unexplained" and "outside the catalogue" in d["explanation"]
                    row = {"task": task, "case": case, "seed": seed, "route": route, "verdict": d["verdict"],
                           "says_outside": "outside the catalogue" in d["explanation"], "ok": ok,
                           "rmse": d["rmse"], "noise_floor": d["noise_floor"], "best": d["ranking"][0]["effect"],
                           "best_rmse_after": d["ranking"][0]["rmse_after"], "explanation": d["explanation"],
                           "seconds": time.perf_counter() - t0}
                    self.outside.append(row)
                    self.save()
                    print(f"{task:4s} outside {case:18s} {route:10s} {'OK ' if ok else 'MISS'} {d['verdict']:11s} "
                          f"rmse {d['rmse'] / d['noise_floor']:.1f}x best {row['best']} "
                          f"{row['best_rmse_after'] / d['noise_floor']:.2f}x", flush=True)


@contextlib.contextmanager
def _scene(change):
    """The reality's scene altered by change(model) while measuring (the models it loads)."""
    import realgap.gap.reality as reality
    import realgap.sim.replay as replay

    orig = replay.load_model

    def load(task):
        m = orig(task)
        change(m)
        return m

    replay.load_model = reality.load_model = load
    try:
        yield lambda m: None
    finally:
        replay.load_model = reality.load_model = orig


def _gravity_tilt(model, deg=3.0):
    a = np.deg2rad(deg)
    model.opt.gravity[:] = [9.81 * np.sin(a), 0.0, -9.81 * np.cos(a)]


def _hinge_tilt(model, deg=5.0):
    a = np.deg2rad(deg)
    model.jnt_axis[model.joint("door_hinge").id] = [np.sin(a), 0.0, np.cos(a)]


@contextlib.contextmanager
def _ripple(amp=0.3, k=40.0):
    """Cogging-like torque ripple on joint 2, periodic in its position (added to the measured torque)."""
    def after(m):
        m.data["tau2"] = m.data["tau2"] + amp * np.sin(k * m.data["q2"].to_numpy())
    yield after


OUTSIDE = {
    "door": {"gravity_tilt_3deg": lambda: _scene(_gravity_tilt), "hinge_axis_tilt_5deg": lambda: _scene(_hinge_tilt),
             "cogging_ripple_joint2": _ripple},
    "arm": {"gravity_tilt_3deg": lambda: _scene(_gravity_tilt), "cogging_ripple_joint2": _ripple},
}


def summary(rows, mixtures, outside) -> dict:
    """The issue's criteria: per size and route, found and closed shares; mixtures; outside cases."""
    out = {}
    for size in sorted({r["size"] for r in rows}):
        for route in ("plain", "identified"):
            sel = [r for r in rows if r["size"] == size and (r["route"] == route or (route == "identified" and r["task"] == "arm"))]
            if sel:
                out[f"{size:g}x/{route}"] = {"n": len(sel), "found": float(np.mean([r["found"] for r in sel])),
                                             "closed": float(np.mean([r["closed"] for r in sel]))}
    if mixtures:
        out["mixtures"] = {"n": len(mixtures), "all_added": float(np.mean([r["all_added"] for r in mixtures])),
                           "all_added_or_nested": float(np.mean([r.get("all_covered", r["all_added"]) for r in mixtures])),
                           "twin_without_warning": int(sum(not r["twins_warned"] for r in mixtures))}
    if outside:
        out["outside"] = {"n": len(outside), "ok": float(np.mean([r["ok"] for r in outside]))}
    return out


def merge(names: list[str]) -> dict:
    """Shares of a sweep run side by side (`--tag`), as one record: rows, mixtures, outside cases."""
    import json

    from _common import RESULTS

    parts = [json.loads((RESULTS / f"{n}.json").read_text()) for n in names]
    keys = {"rows": ("task", "effect", "size", "seed", "route"), "mixtures": ("task", "hidden_effects", "seed", "mix_seed"),
            "outside": ("task", "case", "seed", "route")}
    out = {}
    for k, key in keys.items():  # a later share's case replaces an earlier one's (a re-run after a fix)
        cases = {}
        for p in parts:
            for x in p.get(k, []):
                cases[tuple(str(x.get(f, MIX_SEED) if f == "mix_seed" else x[f]) for f in key)] = x
        out[k] = list(cases.values())
    return {**out, "summary": summary(out["rows"], out["mixtures"], out["outside"]), "merged_from": names,
            "environment": environment()}


def reidentify(rec: dict) -> None:
    """Rows whose screen refit left > 1.3x the floor: the effect added to the route's spec and the spec
    identified as `identified` does (identify itself in inverse dynamics), the measurement re-made from
    its seed; `closed` then holds if either brings the error within 1.3x (`rmse_identified`)."""
    for r in rec["rows"]:
        if r["closed"] or "rmse_identified" in r:
            continue
        task = r["task"]
        m = Reality(with_values(reality_spec(VARIANT[task]), r["hidden"]), seed=100 + r["seed"]).measure(
            _command(task, r.get("short", task == "door")), n_trials=r.get("trials", 5))
        spec = add_effect(plain_spec(task), r["effect"])
        fit = refit(spec, m)
        mode = comparison_mode(m)
        rep = mode.simulator(fit)
        try:
            s = rep.simulate(fit.mean()[None])[r["group"]][0]
        finally:
            rep.close()
        r["rmse_identified"] = float(np.sqrt(((mode.observed.signals[r["group"]] - s[None]) ** 2).mean()))
        r["closed_by_screen"] = r["closed"]
        r["closed"] = r["rmse_identified"] <= EXPLAINED_OK * r["noise_floor"]
        print(f"{task} {r['effect']} {r['size']:g}x {r['route']}: screen refit {r['rmse_after'] / r['noise_floor']:.2f}x, "
              f"identified {r['rmse_identified'] / r['noise_floor']:.2f}x", flush=True)


def markdown(rec: dict) -> str:
    """The README's tables: per task, size and route, found / closed; mixtures; outside cases."""
    lines = ["| task | size | route | n | found first (or tied) | closed ≤ 1.3× | misses |", "|---|---|---|---|---|---|---|"]
    rows = rec["rows"]
    for task in ("door", "arm"):
        for size in sorted({r["size"] for r in rows if r["task"] == task}):
            for route in ("plain", "identified"):
                sel = [r for r in rows if r["task"] == task and r["size"] == size and r["route"] == route]
                if not sel:
                    continue
                miss = [f"{r['effect']} ({'top ' + r['top'] if not r['found'] else ''}"
                        f"{', ' if not r['found'] and not r['closed'] else ''}"
                        f"{'left ' + format(r['rmse_after'] / r['noise_floor'], '.2f') + '×' if not r['closed'] else ''})"
                        for r in sel if not (r["found"] and r["closed"])]
                lines.append(f"| {task} | {size:g}× | {route} | {len(sel)} | {sum(r['found'] for r in sel)} | "
                             f"{sum(r['closed'] for r in sel)} | {'; '.join(miss) or '–'} |")
    if rec["mixtures"]:
        lines += ["", "| task | hidden | added (in order) | all three | twins (drift warned) | final |", "|---|---|---|---|---|---|"]
        for m in rec["mixtures"]:
            lines.append(f"| {m['task']} | {' + '.join(m['hidden_effects'])} | {', '.join(m['added'])} | "
                         f"{'yes' if m['all_added'] else 'no (' + str(len(m['found'])) + '/3)'}"
                         f"{'; ' + ', '.join(m['nested']) + ' nested in an added effect' if m.get('nested') else ''} | "
                         f"{', '.join(m['twins']) or '–'}{' (yes)' if m['twins'] and m['twins_warned'] else ''} | "
                         f"{m['final_verdict']} {m['final_rmse_ratio']:.2f}× |")
    if rec["outside"]:
        lines += ["", "| task | outside the catalogue | route | verdict | says so | best refit |", "|---|---|---|---|---|---|"]
        for o in rec["outside"]:
            lines.append(f"| {o['task']} | {o['case']} | {o['route']} | {o['verdict']} | {'yes' if o['says_outside'] else 'no'} | "
                         f"{o['best']} {o['best_rmse_after'] / o['noise_floor']:.2f}× |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--profile", choices=list(PROFILES), default="fit")
    ap.add_argument("--quick", action="store_true", help="= --profile quick")
    ap.add_argument("--tasks", nargs="*", default=["arm", "door"])
    ap.add_argument("--parts", nargs="*", default=["single", "outside", "mix"])
    ap.add_argument("--effects", nargs="*", default=None, help="only these single effects (a share of the sweep)")
    ap.add_argument("--sizes", nargs="*", type=float, default=None, help="only these sizes (a share of the sweep)")
    ap.add_argument("--routes", nargs="*", default=None, help="only these routes (plain, identified) of the single effects")
    ap.add_argument("--seeds", nargs="*", type=int, default=None, help="these seeds instead of the profile's "
                    "(reality seeds 100 + s for single effects; fit profile: 0)")
    ap.add_argument("--mixes", nargs="*", type=int, default=None, help="only these mixtures (0-based; a share)")
    ap.add_argument("--mix-seed", type=int, default=MIX_SEED, help="numpy seed of the mixtures' draw (default 0; "
                    "another draws a fresh set: cases no fix was developed on)")
    ap.add_argument("--tag", default="", help="suffix of the results file (shares run side by side)")
    ap.add_argument("--reidentify", action="store_true", help="with --merge: identify the rows the screen's refit "
                    "left above 1.3x (see `reidentify`)")
    ap.add_argument("--merge", nargs="*", default=None, help="results files (names without .json) to merge into "
                    "hidden_effect_sweep_<profile>_merged.json and print as Markdown tables; nothing is run")
    args = ap.parse_args()
    profile = "quick" if args.quick else args.profile
    if args.merge:
        rec = merge(args.merge)
        if args.reidentify:
            reidentify(rec)
            rec["summary"] = summary(rec["rows"], rec["mixtures"], rec["outside"])
        write_json(f"hidden_effect_sweep_{profile}_merged", rec)
        print(markdown(rec), f"\n\n{rec['summary']}")
        return
    sw = Sweep(profile, f"hidden_effect_sweep_{profile}" + (f"_{args.tag}" if args.tag else ""))
    if args.sizes:
        sw.p = {**sw.p, "sizes": tuple(args.sizes)}
    if args.routes:
        sw.p = {**sw.p, "routes": tuple(args.routes)}
    if args.seeds is not None:
        sw.p = {**sw.p, "seeds": tuple(args.seeds)}
    if args.mixes is not None:
        sw.p = {**sw.p, "mixes": tuple(args.mixes)}
    sw.p = {**sw.p, "mix_seed": args.mix_seed}
    if args.effects:
        sw.p = {**sw.p, "effects": {t: [e for e in candidates(plain_spec(t)) if e in args.effects] for t in args.tasks}}
    for task in args.tasks:
        cmd = _command(task, sw.p["short"])
        probe = Reality(reality_spec(VARIANT[task]), seed=0).measure(cmd, n_trials=2)
        if "single" in args.parts:
            sw.single(task, cmd, probe)
        if "outside" in args.parts and sw.p["outside"]:
            sw.outside_catalogue(task, cmd)
        if "mix" in args.parts and sw.p["mixtures"]:
            sw.mixture(task, cmd, probe)
    sw.save()
    print(f"\n{summary(sw.rows, sw.mixtures, sw.outside)}\nwall {time.perf_counter() - sw.t0:.0f} s; "
          f"load average {os.getloadavg()}")


if __name__ == "__main__":
    main()
