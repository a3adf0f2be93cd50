"""realgap's identify against MuJoCo's own system-identification toolbox, `mujoco.sysid`.

Both get the same problem:
  * data:     the 10 measured torque trials of the default demonstration (hidden reality);
              sysid fits their mean, which has the same least-squares optimum as all 10 trials
              (sum_n |r_n|^2 = N |mean - sim|^2 + const) at a tenth of the rollouts;
  * controls: Replayer.ctrl and Replayer.initial_state of Command.from_measurements, exactly
              what identify() replays;
  * params:   every free element of the spec (masses, hinge friction/damping/stiffness, 7 joint
              dampings, 4 finger-pad frictions), starting at Tab. 5.1 mu_init, within the
              catalogue's physical bounds; x_scale = sigma_init, the scale realgap itself uses;
  * scorer:   the fitted parameter vector replayed by realgap's Replayer and scored with
              rmse_to_trials averaged over the 10 trials, for both tools alike.

realgap runs twice with its defaults: the point estimate (`distribution=False`, i.e.
`realgap identify --point`: least squares and its sigma) and the full identification of the
distribution Phi* (the same least squares, then CMA-ES). Targets: point <= sysid's wall time at
equal RMSE, Phi* <= 2x it.

Run:  python benchmarks/sysid_peer.py [--nthread 2] [--weights matched|default] [--max-iters 200]
"""

from __future__ import annotations

import argparse
import io
import time
from importlib import resources

import mujoco
import numpy as np
from mujoco import sysid

from _common import environment, load_spec, make_data, write_json
from realgap.gap.cost import rmse_to_trials
from realgap.gap.identify import IdentifyConfig, identify
from realgap.sim.replay import Command, Replayer

TAU = [f"tau{i}" for i in range(1, 8)]


# How each realgap element is written into an MjSpec (the sysid way: edit the spec, recompile).
# Masses go on the single massive geom of each body: the compiler then derives the inertia from
# the geom, which scales it with the mass exactly as realgap's uniform-density rule does.
def _set(spec: mujoco.MjSpec, effect: str, param: str, label: str | None, v: float) -> None:
    if (effect, param) == ("door_mass", "mass"):
        spec.geom("door_panel").mass = v
    elif (effect, param) == ("knob_mass", "mass"):
        spec.geom("knob_bar").mass = v
    elif (effect, param) == ("hinge_friction", "frictionloss"):
        spec.joint("door_hinge").frictionloss = v
    elif (effect, param) == ("hinge_damping", "damping"):
        spec.joint("door_hinge").damping[0] = v  # damping is a polynomial; [0] is the linear term
    elif (effect, param) == ("hinge_spring", "stiffness"):
        spec.joint("door_hinge").stiffness[0] = v
    elif (effect, param) == ("hinge_spring", "rest_angle"):
        spec.joint("door_hinge").springref = v
    elif (effect, param) == ("joint_damping", "damping"):
        spec.joint(label).damping[0] = v
    elif effect == "finger_friction":
        spec.geom(f"pad_{label}").friction[{"sliding": 0, "torsional": 1}[param]] = v
    else:
        raise KeyError(f"sysid peer: no MjSpec mapping for {effect}.{param}; add one to _set")


def _label(name: str) -> str | None:
    return name[name.index("[") + 1:-1] if "[" in name else None


def sysid_problem(spec, rep: Replayer, tau_mean: np.ndarray, t: np.ndarray, weights: str):
    """ParameterDict and residual function of mujoco.sysid for realgap's spec and data."""
    xml = resources.files("realgap.sim").joinpath("scenes", "panda_door.xml")
    mjspec = mujoco.MjSpec.from_file(str(xml))
    for e in spec.elements():  # fixed elements (rest_angle) once, into the spec itself
        if not e.free:
            _set(mjspec, e.effect, e.param, _label(e.name), e.mean)
    params = sysid.ParameterDict()
    for e in spec.free:
        params.add(sysid.Parameter(
            e.name, nominal=e.mean, min_value=e.lower, max_value=e.upper,
            modifier=lambda s, p, e=e: _set(s, e.effect, e.param, _label(e.name), float(p.value[0]))))
    model0 = mjspec.compile()
    control = sysid.TimeSeries.from_control_names(t, rep.ctrl, model0)
    # sysid stamps the reading of rollout step k with the *state* time (k+1)*dt, and compares
    # measured sample i with the rollout step stamped t_i; realgap's measurement k is the sensor
    # reading of step k at t = k*dt. Shift the stamps by one step so reading k meets step k
    # (checked below: at the hidden truth both pipelines then predict identical torques).
    sens = sysid.TimeSeries.from_names(t + rep.dt, tau_mean, model0, names=TAU)
    seq = sysid.ModelSequences("door", mjspec, "demo", rep.initial_state.copy(), control, sens,
                               allow_missing_sensors=True)  # only the 7 torques were measured
    # sysid divides each channel's residual by ||measured_c||/sqrt(2) (normalize_residual). The
    # scorer is the plain RMSE over all channels, so by default we undo that normalisation with
    # sensor weights; --weights default keeps sysid's per-channel normalisation.
    w = np.linalg.norm(tau_mean, axis=0) / np.sqrt(2) if weights == "matched" else None
    residual_fn = sysid.build_residual_fn(models_sequences=[seq], n_threads=rep.nthread, sensor_weights=w,
                                          enabled_observations=[(n, sysid.SignalType.MjSensor) for n in TAU])
    return params, residual_fn, mjspec


def score(rep: Replayer, tau_real: np.ndarray, x: np.ndarray) -> float:
    """Mean over trials of the torque RMSE [N·m] of point model x: the one scorer for both tools."""
    return float(rmse_to_trials(rep.simulate(x[None])["tau"], tau_real).mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nthread", type=int, default=2)
    ap.add_argument("--weights", choices=["matched", "default"], default="matched")
    ap.add_argument("--max-iters", type=int, default=200, help="sysid optimizer iterations (its default)")
    ap.add_argument("--optimizer", default="mujoco", choices=["mujoco", "scipy", "scipy_parallel_fd"])
    args = ap.parse_args()

    spec, spec_src = load_spec()
    _, meas, reality = make_data(nthread=args.nthread)
    cmd = Command.from_measurements(meas)  # what identify() replays
    rep = Replayer(spec, cmd, nthread=args.nthread)
    tau_real = meas.array("tau")
    names, mu0, sd0 = spec.free_names, spec.mean(), spec.std()
    hidden = reality.hidden_values()
    x_true = np.array([hidden[n] for n in names])

    params, residual_fn, _ = sysid_problem(spec, rep, tau_real.mean(axis=0), cmd.t, args.weights)

    # Sanity: both pipelines must simulate the same thing. Compare sysid's prediction with
    # realgap's at mu_init and at the hidden truth (residuals are in N·m with matched weights).
    checks = {}
    for label, x in (("mu_init", mu0), ("hidden truth", x_true)):
        _, preds, _ = residual_fn(x, params.copy(), return_pred_all=True)
        tau_sysid = preds[0][0].data
        tau_ours = rep.simulate(x[None])["tau"][0]
        checks[label] = float(np.abs(tau_sysid - tau_ours[: len(tau_sysid)]).max())

    # --- mujoco.sysid -------------------------------------------------------------------------
    t0 = time.perf_counter()
    status, log = "ok", io.StringIO()
    # optimize() keeps its `verbose` for itself, so the backend always logs every iteration:
    # send that log to a buffer (mujoco backend's `output`) and show only its last line.
    kw = {"output": log} if args.optimizer == "mujoco" else {}
    try:
        opt, res = sysid.optimize(params, residual_fn, optimizer=args.optimizer, verbose=False,
                                  max_iters=args.max_iters, x_scale=sd0, **kw)
        x_sysid = opt.as_vector()
    except Exception as exc:  # report, do not hide, a failure of the peer
        status, x_sysid = f"failed: {type(exc).__name__}: {exc}", mu0.copy()
    t_sysid = time.perf_counter() - t0

    # --- realgap: point estimate, then the distribution Phi* -----------------------------------
    rp = identify(spec, meas, IdentifyConfig(nthread=args.nthread, distribution=False), progress=False)
    r = identify(spec, meas, IdentifyConfig(nthread=args.nthread), progress=False)
    t_point, x_point = rp.wall_time, rp.mu
    t_ours, x_ours = r.wall_time, r.mu

    rmse = {k: score(rep, tau_real, x) for k, x in
            (("mu_init", mu0), ("hidden truth", x_true), ("mujoco.sysid", x_sysid), ("realgap point", x_point),
             ("realgap", x_ours))}
    rep.close()

    print(f"\nsysid peer  (spec: {spec_src}; {len(names)} free; nthread={args.nthread}; "
          f"sysid optimizer={args.optimizer}, weights={args.weights})")
    print("all free parameters expressible in mujoco.sysid (MjSpec modifiers: geom mass, joint "
          "damping/frictionloss/stiffness, geom friction)")
    print(f"pipeline check, max |tau_sysid - tau_realgap| [N·m]: "
          + ", ".join(f"{k} {v:.2e}" for k, v in checks.items()))
    tail = [ln for ln in log.getvalue().splitlines() if ln.strip()][-2:]
    print(f"sysid status: {status}" + "".join(f"\n  {ln}" for ln in tail))
    print(f"\n{'':22s} {'wall [s]':>9s} {'RMSE [N·m]':>11s}")
    for k in ("mu_init", "hidden truth"):
        print(f"{k:22s} {'':>9s} {rmse[k]:11.4f}")
    print(f"{'mujoco.sysid':22s} {t_sysid:9.1f} {rmse['mujoco.sysid']:11.4f}")
    print(f"{'realgap point':22s} {t_point:9.1f} {rmse['realgap point']:11.4f}")
    print(f"{'realgap Phi*':22s} {t_ours:9.1f} {rmse['realgap']:11.4f}")
    print(f"{'ratio point/sysid':22s} {t_point / t_sysid:9.2f} {rmse['realgap point'] / rmse['mujoco.sysid']:11.3f}"
          "   (target <= 1 in time at equal RMSE)")
    print(f"{'ratio Phi*/sysid':22s} {t_ours / t_sysid:9.2f} {rmse['realgap'] / rmse['mujoco.sysid']:11.3f}"
          "   (target <= 2 in time)")
    print(f"\nrealgap point: {rp.stop_reason}\nrealgap Phi*:  {r.stop_reason}")

    print(f"\n{'parameter':36s} {'mu_init':>9s} {'truth':>9s} {'sysid':>9s} {'point':>9s} {'Phi* mu':>9s}")
    for n, a, b, c, d, e in zip(names, mu0, x_true, x_sysid, x_point, x_ours):
        print(f"{n:36s} {a:9.4g} {b:9.4g} {c:9.4g} {d:9.4g} {e:9.4g}")

    path = write_json(f"sysid_peer{'' if args.weights == 'matched' else '_' + args.weights}", {
        "spec": spec_src, "nthread": args.nthread, "environment": environment(),
        "sysid": {"optimizer": args.optimizer, "weights": args.weights, "max_iters": args.max_iters,
                  "status": status, "log_tail": tail, "wall_time_s": t_sysid, "rmse": rmse["mujoco.sysid"],
                  "x": dict(zip(names, x_sysid.tolist()))},
        "realgap": {"wall_time_s": t_ours, "rmse": rmse["realgap"], "x": dict(zip(names, x_ours.tolist())),
                    "stop_reason": r.stop_reason, "generations": len(r.trace)},
        "realgap_point": {"wall_time_s": t_point, "rmse": rmse["realgap point"],
                          "x": dict(zip(names, x_point.tolist())), "stop_reason": rp.stop_reason},
        "ratio_wall_time_point_over_sysid": t_point / t_sysid,
        "ratio_rmse_point_over_sysid": rmse["realgap point"] / rmse["mujoco.sysid"],
        "rmse_mu_init": rmse["mu_init"], "rmse_hidden_truth": rmse["hidden truth"],
        "ratio_wall_time_realgap_over_sysid": t_ours / t_sysid,
        "ratio_rmse_realgap_over_sysid": rmse["realgap"] / rmse["mujoco.sysid"],
        "pipeline_check_max_abs_tau_diff": checks, "x_true": dict(zip(names, x_true.tolist())),
    })
    print(f"\nwrote {path}")


if __name__ == "__main__":
    main()
