"""The arm that executes the stitch: scene, inverse kinematics, collision checks (MuJoCo).

The thesis used the left arm of an ABB YuMi in Gazebo; there is no YuMi model here, so the
project's 7-DoF Panda-class arm (the `sewing` task's scene) holds the suturing device above a
mandrel on a table. The scene is the arm's MJCF plus, added through MjSpec: the device (a handle
that collides and a needle that does not: it is meant to pass the fabric), the mandrel (a
cylinder whose top carries the stitch slot) and the table. Arm links, hand and handle collide
with mandrel and table, never with each other (adjacent capsules overlap by construction).

IK is damped least squares on MuJoCo's site Jacobian (position and orientation), with a
null-space pull towards a rest posture so that the redundant seventh joint does not drift
(the joint path then depends on the poses, hardly on where the solver started).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from realgap.tasks.sewing import TASK

# Where the slot frame sits in the world (robot base frame): position, rotation vector.
SLOT_POS = np.array([0.45, 0.0, 0.22])
SLOT_ROT = np.array([0.0, 0.0, np.pi / 2])  # mandrel axis (slot x) along the world y axis
MANDREL_RADIUS = 0.03
REST_Q = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785])
ROBOT, ENV = 1, 2  # collision bits: robot geoms collide with the environment only


def _scene_spec() -> mujoco.MjSpec:
    pkg, _, rel = TASK.scene.partition(":")
    with resources.as_file(resources.files(pkg).joinpath(rel)) as path:
        spec = mujoco.MjSpec.from_file(str(path))
    for g in spec.geoms:
        if g.name != "floor":
            g.contype, g.conaffinity = ROBOT, ENV
    hand = spec.body("hand")
    # device frame: z away from the mandrel, the needle along -z; the hand's z points at the tip
    hand.add_geom(name="device_handle", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.012, 0, 0],
                  fromto=[0, 0, 0.06, 0, 0, 0.125], contype=ROBOT, conaffinity=ENV, rgba=[0.2, 0.4, 0.8, 1])
    hand.add_geom(name="device_needle", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.002, 0, 0],
                  fromto=[0, 0, 0.125, 0, 0, 0.16], contype=0, conaffinity=0, rgba=[0.7, 0.7, 0.7, 1])
    hand.add_site(name="device_tip", pos=[0, 0, 0.16], quat=[0, 1, 0, 0])
    world = spec.worldbody
    axis = Rotation.from_rotvec(SLOT_ROT).apply([1.0, 0.0, 0.0])
    centre = SLOT_POS - np.array([0, 0, MANDREL_RADIUS])
    world.add_geom(name="mandrel", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[MANDREL_RADIUS, 0, 0],
                   fromto=[*(centre - 0.08 * axis), *(centre + 0.08 * axis)], contype=ENV, conaffinity=ROBOT,
                   rgba=[0.6, 0.6, 0.5, 1])
    world.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.2, 0.3, 0.02],
                   pos=[SLOT_POS[0], 0, centre[2] - MANDREL_RADIUS - 0.03], contype=ENV, conaffinity=ROBOT,
                   rgba=[0.5, 0.35, 0.2, 1])
    return spec


@lru_cache(maxsize=1)
def _model() -> mujoco.MjModel:
    return _scene_spec().compile()


@dataclass
class Arm:
    """The sewing scene with IK and collision checks; poses are given in the slot (mandrel) frame."""

    model: mujoco.MjModel
    damping: float = 1e-3
    nullspace_gain: float = 0.1
    tol: float = 1e-5

    @classmethod
    def load(cls, **kw) -> "Arm":
        return cls(copy_model(), **kw)

    def __post_init__(self):
        m = self.model
        self.data = mujoco.MjData(m)
        self.qadr = np.array([m.joint(j).qposadr[0] for j in TASK.joints])
        self.dadr = np.array([m.joint(j).dofadr[0] for j in TASK.joints])
        self.lo, self.hi = m.jnt_range[[m.joint(j).id for j in TASK.joints]].T
        self.site = m.site("device_tip").id
        geoms = range(m.ngeom)
        self._env = {g for g in geoms if m.geom_contype[g] == ENV}
        self._slot = (Rotation.from_rotvec(SLOT_ROT), SLOT_POS)

    def world(self, pos, rotvec) -> tuple[np.ndarray, np.ndarray]:
        """Slot-frame pose(s) -> world position(s) and rotation matrix(es)."""
        r, p = self._slot
        return p + r.apply(pos), (r * Rotation.from_rotvec(rotvec)).as_matrix()

    def _set(self, q):
        self.data.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)

    def solve(self, q0, pos_w, rot_w, iters: int = 100, tol: float | None = None) -> tuple[np.ndarray, float]:
        """DLS from q0 to the world pose (pos_w, 3x3 rot_w); returns q and the final error norm."""
        tol = self.tol if tol is None else tol
        q = np.array(q0, dtype=float)
        jp, jr = np.zeros((3, self.model.nv)), np.zeros((3, self.model.nv))
        err = np.inf
        for _ in range(iters):
            self._set(q)
            x = self.data.site_xpos[self.site]
            r = self.data.site_xmat[self.site].reshape(3, 3)
            e = np.concatenate([pos_w - x, Rotation.from_matrix(rot_w @ r.T).as_rotvec()])
            err = float(np.linalg.norm(e))
            if err < tol:
                break
            mujoco.mj_jacSite(self.model, self.data, jp, jr, self.site)
            j = np.vstack([jp, jr])[:, self.dadr]
            jjt = j @ j.T + self.damping ** 2 * np.eye(6)
            pinv = j.T @ np.linalg.solve(jjt, np.eye(6))
            dq = pinv @ e + (np.eye(7) - pinv @ j) @ (self.nullspace_gain * (REST_Q - q))
            q = np.clip(q + dq, self.lo, self.hi)
        return q, err

    def solve_near(self, q_seed, pos_w: np.ndarray, rot_w, tol: float = 1e-4, iters: int = 10):
        """IK of many positions (k, 3) near q_seed's pose, with q_seed's target orientation rot_w:
        one linear DLS step for all (the Jacobian at q_seed), then full solves only where the
        residual exceeds tol. Returns q (k, 7), residual (k,), collision flag (k,)."""
        self._set(q_seed)
        jp, jr = np.zeros((3, self.model.nv)), np.zeros((3, self.model.nv))
        mujoco.mj_jacSite(self.model, self.data, jp, jr, self.site)
        j = np.vstack([jp, jr])[:, self.dadr]
        pinv = j.T @ np.linalg.inv(j @ j.T + self.damping ** 2 * np.eye(6))
        x0 = self.data.site_xpos[self.site].copy()
        e = np.hstack([pos_w - x0, np.zeros((len(pos_w), 3))])
        q = np.clip(q_seed + e @ pinv.T, self.lo, self.hi)
        err, hit = np.zeros(len(q)), np.zeros(len(q), dtype=bool)
        for k in range(len(q)):
            self._set(q[k])
            r = self.data.site_xmat[self.site].reshape(3, 3)
            err[k] = np.sqrt(np.sum((pos_w[k] - self.data.site_xpos[self.site]) ** 2)
                             + np.sum(Rotation.from_matrix(rot_w @ r.T).as_rotvec() ** 2))
            if err[k] > tol:
                q[k], err[k] = self.solve(q[k], pos_w[k], rot_w, iters, tol)
            hit[k] = self.collides(q[k])
        return q, err, hit

    def ik_path(self, pos, rotvec, q0=None, iters: int = 100) -> tuple[np.ndarray, np.ndarray]:
        """Joint path of a slot-frame pose sequence, each solve warm-started at the previous
        solution; returns q (n, 7) and the pose error per sample."""
        pw, rw = self.world(pos, rotvec)
        q, out, errs = (REST_Q if q0 is None else q0), [], []
        for k in range(len(pw)):
            q, e = self.solve(q, pw[k], rw[k], iters)
            out.append(q)
            errs.append(e)
        return np.array(out), np.array(errs)

    def collides(self, q) -> bool:
        """Whether the arm or the device's handle touches the mandrel or the table at q."""
        self.data.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, self.data)  # geometry only: no dynamics needed for contacts
        mujoco.mj_collision(self.model, self.data)
        for c in self.data.contact[: self.data.ncon]:
            if c.dist < 0 and (c.geom1 in self._env) != (c.geom2 in self._env):
                return True
        return False

    def tip(self, q) -> np.ndarray:
        """Device tip position in the slot frame at q."""
        self._set(q)
        r, p = self._slot
        return r.inv().apply(self.data.site_xpos[self.site] - p)


def copy_model() -> mujoco.MjModel:
    import copy

    return copy.copy(_model())


def joint_length(q: np.ndarray) -> float:
    """Σ_t Σ_j |q_{t+1,j} − q_{t,j}| [rad]: the L1 joint-space length (the ΔΦ of Eq. 3.1, summed)."""
    return float(np.abs(np.diff(q, axis=0)).sum())
