"""Stage functions of the tactile pipeline: pure functions of the `tactile` params section and paths.

probe (reality: touches of the measured rows) -> calibrate (kinematic) -> indent (reality:
small-sphere indentations of every taxel, held-out indenters elsewhere) -> identify (per-taxel
Ω* by CMA-ES) -> evaluate (NRMSE before/after, held-out, Fig. 6.3). DVC stages
(stages/tactile_*.py) and the Prefect flow (flows/tactile.py) both call these with the params
view their dvc.yaml entry declares.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from realgap import tracking
from realgap.io import atomic_path, atomic_write_json
from realgap.tactile import calibration as cal
from realgap.tactile import evaluate as ev
from realgap.tactile import files
from realgap.tactile import identify as idf
from realgap.tactile import indentation as ind
from realgap.tactile import reality
from realgap.tactile import sensor as S

PIPELINE = "tactile"
GEO = S.Geometry()


def _plain(p) -> dict:
    return json.loads(json.dumps(dict(p), default=lambda o: dict(o) if hasattr(o, "keys") else list(o)))


# ---- tactile-probe ---------------------------------------------------------------------------
def stage_probe(p, out_dir: Path) -> Path:
    """Reality: the measured rows touched `repeats` times each; the hidden sheet for checks."""
    sheet = reality.make_sheet(p["reality"], GEO)
    q = p["probe"]
    with tracking.stage_run(PIPELINE, "tactile-probe", {"rows": list(q["rows"]), "repeats": q["repeats"]}) as run:
        df = reality.probe(sheet, q["rows"], int(q["repeats"]), float(q["noise"]), int(q["seed"]), GEO)
        files.write_probes(df, Path(out_dir) / "probes.csv")
        atomic_write_json(Path(out_dir) / "truth.json", sheet.info())
        run.log_metrics({"touches": len(df)})
    return Path(out_dir) / "probes.csv"


# ---- tactile-calibrate -----------------------------------------------------------------------
def stage_calibrate(probe_file: Path, out_dir: Path) -> np.ndarray:
    """Calibrated sheet coordinates of every taxel from the probe file (no parameters)."""
    with tracking.stage_run(PIPELINE, "tactile-calibrate") as run:
        uv = cal.calibrate(files.read_probes(probe_file), GEO)
        atomic_write_json(Path(out_dir) / "taxels.json", {"uv": uv.tolist(), "unit": "m",
                                                          "note": "sheet coordinates: arc length, axial"})
        run.log_metrics({"taxels": len(uv)})
    return uv


def load_uv(folder: Path) -> np.ndarray:
    return np.array(json.loads((Path(folder) / "taxels.json").read_text())["uv"])


# ---- tactile-indent --------------------------------------------------------------------------
def plan(p, uv: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray, list[str]]]:
    """Trials at the calibrated positions, depths 1 mm ± tolerance: the calibration set (every
    taxel `per_taxel` times with the small sphere), the encoder set (paired indentations that
    train the real encoder) and the held-out set (other points; its indenters never identify a
    taxel nor train an encoder). -> {set: (uv targets (n, 2), depths (n,), indenters)}."""
    q = p["indent"]
    rng = np.random.default_rng(int(q["seed"]))
    depth, tol = float(q["depth"]), float(q["depth_tol"])
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    inner = lo + 0.15 * (hi - lo), hi - 0.15 * (hi - lo)  # patterns that stay on the sheet
    n_cal = S.N_TAXELS * int(q["per_taxel"])
    out = {"calibration": (np.repeat(uv, int(q["per_taxel"]), axis=0), rng.uniform(depth - tol, depth + tol, n_cal),
                           ["small_sphere"] * n_cal)}
    for i, name in enumerate(("encoder", "heldout"), start=1):
        kinds, m = list(q[name]["indenters"]), int(q[name]["per_indenter"])
        r = np.random.default_rng([int(q["seed"]), i])  # a stream per set: one set's size leaves the others' trials
        out[name] = (r.uniform(inner[0], inner[1], (m * len(kinds), 2)),
                     r.uniform(depth - tol, depth + tol, m * len(kinds)), [k for k in kinds for _ in range(m)])
    return out


def stage_indent(p, calib_dir: Path, out_dir: Path) -> dict[str, Path]:
    """Reality: the planned indentations of the hidden sheet, one indentation file per set."""
    uv = load_uv(calib_dir)
    prof = ind.Profile.from_params(p["profile"])
    sheet = reality.make_sheet(p["reality"], GEO)
    out = {}
    with tracking.stage_run(PIPELINE, "tactile-indent", _plain(p["indent"])) as run:
        for k, (name, (targets, depth, inds)) in enumerate(plan(p, uv).items()):
            tips = ind.tip_paths(prof, targets, depth, GEO)
            counts = reality.indent(sheet, tips, inds, prof, int(p["indent"]["seed"]) + 1 + k, GEO, int(p["workers"]))
            out[name] = files.write_indentations(Path(out_dir) / f"{name}.parquet", tips, counts, inds, prof.rate,
                                                 "reality stand-in", {"set": name})
            run.log_metrics({f"{name}_trials": len(tips)})
    return out


# ---- tactile-identify ------------------------------------------------------------------------
def stage_identify(p, calib_dir: Path, indent_dir: Path, out_dir: Path) -> idf.Result:
    """Ω* of every taxel from the calibration indentations (small sphere only)."""
    uv = load_uv(calib_dir)
    data = files.read_indentations(Path(indent_dir) / "calibration.parquet")
    data = data.select([k == "small_sphere" for k in data.indenters])
    prof = ind.Profile.from_params(p["profile"])
    if abs(prof.rate - data.rate) > 1e-6 * prof.rate:
        raise ValueError(f"{indent_dir}/calibration.parquet: sample rate {data.rate:g} Hz, but tactile.profile.rate "
                         f"is {prof.rate:g} Hz; expected the same rate")
    resp = ev.baseline_free(data.responses, int(p["evaluate"]["baseline_samples"]))
    tax = ev.targets(data.tips, uv, GEO)
    real = resp[np.arange(len(tax)), :, tax]
    prior, cfg = idf.Prior.from_params(p["prior"]), idf.Config.from_params(p["identify"], p["workers"])
    with tracking.stage_run(PIPELINE, "tactile-identify", _plain(p["identify"])) as run:
        res = idf.identify(data.tips, real, tax, uv, prior, cfg, prof, GEO,
                           progress=lambda r: run.log_metric("cost_best", r["best"], step=r["generation"]))
        save_result(res, prior, Path(out_dir) / "omega.npz")
        summary = {"taxels": len(res.taxels), "cost_init_mean": float(res.cost_init.mean()),
                   "cost_final_mean": float(res.cost_final.mean()), "wall_s": res.wall,
                   "rollout_calls": res.rollout_calls, "trace": res.trace}
        if res.sheet:  # the hierarchical prior: the sheet's mean and spread per parameter, physical
            summary["sheet"] = {"rounds": res.sheet["rounds"],
                                "mean": dict(zip(idf.IDENTIFIED, prior.decode(res.sheet["mean"]).tolist())),
                                "log_std": dict(zip(idf.IDENTIFIED, (np.sqrt(np.diag(res.sheet["cov"]))
                                                                     * prior.log_std).tolist()))}
        atomic_write_json(Path(out_dir) / "identify.json", summary)
        run.log_metrics({k: v for k, v in summary.items() if k not in ("trace", "sheet")})
    return res


def save_result(res: idf.Result, prior: idf.Prior, path: Path) -> None:
    with atomic_path(path) as tmp:
        np.savez_compressed(tmp, taxels=res.taxels, mean_z=res.mean_z, cov_z=res.cov_z, cov_laplace=res.cov_laplace,
                            mean=res.mean(prior), log_std=res.log_std(prior), params=np.array(idf.IDENTIFIED),
                            cost_init=res.cost_init, cost_final=res.cost_final,
                            **({"sheet_mean_z": res.sheet["mean"], "sheet_cov_z": res.sheet["cov"]} if res.sheet else {}))


def load_omega(path: Path) -> dict:
    with np.load(path) as d:
        return {k: d[k] for k in d.files}


# ---- tactile-evaluate ------------------------------------------------------------------------
def stage_evaluate(p, probe_dir: Path, calib_dir: Path, indent_dir: Path, omega_file: Path, report_dir: Path,
                   latent_file: Path | None = None) -> dict:
    """NRMSE of the uncalibrated model (drawing's grid, μ_init) and of the calibrated one
    (calibrated positions, μ*), on the calibration set and on the held-out indenters; Fig. 6.3.
    metrics.json also carries the encoders' latent MSEs (tactile-encode's latent.json)."""
    from realgap.tactile import figures

    uv = load_uv(calib_dir)
    prof = ind.Profile.from_params(p["profile"])
    prior = idf.Prior.from_params(p["prior"])
    omega = load_omega(omega_file)
    n_base = int(p["evaluate"]["baseline_samples"])
    sets = {k: files.read_indentations(Path(indent_dir) / f"{k}.parquet") for k in ("calibration", "heldout")}
    # before: the drawing's grid, μ_init, the touch force as it is; after: calibrated positions, μ*
    # and each taxel's identified read-out saturation
    models = {"before": (S.grid_uv(GEO), np.tile(prior.mean, (S.N_TAXELS, 1)), np.inf),
              "after": (uv, calibrated(omega, prior), None)}
    threads = int(p["workers"])
    with tracking.stage_run(PIPELINE, "tactile-evaluate") as run:
        real = {k: ev.baseline_free(d.responses, n_base) for k, d in sets.items()}
        sim = {m: {k: respond(u, x, fs, d, prof, threads) for k, d in sets.items()} for m, (u, x, fs) in models.items()}
        r_scale = ev.scales(real["calibration"])
        s_scale = {m: ev.scales(sim[m]["calibration"]) for m in models}
        act = float(p["evaluate"]["active"])
        score = {m: {k: ev.nrmse(sim[m][k], real[k], s_scale[m], r_scale, act) for k in sets} for m in models}
        held = sets["heldout"]
        per_indenter = {m: {name: ev.nrmse(sim[m]["heldout"][mask], real["heldout"][mask], s_scale[m], r_scale, act)
                            for name in dict.fromkeys(held.indenters)
                            for mask in [np.array([i == name for i in held.indenters])]} for m in models}
        truth = json.loads((Path(probe_dir) / "truth.json").read_text())
        metrics = {"calibration": {"nrmse_before": score["before"]["calibration"],
                                   "nrmse_after": score["after"]["calibration"],
                                   "heldout_nrmse_before": score["before"]["heldout"],
                                   "heldout_nrmse_after": score["after"]["heldout"],
                                   "heldout_ratio": score["after"]["heldout"] / score["before"]["heldout"],
                                   "position_error_mm_before": 1e3 * cal.position_error(S.grid_uv(GEO), truth["uv"])["mean"],
                                   "position_error_mm_after": 1e3 * cal.position_error(uv, truth["uv"])["mean"]},
                   "latent": _latent(latent_file),
                   "heldout_per_indenter": per_indenter,
                   "identification": _check(omega, prior, truth)}
        atomic_write_json(Path(report_dir) / "metrics.json", metrics)
        trial = [int(np.flatnonzero(ev.targets(sets["calibration"].tips, uv, GEO) == i)[0]) for i in range(2 * S.COLS)]
        norm = lambda x, s: x / s  # noqa: E731
        fig = figures.fig_6_3(prof.sample_times(), norm(real["calibration"], r_scale),
                              norm(sim["before"]["calibration"], s_scale["before"]),
                              norm(sim["after"]["calibration"], s_scale["after"]), np.array(trial),
                              Path(report_dir) / "fig6_3_responses.png")
        run.log_metrics({f"{m}_{k}": v for m, d in score.items() for k, v in d.items()})
        run.log_artifact(fig)
    return metrics


def calibrated(omega: dict, prior: idf.Prior) -> np.ndarray:
    """μ* of every taxel (72, 6): identified where identified, μ_init elsewhere."""
    x = np.tile(prior.mean, (S.N_TAXELS, 1))
    x[omega["taxels"]] = omega["mean"]
    return x


def respond(uv: np.ndarray, x: np.ndarray, saturation, data: files.Indentations, prof: ind.Profile,
             threads: int) -> np.ndarray:
    """Model responses: touch forces of the pad (dynamics x[:, :5]) through the read-out
    (saturation per taxel: x[:, 5] when `saturation` is None; np.inf for the bare touch force)."""
    force = ev.simulate(uv, x[:, :idf.N_PHYS], data.tips, data.indenters, prof, GEO, threads)
    fs = x[:, idf.N_PHYS] if saturation is None else saturation
    return force if np.all(np.isinf(fs)) else S.saturating(force, fs)


def _latent(path: Path | None) -> dict:
    if path is None:
        return {}
    d = json.loads(Path(path).read_text())
    return {k: d[k] for k in ("mse_raw", "mse_encoded", "ratio", "mse_encoded_sim_encoder_only")}


def _check(omega: dict, prior: idf.Prior, truth: dict) -> dict:
    """How the hidden dynamics sit in Ω*: share of parameters within 2σ, median |error| in σ."""
    true = np.stack([np.asarray(truth["dynamics"][k]) for k in idf.IDENTIFIED], axis=1)[omega["taxels"]]
    z = (np.log(true) - np.log(omega["mean"])) / omega["log_std"]
    names = enumerate(idf.IDENTIFIED)
    return {"within_2sigma": {k: float(np.mean(np.abs(z[:, i]) <= 2)) for i, k in names},
            "median_abs_error_sigma": {k: float(np.median(np.abs(z[:, i]))) for i, k in enumerate(idf.IDENTIFIED)},
            "posterior_log_std_median": {k: float(np.median(omega["log_std"][:, i]))
                                         for i, k in enumerate(idf.IDENTIFIED)}}


# ---- tactile-encode --------------------------------------------------------------------------
def sample_dynamics(omega: dict, prior: idf.Prior, n: int, rng: np.random.Generator) -> np.ndarray:
    """n sheets' per-taxel parameters (n, 72, 6) drawn from Ω* (log-normal; Ω_init where unidentified)."""
    mean = np.tile(np.log(prior.mean), (S.N_TAXELS, 1))
    cov = np.tile(np.diag(prior.log_std ** 2), (S.N_TAXELS, 1, 1))
    mean[omega["taxels"]] = np.log(omega["mean"])
    cov[omega["taxels"]] = omega["cov_laplace"] * np.outer(prior.log_std, prior.log_std)
    d = len(idf.IDENTIFIED)
    L = np.linalg.cholesky(cov + 1e-12 * np.eye(d))
    return np.exp(mean + np.einsum("kij,nkj->nki", L, rng.standard_normal((n, S.N_TAXELS, d))))


def _frames(x: np.ndarray, *others: np.ndarray, threshold: float) -> np.ndarray:
    """Mask of the samples (trial, t) where any of the given normalised responses exceeds the threshold."""
    return np.max([a.max(axis=2) for a in (x, *others)], axis=0) > threshold


@dataclass(frozen=True)
class EncoderData:
    """What the encoders train on and are scored on, as tactile-encode builds it (the encoder
    benchmarks build it the same way)."""

    uv: np.ndarray
    prof: ind.Profile
    mu: np.ndarray  # μ* of every taxel (72, 6)
    sets: dict  # set name -> Indentations
    real: dict  # set -> baseline-free real responses (n, T, 72)
    paired: dict  # set -> the calibrated model's responses to the same trials
    s_scale: np.ndarray  # per-channel calibration scales of the model and of reality
    r_scale: np.ndarray
    sim_frames: np.ndarray  # the autoencoder's: the encoder set on sheets drawn from Ω*, scaled, active samples
    threshold: float

    def frames(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(real, sim) responses of one set, each over its calibration scale."""
        return self.real[name] / self.r_scale, self.paired[name] / self.s_scale

    def pairs(self, names=("encoder", "calibration")) -> tuple[np.ndarray, np.ndarray]:
        """(real, sim) active frames of the paired sets (never the held-out one)."""
        pr, ps = (np.concatenate(x) for x in zip(*(self.frames(k) for k in names)))
        m = _frames(ps, pr, threshold=self.threshold)
        return pr[m], ps[m]


def encoder_data(p, calib_dir: Path, indent_dir: Path, omega_file: Path,
                 sets=("calibration", "encoder", "heldout")) -> EncoderData:
    """Read the sets, simulate them with μ*, and simulate the encoder set on `encode.sheets` sheets
    drawn from Ω* (rng `encode.seed`) for the autoencoder's frames."""
    e = p["encode"]
    uv, prof, prior = load_uv(calib_dir), ind.Profile.from_params(p["profile"]), idf.Prior.from_params(p["prior"])
    omega, threads = load_omega(omega_file), int(p["workers"])
    n_base, thr = int(p["evaluate"]["baseline_samples"]), float(e["threshold"])
    data = {k: files.read_indentations(Path(indent_dir) / f"{k}.parquet") for k in sets}
    mu = calibrated(omega, prior)
    rng = np.random.default_rng(int(e["seed"]))
    real = {k: ev.baseline_free(d.responses, n_base) for k, d in data.items()}
    paired = {k: respond(uv, mu, None, d, prof, threads) for k, d in data.items()}
    s_scale, r_scale = ev.scales(paired["calibration"]), ev.scales(real["calibration"])
    randomised = [respond(uv, x, None, data["encoder"], prof, threads) / s_scale
                  for x in sample_dynamics(omega, prior, int(e["sheets"]), rng)]
    sim_frames = np.concatenate([x[_frames(x, threshold=thr)] for x in randomised])
    return EncoderData(uv, prof, mu, data, real, paired, s_scale, r_scale, sim_frames, thr)


def stage_encode(p, calib_dir: Path, indent_dir: Path, omega_file: Path, model_dir: Path, report_dir: Path) -> dict:
    """Sim autoencoder on frames randomised over Ω*, real encoder on the encoder set's pairs,
    latent sim–real MSE against the raw one on the held-out set; Fig. 6.4."""
    from realgap.tactile import encoders as enc
    from realgap.tactile import figures

    e = p["encode"]
    cfg = enc.Config.from_params(e)
    with tracking.stage_run(PIPELINE, "tactile-encode", _plain(e)) as run:
        data = encoder_data(p, calib_dir, indent_dir, omega_file)
        sim_frames, thr = data.sim_frames, data.threshold
        s_enc, s_dec, ae_loss = enc.train_sim(sim_frames, cfg)
        pr, ps = data.pairs()
        r_enc, real_loss = enc.train_real(pr, ps, s_enc, cfg)
        align_loss = enc.align(s_enc, s_dec, r_enc, sim_frames, pr, ps, cfg) if cfg.align > 0 else []
        enc.save(Path(model_dir) / "encoders.pt", cfg, S.N_TAXELS, sim_encoder=s_enc, sim_decoder=s_dec,
                 real_encoder=r_enc)
        hr, hs = data.frames("heldout")
        act = _frames(hs, hr, threshold=thr)
        zs, zr, zshared = enc.encode(s_enc, hs[act]), enc.encode(r_enc, hr[act]), enc.encode(s_enc, hr[act])
        metrics = {"mse_raw": enc.minmax_mse(hs[act], hr[act], hs[act]),
                   "mse_encoded": enc.minmax_mse(zs, zr, zs),
                   "mse_encoded_sim_encoder_only": enc.minmax_mse(zs, zshared, zs),
                   "reconstruction_mse_heldout": float(np.mean((enc.encode(s_dec, zs) - hs[act]) ** 2)),
                   "frames": {"sim_train": int(len(sim_frames)), "paired_train": int(len(pr)),
                              "heldout": int(act.sum())}}
        metrics["ratio"] = metrics["mse_encoded"] / metrics["mse_raw"]
        atomic_write_json(Path(report_dir) / "latent.json", {**metrics, "ae_loss": ae_loss, "real_loss": real_loss,
                                                                "align_loss": align_loss})
        fig = figures.fig_6_4(data.sets["heldout"], hs, hr, s_enc, r_enc, Path(report_dir) / "fig6_4_latents.png")
        run.log_metrics({k: v for k, v in metrics.items() if not isinstance(v, dict)})
        run.log_artifact(fig)
    return metrics
