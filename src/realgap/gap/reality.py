"""The reality stand-in: the same scene with hidden parameters, hidden effects and sensor noise.

There is no real robot here, so 'measuring' replays the command in a hidden model and adds
what real sensors add. Everything downstream reads only the measurements file it writes, the
same way it would read a file from a real robot.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from realgap.gap.spec import ModelSpec
from realgap.measurements import Measurements
from realgap.sim.excitation import settled_start
from realgap.sim.replay import Command, Replayer
from realgap.sim.scene import load_model

# Hidden values: thesis Tab. 5.1, "door without spring", mu_opt.
_NO_SPRING = {
    "door_mass": {"mass": {"value": 1.50}},
    "knob_mass": {"mass": {"value": 1.98}},
    "hinge_friction": {"frictionloss": {"value": 0.10}},
    "hinge_spring": {"stiffness": {"value": 0.002}, "rest_angle": {"value": 0.0}},
    "hinge_damping": {"damping": {"value": 0.10}},
    "joint_damping": {"damping": {"value": [101.35, 100.06, 100.08, 99.61, 99.14, 10.05, 0.83]}},
    "finger_friction": {"sliding": {"value": [0.47, 1.78]}, "torsional": {"value": [1.38, 1.84]}},
}
SPRING_STIFFNESS = 1.0  # N·m/rad added by each door-closer spring (thesis Fig. 5.2d variants)


PLAIN_EFFECTS = ("door_mass", "knob_mass", "hinge_damping", "joint_damping")


VARIANTS = {"door": "door", "door_1spring": "door", "door_2spring": "door", "plain": "door", "arm": "arm"}


def reality_spec(variant: str = "door") -> ModelSpec:
    """Hidden model of a reality variant.

    `door`, `door_1spring`, `door_2spring`: every Tab. 5.1 parameter hidden (Fig. 5.2d variants).
    `plain`: only the plain model's parameters hidden, every other effect off: the base to which
    `measure --effect` adds hidden effects for the gap loop.
    `arm` (task arm): the arm with its published inertial parameters; hidden effects come from
    `measure --effect`.
    """
    springs = {"door": 0, "door_1spring": 1, "door_2spring": 2}
    if variant == "plain":
        return ModelSpec("door", {k: dict(_NO_SPRING[k]) for k in PLAIN_EFFECTS}, source="reality:plain")
    if variant == "arm":
        return ModelSpec("arm", {}, source="reality:arm")
    if variant not in springs:
        raise ValueError(f"unknown reality variant {variant!r}; expected one of {', '.join(VARIANTS)}")
    effects = {k: {p: dict(v) for p, v in params.items()} for k, params in _NO_SPRING.items()}
    effects["hinge_spring"]["stiffness"] = {"value": 0.002 + SPRING_STIFFNESS * springs[variant]}
    return ModelSpec("door", effects, source=f"reality:{variant}")


@dataclass(frozen=True)
class Noise:
    """Gaussian sensor noise, one standard deviation per signal group (SI units)."""

    tau: float = 0.05  # N·m, joint torque sensors
    q: float = 1e-4  # rad, encoders
    dq: float = 2e-3  # rad/s
    door_angle: float = 0.005  # rad, camera tracking of the door

    def as_dict(self) -> dict[str, float]:
        return dict(tau=self.tau, q=self.q, dq=self.dq, door_angle=self.door_angle)


@dataclass
class Reality:
    spec: ModelSpec = field(default_factory=reality_spec)
    noise: Noise = field(default_factory=Noise)
    trial_jitter: float = 0.0  # relative per-trial spread of every hidden parameter (0: noise only)
    seed: int = 0

    def hidden_values(self) -> dict[str, list[float]]:
        return {e.name: e.mean for e in self.spec.elements()}

    def measure(self, command: Command, n_trials: int = 10, nthread: int | None = None) -> Measurements:
        """Replay `command` n_trials times in the hidden model; return noisy measurements.

        Task door: the demonstration with the gripper and the door. Task arm: an excitation
        (`realgap.sim.excitation`) in free space, started at rest where the controller holds the
        hidden arm against gravity; only q, dq, tau and the command are recorded.
        """
        rng = np.random.default_rng(self.seed)
        # The hidden spec's parameters are all fixed; free them to jitter them per trial.
        hidden = _freed(self.spec, self.trial_jitter)
        X = hidden.sample(rng, n_trials) if self.trial_jitter > 0 else np.repeat(hidden.mean()[None], n_trials, 0)
        door = hidden.task == "door"
        if not door:
            model = load_model(hidden.task)
            hidden.apply(model)
            command = settled_start(model, command)
        rep = Replayer(hidden, command, nthread=nthread)
        try:
            sig = rep.simulate(X)
        finally:
            rep.close()
        noise = self.noise.as_dict()
        cols: dict[str, np.ndarray] = {}
        T = len(command.t)
        cols["t"] = np.tile(command.t, n_trials)
        cols["trial"] = np.repeat(np.arange(n_trials), T)
        for group in ("q", "dq", "tau"):
            noisy = sig[group] + rng.normal(0.0, noise[group], sig[group].shape)
            for j in range(noisy.shape[-1]):
                cols[f"{group}{j + 1}"] = noisy[:, :, j].reshape(-1)
        for j in range(command.q_cmd.shape[1]):
            cols[f"q_cmd{j + 1}"] = np.tile(command.q_cmd[:, j], n_trials)
        if door:
            cols["gripper_cmd"] = np.tile(command.gripper_cmd, n_trials)
            angle = sig["door_angle"][:, :, 0] + rng.normal(0.0, noise["door_angle"], (n_trials, T))
            cols["door_angle"] = angle.reshape(-1)
        rate = 1.0 / float(np.median(np.diff(command.t)))
        return Measurements(data=pd.DataFrame(cols), task=hidden.task, robot="panda", source="sim-reality",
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
