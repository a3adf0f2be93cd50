"""Task `grasp`: a two-finger tactile hand picks an object from a table (thesis §6.3.2, Fig. 6.5).

The thesis's Allegro hand on a Franka arm has no offline model here; the scene is a compact MJCF
with the same degrees of freedom that matter (`realgap.tactile.grasp_scene`): a 3-DoF Cartesian
base and thumb and index with 4 joints each, all position-controlled, each fingertip carrying the
12 × 6 taxel pad of task `taxel`. The state the expert sees is the groups `hand`, `fingers` and
`object` (quasi-static: no velocities); `taxel` holds both fingertips' touch signals, index
first. The shipped scene `tactile_hand.xml` holds the first training object and nominal taxels
(`python -m realgap.tactile.grasp_scene` regenerates it; a test keeps it equal).
"""

from __future__ import annotations

from realgap.tasks.base import SignalGroup, Task

FINGERS = ("index", "thumb")
JOINTS = tuple(f"{f}_j{i}" for f in FINGERS for i in range(4))  # abduction, then three flexions
N_TAXELS = 72  # per fingertip
TAXELS = tuple(f"{f}_taxel{i + 1}" for f in FINGERS for i in range(N_TAXELS))
HAND = ("hand_x", "hand_y", "hand_z")
OBJECT = ("object_x", "object_y", "object_z")
STATE_GROUPS = ("hand", "fingers", "object")

TASK = Task(
    name="grasp",
    description="a two-finger tactile hand on a Cartesian base lifts an object (training and unseen objects)",
    scene="realgap.sim:scenes/tactile_hand.xml",
    robot="tactile_hand",
    joints=JOINTS,
    groups=(
        SignalGroup("hand", HAND, "m", sensors=("hand_pos",), description="hand (palm) position, world frame"),
        SignalGroup("fingers", tuple(f"q_{j}" for j in JOINTS), "rad", description="finger joint positions"),
        SignalGroup("object", OBJECT, "m", sensors=("object_pos",),
                    description="object centre, world frame (privileged: the expert's; the student sees vision's)"),
        SignalGroup("taxel", TAXELS, "1", noise=2e-3,
                    description="both fingertips' taxel responses, index then thumb (simulation: touch force)"),
    ),
    effects=(),
    fit="taxel",
)
