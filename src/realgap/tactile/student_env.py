"""The student's grasp environment (thesis §6.2.5, §6.3.2), registered as `realgap/TactileGrasp-v0`.

Observation: the last `history` frames of noisy proprioception and touch, plus the object's
"vision" estimate:  [(hand − seen)/0.05, fingers, tactile] × history, seen/0.05. The tactile part
is per `tactile`: nothing (Baseline 1), the two fingertips' frames (144, Baselines 2–3) or their
encoder latents (2 × 16, Baselines 4–5 and the proposed method); a frame is a skin's signal over
its calibration scale (`student_skin`). Action (12): 3 base position targets [m], 8 finger joint
targets [rad] and an ungrasp bit (> 0.5: the fingers go back to the open posture); with
`action_frame` "seen" the base's x, y targets are offsets from the vision estimate, within the same
±range, clipped to the actuators' range once the estimate is added back. Reward
R = 5 − C/10 with C of Eq. 6.2 (`grasp_cost`), the expert's. One control period is one
`mujoco.rollout` call over its physics steps (`realgap.rl.mppi.advance`), never a Python loop.

The skin is the method's: `model` init (hand-calibrated) or calibrated, randomised per episode
(`randomise`: Ω_init or Ω*) or fixed at its mean; with `reality` the hand wears the stand-in's
hidden sheet instead and reads it through the piezoresistive acquisition, and the latent comes
from the real encoder (`real_encoder`) or the sim encoder (Baselines 4–5 share one encoder).
An episode lasts `episode.duration` (a time limit: truncated, never terminated); success (in the
last step's info) is the expert's: the object lifted `lift` for `hold` seconds.
"""

from __future__ import annotations

from collections import deque
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path

import gymnasium as gym
import numpy as np

from realgap.params import config_from_dict
from realgap.rl.envs import EnvEntry, register
from realgap.rl.mppi import advance
from realgap.tactile import grasp as G
from realgap.tactile import grasp_scene as GS
from realgap.tactile import sensor as S
from realgap.tactile import student_skin as SK
from realgap.tactile.grasp_cost import GraspCost, reward

ENV_ID = "realgap/TactileGrasp-v0"
TACTILE = ("none", "raw", "latent")
# The action's frame: the world's (the expert's); base x, y about the object's vision estimate ("seen");
# base x, y, z about the base's current position ("hand"); and the finger targets about the joints'
# current angles too ("relative": a held grasp is a steady squeeze, whichever joints close it).
FRAMES = ("world", "seen", "hand", "relative")
POS_SCALE = 0.05  # m: positions in the observation are divided by this
NOISE = {"hand": 1e-3, "fingers": 5e-3}  # std [m], [rad] of the proprioception the policy sees
IDX = {"hand": slice(0, 3), "fingers": slice(3, 11), "taxels": slice(18, 18 + 2 * S.N_TAXELS)}  # in G.observe's state


@dataclass(frozen=True)
class GraspEnvConfig:
    objects: tuple = tuple(o.name for o in GS.TRAIN)
    episode: dict = field(default_factory=dict)  # G.Episode fields
    tactile: str = "raw"
    model: str = "calibrated"  # the simulated skin: init | calibrated
    randomise: bool = False  # draw the skin from Ω_init / Ω* every episode
    reality: bool = False  # the stand-in's hidden sheet and acquisition instead of the model
    real_encoder: bool = True  # in reality, the latent from the real encoder (else the sim encoder)
    skins: str | None = None  # student_skin.Skins file; None: nominal taxels, touch force / taxel_scale
    encoders: str | None = None  # tactile-encode's encoders.pt (tactile: latent)
    history: int = 3
    noise: dict = field(default_factory=lambda: dict(NOISE))
    taxel_scale: float = 0.05  # N, C_tactile's scaling (the expert's)
    action_frame: str = "world"  # base targets in the world (the expert's) or about the vision estimate

    def __post_init__(self):
        if self.action_frame not in FRAMES:
            raise ValueError(f"grasp env: action_frame {self.action_frame!r}; expected one of {', '.join(FRAMES)}")
        if self.tactile not in TACTILE:
            raise ValueError(f"grasp env: tactile {self.tactile!r}; expected one of {', '.join(TACTILE)}")
        if self.model not in SK.MODELS:
            raise ValueError(f"grasp env: model {self.model!r}; expected one of {', '.join(SK.MODELS)}")
        if self.tactile == "latent" and self.encoders is None:
            raise ValueError("grasp env: tactile 'latent' needs `encoders` (tactile-encode's encoders.pt)")
        if (self.reality or self.randomise) and self.skins is None:
            raise ValueError("grasp env: reality and randomise need `skins` (tactile-train's skins.npz)")
        if self.history < 1 or not self.objects:
            raise ValueError(f"grasp env: need history >= 1 and some objects, got {self.history}, {self.objects}")
        for name in self.objects:
            GS.get_object(name)
        unknown = set(self.noise) - set(NOISE)
        if unknown:
            raise ValueError(f"grasp env: noise for {sorted(unknown)}; expected some of {', '.join(NOISE)}")

    @classmethod
    def from_dict(cls, d) -> "GraspEnvConfig":
        return config_from_dict(cls, d, "grasp env", objects=tuple)

    def to_dict(self) -> dict:
        return {**asdict(self), "objects": list(self.objects)}

    @property
    def tactile_dim(self) -> int:
        return {"none": 0, "raw": 2 * S.N_TAXELS, "latent": 2 * _latent_dim(self.encoders)}[self.tactile]

    @property
    def frame_dim(self) -> int:
        return 3 + len(GS.JOINTS) + self.tactile_dim

    @property
    def obs_dim(self) -> int:
        return self.history * self.frame_dim + 3


@lru_cache(maxsize=4)
def _encoders(path: str) -> dict:
    from realgap.tactile import encoders

    return encoders.load(Path(path))


def _latent_dim(path: str | None) -> int:
    return int(_encoders(path)["sim_encoder"][-1].out_features) if path else 0


@lru_cache(maxsize=2)
def _skins(path: str) -> SK.Skins:
    return SK.Skins.load(Path(path))


class Observer:
    """Privileged states (G.observe's vectors) -> the student's observation frames: noise on the
    proprioception, the skin's frames, the encoder. Shared by the env and the expert converter."""

    def __init__(self, cfg: GraspEnvConfig):
        self.cfg = cfg
        self.skins = None if cfg.skins is None else _skins(cfg.skins)
        self.enc = None
        if cfg.tactile == "latent":
            e = _encoders(cfg.encoders)
            self.enc = e["real_encoder"] if (cfg.reality and cfg.real_encoder) else e["sim_encoder"]

    def frames(self, force: np.ndarray, x: np.ndarray | None, readout: "list[SK.RealReadout] | None") -> np.ndarray:
        """Touch forces (..., 144), index then thumb -> the skin's frames (..., 144)."""
        n = S.N_TAXELS
        if self.skins is None:
            return force / self.cfg.taxel_scale
        if readout is not None:
            return np.concatenate([r.frames(force[..., i * n:(i + 1) * n]) for i, r in enumerate(readout)], axis=-1)
        return np.concatenate([SK.model_frames(force[..., i * n:(i + 1) * n], self.cfg.model, x, self.skins)
                               for i in range(2)], axis=-1)

    def tactile(self, frames: np.ndarray) -> np.ndarray:
        if self.cfg.tactile == "none":
            return frames[..., :0]
        if self.cfg.tactile == "raw":
            return frames
        from realgap.tactile import encoders

        n = S.N_TAXELS
        pads = np.stack([frames[..., :n], frames[..., n:]])  # (2, ..., 72): one encoder, both fingertips
        z = encoders.encode(self.enc, pads.reshape(-1, n)).reshape(*pads.shape[:-1], -1)
        return np.concatenate([z[0], z[1]], axis=-1)

    def frame(self, state: np.ndarray, seen: np.ndarray, x, readout, rng: np.random.Generator) -> np.ndarray:
        """One observation frame (or (T, ·) of them) from privileged states (..., len(STATE_NAMES))."""
        hand = state[..., IDX["hand"]] + rng.normal(0, self.cfg.noise.get("hand", 0.0), state[..., IDX["hand"]].shape)
        q = state[..., IDX["fingers"]] + rng.normal(0, self.cfg.noise.get("fingers", 0.0),
                                                     state[..., IDX["fingers"]].shape)
        tac = self.tactile(self.frames(state[..., IDX["taxels"]], x, readout))
        return np.concatenate([(hand - seen) / POS_SCALE, q, tac], axis=-1).astype(np.float32)

    def stack(self, frames: list[np.ndarray], seen: np.ndarray) -> np.ndarray:
        return np.concatenate([*frames, seen / POS_SCALE]).astype(np.float32)


def reference(state: np.ndarray, hand0_z: float, frame: str) -> np.ndarray:
    """What the action's first 11 entries are offsets from in `frame`, from privileged states (..., S):
    the base's position in its actuators' coordinates (the hand's, less its start height) and the
    finger joints' angles; zeros where the frame is the world's."""
    ref = np.zeros((*np.shape(state)[:-1], 3 + len(GS.JOINTS)))
    if frame in ("hand", "relative"):
        ref[..., :3] = state[..., IDX["hand"]] - np.r_[0.0, 0.0, hand0_z]
    if frame == "relative":
        ref[..., 3:] = state[..., IDX["fingers"]]
    return ref


def to_frame(actions: np.ndarray, seen: np.ndarray, frame: str, state: np.ndarray | None = None,
             hand0_z: float = 0.0) -> np.ndarray:
    """World-frame actions (..., 12), e.g. the expert's, in the student's `frame`: with "seen" the base's
    x, y targets become offsets from the object's vision estimate `seen` (..., 3), so a policy need not
    learn to copy its input's position into its output (the env adds it back); "hand" and "relative"
    need the privileged `state` (..., S) the action was taken in and the episode's start height."""
    a = np.array(actions, dtype=np.float32, copy=True)
    if frame == "seen":
        a[..., :2] -= np.asarray(seen)[..., :2]
    elif frame != "world":
        if state is None:
            raise ValueError(f"to_frame: frame {frame!r} needs the state each action was taken in")
        a[..., :11] -= reference(state, hand0_z, frame)
    return a


def histories(frames: np.ndarray, k: int) -> np.ndarray:
    """(T, d) frames -> (T, k·d): each step with its k − 1 predecessors, oldest first; the
    episode's first frame repeated before its start (as the env's reset fills its history)."""
    idx = np.maximum(np.arange(len(frames))[:, None] - np.arange(k - 1, -1, -1)[None], 0)
    return frames[idx].reshape(len(frames), -1)


class GraspEnv(gym.Env):
    metadata = {"render_modes": []}
    info_keys = ("max_lift",)

    def __init__(self, spec=None, config: GraspEnvConfig | dict | None = None):
        self.cfg = GraspEnvConfig.from_dict(config)
        self.model_spec = spec
        self.ep = G.Episode(**{k: float(v) for k, v in self.cfg.episode.items()})
        self.observer = Observer(self.cfg)
        ranges = GS.hand_model(GS.get_object(self.cfg.objects[0])).actuator_ctrlrange
        self.action_space = gym.spaces.Box(np.r_[ranges[:, 0], 0.0].astype(np.float32),
                                           np.r_[ranges[:, 1], 1.0].astype(np.float32))
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (self.cfg.obs_dim,), np.float32)
        self._models: dict = {}
        self.object_name: str | None = None

    def set_parameters(self, x) -> None:  # the skin is this env's own randomisation
        pass

    def _scene(self, obj: GS.Object):
        """The hand scene of this episode: its model and the skin's parameters (None: nominal)."""
        c, skins = self.cfg, self.observer.skins
        if skins is None:
            key = (obj.name, "nominal")
        elif c.reality:
            key = (obj.name, "real")
        elif not c.randomise:
            key = (obj.name, c.model)
        else:
            uv, x = skins.sample(c.model, True, self.np_random)
            return GS.hand_model(obj, SK.dynamics(x), uv=uv), x
        if key not in self._models:
            if skins is None:
                self._models[key] = (GS.hand_model(obj), None)
            elif c.reality:
                self._models[key] = (GS.hand_model(obj, S.Dynamics.from_matrix(skins.real_dynamics),
                                                   uv=skins.real_uv), None)
            else:
                uv, x = skins.sample(c.model, False, self.np_random)
                self._models[key] = (GS.hand_model(obj, SK.dynamics(x), uv=uv), x)
        return self._models[key]

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        rng = self.np_random
        name = (options or {}).get("object") or self.cfg.objects[int(rng.integers(len(self.cfg.objects)))]
        obj = GS.get_object(name)
        model, self._x = self._scene(obj)
        st = G.setup(obj, self.ep, rng, model=model)
        self.model, self.data, self.layout, self.setup_ = model, st.data, st.layout, st
        self.cost = GraspCost(st.layout, st.hand0, st.object_true, taxel_scale=self.cfg.taxel_scale)
        self.readout = ([SK.RealReadout(self.observer.skins, rng) for _ in range(2)] if self.cfg.reality else None)
        self.object_name, self.t, self.z = name, 0, []
        self.open_ctrl = st.data.ctrl[3:].copy()  # the open posture the ungrasp bit returns to
        f = self._frame()
        self.frames = deque([f] * self.cfg.history, maxlen=self.cfg.history)
        return self.observer.stack(list(self.frames), st.object_seen), {"object": name}

    def _frame(self) -> np.ndarray:
        state = G.observe(self.model, self.data, self.layout)
        return self.observer.frame(state, self.setup_.object_seen, self._x, self.readout, self.np_random)

    def step(self, action):
        a = np.clip(np.asarray(action, float), self.action_space.low, self.action_space.high)
        ctrl = a[:-1].copy()
        if self.cfg.action_frame == "seen":
            ctrl[:2] += self.setup_.object_seen[:2]
        elif self.cfg.action_frame != "world":
            ctrl += reference(G.observe(self.model, self.data, self.layout), self.setup_.hand0[2], self.cfg.action_frame)
        ctrl = np.clip(ctrl, *self.model.actuator_ctrlrange.T)
        if a[-1] > 0.5:
            ctrl[3:] = self.open_ctrl
        sens = advance(self.model, self.data, ctrl, self.ep.substeps)
        self.z.append(sens[:, self.layout.obj][:, 2])
        self.t += 1
        r = float(reward(self.cost(None, sens[-1])))
        self.frames.append(self._frame())
        obs = self.observer.stack(list(self.frames), self.setup_.object_seen)
        truncated = self.t >= self.ep.steps
        z = np.concatenate(self.z)
        z0 = self.setup_.object_true[2]
        info = {"object": self.object_name, "max_lift": float(z.max() - z0),
                "success": bool(truncated and G.success(z, z0, GS.TIMESTEP, self.ep.lift, self.ep.hold))}
        return obs, r, False, truncated, info


def default_config() -> GraspEnvConfig:
    """Nominal taxels and raw touch, no files: what the registry's smoke test runs."""
    return GraspEnvConfig(episode={"duration": 0.4, "hold": 0.2})


register(EnvEntry(ENV_ID, "grasp", default_config, GraspEnv))
