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
EXTRA = ("HD+GP (Eq. 4.4)", "HD+GP (inverse variance)", "HD+GP (adaptive)",  # HD+GP: one of the first two
         "HD+GP (active)", "HD+GP (active, adaptive)")  # active probing (execute.active), when run
PROBING = {"random": ("HD+GP", "HD+GP (adaptive)"), "active": ("HD+GP (active)", "HD+GP (active, adaptive)")}


def probing(execute: dict, keys: dict) -> dict | None:
    """Active probing against random wiggles per task: HD+GP at equal steps (success, distance)
    and with adaptive stopping (steps, success); None when the active run was not made."""
    if not all(PROBING["active"][0] in execute[t]["methods"] for t in keys.values()):
        return None
    out = {}
    for key, task in keys.items():
        m = execute[task]["methods"]
        out[key] = {kind: {"success": m[full]["success"], "distance_mean": m[full]["distance_mean"],
                           "adaptive_steps_mean": m[stop]["steps_mean"], "adaptive_success": m[stop]["success"]}
                    for kind, (full, stop) in PROBING.items()}
    return out


def calibration(trace) -> dict:
    """Fraction of per-step GP predictions whose 1σ / 2σ interval (per axis) holds the true bottleneck."""
    z = np.abs(trace["gp_mean"] - trace["label"][:, None]) / trace["gp_std"]
    # the aggregate after all steps, its std with the steps' correlated errors (execute: gp.rho)
    za = np.abs(trace["running_mean"][:, -1] - trace["label"]) / trace["running_std"][:, -1]
    return {"within_1sigma": float((z < 1).mean()), "within_2sigma": float((z < 2).mean()),
            "levels": [float((z < k).mean()) for k in np.linspace(0.25, 3, 12)],
            "aggregate_within_2sigma": float((za < 2).mean())}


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
    out["calibration"] = {k: float(np.mean([c[k] for c in cal]))
                          for k in ("within_1sigma", "within_2sigma", "aggregate_within_2sigma")}
    active = probing(execute, keys)
    if active is not None:  # an additional block; the keys above are unchanged
        out["active"] = active
    return out


def table(execute: dict, keys: dict, thesis: dict) -> str:
    """Tab. 4.1 in Markdown: per task (metrics key) distance, success and, where measured, the
    door angle, each beside the thesis's numbers (params.yaml bottleneck.evaluate.thesis)."""
    head, rule = ["method"], ["---"]
    for key in keys:
        head += [f"{key} distance [m]", f"{key} success", f"{key} angle [°]", f"{key} thesis"]
        rule += ["---"] * 4
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(rule) + "|"]
    for name in [n for n in METHODS + EXTRA if all(n in execute[t]["methods"] for t in keys.values())]:
        row = [name]
        for key, task in keys.items():
            s, th = execute[task]["methods"][name], thesis.get(key, {}).get(name)
            angle = f"{s['angle_mean']:.1f} ± {s['angle_std']:.1f}" if "angle_mean" in s else "—"
            ref = ", ".join(f"{v}{u}" for v, u in zip(th, (" m", " %", "°"))) if th else "—"
            row += [f"{s['distance_mean']:.4f} ± {s['distance_std']:.4f}", f"{100 * s['success']:.0f} %", angle, ref]
        lines.append("| " + " | ".join(row) + " |")
    row = ["reality (HD+GP)"]
    for key, task in keys.items():
        r = execute[task]["reality"]
        row += [f"{r['distance_mean']:.4f} ± {r['distance_std']:.4f}", f"{100 * r['success']:.0f} %", "—",
                f"{thesis.get('reality', '—')} %"]
    lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def _figures(traces: dict, keys: dict, fig_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = []
    tr = traces[next(iter(keys.values()))]  # Fig. 4.3 and 4.4 for the first task (the peg)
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
    fig.suptitle("Fig. 4.3: x–y paths of one episode of the first task (green: 2 mm)")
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
    fig.suptitle("Fig. 4.4: HD+GP estimate against exploration steps (first task, one episode)")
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
    keys = dict(p["evaluate"]["keys"])  # metrics key -> task (metrics.json names the tasks peg and door)
    execute = json.loads((Path(execute_dir) / "execute.json").read_text())
    traces = {t: dict(np.load(Path(execute_dir) / f"{t}_trace.npz")) for t in keys.values()}
    with tracking.stage_run(PIPELINE, "bottleneck-evaluate", {"keys": keys}) as run:
        m = metrics(execute, traces, keys)
        atomic_write_json(Path(reports) / "metrics.json", m)
        atomic_write_text(Path(reports) / "table4_1.md", table(execute, keys, p["evaluate"]["thesis"]))
        tr = traces[next(iter(keys.values()))]
        rows = pd.DataFrame({"step": np.arange(tr["running_mean"].shape[1]),
                             "error_mm": np.linalg.norm(tr["running_mean"] - tr["label"][:, None], axis=-1).mean(0) * 1e3,
                             "std_mm": tr["running_std"][..., :2].max(-1).mean(0) * 1e3})
        with atomic_path(Path(reports) / "estimate_vs_steps.csv") as tmp:
            rows.to_csv(tmp, index=False)
        for f in _figures(traces, keys, Path(reports) / "figures"):
            run.log_artifact(f)
        run.log_metrics({**{f"{k}_hdgp_success": m[k]["HD+GP"]["success"] for k in keys}, **m["calibration"]})
    return m
