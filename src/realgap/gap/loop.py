"""The gap loop, run by itself: diagnose, add the leader, re-identify, until nothing is left to add;
then a swap pass where the model's values still drift.

Forward steps (at most `steps`): `diagnose`; stop at `noise`, when re-identification explains the
error, or when the leader is already in the spec; else add the leader and re-identify (`refit`),
from the prior and from where diagnose's refit left every element.

Swap pass: a missing effect bends the values the model has (`gap.drift`); an effect added early,
while something else was missing too, may stand in for another (heavier links for a hand payload).
So when the final model still drifts, each added effect is taken out in turn and the model without
it diagnosed; if that diagnosis leads with another effect, and the model with it instead fits as
well (within SAME of the floor) with fewer drifted values, or as many and fewer parameters, it
replaces the first; where that leader is one of the effects the first contains, so are all of those
together (link masses and a payload for link_inertia), and these need only fit as well (the first
reproduces anything they do: nested models, the smaller kept). An added effect that contains others is
tried even when nothing drifts. If nothing is missing without it (re-identification leads, or the
verdict is `noise`) and the model without it fits as well and drifts no more, it is dropped: a twin
added while another effect was still missing. These are stepwise selection's exchange and
elimination moves, judged by fit, then drift, then size, not by a threshold chosen on any case.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from realgap.gap.compare import compared_groups, group_view
from realgap.gap.diagnose import SAME, candidates, diagnose
from realgap.gap.drift import drifted
from realgap.gap.leastsq import map_fit
from realgap.gap.noise import noise_floor_of
from realgap.sim.modes import comparison_mode
from realgap.spec import ModelSpec, add_effect, remove_effect

STEPS = 4  # forward steps: three hidden effects and one to spare


def refit(spec: ModelSpec, m, start: dict | None = None) -> ModelSpec:
    """`spec` fitted to m, narrow sigmas (the loop's identification). In replay a short MAP least
    squares (identify's warm start; its CMA-ES takes minutes per step); in inverse dynamics `identify`
    itself (its linear solve is exact and takes a second). `start` (element name -> value: diagnose's
    refit with the effect added) is a second start, the cheaper end kept: from the prior a stick-slip
    effect's columns are zero while the grasp sticks, and least squares never moves it there.
    Elements the fitted group does not see at all but another measured group does (encoder backlash
    moves only the joint positions) are then fitted to that group, the rest held (`_unseen`)."""
    if not spec.free:
        return spec
    mode = comparison_mode(m)
    if mode.name != "replay":
        from realgap.gap.identify import IdentifyConfig, identify

        res = identify(spec, m, IdentifyConfig(seed=0), progress=False)
        return spec.with_distribution(res.mu, np.diag((0.05 * spec.std()) ** 2))
    x0 = np.array([start.get(n, v) for n, v in zip(spec.free_names, spec.mean())]) if start else None
    x = _map_best(spec, mode, x0)
    for g, keep in _unseen(spec, mode, x).items():
        # seen by another group only (encoder backlash: the joint positions): the torques' prior would
        # pull it back to its mean, so it is fitted to that group, everything else held at x
        sub = spec.with_fixed(x, keep=keep)
        x[keep] = _map_best(sub, group_view(mode, g), None if x0 is None else x0[keep])
    return spec.with_distribution(x, np.diag((0.05 * spec.std()) ** 2))


def _map_best(spec: ModelSpec, mode, x0: np.ndarray | None) -> np.ndarray:
    """A short MAP least squares of the mode's fitted group from the prior and, given, from x0: the
    cheaper end."""
    rep = mode.simulator(spec)
    y, floor = mode.observed.y.mean(axis=0), _floor(mode, mode.fit)
    try:
        x, _, hist = map_fit(rep, y, floor, iters=6, group=mode.fit)
        if x0 is not None:
            x2, _, hist2 = map_fit(rep, y, floor, iters=6, group=mode.fit, x0=x0)
            if hist2[-1] < hist[-1]:
                x = x2
    finally:
        rep.close()
    return x


def _floor(mode, group: str) -> float:
    """The group's noise floor as compare and diagnose judge it: repeated trials' spread, or one
    trial's (a real robot's log) own high-pass part."""
    return noise_floor_of(mode.observed.get(group), mode.observed.t).sigma


def _unseen(spec: ModelSpec, mode, x: np.ndarray) -> dict[str, list[int]]:
    """Free elements that leave the fitted group exactly as it is but move another compared group,
    by the group each moves most against that group's noise floor (one batched rollout, every
    element half a prior width from x)."""
    groups = compared_groups(mode)[1:]
    if not groups:
        return {}
    hi = spec.bounds()[1]
    step = 0.5 * spec.std()
    step = np.where(x + step <= hi, step, -step)
    rep = mode.simulator(spec)
    try:
        sig = rep.simulate(np.vstack([x, x + np.diag(step)]))
    finally:
        rep.close()

    def moved(g):  # RMS change of group g per element
        d = (sig[g][1:] - sig[g][:1]).reshape(len(x), -1)
        return np.sqrt((d**2).mean(axis=1))

    fit = moved(mode.fit)
    floors = {g: _floor(mode, g) for g in groups if g in sig}
    seen = {g: moved(g) / f for g, f in floors.items() if f > 0}
    out: dict[str, list[int]] = {}
    for k in np.flatnonzero(fit <= 1e-12 * np.abs(sig[mode.fit][0]).max()):
        g, by = max(seen.items(), key=lambda kv: kv[1][k], default=(None, None))
        if g is not None and by[k] > 0:
            out.setdefault(g, []).append(int(k))
    return out


@dataclass
class Step:
    action: str  # "add", "stop" (forward steps); "swap", "drop", "keep" (the swap pass)
    leader: str
    verdict: str
    rmse: float
    noise_floor: float
    ties: list
    drift: list
    explanation: str
    ranking: list
    effects: list  # the spec's effects after this step
    note: str = ""

    def as_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass
class LoopResult:
    spec: ModelSpec
    added: list[str]
    steps: list[Step] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {"added": self.added, "effects": list(self.spec.effects), "steps": [s.as_dict() for s in self.steps]}


def _step(action, d, spec, note="") -> Step:
    top = d["ranking"][0]
    return Step(action, top["effect"], d["verdict"], d["rmse"], d["noise_floor"], top.get("ties", []),
                [x["text"] for x in d["drift"]] + [x["text"] for x in top.get("drift", [])], d["explanation"],
                [{"effect": e["effect"], "rmse_after": e["rmse_after"], "ties": e.get("ties", [])}
                 for e in d["ranking"][:6]], list(spec.effects), note)


def _drift(spec: ModelSpec) -> list[dict]:
    return drifted(spec, spec.free, spec.mean())


def _rmse(spec: ModelSpec, m) -> float:
    from realgap.gap.compare import compare

    return compare(spec, m)["rmse"]


def _start(spec: ModelSpec, entry: dict) -> dict:
    return dict(zip(spec.free_names, spec.mean())) | entry.get("refit", {})


def close_gap(base: ModelSpec, m, steps: int = STEPS, swap: bool = True, log=None) -> LoopResult:
    """Run the loop from `base` (its own effects kept); `log(step)` is called after every step."""
    log = log or (lambda s: None)
    spec, added, out = refit(base, m), [], []
    for _ in range(steps):
        d = diagnose(spec, m)
        top = d["ranking"][0]
        done = d["verdict"] == "noise" or top["effect"] == "current_parameters" or top["effect"] in spec.effects
        if not done:
            base = add_effect(base, top["effect"])
            spec = refit(base, m, _start(spec, top))
            added.append(top["effect"])
        out.append(_step("stop" if done else "add", d, spec))
        log(out[-1])
        if done:
            break
    res = LoopResult(spec, added, out)
    return _swap_pass(res, base, m, log) if swap and added else res


def _swap_pass(res: LoopResult, base: ModelSpec, m, log) -> LoopResult:
    mode = comparison_mode(m)
    spec, floor = res.spec, _floor(mode, mode.fit)
    err, drift = _rmse(spec, m), _drift(spec)
    # effects whose own values drift first, then the latest added first; while nothing drifts, only
    # effects that contain others (a smaller effect may fit as well)
    own = lambda e: sum(x["element"].startswith(e + ".") for x in drift)  # noqa: E731
    cat = spec.catalogue
    for e in sorted(reversed(res.added), key=lambda e: -own(e)):
        if e not in res.added or not (drift or cat[e].contains):
            continue
        without = remove_effect(base, e)
        kept = {n: v for n, v in zip(spec.free_names, spec.mean()) if not n.startswith(e + ".")}
        spec_wo = refit(without, m, kept)
        d = diagnose(spec_wo, m)
        alt = d["ranking"][0]
        if alt["effect"] == "current_parameters" or d["verdict"] == "noise":
            # nothing is missing without it: dropped if the model then fits as well and drifts no more
            err_wo, drift_wo = _rmse(spec_wo, m), _drift(spec_wo)
            drop = err_wo <= err + SAME * floor and len(drift_wo) <= len(drift)
            if drop:
                base, spec, err, drift = without, spec_wo, err_wo, drift_wo
                res.added = [a for a in res.added if a != e]
            res.steps.append(_step("drop" if drop else "keep", d, spec,
                                   f"without {e}, RMSE {err_wo:.4f} and {len(drift_wo)} drifted values: "
                                   f"{'dropped, not needed' if drop else 'kept'}"))
            log(res.steps[-1])
            continue
        if alt["effect"] == e or alt["effect"] in spec_wo.effects:
            res.steps.append(_step("keep", d, spec, f"without {e}, the diagnosis leads with {alt['effect']}: kept"))
            log(res.steps[-1])
            continue
        # the leader instead; where the leader is one of the effects e contains, also all of those together
        # (link_inertia holds link masses and a payload: one alone may not fit as well as both)
        inside = [c for c in cat[e].contains if c in candidates(without)]
        options = [[alt["effect"]]] + ([[alt["effect"]] + [c for c in inside if c != alt["effect"]]]
                                       if alt["effect"] in inside and len(inside) > 1 else [])
        notes = []
        for new in options:
            base2 = without
            for c in new:
                base2 = add_effect(base2, c)
            spec2 = refit(base2, m, _start(spec_wo, alt))
            err2, drift2 = _rmse(spec2, m), _drift(spec2)
            # as good a fit, and fewer drifted values, or as many and fewer parameters; effects e contains
            # need only fit as well: e reproduces anything they do, so its extra freedom fitting no better
            # is no evidence for it (whatever it does to the drift, as diagnose's `_prefer_contained`)
            inner = all(c in cat[e].contains for c in new)
            better = err2 <= err + SAME * floor and (
                inner or (len(drift2), len(spec2.free)) < (len(drift), len(spec.free)))
            notes.append(f"with {' + '.join(new)} instead RMSE {err2:.4f} (was {err:.4f}), {len(drift2)} drifted "
                         f"values (were {len(drift)}), {len(spec2.free)} parameters (were {len(spec.free)}): "
                         f"{'swapped' if better else 'kept'}{f' (contained in {e})' if inner else ''}")
            if better:
                base, spec, err, drift = base2, spec2, err2, drift2
                i = res.added.index(e)
                res.added = res.added[:i] + new + res.added[i + 1:]
                break
        res.steps.append(_step("swap" if better else "keep", d, spec,
                               f"without {e}, {alt['effect']} leads; " + "; ".join(notes)))
        log(res.steps[-1])
    res.spec = spec
    return res
