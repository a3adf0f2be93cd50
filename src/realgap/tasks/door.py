"""Task `door`: the arm opens a cabinet door by its knob, replaying a demonstration (thesis ch. 5)."""

from __future__ import annotations


from realgap.effects import library as lib
from realgap.tasks import panda
from realgap.tasks.base import SignalGroup, Task
from realgap.tasks.rest import rest_level

# Hidden values of the stand-in: thesis Tab. 5.1, "door without spring", mu_opt.
_NO_SPRING = {
    "door_mass": {"mass": {"value": 1.50}},
    "knob_mass": {"mass": {"value": 1.98}},
    "hinge_friction": {"frictionloss": {"value": 0.10}},
    "hinge_spring": {"stiffness": {"value": 0.002}, "rest_angle": {"value": 0.0}},
    "hinge_damping": {"damping": {"value": 0.10}},
    "joint_damping": {"damping": {"value": [101.35, 100.06, 100.08, 99.61, 99.14, 10.05, 0.83]}},
    "finger_friction": {"sliding": {"value": [0.47, 1.78]}, "torsional": {"value": [1.38, 1.84]}},
}
SPRING_STIFFNESS = 1.0  # N·m/rad added by each door-closer spring (thesis Fig. 5.2d variants)
PLAIN_EFFECTS = ("door_mass", "knob_mass", "hinge_damping", "joint_damping")


def _springs(n: int) -> dict:
    effects = {k: {p: dict(v) for p, v in params.items()} for k, params in _NO_SPRING.items()}
    effects["hinge_spring"]["stiffness"] = {"value": 0.002 + SPRING_STIFFNESS * n}
    return effects


# Held-out realities (`realgap measure --reality sample --seed K`): doors like DoorGym's randomised
# ones (Urakami et al. 2019: hinge damping, friction, closer springs, door and knob masses) and a
# robot whose joint damping and finger pads differ from the book values. Ranges are physical
# plausibility, not tuned: from light cabinet doors to heavy ones with a 2-spring closer (Fig. 5.2d).
REALITIES = {
    "base": "door",
    "ranges": {
        "door_mass": {"mass": {"low": 0.5, "high": 5.0, "scale": "log"}},
        "knob_mass": {"mass": {"low": 0.1, "high": 2.0, "scale": "log"}},
        "hinge_damping": {"damping": {"low": 0.05, "high": 2.0, "scale": "log"}},
        "hinge_friction": {"frictionloss": {"low": 0.02, "high": 0.4, "scale": "log"}},
        "hinge_spring": {"stiffness": {"low": 0.0, "high": 2.0}, "rest_angle": {"low": -0.1, "high": 0.1}},
        "joint_damping": {"damping": {"low": 0.9, "high": 1.1, "scale": "relative"}},
        "finger_friction": {"sliding": {"low": 0.4, "high": 2.0}, "torsional": {"low": 0.5, "high": 2.5}},
    },
}


def _start_qpos(command, measured) -> dict[str, float]:
    """Fingers at their first command; the door at rest where the camera saw it (0 without data)."""
    g0 = float(command.gripper_cmd[0])
    out = {"finger_left": g0, "finger_right": g0}
    if measured is not None and "door_angle" in measured:
        # the door rests until the gripper reaches it: average the whole rest (camera noise; a
        # start-angle error persists through a grasped pull), never beyond its closed stop
        out["door_hinge"] = max(0.0, rest_level(measured["door_angle"][:, :, 0])[0])
    else:
        out["door_hinge"] = 0.0
    return out


def _summary(m) -> dict:
    angle = float(m.array("door_angle")[:, -1, 0].mean() * 57.29578)
    return {"door_angle_deg": angle, "text": f"door opened to {angle:.1f} deg"}


_EFFECTS = [
    lib.body_mass("door_mass", "mass of the door panel; its inertia about the hinge scales with it", ("door",),
                  (1.144,), 0.05, 20.0, spread=0.5),
    lib.body_mass("knob_mass", "mass of the knob at the end of the door's lever arm", ("knob",), (0.199,),
                  0.01, 10.0, spread=0.1),
    lib.dof_field("hinge_damping", "viscous torque -d*omega at the door hinge", "dof_damping", "damping",
                  "N·m·s/rad", ("door_hinge",), (2.0,), 0.0, 50.0, spread=1.0),
    lib.dof_field("hinge_friction", "Coulomb friction loss: a constant torque opposing hinge motion",
                  "dof_frictionloss", "frictionloss", "N·m", ("door_hinge",), (0.05,), 0.0, 10.0, spread=0.025),
    lib.joint_spring("hinge_spring", "door-closer spring: torque -k*(angle - rest_angle) at the hinge",
                     "door_hinge", 0.01, spread=0.5, rest_bounds=(-0.5, 1.75)),
    # the door scene ships the thesis's joint damping and an armature of 0.1 kg·m²
    *panda.arm_effects(damping=(100.0,) * 5 + (10.0, 0.4), armature=(0.1,) * 7, forward_only=True),
    lib.geom_friction("finger_friction", "sliding and torsional friction of the finger pads on the knob",
                      ("pad_left", "pad_right"), ("left", "right"), 0.5, spread=0.25,
                      notes="MuJoCo's torsional coefficient is a length; values follow thesis Tab. 5.1"),
]

TASK = Task(
    name="door",
    description="opening a door: the arm in contact, replayed",
    scene="realgap.sim:scenes/panda_door.xml",
    robot="panda",
    joints=panda.JOINTS,
    groups=(*panda.joint_groups(q_cmd_required=True),
            SignalGroup("gripper_cmd", ("gripper_cmd",), "m", kind="command",
                        description="commanded opening of each finger"),
            SignalGroup("door_angle", ("door_angle",), "rad", required=False, noise=0.005,
                        description="door hinge angle (camera tracking)"),
            SignalGroup("knob_offset", ("knob_offset",), "m", kind="sim",
                        description="knob position in the grip frame (grasp-loss penalty)")),
    effects=tuple(_EFFECTS),
    fit="tau",
    mode="replay",
    plain={
        "door_mass": {"mass": {"mean": 1.144, "std": 0.5}},
        "knob_mass": {"mass": {"mean": 0.199, "std": 0.1}},
        "hinge_damping": {"damping": {"mean": 2.0, "std": 1.0}},
        "joint_damping": {"damping": {"mean": [100.0] * 5 + [10.0, 0.4], "std": [2.0] * 5 + [1.0, 0.2]}},
    },
    variants={
        # every Tab. 5.1 parameter hidden, with 0, 1 or 2 door-closer springs (Fig. 5.2d)
        "door": _springs(0), "door_1spring": _springs(1), "door_2spring": _springs(2),
        # only the plain model's parameters hidden, every other effect off: the base to which
        # `measure --effect` adds hidden effects for the gap loop
        "plain": {k: dict(_NO_SPRING[k]) for k in PLAIN_EFFECTS},
    },
    command="realgap.sim.demo:stand_in_command",
    command_options=("start_pose", "demo_file"),
    cost_terms=("grip_penalty",),
    realities=REALITIES,
    segments="realgap.sim.segments:door_segments",  # slide, twist, pull faster, push, pause (experiment design)
    start_qpos=_start_qpos,
    summary=_summary,
)

