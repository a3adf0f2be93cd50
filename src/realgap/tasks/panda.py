"""The Franka Emika Panda-class arm both shipped scenes share: joints, links and their effects."""

from __future__ import annotations

from realgap.effects import library as lib
from realgap.tasks.base import SignalGroup

JOINTS = tuple(f"joint{i}" for i in range(1, 8))
LINKS = tuple(f"link{i}" for i in range(1, 8))
# Published link masses (Gaz et al. 2019), the nominal of `link_mass`.
LINK_MASSES = (4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522)
# Their COMs [m] and inertia tensors about the COM (xx yy zz xy xz yz) [kg·m²], body frames, as
# in the scenes: the nominal of `link_inertia`.
LINK_INERTIALS = (
    ((0.003875, 0.002081, -0.04762), (0.70337, 0.70661, 0.009117, -0.000139, 0.006772, 0.019169)),
    ((-0.003141, -0.02872, 0.003495), (0.007962, 0.02811, 0.025995, -0.003925, 0.010254, 0.000704)),
    ((0.027518, 0.039252, -0.066502), (0.037242, 0.036155, 0.01083, -0.004761, -0.011396, -0.012805)),
    ((-0.05317, 0.104419, 0.027454), (0.025853, 0.019552, 0.028323, 0.007796, -0.001332, 0.008641)),
    ((-0.011953, 0.041065, -0.038437), (0.035549, 0.029474, 0.008627, -0.002117, -0.004037, 0.000229)),
    ((0.060149, -0.014117, -0.010517), (0.001964, 0.004354, 0.005433, 0.000109, -0.001158, 0.000341)),
    ((0.010517, -0.004252, 0.061597), (0.012516, 0.010027, 0.004815, -0.000428, -0.001196, -0.000741)),
)
# Prior std of `link_inertia`'s log-Cholesky coordinates: about 20 % in mass (alpha), 2 cm in COM,
# 20 % in each principal radius of gyration (d), 1 cm in the off-diagonal shape terms (s): the size
# of a CAD model's error as set before any log was simulated (not tuned on one).
INERTIA_SPREAD = {"alpha": 0.1, "com_x": 0.02, "com_y": 0.02, "com_z": 0.02, "d1": 0.2, "d2": 0.2, "d3": 0.2,
                  "s12": 0.01, "s13": 0.01, "s23": 0.01}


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


def arm_effects(damping: tuple[float, ...], armature: tuple[float, ...], forward_only: bool,
                inertia: bool = False) -> list:
    """The arm's catalogue; `forward_only` adds the effects only a forward simulation shows, `inertia`
    every link's full inertial parameters (`link_inertia`)."""
    out = [
        lib.dof_field("joint_damping", "viscous torque -d*dq at each robot joint", "dof_damping", "damping",
                      "N·m·s/rad", JOINTS, damping, 0.0, 500.0, spread=2.0),
        lib.dof_field("joint_friction", "Coulomb friction: a constant torque opposing each joint's motion",
                      "dof_frictionloss", "frictionloss", "N·m", JOINTS, (0.0,) * 7, 0.0, 20.0, spread=0.5),
    ]
    if forward_only:
        # at the scene's friction time constant (MuJoCo's default solreffriction) it is joint_friction
        out.append(lib.stribeck("joint_stribeck", JOINTS, notes=NOT_INVERSE["joint_stribeck"],
                                contains=("joint_friction",)))
    out += [
        lib.dof_field("joint_armature", "rotor inertia reflected through the gearbox at each joint", "dof_armature",
                      "armature", "kg·m²", JOINTS, armature, 0.0, 5.0, spread=0.05),
        lib.body_mass("link_mass", "mass of each arm link; its inertia scales with it", LINKS, LINK_MASSES,
                      0.05, 20.0, spread=0.2, labels=LINKS),
        lib.body_mass("payload", "extra point mass carried by the hand", ("payload",), (0.0,), 0.0, 10.0,
                      spread=0.2, floor=1e-6),
    ]
    if inertia:
        from realgap.effects.inertia import pi_from_inertial

        out.append(lib.link_inertia(
            "link_inertia", "mass, centre of mass and inertia tensor of each arm link (log-Cholesky: always a valid body)",
            LINKS, [pi_from_inertial(m, c, i) for m, (c, i) in zip(LINK_MASSES, LINK_INERTIALS)], INERTIA_SPREAD,
            notes="inverse dynamics identifies it linearly; only base-parameter combinations are identifiable",
            # the links' masses scaled with their inertias, and a point mass on the hand rigidly fixed to link7
            contains=("link_mass", "payload")))
    out += [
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
