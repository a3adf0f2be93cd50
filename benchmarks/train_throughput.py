"""Throughput of the door environment and of PPO training against raw MuJoCo, in one process.

  raw (paired): mj_step(model, data, nstep=substeps) over exactly the simulations the batched env
                stepped (its models, states and controls, recorded from an identical run), one
                MjData per simulation: the physics ceiling of the env's own work.
  raw (idle):   the old baseline, mj_step of the mean model holding its start pose (its contacts
                are cheaper than a randomised door under random actions).
  env:          the batched vector env (realgap.rl.door_vector, n_envs of params.yaml, one thread)
                with random actions; and the per-env reference (DummyVecEnv over DoorOpenEnv).
  train:        a default PPO training of --steps steps on the batched env (rollouts + updates).

Prints the ratios env/raw and train/raw; not a test (machines are noisy).
Run:  python benchmarks/train_throughput.py [--steps 20480]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
import yaml

from _common import ROOT, environment, load_spec, write_json
from realgap.droid.policy import TrainJob, train
from realgap.rl import envs

STATE = mujoco.mjtState.mjSTATE_INTEGRATION


def run_env(venv, actions, record=None) -> float:
    """Wall time of stepping `venv` through `actions`; with `record`, log every batch call's inputs."""
    venv.seed(0)
    venv.reset()
    if record is not None:
        batch, step = venv.venv.batch, venv.venv.batch.step

        def logged(ids=None, nstep=1, stage=0):
            rows = np.arange(batch.nsim) if ids is None else np.asarray(ids)
            record.append((nstep, [venv.venv.models[i] for i in rows], batch.state[rows].copy()))
            step(ids, nstep, stage)
        batch.step = logged
    t0 = time.perf_counter()
    for a in actions:
        venv.step(a)
    return time.perf_counter() - t0


def raw_paired(record) -> float:
    datas = {}
    t0 = time.perf_counter()
    for nstep, models, states in record:
        for m, s in zip(models, states):
            d = datas.get(id(m)) or datas.setdefault(id(m), mujoco.MjData(m))
            mujoco.mj_setState(m, d, s, STATE)
            mujoco.mj_step(m, d, nstep=nstep)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=20480, help="PPO steps to time")
    ap.add_argument("--env-steps", type=int, default=1000, help="vector steps of the env timing")
    args = ap.parse_args()
    pp = yaml.safe_load((ROOT / "params.yaml").read_text())["droid"]["policy"]
    spec, src = load_spec()
    n_envs = pp["ppo"]["n_envs"]
    actions = np.random.default_rng(0).uniform(-1, 1, (args.env_steps, n_envs, 9)).astype(np.float32)
    n = args.env_steps * n_envs

    fast_s = run_env(envs.make_vec(envs.DOOR_ID, spec, pp["env"], n_envs, fast=True), actions)
    ref_s = run_env(envs.make_vec(envs.DOOR_ID, spec, pp["env"], n_envs, fast=False), actions)
    record = []
    run_env(envs.make_vec(envs.DOOR_ID, spec, pp["env"], n_envs, fast=True), actions, record)
    paired_s = raw_paired(record)
    raw = n / paired_s

    env = envs.make(envs.DOOR_ID, spec, pp["env"])
    env.reset(seed=0)
    m, d = env.unwrapped.model, env.unwrapped.data
    t0 = time.perf_counter()
    for _ in range(3000):
        mujoco.mj_step(m, d, nstep=env.unwrapped.cfg.substeps)
    raw_idle = 3000 / (time.perf_counter() - t0)

    with tempfile.TemporaryDirectory() as tmp:
        job = TrainJob("bench", spec.to_dict(), pp["env"], {**pp["ppo"], "total_timesteps": args.steps},
                       out=str(Path(tmp) / "p.zip"))
        res = train(job)
    train_rate = res["timesteps"] / res["train_s"]
    env_rate, ref_rate = n / fast_s, n / ref_s
    default_steps = pp["ppo"]["total_timesteps"]
    out = {"spec": src, "n_envs": n_envs, "raw_paired_steps_per_s": raw, "raw_idle_steps_per_s": raw_idle,
           "env_steps_per_s": env_rate, "reference_env_steps_per_s": ref_rate, "train_steps_per_s": train_rate,
           "env_over_raw": env_rate / raw, "reference_env_over_raw": ref_rate / raw, "train_over_raw": train_rate / raw,
           "env_over_raw_idle": env_rate / raw_idle, "train_over_raw_idle": train_rate / raw_idle,
           "default_total_timesteps": default_steps, "default_training_s_estimate": default_steps / train_rate,
           "environment": environment()}
    print(f"control steps/s: raw MuJoCo {raw:.0f} on the env's own simulations ({raw_idle:.0f} idle mean model)")
    print(f"  batched env {env_rate:.0f} ({env_rate / raw:.2f}x raw, {env_rate / raw_idle:.2f}x idle), "
          f"reference env {ref_rate:.0f} ({ref_rate / raw:.2f}x raw)")
    print(f"  PPO training {train_rate:.0f} ({train_rate / raw:.2f}x raw, {train_rate / raw_idle:.2f}x idle)")
    print(f"default training ({default_steps} steps), one process: ~{default_steps / train_rate:.0f} s")
    print("wrote", write_json("train_throughput", out))


if __name__ == "__main__":
    main()
