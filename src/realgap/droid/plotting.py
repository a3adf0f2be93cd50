"""What every droid figure shares: the Agg backend and atomic PNG writes."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from realgap.io import atomic_path  # noqa: E402


def save(fig, path, dpi: int = 110):
    """Write the figure atomically (a failed run leaves the previous PNG); no file when path is None."""
    if path is not None:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi)
    return fig



def close(fig):
    plt.close(fig)
