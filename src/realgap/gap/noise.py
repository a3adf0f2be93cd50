"""The measurement noise floor: the error a perfect model would still show.

Two estimators, one entry point (`noise_floor_of`):

* `trial_spread` (N >= 2 repeated trials): the spread between the trials about their mean,
  exactly `realgap.gap.sensitivity.noise_floor` (so results on repeated-trial files do not move);
* `high_pass` (one trial, or trials that are different motions concatenated): the noise is read
  off the signal itself. A smooth motion's torque is band-limited and sensor noise is white, so
  the part of each sample that its neighbours cannot predict is noise. Each sample is predicted
  by the cubic through its two neighbours on either side, at their actual times (so irregular
  sampling, gaps and trials logged at different rates are handled exactly); the prediction error
  e_k has variance sigma^2 (1 + |w_k|^2), w_k the four interpolation weights, plus the signal's
  fourth derivative times dt^4 (1e-4 of the torque scale at 200 Hz here). Sparse broadband events (friction steps
  at velocity reversals, collisions, dropouts) are left out by a 5-sigma clip around the
  median-absolute-deviation scale, and the floor is the RMS of the rest, to compare with RMSEs.

`rel_error` is the relative standard error of the estimate: from the chi-square count for the
spread, from the scatter of the estimate over contiguous blocks of the log for `high_pass`
(which also catches a drifting noise level or signal leaking into the estimate).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from realgap.gap.sensitivity import noise_floor as spread  # the repeated-trial estimate, unchanged

MAX_SPAN = 6.0  # a prediction's 5 samples may span at most this many local steps (else a gap: skipped)
LOCAL = 16  # steps either side of a sample that its local step is the median of
CLIP = 5.0  # |e| beyond this many robust sigmas is an event, not noise
BLOCKS = 8  # contiguous blocks for the standard error of the high-pass estimate
WHITE_TOL = 1.25  # estimates at full and half rate further apart than this: the noise is not white


@dataclass(frozen=True)
class NoiseFloor:
    sigma: float  # pooled over channels (RMS), the unit of the signal
    method: str  # "trial_spread" or "high_pass"
    rel_error: float  # relative standard error of sigma
    per_channel: tuple[float, ...] = ()
    samples: int = 0  # samples the estimate rests on (per channel)
    cross_check: float | None = None  # the high-pass estimate too, when the spread is used
    notes: list[str] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {"sigma": self.sigma, "method": self.method, "rel_error": self.rel_error,
                "per_channel": list(self.per_channel), "samples": self.samples, "cross_check": self.cross_check,
                "notes": list(self.notes)}

    def text(self, unit: str = "") -> str:
        how = {"trial_spread": "spread between repeated trials",
               "high_pass": "unpredictable high-frequency part of the signal (no repeated trials)"}[self.method]
        return f"noise floor {self.sigma:.4f} {unit} ± {self.rel_error:.0%} ({how})".replace("  ", " ")


def local_step(t: np.ndarray, half: int = LOCAL) -> np.ndarray:
    """(T,) median of the 2*half time steps around each sample: the sampling interval of that
    stretch of the record. Trials laid end to end may be logged at different rates, so a gap is
    judged against its own stretch; on a uniform record this is the one step everywhere."""
    steps = np.diff(t)
    if len(steps) <= 2 * half:
        return np.full(len(t), np.median(steps) if len(steps) else np.nan)
    win = np.lib.stride_tricks.sliding_window_view(np.pad(steps, half, mode="edge"), 2 * half)
    return np.median(win, axis=1)


def _predictions(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Normalised leave-one-out cubic prediction errors (K, C) and the sample index of each (K,)."""
    T = len(t)
    if T < 5:
        return np.zeros((0, y.shape[1])), np.zeros(0, int)
    k = np.arange(2, T - 2)
    offs = np.array([-2, -1, 1, 2])
    tau = t[k[:, None] + offs] - t[k, None]  # (K, 4) neighbour times relative to the sample
    ok = (np.diff(t)[k - 2] > 0) & (tau[:, -1] - tau[:, 0] <= MAX_SPAN * local_step(t)[k])
    k, tau = k[ok], tau[ok]
    # Lagrange weights of the cubic through the 4 neighbours, evaluated at the sample's time
    w = np.ones_like(tau)
    for j in range(4):
        for i in range(4):
            if i != j:
                w[:, j] *= -tau[:, i] / (tau[:, j] - tau[:, i])
    pred = np.einsum("kj,kjc->kc", w, y[k[:, None] + offs])
    e = (y[k] - pred) / np.sqrt(1.0 + (w**2).sum(axis=1))[:, None]
    return e, k


def _clipped_rms(e: np.ndarray) -> np.ndarray:
    """Per column RMS of e after dropping |e| > CLIP robust sigmas (the clip loses 6e-7 of a Gaussian)."""
    mad = 1.4826 * np.median(np.abs(e), axis=0)
    keep = np.abs(e) <= CLIP * np.where(mad > 0, mad, np.inf)
    return np.sqrt((e**2 * keep).sum(axis=0) / np.maximum(keep.sum(axis=0), 1))


def high_pass(y: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, float, int]:
    """Per-channel noise std of one record (T, C) at times t: (sigma per channel, rel. error, samples)."""
    e, _ = _predictions(np.asarray(t, float), np.asarray(y, float))
    if len(e) < 2 * BLOCKS:
        return np.full(y.shape[1], np.nan), float("nan"), len(e)
    per = _clipped_rms(e)
    blocks = [float(np.sqrt((_clipped_rms(b) ** 2).mean())) for b in np.array_split(e, BLOCKS)]
    rel = float(np.std(blocks, ddof=1) / np.mean(blocks) / np.sqrt(BLOCKS)) if np.mean(blocks) > 0 else float("nan")
    return per, rel, len(e)


def noise_floor_of(y: np.ndarray, t: np.ndarray, repeated: bool = True) -> NoiseFloor:
    """The noise floor of the fitted signal y (N trials, T, C) on the comparison's time grid t (T,).

    N >= 2 trials that repeat one motion (`repeated`): their spread, cross-checked against the
    high-pass estimate. Otherwise the high-pass estimate of each trial, pooled.
    """
    y = np.asarray(y, float)
    if y.ndim != 3:
        raise ValueError(f"noise floor: expected signals shaped (trials, samples, channels), got {y.shape}")
    N, T, C = y.shape
    per_trial = [high_pass(y[i], t) for i in range(N)]
    n = sum(p[2] for p in per_trial)
    good = [p[0] ** 2 for p in per_trial if np.all(np.isfinite(p[0]))]
    hp = np.sqrt(np.mean(good, axis=0)) if good else np.full(C, np.nan)
    hp_sigma = float(np.sqrt(np.mean(hp**2)))
    rels = np.array([p[1] for p in per_trial])
    hp_rel = float(np.sqrt(np.nansum(rels**2)) / max(1, np.isfinite(rels).sum())) if np.isfinite(rels).any() \
        else float("nan")
    if N >= 2 and repeated:
        dev = y - y.mean(axis=0, keepdims=True)
        per = np.sqrt((dev**2).sum(axis=(0, 1)) / ((N - 1) * T))
        dof = (N - 1) * T * C
        return NoiseFloor(spread(y), "trial_spread", float(1.0 / np.sqrt(2 * dof)), tuple(per.tolist()), T,
                          cross_check=hp_sigma)
    notes = []
    if not np.isfinite(hp_sigma):
        notes.append(f"too few evenly spaced samples ({n}) for a high-pass noise estimate")
    else:
        # white noise reads the same at half the rate; filtered (coloured) sensor noise reads
        # larger, and then the floor above is an underestimate of what a comparison sees
        half = [high_pass(y[i, ::2], t[::2])[0] for i in range(N)]
        half = [h**2 for h in half if np.all(np.isfinite(h))]
        ratio = float(np.sqrt(np.mean(half)) / hp_sigma) if half and hp_sigma > 0 else 1.0
        if not 1 / WHITE_TOL <= ratio <= WHITE_TOL:
            notes.append(f"the noise does not look white: read at half the sample rate it is {ratio:.2f}x as large "
                         "(a filtered sensor, or signal above the noise); treat the floor as approximate")
    return NoiseFloor(hp_sigma, "high_pass", hp_rel, tuple(hp.tolist()), n, notes=notes)
