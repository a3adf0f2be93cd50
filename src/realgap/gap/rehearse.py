"""Rehearsal: would identification find what the design's Fisher information promises?

The design (`gap.design`) ranks candidate segments by local, white-noise information at Phi*'s
mean. That says how much a record *could* pin down, not whether the identifier will reach it: a
record whose cost surface has several valleys (two pads whose frictions trade places, a slip that
starts at a kink) can carry much information and still send the search to the wrong valley. So a
candidate is rehearsed in simulation before it is recorded: for each of a few *rehearsal truths*
the recorded command plus the segment is simulated with white noise at the measured per-sample
noise and trial count, identified from the prior the user would re-identify from with the same
settings, and judged against the truth it was simulated at. Nothing of the real system is used
beyond the measurements the design already reads; the truths are model draws.

Truths. The elements the data already identify stay at Phi*'s mean. The unidentified ones are
drawn with the prior's sigma widened WIDEN times (as droid's DR widens them: the data say nothing
about them, and the prior may be far from the truth): an element that acts through stick and slip
from the widened prior itself (no local statement holds for it), the smooth ones from the local
posterior about Phi*'s mean, inv(J^T J / v + widened prior), when the design passes it (so that two
masses the data see only in combination are drawn along their ridge, not across it). Draws are
truncated to the bounds (redrawn), with a fixed seed, and a draw under which the recorded command would have
lost the grasp is dropped (the measurements show that it held; one batched rollout of POOL
draws). The truths are not conditioned on the recorded torques beyond that: on the default door
the demonstration's fit leaves a thin, curved set of finger frictions (Phi*'s 0.22 / 0.49 fits
as well as the hidden 0.47, 1.78 / 1.38, 1.84, equal frictions on both pads do not, and refitting
the smooth elements does not rescue a random draw), so no screen by Eq. 5.1 keeps any draw of 64.
The rehearsal asks whether identification on a record converges for truths the prior allows, not
for those this recording allows; Eq. 5.1 on the recorded data at each truth is reported
(`cost_at_truths`, against `cost_at_mean`). A draw from Phi* itself would not do: where the data
are blind Phi*'s spread is wherever CMA-ES's search ended.

Recovered. A rehearsal recovers its truth when (a) the search converged: Eq. 5.1 at the estimate
is within CONVERGED of its value at the truth on the same simulated data, (b) every unidentified
element's truth lies within identify's own 2-sigma statement (mu +- 2 sigma, or its stick-slip
range where it has one) and (c) each one's sigma is at most 1/SHRINK of the prior's (a record
that teaches nothing recovers nothing, however honest its wide sigma).

Score. An element may be beyond any candidate (the door's and knob's masses trade along a ridge
only the inertia about the hinge resolves), so candidates are ordered by a finer score than
"recovered": per truth, the share of the unidentified elements that meet (b) and (c), zero where
the search did not converge (a); averaged over the truths.

Coverage. A few truths score coarsely, and candidates tie. A stick-slip element is identified only
where its contact slips in the record (a pad that holds throughout is bounded from below, however
much local information Phi*'s mean promises), so every proposal's record is also simulated over the
whole screened pool, each contact's parameters scaled up as `design.bound_only` does: its
`slip_coverage` is the share of (truth, contact) pairs in which the contact slips and the grasp
holds. One batched rollout per candidate, no identification; candidates that tie on the score are
ordered by it.
"""

from __future__ import annotations

import numpy as np
from tqdm.auto import tqdm

from realgap.gap.identify import DroidObjective, IdentifyConfig, identify
from realgap.gap.reality import Noise, Reality
from realgap.spec import ModelSpec

DRAWS = 2  # rehearsal truths per candidate (the time is one identification each)
CONVERGED = 1.05  # Eq. 5.1 at the estimate within 5 % of its value at the truth: the search found the valley
SHRINK = 3.0  # sigma at most a third of the prior's: issue 12's "falls by >= 3x"
SEED = 0  # truths and noise are fixed: the same inputs give the same verdict
WIDEN = 3.0  # the prior's sigma widened for the unidentified truths: droid.policy.unidentified_widen's 3
POOL = 64  # draws screened for a grasp the recorded command keeps (one batched rollout)
MAX_REDRAW = 100  # redraws of a truth outside the bounds before it is clipped


def truths(prior: ModelSpec, phi: ModelSpec, measurements, unidentified: list[str], cfg: IdentifyConfig,
           n: int = DRAWS, seed: int = SEED, cov: np.ndarray | None = None) -> tuple[np.ndarray, dict]:
    """(<= n, p) rehearsal truths in phi's element order (module doc) and how they were drawn; `cov`
    (p, p): the local posterior the smooth unidentified elements are drawn from (default: the prior)."""
    missing = [e for e in phi.free_names if e not in prior.free_names]
    if missing:
        raise ValueError(f"{prior.source}: the prior does not hold {', '.join(missing)} of {phi.source}: rehearsal "
                         "re-identifies from the spec the design's Phi* was identified from")
    rng = np.random.default_rng(seed)
    lo, hi = phi.bounds()
    X = np.repeat(phi.mean()[None], POOL + 1, 0)
    U = [phi.free_names.index(n) for n in unidentified]
    local = [j for j in U if phi.free[j].smooth] if cov is not None else []
    wide = [j for j in U if j not in local]
    k = [prior.free_names.index(phi.free_names[j]) for j in wide]

    def draw(rows: np.ndarray) -> None:
        if local:
            X[rows[:, None], local] = phi.mean()[local] + rng.multivariate_normal(
                np.zeros(len(local)), cov[np.ix_(local, local)], len(rows), method="eigh")
        X[rows[:, None], wide] = prior.mean()[k] + WIDEN * prior.std()[k] * rng.standard_normal((len(rows), len(wide)))

    # truncated, not clipped: a clip would pile draws on a bound (a pad of zero friction)
    rows = np.arange(1, POOL + 1)
    for _ in range(MAX_REDRAW):
        draw(rows)
        rows = rows[((X[rows] < lo) | (X[rows] > hi)).any(axis=1)]
        if not len(rows):
            break
    X = np.clip(X, lo, hi)
    obj = DroidObjective(phi, measurements, cfg)
    try:
        J, lost = obj(X)
    finally:
        obj.close()
    keep = np.flatnonzero(~lost[1:])[:n]
    return X[1:][keep], {"pool": POOL, "grasp_kept": int((~lost[1:]).sum()), "widen": WIDEN,
                         "local": [phi.free_names[j] for j in local],
                         "cost_at_mean": float(J[0]), "cost_at_truths": J[1:][keep].tolist()}


def judge(prior: ModelSpec, res, truth: dict[str, float], unidentified: list[str], cost_est: float,
          cost_truth: float) -> dict:
    """One rehearsal's verdict (module doc, Recovered) from identify's result `res` on data simulated at `truth`."""
    sd0 = dict(zip(prior.free_names, prior.std()))
    ranges = res.uncertainty.get("stick_slip_ranges", {})
    elements = {}
    for name in unidentified:
        k = res.names.index(name)
        mu, sd, h = float(res.mu[k]), float(res.uncertainty["sigma"][name]), truth[name]
        rng = ranges.get(name)
        inside = (rng["lower"] <= h <= rng["upper"]) if rng is not None else abs(mu - h) <= 2 * sd
        elements[name] = {"truth": h, "mu": mu, "sigma": sd, "inside": bool(inside),
                          "shrink": float(sd0[name] / sd) if sd > 0 else float("inf")}
    converged = bool(cost_est <= CONVERGED * cost_truth)
    outside = [n for n, e in elements.items() if not e["inside"]]
    wide = [n for n, e in elements.items() if e["shrink"] < SHRINK]
    why = ([] if converged else [f"the search stopped at {cost_est / cost_truth:.2f}x the cost at the truth"]) + \
          ([f"truth outside 2 sigma: {', '.join(outside)}"] if outside else []) + \
          ([f"sigma not below 1/{SHRINK:g} of the prior's: {', '.join(wide)}"] if wide else [])
    good = [n not in outside and n not in wide for n in elements]
    return {"recovered": converged and all(good), "converged": converged,
            "score": float(np.mean(good)) if converged and good else 0.0,
            "cost_at_estimate": float(cost_est), "cost_at_truth": float(cost_truth),
            "elements": elements, "why": "; ".join(why)}


def rehearse(prior: ModelSpec, phi: ModelSpec, command, X: np.ndarray, unidentified: list[str], noise: dict,
             trials: int, cfg: IdentifyConfig, seed: int = SEED, bar=None) -> dict:
    """Simulate `command` (the recorded one + a candidate) at each truth row of X with white noise
    (`noise`: group -> per-sample sigma) over `trials` trials, identify from `prior` with `cfg` and
    judge each (module doc). Returns {"recovered", "draws", "share", "rehearsals": [...]}."""
    out = []
    for r, x in enumerate(X):
        hidden = phi.with_fixed(x)
        m = Reality(hidden, Noise(**noise), seed=seed + r).measure(command, n_trials=trials, nthread=cfg.nthread)
        res = identify(prior, m, cfg, progress=False)
        truth = dict(zip(phi.free_names, x.tolist()))
        obj = DroidObjective(prior, m, cfg)
        try:
            J = obj(np.array([[truth[n] for n in prior.free_names], res.mu]))[0]
        finally:
            obj.close()
        out.append(judge(prior, res, truth, unidentified, J[1], J[0]))
        if bar is not None:
            bar.update(1)
    k = sum(o["recovered"] for o in out)
    return {"recovered": k, "draws": len(out), "share": k / len(out),
            "score": float(np.mean([o["score"] for o in out])), "rehearsals": out}


def reorder(proposals: list[dict]) -> list[dict]:
    """The design's ranking with rehearsals applied: rehearsed candidates with a positive score first
    (the higher first; on a tie the wider slip coverage, then the design's order), then those not
    rehearsed (design's order), then those rehearsed that recovered nothing."""
    def key(ip):
        i, p = ip
        r = p.get("rehearsal")
        group = 1 if r is None else (0 if r["score"] > 0 else 2)
        if group:
            return group, 0.0, 0.0, i
        return group, -r["score"], -(p.get("slip_coverage", {}).get("share") or 0.0), i
    return [p for _, p in sorted(enumerate(proposals), key=key)]


def rehearse_proposals(proposals: list[dict], modes: dict, prior: ModelSpec, phi: ModelSpec, measurements,
                       unidentified: list[str], noise: dict, trials: int, cfg: IdentifyConfig, candidates: int,
                       draws: int = DRAWS, seed: int = SEED, progress: bool = True,
                       cov: np.ndarray | None = None) -> dict:
    """Rehearse the design's proposals in its order, at most `candidates` of them, stopping at the first
    that recovers every truth; `modes`: per proposal, the comparison mode replaying the recorded
    command with it appended. Sets each rehearsed proposal's `rehearsal`, every proposal's
    `slip_coverage` over the whole pool of truths (Coverage, module doc), and returns the summary."""
    from realgap.gap.design import slip_coverage

    pool, drawn = truths(prior, phi, measurements, unidentified, cfg, POOL, seed, cov)
    X = pool[:draws]  # the pool's first draws: the same truths as truths(n=draws)
    if not len(X):
        return {"draws": 0, "candidates": 0, "truths": [], **drawn, "method": "not rehearsed",
                "message": f"no rehearsal: under every one of {POOL} draws of the unidentified elements the recorded "
                           "command would have lost the grasp"}
    (_, s), = noise.items()
    for p in proposals:
        p["slip_coverage"] = slip_coverage(modes[p["segment"]], phi, pool, s**2 / trials, cfg.nthread)
    todo = proposals[:candidates]
    bar = tqdm(total=len(todo) * len(X), desc="rehearse", unit="identification", disable=not progress, leave=False)
    try:
        for p in todo:
            p["rehearsal"] = rehearse(prior, phi, modes[p["segment"]].command, X, unidentified, noise, trials, cfg,
                                      seed, bar)
            if p["rehearsal"]["share"] == 1.0:
                break
    finally:
        bar.close()
    drawn["cost_at_truths"] = drawn["cost_at_truths"][:len(X)]
    return {"draws": len(X), "seed": seed, "candidates": candidates, "prior": prior.source, **drawn,
            "truths": [dict(zip(phi.free_names, x.tolist())) for x in X],
            "criteria": {"converged": CONVERGED, "shrink": SHRINK},
            "method": "simulate demonstration + candidate at each truth (identified elements at Phi*'s mean, "
                      f"unidentified ones drawn with the prior's sigma widened {WIDEN:g}x, kept where the recorded "
                      "command keeps the grasp), white noise at the measured floor, identify "
                      "from the prior with the given settings, judge against the truth; ties broken by the share "
                      "of the pool's truths under which each contact slips"}
