"""The gap loop on a skin: does `diagnose` name the sensor effect hidden in a taxel sheet's
read-out, and does adding it bring the taxel RMSE to the noise floor?

Each case hides one catalogued skin effect (task taxel) in the stand-in's `skin` reality (the
plain model's read-out scale at a hidden value), measures the stand-in's indentations (4
indenters x 3 points, 4 repetitions) and diagnoses the plain spec. Seeds 1 and 2 (the plan's
points and the noise) are evaluation seeds: the test (tests/test_skin.py) uses seed 0 and other
sizes. Sizes raise the plain model's RMSE well above the noise floor (the size is the effect's,
not tuned on the outcome). The per-taxel gain is drawn log-normal (std 0.15) per seed.
Run:  python benchmarks/skin_effects.py [--only NAME ...] [--seeds 1 2] [--outside]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _common import write_json

from realgap.gap.diagnose import diagnose
from realgap.gap.reality import Noise, Reality, reality_spec
from realgap.spec import plain_spec, with_values
from realgap.tactile.gaploop import stand_in_plan

CASES = {
    "taxel_crosstalk": lambda rng: ["taxel_crosstalk=0.05"],
    "taxel_saturation": lambda rng: ["taxel_saturation=6.0"],   # F_s = 0.17 N (at 2.0 the RMSE rose only 1.2x)
    "taxel_hysteresis": lambda rng: ["taxel_hysteresis=0.1"],
    "taxel_lag": lambda rng: ["taxel_lag=0.008"],
    "taxel_gain": lambda rng: ["taxel_gain=" + ",".join(f"{g:.4f}" for g in np.exp(rng.normal(0, 0.15, 72)))],
}


def case(name: str, seed: int, trials: int = 4) -> dict:
    rng = np.random.default_rng([seed, 17])
    hidden = with_values(reality_spec("skin"), CASES[name](rng))
    t0 = time.perf_counter()
    m = Reality(hidden, Noise(), seed=seed).measure(stand_in_plan(points=3, seed=seed), n_trials=trials)
    t1 = time.perf_counter()
    d = diagnose(plain_spec("taxel"), m)
    t2 = time.perf_counter()
    order = [e["effect"] for e in d["ranking"]]
    lead = d["ranking"][0]
    hid = next(e for e in d["ranking"] if e["effect"] == name)
    second = next(e for e in d["ranking"] if e["effect"] != name)  # the best of the rest
    return {"effect": name, "seed": seed, "verdict": d["verdict"], "leader": lead["effect"],
            "rank": order.index(name) + 1, "tied_with_leader": name in lead.get("ties", []),
            "rmse": d["rmse"], "noise_floor": d["noise_floor"], "rmse_ratio_before": d["rmse"] / d["noise_floor"],
            "rmse_ratio_after": hid["rmse_after"] / d["noise_floor"],
            "runner_up": second["effect"], "runner_up_ratio": second["rmse_after"] / d["noise_floor"], "fitted": {k: v for k, v in list(hid["fitted"].items())[:3]},
            "measure_s": t1 - t0, "diagnose_s": t2 - t1}


def outside(seed: int = 5) -> dict:
    """A reality outside the catalogue: the most-loaded taxel's wire swapped with its right neighbour's."""
    from realgap.sim.modes import comparison_mode

    m = Reality(reality_spec("skin"), Noise(), seed=seed).measure(stand_in_plan(points=3, seed=seed), n_trials=4)
    k = int(np.argmax(np.abs(comparison_mode(m).observed.y).max(axis=(0, 1))))
    a, b = f"taxel{k + 1}", f"taxel{k + 2}"
    m.data[[a, b]] = m.data[[b, a]].to_numpy()
    d = diagnose(plain_spec("taxel"), m)
    return {"swapped": [a, b], "seed": seed, "verdict": d["verdict"], "explanation": d["explanation"],
            "ranking": [(e["effect"], e["rmse_after"] / d["noise_floor"]) for e in d["ranking"]]}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", nargs="*", default=list(CASES))
    ap.add_argument("--seeds", nargs="*", type=int, default=[1, 2])
    ap.add_argument("--outside", action="store_true", help="only the reality outside the catalogue (a swapped wire)")
    a = ap.parse_args()
    if a.outside:
        r = outside()
        print(r["verdict"], r["explanation"], r["ranking"])
        write_json("skin_effects_outside", r)
        return
    rows = []
    for name in a.only:
        for s in a.seeds:
            r = case(name, s)
            rows.append(r)
            print(f"{name:18s} seed {s}: {r['verdict']}, leader {r['leader']}, hidden rank {r['rank']}, "
                  f"RMSE {r['rmse_ratio_before']:.2f}x -> {r['rmse_ratio_after']:.2f}x floor "
                  f"(next {r['runner_up']} {r['runner_up_ratio']:.2f}x), "
                  f"diagnose {r['diagnose_s']:.1f} s", flush=True)
    write_json("skin_effects", {"cases": rows})


if __name__ == "__main__":
    main()
