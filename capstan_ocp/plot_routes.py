"""The picture of a route: the rod over its pulleys, to scale, each pulley labelled where its label
overlaps nothing (:mod:`capstan_ocp.label_placer`), and with ``zoom`` a close-up of each pulley."""
from __future__ import annotations

import math

import numpy as np

from .label_placer import Placer
from .plot_parts import draw_rod, frame

__all__ = ["plot_route"]


def _route_extent(sol, line: dict) -> tuple[np.ndarray, float]:
    """The points a route picture must show (the rod and the pulleys) and its largest extent."""
    pts = [np.column_stack([line["x"], line["y"]])]
    for q in sol.route.pulleys:
        pts.append(np.asarray(q.center)[None, :] + np.array([[-q.d / 2, -q.d / 2], [q.d / 2, q.d / 2]]))
    pts = np.concatenate(pts)
    return pts, max(float(np.ptp(pts[:, 0])), float(np.ptp(pts[:, 1])), 1.0)


def _draw_route(ax, sol, line: dict, forces: bool, color: str) -> dict:
    """The pulleys, the rod (centre ``line``: sol.centre_line()), its contacts and (with ``forces``) the force
    arrows; what was drawn."""
    from types import SimpleNamespace

    from matplotlib.patches import Circle

    prof = SimpleNamespace(x=line["x"], y=line["y"], theta=line["th"])
    v = sol.values
    for q in sol.route.pulleys:
        ax.add_patch(Circle(q.center, q.d / 2, color="0.85", zorder=0, label="pulley"))
    xi_, yi_, xo_, yo_ = draw_rod(ax, prof, color)
    pts = [np.column_stack([line["x"], line["y"]])]
    arrows = []
    for c, q in zip(sol.contacts, sol.route.pulleys):
        if c.kind == "arc":
            on = (line["s"] >= c.s_b - 1e-12) & (line["s"] <= c.s_c + 1e-12)
            fx, fy = (xi_, yi_) if q.sigma > 0 else (xo_, yo_)
            ax.plot(fx[on], fy[on], color="tab:red", lw=3, solid_capstyle="butt", label="contact arc")
        for name, lam in c.lambdas.items():
            alpha = float(v[f"{name}.alpha"][0])
            base = np.asarray(q.center) + q.d / 2 * np.array([math.cos(alpha), math.sin(alpha)])
            if c.kind == "point":
                ax.plot(*base, "o", color="tab:red", ms=5, label="contact point")
            th = alpha - q.sigma * math.pi / 2
            d1, d2 = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
            arrows.append((base, lam * (-q.mu * d1 + q.sigma * d2), "tab:red"))
    extent = max(float(np.ptp(line["x"])), float(np.ptp(line["y"])), 1.0)
    drawn = []
    if forces:
        for k, F, e in ((0, sol.f0, sol.route.pull0), (-1, sol.fl, sol.route.pullL)):
            arrows.append((np.array([line["x"][k], line["y"][k]]), F * np.asarray(e), "k"))
        big = max(float(np.hypot(*f)) for _, f, _ in arrows)
        for base, f, col in arrows:
            tip = base + 0.15 * extent / big * f
            ax.annotate("", xy=tip, xytext=base, arrowprops=dict(arrowstyle="-|>", color=col, lw=1.3))
            pts.append(tip[None, :])
            drawn.append((base, tip))
    # The faces as segments, at most about 600 to a face (the rule tests boxes against them).
    segs = []
    for fx, fy in ((xi_, yi_), (xo_, yo_)):
        k = max(1, len(fx) // 600)
        f = np.column_stack([fx, fy])[np.r_[0:len(fx):k, len(fx) - 1]]
        segs.append((f[:-1], f[1:]))
    segs += [(b[None, :], e[None, :]) for b, e in drawn]
    segments = (np.concatenate([s[0] for s in segs]), np.concatenate([s[1] for s in segs]))
    return dict(points=np.concatenate(pts), extent=extent, segments=segments,
                centroid=np.array([line["x"].mean(), line["y"].mean()]))


def _pulley_title(sol, k: int) -> str:
    c, q = sol.contacts[k], sol.route.pulleys[k]
    kind = f"arc, wrap {math.degrees(c.wrap):.3g} deg" if c.kind == "arc" else (
        "not touched" if c.kind == "none" else f"{c.kind} contact")
    return f"{k}: {q.side}, mu = {q.mu:.3g}\n{kind}"


def _close_up(ax, sol, line: dict, k: int, color: str) -> None:
    """Pulley k of the route, 3.2 diameters across: the rod, its contact, the pulley's description above."""
    from matplotlib.ticker import MaxNLocator

    q = sol.route.pulleys[k]
    _draw_route(ax, sol, line, False, color)
    ax.set_xlim(q.center[0] - 1.6 * q.d, q.center[0] + 1.6 * q.d)
    ax.set_ylim(q.center[1] - 1.6 * q.d, q.center[1] + 1.6 * q.d)
    ax.set_aspect("equal")
    ax.set_title(_pulley_title(sol, k), fontsize=7)
    ax.tick_params(labelsize=6)
    ax.xaxis.set_major_locator(MaxNLocator(3))
    ax.yaxis.set_major_locator(MaxNLocator(3))


def _route_axes(sol, line: dict, zoom: bool):
    """A new Figure sized to the route: its overview Axes, and a grid of close-ups (one per pulley) below."""
    from matplotlib.figure import Figure

    pts, extent = _route_extent(sol, line)
    pad = 2 * (0.04 * extent + 1.0)
    aspect = (np.ptp(pts[:, 1]) + pad) / (np.ptp(pts[:, 0]) + pad)
    top = float(np.clip(7.0 * aspect, 2.4, 7.0))
    n = len(sol.route.pulleys)
    if not zoom:
        fig = Figure(figsize=(8.0, top + 1.2), layout="constrained")
        return fig.subplots(), []
    ncols = min(n, 4)
    nrows = -(-n // ncols)
    fig = Figure(figsize=(8.0, top + 1.2 + 2.4 * nrows), layout="constrained")
    gs = fig.add_gridspec(1 + nrows, ncols, height_ratios=[top + 0.6] + [2.4] * nrows)
    return fig.add_subplot(gs[0, :]), [fig.add_subplot(gs[1 + k // ncols, k % ncols]) for k in range(n)]


def plot_route(sol, ax=None, forces: bool = True, color: str = "tab:blue", zoom: bool = False):
    """Draw a rod over its route of pulleys, to scale, and (with ``zoom``) a close-up of each pulley.

    Each pulley is a grey disc of its diameter; the rod's faces are one thickness apart; arcs of
    contact are red on the face toward their pulley (``-d2`` on the rod's right, ``+d2`` on its
    left), point contacts are red dots. Each pulley carries a label (index, side, mu, contact; the
    index alone with ``zoom``, where each close-up's title says the rest), placed where its box
    meets no other label, tick label, pulley, force arrow or face of the rod: the first free place
    on rings around the pulley, searched from the outward direction (from the centroid of the rod's
    centre line to the pulley) turning by 20 degrees either way, and farther out ring by ring.
    The rule runs each time the figure is drawn, after the layout.

    Parameters
    ----------
    sol : Solution
    ax : Axes, or (Axes, sequence of Axes) with ``zoom``, optional
        Where to draw the route; with ``zoom``, also the Axes of the close-ups, one per pulley
        (for instance insets of the first: ``ax.inset_axes(...)``; labels avoid them). By default
        a new Figure sized to the route, with the close-ups in a grid below the route.
    forces : bool, optional
        The end loads along ``pull0`` and ``pullL`` and the concentrated contact forces
        ``lambda2 (-mu d1 + sigma d2)``, as arrows proportional to the forces.
    color : str, optional
    zoom : bool, optional
        Also draw each pulley close up, 3.2 diameters across (the rod to scale, its contact).

    Returns
    -------
    Axes, or (Axes, list of Axes) with ``zoom``
        The route's Axes (equal aspect, lengths in thicknesses), and the close-ups.
    """
    n = len(sol.route.pulleys)
    line = sol.centre_line()
    if ax is None:
        ax, close = _route_axes(sol, line, zoom)
    elif zoom:
        try:
            ax, close = ax
            close = list(close)
        except (TypeError, ValueError):
            raise ValueError(f"with zoom=True, ax must be (Axes, a sequence of {n} Axes), got {ax!r}") from None
        if len(close) != n:
            raise ValueError(f"with zoom=True, ax must be (Axes, a sequence of {n} Axes): one close-up per pulley, "
                             f"got {len(close)}")
    else:
        close = []
    drawn = _draw_route(ax, sol, line, forces, color)
    pts = np.concatenate([drawn["points"], _route_extent(sol, line)[0]])
    # Room for the labels around the route: about two lines of text (0.4 in; 0.25 in for the index
    # alone), in data units at the Axes' present size (equal aspect: the longer side sets the scale).
    fig = ax.get_figure(root=True)
    box = ax.get_position()
    w_in, h_in = box.width * fig.get_figwidth(), box.height * fig.get_figheight()
    pad = 0.04 * drawn["extent"] + 1.0
    per_in = max((np.ptp(pts[:, 0]) + 2 * pad) / w_in, (np.ptp(pts[:, 1]) + 2 * pad) / h_in)
    room = (0.25 if zoom else 0.4) * per_in
    frame(ax, np.concatenate([pts, pts.min(axis=0)[None, :] - room, pts.max(axis=0)[None, :] + room]),
           drawn["extent"])
    labels, texts = [], []
    for k, q in enumerate(sol.route.pulleys):
        full = _pulley_title(sol, k)
        labels.append(ax.annotate(full, q.center, xytext=(0.0, 0.0), textcoords="offset points", ha="center",
                                  va="center", fontsize=7, annotation_clip=False,
                                  arrowprops=dict(arrowstyle="-", color="0.45", lw=0.6, shrinkA=1.0)))
        labels[-1].set_in_layout(False)
        texts.append((str(k),) if zoom else (full, str(k)))
    placer = Placer(ax, labels, [q.center for q in sol.route.pulleys], [q.d / 2 for q in sol.route.pulleys],
                     texts, drawn["segments"], drawn["centroid"], avoid=[a for a in close if a.figure is ax.figure])
    ax.add_artist(placer.artist)
    kinds = ", ".join(sol.kinds) if n <= 4 else ", ".join(f"{sol.kinds.count(k)} {k}" for k in ("arc", "point", "none")
                                                           if sol.kinds.count(k))
    # The arrows' key in words (a legend beside the Axes would take the close-ups' room).
    key = ("\narrows: end loads f0, fl (black), concentrated contact forces (red); lengths ~ force"
           if forces else "")
    ax.set_title(f"f0 = {sol.f0:.4g}, xi = {sol.xi:.4g}: fl/f0 = {sol.ratio:.6g} "
                 f"(string law exp(sum mu phi) = {sol.classic:.4g})\ncontacts: {kinds}{key}", fontsize=9)
    for k, a in enumerate(close):
        _close_up(a, sol, line, k, color)
    return (ax, close) if zoom else ax
