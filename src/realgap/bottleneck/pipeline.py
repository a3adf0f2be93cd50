"""Stage functions of the bottleneck pipeline: pure functions of the `bottleneck` params section and paths.

DVC stages (stages/bottleneck_*.py) and the Prefect flow (flows/bottleneck_flow.py) both call these,
each with the params view its dvc.yaml entry declares.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from realgap import tracking
from realgap.bottleneck import data, episodes as ep
from realgap.bottleneck import estimators as es
from realgap.bottleneck import probing
from realgap.bottleneck.sim import Motion, Reality, Scene
from realgap.io import atomic_write_json

PIPELINE = "bottleneck"
METHODS = ("HD", "HD+Rand", "PPO", "HD+MLP", "HD+GP")
AGGREGATES = {"eq_4_4": "HD+GP (Eq. 4.4)", "inverse_variance": "HD+GP (inverse variance)"}  # HD+GP's weights


def _tasks(p) -> dict[str, ep.TaskConfig]:
    return {name: ep.TaskConfig.from_params({k: v for k, v in cfg.items() if k != "reality"})
            for name, cfg in p["tasks"].items()}


def _scene(p, task: str, seed: int, reality: dict | None = None) -> Scene:
    return Scene(task, nthread=int(p["nthread"]), reality=Reality.from_params(reality), seed=seed)


def _seed(p, task_index: int, stage: int) -> int:
    return int(p["seed"]) * 1000 + 100 * stage + task_index


# ---- bottleneck-demo ------------------------------------------------------------------------
def load_demo(path: Path, task: str) -> dict:
    obs, _, m = data.read(path, task, need_label=False)
    return {"pose": obs["pose"][0], "rot": obs["rot"][0], "every": int(m.info["every"])}


def stage_demo(p, out_dir: Path) -> dict:
    """One demonstration per task from its bottleneck at the nominal object (tool frame)."""
    motion, every, out = Motion(**p["motion"]), int(p["demo_every"]), {}
    with tracking.stage_run(PIPELINE, "bottleneck-demo", {"motion": p["motion"], "demo_every": every}) as run:
        for i, (name, cfg) in enumerate(_tasks(p).items()):
            scene = _scene(p, name, _seed(p, i, 0))
            d = ep.record_demo(scene, motion, cfg, every)
            info = {"every": every, "success": bool(d["success"]), "bottleneck": d["bottleneck"].tolist(),
                    "angle_deg": d.get("angle")}
            obs = {"pose": d["pose"][None], "rot": d["rot"][None], "wrench": d["wrench"][None]}
            data.write(name, obs, Path(out_dir) / f"{name}.parquet", d["dt"], source="sim demonstration", info=info)
            out[name] = info
            run.log_metrics({f"{name}_demo_success": float(d["success"])})
        atomic_write_json(Path(out_dir) / "demo.json", out)
    return out


# ---- bottleneck-explore ---------------------------------------------------------------------
def collect(scene: Scene, motion: Motion, cfg: ep.TaskConfig, episodes: int, steps: int, rng,
            placed: bool = False) -> tuple[dict, np.ndarray, np.ndarray]:
    """Self-supervised data: random starts near the known bottleneck, the object at its nominal
    pose or (`placed`) put by the robot itself at a known random pose within the test spread, so
    that the arm's postures (which shift the observed rotation and wrench) are those of the test."""
    obj = (ep.sample_objects(cfg, episodes, rng) if placed
           else np.tile(np.asarray(cfg.object, dtype=float), (episodes, 1)))
    b = cfg.bottleneck_of(obj)
    batch = ep.begin(scene, motion, cfg, obj, ep.sample_starts(cfg, b, rng))
    obs = ep.explore(scene, motion, cfg, batch, ep.random_offsets(cfg, episodes, steps, rng))
    return obs, b - batch.start, obj


def stage_explore(p, out_dir: Path) -> dict:
    e, motion, out = p["explore"], Motion(**p["motion"]), {}
    per, total = int(e["per_episode"]), int(e["steps"])
    with tracking.stage_run(PIPELINE, "bottleneck-explore", e) as run:
        for i, (name, cfg) in enumerate(_tasks(p).items()):
            rng = np.random.default_rng(_seed(p, i, 1))
            obs, label, obj = collect(_scene(p, name, _seed(p, i, 1)), motion, cfg, -(-total // per), per, rng,
                                      placed=bool(e.get("placed_objects", False)))
            dt = ep.step_seconds(cfg, motion, 0.002)
            data.write(name, obs, Path(out_dir) / f"{name}.parquet", dt, label=label, source="sim exploration",
                       info={"objects": obj.tolist()})
            out[name] = {"episodes": len(label), "steps": int(label.shape[0] * per),
                         "label_spread_m": float(np.abs(label).max())}
            run.log_metrics({f"{name}_steps": out[name]["steps"]})
        atomic_write_json(Path(out_dir) / "explore.json", out)
    return out


# ---- bottleneck-train -----------------------------------------------------------------------
def training_set(obs: dict, label: np.ndarray, steps: int, features=es.FEATURES) -> tuple[np.ndarray, np.ndarray]:
    """Inputs (the last `steps` observations) and targets. The estimators learn the bottleneck
    relative to the newest press point (b - p_t); adding the known p_t - s gives the thesis's
    output b - s. The same function, but a stationary kernel need not learn the identity in p_t."""
    h = es.history(es.step_features(obs, features), steps)
    y = np.repeat(label[:, None], h.shape[1], 1) - es.latest_pose(obs, steps)
    return h.reshape(-1, h.shape[-1]), y.reshape(-1, label.shape[-1])


def select_mlp(obs: dict, label: np.ndarray, m: dict, seed: int, features=es.FEATURES) -> tuple[dict, list]:
    """The MLP's size and learning rate from `m["grid"]`, chosen by the error on the last
    `m["holdout_episodes"]` training episodes of a fit on the others (never on test episodes)."""
    steps, k = int(m["history"]), int(m["holdout_episodes"])
    if not 0 < k < len(label):
        raise ValueError(f"bottleneck.train.mlp.holdout_episodes = {k}; expected 1 .. {len(label) - 1} "
                         f"(the exploration file has {len(label)} episodes)")
    part = lambda sl: training_set({key: v[sl] for key, v in obs.items()}, label[sl], steps, features)  # noqa: E731
    (xa, ya), (xb, yb) = part(slice(None, -k)), part(slice(-k, None))
    scores = []
    for hidden in m["grid"]["hidden"]:  # a handful of small fits: a settings loop, not a simulation loop
        for lr in m["grid"]["lr"]:
            net = es.MLPEstimator(steps, int(hidden), features)
            net.fit(xa, ya, epochs=int(m["epochs"]), lr=float(lr), weight_decay=float(m["weight_decay"]), seed=seed)
            rmse = float(np.sqrt(((net.predict(xb) - yb) ** 2).sum(-1).mean()))
            scores.append({"hidden": int(hidden), "lr": float(lr), "holdout_rmse_m": rmse})
    best = min(scores, key=lambda r: r["holdout_rmse_m"])
    return {"hidden": best["hidden"], "lr": best["lr"]}, scores


def stage_train(p, explore_dir: Path, models_dir: Path, reports: Path) -> dict:
    t, out = p["train"], {}
    features = dict(t.get("features") or {})  # task -> observation groups the estimators see
    with tracking.stage_run(PIPELINE, "bottleneck-train", {"gp": t["gp"], "mlp": t["mlp"], "features": features}) as run, \
            es.one_thread():
        for i, name in enumerate(_tasks(p)):
            feats = tuple(features.get(name, es.FEATURES))
            obs, label, _ = data.read(Path(explore_dir) / f"{name}.parquet", name, need_label=True)
            g, m = t["gp"], t["mlp"]
            gp = es.GPEstimator(int(g["history"]), feats)
            x, y = training_set(obs, label, gp.steps, feats)
            curve = gp.fit(x, y, iters=int(g["iters"]), lr=float(g["lr"]), subset=int(g["subset"]), seed=_seed(p, i, 2))
            if g.get("noise_model", False):  # input-dependent noise (estimators.GPEstimator.fit_noise)
                gp.fit_noise(iters=int(g["iters"]), lr=float(g["lr"]), subset=int(g["subset"]), seed=_seed(p, i, 2))
            gp.episode_correlation(obs["pose"].shape[1] - gp.steps + 1)
            es.save(gp, Path(models_dir) / f"{name}_gp.pt")
            chosen, scores = select_mlp(obs, label, m, _seed(p, i, 2), feats)
            mlp = es.MLPEstimator(int(m["history"]), chosen["hidden"], feats)
            x3, y3 = training_set(obs, label, mlp.steps, feats)
            mcurve = mlp.fit(x3, y3, epochs=int(m["epochs"]), lr=chosen["lr"], weight_decay=float(m["weight_decay"]),
                             seed=_seed(p, i, 2))
            es.save(mlp, Path(models_dir) / f"{name}_mlp.pt")
            out[name] = {"gp_nll_first": curve[0], "gp_nll_last": curve[-1], "mlp_mse_first": mcurve[0],
                         "mlp_mse_last": mcurve[-1], "gp": gp.hyper(), "samples": len(x),
                         "mlp_chosen": chosen, "mlp_grid": scores}
            run.log_metrics({f"{name}_gp_nll": curve[-1], f"{name}_mlp_mse": mcurve[-1],
                             f"{name}_gp_episode_correlation": float(np.mean(gp.rho))})
        atomic_write_json(Path(reports) / "train.json", out)
    return out


def stage_ppo(p, models_dir: Path, reports: Path) -> dict:
    """The PPO baseline per task (no demonstration), through realgap.rl."""
    from realgap.bottleneck.env import ENV_ID
    from realgap.rl.algorithms import TrainConfig, save, train

    q, out = p["ppo"], {}
    with tracking.stage_run(PIPELINE, "bottleneck-ppo", q) as run:
        for i, (name, cfg_p) in enumerate(p["tasks"].items()):
            env = {"task": name, "task_config": {k: v for k, v in cfg_p.items() if k != "reality"},
                   "motion": dict(p["motion"]), "episode_steps": int(q["episode_steps"])}
            model, curve = train(TrainConfig(env_id=ENV_ID, env=env, hyper=dict(q["hyper"]), seed=_seed(p, i, 3)),
                                 name=f"ppo-{name}")
            save(model, Path(models_dir) / f"{name}_ppo.zip")
            out[name] = {"curve": curve}
            if curve:
                run.log_metrics({f"{name}_return_last": curve[-1]["return_mean"]})
        atomic_write_json(Path(reports) / "ppo.json", out)
    return out


# ---- bottleneck-execute ---------------------------------------------------------------------
_AGGREGATE = {"eq_4_4": lambda mu, sd: es.eq_4_4(mu, sd),
              "inverse_variance": lambda mu, sd: es.inverse_variance(mu, sd)[0]}


def _adaptive(scene, motion, cfg, demo, gp, obj, batch, states, mu, sd, adaptive_min: int,
              adaptive_sigmas: float) -> tuple[dict, np.ndarray, np.ndarray]:
    """Adaptive stopping: the first step where `adaptive_sigmas` of the running aggregate's std, with
    the steps' errors correlated as the GP's leave-one-episode-out residuals are (gp.rho), fits
    inside the clearance; the episode is executed from its state at that step."""
    run_mu, run_sd = es.running_inverse_variance(mu, sd, gp.rho)
    below = adaptive_sigmas * run_sd[..., :2].max(-1) < cfg.clearance
    below[:, :max(0, adaptive_min - gp.steps)] = False
    k_stop = np.where(below.any(1), below.argmax(1), mu.shape[1] - 1)
    n_steps = k_stop + gp.steps  # exploration steps taken when the estimate at k_stop exists
    stop_batch = ep.Batch(np.stack([states[n - 1][0][i] for i, n in enumerate(n_steps)]),
                          np.stack([states[n - 1][1][i] for i, n in enumerate(n_steps)]), obj, batch.start,
                          batch.start_rot, batch.tare)
    est = batch.start + run_mu[np.arange(len(obj)), k_stop]
    res = ep.execute(scene, motion, cfg, stop_batch, est, demo, demo["every"])
    res["steps"] = n_steps
    return res, run_mu, run_sd


def _run_methods(scene, motion, cfg, demo, gp, mlp, obj, x0, steps, rng, adaptive_min: int,
                 aggregate: str = "eq_4_4", adaptive_sigmas: float = 1.0, probe=None) -> dict:
    """HD, HD+Rand, HD+MLP, HD+GP with Eq. 4.4's and with inverse-variance weights (HD+GP is the
    one `aggregate` names) and with adaptive stopping, on the same objects, starts and random
    wiggles (paired comparison). With `probe` = (ProbeConfig, VarianceMap, rng): HD+GP again on
    the same objects and starts with actively chosen wiggles (probing.Prober), at equal steps and
    with adaptive stopping."""
    if aggregate not in AGGREGATES:
        raise ValueError(f"bottleneck.execute.aggregate = {aggregate!r}; expected one of {list(AGGREGATES)}")
    every = demo["every"]
    res = {"HD": ep.execute(scene, motion, cfg, ep.begin(scene, motion, cfg, obj, x0), x0, demo, every)}
    batch = ep.begin(scene, motion, cfg, obj, x0)
    offsets = ep.random_offsets(cfg, len(obj), steps, rng)
    obs = ep.explore(scene, motion, cfg, batch, offsets, keep_states=True)
    states = obs.pop("states")
    start = batch.start
    mu, sd = es.estimates(gp, obs)
    m_mu, _ = es.estimates(mlp, obs)
    final = {"HD+Rand": x0, "HD+MLP": start + m_mu.mean(1),
             **{AGGREGATES[k]: start + f(mu, sd) for k, f in _AGGREGATE.items()}}
    for name, est in final.items():
        res[name] = ep.execute(scene, motion, cfg, batch.take(np.arange(len(obj))), est, demo, every)
    res["HD+GP"] = res[AGGREGATES[aggregate]]
    res["HD+GP (adaptive)"], run_mu, run_sd = _adaptive(scene, motion, cfg, demo, gp, obj, batch, states, mu, sd,
                                                        adaptive_min, adaptive_sigmas)
    trace = {"label": ep.TaskConfig.bottleneck_of(cfg, obj) - start, "gp_mean": mu, "gp_std": sd,
             "running_mean": run_mu, "running_std": run_sd, "mlp_mean": m_mu,
             "wiggles": obs["pose"][..., :2]}
    if probe is not None:
        pcfg, vmap, prng = probe
        abatch = ep.begin(scene, motion, cfg, obj, x0)
        aobs = ep.explore(scene, motion, cfg, abatch, offsets, keep_states=True,
                          choose=probing.Prober(gp, vmap, pcfg, cfg.wiggle, offsets, prng))
        astates = aobs.pop("states")
        a_mu, a_sd = es.estimates(gp, aobs)
        res["HD+GP (active)"] = ep.execute(scene, motion, cfg, abatch.take(np.arange(len(obj))),
                                           abatch.start + _AGGREGATE[aggregate](a_mu, a_sd), demo, every)
        res["HD+GP (active, adaptive)"], a_run_mu, a_run_sd = _adaptive(
            scene, motion, cfg, demo, gp, obj, abatch, astates, a_mu, a_sd, adaptive_min, adaptive_sigmas)
        trace.update(active_gp_mean=a_mu, active_gp_std=a_sd, active_running_mean=a_run_mu,
                     active_running_std=a_run_sd, active_wiggles=aobs["pose"][..., :2])
    return res, trace


def _ppo_run(p, name: str, scene_task_cfg: dict, model_path: Path, episodes: int, seed: int) -> dict:
    from realgap.bottleneck.env import BottleneckEnv
    from realgap.rl.algorithms import load

    env = BottleneckEnv(None, {"task": name, "task_config": scene_task_cfg, "motion": dict(p["motion"]),
                               "episode_steps": int(p["ppo"]["episode_steps"])})
    model = load(model_path, "ppo")
    dist, succ, paths = [], [], []
    for k in range(episodes):  # one env: PPO's policy is closed-loop, one press at a time
        o, _ = env.reset(seed=seed + k)
        done, path = False, []
        while not done:
            a, _ = model.predict(o, deterministic=True)
            o, _, done, _, info = env.step(a)
            path.append(info["pressed"] - env.b[0, :2])
        dist.append(info["distance"])
        succ.append(info["success"])
        paths.append(np.array(path))
    return {"success": np.array(succ), "distance": np.array(dist), "angle": np.full(episodes, np.nan),
            "paths": np.array(paths)}


def _metric_name(method: str) -> str:
    """A method's name as MLflow accepts it: "HD+GP (active, adaptive)" -> "HD_GP_active_adaptive"."""
    return "_".join(method.replace("+", " ").replace(",", " ").replace("(", " ").replace(")", " ").split())


def _summary(r: dict) -> dict:
    out = {"success": float(np.mean(r["success"])), "distance_mean": float(np.mean(r["distance"])),
           "distance_std": float(np.std(r["distance"]))}
    if np.isfinite(r["angle"]).any():
        out["angle_mean"] = float(np.nanmean(r["angle"]))
        out["angle_std"] = float(np.nanstd(r["angle"]))
    if "steps" in r:
        out["steps_mean"] = float(np.mean(r["steps"]))
    return out


def stage_execute(p, demo_dir: Path, estimators_dir: Path, ppo_dir: Path, out_dir: Path,
                  explore_dir: Path | None = None) -> dict:
    """Tab. 4.1's episodes (trials x repetitions per task, the object moved each repetition), the
    reality run, and the traces behind Fig. 4.3, 4.4 and the calibration plot. With
    `execute.active` set, HD+GP with active probing too (its variance map from the exploration
    data in `explore_dir`)."""
    x, motion, out = p["execute"], Motion(**p["motion"]), {}
    active = probing.ProbeConfig.from_params(dict(x["active"])) if x.get("active") else None
    if active is not None and explore_dir is None:
        raise ValueError("bottleneck.execute.active is set: stage_execute needs the exploration data (explore_dir)")
    n = int(x["trials"]) * int(x["repetitions"])
    with tracking.stage_run(PIPELINE, "bottleneck-execute", x) as run, es.one_thread():
        for i, (name, cfg) in enumerate(_tasks(p).items()):
            rng = np.random.default_rng(_seed(p, i, 4))
            scene = _scene(p, name, _seed(p, i, 4))
            demo = load_demo(Path(demo_dir) / f"{name}.parquet", name)
            gp, mlp = es.load(Path(estimators_dir) / f"{name}_gp.pt"), es.load(Path(estimators_dir) / f"{name}_mlp.pt")
            obj = ep.sample_objects(cfg, n, rng)
            x0 = ep.sample_starts(cfg, cfg.bottleneck_of(obj), rng)
            probe = None
            if active is not None:  # its own random stream: the other methods' episodes are unchanged
                tobs, tlabel, _ = data.read(Path(explore_dir) / f"{name}.parquet", name, need_label=True)
                probe = (active, probing.VarianceMap.from_training(gp, tobs, tlabel),
                         np.random.default_rng(_seed(p, i, 7)))
            res, trace = _run_methods(scene, motion, cfg, demo, gp, mlp, obj, x0, int(x["steps"]), rng,
                                      int(x["adaptive_min_steps"]), str(x.get("aggregate", "eq_4_4")),
                                      float(x.get("adaptive_sigmas", 1.0)), probe)
            ppo = _ppo_run(p, name, {k: v for k, v in p["tasks"][name].items() if k != "reality"},
                           Path(ppo_dir) / f"{name}_ppo.zip", n, _seed(p, i, 5) * 1000)
            res["PPO"] = {k: v for k, v in ppo.items() if k != "paths"}
            # reality: the stand-in differs in friction, tolerances and F/T bias/noise; fewer steps
            real = x["reality"]
            rscene = _scene(p, name, _seed(p, i, 6), p["tasks"][name].get("reality"))
            rr = np.random.default_rng(_seed(p, i, 6))
            robj = ep.sample_objects(cfg, int(real["tests"]), rr)
            rx0 = ep.sample_starts(cfg, cfg.bottleneck_of(robj), rr)
            rres, _ = _run_methods(rscene, motion, cfg, demo, gp, mlp, robj, rx0, int(real["steps"]), rr,
                                   int(x["adaptive_min_steps"]), str(x.get("aggregate", "eq_4_4")),
                                   float(x.get("adaptive_sigmas", 1.0)))
            out[name] = {"methods": {k: _summary(v) for k, v in res.items()},
                         "reality": _summary(rres["HD+GP"]), "n": n}
            np.savez_compressed(Path(out_dir) / f"{name}_trace.npz", ppo_paths=ppo["paths"],
                                **{f"{k}__{m}": v for m, r in res.items() for k, v in r.items()}, **trace)
            run.log_metrics({f"{name}_{_metric_name(m)}_success": s["success"] for m, s in out[name]["methods"].items()})
        atomic_write_json(Path(out_dir) / "execute.json", out)
    return out
