"""The Franka Emika Panda-class arm both shipped scenes share: joints, links and their effects."""

from __future__ import annotations

from realgap.effects import library as lib
from realgap.tasks.base import SignalGroup

JOINTS = tuple(f"joint{i}" for i in range(1, 8))
LINKS = tuple(f"link{i}" for i in range(1, 8))
# Published link masses (Gaz et al. 2019), the nominal of `link_mass`.
LINK_MASSES = (4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522)


def channels(prefix: str) -> tuple[str, ...]:
    return tuple(f"{prefix}{i}" for i in range(1, len(JOINTS) + 1))


def joint_groups(q_cmd_required: bool) -> tuple[SignalGroup, ...]:
    """q, dq, tau as the robot's encoders and joint torque sensors report them, and the joint targets."""
    return (
        SignalGroup("q", channels("q"), "rad", noise=1e-4, description="joint positions (encoders)"),
        SignalGroup("dq", channels("dq"), "rad/s", noise=2e-3, description="joint velocities"),
        SignalGroup("tau", channels("tau"), "N·m", noise=0.05, description="joint torque sensors, gravity included"),
        SignalGroup("q_cmd", channels("q_cmd"), "rad", kind="command", required=q_cmd_required,
                    description="joint position targets of the controller"),
    )


def arm_effects(damping: tuple[float, ...], armature: tuple[float, ...], forward_only: bool) -> list:
    """The arm's catalogue; `forward_only` adds the effects only a forward simulation shows."""
    out = [
        lib.dof_field("joint_damping", "viscous torque -d*dq at each robot joint", "dof_damping", "damping",
                      "N·m·s/rad", JOINTS, damping, 0.0, 500.0, spread=2.0),
        lib.dof_field("joint_friction", "Coulomb friction: a constant torque opposing each joint's motion",
                      "dof_frictionloss", "frictionloss", "N·m", JOINTS, (0.0,) * 7, 0.0, 20.0, spread=0.5),
    ]
    if forward_only:
        out.append(lib.stribeck("joint_stribeck", JOINTS, notes=NOT_INVERSE["joint_stribeck"]))
    out += [
        lib.dof_field("joint_armature", "rotor inertia reflected through the gearbox at each joint", "dof_armature",
                      "armature", "kg·m²", JOINTS, armature, 0.0, 5.0, spread=0.05),
        lib.body_mass("link_mass", "mass of each arm link; its inertia scales with it", LINKS, LINK_MASSES,
                      0.05, 20.0, spread=0.2, labels=LINKS),
        lib.body_mass("payload", "extra point mass carried by the hand", ("payload",), (0.0,), 0.0, 10.0,
                      spread=0.2, floor=1e-6),
        lib.sensor_offset("sensor_bias", "constant offset of each joint torque sensor", "tau", "N·m", JOINTS,
                          20.0, spread=0.2),
        lib.sensor_scale("sensor_gain", "scale error of each joint torque sensor", "tau", JOINTS, spread=0.02),
    ]
    if forward_only:
        out += [
            lib.sensor_delay("sensor_delay", "the robot reports q, dq and tau this many seconds late",
                             ("tau", "q", "dq"), 0.1, spread=0.002, notes=NOT_INVERSE["sensor_delay"]),
            lib.encoder_backlash("backlash", "gearbox play: motor-side encoders lead the link by half the play",
                                 "q", "dq", JOINTS, spread=0.002, notes=NOT_INVERSE["backlash"]),
        ]
    return out


# Effects inverse dynamics cannot see (comparison mode of free-motion logs):
NOT_INVERSE = {
    # its smooth curve is the transient of MuJoCo's soft friction constraint (a time constant),
    # which exists only in forward simulation; inverse dynamics models Coulomb friction explicitly
    "joint_stribeck": "inverse dynamics has no constraint transient (use joint_friction)",
    # q, dq and tau shift together: without the command as a time reference a delay is unobservable
    "sensor_delay": "a delay of q, dq and tau together is invisible to inverse dynamics",
    # it offsets only the reported q, which inverse dynamics takes as its input
    "backlash": "it changes only q, the input of inverse dynamics",
}
