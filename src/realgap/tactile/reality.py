"""The reality stand-in of the tactile sheet: what a real skin differs from its model by.

* each taxel's hidden dynamics, spread around a sheet mean that is not the model's μ_init;
* a piezoresistive read-out: a current that saturates with force, G_i F_s (1 - exp(-F/F_s)),
  with a per-taxel gain G_i and baseline b_i, plus acquisition noise;
* the sheet glued onto the pad by hand: shifted, rotated and stretched in the pad surface, so
  the taxels are not where the drawing puts them (kinematic calibration finds them).

The same generator serves the probing of taxel positions (the robot touching rows 1, 5, 9, 12
with a spherical tip, several times each) and the indentations.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pandas as pd

from realgap.tactile import indentation as ind
from realgap.tactile import sensor as S


@dataclass(frozen=True)
class Sheet:
    """One hidden skin: true sheet coordinates, dynamics and read-out of every taxel."""

    uv: np.ndarray  # (72, 2)
    dynamics: np.ndarray  # (72, 5) in sensor.PARAMS order
    gain: np.ndarray  # (72,)
    baseline: np.ndarray  # (72,)
    saturation: float  # F_s [N]
    noise: float  # read-out noise std, counts

    def model(self, geo: S.Geometry = S.Geometry()) -> mujoco.MjModel:
        return mujoco.MjModel.from_xml_string(S.pad_xml(S.Dynamics.from_matrix(self.dynamics), self.uv, geo))

    def read_out(self, force: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Touch forces (..., 72) [N] -> acquisition counts."""
        current = self.gain * S.saturating(force, self.saturation)
        return current + self.baseline + rng.normal(0.0, self.noise, force.shape)

    def info(self) -> dict:
        """The hidden truth, for checks (stored in the files' metadata like droid's stand-in)."""
        return {"uv": self.uv.round(7).tolist(),
                "dynamics": {**{p: self.dynamics[:, i].tolist() for i, p in enumerate(S.PARAMS)},
                             "saturation": [self.saturation] * len(self.dynamics)}}


def misaligned_uv(p, geo: S.Geometry = S.Geometry()) -> np.ndarray:
    """The nominal grid moved as a hand-glued sheet: rotation, stretch and shift in the surface."""
    uv = S.grid_uv(geo)
    a = float(p["rotation"])
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return (uv * (1.0 + float(p["stretch"]))) @ rot.T + np.asarray(p["shift"], float)


def make_sheet(p, geo: S.Geometry = S.Geometry()) -> Sheet:
    """The hidden skin from the `tactile.reality` params (seeded)."""
    rng = np.random.default_rng(int(p["seed"]))
    mean = np.array([float(p["mean"][k]) for k in S.PARAMS])
    spread = np.array([float(p["spread"][k]) for k in S.PARAMS])
    n = S.N_TAXELS
    dyn = mean * np.exp(rng.normal(0.0, 1.0, (n, len(S.PARAMS))) * spread)  # log-normal, positive
    lo = 2.0 * geo.timestep  # MuJoCo's smallest usable contact time constant
    dyn[:, S.PARAMS.index("tc")] = np.maximum(dyn[:, S.PARAMS.index("tc")], 1.05 * lo)
    r = p["readout"]
    gain = float(r["gain"]) * np.exp(rng.normal(0.0, float(r["gain_spread"]), n))
    baseline = rng.uniform(0.0, float(r["baseline"]), n)
    return Sheet(misaligned_uv(p["misalignment"], geo), dyn, gain, baseline, float(r["saturation"]),
                 float(r["noise"]))


# ---- kinematic probing -----------------------------------------------------------------------
PROBE_COLUMNS = {"row": "1", "col": "1", "repeat": "1", "x": "m", "y": "m", "z": "m"}


def probe(sheet: Sheet, rows, repeats: int, noise: float, seed: int,
          geo: S.Geometry = S.Geometry()) -> pd.DataFrame:
    """Hand-guided touches of the taxels of `rows` (1-based), `repeats` each: pad-frame tip
    positions with the arm's measuring noise (std `noise` [m] per axis)."""
    rng = np.random.default_rng(seed)
    out = []
    for r in rows:
        idx = (int(r) - 1) * S.COLS + np.arange(S.COLS)
        pos, _ = S.surface_pose(sheet.uv[idx], geo)
        for k in range(repeats):
            xyz = pos + rng.normal(0.0, noise, pos.shape)
            out.append(pd.DataFrame({"row": int(r), "col": np.arange(S.COLS) + 1, "repeat": k,
                                     "x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2]}))
    return pd.concat(out, ignore_index=True)


# ---- indentations ----------------------------------------------------------------------------
def indent(sheet: Sheet, tips: np.ndarray, indenters: list[str], profile: ind.Profile, seed: int,
           geo: S.Geometry = S.Geometry(), threads: int = 1) -> np.ndarray:
    """Acquisition counts (n_trials, n_samples, 72) of the hidden skin under the given trials."""
    force = ind.simulate_pad(sheet.model(geo), tips, indenters, profile, geo, threads)
    return sheet.read_out(force, np.random.default_rng(seed))
