"""Model spec: a task's scene, the effects switched on, and each parameter's value or distribution.

YAML form (one file, or a section of params.yaml)::

    task: door
    effects:
      knob_mass: {mass: {mean: 0.199, std: 0.1}}       # free: identified
      hinge_spring:
        stiffness: {mean: 0.01, std: 0.005}
        rest_angle: {value: 0.0}                       # fixed
    covariance:                                        # optional, over the free elements
      names: [knob_mass.mass, hinge_spring.stiffness]
      matrix: [[0.01, 0.0], [0.0, 2.5e-05]]

A parameter left out of an effect keeps its nominal in the task's catalogue, fixed.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
import yaml

from realgap.effects import Effect
from realgap.tasks import Task, get_task


class SpecError(ValueError):
    """A model spec that cannot be used; the message names the file and the field."""

    def __init__(self, where: str, field_: str, problem: str):
        self.where, self.field = where, field_
        super().__init__(f"{where}: field '{field_}': {problem}")


@dataclass(frozen=True)
class Element:
    """One scalar parameter of the spec (an element of an effect's parameter)."""

    name: str  # e.g. joint_damping.damping[joint3]
    effect: str
    param: str
    index: int
    unit: str
    lower: float
    upper: float
    mean: float
    std: float
    free: bool
    smooth: bool = True  # see Param.smooth


@dataclass
class ModelSpec:
    task: str
    effects: dict[str, dict[str, dict]] = field(default_factory=dict)
    covariance: np.ndarray | None = None  # over free elements, in `free_names` order
    source: str = "<spec>"

    def __post_init__(self):
        self._validate()

    # ---- construction -------------------------------------------------------------------
    @classmethod
    def from_dict(cls, d: dict, source: str = "<spec>") -> "ModelSpec":
        if not isinstance(d, dict):
            raise SpecError(source, "<root>", f"expected a mapping with 'task' and 'effects', got {type(d).__name__}")
        unknown = set(d) - {"task", "effects", "covariance"}
        if unknown:
            raise SpecError(source, sorted(unknown)[0], "unknown key; expected task, effects, covariance")
        effects = d.get("effects") or {}
        if not isinstance(effects, dict):
            raise SpecError(source, "effects", "expected a mapping effect name -> parameters")
        spec = cls(task=d.get("task"), effects=copy.deepcopy(effects), source=source)
        cov = d.get("covariance")
        if cov is not None:
            spec.covariance = spec._parse_covariance(cov)
        return spec

    @classmethod
    def load(cls, path: str | Path, key: str | None = None) -> "ModelSpec":
        """Read a spec file; `key` selects a dotted section (e.g. `droid.model` of params.yaml)."""
        path = Path(path)
        if not path.exists():
            raise SpecError(str(path), "<file>", "file not found")
        try:
            d = yaml.safe_load(path.read_text())
        except yaml.YAMLError as exc:
            raise SpecError(str(path), "<file>", f"not valid YAML ({exc})") from None
        src = str(path)
        if key:
            for part in key.split("."):
                if not isinstance(d, dict) or part not in d:
                    raise SpecError(src, key, "section not found")
                d = d[part]
            src = f"{path}:{key}"
        return cls.from_dict(d, source=src)

    def to_dict(self) -> dict:
        d: dict = {"task": self.task, "effects": _plain(self.effects)}
        if self.covariance is not None:
            d["covariance"] = {"names": self.free_names, "matrix": _plain(self.covariance.tolist())}
        return d

    def save(self, path: str | Path) -> None:
        from realgap.io import atomic_write_text

        atomic_write_text(path, yaml.safe_dump(self.to_dict(), sort_keys=False))

    # ---- validation ---------------------------------------------------------------------
    @property
    def task_def(self) -> Task:
        return get_task(self.task)

    @property
    def catalogue(self) -> dict[str, Effect]:
        return self.task_def.catalogue

    def _validate(self):
        try:
            task = get_task(self.task)
        except KeyError as exc:
            raise SpecError(self.source, "task", exc.args[0]) from None
        for name, params in self.effects.items():
            try:
                eff = task.effect(name)
            except KeyError as exc:
                raise SpecError(self.source, f"effects.{name}", exc.args[0]) from None
            params = params or {}
            if not isinstance(params, dict):
                raise SpecError(self.source, f"effects.{name}", "expected a mapping parameter -> {mean, std} or {value}")
            for pname, entry in params.items():
                where = f"effects.{name}.{pname}"
                try:
                    p = eff.param(pname)
                except KeyError as exc:
                    raise SpecError(self.source, where, exc.args[0]) from None
                if not isinstance(entry, dict) or not (set(entry) <= {"value", "mean", "std"}):
                    raise SpecError(self.source, where, "expected {value: x} (fixed) or {mean: x, std: s} (identified)")
                if ("value" in entry) == ("mean" in entry):
                    raise SpecError(self.source, where, "give either 'value' (fixed) or 'mean' and 'std' (identified)")
                if "mean" in entry and "std" not in entry:
                    raise SpecError(self.source, where, "'mean' needs a 'std'")
                for k, v in entry.items():
                    arr = _as_vector(v, p.size)
                    if arr is None:
                        raise SpecError(self.source, f"{where}.{k}", f"expected a number or a list of {p.size} numbers")
                    if not np.all(np.isfinite(arr)):
                        raise SpecError(self.source, f"{where}.{k}", "expected finite numbers")
                    if k == "std" and np.any(arr < 0):
                        raise SpecError(self.source, f"{where}.std", "expected non-negative standard deviations")
                    if k in ("value", "mean") and (np.any(arr < p.lower) or np.any(arr > p.upper)):
                        raise SpecError(self.source, f"{where}.{k}",
                                        f"value {arr.tolist()} outside physical bounds [{p.lower}, {p.upper}] {p.unit}")

    def _parse_covariance(self, cov) -> np.ndarray:
        names = self.free_names
        if not isinstance(cov, dict) or "matrix" not in cov:
            raise SpecError(self.source, "covariance", "expected {names: [...], matrix: [[...]]}")
        if list(cov.get("names", names)) != names:
            raise SpecError(self.source, "covariance.names", f"expected the free elements in order: {names}")
        m = np.asarray(cov["matrix"], dtype=float)
        if m.shape != (len(names), len(names)):
            raise SpecError(self.source, "covariance.matrix", f"expected a {len(names)}x{len(names)} matrix, got {m.shape}")
        if not np.allclose(m, m.T) or np.any(np.linalg.eigvalsh(m) < -1e-12):
            raise SpecError(self.source, "covariance.matrix", "expected a symmetric positive semi-definite matrix")
        return m

    # ---- elements -----------------------------------------------------------------------
    def elements(self) -> list[Element]:
        out = []
        cat = self.catalogue
        for ename, params in self.effects.items():
            eff = cat[ename]
            params = params or {}
            for p in eff.params:
                entry = params.get(p.name, {"value": list(p.nominal)})
                free = "mean" in entry
                mean = _as_vector(entry["mean" if free else "value"], p.size)
                std = _as_vector(entry["std"], p.size) if free else np.zeros(p.size)
                for i, n in enumerate(p.element_names(ename)):
                    out.append(Element(n, ename, p.name, i, p.unit, p.lower, p.upper,
                                       float(mean[i]), float(std[i]), free and std[i] > 0, p.smooth))
        return out

    @property
    def free(self) -> list[Element]:
        return [e for e in self.elements() if e.free]

    @property
    def free_names(self) -> list[str]:
        return [e.name for e in self.free]

    def mean(self) -> np.ndarray:
        return np.array([e.mean for e in self.free])

    def std(self) -> np.ndarray:
        return np.array([e.std for e in self.free])

    def cov(self) -> np.ndarray:
        return self.covariance if self.covariance is not None else np.diag(self.std() ** 2)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        f = self.free
        return np.array([e.lower for e in f]), np.array([e.upper for e in f])

    # ---- values -------------------------------------------------------------------------
    def values(self, x: np.ndarray | None = None) -> dict[str, dict[str, np.ndarray]]:
        """Per effect and parameter, the values with free elements taken from `x` (default: mean)."""
        x = self.mean() if x is None else np.asarray(x, dtype=float)
        out: dict[str, dict[str, np.ndarray]] = {}
        k = 0
        cat = self.catalogue
        for e in self.elements():
            arr = out.setdefault(e.effect, {}).setdefault(e.param, np.zeros(cat[e.effect].param(e.param).size))
            if e.free:
                arr[e.index] = x[k]
                k += 1
            else:
                arr[e.index] = e.mean
        return out

    def physics_effects(self) -> list[Effect]:
        cat = self.catalogue
        return [cat[n] for n in self.effects if cat[n].kind == "physics"]

    def sensor_effects(self) -> list[Effect]:
        cat = self.catalogue
        return [cat[n] for n in self.effects if cat[n].kind == "sensor"]

    def apply(self, model: mujoco.MjModel, x: np.ndarray | None = None) -> None:
        """Write this spec's physics (free elements from `x`) into `model` in place."""
        vals = self.values(x)
        for eff in self.physics_effects():
            eff.apply(model, vals[eff.name])

    def sample(self, rng: np.random.Generator, n: int, max_tries: int = 100) -> np.ndarray:
        """Draw n free vectors from N(mean, cov), resampling those outside physical bounds."""
        lo, hi = self.bounds()
        mean, cov = self.mean(), self.cov()
        out = np.empty((n, len(mean)))
        todo = np.arange(n)
        for _ in range(max_tries):
            draw = rng.multivariate_normal(mean, cov, size=len(todo), method="eigh")
            ok = np.all((draw >= lo) & (draw <= hi), axis=1)
            out[todo[ok]] = draw[ok]
            todo = todo[~ok]
            if not len(todo):
                return out
        out[todo] = np.clip(rng.multivariate_normal(mean, cov, size=len(todo), method="eigh"), lo, hi)
        return out

    def sample_box(self, rng: np.random.Generator, n: int, k: float) -> np.ndarray:
        """Draw n free vectors uniformly over mean +- k std per element, within physical bounds:
        every value the distribution holds plausible, weighted alike. Where `sample` puts a tail
        at a few per cent, this puts it at its share of the box, so a policy that fails there shows."""
        lo, hi = self.bounds()
        mean, std = self.mean(), self.std()
        return rng.uniform(np.maximum(lo, mean - k * std), np.minimum(hi, mean + k * std), size=(n, len(mean)))

    def with_distribution(self, mean: np.ndarray, cov: np.ndarray) -> "ModelSpec":
        """Same effects, free elements replaced by N(mean, cov) (e.g. an identified Phi*)."""
        new = copy.deepcopy(self.effects)
        std = np.sqrt(np.clip(np.diag(cov), 0, None))
        for k, e in enumerate(self.free):
            entry = new[e.effect].setdefault(e.param, {})
            size = self.catalogue[e.effect].param(e.param).size
            for key in ("mean", "std"):
                cur = _as_vector(entry.get(key, 0.0), size).astype(float)
                cur[e.index] = (mean if key == "mean" else std)[k]
                entry[key] = cur.tolist() if size > 1 else float(cur[0])
        spec = ModelSpec(self.task, new, source=self.source)
        spec.covariance = np.asarray(cov, dtype=float)
        return spec

    def with_fixed(self, x: np.ndarray, keep=()) -> "ModelSpec":
        """Same effects, every free element fixed at `x` (a point model, e.g. mu_opt), except those
        whose indices are in `keep`: they stay free with their distribution."""
        new = copy.deepcopy(self.effects)
        for k, e in enumerate(self.free):
            if k in keep:
                continue
            entry = new[e.effect][e.param]
            size = self.catalogue[e.effect].param(e.param).size
            cur = _as_vector(entry.get("mean", entry.get("value")), size).astype(float)
            cur[e.index] = x[k]
            stds = _as_vector(entry.get("std", 0.0), size)
            stds = np.where(np.arange(size) == e.index, 0.0, stds)
            new[e.effect][e.param] = {"value": cur.tolist() if size > 1 else float(cur[0])} if not stds.any() else {
                "mean": cur.tolist() if size > 1 else float(cur[0]),
                "std": stds.tolist() if size > 1 else float(stds[0])}
        return ModelSpec(self.task, new, source=self.source)


def _as_vector(v, size: int) -> np.ndarray | None:
    try:
        arr = np.atleast_1d(np.asarray(v, dtype=float))
    except (TypeError, ValueError):
        return None
    if arr.ndim != 1:
        return None
    if arr.size == 1 and size > 1:
        arr = np.repeat(arr, size)
    return arr if arr.size == size else None


def _plain(obj):
    """numpy -> plain Python for YAML/JSON."""
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def plain_spec(task: str) -> ModelSpec:
    """The model a user starts from (`realgap spec --task T`): the task's plain scene with the
    parameters one would identify first; every other effect is off until the gap loop adds it."""
    try:
        t = get_task(task)
    except KeyError as exc:
        raise SpecError("<default>", "task", exc.args[0]) from None
    return ModelSpec(t.name, copy.deepcopy(t.plain), source=f"plain:{t.name}")


def add_effect(spec: ModelSpec, name: str) -> ModelSpec:
    """The spec with effect `name` switched on: parameters with a catalogue spread are free at
    their nominal value, the others fixed there."""
    try:
        eff = spec.task_def.effect(name)
    except KeyError as exc:
        raise SpecError(spec.source, f"effects.{name}", exc.args[0]) from None
    if name in spec.effects:
        raise SpecError(spec.source, f"effects.{name}", "effect already present; remove it first to reset it")
    entry = {}
    for p in eff.params:
        nominal = p.nominal
        val = list(nominal) if p.size > 1 else nominal[0]
        entry[p.name] = {"mean": val, "std": p.spread} if p.spread > 0 else {"value": val}
    effects = {**copy.deepcopy(spec.effects), name: entry}
    return ModelSpec(spec.task, effects, source=spec.source)


def remove_effect(spec: ModelSpec, name: str) -> ModelSpec:
    if name not in spec.effects:
        present = ", ".join(spec.effects) or "none"
        raise SpecError(spec.source, f"effects.{name}", f"effect not in the spec (present: {present})")
    effects = {k: copy.deepcopy(v) for k, v in spec.effects.items() if k != name}
    return ModelSpec(spec.task, effects, source=spec.source)


def parse_assignment(text: str, task: str) -> tuple[str, str | None, list[float]]:
    """`NAME=VALUE` (one-parameter effect) or `NAME.PARAM=VALUE`; VALUE is a number or a
    comma-separated list."""
    key, sep, val = text.partition("=")
    if not sep:
        raise ValueError(f"--effect {text!r}: expected NAME=VALUE or NAME.PARAM=VALUE")
    name, _, param = key.strip().partition(".")
    try:
        values = [float(v) for v in val.split(",")]
    except ValueError:
        raise ValueError(f"--effect {text!r}: value {val!r} is not a number or a list of numbers") from None
    eff = get_task(task).effect(name)
    if not param:
        if len(eff.params) != 1:
            raise ValueError(f"--effect {text!r}: {name} has parameters {', '.join(p.name for p in eff.params)}; "
                             f"write {name}.PARAM=VALUE")
        param = eff.params[0].name
    eff.param(param)
    return name, param, values


def with_values(spec: ModelSpec, assignments: list[str]) -> ModelSpec:
    """The spec with fixed values set from `--effect` assignments (effects switched on as needed)."""
    effects = copy.deepcopy(spec.effects)
    for text in assignments:
        name, param, values = parse_assignment(text, spec.task)
        p = spec.catalogue[name].param(param)
        if len(values) not in (1, p.size):
            raise ValueError(f"--effect {text!r}: expected 1 or {p.size} values for {name}.{param}")
        v = values * p.size if len(values) == 1 else values
        effects.setdefault(name, {})[param] = {"value": v if p.size > 1 else v[0]}
    return ModelSpec(spec.task, effects, source=spec.source)
