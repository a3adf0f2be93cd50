"""Several policies of one method acting as one: their actions averaged (bagging).

Policies trained by imitation on the same demonstrations with different seeds (network
initialisation, batch order) make errors of their own where the demonstrations are ambiguous; the
mean of their actions keeps what they agree on. Meant for deterministic, unimodal policies (a
behaviour-cloned actor): the mean of two distinct modes is neither.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


class Ensemble:
    """`predict` as an SB3 model's: the members' actions averaged, so `realgap.rl.evaluate` and any
    loop that calls `model.predict(obs, deterministic=...)` runs it as one policy."""

    def __init__(self, members):
        if not members:
            raise ValueError("Ensemble: expected at least one policy")
        self.members = list(members)

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        actions = [m.predict(obs, deterministic=deterministic)[0] for m in self.members]
        return np.mean(actions, axis=0).astype(np.asarray(actions[0]).dtype), None

    def __len__(self) -> int:
        return len(self.members)


def member_paths(model_dir: Path, name: str, n: int) -> list[Path]:
    """Where an ensemble of `n` is saved: `name.zip` (member 0, what a single policy was before) and
    `name.k.zip` for k = 1 .. n − 1."""
    if n < 1:
        raise ValueError(f"ensemble of {name!r}: expected >= 1 member, got {n}")
    return [Path(model_dir) / (f"{name}.zip" if k == 0 else f"{name}.{k}.zip") for k in range(n)]


def load(model_dir: Path, name: str, n: int, loader) -> Ensemble:
    """The `n` saved members of `name` in `model_dir`, each read by `loader(path)`; a missing
    member is refused with its path (an ensemble smaller than asked would run silently)."""
    paths = member_paths(model_dir, name, n)
    missing = [str(p) for p in paths if not p.exists()]
    if missing:
        raise FileNotFoundError(f"ensemble of {name!r}: expected {n} members, missing {', '.join(missing)}")
    return Ensemble([loader(p) for p in paths])
