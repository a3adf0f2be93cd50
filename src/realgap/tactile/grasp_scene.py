"""The grasping scene (thesis §6.3.2): a compact two-finger hand with the instrumented fingertips.

The thesis grasps with the thumb and index of an Allegro hand on a Franka arm; no offline model of
that hand is available here, so this is a compact stand-in with the same degrees of freedom that
matter: a 3-DoF Cartesian base (the arm's end-effector position) and two opposed fingers of 4
joints each (abduction, then three flexion joints), all position-controlled. Each distal link
carries the fingertip pad of `realgap.tactile.sensor` (12 × 6 taxels), attached through MjSpec
from the same generator as the calibration pad, so the grasp sees the identified taxel model.

Collision bits: the pads keep their own scheme (taxel 2/1, base 1/0); objects collide like the
calibration indenters (contype 1, conaffinity 2) so they press taxels but never the taxel bases,
plus bit 4 with the table and bit 8 with the finger links. Hand bodies are gravity compensated
(the thesis's arm holds its hand), the object is not.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from realgap.tactile import sensor as S
from realgap.tasks.grasp import FINGERS, JOINTS

BASE = ("hand_x", "hand_y", "hand_z")  # the base's slide joints and actuators
ACTUATORS = BASE + JOINTS  # the action's order: 3 base positions [m], 8 finger joints [rad]
LINKS = (0.04, 0.03, 0.02)  # m, proximal to distal (flexion links)
SPREAD = 0.035  # m from the palm's centre to each finger's root
BASE_RANGE = ((-0.08, 0.08), (-0.08, 0.08), (-0.05, 0.15))  # m: the base's reach about its start
TIP_DROP = 0.092  # m from the palm down to the fingertip crowns with straight fingers
TIMESTEP = 1e-3  # s: the taxel base contact needs tc >= 2 timesteps (tc ~ 2-3 ms identified)


@dataclass(frozen=True)
class Object:
    """A graspable object: MuJoCo geom type, size (MuJoCo's convention for the type) and mass."""

    name: str
    shape: str  # box | cylinder | sphere | capsule
    size: tuple[float, ...]
    mass: float

    def __post_init__(self):
        n = {"box": 3, "cylinder": 2, "sphere": 1, "capsule": 2}
        if self.shape not in n:
            raise ValueError(f"object {self.name}: shape {self.shape!r}; expected one of {', '.join(n)}")
        if len(self.size) != n[self.shape] or min(self.size) <= 0:
            raise ValueError(f"object {self.name}: {self.shape} needs {n[self.shape]} positive sizes, got {self.size}")

    @property
    def half_height(self) -> float:
        """Height of its centre above the table when it stands upright."""
        s = self.size
        return s[0] + s[1] if self.shape == "capsule" else s[-1]  # box: z half size; cylinder: half length


# Thesis Fig. 6.5: four training objects and six unseen test objects of other shapes, sizes, masses.
TRAIN = (
    Object("box_small", "box", (0.02, 0.02, 0.03), 0.08),
    Object("cylinder_mid", "cylinder", (0.022, 0.035), 0.12),
    Object("sphere_mid", "sphere", (0.025,), 0.10),
    Object("capsule_mid", "capsule", (0.018, 0.02), 0.09),
)
TEST = (
    Object("box_flat", "box", (0.025, 0.018, 0.02), 0.10),
    Object("box_tall", "box", (0.017, 0.017, 0.045), 0.14),
    Object("cylinder_thin", "cylinder", (0.016, 0.04), 0.07),
    Object("cylinder_wide", "cylinder", (0.028, 0.03), 0.18),
    Object("sphere_small", "sphere", (0.019,), 0.06),
    Object("capsule_long", "capsule", (0.015, 0.03), 0.11),
)
OBJECTS = {o.name: o for o in TRAIN + TEST}


def get_object(name: str) -> Object:
    try:
        return OBJECTS[name]
    except KeyError:
        raise KeyError(f"unknown object {name!r}; expected one of {', '.join(OBJECTS)}") from None


def _finger(name: str, sign: int) -> str:
    """MJCF of one finger hanging down from the palm at x = sign * SPREAD; flexion closes it
    towards the palm's centre (positive angles for both fingers)."""
    l1, l2, l3 = LINKS
    ax = f"0 {sign} 0"  # +y for the index (tip moves to -x), -y for the thumb
    link = 'class="link" fromto="0 0 0 0 0 {:.4g}"'
    return f"""
      <body name="{name}_root" pos="{sign * SPREAD} 0 -0.01">
        <joint name="{name}_j0" axis="1 0 0" range="-0.3 0.3"/>
        <joint name="{name}_j1" axis="{ax}" range="-0.4 1.2"/>
        <geom {link.format(-l1)}/>
        <body name="{name}_mid" pos="0 0 {-l1}">
          <joint name="{name}_j2" axis="{ax}" range="-0.2 1.3"/>
          <geom {link.format(-l2)}/>
          <body name="{name}_tip" pos="0 0 {-l2}">
            <joint name="{name}_j3" axis="{ax}" range="-0.2 1.3"/>
            <geom {link.format(-l3)}/>
            <site name="{name}_tip" pos="{-sign * 0.006} 0 {-l3 * 0.6}" size="0.002"/>
          </body>
        </body>
      </body>"""


def _hand_xml(obj: Object, height: float) -> str:
    pos_act = "".join(f'<position name="{j}" joint="{j}" kp="2000" kv="100" ctrlrange="{lo} {hi}"/>'
                      for j, (lo, hi) in zip(BASE, BASE_RANGE))
    fing_act = "".join(f'<position name="{j}" joint="{j}" kp="3" kv="0.1" inheritrange="1"/>' for j in JOINTS)
    geom = f'type="{obj.shape}" size="{" ".join(f"{s:.6g}" for s in obj.size)}" mass="{obj.mass:.6g}"'
    return f"""<mujoco model="tactile_hand">
  <compiler angle="radian"/>
  <option timestep="{TIMESTEP}" integrator="implicitfast" cone="elliptic"><flag filterparent="disable"/></option>
  <default>
    <default class="link"><geom type="capsule" size="0.006" contype="8" conaffinity="0" mass="0.02"/></default>
    <joint damping="0.05" armature="1e-3"/>
  </default>
  <worldbody>
    <geom name="table" type="box" size="0.3 0.3 0.01" pos="0 0 -0.01" contype="0" conaffinity="4"/>
    <body name="object" pos="0 0 {obj.half_height:.6g}">
      <freejoint name="object"/>
      <geom name="object" {geom} contype="5" conaffinity="10" condim="4" friction="0.8 0.01 0.001" solref="0.005 1"/>
      <site name="object" size="0.002"/>
    </body>
    <body name="hand" pos="0 0 {height:.6g}" gravcomp="1">
      <joint name="hand_x" type="slide" axis="1 0 0" damping="5"/>
      <joint name="hand_y" type="slide" axis="0 1 0" damping="5"/>
      <joint name="hand_z" type="slide" axis="0 0 1" damping="5"/>
      <geom name="palm" type="box" size="0.045 0.015 0.008" contype="0" conaffinity="0" mass="0.3"/>
      <site name="hand" size="0.002"/>
      {_finger("index", 1)}{_finger("thumb", -1)}
    </body>
  </worldbody>
  <actuator>{pos_act}{fing_act}</actuator>
  <sensor>
    <framepos name="hand_pos" objtype="site" objname="hand"/>
    <framepos name="object_pos" objtype="site" objname="object"/>
    <framepos name="index_tip" objtype="site" objname="index_tip"/>
    <framepos name="thumb_tip" objtype="site" objname="thumb_tip"/>
    {"".join(f'<jointpos name="q_{j}" joint="{j}"/>' for j in JOINTS)}
  </sensor>
</mujoco>"""


def _pad_spec(dyn: S.Dynamics, geo: S.Geometry, uv: np.ndarray | None = None) -> mujoco.MjSpec:
    """The calibration pad's MJCF without its indenters: the pad body carries bases and taxels
    (attach_body brings their touch sensors along, prefixed like the bodies); taxels at sheet
    coordinates `uv` (72, 2), the drawing's grid by default."""
    spec = mujoco.MjSpec.from_string(S.pad_xml(dyn, uv, geo=geo))
    for kind in S.INDENTERS:
        spec.delete(spec.body(f"indenter_{kind}"))
    spec.option.timestep, spec.option.gravity = TIMESTEP, [0.0, 0.0, -9.81]  # the hand's, so attach agrees
    return spec


def _pad_quat(sign: int) -> np.ndarray:
    """Pad frame in the distal link: pad x (rows) down the finger, pad z (normal) towards the
    other finger."""
    x, z = np.array([0.0, 0, -1]), np.array([-sign, 0.0, 0])
    mat = np.stack([x, np.cross(z, x), z], axis=1)
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, mat.ravel())
    return q


def hand_spec(obj: Object, dyn: S.Dynamics = S.NOMINAL, height: float | None = None,
              geo: S.Geometry = S.Geometry(), uv: np.ndarray | None = None) -> mujoco.MjSpec:
    """The hand's palm at `height` [m] above the table (default: the fingertips at the object's
    centre) with `obj` at the origin on the table; both fingertips carry a pad with per-taxel
    dynamics `dyn` and taxels at sheet coordinates `uv` (default: the drawing's grid; touch
    sensors `index_taxel1..72`, `thumb_taxel1..72`)."""
    height = obj.half_height + TIP_DROP if height is None else height
    spec = mujoco.MjSpec.from_string(_hand_xml(obj, height))
    for name, sign in zip(FINGERS, (1, -1)):
        tip = spec.body(f"{name}_tip")
        # the pad's crown sits on the distal link's inner side, 2/3 down the link
        frame = tip.add_frame(pos=[-sign * 0.0075, 0, -0.6 * LINKS[-1]], quat=_pad_quat(sign))
        frame.attach_body(_pad_spec(dyn, geo, uv).body("pad"), f"{name}_", "")
    for body in spec.bodies:
        if body.name != "object" and body.name != "world":
            body.gravcomp = 1.0
    return spec


def hand_model(obj: Object, dyn: S.Dynamics = S.NOMINAL, height: float | None = None,
               uv: np.ndarray | None = None) -> mujoco.MjModel:
    return hand_spec(obj, dyn, height, uv=uv).compile()


def planning_model(obj: Object, dyn: S.Dynamics = S.NOMINAL, timestep: float = 2 * TIMESTEP,
                   uv: np.ndarray | None = None) -> mujoco.MjModel:
    """The expert's cheaper planning model: the hand of `hand_spec` with rigid pads — every taxel
    welded at its rest position (its slide joint removed) and the taxel bases out of collision — so
    its 17 degrees of freedom (base, fingers, object) skip the 144 taxel slides and 288 taxel/base
    pairs that dominate the full scene's step, and the base contact's tc no longer bounds the
    timestep. The touch sensors stay (same names), so Eq. 6.2's taxel term reads fingertip–object
    contacts on the rigid taxels. Joints, actuators and the other sensors keep their names (the
    expert maps the full scene's state onto it by joint name)."""
    spec = hand_spec(obj, dyn, uv=uv)
    for j in [j for j in spec.joints if "_slide" in j.name]:
        spec.delete(j)
    for g in spec.geoms:
        if "_base" in g.name:
            g.contype = g.conaffinity = 0
    spec.option.timestep = timestep
    return spec.compile()


def shipped_xml() -> str:
    """The task `grasp`'s scene file: the hand with the first training object, nominal taxels."""
    return hand_spec(TRAIN[0]).to_xml()


if __name__ == "__main__":  # regenerate the shipped scene: python -m realgap.tactile.grasp_scene
    from importlib import resources

    path = resources.files("realgap.sim").joinpath("scenes/tactile_hand.xml")
    with open(path, "w") as f:
        f.write(shipped_xml())
    print(f"wrote {path}")
