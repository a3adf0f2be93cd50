"""Effect factories: each builds one catalogue entry for the scene elements a task names.

A task (`realgap.tasks`) calls these with its own joint, body, geom and signal-group names, sizes
and nominal values, so the same physics serves every robot and scene.
"""

from __future__ import annotations

import mujoco
import numpy as np

from realgap.effects.base import Effect, Param


def set_body_mass(model: mujoco.MjModel, body: str, mass: float) -> None:
    # Uniform density: inertia scales with mass, so the body keeps its shape.
    b = model.body(body).id
    old = model.body_mass[b]
    model.body_inertia[b] *= mass / old if old > 0 else 1.0
    model.body_mass[b] = mass


def body_mass(name: str, physics: str, bodies: tuple[str, ...], nominal, lower: float, upper: float,
              spread: float, labels: tuple[str, ...] = (), floor: float | None = None, notes: str = "") -> Effect:
    """Mass of one body (a scalar parameter) or of several (a vector); `floor` keeps a massless body valid."""
    size = len(bodies)

    def apply(model, v):
        for body, m in zip(bodies, v["mass"]):
            set_body_mass(model, body, max(float(m), floor) if floor is not None else float(m))

    return Effect(name, physics, (Param("mass", "kg", tuple(nominal), lower, upper, size,
                                        labels if size > 1 else (), spread=spread),), apply=apply, notes=notes)


def dof_field(name: str, physics: str, field: str, param: str, unit: str, joints: tuple[str, ...], nominal,
              lower: float, upper: float, spread: float, notes: str = "") -> Effect:
    """One MjModel dof field (damping, frictionloss, armature) of each joint in `joints`."""
    size = len(joints)

    def apply(model, v):
        arr = getattr(model, field)
        for j, value in zip(joints, v[param]):
            arr[model.joint(j).dofadr[0]] = value

    return Effect(name, physics, (Param(param, unit, tuple(nominal), lower, upper, size,
                                        joints if size > 1 else (), spread=spread),), apply=apply, notes=notes)


def joint_spring(name: str, physics: str, joint: str, stiffness: float, spread: float,
                 rest_bounds: tuple[float, float]) -> Effect:
    """A torsional spring -k*(angle - rest_angle) at one joint."""

    def apply(model, v):
        j = model.joint(joint)
        model.jnt_stiffness[j.id] = v["stiffness"][0]
        model.qpos_spring[j.qposadr[0]] = v["rest_angle"][0]

    return Effect(name, physics, (Param("stiffness", "N·m/rad", (stiffness,), 0.0, 50.0, spread=spread),
                                  Param("rest_angle", "rad", (0.0,), *rest_bounds, spread=0.0)), apply=apply)


def stribeck(name: str, joints: tuple[str, ...], notes: str = "", contains: tuple[str, ...] = ()) -> Effect:
    """Smooth friction: MuJoCo's friction loss is a soft constraint, and its solref time constant
    sets the velocity over which friction rises to its Coulomb level (a sigmoid-like curve). At its
    nominal time constant (MuJoCo's default, 0.02 s) it is plain Coulomb friction (`contains`)."""
    n = len(joints)

    def apply(model, v):
        for j, f, tc in zip(joints, v["frictionloss"], v["timeconst"]):
            d = model.joint(j).dofadr[0]
            model.dof_frictionloss[d] = f
            model.dof_solref[d] = (tc, 1.0)

    return Effect(name, "smooth friction rising over a velocity scale to its Coulomb level",
                  (Param("frictionloss", "N·m", (0.0,) * n, 0.0, 20.0, n, joints, spread=0.5),
                   Param("timeconst", "s", (0.02,) * n, 0.002, 1.0, n, joints, spread=0.01)),
                  apply=apply, notes=notes, contains=contains)


def geom_friction(name: str, physics: str, geoms: tuple[str, ...], labels: tuple[str, ...], nominal: float,
                  spread: float, notes: str = "") -> Effect:
    """Sliding and torsional friction coefficients of contact geoms (stick-slip: not smooth)."""
    n = len(geoms)

    def apply(model, v):
        for k, g in enumerate(geoms):
            gid = model.geom(g).id
            model.geom_friction[gid, 0] = v["sliding"][k]
            model.geom_friction[gid, 1] = v["torsional"][k]

    return Effect(name, physics,
                  (Param("sliding", "1", (nominal,) * n, 0.0, 5.0, n, labels, smooth=False, spread=spread),
                   Param("torsional", "m", (nominal,) * n, 0.0, 5.0, n, labels, smooth=False, spread=spread)),
                  apply=apply, notes=notes)


# ---- sensor effects: transforms of recorded signal groups ------------------------------------
def shift(x: np.ndarray, delay: float, dt: float) -> np.ndarray:
    """Signal (T, C) as seen `delay` seconds late; the first sample is held."""
    t = np.arange(x.shape[0]) * dt
    src = np.clip(t - delay, 0.0, None)
    return np.stack([np.interp(src, t, x[:, c]) for c in range(x.shape[1])], axis=1)


def sensor_offset(name: str, physics: str, group: str, unit: str, labels: tuple[str, ...], bound: float,
                  spread: float) -> Effect:
    def transform(sig, v, dt):
        return {**sig, group: sig[group] + v["bias"]}

    n = len(labels)
    return Effect(name, physics, (Param("bias", unit, (0.0,) * n, -bound, bound, n, labels, spread=spread),),
                  transform=transform)


def sensor_scale(name: str, physics: str, group: str, labels: tuple[str, ...], spread: float) -> Effect:
    def transform(sig, v, dt):
        return {**sig, group: sig[group] * v["gain"]}

    n = len(labels)
    return Effect(name, physics, (Param("gain", "1", (1.0,) * n, 0.5, 2.0, n, labels, spread=spread),),
                  transform=transform)


def sensor_delay(name: str, physics: str, groups: tuple[str, ...], upper: float, spread: float,
                 notes: str = "") -> Effect:
    def transform(sig, v, dt):
        d = float(v["delay"][0])
        return {g: (shift(x, d, dt) if g in groups else x) for g, x in sig.items()}

    return Effect(name, physics, (Param("delay", "s", (0.0,), 0.0, upper, spread=spread),), transform=transform,
                  notes=notes)


def encoder_backlash(name: str, physics: str, position: str, velocity: str, labels: tuple[str, ...],
                     spread: float, notes: str = "") -> Effect:
    """Motor-side encoders see the link position offset by half the play, on the side of motion."""

    def transform(sig, v, dt):
        half = 0.5 * v["play"]
        return {**sig, position: sig[position] + half * np.tanh(sig[velocity] / 0.01)}

    n = len(labels)
    return Effect(name, physics, (Param("play", "rad", (0.0,) * n, 0.0, 0.05, n, labels, spread=spread),),
                  transform=transform, notes=notes)


# ---- inertial parameters of links -------------------------------------------------------------
def link_inertia(name: str, physics: str, bodies: tuple[str, ...], pi_nominal, spread: dict[str, float],
                 notes: str = "", contains: tuple[str, ...] = ()) -> Effect:
    """Every inertial parameter of each body in `bodies` (mass, COM, inertia tensor) in log-Cholesky
    coordinates (`realgap.effects.inertia`): every sample is a physically valid body. `pi_nominal`
    is the (B, 10) standard parameters the scene ships; `spread` the prior std per coordinate."""
    from realgap.effects import inertia as inr

    theta = np.array([inr.theta_from_pi(np.asarray(p, float))[0] for p in pi_nominal])  # (B, 10)
    units = {"alpha": "1", "d1": "1", "d2": "1", "d3": "1"}
    bounds = {"alpha": (-6.0, 4.0), "d1": (-12.0, 1.0), "d2": (-12.0, 1.0), "d3": (-12.0, 1.0)}
    n = len(bodies)

    def apply(model, v):
        th = np.stack([v[p] for p in inr.THETA], axis=1)
        for body, pi in zip(bodies, inr.pi_from_theta(th)):
            inr.set_body_pi(model, model.body(body).id, pi)

    params = tuple(Param(p, units.get(p, "m"), tuple(theta[:, k]), *bounds.get(p, (-0.5, 0.5)), n, bodies,
                         spread=spread[p]) for k, p in enumerate(inr.THETA))
    return Effect(name, physics, params, apply=apply, notes=notes, contains=contains)
