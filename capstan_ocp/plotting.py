"""Pictures of the answers: the rod on its cylinder, a sweep, a fit.

Every function draws on a :class:`matplotlib.axes.Axes` that it is given, or on a new
:class:`matplotlib.figure.Figure` (not pyplot's), and returns the Axes: nothing here chooses
or changes the backend, so the same calls work in a script, on a server and in a notebook
(where the returned Axes' figure displays itself).

Geometry (docs/model.md): the cylinder of diameter ``d`` is centred at the origin; the rod's
centre line ``(x, y)`` runs from ``s = 0`` (load f0) to ``s = ell`` (driving force fl), and its
faces lie at ``+-1/2`` along ``d2 = (-sin theta, cos theta)``, the rod being one thickness
thick. The end loads pull along ``e0 = (-sin b, -cos b)`` and ``eL = (sin b, -cos b)`` with
``b = (pi - phi) / 2``; a concentrated contact force ``lambda2 (-mu d1 + d2)`` acts on the
rod's inner face at the joint's angle ``alpha`` on the cylinder.
"""
from __future__ import annotations

import math

import numpy as np

from .scene import SCALARS

__all__ = ["plot_solution", "plot_sweep", "plot_route", "rod_faces", "load_directions", "new_axes"]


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


def _draw_rod(ax, prof, color: str, **centre) -> tuple:
    """The rod between its two faces (filled, outlined) and its dotted centre line; the faces."""
    from matplotlib.collections import PolyCollection

    xi_, yi_, xo_, yo_ = rod_faces(prof)
    # A collection, not ax.fill: the limits come from the drawn points (_frame), and a patch's
    # limits would cost a Bezier evaluation per vertex.
    ax.add_collection(PolyCollection([np.column_stack([np.concatenate([xi_, xo_[::-1]]),
                                                       np.concatenate([yi_, yo_[::-1]])])],
                                     facecolors=color, alpha=0.25, linewidths=0), autolim=False)
    ax.plot(xi_, yi_, color=color, lw=0.8)
    ax.plot(xo_, yo_, color=color, lw=0.8)
    ax.plot(prof.x, prof.y, color=color, lw=0.6, ls=":", **centre)
    return xi_, yi_, xo_, yo_


def _frame(ax, pts: np.ndarray, extent: float) -> None:
    """Limits around every drawn point with a margin, equal aspect, lengths in thicknesses."""
    pad = 0.04 * extent + 1.0
    ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
    ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x / H")
    ax.set_ylabel("y / H")


# --- Labels placed where they overlap nothing ------------------------------------------------

def _boxes_overlap(a, b) -> np.ndarray:
    """Whether rectangles ``(x0, y0, x1, y1)`` share interior points: a (m, 4) against b (k, 4), shape (m, k)."""
    a, b = np.asarray(a, float).reshape(-1, 4), np.asarray(b, float).reshape(-1, 4)
    return ((a[:, None, 0] < b[None, :, 2]) & (b[None, :, 0] < a[:, None, 2])
            & (a[:, None, 1] < b[None, :, 3]) & (b[None, :, 1] < a[:, None, 3]))


def _box_hits_circles(boxes, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Whether rectangles (m, 4) meet discs (centres (k, 2), radii (k,)): shape (m, k).

    A rectangle meets a disc when its point nearest the centre (the centre clipped to the
    rectangle) is closer to the centre than the radius.
    """
    boxes = np.asarray(boxes, float).reshape(-1, 4)
    nx = np.clip(centres[None, :, 0], boxes[:, None, 0], boxes[:, None, 2])
    ny = np.clip(centres[None, :, 1], boxes[:, None, 1], boxes[:, None, 3])
    return np.hypot(nx - centres[None, :, 0], ny - centres[None, :, 1]) < radii[None, :]


def _box_hits_segments(boxes, P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Whether rectangles (m, 4) meet segments ``P[i] -> Q[i]`` (shapes (k, 2)): shape (m, k), by Liang-Barsky clipping.

    A point ``P + t (Q - P)``, ``0 <= t <= 1``, is in the rectangle when ``p_j t <= q_j`` on each of
    its four sides j (``p = -dx, q = Px - x0``; ``p = dx, q = x1 - Px``; the same in y); the segment
    meets the rectangle when the interval of t left is not empty.
    """
    boxes = np.asarray(boxes, float).reshape(-1, 4)
    d = (Q - P)[None, :, :]
    t0 = np.zeros((len(boxes), len(P)))
    t1 = np.ones_like(t0)
    out = np.zeros(t0.shape, dtype=bool)
    for p, q in ((-d[..., 0], P[None, :, 0] - boxes[:, None, 0]), (d[..., 0], boxes[:, None, 2] - P[None, :, 0]),
                 (-d[..., 1], P[None, :, 1] - boxes[:, None, 1]), (d[..., 1], boxes[:, None, 3] - P[None, :, 1])):
        p = np.broadcast_to(p, t0.shape)
        flat = p == 0
        out |= flat & (q < 0)
        r = q / np.where(flat, 1.0, p)
        t0 = np.where(~flat & (p < 0), np.maximum(t0, r), t0)
        t1 = np.where(~flat & (p > 0), np.minimum(t1, r), t1)
    return ~out & (t0 <= t1)


def _axes_box(a, renderer) -> tuple:
    """The pixels an Axes (an inset or a panel) covers at this draw, with room for its ticks and title."""
    from matplotlib.text import Text

    loc = a.get_axes_locator()
    pos = loc(a, renderer) if loc is not None else a.get_position()
    x0, y0, x1, y1 = pos.transformed(a.figure.transSubfigure).extents
    tick = renderer.points_to_pixels(18.0)
    top = Text.get_window_extent(a.title, renderer).height + renderer.points_to_pixels(6.0) if a.get_title() else 0.0
    return (x0 - tick, y0 - tick, x1 + 2.0, y1 + top)


class _LabelPlacer:
    """Put each label next to its point, where its box meets nothing drawn (the rule of plot_route).

    Run at every draw (from :class:`_Placer`), after the limits and the layout are final. For each label,
    in order, the candidate centres lie on rings around its anchor: the box's near edge at a distance
    ``r + 3 px + k h / 2`` (r the pulley's radius in pixels, h the text's height, k = 0, 1, ...), in the
    directions ``u(a0 + j 20 deg)``, j = 0, 1, -1, 2, -2, ..., where ``u(a0)`` is the outward direction
    from the centroid of the rod's centre line to the anchor. The first candidate whose box (with a
    1.5 px margin) lies inside the Axes and meets no other label, no tick label, no Axes listed in
    ``avoid``, no pulley disc and no drawn segment (the rod's faces, the force arrows) is taken. The
    long form of a label is tried within three text heights of its pulley only; then its short form
    (the pulley's index), anywhere in the Axes; when that too finds no room, the candidate with the
    fewest conflicts is taken. The same figure gives the same places: nothing here is random.
    """

    def __init__(self, ax, labels, anchors, radii, texts, segments, centroid, avoid=()):
        self.ax, self.labels, self.texts = ax, labels, texts
        self.anchors, self.radii = np.asarray(anchors, float).reshape(-1, 2), np.asarray(radii, float)
        self.P, self.Q = segments
        self.centroid, self.avoid = np.asarray(centroid, float), list(avoid)

    def place(self, renderer) -> None:
        from matplotlib.text import Text

        ax = self.ax
        T = ax.transData
        frame = np.array(ax.bbox.extents) + [2.0, 2.0, -2.0, -2.0]
        P, Q = T.transform(self.P), T.transform(self.Q)
        C = T.transform(self.anchors)
        R = np.abs(T.transform(self.anchors + np.column_stack([self.radii, 0 * self.radii]))[:, 0] - C[:, 0])
        middle = T.transform(self.centroid[None, :])[0]
        ticks = [lab for axis in (ax.xaxis, ax.yaxis) for t in axis.get_major_ticks()
                 if min(axis.get_view_interval()) <= t.get_loc() <= max(axis.get_view_interval())
                 for lab in (t.label1, t.label2) if lab.get_visible() and lab.get_text()]
        boxes = [tuple(t.get_window_extent(renderer).extents) for t in ticks]
        boxes += [_axes_box(a, renderer) for a in self.avoid if a.get_visible()]
        per_point = renderer.points_to_pixels(1.0)
        far = max(frame[2] - frame[0], frame[3] - frame[1])
        turns = np.radians(20.0 * np.array([0] + [s * j for j in range(1, 10) for s in (1, -1)]))
        for lab, c, r, texts in zip(self.labels, C, R, self.texts):
            out = c - middle
            a0 = math.atan2(out[1], out[0]) if np.hypot(*out) > 1e-9 else math.pi / 2
            u = np.column_stack([np.cos(a0 + turns), np.sin(a0 + turns)])
            best, found = None, None
            for i, text in enumerate(texts):
                lab.set_text(text)
                lab.xyann = (0.0, 0.0)
                ext = Text.get_window_extent(lab, renderer)
                w, h = ext.width, ext.height
                step = max(3.0, 0.5 * h)
                # The long form only near its pulley (within 3 of its heights); the short one anywhere.
                reach = 3.0 * h if i < len(texts) - 1 else far
                dist = r + 3.0 + step * np.arange(int(reach / step) + 1)
                along = (dist[:, None] + 0.5 * w * np.abs(u[None, :, 0]) + 0.5 * h * np.abs(u[None, :, 1]))
                centres = (c[None, None, :] + along[..., None] * u[None, :, :]).reshape(-1, 2)
                cand = np.column_stack([centres - [0.5 * w + 1.5, 0.5 * h + 1.5], centres + [0.5 * w + 1.5, 0.5 * h + 1.5]])
                keep = ((cand[:, 0] >= frame[0]) & (cand[:, 1] >= frame[1]) & (cand[:, 2] <= frame[2])
                        & (cand[:, 3] <= frame[3]))
                centres, cand = centres[keep], cand[keep]
                for lo in range(0, len(cand), 256):
                    part = cand[lo:lo + 256]
                    bad = (_boxes_overlap(part, boxes).sum(axis=1) + _box_hits_circles(part, C, R).sum(axis=1)
                           + _box_hits_segments(part, P, Q).sum(axis=1)) if len(boxes) else (
                        _box_hits_circles(part, C, R).sum(axis=1) + _box_hits_segments(part, P, Q).sum(axis=1))
                    free = np.flatnonzero(bad == 0)
                    if free.size:
                        k = lo + free[0]
                        found = (centres[k], tuple(cand[k]), text)
                        break
                    k = int(np.argmin(bad))
                    if best is None or bad[k] < best[0]:
                        best = (bad[k], centres[lo + k], tuple(part[k]), text)
                if found:
                    break
            if not found:  # no free room anywhere: the least crowded place
                found = (best[1], best[2], best[3]) if best else (c, tuple(ext.extents), texts[-1])
            centre, box, text = found
            lab.set_text(text)
            lab.xyann = tuple((centre - c) / per_point)
            boxes.append(box)
            # A label apart from its pulley (farther than half its height) gets a thin leader line to the
            # pulley's edge, which the later labels avoid too.
            gap = math.hypot(*(np.clip(c, box[:2], box[2:]) - c)) - r
            if lab.arrow_patch is not None:
                lab.arrow_patch.set_visible(gap > 0.5 * h)
                lab.arrow_patch.shrinkB = (r + 1.0) / per_point
                if gap > 0.5 * h:
                    P, Q = np.vstack([P, centre]), np.vstack([Q, c])


class _Placer(_LabelPlacer):
    """A :class:`_LabelPlacer` with an artist of the Axes that runs it: drawn just before the texts (zorder
    2.9 < 3), after the layout. The Artist class is made here, so that importing this module imports no
    matplotlib."""

    def __init__(self, *args, **kw):
        from matplotlib.artist import Artist

        super().__init__(*args, **kw)
        self.artist = type("_PlaceLabels", (Artist,), {"draw": lambda art, renderer: self.place(renderer)})()
        self.artist.set_zorder(2.9)
        self.artist.set_in_layout(False)


# --- Routes ----------------------------------------------------------------------------------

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
    xi_, yi_, xo_, yo_ = _draw_rod(ax, prof, color)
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
    sol : RouteSolution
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
    _frame(ax, np.concatenate([pts, pts.min(axis=0)[None, :] - room, pts.max(axis=0)[None, :] + room]),
           drawn["extent"])
    labels, texts = [], []
    for k, q in enumerate(sol.route.pulleys):
        full = _pulley_title(sol, k)
        labels.append(ax.annotate(full, q.center, xytext=(0.0, 0.0), textcoords="offset points", ha="center",
                                  va="center", fontsize=7, annotation_clip=False,
                                  arrowprops=dict(arrowstyle="-", color="0.45", lw=0.6, shrinkA=1.0)))
        labels[-1].set_in_layout(False)
        texts.append((str(k),) if zoom else (full, str(k)))
    placer = _Placer(ax, labels, [q.center for q in sol.route.pulleys], [q.d / 2 for q in sol.route.pulleys],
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


def load_directions(scene) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors ``e0, eL`` along which f0 pulls the end s = 0 and fl the end s = ell."""
    b = scene.tilt
    return np.array([-math.sin(b), -math.cos(b)]), np.array([math.sin(b), -math.cos(b)])


def _contact_mask(sol, s: np.ndarray) -> np.ndarray:
    if sol.regime == "arc":
        return (s >= sol.s_b - 1e-12) & (s <= sol.s_c + 1e-12)
    return np.zeros(s.shape, dtype=bool)


def _arrow_key(legend, orig_handle, xdescent, ydescent, width, height, fontsize):
    """A legend key drawn as an arrow, in the colour of the proxy patch (``HandlerPatch``'s patch_func)."""
    from matplotlib.patches import FancyArrow

    return FancyArrow(-xdescent, -ydescent + height / 2, width, 0.0, width=0.12 * height, head_width=0.7 * height,
                      head_length=0.45 * height, length_includes_head=True, color=orig_handle.get_facecolor())


def _rod_legend(ax, sol, forces: bool):
    """The key of the rod picture: cylinder, centre line, contact, load lines, the arrows (proxies)."""
    from matplotlib.legend_handler import HandlerPatch
    from matplotlib.patches import Patch

    wanted = ("cylinder", "centre line", "contact arc", "contact point")
    handles = [h for h in ax.get_lines() + ax.patches if h.get_label() in wanted]
    handles.sort(key=lambda h: wanted.index(h.get_label()))
    handler = {}
    if forces:
        lines = [h for h in ax.get_lines() if h.get_label() == "load line"][:1]
        loads = Patch(color="k", label="end loads f0, fl (length ~ force)")
        handles += lines + [loads]
        handler[loads] = HandlerPatch(patch_func=_arrow_key)
        if sol.lambdas:
            lam = Patch(color="tab:red", label="concentrated contact force" + ("s" if len(sol.lambdas) > 1 else ""))
            handles.append(lam)
            handler[lam] = HandlerPatch(patch_func=_arrow_key)
    return ax.legend(handles=handles, handler_map=handler, fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                     borderaxespad=0.0, frameon=False)


def plot_solution(sol, ax=None, forces: bool = True, p2: bool = False, color: str = "tab:blue", legend: bool = True):
    """Draw the rod over the cylinder, to scale.

    Parameters
    ----------
    sol : Solution
    ax : Axes or (Axes, Axes), optional
        Where to draw the rod (and, with ``p2=True``, the contact force along the rod).
        New Axes of a new Figure by default (constrained layout).
    forces : bool, optional
        Draw the end loads along their load lines and the concentrated contact forces
        ``lambda2 (-mu d1 + d2)`` as arrows, their lengths proportional to the forces.
    p2 : bool, optional
        Also draw the distributed contact force ``p2(s)`` (units of EA/H) against the material
        arclength in a second Axes, and the concentrated forces ``lambda`` (units of EA) as stems
        at their arclengths on a twin y axis of their own, at the right.
    color : str, optional
        Colour of the rod.
    legend : bool, optional
        A key beside the rod's Axes: cylinder, centre line, contact arc or point, load lines, the
        end-load arrows f0 and fl, the concentrated-force arrows.

    Returns
    -------
    Axes, or (Axes, Axes) with ``p2=True``
        The rod's Axes (equal aspect, in units of the rod's thickness), and the p2 Axes (with
        concentrated forces, the stems' axis is its twin: ``ax_p2.twinx()`` made it, sharing x).
    """
    if ax is None:
        ax = new_axes(1, 2, figsize=(11.5, 5.0), width_ratios=(1.3, 1.0)) if p2 else new_axes(figsize=(7.0, 6.4))
    ax_rod, ax_p2 = (ax[0], ax[1]) if p2 else (ax, None)
    prof, sc = sol.profile, sol.scene
    t = np.linspace(0.0, 2 * np.pi, 721)
    ax_rod.fill(sc.d / 2 * np.cos(t), sc.d / 2 * np.sin(t), color="0.85", zorder=0, label="cylinder")
    xi_, yi_, xo_, yo_ = _draw_rod(ax_rod, prof, color, label="centre line")
    on = _contact_mask(sol, prof.s)
    if on.any():
        ax_rod.plot(xi_[on], yi_[on], color="tab:red", lw=3, solid_capstyle="butt", label="contact arc")
    if sol.regime == "point":
        a = sol.alpha["a"]
        ax_rod.plot([sc.d / 2 * math.cos(a)], [sc.d / 2 * math.sin(a)], "o", color="tab:red", ms=6,
                    label="contact point")
    extent = max(float(np.ptp(prof.x)), float(np.ptp(prof.y)), sc.d)
    pts = [np.column_stack([prof.x, prof.y])]
    if forces:
        e0, eL = load_directions(sc)
        big = max([sol.f0, sol.fl, *sol.lambdas.values()])
        scale = 0.2 * extent / big
        for end, F, e in ((0, sol.f0, e0), (-1, sol.fl, eL)):
            base = np.array([prof.x[end], prof.y[end]])
            tip = base + scale * F * e
            ax_rod.plot(*np.column_stack([base - 0.15 * extent * e, base + 0.35 * extent * e]), color="0.5",
                        lw=0.6, ls="--", label="load line")
            ax_rod.annotate("", xy=tip, xytext=base, arrowprops=dict(arrowstyle="-|>", color="k", lw=1.2))
            pts.append(tip[None, :])
        for name, lam in sol.lambdas.items():
            alpha = sol.alpha[name]
            th = alpha - math.pi / 2
            d1, d2 = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
            base = sc.d / 2 * np.array([math.cos(alpha), math.sin(alpha)])
            tip = base + scale * lam * (-sc.mu * d1 + d2)
            ax_rod.annotate("", xy=tip, xytext=base, arrowprops=dict(arrowstyle="-|>", color="tab:red", lw=1.5))
            pts.append(tip[None, :])
    _frame(ax_rod, np.concatenate(pts + [np.array([[-sc.d / 2, -sc.d / 2], [sc.d / 2, sc.d / 2]])]), extent)
    geo = f"s_a = {sol.s_a:.4g}" if sol.regime == "point" else f"wrap = {math.degrees(sol.wrap):.4g} deg"
    ax_rod.set_title(f"f0 = {sol.f0:.4g}, d = {sc.d:.4g}, mu = {sc.mu:.4g}, phi = {math.degrees(sc.phi):.4g} deg: "
                     f"{sol.regime} contact\nfl/f0 = {sol.ratio:.6g}, {geo}", fontsize=9)
    if legend:
        _rod_legend(ax_rod, sol, forces)
    if ax_p2 is not None:
        _plot_p2(ax_p2, sol)
        return ax_rod, ax_p2
    return ax_rod


def _plot_p2(ax, sol) -> None:
    """p2(s) on ax (left axis, EA/H); the concentrated forces as stems on a twin axis (right, EA), zeros level."""
    prof = sol.profile
    red = "tab:red"
    ax.plot(prof.s, prof.p2, color=red, lw=1.2, label="p2, distributed (left axis)")
    ax.set_xlabel("s / H (material arclength)")
    ax.set_ylabel("distributed contact force p2 / (EA/H)", color=red)
    ax.tick_params(axis="y", colors=red)
    ax.set_xlim(prof.s[0], prof.s[-1])
    ax.set_title("contact force along the rod", fontsize=9)
    handles = list(ax.get_lines())
    if sol.lambdas:
        tw = ax.twinx()
        for name, lam in sol.lambdas.items():
            s_j = sol.s_a if name == "a" else (sol.s_b if name == "b" else sol.s_c)
            tw.plot([s_j, s_j], [0.0, lam], color="k", lw=1.5, label="lambda, concentrated (right axis)")
            tw.plot([s_j], [lam], "kv", ms=5)
            tw.annotate(f"lambda_{name} = {lam:.3g}", (s_j, lam), textcoords="offset points", xytext=(4, 4), fontsize=7)
        handles += tw.get_lines()[:1]
        tw.set_ylabel("concentrated contact force lambda / EA")
        # Both zeros at one height: the right axis from lo/hi of its top to its top.
        lo, hi = ax.get_ylim()
        top = 1.2 * max(sol.lambdas.values())
        tw.set_ylim(top * lo / hi if hi > 0 else -top, top)
    ax.legend(handles=handles, fontsize=7, loc="upper right")


#: Axis labels of the scene's parameters, with their units: forces in EA, lengths in rod thicknesses H.
AXIS_LABELS = {"f0": "f0 / EA", "d": "d / H", "ell": "ell / H", "xi": "xi = I / (A H^2)", "mu": "mu",
               "phi": "phi (deg)"}


def plot_sweep(res, y: str = "ratio", ax=None, classic: bool = True):
    """One column of a sweep against the swept parameter, with f0* and the classic capstan law.

    Parameters
    ----------
    res : SweepResult
        A cylinder's sweep or a route's (:class:`capstan_ocp.sweep_results.SweepResult`).
    y : str, optional
        A numeric column of the sweep's table (``res.columns``): ``"ratio"`` (fl/f0, the
        default), ``"wrap"`` (drawn in degrees, as every ``wrap<i>`` of a route), ``"s_b"``,
        ``"lambda_c"``, ..., on a route ``"s_b1"``, ``"tension_out0"``, ...
    ax : Axes, optional
    classic : bool, optional
        With ``y="ratio"``, the classic capstan law ``exp(mu phi)`` of each point (a route's
        ``exp(sum mu_i phi_i)``), dotted.

    Returns
    -------
    Axes
        One line per regime (``point``, ``arc``; a route's kinds, ``point+arc``), and a dashed
        vertical line at f0* (at each pulley's transition load on a route) when f0 is swept.
    """
    name = res.column_name(y) if y in res.columns or f"{y}0" in res.columns else y  # (one pulley: s_b is s_b0)
    if name not in res.columns or name in res.text_columns:
        numeric = [c for c in res.columns if c not in res.text_columns]
        raise ValueError(f"y must be a numeric column of the sweep table ({', '.join(numeric[:16])}, ...), got {y!r}")
    ax = new_axes(figsize=(8.0, 4.8)) if ax is None else ax
    rows = res.rows()
    x = res.column(res.vary, rows)
    vals = res.column(y, rows)
    if res.vary == "phi":
        x = np.degrees(x)
    if y.startswith("wrap"):
        vals = np.degrees(vals)
    plot = ax.semilogx if res.vary == "f0" else ax.plot
    regime = res.column("regime", rows)
    colours = {"point": "tab:blue", "arc": "tab:green"}
    # Colours by the regimes' sorted names, not by their order along the sweep (the same regime
    # keeps its colour whichever way a sweep runs), and a marker at each point: a regime met at
    # one point alone is a marker, not an invisible line.
    others = [kind for kind in sorted({r for r in regime if r}) if kind not in colours]
    for kind in sorted({r for r in regime if r}):
        part = np.where(regime == kind, vals, np.nan)
        if np.isfinite(part).any():
            colour = colours.get(kind, f"C{(others.index(kind) + 4) % 10}" if kind in others else None)
            plot(x, part, "-o", color=colour, lw=1.5, ms=2.5, label=f"{kind} contact" if kind in colours else kind)
    if y == "ratio" and classic:
        plot(x, res.column("classic", rows), ":", color="k", lw=1,
             label="classic capstan exp(mu phi)" if res.pulleys is None else "classic exp(sum mu phi)")
    if res.vary == "f0":
        stars = {"f0*": res.f0_star} if res.pulleys is None else {f"f0* of pulley {i}": v
                                                                   for i, v in res.transitions.items()}
        for k, (name, star) in enumerate(stars.items()):
            if star:
                ax.axvline(star, color="0.35", ls="--" if k % 2 == 0 else "-.", lw=1, label=f"{name} = {star:.4g}")
    ax.set_xlabel(AXIS_LABELS.get(res.vary, res.vary))
    ax.set_ylabel({"ratio": "fl / f0", "wrap": "wrap (deg)"}.get(y, f"{y} (deg)" if y.startswith("wrap") else y))
    sc = res.scene
    if res.pulleys is None:
        fixed = {k: getattr(sc, k) for k in SCALARS if k not in (res.vary, "phi")}
        ax.set_title(", ".join(f"{k} = {v:.4g}" for k, v in fixed.items())
                     + ("" if res.vary == "phi" else f", phi = {math.degrees(sc.phi):.4g} deg"), fontsize=9)
    else:
        ax.set_title(res.fixed().replace("=", " = "), fontsize=9)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)  # beside: hides no line
    return ax
