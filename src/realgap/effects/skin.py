"""Sensor effects of a tactile skin: what a taxel sheet's read-out adds to the touch force.

Each factory builds one catalogue entry acting on one signal group of taxel channels laid out on
a rows × cols grid (channel index = row * cols + col). The transforms work on arrays whose last
two axes are (time, channel) and treat any leading axes as separate indentations: a running
maximum or a filter restarts with each one. Every effect is off at its nominal value and its
response is first-order in its parameter there (a saturation is given by its inverse, a lag by
its time constant in a backward-Euler filter), so a finite-difference screen sees it from "off".
"""

from __future__ import annotations

import numpy as np
from scipy.signal import lfilter

from realgap.effects.base import Effect, Param


def neighbours(rows: int, cols: int) -> np.ndarray:
    """(n, n) 0/1 matrix of the 4-neighbours on the grid (row-major channel order)."""
    n = rows * cols
    A = np.zeros((n, n))
    for r in range(rows):
        for c in range(cols):
            i = r * cols + c
            for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                if 0 <= r + dr < rows and 0 <= c + dc < cols:
                    A[i, (r + dr) * cols + c + dc] = 1.0
    return A


def readout_scale(name: str, group: str, spread: float) -> Effect:
    """One conversion factor of the whole sheet (counts per newton, or a model's calibration)."""

    def transform(sig, v, dt):
        return {**sig, group: sig[group] * float(v["scale"][0])}

    return Effect(name, "one read-out factor of the whole sheet: response = scale * signal",
                  (Param("scale", "1", (1.0,), 1e-3, 1e6, spread=spread),), transform=transform,
                  notes="a skin that reports counts: set the spec's mean to its counts per newton, the std with it")


def saturation(name: str, group: str, spread: float) -> Effect:
    """Piezoresistive compression of large forces: (1 - exp(-a x)) / a, a = 1/F_s (0: linear)."""

    def transform(sig, v, dt):
        a = float(v["inverse"][0])
        x = sig[group]
        y = x if a <= 0 else -np.expm1(-a * np.maximum(x, 0.0)) / a + np.minimum(x, 0.0)
        return {**sig, group: y}

    return Effect(name, "every taxel saturates: response (1 - exp(-a F)) / a of the force F, a = 1/F_s",
                  (Param("inverse", "1/N", (0.0,), 0.0, 100.0, spread=spread),), transform=transform,
                  notes="given as the inverse of the saturation force, so 0 is a linear read-out")


def crosstalk(name: str, group: str, rows: int, cols: int, spread: float) -> Effect:
    """Each taxel also reads a share k of its 4 neighbours' signals (shared electrodes, leakage)."""
    A = neighbours(rows, cols)

    def transform(sig, v, dt):
        x = sig[group]
        return {**sig, group: x + float(v["share"][0]) * (x @ A.T)}

    return Effect(name, "each taxel reads a share k of its four neighbours' signals: y_i = x_i + k sum_j x_j",
                  (Param("share", "1", (0.0,), 0.0, 0.5, spread=spread),), transform=transform)


def per_taxel_gain(name: str, group: str, labels: tuple[str, ...], spread: float) -> Effect:
    def transform(sig, v, dt):
        return {**sig, group: sig[group] * v["gain"]}

    n = len(labels)
    return Effect(name, "every taxel has its own read-out gain: y_i = g_i x_i",
                  (Param("gain", "1", (1.0,) * n, 0.2, 5.0, n, labels, spread=spread),), transform=transform)


def hysteresis(name: str, group: str, spread: float) -> Effect:
    """Unloading reads above loading: y = x + h (M - x), M the running maximum within the indentation."""

    def transform(sig, v, dt):
        x = sig[group]
        peak = np.maximum.accumulate(x, axis=-2)
        return {**sig, group: x + float(v["share"][0]) * (peak - x)}

    return Effect(name, "hysteresis of the elastomer: while unloading a taxel reads a share h of its lost "
                  "signal above the loading curve", (Param("share", "1", (0.0,), 0.0, 1.0, spread=spread),),
                  transform=transform, notes="the running maximum restarts with each indentation")


def lag(name: str, group: str, spread: float) -> Effect:
    """First-order read-out lag tau y' + y = x (backward Euler at the sample rate; 0: none)."""

    def transform(sig, v, dt):
        tau = float(v["tau"][0])
        if tau <= 0:
            return sig
        p = tau / (tau + dt)
        x = sig[group]
        # the filter starts settled on each indentation's first sample
        zi = (p * x[..., :1, :])
        y, _ = lfilter([1.0 - p], [1.0, -p], x, axis=-2, zi=zi)
        return {**sig, group: y}

    return Effect(name, "first-order lag of the read-out: tau dy/dt + y = x",
                  (Param("tau", "s", (0.0,), 0.0, 0.1, spread=spread),), transform=transform)
