"""The catalogue of physical effects a model may lack (thesis Tab. 5.1 and the gap loop)."""

from __future__ import annotations

import mujoco
import numpy as np

from realgap.effects.base import Effect, Param

ARM_JOINTS = tuple(f"joint{i}" for i in range(1, 8))
FINGERS = ("left", "right")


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
               (Param("mass", "kg", (1.144,), 0.05, 20.0),), _DOOR, apply=_door_mass),
        Effect("knob_mass", "mass of the knob at the end of the door's lever arm",
               (Param("mass", "kg", (0.199,), 0.01, 10.0),), _DOOR, apply=_knob_mass),
        Effect("hinge_damping", "viscous torque -d*omega at the door hinge",
               (Param("damping", "N·m·s/rad", (2.0,), 0.0, 50.0),), _DOOR, apply=_hinge_damping),
        Effect("hinge_friction", "Coulomb friction loss: a constant torque opposing hinge motion",
               (Param("frictionloss", "N·m", (0.05,), 0.0, 10.0),), _DOOR, apply=_hinge_friction),
        Effect("hinge_spring", "door-closer spring: torque -k*(angle - rest_angle) at the hinge",
               (Param("stiffness", "N·m/rad", (0.01,), 0.0, 50.0),
                Param("rest_angle", "rad", (0.0,), -0.5, 1.75)), _DOOR, apply=_hinge_spring),
        Effect("joint_damping", "viscous torque -d*dq at each robot joint",
               (Param("damping", "N·m·s/rad", (100.0,) * 5 + (10.0, 0.4), 0.0, 500.0, 7, ARM_JOINTS),),
               ("door", "arm"), apply=_joint_damping),
        Effect("finger_friction", "sliding and torsional friction of the finger pads on the knob",
               (Param("sliding", "1", (0.5, 0.5), 0.0, 5.0, 2, FINGERS, smooth=False),
                Param("torsional", "m", (0.5, 0.5), 0.0, 5.0, 2, FINGERS, smooth=False)),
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
