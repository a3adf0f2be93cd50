"""Simulation throughput of realgap's identification against raw MuJoCo stepping.

  (a) raw:      mujoco.rollout.rollout of the door scene's base MjModel, replicated 30 times, with
                the replayer's controls and initial state: the ceiling for this model on this machine.
  (b) simulate: Replayer.simulate for a population of 30 samples (per-sample MjModel build + rollout
                + sensor slicing), i.e. one CMA-ES generation without the cost.
  (c) identify: a full default `identify(...)`, whose steps/s includes sampling, model building,
                the least-squares warm start, CMA-ES and the cost.

Each timing is the best of --repeats runs, all in this process, so the ratios compare like with like.
Run:  python benchmarks/identify_throughput.py [--nthread 2] [--repeats 3]
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from _common import best_of, environment, load_spec, make_data, write_json
from realgap.gap.identify import IdentifyConfig, identify
from realgap.sim.replay import Command, Replayer

POP = 30  # IdentifyConfig().popsize: one generation's batch


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nthread", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()

    spec, spec_src = load_spec()
    command, meas, _ = make_data(nthread=args.nthread)
    # identify() replays Command.from_measurements (q0 from the measured q); use the same here.
    cmd = Command.from_measurements(meas)
    rep = Replayer(spec, cmd, nthread=args.nthread)
    steps_batch = POP * rep.nstep

    # (a) raw: one model, no per-sample copies, no spec.apply/mj_setConst, no signal slicing.
    datas = [mujoco.MjData(rep.base) for _ in range(args.nthread)]
    models = [rep.base] * POP
    state0, ctrl = rep.initial_state[None, :], rep.ctrl[None, :, :]
    pool = mj_rollout.Rollout(nthread=args.nthread)  # persistent pool, as Replayer uses
    pool.rollout(models, datas, state0, ctrl)  # warm-up (thread start, page faults)
    raw_once = lambda: best_of(lambda: pool.rollout(models, datas, state0, ctrl), args.repeats)[0]  # noqa: E731
    t_raw = raw_once()
    # The plain function (a new thread pool per call) for reference.
    t_raw_fn, _ = best_of(lambda: mj_rollout.rollout(models, datas, state0, ctrl), args.repeats)
    raw_sps = steps_batch / t_raw

    # (b) Replayer.simulate on a population drawn from Phi_init (what generation 0 sees).
    X = spec.sample(np.random.default_rng(0), POP)
    rep.simulate(X)  # warm-up
    t_sim, _ = best_of(lambda: rep.simulate(X), args.repeats)
    rep.close()
    sim_sps = steps_batch / t_sim

    # (c) full default identification; deterministic (seeded), so best-of-N compares equal work.
    cfg = IdentifyConfig(nthread=args.nthread)
    runs = []
    for _ in range(args.repeats):
        s = identify(spec, meas, cfg, progress=False).summary()  # steps: counted by the Replayer
        runs.append({"wall_time_s": s["wall_time_s"], "steps": s["steps"],
                     "steps_per_s": s["steps_per_s"], "generations": s["generations"],
                     "cost_init": s["cost_init"], "cost_final": s["cost_final"], "stop_reason": s["stop_reason"]})
    best = min(runs, key=lambda r: r["wall_time_s"])
    # Raw again after the long identify runs: load from other jobs may have changed meanwhile,
    # and the ceiling is the best raw time seen in either window.
    t_raw_after = raw_once()
    pool.close()
    t_raw = min(t_raw, t_raw_after)
    raw_sps = steps_batch / t_raw

    rows = [
        ("raw mujoco.rollout (persistent pool)", raw_sps, 1.0, ""),
        ("raw mujoco.rollout.rollout (fn)", steps_batch / t_raw_fn, t_raw / t_raw_fn, ""),
        ("Replayer.simulate (pop 30)", sim_sps, sim_sps / raw_sps, ""),
        ("identify (all its simulation / wall time)", best["steps_per_s"], best["steps_per_s"] / raw_sps,
         "target >= 0.9"),
    ]
    print(f"\nidentify throughput  (spec: {spec_src}; {len(spec.free)} free; nthread={args.nthread}; "
          f"{POP} x {rep.nstep} steps per batch; best of {args.repeats})")
    print(f"{'':40s} {'steps/s':>12s} {'/ raw':>8s}")
    for name, sps, ratio, note in rows:
        print(f"{name:40s} {sps:12,.0f} {ratio:8.3f}  {note}")
    walls = ", ".join(f"{r['wall_time_s']:.1f}" for r in runs)
    print(f"\nidentify wall time: best {best['wall_time_s']:.1f} s (all: {walls} s; target <= 60 s); "
          f"{best['generations']} generations; cost {best['cost_init']:.4f} -> {best['cost_final']:.4f} N·m")
    print(f"  stop: {best['stop_reason']}")

    path = write_json("identify_throughput", {
        "spec": spec_src, "free": spec.free_names, "nthread": args.nthread, "repeats": args.repeats,
        "population": POP, "nstep": rep.nstep, "environment": environment(),
        "raw_steps_per_s": raw_sps, "raw_steps_per_s_after_identify": steps_batch / t_raw_after, "raw_fn_steps_per_s": steps_batch / t_raw_fn,
        "simulate_steps_per_s": sim_sps, "simulate_ratio": sim_sps / raw_sps,
        "identify_steps_per_s": best["steps_per_s"], "identify_ratio": best["steps_per_s"] / raw_sps,
        "identify_wall_time_s": best["wall_time_s"], "targets": {"ratio": 0.9, "wall_time_s": 60.0},
        "identify_runs": runs,
    })
    print(f"\nwrote {path}")


if __name__ == "__main__":
    main()
