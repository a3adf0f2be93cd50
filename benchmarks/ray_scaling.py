"""What Ray costs and what it buys, on this machine, in one run.

  (a) overhead per CMA-ES generation: `Replayer.simulate` of one population of the droid spec
      (the default 30 samples, and 10x that) on a Ray cluster with W worker CPUs against the same
      call run locally on W threads; overhead = (ray - local) / local. Target: <= 5 % at 300.
  (b) throughput: one large batch on Ray clusters of 1 and 2 worker CPUs (each its own private
      loopback cluster), rollouts per second, and the 2/1 ratio. Target: >= 1.8x (on a machine
      with 2 free cores; a loaded machine shows less).

Every Ray result is checked bit for bit against the local one. Times are the best of --repeats
(the least-disturbed run); the first call on a cluster, which builds each worker's replayer, is
excluded from (a) and reported apart as the set-up cost.

Run:  python benchmarks/ray_scaling.py [--repeats 3] [--batch 240]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from _common import best_of, environment, load_spec, make_data, write_json
from realgap import exec as executor
from realgap.sim.replay import Command, Replayer


def _cluster(cpus: int):
    return executor.RayExecutor(address="local", num_cpus=cpus)


def _timed_on(ex, rep: Replayer, X: np.ndarray, repeats: int, reference: dict):
    with executor.use(ex):
        t0 = time.perf_counter()
        first = rep.simulate(X)  # builds a replayer in each worker
        setup = time.perf_counter() - t0
        best, out = best_of(lambda: rep.simulate(X), repeats)
    same = all(np.array_equal(out[g], reference[g]) and np.array_equal(first[g], reference[g]) for g in reference)
    return best, setup, same


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--batch", type=int, default=240, help="rollouts in the throughput batch (b)")
    args = ap.parse_args()
    cpus = len(os.sched_getaffinity(0))
    spec, source = load_spec()
    command, m, _ = make_data(n_trials=2)
    cmd = Command.from_measurements(m)
    rng = np.random.default_rng(0)
    res = {"environment": environment(), "load_average": os.getloadavg(), "spec": source}

    # (a) overhead per generation, W = all cores
    rows = []
    ex = _cluster(cpus)
    for pop in (30, 300):
        X = spec.sample(rng, pop)
        local = Replayer(spec, cmd, nthread=cpus)
        t_local, ref = best_of(lambda: local.simulate(X), args.repeats)
        t_ray, setup, same = _timed_on(ex, Replayer(spec, cmd, nthread=cpus), X, args.repeats, ref)
        rows.append({"population": pop, "local_s": t_local, "ray_s": t_ray, "overhead": t_ray / t_local - 1,
                     "first_call_setup_s": setup, "bit_identical": same})
        print(f"(a) population {pop:4d}: local {t_local:.3f} s, ray {t_ray:.3f} s on {cpus} workers -> "
              f"overhead {100 * (t_ray / t_local - 1):+.1f} % (first call {setup:.2f} s), identical: {same}")
    ex.close()
    res["overhead"] = rows

    # (b) throughput with 1 and 2 worker CPUs
    X = spec.sample(rng, args.batch)
    ref = Replayer(spec, cmd, nthread=1).simulate(X)
    thr = {}
    for w in (1, 2):
        ex = _cluster(w)
        t, _, same = _timed_on(ex, Replayer(spec, cmd), X, args.repeats, ref)
        ex.close()
        thr[w] = {"s": t, "rollouts_per_s": args.batch / t, "bit_identical": same}
        print(f"(b) {w} worker(s): {args.batch / t:.1f} rollouts/s ({t:.2f} s), identical: {same}")
    t1, _ = best_of(lambda: Replayer(spec, cmd, nthread=1).simulate(X), args.repeats)
    thr["local_1_thread_rollouts_per_s"] = args.batch / t1
    thr["ratio_2_over_1"] = thr[2]["rollouts_per_s"] / thr[1]["rollouts_per_s"]
    thr["ratio_1_worker_over_local_thread"] = thr[1]["rollouts_per_s"] / (args.batch / t1)
    print(f"(b) 2 workers / 1 worker: {thr['ratio_2_over_1']:.2f}x; 1 Ray worker / 1 local thread: "
          f"{thr['ratio_1_worker_over_local_thread']:.2f}x; load average {os.getloadavg()[0]:.1f}")
    res["throughput"] = {str(k): v for k, v in thr.items()}
    write_json("ray_scaling", res)


if __name__ == "__main__":
    main()
