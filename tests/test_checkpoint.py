"""Training checkpoints: saving one changes nothing; a training killed midway resumes from its
last checkpoint instead of from zero; a checkpoint of other settings is ignored."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np

from realgap.gap.reality import reality_spec
from realgap.rl import algorithms

HYPER = {"total_timesteps": 1024, "n_envs": 2, "n_steps": 64, "batch_size": 64, "n_epochs": 1}


def _config(seed=4, **hyper):
    return algorithms.TrainConfig(spec=reality_spec("plain").to_dict(), env={"max_steps": 30},
                                  hyper={**HYPER, **hyper}, seed=seed)


def _params(model):
    return {k: v.detach().numpy() for k, v in model.policy.state_dict().items()}


def test_checkpointing_leaves_the_training_bitwise_unchanged(tmp_path):
    plain, curve = algorithms.train(_config(total_timesteps=384))
    ckpt = tmp_path / "p.ckpt.zip"
    saved, curve_c = algorithms.train(_config(total_timesteps=384), checkpoint=ckpt, checkpoint_every=128)
    assert ckpt.exists() and json.loads(ckpt.with_suffix(".json").read_text())["curve"]
    for k, v in _params(plain).items():
        np.testing.assert_array_equal(_params(saved)[k], v, err_msg=k)


def test_a_killed_training_resumes_from_its_checkpoint(tmp_path):
    ckpt = tmp_path / "p.ckpt.zip"
    code = ("import sys; sys.path.insert(0, %r); from test_checkpoint import _config; "
            "from realgap.rl import algorithms; algorithms.train(_config(), checkpoint=%r, checkpoint_every=128)"
            % (os.path.dirname(__file__), str(ckpt)))
    proc = subprocess.Popen([sys.executable, "-c", code], env={**os.environ, "REALGAP_MLFLOW": "0"})
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        if ckpt.with_suffix(".json").exists() and len(json.loads(ckpt.with_suffix(".json").read_text() or "{}")
                                                          .get("curve", [])) >= 2:
            break
        time.sleep(0.05)
    assert proc.poll() is None, "the training finished before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = json.loads(ckpt.with_suffix(".json").read_text())["curve"]
    steps = []
    model, curve = algorithms.train(_config(), progress=steps.append, checkpoint=ckpt, checkpoint_every=128)
    assert model.num_timesteps >= HYPER["total_timesteps"]
    assert 0 < sum(steps) <= HYPER["total_timesteps"] - before[-1]["timesteps"]  # only what was left
    assert curve[:len(before)] == before and len(curve) > len(before)


def test_a_checkpoint_of_other_settings_is_ignored(tmp_path):
    ckpt = tmp_path / "p.ckpt.zip"
    algorithms.train(_config(total_timesteps=256), checkpoint=ckpt, checkpoint_every=128)
    steps = []
    algorithms.train(_config(total_timesteps=256, seed=5), progress=steps.append, checkpoint=ckpt, checkpoint_every=128)
    assert sum(steps) >= 256  # started from zero
