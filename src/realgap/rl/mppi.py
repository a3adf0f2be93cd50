"""Model predictive path integral control over batched MuJoCo rollouts (Williams et al., thesis §6.2.4).

Each planning step samples M action sequences of horizon N around the current plan, with noise
low-pass filtered along the horizon (a first-order AR filter: smooth sequences keep the stationary
spread σ), simulates all of them from the current full physics state in ONE `mujoco.rollout` call,
weights them by exp(−(C − C_min) / (λ · (C_max − C_min))) and averages them; the first action of
the average is applied and the plan, shifted by one step, warm-starts the next planning step. The
first sample is the current plan itself, so a plan is never replaced by worse samples alone.

The temperature is relative to the sample set's cost spread, so one λ serves costs of any scale.
Generic: the cost is a callable on the sampled trajectories; nothing here knows a task.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import mujoco
import numpy as np
from mujoco import rollout as _rollout

FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS

# cost(states (M, N, nstate), sensordata (M, N, nsensordata), actions (M, N, nu)) -> (M,) or (M, N)
Cost = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class MPPIConfig:
    samples: int = 16  # M
    horizon: int = 5  # N planning steps
    substeps: int = 40  # physics steps per planning step (the action is held)
    temperature: float = 0.1  # λ, as a fraction of the sample set's cost spread
    noise: float = 0.2  # σ of the sampled deviations, as a fraction of each action's half range
    smoothing: float = 0.6  # low-pass coefficient α in [0, 1): e_k = α e_{k-1} + sqrt(1 - α²) w_k
    nthread: int = 1  # rollout threads (results do not depend on it)
    seed: int = 0

    def __post_init__(self):
        for name in ("samples", "horizon", "substeps"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"MPPIConfig.{name} = {getattr(self, name)}: expected an integer >= 1")
        if self.samples < 2:
            raise ValueError("MPPIConfig.samples must be >= 2 (the current plan and at least one perturbation)")
        if not self.temperature > 0:
            raise ValueError(f"MPPIConfig.temperature = {self.temperature}: expected > 0")
        if not self.noise >= 0:
            raise ValueError(f"MPPIConfig.noise = {self.noise}: expected >= 0")
        if not 0 <= self.smoothing < 1:
            raise ValueError(f"MPPIConfig.smoothing = {self.smoothing}: expected in [0, 1)")

    @classmethod
    def from_params(cls, p) -> "MPPIConfig":
        keys = cls.__dataclass_fields__
        unknown = set(p) - set(keys)
        if unknown:
            raise ValueError(f"MPPI parameters: unknown {sorted(unknown)}; expected some of {', '.join(keys)}")
        types = {k: (int if keys[k].type in ("int", int) else float) for k in keys}
        return cls(**{k: types[k](v) for k, v in p.items()})


def get_state(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    state = np.empty(mujoco.mj_stateSize(model, FULL))
    mujoco.mj_getState(model, data, state, FULL)
    return state


class MPPI:
    """MPPI on `model` with action bounds from its actuators' ctrlrange and a trajectory cost."""

    def __init__(self, model: mujoco.MjModel, cost: Cost, config: MPPIConfig = MPPIConfig(),
                 nominal: np.ndarray | None = None, basis: np.ndarray | None = None):
        self.model, self.cost, self.cfg = model, cost, config
        # basis (nu, k): the noise is drawn in k directions of the action space (e.g. a hand's
        # flexion synergies) instead of in every actuator; None: every actuator independently
        self.basis = None if basis is None else np.asarray(basis, float)
        if self.basis is not None and (self.basis.ndim != 2 or self.basis.shape[0] != model.nu):
            raise ValueError(f"MPPI basis has shape {self.basis.shape}; expected ({model.nu}, k), one row per actuator")
        self.low, self.high = model.actuator_ctrlrange[:, 0].copy(), model.actuator_ctrlrange[:, 1].copy()
        if np.any(self.high <= self.low):
            raise ValueError("MPPI needs every actuator to have a ctrlrange (ctrllimited) with low < high")
        self.sigma = config.noise * (self.high - self.low) / 2
        self.rng = np.random.default_rng(config.seed)
        start = np.zeros(model.nu) if nominal is None else np.asarray(nominal, float)
        self.plan = np.tile(np.clip(start, self.low, self.high), (config.horizon, 1))
        self._pool = _rollout.Rollout(nthread=config.nthread)
        self._datas = [mujoco.MjData(model) for _ in range(max(1, config.nthread))]
        self.last_costs: np.ndarray | None = None

    def close(self) -> None:
        self._pool.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def samples(self) -> np.ndarray:
        """(M, N, nu) action sequences: the plan, then the plan plus low-pass-filtered noise."""
        c = self.cfg
        dims = self.model.nu if self.basis is None else self.basis.shape[1]
        w = self.rng.standard_normal((c.samples - 1, c.horizon, dims))
        a = c.smoothing
        e = np.empty_like(w)
        e[:, 0] = w[:, 0]
        for k in range(1, c.horizon):  # over the horizon's few knots, not over simulation steps
            e[:, k] = a * e[:, k - 1] + np.sqrt(1 - a * a) * w[:, k]
        if self.basis is not None:
            e = e @ self.basis.T
        seqs = self.plan[None] + e * self.sigma
        return np.clip(np.concatenate([self.plan[None], seqs]), self.low, self.high)

    def simulate(self, state: np.ndarray, seqs: np.ndarray, warmstart: np.ndarray | None = None):
        """All sequences from `state` in one batched rollout; -> states and sensordata at the end
        of each planning step, (M, N, ·)."""
        c = self.cfg
        control = np.repeat(seqs, c.substeps, axis=1)
        st, sens = self._pool.rollout(self.model, self._datas, state[None], control,
                                      initial_warmstart=None if warmstart is None else warmstart[None])
        k = slice(c.substeps - 1, None, c.substeps)
        return st[:, k], sens[:, k]

    def weights(self, costs: np.ndarray) -> np.ndarray:
        lo, spread = costs.min(), np.ptp(costs)
        w = np.exp(-(costs - lo) / (self.cfg.temperature * spread + 1e-12))
        return w / w.sum()

    def step(self, current: mujoco.MjData | np.ndarray) -> np.ndarray:
        """One planning step from the current physics (an MjData, or a full-physics state vector);
        returns the action to apply now and shifts the plan."""
        if isinstance(current, mujoco.MjData):
            state, warm = get_state(self.model, current), current.qacc_warmstart.copy()
        else:
            state, warm = np.asarray(current, float), None
        seqs = self.samples()
        st, sens = self.simulate(state, seqs, warm)
        costs = np.asarray(self.cost(st, sens, seqs), float)
        costs = costs.sum(axis=1) if costs.ndim == 2 else costs
        if costs.shape != (len(seqs),) or not np.all(np.isfinite(costs)):
            raise ValueError(f"MPPI cost: expected {len(seqs)} finite costs, got shape {costs.shape}")
        self.last_costs = costs
        best = np.einsum("m,mnu->nu", self.weights(costs), seqs)
        action = best[0].copy()
        self.plan = np.concatenate([best[1:], best[-1:]])
        return action


def advance(model: mujoco.MjModel, data: mujoco.MjData, action: np.ndarray, steps: int,
            pool: _rollout.Rollout | None = None) -> np.ndarray:
    """Hold `action` for `steps` physics steps (one rollout call, not a Python loop over steps),
    leave `data` at the end; -> the sensordata of every step, (steps, nsensordata)."""
    state = get_state(model, data)
    control = np.broadcast_to(np.asarray(action, float), (1, steps, model.nu))
    run = pool.rollout if pool is not None else _rollout.rollout
    st, sens = run(model, data, state[None], control, initial_warmstart=data.qacc_warmstart[None].copy())
    mujoco.mj_setState(model, data, st[0, -1], FULL)
    data.ctrl[:] = action
    mujoco.mj_forward(model, data)
    return sens[0]
