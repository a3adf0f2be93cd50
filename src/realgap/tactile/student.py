"""The TD3 student and the methods it is trained as (thesis §6.2.5, §6.3.2).

Six methods share one policy structure and training; they differ in the skin they are trained on
and in the tactile part of the observation (`METHODS`):

  B1        no touch; hand-calibrated skin randomised in Ω_init (the thesis: "a simple DR")
  B2        raw frames; hand-calibrated skin (μ_init) randomised in Ω_init
  B3        raw frames; calibrated skin (calibrated positions, μ*), no randomisation
  B4        sim encoder's latent (for real signals too); hand-calibrated skin randomised in Ω_init
  B5        sim encoder's latent (for real signals too); calibrated skin, no randomisation
  proposed  latent, real signals through the real encoder; calibrated skin randomised in Ω*

Training: the expert's transitions, converted to the method's observations (`expert_observations`),
go into TD3's replay buffer (`realgap.rl.seeding`); the actor first imitates them and the critic
learns their values (the thesis: the student "first imitated the expert and then improved upon
itself through self-exploratory training"), then TD3 learns in the method's environment through
`realgap.rl.algorithms.train`. Optionally between imitation and the critic: DAgger rounds, the
expert relabelling the states the imitating student visits (`student_dagger`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from realgap.rl import algorithms, envs, seeding
from realgap.tactile import student_env as SE


@dataclass(frozen=True)
class Method:
    tactile: str
    model: str
    randomise: bool
    real_encoder: bool = False


METHODS = {
    "B1": Method("none", "init", True),
    "B2": Method("raw", "init", True),
    "B3": Method("raw", "calibrated", False),
    "B4": Method("latent", "init", True),
    "B5": Method("latent", "calibrated", False),
    "proposed": Method("latent", "calibrated", True, real_encoder=True),
}


def method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise KeyError(f"unknown method {name!r}; expected one of {', '.join(METHODS)}") from None


def env_config(name: str, base: dict, skins: str | None, encoders: str | None, reality: bool = False,
               objects=None) -> SE.GraspEnvConfig:
    """The method's environment: its skin and tactile part over the shared `base` settings
    (episode, history, noise, objects); `reality`: the stand-in's skin instead."""
    m = method(name)
    d = {**dict(base), "tactile": m.tactile, "model": m.model, "randomise": m.randomise and not reality,
         "real_encoder": m.real_encoder, "reality": reality, "skins": skins,
         "encoders": encoders if m.tactile == "latent" else None}
    if objects is not None:
        d["objects"] = list(objects)
    return SE.GraspEnvConfig.from_dict(d)


def smooth_targets(actions: np.ndarray, window: int) -> np.ndarray:
    """One episode's actions (T, 12) with the 11 position targets averaged over a centred window of
    `window` control steps (the edges repeat the first and last target); the ungrasp bit untouched.
    An MPPI plan's first action jitters from step to step with its 16 samples' draw, which no state
    predicts: a clone fitted to it learns the jitter; the window keeps the trend the plan follows."""
    a = np.array(actions, dtype=np.float32, copy=True)
    if window > 1:
        from scipy.ndimage import uniform_filter1d

        a[:, :11] = uniform_filter1d(a[:, :11], size=window, axis=0, mode="nearest")
    return a


def expert_observations(tr: dict, cfg: SE.GraspEnvConfig, seed: int, smoothing: int = 1) -> dict:
    """tactile-expert's transitions (privileged states) -> the student's (obs, actions, rewards,
    next_obs, dones) for environment `cfg`: the same noise, skin frames at the method's mean skin,
    encoder and history as the environment's observations; the expert's targets averaged over
    `smoothing` control steps (`smooth_targets`; 1: as recorded) before they enter the student's frame."""
    if smoothing < 1:
        raise ValueError(f"tactile.student.label_smoothing: expected a window of >= 1 control steps, got {smoothing}")
    if "object_seen" not in tr:
        raise ValueError("expert transitions lack `object_seen` (the vision estimate the student is given); "
                         "expected the output of the current tactile-expert stage: re-run it")
    obs_ = SE.Observer(cfg)
    x = None if obs_.skins is None else obs_.skins.sample(cfg.model, False, None)[1]
    rng = np.random.default_rng(seed)
    out = {k: [] for k in ("obs", "next_obs", "actions", "rewards", "dones")}
    for e in np.unique(tr["episode"]):
        k = np.flatnonzero(tr["episode"] == e)
        states = np.concatenate([tr["obs"][k], tr["next_obs"][k[-1:]]])  # s_0 .. s_T
        seen = tr["object_seen"][k[0]]
        frames = obs_.frame(states, seen, x, None, rng)
        hist = SE.histories(frames, cfg.history)
        full = np.concatenate([hist, np.tile(seen / SE.POS_SCALE, (len(hist), 1))], axis=1).astype(np.float32)
        out["obs"].append(full[:-1])
        out["next_obs"].append(full[1:])
        out["actions"].append(SE.to_frame(smooth_targets(tr["actions"][k], smoothing), seen, cfg.action_frame,
                                          tr["obs"][k], tr["obs"][k[0], 2]))
        out["rewards"].append(tr["rewards"][k])
        out["dones"].append(tr["dones"][k])
    return {k: np.concatenate(v) for k, v in out.items()}


@dataclass(frozen=True)
class StudentConfig:
    hyper: dict  # OffPolicyConfig fields (TD3)
    imitation_epochs: int = 50
    critic_steps: int = 200
    seed: int = 0
    bc_alpha: float | None = None  # TD3+BC's α (the actor keeps imitating the demonstrations); None: plain TD3

    @classmethod
    def from_params(cls, p) -> "StudentConfig":
        known = {"hyper", "imitation_epochs", "critic_steps", "seed", "bc_alpha"}
        unknown = set(p) - known
        if unknown:
            raise ValueError(f"tactile.student.td3: unknown {sorted(unknown)}; expected some of {', '.join(sorted(known))}")
        alpha = p.get("bc_alpha")
        c = cls(dict(p["hyper"]), int(p.get("imitation_epochs", 50)), int(p.get("critic_steps", 200)),
                int(p.get("seed", 0)), None if alpha is None else float(alpha))
        algorithms.OffPolicyConfig.from_dict(c.hyper)  # refuses unknown or inconsistent TD3 settings now
        if c.imitation_epochs < 0 or c.critic_steps < 0 or (c.bc_alpha is not None and c.bc_alpha < 0):
            raise ValueError(f"tactile.student.td3: imitation_epochs, critic_steps and bc_alpha must be >= 0, got {c}")
        return c

    @property
    def algorithm(self) -> str:
        return "td3" if self.bc_alpha is None else "td3bc"


def train(name: str, cfg: SE.GraspEnvConfig, demos: dict, sc: StudentConfig, dagger=None, expert=None):
    """One method's TD3 student: buffer seeded with `demos` (its observations), imitation, DAgger
    rounds (`dagger`: a student_dagger.DaggerConfig with rounds > 0, relabelled by `expert`, a
    student_dagger.Expert), critic evaluation, then TD3 in its environment. TD3+BC keeps the
    aggregated demonstrations. -> (SB3 model, learning curve, seeding report)."""
    report: dict = {"dagger": []}
    if dagger is not None and dagger.rounds and expert is None:
        raise ValueError("student: DAgger rounds need the expert (student_dagger.Expert) to relabel the states")
    hyper = {**sc.hyper}
    if len(demos["obs"]) < int(hyper.get("batch_size", 256)):
        hyper["batch_size"] = len(demos["obs"])  # a buffer of few demonstrations still trains

    def hook(model) -> None:
        report["buffer_rows"] = seeding.seed_buffer(model, *(demos[f] for f in seeding.FIELDS), timeouts=demos["dones"])
        report["imitation_loss"] = seeding.imitate(model, demos["obs"], demos["actions"], sc.imitation_epochs,
                                                   seed=sc.seed)
        agg = demos
        if dagger is not None and dagger.rounds:
            from realgap.tactile import student_dagger

            agg, report["dagger"] = student_dagger.run(model, SE.GraspEnv(None, cfg), demos, list(cfg.objects),
                                                       expert, dagger, sc.seed)
        report["critic_loss"] = seeding.evaluate_critic(model, sc.critic_steps, int(hyper["batch_size"]))
        if sc.bc_alpha is not None:  # TD3's own updates keep the imitation (TD3+BC), of the aggregate
            model.set_demonstrations(agg["obs"], agg["actions"], sc.bc_alpha, seed=sc.seed)

    tc = algorithms.TrainConfig(env_id=envs.GRASP_ID, env=cfg.to_dict(), algorithm=sc.algorithm, hyper=hyper,
                                seed=sc.seed)
    model, curve = algorithms.train(tc, name=name, replay_seed=hook)
    return model, curve, report


def save(model, path: Path) -> Path:
    return algorithms.save(model, path)


def load(path: Path):
    return algorithms.load(path, "td3")
