"""The gap loop from the command line on the real-robot-like log of tests/test_reallog.py.

One `--duration` s excitation trial at jittered sample times (1 kHz nominal, +-0.4 ms) with
hidden centre-of-mass offsets (links 3 and 6) and inertia errors (links 2 and 4), soft
Stribeck-like friction that the inverse-dynamics catalogue does not have, torque-sensor offsets,
and default sensor noise (tau 0.05 N·m).
Runs compare, then up to `--rounds` times diagnose -> effects add (the leading effect) ->
identify, and prints/writes the RMSE per revision, the estimated noise floor against the true
noise, the channels flagged as worse, and the wall time of each command.

`--durations 20,12`: instead, one different excitation per duration (excitation seeds `--seed`,
`--seed`+1, ...), each in its own file, every other one logged at half the rate (500 Hz, every
other sample): trials that are not repetitions, of unequal lengths and sample rates, given to
every command together as a glob.

    python benchmarks/reallog.py [--duration 30] [--rounds 3] [--max-iter 10] [--seed 11] [--durations 20,12]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("REALGAP_MLFLOW", "0")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from typer.testing import CliRunner  # noqa: E402

from realgap.cli import app  # noqa: E402
from realgap.gap.compare import compare  # noqa: E402
from realgap.measurements import Measurements, read_many, validate, write_measurements  # noqa: E402
from realgap.spec import ModelSpec  # noqa: E402
from test_reallog import HIDDEN, TAU_NOISE, real_log  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--max-iter", type=int, default=10)
    ap.add_argument("--seed", type=int, default=11, help="excitation and noise seed (the test fixture: 11)")
    ap.add_argument("--durations", default=None, help="comma-separated s: several different excitations, one file each")
    ap.add_argument("--out", default=None, help="default results/reallog.json (reallog_unequal.json with --durations)")
    a = ap.parse_args()
    durations = [float(x) for x in a.durations.split(",")] if a.durations else None
    out = a.out or str(Path(__file__).parent / "results" / ("reallog_unequal.json" if durations else "reallog.json"))
    runner, times = CliRunner(), {}

    def run(*args):
        t0 = time.perf_counter()
        r = runner.invoke(app, [str(x) for x in args])
        times.setdefault(args[0], []).append(round(time.perf_counter() - t0, 2))
        if r.exit_code:
            raise SystemExit(f"{args[0]} failed: {r.output}")
        return json.loads(r.output[r.output.index("{"):]) if "--json" in args else r.output

    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        model = d / "M0.yaml"
        files = []
        for k, dur in enumerate(durations or [a.duration]):
            log = real_log(HIDDEN, duration=dur, seed=a.seed + k)  # its own excitation, jitter and noise
            if k % 2:  # logged at half the rate
                log = validate(Measurements(log.data.iloc[::2].reset_index(drop=True), task=log.task, source="500 Hz"))
            files.append(d / f"log{k}.parquet")
            write_measurements(log, files[-1])
        data = d / "log*.parquet"
        m = read_many(files)
        run("spec", "--task", "arm", "--out", model)
        c = run("compare", "--model", model, "--data", data, "--json")
        revs = [{"effects": [], "rmse": c["rmse"], "per_channel": c["rmse_per_channel"]}]
        prev, floor = c, None
        for k in range(a.rounds):
            dg = run("diagnose", "--model", model, "--data", data, "--json")
            floor = dg.get("noise", {"sigma": dg["noise_floor"]})
            if dg["verdict"] == "noise":
                break
            lead = next(e["effect"] for e in dg["ranking"] if e["effect"] != "current_parameters")
            run("effects", "add", lead, "--model", model)
            nxt = d / f"M{k + 1}.yaml"
            run("identify", "--model", model, "--data", data, "--max-iter", a.max_iter, "--out", nxt, "--json")
            model = nxt
            cur = compare(ModelSpec.load(model), m, previous=prev)
            revs.append({"added": lead, "rmse": cur["rmse"], "per_channel": cur["rmse_per_channel"],
                         "worse_channels": cur["worse_channels"], "verdict_before": dg["verdict"]})
            prev = cur
    res = {"duration_s": durations or a.duration, "trials": m.n_trials, "samples_per_trial": m.lengths, "seed": a.seed, "hidden": HIDDEN, "true_noise": TAU_NOISE, "noise_floor": floor,
           "rmse_before": revs[0]["rmse"], "rmse_after": revs[-1]["rmse"],
           "reduction": 1 - revs[-1]["rmse"] / revs[0]["rmse"],
           "after_over_floor": revs[-1]["rmse"] / floor["sigma"] if floor else None,
           "revisions": revs, "wall_s": times, "load_average": os.getloadavg(), "cpus": os.cpu_count()}
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(json.dumps(res, indent=1))
    print(json.dumps({k: v for k, v in res.items() if k != "revisions"}, indent=1))
    for r in revs:
        print(f"{r.get('added', 'plain'):15s} rmse {r['rmse']:.4f}  worse: "
              f"{[(w['channel'], round(w['rise'], 2)) for w in r.get('worse_channels', [])]}")


if __name__ == "__main__":
    main()
