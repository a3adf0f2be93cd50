"""The encoders' joint phase (tactile.encode.align) on development data only: the latent sim–real
MSE ratio (encoded over raw, both min–max scaled as the stage scores them) on a fresh stream of
stand-in indentations (12 per indenter, positions and noise from seeds apart from the pipeline's),
for the thesis's two steps (align 0) and joint phases of several weights and lengths, two seeds
each; then, at params.yaml's setting, with 13 and 38 more fresh pairs per indenter (another stream)
added to the stage's. The pairs are the stage's (encoder and calibration sets); the held-out set
is never read.
Run:  python benchmarks/tactile_latent_align.py [--root DIR] [--tag T]   (results: tactile_latent_align[_T].json)
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np
from _common import ROOT, write_json

from realgap.params import stage_params
from realgap.tactile import encoders as enc
from realgap.tactile import evaluate as ev
from realgap.tactile import files, reality
from realgap.tactile import indentation as ind
from realgap.tactile import pipeline as P

VARIANTS = [(0.0, 40), (1.0, 40), (10.0, 40), (30.0, 40), (10.0, 20), (10.0, 60), (10.0, 100)]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", type=Path, default=ROOT, help="a checkout whose tactile data and Ω* to read")
    ap.add_argument("--tag", default="")
    a = ap.parse_args()
    p, pi = stage_params("tactile-encode", ROOT)["tactile"], stage_params("tactile-indent", ROOT)["tactile"]
    cfg = enc.Config.from_params(p["encode"])
    D = P.encoder_data(p, a.root / "data/tactile/calibration", a.root / "data/tactile/indent",
                       a.root / "models/tactile/omega.npz", sets=("calibration", "encoder"))
    uv, prof, mu, thr, frames = D.uv, D.prof, D.mu, D.threshold, D.sim_frames
    r_scale, s_scale = D.r_scale, D.s_scale
    pr, ps = D.pairs()
    lo, hi = uv.min(0), uv.max(0)
    sheet = reality.make_sheet(pi["reality"], P.GEO)

    def stream(n: int, seed: int):
        """n fresh stand-in indentations per indenter, away from the pad's edges: (real, sim) scaled."""
        g = np.random.default_rng(seed)
        names = [i for i in pi["indent"]["encoder"]["indenters"] for _ in range(n)]
        tips = ind.tip_paths(prof, g.uniform(lo + 0.15 * (hi - lo), hi - 0.15 * (hi - lo), (len(names), 2)),
                             g.uniform(0.9e-3, 1.1e-3, len(names)), P.GEO)
        counts = reality.indent(sheet, tips, names, prof, seed + 101, P.GEO, 2)
        sim = P.respond(uv, mu, None, files.Indentations(tips, counts, names, prof.rate, {}), prof, 2)
        return ev.baseline_free(counts, 3) / r_scale, sim / s_scale

    hr, hs = stream(12, 4242)  # the development stream
    act = P._frames(hs, hr, threshold=thr)
    raw = enc.minmax_mse(hs[act], hr[act], hs[act])

    def run(c, pr, ps) -> dict:
        """Train on active pairs (real, sim); score on the development stream."""
        s_enc, s_dec, _ = enc.train_sim(frames, c)
        r_enc, _ = enc.train_real(pr, ps, s_enc, c)
        if c.align > 0:
            enc.align(s_enc, s_dec, r_enc, frames, pr, ps, c)
        zs = enc.encode(s_enc, hs[act])
        row = {"align": c.align, "align_epochs": c.align_epochs, "seed": c.seed, "pairs": int(len(pr)),
               "ratio": enc.minmax_mse(zs, enc.encode(r_enc, hr[act]), zs) / raw,
               "ratio_sim_encoder_on_real": enc.minmax_mse(zs, enc.encode(s_enc, hr[act]), zs) / raw,
               "reconstruction_mse": float(np.mean((enc.encode(s_dec, zs) - hs[act]) ** 2))}
        print({k: round(v, 4) if isinstance(v, float) else v for k, v in row.items()}, flush=True)
        return row

    out = {"raw_mse": raw, "dev_frames": int(act.sum()), "variants": [], "more_pairs": {}}
    for weight, epochs in VARIANTS:
        for seed in (0, 1):
            out["variants"].append(run(dataclasses.replace(cfg, align=weight, align_epochs=epochs, seed=seed), pr, ps))
    fr, fs = stream(38, 5151)
    per = len(fr) // 4
    for extra in (13, 38):
        sel = np.concatenate([np.arange(k * per, k * per + extra) for k in range(4)])
        on = P._frames(fs[sel], fr[sel], threshold=thr)
        out["more_pairs"][extra] = [run(dataclasses.replace(cfg, seed=seed), np.concatenate([pr, fr[sel][on]]),
                                        np.concatenate([ps, fs[sel][on]])) for seed in (0, 1)]
    write_json("tactile_latent_align" + (f"_{a.tag}" if a.tag else ""), out)


if __name__ == "__main__":
    main()
