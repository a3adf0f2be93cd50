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


def fig_6_4(held, sim: np.ndarray, real: np.ndarray, sim_encoder, real_encoder, path: Path) -> Path:
    """One held-out indentation per indenter at its peak: the 12 × 6 real and simulated frames and
    their 16-d latents (real encoder for reality, sim encoder for the simulation), each pair
    scaled to [0, 1] by its joint minimum and maximum (as the thesis's figure)."""
    from realgap.tactile import encoders as enc

    kinds = list(dict.fromkeys(held.indenters))
    fig, axes = plt.subplots(len(kinds), 4, figsize=(9, 2.6 * len(kinds)),
                             gridspec_kw={"width_ratios": [3, 3, 1, 1]}, squeeze=False)
    for row, kind in enumerate(kinds):
        k = held.indenters.index(kind)
        t = int(np.argmax(real[k].sum(axis=1)))
        fr, fs = real[k, t], sim[k, t]
        zr, zs = enc.encode(real_encoder, fr[None])[0], enc.encode(sim_encoder, fs[None])[0]
        for col, (img, title) in enumerate(((fr.reshape(S.ROWS, S.COLS), "real"), (fs.reshape(S.ROWS, S.COLS), "sim"),
                                            (zr[:, None], "latent real"), (zs[:, None], "latent sim"))):
            pair = (fr, fs) if col < 2 else (zr, zs)
            lo, hi = min(a.min() for a in pair), max(a.max() for a in pair)
            axes[row, col].imshow((img - lo) / max(hi - lo, 1e-12), vmin=0, vmax=1, cmap="viridis", aspect="auto")
            axes[row, col].set_xticks([])
            axes[row, col].set_yticks([])
            axes[row, col].set_title(f"{kind}: {title}" if col == 0 else title, fontsize=8)
    fig.suptitle("Fig. 6.4: held-out indentations, raw frames and latents")
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)
    return Path(path)
