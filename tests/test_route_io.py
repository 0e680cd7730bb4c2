"""A route's file, command line and picture."""
import json
import subprocess
import sys

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.cli import main
from capstan_ocp.routes import Pulley, Route

ROUTE_TOML = """
pull0 = [0.0, -1.0]
pullL = [0.0, 1.0]
ell = 120.0

[[pulley]]
center = [0.0, 0.0]
d = 5.0
mu = 0.35
side = "right"

[[pulley]]
center = [40.0, 5.0]
d = 8.0
mu = 0.2
side = "left"
"""

SHORT = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")],
              (0.0, -1.0), (0.0, 1.0))


def test_a_route_file_is_the_route_and_its_rod(tmp_path):
    path = tmp_path / "route.toml"
    path.write_text(ROUTE_TOML)
    scene = co.RouteScene.from_toml(path)
    assert scene == co.RouteScene(SHORT, xi=1 / 12, ell=120.0, extensible=False)
    assert (scene.route, scene.ell) == (SHORT, 120.0)


def test_a_route_file_without_ell_has_the_length_of_a_call_without_it(tmp_path):
    """One rule (routes.default_length) for the file and the call: 40 for one pulley, as co.solve."""
    path = tmp_path / "route.toml"
    path.write_text(ROUTE_TOML.replace("ell = 120.0\n", "").replace("pull0", "xi = 0.05\nextensible = true\npull0"))
    scene = co.RouteScene.from_toml(path)
    assert (scene.xi, scene.extensible) == (0.05, True)
    assert scene.ell == co.default_length(SHORT) == co.RouteScene(SHORT).ell
    one = co.Route.single(5.0, 0.35)
    assert co.RouteScene(one).ell == 40.0 == co.Scene(0.02, 5.0, 0.35).ell
    # an argument given overrides the scene's; None keeps it
    assert co.RouteScene.of(scene, ell=150.0) == co.RouteScene(SHORT, 0.05, 150.0, True)
    assert co.RouteScene.of(scene) == scene and co.RouteScene.of(SHORT, xi=0.05).ell == scene.ell


def test_route_from_toml_is_removed(tmp_path):
    """Deprecated in 0.8 (it returned a (Route, dict) pair whose dict a caller could drop), removed in
    0.9: a route file loads into one RouteScene."""
    assert not hasattr(Route, "from_toml")
    path = tmp_path / "route.toml"
    path.write_text(ROUTE_TOML)
    scene = co.RouteScene.from_toml(path)
    assert scene.route == SHORT and scene.ell == 120.0


@pytest.mark.parametrize("kw, match", [({"xi": 0.0}, "xi must be > 0"), ({"ell": -1.0}, "ell must be > 0"),
                                       ({"extensible": "no"}, "extensible must be True or False")])
def test_a_route_scene_names_its_bad_field(kw, match):
    with pytest.raises(ValueError, match=match):
        co.RouteScene(SHORT, **kw)
    with pytest.raises(ValueError, match="route must be a capstan_ocp.Route"):
        co.RouteScene((0, 0))


@pytest.mark.parametrize("text, match", [
    ("pull0 = [0, -1]\npullL = [0, 1]\n", r"at least one \[\[pulley\]\] table must be given"),
    ("width = 3\n" + ROUTE_TOML, "unknown keys width"),
    (ROUTE_TOML.replace("d = 8.0", "d = -8.0"), "pulley 1: d must be > 0"),
    (ROUTE_TOML.replace('side = "left"', 'side = "left"\nradius = 2'), "pulley 1: unknown keys radius"),
    # a rod key written after the last [[pulley]] header: TOML puts it in that table
    (ROUTE_TOML + 'extensible = true\n', r"pulley 1: unknown keys extensible \(allowed: center, d, mu, side\); "
                                        r"extensible belongs at the top of the file, before the first \[\[pulley\]\]"),
    (ROUTE_TOML.replace("d = 8.0", ""), "pulley 1 needs center, d, mu, side: d missing"),
    (ROUTE_TOML.replace("pullL = [0.0, 1.0]", "pullL = [0.0, 0.0]"), "pullL must be a non-zero direction"),
    ("pull0 = [", "not TOML"),
])
def test_bad_route_files_name_the_file_and_key(tmp_path, text, match):
    path = tmp_path / "route.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match) as err:
        co.RouteScene.from_toml(path)
    assert str(err.value).startswith(f"route file {path}")


def test_cli_route(tmp_path, capsys):
    path = tmp_path / "route.toml"
    path.write_text(ROUTE_TOML)
    png = tmp_path / "route.png"
    assert main(["route", str(path), "0.0055", "--json", "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    sol = co.solve_route(0.0055, SHORT, ell=120.0)
    assert out["ratio"] == pytest.approx(sol.ratio, rel=1e-12) and out["ell"] == 120.0
    assert [c["kind"] for c in out["contacts"]] == ["point", "arc"]
    assert png.stat().st_size > 10_000
    assert main(["route", str(path), "0.0055", "--ell", "130"]) == 0
    text = capsys.readouterr().out
    assert text.startswith("capstan_ocp route: f0 = 0.0055") and "pulley 1: arc" in text
    assert main(["route", str(path), "0.0055", "--ell", "30"]) == 2
    assert "ell must exceed" in capsys.readouterr().err
    assert main(["route", str(path), "0.0055", "--tol", "1e-9", "--json"]) == 0
    tight = json.loads(capsys.readouterr().out)
    ladder = co.solve_route(0.0055, SHORT, ell=120.0, tol=1e-9)
    assert tight["ratio"] == pytest.approx(ladder.ratio, rel=1e-12) and tight["error"] == ladder.error
    assert main(["route", str(path), "0.0055", "--tol", "2"]) == 2
    assert "tol must be in (0, 1)" in capsys.readouterr().err


def test_cli_route_missing_file_is_one_line():
    proc = subprocess.run([sys.executable, "-m", "capstan_ocp", "route", "no_such.toml", "0.01"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "route file no_such.toml" in proc.stderr


def test_the_route_picture_is_to_scale():
    """The drawn centre line is the solution's, the faces are a thickness apart, each pulley is a
    disc of its diameter at its centre, and no point of the rod's faces lies inside a pulley."""
    sol = co.solve_route(0.0055, SHORT, ell=120.0)
    ax = sol.plot()
    line = sol.centre_line()
    drawn = [ln for ln in ax.lines if ln.get_linestyle() == ":"]
    assert len(drawn) == 1 and np.array_equal(drawn[0].get_xdata(), line["x"])
    faces = [ln for ln in ax.lines if ln.get_linestyle() == "-" and len(ln.get_xdata()) == line["x"].size][:2]
    (xi_, yi_), (xo_, yo_) = ((np.asarray(f.get_xdata()), np.asarray(f.get_ydata())) for f in faces)
    assert np.allclose(np.hypot(xo_ - xi_, yo_ - yi_), 1.0)
    discs = ax.patches[:2]
    for disc, q in zip(discs, SHORT.pulleys):
        assert np.allclose(disc.center, q.center) and disc.radius == pytest.approx(q.d / 2, rel=1e-15)  # a Circle
        for x, y in ((xi_, yi_), (xo_, yo_)):
            assert np.hypot(x - q.center[0], y - q.center[1]).min() > q.d / 2 - 1e-6
    assert ax.get_aspect() == 1.0
    assert "contacts: point, arc" in ax.get_title()


def test_a_belt_over_a_route_in_si_units():
    """solve_route_si scales the route by the belt's thickness and the loads by its EA: one pulley of
    50 mm is solve_si's steel cylinder (FL and the contact in mm, at an arc load and a point load);
    over two pulleys the tensions chain from F0 to FL."""
    belt = co.BELTS["steel"]
    one = Route([Pulley((0.0, 0.0), 0.050, 0.15)], (0.0, -1.0), (0.0, -1.0))
    for F0 in (9.81, 0.5):
        si, route = co.solve_si(belt, F0), co.solve_route_si(belt, F0, one)
        (c,) = route.contacts
        assert c["kind"] == si.regime and route.FL == pytest.approx(si.FL, rel=1e-10)
        got = (c["S_a_mm"],) if si.regime == "point" else (c["S_b_mm"], c["S_c_mm"])
        assert got == pytest.approx((si.S_a,) if si.regime == "point" else (si.S_b, si.S_c), rel=1e-9)
    two = Route([Pulley((0.0, 0.0), 0.050, 0.15, "right"), Pulley((0.2, 0.0), 0.080, 0.1, "left")],
                (0.0, -1.0), (0.0, 1.0))
    res = co.solve_route_si(belt, 9.81, two)
    assert res.contacts[0]["T_in_N"] == pytest.approx(9.81, rel=1e-12)
    assert res.contacts[1]["T_in_N"] == pytest.approx(res.contacts[0]["T_out_N"], rel=1e-12)
    assert res.contacts[1]["T_out_N"] == pytest.approx(res.FL, rel=1e-12) and 1 < res.ratio < res.classic
    assert res.error["FL_N"] < 1e-6 and "pulley 1: arc" in res.summary()
    with pytest.raises(ValueError, match=r"^F0 must be > 0 \(N\)"):
        co.solve_route_si(belt, 0.0, two)


def test_a_long_route_sweep_shows_progress(monkeypatch):
    """sweep_route shows the sweeps' progress bar (tqdm) when asked, one step per point."""
    import capstan_ocp.route_sweeps

    steps = []

    class Bar:
        def update(self, n=1):
            steps.append(n)

        def close(self):
            steps.append("closed")

    monkeypatch.setattr(capstan_ocp.route_sweeps, "progress_bar", lambda n, progress, desc, unit="point": Bar() if progress else None)
    co.sweep_route([2e-2, 1.5e-2, 1e-2], SHORT, ell=120.0, progress=True)
    assert steps == [1, 1, 1, "closed"]
    steps.clear()
    co.sweep_route([2e-2, 1.5e-2], SHORT, ell=120.0, progress=False)
    assert steps == []


def test_route_results_have_notebook_manners():
    """A repr of at most 15 lines however many pulleys, and an HTML table with a row per pulley."""
    from capstan_ocp.display import MAX_LINES

    many = Route(tuple(Pulley((30.0 * k, 0.0 if k % 2 == 0 else -10.0), 5.0, 0.1, "right" if k % 2 == 0 else "left")
                       for k in range(17)), (0.0, -1.0), (0.0, -1.0))
    with pytest.warns(co.StrainWarning, match="0.248 EA"):  # fl = 0.05 exp(sum 0.1 phi): 25% strain
        sol = co.solve_route(0.05, many, ell=700.0)
    assert len(sol.contacts) == 17 and sol.admissible
    text = repr(sol)
    assert len(text.splitlines()) == MAX_LINES and text.endswith("more lines (.summary())")
    page = sol._repr_html_()
    assert page.count("<tr>") == 4 + 1 + 17 and "capstan_ocp Solution" in page  # 4 rows, a header, a row a pulley
