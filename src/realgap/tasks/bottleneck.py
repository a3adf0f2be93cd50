"""Tasks `peg` and `door_knob`: locating a bottleneck by contact (thesis ch. 4).

A measurements file of either task holds one row per exploration step (`trial` = one exploration
episode): the tool-centre pose relative to the episode's start (position [m], rotation vector
[rad]), the wrist force/torque sensor tared in free space at the start, in the hand frame, and the
label, the bottleneck relative to the start [m] (known while collecting training data; a file from
a test run may leave it out). A demonstration is the same columns along the demonstrated motion,
relative to the bottleneck.

There is no comparison mode: the method learns an estimator from these files, it does not fit a
model to them; `fit` names the wrench only because a Task must have a fit group.
"""

from __future__ import annotations

from realgap.tasks import panda
from realgap.tasks.base import SignalGroup, Task

POSE = SignalGroup("pose", ("ee_x", "ee_y", "ee_z"), "m", noise=1e-4,
                   description="tool-centre position relative to the episode's start")
POSE_ROT = SignalGroup("pose_rot", ("ee_rx", "ee_ry", "ee_rz"), "rad", noise=1e-3,
                       description="tool rotation vector relative to the episode's start")
WRENCH = SignalGroup("wrench", ("ft_fx", "ft_fy", "ft_fz"), "N", noise=0.1,
                     description="wrist force (hand frame), tared in free space")
WRENCH_TORQUE = SignalGroup("wrench_torque", ("ft_mx", "ft_my", "ft_mz"), "N·m", noise=0.005,
                            description="wrist torque (hand frame), tared in free space")
LABEL = SignalGroup("bottleneck", ("b_x", "b_y", "b_z"), "m", required=False,
                    description="the bottleneck relative to the episode's start (training label)")
GROUPS = (POSE, POSE_ROT, WRENCH, WRENCH_TORQUE, LABEL)


def _task(name: str, description: str, scene: str) -> Task:
    return Task(name=name, description=description, scene=f"realgap.sim:scenes/{scene}", robot="panda",
                joints=panda.JOINTS, groups=GROUPS, effects=(), fit="wrench")


PEG = _task("peg", "peg-in-hole: Ø 29 mm peg, Ø 33 mm hole, located by wrist force/torque",
            "bottleneck_peg.xml")
DOOR_KNOB = _task("door_knob", "door opening from a knob bar located by wrist force/torque",
                  "bottleneck_door.xml")
TASKS = (PEG, DOOR_KNOB)
