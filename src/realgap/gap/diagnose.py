"""Which physical effect is missing? Rank catalogued effects by the error left after refitting them.

1. Re-identify the spec's own parameters (a short LM fit): `current_parameters`.
2. Linear screen (a first look): one batched finite-difference Jacobian of one augmented spec
   (own parameters + every candidate's) at that point; per candidate, the least-squares fit of
   the residual by the own and the candidate's columns.
3. Nonlinear screen (the ranking): every candidate is refitted together with the spec's own
   parameters by batched Levenberg-Marquardt (`gap.screen`) from several starts (its nominal,
   the linear estimate and three times it, each with the own parameters as re-identified and,
   when they drifted, at the catalogue's values), so a stiff spring seen from stiffness 0 and a
   spec whose damping already absorbed it reach the same answer. Ranked by refitted error.
4. Drift (`gap.drift`): own parameters far from their catalogued values are symptoms; among
   candidates that fit equally, one that lets them return ranks first.
5. Verdict: `noise`, `explained` or `unexplained`; it quotes refitted numbers only. Unexplained
   residuals are described by fractions in [0, 1] (`gap.describe`).
6. Every other measured group (joint positions, the door angle) against its own noise floor; one
   the torques' refit leaves far above it is diagnosed on its own (see `diagnose`).
"""

from __future__ import annotations

import contextlib
import itertools

import numpy as np

from realgap.gap.compare import compared_groups, group_errors, group_view
from realgap.gap.describe import words
from realgap.gap.drift import drifted, reference
from realgap.gap.screen import Fit, Screen, jacobian_columns, jacobians_at, simulate
from realgap.gap.linear import linear_fit, linear_mode
from realgap.gap.noise import noise_floor_of
from realgap.spec import ModelSpec, add_effect
from realgap.sim.modes import comparison_mode
from realgap.sim.scene import fields_written

NOISE_OK = 1.1  # RMSE within this factor of the noise floor: nothing left to add
EXPLAINED_OK = 1.3  # after adding the leading effect, RMSE within this factor: explained
TIE = 0.9  # candidates whose fitted signals are this collinear and reduce nearly as much tie
SAME = 0.05  # errors within this fraction of the noise floor are the same error
PRIOR_SCALE = 10.0  # smooth elements' prior widened as in `leastsq.map_fit`: it holds only unseen directions
STARTS = (1.0, 3.0)  # candidate starts: nominal + k * (linear estimate - nominal), besides the nominal
ITERS = 5  # LM iterations of the batched screen
LAMBDAS = (0.3, 3.0)  # LM damping trials per fit and iteration, relative to its current damping
REFRESH_MAX = 2  # candidates with at most this many elements get their columns re-differenced
PROFILE = (3.0, 10.0, 30.0, 100.0)  # catalogue spreads from nominal: held values of a scalar candidate's profile
# a stick-slip candidate's elements held together at 1 and 2 catalogue spreads (the prior's own range): while
# the grasp sticks, its columns are zero and a refit from nominal never moves (3x finger friction, dev seed 7).
# Where the candidate has several contacts (a pad per finger), every contact is held up, level or down
# (a full factorial at each spread): one pad may slip while the other grips, which no common value
# reaches (dev seed 7, pads 0.95 / 0.05 beside a 2 N·m/rad spring: held together the refit ends at 2.32x
# the floor, behind a joint-armature twin)
ROUGH = (1.0, 2.0)
FACTORIAL_MAX = 3  # contacts held in a full factorial (3^n - 1 points per spread); beyond, together and alone
# openings of the record the refinement fits first, growing: half, then three quarters (the remainder
# halved), then all of it. One opening (0.5) missed a 6 N·m/rad door spring: the door moves only in
# the record's second half and the grasp slips in its last quarter (development seed 7: 4.23x -> 1.08x)
HORIZONS = (0.5, 0.75)
REFINE = 3  # leaders of the first refits that resume with fresh Jacobians when none came near the floor
GROUP_SHOWS = 3.0  # another measured group this many times its own floor after the leader: diagnosed on its own


def candidates(spec: ModelSpec) -> list[str]:
    """Catalogued effects for the spec's task that it lacks and that have a parameter to fit."""
    return [n for n, e in spec.catalogue.items() if n not in spec.effects and any(p.spread > 0 for p in e.params)]


def nested(spec: ModelSpec) -> list[dict]:
    """Catalogued effects the spec lacks but one of its effects reproduces exactly (`Effect.contains`):
    present or not, no measurement can tell, so no diagnosis will add them."""
    cat = spec.catalogue
    return [{"effect": a, "in": b, "text": f"{a} is contained in {b} (in the spec): these data cannot show whether "
                                           f"{a} is present, its signals are {b}'s"}
            for b in spec.effects for a in cat[b].contains if a not in spec.effects]


def _linear_or_none(sim, y, floor, group, at):
    """`linear_fit` linearised at `at`, else at the prior's centre, else None (the screen's fit stands):
    where the prior's map to the inertial parameters is degenerate its normal equations are singular."""
    for where in (at, None):
        try:
            return linear_fit(sim, y, floor, group, at=where)
        except np.linalg.LinAlgError:
            continue
    return None


def _clash_free(spec: ModelSpec, names: list[str]) -> tuple[list[str], list[str]]:
    """`names` split into those writing no model entry the spec's own effects write, and the rest."""
    own = set().union(*(fields_written(spec.task, n) for n in spec.effects))
    free = [n for n in names if not fields_written(spec.task, n) & own]
    return free, [n for n in names if n not in free]


def _augmented(spec: ModelSpec, names: list[str]) -> ModelSpec:
    for n in names:
        spec = add_effect(spec, n)
    return spec


def _lsq(r: np.ndarray, A: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Squared error removed by the least-squares fit of r by the columns of A, the fit, the coefficients."""
    if A.shape[1] == 0:
        return 0.0, np.zeros_like(r), np.zeros(0)
    scale = np.linalg.norm(A, axis=0)
    keep = scale > 0
    c, *_ = np.linalg.lstsq(A[:, keep] / scale[keep], r, rcond=None)
    coef = np.zeros(A.shape[1])
    coef[keep] = c / scale[keep]
    fit = A @ coef
    return float(r @ r - (r - fit) @ (r - fit)), fit, coef


class _Group:
    """One augmented spec (the spec + some candidates) with its simulator and prior in element space."""

    def __init__(self, spec: ModelSpec, names: list[str], mode, y, floor, nthread):
        self.spec, self.aug = spec, (aug := _augmented(spec, names))
        self.elems = aug.free
        self.effect_of = np.array([e.effect for e in self.elems])
        self.own = np.isin(self.effect_of, list(spec.effects))
        self.nom, spread, _ = reference(aug, self.elems)
        self.lo, self.hi = aug.bounds()
        # own elements: centred where the spec has them, at least as wide as the catalogue's prior (an
        # identified spec's narrow sigma must not pin a value a missing effect bent)
        self.sd = np.where(self.own, np.maximum(aug.std(), spread), spread)
        self.smooth = np.array([e.smooth for e in self.elems])
        self.mu = aug.mean()
        self.rep = mode.simulator(aug, nthread=nthread)
        self.scr = Screen(self.rep, mode.fit, y.mean(axis=0), floor, self.mu,
                          self.sd * np.where(self.smooth, PRIOR_SCALE, 1.0), self.lo, self.hi, 0.5 * self.sd)
        self.fit = mode.fit

    def jacobian(self, x, cols):
        return jacobian_columns(self.rep, x, list(cols), 0.5 * self.sd, self.fit, self.lo, self.hi)

    def current(self) -> Fit:
        """Re-identify the own parameters (from the spec, and from the catalogue's values if they differ)."""
        own, mu = self.own, self.mu
        back = np.where(own, self.nom, mu)
        cur = Fit("current_parameters", own, [mu] + ([back] if np.any(np.abs(mu - back)[own] > self.sd[own]) else []))
        if own.any():
            J = np.zeros((self.scr.y.size, len(self.elems)))
            J[:, own] = self.jacobian(mu, np.flatnonzero(own))
            self.scr.run([cur], J, iters=4)
        else:
            s0 = simulate(self.rep, mu[None], self.fit)[0]
            cur.x, cur.sim, cur.cost, cur.cov = mu, s0, self.scr.cost(s0, mu, own), np.zeros((0, 0))
        return cur

    def screen(self, names, cur: Fit, cur_x_own: np.ndarray, gone: float, mse: float, ceiling: float, lin: dict,
               back_start: bool) -> tuple[list[Fit], list[str]]:
        """Linear first look and nonlinear refits of `names`; also the names whose columns are all zero
        here (an effect writing the same model field as another of this spec is shadowed by it)."""
        own, lo, hi = self.own, self.lo, self.hi
        base = self.mu.copy()
        base[own] = cur_x_own
        J = self.jacobian(base, range(len(self.elems)))
        sim_base = cur.sim if cur is not None else simulate(self.rep, base[None], self.fit)[0]
        r = self.scr.y - sim_base
        back = np.where(own, self.nom, base)
        fits, shadowed = [], []
        for n in names:
            mine = self.effect_of == n
            if not np.abs(J[:, mine]).any():
                shadowed.append(n)
                continue
            mask = own | mine
            red, _, coef = _lsq(r, J[:, mask])
            lin[n] = min(ceiling, max(0.0, (gone + red / r.size) / mse))
            step = np.zeros(len(self.elems))
            step[mask] = coef
            starts = [base] + [np.clip(base + k * step, lo, hi) for k in STARTS]
            if back_start:  # also from the catalogue's values
                starts += [np.where(own, back, s) for s in starts]
            # scalar effects (a spring, a delay, a payload) are the strongly nonlinear ones: their columns
            # are re-differenced where the fit moved far; per-joint effects rely on the Broyden updates
            f = Fit(n, mask, starts, refresh=mine & self.smooth if mine.sum() <= REFRESH_MAX else None)
            f.group = self
            fits.append(f)
        run = fits + ([cur] if cur is not None and cur.mask.any() else [])
        if cur is not None:
            cur.starts = [cur.x]
        if run:
            self.scr.run(run, J, iters=ITERS, lambdas=LAMBDAS)
        self.J = J
        self.base = base
        return fits, shadowed

    def refine(self, fits: list[Fit], leaders: list[Fit]) -> None:
        """Continuation for scalar candidates whose cost is not convex together with the own parameters
        (a stiff spring or a large hinge friction: with the hinge damping at its prior, the true value
        fits worse than none, so a refit from nominal stops there), and for stick-slip candidates (finger
        friction: while the grasp sticks a small change does nothing, so the columns at nominal are zero).
        The candidate is held at PROFILE spreads from its nominal, a stick-slip one's elements together and
        each contact up, level or down, at ROUGH spreads (both sides unless one-sided), while the own
        parameters are re-identified, each from a fresh Jacobian; the candidate's full refit then resumes
        from its best held point and, apart, from its own end, with a fresh Jacobian every iteration (a
        flat, curved valley such as payload against the masses is not followed by Broyden updates). A refit that ends lower
        replaces the first one. The refit is a growing horizon (`Screen.grow`): the openings HORIZONS of
        the record, where the misfit is smooth in the parameters, then all of it (a hinge's friction of
        2.2 N·m: on the whole record the cost has a well ±2 % wide around the truth, on the pull alone it
        is convex; a 6 N·m/rad spring: ±2 % on the whole record, where the grasp slips at its end).
        The leaders (of every group) resume with fresh Jacobians as well, so a
        per-joint twin of a scalar effect is refined alike. All held points of all fits, and then all
        restarts, are one batched screen each."""
        profiled = [f for f in fits if ((self.effect_of[f.mask & ~self.own] == f.name).sum() == 1
                                      and self.smooth[f.mask & ~self.own].all())
                    or not self.smooth[f.mask & ~self.own].any()]
        best = self._held(profiled)
        # each refit resumes from its own end and, apart, from its best held point, with fresh Jacobians: a
        # held point that costs more than the end may still lie in the better basin (with the candidate held,
        # the own parameters refit from where they drifted return only partly; dev seed 7, a slipping pad)
        again = [(f, x) for f in fits if any(f is g for g in profiled + leaders)
                 for x in [f.x] + ([best[f.name][1]] if f.name in best else [])]
        if not again:
            return
        # a growing horizon: first the record's opening, then all of it from there and from the start
        cols = [np.flatnonzero(f.mask) for f, _ in again]
        Js = jacobians_at(self.rep, [(x, c) for (_, x), c in zip(again, cols)], self.scr.step, self.fit, self.lo, self.hi)
        opened = [Fit(f.name, f.mask, [x], J=Jr) for (f, x), Jr in zip(again, Js)]
        opened = self.scr.grow(opened, self.J, HORIZONS, iters=ITERS, lambdas=LAMBDAS)
        Js = jacobians_at(self.rep, [(o.x, c) for o, c in zip(opened, cols)], self.scr.step, self.fit, self.lo, self.hi)
        restarts = [Fit(f.name, f.mask, [o.x, x], J=Jr, group=self) for (f, x), o, Jr in zip(again, opened, Js)]
        self.scr.run(restarts, self.J, iters=ITERS, lambdas=LAMBDAS, fresh=True)
        for (f, _), r in zip(again, restarts):
            if r.cost < f.cost:
                f.x, f.sim, f.cost, f.cov, f.start = r.x, r.sim, r.cost, r.cov, "refined"
                f.history += r.history

    def exact(self, fits: list[Fit], mode, y: np.ndarray, floor: float, nthread) -> None:
        """Where the torque is linear in the parameters (inverse dynamics), each fit finishes with
        identification's own solve (`gap.linear_fit`) of the spec with its candidate added, linearised
        where the screen ended, kept if it fits better: with the 70 inertial parameters free and a sensor
        gain multiplying them, a few LM iterations stop short of what `identify` then reaches."""
        names = [e.name for e in self.elems]
        for f in fits:
            sub = self.spec if f.name == "current_parameters" else add_effect(self.spec, f.name)
            pos = np.array([names.index(e.name) for e in sub.free], int)
            if not pos.size:
                continue
            sim = mode.simulator(sub, nthread=nthread)
            try:
                lin = _linear_or_none(sim, y, floor, self.fit, f.x[pos])
            finally:
                sim.close()
            if lin is None:
                continue
            x = f.x.copy()
            x[pos] = lin.x
            s = simulate(self.rep, x[None], self.fit)[0]
            c = self.scr.cost(s, x, f.mask)
            if c < f.cost:
                f.x, f.sim, f.cost, f.start = x, s, c, "linear"
                if set(pos) == set(np.flatnonzero(f.mask)):
                    order = np.argsort(pos)  # sub's free elements in the augmented spec's order
                    f.cov = lin.cov[np.ix_(order, order)]

    def _held(self, fits: list[Fit]) -> dict[str, tuple[float, np.ndarray]]:
        """Each profiled fit's profile: the own parameters refitted with the candidate held away from
        nominal, a scalar at PROFILE spreads, a stick-slip candidate's contacts each up, level
        or down at ROUGH spreads; name -> (cost with the held values' prior, the best held point)."""
        own = np.flatnonzero(self.own)
        held = []
        for f in fits:
            js = np.flatnonzero(f.mask & ~self.own)
            spread, nom, lo, hi = self.sd[js], self.nom[js], self.lo[js], self.hi[js]
            sides = (1.0,) if np.all(nom - lo < spread) else (1.0, -1.0)
            grid = PROFILE if self.smooth[js].all() else ROUGH
            # the held directions: all elements together; a stick-slip candidate's contacts (its elements'
            # index: a pad) each up, level or down
            index = np.array([self.elems[j].index for j in js])
            contacts = np.unique(index) if not self.smooth[js].any() else np.zeros(1, int)
            index = index if contacts.size > 1 else np.zeros(js.size, int)
            signs = _contact_signs(contacts.size, sides)
            values = {tuple(np.clip(nom + np.array(sg)[np.searchsorted(contacts, index)] * k * spread, lo, hi))
                      for sg in signs for k in grid} - {tuple(nom)}
            for v in sorted(values):
                x = self.base.copy()
                x[js] = v
                held.append((f, js, x))
        if not held:
            return {}
        Js = jacobians_at(self.rep, [(x, own) for _, _, x in held], self.scr.step, self.fit, self.lo, self.hi)
        hold = [Fit(f.name, self.own.copy(), [x], J=Jh) for (f, _, x), Jh in zip(held, Js)]
        if own.size:
            self.scr.run(hold, self.J, iters=ITERS, lambdas=LAMBDAS)
        else:
            for h, (_, _, x) in zip(hold, held):
                h.x, h.sim = x, simulate(self.rep, x[None], self.fit)[0]
                h.cost = self.scr.cost(h.sim, x, h.mask)
        best = {}
        for h, (f, js, x) in zip(hold, held):
            c = h.cost + float((((x[js] - self.scr.mu[js]) / self.scr.sd[js]) ** 2).sum())  # the held values' prior
            if c < best.get(f.name, (np.inf,))[0]:
                best[f.name] = (c, h.x)
        return best


def _contact_signs(n: int, sides: tuple[float, ...]) -> list[tuple[float, ...]]:
    """Per held point, each contact's direction: every contact up, level or down (3^n - 1 points),
    or, beyond FACTORIAL_MAX contacts, all together and each alone."""
    if n <= FACTORIAL_MAX:
        return [sg for sg in itertools.product(sides + (0.0,), repeat=n) if any(sg)]
    return [(s,) * n for s in sides] + [tuple(s * (i == k) for i in range(n)) for k in range(n) for s in sides]


def _signals(mode, spec: ModelSpec, x: np.ndarray, nthread) -> dict[str, np.ndarray]:
    """Every group the mode simulates for spec's elements at x: group -> (T, channels)."""
    rep = mode.simulator(spec, nthread=nthread)
    try:
        return {g: v[0] for g, v in rep.simulate(x[None]).items()}
    finally:
        rep.close()


def _one_blas_thread():
    """BLAS on one thread: diagnose's solves are small (a few hundred columns at most), and a
    multi-threaded OpenBLAS on a loaded 2-core machine spins: a 98x98 least squares took 95 ms on
    the default threads against 7 ms on one (load average ~10), a 24000x20 one 0.37 s against 0.04 s."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - a dependency (pyproject); without it BLAS keeps its threads
        return contextlib.nullcontext()
    return threadpool_limits(1, user_api="blas")


def diagnose(spec: ModelSpec, measurements, top: int = 3, nthread: int | None = None, refine: bool = True) -> dict:
    """Rank the candidate effects; `top` is kept for the CLI (every candidate is refitted now).
    BLAS runs on one thread throughout (`_one_blas_thread`); the simulator keeps `nthread`.
    `refine=False` skips `_Group.refine` (the continuation and growing horizon run when no refit
    comes near the floor): the first refits' answer, at a fraction of an unexplained case's cost.

    The fitted group (torques) is diagnosed first. Every other measured group the model predicts
    (joint positions, the door angle) is then compared against its own noise floor, before and
    after the leader's refit (re-identification's, when it alone brings the torques within
    EXPLAINED_OK of their floor); a group that refit leaves clearly above its floor (GROUP_SHOWS) is
    diagnosed on its own, so an effect visible only there (encoder backlash) is found from it. When
    the torques need no effect and such a group names one, that group's diagnosis is the answer."""
    with _one_blas_thread():
        return _diagnose(spec, measurements, nthread, refine)


def _diagnose(spec: ModelSpec, measurements, nthread: int | None, refine: bool = True) -> dict:
    mode = comparison_mode(measurements)
    out, base_sig, refs = _diagnose_group(spec, mode, nthread, refine)
    out["group"] = mode.fit
    cur = next(e for e in out["ranking"] if e["effect"] == "current_parameters")
    # the torques need no effect when re-identification alone brings them within EXPLAINED_OK
    torques_need_none = out["verdict"] == "noise" or cur["rmse_after"] <= EXPLAINED_OK * out["noise_floor"]
    # the other groups are diagnosed with the torques' answer held: the leader (if an effect is needed)
    # added, every element at its refitted value (positions alone would let unseen masses roam)
    leader = "current_parameters" if torques_need_none else out["ranking"][0]["effect"]
    lead_sig, lead_values = refs[leader]
    held = spec if leader == "current_parameters" else add_effect(spec, leader)
    held = held.with_fixed(np.array([lead_values[e.name] for e in held.free]))
    before, after = group_errors(mode, base_sig), group_errors(mode, lead_sig)
    groups = {mode.fit: {**before[mode.fit], "after_leader": after[mode.fit]["rmse"], "verdict": out["verdict"],
                         "leader": out["ranking"][0]["effect"], "reference_fit": leader}}
    for g in compared_groups(mode)[1:]:
        if g not in before or before[g]["ratio"] is None:
            continue
        e = {**before[g], "after_leader": after[g]["rmse"], "after_leader_ratio": after[g]["ratio"]}
        if after[g]["ratio"] > GROUP_SHOWS:
            sub = _diagnose_group(held, group_view(mode, g), nthread, refine)[0]
            sub["group"] = g
            e.update(verdict=sub["verdict"], leader=sub["ranking"][0]["effect"], explanation=sub["explanation"],
                     ranking=sub["ranking"][:5])
            if torques_need_none and sub["verdict"] == "explained" and e["leader"] != "current_parameters":
                sub["groups"] = groups
                sub["explanation"] = (f"{mode.fit}: {out['explanation']}; but {g} ({before[g]['description']}) stays "
                                      f"{after[g]['ratio']:.0f}x its noise floor after that, and from {g} (the "
                                      f"{mode.fit} fit's values held): " + sub["explanation"])
                sub["drift"] = out["drift"]
                sub["fitted_group_diagnosis"] = {k: out[k] for k in ("verdict", "explanation", "rmse", "noise_floor")}
                out = sub
        groups[g] = e
    out["groups"] = groups
    out["nested"] = nested(spec)
    if out["nested"]:
        out["explanation"] += "; " + "; ".join(x["text"] for x in out["nested"])
    from realgap.gap.design import annotate_diagnosis  # blind spots; the motions that expose them or split ties

    annotate_diagnosis(out, spec, mode, nthread)
    return out


def _diagnose_group(spec: ModelSpec, mode, nthread: int | None = None, refine: bool = True):
    """The diagnosis of the mode's fitted group; also every group's signal of the spec as given and
    of the leader's refit."""
    y = mode.observed.y  # the fitted group: (N trials, T, C)
    N, T, C = y.shape
    # repeated trials: their spread; one trial (a real robot's log): the signal's own high-pass part
    nf = noise_floor_of(y, mode.observed.t)
    if not np.isfinite(nf.sigma):
        raise ValueError(f"no noise floor for these measurements: {'; '.join(nf.notes)}")
    floor = nf.sigma
    err = lambda s: float(((y.reshape(N, -1) - s[None]) ** 2).mean())  # noqa: E731  per-trial MSE
    # the error of the spec as given (the augmented spec's candidates at nominal are not all off)
    base_sig = _signals(mode, spec, spec.mean(), nthread)
    mse = err(base_sig[mode.fit].reshape(-1))
    rmse = float(np.sqrt(mse))
    ceiling = max(0.0, 1.0 - floor**2 / mse)  # a linear fit also fits noise: no prediction below the floor
    # a candidate writing a model entry an own effect writes would overwrite it (it comes later in the
    # augmented spec) and leave re-identification without that parameter: such candidates wait for a
    # later group, which re-identification (the first group's) does not use
    todo, later = _clash_free(spec, candidates(spec))
    groups, fits, lin, cur, invisible = [], [], {}, None, []
    try:
        while todo or cur is None:
            g = _Group(spec, todo, mode, y, floor, nthread)
            groups.append(g)
            first = cur is None
            if first:
                cur = g.current()
                cur.group = g
                x_own = cur.x[g.own]
                gone = mse - err(cur.sim)
                back_start = cur.start == 0 and np.any(np.abs(cur.x - g.nom)[g.own] > g.sd[g.own])
            new, shadowed = g.screen(todo, cur if first else None, x_own, gone, mse, ceiling, lin, back_start)
            fits += new
            # shadowed effects get an augmented spec of their own, until none is left or none is visible
            if later:
                todo, later = shadowed + later, []
            else:
                todo, invisible = (shadowed, []) if len(shadowed) < len(todo) else ([], shadowed)
        # no refit near the floor: scalar candidates get a continuation from held values, and they and the
        # leaders resume with fresh Jacobians (`_Group.refine`)
        if refine and min(err(f.sim) for f in [cur] + fits) > (EXPLAINED_OK * floor) ** 2:
            leaders = sorted(fits, key=lambda f: f.cost)[:REFINE]
            for g in groups:
                g.refine([f for f in fits if f.group is g], leaders)
        if linear_mode(mode):
            for g in groups:
                g.exact([f for f in [cur] + fits if f.group is g], mode, y, floor, nthread)
        pinned = _pinned_refits(groups, cur, fits, err, SAME * floor)
    finally:
        for g in groups:
            g.rep.close()
    fits = [cur] + fits
    r = cur.group.scr.y - cur.sim
    ranking = [_entry(f, err, mse, lin) for f in fits]
    for e in ranking:
        if e["effect"] in pinned:
            e["rmse_pinned"] = float(np.sqrt(err(pinned[e["effect"]])))
    ranking.sort(key=lambda e: e["rmse_after"])
    cur_e = next(e for e in ranking if e["effect"] == "current_parameters")
    # an effect ranks above re-identification only if it removes clearly more error
    if ranking[0] is not cur_e and ranking[0]["rmse_after"] > cur_e["rmse_after"] - SAME * floor:
        ranking.remove(cur_e)
        ranking.insert(0, cur_e)
    sims = {f.name: f.sim - cur.sim for f in fits}
    _mark_ties(ranking, sims, floor)
    _prefer_contained(ranking, spec.catalogue)
    if linear_mode(mode):
        _contained_together(spec, mode, ranking, y, floor, err, nthread)
    _prefer_no_drift(ranking, floor)
    linear_order = sorted(lin, key=lambda n: -lin[n])
    out = {"ranking": ranking, "rmse": rmse, "noise_floor": floor, "noise": nf.as_dict(), "mode": mode.name, "unit": mode.unit,
           "drift": cur_e["drift"], "not_visible": invisible, "linear_first": linear_order[0] if linear_order else None}
    out["disagreements"] = _disagreements(ranking, linear_order, floor, mode.unit)
    obs = mode.observed
    resid = (cur.group.scr.y - ranking[0]["_sim"] if ranking[0]["effect"] != "current_parameters" else r).reshape(T, C)
    q = obs.q.mean(axis=0) if obs.q is not None else None
    dq = obs.dq.mean(axis=0) if obs.dq is not None else None
    out["residual_text"], out["residual_patterns"] = words(resid, obs.t, cur.sim.reshape(T, C), mode.channels, q, dq)
    out["verdict"], out["explanation"] = _verdict(rmse, floor, ranking, out, mode.unit)
    # every group's signals and the values of the leader's and of re-identification's refits
    refs = {}
    for f in fits:
        if f.name in (ranking[0]["effect"], "current_parameters"):
            refs[f.name] = (_signals(mode, f.group.aug, f.x, nthread),
                            {e.name: float(v) for e, v in zip(f.group.elems, f.x)})
    for e in ranking:
        e.pop("_sim")
    return out, base_sig, refs


def _pinned_refits(groups: list[_Group], cur: Fit, fits: list[Fit], err, same: float) -> dict[str, np.ndarray]:
    """Does a candidate let drifted values return? Every fit refitted with the drifted own elements
    held at their catalogue values (the widened prior alone pulls nothing back): name -> signal.
    Re-identification is refitted so first: if it fits as well with them held (within `same`), the
    drift is no evidence (`_verdict`) and the candidates' pinned refits would decide nothing."""
    g0 = cur.group
    own = np.flatnonzero(g0.own)
    names = {d["element"] for d in drifted(g0.aug, [g0.elems[i] for i in own], cur.x[own])}
    if not names:
        return {}

    def pinned(g: _Group, todo: list[Fit]) -> dict[str, np.ndarray]:
        pin = np.array([e.name in names for e in g.elems])
        new = [Fit(f.name, f.mask & ~pin, [np.where(pin, g.nom, f.x)], group=g) for f in todo]
        g.scr.run(new, g.J, iters=ITERS, lambdas=LAMBDAS)
        return {f.name: f.sim for f in new}

    out = pinned(g0, [cur])
    if np.sqrt(err(out[cur.name])) <= np.sqrt(err(cur.sim)) + same:
        return out
    for g in groups:
        out.update(pinned(g, [f for f in fits if f.group is g]))
    return out


def _entry(f: Fit, err, mse, lin) -> dict:
    """A ranking entry from a finished fit: refitted error, the effect's values and sigmas, drift."""
    elems, effect_of, spec = f.group.elems, f.group.effect_of, f.group.aug
    after = err(f.sim)
    idx = np.flatnonzero(f.mask)
    sd = np.sqrt(np.clip(np.diag(f.cov), 0, None)) if f.cov is not None and f.cov.size else np.zeros(len(idx))
    mine = [k for k, i in enumerate(idx) if f.name == "current_parameters" or effect_of[i] == f.name]
    e = {"effect": f.name, "predicted_reduction": max(0.0, 1.0 - after / mse), "rmse_after": float(np.sqrt(after)),
         "method": "refit", "linear_reduction": lin.get(f.name),
         "fitted": {elems[idx[k]].name: float(f.x[idx[k]]) for k in mine},
         "uncertainty": {elems[idx[k]].name: float(sd[k]) for k in mine},
         # every element of the refit, the spec's own too: where an identification with the effect added can start
         "refit": {elems[i].name: float(f.x[i]) for i in idx},
         "drift": drifted(spec, [elems[i] for i in idx], f.x[idx]), "start": f.start, "_sim": f.sim}
    return e


# What motion separates effects that these data cannot tell apart.
HINTS = {
    frozenset({"payload", "link_mass"}): "rotate the wrist (joints 5-7) through large angles: a hand payload "
                                         "loads them, a heavier upper link does not",
    frozenset({"joint_friction", "joint_stribeck"}): "sweep slow, steady joint velocities: Stribeck friction "
                                                     "rises over its velocity scale, Coulomb friction jumps",
    frozenset({"sensor_bias", "payload"}): "hold still in two postures: a bias is posture-independent, gravity is not",
    frozenset({"sensor_gain", "payload"}): "move without load changes: a gain scales every torque, a payload adds gravity",
}


def _mark_ties(ranking: list[dict], sims: dict[str, np.ndarray], floor: float) -> None:
    """Refits that leave the same error and whose fitted signals are collinear (or both fit to the noise) tie."""
    for a in ranking:
        a["ties"] = []
        for b in ranking:
            if b is a or "current_parameters" in (a["effect"], b["effect"]):
                continue
            fa, fb = sims[a["effect"]], sims[b["effect"]]
            na, nb = np.linalg.norm(fa), np.linalg.norm(fb)
            same_error = abs(a["rmse_after"] - b["rmse_after"]) <= SAME * floor
            both_fit = max(a["rmse_after"], b["rmse_after"]) <= EXPLAINED_OK * floor
            collinear = na > 0 and nb > 0 and abs(fa @ fb) / (na * nb) >= TIE
            if same_error and (both_fit or collinear):
                a["ties"].append(b["effect"])
        if a["ties"]:
            a["tell_apart"] = [HINTS.get(frozenset({a["effect"], t}),
                                         "excite the joints where the two effects' torque signatures differ")
                               for t in a["ties"]]


def _prefer_contained(ranking: list[dict], catalogue) -> None:
    """A leader tied with an effect it contains (link_inertia with a payload) yields to it: the smaller
    effect fits as well, and the larger would fit anything the smaller does."""
    lead = ranking[0]
    if lead["effect"] not in catalogue:
        return
    inner = [e for e in ranking if e["effect"] in lead.get("ties", []) and e["effect"] in catalogue[lead["effect"]].contains]
    if inner:
        ranking.remove(inner[0])
        ranking.insert(0, inner[0])


def _contained_together(spec: ModelSpec, mode, ranking: list[dict], y, floor: float, err, nthread) -> None:
    """A leader whose contained effects (two or more) together fit as well (identification's linear solve,
    within SAME of the floor) yields to the best of them, its entry noting the rest: fewer, physically
    specific parameters (link masses and a payload rather than every inertial parameter)."""
    lead, cat = ranking[0], spec.catalogue
    inner = [n for n in cat[lead["effect"]].contains if n not in spec.effects] if lead["effect"] in cat else []
    entries = [e for e in ranking if e["effect"] in inner]
    if len(inner) < 2 or not entries:
        return
    sub = _augmented(spec, inner)
    sim = mode.simulator(sub, nthread=nthread)
    try:
        lin = _linear_or_none(sim, y, floor, mode.fit, None)
        s = sim.simulate(lin.x[None])[mode.fit][0].reshape(-1) if lin is not None else None
    finally:
        sim.close()
    together = float(np.sqrt(err(s))) if s is not None else np.inf
    if together <= lead["rmse_after"] + SAME * floor:
        best = min(entries, key=lambda e: e["rmse_after"])
        best["together"] = {"effects": inner, "rmse_after": together, "instead_of": lead["effect"]}
        ranking.remove(best)
        ranking.insert(0, best)


def _prefer_no_drift(ranking: list[dict], floor: float) -> None:
    """Among the leader and its ties, the one whose fit bends fewest catalogued values ranks first."""
    lead = ranking[0]
    if lead["effect"] == "current_parameters" or not lead["ties"]:
        return
    group = [lead] + [e for e in ranking if e["effect"] in lead["ties"]]
    best = min(group, key=lambda e: (len(e["drift"]), e["rmse_after"]))
    if best is not lead and len(best["drift"]) < len(lead["drift"]):
        ranking.remove(best)
        ranking.insert(0, best)


def _disagreements(ranking: list[dict], linear_order: list[str], floor: float, u: str) -> list[str]:
    """Where the linear first look and the refits disagree about the leaders."""
    refit = [e["effect"] for e in ranking if e["effect"] != "current_parameters"]
    by = {e["effect"]: e for e in ranking}
    out = []
    for n in linear_order[:3]:
        if n not in refit[:3]:
            out.append(f"{n}: linear screen {by[n]['linear_reduction']:.0%}, refitted it leaves "
                       f"{by[n]['rmse_after']:.4f} {u} (refit rank {refit.index(n) + 1})")
    for n in refit[:3]:
        if n not in linear_order[:3]:
            out.append(f"{n}: refit rank {refit.index(n) + 1} ({by[n]['rmse_after']:.4f} {u}), linear screen rank "
                       f"{linear_order.index(n) + 1} ({by[n]['linear_reduction']:.0%})")
    return out


def _drift_words(entries: list[dict]) -> str:
    return "; ".join(d["text"] for d in entries)


def _verdict(rmse, floor, ranking, out, u) -> tuple[str, str]:
    best = ranking[0]
    after = best["rmse_after"]
    cur = next(e for e in ranking if e["effect"] == "current_parameters")
    drift = cur["drift"]
    # candidates that fit as well as re-identification and bring drifted values back
    # ... judged with the drifted values held at the catalogue's: only if re-identification then fits
    # clearly worse is the drift evidence, and a candidate that fits as well with them held lets them return
    pinned_cur = cur.get("rmse_pinned", cur["rmse_after"])
    fixers = sorted((e for e in ranking if e is not cur and "rmse_pinned" in e
                     and pinned_cur > cur["rmse_after"] + SAME * floor
                     and e["rmse_pinned"] <= cur["rmse_after"] + SAME * floor), key=lambda e: e["rmse_pinned"])
    warn = ""
    if drift:
        warn = (f"; drift: re-identified, {_drift_words(drift)}"
                + (f" ({fixers[0]['effect']} would let it return)" if fixers else
                   " and no catalogued effect lets it return (a mis-set value, or a cause outside the catalogue)"))
    if best is not cur and best["drift"]:
        warn += f"; {best['effect']} bends catalogued values: {_drift_words(best['drift'])}"
    if rmse <= NOISE_OK * floor and not (drift and fixers):
        return "noise", (f"RMSE {rmse:.4f} {u} is within {NOISE_OK}x the noise floor {floor:.4f} {u}: "
                         "nothing left for an effect to explain" + warn)
    if best is cur and drift and fixers and cur["rmse_after"] <= EXPLAINED_OK * floor:
        f = fixers[0]
        return "explained", (f"adding {f['effect']} fits as well as re-identification ({f['rmse_pinned']:.4f} {u}, "
                             f"noise floor {floor:.4f}) with the drifted values held at the catalogue's: {_drift_words(drift)}")
    if best.get("together"):
        t = best["together"]
        after = min(after, t["rmse_after"])
        warn += (f"; {' and '.join(t['effects'])} together leave {t['rmse_after']:.4f} {u}, as {t['instead_of']} "
                 f"(which contains them) does: added one at a time, {best['effect']} first")
    if best is not cur and after <= EXPLAINED_OK * floor:
        tie = f" (indistinguishable here from {', '.join(best['ties'])})" if best.get("ties") else ""
        return "explained", (f"adding {best['effect']}{tie} and refitting brings RMSE from {rmse:.4f} to {best['rmse_after']:.4f} "
                             f"{u} (noise floor {floor:.4f})" + warn)
    if best is cur and after <= EXPLAINED_OK * floor:
        return "explained", ("re-identifying the current parameters explains the error "
                             f"({after:.4f} {u}, noise floor {floor:.4f}); no effect is missing" + warn)
    return "unexplained", (f"no catalogued effect brings the error near the noise floor {floor:.4f} {u}: the best, "
                           f"{best['effect']}, leaves {best['rmse_after']:.4f} {u} ({best['rmse_after'] / floor:.1f}x the floor) after refitting; "
                           f"the cause may lie outside the catalogue. {out['residual_text']}" + warn)
