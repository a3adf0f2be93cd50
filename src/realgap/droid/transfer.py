"""DROID phase 3: policies trained on three parameter choices, tested in sim and reality.

Thesis §5.3.3 (Tab. 5.2, Fig. 5.6) and §5.3.4 (generalisation to other knob positions). The
three policies differ only in the model spec they are trained on:
  DR          Phi_init = N(mu_init, Sigma_init) of params.yaml (Tab. 5.1 columns 2-3)
  DROID_noDR  the identified mean mu_opt, fixed
  DROID_DR    the identified distribution Phi* = N(mu_opt, Sigma_opt)
'Reality' is the stand-in door with hidden parameters and sensor noise on every observation.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from realgap import tracking
from realgap.droid import figures
from realgap.droid.env import DoorOpenEnv, make_env
from realgap.droid.policy import TrainJob, evaluate, train_many
from realgap.droid.tables import table_5_2
from realgap.gap.reality import reality_spec
from realgap.gap.spec import ModelSpec
from realgap.io import atomic_write_json, atomic_write_text

PIPELINE = "droid"
METHODS = ("DR", "DROID_noDR", "DROID_DR")


def method_specs(p: dict, models_dir: Path) -> dict[str, ModelSpec]:
    init = ModelSpec.from_dict(p["model"], source="params.yaml:droid.model")
    phi = ModelSpec.load(Path(models_dir) / f"phi_{p['measure']['variants'][0]}.yaml")
    return {"DR": init, "DROID_noDR": phi.with_fixed(phi.mean()), "DROID_DR": phi}


def _shift_name(shift: float) -> str:
    return f"DROID_DR_knob{shift * 100:+.0f}cm"


def env_config(p: dict, knob_shift: float = 0.0) -> dict:
    """The environment both training and evaluation use; only the physics differs between them."""
    pp = p["policy"]
    noise = {**{k: p["measure"]["noise"][k] for k in ("q", "dq", "tau")}, "knob_offset": pp["knob_offset_noise"]}
    return {**pp["env"], "obs_noise": noise, "knob_shift": float(knob_shift)}


def jobs(p: dict, models_dir: Path, out_dir: Path) -> list[TrainJob]:
    """The three Tab. 5.2 policies, then one Phi* policy per generalisation knob position."""
    specs = method_specs(p, models_dir)
    pp, seed = p["policy"], p["seed"]
    out = [TrainJob(m, specs[m].to_dict(), env_config(p), pp["ppo"], seed + 10 * k, str(Path(out_dir) / f"{m}.zip"))
           for k, m in enumerate(METHODS)]
    for k, shift in enumerate(pp["knob_shifts"]):
        name = _shift_name(shift)
        out.append(TrainJob(name, specs["DROID_DR"].to_dict(), env_config(p, shift), pp["ppo"], seed + 100 + k,
                            str(Path(out_dir) / f"{name}.zip")))
    return out


def stage_train(p: dict, models_dir: Path, out_dir: Path, reports_dir: Path, progress: bool = True,
                only: list[str] | None = None) -> dict:
    """Train every policy (in `policy.workers` processes); learning curves to CSV and MLflow."""
    todo = [j for j in jobs(p, models_dir, out_dir) if only is None or j.name in only]
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    with tracking.stage_run(PIPELINE, "droid-train", {"policy": p["policy"]}) as parent:
        results = train_many(todo, workers=p["policy"]["workers"], progress=progress)
        rows = []
        for r in results:
            with tracking.stage_run(PIPELINE, "droid-train", {"policy": r["name"], "seed": r["seed"]},
                                    run_name=f"train-{r['name']}", nested=True) as run:
                for c in r["curve"]:
                    run.log_metrics({k: c[k] for k in ("return_mean", "success_rate", "angle_mean")}, step=c["timesteps"])
                run.log_metrics({"train_s": r["train_s"]})
            rows += [{"policy": r["name"], **c} for c in r["curve"]]
        curves = pd.DataFrame(rows)
        Path(reports_dir).mkdir(parents=True, exist_ok=True)
        curves.to_csv(Path(reports_dir) / "learning_curves.csv", index=False)
        fig = figures.learning_curves(curves, Path(reports_dir) / "train" / "learning_curves.png")
        parent.log_figure(fig, "learning_curves.png")
        figures.close(fig)
        metrics = {r["name"]: {"train_s": r["train_s"], "timesteps": r["timesteps"],
                               "final_success_rate": r["curve"][-1]["success_rate"] if r["curve"] else 0.0}
                   for r in results}
        parent.log_metrics({f"{k}.train_s": v["train_s"] for k, v in metrics.items()})
        atomic_write_json(Path(reports_dir) / "train.json", metrics)
    return metrics


def _real_env(p: dict, knob_shift: float = 0.0) -> DoorOpenEnv:
    return DoorOpenEnv(reality_spec(p["policy"]["reality"]), env_config(p, knob_shift))


def stage_transfer(p: dict, models_dir: Path, policy_dir: Path, reports_dir: Path) -> dict:
    """Tab. 5.2, Fig. 5.6 and the generalisation table: every policy in its sim and in reality."""
    pp, policy_dir, reports_dir = p["policy"], Path(policy_dir), Path(reports_dir)
    specs, n, seed = method_specs(p, models_dir), pp["eval_runs"], p["seed"]
    out, angles = {}, {}
    with tracking.stage_run(PIPELINE, "droid-transfer", {"policy": pp}) as run:
        for m in METHODS:
            sim = evaluate(policy_dir / f"{m}.zip", make_env(specs[m], env_config(p)), n, seed=seed + 1000)
            real = evaluate(policy_dir / f"{m}.zip", _real_env(p), n, seed=seed + 2000)
            s, r = sim.summary(), real.summary()
            out[m] = {"sim_success": s["success"], "real_success": r["success"],
                      "sim_angle_mean": s["angle_mean"], "sim_angle_std": s["angle_std"],
                      "real_angle_mean": r["angle_mean"], "real_angle_std": r["angle_std"],
                      "sim_steps_mean": s["steps_mean"], "sim_steps_std": s["steps_std"],
                      "real_steps_mean": r["steps_mean"], "real_steps_std": r["steps_std"],
                      "sim_deg_per_step": s["deg_per_step"], "real_deg_per_step": r["deg_per_step"],
                      "success_gap": s["success"] - r["success"], "runs": n}
            angles[m] = real.max_angle
            run.log_metrics({f"{m}.{k}": v for k, v in out[m].items()})
        gen = {}
        for k, shift in enumerate(pp["knob_shifts"]):
            name = _shift_name(shift)
            r = evaluate(policy_dir / f"{name}.zip", _real_env(p, shift), n, seed=seed + 3000 + 100 * k).summary()
            gen[name] = {"knob_shift_m": float(shift), "real_success": r["success"],
                         "real_angle_mean": r["angle_mean"], "real_angle_std": r["angle_std"], "runs": n}
            run.log_metrics({f"{name}.real_success": r["success"]})
        fig = figures.angle_histograms(angles, reports_dir / "transfer" / "fig5_6_angles.png")
        run.log_figure(fig, "fig5_6_angles.png")
        figures.close(fig)
        pd.DataFrame({m: a for m, a in angles.items()}).to_csv(reports_dir / "real_angles.csv", index_label="run")
        atomic_write_text(reports_dir / "table_5_2.md", table_5_2(out, gen, env_config(p)))
        atomic_write_json(reports_dir / "transfer.json", out)
        atomic_write_json(reports_dir / "generalisation.json", gen)
        run.log_artifact(reports_dir / "table_5_2.md")
    return {"transfer": out, "generalisation": gen}
