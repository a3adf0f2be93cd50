"""Experiment design end to end: does the proposed segment identify what the demonstration does not?

Per reality (the default `door` and sampled held-out realities `Task.sample_reality(seed)`):
1. measure the droid demonstration (droid.demo, droid.measure's trials and noise) and identify
   Phi* with droid.identify's settings (params.yaml), from Phi_init (droid.model);
2. `realgap.gap.design` at Phi*: the unidentified elements and the ranked candidate segments;
3. record the demonstration + the first proposal in the same reality (same noise settings) and
   identify again from Phi_init;
4. per element: identify's sigma (`gap.uncertainty`, what the data pin down) before and after,
   the factor it fell by, the design's predicted sigma, and whether the hidden value lies
   within mu +- 2 sigma; and Eq. 5.1 on the second data set at the hidden values and at the estimate;
5. a diagnostic beyond identify: POLISH Levenberg-Marquardt iterations from its estimate (every
   element's Jacobian trusted) and the calibrated sigma there;
6. Eq. 5.1 along each finger friction alone from the estimate (`profile`): flat across the hidden
   value means the record does not tell the two apart, whatever the local sigma says.
Target (issue 12): the finger frictions' sigma falls by >= 3x and the hidden values lie within 2 sigma.
A friction's stick-slip range (`gap.uncertainty.stick_slip_ranges`: identify's 2-sigma statement for
an element that acts through stick and slip, one-sided for a pad that never slipped) is also
checked (`inside_range_after`).

With `--rounds R` steps 2-3 repeat: each round designs at the last Phi* and appends its proposal.
With `--record A B` the candidates A, then B are recorded instead (one identification at the end).
Run:  python benchmarks/design.py [--seeds 1 2] [--variants door_2spring] [--set sigma0=30 max_iter=100] [--rounds 2]
      [--threads 2] [--out NAME]   (results/NAME.json; --set changes the re-identification only,
      step 3: step 1 keeps droid.identify's settings, as the pipeline's Phi*)
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
import yaml
from _common import droid_params, environment, load_spec, polish, write_json

from realgap.gap.design import command_with, design
from realgap.gap.identify import DroidObjective, IdentifyConfig, identify
from realgap.gap.reality import Noise, Reality, reality_spec, sampled_reality_spec
from realgap.sim.demo import DemoConfig, make_demo
from realgap.spec import ModelSpec
from realgap.tasks import get_task

FOCUS = "finger_friction"  # the effect the demonstration's torques do not identify (issue 12)
POLISH = 8  # Levenberg-Marquardt iterations of the diagnostic polish (fixed before it was run)


def one_reality(name: str, hidden, p: dict, spec, threads: int, seed: int, reid: dict | None = None,
                rounds: int = 1, record: list[str] | None = None, rehearse: int = 0, draws: int = 2) -> dict:
    mp = p["measure"]
    cfg = IdentifyConfig.from_params(p, nthread=threads)
    cfg1 = dataclasses.replace(cfg, **(reid or {}))
    demo = make_demo(DemoConfig(start_pose=p["demo"]["start_pose"], open_angle_deg=p["demo"]["open_angle_deg"],
                                rate=p["demo"]["rate"]))
    reality = Reality(hidden, Noise(**mp["noise"]), mp["trial_jitter"], seed=seed)
    truth = reality.hidden_values()
    t0 = time.perf_counter()
    m0 = reality.measure(demo, n_trials=mp["n_trials"], nthread=threads)
    r0 = identify(spec, m0, cfg, progress=False)
    t_id0 = time.perf_counter() - t0
    t0 = time.perf_counter()
    d = design(r0.spec, m0, nthread=threads, rehearse=rehearse, prior=spec, cfg=cfg1, draws=draws)
    t_design = time.perf_counter() - t0
    if not d["proposals"]:  # every candidate loses the grasp at Phi*: nothing safe to record
        return {"reality": name, "reidentify_overrides": reid or {}, "unidentified": d["unidentified"],
                "ranking": [], "refused": d.get("refused"), "recorded": None, "elements": [],
                "cost": {"before": r0.cost_final}, "wall_s": {"identify_demo": t_id0, "design": t_design}}
    # round k records the command so far + the design's first proposal at the current Phi*, re-identifies
    # (the result's `ranking` is the last round's)
    m1, r1, recorded, t_id1 = m0, r0, [], 0.0
    for k in range(len(record) if record else rounds):
        if k and not record:
            d = design(r1.spec, m1, nthread=threads)
            if not d["proposals"]:
                break
        best = d["proposals"][0] if not record else next((x for x in d["proposals"] if x["segment"] == record[k]), None)
        if best is None:
            raise SystemExit(f"--record {record[k]}: not among the design's safe candidates "
                             f"({', '.join(x['segment'] for x in d['proposals'])})")
        m1 = Reality(hidden, Noise(**mp["noise"]), mp["trial_jitter"], seed=seed + 1 + k).measure(
            command_with(m1, best["segment"]), n_trials=mp["n_trials"], nthread=threads)
        recorded.append(best["segment"])
        if record and k < len(record) - 1:
            continue  # --record: one identification, on everything recorded
        t0 = time.perf_counter()
        r1 = identify(spec, m1, cfg1, progress=False)
        t_id1 += time.perf_counter() - t0
    rows = []
    for k, n in enumerate(spec.free_names):
        h = _hidden(truth, n)
        s0, s1 = r0.uncertainty["sigma"][n], r1.uncertainty["sigma"][n]
        rows.append({"element": n, "hidden": h, "mu_before": float(r0.mu[k]), "sigma_before": s0,
                     "mu_after": float(r1.mu[k]), "sigma_after": s1, "fall": s0 / s1 if s1 > 0 else float("inf"),
                     "predicted_sigma_after": best["sigma_after"][n],
                     "inside_2sigma_before": abs(r0.mu[k] - h) <= 2 * s0 if h is not None else None,
                     "inside_2sigma_after": abs(r1.mu[k] - h) <= 2 * s1 if h is not None else None,
                     "not_identified_after": r1.uncertainty["not_identified"].get(n)})
        rng = r1.uncertainty.get("stick_slip_ranges", {}).get(n)
        if rng is not None:  # identify's 2-sigma statement for a stick-slip element (one-sided if `open`)
            rows[-1].update(range_after=rng, inside_range_after=rng["lower"] <= h <= rng["upper"] if h is not None else None)
    focus = [r for r in rows if r["element"].startswith(FOCUS)]
    # is a miss the optimiser's or the data's? Eq. 5.1 on demonstration + segment at the hidden values
    # and at the estimate (one batched rollout)
    # and a diagnostic beyond identify: a Gauss-Newton polish from its estimate, every element trusted
    obj = DroidObjective(spec, m1, cfg1)
    try:
        at = obj(np.array([[_hidden(truth, n) for n in spec.free_names], r1.mu]))[0]
        x, u = polish(obj.replayer, obj.tau_real, obj.t, r1.mu, POLISH)
        polished = {"cost": float(obj(x[None])[0][0]), "iterations": POLISH,
                    "elements": {n: {"mu": float(x[k]), "sigma": u["sigma"][n],
                                     "off_sigmas": (float(x[k]) - _hidden(truth, n)) / u["sigma"][n]}
                                 for k, n in enumerate(spec.free_names)}}
        profile = cost_profile(obj, spec, r1.mu, truth, [r["element"] for r in focus])
    finally:
        obj.close()
    return {"reality": name, "reidentify_overrides": reid or {}, "unidentified": d["unidentified"],
            "ranking": [{k: r[k] for k in ("segment", "information_gain", "rehearsal", "slip_coverage") if k in r}
                        for r in d["proposals"]],
            "recorded": " + ".join(recorded), "elements": rows,
            "focus_min_fall": min(r["fall"] for r in focus),
            "focus_all_inside_2sigma": all(r["inside_2sigma_after"] for r in focus),
            "focus_all_inside_2sigma_or_bound": all(r.get("inside_range_after", r["inside_2sigma_after"]) for r in focus),
            "polished": polished, "profile": profile,
            "cost": {"before": r0.cost_final, "after": r1.cost_final, "after_at_hidden_values": float(at[0]),
                     "after_at_estimate": float(at[1])},
            "wall_s": {"identify_demo": t_id0, "design": t_design, "identify_with_segment": t_id1}}


def cost_profile(obj: DroidObjective, spec, mu: np.ndarray, truth: dict, elements: list[str], n: int = 25) -> dict:
    """Eq. 5.1 along each element alone, the others held at the estimate (one batched rollout per element):
    from mu_init - 3 sigma_init to the larger of mu_init + 3 sigma_init and 1.3x the estimate or the
    hidden value, within the bounds, and at the estimate and the hidden value. A cost flat across the
    hidden value says these data do not tell it from the estimate, whatever identify's local sigma."""
    lo, hi = spec.bounds()
    m0, s0 = spec.mean(), spec.std()
    out = {}
    for name in elements:
        k = spec.free_names.index(name)
        h = _hidden(truth, name)
        top = min(hi[k], max(m0[k] + 3 * s0[k], 1.3 * max(mu[k], h)))
        grid = np.unique(np.r_[np.linspace(max(lo[k], m0[k] - 3 * s0[k]), top, n), mu[k], h])
        X = np.repeat(mu[None], len(grid), axis=0)
        X[:, k] = grid
        J = obj(X)[0]
        out[name] = {"values": grid.tolist(), "cost": J.tolist(), "at_estimate": float(J[grid == mu[k]][0]),
                     "at_hidden": float(J[grid == h][0]), "min": float(J.min()), "argmin": float(grid[np.argmin(J)])}
    return out


def _hidden(truth: dict, element: str):
    """The hidden value of a spec element (e.g. finger_friction.sliding[left]) from Reality.hidden_values()."""
    return float(truth[element]) if element in truth else None


def hash_seed(name: str) -> int:
    """A noise seed per reality that does not depend on which others run with it (the default door
    keeps 0, as before variants were added; a variant takes 100 + its index among the task's)."""
    if name == "door":
        return 0
    if "/" in name:
        return 1 + int(name.split("/")[1])
    return 100 + list(get_task("door").variants).index(name)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, nargs="*", default=[1, 2], help="sampled realities (Task.sample_reality)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--variants", nargs="*", default=[], help="door variants beside the default (e.g. door_2spring)")
    ap.add_argument("--no-default", action="store_true", help="the sampled realities and --variants only")
    ap.add_argument("--set", nargs="*", default=[], help="re-identification overrides of droid.identify, key=value")
    ap.add_argument("--model-set", nargs="*", default=[],
                    help="EFFECT.PARAM=YAML laid over droid.model for both identifications, "
                         "e.g. hinge_spring.rest_angle='{mean: 0.0, std: 0.05}'")
    ap.add_argument("--rounds", type=int, default=1, help="design, record and re-identify this many times in turn")
    ap.add_argument("--record", nargs="*", default=None,
                    help="record these candidate segments in turn instead of the design's first (a diagnostic: "
                         "their predicted sigma is the first design's)")
    ap.add_argument("--rehearse", type=int, default=0,
                    help="rehearse up to this many proposals (gap.rehearse) with the re-identification's settings")
    ap.add_argument("--draws", type=int, default=2, help="rehearsal truths per candidate")
    ap.add_argument("--out", default="design", help="results/NAME.json")
    a = ap.parse_args()
    p = droid_params()
    spec, source = load_spec()
    if a.model_set:
        d = spec.to_dict()
        for item in a.model_set:
            key, value = item.split("=", 1)
            eff, par = key.split(".", 1)
            d["effects"][eff][par] = yaml.safe_load(value)
        source = f"{source} + {' '.join(a.model_set)}"
        spec = ModelSpec.from_dict(d, source=source)
    reid = {k: yaml.safe_load(v) for k, v in (s.split("=", 1) for s in a.set)}
    cases = ([] if a.no_default else [("door", reality_spec("door"))]) + \
        [(v, reality_spec(v)) for v in a.variants] + \
        [(f"sample/{s}", sampled_reality_spec("door", s)) for s in a.seeds]
    out = []
    for name, hidden in cases:
        r = one_reality(name, hidden, p, spec, a.threads, seed=p["seed"] + 500 + 2 * hash_seed(name), reid=reid, rounds=a.rounds,
                        record=a.record, rehearse=a.rehearse, draws=a.draws)
        out.append(r)
        if r["recorded"] is None:
            print(f"{name}: every candidate refused ({r['refused']}); identify {r['wall_s']['identify_demo']:.0f} s")
            write_json(a.out, {"spec": source, "cases": out, "environment": environment()})
            continue
        print(f"{name}: recorded {r['recorded']} (ranking {', '.join(x['segment'] for x in r['ranking'])}); "
              f"identify {r['wall_s']['identify_demo']:.0f} s + {r['wall_s']['identify_with_segment']:.0f} s, "
              f"design {r['wall_s']['design']:.0f} s")
        for x in r["ranking"]:
            if "rehearsal" in x:
                fails = sorted({y["why"] for y in x["rehearsal"]["rehearsals"] if not y["recovered"]})
                print(f"  rehearsed {x['segment']}: recovered {x['rehearsal']['recovered']}/{x['rehearsal']['draws']}, "
                      f"score {x['rehearsal']['score']:.2f}, slip coverage {x['slip_coverage']['share']:.2f}"
                      + (f" ({'; '.join(fails)})" if fails else ""))
        for e in r["elements"]:
            if e["element"].startswith(FOCUS) or not e["inside_2sigma_after"]:
                print(f"  {e['element']:34s} hidden {e['hidden']:.3f}: {e['mu_before']:.3f} ± {e['sigma_before']:.3g} -> "
                      f"{e['mu_after']:.3f} ± {e['sigma_after']:.3g} (fell {e['fall']:.1f}x, predicted "
                      f"± {e['predicted_sigma_after']:.3g}; inside 2σ: {e['inside_2sigma_before']} -> "
                      f"{e['inside_2sigma_after']})")
                if "range_after" in e:
                    print(f"    {e['range_after']['text']}; hidden value inside: {e['inside_range_after']}")
        for n, c in r["profile"].items():
            print(f"  profile {n:26s} Eq. 5.1 at the estimate {c['at_estimate']:.4f}, with this element at its hidden "
                  f"value {c['at_hidden']:.4f}; lowest {c['min']:.4f} at {c['argmin']:.3f}")
        write_json(a.out, {"spec": source, "cases": out, "environment": environment()})


if __name__ == "__main__":
    main()
