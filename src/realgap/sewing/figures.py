"""Figures 3.4, 3.6, 3.7 and the Tab. 3.2 Pareto plot (PNG, written atomically)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from realgap.io import atomic_path  # noqa: E402

DOF = ("x [m]", "y [m]", "z [m]", "θx [rad]", "θy [rad]", "θz [rad]")


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return Path(path)


def fig_3_4(tube, path: Path) -> Path:
    """Aligned demonstrations per DoF with μ̄ (red) ± σ̄ (shaded); translations left, rotations right."""
    fig, axes = plt.subplots(3, 2, figsize=(10, 7), sharex=True)
    t = np.arange(len(tube.mu))
    for d in range(6):
        ax = axes[d % 3, d // 3]
        for a in tube.aligned:
            ax.plot(t, a[:, d], color="0.6", lw=0.7)
        ax.fill_between(t, tube.mu[:, d] - tube.sigma[:, d], tube.mu[:, d] + tube.sigma[:, d], color="r", alpha=0.2)
        ax.plot(t, tube.mu[:, d], "r", lw=1.5)
        ax.set_ylabel(DOF[d])
    for ax in axes[-1]:
        ax.set_xlabel("aligned time index")
    fig.suptitle(f"Fig. 3.4: {len(tube.aligned)} demonstrations aligned by DTW (mandrel frame), mean ± std")
    return _save(fig, path)


def fig_3_6(opt: np.ndarray, demos: list[np.ndarray], labels: list[str], path: Path) -> Path:
    """The optimised trajectory (trial 0) and the best held-out demonstrations: 3-D and per DoF."""
    fig = plt.figure(figsize=(12, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    for d, lab in zip(demos, labels):
        ax.plot(*d[:, :3].T, lw=1, label=lab)
    ax.plot(*opt.T, "k", lw=2, label="optimised")
    ax.scatter(*opt[0], color="k", marker="o")
    ax.scatter(*opt[-1], color="k", marker="x")
    ax.set_xlabel("x [m]"), ax.set_ylabel("y [m]"), ax.set_zlabel("z [m]")
    ax.legend(fontsize=8)
    for k in range(3):
        a = fig.add_subplot(3, 2, 2 * (k + 1))
        for d, lab in zip(demos, labels):
            a.plot(np.linspace(0, 1, len(d)), d[:, k], lw=1)
        a.plot(np.linspace(0, 1, len(opt)), opt[:, k], "k", lw=2)
        a.set_ylabel(DOF[k])
    a.set_xlabel("normalised time")
    fig.suptitle("Fig. 3.6: optimised trajectory vs the best held-out demonstrations")
    return _save(fig, path)


def fig_3_7(rows: list[dict], path: Path) -> Path:
    """Cartesian and joint-space length of every demonstration, the mean, the optimised (mean over
    trials) and the voxel-space optimum."""
    names = [r["trajectory"] for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    for ax, key, unit in ((axes[0], "ctraj", "m"), (axes[1], "qtraj", "rad")):
        v = np.array([r[key] for r in rows], dtype=float)
        colors = ["tab:orange" if "held out" in n else "tab:green" if n.startswith("optimised") else
                  "tab:red" if n == "mean" else "tab:purple" if n == "space optimum" else "tab:blue" for n in names]
        ax.bar(range(len(v)), np.nan_to_num(v), color=colors)
        ax.set_xticks(range(len(v)), names, rotation=70, fontsize=8)
        ax.set_ylabel(f"{'cTraj' if key == 'ctraj' else 'qTraj'} length [{unit}]")
        finite = v[np.isfinite(v)]
        ax.set_ylim(0.9 * finite.min(), 1.05 * finite.max())
    fig.suptitle("Fig. 3.7: trajectory lengths (orange: held-out best demonstrations)")
    return _save(fig, path)


def pareto(rows: list[dict], front: list[int], path: Path) -> Path:
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k, r in enumerate(rows):
        ax.errorbar(r["ctraj_mean"], r["smoothness_mean"], xerr=r["ctraj_std"], yerr=r["smoothness_std"],
                    fmt="o", color="tab:red" if k in front else "tab:blue", ms=5, lw=0.8)
        ax.annotate("(" + ",".join(f"{w:g}" for w in r["weights"]) + ")", (r["ctraj_mean"], r["smoothness_mean"]),
                    fontsize=7)
    f = sorted(front, key=lambda k: rows[k]["ctraj_mean"])
    ax.plot([rows[k]["ctraj_mean"] for k in f], [rows[k]["smoothness_mean"] for k in f], "r--", lw=1)
    ax.set_xlabel("Cartesian length [m]"), ax.set_ylabel("integrated squared jerk [m²/s⁵]")
    ax.set_title("Tab. 3.2 weights (w1,w2,w3): Pareto front in red")
    return _save(fig, path)
