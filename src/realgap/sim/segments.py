"""Candidate extra motion segments for the door: what to record after the demonstration.

Each segment starts where a demonstration ends (the hand closed on the knob) and moves the
grip site relative to that pose; the joint path comes from the demonstration's IK on the
nominal scene, splined to the command's rate. The segments differ in what they load:

* `pause`   holds the knob still: nothing new moves (a null motion, for comparison);
* `slide`   moves the hand up and down along the vertical knob bar: the pads slide on it,
            so their sliding friction (times the squeeze) sets the wrench the wrist feels;
* `twist`   turns the hand about the fingers' closing axis: the pads twist on the bar
            against their torsional friction (the door's hinge cannot give way);
* `pull_fast` opens the door a further 15 deg in 0.6 s: inertia and damping at another speed;
* `push`    pushes the door back by 15 deg (the grasp in the other direction, at another angle);
* `close`, `close_twist`, `close_slide` first let the door back to where the demonstration found
            it, then hold, twist or slide there. A door-closer spring pulls the knob out of the pads
            whenever the hand holds the door open (on the 2-spring door even a pause loses the grasp
            within a second); with the door back at its closed angle the spring's load is gone, so
            these are the friction probes a door with a closer allows.
* `close_slide_loose`, `close_twist_loose` ease the squeeze to a quarter first. A pad's friction
            is only seen once that pad slips: at the full squeeze the stronger pad holds while the
            weaker one slips, and the record bounds the stronger one from below only (README,
            issue 12); at a quarter of the squeeze the arm's push exceeds both pads' grip.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.interpolate import CubicSpline

from realgap.sim.demo import _IK, _minjerk
from realgap.sim.replay import Command
from realgap.sim.scene import N_ARM, load_model


@dataclass(frozen=True)
class Motion:
    """A grip-site motion relative to the demonstration's final pose, as a function of time."""

    name: str
    description: str
    duration: float  # s
    # (t array) -> (door angle change [rad], vertical shift [m], twist about the closing axis [rad])
    path: object
    close: float = 0.0  # s: first let the door back by the demonstration's opening (0: start where it ends)
    squeeze: object = None  # (t array) -> share of the demonstration's final squeeze (None: kept throughout)


@dataclass(frozen=True)
class Segment:
    name: str
    description: str
    command: Command  # the segment alone, t from 0, continuing from the demonstration's end


def _there_and_back(amplitude: float, ramp: float, hold: float):
    """0 -> amplitude (minimum jerk over `ramp`), hold, -> 0, hold: a profile over 2 (ramp + hold)."""
    def f(t):
        return amplitude * (_minjerk(t / ramp) - _minjerk((t - ramp - hold) / ramp))
    return f


def _zero(t):
    return np.zeros_like(t)


CLOSE_S = 1.5  # s to let the door back (the `close*` segments); chosen on development realities (README)
EASE_S, LOOSE = 0.3, 0.25  # s to ease and restore the squeeze, and its share meanwhile (`*_loose`; README)


def _eased(inner: float):
    """A squeeze profile: 1 -> LOOSE over EASE_S, held for `inner` s, -> 1 over EASE_S."""
    def f(t):
        return 1.0 - (1.0 - LOOSE) * (_minjerk(t / EASE_S) - _minjerk((t - EASE_S - inner) / EASE_S))
    return f


def _after_ease(profile):
    """`profile` started once the squeeze is eased."""
    return lambda t: profile(t - EASE_S)


DOOR_MOTIONS = (
    Motion("pause", "hold the knob still for 1.5 s (nothing new moves)", 1.5, lambda t: (_zero(t), _zero(t), _zero(t))),
    Motion("slide", "slide the closed hand 3 cm up the knob bar and back (the pads slide on it)", 2.0,
           lambda t: (_zero(t), _there_and_back(0.03, 0.8, 0.2)(t), _zero(t))),
    # 5 deg: at 20 deg the pads slip and catch on the bar and the replay's fit fails (default reality)
    Motion("twist", "turn the closed hand 5 deg about the fingers' closing axis and back (the pads twist)", 2.0,
           lambda t: (_zero(t), _zero(t), _there_and_back(np.deg2rad(5.0), 0.8, 0.2)(t))),
    Motion("pull_fast", "open the door a further 15 deg in 0.6 s, then hold", 1.5,
           lambda t: (np.deg2rad(15.0) * _minjerk(t / 0.6), _zero(t), _zero(t))),
    Motion("push", "push the door back 15 deg and return (the grasp loaded the other way)", 2.0,
           lambda t: (_there_and_back(-np.deg2rad(15.0), 0.8, 0.2)(t), _zero(t), _zero(t))),
    Motion("close", f"let the door back to where the demonstration found it in {CLOSE_S:g} s and hold 1 s", 1.0,
           lambda t: (_zero(t), _zero(t), _zero(t)), close=CLOSE_S),
    Motion("close_twist", "let the door back, then turn the closed hand 5 deg and back (no spring load on the pads)",
           2.0, lambda t: (_zero(t), _zero(t), _there_and_back(np.deg2rad(5.0), 0.8, 0.2)(t)), close=CLOSE_S),
    Motion("close_slide", "let the door back, then slide the hand 3 cm up the knob bar and back", 2.0,
           lambda t: (_zero(t), _there_and_back(0.03, 0.8, 0.2)(t), _zero(t)), close=CLOSE_S),
    Motion("close_slide_loose", "let the door back, ease the squeeze to a quarter, slide the hand 3 cm up the bar "
           "and back, squeeze again (both pads slide)", 2.0 + 2 * EASE_S,
           lambda t: (_zero(t), _after_ease(_there_and_back(0.03, 0.8, 0.2))(t), _zero(t)),
           close=CLOSE_S, squeeze=_eased(2.0)),
    Motion("close_twist_loose", "let the door back, ease the squeeze to a quarter, turn the hand 5 deg and back, "
           "squeeze again (both pads twist)", 2.0 + 2 * EASE_S,
           lambda t: (_zero(t), _zero(t), _after_ease(_there_and_back(np.deg2rad(5.0), 0.8, 0.2))(t)),
           close=CLOSE_S, squeeze=_eased(2.0)),
)


def _rot(axis: np.ndarray, angle: float) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_axisAngle2Quat(q, axis, angle)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, q)
    return R.reshape(3, 3)


def motion_command(end: Command, motion: Motion, model: mujoco.MjModel, rate: float | None = None,
                   waypoint_dt: float = 0.01) -> Command:
    """The command of `motion` continuing from the last sample of `end` (a demonstration), by IK on `model`."""
    ik = _IK(end.q_cmd[-1, :N_ARM], model)
    m, d = ik.m, ik.d
    q_end = end.q_cmd[-1, :N_ARM].copy()
    d.qpos[:N_ARM] = q_end
    mujoco.mj_kinematics(m, d)
    pos0 = d.site_xpos[ik.site].copy()
    rot0 = d.site_xmat[ik.site].reshape(3, 3).copy()
    jid = m.joint("door_hinge").id
    hinge, z = d.xanchor[jid].copy(), d.xaxis[jid].copy()  # the hinge's axis (vertical) and a point on it
    rate = rate or 1.0 / float(np.median(np.diff(end.t)))
    length = motion.close + motion.duration
    tw = np.arange(0.0, length + 1e-9, waypoint_dt)
    dangle, dz, twist = (np.broadcast_to(np.asarray(v, float), tw.shape).copy()
                         for v in motion.path(np.maximum(tw - motion.close, 0.0)))
    if motion.close > 0:
        dangle -= _opening(m, d, jid, hinge, z, pos0) * _minjerk(tw / motion.close)
    q, qs, worst, last = q_end, [], 0.0, None
    for a, h, w in zip(dangle, dz, twist):
        if last is not None and np.allclose((a, h, w), last, rtol=0.0, atol=1e-12):
            qs.append(q)  # a hold: the same pose, the same joints
            continue
        last = (a, h, w)
        Rh = _rot(z, a)  # about the hinge: opens (a > 0) or closes the door with the knob in the hand
        pos = Rh @ (pos0 - hinge) + hinge + h * z  # shifted along the hinge axis: up the vertical bar
        rot = Rh @ _rot(rot0[:, 1], w) @ rot0  # twist about the fingers' closing axis (the site's y)
        q, err = ik.solve(q, pos, rot)
        worst = max(worst, err)
        qs.append(q)
    if worst > 1e-3:
        raise RuntimeError(f"segment {motion.name}: IK did not reach the path (worst pose error {worst:.4f})")
    t = np.arange(0.0, length + 1e-9, 1.0 / rate)
    q_cmd = CubicSpline(tw, np.array(qs), axis=0, bc_type="clamped")(t)
    grip = None if end.gripper_cmd is None else _grip(m, end.gripper_cmd[-1], motion, t)
    return Command(t=t, q_cmd=q_cmd, gripper_cmd=grip)


def _grip(m: mujoco.MjModel, closed: float, motion: Motion, t: np.ndarray) -> np.ndarray:
    """The finger command over `t`: the demonstration's last (`closed`), or with `motion.squeeze` its
    share of the squeeze: a position actuator squeezes in proportion to how far its target lies
    inside the knob, and the pads meet the bar at an opening of the bar's radius (pad faces at the
    finger frame's origin plus the pad's offset)."""
    if motion.squeeze is None:
        return np.full(len(t), closed)
    pad = m.geom("pad_left")
    touch = float(m.geom("knob_bar").size[0] - (pad.pos[1] - pad.size[1]))
    return touch - np.asarray(motion.squeeze(np.maximum(t - motion.close, 0.0)), float) * (touch - closed)


def _opening(m, d, jid: int, hinge: np.ndarray, z: np.ndarray, grip: np.ndarray) -> float:
    """The angle [rad] about the hinge axis `z` from the closed door's knob to the grip site: how far
    the demonstration opened the door (its arm pose in `d` is left as it was)."""
    adr = m.jnt_qposadr[jid]
    q_door = d.qpos[adr]
    d.qpos[adr] = 0.0
    mujoco.mj_kinematics(m, d)
    knob = d.site_xpos[m.site("knob").id] - hinge
    d.qpos[adr] = q_door
    mujoco.mj_kinematics(m, d)
    g = grip - hinge
    knob, g = knob - (knob @ z) * z, g - (g @ z) * z  # in the plane the door turns in
    return float(np.arctan2(np.cross(knob, g) @ z, knob @ g))


def door_segments(task, demo: Command) -> list[Segment]:
    """The door's candidate segments after `demo` (the Task.segments hook of task `door`)."""
    model = load_model(task)
    return [Segment(mo.name, mo.description, motion_command(demo, mo, model)) for mo in DOOR_MOTIONS]


def append(first: Command, then: Command) -> Command:
    """`then` executed right after `first`: one command (its first sample follows first's last)."""
    dt = float(np.median(np.diff(first.t)))
    t = np.concatenate([first.t, first.t[-1] + dt + then.t])
    q = np.concatenate([first.q_cmd, then.q_cmd])
    grip = None if first.gripper_cmd is None else np.concatenate([first.gripper_cmd, then.gripper_cmd])
    return Command(t=t, q_cmd=q, gripper_cmd=grip, q0=first.q0, start=dict(first.start))
