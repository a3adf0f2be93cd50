"""Inverse dynamics of the arm at a measured free motion (task `arm`): the model torque of every
parameter sample, to compare with the measured joint torques.

Measured signals are prepared once (`arm_motion`):

1. q and dq of every trial are low-passed by a zero-phase Butterworth filter (`cutoff`), and ddq
   is the time derivative of the filtered dq (central differences);
2. `trim` seconds at each end are dropped, where the filter sees its own padding;
3. every k-th sample is kept so that about `rate` Hz remain (the filter already removed what
   would alias);
4. trials that repeat one excitation (within `repeat_tol` of its swing): the model's input is
   their mean motion, and their spread is the noise floor, as in replay mode. tau is decimated
   without a low-pass: the spread between trials then measures the very noise the comparison
   sees, and Coulomb friction steps stay as sharp as the model's. One trial, or trials that are
   different motions: each trial is its own input, and the trials are laid end to end in time
   (`layout` "single" / "separate"; the noise floor then comes from `realgap.gap.noise`); trials
   of unequal length (and sample rate) always take this path, each filtered at its own rate;
5. an irregularly sampled log (a real robot's, typically) is resampled onto a uniform grid for
   the filter, and the filtered motion is read back at the measured samples' own times, so tau is
   never interpolated (`notes` says so).

Then for each parameter sample, tau_model(t) = mj_inverse(q(t), dq(t), ddq(t)): mass matrix with
armature, Coriolis and gravity, minus passive forces (joint damping), plus Coulomb friction. One
pass over the time steps per model; the time steps are few after decimation (~1000 per trial).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
from scipy import signal

from realgap.effects.inertia import pi_from_model
from realgap.measurements import MeasurementError
from realgap.sim.regressor import regressor
from realgap.sim.replay import apply_sensor_effects, spec_models
from realgap.sim.scene import joint_addresses, load_model
from realgap.spec import ModelSpec
from realgap.tasks import get_task


REGULAR_TOL = 1e-3  # a log whose time steps all lie within this share of the median step is regular


@dataclass(frozen=True)
class FilterConfig:
    cutoff: float = 20.0  # Hz: low-pass of q and dq; above the excitation, below the noise
    order: int = 4  # of the Butterworth; run forwards and backwards (no phase lag)
    rate: float = 200.0  # Hz kept after filtering (10x the cutoff)
    trim: float = 0.1  # s dropped at each end of every trial
    friction_velocity: float = 0.002  # rad/s: Coulomb friction is frictionloss * tanh(dq / this)
    repeat_tol: float = 0.05  # trials within this share of the motion's swing of their mean repeat one motion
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
    layout: str = "repeated"  # "repeated" (N trials of one motion), "single", "separate" (motions end to end)
    trial: np.ndarray | None = None  # (T,) trial of each sample when trials are laid end to end
    notes: list[str] = field(default_factory=list)  # what was done to the log, for the output
    cache: dict = field(default_factory=dict, repr=False)  # regressors by kinematic signature


def arm_motion(m, cfg: FilterConfig = FilterConfig(), where: str = "<measurements>") -> ArmMotion:
    """Filter, differentiate, trim and decimate a free-motion log (see the module docstring).

    Regularly sampled trials that repeat one motion (or one trial) take the mean-motion path;
    irregularly sampled logs and trials that are different motions take the per-trial path, and
    so do trials of unequal length (`_unequal_trials`).
    """
    if not m.equal_lengths:
        return _unequal_trials(m, cfg)
    rate = float(m.sample_rate)
    _check_rate(rate, cfg, where)
    q, dq, tau = m.array("q"), m.array("dq"), m.array("tau")
    t_all = m.array("t")[:, :, 0]
    sos = signal.butter(cfg.order, cfg.cutoff, fs=rate, output="sos")
    steps = np.diff(t_all, axis=1)
    med = float(np.median(steps)) if steps.size else 1.0 / rate
    if steps.size and np.abs(steps - med).max() > REGULAR_TOL * med:
        parts = [_irregular_trial(t_all[i], q[i], dq[i], tau[i], rate, sos, cfg, where) for i in range(len(q))]
        note = (f"irregular sampling (steps {steps.min() * 1e3:.3g}-{steps.max() * 1e3:.3g} ms, median "
                f"{med * 1e3:.3g} ms): q and dq were resampled by linear interpolation onto a uniform "
                f"{rate:g} Hz grid for the low-pass; the model is evaluated at the measured samples' own times "
                "(tau is not interpolated)")
        return _independent(parts, cfg, [note] + ([_SEPARATE] if len(parts) > 1 else []))
    n_trim = int(math.ceil(cfg.trim * rate))
    step = max(1, int(round(rate / cfg.rate)))
    keep = np.arange(n_trim, q.shape[1] - n_trim, step)
    _check_length(q.shape[1], keep, n_trim, step, cfg, where)
    q_f = signal.sosfiltfilt(sos, q, axis=1)
    dq_f = signal.sosfiltfilt(sos, dq, axis=1)
    ddq_f = np.gradient(dq_f, 1.0 / rate, axis=1)
    # At a velocity reversal friction steps and the acceleration steps back (the measured torque
    # stays smooth); the low-pass rounds the acceleration's step, so the friction signature gets
    # the same low-pass or their sum would show a spike.
    coulomb = signal.sosfiltfilt(sos, np.tanh(dq / cfg.friction_velocity), axis=1)
    q_f, dq_f, ddq_f, coulomb, tau = (a[:, keep] for a in (q_f, dq_f, ddq_f, coulomb, tau))
    if not _repeats(q_f, cfg.repeat_tol):
        parts = [(t_all[i][keep], q_f[i], dq_f[i], ddq_f[i], coulomb[i], tau[i]) for i in range(len(q_f))]
        return _independent(parts, cfg, [_SEPARATE])
    # Near a velocity reversal a joint with Coulomb friction sticks: friction then holds whatever
    # the controller leaves over, a torque no function of (q, dq, ddq) gives. Friction
    # identification leaves those samples out; so does this comparison.
    moving = not_stuck(dq_f.mean(0), cfg.stiction_velocity)
    keep, (q_f, dq_f, ddq_f, coulomb, tau) = keep[moving], (a[:, moving] for a in (q_f, dq_f, ddq_f, coulomb, tau))
    return ArmMotion(t=m.time()[keep], q=q_f.mean(0), dq=dq_f.mean(0), ddq=ddq_f.mean(0), coulomb=coulomb.mean(0),
                     tau=tau, q_trials=q_f, dq_trials=dq_f, cfg=cfg,
                     layout="repeated" if len(q_f) > 1 else "single")


def _check_rate(rate: float, cfg: FilterConfig, where: str) -> None:
    if not cfg.cutoff < 0.5 * rate:
        raise MeasurementError(where, f"sample rate {rate:g} Hz is too low for the {cfg.cutoff:g} Hz low-pass",
                               f"a sample rate above {2 * cfg.cutoff:g} Hz", "t")


def _unequal_trials(m, cfg: FilterConfig) -> ArmMotion:
    """Trials of different lengths (different excitations, from one file or several): each is its
    own motion, filtered at its own sample rate (1/median step of the trial, so files logged at
    different rates mix), through the irregular-trial path (on a regular trial its uniform grid is
    the samples themselves), and the trials are laid end to end. The rows each trial contributes
    are exactly those it would contribute alone."""
    t, q, dq, tau = (m.arrays(g) for g in ("t", "q", "dq", "tau"))
    parts, rates = [], []
    for k, tk in enumerate(a[:, 0] for a in t):
        where = m.trial_source(k)
        rate = 1.0 / float(np.median(np.diff(tk))) if len(tk) > 1 else float(m.sample_rate)
        _check_rate(rate, cfg, where)
        sos = signal.butter(cfg.order, cfg.cutoff, fs=rate, output="sos")
        parts.append(_irregular_trial(tk, q[k], dq[k], tau[k], rate, sos, cfg, where))
        rates.append(rate)
    lengths = ", ".join(f"{n}" for n in m.lengths[:6]) + (", ..." if m.n_trials > 6 else "")
    note = (f"trials of unequal length ({lengths} samples) at {min(rates):.4g}-{max(rates):.4g} Hz: each trial "
            "was low-passed at its own sample rate (q and dq linearly resampled onto a uniform grid at that rate "
            "first; tau is not interpolated)")
    return _independent(parts, cfg, [note, _SEPARATE])


def not_stuck(dq: np.ndarray, v: float) -> np.ndarray:
    """(T,) samples where every joint that moves at all moves faster than v. A joint held still
    through the whole trial (slower than v throughout) never sticks and unsticks, so it does not
    mask the others' samples."""
    held = np.all(np.abs(dq) < v, axis=0)
    return np.all((np.abs(dq) >= v) | held, axis=1)


_SEPARATE = ("trials that are different motions: inverse dynamics of each trial at its own motion, concatenated "
             "in time; the noise floor comes from the signal itself, not from the trials' spread")


def _check_length(n: int, keep: np.ndarray, n_trim: int, step: int, cfg: FilterConfig, where: str) -> None:
    pad = 3 * (2 * cfg.order + 1)  # sosfiltfilt's default edge padding
    if len(keep) < 3 or n <= pad:
        raise MeasurementError(where, f"trials of {n} samples are too short for filtering and "
                               f"trimming {cfg.trim:g} s at each end",
                               f"more than {max(2 * n_trim + 3 * step, pad + 1)} samples per trial", "t")


def _irregular_trial(t, q, dq, tau, rate, sos, cfg: FilterConfig, where: str):
    """One irregularly sampled trial: q and dq interpolated onto a uniform grid at `rate` for the
    low-pass (a Butterworth assumes uniform steps), the filtered signals read back at every k-th
    measured sample; tau stays as measured, so its noise stays white and its timing exact."""
    # (the 1e-9: a regular trial's last sample lies on the grid despite rounding)
    tu = t[0] + np.arange(int(math.floor((t[-1] - t[0]) * rate + 1e-9)) + 1) / rate

    def on_grid(x):
        return np.stack([np.interp(tu, t, x[:, j]) for j in range(x.shape[1])], axis=1)

    step = max(1, int(round(rate / cfg.rate)))
    inside = np.flatnonzero((t >= t[0] + cfg.trim) & (t <= t[-1] - cfg.trim))
    keep = inside[::step]
    _check_length(len(tu), keep, int(math.ceil(cfg.trim * rate)), step, cfg, where)
    dq_u = on_grid(dq)
    q_f = signal.sosfiltfilt(sos, on_grid(q), axis=0)
    dq_f = signal.sosfiltfilt(sos, dq_u, axis=0)
    ddq_f = np.gradient(dq_f, 1.0 / rate, axis=0)
    coulomb = signal.sosfiltfilt(sos, np.tanh(dq_u / cfg.friction_velocity), axis=0)

    def back(x):  # the filtered signals are band-limited far below the grid rate: linear is exact enough
        return np.stack([np.interp(t[keep], tu, x[:, j]) for j in range(x.shape[1])], axis=1)

    return (t[keep], back(q_f), back(dq_f), back(ddq_f), back(coulomb), tau[keep])


TRIAL_GAP = 1.0  # s: trials laid end to end in the comparison's time start at least this far apart


def _independent(parts, cfg: FilterConfig, notes: list[str]) -> ArmMotion:
    """Per-trial motions (t, q, dq, ddq, coulomb, tau), each without its stuck samples, end to end."""
    out, shift_end, trial = [], -np.inf, []
    for i, (t, *arrays) in enumerate(parts):
        moving = not_stuck(arrays[1], cfg.stiction_velocity)
        t = t[moving]
        if len(t) and t[0] < shift_end + TRIAL_GAP:  # keep the file's own times where they already follow
            t = t + (shift_end + TRIAL_GAP - t[0])
        shift_end = t[-1] if len(t) else shift_end
        out.append([t] + [a[moving] for a in arrays])
        trial.append(np.full(len(t), i))
    t, q, dq, ddq, coulomb, tau = (np.concatenate(a) for a in zip(*out))
    return ArmMotion(t=t, q=q, dq=dq, ddq=ddq, coulomb=coulomb, tau=tau[None], q_trials=q[None],
                     dq_trials=dq[None], cfg=cfg, layout="separate" if len(parts) > 1 else "single",
                     trial=np.concatenate(trial), notes=notes)


def _repeats(q: np.ndarray, tol: float) -> bool:
    """Whether the trials repeat one motion: each within `tol` of the motion's RMS swing from the mean."""
    if q.shape[0] < 2:
        return True
    mean = q.mean(0)
    swing = float(np.sqrt(((mean - mean.mean(0)) ** 2).mean()))
    dev = np.sqrt(((q - mean) ** 2).mean(axis=(1, 2)))
    return bool(dev.max() <= tol * swing)


# Model fields the regressor path does not read: a model differing from the base in any of them
# (a spring, a moved joint) gets the plain mj_inverse pass.
KINEMATIC_FIELDS = ("body_pos", "body_quat", "body_parentid", "jnt_axis", "jnt_pos", "jnt_stiffness", "qpos_spring",
                    "body_gravcomp")


class InverseDynamics:
    """Model torques at a measured arm motion for batches of free-parameter vectors.

    The same role as `Replayer` for compare, diagnose and identify: `simulate(X)` returns signal
    groups (B, T, channels) on the motion's time grid. Physics effects act through the MjModel
    (link and payload masses, link inertia, armature, joint damping as a passive force in
    mj_inverse); Coulomb friction is added explicitly because MuJoCo's friction loss is a
    constraint force, found by the forward solver and not a function of the motion: constraints
    are off in the inverse model, and each joint gets frictionloss * tanh(dq / friction_velocity).
    Sensor effects transform the model torque as they do in replay.

    The torque is linear in every body's inertial parameters (`realgap.sim.regressor`): the
    regressor Y is built once per motion and kinematic tree, and a model is then one matrix
    product, tau = Y pi(model) + armature ddq + damping dq + friction. Models whose kinematics or
    other fields differ from the base take the plain per-sample mj_inverse pass (and the base
    itself is checked against it on a few samples).
    """

    def __init__(self, spec: ModelSpec, motion: ArmMotion, nthread: int | None = None):
        # nthread is accepted for the Replayer interface; the work is one matrix product per batch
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
        self.bodies = np.arange(1, self.base.nbody)  # the regressor's bodies, in model order
        self.steps = 0  # inverse-dynamics evaluations so far
        self._kin = {f: np.array(getattr(self.base, f)) for f in KINEMATIC_FIELDS}
        self._fast = self._check_regressor()

    @property
    def Y(self) -> np.ndarray:
        """(T, joints, bodies, 10) inverse-dynamics regressor at the motion (cached on it)."""
        key = b"".join(self._kin[f].tobytes() for f in KINEMATIC_FIELDS[:5]) + self.base.opt.gravity.tobytes()
        if key not in self.motion.cache:
            mo = self.motion
            self.motion.cache[key] = regressor(self.base, self._qpos, self._dofs, mo.q, mo.dq, mo.ddq, self.task.joints)
        return self.motion.cache[key]

    def _check_regressor(self, n: int = 16) -> bool:
        """Whether the regressor reproduces mj_inverse for the base model (n samples spread over the motion)."""
        idx = np.linspace(0, len(self.t) - 1, min(n, len(self.t))).astype(int)
        ref = self._loop(self.base, idx)
        fast = self._linear([self.base])[0, idx]
        return bool(np.abs(fast - ref).max() <= 1e-8 * max(1.0, float(np.abs(ref).max())))

    def models(self, X: np.ndarray) -> list[mujoco.MjModel]:
        return spec_models(self.base, self.spec, X, self._scratch)

    def simulate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        X = np.atleast_2d(np.asarray(X, float))
        models = self.models(X)
        fast = [self._fast and all(np.array_equal(getattr(m, f), v) for f, v in self._kin.items()) for m in models]
        tau = np.empty((len(X), *self.motion.q.shape))
        if any(fast):
            tau[np.flatnonzero(fast)] = self._linear([m for m, f in zip(models, fast) if f])
        for k in np.flatnonzero(~np.array(fast)):
            tau[k] = self._loop(models[k])
        self.steps += len(X) * len(self.t)
        B = len(X)
        sig = {"tau": tau, "q": np.broadcast_to(self.motion.q, (B, *self.motion.q.shape)),
               "dq": np.broadcast_to(self.motion.dq, (B, *self.motion.dq.shape))}
        if self.spec.sensor_effects():
            sig = apply_sensor_effects(self.spec, sig, X, self.dt)
        return sig

    def _linear(self, models: list[mujoco.MjModel]) -> np.ndarray:
        """(B, T, joints) torques of models that share the base's kinematics: one matrix product."""
        mo, da = self.motion, self._dofs
        Y = self.Y
        pi = np.stack([pi_from_model(m, self.bodies).reshape(-1) for m in models])  # (B, bodies * 10)
        tau = (Y.reshape(-1, pi.shape[1]) @ pi.T).T.reshape(len(models), *Y.shape[:2])
        field = lambda name: np.stack([getattr(m, name)[da] for m in models])[:, None]  # noqa: E731
        return (tau + field("dof_armature") * mo.ddq + field("dof_damping") * mo.dq
                + field("dof_frictionloss") * mo.coulomb)

    def _loop(self, model: mujoco.MjModel, idx: np.ndarray | None = None) -> np.ndarray:
        """mj_inverse sample by sample (at `idx`, default all): the reference the regressor is checked against."""
        d, mo = self._data, self.motion
        idx = np.arange(len(mo.q)) if idx is None else idx
        out = np.empty((len(idx), mo.q.shape[1]))
        qa, da = self._qpos, self._dofs
        for i, k in enumerate(idx):
            d.qpos[qa] = mo.q[k]
            d.qvel[da] = mo.dq[k]
            d.qacc[da] = mo.ddq[k]
            mujoco.mj_inverse(model, d)
            out[i] = d.qfrc_inverse[da]
        return out + model.dof_frictionloss[self._dofs] * mo.coulomb[idx]

    def close(self):
        pass
