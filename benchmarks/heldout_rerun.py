"""Do two runs of the held-out profile agree? (issue 12: "every rate inside the other run's interval")

    python benchmarks/heldout_rerun.py RUN_A/reports/droid_heldout.json RUN_B/reports/droid_heldout.json [--tag T]

Per reality, method and world (sim, reality): both rates and whether each lies inside the other run's
95 % Wilson interval, the seeds-and-runs bootstrap interval and the seeds interval (their hull with the
Wilson interval over seeds, the table's); per reality and interval whether both runs reach the same
verdict on "DROID w/ DR >= 80 % in reality, lower end >= 70 %". Where both runs' per-run outcomes
lie beside their tables (reports/droid_heldout/<reality>/transfer.json), also the two runs pooled:
each cell over both runs' policies, with the table's intervals. Writes results/heldout_rerun[_T].json.
A comparison, not a timing: it reads two finished runs.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from _common import environment, write_json

from realgap.droid import intervals
from realgap.droid.heldout import METHODS, agreement


def pooled(paths: tuple[Path, Path], realities: list[str]) -> dict | None:
    """Every cell over both runs' policies (their seeds kept apart), or None without the per-run files."""
    files = {r: [f.parent / "droid_heldout" / r / "transfer.json" for f in paths] for r in realities}
    if not all(f.exists() for fs in files.values() for f in fs):
        return None
    out = {}
    for r, fs in files.items():
        runs = [json.loads(f.read_text())["methods"] for f in fs]
        out[r] = {m: {w: intervals.summarise(np.concatenate([x[m][w]["success_per_run"] for x in runs]),
                                             np.concatenate([np.asarray(x[m][w]["policy_per_run"]) + 1000 * k
                                                             for k, x in enumerate(runs)]), 2000, 0)
                      for w in ("sim", "real")} for m in METHODS}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--tag", default="")
    args = ap.parse_args()
    a, b = (json.loads(f.read_text()) for f in (args.a, args.b))
    keys = [k for k in ("binomial95", "seeds_runs95", "seeds95") if all(k in next(iter(x["realities"].values()))["DR"]["real"]
                                                                     for x in (a, b))]
    res = {k: agreement(a, b, k) for k in keys}
    print("| reality | method | world | run A | run B | " + " | ".join(f"inside each other's {k}" for k in keys)
          + " |\n|---|---|---|---|---|" + "---|" * len(keys))
    for cs in zip(*(res[k]["cells"] for k in keys)):
        c = cs[0]
        print(f"| {c['reality']} | {c['method']} | {c['where']} | {100 * c['rates'][0]:.0f} % | {100 * c['rates'][1]:.0f} % | "
              + " | ".join("yes" if x["agree"] else "NO" for x in cs) + " |")
    for k in keys:
        for r, v in res[k]["verdicts"].items():
            print(f"{k} {r}: DROID w/ DR target met {v['droid_dr_target_met']} -> {'same' if v['agree'] else 'DIFFERENT'} verdict")
        print(f"{k}: {sum(not c['agree'] for c in res[k]['cells'])} of {len(res[k]['cells'])} cells outside the other run's "
              f"interval; conclusions agree: {res[k]['conclusions_agree']}")
    pool = pooled((args.a, args.b), sorted(set(a["realities"]) & set(b["realities"])))
    for r, row in (pool or {}).items():
        print(f"pooled {r}: " + "; ".join(
            f"{m} real {100 * c['real']['rate']:.0f} % [{100 * c['real']['binomial95'][0]:.0f}, "
            f"{100 * c['real']['binomial95'][1]:.0f}] [{100 * c['real']['seeds95'][0]:.0f}, {100 * c['real']['seeds95'][1]:.0f}] "
            f"of {c['real']['policies']} policies" for m, c in row.items()))
    write_json("heldout_rerun" + (f"_{args.tag}" if args.tag else ""),
               {"a": str(args.a), "b": str(args.b), **res, "pooled": pool, "environment": environment()})


if __name__ == "__main__":
    main()
