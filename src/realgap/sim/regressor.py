"""The inverse-dynamics regressor: joint torques are linear in every body's standard inertial
parameters pi = (m, m c, I_O) (`realgap.effects.inertia`), tau = sum_b Y_b(q, dq, ddq) pi_b.

Per body, Newton-Euler in its own frame, about its origin O: with angular velocity w, angular
acceleration a and the origin's acceleration minus gravity g (all in body coordinates),

    f = m g + a x h + w x (w x h),        n = I_O a + w x (I_O w) + h x g       (h = m c)

both linear in pi. A hinge's torque is the sum over the bodies of its subtree of its axis z
(through its anchor p) dotted into each body's wrench moved to p: z . (n + (O - p) x f).

The kinematics (body frames, the com-based velocities `cvel` and accelerations `cacc`) come from
MuJoCo at each sample (`mj_kinematics`, `mj_comPos`, `mj_comVel`, `mj_rnePostConstraint`): one
short pass of cheap calls; everything after it is vectorised over samples. Armature, damping and
friction are not inertial parameters: they are added by the caller.
"""

from __future__ import annotations

import mujoco
import numpy as np


def _cross(a: np.ndarray) -> np.ndarray:
    """(..., 3) -> (..., 3, 3) matrix of a x ."""
    z = np.zeros_like(a[..., 0])
    x, y, w = a[..., 0], a[..., 1], a[..., 2]
    return np.stack([np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2)


def _K(w: np.ndarray) -> np.ndarray:
    """(..., 3) -> (..., 3, 6): I w = K(w) (Ixx, Ixy, Ixz, Iyy, Iyz, Izz)."""
    z = np.zeros_like(w[..., 0])
    a, b, c = w[..., 0], w[..., 1], w[..., 2]
    return np.stack([np.stack([a, b, c, z, z, z], -1), np.stack([z, a, z, b, c, z], -1),
                     np.stack([z, z, a, z, b, c], -1)], -2)


def kinematics(model: mujoco.MjModel, qpos_adr, dof_adr, q, dq, ddq, joints) -> dict[str, np.ndarray]:
    """Per sample: body rotations and origins, body angular velocity / acceleration and origin
    acceleration minus gravity (world frame), joint axes and anchors. Bodies 1..nbody-1."""
    d = mujoco.MjData(model)
    T, nb = len(q), model.nbody
    jid = [model.joint(j).id for j in joints]
    root = model.body_rootid
    pos, com = np.empty((T, nb, 3)), np.empty((T, nb, 3))
    R, cvel, cacc = np.empty((T, nb, 9)), np.empty((T, nb, 6)), np.empty((T, nb, 6))
    axis, anchor = np.empty((T, len(jid), 3)), np.empty((T, len(jid), 3))
    for k in range(T):  # only MuJoCo calls and copies here; the algebra is vectorised below
        d.qpos[qpos_adr], d.qvel[dof_adr], d.qacc[dof_adr] = q[k], dq[k], ddq[k]
        mujoco.mj_kinematics(model, d)
        mujoco.mj_comPos(model, d)
        mujoco.mj_comVel(model, d)
        mujoco.mj_rnePostConstraint(model, d)  # cacc: com-based acceleration, gravity included as -g
        pos[k], R[k], com[k], cvel[k], cacc[k] = d.xpos, d.xmat, d.subtree_com[root], d.cvel, d.cacc
        axis[k], anchor[k] = d.xaxis[jid], d.xanchor[jid]
    r = pos - com  # origin relative to the point cvel and cacc refer to
    w, a = cvel[..., :3], cacc[..., :3]
    v = cvel[..., 3:] + np.cross(w, r)
    acc = cacc[..., 3:] + np.cross(a, r) + np.cross(w, v)
    return {"pos": pos[:, 1:], "R": R[:, 1:].reshape(T, nb - 1, 3, 3), "w": w[:, 1:], "a": a[:, 1:],
            "acc": acc[:, 1:], "axis": axis, "anchor": anchor}


def body_wrench_regressor(kin: dict[str, np.ndarray]) -> np.ndarray:
    """(T, B, 6, 10): [f; n] in body coordinates = A pi, per sample and body."""
    Rt = np.swapaxes(kin["R"], -1, -2)
    w, a, g = (np.matmul(Rt, kin[k][..., None])[..., 0] for k in ("w", "a", "acc"))
    T, B = w.shape[:2]
    A = np.zeros((T, B, 6, 10))
    A[..., :3, 0] = g
    # a x h + w x (w x h) = ([a]x + w w^T - |w|^2 1) h
    A[..., :3, 1:4] = _cross(a) + w[..., :, None] * w[..., None, :] - (w * w).sum(-1)[..., None, None] * np.eye(3)
    A[..., 3:, 1:4] = -_cross(g)
    A[..., 3:, 4:] = _K(a) + _cross(w) @ _K(w)
    return A


def regressor(model: mujoco.MjModel, qpos_adr, dof_adr, q, dq, ddq, joints) -> np.ndarray:
    """(T, J, B, 10) with tau_j(t) = sum_b Y[t, j, b] . pi_b + (armature, damping, friction terms);
    bodies b = 1..nbody-1 in model order. Hinge joints only."""
    if np.any(model.jnt_type[[model.joint(j).id for j in joints]] != mujoco.mjtJoint.mjJNT_HINGE):
        raise ValueError("inverse-dynamics regressor: every joint must be a hinge")
    kin = kinematics(model, qpos_adr, dof_adr, q, dq, ddq, joints)
    mask = subtree_mask(model, joints)[None, :, :, None]
    T, B = kin["pos"].shape[:2]
    Y = np.empty((T, len(joints), B, 10))
    for s in range(0, T, CHUNK):  # in chunks: the intermediates are 10x the size of Y's rows
        k = {name: v[s:s + CHUNK] for name, v in kin.items()}
        A = body_wrench_regressor(k)
        r = k["pos"][:, None] - k["anchor"][:, :, None]  # (t, J, B, 3): O - p
        z = np.broadcast_to(k["axis"][:, :, None, :], r.shape)
        Rt = np.swapaxes(k["R"], -1, -2)[:, None]  # (t, 1, B, 3, 3)
        # wrench moved to the anchor, projected on the axis: (R^T (z x r)) . f + (R^T z) . n
        u = np.concatenate([Rt @ np.cross(z, r)[..., None], Rt @ z[..., None]], -2)[..., 0]  # (t, J, B, 6)
        Y[s:s + CHUNK] = np.swapaxes(np.swapaxes(u, 1, 2) @ A, 1, 2) * mask  # (t, B, J, 6) @ (t, B, 6, 10)
    return Y


CHUNK = 2000  # time samples per block of the regressor's algebra


def subtree_mask(model: mujoco.MjModel, joints) -> np.ndarray:
    """(J, B) whether body b (1..nbody-1) moves with joint j (is its body or a descendant)."""
    out = np.zeros((len(joints), model.nbody - 1), bool)
    for k, j in enumerate(joints):
        top = model.jnt_bodyid[model.joint(j).id]
        for b in range(1, model.nbody):
            x = b
            while x and x != top:
                x = model.body_parentid[x]
            out[k, b - 1] = x == top
    return out
