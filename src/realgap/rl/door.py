"""The door-opening task as a Gymnasium environment (thesis §5.2.3): the plain reference.

Observation (24): 7 joint positions, 7 velocities, 7 torques, and the knob's position in the
gripper frame; the spec's sensor effects (bias, gain, delay, backlash) act on the joint
signals as they do on a replayed trajectory. Action (9, in [-1, 1]): 7 joint position targets, given
as increments of the previous target (at most `action_scale` rad per control step, so a zero action
holds the arm), and 2 finger widths. Each control step runs `substeps` MuJoCo steps of 1 ms in one
`mj_step` call. Episodes start with the open hand around the knob of the closed door (the
demonstrated pose just before the fingers close): the policy has to close the fingers and pull the
door open along the knob's arc.

Reward (Eq. 5.4): door opening (degrees gained this step), orientation of the fingers' closing axis
to the knob bar, distance and log-distance to the knob (dropped once the door is past 30 degrees),
and a slip penalty (speed of the knob relative to the hand). The episode ends when the knob leaves
the hand (`lost_distance`) or after `max_steps`.

`door_vector.DoorVectorEnv` is the fast batched version; tests hold it to this one, bit for bit.
"""

from __future__ import annotations

import copy
from dataclasses import asdict, dataclass, field

import gymnasium as gym
import mujoco
import numpy as np

from realgap.spec import ModelSpec
from realgap.sim.demo import grasp_pose
from realgap.sim.replay import apply_sensor_effects
from realgap.sim.scene import N_ARM, load_model, sensor_slices

TASK = "door"
FINGER_MAX = 0.04  # m, travel of each finger
SUCCESS_DEG = 30.0  # thesis: a run succeeds when the hinge angle passes 30 degrees
OBS_GROUPS = ("q", "dq", "tau", "knob_offset")
SENSED = ("q", "dq", "tau")  # what the robot's own sensors report: the groups sensor effects act on
INFO_KEYS = ("door_angle_deg", "max_angle_deg", "steps_to_max", "lost_knob")  # task numbers for evaluation
# Observation scale: keeps every input of the policy near unit range.
OBS_SCALE = np.concatenate([np.full(N_ARM, 1.0), np.full(N_ARM, 1.0), np.full(N_ARM, 1 / 20.0), np.full(3, 1 / 0.05)])


@dataclass(frozen=True)
class RewardWeights:
    """omega_1..5 of Eq. 5.4."""

    door: float = 1.0  # per degree opened
    ori: float = 0.1
    dist: float = 1.0  # per metre
    log_dist: float = 0.1
    slip: float = 1.0  # per m/s of knob motion relative to the hand


@dataclass(frozen=True)
class DoorEnvConfig:
    substeps: int = 20  # 1 ms MuJoCo steps per control step (50 Hz control)
    max_steps: int = 150  # control steps per episode (thesis: at most 512)
    action_scale: float = 0.02  # rad per control step
    knob_shift: float = 0.0  # m along the door's lever arm from the demonstrated knob (negative: towards the hinge)
    start_pose: str = "a"
    start_noise: float = 0.005  # rad, uniform jitter of the start posture
    lost_distance: float = 0.05  # m between knob and grip site: the knob has left the hand
    log_eps: float = 0.01  # m, offset inside the log-distance term
    obs_noise: dict = field(default_factory=dict)  # std per group (q, dq, tau, knob_offset): set for 'reality'
    weights: RewardWeights = field(default_factory=RewardWeights)

    def __post_init__(self):
        if self.substeps < 1 or self.max_steps < 1:
            raise ValueError(f"substeps and max_steps must be >= 1, got {self.substeps}, {self.max_steps}")
        if self.max_steps > 512:
            raise ValueError(f"max_steps {self.max_steps} exceeds the thesis's 512 control steps per episode")
        unknown = set(self.obs_noise) - set(OBS_GROUPS)
        if unknown:
            raise ValueError(f"obs_noise: unknown group {sorted(unknown)[0]!r}; expected q, dq, tau, knob_offset")

    @classmethod
    def from_dict(cls, d: dict | None) -> "DoorEnvConfig":
        d = dict(d or {})
        known = set(cls.__dataclass_fields__)
        if set(d) - known:
            raise ValueError(f"environment config: unknown field {sorted(set(d) - known)[0]!r}; "
                             f"expected any of {', '.join(sorted(known))}")
        if isinstance(d.get("weights"), dict):
            d["weights"] = RewardWeights(**d["weights"])
        return cls(**d)

    def as_dict(self) -> dict:
        return asdict(self)


def default_config() -> DoorEnvConfig:
    return DoorEnvConfig()


def as_config(config: DoorEnvConfig | dict | None) -> DoorEnvConfig:
    return config if isinstance(config, DoorEnvConfig) else DoorEnvConfig.from_dict(config)


class DoorScene:
    """What every simulation of one door configuration shares: the scene, the start pose, the ids."""

    def __init__(self, spec: ModelSpec, cfg: DoorEnvConfig):
        if spec.task != TASK:
            raise ValueError(f"{spec.source}: task {spec.task!r}; the door environment needs a spec for task 'door'")
        self.base = load_model(TASK)
        knob = self.base.body("knob").id
        self.base.body_pos[knob, 1] += cfg.knob_shift
        self.q_start = grasp_pose(copy.copy(self.base), cfg.start_pose)
        self.slices = sensor_slices(self.base)
        self.ids = dict(grip=self.base.site("grip").id, knob_site=self.base.site("knob").id, knob=knob,
                        hand=self.base.body("hand").id, hinge=self.base.joint("door_hinge").qposadr[0],
                        fl=self.base.joint("finger_left").qposadr[0], fr=self.base.joint("finger_right").qposadr[0])
        self.lo, self.hi = self.base.actuator_ctrlrange[:N_ARM].T.copy()

    def build(self, spec: ModelSpec, x: np.ndarray) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """A fresh copy of the scene with the spec's physics, free elements `x`."""
        m = copy.copy(self.base)
        spec.apply(m, np.asarray(x, float))
        d = mujoco.MjData(m)
        mujoco.mj_setConst(m, d)
        return m, d


def observation_space() -> gym.spaces.Box:
    return gym.spaces.Box(-np.inf, np.inf, (24,), np.float32)


def action_space() -> gym.spaces.Box:
    return gym.spaces.Box(-1.0, 1.0, (N_ARM + 2,), np.float32)


def sensed(spec: ModelSpec, history: dict[str, list[np.ndarray]], x: np.ndarray, dt: float) -> dict[str, np.ndarray]:
    """The newest q, dq, tau of an episode's `history` as the spec's sensor effects report them.

    The catalogue's transforms act on whole signals (a delay needs the past), so they run on the
    episode's history at control-step resolution, as the replay of a measured trajectory applies them.
    """
    sig = {g: np.array(h)[None] for g, h in history.items()}
    out = apply_sensor_effects(spec, sig, np.asarray(x)[None], dt)
    return {g: v[0, -1] for g, v in out.items()}


class DoorOpenEnv(gym.Env):
    """One simulated door. `spec` gives the physics; its free elements can be set per episode."""

    metadata = {"render_modes": []}
    info_keys = INFO_KEYS

    def __init__(self, spec: ModelSpec, config: DoorEnvConfig | dict | None = None, x: np.ndarray | None = None):
        self.cfg = as_config(config)
        self.scene = DoorScene(spec, self.cfg)
        self.model_spec = spec
        self._sensor_effects = bool(spec.sensor_effects())  # sensor bias, gain, delay, backlash
        self.base, self.q_start, self._slices, self._ids = self.scene.base, self.scene.q_start, self.scene.slices, self.scene.ids
        self.lo, self.hi = self.scene.lo, self.scene.hi
        self.observation_space, self.action_space = observation_space(), action_space()
        self.model: mujoco.MjModel | None = None
        self.x = spec.mean() if x is None else np.asarray(x, float)
        self.set_parameters(self.x)
        self._rng = np.random.default_rng()

    # ---- parameters ---------------------------------------------------------------------
    def set_parameters(self, x: np.ndarray) -> None:
        """Apply the spec with free elements `x` to a fresh copy of the scene (next reset uses it)."""
        self.model, self.data = self.scene.build(self.model_spec, x)
        self.x = np.asarray(x, float).copy()
        self._history: dict[str, list[np.ndarray]] = {g: [] for g in SENSED}

    def get_parameters(self) -> np.ndarray:
        return self.x.copy()

    def physics_value(self, field_: str, name: str) -> float:
        """A scalar of the live model (e.g. ('dof_damping', 'door_hinge')), for checks and tests."""
        m = self.model
        if field_.startswith("dof_"):
            return float(getattr(m, field_)[m.joint(name).dofadr[0]])
        if field_.startswith("body_"):
            return float(getattr(m, field_)[m.body(name).id])
        raise ValueError(f"physics_value: unsupported field {field_!r}")

    # ---- gym API ------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        m, d, ids = self.model, self.data, self._ids
        mujoco.mj_resetData(m, d)
        for h in self._history.values():
            h.clear()
        q0 = self.q_start + self._rng.uniform(-self.cfg.start_noise, self.cfg.start_noise, N_ARM)
        d.qpos[:N_ARM] = q0
        d.qpos[ids["fl"]] = d.qpos[ids["fr"]] = FINGER_MAX
        self.target = q0.copy()
        d.ctrl[:N_ARM] = q0
        d.ctrl[N_ARM:] = FINGER_MAX
        mujoco.mj_step(m, d, nstep=self.cfg.substeps)  # let the controllers take the load before the policy acts
        self.steps, self.angle0 = 0, self._angle()
        self.prev_angle, self.max_angle, self.steps_to_max = self.angle0, self.angle0, 0
        return self._obs(), self._info({})

    def step(self, action):
        a = np.clip(np.asarray(action, float), -1.0, 1.0)
        m, d = self.model, self.data
        self.target = np.clip(self.target + self.cfg.action_scale * a[:N_ARM], self.lo, self.hi)
        d.ctrl[:N_ARM] = self.target
        d.ctrl[N_ARM:] = 0.5 * (a[N_ARM:] + 1.0) * FINGER_MAX
        mujoco.mj_step(m, d, nstep=self.cfg.substeps)
        self.steps += 1
        angle = self._angle()
        terms = self._reward_terms(angle)
        reward = float(sum(getattr(self.cfg.weights, k) * v for k, v in terms.items()))
        self.prev_angle = angle
        if angle > self.max_angle + 1e-3:
            self.max_angle, self.steps_to_max = angle, self.steps
        dist = float(np.linalg.norm(self._offset()))
        terminated = dist > self.cfg.lost_distance or not np.isfinite(d.qpos).all()
        truncated = self.steps >= self.cfg.max_steps
        return self._obs(), reward, bool(terminated), bool(truncated), self._info(terms, lost=terminated and self.max_angle < SUCCESS_DEG)

    # ---- signals ------------------------------------------------------------------------
    def _angle(self) -> float:
        return float(np.rad2deg(self.data.qpos[self._ids["hinge"]]))

    def _offset(self) -> np.ndarray:
        return self.data.sensordata[self._slices["knob_offset"]]

    def _obs(self) -> np.ndarray:
        s, sl = self.data.sensordata, self._slices
        groups = {"q": s[sl["q1"].start:sl["q7"].stop], "dq": s[sl["dq1"].start:sl["dq7"].stop],
                  "tau": s[sl["tau1"].start:sl["tau7"].stop], "knob_offset": self._offset()}
        if self._sensor_effects:
            for g in SENSED:
                self._history[g].append(np.array(groups[g]))
            groups.update(sensed(self.model_spec, self._history, self.x, self.cfg.substeps * float(self.model.opt.timestep)))
        noise = self.cfg.obs_noise
        parts = [groups[g] + (self._rng.normal(0.0, noise[g], groups[g].shape) if noise.get(g) else 0.0)
                 for g in OBS_GROUPS]
        return (np.concatenate(parts) * OBS_SCALE).astype(np.float32)

    def _reward_terms(self, angle: float) -> dict[str, float]:
        m, d, ids = self.model, self.data, self._ids
        dist = float(np.linalg.norm(self._offset()))
        closing = d.site_xmat[ids["grip"]].reshape(3, 3)[:, 1]  # the fingers close along the hand's y axis
        knob_z = d.xmat[ids["knob"]].reshape(3, 3)[:, 2]  # the knob bar's axis
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, ids["knob_site"], vel, 0)
        v_knob = vel[3:].copy()
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, ids["grip"], vel, 0)
        terms = {"door": angle - self.prev_angle,
                 "ori": 1.0 - abs(float(closing @ knob_z)),  # 1 when the fingers close across the bar
                 "slip": -float(np.linalg.norm(v_knob - vel[3:]))}
        if angle < SUCCESS_DEG:
            terms["dist"] = -dist
            terms["log_dist"] = -float(np.log(dist + self.cfg.log_eps))
        return terms

    def _info(self, terms: dict, lost: bool = False) -> dict:
        return {"door_angle_deg": self.prev_angle, "max_angle_deg": self.max_angle,
                "steps_to_max": self.steps_to_max, "success": self.max_angle >= SUCCESS_DEG,
                "lost_knob": lost, "reward_terms": terms}  # lost_knob: before the door passed 30 degrees
