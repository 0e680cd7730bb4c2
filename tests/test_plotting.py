"""Pictures of the answers: the drawn rod is the profile, to scale, outside the cylinder, on any backend."""
import math
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure

import capstan_ocp as co
from capstan_ocp.plotting import load_directions, rod_faces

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
    (line,) = [ln for ln in ax_p2.get_lines() if ln.get_label() == "p2 (distributed)"]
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
