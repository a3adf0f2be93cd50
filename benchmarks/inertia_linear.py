"""Linear identification of the arm's inertial parameters against CMA-ES, on the same data.

The log: the real-robot-like stand-in of tests/test_reallog.py (hidden COM offsets, inertia
errors, Stribeck-like friction, torque-sensor offsets, jittered sampling, tau noise 0.05 N·m),
several different excitation trials of `--duration` s in one file, long enough that the
inverse-dynamics comparison keeps about `--samples` time samples. The spec: the published arm
with `link_inertia`, `joint_friction` and `sensor_bias` (84 free elements).

* linear: building the regressor + `gap.linear.linear_fit` (regularised least squares, physical
  refinement, base parameters);
* CMA-ES: `gap.identify` with the linear path off and no warm start (the thesis's search over
  the same prior), `--max-iter` generations of 30.

Prints and writes time, final torque RMSE and their ratios, with the load average.

    OPENBLAS_NUM_THREADS=1 python benchmarks/inertia_linear.py [--samples 20000] [--max-iter 60]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("REALGAP_MLFLOW", "0")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import numpy as np  # noqa: E402

from realgap.gap.identify import IdentifyConfig, identify  # noqa: E402
from realgap.gap.linear import linear_fit  # noqa: E402
from realgap.gap.noise import noise_floor_of  # noqa: E402
from realgap.sim.modes import comparison_mode  # noqa: E402
from realgap.spec import add_effect, plain_spec  # noqa: E402
from test_reallog import HIDDEN, TAU_NOISE, real_log  # noqa: E402

EFFECTS = ("link_inertia", "joint_friction", "sensor_bias")


def rmse(mode, spec) -> float:
    return float(np.sqrt(((mode.observed.tau - mode.mean_signal(spec)[None]) ** 2).mean()))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=20000, help="time samples of the comparison to reach")
    ap.add_argument("--duration", type=float, default=30.0, help="s per excitation trial")
    ap.add_argument("--max-iter", type=int, default=60, help="CMA-ES generations")
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "inertia_linear.json"))
    a = ap.parse_args()

    seeds, m = [0], None
    while True:  # add excitation trials until the comparison holds --samples time samples
        m = real_log(HIDDEN, duration=a.duration, excitation_seeds=seeds)
        n = len(comparison_mode(m).observed.t)
        if n >= a.samples:
            break
        seeds = list(range(int(np.ceil(1.05 * len(seeds) * a.samples / n))))
    spec = plain_spec("arm")
    for e in EFFECTS:
        spec = add_effect(spec, e)
    mode = comparison_mode(m)
    nf = noise_floor_of(mode.observed.tau, mode.observed.t).sigma
    before = rmse(mode, spec)

    # wall time, and the process's CPU time: on a loaded machine the latter is what a quiet core
    # would take (with OPENBLAS_NUM_THREADS=1 it does not count other BLAS threads' spinning)
    t0, c0 = time.perf_counter(), time.process_time()
    sim = comparison_mode(m).simulator(spec)  # a fresh mode: its regressor is not cached yet
    t_reg = time.perf_counter() - t0  # filtering the log, the regressor, its check against mj_inverse
    fit = linear_fit(sim, mode.observed.tau, nf)
    t_lin, c_lin = time.perf_counter() - t0, time.process_time() - c0
    lin_rmse = rmse(mode, spec.with_distribution(fit.x, fit.cov))

    cfg = IdentifyConfig(linear=False, warm_start=False, max_iter=a.max_iter, patience=a.max_iter)
    t0, c0 = time.perf_counter(), time.process_time()
    res = identify(spec, m, cfg, progress=False)
    t_cma, c_cma = time.perf_counter() - t0, time.process_time() - c0
    cma_rmse = rmse(mode, res.spec)

    out = {
        "log": {"rows": len(m.data), "trials": len(seeds), "trial_s": a.duration, "hidden": HIDDEN,
                "true_noise": TAU_NOISE, "noise_floor": nf},
        "samples": int(len(mode.observed.t)), "channels": 7, "free_elements": len(spec.free),
        "rmse_plain": before,
        "linear": {"time_s": t_lin, "cpu_s": c_lin, "motion_and_regressor_s": t_reg, "fit_s": fit.wall_time,
                   "rmse": lin_rmse,
                   "rmse_over_floor": lin_rmse / nf, "rank": fit.base["rank"], "parameters": fit.base["parameters"],
                   "projected": fit.projected},
        "cma_es": {"time_s": t_cma, "cpu_s": c_cma, "generations": len(res.trace), "popsize": cfg.popsize,
                   "rmse": cma_rmse,
                   "rmse_over_floor": cma_rmse / nf, "stop": res.stop_reason},
        "cma_over_linear": {"time": t_cma / t_lin, "cpu": c_cma / c_lin, "rmse": cma_rmse / lin_rmse},
        "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS", "default"),
        "load_average": os.getloadavg(),
        "cpus": os.cpu_count(),
    }
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(out, indent=1))
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
