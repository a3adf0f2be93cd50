"""Does the replay's start state bias the identification? The door's start angle from the whole rest
(`realgap.tasks.rest.rest_level`) against the first 0.1 s (the estimate it replaced).

Per noise seed, on the default door's demonstration + the designed `close_twist` (droid.measure's
noise and trials): the start angle's error under each estimate, Eq. 5.1 at the hidden values, and
the optimum a Levenberg-Marquardt polish reaches from the hidden values (POLISH iterations, every
element trusted): how far each mass and finger friction moves off its hidden value, in the polish's
calibrated sigma. An unbiased replay leaves the optimum within a few sigma of the truth.
Run:  python benchmarks/start_state.py [--seeds 0 1 2] [--threads 2] [--out start_state]
"""

from __future__ import annotations

import argparse
import copy

import numpy as np
from _common import droid_params, environment, load_spec, polish, write_json

from realgap.gap.cost import rmse_to_trials
from realgap.gap.design import command_with
from realgap.gap.reality import Noise, Reality, reality_spec
from realgap.sim.demo import DemoConfig, make_demo
from realgap.sim.replay import Command, Replayer

POLISH = 8
SHOWN = ("door_mass", "knob_mass", "finger_friction")


def one_seed(seed: int, p: dict, spec, threads: int) -> dict:
    mp = p["measure"]
    demo = make_demo(DemoConfig(start_pose=p["demo"]["start_pose"], open_angle_deg=p["demo"]["open_angle_deg"],
                                rate=p["demo"]["rate"]))
    hidden = reality_spec("door")
    reality = Reality(hidden, Noise(**mp["noise"]), seed=seed)
    m = Reality(hidden, Noise(**mp["noise"]), seed=seed + 1).measure(
        command_with(reality.measure(demo, n_trials=mp["n_trials"], nthread=threads), "close_twist"),
        n_trials=mp["n_trials"], nthread=threads)
    truth = reality.hidden_values()
    xt = np.array([float(truth[n]) for n in spec.free_names])
    new = Command.from_measurements(m)
    old = copy.deepcopy(new)
    old.start["door_hinge"] = max(0.0, float(m.array("door_angle")[:, :100, 0].mean()))
    tau = m.array("tau")
    out = {"seed": seed}
    for label, cmd in (("first_0.1s", old), ("whole_rest", new)):
        rep = Replayer(spec, cmd, nthread=threads)
        try:
            at_truth = float(rmse_to_trials(rep.simulate(xt[None])["tau"], tau).mean())
            x, u = polish(rep, tau, m.time(), xt, POLISH)
            at_opt = float(rmse_to_trials(rep.simulate(x[None])["tau"], tau).mean())
        finally:
            rep.close()
        off = {n: (float(x[k]) - xt[k]) / u["sigma"][n] for k, n in enumerate(spec.free_names) if n.startswith(SHOWN)}
        out[label] = {"start_angle": cmd.start["door_hinge"], "cost_at_hidden": at_truth, "cost_at_optimum": at_opt,
                      "off_sigmas": off, "max_abs_off": max(abs(v) for v in off.values())}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, nargs="*", default=[0, 1, 2])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="start_state")
    a = ap.parse_args()
    p = droid_params()
    spec, source = load_spec()
    rows = []
    for s in a.seeds:
        r = one_seed(1000 + 2 * s, p, spec, a.threads)
        rows.append(r)
        for label in ("first_0.1s", "whole_rest"):
            v = r[label]
            print(f"seed {s} {label:11s} start {v['start_angle']:+.2e} rad; polish from the hidden values moves "
                  f"masses and frictions up to {v['max_abs_off']:.1f} sigma (" +
                  ", ".join(f"{n.split('.')[0][:4]}{n[n.find('['):] if '[' in n else ''} {o:+.1f}" for n, o in v["off_sigmas"].items()) + ")")
    for label in ("first_0.1s", "whole_rest"):
        print(f"{label}: median of the largest move {np.median([r[label]['max_abs_off'] for r in rows]):.1f} sigma")
    write_json(a.out, {"spec": source, "rows": rows, "environment": environment()})


if __name__ == "__main__":
    main()
