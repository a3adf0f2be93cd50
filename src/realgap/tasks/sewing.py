"""Task `sewing`: tracked demonstrations of a single-handed stitch (thesis ch. 3).

A demonstration is the 6-DoF pose of the hand-held suturing device and of the mandrel, both in
the camera frame, at the tracker's rate: translation x, y, z [m] and rotation as an
Euler–Rodrigues (rotation) vector rx, ry, rz [rad]. Convention of the mandrel pose: it is the pose
of the stitch slot's frame on the mandrel (origin at the slot, z radially outwards, x along the
mandrel axis), so the device pose in the mandrel frame is the device relative to the slot.

There is no comparison mode: the pipeline learns a trajectory from these poses, it does not fit a
model to them, so the gap loop (compare / diagnose / identify) does not apply. `fit` names the
device position only because a Task must have a fit group.
"""

from __future__ import annotations

from realgap.tasks import panda
from realgap.tasks.base import SignalGroup, Task


def _pose(prefix: str, what: str) -> tuple[SignalGroup, SignalGroup]:
    return (SignalGroup(f"{prefix}_pos", tuple(f"{prefix}_{a}" for a in "xyz"), "m", noise=3e-4,
                        description=f"{what} position in the camera frame"),
            SignalGroup(f"{prefix}_rot", tuple(f"{prefix}_r{a}" for a in "xyz"), "rad", noise=5e-3,
                        description=f"{what} rotation vector (Euler–Rodrigues) in the camera frame"))


DEVICE_POS, DEVICE_ROT = (g.channels for g in _pose("device", ""))
MANDREL_POS, MANDREL_ROT = (g.channels for g in _pose("mandrel", ""))

TASK = Task(
    name="sewing",
    description="tracked demonstrations of a single-handed stitch on a mandrel",
    scene="realgap.sim:scenes/panda_arm.xml",  # the arm that executes the stitch; mandrel added by realgap.sewing
    robot="panda",
    joints=panda.JOINTS,
    groups=(*_pose("device", "suturing device"), *_pose("mandrel", "mandrel (stitch slot frame)")),
    effects=(),
    fit="device_pos",
)
