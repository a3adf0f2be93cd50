"""DROID's cost (thesis Eq. 5.1): torque discrepancy to every real trial, plus a grasp-loss penalty."""

from __future__ import annotations

import numpy as np

LOST_DISTANCE = 0.03  # m between the held knob and the grip site that counts as the grasp lost


def rmse_to_trials(sim: np.ndarray, real: np.ndarray) -> np.ndarray:
    """RMSE over time and channels between each simulation (B,T,C) and each trial (N,T,C): (B,N)."""
    B, N = sim.shape[0], real.shape[0]
    s = sim.reshape(B, -1)
    r = real.reshape(N, -1)
    sq = (s**2).sum(1)[:, None] - 2.0 * s @ r.T + (r**2).sum(1)[None, :]
    return np.sqrt(np.clip(sq, 0.0, None) / s.shape[1])


def grasp_phase(gripper_cmd: np.ndarray) -> np.ndarray:
    """Samples where the fingers are commanded closed on the knob."""
    lo, hi = float(gripper_cmd.min()), float(gripper_cmd.max())
    if hi - lo < 1e-3:  # never opened and closed: no grasp to lose
        return np.zeros(len(gripper_cmd), bool)
    return gripper_cmd <= lo + 0.1 * (hi - lo)


def lost_mask(knob_offset: np.ndarray, phase: np.ndarray, distance: float) -> np.ndarray:
    """Per simulation and sample (B, T): the fingers closed and the knob more than `distance` [m]
    from the grip site (the one definition of a lost grasp)."""
    return phase[None] & (np.linalg.norm(knob_offset, axis=-1) > distance)


def lost_grasp(knob_offset: np.ndarray, phase: np.ndarray, distance: float) -> np.ndarray:
    """Per simulation (B,), whether the knob left the grip site by more than `distance` [m]."""
    return lost_mask(knob_offset, phase, distance).any(axis=1)


def droid_cost(sig: dict[str, np.ndarray], tau_real: np.ndarray, phase: np.ndarray,
               penalty: float = 10.0, lost_distance: float = LOST_DISTANCE, fit: str = "tau") -> tuple[np.ndarray, np.ndarray]:
    """J(phi) per simulation: mean RMSE of the fitted group (joint torques, N·m) to the real trials,
    + `penalty` if the grasp was lost (the task's `grip_penalty` term: `phase` not all False)."""
    lost = lost_grasp(sig["knob_offset"], phase, lost_distance) if phase.any() else np.zeros(len(sig[fit]), bool)
    return rmse_to_trials(sig[fit], tau_real).mean(axis=1) + penalty * lost, lost
