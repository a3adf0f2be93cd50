"""PPO training and evaluation of door-opening policies (thesis §5.2.3, §5.3.3), over `realgap.rl`.

A training job is plain data (a spec as a dict, configs, a seed, an output path), so jobs can run
in worker processes: the DVC stage and the Prefect flow train several policies at once on the
available cores. Every policy is trained with identical hyper-parameters; only the model spec it
randomises over differs. Training steps the batched door env, which gives bitwise the episodes of
the per-environment one (tests/test_rl.py), so the policies are those the plain path trains.
"""

from __future__ import annotations

import json
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from realgap import exec as executor
from realgap.io import atomic_write_text
from realgap.rl import algorithms, evaluate as rl_evaluate
from realgap.rl.algorithms import PPOConfig  # noqa: F401  (params.yaml droid.policy.ppo)
from realgap.rl.door import DoorEnvConfig
from realgap.rl.envs import DOOR_ID


@dataclass(frozen=True)
class Gate:
    """A training check in simulation only: after training, the policy runs `runs` episodes in the
    distribution it was trained on (episode seeds `seed` + the training seed, apart from every
    evaluation's); below `success` it is retrained with seed + `seed_step` · attempt, at most
    `retries` times, and the best attempt is kept. A PPO run that never learned to open its own
    simulated door says nothing about transfer; this keeps such runs out of the tables. runs 0: off.

    `box` > 0 draws the check's episodes uniformly over the distribution's mean +- box std instead
    (`ModelSpec.sample_box`). Where the data do not identify a parameter, reality may lie anywhere in
    that range; a policy that fails a tail the training distribution visits a few per cent of the
    time passes a check on that distribution and then fails such a reality (README "A stress check")."""

    runs: int = 0
    success: float = 0.8
    retries: int = 2
    seed: int = 3000
    seed_step: int = 100
    box: float = 0.0

    def __post_init__(self):
        if (self.runs < 0 or self.retries < 0 or self.seed_step < 1 or not 0 <= self.success <= 1
                or self.box < 0):
            raise ValueError(f"policy gate: expected runs >= 0, retries >= 0, seed_step >= 1, success in [0, 1] "
                             f"and box >= 0, got {self}")

    @classmethod
    def from_dict(cls, d) -> "Gate":
        from realgap.params import config_from_dict

        return config_from_dict(cls, d or {}, "policy gate", runs=int, success=float, retries=int, seed=int,
                                seed_step=int, box=float)


@dataclass(frozen=True)
class TrainJob:
    name: str
    spec: dict  # ModelSpec.to_dict() of the distribution (or point) trained on
    env: dict = field(default_factory=dict)  # DoorEnvConfig fields
    ppo: dict = field(default_factory=dict)  # PPOConfig fields
    seed: int = 0
    out: str = "policy.zip"
    gate: dict = field(default_factory=dict)  # Gate fields; empty: no check


def train(job: TrainJob, progress: bool = False) -> dict:
    """Train one policy (retrained while it fails its `gate`); write `job.out` (SB3 zip) and
    `<out>.curve.json`; return the curve, and with a gate every attempt's seed and sim success."""
    gate = Gate.from_dict(job.gate)
    if not gate.runs:
        return _train_once(job, progress)
    from realgap.droid.env import make_env
    from realgap.spec import ModelSpec

    env = make_env(ModelSpec.from_dict(job.spec), job.env, box=gate.box)
    attempts, best = [], None
    for k in range(gate.retries + 1):
        out = job.out if k == 0 else f"{job.out}.retry{k}.zip"
        res = _train_once(replace(job, seed=job.seed + gate.seed_step * k, out=out), progress)
        rate = float(evaluate(out, env, gate.runs, seed=gate.seed + job.seed).success.mean())
        attempts.append({"seed": res["seed"], "gate_success": rate, "train_s": res["train_s"]})
        if best is None or rate > best[0]:
            best = (rate, out, res)
        if rate >= gate.success:
            break
    rate, out, res = best
    for k in range(1, len(attempts)):  # the kept attempt becomes job.out; the others go
        other = f"{job.out}.retry{k}.zip"
        if other == out:
            Path(other).replace(job.out)
            Path(other + ".curve.json").replace(job.out + ".curve.json")
        else:
            Path(other).unlink(missing_ok=True)
            Path(other + ".curve.json").unlink(missing_ok=True)
    result = {**res, "name": job.name, "train_s": sum(a["train_s"] for a in attempts),
              "gate": {**asdict(gate), "attempts": attempts, "kept_seed": res["seed"], "passed": rate >= gate.success}}
    atomic_write_text(str(job.out) + ".curve.json", json.dumps(result, indent=1))
    return result


def _train_once(job: TrainJob, progress: bool = False) -> dict:
    cfg = PPOConfig.from_dict(job.ppo)
    env_cfg = DoorEnvConfig.from_dict(job.env)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=cfg.total_timesteps, desc=f"train {job.name}", unit="step")
    t0 = time.perf_counter()
    # a training killed midway (a lost Ray worker, an interrupted run) resumes from its last tenth
    ckpt = Path(str(job.out) + ".ckpt.zip")
    model, curve = algorithms.train(algorithms.TrainConfig(DOOR_ID, job.spec, job.env, "ppo", job.ppo, job.seed),
                                    progress=None if bar is None else bar.update, name=job.name,
                                    checkpoint=ckpt, checkpoint_every=max(1, cfg.total_timesteps // 10))
    wall = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    algorithms.save(model, job.out)
    for leftover in (ckpt, ckpt.with_suffix(".json")):
        leftover.unlink(missing_ok=True)
    curve = [{"timesteps": c["timesteps"], "return_mean": c["return_mean"], "success_rate": c["success_rate"],
              "angle_mean": c["max_angle_deg_mean"], "wall_s": c["wall_s"]} for c in curve]
    result = {"name": job.name, "train_s": wall, "timesteps": int(model.num_timesteps), "curve": curve,
              "seed": job.seed, "env": env_cfg.as_dict(), "ppo": asdict(cfg)}
    atomic_write_text(str(job.out) + ".curve.json", json.dumps(result, indent=1))
    return result


def train_many(jobs: list[TrainJob], workers: int = 1, progress: bool = False, isolate: bool = False) -> list[dict]:
    """Train jobs in `workers` processes (each PPO is single-threaded), or one Ray task each
    under a distributed executor (`realgap.exec.use`), results in job order either way.

    `isolate` runs even a single job in its own process, so callers in threads (Prefect tasks)
    train in parallel instead of sharing one interpreter lock.
    """
    ex = executor.current()
    if ex.distributed:
        return ex.map(train, jobs, num_cpus=1)
    if not isolate and (workers <= 1 or len(jobs) <= 1):
        return [train(j, progress=progress) for j in jobs]
    with ProcessPoolExecutor(max_workers=max(1, workers), mp_context=get_context("spawn")) as pool:
        return list(pool.map(train, jobs))


@dataclass
class Rollouts:
    """Outcome of evaluation episodes: one entry per run."""

    max_angle: np.ndarray  # degrees
    steps: np.ndarray  # control steps until the door reached its largest angle
    success: np.ndarray  # bool: door past 30 degrees
    lost: np.ndarray  # bool: the knob left the hand

    def summary(self) -> dict:
        ok = self.success
        return {"success": float(ok.mean()), "angle_mean": float(self.max_angle.mean()),
                "angle_std": float(self.max_angle.std()), "steps_mean": float(self.steps.mean()),
                "steps_std": float(self.steps.std()),
                "deg_per_step": float(self.max_angle.mean() / max(self.steps.mean(), 1e-9)),
                "lost_rate": float(self.lost.mean()), "n": int(len(ok))}


def evaluate(policies: str | Path | list, env, n_runs: int = 30, seed: int = 0) -> Rollouts:
    """Run deterministic policies `n_runs` times in `env` (reset with seeds seed..seed+n-1).

    With several policies (training seeds of one method), run k uses policy k mod their number.
    """
    ep = rl_evaluate.evaluate(policies, env, n_runs, seed)
    return Rollouts(ep.info["max_angle_deg"], ep.info["steps_to_max"], ep.success, ep.info["lost_knob"].astype(bool))
