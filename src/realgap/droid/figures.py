"""Figures of the identification phase (thesis Fig. 5.4, 5.5) as PNG files."""

from __future__ import annotations

import numpy as np

from realgap.droid.plotting import close, plt, save

__all__ = ["close", "cost_trace", "mu_sigma_trace", "pose_distributions", "torque_overlay"]


def torque_overlay(t, real, before, after, joint: int, path):
    """Fig. 5.5a: real torque of one joint vs simulation before and after identification."""
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(t, real, color="k", lw=1.0, label="real (trial 0)")
    ax.plot(t, before, color="tab:blue", lw=1.2, label="sim, mu_init")
    ax.plot(t, after, color="tab:red", lw=1.2, ls="--", label="sim, mu_opt")
    ax.set(xlabel="t [s]", ylabel=f"tau{joint} [N·m]", title=f"Joint {joint} torque before/after identification")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    return save(fig, path)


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
    return save(fig, path)


def cost_trace(traces: dict[str, list[dict]], path):
    """Fig. 5.5c: cost per iteration, one line per door variant."""
    fig, ax = plt.subplots(figsize=(5, 3.2))
    for label, trace in traces.items():
        ax.plot([r["iteration"] for r in trace], [r["cost_mean"] for r in trace], label=label)
    ax.set(xlabel="iteration", ylabel="mean cost J [N·m]", yscale="log", title="CMA-ES cost")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save(fig, path)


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
    return save(fig, path, dpi=100)
