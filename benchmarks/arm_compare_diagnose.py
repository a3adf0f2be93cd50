"""Wall time of compare + diagnose on 10 trials x 5 s at 1 kHz (target <= 60 s on 2 cores).

Task arm (inverse-dynamics mode, default): the stand-in measures the default excitation with a
hidden payload of 0.5 kg. Task door (replay mode, `--task door`): the default demonstration on
the plain reality with a hidden hinge spring of 2 N·m/rad. The plain spec is compared and
diagnosed (nonlinear screen of every candidate included); the time of each is printed with the
ranking's leader. Record the machine's load: the rollouts share the cores.
Run:  python benchmarks/arm_compare_diagnose.py [--task door]
"""

from __future__ import annotations

import argparse
import os
import time

from _common import environment, write_json

from realgap.gap.compare import compare
from realgap.gap.diagnose import diagnose
from realgap.gap.reality import Reality, reality_spec
from realgap.spec import plain_spec, with_values
from realgap.sim.excitation import ExcitationConfig, make_excitation
from realgap.sim.inverse import FilterConfig
from realgap.sim.scene import load_model

HIDDEN = {"arm": ["payload=0.5"], "door": ["hinge_spring.stiffness=2.0"]}
VARIANT = {"arm": "arm", "door": "plain"}
TRIALS = 10


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--task", default="arm", choices=sorted(HIDDEN))
    task = ap.parse_args().task
    if task == "arm":
        cfg = ExcitationConfig()
        cmd = make_excitation(load_model("arm"), cfg)
        duration, rate = cfg.duration, cfg.rate
    else:
        from realgap.sim.demo import DemoConfig, make_demo

        cmd = make_demo(DemoConfig())
        duration, rate = float(cmd.t[-1] - cmd.t[0]), 1.0 / float(cmd.t[1] - cmd.t[0])
    hidden = HIDDEN[task]
    m = Reality(with_values(reality_spec(VARIANT[task]), hidden), seed=7).measure(cmd, n_trials=TRIALS)
    spec = plain_spec(task)
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    c = compare(spec, m)
    t1 = time.perf_counter()
    d = diagnose(spec, m)
    t2 = time.perf_counter()
    top = d["ranking"][0]
    print(f"{task}: {TRIALS} trials x {duration:g} s at {rate:g} Hz ({len(m.data)} rows), hidden {', '.join(hidden)}, "
          f"load average {load:.1f} at start")
    print(f"compare  {t1 - t0:6.2f} s   RMSE {c['rmse']:.4f} N·m on {c['samples']} samples per trial")
    print(f"diagnose {t2 - t1:6.2f} s   top {top['effect']} -> RMSE {top['rmse_after']:.4f} N·m "
          f"(noise floor {d['noise_floor']:.4f}), verdict {d['verdict']}")
    load_end = os.getloadavg()[0]
    print(f"compare + diagnose {t2 - t0:.2f} s (target <= 60 s) at a load average of {load:.1f} (start) "
          f"to {load_end:.1f} (end) on {os.cpu_count()} cores")
    write_json(f"{task}_compare_diagnose", {
        "task": task, "trials": TRIALS, "duration_s": duration, "rate_hz": rate, "hidden": hidden,
        "load_average": load, "load_average_end": load_end, "filter": FilterConfig().__dict__ if task == "arm" else None, "compare_s": t1 - t0, "diagnose_s": t2 - t1, "total_s": t2 - t0,
        "rmse": c["rmse"], "noise_floor": d["noise_floor"], "top": top["effect"], "rmse_after": top["rmse_after"],
        "verdict": d["verdict"], "environment": environment()})


if __name__ == "__main__":
    main()
