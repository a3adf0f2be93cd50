"""DROID w/o DR (the point estimate) trained on an identified mean, tested in its simulation and in reality.

Issue 12's target: with the designed segment recorded and re-identified, the point estimate's
policies succeed >= 80 % in the default reality. The mean comes from a benchmarks/results JSON:
benchmarks/design_search.py's (`result.elements[*].mu`) or benchmarks/design.py's (`--key mu_before`
for the demonstration-only estimate, `mu_after` for demonstration + segment). Training and testing
as droid.heldout runs them (droid.policy's PPO and environment, `--seeds` x `--steps`, run k by
training seed k mod seeds, Wilson and seeds-and-runs intervals).

Run:  python benchmarks/design_policy.py results/design_search_sigma0_10.json [--seeds 2 --steps 100000]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from _common import droid_params, environment, load_spec, write_json

from realgap.droid import intervals
from realgap.droid.env import DoorOpenEnv, make_env
from realgap.droid.policy import TrainJob, evaluate, train_many
from realgap.droid.training import env_config
from realgap.gap.reality import reality_spec


def mean_from(path: Path, key: str, names: list[str]) -> np.ndarray:
    d = json.loads(path.read_text())
    if "result" in d:  # design_search.py
        el = d["result"]["elements"]
        return np.array([el[n]["mu"] for n in names])
    rows = {e["element"]: e for e in d["cases"][0]["elements"]}  # design.py, the default reality
    return np.array([rows[n][key] for n in names])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("source", help="results JSON holding the identified mean")
    ap.add_argument("--key", default="mu_after", help="design.py results: mu_before or mu_after")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--runs", type=int, default=20, help="per cell, in sim and in reality")
    ap.add_argument("--workdir", default="/tmp/realgap_design_policy")
    ap.add_argument("--out", default="design_policy")
    a = ap.parse_args()
    p = droid_params()
    prior, _ = load_spec()
    mu = mean_from(Path(a.source), a.key, prior.free_names)
    spec = prior.with_fixed(mu)
    work = Path(a.workdir) / a.out
    work.mkdir(parents=True, exist_ok=True)
    ppo = {**p["policy"]["ppo"], "total_timesteps": a.steps}
    jobs = [TrainJob(f"DROID_noDR_seed{s}", spec.to_dict(), env_config(p), ppo, p["seed"] + s,
                     str(work / f"DROID_noDR_seed{s}.zip")) for s in range(a.seeds)]
    t0 = time.perf_counter()
    trained = train_many(jobs, workers=p["policy"]["workers"])
    t_train = time.perf_counter() - t0
    pols = [j.out for j in jobs]
    who = np.arange(a.runs) % len(pols)
    seed, out = int(p["seed"]), {}
    for where, env, s0 in (("sim", make_env(spec, env_config(p)), seed + 1000),
                           ("real", DoorOpenEnv(reality_spec(p["policy"]["reality"]), env_config(p)), seed + 2000)):
        r = evaluate(pols, env, a.runs, seed=s0)
        out[where] = {**intervals.summarise(r.success, who, 2000, seed), "angle_mean": float(r.max_angle.mean()),
                      "success_per_run": r.success.astype(int).tolist(), "policy_per_run": who.tolist()}
        c = out[where]
        print(f"{where}: {100 * c['rate']:.0f} % Wilson [{100 * c['binomial95'][0]:.0f}, {100 * c['binomial95'][1]:.0f}] "
              f"seeds-and-runs [{100 * c['seeds_runs95'][0]:.0f}, {100 * c['seeds_runs95'][1]:.0f}]")
    print(f"training {t_train:.0f} s for {a.seeds} x {a.steps} steps, {p['policy']['workers']} at a time")
    write_json(a.out, {"source": a.source, "key": a.key, "mu": dict(zip(prior.free_names, mu.tolist())),
                       "seeds": a.seeds, "steps": a.steps, "runs": a.runs, "train_wall_s": t_train,
                       "train": [{k: t[k] for k in ("name", "train_s", "timesteps")} for t in trained],
                       "methods": {"DROID_noDR": out}, "environment": environment()})


if __name__ == "__main__":
    main()
