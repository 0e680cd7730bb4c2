"""What every picture of the package draws with: a new Axes without pyplot, the rod between its
two faces, and the frame of a picture to scale (:mod:`capstan_ocp.plotting`, :mod:`capstan_ocp.plot_routes`,
:mod:`capstan_ocp.plot_sweeps`).

Every picture draws on a :class:`matplotlib.axes.Axes` that it is given, or on a new
:class:`matplotlib.figure.Figure` (not pyplot's, :func:`new_axes`): nothing chooses or changes
the backend, so the same calls work in a script, on a server and in a notebook.
"""
from __future__ import annotations

import numpy as np

__all__ = ["new_axes", "rod_faces", "draw_rod", "frame"]


def new_axes(nrows: int = 1, ncols: int = 1, figsize=(6.4, 4.8), **kw):
    """A new Figure's Axes, as ``pyplot.subplots`` gives them, without pyplot.

    The Figure uses matplotlib's constrained layout, so that axis labels, legends and
    neighbouring panels do not overlap.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig.subplots(nrows, ncols, **kw)


def rod_faces(profile) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The rod's two faces ``r -+ d2 / 2``: ``(x_inner, y_inner, x_outer, y_outer)``.

    The inner face is the one toward ``-d2``, the side that touches the cylinder
    (in contact ``theta = alpha - pi/2``, so ``-d2`` points to the cylinder's axis).
    """
    nx, ny = -np.sin(profile.theta), np.cos(profile.theta)
    return (profile.x - 0.5 * nx, profile.y - 0.5 * ny, profile.x + 0.5 * nx, profile.y + 0.5 * ny)


def draw_rod(ax, prof, color: str, **centre) -> tuple:
    """The rod between its two faces (filled, outlined) and its dotted centre line; the faces."""
    from matplotlib.collections import PolyCollection

    xi_, yi_, xo_, yo_ = rod_faces(prof)
    # A collection, not ax.fill: the limits come from the drawn points (frame), and a patch's
    # limits would cost a Bezier evaluation per vertex.
    ax.add_collection(PolyCollection([np.column_stack([np.concatenate([xi_, xo_[::-1]]),
                                                       np.concatenate([yi_, yo_[::-1]])])],
                                     facecolors=color, alpha=0.25, linewidths=0), autolim=False)
    ax.plot(xi_, yi_, color=color, lw=0.8)
    ax.plot(xo_, yo_, color=color, lw=0.8)
    ax.plot(prof.x, prof.y, color=color, lw=0.6, ls=":", **centre)
    return xi_, yi_, xo_, yo_


def frame(ax, pts: np.ndarray, extent: float) -> None:
    """Limits around every drawn point with a margin, equal aspect, lengths in thicknesses."""
    pad = 0.04 * extent + 1.0
    ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
    ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x / H")
    ax.set_ylabel("y / H")
