"""Stage functions of the droid pipeline: pure functions of a params section and paths.

DVC stages (stages/droid_*.py) and the Prefect flow (flows/droid.py) both call these, so a
scheduled run and `dvc repro` do the same work. Each gets the `droid` section as a
realgap.params.ParamsView of what its dvc.yaml entry declares, so reading anything else raises.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np
import pandas as pd

from realgap import tracking
from realgap.droid import figures
from realgap.droid.tables import table_5_1
from realgap.gap.compare import compare
from realgap.gap.cost import rmse_to_trials
from realgap.gap.diagnose import diagnose
from realgap.gap.identify import IdentifyConfig, identify
from realgap.gap.reality import Noise, Reality, reality_spec
from realgap.gap.report import render
from realgap.gap.sensitivity import identifiability, noise_floor
from realgap.spec import ModelSpec
from realgap.io import atomic_write_json, atomic_write_text
from realgap.measurements import read_measurements, write_measurements
from realgap.sim.demo import DemoConfig, load_command, make_demo, save_command
from realgap.sim.replay import Command, Replayer

PIPELINE = "droid"
VALIDATION = "door_poseb"  # the 'door' reality measured with the second demonstration (Fig. 5.4)


def datasets(p: dict) -> list[str]:
    return [*p["measure"]["variants"], VALIDATION]


@dataclass(frozen=True)
class MeasureConfig:
    """params.yaml `droid.measure`: how each hidden reality is measured."""

    n_trials: int
    variants: list
    noise: dict
    trial_jitter: float = 0.0

    def __post_init__(self):
        where = "params.yaml: field 'droid.measure"
        if isinstance(self.n_trials, bool) or not isinstance(self.n_trials, int) or self.n_trials < 1:
            raise ValueError(f"{where}.n_trials': expected an integer >= 1, got {self.n_trials!r}")
        if not isinstance(self.variants, list) or not self.variants or not all(isinstance(v, str) for v in self.variants):
            raise ValueError(f"{where}.variants': expected a non-empty list of reality variants, got {self.variants!r}")
        if VALIDATION in self.variants:
            raise ValueError(f"{where}.variants': '{VALIDATION}' is the validation dataset the stage adds itself")
        if not isinstance(self.noise, dict):
            raise ValueError(f"{where}.noise': expected a mapping of signal group to std, got {self.noise!r}")
        if not self.trial_jitter >= 0:
            raise ValueError(f"{where}.trial_jitter': expected a number >= 0, got {self.trial_jitter!r}")

    @classmethod
    def from_params(cls, d) -> "MeasureConfig":
        known = [f.name for f in fields(cls)]
        unknown = sorted(set(d) - set(known))
        if unknown:
            raise ValueError(f"params.yaml: field 'droid.measure.{unknown[0]}': unknown; expected one of {', '.join(known)}")
        return cls(**{k: d[k] for k in d})


def stage_demo(p: dict, out_dir: Path) -> dict[str, Path]:
    """Demonstrations from the two start poses (Fig. 5.3)."""
    d = p["demo"]
    out = {}
    with tracking.stage_run(PIPELINE, "droid-demo", d) as run:
        for pose in (d["start_pose"], d["validation_pose"]):
            cfg = DemoConfig(start_pose=pose, open_angle_deg=d["open_angle_deg"], rate=d["rate"])
            path = Path(out_dir) / f"demo_{pose}.parquet"
            save_command(make_demo(cfg), path, info={"start_pose": pose})
            out[pose] = path
        run.log_metrics({"duration_s": float(load_command(out[d["start_pose"]]).t[-1])})
    return out


def stage_measure(p: dict, demo_dir: Path, out_dir: Path) -> dict[str, Path]:
    """Replay the demonstrations N times in each hidden reality; write measurements + hidden truth."""
    mp, dp = p["measure"], p["demo"]
    cfg = MeasureConfig.from_params(mp)
    out_dir = Path(out_dir)
    truth, out = {}, {}
    with tracking.stage_run(PIPELINE, "droid-measure", mp) as run:
        for k, name in enumerate(datasets(p)):
            variant, pose = ("door", dp["validation_pose"]) if name == VALIDATION else (name, dp["start_pose"])
            reality = Reality(reality_spec(variant), Noise(**cfg.noise), cfg.trial_jitter, seed=p["seed"] + 100 + k)
            m = reality.measure(load_command(Path(demo_dir) / f"demo_{pose}.parquet"), n_trials=cfg.n_trials)
            m.info.update({"variant": variant, "start_pose": pose})
            path = out_dir / f"{name}.parquet"
            write_measurements(m, path)
            out[name] = path
            truth[name] = reality.hidden_values()
            run.log_metric(f"{name}.door_angle_final_deg", float(np.rad2deg(m.array("door_angle")[:, -1, 0].mean())))
        # The truth is kept apart from the measurements: nothing that identifies ever reads it.
        atomic_write_json(out_dir / "reality_truth.json", truth)
    return out


def identify_config(p: dict) -> IdentifyConfig:
    ip = dict(p["identify"])
    unknown = sorted(set(ip) - set(IdentifyConfig.__dataclass_fields__) - {"seed"})
    if unknown:
        raise ValueError(f"params.yaml: field 'droid.identify.{unknown[0]}': unknown; expected one of "
                         f"{', '.join(k for k in IdentifyConfig.__dataclass_fields__ if k != 'seed')}")
    return IdentifyConfig(**ip, seed=p["seed"])


def stage_identify(p: dict, meas_dir: Path, models_dir: Path, reports_dir: Path, progress: bool = True) -> dict:
    """CMA-ES identification of Phi* for every dataset; metrics in reports/droid/identify.json."""
    spec = ModelSpec.from_dict(p["model"], source="params.yaml:droid.model")
    cfg = identify_config(p)
    models_dir, reports_dir = Path(models_dir), Path(reports_dir)
    metrics: dict = {"variants": {}}
    trace_rows = []
    with tracking.stage_run(PIPELINE, "droid-identify", {"identify": p["identify"], "model": p["model"]}) as parent:
        for name in datasets(p):
            m = read_measurements(Path(meas_dir) / f"{name}.parquet")
            with tracking.stage_run(PIPELINE, "droid-identify", {"dataset": name, **p["identify"]},
                                    run_name=f"identify-{name}", nested=True) as run:
                res = identify(spec, m, cfg, progress=progress,
                               on_generation=lambda r: run.log_metrics(
                                   {"cost_mean": r["cost_mean"], "cost_elite": r["cost_elite"]}, step=r["iteration"]))
                s = res.summary()
                run.log_metrics({k: s[k] for k in ("cost_init", "cost_final", "cost_reduction", "wall_time_s")})
                res.spec.save(models_dir / f"phi_{name}.yaml")
                run.log_artifact(models_dir / f"phi_{name}.yaml")
                fig = figures.cost_trace({name: res.trace}, None)
                run.log_figure(fig, f"cost_{name}.png")
                figures.close(fig)
            metrics["variants"][name] = {k: s[k] for k in ("cost_init", "cost_final", "cost_reduction", "mu", "sigma",
                                                          "generations", "wall_time_s", "stop_reason")}
            trace_rows += [{"dataset": name, "iteration": r["iteration"], "cost_mean": r["cost_mean"],
                            "cost_elite": r["cost_elite"],
                            **{f"mu:{n}": v for n, v in zip(res.names, r["mu"])},
                            **{f"sigma:{n}": v for n, v in zip(res.names, r["sigma"])}} for r in res.trace]
        main = metrics["variants"][p["measure"]["variants"][0]]
        metrics.update(cost_init=main["cost_init"], cost_final=main["cost_final"],
                       cost_reduction=main["cost_reduction"], parameters=spec.free_names,
                       units={e.name: e.unit for e in spec.free})
        parent.log_metrics({"cost_init": metrics["cost_init"], "cost_final": metrics["cost_final"]})
        atomic_write_text(reports_dir / "identify_trace.csv", pd.DataFrame(trace_rows).to_csv(index=False))
        atomic_write_json(reports_dir / "identify.json", metrics)
    return metrics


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
