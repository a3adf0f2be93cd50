"""Writes the two bottleneck scenes (`python -m realgap.bottleneck.scene_build`) from the arm scene.

The shipped XML files under realgap/sim/scenes/ are this script's output, so the arm's kinematics
and inertia stay those of panda_arm.xml. What changes, and why:

* Cartesian impedance inside the model: six position actuators on the tool-centre site with a
  reference site (MuJoCo's `refsite` transmission) give tau = J^T (K (x_d - x) - D xdot) at every
  physics step, so an episode is an open-loop sequence of Cartesian targets that a batch of
  episodes runs through one `mujoco.rollout` call; contact stays compliant (a 2 mm error costs
  2 N at K = 1000 N/m) instead of the stiff joint-position servo of the droid scenes.
* Gravity compensation on the arm bodies (as the robot's own controller does) and a weak joint
  spring towards the home posture for the redundant (null-space) degree of freedom.
* A 6-axis force/torque sensor (`ft_force`, `ft_torque`) at the wrist flange, in the hand frame.
* The object sits on a mocap body, so moving it for a repetition is a control input, not a new model.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

SCENES = Path(__file__).resolve().parent.parent / "sim" / "scenes"
HOME = (0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785)  # hand straight down at ~(0.46, 0, 0.51)
K_POS, K_ROT = 1000.0, 40.0  # N/m and N·m/rad: a Panda's usual Cartesian impedance range
ZETA = 1.0  # critical damping of the translational impedance
PEG_RADIUS, HOLE_RADIUS = 0.0145, 0.0165  # Ø 29 mm peg, Ø 33 mm hole (thesis 4.3.1)
PEG_HALF = 0.05
TCP_PEG = 0.1584  # hand frame: peg tip
TCP_FORK = 0.1124  # hand frame: finger tips
PLATE_THICK, RING_N, RING_OUT = 0.03, 24, 0.07
KNOB_R, KNOB_HALF, KNOB_STANDOFF, DOOR_R = 0.012, 0.06, 0.055, 0.30
FORK_GAP = 0.030  # inner gap between the fixed-open fingers (knob 24 mm wide: 3 mm either side)


def _arm() -> mujoco.MjSpec:
    s = mujoco.MjSpec.from_file(str(SCENES / "panda_arm.xml"))
    for a in list(s.actuators):
        s.delete(a)
    for x in list(s.sensors):
        s.delete(x)
    s.option.timestep = 0.002
    s.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    s.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    s.option.disableflags = 0
    for b in s.bodies:
        if b.name.startswith("link") or b.name in ("hand", "payload"):
            b.gravcomp = 1.0
    for j, q in zip([s.joint(f"joint{i}") for i in range(1, 8)], HOME):
        j.damping = [2.0, 0, 0]  # polynomial coefficients: linear only
        j.armature = 0.05
    for f in ("left_finger", "right_finger"):
        s.delete(s.body(f))
    # translations are measured in the world-aligned `ref`, rotations from `ref_rot`, the tool's home
    # orientation (straight down): a rotation vector near zero, far from its wrap-around at pi
    s.worldbody.add_site(name="ref", pos=[0, 0, 0], size=[0.005, 0, 0])
    s.worldbody.add_site(name="ref_rot", pos=[0, 0, 0], quat=[0, 1, 0, 0], size=[0.005, 0, 0])
    return s


def _impedance(s: mujoco.MjSpec, tcp_z: float, tool_mass: float) -> None:
    hand = s.body("hand")
    hand.add_site(name="tcp", pos=[0, 0, tcp_z], size=[0.004, 0, 0], rgba=[1, 0, 0, 1])
    hand.add_site(name="ft", pos=[0, 0, 0], size=[0.004, 0, 0])
    # effective Cartesian mass at the tool (hand + tool + the last links' reflected inertia)
    m_eff = 2.0 + tool_mass
    kv = 2 * ZETA * np.sqrt(K_POS * m_eff)
    names = ("x", "y", "z", "rx", "ry", "rz")
    for i, n in enumerate(names):
        a = s.add_actuator(name=f"imp_{n}", trntype=mujoco.mjtTrn.mjTRN_SITE, target="tcp",
                           refsite="ref" if i < 3 else "ref_rot")
        gear = [0.0] * 6
        gear[i] = 1.0
        a.gear = gear
        k, d = (K_POS, kv) if i < 3 else (K_ROT, 2.0 * np.sqrt(K_ROT * 0.01))
        a.set_to_position(kp=k, kv=d)
        a.forcelimited = 1
        a.forcerange = [-60, 60] if i < 3 else [-8, 8]
    s.add_sensor(name="ft_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="ft")
    s.add_sensor(name="ft_torque", type=mujoco.mjtSensor.mjSENS_TORQUE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="ft")
    s.add_sensor(name="tcp_pos", type=mujoco.mjtSensor.mjSENS_FRAMEPOS, objtype=mujoco.mjtObj.mjOBJ_SITE,
                 objname="tcp", reftype=mujoco.mjtObj.mjOBJ_SITE, refname="ref")
    s.add_sensor(name="tcp_in_object", type=mujoco.mjtSensor.mjSENS_FRAMEPOS, objtype=mujoco.mjtObj.mjOBJ_SITE,
                 objname="tcp", reftype=mujoco.mjtObj.mjOBJ_SITE, refname="target")
    s.add_sensor(name="tcp_quat", type=mujoco.mjtSensor.mjSENS_FRAMEQUAT, objtype=mujoco.mjtObj.mjOBJ_SITE,
                 objname="tcp", reftype=mujoco.mjtObj.mjOBJ_SITE, refname="ref_rot")


def peg_scene() -> mujoco.MjSpec:
    s = _arm()
    hand = s.body("hand")
    peg = hand.add_body(name="peg", pos=[0, 0, TCP_PEG - PEG_HALF])
    peg.add_geom(name="peg", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[PEG_RADIUS, PEG_HALF, 0], mass=0.1,
                 contype=2, conaffinity=1, condim=3, friction=[0.5, 0.005, 0.0001], rgba=[0.3, 0.3, 0.8, 1])
    _impedance(s, TCP_PEG, 0.1)
    # the plate: hole centre at the surface is the body origin; a ring of boxes around the hole
    plate = s.worldbody.add_body(name="object", mocap=True, pos=[0.46, 0.0, 0.30])
    half_t = (RING_OUT - HOLE_RADIUS) / 2
    half_w = RING_OUT * np.tan(np.pi / RING_N) * 1.05
    for k in range(RING_N):
        a = 2 * np.pi * k / RING_N
        r = HOLE_RADIUS + half_t
        plate.add_geom(name=f"ring{k:02d}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[half_t, half_w, PLATE_THICK / 2],
                       pos=[r * np.cos(a), r * np.sin(a), -PLATE_THICK / 2],
                       quat=[np.cos(a / 2), 0, 0, np.sin(a / 2)], contype=1, conaffinity=2, condim=3,
                       friction=[0.5, 0.005, 0.0001], rgba=[0.6, 0.45, 0.3, 1])
    plate.add_site(name="target", pos=[0, 0, 0], size=[0.003, 0, 0], rgba=[0, 1, 0, 1])
    s.add_sensor(name="object_pos", type=mujoco.mjtSensor.mjSENS_FRAMEPOS, objtype=mujoco.mjtObj.mjOBJ_SITE,
                 objname="target", reftype=mujoco.mjtObj.mjOBJ_SITE, refname="ref")
    s.modelname = "bottleneck_peg"
    return s


def door_scene() -> mujoco.MjSpec:
    s = _arm()
    hand = s.body("hand")
    for side in (1, -1):  # two fixed-open fingers: the knob bar passes between them
        hand.add_geom(name=f"finger_{'l' if side > 0 else 'r'}", type=mujoco.mjtGeom.mjGEOM_BOX,
                      size=[0.01, 0.005, 0.027], pos=[0, side * (FORK_GAP / 2 + 0.005), TCP_FORK - 0.027],
                      mass=0.015, contype=2, conaffinity=1, condim=3, friction=[0.2, 0.005, 0.0001],
                      rgba=[0.2, 0.2, 0.2, 1])
    _impedance(s, TCP_FORK, 0.03)
    # object origin = the knob bar's centre; the door panel behind it (+y), hinge at -x
    frame = s.worldbody.add_body(name="object", mocap=True, pos=[0.46, 0.0, 0.30])
    door = frame.add_body(name="leaf", pos=[-DOOR_R, KNOB_STANDOFF, 0])
    door.add_joint(name="door_hinge", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, -1], range=[0.0, 1.75], frictionloss=8.0,
                   damping=[0.5, 0, 0])
    door.add_geom(name="door_panel", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.22, 0.01, 0.3],
                  pos=[0.22, 0.01, 0], mass=1.0, contype=1, conaffinity=2, rgba=[0.6, 0.45, 0.3, 1])
    # a square bar: a round one centres a fork that lands on it, which would make alignment moot
    door.add_geom(name="knob_bar", type=mujoco.mjtGeom.mjGEOM_BOX, size=[KNOB_HALF, KNOB_R, KNOB_R],
                  pos=[DOOR_R, -KNOB_STANDOFF, 0], mass=0.2,
                  contype=1, conaffinity=2, condim=3, friction=[0.2, 0.005, 0.0001], rgba=[0.75, 0.75, 0.78, 1])
    for side in (1, -1):
        door.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.008, KNOB_STANDOFF / 2, 0.008],
                      pos=[DOOR_R + side * KNOB_HALF, -KNOB_STANDOFF / 2, 0], mass=0.01, contype=1, conaffinity=2,
                      rgba=[0.75, 0.75, 0.78, 1])
    door.add_site(name="target", pos=[DOOR_R, -KNOB_STANDOFF, 0], size=[0.004, 0, 0], rgba=[0, 1, 0, 1])
    s.add_sensor(name="object_pos", type=mujoco.mjtSensor.mjSENS_FRAMEPOS, objtype=mujoco.mjtObj.mjOBJ_SITE,
                 objname="target", reftype=mujoco.mjtObj.mjOBJ_SITE, refname="ref")
    s.add_sensor(name="door_angle", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objtype=mujoco.mjtObj.mjOBJ_JOINT,
                 objname="door_hinge")
    s.modelname = "bottleneck_door"
    return s


HEADER = {
    "bottleneck_peg": "bottleneck peg-in-hole scene (task `peg`, thesis ch. 4): the Panda-class arm of panda_arm.xml "
           "under Cartesian impedance holding a Ø 29 mm peg; a plate with a Ø 33 mm hole built from a ring of "
           "boxes (MuJoCo has no CSG) on a mocap body.",
    "bottleneck_door": "bottleneck door scene (task `door_knob`, thesis ch. 4): the Panda-class arm under Cartesian "
            "impedance with two fixed-open fingers; a door hinged about a vertical axis with a horizontal "
            "knob bar on standoffs, its frame on a mocap body.",
}


def write() -> list[Path]:
    out = []
    for name, build in (("bottleneck_peg", peg_scene), ("bottleneck_door", door_scene)):
        spec = build()
        spec.compile()
        text = spec.to_xml()
        note = f"<!--\n  {HEADER[name]}\n  Generated by `python -m realgap.bottleneck.scene_build`; edit that, not this file.\n-->\n"
        path = SCENES / f"{name}.xml"
        path.write_text(note + text)
        out.append(path)
    return out


if __name__ == "__main__":
    for p in write():
        print(p)
