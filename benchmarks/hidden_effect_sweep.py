"""Size sweep of the hidden-effect suite (issue 17, item 8): every catalogued effect of a task at
three sizes, from both routes, several seeds.

Sizes are set by RMSE, not by value: for each effect the stand-in's noiseless torques are
simulated (one batch) with the effect at a log grid of multiples of its catalogue spread, and the
multiples that move the torques by 3, 10 and 30 noise floors (the task's torque noise) are
interpolated. A multi-element effect (per joint) gets the same multiple on every element; its
sign follows a fixed pattern (+, -, +, ...) for effects that are not one-sided.
Routes: `plain` diagnoses the plain spec at its prior; `identified` first fits the plain spec
(least squares, as identify's warm start) and diagnoses that spec with narrow sigmas, as
`identify --out` writes it. "found" = the hidden effect ranks first or tied first; "closed" =
its refit (the effect added and the spec re-identified) leaves <= 1.3x the noise floor.

Run:  python benchmarks/hidden_effect_sweep.py --quick     (the subset below, ~8 min on 2 cores)
      python benchmarks/hidden_effect_sweep.py             (full: door 12 + arm 6 effects x 3 sizes x
                                                            2 routes x 3 seeds = 324 diagnoses,
                                                            ~45 s each: about 4 h on 2 cores)
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _common import environment, write_json

from realgap.gap.diagnose import candidates, diagnose
from realgap.gap.leastsq import map_fit
from realgap.gap.reality import Reality, reality_spec
from realgap.gap.sensitivity import noise_floor
from realgap.sim.modes import comparison_mode
from realgap.spec import add_effect, plain_spec, with_values

SIZES = (3.0, 10.0, 30.0)  # target RMSE of the effect alone, in noise floors
GRID = np.geomspace(0.5, 400.0, 18)  # multiples of the catalogue spread tried when sizing
QUICK = {"door": (["hinge_spring", "sensor_delay", "joint_friction"], (10.0,), (0,)),
         "arm": (["payload", "joint_damping"], (10.0,), (0,))}
VARIANT = {"door": "plain", "arm": "arm"}


def _command(task: str):
    if task == "arm":
        from realgap.sim.excitation import ExcitationConfig, make_excitation
        from realgap.sim.scene import load_model

        return make_excitation(load_model("arm"), ExcitationConfig())
    from realgap.sim.demo import DemoConfig, make_demo

    return make_demo(DemoConfig())


def _direction(spec, effect: str) -> np.ndarray:
    """Per free element of `effect`: the sign of the hidden change (one-sided effects go up)."""
    out = []
    for e in spec.free:
        if e.effect == effect:
            one_sided = e.mean - e.lower < 1e-9
            out.append(1.0 if one_sided or e.index % 2 == 0 else -1.0)
    return np.array(out)


def size_values(task: str, effect: str, m_probe, sizes=SIZES) -> list[list[str]]:
    """`--effect` assignments giving the effect's RMSE about `sizes` noise floors (see module doc)."""
    base = reality_spec(VARIANT[task])
    spec = add_effect(base, effect)
    mode = comparison_mode(m_probe)
    sim = mode.simulator(spec)
    try:
        own = np.array([e.effect == effect for e in spec.free])
        sd = spec.std()
        d = _direction(spec, effect)
        X = np.repeat(spec.mean()[None], len(GRID) + 1, 0)
        lo, hi = spec.bounds()
        X[1:, own] = np.clip(X[0, own] + GRID[:, None] * sd[own] * d, lo[own], hi[own])
        S = sim.simulate(X)[mode.fit]
    finally:
        sim.close()
    rms = np.sqrt(((S[1:] - S[0]) ** 2).mean(axis=(1, 2)))
    floor = float(min(s.noise for s in spec.task_def.groups if s.name == mode.fit))
    out = []
    for k in sizes:
        a = float(np.interp(np.log(k * floor), np.log(np.maximum.accumulate(rms) + 1e-12), np.log(GRID)))
        x = X[0].copy()
        x[own] = np.clip(x[own] + np.exp(a) * sd[own] * d, lo[own], hi[own])
        vals = spec.values(x)[effect]
        out.append([f"{effect}.{p}={','.join(f'{v:.6g}' for v in np.atleast_1d(arr))}" for p, arr in vals.items()
                    if any(e.param == p and e.free for e in spec.free if e.effect == effect)])
    return out


def identified(spec, m):
    mode = comparison_mode(m)
    rep = mode.simulator(spec)
    try:
        x, _, _ = map_fit(rep, mode.observed.y.mean(axis=0), noise_floor(mode.observed.y), iters=6, group=mode.fit)
    finally:
        rep.close()
    return spec.with_distribution(x, np.diag((0.05 * spec.std()) ** 2))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--tasks", nargs="*", default=["door", "arm"])
    args = ap.parse_args()
    rows = []
    for task in args.tasks:
        cmd = _command(task)
        probe = Reality(reality_spec(VARIANT[task]), seed=0).measure(cmd, n_trials=2)
        plain = plain_spec(task)
        effects, sizes, seeds = QUICK[task] if args.quick else (candidates(plain), SIZES, (0, 1, 2))
        for effect in effects:
            for size, hidden in zip(sizes, size_values(task, effect, probe, sizes)):
                for seed in seeds:
                    m = Reality(with_values(reality_spec(VARIANT[task]), hidden), seed=100 + seed).measure(cmd, n_trials=10)
                    routes = {"plain": plain}
                    if plain.free:
                        routes["identified"] = identified(plain, m)
                    for route, spec in routes.items():
                        t0 = time.perf_counter()
                        d = diagnose(spec, m)
                        dt = time.perf_counter() - t0
                        top = d["ranking"][0]
                        mine = next(e for e in d["ranking"] if e["effect"] == effect)
                        row = {"task": task, "effect": effect, "size": size, "hidden": hidden, "seed": seed,
                               "route": route, "rmse": d["rmse"], "noise_floor": d["noise_floor"],
                               "top": top["effect"], "ties": top["ties"],
                               "found": top["effect"] == effect or effect in top["ties"],
                               "closed": mine["rmse_after"] <= 1.3 * d["noise_floor"],
                               "rmse_after": mine["rmse_after"], "linear_first": d["linear_first"],
                               "verdict": d["verdict"], "seconds": dt}
                        rows.append(row)
                        print(f"{task:4s} {effect:15s} {size:4.0f}x seed {seed} {route:10s} rmse {d['rmse'] / d['noise_floor']:5.1f}x "
                              f"top {top['effect']:15s} {'OK ' if row['found'] else 'MISS'} after "
                              f"{mine['rmse_after'] / d['noise_floor']:.2f}x  linear-first {d['linear_first']}  "
                              f"{d['verdict']:11s} {dt:.0f} s", flush=True)
    found = np.mean([r["found"] for r in rows])
    closed = np.mean([r["closed"] for r in rows])
    print(f"\nfound {found:.0%}, closed {closed:.0%} of {len(rows)} diagnoses (targets >= 90 % each); "
          f"diagnose {np.median([r['seconds'] for r in rows]):.0f} s median")
    write_json("hidden_effect_sweep_quick" if args.quick else "hidden_effect_sweep",
               {"rows": rows, "found": found, "closed": closed, "environment": environment()})


if __name__ == "__main__":
    main()
