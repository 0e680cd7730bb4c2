"""Shared plotting helpers of the figure scripts (Agg backend, one PNG per figure)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import numpy as np  # noqa: E402

DIAMETERS = (1.0, 2.0, 5.0, 10.0)
COLORS = {1.0: "tab:purple", 2.0: "tab:blue", 5.0: "tab:green", 10.0: "tab:orange"}


def save(fig, out_dir, name: str) -> Path:
    """Write ``out_dir/name`` (PNG) and close the figure."""
    path = Path(out_dir) / name
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    return path


def loads(lo: float, hi: float, n: int, quick: bool) -> np.ndarray:
    """Log-spaced loads (8 of them in a quick run)."""
    return np.geomspace(lo, hi, 8 if quick else n)


def mark_transition(ax, f_star: float, y: float, **kw):
    """The transition force as a hollow star (the paper's symbol for the elastica's f0*)."""
    ax.plot([f_star], [y], marker="*", ms=13, mfc="white", clip_on=False, zorder=5, **kw)
