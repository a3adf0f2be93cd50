"""Stage functions of the sewing pipeline: pure functions of the `sewing` params section and paths.

DVC stages (stages/sewing_*.py) and the Prefect flow (flows/sewing.py) both call these. Each gets
the section as a realgap.params.ParamsView of what its dvc.yaml entry declares.
"""

from __future__ import annotations

import json
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

import numpy as np
import pandas as pd

from realgap import tracking
from realgap.io import atomic_path, atomic_write_json
from realgap.sewing import demos as demo_mod
from realgap.sewing import evaluate as ev
from realgap.sewing import lattice as lat_mod
from realgap.sewing import space as space_mod
from realgap.sewing import trajectory as tr

PIPELINE = "sewing"


def _trial(k: int) -> str:
    return f"trial_{k:02d}"


def _pmap(fn, jobs: list, workers: int) -> list:
    """Independent seeded jobs, `workers` processes at a time (in order; serial when workers <= 1)."""
    if workers <= 1 or len(jobs) <= 1:
        return [fn(j) for j in jobs]
    with ProcessPoolExecutor(min(workers, len(jobs)), mp_context=get_context("spawn")) as pool:
        return list(pool.map(fn, jobs))


# ---- sewing-collect ----------------------------------------------------------------------
def stage_collect(p, out_dir: Path) -> list[Path]:
    """13 simulated novice demonstrations, one measurements file each (camera frame)."""
    cfg = demo_mod.NoviceConfig.from_params(p["demos"])
    out = []
    with tracking.stage_run(PIPELINE, "sewing-collect", {"seed": p["seed"], **p["demos"]}) as run:
        for k, df in enumerate(demo_mod.generate(cfg, int(p["seed"]))):
            path = Path(out_dir) / f"demo_{k:02d}.parquet"
            demo_mod.write_demo(df, path, cfg.rate, info={"novice": int(df.attrs["novice"])})
            out.append(path)
        run.log_metrics({"n_demos": len(out), "mean_steps": float(np.mean([len(d) for d in map(pd.read_parquet, out)]))})
    return out


# ---- sewing-smooth -----------------------------------------------------------------------
def stage_smooth(p, demo_dir: Path, out_dir: Path) -> dict:
    """Moving average + mandrel frame; each demonstration's lengths (IK for the joint path); the
    held-out split (the best `held_out` demonstrations)."""
    from realgap.sewing.kinematics import Arm

    s = p["smooth"]
    files = demo_mod.demo_files(demo_dir)
    arm = Arm.load()
    arrays, rows = {}, []
    with tracking.stage_run(PIPELINE, "sewing-smooth", s) as run:
        for k, f in enumerate(files):
            *poses, rate = demo_mod.read_demo(f)
            x = tr.preprocess(*poses, int(s["window"]))
            q, err = arm.ik_path(x[:, :3], x[:, 3:])
            arrays[f"pose_{k:02d}"], arrays[f"q_{k:02d}"] = x, q
            rows.append({"file": f.name, "steps": len(x), "rate": rate, "ik_error_max": float(err.max()),
                         **ev.metrics(x[:, :3], q, rate)})
        ct, qt = (np.array([r[c] for r in rows]) for c in ("ctraj", "qtraj"))
        test = sorted(int(i) for i in ev.held_out(ct, qt, int(s["held_out"])))
        split = {"train": [k for k in range(len(files)) if k not in test], "test": test, "demos": rows}
        with atomic_path(Path(out_dir) / "demos.npz") as tmp:
            np.savez_compressed(tmp, **arrays)
        atomic_write_json(Path(out_dir) / "split.json", split)
        run.log_dict(split, "split.json")
    return split


def load_smoothed(folder: Path) -> tuple[list[np.ndarray], list[np.ndarray], dict]:
    split = json.loads((Path(folder) / "split.json").read_text())
    with np.load(Path(folder) / "demos.npz") as d:
        n = len(split["demos"])
        return [d[f"pose_{k:02d}"] for k in range(n)], [d[f"q_{k:02d}"] for k in range(n)], split


# ---- sewing-align ------------------------------------------------------------------------
def stage_align(p, smoothed_dir: Path, out_dir: Path, fig_dir: Path) -> list[list[int]]:
    """DTW alignment per trial (its demonstrations drawn from the training ones), and of all the
    training demonstrations together (Fig. 3.4; its μ̄ is the 'mean trajectory' baseline)."""
    from realgap.sewing import figures

    a = p["align"]
    poses, _, split = load_smoothed(smoothed_dir)
    train = split["train"]
    subsets = [[train[i] for i in s] for s in
               ev.trial_subsets(len(train), int(a["n_trials"]), int(a["per_trial"]), int(p["seed"]))]
    with tracking.stage_run(PIPELINE, "sewing-align", a) as run:
        for name, idx in [("all", train), *((_trial(k), s) for k, s in enumerate(subsets))]:
            tube = tr.align([poses[i] for i in idx], sakoe_chiba_radius=a["sakoe_chiba_radius"],
                            max_iter=int(a["dba_iter"]), warp_window=int(a["warp_window"]))
            with atomic_path(Path(out_dir) / f"{name}.npz") as tmp:
                np.savez_compressed(tmp, demos=np.array(idx), **tube.to_npz())
            if name == "all":
                fig = figures.fig_3_4(tube, Path(fig_dir) / "fig3_4_aligned.png")
                run.log_artifact(fig)
        atomic_write_json(Path(out_dir) / "trials.json", {"subsets": subsets, "train": train})
    return subsets


# ---- sewing-space ------------------------------------------------------------------------
def _space_job(job: dict) -> dict:
    from realgap.sewing.kinematics import Arm

    s, tube = job["space"], dict(np.load(job["tube"]))
    mu, sigma = tube["mu"], np.maximum(tube["sigma"], float(job["space"]["sigma_floor"]))
    space = space_mod.build(mu[:, :3], sigma[:, :3], [job["poses"][i][:, :3] for i in range(len(job["poses"]))],
                            size=float(s["voxel"]))
    opt = space_mod.optimum(space, mu[:, :3])
    lat = lat_mod.build(mu, sigma, space, Arm.load(), ik_iters=int(s["ik_iters"]), ik_tol=float(s["ik_tol"]))
    dp_len, dp_idx = lat_mod.shortest(lat)
    out = Path(job["out"])
    lat.save(out / f"{job['name']}_lattice.npz")
    dp_path = lat.pos[np.arange(lat.n), dp_idx]
    best = opt["path"] if opt["length"] <= dp_len else dp_path
    with atomic_path(out / f"{job['name']}_space.npz") as tmp:
        np.savez_compressed(tmp, **space.to_npz(), astar_path=opt["path"], astar_grid=opt["grid_path"],
                            lattice_path=dp_path, optimum_path=best)
    demos_inside = bool(all(space.is_free(pp[:, :3]).all() for pp in job["poses"]))
    return {"trial": job["name"], "free_voxels": int(space.free.sum()), "astar_grid": opt["grid_length"],
            "astar": opt["length"], "lattice_optimum": dp_len, "optimum": min(opt["length"], dp_len),
            "mean_length": space_mod.path_length(mu[:, :3]), "collisions": int(lat.collide.sum()),
            "ik_error_max": float(lat.ik_error.max()), "demos_inside": demos_inside}


def stage_space(p, smoothed_dir: Path, align_dir: Path, out_dir: Path) -> list[dict]:
    """Per trial: the voxel space, its shortest path (A*), and the agent's action lattice.

    The reported optimum is the shorter of the A* path pulled taut and the exact lattice optimum
    (both are paths through the free voxels), so it is never longer than a path the agent finds."""
    poses, _, _ = load_smoothed(smoothed_dir)
    n = int(json.loads((Path(align_dir) / "trials.json").read_text())["subsets"].__len__())
    jobs = []
    for k in range(n):
        idx = np.load(Path(align_dir) / f"{_trial(k)}.npz")["demos"]
        jobs.append({"name": _trial(k), "tube": str(Path(align_dir) / f"{_trial(k)}.npz"), "space": dict(p["space"]),
                     "poses": [poses[i] for i in idx], "out": str(out_dir)})
    with tracking.stage_run(PIPELINE, "sewing-space", p["space"]) as run:
        rows = _pmap(_space_job, jobs, int(p["workers"]))
        atomic_write_json(Path(out_dir) / "space.json", rows)
        run.log_metrics({"astar_mean": float(np.mean([r["astar"] for r in rows])),
                         "optimum_mean": float(np.mean([r["optimum"] for r in rows]))})
    return rows


# ---- training (sewing-train and sewing-sensitivity) -------------------------------------
def _train_job(job: dict) -> dict:
    from realgap.rl.algorithms import save
    from realgap.sewing import learn
    from realgap.sewing.env import SewingEnv

    env_cfg = {**job["env"], "weights": list(job["weights"])}
    model, curve = learn.train_trial(job["lattice"], job["weights"], job["dqn"], job["seed"], env=job["env"])
    env = SewingEnv(None, {"lattice": job["lattice"], **env_cfg})
    g = learn.greedy(model, env)
    if job.get("model"):
        save(model, job["model"])
    out = {"trial": job["name"], "curve": curve, "index": g["index"].tolist(), "length": g["length"],
           "joint_length_lattice": g["joint_length"], "masked_steps": g["masked_steps"], "return": g["return"]}
    if job.get("best_return"):  # the exact optimum of the same return: how far learning is from it
        from realgap.sewing.reward import best_return

        out["best_return"], best = best_return(env.lat, env.config.weights, env._ref, env.config.bias)
        out["best_index"] = best.tolist()
    return out


def train_jobs(p, space_dir: Path, weights, dqn: dict, trials: int, models_dir: Path | None = None) -> list[dict]:
    r = p["reward"]
    env = {"bias": float(r["bias"]), "collision_penalty": float(r["collision_penalty"]), "max_steps": int(r["max_steps"]),
           "length_ref": str(r["length_ref"])}
    return [{"name": _trial(k), "lattice": str(Path(space_dir) / f"{_trial(k)}_lattice.npz"), "weights": list(weights),
             "dqn": dict(dqn), "seed": int(p["seed"]) * 1000 + k, "env": env, "best_return": models_dir is not None,
             "model": str(Path(models_dir) / f"{_trial(k)}.zip") if models_dir else None} for k in range(trials)]


def stage_train(p, space_dir: Path, models_dir: Path, reports: Path) -> list[dict]:
    """DQN per trial with the main weights; the greedy roll-out of each is the optimised trajectory."""
    n = len(json.loads((Path(space_dir) / "space.json").read_text()))
    jobs = train_jobs(p, space_dir, p["reward"]["weights"], p["dqn"], n, models_dir)
    with tracking.stage_run(PIPELINE, "sewing-train", {"reward": p["reward"], "dqn": p["dqn"]}) as run:
        results = _pmap(_train_job, jobs, int(p["workers"]))
        curves = pd.DataFrame([{"trial": r["trial"], **c} for r in results for c in r["curve"]])
        with atomic_path(Path(reports) / "learning_curves.csv") as tmp:
            curves.to_csv(tmp, index=False)
        paths = [{k: v for k, v in r.items() if k != "curve"} for r in results]
        atomic_write_json(Path(models_dir) / "greedy.json", paths)
        summary = {"greedy_length_mean": float(np.mean([r["length"] for r in results])),
                   "return_gap_mean": float(np.mean([r["best_return"] - r["return"] for r in results])),
                   "masked_steps_total": int(sum(r["masked_steps"] for r in results)),
                   "wall_s_mean": float(np.mean([r["curve"][-1]["wall_s"] for r in results if r["curve"]]))}
        atomic_write_json(Path(reports) / "train.json", summary)
        run.log_metrics(summary)
    return paths
