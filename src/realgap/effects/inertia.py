"""Inertial parameters of a rigid body in three forms, and the maps between them.

* MuJoCo fields: mass, COM position `ipos` in the body frame, principal moments `inertia` and
  the principal axes' orientation `iquat`;
* standard parameters pi = (m, m*c, I_O) in the body frame: mass, first moments, and the inertia
  tensor about the body-frame origin (Ixx, Ixy, Ixz, Iyy, Iyz, Izz). Joint torques are linear in
  these, which is what linear identification uses;
* log-Cholesky coordinates theta = (alpha, c, d, s) of the 4x4 pseudo-inertia
  J = [[Sigma, m c], [m c^T, m]] (Sigma the second moment of mass about the origin):
  J = U U^T with U = e^alpha [[L, c], [0, 1]], L = [[e^d1, s12, s13], [0, e^d2, s23], [0, 0, e^d3]]
  (Rucker & Wensing 2022). Every real theta gives a positive definite J, i.e. a physically
  valid body (positive mass, inertia satisfying the triangle inequalities), so samples of a
  Gaussian over theta never break the model. m = e^(2 alpha); c is the COM in metres; L L^T is
  the second moment per unit mass about the COM.
"""

from __future__ import annotations

import mujoco
import numpy as np

THETA = ("alpha", "com_x", "com_y", "com_z", "d1", "d2", "d3", "s12", "s13", "s23")
PI = ("m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz")
_IU = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))  # the six inertia entries in PI order


def _sym(v: np.ndarray) -> np.ndarray:
    """(..., 6) inertia entries in PI order -> (..., 3, 3)."""
    xx, xy, xz, yy, yz, zz = np.moveaxis(v, -1, 0)
    return np.stack([np.stack([xx, xy, xz], -1), np.stack([xy, yy, yz], -1), np.stack([xz, yz, zz], -1)], -2)


def _vec6(M: np.ndarray) -> np.ndarray:
    return np.stack([M[..., i, j] for i, j in _IU], -1)


def skew_outer(c: np.ndarray) -> np.ndarray:
    """(..., 3) -> (..., 3, 3): |c|^2 1 - c c^T, the parallel-axis term per unit mass."""
    return (c * c).sum(-1)[..., None, None] * np.eye(3) - c[..., :, None] * c[..., None, :]


# ---- MuJoCo fields <-> standard parameters ---------------------------------------------------
def pi_from_model(model: mujoco.MjModel, bodies) -> np.ndarray:
    """(B, 10) standard parameters of `bodies` (ids) from the model's inertial fields."""
    out = np.empty((len(bodies), 10))
    for k, b in enumerate(bodies):
        R = np.empty(9)
        mujoco.mju_quat2Mat(R, model.body_iquat[b])
        R = R.reshape(3, 3)
        m, c = float(model.body_mass[b]), model.body_ipos[b]
        I_c = R @ np.diag(model.body_inertia[b]) @ R.T
        out[k] = [m, *(m * c), *_vec6(I_c + m * skew_outer(c))]
    return out


def set_body_pi(model: mujoco.MjModel, body: int, pi: np.ndarray) -> None:
    """Write standard parameters into a body's MuJoCo fields (principal axes by eigen-decomposition)."""
    m = float(pi[0])
    c = pi[1:4] / m
    I_c = _sym(pi[4:]) - m * skew_outer(c)
    moments, axes = np.linalg.eigh(I_c)
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, axes.reshape(-1))
    model.body_mass[body], model.body_ipos[body] = m, c
    model.body_inertia[body], model.body_iquat[body] = moments, q


# ---- log-Cholesky <-> standard parameters ----------------------------------------------------
def _L(theta: np.ndarray) -> np.ndarray:
    d1, d2, d3, s12, s13, s23 = np.moveaxis(theta[..., 4:], -1, 0)
    z = np.zeros_like(d1)
    return np.stack([np.stack([np.exp(d1), s12, s13], -1), np.stack([z, np.exp(d2), s23], -1),
                     np.stack([z, z, np.exp(d3)], -1)], -2)


def pi_from_theta(theta: np.ndarray) -> np.ndarray:
    """(..., 10) log-Cholesky coordinates -> (..., 10) standard parameters."""
    theta = np.asarray(theta, float)
    m = np.exp(2.0 * theta[..., 0])
    c = theta[..., 1:4]
    L = _L(theta)
    S_c = m[..., None, None] * (L @ np.swapaxes(L, -1, -2))  # second moment about the COM
    I_c = np.trace(S_c, axis1=-2, axis2=-1)[..., None, None] * np.eye(3) - S_c
    I_O = I_c + m[..., None, None] * skew_outer(c)
    return np.concatenate([m[..., None], m[..., None] * c, _vec6(I_O)], -1)


def pseudo_inertia(pi: np.ndarray) -> np.ndarray:
    """(..., 10) standard parameters -> (..., 4, 4) pseudo-inertia J (positive definite iff physical)."""
    pi = np.asarray(pi, float)
    I_O = _sym(pi[..., 4:])
    S = 0.5 * np.trace(I_O, axis1=-2, axis2=-1)[..., None, None] * np.eye(3) - I_O
    h = pi[..., 1:4]
    top = np.concatenate([S, h[..., :, None]], -1)
    bottom = np.concatenate([h[..., None, :], pi[..., :1, None]], -1)
    return np.concatenate([top, bottom], -2)


def theta_from_pi(pi: np.ndarray, min_eig: float = 1e-9) -> tuple[np.ndarray, bool]:
    """(10,) standard parameters -> log-Cholesky coordinates, and whether pi had to be projected
    onto the physical set first (J's eigenvalues raised to `min_eig` times its largest)."""
    J = pseudo_inertia(pi)
    w, V = np.linalg.eigh(J)
    floor = min_eig * max(float(w.max()), 1e-12)
    projected = bool(w.min() < floor)
    if projected:
        J = (V * np.maximum(w, floor)) @ V.T
    m = J[3, 3]
    c = J[:3, 3] / m
    S_c = J[:3, :3] / m - np.outer(c, c)  # L L^T
    P = np.eye(3)[::-1]  # L upper triangular: the lower Cholesky factor of the reversed matrix, reversed
    L = P @ np.linalg.cholesky(P @ S_c @ P) @ P
    theta = np.array([0.5 * np.log(m), *c, *np.log(np.diag(L)), L[0, 1], L[0, 2], L[1, 2]])
    return theta, projected


def dpi_dtheta(theta: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """(10, 10) Jacobian of pi_from_theta at theta (central differences; the map is smooth)."""
    E = np.eye(10) * eps
    return (pi_from_theta(theta + E) - pi_from_theta(theta - E)).T / (2 * eps)


def pi_from_inertial(mass: float, com, fullinertia) -> np.ndarray:
    """Standard parameters of an MJCF <inertial mass pos fullinertia="xx yy zz xy xz yz"/>."""
    xx, yy, zz, xy, xz, yz = fullinertia
    c = np.asarray(com, float)
    I_O = _sym(np.array([xx, xy, xz, yy, yz, zz])) + mass * skew_outer(c)
    return np.array([mass, *(mass * c), *_vec6(I_O)])
