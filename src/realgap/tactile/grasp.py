"""Grasp episodes on the hand scene: setup (object placement, "vision" error), the MPPI expert with
privileged state, the recorded transitions and the success test (thesis §6.2.4, §6.3.2).

An episode: the object stands at a random position of the workspace; "vision" estimates it with an
error of up to `vision_error` (uniform in a disc); the hand starts with its fingertips at the
object's centre height over the estimate, fingers opened. The expert plans from the full physics
state (privileged: the true object pose, velocities, contacts) and the cost of Eq. 6.2. Success:
the object's centre at least `lift` above its start for `hold` seconds without a break.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco
import numpy as np

from realgap.rl.mppi import MPPI, MPPIConfig, advance
from realgap.tactile import grasp_scene as GS
from realgap.tactile import sensor as S
from realgap.tactile.grasp_cost import GraspCost, Layout, reward

@dataclass(frozen=True)
class Episode:
    duration: float = 3.0  # s
    control: float = 0.04  # s per planning step (the action is held)
    vision_error: float = 0.02  # m: thesis "errors of up to 2 cm"
    workspace: float = 0.03  # m: object xy uniform in +- this
    open: float = -0.35  # rad: initial flexion of the fingers' first joint (open hand)
    lift: float = 0.05  # m: success lift of the object's centre
    hold: float = 1.0  # s: success hold
    settle: float = 0.1  # s of physics before the episode (object at rest on the table)

    def __post_init__(self):
        if self.duration < self.hold:
            raise ValueError(f"episode duration {self.duration} s is shorter than the success hold {self.hold} s")
        if self.control < GS.TIMESTEP:
            raise ValueError(f"control period {self.control} s is shorter than the timestep {GS.TIMESTEP} s")

    @property
    def substeps(self) -> int:
        return int(round(self.control / GS.TIMESTEP))

    @property
    def steps(self) -> int:
        return int(round(self.duration / self.control))


def success(z: np.ndarray, z0: float, dt: float, lift: float, hold: float) -> bool:
    """True when z stays >= z0 + lift for at least `hold` seconds in one run."""
    up = np.concatenate([[0], (np.asarray(z) >= z0 + lift).astype(int), [0]])
    edges = np.flatnonzero(np.diff(up))
    runs = edges[1::2] - edges[0::2]
    return bool(runs.size and runs.max() * dt >= hold - 1e-9)


def dynamics_from_omega(mean: np.ndarray, params) -> S.Dynamics:
    """Per-taxel means of Ω* (72, k) in `params` order -> the pads' Dynamics."""
    col = {p: i for i, p in enumerate(params)}
    missing = [p for p in S.PARAMS if p not in col]
    if missing:
        raise ValueError(f"Ω* lacks parameters {missing}; expected columns {', '.join(S.PARAMS)}")
    return S.Dynamics(*(np.asarray(mean)[:, col[p]] for p in S.PARAMS))


@dataclass
class Setup:
    model: mujoco.MjModel
    data: mujoco.MjData
    layout: Layout
    object_true: np.ndarray  # (3,) after settling
    object_seen: np.ndarray  # (3,) the "vision" estimate
    hand0: np.ndarray  # (3,)


def setup(obj: GS.Object, ep: Episode, rng: np.random.Generator, dyn: S.Dynamics = S.NOMINAL,
          model: mujoco.MjModel | None = None) -> Setup:
    """The scene with the object placed at random and the hand over its vision estimate
    (`model`: a hand scene of `obj` already compiled, e.g. with other taxels; else built from `dyn`)."""
    model = GS.hand_model(obj, dyn) if model is None else model
    data = mujoco.MjData(model)
    xy = rng.uniform(-ep.workspace, ep.workspace, 2)
    r, a = ep.vision_error * np.sqrt(rng.random()), rng.uniform(0, 2 * np.pi)
    seen = xy + r * np.array([np.cos(a), np.sin(a)])
    qpos = np.asarray(model.qpos0).copy()
    j = lambda n: model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)]  # noqa: E731
    qpos[j("object"):j("object") + 2] = xy
    qpos[[j("hand_x"), j("hand_y")]] = seen
    for f in GS.FINGERS:
        qpos[j(f"{f}_j1")] = ep.open
    data.qpos[:] = qpos
    ctrl = np.zeros(model.nu)
    ctrl[:2] = seen
    ctrl[[GS.ACTUATORS.index(f"{f}_j1") for f in GS.FINGERS]] = ep.open
    data.ctrl[:] = ctrl
    mujoco.mj_forward(model, data)
    sens = advance(model, data, ctrl, int(round(ep.settle / GS.TIMESTEP)))
    L = Layout.of(model)
    return Setup(model, data, L, sens[-1, L.obj].copy(), np.r_[seen, sens[-1, L.obj][2]], sens[-1, L.hand].copy())


def observe(model: mujoco.MjModel, data: mujoco.MjData, L: Layout) -> np.ndarray:
    """The privileged state s (thesis §6.2.4): hand position, finger joints, object pose and the raw
    taxels (velocities left out: the grasp is quasi-static)."""
    jq = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)] for n in GS.JOINTS]
    o = model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "object")]
    s = data.sensordata
    return np.concatenate([s[L.hand], data.qpos[jq], data.qpos[o:o + 7], s[L.index_taxels], s[L.thumb_taxels]])


STATE_NAMES = (*(f"hand_{a}" for a in "xyz"), *(f"q_{j}" for j in GS.JOINTS),
               *(f"object_{a}" for a in ("x", "y", "z", "qw", "qx", "qy", "qz")),
               *(f"index_taxel{i + 1}" for i in range(S.N_TAXELS)), *(f"thumb_taxel{i + 1}" for i in range(S.N_TAXELS)))
ACTION_NAMES = (*GS.ACTUATORS, "ungrasp")  # the student's action: 3 + 8 + the ungrasp bit


@dataclass
class Rollout:
    """One expert episode: transitions (s, a, s', c, r, done) and its outcome."""

    obs: np.ndarray
    actions: np.ndarray
    next_obs: np.ndarray
    costs: np.ndarray
    rewards: np.ndarray
    dones: np.ndarray
    success: bool
    max_lift: float  # m
    seen: np.ndarray  # (3,) the episode's "vision" estimate of the object (what a student is told)
    wall: float  # s
    plan_calls: int


class StateMap:
    """The full scene's physics state onto the planning model's (`grasp_scene.planning_model`): the
    joints they share, by name (qpos, qvel and the solver's warm start), controls and time."""

    def __init__(self, full: mujoco.MjModel, plan: mujoco.MjModel):
        def adr(m):  # joint name -> (qpos address, dof address, (nq, nv)): free, ball, else 1
            return {m.joint(i).name: (m.jnt_qposadr[i], m.jnt_dofadr[i], {0: (7, 6), 1: (4, 3)}.get(int(m.jnt_type[i]), (1, 1)))
                    for i in range(m.njnt)}

        f, p = adr(full), adr(plan)
        missing = [n for n in p if n not in f]
        if missing or full.nu != plan.nu:
            raise ValueError(f"planning model: joints {missing} or actuators differ from the full scene's")
        self.q_full = np.concatenate([np.arange(f[n][0], f[n][0] + f[n][2][0]) for n in p])
        self.q_plan = np.concatenate([np.arange(p[n][0], p[n][0] + p[n][2][0]) for n in p])
        self.v_full = np.concatenate([np.arange(f[n][1], f[n][1] + f[n][2][1]) for n in p])
        self.v_plan = np.concatenate([np.arange(p[n][1], p[n][1] + p[n][2][1]) for n in p])
        self.plan, self.data = plan, mujoco.MjData(plan)

    def __call__(self, d: mujoco.MjData) -> mujoco.MjData:
        e = self.data
        e.time, e.ctrl[:] = d.time, d.ctrl
        e.qpos[self.q_plan], e.qvel[self.v_plan] = d.qpos[self.q_full], d.qvel[self.v_full]
        e.qacc_warmstart[self.v_plan] = d.qacc_warmstart[self.v_full]
        return e


SYNERGIES = ("none", "flexion")


def synergy_basis(name: str) -> np.ndarray | None:
    """The MPPI noise basis (nu, k) of synergy `name` over `grasp_scene.ACTUATORS`: the base's three
    axes apart, and per finger one flexion direction (its three flexion joints together, the
    abduction joint held where the plan has it). Sampled joint by joint, the planner's fingers
    random-walk into a different grasp every episode, equally good for the cost, and a student
    cloning them averages those grasps into none (README); along one flexion per finger, the
    expert's grasps differ in how far the fingers close, not in their shape. None: no basis."""
    if name == "none":
        return None
    cols = [np.eye(len(GS.ACTUATORS))[i] for i in range(len(GS.BASE))]
    for f in GS.FINGERS:
        cols.append(np.array([a.startswith(f"{f}_") and not a.endswith("_j0") for a in GS.ACTUATORS], float))
    return np.stack(cols, axis=1)


# Where the expert believes the object is. "true": the privileged pose throughout. "seen": at its
# vision estimate until a fingertip first reads a touch, then the true pose: before contact the
# expert knows what the student knows, so its approach is a function of the student's observation,
# and its corrections come after a touch the student feels too (README: the student's limit).
BELIEFS = ("true", "seen")


class Belief:
    """The planner's view of the object in one episode: its state map onto the planning model with
    the object moved to the vision estimate, and Eq. 6.2 about that estimate, until the full scene's
    fingertips first read a touch (`update`); from then on the true ones."""

    def __init__(self, mode: str, st: "Setup", pm: mujoco.MjModel, taxel_scale: float):
        self.touched = mode == "true"
        self._map = StateMap(st.model, pm)  # a copy even for the full scene: the object is moved in it
        self._touch = GraspCost(st.layout, st.hand0, st.object_true, taxel_scale=taxel_scale)  # the full scene's
        L = Layout.of(pm)
        self.true_cost = GraspCost(L, st.hand0, st.object_true, taxel_scale=taxel_scale)
        self.seen_cost = GraspCost(L, st.hand0, st.object_seen, taxel_scale=taxel_scale)
        self._shift = st.object_seen[:2] - st.object_true[:2]
        self._q = pm.jnt_qposadr[mujoco.mj_name2id(pm, mujoco.mjtObj.mjOBJ_JOINT, "object")]

    @property
    def cost(self) -> GraspCost:
        return self.true_cost if self.touched else self.seen_cost

    def update(self, sens: np.ndarray) -> None:
        """Latch "touched" once either fingertip of the full scene reads a touch (`sens`: its sensordata)."""
        if not self.touched:
            self.touched = bool(sum(self._touch.activation(sens)) >= self._touch.contact)

    def __call__(self, d: mujoco.MjData) -> mujoco.MjData:
        e = self._map(d)
        if not self.touched:
            e.qpos[self._q:self._q + 2] += self._shift
        return e

    def plan_state(self, mppi, d: mujoco.MjData) -> mujoco.MjData:
        """The full scene's `d` as the planner `mppi` should see it now, its cost switched with the belief."""
        self.update(d.sensordata)
        mppi.cost = self.cost
        return self(d)


@dataclass(frozen=True)
class Planning:
    """Where the expert plans: `full` (the scene it acts in) or `rigid` (rigid pads,
    `grasp_scene.planning_model`, at `timestep`), and the exploration noise of its executed actions
    (DART-style: a share of each action's half range, the clean plan's action recorded) that puts
    the demonstrations in states a student drifts to."""

    model: str = "full"
    timestep: float = GS.TIMESTEP
    execution_noise: float = 0.0
    synergy: str = "none"  # the fingers' sampling noise: every joint apart (none) or along `flexion`
    belief: str = "true"  # where the planner puts the object: its true pose, or `seen` until first touch

    def __post_init__(self):
        if self.belief not in BELIEFS:
            raise ValueError(f"tactile.expert.planning.belief {self.belief!r}; expected one of {', '.join(BELIEFS)}")
        if self.model not in ("full", "rigid"):
            raise ValueError(f"tactile.expert.planning.model {self.model!r}; expected full or rigid")
        if self.synergy not in SYNERGIES:
            raise ValueError(f"tactile.expert.planning.synergy {self.synergy!r}; expected one of {', '.join(SYNERGIES)}")
        if self.model == "full" and self.timestep != GS.TIMESTEP:
            raise ValueError(f"tactile.expert.planning.timestep {self.timestep}: the full scene runs at {GS.TIMESTEP} s")
        if not (self.timestep > 0 and self.execution_noise >= 0):
            raise ValueError(f"tactile.expert.planning: expected timestep > 0 and execution_noise >= 0, got {self}")


def expert_episode(obj: GS.Object, ep: Episode, cfg: MPPIConfig, seed: int, taxel_scale: float,
                   dyn: S.Dynamics = S.NOMINAL, planning: Planning = Planning()) -> Rollout:
    """The MPPI expert grasps `obj` once in the full scene; every planning step is one batched
    rollout (on the full scene or on the rigid-pad planning model)."""
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    st = setup(obj, ep, rng, dyn)
    m, d, L = st.model, st.data, st.layout
    cost = GraspCost(L, st.hand0, st.object_true, taxel_scale=taxel_scale)
    pm = GS.planning_model(obj, dyn, planning.timestep) if planning.model == "rigid" else m
    belief = Belief(planning.belief, st, pm, taxel_scale)
    substeps = int(round(ep.control / pm.opt.timestep))
    cfg = MPPIConfig(**{**cfg.__dict__, "substeps": substeps, "seed": seed})
    half = (m.actuator_ctrlrange[:, 1] - m.actuator_ctrlrange[:, 0]) / 2
    noise = np.random.default_rng([seed, 1])
    obs, acts, costs, zs = [observe(m, d, L)], [], [], []
    with MPPI(pm, belief.cost, cfg, nominal=d.ctrl.copy(), basis=synergy_basis(planning.synergy)) as mppi:
        for _ in range(ep.steps):  # one planning step each: a batched rollout, then the action applied
            a = mppi.step(belief.plan_state(mppi, d))
            run = a + planning.execution_noise * half * noise.standard_normal(len(a)) if planning.execution_noise else a
            sens = advance(m, d, np.clip(run, m.actuator_ctrlrange[:, 0], m.actuator_ctrlrange[:, 1]), ep.substeps)
            zs.append(sens[:, L.obj][:, 2])
            costs.append(float(cost(None, sens[-1])))
            acts.append(np.r_[a, 0.0])  # the expert never ungrasps
            obs.append(observe(m, d, L))
    z = np.concatenate(zs)
    obs = np.array(obs)
    dones = np.zeros(ep.steps, bool)
    dones[-1] = True
    costs = np.array(costs)
    return Rollout(obs[:-1], np.array(acts), obs[1:], costs, reward(costs), dones,
                   success(z, st.object_true[2], GS.TIMESTEP, ep.lift, ep.hold), float(z.max() - st.object_true[2]),
                   st.object_seen.copy(), time.perf_counter() - t0, ep.steps)
