"""Sim-vs-real comparison of taxel responses: baseline removal, normalisation, NRMSE.

Real and simulated responses have different units (counts vs newtons) and every real taxel its
own gain, so each channel is divided by its own maximum over the calibration indentations (the
normalisation of Eq. 6.1), for reality and for each model separately; the same divisors then
normalise any other indentation of the sheet (the held-out indenters). NRMSE over a set of
trials = ‖ŝ − r̂‖ / ‖r̂‖ over the samples of the channels a trial activates (in reality or in the
model: normalised peak above `active`). Channels no indenter touches hold only read-out noise,
the same for every model: counting them would dilute every difference between models.
"""

from __future__ import annotations

import numpy as np

from realgap.tactile import indentation as ind
from realgap.tactile import sensor as S


def baseline_free(responses: np.ndarray, samples: int) -> np.ndarray:
    """Subtract each trial's and taxel's baseline: the mean of its first samples, taken while
    the tip is still above the pad (the acquisition's offset at initialisation, thesis §6.2.1)."""
    if samples < 1 or samples >= responses.shape[1]:
        raise ValueError(f"tactile.evaluate.baseline_samples = {samples}: expected 1..{responses.shape[1] - 1}")
    return responses - responses[:, :samples].mean(axis=1, keepdims=True)


def targets(tips: np.ndarray, uv: np.ndarray, geo: S.Geometry = S.Geometry()) -> np.ndarray:
    """The taxel each trial presses: nearest (in sheet coordinates uv) to its deepest tip point."""
    h = np.linalg.norm(tips[..., [0, 2]] + [0, geo.radius], axis=-1)
    deep = tips[np.arange(len(tips)), np.argmin(h, axis=1)]
    d = np.linalg.norm(S.surface_uv(deep, geo)[:, None, :] - np.asarray(uv)[None], axis=-1)
    return np.argmin(d, axis=1)


def scales(calibration: np.ndarray) -> np.ndarray:
    """Per-channel divisors (72,) from calibration responses (n, T, 72)."""
    return np.maximum(calibration.max(axis=(0, 1)), 1e-12)


def nrmse(sim: np.ndarray, real: np.ndarray, sim_scale: np.ndarray, real_scale: np.ndarray,
          active: float = 0.05) -> float:
    s, r = sim / sim_scale, real / real_scale
    on = (np.maximum(s.max(axis=1), r.max(axis=1)) > active)[:, None, :]  # (trial, 1, channel)
    return float(np.linalg.norm((s - r) * on) / max(np.linalg.norm(r * on), 1e-12))


def simulate(uv: np.ndarray, dynamics: np.ndarray, tips: np.ndarray, indenters: list[str], profile: ind.Profile,
             geo: S.Geometry = S.Geometry(), threads: int = 1) -> np.ndarray:
    """Touch forces of a pad model (sheet coordinates uv, per-taxel dynamics (72, 5)) under trials."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(S.pad_xml(S.Dynamics.from_matrix(dynamics), uv, geo))
    return ind.simulate_pad(model, tips, indenters, profile, geo, threads)
