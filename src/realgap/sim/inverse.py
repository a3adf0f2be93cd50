"""Inverse dynamics of the arm at a measured free motion (task `arm`): the model torque of every
parameter sample, to compare with the measured joint torques.

Measured signals are prepared once (`arm_motion`):

1. q and dq of every trial are low-passed by a zero-phase Butterworth filter (`cutoff`), and ddq
   is the time derivative of the filtered dq (central differences);
2. `trim` seconds at each end are dropped, where the filter sees its own padding;
3. every k-th sample is kept so that about `rate` Hz remain (the filter already removed what
   would alias);
4. the model's input is the mean motion over the trials, which must repeat one excitation (the
   trials' spread is the noise floor, as in replay mode). tau is decimated without a low-pass:
   the spread between trials then measures the very noise the comparison sees, and Coulomb
   friction steps stay as sharp as the model's.

Then for each parameter sample, tau_model(t) = mj_inverse(q(t), dq(t), ddq(t)): mass matrix with
armature, Coriolis and gravity, minus passive forces (joint damping), plus Coulomb friction. One
pass over the time steps per model; the time steps are few after decimation (~1000 per trial).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from scipy import signal

from realgap.measurements import MeasurementError
from realgap.sim.replay import apply_sensor_effects, spec_models
from realgap.sim.scene import joint_addresses, load_model
from realgap.spec import ModelSpec
from realgap.tasks import get_task


@dataclass(frozen=True)
class FilterConfig:
    cutoff: float = 20.0  # Hz: low-pass of q and dq; above the excitation, below the noise
    order: int = 4  # of the Butterworth; run forwards and backwards (no phase lag)
    rate: float = 200.0  # Hz kept after filtering (10x the cutoff)
    trim: float = 0.1  # s dropped at each end of every trial
    friction_velocity: float = 0.002  # rad/s: Coulomb friction is frictionloss * tanh(dq / this)
    repeat_tol: float = 0.05  # a trial may deviate from the trials' mean motion by this share of its swing
    stiction_velocity: float = 0.05  # rad/s: samples where a joint moves slower are left out (see below)

    def __post_init__(self):
        for name in ("cutoff", "rate", "friction_velocity", "repeat_tol"):
            if not getattr(self, name) > 0:
                raise ValueError(f"inverse dynamics: {name} must be positive, got {getattr(self, name)}")
        if self.order < 1 or self.trim < 0:
            raise ValueError(f"inverse dynamics: need order >= 1 and trim >= 0, got {self.order}, {self.trim}")


@dataclass
class ArmMotion:
    """Measured motion and torques on the inverse-dynamics time grid."""

    t: np.ndarray  # (T,) s
    q: np.ndarray  # (T, n) rad, mean over trials of the filtered q: the model's input
    dq: np.ndarray  # (T, n) rad/s
    ddq: np.ndarray  # (T, n) rad/s^2
    coulomb: np.ndarray  # (T, 7) low-passed tanh(dq / friction_velocity): torque per N·m of friction loss
    tau: np.ndarray  # (N, T, 7) N·m measured in each trial
    q_trials: np.ndarray  # (N, T, 7) filtered q of each trial
    dq_trials: np.ndarray  # (N, T, 7)
    cfg: FilterConfig


def arm_motion(m, cfg: FilterConfig = FilterConfig(), where: str = "<measurements>") -> ArmMotion:
    """Filter, differentiate, trim and decimate a free-motion log (see the module docstring)."""
    rate = float(m.sample_rate)
    if cfg.cutoff >= 0.5 * rate:
        raise MeasurementError(where, f"sample rate {rate:g} Hz is too low for the {cfg.cutoff:g} Hz low-pass",
                               f"a sample rate above {2 * cfg.cutoff:g} Hz", "t")
    q, dq, tau = m.array("q"), m.array("dq"), m.array("tau")
    n_trim = int(math.ceil(cfg.trim * rate))
    step = max(1, int(round(rate / cfg.rate)))
    keep = np.arange(n_trim, q.shape[1] - n_trim, step)
    sos = signal.butter(cfg.order, cfg.cutoff, fs=rate, output="sos")
    pad = 3 * (2 * cfg.order + 1)  # sosfiltfilt's default edge padding
    if len(keep) < 3 or q.shape[1] <= pad:
        raise MeasurementError(where, f"trials of {q.shape[1]} samples are too short for filtering and "
                               f"trimming {cfg.trim:g} s at each end",
                               f"more than {max(2 * n_trim + 3 * step, pad + 1)} samples per trial", "t")
    q_f = signal.sosfiltfilt(sos, q, axis=1)
    dq_f = signal.sosfiltfilt(sos, dq, axis=1)
    ddq_f = np.gradient(dq_f, 1.0 / rate, axis=1)
    # At a velocity reversal friction steps and the acceleration steps back (the measured torque
    # stays smooth); the low-pass rounds the acceleration's step, so the friction signature gets
    # the same low-pass or their sum would show a spike.
    coulomb = signal.sosfiltfilt(sos, np.tanh(dq / cfg.friction_velocity), axis=1)
    q_f, dq_f, ddq_f, coulomb, tau = (a[:, keep] for a in (q_f, dq_f, ddq_f, coulomb, tau))
    # Near a velocity reversal a joint with Coulomb friction sticks: friction then holds whatever
    # the controller leaves over, a torque no function of (q, dq, ddq) gives. Friction
    # identification leaves those samples out; so does this comparison.
    moving = np.all(np.abs(dq_f.mean(0)) >= cfg.stiction_velocity, axis=1)
    keep, (q_f, dq_f, ddq_f, coulomb, tau) = keep[moving], (a[:, moving] for a in (q_f, dq_f, ddq_f, coulomb, tau))
    _check_repeats(q_f, cfg.repeat_tol, where)
    return ArmMotion(t=m.time()[keep], q=q_f.mean(0), dq=dq_f.mean(0), ddq=ddq_f.mean(0), coulomb=coulomb.mean(0),
                     tau=tau, q_trials=q_f, dq_trials=dq_f, cfg=cfg)


def _check_repeats(q: np.ndarray, tol: float, where: str) -> None:
    """Refuse trials that are different motions: the model torque is computed from their mean."""
    mean = q.mean(0)
    swing = float(np.sqrt(((mean - mean.mean(0)) ** 2).mean()))
    dev = np.sqrt(((q - mean) ** 2).mean(axis=(1, 2)))
    k = int(np.argmax(dev))
    if q.shape[0] > 1 and dev[k] > tol * swing:
        raise MeasurementError(
            where, f"trial {k} deviates from the trials' mean motion by {dev[k]:.3g} rad RMS "
            f"({dev[k] / swing:.0%} of the motion's {swing:.3g} rad RMS swing)",
            f"trials that repeat one excitation trajectory (within {tol:.0%}); put different trajectories "
            "in different files", "q")


class InverseDynamics:
    """Model torques at a measured arm motion for batches of free-parameter vectors.

    The same role as `Replayer` for compare, diagnose and identify: `simulate(X)` returns signal
    groups (B, T, channels) on the motion's time grid. Physics effects act through the MjModel
    (link and payload masses, armature, joint damping as a passive force in mj_inverse); Coulomb
    friction is added explicitly because MuJoCo's friction loss is a constraint force, found by
    the forward solver and not a function of the motion: constraints are off in the inverse
    model, and each joint gets frictionloss * tanh(dq / friction_velocity). Sensor effects
    transform the model torque as they do in replay.
    """

    def __init__(self, spec: ModelSpec, motion: ArmMotion, nthread: int | None = None):
        # nthread is accepted for the Replayer interface; the loop below holds the GIL anyway
        self.spec, self.motion = spec, motion
        self.task = get_task(spec.task)
        self.base = load_model(self.task)
        spec.apply(self.base)
        self.base.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        self.t = motion.t
        self.dt = float(np.median(np.diff(motion.t)))
        self._data = mujoco.MjData(self.base)
        self._scratch = mujoco.MjData(self.base)
        self._qpos, self._dofs = joint_addresses(self.base, self.task.joints)
        self.steps = 0  # inverse-dynamics evaluations so far

    def models(self, X: np.ndarray) -> list[mujoco.MjModel]:
        return spec_models(self.base, self.spec, X, self._scratch)

    def simulate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        X = np.atleast_2d(np.asarray(X, float))
        tau = np.stack([self._torque(m) for m in self.models(X)])
        self.steps += len(X) * len(self.t)
        B = len(X)
        sig = {"tau": tau, "q": np.broadcast_to(self.motion.q, (B, *self.motion.q.shape)),
               "dq": np.broadcast_to(self.motion.dq, (B, *self.motion.dq.shape))}
        if self.spec.sensor_effects():
            sig = apply_sensor_effects(self.spec, sig, X, self.dt)
        return sig

    def _torque(self, model: mujoco.MjModel) -> np.ndarray:
        d, mo = self._data, self.motion
        out = np.empty_like(mo.q)
        qa, da = self._qpos, self._dofs
        for k in range(len(out)):
            d.qpos[qa] = mo.q[k]
            d.qvel[da] = mo.dq[k]
            d.qacc[da] = mo.ddq[k]
            mujoco.mj_inverse(model, d)
            out[k] = d.qfrc_inverse[da]
        return out + model.dof_frictionloss[self._dofs] * mo.coulomb

    def close(self):
        pass
