"""How the held-out table's intervals behave on policies with a known mean (issue 12's intervals).

    python benchmarks/interval_coverage.py [--sims 1000] [--boot 500]

Synthetic cells shaped like the droid held-out ones: `seeds` policies, `runs` evaluation runs each;
a policy trains well with probability 1 - fail (it then succeeds with probability `good`) and
otherwise succeeds with a probability drawn uniformly in [0, 1] (a failed or partial training). The
truth is the mean success over policies. For the Wilson interval over runs, the seeds-and-runs
bootstrap, the Wilson interval over seeds (one draw per policy) and the seeds interval (the hull of the
bootstrap and that), it measures the
coverage of the truth and the rerun agreement: how often two independent tables' rates each lie inside
the other's interval (issue 12's "every rate inside the other run's interval", for one cell). No
simulation of the door: this checks the statistics, on draws whose truth is known.
"""

from __future__ import annotations

import argparse

import numpy as np
from _common import environment, write_json

from realgap.droid import intervals

KINDS = ("binomial95", "seeds_runs95", "seeds_wilson95", "seeds95")


def draw_cell(rng, seeds: int, runs: int, fail: float, good: float) -> np.ndarray:
    p = np.where(rng.random(seeds) < fail, rng.random(seeds), good)
    return rng.random((seeds, runs)) < p[:, None]


def summary(success, who, boot: int, seed: int) -> dict:
    s = intervals.summarise(success, who, boot, seed)
    return {**s, "seeds_wilson95": intervals.seeds_wilson(s["per_seed"])}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sims", type=int, default=1000)
    ap.add_argument("--boot", type=int, default=500)
    ap.add_argument("--runs", type=int, default=10, help="runs per policy")
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    rows = []
    print("| seeds | fail | truth | " + " | ".join(f"{k} coverage" for k in KINDS) + " | "
          + " | ".join(f"{k} rerun agreement" for k in KINDS) + " |\n|" + "---|" * (3 + 2 * len(KINDS)))
    for seeds in (3, 6):
        for fail, good in ((0.0, 1.0), (0.05, 1.0), (0.15, 1.0), (0.33, 1.0), (0.5, 0.95)):
            truth = (1 - fail) * good + fail * 0.5
            who = np.repeat(np.arange(seeds), args.runs)
            cells = [[summary(draw_cell(rng, seeds, args.runs, fail, good).ravel(), who, args.boot, int(rng.integers(1 << 31)))
                      for _ in range(2)] for _ in range(args.sims)]
            cov = {k: float(np.mean([c[0][k][0] - 1e-12 <= truth <= c[0][k][1] + 1e-12 for c in cells])) for k in KINDS}
            agree = {k: float(np.mean([all(y[k][0] - 1e-12 <= x["rate"] <= y[k][1] + 1e-12 for x, y in (c, c[::-1]))
                                       for c in cells])) for k in KINDS}
            rows.append({"seeds": seeds, "runs": args.runs, "fail": fail, "good": good, "truth": truth,
                         "coverage": cov, "rerun_agreement": agree})
            print(f"| {seeds} | {fail} | {truth:.3f} | " + " | ".join(f"{cov[k]:.3f}" for k in KINDS) + " | "
                  + " | ".join(f"{agree[k]:.3f}" for k in KINDS) + " |")
    write_json("interval_coverage", {"sims": args.sims, "boot": args.boot, "rows": rows, "environment": environment()})


if __name__ == "__main__":
    main()
