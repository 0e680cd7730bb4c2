"""Shared plotting helpers of the figure scripts (one PNG per figure).

The figures are :class:`matplotlib.figure.Figure` objects, not pyplot's: drawing them neither
needs nor changes the backend of the process (a notebook keeps its own).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure


def subplots(nrows: int = 1, ncols: int = 1, *, figsize=(7, 4.8), layout=None, **kw):
    """A new Figure and its Axes, as ``pyplot.subplots`` gives them, without pyplot (``layout``: Figure's)."""
    fig = Figure(figsize=figsize, layout=layout)
    return fig, fig.subplots(nrows, ncols, **kw)

DIAMETERS = (1.0, 2.0, 5.0, 10.0)
COLORS = {1.0: "tab:purple", 2.0: "tab:blue", 5.0: "tab:green", 10.0: "tab:orange"}


def save(fig, out_dir, name: str) -> Path:
    """Write ``out_dir/name`` (PNG) and close the figure."""
    path = Path(out_dir) / name
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    return path


def loads(lo: float, hi: float, n: int, quick: bool) -> np.ndarray:
    """Log-spaced loads (8 of them in a quick run)."""
    return np.geomspace(lo, hi, 8 if quick else n)


def mark_transition(ax, f_star: float, y: float, **kw):
    """The transition force as a hollow star (the paper's symbol for the elastica's f0*)."""
    ax.plot([f_star], [y], marker="*", ms=13, mfc="white", clip_on=False, zorder=5, **kw)
