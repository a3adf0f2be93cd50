"""The catalogue of physical effects a model may lack (thesis Tab. 5.1 and the gap loop)."""

from __future__ import annotations

import mujoco
import numpy as np

from realgap.effects.base import Effect, Param

ARM_JOINTS = tuple(f"joint{i}" for i in range(1, 8))
LINKS = tuple(f"link{i}" for i in range(1, 8))
# Published link masses (Gaz et al. 2019), the nominal of `link_mass`.
LINK_MASSES = (4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522)
FINGERS = ("left", "right")
ARM = ("door", "arm")
# The arm scene ships without joint damping and armature (the door scene has the thesis's values).
_ARM_ZERO = (("arm", (0.0,) * 7),)
# Effects the inverse-dynamics mode of task `arm` cannot see, so they are door-only:
# - joint_stribeck: its smooth curve is the transient of MuJoCo's soft friction constraint (a time
#   constant), which exists only in forward simulation; inverse dynamics models Coulomb friction
#   explicitly (joint_friction), and the time constant would have no effect there.
# - sensor_delay: q, dq and tau shift together, and inverse dynamics of the shifted motion is the
#   shifted torque: without the command as a time reference a delay is unobservable.
# - backlash: it offsets only the reported q, which inverse dynamics takes as its input; seeing it
#   would need the inverse of the sensor transform.
_DOOR_ONLY_HERE = ("door",)


def _set_body_mass(model: mujoco.MjModel, body: str, mass: float) -> None:
    # Uniform density: inertia scales with mass, so the body keeps its shape.
    b = model.body(body).id
    old = model.body_mass[b]
    model.body_inertia[b] *= mass / old if old > 0 else 1.0
    model.body_mass[b] = mass


def _door_mass(model, v):
    _set_body_mass(model, "door", float(v["mass"][0]))


def _knob_mass(model, v):
    _set_body_mass(model, "knob", float(v["mass"][0]))


def _hinge_damping(model, v):
    model.dof_damping[model.joint("door_hinge").dofadr[0]] = v["damping"][0]


def _hinge_friction(model, v):
    model.dof_frictionloss[model.joint("door_hinge").dofadr[0]] = v["frictionloss"][0]


def _hinge_spring(model, v):
    j = model.joint("door_hinge")
    model.jnt_stiffness[j.id] = v["stiffness"][0]
    model.qpos_spring[j.qposadr[0]] = v["rest_angle"][0]


def _joint_damping(model, v):
    for name, value in zip(ARM_JOINTS, v["damping"]):
        model.dof_damping[model.joint(name).dofadr[0]] = value


def _per_joint(field: str, param: str):
    def apply(model, v):
        arr = getattr(model, field)
        for name, value in zip(ARM_JOINTS, v[param]):
            arr[model.joint(name).dofadr[0]] = value
    return apply


def _joint_stribeck(model, v):
    # MuJoCo's friction loss is a soft constraint: its solref time constant sets the velocity over
    # which friction rises to its Coulomb level, i.e. a smooth (sigmoid-like) friction curve.
    for name, f, tc in zip(ARM_JOINTS, v["frictionloss"], v["timeconst"]):
        d = model.joint(name).dofadr[0]
        model.dof_frictionloss[d] = f
        model.dof_solref[d] = (tc, 1.0)


def _link_mass(model, v):
    for name, m in zip(LINKS, v["mass"]):
        _set_body_mass(model, name, float(m))


def _payload(model, v):
    _set_body_mass(model, "payload", max(float(v["mass"][0]), 1e-6))


def _shift(x: np.ndarray, delay: float, dt: float) -> np.ndarray:
    """Signal (T, C) as seen `delay` seconds late; the first sample is held."""
    t = np.arange(x.shape[0]) * dt
    src = np.clip(t - delay, 0.0, None)
    return np.stack([np.interp(src, t, x[:, c]) for c in range(x.shape[1])], axis=1)


def _sensor_bias(sig, v, dt):
    return {**sig, "tau": sig["tau"] + v["bias"]}


def _sensor_gain(sig, v, dt):
    return {**sig, "tau": sig["tau"] * v["gain"]}


def _sensor_delay(sig, v, dt):
    d = float(v["delay"][0])
    return {g: (_shift(x, d, dt) if g in ("tau", "q", "dq") else x) for g, x in sig.items()}


def _backlash(sig, v, dt):
    # Motor-side encoders see the link position offset by half the play, on the side of motion.
    half = 0.5 * v["play"]
    return {**sig, "q": sig["q"] + half * np.tanh(sig["dq"] / 0.01)}


def _finger_friction(model, v):
    for k, side in enumerate(FINGERS):
        g = model.geom(f"pad_{side}").id
        model.geom_friction[g, 0] = v["sliding"][k]
        model.geom_friction[g, 1] = v["torsional"][k]


_DOOR = ("door",)

CATALOGUE: dict[str, Effect] = {
    e.name: e
    for e in [
        Effect("door_mass", "mass of the door panel; its inertia about the hinge scales with it",
               (Param("mass", "kg", (1.144,), 0.05, 20.0, spread=0.5),), _DOOR, apply=_door_mass),
        Effect("knob_mass", "mass of the knob at the end of the door's lever arm",
               (Param("mass", "kg", (0.199,), 0.01, 10.0, spread=0.1),), _DOOR, apply=_knob_mass),
        Effect("hinge_damping", "viscous torque -d*omega at the door hinge",
               (Param("damping", "N·m·s/rad", (2.0,), 0.0, 50.0, spread=1.0),), _DOOR, apply=_hinge_damping),
        Effect("hinge_friction", "Coulomb friction loss: a constant torque opposing hinge motion",
               (Param("frictionloss", "N·m", (0.05,), 0.0, 10.0, spread=0.025),), _DOOR, apply=_hinge_friction),
        Effect("hinge_spring", "door-closer spring: torque -k*(angle - rest_angle) at the hinge",
               (Param("stiffness", "N·m/rad", (0.01,), 0.0, 50.0, spread=0.5),
                Param("rest_angle", "rad", (0.0,), -0.5, 1.75, spread=0.0)), _DOOR, apply=_hinge_spring),
        Effect("joint_damping", "viscous torque -d*dq at each robot joint",
               (Param("damping", "N·m·s/rad", (100.0,) * 5 + (10.0, 0.4), 0.0, 500.0, 7, ARM_JOINTS, spread=2.0,
                      task_nominal=_ARM_ZERO),),
               ARM, apply=_joint_damping),
        Effect("joint_friction", "Coulomb friction: a constant torque opposing each joint's motion",
               (Param("frictionloss", "N·m", (0.0,) * 7, 0.0, 20.0, 7, ARM_JOINTS, spread=0.5),),
               ARM, apply=_per_joint("dof_frictionloss", "frictionloss")),
        Effect("joint_stribeck", "smooth friction rising over a velocity scale to its Coulomb level",
               (Param("frictionloss", "N·m", (0.0,) * 7, 0.0, 20.0, 7, ARM_JOINTS, spread=0.5),
                Param("timeconst", "s", (0.02,) * 7, 0.002, 1.0, 7, ARM_JOINTS, spread=0.01)),
               _DOOR_ONLY_HERE, apply=_joint_stribeck,
               notes="MuJoCo's soft friction constraint (solref time constant) as the smooth curve; "
                     "not for task arm (inverse dynamics has no constraint transient)"),
        Effect("joint_armature", "rotor inertia reflected through the gearbox at each joint",
               (Param("armature", "kg·m²", (0.1,) * 7, 0.0, 5.0, 7, ARM_JOINTS, spread=0.05, task_nominal=_ARM_ZERO),),
               ARM, apply=_per_joint("dof_armature", "armature")),
        Effect("link_mass", "mass of each arm link; its inertia scales with it",
               (Param("mass", "kg", LINK_MASSES, 0.05, 20.0, 7, LINKS, spread=0.2),), ARM, apply=_link_mass),
        Effect("payload", "extra point mass carried by the hand",
               (Param("mass", "kg", (0.0,), 0.0, 10.0, spread=0.2),), ARM, apply=_payload),
        Effect("sensor_bias", "constant offset of each joint torque sensor",
               (Param("bias", "N·m", (0.0,) * 7, -20.0, 20.0, 7, ARM_JOINTS, spread=0.2),), ARM, transform=_sensor_bias),
        Effect("sensor_gain", "scale error of each joint torque sensor",
               (Param("gain", "1", (1.0,) * 7, 0.5, 2.0, 7, ARM_JOINTS, spread=0.02),), ARM, transform=_sensor_gain),
        Effect("sensor_delay", "the robot reports q, dq and tau this many seconds late",
               (Param("delay", "s", (0.0,), 0.0, 0.1, spread=0.002),), _DOOR_ONLY_HERE, transform=_sensor_delay,
               notes="not for task arm: a delay of q, dq and tau together is invisible to inverse dynamics"),
        Effect("backlash", "gearbox play: motor-side encoders lead the link by half the play",
               (Param("play", "rad", (0.0,) * 7, 0.0, 0.05, 7, ARM_JOINTS, spread=0.002),), _DOOR_ONLY_HERE,
               transform=_backlash, notes="not for task arm: it changes only q, the input of inverse dynamics"),
        Effect("finger_friction", "sliding and torsional friction of the finger pads on the knob",
               (Param("sliding", "1", (0.5, 0.5), 0.0, 5.0, 2, FINGERS, smooth=False, spread=0.25),
                Param("torsional", "m", (0.5, 0.5), 0.0, 5.0, 2, FINGERS, smooth=False, spread=0.25)),
               _DOOR, apply=_finger_friction,
               notes="MuJoCo's torsional coefficient is a length; values follow thesis Tab. 5.1"),
    ]
}


def get_effect(name: str) -> Effect:
    try:
        return CATALOGUE[name]
    except KeyError:
        import difflib

        close = difflib.get_close_matches(name, CATALOGUE, n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise KeyError(f"unknown effect {name!r}{hint} (known: {', '.join(sorted(CATALOGUE))})") from None
