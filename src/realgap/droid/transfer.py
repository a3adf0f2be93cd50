"""droid-transfer: the trained policies tested in simulation and in reality (DROID phase 3).

Thesis §5.3.3 (Tab. 5.2, Fig. 5.6) and §5.3.4 (generalisation to other knob positions). The
methods differ only in the model spec they are trained on (`realgap.droid.methods`).
'Reality' is the stand-in door with hidden parameters and sensor noise on every observation.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from realgap import tracking
from realgap.droid import policy_figures
from realgap.droid.env import DoorOpenEnv, make_env
from realgap.droid.methods import METHODS, PIPELINE, load_methods
from realgap.droid.policy import evaluate
from realgap.droid.tables import table_5_2
from realgap.droid.training import env_config, groups, policy_paths
from realgap.gap.reality import reality_spec
from realgap.io import atomic_write_json, atomic_write_text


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
        fig = policy_figures.angle_histograms(angles, reports_dir / "transfer" / "fig5_6_angles.png")
        run.log_figure(fig, "fig5_6_angles.png")
        policy_figures.close(fig)
        atomic_write_text(reports_dir / "real_angles.csv", pd.DataFrame(angles).to_csv(index_label="run"))
        atomic_write_text(reports_dir / "table_5_2.md", table_5_2(out, gen, env_config(p)))
        atomic_write_json(reports_dir / "transfer.json", out)
        atomic_write_json(reports_dir / "generalisation.json", gen)
        run.log_artifact(reports_dir / "table_5_2.md")
        # droid-train's curves, drawn here so that redrawing them trains nothing
        policy_figures.learning_curves_file(reports_dir / "learning_curves.csv",
                                            reports_dir / "transfer" / "learning_curves.png")
    return {"transfer": out, "generalisation": gen}
