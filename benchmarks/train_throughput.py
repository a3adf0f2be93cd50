"""Throughput of PPO training on the door environment against its parts, in one process.

  (a) raw:    mj_step(model, data, nstep=substeps) of the environment's MjModel: the physics ceiling
              of one control step on this machine.
  (b) env:    DoorOpenEnv under domain randomisation with random actions (physics + observation +
              reward + a model rebuild at each reset).
  (c) train:  a default stable-baselines3 PPO training of --steps steps (rollouts + updates).

Ratios (b)/(a) and (c)/(a) show where the time goes; the extrapolated time of a default training
(params.yaml droid.policy.ppo.total_timesteps) is (c) scaled, single process.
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
from realgap.droid.env import make_env
from realgap.droid.policy import TrainJob, train


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=20480, help="PPO steps to time")
    args = ap.parse_args()
    pp = yaml.safe_load((ROOT / "params.yaml").read_text())["droid"]["policy"]
    spec, src = load_spec()
    env = make_env(spec, pp["env"])
    env.reset(seed=0)
    m, d = env.unwrapped.model, env.unwrapped.data
    n = 3000

    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d, nstep=env.unwrapped.cfg.substeps)
    raw = n / (time.perf_counter() - t0)

    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    for _ in range(n):
        _, _, term, trunc, _ = env.step(rng.uniform(-1, 1, 9))
        if term or trunc:
            env.reset()
    env_rate = n / (time.perf_counter() - t0)

    with tempfile.TemporaryDirectory() as tmp:
        job = TrainJob("bench", spec.to_dict(), pp["env"], {**pp["ppo"], "total_timesteps": args.steps},
                       out=str(Path(tmp) / "p.zip"))
        res = train(job)
    train_rate = res["timesteps"] / res["train_s"]
    default_steps = pp["ppo"]["total_timesteps"]
    out = {"spec": src, "raw_steps_per_s": raw, "env_steps_per_s": env_rate, "train_steps_per_s": train_rate,
           "env_over_raw": env_rate / raw, "train_over_raw": train_rate / raw,
           "default_total_timesteps": default_steps, "default_training_s_estimate": default_steps / train_rate,
           "environment": environment()}
    print(f"control steps/s: raw MuJoCo {raw:.0f}, env {env_rate:.0f} ({env_rate / raw:.2f}x raw), "
          f"PPO training {train_rate:.0f} ({train_rate / raw:.2f}x raw)")
    print(f"default training ({default_steps} steps), one process: ~{default_steps / train_rate:.0f} s")
    print("wrote", write_json("train_throughput", out))


if __name__ == "__main__":
    main()
