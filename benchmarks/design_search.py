"""Why identification on demonstration + designed segment stops short of the optimum (issue 12).

On the default reality (or --reality, a development one): the demonstration + `twist` (the design's first proposal there,
benchmarks/design.py), recorded as benchmarks/design.py does (same seeds), identified with
droid.identify's settings and with one setting changed at a time (--set key=value ...). Per run:
the least-squares warm start's estimate, its Eq. 5.1 cost and the CMA-ES scale it sets, the
CMA-ES trace (elite cost, finger frictions per generation), the final estimate's cost against
the cost at the hidden values, and identify's sigma of the finger frictions with how many sigmas
the hidden values lie away.

Run:  python benchmarks/design_search.py [--set max_iter=120 sigma0=0.3] [--out NAME]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import yaml
from _common import droid_params, environment, load_spec, write_json

import realgap.gap.identify as gid
from realgap.gap.design import command_with
from realgap.gap.identify import DroidObjective, IdentifyConfig, identify
from realgap.droid import heldout
from realgap.gap.reality import Noise, Reality
from realgap.gap.sensitivity import jacobian
from realgap.gap.uncertainty import posterior
from realgap.measurements import read_measurements, write_measurements
from realgap.sim.demo import DemoConfig, make_demo

FOCUS = "finger_friction"
SEGMENT = "twist"
STEPS = (0.5, 0.05)  # finite-difference steps, in sigma_init, of the sigma diagnostic


def data(p: dict, name: str, cache: Path, threads: int):
    """demonstration + twist in reality `name`; on the default reality with benchmarks/design.py's
    seeds (k = 0), elsewhere with a seed of its own apart from droid-heldout-measure's."""
    hidden = heldout.hidden_spec(name)
    f = cache / f"{name}_twist.parquet"
    if f.exists():
        return read_measurements(f), Reality(hidden, Noise(**p["measure"]["noise"])).hidden_values()
    mp = p["measure"]
    seed = p["seed"] + 500 if name == "door" else heldout.noise_seed(p, name) + 1
    demo = make_demo(DemoConfig(start_pose=p["demo"]["start_pose"], open_angle_deg=p["demo"]["open_angle_deg"],
                                rate=p["demo"]["rate"]))
    m0 = Reality(hidden, Noise(**mp["noise"]), mp["trial_jitter"], seed=seed).measure(
        demo, n_trials=mp["n_trials"], nthread=threads)
    reality = Reality(hidden, Noise(**mp["noise"]), mp["trial_jitter"], seed=seed + 1)
    m1 = reality.measure(command_with(m0, SEGMENT), n_trials=mp["n_trials"], nthread=threads)
    cache.mkdir(parents=True, exist_ok=True)
    write_measurements(m1, f)
    return m1, reality.hidden_values()


def run(spec, m, truth, cfg: IdentifyConfig, phi_out: Path | None = None) -> dict:
    ls = {}
    plain = gid._least_squares

    def recording(obj, floor, c):  # the warm start as identify runs it, kept for the report
        x, post, start = plain(obj, floor, c)
        ls.update(x=x, sd=np.sqrt(np.diag(post)), start=start, floor=floor)
        return x, post, start

    gid._least_squares = recording
    try:
        t0 = time.perf_counter()
        r = identify(spec, m, cfg, progress=False)
        wall = time.perf_counter() - t0
    finally:
        gid._least_squares = plain
    if phi_out is not None:
        r.spec.save(phi_out)  # Phi*, for benchmarks/design_policy.py
    names = spec.free_names
    h = np.array([truth[n] for n in names])
    obj = DroidObjective(spec, m, cfg)
    try:
        J = obj(np.array([h, ls["x"], r.mu]))[0]
        # identify's sigma takes its Jacobian with steps of 0.5 sigma_init; a stick-slip element's
        # torque is not smooth in it, so the slope (and sigma) depend on the step: both, noise only
        resid = obj.tau_real.mean(axis=0) - obj.replayer.simulate(r.mu[None])[obj.fit][0]
        step_sd = {str(f): np.sqrt(np.diag(posterior(jacobian(obj.replayer, r.mu, f * spec.std(), obj.fit), resid,
                                                     spec.std())[0])) for f in STEPS}
    finally:
        obj.close()
    sd0 = spec.std()
    scale = np.minimum(sd0, 3.0 * ls["sd"])
    sig = np.array([r.uncertainty["sigma"][n] for n in names])
    foc = [k for k, n in enumerate(names) if n.startswith(FOCUS)]
    return {"config": {k: getattr(cfg, k) for k in ("max_iter", "sigma0", "popsize", "elite", "warm_iters",
                                                      "warm_starts", "floor_factor")},
            "wall_s": wall, "stop_reason": r.stop_reason, "noise_floor": ls["floor"],
            "cost": {"hidden": float(J[0]), "least_squares": float(J[1]), "estimate": float(J[2]),
                     "cost_final_phi_samples": r.cost_final},
            "elite_per_generation": [g["cost_elite"] for g in r.trace],
            "elements": {n: {"hidden": float(h[k]), "least_squares": float(ls["x"][k]), "cma_scale": float(scale[k]),
                             "scale_over_prior": float(scale[k] / sd0[k]), "mu": float(r.mu[k]),
                             "sigma": float(sig[k]), "phi_sigma": float(r.sigma[k]),
                             "off_sigmas": float((r.mu[k] - h[k]) / sig[k]),
                             "off_in_scales": float((ls["x"][k] - h[k]) / scale[k]),
                             "noise_sigma_by_step": {f: float(v[k]) for f, v in step_sd.items()}}
                         for k, n in enumerate(names)},
            "focus_trace": [[g["mu"][k] for k in foc] for g in r.trace]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--set", nargs="*", default=[], help="droid.identify overrides, key=value (YAML values)")
    ap.add_argument("--reality", default="door", help="door (default), a door variant or sample<K> (a development seed)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--cache", default="/tmp/realgap_design_search")
    ap.add_argument("--out", default="design_search")
    a = ap.parse_args()
    p = droid_params()
    spec, source = load_spec()
    over = {k: yaml.safe_load(v) for k, v in (s.split("=", 1) for s in a.set)}
    cfg = IdentifyConfig.from_params(p, nthread=a.threads, **over)
    if a.reality != "door" and heldout.role(p["heldout"], a.reality) != "development":
        raise SystemExit(f"--reality {a.reality}: an evaluation reality; settings are checked on development ones only")
    m, truth = data(p, a.reality, Path(a.cache), a.threads)
    r = run(spec, m, truth, cfg, Path(a.cache) / f"{a.out}_phi.yaml")
    print(f"{a.set or 'droid.identify'}: {r['wall_s']:.0f} s, {r['stop_reason']}")
    print("  Eq. 5.1: hidden {hidden:.5f}, least squares {least_squares:.5f}, estimate {estimate:.5f}".format(**r["cost"]),
          f"(floor {r['noise_floor']:.5f}); elite cost at gen 10/20/last:",
          " ".join(f"{r['elite_per_generation'][i]:.5f}" for i in (9, 19, -1) if i < len(r["elite_per_generation"])))
    for n, e in r["elements"].items():
        print(f"  {n:34s} hidden {e['hidden']:8.4f} LS {e['least_squares']:8.4f} (scale {e['cma_scale']:.3g} = "
              f"{e['scale_over_prior']:.3f} prior, off {e['off_in_scales']:+.1f} scales) -> {e['mu']:8.4f} ± "
              f"{e['sigma']:.3g} ({e['off_sigmas']:+.1f} σ; noise-only σ at steps "
              f"{', '.join(f'{f}: {v:.3g}' for f, v in e['noise_sigma_by_step'].items())})")
    write_json(a.out, {"spec": source, "reality": a.reality, "segment": SEGMENT, "overrides": over, "result": r, "environment": environment()})


if __name__ == "__main__":
    main()
