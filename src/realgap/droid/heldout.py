"""Tab. 5.2 on held-out realities (issue 12): doors and robots no setting of the pipeline was chosen on.

Per reality (a door variant such as `door_2spring`, or `sample<K>`: `Task.sample_reality(K)`):
measure the demonstration there, identify Phi* from Phi_init, build the methods' specs, train
DROID w/o DR and DROID w/ DR, and test every method in its simulation and in that reality. DR trains
on Phi_init alone, so its policies are the same for every reality: trained once. One table then
gives each method's success per reality with a 95 % binomial interval (over runs) and the 95 %
seeds interval (`intervals`: a bootstrap over training seeds and runs, widened to the Wilson interval
over seeds where that bootstrap collapses), and the mean over realities.

`droid.heldout` of params.yaml: development seeds (settings may be chosen on them) and, apart,
evaluation-only seeds; `realities` is empty by default, so `make run` builds none of this.
"""

from __future__ import annotations

import copy
import json
import zlib
from pathlib import Path

import numpy as np

from realgap import tracking
from realgap.droid import intervals
from realgap.droid.env import DoorOpenEnv, make_env
from realgap.droid.methods import PIPELINE, prior_where_unidentified, unidentified_widen
from realgap.droid.policy import TrainJob, evaluate, train_many
from realgap.droid.training import env_config
from realgap.gap.identify import DroidObjective, IdentifyConfig, identify
from realgap.gap.reality import Noise, Reality, reality_spec, sampled_reality_spec
from realgap.gap.sensitivity import identifiability, noise_floor
from realgap.io import atomic_write_json, atomic_write_text
from realgap.measurements import read_measurements, write_measurements
from realgap.sim.demo import load_command
from realgap.spec import ModelSpec

TASK = "door"
SAMPLE = "sample"  # reality name prefix: sample5 is Task.sample_reality(5)
TRAINED = ("DROID_noDR", "DROID_DR")  # trained per reality; DR (Phi_init) once for all
METHODS = ("DR", *TRAINED)
_WHERE = "params.yaml: field 'droid.heldout"


# ---------------------------------------------------------------- which realities

def sample_seed(name: str) -> int | None:
    """K of `sample<K>`, None for a door variant."""
    if name.startswith(SAMPLE) and name[len(SAMPLE):].isdigit():
        return int(name[len(SAMPLE):])
    return None


def check(h, names) -> None:
    """Development and evaluation seeds apart, every named reality known; the error names the field."""
    dev, ev = list(h["dev_seeds"]), list(h["eval_seeds"])
    both = sorted(set(dev) & set(ev))
    if both:
        raise ValueError(f"{_WHERE}.eval_seeds': seed {both[0]} is also a development seed; "
                         "expected evaluation seeds apart from dev_seeds")
    from realgap.tasks import get_task

    variants = get_task(TASK).variants
    for name in names:
        k = sample_seed(name)
        if k is None and name not in variants:
            raise ValueError(f"{_WHERE}.realities': unknown reality {name!r}; expected a door variant "
                             f"({', '.join(variants)}) or {SAMPLE}<K> with K in dev_seeds or eval_seeds")
        if k is not None and k not in dev + ev:
            raise ValueError(f"{_WHERE}.realities': {name} is neither a development nor an evaluation seed "
                             f"(dev_seeds {dev}, eval_seeds {ev})")


def role(h, name: str) -> str:
    """'development' when settings may have been chosen on it (a development seed, or a door variant
    listed in `dev_variants`), else 'evaluation'."""
    dev = sample_seed(name) in list(h["dev_seeds"]) or name in list(h["dev_variants"])
    return "development" if dev else "evaluation"


def hidden_spec(name: str) -> ModelSpec:
    k = sample_seed(name)
    return reality_spec(name) if k is None else sampled_reality_spec(TASK, k)


def noise_seed(p, name: str) -> int:
    """The reality's sensor-noise seed: fixed per name, whatever else the profile lists."""
    k = sample_seed(name)
    return int(p["seed"]) + 700 + (k if k is not None else zlib.crc32(name.encode()) % 100_000 + 1000)


# ---------------------------------------------------------------- the prior

def prior(p) -> ModelSpec:
    """Phi_init of the held-out realities: droid.model with `heldout.model`'s elements laid over it
    (the door-closer spring's rest angle is free: sampled doors have one)."""
    d = copy.deepcopy(p["model"])
    for eff, params in (p["heldout"]["model"] or {}).items():
        if eff not in d["effects"]:
            raise ValueError(f"{_WHERE}.model.{eff}': droid.model has no effect {eff!r}")
        d["effects"][eff].update(copy.deepcopy(params))
    return ModelSpec.from_dict(d, source="params.yaml:droid.model+droid.heldout.model")


def identify_config(p) -> IdentifyConfig:
    """droid.identify with `heldout.identify`'s overrides."""
    q = {"seed": p["seed"], "identify": {**p["identify"], **(p["heldout"]["identify"] or {})}}
    return IdentifyConfig.from_params(q, where="droid", source="params.yaml")


# ---------------------------------------------------------------- stages, per reality

def stage_measure(p, name: str, demo_dir: Path, out_dir: Path) -> Path:
    """The main demonstration replayed `measure.n_trials` times in reality `name`; its truth kept apart."""
    check(p["heldout"], [name])
    mp, out_dir = p["measure"], Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tracking.stage_run(PIPELINE, "droid-heldout-measure", {"reality": name}, run_name=f"measure-{name}"):
        reality = Reality(hidden_spec(name), Noise(**mp["noise"]), mp["trial_jitter"], seed=noise_seed(p, name))
        m = reality.measure(load_command(Path(demo_dir) / f"demo_{p['demo']['start_pose']}.parquet"),
                            n_trials=mp["n_trials"])
        m.info.update({"reality": name})
        write_measurements(m, out_dir / "measurements.parquet")
        atomic_write_json(out_dir / "truth.json", reality.hidden_values())
    return out_dir / "measurements.parquet"


def stage_identify(p, name: str, meas_dir: Path, models_dir: Path, reports_dir: Path, progress: bool = False) -> dict:
    """Phi* in reality `name`, what the torques identify, and the methods' specs (droid-methods' rules)."""
    init, cfg = prior(p), identify_config(p)
    widen = unidentified_widen(p)
    meas_dir, models_dir, reports_dir = Path(meas_dir), Path(models_dir), Path(reports_dir)
    m = read_measurements(meas_dir / "measurements.parquet")
    with tracking.stage_run(PIPELINE, "droid-heldout-identify", {"reality": name}, run_name=f"identify-{name}") as run:
        res = identify(init, m, cfg, progress=progress)
        obj = DroidObjective(init, m, cfg)  # its replayer serves both
        try:
            at_means = cost_at_means(obj, init.mean(), res.mu)
            ida = identifiability(init, obj.replayer, res.spec.mean(), noise_floor(m.array("tau")))
        finally:
            obj.close()
        specs = {"DR": init, "DROID_noDR": res.spec.with_fixed(res.spec.mean()),
                 "DROID_DR": prior_where_unidentified(res.spec, init, ida["identified"], widen)}
        for method, spec in specs.items():
            spec.save(models_dir / f"{method}.yaml")
        res.spec.save(models_dir / "phi.yaml")
        truth = json.loads((meas_dir / "truth.json").read_text())
        s = res.summary()
        mu, sd = res.spec.mean(), res.spec.std()
        out = {"reality": name, "role": role(p["heldout"], name), **{k: s[k] for k in (
            "cost_init", "cost_final", "cost_reduction", "wall_time_s", "stop_reason")}, **at_means,
            "noise_floor": ida["noise_floor"], "identified": ida["identified"],
            "elements": {n: {"hidden": float(truth[n]), "mu": float(mu[k]), "sigma": float(sd[k]),
                             "within_2sigma": bool(abs(truth[n] - mu[k]) <= 2 * sd[k])}
                         for k, n in enumerate(init.free_names)}}
        run.log_metrics({k: s[k] for k in ("cost_init", "cost_final", "wall_time_s")})
        atomic_write_json(reports_dir / "identify.json", out)
    return out


def cost_at_means(obj: DroidObjective, mu_init: np.ndarray, mu: np.ndarray) -> dict:
    """Eq. 5.1 at Phi_init's mean and at Phi*'s, one batched rollout. identify's cost_init and
    cost_final are means over `popsize` samples of each distribution: Monte-Carlo estimates whose
    grasp-loss penalty (c = 10 for a lost knob) makes them noisy and, where Phi* stays wide along
    what the data do not see, larger for Phi* than for Phi_init although its mean fits better."""
    J, lost = obj(np.array([mu_init, mu]))
    return {"cost_at_mu_init": float(J[0]), "cost_at_mu": float(J[1]), "lost_at_mu": bool(lost[1])}


def _jobs(p, methods: tuple, methods_dir: Path, out_dir: Path) -> list[TrainJob]:
    """`heldout.policy.seeds` trainings per method, the same seeds for every method and reality."""
    hp = p["heldout"]["policy"]
    ppo = {**p["policy"]["ppo"], "total_timesteps": int(hp["total_timesteps"])}
    return [TrainJob(f"{m}_seed{s}", ModelSpec.load(Path(methods_dir) / f"{m}.yaml").to_dict(), env_config(p),
                     ppo, p["seed"] + s, str(Path(out_dir) / f"{m}_seed{s}.zip"), dict(hp.get("gate") or {}))
            for m in methods for s in range(int(hp["seeds"]))]


def stage_train_dr(p, out_dir: Path, progress: bool = False) -> dict:
    """DR's policies: Phi_init is the same for every reality, so they are trained once."""
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    prior(p).save(Path(out_dir) / "DR.yaml")
    return stage_train(p, out_dir, out_dir, ("DR",), progress)


def stage_train(p, methods_dir: Path, out_dir: Path, methods: tuple = TRAINED, progress: bool = False) -> dict:
    """Train `methods` on their specs in methods_dir (per reality: TRAINED)."""
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    results = train_many(_jobs(p, methods, methods_dir, out_dir), workers=p["policy"]["workers"], progress=progress)
    out = {r["name"]: {"train_s": r["train_s"], "timesteps": r["timesteps"],
                       "final_success_rate": r["curve"][-1]["success_rate"] if r["curve"] else 0.0,
                       **({"gate": r["gate"]} if "gate" in r else {})} for r in results}
    atomic_write_json(Path(out_dir) / "train.json", out)
    return out


def policy_files(p, policy_dir: Path, method: str) -> list[Path]:
    return [Path(policy_dir) / f"{method}_seed{s}.zip" for s in range(int(p["heldout"]["policy"]["seeds"]))]


def stage_transfer(p, name: str, methods_dir: Path, dr_dir: Path, policy_dir: Path, out: Path) -> dict:
    """Every method `heldout.policy.eval_runs` times in its simulation and in reality `name` (run k uses
    training seed k mod seeds), with per-run outcomes for the intervals."""
    hp = p["heldout"]
    real = DoorOpenEnv(hidden_spec(name), env_config(p))
    res = {"reality": name, "role": role(hp, name), "methods": {}}
    with tracking.stage_run(PIPELINE, "droid-heldout-transfer", {"reality": name}, run_name=f"transfer-{name}") as run:
        for m in METHODS:
            pols = policy_files(p, dr_dir if m == "DR" else policy_dir, m)
            cell = transfer_cell(p, pols, ModelSpec.load(Path(methods_dir) / f"{m}.yaml"), real)
            res["methods"][m] = cell
            run.log_metrics({f"{m}.sim_success": cell["sim"]["rate"], f"{m}.real_success": cell["real"]["rate"]})
    atomic_write_json(Path(out), res)
    return res


def transfer_cell(p, pols: list[Path], spec: ModelSpec, real: DoorOpenEnv) -> dict:
    """One method's `heldout.policy.eval_runs` runs in its simulation `spec` and in `real` (run k by
    policy k mod len(pols)), with their intervals and the per-run outcomes they came from."""
    hp = p["heldout"]
    n, seed, boot = int(hp["policy"]["eval_runs"]), int(p["seed"]), int(hp["bootstrap"])
    who = np.arange(n) % len(pols)
    cell = {}
    for where, env, s0 in (("sim", make_env(spec, env_config(p)), seed + 1000), ("real", real, seed + 2000)):
        r = evaluate(pols, env, n, seed=s0)
        cell[where] = {**intervals.summarise(r.success, who, boot, seed), "angle_mean": float(r.max_angle.mean()),
                       "success_per_run": r.success.astype(int).tolist(), "policy_per_run": who.tolist()}
    return cell


# ---------------------------------------------------------------- the table

_LABELS = {"DR": "DR (Phi_init)", "DROID_noDR": "DROID w/o DR (mu_opt)",
           "DROID_DR": "DROID w/ DR (Phi*, widened prior where unidentified)"}


def _pct(c: dict) -> str:
    b, s = c["binomial95"], c["seeds95"]
    return (f"{100 * c['rate']:.0f} % [{100 * b[0]:.0f}, {100 * b[1]:.0f}] "
            f"[{100 * s[0]:.0f}, {100 * s[1]:.0f}]")


def mean_over_realities(cells: list[dict], n_boot: int, seed: int) -> dict:
    """Mean success over realities; its bootstrap interval averages each reality's replicates, and its
    seeds interval is their hull with the Wilson interval over training seeds of the per-seed means."""
    rng = np.random.default_rng(seed)
    reps = np.mean([intervals.bootstrap_replicates(c["success_per_run"], c["policy_per_run"], n_boot, rng)
                    for c in cells], axis=0)
    boot = intervals.percentile(reps)
    per_seed = np.mean([c["per_seed"] for c in cells], axis=0)
    return {"rate": float(np.mean([c["rate"] for c in cells])), "seeds_runs95": boot,
            "seeds95": intervals.seeds_interval(boot, per_seed)}


def _cell(c: dict, n_boot: int, seed: int) -> dict:
    """A transfer cell's intervals recomputed from its runs, so the table follows `intervals` without
    re-running any transfer."""
    return {**c, **intervals.summarise(c["success_per_run"], c["policy_per_run"], n_boot, seed)}


def stage_table(p, reports_dir: Path, realities: list[str], md_path: Path, json_path: Path) -> dict:
    """One table of every method's success in simulation and in reality per reality, and their means
    (written beside reports_dir, not into it: the per-reality reports there are this stage's inputs)."""
    hp, reports_dir = p["heldout"], Path(reports_dir)
    runs = {r: json.loads((reports_dir / r / "transfer.json").read_text()) for r in realities}
    for r in realities:
        runs[r]["methods"] = {m: {w: _cell(c, int(hp["bootstrap"]), int(p["seed"])) for w, c in cell.items()
                                  if w in ("sim", "real")} for m, cell in runs[r]["methods"].items()}
    ident = {r: json.loads((reports_dir / r / "identify.json").read_text()) for r in realities}
    head = "| reality | role | Eq. 5.1 at μ_init → μ* [N·m] (floor; mean over Φ* samples) | " + " | ".join(
        f"{_LABELS[m]} {w}" for m in METHODS for w in ("sim", "real")) + " |"
    lines = [head, "|" + "---|" * (3 + 2 * len(METHODS))]
    for r in realities:
        i = ident[r]
        lines.append(f"| {r} | {runs[r]['role']} | {i['cost_at_mu_init']:.3f} → {i['cost_at_mu']:.4f} ({i['noise_floor']:.3f}; "
                     f"{i['cost_final']:.4f}) | "
                     + " | ".join(_pct(runs[r]["methods"][m][w]) for m in METHODS for w in ("sim", "real")) + " |")
    summary = {}
    for group in ("evaluation", "all"):
        chosen = [r for r in realities if group == "all" or runs[r]["role"] == group]
        if not chosen:
            continue
        summary[group] = {m: {w: mean_over_realities([runs[r]["methods"][m][w] for r in chosen], int(hp["bootstrap"]),
                                                     int(p["seed"])) for w in ("sim", "real")} for m in METHODS}
        lines.append(f"| mean, {group} realities ({len(chosen)}) | | | " + " | ".join(
            f"{100 * c['rate']:.0f} % [{100 * c['seeds95'][0]:.0f}, {100 * c['seeds95'][1]:.0f}]"
            for m in METHODS for c in (summary[group][m]["sim"], summary[group][m]["real"])) + " |")
    pol = hp["policy"]
    md = ["# Tab. 5.2 on held-out realities", "", *lines, "",
          f"Each cell: success rate (door past 30°) over {pol['eval_runs']} runs spread over {pol['seeds']} training "
          f"seeds ({pol['total_timesteps']} PPO steps each), then its 95 % Wilson interval over runs, then the 95 % "
          "seeds interval (the one a rerun with other policies should fall in): the hull of a bootstrap over "
          "training seeds and runs and the Wilson interval over seeds (one draw per policy), so a cell whose "
          "seeds all agree does not collapse to a point. 'sim' is the spec the method trained on; 'real' the "
          "held-out reality. Means: each reality weighs the same; their interval is the hull of the averaged "
          "bootstrap replicates and the Wilson interval over seeds of the per-seed means."]
    atomic_write_text(Path(md_path), "\n".join(md) + "\n")
    out = {"realities": {r: {m: {w: {k: runs[r]["methods"][m][w][k] for k in ("rate", "binomial95", "seeds_runs95", "seeds95", "per_seed")}
                                 for w in ("sim", "real")} for m in METHODS} for r in realities},
           "mean": summary}
    atomic_write_json(Path(json_path), out)
    return out


# ---------------------------------------------------------------- two runs' agreement

def agreement(a: dict, b: dict, interval: str = "binomial95") -> dict:
    """Two `droid_heldout.json` tables of the same realities (issue 12's rerun check): per reality, method
    and world, whether each run's rate lies inside the other's `interval` ('binomial95',
    'seeds_runs95' or 'seeds95'), and whether the conclusion "DROID w/ DR succeeds >= 80 % in reality,
    lower end of that interval >= 70 %" is the same in both. Realities in only one table are listed,
    not compared."""
    ra, rb = a["realities"], b["realities"]
    cells, verdicts = [], {}

    def inside(c: dict, d: dict) -> bool:
        return d[interval][0] - 1e-12 <= c["rate"] <= d[interval][1] + 1e-12

    for r in sorted(set(ra) & set(rb)):
        for m in METHODS:
            for w in ("sim", "real"):
                ca, cb = ra[r][m][w], rb[r][m][w]
                cells.append({"reality": r, "method": m, "where": w, "rates": [ca["rate"], cb["rate"]],
                              "agree": bool(inside(ca, cb) and inside(cb, ca))})
        meets = [x[r]["DROID_DR"]["real"]["rate"] >= 0.8 and x[r]["DROID_DR"]["real"][interval][0] >= 0.7
                 for x in (ra, rb)]
        verdicts[r] = {"droid_dr_target_met": meets, "agree": meets[0] == meets[1]}
    return {"interval": interval, "cells": cells, "verdicts": verdicts,
            "only_one": sorted(set(ra) ^ set(rb)),
            "all_rates_agree": all(c["agree"] for c in cells), "conclusions_agree": all(v["agree"] for v in verdicts.values())}
