"""Simulated novice demonstrations of one stitch, and reading/writing them as measurement files.

The ideal stitch (mandrel/slot frame, metres): from a start pose above and beside the slot,
approach the slot, pierce and pass the needle (a short tangential stroke while the device turns
about its axis), and return towards the start. A novice's demonstration departs from it in
documented, seeded ways (`NoviceConfig`): a detour (a smooth sideways bulge of the path), jerks
(sudden short hand movements that relax back), pauses, uneven speed (a random monotone time warp), an unsteady hand (slow wander),
start and end poses that differ,
marker noise (< 1 mm) and a mandrel that sits elsewhere in the camera's view each time and drifts
slightly while the demonstrator works.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.interpolate import PchipInterpolator
from scipy.ndimage import gaussian_filter1d
from scipy.spatial.transform import Rotation

from realgap.measurements import Measurements, read_measurements, write_measurements
from realgap.tasks.sewing import DEVICE_POS, DEVICE_ROT, MANDREL_POS, MANDREL_ROT, TASK

# Key poses of the ideal stitch in the slot frame: position [m], device rotation vector [rad].
# The device frame's z points away from the mandrel; its tip (the needle) points along -z.
KEY_POS = np.array([[-0.030, 0.070, 0.075],   # start
                    [-0.010, 0.025, 0.030],   # approach
                    [0.000, 0.006, 0.004],    # at the slot, needle about to pierce
                    [0.000, -0.006, 0.003],   # needle passed
                    [0.008, 0.030, 0.040],    # withdraw
                    [-0.015, 0.080, 0.070]])  # back near the start
KEY_ROT = np.array([[0.20, -0.10, 0.00], [0.15, -0.05, 0.10], [0.10, 0.00, 0.30],
                    [0.10, 0.00, 0.90], [0.15, -0.05, 0.60], [0.20, -0.10, 0.05]])
KEY_PHASE = np.array([0.0, 0.30, 0.45, 0.60, 0.75, 1.0])  # fraction of the demonstration's time


@dataclass(frozen=True)
class NoviceConfig:
    """params.yaml `sewing.demos`: how many demonstrations and how imperfect they are."""

    n_demos: int = 13
    n_novices: int = 5
    rate: float = 20.0  # Hz, the stereo tracker's
    min_steps: int = 87
    max_steps: int = 163  # lengths spread between these (mean ~120)
    detour: tuple = (0.010, 0.035)  # bulge amplitude range [m]; a novice's skill scales it
    jerks: tuple = (1, 4)  # jerks per demonstration (inclusive range)
    jerk_size: float = 0.012  # [m], each jerk's peak displacement
    pauses: tuple = (0, 3)  # pauses per demonstration
    pause_steps: tuple = (4, 12)
    wander: float = 0.004  # [m] std of the slow (~1 Hz) wandering of an unsteady hand
    start_spread: float = 0.004  # [m] std of where each demonstration starts and ends
    speed_unevenness: float = 0.5  # std of the log speed of the random time warp
    marker_noise: float = 3e-4  # [m] std; the tracker's error is below 1 mm
    rot_noise: float = 5e-3  # [rad] std
    mandrel_offset: float = 0.03  # [m] std of where the mandrel sits in the camera frame
    mandrel_tilt: float = 0.08  # [rad] std of its rotation
    mandrel_drift: float = 0.002  # [m] slow drift of the mandrel during one demonstration

    @classmethod
    def from_params(cls, d) -> "NoviceConfig":
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"params.yaml: field 'sewing.demos.{unknown[0]}': unknown; expected one of "
                             f"{', '.join(sorted(known))}")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in d.items()})

    def __post_init__(self):
        if not (1 <= self.n_novices <= self.n_demos and 3 <= self.min_steps <= self.max_steps):
            raise ValueError("params.yaml: sewing.demos: need 1 <= n_novices <= n_demos and 3 <= min_steps <= max_steps")
        if not self.marker_noise < 1e-3:
            raise ValueError("params.yaml: field 'sewing.demos.marker_noise': expected < 0.001 m (the tracker's error)")


# Camera frame: the mandrel ~0.5 m in front of the stereo camera.
CAMERA_MANDREL = (np.array([0.05, -0.02, 0.50]), np.array([2.2, 0.0, 0.1]))


def ideal(phase: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ideal stitch at phases in [0, 1]: positions (n, 3) and rotation vectors (n, 3)."""
    pos = PchipInterpolator(KEY_PHASE, KEY_POS)(phase)
    rot = PchipInterpolator(KEY_PHASE, KEY_ROT)(phase)
    return pos, rot


def _lengths(cfg: NoviceConfig, rng) -> np.ndarray:
    # Spread over [min, max] with a skew that puts the mean near 120 steps for 87..163.
    q = np.linspace(0.0, 1.0, cfg.n_demos) ** 1.25
    return rng.permutation(np.round(cfg.min_steps + (cfg.max_steps - cfg.min_steps) * q).astype(int))


def one_demo(n: int, skill: float, cfg: NoviceConfig, rng) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One demonstration of n samples by a novice of `skill` in (0, 1] (1: fewest imperfections).

    Returns device position, device rotation (slot frame) and the mandrel's position, rotation
    (camera frame), each (n, 3).
    """
    u = np.linspace(0.0, 1.0, n)
    # uneven speed: the phase advances at a random positive speed, smooth over ~10 samples
    speed = np.exp(cfg.speed_unevenness * np.convolve(rng.standard_normal(n + 9), np.ones(10) / np.sqrt(10), "valid"))
    phase = np.concatenate([[0.0], np.cumsum(speed[1:])])
    phase /= phase[-1]
    # pauses: the phase stands still for a few samples (the rest of the motion is squeezed)
    for _ in range(rng.integers(cfg.pauses[0], cfg.pauses[1] + 1)):
        k, m = rng.integers(5, n - 5), rng.integers(cfg.pause_steps[0], cfg.pause_steps[1] + 1)
        held = np.concatenate([phase[:k], np.full(m, phase[k]), phase[k:]])
        phase = np.interp(np.linspace(0, 1, n), np.linspace(0, 1, len(held)), held)
    pos, rot = ideal(phase)
    # detour: a smooth bulge perpendicular to the path, in the approach or the return
    centre = rng.choice([rng.uniform(0.08, 0.28), rng.uniform(0.72, 0.92)])
    width = rng.uniform(0.06, 0.12)
    amp = rng.uniform(*cfg.detour) * (1.5 - skill)
    direction = rng.standard_normal(3)
    tangent = np.gradient(pos, axis=0)[int(centre * (n - 1))]
    direction -= direction @ tangent / (tangent @ tangent + 1e-12) * tangent
    pos = pos + amp * np.exp(-0.5 * ((phase - centre) / width) ** 2)[:, None] * direction / np.linalg.norm(direction)
    # wander: band-limited noise (Gaussian-filtered, ~0.3 s correlation) that vanishes at the ends
    wob = gaussian_filter1d(rng.standard_normal((n, 3)), 6.0, axis=0)
    wob /= wob.std(0) + 1e-12
    pos = pos + cfg.wander * (1.5 - skill) * np.sin(np.pi * u)[:, None] ** 0.5 * wob
    # where this demonstration starts and ends
    pos = pos + cfg.start_spread * ((1 - u)[:, None] * rng.standard_normal(3) + u[:, None] * rng.standard_normal(3))
    # jerks: a sudden displacement that the hand takes back over a few samples
    for _ in range(rng.integers(cfg.jerks[0], cfg.jerks[1] + 1)):
        k = rng.integers(3, n - 8)
        d = rng.standard_normal(3)
        bump = np.zeros(n)
        bump[k:k + 6] = [1.0, 0.8, 0.55, 0.3, 0.12, 0.03][: len(bump[k:k + 6])]
        pos = pos + cfg.jerk_size * (1.5 - skill) * bump[:, None] * d / np.linalg.norm(d)
    # the mandrel: somewhere in view, drifting slowly
    m_pos = CAMERA_MANDREL[0] + cfg.mandrel_offset * rng.standard_normal(3)
    m_rot = CAMERA_MANDREL[1] + cfg.mandrel_tilt * rng.standard_normal(3)
    drift = cfg.mandrel_drift * np.outer(u, rng.standard_normal(3))
    return pos, rot, m_pos + drift, np.tile(m_rot, (n, 1))


def generate(cfg: NoviceConfig, seed: int) -> list[pd.DataFrame]:
    """`cfg.n_demos` demonstrations as measurement tables (camera frame), novices in turn."""
    rng = np.random.default_rng(seed)
    skills = np.linspace(0.3, 1.0, cfg.n_novices)[rng.permutation(cfg.n_novices)]
    out = []
    for i, n in enumerate(_lengths(cfg, rng)):
        pos, rot, m_pos, m_rot = one_demo(int(n), float(skills[i % cfg.n_novices]), cfg, rng)
        r_cm = Rotation.from_rotvec(m_rot)
        d_pos = m_pos + r_cm.apply(pos) + cfg.marker_noise * rng.standard_normal((n, 3))
        d_rot = (r_cm * Rotation.from_rotvec(rot)).as_rotvec() + cfg.rot_noise * rng.standard_normal((n, 3))
        m_obs = m_pos + cfg.marker_noise * rng.standard_normal((n, 3))
        m_rot_obs = m_rot + cfg.rot_noise * rng.standard_normal((n, 3))
        df = pd.DataFrame(np.hstack([d_pos, d_rot, m_obs, m_rot_obs]),
                          columns=[*DEVICE_POS, *DEVICE_ROT, *MANDREL_POS, *MANDREL_ROT])
        df.insert(0, "trial", np.zeros(n, dtype=np.int64))
        df.insert(0, "t", np.arange(n) / cfg.rate)
        df.attrs["novice"] = i % cfg.n_novices
        out.append(df)
    return out


def write_demo(df: pd.DataFrame, path: Path, rate: float, info: dict | None = None) -> None:
    write_measurements(Measurements(df, task=TASK.name, source="sim:novice", sample_rate=rate,
                                    info=dict(info or {})), path)


def read_demo(path) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """One demonstration file (one trial): device pos, rot, mandrel pos, rot (camera frame), rate [Hz]."""
    m = read_measurements(path, task=TASK.name)
    if m.task != TASK.name:
        raise ValueError(f"{path}: task {m.task!r}; expected a '{TASK.name}' demonstration")
    if m.n_trials != 1:
        raise ValueError(f"{path}: {m.n_trials} trials; expected one demonstration per file")
    a = {g: m.array(g)[0] for g in ("device_pos", "device_rot", "mandrel_pos", "mandrel_rot")}
    return a["device_pos"], a["device_rot"], a["mandrel_pos"], a["mandrel_rot"], float(m.sample_rate)


def demo_files(folder) -> list[Path]:
    files = sorted(p for p in Path(folder).iterdir() if p.suffix.lower() in (".parquet", ".pq", ".csv"))
    if not files:
        raise FileNotFoundError(f"{folder}: no demonstration files (*.parquet, *.csv)")
    return files
