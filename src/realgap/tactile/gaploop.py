"""The gap loop on a skin: `compare` / `diagnose` / `identify` on indentation files (task `taxel`).

Comparison mode `indentation` (task taxel's `mode`): a file's trials are indentations; trials
with the same indenter and tip path are repetitions of one indentation. Every indentation is
simulated once on the pad scene (one `mujoco.rollout` call over all of them), the spec's sensor
effects (`realgap.effects.skin`) are applied to the touch forces, and the indentations are laid
end to end: the fitted group `taxel` is (repetitions, indentations × samples, 72), so the noise
floor is the spread between repetitions, as for the door's repeated demonstrations. Each trial's
baseline (the mean of its first samples, before contact) is removed from the measurements.

Sensor effects share the physics: rows of a batch that differ only in sensor elements cost no
simulation (the physics is cached per distinct physical row), so a diagnosis over the skin's
catalogue simulates the pad once.

The stand-in (`stand_in_plan`, task taxel's `command`): 4 indenters × 3 points of the sheet, 1 mm
deep, each indentation repeated `--trials` times on the hidden model (`realgap measure --task
taxel --effect taxel_crosstalk=0.08`).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np

from realgap.measurements import MeasurementError, Measurements
from realgap.sim.modes import Mode, Observed
from realgap.sim.scene import load_model
from realgap.spec import ModelSpec
from realgap.tactile import files
from realgap.tactile import indentation as ind
from realgap.tactile import sensor as S
from realgap.tasks import get_task

BASELINE_SAMPLES = 3  # samples before contact that give each trial's baseline (the tip starts above the pad)
GEO = S.Geometry()
FORCE_CACHE = 16  # pad simulations kept (oldest dropped): one per distinct physics and plan
_FORCES: dict[tuple, np.ndarray] = {}


@dataclass
class Plan:
    """Indentations to simulate: tips (n, T, 3) in the pad frame at the sample times, one indenter each."""

    tips: np.ndarray
    indenters: list[str]
    rate: float

    @property
    def t(self) -> np.ndarray:
        """Sample times of the indentations laid end to end (what one repetition of the plan records)."""
        return (np.arange(self.tips.shape[0] * self.tips.shape[1]) + 1) / self.rate

    @property
    def profile(self) -> ind.Profile:
        """The timing the simulation needs: the record's duration and sample rate."""
        return ind.Profile(duration=self.tips.shape[1] / self.rate, rate=self.rate)

    def measure_stand_in(self, spec: ModelSpec, noise: dict, n_trials: int, seed: int,
                         nthread: int | None = None) -> Measurements:
        """Reality: every indentation `n_trials` times in the hidden model, with read-out noise."""
        sim = Simulator(spec, self, nthread)
        resp = sim.responses(spec.mean())  # (n, T, 72), noise-free
        rng = np.random.default_rng(seed)
        R, n = int(n_trials), len(self.indenters)
        noisy = resp[None] + rng.normal(0.0, noise["taxel"], (R, *resp.shape))
        tips = np.broadcast_to(self.tips, (R, *self.tips.shape)).reshape(R * n, *self.tips.shape[1:])
        return files.indentation_measurements(tips, noisy.reshape(R * n, *resp.shape[1:]), self.indenters * R,
                                              self.rate, "sim-reality", {"trials": R * n, "repetitions": R})


def stand_in_plan(task=None, points: int = 3, seed: int = 0, depth: float = 1e-3) -> Plan:
    """The stand-in's indentations: every indenter at `points` random points of the inner sheet."""
    rng = np.random.default_rng([seed, 0x7A8E])
    uv = S.grid_uv(GEO)
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    inner = lo + 0.2 * (hi - lo), hi - 0.2 * (hi - lo)
    kinds = [k for k in S.INDENTERS for _ in range(points)]
    prof = ind.Profile()
    tips = ind.tip_paths(prof, rng.uniform(inner[0], inner[1], (len(kinds), 2)), np.full(len(kinds), depth), GEO)
    return Plan(tips, kinds, prof.rate)


class Simulator:
    """The pad under a plan's indentations for batches of the spec's free vectors (modes.Simulator)."""

    def __init__(self, spec: ModelSpec, plan: Plan, nthread: int | None = None):
        self.spec, self.plan = spec, plan
        self.task = get_task(spec.task)
        self.base = load_model(self.task)
        spec.apply(self.base)
        self.nthread = nthread or 2
        self.dt = 1.0 / plan.rate
        self.steps = 0
        free = spec.free
        sensor = {e.name for e in spec.sensor_effects()}
        self._phys = np.array([e.effect not in sensor for e in free], bool)
        # sensor effects in catalogue order, whatever order the spec lists them in: the catalogue
        # orders them as the signal meets them (saturation, hysteresis, lag, crosstalk, gains)
        order = [e.name for e in self.task.effects]
        self._sensors = sorted(spec.sensor_effects(), key=lambda e: order.index(e.name))
        p = plan
        self._plan_key = (p.tips.tobytes(), tuple(p.indenters), p.rate)

    def forces(self, x: np.ndarray) -> np.ndarray:
        """Touch forces (n, T, 72) of the physics at free vector x: cached per physical values and
        plan across simulators (compare and diagnose build several for one file)."""
        vals = self.spec.values(x)
        phys = tuple((e.name, tuple(np.concatenate([np.ravel(v) for v in vals[e.name].values()])))
                     for e in self.spec.physics_effects())
        key = (self.task.name, phys, self._plan_key)
        if key not in _FORCES:
            m = copy.copy(self.base)
            if self._phys.any():
                self.spec.apply(m, x)
                mujoco.mj_setConst(m, mujoco.MjData(m))
            p = self.plan
            _FORCES[key] = ind.simulate_pad(m, p.tips, p.indenters, p.profile, GEO, self.nthread)
            _FORCES[key].setflags(write=False)
            while len(_FORCES) > FORCE_CACHE:
                _FORCES.pop(next(iter(_FORCES)))
            nstep, _ = p.profile.steps(GEO)
            self.steps += len(p.tips) * nstep
        return _FORCES[key]

    def responses(self, x: np.ndarray) -> np.ndarray:
        """The read-out (n, T, 72) at free vector x: forces through the spec's sensor effects."""
        vals = self.spec.values(x)
        sig = {"taxel": self.forces(x)}
        for eff in self._sensors:
            sig = eff.transform(sig, vals[eff.name], self.dt)
        return sig["taxel"]

    def simulate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """{"taxel": (B, n·T, 72)}: every row's indentations laid end to end."""
        X = np.atleast_2d(np.asarray(X, float))
        out = np.stack([self.responses(x) for x in X])
        return {"taxel": out.reshape(len(X), -1, out.shape[-1])}

    def close(self) -> None:
        pass


class TaxelMode(Mode):
    """Indentation files: repetitions grouped, indentations laid end to end, baselines removed."""

    name = "indentation"

    def __init__(self, m, where: str = "<measurements>"):
        super().__init__(m, where)
        data = files.indentations_of(m, where)
        groups: dict[tuple, list[int]] = {}
        for k, (name, tip) in enumerate(zip(data.indenters, data.tips)):
            groups.setdefault((name, np.round(tip, 9).tobytes()), []).append(k)
        sizes = [len(v) for v in groups.values()]
        if len(set(sizes)) > 1:
            first = next(iter(groups.values()))
            other = next(v for v in groups.values() if len(v) != len(first))
            raise MeasurementError(where, f"indentation of trial {first[0]} is repeated {len(first)} times, that of "
                                   f"trial {other[0]} {len(other)} times",
                                   "every indentation (indenter and tip path) repeated equally often", "trial")
        reps = np.array(list(groups.values())).T  # (R, n indentations): trial index
        first = reps[0]
        self.plan = Plan(data.tips[first], [data.indenters[k] for k in first], data.rate)
        if BASELINE_SAMPLES >= data.responses.shape[1]:
            raise MeasurementError(where, f"trials of {data.responses.shape[1]} samples",
                                   f"more than {BASELINE_SAMPLES} samples per trial (the first give the baseline)", "t")
        resp = data.responses - data.responses[:, :BASELINE_SAMPLES].mean(axis=1, keepdims=True)
        R, n = reps.shape
        T = resp.shape[1]
        y = resp[reps].reshape(R, n * T, -1)
        self.observed = Observed(self.plan.t, {"taxel": y}, self.fit)

    def simulator(self, spec: ModelSpec, nthread: int | None = None) -> Simulator:
        self._check(spec)
        return Simulator(spec, self.plan, nthread)
