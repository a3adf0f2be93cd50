"""droid-evaluate: before/after torques, Tab. 5.1, Fig. 5.4/5.5, the checks against the hidden truth and
the gap-loop page of the identified model."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from realgap import tracking
from realgap.droid import figures
from realgap.droid.datasets import PIPELINE, VALIDATION, datasets
from realgap.droid.tables import table_5_1
from realgap.gap.compare import compare
from realgap.gap.cost import rmse_to_trials
from realgap.gap.diagnose import diagnose
from realgap.gap.report import render
from realgap.gap.sensitivity import identifiability, noise_floor
from realgap.io import atomic_write_json, atomic_write_text
from realgap.measurements import read_measurements
from realgap.sim.replay import Command, Replayer
from realgap.spec import ModelSpec


def stage_evaluate(p: dict, meas_dir: Path, models_dir: Path, reports_dir: Path) -> dict:
    """Before/after torques, Tab. 5.1, Fig. 5.4/5.5 and the checks against the hidden truth."""
    meas_dir, models_dir, reports_dir = Path(meas_dir), Path(models_dir), Path(reports_dir)
    fig_dir = reports_dir / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    init = ModelSpec.from_dict(p["model"], source="params.yaml:droid.model")
    ident = json.loads((reports_dir / "identify.json").read_text())
    truth = json.loads((meas_dir / "reality_truth.json").read_text())
    trace = pd.read_csv(reports_dir / "identify_trace.csv")
    names = init.free_names
    out: dict = {"datasets": {}}
    phis = {n: ModelSpec.load(models_dir / f"phi_{n}.yaml") for n in datasets(p)}
    with tracking.stage_run(PIPELINE, "droid-evaluate", {"datasets": datasets(p)}) as run:
        for name, phi in phis.items():
            m = read_measurements(meas_dir / f"{name}.parquet")
            tau = m.array("tau")
            rep = Replayer(init, Command.from_measurements(m), nthread=p["identify"].get("nthread"))
            sim = rep.simulate(np.array([init.mean(), phi.mean()]))["tau"]
            rmse = rmse_to_trials(sim, tau).mean(axis=1)
            mu, sd = phi.mean(), phi.std()
            t = np.array([truth[name][n] for n in names])
            ida = identifiability(init, rep, mu, noise_floor(tau))
            rep.close()
            covered = {n: bool(abs(t[k] - mu[k]) <= 2 * sd[k]) for k, n in enumerate(names) if n in ida["identified"]}
            out["datasets"][name] = {
                "rmse_init": float(rmse[0]), "rmse_opt": float(rmse[1]), "noise_floor": ida["noise_floor"],
                "identified": ida["identified"], "truth_within_2sigma": covered,
                "truth_coverage": float(np.mean(list(covered.values()))) if covered else float("nan"),
                "z": {n: float((t[k] - mu[k]) / sd[k]) if sd[k] > 0 else float("inf") for k, n in enumerate(names)},
                "sensitivity": ida["sensitivity"], "posterior_sigma": ida["posterior_sigma"],
            }
            if name == p["measure"]["variants"][0]:
                j = int(np.argmax(np.abs(sim[0] - tau[0]).mean(axis=0) - np.abs(sim[1] - tau[0]).mean(axis=0)))
                tt = m.time()
                atomic_write_text(reports_dir / "torque_before_after.csv", pd.DataFrame(
                    {"t": tt, "real": tau[0, :, j], "before": sim[0, :, j], "after": sim[1, :, j]}).to_csv(index=False))
                fig = figures.torque_overlay(tt, tau[0, :, j], sim[0, :, j], sim[1, :, j], j + 1, fig_dir / "fig5_5a_torque.png")
                run.log_figure(fig, "fig5_5a_torque.png")
                figures.close(fig)
        variants = p["measure"]["variants"]
        stiff = [phis[v].mean()[names.index("hinge_spring.stiffness")] for v in variants]
        out["stiffness_by_variant"] = dict(zip(variants, map(float, stiff)))
        out["stiffness_rises_with_springs"] = bool(np.all(np.diff(stiff) > 0))
        a, b = phis[variants[0]], phis[VALIDATION]
        agree = {n: bool(abs(a.mean()[k] - b.mean()[k]) <= a.std()[k] + b.std()[k]) for k, n in enumerate(names)}
        ident_a = out["datasets"][variants[0]]["identified"]
        out["pose_agreement"] = agree
        out["pose_agreement_identified"] = float(np.mean([agree[n] for n in ident_a])) if ident_a else float("nan")
        out["cost_reduction"] = ident["cost_reduction"]
        run.log_metrics({"cost_reduction": out["cost_reduction"],
                         "truth_coverage": out["datasets"][variants[0]]["truth_coverage"],
                         "pose_agreement_identified": out["pose_agreement_identified"]})
        # Fig. 5.5b/c and Fig. 5.4
        main = trace[trace.dataset == variants[0]]
        recs = [{"iteration": int(r.iteration), "mu": [r[f"mu:{n}"] for n in names],
                 "sigma": [r[f"sigma:{n}"] for n in names]} for _, r in main.iterrows()]
        show = [n for n in ("hinge_friction.frictionloss", "hinge_damping.damping", "joint_damping.damping[joint1]") if n in names]
        for fig, fname in (
            (figures.mu_sigma_trace(recs, names, show, fig_dir / "fig5_5b_mu_sigma.png", phis[variants[0]].mean(),
                                    [truth[variants[0]][n] for n in names]), "fig5_5b_mu_sigma.png"),
            (figures.cost_trace({d: [{"iteration": int(r.iteration), "cost_mean": r.cost_mean} for _, r in g.iterrows()]
                                 for d, g in trace.groupby("dataset", sort=False)}, fig_dir / "fig5_5c_cost.png"), "fig5_5c_cost.png"),
            (figures.pose_distributions(names, a.mean(), a.std(), b.mean(), b.std(), fig_dir / "fig5_4_poses.png"), "fig5_4_poses.png"),
        ):
            run.log_figure(fig, fname)
            figures.close(fig)
        # the gap-loop page for this run: the identified model of the main dataset vs its measurements
        m0 = read_measurements(meas_dir / f"{variants[0]}.parquet")
        phi0 = phis[variants[0]]
        revs = [{"rmse": out["datasets"][variants[0]]["rmse_init"]}, {"rmse": out["datasets"][variants[0]]["rmse_opt"]}]
        page = render(phi0, m0, compare(phi0, m0), diagnose(phi0, m0), revs, f"droid: {variants[0]}, identified model")
        atomic_write_text(reports_dir / "report.html", page)
        run.log_artifact(reports_dir / "report.html")
        md = table_5_1(init, {v: phis[v] for v in variants}, truth[variants[0]])
        atomic_write_text(reports_dir / "table_5_1.md", md)
        run.log_artifact(reports_dir / "table_5_1.md")
        atomic_write_json(reports_dir / "evaluate.json", out)
    return out
