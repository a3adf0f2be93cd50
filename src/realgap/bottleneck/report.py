"""bottleneck-evaluate: Tab. 4.1 beside the thesis, metrics.json, Fig. 4.3, Fig. 4.4, calibration."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from realgap import tracking
from realgap.io import atomic_path, atomic_write_json, atomic_write_text

PIPELINE = "bottleneck"
METHODS = ("HD", "HD+Rand", "PPO", "HD+MLP", "HD+GP")
EXTRA = ("HD+GP (inverse variance)", "HD+GP (adaptive)")
# Thesis Tab. 4.1 (simulation) and the real-robot test
THESIS = {"peg": {"HD": (0.042, 1), "HD+Rand": (0.044, 9), "PPO": (0.056, 0), "HD+MLP": (0.0016, 74),
                  "HD+GP": (0.0013, 82)},
          "door": {"HD": (0.021, 73, 36.38), "HD+Rand": (0.019, 66, 31.64), "PPO": (0.61, 6, 18.85),
                   "HD+MLP": (0.017, 84, 34.81), "HD+GP": (0.011, 88, 39.16)},
          "reality": 80}


def calibration(trace) -> dict:
    """Fraction of per-step GP predictions whose 1σ / 2σ interval (per axis) holds the true bottleneck."""
    z = np.abs(trace["gp_mean"] - trace["label"][:, None]) / trace["gp_std"]
    return {"within_1sigma": float((z < 1).mean()), "within_2sigma": float((z < 2).mean()),
            "levels": [float((z < k).mean()) for k in np.linspace(0.25, 3, 12)]}


def metrics(execute: dict, traces: dict, keys: dict) -> dict:
    out = {}
    for key, task in keys.items():
        m = execute[task]["methods"]
        row = {}
        for name in METHODS:
            s = m[name]
            row[name] = ({"success": s["success"], "distance_mean": s["distance_mean"], "distance_std": s["distance_std"]}
                         if "angle_mean" not in s else
                         {"success": s["success"], "distance_mean": s["distance_mean"], "angle_mean": s["angle_mean"]})
        out[key] = row
    out["reality"] = {f"{k}_success": execute[t]["reality"]["success"] for k, t in keys.items()}
    ad = [execute[t]["methods"]["HD+GP (adaptive)"] for t in keys.values()]
    out["adaptive"] = {"steps_mean": float(np.mean([a["steps_mean"] for a in ad])),
                       "success": float(np.mean([a["success"] for a in ad]))}
    cal = [calibration(traces[t]) for t in keys.values()]
    out["calibration"] = {k: float(np.mean([c[k] for c in cal])) for k in ("within_1sigma", "within_2sigma")}
    return out


def table(execute: dict, keys: dict) -> str:
    peg, door = keys["peg"], keys["door"]
    lines = ["| method | peg distance [m] | peg success | (thesis) | door angle [°] | door distance [m] | "
             "door success | (thesis) |", "|---|---|---|---|---|---|---|---|"]
    for name in METHODS + EXTRA:
        p, d = execute[peg]["methods"][name], execute[door]["methods"][name]
        tp, td = THESIS["peg"].get(name), THESIS["door"].get(name)
        lines.append(
            f"| {name} | {p['distance_mean']:.4f} ± {p['distance_std']:.4f} | {100 * p['success']:.0f} % | "
            f"{f'{tp[0]} m, {tp[1]} %' if tp else '—'} | {d.get('angle_mean', float('nan')):.1f} ± "
            f"{d.get('angle_std', float('nan')):.1f} | {d['distance_mean']:.4f} ± {d['distance_std']:.4f} | "
            f"{100 * d['success']:.0f} % | {f'{td[2]}°, {td[0]} m, {td[1]} %' if td else '—'} |")
    lines.append(f"| reality (HD+GP) | | {100 * execute[peg]['reality']['success']:.0f} % | 80 % | | | "
                 f"{100 * execute[door]['reality']['success']:.0f} % | 80 % |")
    return "\n".join(lines) + "\n"


def _figures(traces: dict, keys: dict, fig_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = []
    tr = traces[keys["peg"]]
    fig, axes = plt.subplots(1, 3, figsize=(12, 4), sharex=True, sharey=True)
    k = 0  # one episode: the wiggles relative to the true bottleneck and each method's final point
    lab = tr["label"][k]
    for ax, (title, pts) in zip(axes, (("HD+Rand", tr["wiggles"][k]), ("PPO", tr["ppo_paths"][k]),
                                       ("HD+GP", tr["wiggles"][k]))):
        rel = pts - lab[:2] if title != "PPO" else pts
        ax.plot(rel[:, 0] * 1e3, rel[:, 1] * 1e3, ".-", lw=0.5, ms=3, alpha=0.6)
        if title == "HD+GP":
            run = tr["running_mean"][k] - lab
            ax.plot(run[:, 0] * 1e3, run[:, 1] * 1e3, "r-", lw=1.5, label="running estimate")
            ax.legend(fontsize=7)
        ax.add_patch(plt.Circle((0, 0), 2.0, fill=False, color="g"))
        ax.set_title(title)
        ax.set_xlabel("x − bottleneck [mm]")
    axes[0].set_ylabel("y − bottleneck [mm]")
    fig.suptitle("Fig. 4.3: peg-in-hole, x–y paths (green: the 2 mm clearance)")
    out.append(_save(fig, fig_dir / "fig4_3_paths.png"))
    plt.close(fig)

    fig, axes = plt.subplots(1, 3, figsize=(12, 3.5))
    steps = np.arange(tr["gp_mean"].shape[1])
    for i, ax in enumerate(axes):
        ax.plot(steps, (tr["gp_mean"][k, :, i]) * 1e3, ".", ms=3, label="per-step GP")
        ax.fill_between(steps, (tr["running_mean"][k, :, i] - 2 * tr["running_std"][k, :, i]) * 1e3,
                        (tr["running_mean"][k, :, i] + 2 * tr["running_std"][k, :, i]) * 1e3, alpha=0.3,
                        label="aggregate ±2σ")
        ax.fill_between(steps, (tr["gp_mean"][k, :, i] - 2 * tr["gp_std"][k, :, i]) * 1e3,
                        (tr["gp_mean"][k, :, i] + 2 * tr["gp_std"][k, :, i]) * 1e3, alpha=0.1, color="k",
                        label="per-step ±2σ")
        ax.axhline(lab[i] * 1e3, color="g", label="truth")
        ax.set_title("xyz"[i])
        ax.set_xlabel("exploration step")
    axes[0].set_ylabel("bottleneck − start [mm]")
    axes[0].legend(fontsize=7)
    fig.suptitle("Fig. 4.4: HD+GP estimate against exploration steps (peg)")
    out.append(_save(fig, fig_dir / "fig4_4_estimate.png"))
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(4, 4))
    lv = np.linspace(0.25, 3, 12)
    from scipy.stats import norm

    ax.plot(2 * norm.cdf(lv) - 1, 2 * norm.cdf(lv) - 1, "k--", lw=1, label="ideal")
    for key, task in keys.items():
        ax.plot(2 * norm.cdf(lv) - 1, calibration(traces[task])["levels"], "o-", label=key)
    ax.set_xlabel("expected fraction inside ±kσ")
    ax.set_ylabel("observed fraction")
    ax.legend()
    ax.set_title("GP calibration")
    out.append(_save(fig, fig_dir / "calibration.png"))
    plt.close(fig)
    return out


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight")
    return path


def stage_evaluate(p, execute_dir: Path, reports: Path) -> dict:
    keys = dict(p["evaluate"]["keys"])  # metrics key -> task: {"peg": "peg", "door": "door_knob"}
    execute = json.loads((Path(execute_dir) / "execute.json").read_text())
    traces = {t: dict(np.load(Path(execute_dir) / f"{t}_trace.npz")) for t in keys.values()}
    with tracking.stage_run(PIPELINE, "bottleneck-evaluate", p["evaluate"]) as run:
        m = metrics(execute, traces, keys)
        atomic_write_json(Path(reports) / "metrics.json", m)
        atomic_write_text(Path(reports) / "table4_1.md", table(execute, keys))
        tr = traces[keys["peg"]]
        rows = pd.DataFrame({"step": np.arange(tr["running_mean"].shape[1]),
                             "error_mm": np.linalg.norm(tr["running_mean"] - tr["label"][:, None], axis=-1).mean(0) * 1e3,
                             "std_mm": tr["running_std"][..., :2].max(-1).mean(0) * 1e3})
        with atomic_path(Path(reports) / "estimate_vs_steps.csv") as tmp:
            rows.to_csv(tmp, index=False)
        for f in _figures(traces, keys, Path(reports) / "figures"):
            run.log_artifact(f)
        run.log_metrics({"peg_hdgp_success": m["peg"]["HD+GP"]["success"],
                         "door_hdgp_success": m["door"]["HD+GP"]["success"], **m["calibration"]})
    return m
