"""Which physical effect is missing? Rank catalogued effects by how much error they would remove.

1. Sensitivity: one batched finite-difference Jacobian of the simulated torques over the spec's
   own free elements and the parameters of every catalogued effect not yet in the spec.
2. Linear screen: for each candidate, the least-squares fit of the residual by the spec's own
   parameters plus the candidate's (so a mis-set mass is not blamed on a missing spring); the
   spec's parameters alone give the `current_parameters` entry.
3. Nonlinear check: the leading candidates are refitted (regularised Gauss-Newton) with the spec.
4. Verdict: `noise` (the model already fits to the noise floor), `explained` (the leading effect
   brings the error near the floor) or `unexplained` (structure remains; described in words).
"""

from __future__ import annotations

import numpy as np

from realgap.gap.leastsq import map_fit
from realgap.gap.sensitivity import jacobian, noise_floor
from realgap.spec import ModelSpec, add_effect
from realgap.sim.modes import comparison_mode

NOISE_OK = 1.1  # RMSE within this factor of the noise floor: nothing left to add
EXPLAINED_OK = 1.3  # after adding the leading effect, RMSE within this factor: explained
TIE = 0.9  # candidates whose fitted signals are this collinear and reduce nearly as much tie


def candidates(spec: ModelSpec) -> list[str]:
    """Catalogued effects for the spec's task that it lacks and that have a parameter to fit."""
    return [n for n, e in spec.catalogue.items() if n not in spec.effects and any(p.spread > 0 for p in e.params)]


def _augmented(spec: ModelSpec, names: list[str]) -> ModelSpec:
    for n in names:
        spec = add_effect(spec, n)
    return spec


def _lsq_reduction(r: np.ndarray, A: np.ndarray) -> tuple[float, np.ndarray]:
    """Squared-error removed by the least-squares fit of r with the columns of A, and the fit."""
    if A.shape[1] == 0:
        return 0.0, np.zeros_like(r)
    scale = np.linalg.norm(A, axis=0)
    keep = scale > 0
    coef, *_ = np.linalg.lstsq(A[:, keep] / scale[keep], r, rcond=None)
    fit = (A[:, keep] / scale[keep]) @ coef
    return float(r @ r - (r - fit) @ (r - fit)), fit


def diagnose(spec: ModelSpec, measurements, top: int = 3, nthread: int | None = None) -> dict:
    mode = comparison_mode(measurements)
    tau = mode.observed.y  # the fitted group (named tau here: joint torques for most tasks)
    N, T, C = tau.shape
    if N < 2:
        raise ValueError(f"diagnose needs at least 2 trials: the noise floor is the spread between repeated "
                         f"trials, and the measurements have {N}")
    floor = noise_floor(tau)
    names = candidates(spec)
    sim0 = mode.mean_signal(spec, nthread=nthread)
    mse = float(((tau - sim0[None]) ** 2).mean())  # per-trial squared error of the model as given
    rmse = float(np.sqrt(mse))
    # Re-identify the spec's own parameters first: candidates are screened against what is left.
    cur = {"effect": "current_parameters", **_refit(spec, "current_parameters", mode, tau, floor, mse, nthread)}
    x_cur = cur.pop("x")
    refitted = spec.with_distribution(x_cur, np.diag(spec.std() ** 2)) if spec.free else spec
    aug = _augmented(refitted, names)
    rep = mode.simulator(aug, nthread=nthread)
    try:
        x0 = aug.mean()
        r = (tau.mean(axis=0) - rep.simulate(x0[None])[mode.fit][0]).reshape(-1)
        J = jacobian(rep, x0, 0.5 * aug.std(), mode.fit)
    finally:
        rep.close()
    elem_effect = [e.effect for e in aug.free]
    own = [i for i, e in enumerate(elem_effect) if e in spec.effects]
    _, base_fit = _lsq_reduction(r, J[:, own])
    gone = mse - cur["rmse_after"] ** 2  # removed by re-identification alone
    ranking, fits = [cur], {}
    # a linear fit also fits noise: no prediction goes below the noise floor
    ceiling = max(0.0, 1.0 - floor**2 / mse)
    for n in names:
        red, fit = _lsq_reduction(r, J[:, own + [i for i, e in enumerate(elem_effect) if e == n]])
        fits[n] = fit - base_fit
        ranking.append({"effect": n, "predicted_reduction": min(ceiling, (gone + red / (T * C)) / mse),
                        "fitted": {}, "uncertainty": {}, "method": "linear"})
    ranking.sort(key=lambda e: -e["predicted_reduction"])
    for entry in [e for e in ranking if e["effect"] != "current_parameters"][:top]:
        fit = _refit(add_effect(refitted, entry["effect"]), entry["effect"], mode, tau, floor, mse, nthread)
        fit.pop("x")
        entry.update(fit)
    # effects known to be confusable with the leader are refitted too, so a tie can be seen
    lead = max((e for e in ranking if e["method"] == "refit" and e is not cur), key=lambda e: e["predicted_reduction"],
               default=None)
    if lead is not None:
        for e in ranking:
            if e["method"] == "linear" and frozenset({lead["effect"], e["effect"]}) in HINTS:
                fit = _refit(add_effect(refitted, e["effect"]), e["effect"], mode, tau, floor, mse, nthread)
                fit.pop("x")
                e.update(fit)
    for e in ranking:
        e.setdefault("rmse_after", float(np.sqrt(mse * max(0.0, 1.0 - e["predicted_reduction"]))))
    ranking.sort(key=lambda e: (-round(e["predicted_reduction"], 4), e["method"] != "refit"))
    # an effect ranks above re-identification only if it removes clearly more error
    best = ranking[0]
    if best is not cur and best["rmse_after"] > cur["rmse_after"] - 0.05 * floor:
        ranking.remove(cur)
        ranking.insert(0, cur)
    _mark_ties(ranking, fits, floor)
    verdict, words = _verdict(rmse, floor, ranking, r.reshape(T, C), mode)
    return {"ranking": ranking, "verdict": verdict, "rmse": rmse, "noise_floor": floor, "explanation": words,
            "mode": mode.name, "unit": mode.unit}


def _refit(s: ModelSpec, effect: str, mode, tau, floor, mse, nthread) -> dict:
    """Regularised Gauss-Newton of spec `s` on the mean trial: error after, fitted values, sigmas."""
    if not s.free:
        return {"x": np.zeros(0), "predicted_reduction": 0.0, "method": "refit", "rmse_after": float(np.sqrt(mse)),
                "fitted": {}, "uncertainty": {}}
    rr = mode.simulator(s, nthread=nthread)
    try:
        x, cov, _ = map_fit(rr, tau.mean(axis=0), floor, iters=5, group=mode.fit)
        after = float(((tau - rr.simulate(x[None])[mode.fit][0][None]) ** 2).mean())
    finally:
        rr.close()
    sd = np.sqrt(np.clip(np.diag(cov), 0, None))
    mine = [k for k, e in enumerate(s.free) if effect == "current_parameters" or e.effect == effect]
    return {"x": x, "predicted_reduction": max(0.0, 1.0 - after / mse), "method": "refit", "rmse_after": float(np.sqrt(after)),
            "fitted": {s.free[k].name: float(x[k]) for k in mine},
            "uncertainty": {s.free[k].name: float(sd[k]) for k in mine}}


# What motion separates effects that these data cannot tell apart.
HINTS = {
    frozenset({"payload", "link_mass"}): "rotate the wrist (joints 5-7) through large angles: a hand payload "
                                         "loads them, a heavier upper link does not",
    frozenset({"joint_friction", "joint_stribeck"}): "sweep slow, steady joint velocities: Stribeck friction "
                                                     "rises over its velocity scale, Coulomb friction jumps",
    frozenset({"sensor_bias", "payload"}): "hold still in two postures: a bias is posture-independent, gravity is not",
    frozenset({"sensor_gain", "payload"}): "move without load changes: a gain scales every torque, a payload adds gravity",
}


def _mark_ties(ranking: list[dict], fits: dict[str, np.ndarray], floor: float) -> None:
    """Candidates whose fits leave the same error and whose fitted signals are collinear tie."""
    for a in ranking:
        a["ties"] = []
        for b in ranking:
            # only nonlinear refits are compared: linear estimates are a screen, not a verdict
            if b is a or a["effect"] not in fits or b["effect"] not in fits or "refit" not in (a["method"], b["method"]) \
                    or a["method"] != b["method"]:
                continue
            fa, fb = fits[a["effect"]], fits[b["effect"]]
            na, nb = np.linalg.norm(fa), np.linalg.norm(fb)
            same_error = abs(a["rmse_after"] - b["rmse_after"]) <= 0.05 * floor
            # both reproduce the data to the noise: nothing here can tell them apart
            both_fit = max(a["rmse_after"], b["rmse_after"]) <= EXPLAINED_OK * floor
            collinear = na > 0 and nb > 0 and abs(fa @ fb) / (na * nb) >= TIE
            if same_error and (both_fit or collinear):
                a["ties"].append(b["effect"])
        if a["ties"]:
            a["tell_apart"] = [HINTS.get(frozenset({a["effect"], t}),
                                         "excite the joints where the two effects' torque signatures differ")
                               for t in a["ties"]]


def _verdict(rmse, floor, ranking, resid, mode) -> tuple[str, str]:
    u = mode.unit
    if rmse <= NOISE_OK * floor:
        return "noise", (f"RMSE {rmse:.4f} {u} is within {NOISE_OK}x the noise floor {floor:.4f} {u}: "
                         "nothing left for an effect to explain")
    best = ranking[0]
    after = best["rmse_after"]
    if best["effect"] != "current_parameters" and after <= EXPLAINED_OK * floor:
        tie = f" (indistinguishable here from {', '.join(best['ties'])})" if best.get("ties") else ""
        return "explained", (f"adding {best['effect']}{tie} brings RMSE from {rmse:.4f} to {after:.4f} {u} "
                             f"(noise floor {floor:.4f})")
    if best["effect"] == "current_parameters" and after <= EXPLAINED_OK * floor:
        return "explained", "re-identifying the current parameters explains the error; no effect is missing"
    return "unexplained", _describe(resid, mode) + f"; best candidate {best['effect']} leaves RMSE {after:.4f} {u}"


def _describe(resid: np.ndarray, mode) -> str:
    """What the leftover residual looks like, in words."""
    obs = mode.observed
    j = int(np.argmax((resid**2).mean(axis=0)))
    if obs.q is None or obs.q.shape[-1] != resid.shape[1]:
        return f"residual largest on {mode.channels[j]}"
    q, dq = obs.q.mean(axis=0), obs.dq.mean(axis=0)
    r = resid[:, j] - resid[:, j].mean()

    def corr(a, b):
        a, b = a - a.mean(), b - b.mean()
        d = np.linalg.norm(a) * np.linalg.norm(b)
        return float(a @ b / d) if d > 0 else 0.0

    tests = {
        "tied to the sign of velocity": corr(r, np.sign(dq[:, j])),
        "proportional to velocity": corr(r, dq[:, j]),
        # any phase: the combined correlation with sin and cos of a harmonic of the joint angle
        "periodic in position": max(np.hypot(corr(r, np.sin(k * q[:, j])), corr(r, np.cos(k * q[:, j])))
                                    for k in (2, 4, 8, 16, 32)),
    }
    name, c = max(tests.items(), key=lambda kv: abs(kv[1]))
    return f"residual largest on {mode.channels[j]}, most {name} (correlation {c:+.2f})"
