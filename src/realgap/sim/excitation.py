"""Excitation trajectory for free-motion identification of the arm (task `arm`).

Each joint follows its own sum of sinusoids about a centre pose, faded in and out with a raised
cosine so the motion starts and ends at rest. Excursions stay inside the joint limits with a
margin. The result is a `Command` (joint targets for the position controller), the same object
the door task replays.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np

from realgap.sim.replay import Command
from realgap.sim.scene import joint_addresses, load_model

READY = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)  # the Panda's usual ready pose [rad]


@dataclass(frozen=True)
class ExcitationConfig:
    duration: float = 5.0  # s
    rate: float = 1000.0  # Hz of the command and of the measurements
    centre: tuple[float, ...] = READY
    amplitude: float = 0.3  # rad: peak excursion of a joint from the centre (before the limit margin)
    frequencies: tuple[float, ...] = (0.4, 0.6, 1.0, 1.4)  # Hz; harmonic k gets weight 1/k
    ramp: float = 0.5  # s of fade-in and fade-out
    limit_margin: float = 0.1  # rad kept from every joint limit
    seed: int = 0  # phases of the sinusoids

    def __post_init__(self):
        if not (self.duration > 2 * self.ramp >= 0 and self.rate > 0 and self.amplitude >= 0):
            raise ValueError("excitation: need duration > 2*ramp >= 0, rate > 0 and amplitude >= 0")


def make_excitation(model: mujoco.MjModel, cfg: ExcitationConfig = ExcitationConfig(),
                    joints: tuple[str, ...] | None = None) -> Command:
    """Joint targets of the excitation; `model` gives the joint limits of `joints` (default: its
    first len(cfg.centre) joints)."""
    n_j = len(cfg.centre)
    jnt = np.array([model.joint(j).id for j in joints]) if joints else np.arange(n_j)
    if len(jnt) != n_j:
        raise ValueError(f"excitation.centre: expected {len(jnt)} joint angles, got {n_j}")
    n = int(round(cfg.duration * cfg.rate)) + 1
    t = np.arange(n) / cfg.rate
    rng = np.random.default_rng(cfg.seed)
    f = np.asarray(cfg.frequencies, float)
    weights = 1.0 / np.arange(1, len(f) + 1)
    phase = rng.uniform(0.0, 2 * np.pi, (n_j, len(f)))
    wave = np.sin(2 * np.pi * f * t[:, None, None] + phase) @ (weights / weights.sum())  # (T, 7), |.| <= 1
    edge = np.clip(np.minimum(t, t[-1] - t) / cfg.ramp, 0.0, 1.0) if cfg.ramp > 0 else np.ones(n)
    fade = 0.5 - 0.5 * np.cos(np.pi * edge)
    centre = np.asarray(cfg.centre, float)
    lo, hi = model.jnt_range[jnt, 0] + cfg.limit_margin, model.jnt_range[jnt, 1] - cfg.limit_margin
    if np.any(centre < lo) or np.any(centre > hi):
        raise ValueError(f"excitation.centre {centre.tolist()} is not inside the joint limits less "
                         f"{cfg.limit_margin} rad")
    amp = np.minimum(cfg.amplitude, np.minimum(centre - lo, hi - centre))
    q_cmd = centre + fade[:, None] * amp * wave
    return Command(t=t, q_cmd=q_cmd, gripper_cmd=np.zeros(n))


def settled_start(model: mujoco.MjModel, command: Command, joints: tuple[str, ...], iters: int = 5) -> Command:
    """The command starting from the pose where the position controller holds the arm against
    gravity at its first target, so the recording begins at rest rather than with a sag.
    Actuator k is the position servo of joint k."""
    qa, da = joint_addresses(model, joints)
    kp = model.actuator_gainprm[: len(joints), 0]
    d = mujoco.MjData(model)
    target = command.q_cmd[0]
    q = target.copy()
    for _ in range(iters):  # kp (target - q) = g(q): converges since dg/dq << kp
        d.qpos[qa] = q
        mujoco.mj_forward(model, d)
        q = target - d.qfrc_bias[da] / kp
    return dataclasses.replace(command, q0=q)


def stand_in_command(task) -> Command:
    """What the reality stand-in of a free-motion task executes: the excitation trajectory."""
    return make_excitation(load_model(task), joints=task.joints)
