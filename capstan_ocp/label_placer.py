"""Labels placed where they overlap nothing: the rule of the route picture (:func:`capstan_ocp.plot_routes.plot_route`),
run at every draw, after the layout (:class:`LabelPlacer`, :class:`Placer`)."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["LabelPlacer", "Placer"]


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


class LabelPlacer:
    """Put each label next to its point, where its box meets nothing drawn (the rule of plot_route).

    Run at every draw (from :class:`Placer`), after the limits and the layout are final. For each label,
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


class Placer(LabelPlacer):
    """A :class:`LabelPlacer` with an artist of the Axes that runs it: drawn just before the texts (zorder
    2.9 < 3), after the layout. The Artist class is made here, so that importing this module imports no
    matplotlib."""

    def __init__(self, *args, **kw):
        from matplotlib.artist import Artist

        super().__init__(*args, **kw)
        self.artist = type("_PlaceLabels", (Artist,), {"draw": lambda art, renderer: self.place(renderer)})()
        self.artist.set_zorder(2.9)
        self.artist.set_in_layout(False)
