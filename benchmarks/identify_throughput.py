"""Simulation throughput of realgap's identification against raw MuJoCo stepping of the same models.

The ratio is paired: every batch that `identify` hands to `mujoco.rollout` is also rolled out raw,
right before or right after it (alternating), on a second pool with the same thread count: the same
MjModels, no model building, no signal slicing, no cost, output buffers preallocated. On a shared
machine whose speed drifts by tens of percent within a minute, only a baseline taken next to each
batch compares like with like; and the cost of a step depends on the parameters (contact), so a
baseline must step the models the search visits, not mu_init.

  (a) fixed model: raw rollout of the base MjModel (mu_init) x 30, best of --repeats: the ceiling
      for that one model, for reference (not the criterion: other parameters step at other speeds).
  (b) simulate:    Replayer.simulate for 30 samples of Phi_init (model build + rollout + slicing),
                   paired with raw rollouts of the same 30 models.
  (c) identify:    full default `identify(...)` (sampling, model building, least-squares starts,
                   CMA-ES, cost); its own wall time excludes the raw baseline calls made inside it.

Run:  python benchmarks/identify_throughput.py [--nthread 2] [--repeats 3]
"""

from __future__ import annotations

import argparse
import time
import types

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

import realgap.sim.replay as replay
from _common import best_of, environment, load_spec, make_data, write_json
from realgap.gap.identify import IdentifyConfig, identify
from realgap.sim.replay import Command, Replayer

POP = 30  # IdentifyConfig().popsize: one generation's batch


class PairedRollout:
    """Stands in for mujoco.rollout.Rollout inside realgap; times a raw twin of every call."""

    raw_time = 0.0  # s of raw rollouts, over all instances since the last reset
    raw_steps = 0
    calls = 0

    def __init__(self, nthread: int):
        self._pool = mj_rollout.Rollout(nthread=nthread)  # what realgap uses
        self._raw = mj_rollout.Rollout(nthread=nthread)  # the baseline's own pool and data
        self._nthread, self._datas, self._bufs = nthread, None, {}

    @classmethod
    def reset(cls):
        cls.raw_time, cls.raw_steps, cls.calls = 0.0, 0, 0

    def _raw_call(self, models, initial_state, control):
        n, T = len(models), control.shape[1]
        if self._datas is None:
            self._datas = [mujoco.MjData(models[0]) for _ in range(self._nthread)]
        if (n, T) not in self._bufs:  # allocated outside the timed call
            self._bufs[n, T] = (np.empty((n, T, initial_state.shape[-1])),
                                np.empty((n, T, models[0].nsensordata)))
        st, se = self._bufs[n, T]
        t0 = time.perf_counter()
        self._raw.rollout(models, self._datas, initial_state, control, state=st, sensordata=se)
        PairedRollout.raw_time += time.perf_counter() - t0
        PairedRollout.raw_steps += n * T

    def rollout(self, models, data, initial_state, control, **kw):
        raw_first = PairedRollout.calls % 2 == 0  # alternate, so neither side always runs on a warm cache
        PairedRollout.calls += 1
        if raw_first:
            self._raw_call(models, initial_state, control)
        out = self._pool.rollout(models, data, initial_state, control, **kw)
        if not raw_first:
            self._raw_call(models, initial_state, control)
        return out

    def close(self):
        self._pool.close()
        self._raw.close()


def paired(fn):
    """(result, tool seconds, raw seconds, raw steps) of fn() with realgap's rollouts paired."""
    PairedRollout.reset()
    t0 = time.perf_counter()
    out = fn()
    wall = time.perf_counter() - t0
    return out, wall - PairedRollout.raw_time, PairedRollout.raw_time, PairedRollout.raw_steps


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nthread", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()

    spec, spec_src = load_spec()
    command, meas, _ = make_data(nthread=args.nthread)
    cmd = Command.from_measurements(meas)  # what identify() replays (q0 from the measured q)

    # (a) the fixed mu_init model, for reference
    base_rep = Replayer(spec, cmd, nthread=args.nthread)
    nstep, steps_batch = base_rep.nstep, POP * base_rep.nstep
    datas = [mujoco.MjData(base_rep.base) for _ in range(args.nthread)]
    models = [base_rep.base] * POP
    state0, ctrl = base_rep.initial_state[None, :], base_rep.ctrl[None, :, :]
    pool = mj_rollout.Rollout(nthread=args.nthread)
    pool.rollout(models, datas, state0, ctrl)  # warm-up (thread start, page faults)
    t_fixed, _ = best_of(lambda: pool.rollout(models, datas, state0, ctrl), args.repeats)
    pool.close()
    base_rep.close()

    # realgap's Replayers, created from here on, roll out through the paired shim
    replay.mj_rollout = types.SimpleNamespace(Rollout=lambda nthread: PairedRollout(nthread))

    # (b) Replayer.simulate on a population drawn from Phi_init (what generation 0 sees)
    rep = Replayer(spec, cmd, nthread=args.nthread)
    X = spec.sample(np.random.default_rng(0), POP)
    rep.simulate(X)  # warm-up
    sims = [paired(lambda: rep.simulate(X))[1:] for _ in range(args.repeats)]
    rep.close()
    sim_tool, sim_raw = min(s[0] for s in sims), min(s[1] for s in sims)

    # (c) full default identification; deterministic (seeded), so every repeat does equal work
    cfg = IdentifyConfig(nthread=args.nthread)
    runs = []
    for _ in range(args.repeats):
        res, tool, raw, raw_steps = paired(lambda: identify(spec, meas, cfg, progress=False))
        s = res.summary()
        runs.append({"wall_time_s": tool, "raw_time_s": raw, "ratio": raw / tool, "steps": s["steps"],
                     "raw_steps": raw_steps, "steps_per_s": s["steps"] / tool, "raw_steps_per_s": raw_steps / raw,
                     "generations": s["generations"], "cost_init": s["cost_init"], "cost_final": s["cost_final"],
                     "stop_reason": s["stop_reason"]})
    best = min(runs, key=lambda r: r["wall_time_s"])
    ratios = sorted(r["ratio"] for r in runs)
    median_ratio = ratios[len(ratios) // 2]

    print(f"\nidentify throughput  (spec: {spec_src}; {len(spec.free)} free; nthread={args.nthread}; "
          f"{nstep} steps per rollout; {args.repeats} repeats)")
    print(f"{'':46s} {'steps/s':>12s} {'raw steps/s':>12s} {'ratio':>7s}")
    print(f"{'raw rollout, fixed mu_init model x 30 (best)':46s} {steps_batch / t_fixed:12,.0f} {'':>12s} {'':>7s}")
    print(f"{'Replayer.simulate, 30 samples (best)':46s} {steps_batch / sim_tool:12,.0f} "
          f"{steps_batch / sim_raw:12,.0f} {sim_raw / sim_tool:7.3f}")
    for i, r in enumerate(runs):
        print(f"{f'identify, run {i + 1}':46s} {r['steps_per_s']:12,.0f} {r['raw_steps_per_s']:12,.0f} "
              f"{r['ratio']:7.3f}")
    print(f"\nidentify / raw MuJoCo on the same models and threads: median {median_ratio:.3f} "
          f"(runs {', '.join(f'{q:.3f}' for q in ratios)}; target >= 0.9)")
    walls = ", ".join(f"{r['wall_time_s']:.1f}" for r in runs)
    print(f"identify wall time: best {best['wall_time_s']:.1f} s (all: {walls} s; target <= 60 s); "
          f"{best['generations']} generations; cost {best['cost_init']:.4f} -> {best['cost_final']:.4f} N·m")
    print(f"  stop: {best['stop_reason']}")

    path = write_json("identify_throughput", {
        "spec": spec_src, "free": spec.free_names, "nthread": args.nthread, "repeats": args.repeats,
        "population": POP, "nstep": nstep, "environment": environment(),
        "baseline": "raw mujoco.rollout of the same MjModels in the same batches, paired with each call",
        "fixed_model_steps_per_s": steps_batch / t_fixed,
        "simulate_steps_per_s": steps_batch / sim_tool, "simulate_raw_steps_per_s": steps_batch / sim_raw,
        "simulate_ratio": sim_raw / sim_tool,
        "identify_ratio": median_ratio, "identify_ratios": ratios,
        "identify_steps_per_s": best["steps_per_s"], "identify_wall_time_s": best["wall_time_s"],
        "targets": {"ratio": 0.9, "wall_time_s": 60.0}, "identify_runs": runs,
    })
    print(f"\nwrote {path}")


if __name__ == "__main__":
    main()
