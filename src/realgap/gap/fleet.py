"""Fleet mode: identify one spec on many datasets at once (one robot's nightly logs, or a fleet's),
one task per dataset on the current executor, and say which datasets disagree.

Each dataset is identified exactly as `realgap identify` would on it alone (same config, same
seed), so a dataset's Φ* does not depend on the others or on the back end. Two datasets
*disagree* on a parameter when their means differ by more than `z` combined standard deviations
(the data's own σ from the Laplace posterior where identify reports it, else Φ*'s spread).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from realgap import exec as executor
from realgap.gap.identify import IdentifyConfig, identify
from realgap.io import expand
from realgap.measurements import read_measurements
from realgap.spec import ModelSpec

def _identify_one(shared, path: str) -> dict:
    spec_dict, cfg = shared
    m = read_measurements(path)
    res = identify(ModelSpec.from_dict(spec_dict), m, cfg, progress=False)
    s = res.summary()
    s["spec"] = res.spec.to_dict()
    s["data"] = path
    return s


def identify_each(spec: ModelSpec, paths, cfg: IdentifyConfig = IdentifyConfig(), z: float = 2.0) -> dict:
    """Identify `spec` on every dataset; return per-dataset summaries and the disagreements."""
    paths = [str(p) for p in expand(paths)]
    ex = executor.current()
    # each dataset's rollouts get the cores its task holds (threads never change a result)
    threads = getattr(ex, "threads_per_task", None) or cfg.nthread or max(
        1, executor.local_cores() // max(1, min(ex.workers, len(paths))))
    cfg = dataclasses.replace(cfg, nthread=threads)
    results = ex.map(_identify_one, paths, shared=(spec.to_dict(), cfg), processes=True)
    return {"datasets": results, "disagreements": disagreements(results, z), "z": z}


def _sigma(s: dict, name: str) -> float:
    u = s.get("uncertainty") or {}
    return float((u.get("sigma") or {}).get(name, s["sigma"][name]))


def disagreements(results: list[dict], z: float = 2.0) -> list[dict]:
    """Pairs of datasets whose Φ* means differ by more than z combined σ, per parameter."""
    out = []
    if not results:
        return out
    for name in results[0]["parameters"]:
        mu = np.array([r["mu"][name] for r in results])
        sd = np.array([_sigma(r, name) for r in results])
        for i in range(len(results)):
            for j in range(i + 1, len(results)):
                gap = abs(mu[i] - mu[j]) / max(np.hypot(sd[i], sd[j]), 1e-300)
                if gap > z:
                    out.append({"parameter": name, "a": results[i]["data"], "b": results[j]["data"],
                                "mu_a": float(mu[i]), "mu_b": float(mu[j]), "z": float(gap)})
    return sorted(out, key=lambda d: -d["z"])


def table(report: dict) -> str:
    """Markdown: one row per dataset, Φ* mean ± σ per parameter, then the disagreements."""
    rows = report["datasets"]
    if not rows:
        return "no datasets"
    names = rows[0]["parameters"]
    lines = ["| dataset | cost | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for r in rows:
        cells = [f"{r['mu'][n]:.4g} ± {_sigma(r, n):.2g}" for n in names]
        lines.append(f"| {Path(r['data']).name} | {r['cost_final']:.4f} | " + " | ".join(cells) + " |")
    dis = report["disagreements"]
    lines.append("")
    lines.append(f"{len(dis)} disagreement(s) beyond {report['z']:g} σ" + (":" if dis else ""))
    lines += [f"- {d['parameter']}: {Path(d['a']).name} {d['mu_a']:.4g} vs {Path(d['b']).name} {d['mu_b']:.4g} "
              f"({d['z']:.1f} σ)" for d in dis]
    return "\n".join(lines)
