"""Task `arm`: free motion of the arm without contact, compared by inverse dynamics."""

from __future__ import annotations

from realgap.tasks import panda
from realgap.tasks.base import Task

TASK = Task(
    name="arm",
    description="free motion of the arm without contact",
    scene="realgap.sim:scenes/panda_arm.xml",
    robot="panda",
    joints=panda.JOINTS,
    groups=panda.joint_groups(q_cmd_required=False),
    # the arm scene ships without joint damping and armature
    effects=tuple(panda.arm_effects(damping=(0.0,) * 7, armature=(0.0,) * 7, forward_only=False,
                                    inertia=True)),
    fit="tau",
    mode="inverse_dynamics",
    plain={},  # the arm with its published inertial parameters and nothing else
    variants={"arm": {}},  # hidden effects come from `measure --effect`
    command="realgap.sim.excitation:stand_in_command",
    settle=True,
    unavailable=dict(panda.NOT_INVERSE),
)
