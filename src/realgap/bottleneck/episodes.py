"""Exploration, demonstration and execution episodes, a batch of episodes at a time.

Exploration ("wiggling"), one of two motions per task (`wiggle_mode`), each step to a random point
within `wiggle` of the start pose s (reached above the vision estimate x0):

* "press": lift to s's height, move over the point, press down to `press` below x0.
* "slide": the thesis's wiggle, a lateral motion in contact. The tool is first lowered onto the
  object at s (a guarded touch, which finds the surface), then every step slides it to the next
  point `slide_depth` below that surface. A sliding peg sweeps a band of the plate rather than a
  point and drops into the hole when it passes over it (a press only finds the hole when it lands
  within the clearance); once in, it stays, held against the hole's wall. A touch that lands in
  the hole is not stopped by the surface; it is redone `touch_retry` off (on the plate), or every
  slide would run as deep as the hole let the touch go, deeper than any slide in the training data.

The observation is taken at the end of the step, held one more segment so the contact has
settled: the tool pose relative to s and the wrist wrench tared in free space at s. The label is
the bottleneck relative to s.

Execution: lift, move over the estimate, descend onto it, replay the demonstration (stored in the
tool frame at the bottleneck, so it replays from any estimate).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from realgap.bottleneck.sim import Motion, Scene

REF_ROT = Rotation.from_quat([0, 1, 0, 0], scalar_first=True)  # the scenes' `ref_rot` site in the world
WIGGLE_MODES = {"press": 3, "slide": 1}  # waypoint segments of one exploration step before its hold


@dataclass(frozen=True)
class TaskConfig:
    """Geometry of one task's episodes (the `bottleneck.tasks.<name>` section of params.yaml)."""

    object: tuple  # nominal object position [m] (demonstration and training data)
    bottleneck: tuple  # the bottleneck relative to the object's target site [m]
    spread: float  # test objects are moved within +-spread in x and y [m]
    vision_error: float  # the start is within this distance of the bottleneck, above it [m]
    wiggle: float  # exploration points within +-wiggle of the start in x and y [m]
    lift: float  # the start is this far above x0; exploration lifts back to it [m]
    press: float  # each exploration step presses to this far below x0 [m]
    clearance: float  # radial tolerance of the task [m] (adaptive stopping threshold)
    demo: dict  # {"waypoints": [[x, y, z, yaw]...] in the tool frame, "arc": {...} or absent, "hold": steps}
    success: dict  # {"sensor", "index", "sign", "threshold"}: success when sign*sensor[index] >= threshold
    angle_sensor: str | None = None  # reported as the opening angle (degrees) when set
    wiggle_mode: str = "press"  # "press" or "slide" (see the module doc)
    slide_depth: float = 0.004  # "slide": the target this far below the touched surface [m]
    touch_retry: float = 0.0  # "slide": a touch nothing stopped (it fell into the hole) is redone this far off in x [m]

    @classmethod
    def from_params(cls, p: dict) -> "TaskConfig":
        fields = cls.__dataclass_fields__
        unknown = set(p) - set(fields)
        if unknown:
            raise KeyError(f"bottleneck task settings: unknown key(s) {sorted(unknown)}; expected {sorted(fields)}")
        cfg = cls(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in p.items()})
        for k in ("spread", "vision_error", "wiggle", "lift", "press", "clearance", "slide_depth", "touch_retry"):
            if not float(getattr(cfg, k)) >= 0:
                raise ValueError(f"bottleneck task settings: {k} = {getattr(cfg, k)!r}; expected a length >= 0 [m]")
        if cfg.wiggle_mode not in WIGGLE_MODES:
            raise ValueError(f"bottleneck task settings: wiggle_mode = {cfg.wiggle_mode!r}; expected one of "
                             f"{list(WIGGLE_MODES)}")
        return cfg

    def bottleneck_of(self, obj: np.ndarray) -> np.ndarray:
        return obj + np.asarray(self.bottleneck)


def sample_objects(cfg: TaskConfig, n: int, rng: np.random.Generator) -> np.ndarray:
    xy = rng.uniform(-cfg.spread, cfg.spread, size=(n, 2))
    return np.asarray(cfg.object) + np.c_[xy, np.zeros(n)]


def sample_starts(cfg: TaskConfig, b: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Vision starts: uniform in the upper half of a ball of radius vision_error around b."""
    n = len(b)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d[:, 2] = np.abs(d[:, 2])
    r = cfg.vision_error * rng.uniform(size=(n, 1)) ** (1 / 3)
    return b + r * d


def _with_yaw(p: np.ndarray, yaw: float | np.ndarray = 0.0) -> np.ndarray:
    return np.concatenate([p, np.broadcast_to(np.asarray(yaw, dtype=float), p.shape[:-1])[..., None]], axis=-1)


@dataclass
class Batch:
    """A batch of episodes in progress: simulator state, current targets, object, start pose."""

    state: np.ndarray  # (B, nstate)
    target: np.ndarray  # (B, 4): the last commanded target
    obj: np.ndarray  # (B, 3)
    start: np.ndarray | None = None  # (B, 3) measured tool position at the start pose s
    start_rot: Rotation | None = None
    tare: np.ndarray | None = None  # (B, 6) free-space wrench at s
    surface: np.ndarray | None = None  # (B,) tool height where the touch met the object ("slide")

    def take(self, idx) -> "Batch":
        pick = lambda a: None if a is None else a[idx]  # noqa: E731
        return Batch(self.state[idx], self.target[idx], self.obj[idx], pick(self.start), pick(self.start_rot),
                     pick(self.tare), pick(self.surface))


def go(scene: Scene, motion: Motion, batch: Batch, waypoints: np.ndarray) -> np.ndarray:
    """Move through (B, K, 4) waypoints; updates the batch and returns the sensordata (B, K*seg, ns)."""
    steps = motion.expand(batch.target, waypoints)
    batch.state, sens = scene.run(batch.state, steps, batch.obj)
    batch.target = waypoints[:, -1].copy()
    return sens


def begin(scene: Scene, motion: Motion, cfg: TaskConfig, obj: np.ndarray, x0: np.ndarray) -> Batch:
    """From home to the start pose s = x0 + lift (through the air), tared there."""
    n = len(obj)
    home = np.broadcast_to(_with_yaw(scene.home_tcp), (n, 4)).copy()
    batch = Batch(np.broadcast_to(scene.home, (n, scene.home.size)).copy(), home, obj)
    s = x0 + [0.0, 0.0, cfg.lift]
    high = np.maximum(s[:, 2], scene.home_tcp[2])
    wps = np.stack([_with_yaw(np.c_[s[:, :2], high]), _with_yaw(s), _with_yaw(s), _with_yaw(s)], axis=1)
    sens = go(scene, motion, batch, wps)
    last = sens[:, -1]
    batch.start, batch.tare = scene.tcp(last), scene.wrench(last)
    batch.start_rot = Rotation.from_quat(scene.sensor(last, "tcp_quat"), scalar_first=True)
    if cfg.wiggle_mode == "slide":  # the guarded touch: down at s until the object stops the tool
        down = _with_yaw(s - [0.0, 0.0, cfg.lift + cfg.press])
        sens = go(scene, motion, batch, np.stack([down, down], axis=1))
        touched = scene.tcp(sens[:, -1])
        batch.surface = touched[:, 2]
        if cfg.touch_retry > 0:
            _retouch(scene, motion, cfg, batch, s, down, touched)
    return batch


def unstopped(cfg: TaskConfig, surface: np.ndarray, commanded: np.ndarray) -> np.ndarray:
    """Touches that nothing stopped: the tool came closer to its commanded depth than half the
    least compression a surface leaves (the touch aims `press` below the vision estimate, which is
    at most `vision_error` above the surface: on the object the tool stays >= press - vision_error
    above its target, the impedance spring holding K times that)."""
    return surface - commanded < 0.5 * max(cfg.press - cfg.vision_error, 0.0)


def _retouch(scene: Scene, motion: Motion, cfg: TaskConfig, batch: Batch, s: np.ndarray, down: np.ndarray,
             touched: np.ndarray) -> None:
    """A touch that fell into the hole measured the hole's depth, not the surface, and every slide
    would then run that much deeper than the estimator's training data. Those episodes lift back to
    s and touch again `touch_retry` in x from where the peg fell in (the hole's axis is within the
    clearance of it, so the new touch is that far from the hole, on the plate); the others hold."""
    redo = unstopped(cfg, batch.surface, down[:, 2])
    if not redo.any():
        return
    over = np.c_[touched[:, :2] + [cfg.touch_retry, 0.0], s[:, 2]]
    hold = np.repeat(batch.target[:, None], 4, axis=1)
    touch = _with_yaw(over - [0.0, 0.0, cfg.lift + cfg.press])
    up = np.c_[touched[:, :2], s[:, 2]]
    retry = np.stack([_with_yaw(up), _with_yaw(over), touch, touch], axis=1)  # straight up out of the hole first
    sens = go(scene, motion, batch, np.where(redo[:, None, None], retry, hold))
    batch.surface = np.where(redo, scene.tcp(sens[:, -1])[:, 2], batch.surface)


def wiggle_waypoints(batch: Batch, cfg: TaskConfig, offsets: np.ndarray, hold: int = 0) -> np.ndarray:
    """(B, K, 2) x-y offsets from the start -> (B, (n + hold)K, 4) waypoints of the task's wiggle
    (n = WIGGLE_MODES[mode] segments), each step's last waypoint held `hold` more segments.
    "press": lift, traverse, press; "slide": one slide in contact."""
    s = batch.target if batch.start is None else batch.start
    sx = s[:, None, :2] + offsets
    if cfg.wiggle_mode == "slide":
        z = np.broadcast_to((batch.surface - cfg.slide_depth)[:, None], offsets.shape[:2])
        slide = np.concatenate([sx, z[..., None]], axis=-1)
        return _with_yaw(np.stack([slide] * (1 + hold), axis=2).reshape(len(s), -1, 3))
    z_hi = np.broadcast_to(s[:, None, 2], offsets.shape[:2])
    z_lo = z_hi - cfg.lift - cfg.press
    prev_xy = np.concatenate([batch.target[:, None, :2], sx[:, :-1]], axis=1)
    lift = np.concatenate([prev_xy, z_hi[..., None]], axis=-1)
    over = np.concatenate([sx, z_hi[..., None]], axis=-1)
    press = np.concatenate([sx, z_lo[..., None]], axis=-1)
    wps = np.stack([lift, over, press] + [press] * hold, axis=2).reshape(len(s), -1, 3)
    return _with_yaw(wps)


def step_seconds(cfg: TaskConfig, motion: Motion, timestep: float) -> float:
    """Duration of one exploration step."""
    return (WIGGLE_MODES[cfg.wiggle_mode] + motion.press_hold) * motion.segment * timestep


def observe(scene: Scene, batch: Batch, sens: np.ndarray) -> dict:
    """Observations at the given samples (B, K, ns): pose and rotation relative to s, tared wrench."""
    pose = scene.tcp(sens) - batch.start[:, None]
    q = scene.sensor(sens, "tcp_quat")
    rot = np.stack([(batch.start_rot.inv() * Rotation.from_quat(q[:, k], scalar_first=True)).as_rotvec()
                    for k in range(q.shape[1])], axis=1)
    wrench = scene.wrench(sens) - batch.tare[:, None]
    return {"pose": pose, "rot": rot, "wrench": wrench}


def explore(scene: Scene, motion: Motion, cfg: TaskConfig, batch: Batch, offsets: np.ndarray,
            keep_states: bool = False, choose=None) -> dict:
    """Run the wiggles (B, K, 2); observations (B, K, ...) and, if asked, the state after each.
    With `choose` (active probing), step k's offsets are choose(k, observations so far) -> (B, 2)
    instead of offsets[:, k]."""
    obs, states = [], []
    for k in range(offsets.shape[1]):  # one rollout per wiggle keeps the states small; 120 steps each
        off = offsets[:, k:k + 1] if choose is None else choose(k, obs)[:, None]
        sens = go(scene, motion, batch, wiggle_waypoints(batch, cfg, off, motion.press_hold))
        obs.append(observe(scene, batch, sens[:, -1:]))
        if keep_states:
            states.append((batch.state.copy(), batch.target.copy()))
    out = {key: np.concatenate([o[key] for o in obs], axis=1) for key in obs[0]}
    if keep_states:
        out["states"] = states
    return out


def random_offsets(cfg: TaskConfig, n: int, k: int, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(-cfg.wiggle, cfg.wiggle, size=(n, k, 2))


# ---- demonstration ---------------------------------------------------------------------------
def demo_waypoints(cfg: TaskConfig, b: np.ndarray) -> np.ndarray:
    """The scripted "kinesthetic" demonstration from bottleneck b (B, 3): (B, K, 4) waypoints."""
    rot0 = REF_ROT  # the tool frame at the bottleneck (straight down)
    wps = [np.asarray(w, dtype=float) for w in cfg.demo.get("waypoints", [])]
    out = [np.r_[rot0.apply(w[:3]), w[3]] for w in wps]
    arc = cfg.demo.get("arc")
    if arc:
        base = out[-1] if out else np.zeros(4)
        centre = np.r_[np.asarray(arc["centre"], dtype=float), 0.0]  # hinge axis (world x-y, relative to b)
        for a in np.linspace(0, float(arc["angle"]), int(arc["n"]) + 1)[1:]:
            r = Rotation.from_euler("z", float(arc["sign"]) * a)
            out.append(np.r_[centre + r.apply(base[:3] - centre), base[3] + float(arc["sign"]) * a])
    out += [out[-1]] * int(cfg.demo.get("hold", 2))
    rel = np.array(out)
    return np.concatenate([b[:, None] + rel[None, :, :3], np.broadcast_to(rel[None, :, 3:], (len(b), len(rel), 1))],
                          axis=-1)


def record_demo(scene: Scene, motion: Motion, cfg: TaskConfig, every: int) -> dict:
    """Demonstrate once at the nominal object, starting on the bottleneck: the tool pose and wrench
    relative to the start, every `every` physics steps, the pose in the tool frame."""
    obj = np.asarray(cfg.object, dtype=float)[None]
    b = cfg.bottleneck_of(obj)
    batch = begin(scene, motion, cfg, obj, b)
    onto = np.concatenate([_with_yaw(b)[:, None]] * 2, axis=1)
    go(scene, motion, batch, onto)
    sens = go(scene, motion, batch, demo_waypoints(cfg, b))[:, ::every]
    last_free = scene.tcp(sens[:, :1])[:, 0]
    rot = Rotation.from_quat(scene.sensor(sens[0], "tcp_quat"), scalar_first=True)
    rot0 = rot[0]
    tool0 = REF_ROT * rot0
    pose = tool0.inv().apply(scene.tcp(sens[0]) - last_free[0])
    rel_rot = (rot0.inv() * rot).as_rotvec()
    wrench = scene.wrench(sens[0]) - scene.wrench(sens[0, :1])
    out = {"pose": pose, "rot": rel_rot, "wrench": wrench, "dt": scene.model.opt.timestep * every,
           "success": success(cfg, scene, sens)[0], "bottleneck": b[0]}
    if cfg.angle_sensor:
        out["angle"] = float(np.degrees(scene.sensor(sens, cfg.angle_sensor)[0, :, 0].max()))
    return out


def replay_targets(demo: dict, est: np.ndarray, every_steps: int) -> np.ndarray:
    """The demonstration's tool-frame poses placed at the estimates (B, 3), resampled to physics
    steps: (B, n, 4); its yaw is the rotation about the tool axis (world -z)."""
    n = len(demo["pose"])
    t = np.arange(n) * every_steps
    ts = np.arange(t[-1] + 1)
    pose = np.stack([np.interp(ts, t, demo["pose"][:, i]) for i in range(3)], 1)
    yaw = -np.interp(ts, t, demo["rot"][:, 2])
    world = REF_ROT.apply(pose)
    return np.concatenate([est[:, None] + world[None], np.broadcast_to(yaw[None, :, None], (len(est), len(ts), 1))],
                          axis=-1)


def success(cfg: TaskConfig, scene: Scene, sens: np.ndarray) -> np.ndarray:
    s = cfg.success
    v = float(s["sign"]) * scene.sensor(sens, s["sensor"])[..., int(s["index"])]
    return v.max(axis=1) >= float(s["threshold"])


def execute(scene: Scene, motion: Motion, cfg: TaskConfig, batch: Batch, est: np.ndarray, demo: dict,
            every_steps: int) -> dict:
    """Move onto the estimates (B, 3) from above and replay the demonstration there."""
    n = len(est)
    hi = batch.start[:, 2] if batch.start is not None else batch.target[:, 2]
    hi = np.maximum(hi, est[:, 2] + cfg.lift)
    wps = np.stack([_with_yaw(np.c_[batch.target[:, :2], hi]), _with_yaw(np.c_[est[:, :2], hi]), _with_yaw(est),
                    _with_yaw(est)], axis=1)
    go(scene, motion, batch, wps)
    steps = replay_targets(demo, est, every_steps)
    batch.state, sens = scene.run(batch.state, steps, batch.obj)
    out = {"success": success(cfg, scene, sens), "distance": np.linalg.norm(est - cfg.bottleneck_of(batch.obj), axis=1),
           "path": est}
    if cfg.angle_sensor:
        out["angle"] = np.degrees(scene.sensor(sens, cfg.angle_sensor)[..., 0].max(axis=1))
    else:
        out["angle"] = np.full(n, np.nan)
    return out
