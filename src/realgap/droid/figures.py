"""Figures of the droid pipeline (thesis Fig. 5.4, 5.5, 5.6 and learning curves) as PNG files."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from realgap.io import atomic_path  # noqa: E402


def torque_overlay(t, real, before, after, joint: int, path):
    """Fig. 5.5a: real torque of one joint vs simulation before and after identification."""
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(t, real, color="k", lw=1.0, label="real (trial 0)")
    ax.plot(t, before, color="tab:blue", lw=1.2, label="sim, mu_init")
    ax.plot(t, after, color="tab:red", lw=1.2, ls="--", label="sim, mu_opt")
    ax.set(xlabel="t [s]", ylabel=f"tau{joint} [N·m]", title=f"Joint {joint} torque before/after identification")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def mu_sigma_trace(trace: list[dict], names: list[str], show: list[str], path, final=None, truth=None):
    """Fig. 5.5b: mean and +-sigma band of selected parameters per CMA-ES iteration.

    Iteration 0 follows the least-squares warm start; `final` (mu of Phi*) and `truth` (the
    stand-in's hidden value) are drawn as horizontal lines when given.
    """
    it = np.array([r["iteration"] for r in trace])
    fig, axes = plt.subplots(1, len(show), figsize=(3.4 * len(show), 3), squeeze=False)
    for ax, name in zip(axes[0], show):
        k = names.index(name)
        mu = np.array([r["mu"][k] for r in trace])
        sd = np.array([r["sigma"][k] for r in trace])
        ax.plot(it, mu, color="tab:red")
        ax.fill_between(it, mu - sd, mu + sd, color="tab:red", alpha=0.25, label="CMA-ES mu ± sigma")
        if final is not None:
            ax.axhline(final[k], color="tab:red", ls="--", lw=1, label="Phi* mean")
        if truth is not None:
            ax.axhline(truth[k], color="k", ls=":", lw=1, label="hidden value")
        ax.set(title=name, xlabel="iteration")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def cost_trace(traces: dict[str, list[dict]], path):
    """Fig. 5.5c: cost per iteration, one line per door variant."""
    fig, ax = plt.subplots(figsize=(5, 3.2))
    for label, trace in traces.items():
        ax.plot([r["iteration"] for r in trace], [r["cost_mean"] for r in trace], label=label)
    ax.set(xlabel="iteration", ylabel="mean cost J [N·m]", yscale="log", title="CMA-ES cost")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def pose_distributions(names, mu_a, sd_a, mu_b, sd_b, path):
    """Fig. 5.4: identified distributions from two demonstrations (start poses a and b)."""
    n = len(names)
    cols = 4
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.2 * rows), squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.axis("off")
            continue
        lo = min(mu_a[k] - 4 * sd_a[k], mu_b[k] - 4 * sd_b[k])
        hi = max(mu_a[k] + 4 * sd_a[k], mu_b[k] + 4 * sd_b[k])
        x = np.linspace(lo, hi, 200)
        for mu, sd, c, lab in ((mu_a[k], sd_a[k], "tab:red", "pose a"), (mu_b[k], sd_b[k], "tab:blue", "pose b")):
            sd = max(sd, 1e-12)
            ax.plot(x, np.exp(-0.5 * ((x - mu) / sd) ** 2) / (sd * np.sqrt(2 * np.pi)), color=c, label=lab)
        ax.set_title(names[k], fontsize=8)
        ax.tick_params(labelsize=7)
    axes.flat[0].legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path, dpi=100)


def _save(fig, path, dpi: int = 110):
    """Write the figure atomically (a failed run leaves the previous PNG); no file when path is None."""
    if path is not None:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi)
    return fig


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
    return _save(fig, path)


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
    return _save(fig, path)


def learning_curves_file(csv_path, path) -> None:
    """The learning-curve figure from droid-train's learning_curves.csv (drawn outside training,
    so changing this plot re-runs no training)."""
    import pandas as pd

    close(learning_curves(pd.read_csv(csv_path), path))


def close(fig):
    plt.close(fig)
