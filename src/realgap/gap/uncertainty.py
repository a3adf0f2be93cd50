"""Honest uncertainty of identified parameters: what the data pin down, and what they do not.

CMA-ES's final search distribution (Phi*) says where the search ended, not how well the data
determine each parameter: it shrinks along directions the cost barely sees as readily as along
well-measured ones. The uncertainty reported beside Phi* is instead the Laplace posterior at
the estimate, with the noise read off the fit's own residual:

* Jacobian J of the fitted signal (central differences, one batched rollout);
* per channel c, the residual's autocovariance (measurement noise of the trial mean plus
  whatever the model cannot fit): an autocorrelated residual holds about T / tau_c independent
  samples, not T (tau_c its integrated autocorrelation time, reported);
* the covariance of the (unweighted) least-squares estimate under that noise, with the spec's
  prior widened by PRIOR_SCALE (as in the least-squares fit: it holds only directions the data
  do not see).

An element is "not identified" when its posterior sigma is not well below its prior sigma
(ratio >= NOT_IDENTIFIED), when its model is stick-slip (no local sensitivity holds there), when
it sits at a bound, or when the fit has not converged for it (the Gauss-Newton step from the
estimate exceeds its sigma: an early stop leaves the estimate away from the optimum), or when
most of what pins it down comes from channels the model does not fit to the noise over most of
the record (`misfit`: a systematic misfit biases beyond any sigma). A misfit confined to some
stretches of the record (inverse dynamics on filtered motion misses an excitation's fast
start-up) is instead measured: the estimate's shift when they are left out enters sigma as a
systematic term (`with_systematic`).
Among the not identified ones, the principal directions of the posterior
(in prior-scaled coordinates) that the data do pin down are reported as identified combinations,
e.g. a door's and its knob's mass through the inertia about the hinge.
"""

from __future__ import annotations

import numpy as np

from realgap.gap.sensitivity import jacobian

PRIOR_SCALE = 10.0  # as leastsq.map_fit: the prior only holds directions the data do not see
NOT_IDENTIFIED = 0.5  # posterior / prior sigma at or above this: the data did not halve the prior's width
BOUND_TOL = 1e-3  # of the bound interval: "at a bound"
LAG_SHARE = 0.2  # Newey-West window: a fifth of the record (see `posterior`)
MISFIT = 1.2  # a channel's residual this many times the noise of the trial mean: the model misfits it
MISFIT_SHARE = 0.5  # an element that takes more than this share of its information from misfit channels
BLOCKS = 16  # contiguous time blocks of the block sandwich (see `posterior`); chosen on development seeds
# stick-slip elements: the factors each contact's parameters are scaled by together (see `stick_slip_ranges`)
LADDER = (0.6, 0.8, 0.9, 0.95, 0.98, 1.02, 1.05, 1.1, 1.25, 1.6)
CHI2_2SIGMA = 4.0  # a misfit rise of chi-square 4: the 2-sigma limit of one direction


def autocorr_time(r: np.ndarray) -> float:
    """Integrated autocorrelation time of a series r (T,): 1 for white noise; Sokal's automatic
    window (the smallest M with M >= 5 tau(M)) keeps the sum's noise small."""
    T = len(r)
    x = r - r.mean()
    v = float(x @ x)
    if T < 4 or v <= 0:
        return 1.0
    n = 1 << int(np.ceil(np.log2(2 * T)))
    f = np.fft.rfft(x, n)
    rho = np.fft.irfft(f * np.conj(f), n)[:T] / v
    tau = 1.0 + 2.0 * np.cumsum(rho[1:])
    M = np.arange(1, T)
    ok = M >= 5.0 * tau
    m = int(np.argmax(ok)) if ok.any() else T - 2
    return float(max(1.0, tau[m]))


def _long_run_form(a: np.ndarray, r: np.ndarray, lags: int) -> np.ndarray:
    """a^T Gamma a for the columns a (T, p), Gamma the residual r's autocovariance (T,) with a
    Bartlett lag window of `lags` (Newey-West), by FFT: Var(a^T r) for a stationary r."""
    T = len(r)
    n = 1 << int(np.ceil(np.log2(2 * T)))
    R = np.fft.rfft(r, n)
    gam = np.fft.irfft(R * np.conj(R), n)[:T] / T * np.clip(1.0 - np.arange(T) / (lags + 1), 0.0, None)
    K = np.fft.fft(np.concatenate([gam, np.zeros(n - 2 * T + 1), gam[:0:-1]])).real  # symmetric kernel
    A = np.fft.fft(a, n, axis=0)
    return ((A.conj().T * K) @ A).real / n


def _block_scores(Jc: np.ndarray, resid: np.ndarray, blocks: int) -> np.ndarray:
    """(B, p): per contiguous time block, J^T r over its samples and every channel."""
    T = len(resid)
    edges = np.linspace(0, T, min(blocks, T) + 1).astype(int)
    return np.stack([np.einsum("tcp,tc->p", Jc[a:b], resid[a:b]) for a, b in zip(edges[:-1], edges[1:])])


def posterior(J: np.ndarray, resid: np.ndarray, prior_sd: np.ndarray, prior_scale: float = PRIOR_SCALE
              ) -> tuple[np.ndarray, np.ndarray, dict]:
    """Posterior covariance (p, p) of the least-squares estimate from the Jacobian J (T*C, p) of the
    fitted signal and the residual (T, C) = observed - simulated at the estimate; the Gauss-Newton
    step from the estimate (p,); the per-channel noise (s_c) and autocorrelation time.

    The fits minimise the unweighted squared error (every channel alike), so the covariance is the
    sandwich H^-1 M H^-1 of that objective: H = J^T J / v + P, M = sum_c J_c^T Gamma_c J_c / v^2 + P,
    with Gamma_c channel c's residual autocovariance, v the residual's mean square and P the widened
    prior's precision; white residuals give M = H. Gamma_c is read twice: with Sokal's window
    (s_c^2 tau_c: noise correlated over a few samples) and with a Bartlett window of LAG_SHARE * T
    lags (a small misfit correlated over seconds under white noise, which the short window misses;
    its variance is larger). Each element's sigma is the larger of the two."""
    T, C = resid.shape
    Jc = J.reshape(T, C, -1)
    s2 = np.maximum((resid**2).mean(axis=0), 1e-300)
    tau = np.array([autocorr_time(resid[:, c]) for c in range(C)])
    v = float(s2.mean())
    P = np.diag(1.0 / (prior_scale * prior_sd) ** 2)
    Hi = np.linalg.inv(np.einsum("tcp,tcq->pq", Jc, Jc) / v + P)
    # two readings of the residual's correlation: a short window (Sokal's tau_c per channel, efficient
    # for noise correlated over a few samples) and a long one (a slow misfit under white noise); the
    # larger sigma of the two counts, with the long window's correlations
    short = Hi @ (np.einsum("tcp,tcq,c->pq", Jc, Jc, s2 * tau) / v**2 + P) @ Hi
    lags = max(1, int(LAG_SHARE * T))
    long = Hi @ (sum(_long_run_form(Jc[:, c], resid[:, c], lags) for c in range(C)) / v**2 + P) @ Hi
    # a third reading for a misfit that is neither stationary nor confined to one channel (inverse
    # dynamics on filtered motion misses the fast start-up of an excitation on every joint at once):
    # the scores of contiguous time blocks, all channels summed, so both are kept
    G = _block_scores(Jc, resid, BLOCKS)
    block = Hi @ (G.T @ G / v**2 + P) @ Hi
    sd_long = np.sqrt(np.clip(np.diag(long), 1e-300, None))
    sd_block = np.sqrt(np.clip(np.diag(block), 1e-300, None))
    sd = np.maximum.reduce([np.sqrt(np.clip(np.diag(short), 0.0, None)), sd_long, sd_block])
    ref, sd_ref = (block, sd_block) if np.median(sd_block / sd_long) > 1.0 else (long, sd_long)
    cov = ref / np.outer(sd_ref, sd_ref) * np.outer(sd, sd)
    step = Hi @ (J.T @ resid.reshape(-1)) / v  # where the unweighted fit would still go
    return cov, step, {"residual_rms": np.sqrt(s2).tolist(), "autocorr_time": tau.tolist(),
                       "effective_samples": (T / tau).tolist()}


def combinations(cov: np.ndarray, prior_sd: np.ndarray, idx: np.ndarray, names: list[str], x: np.ndarray,
                 units: list[str]) -> list[dict]:
    """Directions among the elements `idx` that the data pin down although no single one of them is:
    principal axes of their posterior in prior-scaled coordinates with sigma < NOT_IDENTIFIED.
    Each is written as a sum of the elements with the largest coefficient 1, in that element's unit."""
    if len(idx) < 2:  # a single loose element is its own (unidentified) marginal
        return []
    S = cov[np.ix_(idx, idx)] / np.outer(prior_sd[idx], prior_sd[idx])
    w, V = np.linalg.eigh(S)
    out = []
    for k in np.argsort(w):
        sz = float(np.sqrt(max(w[k], 0.0)))
        if sz >= NOT_IDENTIFIED:
            break
        a = V[:, k] / prior_sd[idx]  # physical coefficients of the combination u . z
        big = np.abs(a) >= 0.05 * np.abs(a).max()  # drop elements that barely enter
        lead = int(np.argmax(np.abs(a)))
        a = a / a[lead]
        a[~big] = 0.0
        sd = float(np.sqrt(a @ cov[np.ix_(idx, idx)] @ a))
        terms = [(names[idx[i]], float(a[i])) for i in np.flatnonzero(big)]
        if len(terms) < 2:
            continue
        text = " + ".join(f"{c:.3g}·{n}" if abs(c - 1) > 1e-9 else n for n, c in terms).replace("+ -", "- ")
        out.append({"terms": dict(terms), "value": float(a @ x[idx]), "sigma": sd, "unit": units[idx[lead]],
                    "text": f"{text} = {a @ x[idx]:.4g} ± {sd:.2g} {units[idx[lead]]}"})
    return out


def report(spec, x: np.ndarray, cov: np.ndarray, extra: dict | None = None, step: np.ndarray | None = None,
           step_sd: np.ndarray | None = None) -> dict:
    """Per element sigma and whether the data identify it, and the identified combinations. `step`:
    the Gauss-Newton step from x; an element it would still move by more than its sigma (`step_sd`,
    default sigma: the noise's part of it, without a systematic term) is flagged (sigma is the spread
    about the optimum, not the distance of an unconverged estimate from it)."""
    free = spec.free
    names, units = [e.name for e in free], [e.unit for e in free]
    sd0 = spec.std()
    sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    conv = sd if step_sd is None else step_sd
    lo, hi = spec.bounds()
    tol = np.minimum(BOUND_TOL * (hi - lo), BOUND_TOL * sd0)
    why = {}
    for k, e in enumerate(free):
        if not e.smooth:
            why[e.name] = "acts through stick and slip: no local sensitivity holds"
        elif x[k] <= lo[k] + tol[k] or x[k] >= hi[k] - tol[k]:
            why[e.name] = f"at its {'lower' if x[k] <= lo[k] + tol[k] else 'upper'} bound"
        elif sd[k] >= NOT_IDENTIFIED * sd0[k]:
            why[e.name] = f"posterior sigma {sd[k]:.3g} is {sd[k] / sd0[k]:.2f}x the prior's {sd0[k]:.3g}"
        elif step is not None and abs(step[k]) > conv[k]:
            why[e.name] = (f"not converged: the least-squares fit would still move it by {step[k]:+.3g}, "
                           f"more than its sigma {conv[k]:.3g}")
    loose = np.array([k for k, n in enumerate(names) if n in why and free[k].smooth
                      and not why[n].startswith("not converged")], int)
    return {"sigma": dict(zip(names, sd.tolist())), "prior_sigma": dict(zip(names, sd0.tolist())),
            "not_identified": why, "combinations": combinations(cov, sd0, loose, names, x, units),
            "method": "Laplace posterior at the estimate; noise and effective sample count from the residual",
            **(extra or {})}


def misfit(J: np.ndarray, resid: np.ndarray, observed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per channel, the residual's RMS over the noise of the trial mean (the trials' spread / sqrt N;
    1 when the model fits to the noise), and per element the share of its information that comes
    from channels above MISFIT. A misfit is systematic: it biases what it informs beyond any sigma."""
    N, T, C = observed.shape
    if N < 2:
        return np.ones(C), np.zeros(J.shape[1])
    spread = np.sqrt(((observed - observed.mean(axis=0)) ** 2).sum(axis=(0, 1)) / ((N - 1) * T))
    ratio = np.sqrt((resid**2).mean(axis=0)) / np.maximum(spread / np.sqrt(N), 1e-300)
    info = (J.reshape(T, C, -1) ** 2).sum(axis=0)  # (C, p)
    share = info[ratio > MISFIT].sum(axis=0) / np.maximum(info.sum(axis=0), 1e-300)
    return ratio, share


def misfit_blocks(resid: np.ndarray, observed: np.ndarray, blocks: int = BLOCKS) -> np.ndarray:
    """(T,) bool: samples in contiguous time blocks where the residual's mean square exceeds MISFIT^2
    times the noise of the trial mean (per channel, the trials' spread / sqrt N), i.e. where the
    model systematically misfits (e.g. inverse dynamics on filtered motion at an excitation's
    start-up). One trial: nothing can be told from noise, no block is marked."""
    N, T, C = observed.shape
    if N < 2:
        return np.zeros(T, bool)
    spread = np.sqrt(((observed - observed.mean(axis=0)) ** 2).sum(axis=(0, 1)) / ((N - 1) * T))
    z2 = (resid / np.maximum(spread / np.sqrt(N), 1e-300)) ** 2
    edges = np.linspace(0, T, min(blocks, T) + 1).astype(int)
    out = np.zeros(T, bool)
    for a, b in zip(edges[:-1], edges[1:]):
        out[a:b] = z2[a:b].mean() > MISFIT**2
    return out


def with_systematic(J: np.ndarray, resid: np.ndarray, observed: np.ndarray, cov: np.ndarray, prior_sd: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The covariance with the systematic term of misfit stretches (see `calibrated`), the
    estimate's shift when they are left out (p,), and the misfit samples (T,)."""
    T, C = resid.shape
    bad = misfit_blocks(resid, observed)
    shift = np.zeros(J.shape[1])
    if not bad.any() or bad.mean() > 0.5:
        return cov, shift, bad
    Jt = J.reshape(T, C, -1)
    cov_c, shift, _ = posterior(Jt[~bad].reshape(-1, J.shape[1]), resid[~bad], prior_sd)
    sd = np.sqrt(np.maximum(np.diag(cov), np.diag(cov_c)))
    sd_c = np.sqrt(np.clip(np.diag(cov_c), 1e-300, None))
    return cov_c / np.outer(sd_c, sd_c) * np.outer(sd, sd) + np.outer(shift, shift), shift, bad


def contacts(spec) -> dict[tuple, list[int]]:
    """The spec's stick-slip elements (indices among the free ones) per contact: one effect's
    non-smooth elements of one instance, e.g. a pad's sliding and torsional friction."""
    out: dict[tuple, list[int]] = {}
    for k, e in enumerate(spec.free):
        if not e.smooth:
            out.setdefault((e.effect, e.index), []).append(k)
    return out


def stick_slip_ranges(replayer, x: np.ndarray, resid: np.ndarray, s2: np.ndarray, tau: np.ndarray,
                      group: str = "tau", sim0: np.ndarray | None = None) -> dict:
    """What the data say about elements that act through stick and slip, where no local sigma holds.

    A contact that never slips is seen only as "its friction was high enough": raising its friction
    changes nothing, lowering it below the load makes it slip. So per contact (`contacts`) its
    parameters are scaled together by the factors of LADDER, the others held at the estimate (one
    batched rollout), and the misfit's rise read as a chi-square (each channel's residual mean
    square and autocorrelation time, as `posterior`'s short reading). Each side's 2-sigma limit is
    the first factor whose rise passes CHI2_2SIGMA (the data exclude it; between it and the factor
    before they were not asked, so the range errs wide: a slip's onset is a kink, no interpolation
    holds across it); a side that never passes is open: the data bound the element from one side
    only, and the element's bound is the other end. The closed side is a conditional limit (the
    others held), so it is narrower than a profile would be; the open side holds whatever the
    others do.
    Returns {element: {"lower", "upper", "open": "above"|"below"|"both"|None, "text"}}."""
    spec = replayer.spec
    free = spec.free
    groups = contacts(spec)
    if not groups:
        return {}
    lo, hi = spec.bounds()
    f = np.asarray(LADDER, float)
    rows = []
    for ks in groups.values():
        for a in f:
            xr = x.copy()
            xr[ks] = np.clip(x[ks] * a, lo[ks], hi[ks])
            rows.append(xr)
    sim = replayer.simulate(np.array(rows))[group]
    if sim0 is None:
        sim0 = replayer.simulate(x[None])[group][0]
    w = 1.0 / np.maximum(s2 * tau, 1e-300)  # per channel
    # chi-square change of the trial mean's misfit: |r - d|^2 - |r|^2 with d the signal's change
    d = sim - sim0[None]
    chi = (((resid[None] - d) ** 2 - resid[None] ** 2) * w).sum(axis=(1, 2)).reshape(len(groups), len(f))
    out = {}
    down, up = f < 1.0, f > 1.0
    for (ks, c) in zip(groups.values(), chi):
        def limit(side):
            fs, cs = f[side], c[side]
            order = np.argsort(np.abs(fs - 1.0))  # from the estimate outwards
            fs, cs = fs[order], cs[order]
            hit = np.flatnonzero(cs >= CHI2_2SIGMA)
            return float(fs[hit[0]]) if hit.size else None
        fl, fu = limit(down), limit(up)
        opened = {(True, True): "both", (True, False): "below", (False, True): "above"}.get((fl is None, fu is None))
        for k in ks:
            e = free[k]
            u = "" if e.unit in ("", "1") else f" {e.unit}"
            lower = float(x[k] * fl) if fl is not None else float(lo[k])
            upper = float(x[k] * fu) if fu is not None else float(hi[k])
            if opened == "above":
                text = (f"the data bound it from below only: >= {lower:.4g}{u} (raising it up to "
                        f"{LADDER[-1]:g}x changes nothing: the contact never slipped)")
            elif opened == "below":
                text = f"the data bound it from above only: <= {upper:.4g}{u}"
            elif opened == "both":
                text = f"the data do not see it between {LADDER[0]:g}x and {LADDER[-1]:g}x the estimate"
            else:
                text = f"2-sigma range {lower:.4g}..{upper:.4g}{u} (others held at the estimate)"
            out[e.name] = {"lower": lower, "upper": upper, "open": opened, "text": text}
    return out


def calibrated(replayer, observed: np.ndarray, x: np.ndarray, group: str = "tau") -> dict:
    """`report` for the estimate x of the replayer's spec against the observed trials (N, T, C).

    Where the model misfits some stretches of the record (`misfit_blocks`), the error there is
    systematic: it biases the estimate along a direction the residual no longer shows (the fit
    absorbed it), so no reading of the residual's noise covers it. The estimate's shift when
    those stretches are left out (the Gauss-Newton step from x on the rest) measures that bias;
    it enters the covariance as a rank-one systematic term, added to the posterior of the rest.
    When most of the record misfits there is nothing clean to compare with: elements informed
    mostly by misfit channels are then flagged "possibly biased"."""
    spec = replayer.spec
    sd0 = spec.std()
    J = jacobian(replayer, x, 0.5 * sd0, group)  # the step the least-squares fit uses
    sim = replayer.simulate(x[None])[group][0]
    resid = observed.mean(axis=0) - sim
    cov, step, extra = posterior(J, resid, sd0)
    ratio, share = misfit(J, resid, observed)
    noise_sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))  # convergence is judged against the noise alone
    cov, shift, bad = with_systematic(J, resid, observed, cov, sd0)
    extra["misfit_share_of_record"] = float(bad.mean())
    extra["systematic_shift"] = dict(zip(spec.free_names, shift.tolist()))
    ranges = stick_slip_ranges(replayer, x, resid, np.square(extra["residual_rms"]), np.asarray(extra["autocorr_time"]),
                               group, sim0=sim)
    out = report(spec, x, cov, {**extra, "gauss_newton_step": dict(zip(spec.free_names, step.tolist())),
                                "misfit_per_channel": ratio.tolist(), "stick_slip_ranges": ranges}, step, noise_sd)
    for name, r in ranges.items():
        out["not_identified"][name] += f"; {r['text']}"
    for k, e in enumerate(spec.free):
        if bad.mean() > 0.5 and share[k] > MISFIT_SHARE and e.name not in out["not_identified"]:
            bad_ch = ", ".join(f"{c + 1}" for c in np.flatnonzero(ratio > MISFIT))
            out["not_identified"][e.name] = (f"possibly biased: {share[k]:.0%} of what pins it down comes from "
                                             f"channel(s) {bad_ch} that the model does not fit to the noise "
                                             f"(residual up to {ratio.max():.2f}x the noise of the trial mean)")
    return out
