"""Inverse-dynamics mode (task arm): wall time of compare + diagnose on 10 trials x 5 s at 1 kHz.

The stand-in measures the default excitation with a hidden payload of 0.5 kg; the plain arm spec
is compared and diagnosed, and the time of each is printed with the ranking's leader.
Run:  python benchmarks/arm_compare_diagnose.py
"""

from __future__ import annotations

import time

from _common import environment, write_json

from realgap.gap.compare import compare
from realgap.gap.diagnose import diagnose
from realgap.gap.reality import Reality, reality_spec
from realgap.spec import plain_spec, with_values
from realgap.sim.excitation import ExcitationConfig, make_excitation
from realgap.sim.inverse import FilterConfig
from realgap.sim.scene import load_model

HIDDEN = ["payload=0.5"]
TRIALS = 10


def main():
    cfg = ExcitationConfig()
    cmd = make_excitation(load_model("arm"), cfg)
    m = Reality(with_values(reality_spec("arm"), HIDDEN), seed=7).measure(cmd, n_trials=TRIALS)
    spec = plain_spec("arm")
    t0 = time.perf_counter()
    c = compare(spec, m)
    t1 = time.perf_counter()
    d = diagnose(spec, m)
    t2 = time.perf_counter()
    top = d["ranking"][0]
    print(f"{TRIALS} trials x {cfg.duration:g} s at {cfg.rate:g} Hz ({len(m.data)} rows), hidden {', '.join(HIDDEN)}")
    print(f"compare  {t1 - t0:6.2f} s   RMSE {c['rmse']:.4f} N·m on {c['samples']} samples per trial")
    print(f"diagnose {t2 - t1:6.2f} s   top {top['effect']} -> RMSE {top['rmse_after']:.4f} N·m "
          f"(noise floor {d['noise_floor']:.4f}), verdict {d['verdict']}")
    print(f"compare + diagnose {t2 - t0:.2f} s (target <= 60 s)")
    write_json("arm_compare_diagnose", {
        "trials": TRIALS, "duration_s": cfg.duration, "rate_hz": cfg.rate, "hidden": HIDDEN,
        "filter": FilterConfig().__dict__, "compare_s": t1 - t0, "diagnose_s": t2 - t1, "total_s": t2 - t0,
        "rmse": c["rmse"], "noise_floor": d["noise_floor"], "top": top["effect"], "rmse_after": top["rmse_after"],
        "verdict": d["verdict"], "environment": environment()})


if __name__ == "__main__":
    main()
