"""The door task on the batched vector env: every simulation of a training in one `mujoco.batch` call.

Observations, rewards and terminations are those of `door.DoorOpenEnv`, computed for all
simulations at once from the batch's bound MjData fields. Each formula keeps the reference's
floating-point operations in the same order (dot products through matmul, which calls the same
BLAS dot as the reference's `@` and `np.linalg.norm`; the site velocity of `mj_objectVelocity` as
MuJoCo forms it), so the two give bitwise identical episodes for the same seeds and actions
(tests/test_rl.py). Only a spec's sensor effects (a delay needs each episode's history) and the
per-environment random streams remain per-simulation Python.
"""

from __future__ import annotations

import mujoco
import numpy as np

from realgap.rl.door import (FINGER_MAX, INFO_KEYS, OBS_GROUPS, OBS_SCALE, SENSED, SUCCESS_DEG, DoorEnvConfig,
                             DoorScene, action_space, as_config, observation_space, sensed)
from realgap.rl.vector import BatchedVectorEnv
from realgap.sim.scene import N_ARM
from realgap.spec import ModelSpec


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot products of (n, 3) arrays, bitwise as `a[i] @ b[i]`."""
    return (a[:, None, :] @ b[:, :, None])[:, 0, 0]


class DoorVectorEnv(BatchedVectorEnv):
    """`num_envs` doors, each domain-randomised over `spec` (when it has free parameters and `randomize`)."""

    info_keys = INFO_KEYS

    def __init__(self, spec: ModelSpec, config: DoorEnvConfig | dict | None = None, num_envs: int = 4,
                 randomize: bool = True, nthread: int = 1):
        self.cfg = as_config(config)
        self.scene = DoorScene(spec, self.cfg)
        super().__init__(spec, self.scene.base, num_envs, observation_space(), action_space(), randomize, nthread)
        b, m, sc = self.batch, self.scene.base, self.scene
        self._qpos, self._ctrl = b.bind("qpos"), b.bind("ctrl")  # views of the state rows
        self._sens, self._site_xmat, self._xmat = b.bind("sensordata"), b.bind("site_xmat"), b.bind("xmat")
        self._cvel, self._site_xpos, self._subtree_com = b.bind("cvel"), b.bind("site_xpos"), b.bind("subtree_com")
        sl = sc.slices
        self._groups = {"q": slice(sl["q1"].start, sl["q7"].stop), "dq": slice(sl["dq1"].start, sl["dq7"].stop),
                        "tau": slice(sl["tau1"].start, sl["tau7"].stop), "knob_offset": sl["knob_offset"]}
        self._vel_sites = [(s, int(m.site_bodyid[s]), int(m.body_rootid[m.site_bodyid[s]]))
                           for s in (sc.ids["knob_site"], sc.ids["grip"])]
        sizes = [self._groups[g].stop - self._groups[g].start for g in OBS_GROUPS]
        scale = np.repeat([self.cfg.obs_noise.get(g, 0.0) for g in OBS_GROUPS], sizes)
        self._noisy = np.flatnonzero(scale)  # one draw per environment over the noisy groups, in group order
        self._noise_scale = scale[self._noisy]
        self._sensor_effects = bool(spec.sensor_effects())
        self._dt = self.cfg.substeps * float(m.opt.timestep)
        n = num_envs
        self.target = np.zeros((n, N_ARM))
        self.steps, self.steps_to_max = np.zeros(n, int), np.zeros(n, int)
        self.prev_angle, self.max_angle = np.zeros(n), np.zeros(n)
        self._history = [{g: [] for g in SENSED} for _ in range(n)]

    def _build(self, x: np.ndarray) -> mujoco.MjModel:
        return self.scene.build(self.model_spec, x)[0]

    def physics_value(self, field_: str, name: str) -> list[float]:
        """A scalar of each simulation's model (e.g. ('dof_damping', 'door_hinge'))."""
        out = []
        for m in self.models:
            idx = m.joint(name).dofadr[0] if field_.startswith("dof_") else m.body(name).id
            out.append(float(getattr(m, field_)[idx]))
        return out

    # ---- episodes -----------------------------------------------------------------------
    def _reset_sims(self, ids: np.ndarray):
        cfg, sc = self.cfg, self.scene
        q0 = np.stack([sc.q_start + self._rng[i].uniform(-cfg.start_noise, cfg.start_noise, N_ARM) for i in ids])
        self.batch.reset(ids, stage=mujoco.mjtStage.mjSTAGE_NONE)
        self._qpos[ids, :N_ARM] = q0
        self._qpos[ids, sc.ids["fl"]] = FINGER_MAX
        self._qpos[ids, sc.ids["fr"]] = FINGER_MAX
        self._ctrl[ids, :N_ARM] = q0
        self._ctrl[ids, N_ARM:] = FINGER_MAX
        self.batch.step(ids, nstep=cfg.substeps)  # let the controllers take the load before the policy acts
        self.target[ids] = q0
        angle = self._angle()[ids]
        self.steps[ids], self.steps_to_max[ids] = 0, 0
        self.prev_angle[ids], self.max_angle[ids] = angle, angle
        for i in ids:
            for h in self._history[i].values():
                h.clear()
        return self._obs(ids), self._info(ids, {}, np.zeros(len(ids), bool))

    def _step_sims(self, actions: np.ndarray):
        cfg, sc = self.cfg, self.scene
        a = np.clip(np.asarray(actions, float), -1.0, 1.0)
        self.target = np.clip(self.target + cfg.action_scale * a[:, :N_ARM], sc.lo, sc.hi)
        self._ctrl[:, :N_ARM] = self.target
        self._ctrl[:, N_ARM:] = 0.5 * (a[:, N_ARM:] + 1.0) * FINGER_MAX
        self.batch.step(nstep=cfg.substeps)
        self.steps += 1
        angle = self._angle()
        terms, dist = self._reward_terms(angle)
        w, near = cfg.weights, angle < SUCCESS_DEG
        reward = w.door * terms["door"] + w.ori * terms["ori"]  # summed in the reference's order
        reward = reward + w.slip * terms["slip"]
        reward = np.where(near, reward + w.dist * terms["dist"], reward)
        reward = np.where(near, reward + w.log_dist * terms["log_dist"], reward)
        self.prev_angle = angle
        better = angle > self.max_angle + 1e-3
        self.max_angle = np.where(better, angle, self.max_angle)
        self.steps_to_max = np.where(better, self.steps, self.steps_to_max)
        terminated = (dist > cfg.lost_distance) | ~np.isfinite(self._qpos).all(axis=1)
        truncated = self.steps >= cfg.max_steps
        ids = np.arange(self.num_envs)
        lost = terminated & (self.max_angle < SUCCESS_DEG)
        return self._obs(ids), reward, terminated, truncated, self._info(ids, terms, lost, near)

    # ---- signals ------------------------------------------------------------------------
    def _angle(self) -> np.ndarray:
        return np.rad2deg(self._qpos[:, self.scene.ids["hinge"]])

    def _site_velocity(self, site: int, body: int, root: int) -> np.ndarray:
        """Linear velocity of a site in the world frame, as mj_objectVelocity(..., flg_local=0) forms it."""
        c = self._cvel[:, body]
        dif = self._site_xpos[:, site] - self._subtree_com[:, root]
        cross = np.stack([dif[:, 1] * c[:, 2] - dif[:, 2] * c[:, 1], dif[:, 2] * c[:, 0] - dif[:, 0] * c[:, 2],
                          dif[:, 0] * c[:, 1] - dif[:, 1] * c[:, 0]], axis=1)
        return c[:, 3:] - cross

    def _reward_terms(self, angle: np.ndarray) -> tuple[dict[str, np.ndarray], np.ndarray]:
        n, ids = self.num_envs, self.scene.ids
        off = self._sens[:, self._groups["knob_offset"]]
        dist = np.sqrt(_dot(off, off))
        closing = self._site_xmat[:, ids["grip"]].reshape(n, 3, 3)[:, :, 1]  # the fingers close along the hand's y axis
        knob_z = self._xmat[:, ids["knob"]].reshape(n, 3, 3)[:, :, 2]  # the knob bar's axis
        dv = self._site_velocity(*self._vel_sites[0]) - self._site_velocity(*self._vel_sites[1])
        terms = {"door": angle - self.prev_angle,
                 "ori": 1.0 - np.abs(_dot(closing, knob_z)),
                 "slip": -np.sqrt(_dot(dv, dv)),
                 "dist": -dist,
                 "log_dist": -np.log(dist + self.cfg.log_eps)}
        return terms, dist

    def _obs(self, ids: np.ndarray) -> np.ndarray:
        s = self._sens[ids]
        groups = {g: s[:, sl] for g, sl in self._groups.items()}
        if self._sensor_effects:  # per simulation: the transforms act on each episode's history
            for row, i in enumerate(ids):
                for g in SENSED:
                    self._history[i][g].append(np.array(groups[g][row]))
                for g, v in sensed(self.model_spec, self._history[i], self.x[i], self._dt).items():
                    groups[g][row] = v
        raw = np.concatenate([groups[g] for g in OBS_GROUPS], axis=1)
        noise = np.zeros_like(raw)
        if len(self._noisy):
            for row, i in enumerate(ids):
                noise[row, self._noisy] = self._rng[i].normal(0.0, self._noise_scale)
        return ((raw + noise) * OBS_SCALE).astype(np.float32)

    def _info(self, ids: np.ndarray, terms: dict, lost: np.ndarray, near: np.ndarray | None = None) -> dict:
        """As DoorOpenEnv's info; dist and log_dist exist (mask `_dist`, `_log_dist`) before 30 degrees."""
        reward_terms = {k: v[ids] for k, v in terms.items()}
        if terms:
            reward_terms["_dist"] = reward_terms["_log_dist"] = near[ids]
        return {"door_angle_deg": self.prev_angle[ids].copy(), "max_angle_deg": self.max_angle[ids].copy(),
                "steps_to_max": self.steps_to_max[ids].copy(), "success": self.max_angle[ids] >= SUCCESS_DEG,
                "lost_knob": lost, "reward_terms": reward_terms}
