"""Figures of the policy phase: learning curves and Fig. 5.6 (drawn by droid-transfer, never by training)."""

from __future__ import annotations

import numpy as np

from realgap.droid.plotting import close, plt, save


def learning_curves(curves, path):
    """PPO learning curves per policy group: mean over training seeds, band from the worst to the best seed."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.4))
    curves = curves.assign(group=curves.policy.str.replace(r"_seed\d+$", "", regex=True))
    for name, g in curves.groupby("group", sort=False):
        for ax, col in zip(axes, ("success_rate", "return_mean")):
            # seeds log at the same timesteps (identical rollout sizes), so rows align
            stats = g.groupby("timesteps")[col].agg(["mean", "min", "max"])
            line, = ax.plot(stats.index, stats["mean"], label=name, lw=1.3)
            ax.fill_between(stats.index, stats["min"], stats["max"], color=line.get_color(), alpha=0.15)
    axes[0].set(xlabel="timesteps", ylabel="success rate (door > 30°)", ylim=(-0.02, 1.02))
    axes[1].set(xlabel="timesteps", ylabel="episode return")
    axes[1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return save(fig, path)


def angle_histograms(angles: dict[str, np.ndarray], path):
    """Fig. 5.6: histogram of the maximal door angle over the reality runs, one panel per method."""
    fig, axes = plt.subplots(1, len(angles), figsize=(3.4 * len(angles), 3), squeeze=False, sharey=True)
    bins = np.arange(0.0, 112.5, 7.5)  # the hinge stops at 100.3 degrees; the last bin holds the fully open door
    for ax, (name, a) in zip(axes[0], angles.items()):
        a = np.clip(np.asarray(a, float), bins[0], bins[-1] - 1e-6)
        ax.hist(a, bins=bins, weights=np.full(len(a), 100.0 / max(len(a), 1)), color="tab:red", alpha=0.8)
        ax.axvline(30, color="k", ls="--", lw=1)
        ax.set(title=name, xlabel="max door angle [°]", ylim=(0, 105))
    axes[0][0].set_ylabel("runs [%]")
    fig.tight_layout()
    return save(fig, path)


def learning_curves_file(csv_path, path) -> None:
    """The learning-curve figure from droid-train's learning_curves.csv (drawn outside training,
    so changing this plot re-runs no training)."""
    import pandas as pd

    close(learning_curves(pd.read_csv(csv_path), path))
