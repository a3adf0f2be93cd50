"""A scripted 'kinesthetic' door-opening demonstration q_d (thesis §5.2.1).

Approach the knob from a start pose, close the fingers on it, pull the door open along the
knob's arc, hold. The joint path comes from damped-least-squares IK on the nominal scene; the
start pose's posture is kept in the IK null space, so another start pose gives another arm
configuration along the same hand path (thesis Fig. 5.3).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.interpolate import CubicSpline

from realgap.sim.replay import Command
from realgap.sim.scene import N_ARM, load_model
from realgap.tasks.door import TASK as DOOR  # this demonstration is the door task's

# Postures the IK null space is pulled to; 'a' is the default demonstration (Fig. 5.3a).
START_POSES = {
    "a": (0.2, 0.1, -0.2, -1.95, -0.4, 3.1, 1.2),
    "b": (-0.7, -0.3, 0.8, -2.2, 0.5, 3.0, 0.5),
}


@dataclass(frozen=True)
class DemoConfig:
    start_pose: str = "a"
    hold: float = 0.3  # s at the start pose
    approach: float = 1.0  # s from pre-grasp to grasp
    close: float = 0.4  # s to close the fingers
    pull: float = 3.0  # s to pull the door open
    settle: float = 0.3  # s holding at the end
    open_angle_deg: float = 40.0
    pregrasp_distance: float = 0.12  # m in front of the knob
    approach_pitch_deg: float = 55.0  # approach tilted down: keeps joint 6 clear of its limit and of the pi singularity
    finger_open: float = 0.035  # m per finger
    finger_closed: float = 0.0  # m per finger (squeezes the knob)
    rate: float = 1000.0  # Hz of the command
    waypoint_dt: float = 0.01  # s between IK solutions, splined to `rate`

    def __post_init__(self):
        if self.start_pose not in START_POSES:
            raise ValueError(f"start_pose {self.start_pose!r} unknown; expected one of {', '.join(START_POSES)}")
        for k in ("hold", "approach", "close", "pull", "settle", "rate", "waypoint_dt"):
            if getattr(self, k) <= 0:
                raise ValueError(f"demo.{k} must be positive, got {getattr(self, k)}")
        if not 0 < self.open_angle_deg < 95:
            raise ValueError(f"demo.open_angle_deg must lie in (0, 95), got {self.open_angle_deg}")


def _minjerk(s: np.ndarray) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10 - 15 * s + 6 * s**2)


class _IK:
    """Damped least squares on the grip site's pose with a posture task in the null space."""

    def __init__(self, posture, model: mujoco.MjModel | None = None):
        self.m = load_model(DOOR) if model is None else model
        self.d = mujoco.MjData(self.m)
        self.site = self.m.site("grip").id
        self.hinge = self.m.joint("door_hinge").qposadr[0]
        self.posture = np.asarray(posture, float)
        self.lo = self.m.jnt_range[:N_ARM, 0] + 0.02
        self.hi = self.m.jnt_range[:N_ARM, 1] - 0.02

    def target(self, angle: float, back: float, pitch: float):
        """Grip pose grasping the knob with the door at `angle`, `back` metres in front of it."""
        self.d.qpos[self.hinge] = angle
        mujoco.mj_kinematics(self.m, self.d)
        door_rot = self.d.xmat[self.m.body("door").id].reshape(3, 3)
        y = -door_rot[:, 1]  # fingers close along the door's width (this sign keeps joint 7 mid-range)
        z = np.cos(pitch) * door_rot[:, 0] - np.sin(pitch) * np.array([0.0, 0.0, 1.0])  # approach
        x = np.cross(y, z)
        pos = self.d.site_xpos[self.m.site("knob").id] - back * z
        return pos.copy(), np.column_stack([x, y, z])

    def solve(self, q, pos, rot, iters=200, damping=1e-4, tol=1e-6):
        m, d = self.m, self.d
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        quat_t, quat_c, err_r = np.zeros(4), np.zeros(4), np.zeros(3)
        mujoco.mju_mat2Quat(quat_t, rot.reshape(-1))
        q = q.copy()
        for _ in range(iters):
            d.qpos[:N_ARM] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            err_p = pos - d.site_xpos[self.site]
            mujoco.mju_mat2Quat(quat_c, d.site_xmat[self.site])
            mujoco.mju_subQuat(err_r, quat_t, quat_c)  # in the site frame; the Jacobian is in world
            err = np.concatenate([err_p, d.site_xmat[self.site].reshape(3, 3) @ err_r])
            if np.linalg.norm(err) < tol:
                break
            mujoco.mj_jacSite(m, d, jp, jr, self.site)
            J = np.vstack([jp, jr])[:, :N_ARM]
            JJt = J @ J.T + damping * np.eye(6)
            Jpinv = J.T @ np.linalg.inv(JJt)
            # posture pull fades out so the last iterations solve the pose task exactly
            gain = 0.05 * max(0.0, 1.0 - 2.0 * _ / iters)
            dq = Jpinv @ err + (np.eye(N_ARM) - Jpinv @ J) @ (gain * (self.posture - q))
            q = np.clip(q + dq, self.lo, self.hi)
        return q, float(np.linalg.norm(err))


def grasp_pose(model: mujoco.MjModel, start_pose: str = "a", pitch_deg: float = DemoConfig.approach_pitch_deg):
    """Arm joint angles with the open hand around the knob of `model`'s closed door (IK)."""
    ik = _IK(START_POSES[start_pose], model)
    q, err = ik.solve(np.asarray(START_POSES[start_pose], float), *ik.target(0.0, 0.0, np.deg2rad(pitch_deg)),
                      iters=3000)
    if err > 1e-3:
        raise RuntimeError(f"no grasp pose reaches the knob from start pose {start_pose!r} (pose error {err:.4f})")
    return q


def make_demo(cfg: DemoConfig = DemoConfig()) -> Command:
    """The demonstration as a `Command` at `cfg.rate`."""
    ik = _IK(START_POSES[cfg.start_pose])
    t_end = cfg.hold + cfg.approach + cfg.close + cfg.pull + cfg.settle
    tw = np.arange(0.0, t_end + 1e-9, cfg.waypoint_dt)
    t1 = cfg.hold
    t2 = t1 + cfg.approach
    t3 = t2 + cfg.close
    t4 = t3 + cfg.pull
    back = cfg.pregrasp_distance * (1 - _minjerk((tw - t1) / cfg.approach))
    angle = np.deg2rad(cfg.open_angle_deg) * _minjerk((tw - t3) / cfg.pull)
    q = np.asarray(START_POSES[cfg.start_pose], float)
    qs, worst = [], 0.0
    for k, (b, a) in enumerate(zip(back, angle)):
        pos, rot = ik.target(a, b, np.deg2rad(cfg.approach_pitch_deg))
        q, err = ik.solve(q, pos, rot, iters=2000 if k == 0 else 200)
        worst = max(worst, err)
        qs.append(q)
    if worst > 1e-3:
        raise RuntimeError(f"demo IK did not reach the knob path (worst pose error {worst:.4f}); "
                           f"try another start pose or a smaller open angle")
    t = np.arange(0.0, t_end + 1e-9, 1.0 / cfg.rate)
    q_cmd = CubicSpline(tw, np.array(qs), axis=0, bc_type="clamped")(t)
    grip = cfg.finger_open + (cfg.finger_closed - cfg.finger_open) * _minjerk((t - t2) / cfg.close)
    return Command(t=t, q_cmd=q_cmd, gripper_cmd=grip)


def stand_in_command(task, start_pose: str = "a", demo_file=None) -> Command:
    """What the door's reality stand-in executes: a demonstration file, or the scripted demo."""
    return load_command(demo_file) if demo_file else make_demo(DemoConfig(start_pose=start_pose))


def save_command(cmd: Command, path, info: dict | None = None) -> None:
    """Write a command (demonstration) as Parquet: t, q_cmd1..n, gripper_cmd (where there are fingers)."""
    import json

    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    from realgap.io import atomic_write_bytes

    cols = {"t": cmd.t, **{f"q_cmd{j + 1}": cmd.q_cmd[:, j] for j in range(cmd.q_cmd.shape[1])}}
    if cmd.gripper_cmd is not None:
        cols["gripper_cmd"] = cmd.gripper_cmd
    table = pa.Table.from_pandas(pd.DataFrame(cols), preserve_index=False)
    table = table.replace_schema_metadata({**(table.schema.metadata or {}),
                                           b"realgap_command": json.dumps(info or {}).encode()})
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    atomic_write_bytes(path, sink.getvalue().to_pybytes())


def load_command(path) -> Command:
    """A command file: t, q_cmd1..q_cmdn, and gripper_cmd where the robot has fingers."""
    import pandas as pd

    try:
        df = pd.read_parquet(path)
    except Exception as exc:  # noqa: BLE001 - any unreadable file gets the same clear message
        raise ValueError(f"{path}: not a readable Parquet command file ({exc})") from None
    n = 0
    while f"q_cmd{n + 1}" in df:
        n += 1
    missing = [c for c in ("t", "q_cmd1") if c not in df]
    if missing:
        raise ValueError(f"{path}: column '{missing[0]}' missing; expected columns t, q_cmd1..q_cmdN[, gripper_cmd]")
    grip = df["gripper_cmd"].to_numpy() if "gripper_cmd" in df else None
    return Command(t=df["t"].to_numpy(), q_cmd=df[[f"q_cmd{j + 1}" for j in range(n)]].to_numpy(), gripper_cmd=grip)
