"""Fig. 6.6 (success per test object in simulation and reality, with 95 % Clopper–Pearson
intervals) and Fig. 6.7 (|success_sim − success_real| per object and method), PNG."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from realgap.io import atomic_path  # noqa: E402


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=110)
    plt.close(fig)
    return Path(path)


def fig_6_6_6_7(gap: dict, out_dir: Path) -> list[Path]:
    methods = list(gap)
    objects = list(next(iter(gap.values()))["objects"])
    x = np.arange(len(objects))
    fig, axes = plt.subplots(1, len(methods), figsize=(3.2 * len(methods), 3.4), sharey=True, squeeze=False)
    for ax, m in zip(axes[0], methods):
        for off, where, colour in ((-0.18, "sim", "tab:blue"), (0.18, "real", "tab:green")):
            rows = [gap[m]["objects"][o][where] for o in objects]
            y = np.array([r["success"] for r in rows])
            ci = np.array([r["ci95"] for r in rows])
            ax.bar(x + off, y, 0.36, color=colour, label=where)
            ax.errorbar(x + off, y, yerr=[y - ci[:, 0], ci[:, 1] - y], fmt="none", ecolor="k", lw=0.8, capsize=2)
        ax.set_title(m)
        ax.set_xticks(x, objects, rotation=60, fontsize=7)
        ax.set_ylim(0, 1.05)
    axes[0, 0].set_ylabel("success rate")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    a = _save(fig, Path(out_dir) / "fig6_6_success.png")

    fig, ax = plt.subplots(figsize=(7, 3.4))
    w = 0.8 / len(methods)
    for i, m in enumerate(methods):
        ax.bar(x + (i - (len(methods) - 1) / 2) * w, [gap[m]["objects"][o]["gap"] for o in objects], w, label=m)
    ax.set_xticks(x, objects, rotation=30, fontsize=8)
    ax.set_ylabel("|success sim − success real|")
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    return [a, _save(fig, Path(out_dir) / "fig6_7_gap.png")]
