"""Fig. 6.3: taxel responses of rows 1–2, real vs simulated before and after calibration (PNG)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from realgap.io import atomic_path  # noqa: E402
from realgap.tactile import sensor as S  # noqa: E402


def fig_6_3(t: np.ndarray, real: np.ndarray, before: np.ndarray, after: np.ndarray, trial: np.ndarray,
            path: Path) -> Path:
    """real/before/after: normalised responses (n_trials, T, 72); trial[i]: the trial shown for
    taxel i (its first small-sphere indentation). Rows 1–2 of the sheet: 12 taxels."""
    fig, axes = plt.subplots(2, S.COLS, figsize=(13, 4.6), sharex=True, sharey=True)
    for i in range(2 * S.COLS):
        ax = axes[i // S.COLS, i % S.COLS]
        k = trial[i]
        ax.plot(t * 1e3, real[k, :, i], color="tab:green", label="real")
        ax.plot(t * 1e3, before[k, :, i], color="tab:blue", label="sim, before calibration")
        ax.plot(t * 1e3, after[k, :, i], color="tab:orange", label="sim, after calibration")
        ax.set_title(f"taxel {i + 1} (row {i // S.COLS + 1}, col {i % S.COLS + 1})", fontsize=8)
        if i // S.COLS == 1:
            ax.set_xlabel("t [ms]")
    axes[0, 0].set_ylabel("normalised response")
    axes[1, 0].set_ylabel("normalised response")
    axes[0, 0].legend(fontsize=7, loc="upper right")
    fig.suptitle("Fig. 6.3: small-sphere indentations, rows 1–2")
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)
    return Path(path)
