"""Exploration and demonstration files in the measurements format (tasks `peg`, `door_knob`).

One row per exploration step (or demonstration sample), `trial` = episode; see
realgap.tasks.bottleneck for the columns. Reading goes through the measurements validation, and
an exploration file used for training must carry the label columns.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from realgap.measurements import MeasurementError, Measurements, read_measurements, write_measurements
from realgap.tasks import get_task

OBS_GROUPS = {"pose": "pose", "rot": "pose_rot", "force": "wrench", "torque": "wrench_torque"}


def _columns(task: str, group: str) -> list[str]:
    return list(get_task(task).group(group).channels)


def to_frame(task: str, obs: dict, dt: float, label: np.ndarray | None = None) -> pd.DataFrame:
    """Observations (B, K, ...) as one row per step; `label` (B, 3) repeated over each episode."""
    b, k = obs["pose"].shape[:2]
    cols = {"t": np.tile(np.arange(1, k + 1) * dt, b), "trial": np.repeat(np.arange(b), k)}
    parts = {"pose": obs["pose"], "pose_rot": obs["rot"], "wrench": obs["wrench"][..., :3],
             "wrench_torque": obs["wrench"][..., 3:]}
    if label is not None:
        parts["bottleneck"] = np.repeat(np.asarray(label)[:, None], k, 1)
    for group, arr in parts.items():
        for i, c in enumerate(_columns(task, group)):
            cols[c] = arr[..., i].reshape(-1)
    return pd.DataFrame(cols)


def write(task: str, obs: dict, path: Path, dt: float, label: np.ndarray | None = None, source: str = "sim",
          info: dict | None = None) -> Path:
    m = Measurements(to_frame(task, obs, dt, label), task=task, source=source, sample_rate=1.0 / dt, info=info or {})
    write_measurements(m, path)
    return Path(path)


def read(path: Path, task: str, need_label: bool) -> tuple[dict, np.ndarray | None, Measurements]:
    """(observations (B, K, ...), labels (B, 3) or None, the measurements) of a validated file."""
    m = read_measurements(path, task=task)
    t = get_task(m.task)
    label = None
    if need_label:
        missing = [c for c in t.group("bottleneck").channels if c not in m.data]
        if missing:
            raise MeasurementError(path, "no bottleneck label in an exploration file used for training",
                                   f"columns {', '.join(t.group('bottleneck').channels)} [m]", missing[0])
        lab = m.array("bottleneck")
        spread = np.abs(lab - lab[:, :1]).max()
        if spread > 1e-9:
            raise MeasurementError(path, f"the bottleneck label changes within an episode (by {spread:.3g} m)",
                                   "one bottleneck per trial: the object does not move while exploring", "b_x")
        label = lab[:, 0]
    obs = {"pose": m.array("pose"), "rot": m.array("pose_rot"),
           "wrench": np.concatenate([m.array("wrench"), m.array("wrench_torque")], axis=-1)}
    return obs, label, m
