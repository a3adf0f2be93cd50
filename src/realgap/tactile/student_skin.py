"""The skins the student's environments put on the hand, and how a skin's touch forces become the
policy's tactile observation (thesis §6.2.3, §6.3.2).

Three skins, all arrays in one file (`Skins`, written by `tactile-train`):

* **hand-calibrated** (`init`): taxels on the drawing's grid, dynamics μ_init; randomised, each
  parameter of every taxel log-normal in Ω_init (clipped to the prior's bounds); the signal is the
  bare touch force.
* **calibrated** (`calibrated`): the kinematically calibrated positions, dynamics μ*; randomised,
  drawn from Ω* (the identified log-normal posterior of every taxel); the signal goes through each
  taxel's identified read-out saturation.
* **reality** (the stand-in's hidden sheet, `tactile.reality`): true positions and dynamics, and
  the piezoresistive read-out in counts with per-taxel gain, baseline and noise. Both fingertips
  wear a sheet like the one identified (the stand-in has one hidden sheet).

A frame is what the encoders were trained on: each channel divided by its calibration scale (its
maximum over the small-sphere calibration indentations, `tactile.evaluate.scales`), the scale of
the model the frame comes from; a real frame has its baseline removed first, the baseline being
estimated at the episode's start before any contact (thesis: "a baseline value is acquired during
initialisation").
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from realgap.io import atomic_path
from realgap.tactile import sensor as S

MODELS = ("init", "calibrated")


@dataclass(frozen=True)
class Skins:
    grid_uv: np.ndarray  # (72, 2)
    init_mean: np.ndarray  # (6,) μ_init (dynamics, then read-out saturation)
    init_log_std: np.ndarray  # (6,) Ω_init's log-normal spreads
    lower: np.ndarray  # (6,) the prior's bounds (a draw is clipped to them)
    upper: np.ndarray
    cal_uv: np.ndarray  # (72, 2) calibrated positions
    cal_mean: np.ndarray  # (72, 6) μ*
    cal_log_mean: np.ndarray  # (72, 6) log-mean of Ω*
    cal_chol: np.ndarray  # (72, 6, 6) Cholesky factor of Ω*'s log covariance
    scale_init: np.ndarray  # (72,) calibration scales of each model's signal, and of reality's counts
    scale_cal: np.ndarray
    scale_real: np.ndarray
    real_uv: np.ndarray  # the hidden sheet (the "real" skin)
    real_dynamics: np.ndarray  # (72, 5)
    real_gain: np.ndarray
    real_baseline: np.ndarray
    real_saturation: float
    real_noise: float

    def save(self, path: Path) -> Path:
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as f:
                np.savez_compressed(f, **{k.name: np.asarray(getattr(self, k.name)) for k in fields(self)})
        return Path(path)

    @classmethod
    def load(cls, path: Path) -> "Skins":
        with np.load(path) as d:
            missing = [k.name for k in fields(cls) if k.name not in d.files]
            if missing:
                raise ValueError(f"{path}: missing arrays {missing}; expected a skins file of tactile-train")
            vals = {k.name: d[k.name] for k in fields(cls)}
        return cls(**{**vals, "real_saturation": float(vals["real_saturation"]), "real_noise": float(vals["real_noise"])})

    # ---- the physics of a skin -------------------------------------------------------------
    def sample(self, model: str, randomise: bool, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """A model's skin for one episode: sheet coordinates (72, 2) and per-taxel parameters (72, 6)."""
        if model == "init":
            uv, x = self.grid_uv, np.tile(self.init_mean, (S.N_TAXELS, 1))
            if randomise:
                x = np.clip(x * np.exp(self.init_log_std * rng.standard_normal(x.shape)), self.lower, self.upper)
        elif model == "calibrated":
            uv, x = self.cal_uv, self.cal_mean
            if randomise:
                z = rng.standard_normal(x.shape)
                x = np.clip(np.exp(self.cal_log_mean + np.einsum("kij,kj->ki", self.cal_chol, z)), self.lower, self.upper)
        else:
            raise ValueError(f"skin model {model!r}; expected one of {', '.join(MODELS)}")
        return uv, x

    def scale(self, model: str) -> np.ndarray:
        return {"init": self.scale_init, "calibrated": self.scale_cal}[model]


def dynamics(x: np.ndarray) -> S.Dynamics:
    return S.Dynamics.from_matrix(np.asarray(x)[:, :len(S.PARAMS)])


def model_frames(force: np.ndarray, model: str, x: np.ndarray, skins: Skins) -> np.ndarray:
    """A simulated skin's frames (..., 72) from touch forces: the model's read-out, its scale."""
    sig = force if model == "init" else S.saturating(force, x[:, len(S.PARAMS)])
    return sig / skins.scale(model)


class RealReadout:
    """The stand-in's acquisition on one fingertip: counts from forces, the baseline acquired at
    initialisation, frames by reality's calibration scale."""

    def __init__(self, skins: Skins, rng: np.random.Generator, init_samples: int = 3):
        self.skins, self.rng = skins, rng
        self.baseline = self.counts(np.zeros((init_samples, S.N_TAXELS))).mean(axis=0)

    def counts(self, force: np.ndarray) -> np.ndarray:
        s = self.skins
        current = s.real_gain * S.saturating(force, s.real_saturation)
        return current + s.real_baseline + self.rng.normal(0.0, s.real_noise, np.shape(force))

    def frames(self, force: np.ndarray) -> np.ndarray:
        return (self.counts(force) - self.baseline) / self.skins.scale_real
