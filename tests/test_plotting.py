"""Pictures of the answers: the drawn rod is the profile, to scale, outside the cylinder, on any backend."""
import math
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure

import capstan_ocp as co
from capstan_ocp.plot_parts import rod_faces
from capstan_ocp.plotting import load_directions

SCENES = [dict(f0=2e-3, d=5.0, mu=0.35), dict(f0=2e-2, d=5.0, mu=0.35), dict(f0=2e-2, d=5.0, mu=0.0),
          dict(f0=0.03, d=5.0, mu=0.35, phi=math.radians(120)), dict(f0=1e-3, d=250.0, mu=0.15, ell=3480.0)]


def _lines(ax):
    return [ln for ln in ax.get_lines()]


@pytest.mark.parametrize("scene", SCENES, ids=lambda s: ",".join(f"{k}={v:g}" for k, v in s.items()))
def test_drawn_rod_is_the_profile_and_outside_the_cylinder(solve_cached, scene):
    sol = co.solve(**scene)
    ax = sol.plot()
    p = sol.profile
    lines = _lines(ax)
    centre = [ln for ln in lines if ln.get_label() == "centre line"]
    assert len(centre) == 1
    x, y = centre[0].get_data()
    assert np.array_equal(x, p.x) and np.array_equal(y, p.y)  # the drawn centre line is the profile's
    xi_, yi_, xo_, yo_ = rod_faces(p)
    drawn = {(round(a, 12), round(b, 12)) for ln in lines for a, b in zip(*ln.get_data())}
    for fx, fy in ((xi_, yi_), (xo_, yo_)):
        assert all((round(a, 12), round(b, 12)) in drawn for a, b in zip(fx, fy))
    # Faces are half a thickness from the centre line, along d2.
    assert np.allclose(np.hypot(xo_ - xi_, yo_ - yi_), 1.0, atol=1e-12)
    # No drawn point of the rod (faces, centre line, contact) lies inside the cylinder of radius d/2.
    rod = [ln for ln in lines if ln.get_label() in ("centre line", "contact arc", "contact point")
           or ln.get_color() == "tab:blue"]
    assert len(rod) >= 3  # both faces and the centre line
    radius = min(np.min(np.hypot(*ln.get_data())) for ln in rod)
    assert radius >= sol.scene.d / 2 - 1e-9 * sol.scene.d
    # To scale: equal aspect, and the whole rod inside the view.
    assert ax.get_aspect() == 1.0
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 < p.x.min() and p.x.max() < x1 and y0 < p.y.min() and p.y.max() < y1


def test_contact_is_highlighted_and_forces_are_arrows(solve_cached):
    arc = solve_cached(2e-2, 5.0, 0.35)
    ax = arc.plot()
    on = [ln for ln in _lines(ax) if ln.get_label() == "contact arc"][0]
    r = np.hypot(*on.get_data())
    assert np.allclose(r, arc.scene.d / 2, atol=1e-9)  # the inner face on the cylinder, from s_b to s_c
    arrows = ax.texts  # annotate() arrows
    assert len(arrows) == 2 + len(arc.lambdas)  # f0, fl and each concentrated force
    # The end-load arrows point along the load lines e0, eL, with lengths in the ratio fl/f0.
    e0, eL = load_directions(arc.scene)
    (b0, t0), (bL, tL) = [(np.array(a.xyann), np.array(a.xy)) for a in arrows[:2]]
    v0, vL = t0 - b0, tL - bL
    assert np.allclose(v0 / np.linalg.norm(v0), e0) and np.allclose(vL / np.linalg.norm(vL), eL)
    assert math.isclose(np.linalg.norm(vL) / np.linalg.norm(v0), arc.ratio, rel_tol=1e-12)
    point = solve_cached(2e-3, 5.0, 0.35)
    ax = point.plot(forces=False)
    assert not ax.texts
    (px,), (py,) = [ln for ln in _lines(ax) if ln.get_label() == "contact point"][0].get_data()
    assert math.isclose(math.atan2(py, px), point.alpha["a"], abs_tol=1e-12)


def test_p2_axes_and_given_axes(solve_cached):
    sol = solve_cached(2e-2, 5.0, 0.35)
    ax_rod, ax_p2 = sol.plot(p2=True)
    (line,) = [ln for ln in ax_p2.get_lines() if ln.get_label() == "p2, distributed (left axis)"]
    assert np.array_equal(line.get_xdata(), sol.profile.s) and np.array_equal(line.get_ydata(), sol.profile.p2)
    fig = Figure()
    mine = fig.subplots()
    assert sol.plot(ax=mine) is mine


def test_sweep_and_fit_plots(tmp_path):
    res = co.sweep(np.geomspace(1e-3, 5e-2, 8), 5.0, 0.35, error=False)
    ax = res.plot()
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert "classic capstan exp(mu phi)" in labels and any(lab.startswith("f0* =") for lab in labels)
    star = [ln for ln in ax.get_lines() if ln.get_label().startswith("f0* =")][0]
    assert math.isclose(star.get_xdata()[0], res.f0_star, rel_tol=1e-15)
    classic = [ln for ln in ax.get_lines() if ln.get_label() == "classic capstan exp(mu phi)"][0]
    assert np.allclose(classic.get_ydata(), math.exp(0.35 * math.pi))
    drawn = np.concatenate([ln.get_ydata() for ln in ax.get_lines() if ln.get_label().endswith("contact")])
    assert np.allclose(np.sort(drawn[np.isfinite(drawn)]), np.sort(res.ratio))
    ax = res.plot(y="wrap")
    assert ax.get_ylabel() == "wrap (deg)"
    with pytest.raises(ValueError, match="y must be"):
        res.plot(y="regime")
    f0 = np.array([5e-3, 1e-2, 2e-2])
    fit = co.fit_friction(f0, np.array([co.solve(f, 5.0, 0.35).fl for f in f0]), 5.0, mu0=0.3)
    ax = fit.plot()
    (data,) = [ln for ln in ax.get_lines() if ln.get_label() == "data"]
    assert np.allclose(data.get_ydata(), fit.fl / fit.f0)


def test_a_sweep_along_d_marks_where_the_contact_changes():
    """Along another parameter than f0 the plot marks each crossing v* (SweepResult.crossings)."""
    res = co.sweep(np.geomspace(1.0, 3.0, 5), vary="d", mu=0.35, f0=0.02, error=False)
    (c,) = res.crossings
    marks = [ln for ln in res.plot().get_lines() if ln.get_label().startswith("d* =")]
    assert len(marks) == 1 and math.isclose(marks[0].get_xdata()[0], c.value, rel_tol=1e-15)
    assert "point to arc" in marks[0].get_label()


def test_a_crossing_along_phi_is_marked_and_labelled_in_degrees():
    """phi's axis is in degrees: so is the crossing's mark and its label (the summary gives both)."""
    res = co.sweep(np.radians([150.0, 179.0, 185.0]), 5.0, 0.35, vary="phi", f0=0.0035, error=False)
    (c,) = res.crossings
    (mark,) = [ln for ln in res.plot().get_lines() if ln.get_label().startswith("phi* =")]
    assert math.isclose(mark.get_xdata()[0], math.degrees(c.value), rel_tol=1e-15)
    assert f"phi* = {math.degrees(c.value):.4g} deg" in mark.get_label()
    (line,) = [ln for ln in repr(res).splitlines() if ln.strip().startswith("phi*")]
    assert " rad (" in line and " deg)" in line, line


def test_plots_leave_the_backend_alone(tmp_path):
    code = """
import matplotlib
matplotlib.use("svg")
import capstan_ocp as co
ax = co.solve(0.02, 5, 0.35).plot(p2=True)[0]
ax.figure.savefig(%r)
assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
""" % str(tmp_path / "rod.png")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "rod.png").read_bytes()[:4] == b"\x89PNG"


# --- Pictures people can read (issue 25, item 7): the drawn geometry, measured in pixels -----------

from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from problems.routes import BELT, BELT_ELL, SERPENTINE, SERPENTINE_ELL  # noqa: E402
from capstan_ocp.routes import Pulley, Route  # noqa: E402


def _serpentine(n):
    """n pulleys 14 thicknesses apart, on the rod's right and left in turn (the serpentine, extended)."""
    ps = [Pulley((14.0 * i, 0.0 if i % 2 == 0 else -10.0), 5.0, 0.3, "right" if i % 2 == 0 else "left")
          for i in range(n)]
    return Route(ps, pull0=(0.0, -1.0), pullL=(0.0, -1.0) if n % 2 else (0.0, 1.0))


ROUTES = {2: (BELT, BELT_ELL), 3: (SERPENTINE, SERPENTINE_ELL), 12: (_serpentine(12), 14.0 * 11 + 100)}


@pytest.fixture(scope="module")
def routes():
    return {n: co.solve_route(2e-2, r, ell=ell) for n, (r, ell) in ROUTES.items()}


def _render(fig):
    """Draw the figure on an Agg canvas (a Figure alone has the base canvas, which draws nothing); the renderer."""
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _drawn_ticklabels(axis):
    """The tick labels an axis draws: those of its major ticks inside the view (the others are not drawn)."""
    lo, hi = sorted(axis.get_view_interval())
    tol = 1e-9 * max(abs(lo), abs(hi), 1.0)
    return [lab for t in axis.get_major_ticks() if lo - tol <= t.get_loc() <= hi + tol
            for lab in (t.label1, t.label2) if lab.get_visible()]


def _texts(fig):
    """Every visible, non-empty Text drawn: titles, axis labels, tick labels, legend entries, annotations."""
    out = list(fig.texts)
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        out += list(ax.texts) + [ax.title, ax.xaxis.label, ax.yaxis.label]
        for axis in (ax.xaxis, ax.yaxis):
            if axis.get_visible():
                out += _drawn_ticklabels(axis) + [axis.get_offset_text()]
        if ax.get_legend() is not None:
            out += list(ax.get_legend().get_texts())
    return [t for t in out if t.get_visible() and t.get_text().strip()]


def _box(t, renderer):
    """A text's own box (an annotation's arrow left out), in pixels."""
    return Text.get_window_extent(t, renderer)


def _meet(a, b, tol=0.5):
    return a.x0 < b.x1 - tol and b.x0 < a.x1 - tol and a.y0 < b.y1 - tol and b.y0 < a.y1 - tol


def _overlapping_texts(fig, renderer):
    boxes = [(t.get_text(), _box(t, renderer)) for t in _texts(fig)]
    return [(a, b) for i, (a, ba) in enumerate(boxes) for b, bb in boxes[i + 1:] if _meet(ba, bb)]


def _pulley_discs(ax):
    """Centre and radius (pixels) of each pulley drawn: the grey patches of the route's Axes."""
    out = []
    for p in ax.patches:
        if np.allclose(p.get_facecolor()[:3], (0.85, 0.85, 0.85)):
            e = p.get_window_extent()
            out.append(((e.x0 + e.x1) / 2, (e.y0 + e.y1) / 2, e.width / 2))
    return out


def _box_meets_disc(b, disc):
    cx, cy, r = disc
    return math.hypot(min(max(cx, b.x0), b.x1) - cx, min(max(cy, b.y0), b.y1) - cy) < r


def _rod_points(ax, sol):
    """The rod's two faces in pixels, sampled every half pixel along each drawn segment."""
    line = sol.centre_line()
    faces = rod_faces(type("P", (), dict(x=line["x"], y=line["y"], theta=line["th"]))())
    pts = []
    for fx, fy in (faces[:2], faces[2:]):
        px = ax.transData.transform(np.column_stack([fx, fy]))
        for a, b in zip(px[:-1], px[1:]):
            k = max(2, int(np.hypot(*(b - a)) / 0.5) + 1)
            pts.append(a + np.linspace(0, 1, k)[:, None] * (b - a))
    return np.concatenate(pts)


def _pulley_labels(ax, sol):
    """The labels of the pulleys: the annotations whose text starts with the pulley's index."""
    n = len(sol.route.pulleys)
    return [t for t in ax.texts if t.get_text() and t.get_text().split(":")[0].strip() in {str(k) for k in range(n)}]


@pytest.mark.parametrize("zoom", [False, True], ids=["overview", "zoom"])
@pytest.mark.parametrize("n", sorted(ROUTES))
def test_route_labels_overlap_nothing(routes, n, zoom):
    """On 2, 3 and 12 pulleys: no two texts of the figure overlap (tick labels included), and each pulley's
    label lies inside the Axes, off every pulley disc and off both faces of the rod."""
    sol = routes[n]
    out = sol.plot(zoom=zoom)
    ax = out[0] if zoom else out
    renderer = _render(ax.figure)
    assert not _overlapping_texts(ax.figure, renderer)
    labels = _pulley_labels(ax, sol)
    assert sorted(t.get_text().split(":")[0] for t in labels) == sorted(str(k) for k in range(n))
    discs = _pulley_discs(ax)
    assert len(discs) == n
    rod = _rod_points(ax, sol)
    frame = ax.get_window_extent(renderer)
    for t in labels:
        b = _box(t, renderer)
        assert frame.x0 <= b.x0 and b.x1 <= frame.x1 and frame.y0 <= b.y0 and b.y1 <= frame.y1, t.get_text()
        assert not any(_box_meets_disc(b, d) for d in discs), t.get_text()
        inside = (rod[:, 0] > b.x0) & (rod[:, 0] < b.x1) & (rod[:, 1] > b.y0) & (rod[:, 1] < b.y1)
        assert not inside.any(), t.get_text()


@pytest.mark.parametrize("n", sorted(ROUTES))
def test_route_zoom_shows_each_pulley_close_up(routes, n):
    """plot(zoom=True): one close-up per pulley, titled with its index, side and mu, in which the pulley is
    large (its diameter at least a fifth of the close-up's width) and the route's contact is drawn."""
    sol = routes[n]
    ax, close = sol.plot(zoom=True)
    renderer = _render(ax.figure)
    assert len(close) == n
    for k, (c, q) in enumerate(zip(close, sol.route.pulleys)):
        assert c.get_title().startswith(f"{k}: {q.side}, mu = {q.mu:.3g}")
        (x0, x1), (y0, y1) = c.get_xlim(), c.get_ylim()
        assert x0 < q.center[0] < x1 and y0 < q.center[1] < y1
        width = c.get_window_extent(renderer).width
        disc = [d for d in _pulley_discs(c) if c.bbox.contains(d[0], d[1])]
        assert disc and 2 * max(d[2] for d in disc) >= width / 5
        if sol.contacts[k].kind == "arc":
            assert any(ln.get_color() == "tab:red" for ln in c.get_lines())


def test_route_zoom_into_given_axes(routes):
    """The close-ups may be insets of the route's own Axes (as figures/routes.png draws them): labels avoid them."""
    sol = routes[2]
    fig = Figure(figsize=(6, 8))
    ax = fig.subplots()
    insets = [ax.inset_axes([0.3, 0.55, 0.3, 0.3]), ax.inset_axes([0.55, 0.2, 0.3, 0.3])]
    got = sol.plot(ax=(ax, insets), zoom=True)
    assert got[0] is ax and got[1] == insets
    renderer = _render(fig)
    assert not _overlapping_texts(fig, renderer)
    for t in _pulley_labels(ax, sol):
        b = _box(t, renderer)
        assert not any(_meet(b, a.get_window_extent(renderer), tol=0) for a in insets)
    with pytest.raises(ValueError, match="one close-up per pulley"):
        sol.plot(ax=(ax, insets[:1]), zoom=True)
    with pytest.raises(ValueError, match="with zoom=True, ax must be"):
        sol.plot(ax=ax, zoom=True)


def _twin(ax):
    return [a for a in ax.figure.axes if a is not ax and ax.get_shared_x_axes().joined(a, ax)]


@pytest.mark.parametrize("scene", [dict(f0=2e-2, d=5.0, mu=0.35), dict(f0=1e-3, d=250.0, mu=0.15, ell=3480.0),
                                   dict(f0=0.03, d=5.0, mu=0.35, phi=math.radians(120))],
                         ids=["fig14B", "d=250", "phi=120"])
def test_p2_panel_clear_of_the_rod_and_forces_on_their_own_axis(scene):
    """sol.plot(p2=True): the p2 panel's y label stays off the rod's Axes (and its key), no texts overlap,
    and the concentrated forces (units of EA) are stems on a twin y axis of their own, labelled in EA,
    while p2 (EA/H) keeps its axis."""
    sol = co.solve(**scene)
    ax_rod, ax_p2 = sol.plot(p2=True)
    renderer = _render(ax_rod.figure)
    ylabel = _box(ax_p2.yaxis.label, renderer)
    assert not _meet(ylabel, ax_rod.get_window_extent(renderer), tol=0)
    assert not _meet(ylabel, ax_rod.get_tightbbox(renderer), tol=0)
    assert not _overlapping_texts(ax_rod.figure, renderer)
    assert "EA/H" in ax_p2.get_ylabel()
    (twin,) = _twin(ax_p2)
    assert "EA" in twin.get_ylabel() and "EA/H" not in twin.get_ylabel()
    stems = [ln for ln in twin.get_lines() if len(ln.get_xdata()) == 2]
    assert sorted(float(np.max(ln.get_ydata())) for ln in stems) == sorted(sol.lambdas.values())
    assert not [ln for ln in ax_p2.get_lines() if len(ln.get_xdata()) == 2]  # no stems on the p2 axis
    # The two zeros at one height.
    zero = [a.transData.transform((0.0, 0.0))[1] for a in (ax_p2, twin)]
    assert zero[0] == pytest.approx(zero[1], abs=0.5)


@pytest.mark.parametrize("f0, entries", [(2e-2, ("contact arc", "end loads f0, fl", "concentrated contact force")),
                                         (2e-3, ("contact point", "end loads f0, fl", "concentrated contact force"))])
def test_rod_picture_has_a_key(solve_cached, f0, entries):
    """sol.plot() keys its red arc (or point) and its arrows; the key overlaps no other text."""
    sol = solve_cached(f0, 5.0, 0.35)
    ax = sol.plot()
    leg = ax.get_legend()
    assert leg is not None
    texts = [t.get_text() for t in leg.get_texts()]
    for e in entries:
        assert any(t.startswith(e) for t in texts), (e, texts)
    assert not _overlapping_texts(ax.figure, _render(ax.figure))
    assert sol.plot(legend=False).get_legend() is None


def test_sweep_and_fit_axes_say_their_units():
    """res.plot() and fit.plot(): the x axis in units of EA (N for a fit in SI units); every line of fit.plot()
    lies inside the y limits with a margin of at least 6% of the Axes' height from either spine."""
    res = co.sweep(np.geomspace(1e-3, 5e-2, 8), 5.0, 0.35, error=False)
    ax = res.plot()
    assert ax.get_xlabel() == "f0 / EA"
    assert not _overlapping_texts(ax.figure, _render(ax.figure))
    assert co.sweep([4.0, 6.0], mu=0.35, f0=0.02, vary="d", error=False).plot().get_xlabel() == "d / H"
    f0 = np.array([5e-3, 1e-2, 2e-2])
    fit = co.fit_friction(f0, np.array([co.solve(f, 5.0, 0.35).fl for f in f0]), 5.0, mu0=0.3)
    ax = fit.plot()
    assert ax.get_xlabel() == "f0 / EA"
    renderer = _render(ax.figure)
    assert not _overlapping_texts(ax.figure, renderer)
    lo, hi = ax.get_ylim()
    lines = [ln for ln in ax.get_lines() if ln.get_transform().contains_branch_seperately(ax.transData)[1]]
    assert len(lines) >= 4  # data, model, both classic laws
    for ln in lines:
        y = np.asarray(ln.get_ydata(), float)
        y = y[np.isfinite(y)]
        assert np.all(y > lo + 0.06 * (hi - lo)) and np.all(y < hi - 0.06 * (hi - lo)), ln.get_label()
    import copy
    si = copy.copy(fit)
    si.force_unit, si.force_label = 1.0e4, "N"  # as units.fit_friction_si reports a fit
    assert si.plot().get_xlabel() == "f0 / N"


def test_the_overlap_check_sees_overlaps():
    """The measure used above finds two texts drawn on one another, and a text on a tick label."""
    fig = Figure()
    ax = fig.subplots()
    ax.set_xlim(0, 1)
    ax.text(0.5, 0.5, "one label")
    ax.text(0.52, 0.5, "another")
    ax.annotate("on the tick", (0.0, 0.0), xytext=(0, -8), textcoords="offset points", annotation_clip=False)
    pairs = _overlapping_texts(fig, _render(fig))
    assert ("one label", "another") in pairs
    assert any("on the tick" in p for p in pairs)


def test_the_route_picture_says_what_its_arrows_are():
    """The key of the arrows, in the title (a legend beside the Axes would take the close-ups' room)."""
    import capstan_ocp as co

    # (a one-pulley route off the cylinder's frame: Route.single's own scene draws the cylinder's picture)
    single = co.Route.single(5.0, 0.35)
    moved = co.Route((co.Pulley((3.0, -2.0), 5.0, 0.35, "right"),), single.pull0, single.pullL)
    sol = co.solve_route(0.02, moved, error=False)
    assert not sol.is_single and "concentrated contact forces (red)" in sol.plot().get_title()
    assert "arrows" not in sol.plot(forces=False).get_title()


# --- belt drives (plot_drives): the labels of the pulleys and spans overlap nothing ---------------

def _drive(two):
    from capstan_ocp.routes import Pulley

    if two:
        return co.BeltDrive([Pulley((0.0, 0.0), 100.0, 0.3), Pulley((400.0, 0.0), 200.0, 0.3, torque=4e-2)],
                            pretension=1e-3)
    return co.BeltDrive([Pulley((0.0, 0.0), 100.0, 0.3, "right"), Pulley((400.0, 0.0), 200.0, 0.3, "right", torque=2e-2),
                         Pulley((200.0, -90.0), 60.0, 0.3, "left")], pretension=1e-3)


def _segment_pixels(ax, a, b):
    """Points every half pixel along the segment a -> b (data), in pixels."""
    pa, pb = ax.transData.transform(np.array([a, b], dtype=float))
    k = max(2, int(np.hypot(*(pb - pa)) / 0.5) + 1)
    return pa + np.linspace(0.0, 1.0, k)[:, None] * (pb - pa)


def _drive_labels(fig, ax, n: int) -> tuple:
    """A drive picture's renderer and labels, checked: no two texts of the figure overlap, one label
    per pulley (numbered 0 .. n-1) and one per span (``T<j> = ...``)."""
    renderer = _render(fig)
    assert not _overlapping_texts(fig, renderer)
    labels = [t for t in ax.texts if t.get_text()]
    assert sorted(t.get_text().split(":")[0] for t in labels if t.get_text()[0].isdigit()) == [str(i) for i in range(n)]
    assert sum(t.get_text().startswith("T") for t in labels) == n
    return renderer, labels


def _labels_clear(ax, renderer, labels, discs, drawn) -> None:
    """Every label inside the Axes, off every disc ``(centre, radius)`` (pixels) and off every drawn point
    (the list of pixel arrays of the spans and arrows)."""
    drawn = np.concatenate(drawn)
    frame = ax.get_window_extent(renderer)
    for t in labels:
        b = _box(t, renderer)
        assert frame.x0 <= b.x0 and b.x1 <= frame.x1 and frame.y0 <= b.y0 and b.y1 <= frame.y1, t.get_text()
        assert not any(_box_meets_disc(b, (c[0], c[1], r)) for c, r in discs), t.get_text()
        inside = (drawn[:, 0] > b.x0) & (drawn[:, 0] < b.x1) & (drawn[:, 1] > b.y0) & (drawn[:, 1] < b.y1)
        assert not inside.any(), t.get_text()


@pytest.mark.parametrize("grid", [False, True], ids=["alone", "in the figure's grid"])
@pytest.mark.parametrize("two", [True, False], ids=["two pulleys", "serpentine"])
def test_drive_labels_overlap_nothing(two, grid):
    """The drive picture (capstan-ocp drive --plot, and each top panel of figures/drives.png): no two texts of
    the figure overlap (tick labels and the key included); every pulley's and span's label lies inside the
    Axes, off every pulley's disc (out to the belt's centre line), off every span and off every arrow."""
    sol = co.string_drive(_drive(two))
    if grid:
        fig = Figure(figsize=(13, 11), layout="constrained")
        axes = fig.subplots(3, 2, height_ratios=(1.0, 0.75, 0.75))
        ax = sol.plot(ax=axes[0, 1])
        co.sweep_drive(sol.drive, np.linspace(0.0, sol.max_factor, 5)).plot(axes=(axes[1, 1], axes[2, 1]))
    else:
        ax = sol.plot()
        fig = ax.figure
    renderer, labels = _drive_labels(fig, ax, n := len(sol.contacts))
    loop = sol.loop
    discs = [(ax.transData.transform(q.center), ax.transData.transform((q.center[0] + R + 0.5, q.center[1]))[0]
              - ax.transData.transform(q.center)[0]) for q, R in zip(loop.pulleys, loop.radii)]
    drawn = [_segment_pixels(ax, loop.liftoff[j], loop.touchdown[(j + 1) % n]) for j in range(n)]
    arrows = [t for t in ax.texts if not t.get_text() and t.arrow_patch is not None]
    assert len(arrows) == 2 * n  # an arrowhead on every span, a shaft load on every pulley
    for t in arrows:
        drawn.append(_segment_pixels(ax, t.xyann, t.xy))
        drawn.append(t.arrow_patch.get_path().transformed(t.arrow_patch.get_transform()).vertices)
    _labels_clear(ax, renderer, labels, discs, drawn)


@pytest.fixture(scope="module")
def bent_drives():
    return {two: co.solve_drive(_drive(two), xi=1 / 12, limit=False) for two in (True, False)}


@pytest.mark.parametrize("grid", [False, True], ids=["alone", "in the figure's grid"])
@pytest.mark.parametrize("two", [True, False], ids=["two pulleys", "serpentine"])
def test_bending_drive_labels_overlap_nothing(bent_drives, two, grid):
    """The drive with bending (capstan-ocp drive --xi --plot, each top panel of figures/drives_bending.png):
    no two texts of the figure overlap; every pulley's and span's label lies inside the Axes, off every
    pulley's disc (out to the belt's centre line) and off every elastica span; the labels give creep
    theory's arcs beside the bending's."""
    from capstan_ocp.plot_drives import plot_drive_sweep

    sol = bent_drives[two]
    if grid:
        fig = Figure(figsize=(13, 11), layout="constrained")
        axes = fig.subplots(3, 2, height_ratios=(1.0, 0.75, 0.75))
        ax = sol.plot(ax=axes[0, 1])
        string = co.sweep_drive(sol.drive, np.linspace(0.0, sol.string.max_factor, 5))
        plot_drive_sweep(string, axes=(axes[1, 1], axes[2, 1]), string=string)
    else:
        ax = sol.plot()
        fig = ax.figure
    renderer, labels = _drive_labels(fig, ax, n := len(sol.contacts))
    for text in (t.get_text() for t in labels if "(string:" in t.get_text()):  # a long form, where it has room
        k = sol.string.contacts[int(text.split(":")[0])]
        assert text.endswith(f"(string: {k.slip:.3g} of {k.wrap:.3g})"), text
    drive = sol.drive
    discs = [(ax.transData.transform(q.center), ax.transData.transform((q.center[0] + q.R + 0.5, q.center[1]))[0]
              - ax.transData.transform(q.center)[0]) for q in drive.pulleys]
    drawn = []
    for j in range(n):
        x, y = sol.profile[f"x{j}"], sol.profile[f"y{j}"]
        for a, b in zip(np.column_stack([x, y])[:-1], np.column_stack([x, y])[1:]):
            drawn.append(_segment_pixels(ax, a, b))
    _labels_clear(ax, renderer, labels, discs, drawn)
