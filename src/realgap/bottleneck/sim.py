"""Batched episodes of the bottleneck scenes: Cartesian targets in, tool poses and wrist wrench out.

The impedance law lives in the model (see scene_build.py), so an episode is an open-loop sequence
of Cartesian targets and a batch of episodes is one `mujoco.rollout` call. Motions are built from
waypoints: each segment ramps linearly from the previous waypoint to the next over `ramp` steps,
then holds, so the arm is never asked to jump.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np
from mujoco import rollout
from scipy.spatial.transform import Rotation

from realgap.sim.scene import load_model, sensor_slices

STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS
CONTROL = mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_MOCAP_POS
HOME = (0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785)


@dataclass(frozen=True)
class Reality:
    """How the stand-in for the real robot differs from the training model (all zero: the model)."""

    friction_scale: float = 1.0  # contact friction of every colliding geom
    geom_size: dict = field(default_factory=dict)  # geom name -> added [m] to its size[0] (tolerances)
    ft_bias: tuple = (0.0,) * 6  # N, N·m: removed by the tare, as on the robot
    ft_gain: float = 1.0
    ft_noise: tuple = (0.0, 0.0)  # std of force [N] and torque [N·m] per sample

    @classmethod
    def from_params(cls, p: dict | None) -> "Reality":
        p = dict(p or {})
        return cls(float(p.get("friction_scale", 1.0)), dict(p.get("geom_size", {})),
                   tuple(float(v) for v in p.get("ft_bias", (0.0,) * 6)), float(p.get("ft_gain", 1.0)),
                   tuple(float(v) for v in p.get("ft_noise", (0.0, 0.0))))

    def apply(self, model: mujoco.MjModel) -> None:
        colliding = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
        model.geom_friction[colliding, 0] *= self.friction_scale
        for name, d in self.geom_size.items():
            try:
                model.geom(name).size[0] += float(d)
            except KeyError:
                raise KeyError(f"reality.geom_size names geom {name!r}, which the scene does not have") from None


@dataclass(frozen=True)
class Motion:
    """Timing of waypoint motions: steps per segment and the ramp within it (physics steps)."""

    segment: int = 100
    ramp: int = 50
    press_hold: int = 1  # extra segments each exploration press is held: observe the settled contact

    def expand(self, start: np.ndarray, waypoints: np.ndarray) -> np.ndarray:
        """(B, 4) current targets and (B, K, 4) waypoints -> (B, K*segment, 4) per-step targets."""
        prev = np.concatenate([start[:, None], waypoints[:, :-1]], axis=1)
        alpha = np.clip(np.arange(1, self.segment + 1) / self.ramp, 0.0, 1.0)
        steps = prev[:, :, None] + alpha[None, None, :, None] * (waypoints - prev)[:, :, None]
        return steps.reshape(len(start), -1, start.shape[-1])


class Scene:
    """One task's scene (optionally as the reality stand-in) with MjData for `nthread` threads."""

    def __init__(self, task: str, nthread: int = 1, reality: Reality | None = None, seed: int = 0):
        self.model = load_model(task)
        self.reality = reality or Reality()
        self.reality.apply(self.model)
        self.sl = sensor_slices(self.model)
        self.datas = [mujoco.MjData(self.model) for _ in range(max(1, nthread))]
        self.rng = np.random.default_rng(seed)
        self.home, self.home_tcp = self._settle()

    def _settle(self) -> tuple[np.ndarray, np.ndarray]:
        d = self.datas[0]
        d.qpos[:7] = HOME
        mujoco.mj_forward(self.model, d)
        tcp = d.site("tcp").xpos.copy()
        state = np.zeros(mujoco.mj_stateSize(self.model, STATE))
        mujoco.mj_getState(self.model, d, state, STATE)
        away = np.array([[0.0, 0.0, -1.0]])  # the object out of reach while the arm settles
        target = np.concatenate([tcp, [0.0]])[None, None].repeat(500, 1)
        state, _ = self.run(state[None], target, away)
        return state[0], tcp

    def run(self, state: np.ndarray, targets: np.ndarray, obj: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Batch rollout from `state` (B, nstate) through per-step targets (B, n, 4: x, y, z, yaw)
        with the object at `obj` (B, 3) -> (final states (B, nstate), sensordata (B, n, nsensor))."""
        b, n = targets.shape[:2]
        ctrl = np.zeros((b, n, self.model.nu + 3))
        ctrl[..., :3] = targets[..., :3]
        ctrl[..., 5] = -targets[..., 3]  # ref_rot's z points down: a yaw about world z is -rz there
        ctrl[..., self.model.nu:] = obj[:, None, :]
        states, sens = rollout.rollout(self.model, self.datas, np.broadcast_to(state, (b, state.shape[-1])), ctrl,
                                       control_spec=CONTROL)
        return states[:, -1].copy(), sens

    # ---- sensor read-outs ------------------------------------------------------------------
    def sensor(self, sens: np.ndarray, name: str) -> np.ndarray:
        return sens[..., self.sl[name]]

    def wrench(self, sens: np.ndarray) -> np.ndarray:
        """The F/T sensor as the robot reads it: the stand-in's gain, bias and noise applied."""
        w = np.concatenate([self.sensor(sens, "ft_force"), self.sensor(sens, "ft_torque")], axis=-1)
        r = self.reality
        w = r.ft_gain * w + np.asarray(r.ft_bias)
        noise = np.repeat(np.asarray(r.ft_noise), 3)
        if noise.any():
            w = w + self.rng.normal(size=w.shape) * noise
        return w

    def tcp(self, sens: np.ndarray) -> np.ndarray:
        return self.sensor(sens, "tcp_pos")

    def rotvec(self, sens: np.ndarray) -> np.ndarray:
        q = self.sensor(sens, "tcp_quat")
        flat = q.reshape(-1, 4)
        return Rotation.from_quat(flat, scalar_first=True).as_rotvec().reshape(*q.shape[:-1], 3)

    def object_pos(self, sens: np.ndarray) -> np.ndarray:
        return self.sensor(sens, "object_pos")
