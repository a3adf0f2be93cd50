"""DROID phase 3: policies trained on three parameter choices, tested in sim and reality.

Thesis §5.3.3 (Tab. 5.2, Fig. 5.6) and §5.3.4 (generalisation to other knob positions). The
three policies differ only in the model spec they are trained on:
  DR          Phi_init = N(mu_init, Sigma_init) of params.yaml (Tab. 5.1 columns 2-3)
  DROID_noDR  the identified mean mu_opt, fixed
  DROID_DR    Phi* = N(mu_opt, Sigma_opt) on the parameters the torques identify, Phi_init with its
              sigma widened by `policy.unidentified_widen` on the rest (see prior_where_unidentified)
  DROID_DR_cma  the identified distribution Phi* exactly as CMA-ES left it (the thesis's choice)
'Reality' is the stand-in door with hidden parameters and sensor noise on every observation.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

import pandas as pd

from realgap import tracking
from realgap.droid import figures
from realgap.droid.env import DoorOpenEnv, make_env
from realgap.droid.policy import TrainJob, evaluate, train_many
from realgap.droid.tables import table_5_2
from realgap.gap.reality import reality_spec
from realgap.spec import ModelSpec
from realgap.io import atomic_write_json, atomic_write_text

PIPELINE = "droid"
METHODS = ("DR", "DROID_noDR", "DROID_DR", "DROID_DR_cma")


def prior_where_unidentified(phi: ModelSpec, prior: ModelSpec, identified: list[str], widen: float) -> ModelSpec:
    """Phi* on the identified parameters (their block of Sigma_opt), N(mu_init, (widen*sigma_init)^2) elsewhere.

    Sigma_init is where the search starts ("small values", thesis §5.3.2), not a statement of how
    far off the initial guess may be; for a parameter the data never constrained, `widen` > 1 keeps
    the randomisation from pretending to know more than the guess.
    """
    if phi.free_names != prior.free_names:
        raise ValueError(f"{phi.source}: free parameters differ from {prior.source}'s")
    if not widen > 0:
        raise ValueError(f"params.yaml: field 'droid.policy.unidentified_widen': expected a number > 0, got {widen}")
    keep = np.array([n in identified for n in phi.free_names])
    mean = np.where(keep, phi.mean(), prior.mean())
    cov = np.diag((widen * prior.std()) ** 2)
    cov[np.ix_(keep, keep)] = phi.cov()[np.ix_(keep, keep)]
    return phi.with_distribution(mean, cov)


def unidentified_widen(p: dict) -> float:
    """params.yaml droid.policy.unidentified_widen, required: a silent default would train another DROID_DR."""
    try:
        return float(p["policy"]["unidentified_widen"])
    except KeyError:
        raise ValueError("params.yaml: field 'droid.policy.unidentified_widen' missing: expected a number > 0 "
                         "(sigma_init is multiplied by it where the torques identify nothing; the default is 3.0)") from None


def method_specs(p: dict, models_dir: Path, reports_dir: Path) -> dict[str, ModelSpec]:
    """The spec each method trains on; reads Phi* and the identified parameters of the main dataset."""
    widen = unidentified_widen(p)  # before any file is read: a missing setting is the first thing to say
    init = ModelSpec.from_dict(p["model"], source="params.yaml:droid.model")
    main = p["measure"]["variants"][0]
    phi = ModelSpec.load(Path(models_dir) / f"phi_{main}.yaml")
    evaluation = Path(reports_dir) / "evaluate.json"
    try:
        identified = json.loads(evaluation.read_text())["datasets"][main]["identified"]
    except (OSError, KeyError, ValueError) as exc:
        raise ValueError(f"{evaluation}: field 'datasets.{main}.identified' unreadable ({exc}); "
                         "run droid-evaluate first") from None
    return {"DR": init, "DROID_noDR": phi.with_fixed(phi.mean()),
            "DROID_DR": prior_where_unidentified(phi, init, identified, widen),
            "DROID_DR_cma": phi}


def stage_methods(p: dict, models_dir: Path, reports_dir: Path, out_dir: Path) -> dict[str, str]:
    """droid-methods: one spec file per method, the only thing droid-train and droid-transfer read.

    Its own stage so that a change which leaves the main dataset's Phi* and identified parameters
    as they were (e.g. a second demonstration) rewrites identical files and retrains nothing.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    specs = method_specs(p, models_dir, reports_dir)
    with tracking.stage_run(PIPELINE, "droid-methods",
                            {"unidentified_widen": unidentified_widen(p)}) as run:
        for m, spec in specs.items():
            spec.save(out_dir / f"{m}.yaml")
            run.log_artifact(out_dir / f"{m}.yaml")
    return {m: str(out_dir / f"{m}.yaml") for m in specs}


def load_methods(methods_dir: Path) -> dict[str, ModelSpec]:
    """The specs stage_methods wrote, by method."""
    methods_dir = Path(methods_dir)
    missing = [f"{m}.yaml" for m in METHODS if not (methods_dir / f"{m}.yaml").exists()]
    if missing:
        raise ValueError(f"{methods_dir}: missing {', '.join(missing)}: expected one spec per method "
                         f"({', '.join(METHODS)}); run droid-methods first")
    return {m: ModelSpec.load(methods_dir / f"{m}.yaml") for m in METHODS}


def groups(p: dict, specs: dict[str, ModelSpec]) -> list[tuple[str, ModelSpec, float]]:
    """(name, spec trained on, knob shift): the methods, then one DROID_DR group per knob position."""
    out = [(m, specs[m], 0.0) for m in METHODS]
    return out + [(f"DROID_DR_knob{d * 100:+.0f}cm", specs["DROID_DR"], float(d)) for d in p["policy"]["knob_shifts"]]


def policy_paths(p: dict, policy_dir: Path, group: str) -> list[Path]:
    return [Path(policy_dir) / f"{group}_seed{s}.zip" for s in range(p["policy"]["seeds"])]


def env_config(p: dict, knob_shift: float = 0.0) -> dict:
    """The environment both training and evaluation use; only the physics differs between them."""
    pp = p["policy"]
    noise = {**{k: p["measure"]["noise"][k] for k in ("q", "dq", "tau")}, "knob_offset": pp["knob_offset_noise"]}
    return {**pp["env"], "obs_noise": noise, "knob_shift": float(knob_shift)}


def jobs(p: dict, methods_dir: Path, out_dir: Path) -> list[TrainJob]:
    """`policy.seeds` trainings per group; every group uses the same seeds (only the spec differs)."""
    pp = p["policy"]
    return [TrainJob(path.stem, spec.to_dict(), env_config(p, shift), pp["ppo"], p["seed"] + s, str(path))
            for name, spec, shift in groups(p, load_methods(methods_dir))
            for s, path in enumerate(policy_paths(p, out_dir, name))]


def stage_train(p: dict, methods_dir: Path, out_dir: Path, reports_dir: Path, progress: bool = True) -> dict:
    """Train every policy (in `policy.workers` processes), then record them."""
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    results = train_many(jobs(p, methods_dir, out_dir), workers=p["policy"]["workers"], progress=progress)
    return record_training(p, results, reports_dir)


def record_training(p: dict, results: list[dict], reports_dir: Path) -> dict:
    """Learning curves to CSV, a figure and MLflow (one nested run per policy); train.json metrics."""
    reports_dir = Path(reports_dir)
    reports_dir.mkdir(parents=True, exist_ok=True)
    with tracking.stage_run(PIPELINE, "droid-train", {"policy": p["policy"]}) as parent:
        rows = []
        for r in results:
            with tracking.stage_run(PIPELINE, "droid-train", {"policy": r["name"], "seed": r["seed"]},
                                    run_name=f"train-{r['name']}", nested=True) as run:
                for c in r["curve"]:
                    run.log_metrics({k: c[k] for k in ("return_mean", "success_rate", "angle_mean")}, step=c["timesteps"])
                run.log_metrics({"train_s": r["train_s"]})
            rows += [{"policy": r["name"], **c} for c in r["curve"]]
        curves = pd.DataFrame(rows)
        atomic_write_text(reports_dir / "learning_curves.csv", curves.to_csv(index=False))
        fig = figures.learning_curves(curves, reports_dir / "train" / "learning_curves.png")
        parent.log_figure(fig, "learning_curves.png")
        figures.close(fig)
        metrics = {r["name"]: {"train_s": r["train_s"], "timesteps": r["timesteps"],
                               "final_success_rate": r["curve"][-1]["success_rate"] if r["curve"] else 0.0}
                   for r in results}
        parent.log_metrics({f"{k}.train_s": v["train_s"] for k, v in metrics.items()})
        atomic_write_json(reports_dir / "train.json", metrics)
    return metrics


def _real_env(p: dict, knob_shift: float = 0.0) -> DoorOpenEnv:
    return DoorOpenEnv(reality_spec(p["policy"]["reality"]), env_config(p, knob_shift))


def stage_transfer(p: dict, methods_dir: Path, policy_dir: Path, reports_dir: Path) -> dict:
    """Tab. 5.2, Fig. 5.6 and the generalisation table: every policy in its sim and in reality."""
    pp, policy_dir, reports_dir = p["policy"], Path(policy_dir), Path(reports_dir)
    specs, n, seed = load_methods(methods_dir), pp["eval_runs"], p["seed"]
    out, angles = {}, {}
    with tracking.stage_run(PIPELINE, "droid-transfer", {"policy": pp}) as run:
        for m in METHODS:
            pols = policy_paths(p, policy_dir, m)
            sim = evaluate(pols, make_env(specs[m], env_config(p)), n, seed=seed + 1000)
            real = evaluate(pols, _real_env(p), n, seed=seed + 2000)
            s, r = sim.summary(), real.summary()
            out[m] = {"sim_success": s["success"], "real_success": r["success"],
                      "sim_angle_mean": s["angle_mean"], "sim_angle_std": s["angle_std"],
                      "real_angle_mean": r["angle_mean"], "real_angle_std": r["angle_std"],
                      "sim_steps_mean": s["steps_mean"], "sim_steps_std": s["steps_std"],
                      "real_steps_mean": r["steps_mean"], "real_steps_std": r["steps_std"],
                      "sim_deg_per_step": s["deg_per_step"], "real_deg_per_step": r["deg_per_step"],
                      "success_gap": s["success"] - r["success"], "runs": n, "policies": len(pols)}
            angles[m] = real.max_angle
            run.log_metrics({f"{m}.{k}": v for k, v in out[m].items()})
        gen = {}
        for k, (name, _, shift) in enumerate(groups(p, specs)[len(METHODS):]):
            r = evaluate(policy_paths(p, policy_dir, name), _real_env(p, shift), n, seed=seed + 3000 + 100 * k).summary()
            gen[name] = {"knob_shift_m": float(shift), "real_success": r["success"],
                         "real_angle_mean": r["angle_mean"], "real_angle_std": r["angle_std"], "runs": n}
            run.log_metrics({f"{name}.real_success": r["success"]})
        fig = figures.angle_histograms(angles, reports_dir / "transfer" / "fig5_6_angles.png")
        run.log_figure(fig, "fig5_6_angles.png")
        figures.close(fig)
        atomic_write_text(reports_dir / "real_angles.csv", pd.DataFrame(angles).to_csv(index_label="run"))
        atomic_write_text(reports_dir / "table_5_2.md", table_5_2(out, gen, env_config(p)))
        atomic_write_json(reports_dir / "transfer.json", out)
        atomic_write_json(reports_dir / "generalisation.json", gen)
        run.log_artifact(reports_dir / "table_5_2.md")
    return {"transfer": out, "generalisation": gen}
