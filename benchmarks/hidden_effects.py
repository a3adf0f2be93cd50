"""The hidden-effect suite: does `diagnose` name the effect hidden in reality, and does adding it
close the gap? Also the time of compare + diagnose on 10 trials x 5 s at 1 kHz.

Each case hides catalogued effects in the 'plain' reality (the plain model's parameters at hidden
values), measures 10 trials of the default demonstration, and diagnoses the plain spec.
For pairs, the loop runs twice: diagnose, add the leader, diagnose again.
Run:  python benchmarks/hidden_effects.py [--only NAME ...]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _common import write_json

from realgap.gap.compare import compare
from realgap.gap.diagnose import diagnose
from realgap.gap.reality import Reality, reality_spec
from realgap.spec import add_effect, plain_spec, with_values
from realgap.sim.demo import DemoConfig, make_demo

# sizes chosen so that each raises the plain model's RMSE well above the noise floor
SINGLE = {
    "hinge_spring": ["hinge_spring.stiffness=1.0"],
    "hinge_friction": ["hinge_friction=0.3"],
    "joint_friction": ["joint_friction=0.5"],
    "joint_stribeck": ["joint_stribeck.frictionloss=0.5", "joint_stribeck.timeconst=0.08"],
    "joint_armature": ["joint_armature=0.4"],
    "link_mass": ["link_mass=5.3,0.65,3.23,4.3,1.23,1.67,0.74"],
    "payload": ["payload=0.4"],
    "sensor_bias": ["sensor_bias=0.3"],
    "sensor_gain": ["sensor_gain=1.05"],
    "sensor_delay": ["sensor_delay=0.005"],
    "backlash": ["backlash=0.01"],
}
PAIRS = [("hinge_spring", "payload"), ("sensor_bias", "hinge_friction")]


def run_case(cmd, hidden: list[str], seed: int) -> tuple[dict, float, float]:
    m = Reality(with_values(reality_spec("plain"), hidden), seed=seed).measure(cmd, n_trials=10)
    t0 = time.perf_counter()
    c = compare(plain_spec("door"), m)
    d = diagnose(plain_spec("door"), m)
    return d, c["rmse"], time.perf_counter() - t0, m


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", nargs="*", default=None)
    args = ap.parse_args()
    cmd = make_demo(DemoConfig())
    rows, first = [], 0
    for k, (name, hidden) in enumerate(SINGLE.items()):
        if args.only and name not in args.only:
            continue
        d, _, dt, _ = run_case(cmd, hidden, seed=10 + k)
        rmse0 = d["rmse"]  # of the group that gave the answer (torques, or e.g. joint positions for backlash)
        top = d["ranking"][0]
        ok = top["effect"] == name or name in top.get("ties", [])
        first += ok
        rows.append({"hidden": name, "group": d.get("group"), "rmse": rmse0, "noise_floor": d["noise_floor"], "top": top["effect"],
                     "ties": top.get("ties", []), "found": ok, "rmse_after": top["rmse_after"],
                     "verdict": d["verdict"], "seconds": dt})
        print(f"{name:16s} {d.get('group', '')} rmse {rmse0:.4g} ({rmse0 / d['noise_floor']:.1f}x floor)  top {top['effect']:16s} "
              f"{'OK ' if ok else 'MISS'} after {top['rmse_after']:.4f} ({top['rmse_after'] / d['noise_floor']:.2f}x)  "
              f"{d['verdict']:11s} compare+diagnose {dt:.1f} s")
    pairs = []
    for a, b in PAIRS if not args.only else []:
        m = Reality(with_values(reality_spec("plain"), SINGLE[a] + SINGLE[b]), seed=99).measure(cmd, n_trials=10)
        spec, found = plain_spec("door"), []
        for _ in range(2):
            d = diagnose(spec, m)
            lead = d["ranking"][0]["effect"]
            if lead == "current_parameters" or d["verdict"] == "noise":
                break
            found.append(lead)
            spec = add_effect(spec, lead)
        d = diagnose(spec, m)
        pairs.append({"hidden": [a, b], "found": found, "final_rmse": d["ranking"][0]["rmse_after"],
                      "noise_floor": d["noise_floor"], "verdict": d["verdict"]})
        print(f"pair {a}+{b}: found {found}; final {d['ranking'][0]['rmse_after']:.4f} "
              f"({d['ranking'][0]['rmse_after'] / d['noise_floor']:.2f}x floor), verdict {d['verdict']}")
    if rows:
        print(f"\nhidden effect ranked first (or tied first): {first}/{len(rows)} = {first / len(rows):.0%} (target >= 90 %)")
    # a partial run (--only) must not overwrite the record of the full suite
    write_json("hidden_effects" if not args.only else "hidden_effects_partial", {"single": rows, "pairs": pairs})


if __name__ == "__main__":
    main()
