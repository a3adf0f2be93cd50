"""The reality stand-in: the same scene with hidden parameters, hidden effects and sensor noise.

There is no real robot here, so 'measuring' replays the command in a hidden model and adds
what real sensors add. Everything downstream reads only the measurements file it writes, the
same way it would read a file from a real robot. The hidden models are the tasks' reality
variants (`realgap.tasks`).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from realgap.measurements import Measurements
from realgap.sim.excitation import settled_start
from realgap.sim.replay import Command, Replayer
from realgap.sim.scene import load_model
from realgap.spec import ModelSpec
from realgap.tasks import all_tasks, get_task, variant_task


def variants() -> dict[str, str]:
    """Every reality variant -> its task."""
    return {v: t.name for t in all_tasks() for v in t.variants}


def reality_spec(variant: str) -> ModelSpec:
    """Hidden model of a reality variant (see each task's `variants`, e.g. `realgap tasks`)."""
    try:
        task = variant_task(variant)
    except KeyError as exc:
        raise ValueError(exc.args[0]) from None
    return ModelSpec(task.name, copy.deepcopy(task.variants[variant]), source=f"reality:{variant}")


def sampled_reality_spec(task, seed: int) -> ModelSpec:
    """Held-out reality `seed` of a task's documented distribution (`Task.realities`)."""
    t = get_task(task)
    return ModelSpec(t.name, t.sample_reality(seed), source=f"reality:sample/{t.name}/{seed}")


class Noise(dict):
    """Gaussian sensor noise, one standard deviation per measured signal group (its unit); groups
    not given get the task's default (e.g. tau 0.05 N·m, q 1e-4 rad, dq 2e-3 rad/s)."""

    def __init__(self, **std: float):
        for g, s in std.items():
            if isinstance(s, bool) or not isinstance(s, (int, float)) or not s >= 0:
                raise ValueError(f"noise.{g}: expected a non-negative standard deviation, got {s!r}")
        super().__init__({g: float(s) for g, s in std.items()})

    def for_task(self, task) -> dict[str, float]:
        t = get_task(task)
        unknown = set(self) - set(t.noise())
        if unknown:
            raise ValueError(f"noise.{sorted(unknown)[0]}: task {t.name} measures no such group; its groups are "
                             f"{', '.join(t.noise())}")
        return {**t.noise(), **self}

    def as_dict(self) -> dict[str, float]:
        return dict(self)


@dataclass
class Reality:
    spec: ModelSpec
    noise: Noise = field(default_factory=Noise)
    trial_jitter: float = 0.0  # relative per-trial spread of every hidden parameter (0: noise only)
    seed: int = 0

    def hidden_values(self) -> dict[str, list[float]]:
        return {e.name: e.mean for e in self.spec.elements()}

    def measure(self, command: Command, n_trials: int = 10, nthread: int | None = None) -> Measurements:
        """Replay `command` n_trials times in the hidden model; return noisy measurements.

        A task with `settle` starts at rest where the controller holds the hidden robot against
        gravity (free-motion excitation); every measured group the scene senses is recorded
        with noise, and the command groups as commanded.
        """
        task = get_task(self.spec.task)
        if hasattr(command, "measure_stand_in"):  # a stand-in that is not a replay (taxel indentations)
            return command.measure_stand_in(self.spec, self.noise.for_task(task), n_trials, self.seed, nthread)
        rng = np.random.default_rng(self.seed)
        # The hidden spec's parameters are all fixed; free them to jitter them per trial.
        hidden = _freed(self.spec, self.trial_jitter)
        X = hidden.sample(rng, n_trials) if self.trial_jitter > 0 else np.repeat(hidden.mean()[None], n_trials, 0)
        if task.settle:
            model = load_model(task)
            hidden.apply(model)
            command = settled_start(model, command, task.joints)
        rep = Replayer(hidden, command, nthread=nthread)
        try:
            sig = rep.simulate(X)
        finally:
            rep.close()
        noise = self.noise.for_task(task)
        T = len(command.t)
        cols: dict[str, np.ndarray] = {"t": np.tile(command.t, n_trials), "trial": np.repeat(np.arange(n_trials), T)}
        commanded = {"q_cmd": command.q_cmd, "gripper_cmd": command.gripper_cmd}
        for g in task.groups:
            if g.kind == "measured":
                if g.name not in sig:
                    raise ValueError(f"task {task.name}: the scene has no sensor for measured group {g.name!r} "
                                     f"(expected sensors {', '.join(g.sensors)})")
                noisy = sig[g.name] + rng.normal(0.0, noise[g.name], sig[g.name].shape)
            elif g.kind == "command" and commanded.get(g.name) is not None:
                c = np.asarray(commanded[g.name], float).reshape(T, -1)
                noisy = np.broadcast_to(c, (n_trials, *c.shape))
            else:
                continue
            for j, col in enumerate(g.channels):
                cols[col] = noisy[:, :, j].reshape(-1)
        rate = 1.0 / float(np.median(np.diff(command.t)))
        return Measurements(data=pd.DataFrame(cols), task=task.name, robot=task.robot, source="sim-reality",
                            sample_rate=rate, info={"trials": n_trials})


def _freed(spec: ModelSpec, rel: float) -> ModelSpec:
    """The spec with every element free at its value, std = rel * |value| (floored)."""
    effects = {}
    for ename, params in spec.effects.items():
        effects[ename] = {}
        for pname, entry in params.items():
            v = np.atleast_1d(np.asarray(entry["value"], float))
            std = np.maximum(rel * np.abs(v), 1e-9)
            effects[ename][pname] = {"mean": v.tolist() if v.size > 1 else float(v[0]),
                                     "std": std.tolist() if v.size > 1 else float(std[0])}
    return ModelSpec(spec.task, effects, source=spec.source)
