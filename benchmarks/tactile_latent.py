"""Why the real encoder's latent stays far from the sim latent: evidence on development data only.

Reads the tactile pipeline's upstream outputs (calibrated positions, indentation files, Ω*), never
scores anything on the held-out set, and reports:
  1. 4-fold cross-validation over the encoder set (3 indentations per indenter per fold): latent
     MSE ratio of the stage's real encoder, of 10 epochs, of latent targets divided by their span,
     and of the sim encoder alone applied to real frames;
  2. a learning curve over the paired data size: fresh stand-in indentations (a development
     stream, seed 777) with 12, 25 and 50 per indenter, scored on 12 other fresh ones per indenter;
  3. where the raw sim-real error lies (indenter, phase of the indentation, a time shift, an
     amplitude factor).
Run:  python benchmarks/tactile_latent.py [--calib data/tactile/calibration --indent data/tactile/indent
      --omega models/tactile/omega.npz]   (results: benchmarks/results/tactile_latent.json)
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
from pathlib import Path

import numpy as np
import torch
from _common import ROOT, write_json

from realgap.params import stage_params
from realgap.tactile import encoders as enc
from realgap.tactile import evaluate as ev
from realgap.tactile import files, reality
from realgap.tactile import indentation as ind
from realgap.tactile import pipeline as P


def _p(stage: str):
    return stage_params(stage, ROOT)["tactile"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--calib", type=Path, default=ROOT / "data/tactile/calibration")
    ap.add_argument("--indent", type=Path, default=ROOT / "data/tactile/indent")
    ap.add_argument("--omega", type=Path, default=ROOT / "models/tactile/omega.npz")
    a = ap.parse_args()
    p, pi = _p("tactile-encode"), _p("tactile-indent")
    cfg = enc.Config.from_params(p["encode"])
    D = P.encoder_data(p, a.calib, a.indent, a.omega, sets=("calibration", "encoder"))
    uv, prof, mu, thr, sim_frames = D.uv, D.prof, D.mu, D.threshold, D.sim_frames
    sets, real, paired, s_scale, r_scale = D.sets, D.real, D.paired, D.s_scale, D.r_scale
    s_enc, _, _ = enc.train_sim(sim_frames, cfg)
    span = np.ptp(enc.encode(s_enc, sim_frames), axis=0)

    def scaled(X, Y):  # latent targets divided by their span: the loss weighs dimensions as the metric
        torch.manual_seed(cfg.seed + 1)
        net = copy.deepcopy(s_enc)
        w = torch.as_tensor(span, dtype=torch.float32)
        with torch.no_grad():
            net[-1].weight /= w[:, None]
            net[-1].bias /= w
        enc._fit(net, X, enc.encode(s_enc, Y) / span, cfg, lambda m, x: m(x))
        with torch.no_grad():
            net[-1].weight *= w[:, None]
            net[-1].bias *= w
        return net.eval()

    variants = {"stage": lambda X, Y: enc.train_real(X, Y, s_enc, cfg)[0],
                "10_epochs": lambda X, Y: enc.train_real(X, Y, s_enc, dataclasses.replace(cfg, epochs=10))[0],
                "span_scaled_targets": scaled, "sim_encoder_only": lambda X, Y: s_enc}

    def ratio(r_enc, hs, hr):
        act = P._frames(hs, hr, threshold=thr)
        zs = enc.encode(s_enc, hs[act])
        return enc.minmax_mse(zs, enc.encode(r_enc, hr[act]), zs) / enc.minmax_mse(hs[act], hr[act], hs[act])

    # 1. cross-validation over the encoder set
    kinds = np.array(sets["encoder"].indenters)
    g = np.random.default_rng(123)
    order = {k: g.permutation(np.flatnonzero(kinds == k)) for k in sorted(set(kinds))}
    cv = {k: [] for k in variants}
    for f in range(4):
        dev = np.isin(np.arange(len(kinds)), np.concatenate([o[3 * f:3 * f + 3] for o in order.values()]))
        ps = np.concatenate([paired["encoder"][~dev], paired["calibration"]]) / s_scale
        pr = np.concatenate([real["encoder"][~dev], real["calibration"]]) / r_scale
        pair = P._frames(ps, pr, threshold=thr)
        for k, fn in variants.items():
            cv[k].append(ratio(fn(pr[pair], ps[pair]), paired["encoder"][dev] / s_scale, real["encoder"][dev] / r_scale))
        print("fold", f, {k: round(v[-1], 3) for k, v in cv.items()}, flush=True)
    # 2. learning curve on fresh stand-in indentations
    sheet = reality.make_sheet(pi["reality"], P.GEO)
    lo, hi = uv.min(0), uv.max(0)
    inner = lo + 0.15 * (hi - lo), hi - 0.15 * (hi - lo)
    fresh = {}
    for k, (name, m) in enumerate((("train", 50), ("dev", 12))):
        names = [i for i in pi["indent"]["encoder"]["indenters"] for _ in range(m)]
        tips = ind.tip_paths(prof, g.uniform(inner[0], inner[1], (len(names), 2)), g.uniform(0.9e-3, 1.1e-3, len(names)), P.GEO)
        counts = reality.indent(sheet, tips, names, prof, 900 + k, P.GEO, 2)
        fresh[name] = (ev.baseline_free(counts, 3), P.respond(uv, mu, None, files.Indentations(tips, counts, names, prof.rate, {}),
                                                             prof, 2), np.array(names))
    hr, hs, dev_kinds = fresh["dev"][0] / r_scale, fresh["dev"][1] / s_scale, fresh["dev"][2]
    curve = {"sim_encoder_only": ratio(s_enc, hs, hr)}
    for n in (12, 25, 50):
        tk = fresh["train"][2]
        sel = np.concatenate([np.flatnonzero(tk == k)[:n] for k in sorted(set(tk))])
        ps = np.concatenate([fresh["train"][1][sel], paired["calibration"]]) / s_scale
        pr = np.concatenate([fresh["train"][0][sel], real["calibration"]]) / r_scale
        pair = P._frames(ps, pr, threshold=thr)
        curve[f"{n}_per_indenter"] = ratio(enc.train_real(pr[pair], ps[pair], s_enc, cfg)[0], hs, hr)
        print("curve", n, round(curve[f"{n}_per_indenter"], 3), flush=True)
    # 3. where the raw error lies
    d2 = (hs - hr) ** 2
    share = {k: float(d2[dev_kinds == k].sum() / d2.sum()) for k in sorted(set(dev_kinds))}
    amp = [float((hs[k] * hr[k]).sum() / (hs[k] ** 2).sum()) for k in range(len(hs))]
    out = {"cv_ratio": cv, "cv_mean": {k: float(np.mean(v)) for k, v in cv.items()}, "curve_ratio": curve,
           "raw_error_share_by_indenter": share, "amplitude_factor": {"median": float(np.median(amp)), "std": float(np.std(amp))}}
    print(out)
    write_json("tactile_latent", out)


if __name__ == "__main__":
    main()
