"""Experiment design: the motion to record next, and what these measurements cannot see.

Information. With N repeated trials of per-sample noise s (the spread between trials), the
trial mean's noise is v = s^2 / N, and the Fisher information of the fitted signal at the
spec's mean (Phi*'s mu) is J^T J / v, J the central-difference Jacobian (one batched rollout
of the stencil, steps of half the spec's sigma, as the least-squares fit takes). The fit's
prior, widened by PRIOR_SCALE, is added. A candidate segment (the task's `segments` hook:
short scripted motions that continue from the end of the recorded command) is appended to
the command and the Jacobian taken over the whole appended record: the recorded part is
simulated exactly as before, so this is the current information plus the segment's.
The predicted posterior is inv(J_c^T J_c / v + P).

Ranking (D-optimal on the unidentified subset U): candidates are ordered by the information
they add about U, 1/2 log(det Sigma_U now / det Sigma_U after) in nats, taken on the marginal
of U (so nuisance parameters the segment also excites are paid for). U holds the elements
whose posterior sigma from the current data is not below NOT_IDENTIFIED of their prior sigma,
and those that act through stick and slip (as `gap.uncertainty` flags them). The prediction
assumes white noise; `identify`'s sigma also counts the residual's autocorrelation, so the
sigma measured after recording is somewhat larger. A contact that does not slip in a candidate's
record (`bound_only`: raising its friction changes nothing there) can only be bounded from below
by it, whatever its predicted sigma; the proposal lists those elements and is credited with no
information on them beyond the current data's (the Fisher information of a central difference
across a slip's onset is a secant, not a measurement).

Safety. In a task that grasps (Eq. 5.1's grasp-loss term), a candidate whose appended record
moves the held object more than LOST_DISTANCE from the grip site while the fingers are closed
loses the grasp, and a record whose grasp is lost is one the identification cannot fit (a twist
designed on a free door pulls the knob out of the pads on a door with a closer spring). Each
candidate is simulated at RISK_SAMPLES draws of the spec's distribution (its mean the first, one
batched rollout) and refused (`refused`, with the share and the median time the grasp is lost)
when more than RISK_REFUSE of them lose it. Not at the mean alone: the parameters that decide a
grasp are the ones the data do not pin down (finger frictions, the door's and knob's masses that
trade against each other), and at their mean the verdict flips with the noise of one recording.

Blind spots. A catalogued effect the spec lacks, or a free parameter of the spec, is a blind
spot of these data when a plausible change of it (PLAUSIBLE catalogue spreads from where it
is) changes no compared signal group by more than BLIND of that group's noise floor (RMS
over the record). BLIND = sqrt(NOISE_OK^2 - 1): a change below it leaves diagnose's RMSE
within NOISE_OK of the floor, so its verdict would be `noise` however real the effect is.
For each blind spot the candidates are simulated with the same change; those that bring it
above BLIND expose it, the largest first. A candidate that loses the grasp (Safety, above) is
not proposed, here or for ties (`refused_segments`).

Rehearsal (opt-in, `gap.rehearse`). The ranking is local: much information can still lie in a
cost surface the identifier does not descend (two pads trading frictions). `design(rehearse=K)`
simulates the first proposals at truths drawn where the data are blind, re-identifies them with
the user's settings and puts first the candidates whose identification recovers its truths.

Ties. Two effects that fit the data alike are simulated at their refitted values under each
candidate; the candidate whose predictions differ most (RMS over the appended record, in
noise floors) tells them apart.
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np

from realgap.gap.compare import compared_groups
from realgap.gap.cost import LOST_DISTANCE, grasp_phase, lost_mask
from realgap.gap.drift import reference
from realgap.gap.noise import noise_floor_of
from realgap.gap.sensitivity import jacobian
from realgap.gap.uncertainty import CHI2_2SIGMA, LADDER, NOT_IDENTIFIED, PRIOR_SCALE, contacts
from realgap.sim.modes import comparison_mode
from realgap.sim.segments import append
from realgap.spec import ModelSpec, add_effect
from realgap.tasks import resolve

PLAUSIBLE = 3.0  # catalogue spreads: a plausible unseen change (the drift threshold's 3 spreads)
NOISE_OK = 1.1  # diagnose's: an RMSE within this factor of the noise floor reads as noise
BLIND = float(np.sqrt(NOISE_OK**2 - 1.0))  # RMS change / floor below which diagnose cannot see it
RISK_SAMPLES = 16  # draws of the spec's distribution (its mean the first) a grasp is judged on
RISK_REFUSE = 0.5  # refused when more than this share of them lose the grasp (the median draw does)
RISK_SEED = 0  # the draws are fixed: the same spec and data give the same verdict


# ---- candidates -----------------------------------------------------------------------------
def segments(task, command) -> list:
    """The task's candidate segments after `command` (objects with name, description, command)."""
    hook = getattr(task, "segments", None)
    return list(resolve(hook)(task, command)) if hook else []


def _with_command(mode, command):
    """The comparison mode replaying `command` instead of the recorded one."""
    v = copy.copy(mode)
    v.command = command
    return v


def extended(mode, segment):
    """The mode replaying the recorded command with `segment` appended."""
    return _with_command(mode, append(mode.command, segment.command))


def command_with(measurements, name: str):
    """The recorded command of `measurements` with candidate segment `name` appended: what to record next."""
    mode = comparison_mode(measurements)
    segs = {s.name: s for s in segments(mode.task, mode.command)}
    if name not in segs:
        raise ValueError(f"segment {name!r}: task {mode.task.name} has candidate segments "
                         f"{', '.join(segs) or '(none)'}")
    return append(mode.command, segs[name].command)


def _replayed(mode, where: str):
    if not hasattr(mode, "command"):
        raise ValueError(f"{where}: experiment design appends motions to a replayed command; task "
                         f"{mode.task.name} compares in {mode.name} mode")


def _noise(mode, group: str | None = None) -> tuple[float, int]:
    """Per-sample noise of one trial and the number of trials, of group (default: the fitted one)."""
    y = mode.observed.get(group or mode.fit)
    nf = noise_floor_of(y, mode.observed.t)
    if not (np.isfinite(nf.sigma) and nf.sigma > 0):
        raise ValueError(f"no noise floor for these measurements: {'; '.join(nf.notes)}")
    return float(nf.sigma), int(y.shape[0])


def grasp_lost_at(mode, spec: ModelSpec, x: np.ndarray, segs: list, nthread: int | None = None,
                  distance: float = LOST_DISTANCE) -> dict[str, float | None]:
    """Per candidate, the time [s] at which the grasp is lost when the recorded command with it
    appended is simulated at x (None: kept). Empty for tasks that do not grasp."""
    times = _lost_times(mode, spec, np.asarray(x, float)[None], segs, nthread, distance)
    return {k: (None if np.isnan(v[0]) else float(v[0])) for k, v in times.items()}


def grasp_risk(mode, spec: ModelSpec, segs: list, nthread: int | None = None, n: int = RISK_SAMPLES,
               seed: int = RISK_SEED) -> dict[str, dict]:
    """Per candidate, over the spec's mean and n - 1 draws of its distribution: the share of them
    that lose the grasp and the median time [s] at which those do (None when none does)."""
    if "grip_penalty" not in mode.task.cost_terms:
        return {}
    X = spec.mean()[None]
    if n > 1 and spec.free:
        X = np.vstack([X, spec.sample(np.random.default_rng(seed), n - 1)])
    out = {}
    for name, t in _lost_times(mode, spec, X, segs, nthread).items():
        lost = ~np.isnan(t)
        out[name] = {"share": float(lost.mean()), "samples": int(len(t)),
                     "lost_at_s": float(np.median(t[lost])) if lost.any() else None}
    return out


def _lost_times(mode, spec: ModelSpec, X: np.ndarray, segs: list, nthread: int | None = None,
                distance: float = LOST_DISTANCE) -> dict[str, np.ndarray]:
    """Per candidate, (S,) times [s] the grasp is lost at each row of X (nan: kept), one rollout each."""
    if "grip_penalty" not in mode.task.cost_terms:
        return {}
    out = {}
    for seg in segs:
        m = extended(mode, seg)
        sim = m.simulator(spec, nthread=nthread)
        try:
            offset = sim.simulate(X)["knob_offset"]
        finally:
            sim.close()
        lost = lost_mask(offset, grasp_phase(m.command.gripper_cmd), distance)
        out[seg.name] = np.where(lost.any(1), m.command.t[np.argmax(lost, axis=1)], np.nan)
    return out


# ---- information and prediction ---------------------------------------------------------------
def information(mode, spec: ModelSpec, x: np.ndarray, v: float, nthread: int | None = None) -> np.ndarray:
    """Fisher information (p, p) of the fitted group's trial mean (noise variance v) at x."""
    sim = mode.simulator(spec, nthread=nthread)
    try:
        J = jacobian(sim, x, 0.5 * spec.std(), mode.fit)
    finally:
        sim.close()
    return J.T @ J / v


def bound_only(mode, spec: ModelSpec, x: np.ndarray, v: float, nthread: int | None = None) -> list[str]:
    """The stick-slip elements this record can bound from one side only at x: scaling a contact's
    parameters together up to LADDER's largest factor moves the fitted signal by less than the
    2-sigma chi-square (noise variance v of the trial mean). A pad that never slips in the record
    shows only that its friction was high enough; the Fisher information of a central difference
    across the slip's onset would predict a sigma the data cannot deliver."""
    groups = contacts(spec)
    if not groups:
        return []
    stuck, _ = stuck_contacts(mode, spec, np.asarray(x, float)[None], v, nthread)
    names = spec.free_names
    return [names[k] for s, ks in zip(stuck[0], groups.values()) if s for k in ks]


def stuck_contacts(mode, spec: ModelSpec, X: np.ndarray, v: float, nthread: int | None = None
                   ) -> tuple[np.ndarray, np.ndarray]:
    """At each row of X (S, p): which contacts (`contacts(spec)`, in its order) the record bounds
    from one side only (`bound_only`'s test), (S, C), and whether the grasp is lost, (S,) (False for
    tasks that do not grasp). One batched rollout of S x (C + 1) rows."""
    groups = list(contacts(spec).values())
    S, C = len(X), len(groups)
    _, hi = spec.bounds()
    rows = np.repeat(X[:, None], C + 1, 1)
    for c, ks in enumerate(groups, start=1):
        rows[:, c, ks] = np.minimum(X[:, ks] * LADDER[-1], hi[ks])
    sim = mode.simulator(spec, nthread=nthread)
    try:
        sig = sim.simulate(rows.reshape(S * (C + 1), -1))
    finally:
        sim.close()
    y = sig[mode.fit].reshape(S, C + 1, *sig[mode.fit].shape[1:])
    chi = ((y[:, 1:] - y[:, :1]) ** 2).reshape(S, C, -1).sum(-1) / v
    lost = np.zeros(S, bool)
    if "knob_offset" in sig and "grip_penalty" in mode.task.cost_terms:
        off = sig["knob_offset"].reshape(S, C + 1, *sig["knob_offset"].shape[1:])[:, 0]
        lost = lost_mask(off, grasp_phase(mode.command.gripper_cmd), LOST_DISTANCE).any(1)
    return chi < CHI2_2SIGMA, lost


def slip_coverage(mode, spec: ModelSpec, X: np.ndarray, v: float, nthread: int | None = None) -> dict:
    """How widely a record excites the stick-slip contacts over plausible truths X (S, p): the share
    of (truth, contact) pairs in which the contact slips and the grasp holds. Where a contact never
    slips the record only bounds its friction, whatever the local information at one point says (the
    design's bound_only judges Phi*'s mean alone, and a pad stronger than Phi* says stays stuck)."""
    groups = contacts(spec)
    if not groups or not len(X):
        return {"share": None, "truths": int(len(X))}
    stuck, lost = stuck_contacts(mode, spec, X, v, nthread)
    ok = ~stuck & ~lost[:, None]
    def label(e):  # the contact by its effect and instance, e.g. finger_friction[left]
        return e.effect + e.name[len(f"{e.effect}.{e.param}"):]

    return {"share": float(ok.mean()), "truths": int(len(X)), "grasp_lost": float(lost.mean()),
            "per_contact": {label(spec.free[ks[0]]): float(ok[:, c].mean()) for c, ks in enumerate(groups.values())}}


def _logdet(S: np.ndarray) -> float:
    return float(np.linalg.slogdet(S)[1]) if S.size else 0.0


def rank(info_now: np.ndarray, info_after: dict[str, np.ndarray], prior_sd: np.ndarray, names: list[str],
         unidentified: list[int], prior_scale: float = PRIOR_SCALE, bound: dict[str, list[int]] | None = None
         ) -> list[dict]:
    """Candidates ordered by the information they add about the elements `unidentified` (nats, on
    their marginal); each with the predicted sigma of every element and its shrink factor.
    `bound`: per candidate, elements its record can bound from one side only (`bound_only`): the
    candidate is credited with no information on them beyond what the data have now."""
    P = np.diag(1.0 / (prior_scale * np.asarray(prior_sd, float)) ** 2)
    U = np.asarray(unidentified, int) if len(unidentified) else np.arange(len(names))
    S0 = np.linalg.inv(info_now + P)
    sd0 = np.sqrt(np.diag(S0))
    out = []
    for cand, info in info_after.items():
        B = (bound or {}).get(cand, [])
        if len(B):
            info = info.copy()
            info[B, :], info[:, B] = info_now[B, :], info_now[:, B]
        S1 = np.linalg.inv(info + P)
        sd1 = np.sqrt(np.diag(S1))
        gain = 0.5 * (_logdet(S0[np.ix_(U, U)]) - _logdet(S1[np.ix_(U, U)]))
        out.append({"segment": cand, "information_gain": gain,
                    "sigma_after": dict(zip(names, sd1.tolist())),
                    "shrink": {names[k]: float(sd0[k] / sd1[k]) for k in U}})
    out.sort(key=lambda r: -r["information_gain"])
    return out


def design(spec: ModelSpec, measurements, nthread: int | None = None, where: str = "<measurements>",
           rehearse: int = 0, prior: ModelSpec | None = None, cfg=None, draws: int | None = None,
           progress: bool = False) -> dict:
    """Which candidate segment, recorded after the measured command, best identifies what these
    measurements do not: the unidentified elements, the ranked candidates and each one's
    predicted sigma (at the spec's mean, e.g. Phi*). With `rehearse` K > 0 the first K proposals
    are rehearsed in turn (`gap.rehearse`: simulated, re-identified from `prior` with IdentifyConfig
    `cfg`, judged at `draws` truths) until one recovers every truth, and the ranking puts the
    higher rehearsal scores first."""
    mode = comparison_mode(measurements)
    _replayed(mode, where)
    if not spec.free:
        raise ValueError(f"{spec.source}: nothing to design for: no parameter of the spec is free")
    s, N = _noise(mode)
    v = s**2 / N
    x, sd0, names = spec.mean(), spec.std(), spec.free_names
    info_now = information(mode, spec, x, v, nthread)
    P = np.diag(1.0 / (PRIOR_SCALE * sd0) ** 2)
    sd_now = np.sqrt(np.diag(np.linalg.inv(info_now + P)))
    why = {}
    for k, e in enumerate(spec.free):
        reasons = ([] if e.smooth else ["acts through stick and slip"]) + (
            [f"sigma {sd_now[k]:.3g} is {sd_now[k] / sd0[k]:.2f}x the prior's"] if sd_now[k] >= NOT_IDENTIFIED * sd0[k]
            else [])
        if reasons:
            why[names[k]] = ", ".join(reasons)
    U = [k for k, n in enumerate(names) if n in why]
    segs = segments(mode.task, mode.command)
    out = {"task": mode.task.name, "noise_floor": s, "trials": N, "unit": mode.unit,
           "unidentified": [names[k] for k in U], "why": why,
           "sigma_now": dict(zip(names, sd_now.tolist())), "prior_sigma": dict(zip(names, sd0.tolist())),
           "proposals": [], "refused": [], "method": "expected Fisher information at the spec's mean; D-optimal "
                                                   "on the unidentified elements; white-noise prediction"}
    if not segs:
        out["message"] = f"task {mode.task.name} has no candidate segments (Task.segments)"
        return out
    risk = grasp_risk(mode, spec, segs, nthread)
    out["grasp_risk"] = risk
    refuse = {k for k, r in risk.items() if r["share"] > RISK_REFUSE}
    out["refused"] = [{"segment": seg.name, "description": seg.description, "grasp_lost_at_s": risk[seg.name]["lost_at_s"],
                       "grasp_lost_share": risk[seg.name]["share"],
                       "reason": f"simulated at {risk[seg.name]['samples']} draws of the spec's distribution the grasp "
                                 f"is lost in {risk[seg.name]['share']:.0%} of them (median at "
                                 f"{risk[seg.name]['lost_at_s']:.2f} s; held object > {LOST_DISTANCE:g} m from the grip site)"}
                      for seg in segs if seg.name in refuse]
    segs = [seg for seg in segs if seg.name not in refuse]
    if not segs:
        out["message"] = ("every candidate segment loses the grasp in more than "
                          f"{RISK_REFUSE:.0%} of the spec's draws")
        return out
    ext = {seg.name: extended(mode, seg) for seg in segs}
    after = {c: information(m, spec, x, v, nthread) for c, m in ext.items()}
    bounded = {c: bound_only(m, spec, x, v, nthread) for c, m in ext.items()}
    ranked = rank(info_now, after, sd0, names, U, bound={c: [names.index(n) for n in b] for c, b in bounded.items()})
    desc = {seg.name: (seg.description, float(seg.command.t[-1])) for seg in segs}
    for r in ranked:
        r["description"], r["duration_s"] = desc[r["segment"]]
        r["bound_only"] = bounded[r["segment"]]
    out["proposals"] = ranked
    if rehearse > 0:
        from realgap.gap import rehearse as rh
        from realgap.gap.identify import IdentifyConfig

        if prior is None:
            raise ValueError("rehearsal re-identifies from a prior: pass the spec Phi* was identified from")
        cfg = cfg or IdentifyConfig()
        if cfg.nthread is None:
            cfg = dataclasses.replace(cfg, nthread=nthread)
        local = np.linalg.inv(info_now + np.diag(1.0 / (rh.WIDEN * sd0) ** 2))  # smooth elements' truths (rehearse doc)
        out["rehearsal"] = rh.rehearse_proposals(ranked, ext, prior, spec, measurements, out["unidentified"],
                                                 {mode.fit: s}, N, cfg, rehearse, draws or rh.DRAWS,
                                                 progress=progress, cov=local)
        out["proposals"] = rh.reorder(ranked)
        out["method"] += "; rehearsed: " + out["rehearsal"]["method"]
    return out


# ---- blind spots --------------------------------------------------------------------------
def _floors(mode) -> dict[str, float]:
    out = {}
    for g in compared_groups(mode):
        nf = noise_floor_of(mode.observed.get(g), mode.observed.t)
        if np.isfinite(nf.sigma) and nf.sigma > 0:
            out[g] = float(nf.sigma)
    return out


def _probes(spec: ModelSpec) -> list[tuple[str, ModelSpec, list[int], np.ndarray]]:
    """Per catalogued effect with something to vary: (effect, spec with it, its free elements,
    rows: the spec's mean then each element moved by PLAUSIBLE catalogue spreads, inside its bounds)."""
    out = []
    for name, eff in spec.catalogue.items():
        if not any(p.spread > 0 for p in eff.params):
            continue
        aug = spec if name in spec.effects else add_effect(spec, name)
        idx = [k for k, e in enumerate(aug.free) if e.effect == name]
        if not idx:
            continue  # present with every value fixed: nothing uncertain to probe
        _, spread, _ = reference(aug, [aug.free[k] for k in idx])
        lo, hi = aug.bounds()
        base = aug.mean()
        X = np.repeat(base[None], 1 + len(idx), 0)
        for r, (k, d) in enumerate(zip(idx, PLAUSIBLE * spread), start=1):
            up = min(base[k] + d, hi[k])
            X[r, k] = up if up > base[k] else max(base[k] - d, lo[k])
        out.append((name, aug, idx, X))
    return out


def _changes(mode, aug: ModelSpec, X: np.ndarray, floors: dict[str, float], nthread) -> np.ndarray:
    """Per changed row of X (rows 1..), the largest RMS change of a compared group over its floor."""
    sim = mode.simulator(aug, nthread=nthread)
    try:
        sig = sim.simulate(X)
    finally:
        sim.close()
    ratios = [np.sqrt(((sig[g][1:] - sig[g][:1]) ** 2).mean(axis=(1, 2))) / f for g, f in floors.items() if g in sig]
    return np.max(ratios, axis=0)


def blind_spots(spec: ModelSpec, mode, nthread: int | None = None, segs: list | None = None) -> dict:
    """The catalogued effects the spec lacks and the spec's free elements that these measurements
    cannot see (module doc), each with the candidate segments (default: the task's) that would expose it."""
    floors = _floors(mode)
    if not floors:
        return {"effects": [], "parameters": [], "note": "no noise floor: blind spots not assessed"}
    if segs is None:
        segs = segments(mode.task, mode.command) if hasattr(mode, "command") else []
    effects, params = [], []
    for name, aug, idx, X in _probes(spec):
        ratio = _changes(mode, aug, X, floors, nthread)
        blind = ratio < BLIND
        own = name in spec.effects
        if not blind.any() or (not own and not blind.all()):
            continue
        rows = np.concatenate([[0], 1 + np.flatnonzero(blind)])
        expose = []
        for seg in segs:
            r = _changes(extended(mode, seg), aug, X[rows], floors, nthread)
            if r.max() >= BLIND:
                expose.append({"segment": seg.name, "description": seg.description, "change": float(r.max())})
        expose.sort(key=lambda e: -e["change"])
        names = [aug.free[idx[j]].name for j in np.flatnonzero(blind)]
        entry = {"change": float(ratio[blind].max()), "expose": expose}
        if own:
            params += [{"parameter": n, "change": float(c), "expose": expose} for n, c in zip(names, ratio[blind])]
        else:
            effects.append({"effect": name, **entry})
    return {"effects": effects, "parameters": params, "threshold": BLIND, "plausible_spreads": PLAUSIBLE,
            "groups": list(floors)}


def blind_text(b: dict) -> str:
    """Blind spots in one sentence (empty when there are none)."""
    items = [(e["effect"], e["expose"]) for e in b.get("effects", [])] + \
            [(p["parameter"], p["expose"]) for p in b.get("parameters", [])]
    if not items:
        return ""
    words = [n + (f" (record `{ex[0]['segment']}` to expose it)" if ex else " (no candidate motion exposes it)")
             for n, ex in items]
    return (f"blind spots: these measurements cannot see {', '.join(words)}: a change of {PLAUSIBLE:g} catalogue "
            f"spreads stays below {BLIND:.2f}x the noise floor of every measured group ({', '.join(b['groups'])})")


# ---- ties ------------------------------------------------------------------------------------
def separation(spec: ModelSpec, mode, a: dict, b: dict, nthread: int | None = None, segs: list | None = None
               ) -> list[dict]:
    """How far apart the refitted models of ranking entries a and b predict the fitted group, now and
    under each candidate segment (RMS over the record, in noise floors), best separating first."""
    floor, _ = _noise(mode)
    models = []
    for e in (a, b):
        aug = add_effect(spec, e["effect"])
        x = np.array([e.get("refit", e["fitted"]).get(el.name, el.mean) for el in aug.free])
        models.append((aug, x))

    def apart(m):
        s = []
        for aug, x in models:
            sim = m.simulator(aug, nthread=nthread)
            try:
                s.append(sim.simulate(x[None])[m.fit][0])
            finally:
                sim.close()
        return float(np.sqrt(((s[0] - s[1]) ** 2).mean()) / floor)

    now = apart(mode)
    out = [{"segment": seg.name, "description": seg.description, "separation": apart(extended(mode, seg)),
            "separation_now": now} for seg in (segments(mode.task, mode.command) if segs is None else segs)]
    return sorted(out, key=lambda r: -r["separation"])


def annotate_diagnosis(d: dict, spec: ModelSpec, mode, nthread: int | None = None) -> None:
    """Add to a diagnosis its blind spots (with the motions that expose them) and, for tied
    candidates, the candidate motion that best tells them apart."""
    from realgap.gap.compare import group_view  # the mode with another fitted group (a diagnosis answered from it)

    if not hasattr(mode, "command"):
        return
    group = d.get("group", mode.fit)
    view = mode if group == mode.fit else group_view(mode, group)
    segs = segments(mode.task, mode.command)  # IK of every candidate: built once for the whole diagnosis
    risk: dict[str, dict] = {}

    def safe(name: str) -> bool:
        """A motion is proposed only if it keeps the grasp (as `design` judges it), checked when first proposed."""
        if name not in risk:
            one = [s for s in segs if s.name == name]
            risk[name] = grasp_risk(mode, spec, one, nthread).get(name, {"share": 0.0})  # {}: no grasp to lose
        return risk[name]["share"] <= RISK_REFUSE

    d["blind_spots"] = blind_spots(spec, mode, nthread, segs)
    for entry in d["blind_spots"]["effects"] + d["blind_spots"]["parameters"]:
        entry["expose"] = [e for e in entry["expose"] if safe(e["segment"])]
    d["blind_spots"]["refused_segments"] = sorted(k for k, r in risk.items() if r["share"] > RISK_REFUSE)
    text = blind_text(d["blind_spots"])
    if text:
        d["explanation"] += "; " + text
    by = {e["effect"]: e for e in d["ranking"]}
    done: dict[frozenset, list] = {}
    for e in d["ranking"]:
        for k, t in enumerate(e.get("ties", [])):
            key = frozenset({e["effect"], t})
            if key not in done:
                done[key] = [r for r in separation(spec, view, e, by[t], nthread, segs) if safe(r["segment"])] \
                    if t in by else []
            best = done[key][0] if done[key] else None
            if best is not None and best["separation"] > best["separation_now"]:
                e.setdefault("tell_apart_motion", {})[t] = best
                e["tell_apart"][k] = (f"record `{best['segment']}` ({best['description']}): the two refitted models "
                                      f"then differ by {best['separation']:.2f}x the noise floor, "
                                      f"{best['separation_now']:.2f}x now; " + e["tell_apart"][k])
