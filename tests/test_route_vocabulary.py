"""One vocabulary for solve and solve_route (issue 24): the length rule for ell, the method values,
the route file as one object (RouteScene), and the StrainWarning of route answers."""
import math
import types
import warnings

import numpy as np
import pytest

import capstan_ocp as co
import capstan_ocp.route_sweeps
from capstan_ocp import route_solver
from capstan_ocp.cli import main
from capstan_ocp.route_paths import end_arms
from capstan_ocp.routes import ROD_LENGTH, Pulley, Route, RouteScene, default_length, string_route

#: Two pulleys on opposite sides (right, then left), both ends pulled down then up.
TWO = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")], (0.0, -1.0), (0.0, 1.0))

TWO_TOML = """
pull0 = [0.0, -1.0]
pullL = [0.0, 1.0]
extensible = true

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


# --------------------------------------------------------------------------- the length rule

@pytest.mark.parametrize("d, mu, phi", [(5.0, 0.35, math.pi), (1.0, 1.0, math.pi / 6), (20.0, 0.1, 1.5 * math.pi)])
def test_one_pulley_gets_the_cylinders_forty(d, mu, phi):
    assert default_length(Route.single(d, mu, phi)) == ROD_LENGTH == 40.0 == co.Scene(0.02, d, mu).ell
    assert RouteScene(Route.single(d, mu, phi)).ell == 40.0


def test_more_pulleys_add_their_span_and_wrap_and_keep_the_first_pulleys_arms():
    """ell = 40 + L_01 + R_1 phi_1; the end arms are then (40 - R_0 phi_0) / 2 each, as on the
    first pulley alone. The span of a right-then-left pair is the inner tangent of the two
    contact circles, sqrt(D^2 - (R_0 + R_1)^2)."""
    p0, p1 = TWO.pulleys
    st = string_route(TWO)
    inner = math.sqrt(math.dist(p0.center, p1.center) ** 2 - (p0.R + p1.R) ** 2)
    assert st.spans[0] == pytest.approx(inner, rel=1e-13)
    ell = default_length(TWO)
    assert ell == pytest.approx(40.0 + inner + p1.R * st.wraps[1], rel=1e-14)
    L0, L1 = end_arms(TWO, st, ell)
    assert L0 == pytest.approx(L1, rel=1e-12) and L0 == pytest.approx((40.0 - p0.R * st.wraps[0]) / 2, rel=1e-12)
    route_solver.check_route(TWO, 1 / 12, ell)  # long enough: both arms positive


def test_the_default_length_is_long_enough_for_the_routes_of_the_tests_and_examples():
    from test_plotting import BELT, SERPENTINE
    from test_route_guards import DOWN
    from test_route_io import SHORT

    belt = RouteScene.from_toml(__import__("pathlib").Path(__file__).parents[1] / "examples" / "data"
                                / "belt_route.toml").route
    for route in (BELT, SERPENTINE, DOWN, SHORT, TWO, belt):
        route_solver.check_route(route, 1 / 12, default_length(route))


def test_the_rule_of_a_route_scene_is_the_rule_of_its_route_and_a_route_reads_as_written():
    scene = RouteScene(TWO, ell=99.0)
    assert default_length(scene) == default_length(TWO) != 99.0
    single = Route.single(5.0, 0.35)
    assert all(type(c) is float for c in (*single.pull0, *single.pullL))
    assert "np.float64" not in repr(single) and "pull0=(-0.0, -1.0)" in repr(single)


def test_a_one_pulley_route_and_the_cylinder_are_one_scene_by_default():
    """The issue's example: s_b was 17.40 by co.solve and 197.40 by co.solve_route."""
    cyl = co.solve(0.02, 5.0, 0.35)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning of any kind on this scene, as solve gives none
        route = co.solve_route(0.02, Route.single(5.0, 0.35))
    assert route.ell == cyl.scene.ell == 40.0
    assert route.contacts[0].s_b == pytest.approx(cyl.s_b, rel=1e-9) and round(route.contacts[0].s_b, 2) == 17.40
    assert route.ratio == pytest.approx(cyl.ratio, rel=1e-9)


def test_an_explicit_ell_is_used_as_given_and_a_scene_brings_its_own():
    scene = RouteScene(Route.single(5.0, 0.35), ell=60.0)
    a = co.solve_route(0.02, scene, error=False)
    b = co.solve_route(0.02, scene.route, ell=60.0, error=False)
    assert a.ell == b.ell == 60.0 and a.ratio == b.ratio and a.contacts[0].s_b == b.contacts[0].s_b
    c = co.solve_route(0.02, scene, ell=50.0, error=False)  # an argument overrides the scene's
    # 10 thicknesses less, 5 off each end arm: the contact starts 5 sooner
    assert c.ell == 50.0 and c.contacts[0].s_b == pytest.approx(a.contacts[0].s_b - 5.0, rel=1e-6)


def test_route_transitions_takes_a_route_scene_and_the_rule(monkeypatch):
    seen = []

    def swept(values, route, xi, ell, **kw):
        seen.append((route, xi, ell, kw["extensible"]))
        return types.SimpleNamespace(transitions={})

    monkeypatch.setattr(capstan_ocp.route_sweeps, "sweep_route", swept)
    assert co.route_transitions(RouteScene(TWO, xi=0.05, extensible=True), points=3) == {}
    assert co.route_transitions(TWO, points=3) == {}
    assert co.route_transitions(RouteScene(TWO, ell=99.0), ell=120.0, points=3) == {}
    assert seen == [(TWO, 0.05, default_length(TWO), True), (TWO, 1 / 12, default_length(TWO), False),
                    (TWO, 1 / 12, 120.0, False)]
    with pytest.raises(ValueError, match="method must be one of 'auto', 'ipopt'"):
        co.route_transitions(TWO, method="IPOPT")


def test_the_cli_reads_the_rod_of_the_file_and_the_options_override_it(tmp_path, monkeypatch, capsys):
    seen = []
    sol = co.solve_route(0.02, Route.single(5.0, 0.35), error=False)

    def solved(f0, scene, *args, **kwargs):
        seen.append((scene, args))
        return sol

    monkeypatch.setattr(route_solver, "solve_route", solved)
    path = tmp_path / "two.toml"
    path.write_text(TWO_TOML)
    assert main(["route", str(path), "0.02"]) == 0
    assert main(["route", str(path), "0.02", "--no-extensible", "--ell", "150", "--xi", "0.05"]) == 0
    capsys.readouterr()
    assert seen == [(RouteScene(TWO, 1 / 12, default_length(TWO), True), ()), (RouteScene(TWO, 0.05, 150.0, False), ())]


# --------------------------------------------------------------------------- method

def test_the_method_values_are_those_of_solve():
    with pytest.raises(ValueError, match=r"method must be one of 'auto', 'ipopt', got 'newtn'"):
        co.solve_route(0.02, Route.single(5.0, 0.35), method="newtn")
    with pytest.raises(ValueError, match=r"method must be one of 'auto', 'ipopt', got 'newtn'"):
        co.solve(0.02, 5.0, 0.35, method="newtn")


def test_ipopt_is_ipopt_for_every_solve_and_agrees_with_the_default_path():
    route = Route.single(5.0, 0.35, phi=math.pi / 2)
    auto = co.solve_route(0.02, route)
    ipopt = co.solve_route(0.02, route, method="ipopt")
    assert auto.stats["method"] == "newton"  # the fine rung of the cold start
    assert ipopt.stats["method"] == "ipopt" and not ipopt.stats.get("polished")
    assert ipopt.ratio == pytest.approx(auto.ratio, rel=auto.error["ratio"] + ipopt.error["ratio"])
    # a warm step from a guess: Newton first by default, IPOPT under "ipopt"
    assert co.solve_route(0.021, route, guess=auto, error=False).stats["method"] == "newton"
    assert co.solve_route(0.021, route, guess=auto, error=False, method="ipopt").stats["method"] == "ipopt"


def test_newton_is_auto_with_a_deprecation_warning():
    route = Route.single(5.0, 0.35)
    cold = co.solve_route(0.02, route, error=False)
    auto = co.solve_route(0.021, route, guess=cold, error=False)
    with pytest.warns(DeprecationWarning, match=r"method='newton' is deprecated: it is method='auto'") as caught:
        newton = co.solve_route(0.021, route, guess=cold, error=False, method="newton")
    assert caught[0].filename == __file__  # it points at the caller
    assert newton.ratio == auto.ratio and newton.stats["method"] == auto.stats["method"] == "newton"


# --------------------------------------------------------------------------- strain

def test_the_strain_warning_of_a_route_and_of_a_set_of_route_answers():
    route = Route.single(5.0, 0.35)
    with pytest.warns(co.StrainWarning) as strained:
        high = co.solve_route(0.3, route, error=False)
    with pytest.warns(co.StrainWarning) as cyl:
        co.solve(0.3, 5.0, 0.35, error=False)
    text = [str(w.message) for w in strained if isinstance(w.message, co.StrainWarning)]
    assert text == [str(w.message) for w in cyl if isinstance(w.message, co.StrainWarning)]
    assert str(route_solver.route_strain_warning([high])) == text[0] == str(co.errors.strain_warning(high.fl, False))
    low = co.solve_route(0.02, route, error=False)
    assert route_solver.route_strain_warning([low]) is None and route_solver.route_strain_warning([]) is None
    assert str(route_solver.route_strain_warning([low, high])) == text[0]  # a sweep's: its largest tension
    assert np.isclose(high.fl, 0.733, atol=5e-4)


# --------------------------------------------------------------------------- the other names

def test_the_entry_points_share_the_names_of_the_vocabulary():
    """f0, xi, ell, extensible, mesh, tol, error, method, alternatives: the same names and defaults
    in solve and solve_route."""
    import inspect

    solve, solve_route = (inspect.signature(f).parameters for f in (co.solve, co.solve_route))
    for name in ("f0", "xi", "ell", "extensible", "mesh", "tol", "error", "method", "guess", "stability",
                 "alternatives"):
        assert name in solve and name in solve_route, name
    assert solve_route["alternatives"].default is solve["alternatives"].default is True
    assert solve_route["method"].default == solve["method"].default == "auto"
    assert solve_route["error"].default == solve["error"].default is True
    assert solve_route["tol"].default is solve["tol"].default is None


def test_alternatives_false_skips_the_search_and_keeps_the_answer():
    """Past half a turn (phi = 300 degrees, f0 = 5.6e-4: two admissible equilibria) solve finds the
    second one by default; alternatives=False returns the same answer with none, as solve_route."""
    phi = math.radians(300)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        full = co.solve(5.6e-4, 5.0, 0.35, phi=phi, stability=False)
        bare = co.solve(5.6e-4, 5.0, 0.35, phi=phi, stability=False, alternatives=False)
    assert full.alternatives and bare.alternatives == ()
    assert bare.regime == full.regime and bare.ratio == pytest.approx(full.ratio, rel=1e-9)


def test_a_load_below_the_edge_is_refused_in_the_same_words_by_both_entry_points():
    """One rule and one sentence (capstan_ocp.edges.refused_below, edge_sentence) for co.solve and the
    one-pulley route with parallel load lines, before any solve."""
    from capstan_ocp.edges import edge_sentence, refused_below
    from capstan_ocp.scene import Scene

    edge = refused_below(Scene(1e-9, 5.0, 0.35))
    assert edge is not None and refused_below(Scene(2 * edge, 5.0, 0.35)) is None
    with pytest.raises(co.NoEquilibriumError) as cyl:
        co.solve(1e-9, 5.0, 0.35)
    with pytest.raises(co.NoEquilibriumError) as route:
        co.solve_route(1e-9, Route.single(5.0, 0.35))
    assert str(cyl.value).endswith(edge_sentence(edge) + ".") and str(route.value).endswith(edge_sentence(edge) + ".")
