"""Stage functions of `tactile-train` (the TD3 students of the six methods) and of the grasp part
of `tactile-evaluate` (Tab. 6.1, Fig. 6.6/6.7, metrics.json's `gap`). Pure functions of the
`tactile` params and paths, called by the DVC stages and the Prefect flow.
"""

from __future__ import annotations

import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from realgap import tracking
from realgap.io import atomic_write_json
from realgap.rl import ensemble
from realgap.tactile import evaluate as ev
from realgap.tactile import files
from realgap.tactile import grasp_scene as GS
from realgap.tactile import identify as idf
from realgap.tactile import indentation as ind
from realgap.tactile import pipeline as P
from realgap.tactile import reality
from realgap.tactile import sensor as S
from realgap.tactile import student as ST
from realgap.tactile import student_dagger as DG
from realgap.tactile import student_skin as SK
from realgap.tactile.grasp_stage import PIPELINE, pad_dynamics, planning_from_params, read_transitions, training_objects

SKINS = "skins.npz"


def build_skins(p, calib_dir: Path, indent_dir: Path, omega_file: Path) -> SK.Skins:
    """The three skins of the student's environments: Ω_init, Ω* and the stand-in's hidden sheet,
    with each one's calibration scale (its maximum over the small-sphere calibration set, as the
    encoders' frames are scaled)."""
    prior, omega = idf.Prior.from_params(p["prior"]), P.load_omega(omega_file)
    uv, prof = P.load_uv(calib_dir), ind.Profile.from_params(p["profile"])
    cal = files.read_indentations(Path(indent_dir) / "calibration.parquet")
    threads = int(p["workers"])
    mu = P.calibrated(omega, prior)
    init = np.tile(prior.mean, (S.N_TAXELS, 1))
    log_mean = np.tile(np.log(prior.mean), (S.N_TAXELS, 1))
    cov = np.tile(np.diag(prior.log_std ** 2), (S.N_TAXELS, 1, 1))
    log_mean[omega["taxels"]] = np.log(omega["mean"])
    cov[omega["taxels"]] = omega["cov_laplace"] * np.outer(prior.log_std, prior.log_std)
    sheet = reality.make_sheet(p["reality"], P.GEO)
    real = ev.baseline_free(cal.responses, int(p["evaluate"]["baseline_samples"]))
    return SK.Skins(
        grid_uv=S.grid_uv(P.GEO), init_mean=prior.mean, init_log_std=prior.log_std, lower=prior.lower,
        upper=prior.upper, cal_uv=uv, cal_mean=mu, cal_log_mean=log_mean,
        cal_chol=np.linalg.cholesky(cov + 1e-12 * np.eye(len(prior.mean))),
        scale_init=ev.scales(P.respond(S.grid_uv(P.GEO), init, np.inf, cal, prof, threads)),
        scale_cal=ev.scales(P.respond(uv, mu, None, cal, prof, threads)), scale_real=ev.scales(real),
        real_uv=sheet.uv, real_dynamics=sheet.dynamics, real_gain=sheet.gain, real_baseline=sheet.baseline,
        real_saturation=sheet.saturation, real_noise=sheet.noise)


def _methods(names) -> list[str]:
    for n in names:
        ST.method(n)
    return list(names)


def _base(s) -> dict:
    return {"episode": dict(s["episode"]), "history": int(s["history"]), "noise": dict(s["noise"]),
            "taxel_scale": float(s["taxel_scale"]), "action_frame": str(s.get("action_frame", "world"))}


def dagger_expert(p, omega_file: Path | None) -> DG.Expert:
    """The expert that relabels the students' states: tactile-expert's MPPI settings, planning model
    and pads (Ω*'s means), with `tactile.workers` rollout threads."""
    from realgap.rl.mppi import MPPIConfig

    e = p["expert"]
    return DG.Expert(MPPIConfig.from_params({**e["mppi"], "nthread": p["workers"]}),
                     planning_from_params(e.get("planning")), pad_dynamics(omega_file), float(e["taxel_scale"]))


def ensemble_size(s) -> int:
    """tactile.student.ensemble: students per method, their actions averaged (1: one student)."""
    n = s.get("ensemble", 1)
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ValueError(f"tactile.student.ensemble: expected an integer >= 1 (students per method), got {n!r}")
    return n


def stage_train(p, calib_dir: Path, indent_dir: Path, omega_file: Path, encoders_file: Path,
                expert_file: Path, model_dir: Path, report_dir: Path) -> dict:
    s = p["student"]
    sc = ST.StudentConfig.from_params(s["td3"])
    dc = DG.DaggerConfig.from_dict(s.get("dagger"))
    objects = [o.name for o in training_objects(list(s["objects"]))]
    names = _methods(s["methods"])
    tr = read_transitions(expert_file)
    expert = dagger_expert(p, omega_file) if dc.rounds else None
    model_dir, t0 = Path(model_dir), time.perf_counter()
    window, n_members = int(s.get("label_smoothing", 1)), ensemble_size(s)
    with tracking.stage_run(PIPELINE, "tactile-train", {"methods": ",".join(names), **{
            f"td3.{k}": v for k, v in sc.hyper.items()}, "imitation_epochs": sc.imitation_epochs,
            "action_frame": s.get("action_frame", "world"), "label_smoothing": window, "ensemble": n_members,
            **{f"dagger.{k}": v for k, v in dc.__dict__.items()}}) as run:
        skins = build_skins(p, calib_dir, indent_dir, omega_file).save(model_dir / SKINS)
        report = {"methods": {}, "expert_transitions": int(len(tr["costs"])), "objects": objects}
        curves: dict = {}
        for name in names:
            t = time.perf_counter()
            cfg = ST.env_config(name, {**_base(s), "objects": objects}, str(skins), str(encoders_file))
            demos = ST.expert_observations(tr, cfg, sc.seed, window)
            members = []
            for k, path in enumerate(ensemble.member_paths(model_dir, name, n_members)):
                model, curve, seeded = ST.train(name, cfg, demos, replace(sc, seed=sc.seed + k), dc, expert)
                ST.save(model, path)
                last = curve[-1] if curve else {}
                members.append({
                    "seed": sc.seed + k, "buffer_rows_seeded": seeded["buffer_rows"],
                    "imitation_loss": [round(seeded["imitation_loss"][i], 5) for i in (0, -1)] if seeded["imitation_loss"] else [],
                    "critic_loss_last": round(seeded["critic_loss"][-1], 4) if seeded["critic_loss"] else None,
                    "dagger": seeded["dagger"],
                    "train_success_recent": last.get("success_rate"), "train_return_recent": last.get("return_mean")})
                curves[name if k == 0 else f"{name}.{k}"] = curve
            # member 0's numbers where a single student's were, every member's under "members"
            report["methods"][name] = {"obs_dim": cfg.obs_dim, **members[0], "members": members,
                                       "wall_s": round(time.perf_counter() - t, 1)}
            run.log_metrics({f"{name}_wall_s": time.perf_counter() - t})
        report["wall_s"] = round(time.perf_counter() - t0, 1)
        atomic_write_json(model_dir / "curves.json", curves)
        atomic_write_json(Path(report_dir) / "train.json", report)
    return report


# ---- evaluation: Tab. 6.1, Fig. 6.6/6.7 -----------------------------------------------------
def clopper_pearson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    from scipy.stats import beta

    a = (1 - level) / 2
    lo = 0.0 if k == 0 else float(beta.ppf(a, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a, k + 1, n - k))
    return lo, hi


def chance_gap(p: float, n_sim: int, n_real: int) -> float:
    """E|k_s/n_s − k_r/n_r| when sim and reality share the success rate p: the gap binomial noise
    alone produces at these trial counts."""
    from scipy.stats import binom

    ks, kr = np.arange(n_sim + 1), np.arange(n_real + 1)
    w = np.outer(binom.pmf(ks, n_sim, p), binom.pmf(kr, n_real, p))
    return float(np.sum(w * np.abs(ks[:, None] / n_sim - kr[None] / n_real)))


def _runs(model, cfg, n: int, seed: int) -> list[dict]:
    from realgap.rl.evaluate import evaluate
    from realgap.tactile.student_env import GraspEnv

    env = GraspEnv(None, cfg)
    eps = evaluate(model, env, n_runs=n, seed=seed, algorithm="td3")
    return [{"success": bool(s), "max_lift_m": round(float(m), 4)} for s, m in zip(eps.success, eps.info["max_lift"])]


def summarise(per_object: dict) -> dict:
    """Tab. 6.1's entry of one method from its per-object runs {object: {"sim": [...], "real": [...]}}."""
    gaps, out = [], {}
    ks = {"sim": 0, "real": 0}
    ns = {"sim": 0, "real": 0}
    chance, lifts = [], {"sim": [], "real": []}
    for name, runs in per_object.items():
        row = {}
        for where in ("sim", "real"):
            k, n = sum(r["success"] for r in runs[where]), len(runs[where])
            ks[where] += k
            ns[where] += n
            lifts[where] += [r["max_lift_m"] for r in runs[where]]
            row[where] = {"success": k / n, "k": k, "n": n, "ci95": clopper_pearson(k, n),
                          "max_lift_m": [r["max_lift_m"] for r in runs[where]]}
        row["gap"] = abs(row["sim"]["success"] - row["real"]["success"])
        pooled = (row["sim"]["k"] + row["real"]["k"]) / (row["sim"]["n"] + row["real"]["n"])
        chance.append(chance_gap(pooled, row["sim"]["n"], row["real"]["n"]))
        gaps.append(row["gap"])
        out[name] = row
    return {"mean": float(np.mean(gaps)), "std": float(np.std(gaps)),
            "sim_success": ks["sim"] / ns["sim"], "real_success": ks["real"] / ns["real"],
            "sim_ci95": clopper_pearson(ks["sim"], ns["sim"]), "real_ci95": clopper_pearson(ks["real"], ns["real"]),
            "chance_gap_mean": float(np.mean(chance)),
            # the object's highest lift [m] per run: graded where success alone reads 0 everywhere
            "sim_max_lift_mean": float(np.mean(lifts["sim"])), "real_max_lift_mean": float(np.mean(lifts["real"])),
            "objects": out}


def evaluate_students(p, model_dir: Path, encoders_file: Path) -> dict:
    """Every method's student on the unseen test objects: `sim` trials in its training skin
    (evaluation seeds apart from training's), `real` trials on the stand-in's skin."""
    s, e = p["student"], p["evaluate"]["grasp"]
    objects = [GS.get_object(n).name for n in e["objects"]]
    n_sim, n_real, seed = int(e["sim_trials"]), int(e["real_trials"]), int(e["seed"])
    skins = str(Path(model_dir) / SKINS)
    gap, t0 = {}, time.perf_counter()
    for name in _methods(s["methods"]):
        model = ensemble.load(Path(model_dir), name, ensemble_size(s), ST.load)
        per = {}
        for i, obj in enumerate(objects):
            runs = {}
            for j, (where, n) in enumerate((("sim", n_sim), ("real", n_real))):
                cfg = ST.env_config(name, _base(s), skins, str(encoders_file), reality=where == "real", objects=[obj])
                runs[where] = _runs(model, cfg, n, seed + 1000 * i + 500 * j)
            per[obj] = runs
        gap[name] = summarise(per)
    return {"gap": gap, "wall_s": round(time.perf_counter() - t0, 1), "trials": {"sim": n_sim, "real": n_real},
            "objects": objects}


def stage_evaluate(p, probe_dir: Path, calib_dir: Path, indent_dir: Path, omega_file: Path, latent_file: Path,
                   model_dir: Path, encoders_file: Path, report_dir: Path) -> dict:
    """tactile-evaluate: the students' sim and "real" success (the long part, first, so a failure
    leaves metrics.json as it was), then the taxel model's NRMSE (pipeline.stage_evaluate); the
    `gap` block joins metrics.json; Fig. 6.6/6.7 and gap.json with every run."""
    from realgap.tactile import figures_grasp

    with tracking.stage_run(PIPELINE, "tactile-evaluate", run_name="tactile-evaluate-grasp") as run:
        res = evaluate_students(p, model_dir, encoders_file)
        figs = figures_grasp.fig_6_6_6_7(res["gap"], Path(report_dir))
        for name, g in res["gap"].items():
            run.log_metrics({f"{name}_gap_mean": g["mean"], f"{name}_real_success": g["real_success"],
                             f"{name}_sim_success": g["sim_success"]})
        for f in figs:
            run.log_artifact(f)
    metrics = P.stage_evaluate(p, probe_dir, calib_dir, indent_dir, omega_file, report_dir, latent_file)
    metrics["gap"] = {k: {m: g[m] for m in ("mean", "std", "real_success", "sim_success", "chance_gap_mean",
                                            "sim_max_lift_mean", "real_max_lift_mean")}
                      for k, g in res["gap"].items()}
    atomic_write_json(Path(report_dir) / "gap.json", res)
    atomic_write_json(Path(report_dir) / "metrics.json", metrics)
    return metrics


def load_json(path: Path) -> dict:
    return json.loads(Path(path).read_text())
