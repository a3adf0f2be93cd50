"""What a stage may read of params.yaml: exactly the keys its dvc.yaml entry declares.

DVC re-runs a stage when a parameter it declares changes, and only then; a stage that reads a key
it does not declare keeps stale outputs when that key changes. `ParamsView` makes that mistake
loud: reading an undeclared key raises a KeyError naming the stage, the key and the fix. Stage
scripts build the view from dvc.yaml's own `params:` list (`stage_params`), so dvc.yaml stays the
one source of truth, and tests run every stage function through such a view.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from pathlib import Path

import yaml

PARAMS_FILE = "params.yaml"

# Settings that choose how much runs in parallel, never what is computed (every training and
# rollout is seeded and independent of its neighbours). A stage may read them undeclared, so
# changing them re-runs nothing; add a key here only with that argument.
EXECUTION_ONLY = (
    "droid.policy.workers",   # trainings in parallel: each is its own seeded single-threaded process
    "droid.identify.nthread",  # threads of a batched mujoco rollout: each simulation is independent
    "executor",  # local threads/processes or a Ray cluster: results are bit-identical on both (realgap.exec)
)

_MISSING = object()


def config_from_dict(cls, d: Mapping | None, what: str, **convert):
    """A config dataclass from a params.yaml mapping, refusing a field it does not have (a typo
    would otherwise fall back to the default silently). `convert` maps field names to callables
    applied to given values (e.g. `tuple` for lists from YAML)."""
    from dataclasses import fields

    if isinstance(d, cls):
        return d
    d = dict(d or {})
    names = [f.name for f in fields(cls)]
    unknown = sorted(set(d) - set(names))
    if unknown:
        raise ValueError(f"{what} config: unknown field {unknown[0]!r}; expected any of {', '.join(names)}")
    for k, f in convert.items():
        if k in d:
            d[k] = f(d[k])
    return cls(**d)


class ParamsView(Mapping):
    """Read-only view of a params dict that raises on any key the stage did not declare.

    `declared` holds dotted keys from the root of params.yaml (`droid.policy.eval_runs`,
    `droid.demo`); a declared key gives its whole subtree (a deep copy, plain dicts and lists), an
    ancestor of declared keys gives another view, anything else raises KeyError.
    """

    def __init__(self, data: Mapping, declared, stage: str, prefix: str = "", execution=EXECUTION_ONLY):
        self._data = data
        self._declared = frozenset(declared)
        self._readable = self._declared | frozenset(execution)
        self._stage = stage
        self._prefix = prefix

    # -- what may be read
    def _path(self, key) -> str:
        return f"{self._prefix}{key}"

    def _access(self, path: str) -> str | None:
        """'all' (declared, or under a declared key), 'part' (an ancestor of one), or None."""
        if any(path == d or path.startswith(d + ".") for d in self._readable):
            return "all"
        if any(d.startswith(path + ".") for d in self._readable):
            return "part"
        return None

    def _refuse(self, path: str):
        return KeyError(f"stage {self._stage}: reads params.yaml key '{path}', which it does not declare; "
                        f"declare it in dvc.yaml under stages.{self._stage}.params (or stop reading it)")

    # -- Mapping
    def __getitem__(self, key):
        path = self._path(key)
        access = self._access(path)
        if access is None:
            raise self._refuse(path)
        if key not in self._data:
            raise KeyError(f"{PARAMS_FILE}: key '{path}' missing; stage {self._stage} declares it in dvc.yaml")
        value = self._data[key]
        if access == "all":
            return copy.deepcopy(value)  # a stage cannot change what another stage sees
        if not isinstance(value, Mapping):
            raise KeyError(f"dvc.yaml: stage {self._stage} declares a key under '{path}', "
                           f"but {PARAMS_FILE}:{path} is a {type(value).__name__}, not a section")
        return ParamsView(value, self._declared, self._stage, path + ".", self._readable - self._declared)

    def get(self, key, default=None):
        # Mapping.get would turn the KeyError of an undeclared key into a silent default.
        if self._access(self._path(key)) is None:
            raise self._refuse(self._path(key))
        return self[key] if key in self._data else default

    def __contains__(self, key) -> bool:
        if self._access(self._path(key)) is None:
            raise self._refuse(self._path(key))
        return key in self._data

    def __iter__(self):
        return (k for k in self._data if self._access(self._path(k)) is not None)

    def __len__(self) -> int:
        return sum(1 for _ in self)

    def to_dict(self) -> dict:
        """The readable part as plain dicts (for logging or serialising)."""
        return {k: v.to_dict() if isinstance(v, ParamsView) else v for k, v in self.items()}

    @property
    def stage(self) -> str:
        return self._stage

    def __repr__(self) -> str:
        return f"ParamsView(stage={self._stage!r}, prefix={self._prefix!r}, keys={list(self)})"


def declared_params(stage: str, dvc_yaml: str | Path) -> list[str]:
    """The params.yaml keys `stage` declares in dvc.yaml (`- key` or `- params.yaml: [keys]`)."""
    dvc_yaml = Path(dvc_yaml)
    stages = (yaml.safe_load(dvc_yaml.read_text()) or {}).get("stages", {})
    if stage not in stages:
        raise KeyError(f"{dvc_yaml}: no stage '{stage}'; expected one of {', '.join(stages)}")
    keys = []
    for entry in stages[stage].get("params", []) or []:
        if isinstance(entry, str):
            keys.append(entry)
        elif isinstance(entry, dict) and set(entry) <= {PARAMS_FILE}:
            keys += list(entry.get(PARAMS_FILE) or [])
        else:
            raise ValueError(f"{dvc_yaml}: stages.{stage}.params: expected keys of {PARAMS_FILE}, got {entry!r}")
    return keys


def _lookup(data: Mapping, dotted: str):
    node = data
    for part in dotted.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return _MISSING
        node = node[part]
    return node


def view(params: Mapping, declared, stage: str) -> ParamsView:
    """A view of the whole params dict; every declared key must exist (a typo in dvc.yaml is an error)."""
    declared = list(declared)
    missing = [k for k in declared if _lookup(params, k) is _MISSING]
    if missing:
        raise KeyError(f"{PARAMS_FILE}: stage {stage} declares '{missing[0]}' in dvc.yaml, but there is no such key")
    return ParamsView(params, declared, stage)


def stage_params(stage: str, root: str | Path) -> ParamsView:
    """The view a DVC stage gets: params.yaml under `root`, limited to dvc.yaml's list for `stage`."""
    root = Path(root)
    params = yaml.safe_load((root / PARAMS_FILE).read_text()) or {}
    return view(params, declared_params(stage, root / "dvc.yaml"), stage)


def pipeline_view(params: dict, stage: str, root: str | Path) -> ParamsView:
    """The pipeline's section of `params` (the stage name's prefix: droid-train -> droid) as
    `stage` declares it in `root`/dvc.yaml: what a Prefect task of that stage may read."""
    return view(params, declared_params(stage, Path(root) / "dvc.yaml"), stage)[stage.split("-")[0]]
