"""Stage functions sewing-evaluate, sewing-sensitivity and sewing-table (Fig. 3.6, 3.7, Tab. 3.2)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from realgap import tracking
from realgap.io import atomic_path, atomic_write_json, atomic_write_text
from realgap.sewing import evaluate as ev
from realgap.sewing import figures
from realgap.sewing.pipeline import PIPELINE, _pmap, _train_job, _trial, load_smoothed, train_jobs

# Tab. 3.2 of the thesis: (w1, w2, w3) -> cTraj [m] mean, std; qTraj [rad] mean, std; smoothness mean, std
THESIS_TAB_3_2 = {
    (10, 1, 1): (0.2208, 0.0326, 13.5379, 0.3046, 22.7287, 4.7063),
    (4, 1, 1): (0.2076, 0.0158, 13.4718, 0.2188, 21.0044, 1.4047),
    (2, 1, 1): (0.1971, 0.0166, 13.4494, 0.2604, 20.5045, 1.6609),
    (1, 1, 1): (0.1992, 0.0113, 13.4568, 0.2543, 21.5851, 2.7356),
    (0.5, 1, 1): (0.2026, 0.0191, 13.4676, 0.2756, 20.5108, 2.6054),
    (0, 1, 1): (0.2101, 0.0254, 13.5476, 0.3884, 20.1153, 1.7105),
    (1, 10, 1): (0.2090, 0.0159, 13.4603, 0.2253, 21.7162, 4.7767),
    (1, 4, 1): (0.2124, 0.0242, 13.4671, 0.2187, 21.9504, 3.3410),
    (1, 2, 1): (0.2106, 0.0153, 13.5436, 0.2792, 22.8224, 3.6675),
    (1, 0.5, 1): (0.2040, 0.0150, 13.4618, 0.1506, 21.0464, 3.9734),
    (1, 0, 1): (0.1927, 0.0083, 13.3910, 0.2379, 20.4052, 2.9759),
    (1, 1, 10): (0.2549, 0.0473, 13.8107, 0.1100, 26.3503, 5.5383),
    (1, 1, 4): (0.2144, 0.0240, 13.5222, 0.2801, 21.7033, 4.2326),
    (1, 1, 2): (0.2007, 0.0098, 13.4850, 0.0128, 21.7829, 2.9467),
    (1, 1, 0.5): (0.2054, 0.0124, 13.4722, 0.1023, 21.4827, 4.2276),
    (1, 1, 0): (0.1945, 0.0064, 13.4553, 0.2785, 20.2863, 0.9836),
}


def _optimised_metrics(arm, lattice_path: Path, index, rate: float) -> tuple[dict, np.ndarray, np.ndarray]:
    """The greedy roll-out's positions, orientations from μ̄ₜ, joint path by the same sequential IK
    as the demonstrations (so the joint lengths compare like with like)."""
    with np.load(lattice_path) as d:
        pos, mu = d["pos"][np.arange(len(index)), np.asarray(index)], d["mu"]
    q, _ = arm.ik_path(pos, mu[:, 3:])
    return ev.metrics(pos, q, rate), pos, q


def _executed(arm, lattice_path: Path, space_path: Path, index, rate: float, window: int):
    """The trajectory the robot executes (`realgap.sewing.execute`): the greedy waypoints smoothed
    like the demonstrations (the same window), start, slot and end kept, every segment inside the
    free voxels by construction. Its metrics, the final checks of its segments and IK configurations,
    and how much the smoothing had to give way to stay inside the space."""
    from realgap.sewing import execute
    from realgap.sewing.space import VoxelSpace

    with np.load(lattice_path) as d:
        pose = np.hstack([d["pos"][np.arange(len(index)), np.asarray(index)], d["mu"][:, 3:]])
    with np.load(space_path) as d:
        vs = VoxelSpace.from_npz(d)
    x = execute.executed(pose, vs, window, arm)
    raw = pose[:, :3]
    return {**ev.metrics(x.pose[:, :3], x.q, rate), "segments_free": float(x.segments_free.mean()),
            "collides": bool(x.collides.any()), "alpha_min": float(x.alpha.min()),
            "repaired_share": float((x.alpha < 1).mean()),
            "slot_miss": float(np.linalg.norm(x.pose[:, :3], axis=1).min() - np.linalg.norm(raw, axis=1).min())}, x


def _summary(trials: list[dict], prefix: str = "") -> dict:
    return {f"{k}_{st}": v for k in ("ctraj", "qtraj", "smoothness", "ratio_to_optimum")
            for st, v in zip(("mean", "std"), ev.summary(trials, prefix + k))}


def stage_evaluate(p, smoothed_dir: Path, align_dir: Path, space_dir: Path, models_dir: Path, reports: Path) -> dict:
    from realgap.sewing.kinematics import Arm

    poses, qs, split = load_smoothed(smoothed_dir)
    rate = float(split["demos"][0]["rate"])
    greedy = json.loads((Path(models_dir) / "greedy.json").read_text())
    space = {r["trial"]: r for r in json.loads((Path(space_dir) / "space.json").read_text())}
    arm = Arm.load()
    figs = Path(reports) / "figures"
    window = int(p["smooth"]["window"])
    with tracking.stage_run(PIPELINE, "sewing-evaluate", {"weights": p["reward"]["weights"], "window": window}) as run:
        trials, executed = [], {}
        for g in greedy:
            lat_path, space_path = (Path(space_dir) / f"{g['trial']}_{k}.npz" for k in ("lattice", "space"))
            m, _, _ = _optimised_metrics(arm, lat_path, g["index"], rate)
            x, ex = _executed(arm, lat_path, space_path, g["index"], rate, window)
            opt = space[g["trial"]]["optimum"]
            executed[g["trial"]] = ex
            trials.append({"trial": g["trial"], **{f"raw_{k}": v for k, v in m.items()},
                           "raw_ratio_to_optimum": m["ctraj"] / opt, **x, "ratio_to_optimum": x["ctraj"] / opt,
                           "space_optimum": opt, "astar": space[g["trial"]]["astar"], "masked_steps": g["masked_steps"],
                           **{k: g[k] for k in ("return", "best_return") if k in g}})
            with tracking.stage_run(PIPELINE, "sewing-evaluate", run_name=f"sewing-evaluate:{g['trial']}",
                                    nested=True) as sub:
                sub.log_metrics({k: float(v) for k, v in trials[-1].items() if k != "trial"})
        with atomic_path(Path(reports) / "executed.npz") as tmp:  # what the robot runs: poses and joints per trial
            np.savez_compressed(tmp, **{f"{n}_{k}": getattr(e, k) for n, e in executed.items()
                                        for k in ("pose", "q", "alpha")})
        demos = split["demos"]
        test = split["test"]
        best = min(test, key=lambda i: (demos[i]["ctraj"], demos[i]["qtraj"]))
        with np.load(Path(align_dir) / "all.npz") as d:
            mu_all = d["mu"]
        q_mean, _ = arm.ik_path(mu_all[:, :3], mu_all[:, 3:])
        mean_m = ev.metrics(mu_all[:, :3], q_mean, rate)
        out = {
            # the trajectory the robot executes (smoothed, inside the space); raw lattice waypoints below
            "optimised": {**_summary(trials), "n_trials": len(trials),
                          "segments_free_min": float(min(t["segments_free"] for t in trials)),
                          "collisions": int(sum(t["collides"] for t in trials)),
                          "repaired_share_mean": ev.summary(trials, "repaired_share")[0],
                          "alpha_min": float(min(t["alpha_min"] for t in trials)),
                          "slot_miss_max": float(max(t["slot_miss"] for t in trials))},
            "optimised_raw": _summary(trials, "raw_"),
            "best_demo": {"index": best, "ctraj": demos[best]["ctraj"], "qtraj": demos[best]["qtraj"],
                          "smoothness": demos[best]["smoothness"],
                          "ratio_to_optimum_mean": float(np.mean([demos[best]["ctraj"] / t["space_optimum"] for t in trials]))},
            "mean_trajectory": {"ctraj": mean_m["ctraj"], "qtraj": mean_m["qtraj"], "smoothness": mean_m["smoothness"]},
            "space_optimum": {"ctraj": ev.summary(trials, "space_optimum")[0],
                              "ctraj_std": ev.summary(trials, "space_optimum")[1],
                              "astar_ctraj": ev.summary(trials, "astar")[0]},
        }
        o, b, r = out["optimised"], out["best_demo"], out["optimised_raw"]
        if "best_return" in trials[0]:  # ≥ 0: no roll-out beats the exact optimum of its reward
            r["return_gap_mean"] = float(np.mean([t["best_return"] - t["return"] for t in trials]))
        out["targets"] = {f"{pre}{name}": bool(d[f"{k}_mean"] < b[k]) for pre, d in (("", o), ("raw_", r))
                          for name, k in (("shorter_cartesian", "ctraj"), ("shorter_joint", "qtraj"),
                                          ("smoother", "smoothness"))}
        out["targets"].update(within_15pct_of_optimum=bool(o["ratio_to_optimum_mean"] <= 1.15),
                              raw_within_15pct_of_optimum=bool(r["ratio_to_optimum_mean"] <= 1.15),
                              executed_inside_space=bool(o["segments_free_min"] == 1.0 and o["collisions"] == 0))
        atomic_write_json(Path(reports) / "metrics.json", out)
        rows = [{"trajectory": f"demo {i + 1}" + (" (held out)" if i in test else ""), "ctraj": d["ctraj"],
                 "qtraj": d["qtraj"], "smoothness": d["smoothness"]} for i, d in enumerate(demos)]
        rows += [{"trajectory": "mean", **{k: mean_m[k] for k in ("ctraj", "qtraj", "smoothness")}},
                 {"trajectory": "optimised (executed)", "ctraj": o["ctraj_mean"], "qtraj": o["qtraj_mean"],
                  "smoothness": o["smoothness_mean"]},
                 {"trajectory": "optimised (raw waypoints)", "ctraj": r["ctraj_mean"], "qtraj": r["qtraj_mean"],
                  "smoothness": r["smoothness_mean"]},
                 {"trajectory": "space optimum", "ctraj": out["space_optimum"]["ctraj"], "qtraj": np.nan,
                  "smoothness": np.nan}]
        with atomic_path(Path(reports) / "lengths.csv") as tmp:
            pd.DataFrame(rows).to_csv(tmp, index=False)
        with atomic_path(Path(reports) / "trials.csv") as tmp:
            pd.DataFrame(trials).to_csv(tmp, index=False)
        best3 = sorted(test, key=lambda i: demos[i]["ctraj"])
        for f in (figures.fig_3_6(executed[_trial(0)].pose[:, :3], [poses[i] for i in best3], [f"demo {i + 1}" for i in best3],
                                  figs / "fig3_6_optimised_vs_best.png"),
                  figures.fig_3_7(rows, figs / "fig3_7_lengths.png")):
            run.log_artifact(f)
        run.log_metrics({f"{k}.{kk}": v for k, d in out.items() if k != "targets" for kk, v in d.items()})
    return out


# ---- Tab. 3.2 ------------------------------------------------------------------------------
def stage_sensitivity(p, name: str, space_dir: Path, out_dir: Path) -> dict:
    """One weight setting of Tab. 3.2 on the first `sensitivity.trials` trials. `sensitivity.learner`
    "dqn": DQN with `sensitivity.episodes` episodes, its greedy roll-out (the thesis's protocol);
    "exact": the exact best-return path of the same reward (`reward.best_return`), what a learner
    that converged would find: the trends the weights themselves cause, without learning noise."""
    from realgap.sewing.kinematics import Arm

    s = p["sensitivity"]
    weights = [float(w) for w in s["settings"][name]]
    dqn = {**p["dqn"], "episodes": int(s["episodes"])}
    jobs = train_jobs(p, space_dir, weights, dqn, int(s["trials"]))
    learner = str(s["learner"])
    if learner not in ("dqn", "exact"):
        raise ValueError(f"params.yaml: field 'sewing.sensitivity.learner': {learner!r}; expected 'dqn' or 'exact'")
    with tracking.stage_run(PIPELINE, f"sewing-sensitivity@{name}", {"weights": weights, "learner": learner,
                                                                    "dqn": dqn}) as run:
        results = _pmap(_train_job if learner == "dqn" else _exact_job, jobs, int(p["workers"]))
        arm = Arm.load()
        trials = [_optimised_metrics(arm, Path(j["lattice"]), r["index"], 20.0)[0] for j, r in zip(jobs, results)]
        out = {"setting": name, "weights": weights, "learner": learner, "trials": trials,
               **{f"{k}_{st}": v for k in ("ctraj", "qtraj", "smoothness")
                  for st, v in zip(("mean", "std"), ev.summary(trials, k))}}
        atomic_write_json(Path(out_dir) / f"{name}.json", out)
        run.log_metrics({k: v for k, v in out.items() if isinstance(v, float)})
    return out


def _exact_job(job: dict) -> dict:
    from realgap.sewing.env import SewingEnv
    from realgap.sewing.reward import best_return

    env = SewingEnv(None, {"lattice": job["lattice"], **job["env"], "weights": list(job["weights"])})
    value, idx = best_return(env.lat, env.config.weights, env._ref, env.config.bias)
    return {"trial": job["name"], "index": idx.tolist(), "return": value}


def stage_table(p, sens_dir: Path, reports: Path) -> str:
    """Tab. 3.2 beside the thesis's numbers, and the Pareto front over length and smoothness."""
    settings = p["sensitivity"]["settings"]
    rows = [json.loads((Path(sens_dir) / f"{n}.json").read_text()) for n in settings]
    pts = np.array([[r["ctraj_mean"], r["smoothness_mean"]] for r in rows])
    front = set(ev.pareto(pts).tolist())
    lines = ["| w1 | w2 | w3 | cTraj [m] | thesis | qTraj [rad] | thesis | smoothness [m²/s⁵] | thesis (undefined unit) | Pareto |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for k, r in enumerate(rows):
        w = tuple(float(x) for x in r["weights"])
        t = THESIS_TAB_3_2.get(tuple(int(x) if x == int(x) else x for x in w))
        th = (lambda i: f"{t[i]:.4f} ± {t[i + 1]:.4f}") if t else (lambda i: "—")
        lines.append(f"| {w[0]:g} | {w[1]:g} | {w[2]:g} | {r['ctraj_mean']:.4f} ± {r['ctraj_std']:.4f} | {th(0)} | "
                     f"{r['qtraj_mean']:.3f} ± {r['qtraj_std']:.3f} | {th(2)} | "
                     f"{r['smoothness_mean']:.2f} ± {r['smoothness_std']:.2f} | {th(4)} | {'yes' if k in front else ''} |")
    n = rows[0]["trials"].__len__()
    how = (f"DQN, {p['sensitivity']['episodes']} episodes each" if rows[0].get("learner", "dqn") == "dqn"
           else "the exact best-return path of each setting's reward, no learning")
    text = (f"# Tab. 3.2: reward-weight sensitivity ({n} trial(s) per setting, {how})\n\n" + "\n".join(lines) +
            "\n\nPareto: not beaten in both Cartesian length and smoothness by another setting.\n")
    atomic_write_text(Path(reports) / "table_3_2.md", text)
    atomic_write_json(Path(reports) / "sensitivity.json",
                      {"settings": {r["setting"]: {k: v for k, v in r.items() if k != "trials"} for r in rows},
                       "pareto": [rows[k]["setting"] for k in sorted(front)]})
    with tracking.stage_run(PIPELINE, "sewing-table", {}) as run:
        run.log_artifact(figures.pareto(rows, sorted(front), Path(reports) / "figures" / "tab3_2_pareto.png"))
    return text
