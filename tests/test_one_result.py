"""One result type (issue 24): every scene's answer is a :class:`capstan_ocp.Solution`.

``co.solve(f0, d, mu, ell=ELL, phi=phi)`` is the one-pulley route
``co.solve_route(f0, co.Route.single(d, mu, phi), ell=ELL)``: one call, one type, the same numbers.
What a one-pulley answer adds, under the cylinder's short names, is derived here from the rest of
the answer and checked against it: the scene of any one-pulley route (rotated, mirrored, moved)
from its pull directions, the lengths of the three parts (they add up to ell; the contact's
deformed length is R wrap), the joint angles (the contact points lie on the profile), the
sensitivity to phi (a finite difference), the deprecated margin names, and the JSON of release
0.11's cylinder. The answers themselves are checked against capstan_ocp.reference in
tests/test_route_solve.py and tests/test_independent_check.py.
"""
import json
import math
import warnings

import matplotlib
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.as_route import read_solution
from capstan_ocp.routes import Pulley, Route

matplotlib.use("Agg")

ELL = 40.0
D, MU = 5.0, 0.35

#: (f0, phi): point contacts at small loads, arcs at larger ones, wraps below and past half a turn.
SCENES = [(8e-4, math.pi), (5e-3, 2.0), (2e-2, math.pi), (2e-2, 2.0), (1e-2, 3.6), (0.1, 1.2)]


def _solve(f0, phi, **kw):
    with warnings.catch_warnings():  # (a second equilibrium past half a turn, the strain at f0 = 0.1)
        warnings.simplefilter("ignore", (co.MultipleEquilibriaWarning, co.StrainWarning))
        return co.solve(f0, D, MU, ell=ELL, phi=phi, **kw)


@pytest.fixture(scope="module", params=SCENES, ids=[f"f0={f:g},phi={p:g}" for f, p in SCENES])
def sol(request):
    return _solve(*request.param)


def _same(a, b, rel=1e-10, abs_=0.0):
    """Two numbers (None and NaN alike) equal to rel."""
    if a is None or b is None:
        return a is b
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == pytest.approx(b, rel=rel, abs=abs_)


def test_the_scenes_cover_both_contact_kinds():
    assert {_solve(f0, phi).regime for f0, phi in SCENES[:3]} == {"point", "arc"}


def test_solve_is_the_one_pulley_route():
    """One call: the same type and the same numbers, to the last digit."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.StrainWarning)
        cyl = co.solve(2e-2, D, MU, ell=ELL)
        route = co.solve_route(2e-2, Route.single(D, MU), ell=ELL)
    assert type(cyl) is type(route) is co.Solution
    with pytest.warns(DeprecationWarning, match="capstan_ocp.RouteSolution is capstan_ocp.Solution"):
        assert co.RouteSolution is co.Solution  # (release 0.11's name)
    assert cyl.ratio == route.ratio and cyl.contacts == route.contacts and cyl.error == route.error
    assert cyl.is_single and cyl.scene == co.Scene(2e-2, D, MU, ell=ELL)


def test_contacts_and_the_short_names(sol):
    (a,) = sol.contacts
    assert (a.pulley, a.kind) == (0, sol.regime) and sol.kinds == (sol.regime,)
    assert a.tension_in == pytest.approx(sol.f0, rel=1e-12) and a.tension_out == pytest.approx(sol.fl, rel=1e-12)
    for k in ("s_a", "s_b", "s_c", "wrap"):
        v = getattr(a, k)
        assert _same(getattr(sol, k), None if math.isnan(v) else v, rel=0), k
    assert sol.lambdas == {k.rstrip("0"): v for k, v in a.lambdas.items()}
    assert sol.untouched == () and sol.failing == sol.violations() == []
    assert set(a.margins) <= set(sol.margins) and all(k.endswith("0") for k in a.margins)


def test_the_lengths_add_up_to_the_rod(sol):
    """loaded arm + contact + driving arm = ell; the loaded arm ends at the contact (s_a or s_b);
    inextensible, the deformed lengths are the material ones, and the contact's is R wrap."""
    L = sol.lengths
    assert sum(L.values()) == pytest.approx(ELL, rel=1e-12)
    assert L["loaded_arm"] == pytest.approx(sol.s_a if sol.regime == "point" else sol.s_b, rel=1e-12)
    assert sol.deformed == pytest.approx(L, rel=1e-12)
    if sol.regime == "arc":
        assert L["contact"] == pytest.approx(sol.s_c - sol.s_b, rel=1e-12)
        assert sol.deformed["contact"] == pytest.approx(sol.scene.R * sol.wrap, rel=1e-10)
    else:
        assert L["contact"] == 0.0


def test_extensible_deformed_lengths_stretch_with_the_tension():
    """On an arm of constant-magnitude force the deformed length exceeds the material one, and the
    contact's deformed length is still R wrap (the arc lies on the circle)."""
    ext = _solve(0.05, math.pi, extensible=True)
    assert ext.regime == "arc"
    for k in ("loaded_arm", "driving_arm"):
        assert ext.deformed[k] > ext.lengths[k] * (1 + 0.5 * ext.f0)
    assert ext.deformed["contact"] == pytest.approx(ext.scene.R * ext.wrap, rel=1e-10)


def test_the_joint_angles_are_the_contact_points(sol):
    """R (cos alpha, sin alpha) is the profile's point at the joint's arclength."""
    p, R = sol.profile, sol.scene.R
    at = {"a": sol.s_a} if sol.regime == "point" else {"b": sol.s_b, "c": sol.s_c}
    assert set(sol.alpha) == set(at)
    for k, s in at.items():
        i = int(np.argmin(abs(p.s - s)))
        assert abs(p.s[i] - s) < 1e-9
        assert math.hypot(p.x[i] - R * math.cos(sol.alpha[k]), p.y[i] - R * math.sin(sol.alpha[k])) < 1e-9


@pytest.mark.parametrize("side, turn", [("right", 0.7), ("left", -2.0), ("left", 3.0)])
def test_any_one_pulley_route_has_the_cylinders_scene(side, turn):
    """The route turned, mirrored and moved: its scene is the cylinder's (phi from the pull
    directions and the side), its answer the same, and it is not drawn in the cylinder's frame."""
    phi, f0 = 2.4, 2e-2
    base = Route.single(D, MU, phi)
    c, s = math.cos(turn), math.sin(turn)
    sg = 1 if side == "right" else -1

    def move(e):
        return (c * e[0] - s * e[1], sg * (s * e[0] + c * e[1]))

    route = Route((Pulley((7.0, -3.0), D, MU, side),), move(base.pull0), move(base.pullL))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.StrainWarning)
        moved = co.solve_route(f0, route, ell=ELL)
    ref = _solve(f0, phi)
    assert route.phi is None and moved.scene.phi == pytest.approx(phi, abs=1e-12)
    assert (moved.scene.d, moved.scene.mu, moved.scene.ell) == (D, MU, ELL)
    assert moved.ratio == pytest.approx(ref.ratio, rel=1e-9) and not moved.is_single
    assert moved.lengths == pytest.approx(ref.lengths, rel=1e-8)


def test_the_phi_sensitivity_is_a_finite_difference():
    """d(fl/f0)/dphi from the implicit function theorem, against a central difference of solve."""
    f0, phi, h = 2e-2, 2.0, 1e-4
    sens = _solve(f0, phi).sensitivities()["ratio"]["phi"]
    fd = (_solve(f0, phi + h, error=False).ratio - _solve(f0, phi - h, error=False).ratio) / (2 * h)
    assert abs(sens) > 1e-3 and sens == pytest.approx(fd, rel=1e-6)


def test_release_011_margin_names_read_with_a_warning(sol):
    name = "wrap_arc0" if sol.regime == "arc" else "curvature_a0"
    old = "wrap" if sol.regime == "arc" else "curvature_a"
    with pytest.warns(DeprecationWarning, match=f"margins\\['{old}'\\] is margins\\['{name}'\\]"):
        assert sol.margins[old] == sol.margins[name]
    assert old not in sol.margins
    with pytest.raises(KeyError):
        sol.margins["no_such_margin"]


def test_a_cylinders_json_of_release_011_reads_as_the_one_type():
    """The cylinder's own result (its NLP, solve_regime) written as release 0.11 wrote it."""
    old = co.solve_regime(co.Scene(2e-2, D, MU, ell=ELL), "arc", error=True)
    text = old.to_json()
    assert json.loads(text)["format"] == "capstan_ocp.Solution/1"
    with pytest.raises(ValueError, match="read_solution"):
        co.Solution.from_json(text)
    new = read_solution(text)
    assert type(new) is co.Solution and new.regime == old.regime
    assert new.ratio == pytest.approx(old.ratio, rel=1e-14) and new.s_b == pytest.approx(old.s_b, rel=1e-14)
    assert new.error == old.error
    assert new.ratio == pytest.approx(_solve(2e-2, math.pi).ratio, rel=1e-10)


def test_error_keys(sol):
    want = {"point": {"ratio", "s_a"}, "arc": {"ratio", "s_b", "s_c", "wrap"}}[sol.regime]
    assert isinstance(sol.error, dict) and set(sol.error) == want


def test_profile_tension_and_shear_make_the_load_at_each_end(sol):
    """n1 = n.d1 and n2 = n.d2 are the force's components in the rod's frame: on the loaded arm
    |n| = f0, on the driving arm |n| = fl, whatever the arm's angle; and the frame turns with
    theta (d1 = (cos theta, sin theta)), so n . (1, 0) = n1 cos theta - n2 sin theta is the
    same at every node of an arm."""
    p = sol.profile
    assert math.hypot(p.n1[0], p.n2[0]) == pytest.approx(sol.f0, rel=1e-10)
    assert math.hypot(p.n1[-1], p.n2[-1]) == pytest.approx(sol.fl, rel=1e-10)
    first = p.phase == 0
    nx = p.n1[first] * np.cos(p.theta[first]) - p.n2[first] * np.sin(p.theta[first])
    np.testing.assert_allclose(nx, nx[0], rtol=1e-10, atol=1e-14)
    on_arc = p.p2 != 0
    assert on_arc.any() == (sol.regime == "arc") and (p.p2 >= 0).all()


def test_json_round_trip_keeps_every_value(sol, tmp_path):
    back = co.Solution.from_json(sol.to_json())
    path = tmp_path / "sol.json"
    sol.to_json(path)
    again = co.Solution.from_json(str(path))
    if True:
        for other in (back, again):
            assert type(other) is type(sol) and other.scene == sol.scene
            assert other.regime == sol.regime and other.kinds == sol.kinds
            assert other.ratio == sol.ratio and other.classic == sol.classic
            assert other.error == sol.error and _untested(other.summary()) == _untested(sol.summary())
            (c,), (d,) = other.contacts, sol.contacts
            assert all(_same(getattr(c, k), getattr(d, k), rel=0) for k in ("s_a", "s_b", "s_c", "wrap"))
            np.testing.assert_array_equal(other.profile.x, sol.profile.x)
            assert other.sensitivities()["ratio"]["mu"] == pytest.approx(sol.sensitivities()["ratio"]["mu"], rel=1e-12)


def _untested(summary: str) -> list:
    """A summary without its stability line (a stability test is not serialized: it is run again)."""
    return [line for line in summary.splitlines() if not line.lstrip().startswith("stable")]


def test_loaded_solution_plots_and_warm_starts(sol):
    back = co.Solution.from_json(sol.to_json())
    assert back.plot().figure is not None
    nxt = co.solve_route(sol.f0 * 1.05, back.route, ell=ELL, guess=back, stability=False)
    ref = co.solve_route(sol.f0 * 1.05, sol.route, ell=ELL, guess=sol, stability=False)
    assert nxt.ratio == ref.ratio and nxt.stats["steps"] == ref.stats["steps"]


#: Two pulleys a few tens of thicknesses apart, one on each side of the rod (tests/test_route_solve.py).
SHORT = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")],
              (0.0, -1.0), (0.0, 1.0))


@pytest.fixture(scope="module")
def two():
    return co.solve_route(2e-2, SHORT, ell=400.0)


def test_two_pulleys_join_the_kinds_and_index_the_error(two):
    assert two.kinds == ("arc", "arc") and two.regime == "arc+arc" and two.regime.split("+") == list(two.kinds)
    assert set(two.error) == {"ratio", "s_b0", "s_c0", "wrap0", "s_b1", "s_c1", "wrap1"}
    assert all(0 <= v < 1e-6 for v in two.error.values())
    for k in ("s_a", "s_b", "s_c", "wrap", "lambdas"):
        with pytest.raises(AttributeError, match=f"contacts\\[i\\].{k}"):
            getattr(two, k)


def test_two_pulleys_profile_ends_and_arcs(two):
    p = two.profile
    assert math.hypot(p.n1[0], p.n2[0]) == pytest.approx(two.f0, rel=1e-10)
    assert math.hypot(p.n1[-1], p.n2[-1]) == pytest.approx(two.fl, rel=1e-10)
    # Each arc lies on its own pulley's circle.
    for c, q in zip(two.contacts, SHORT.pulleys):
        on = (p.s > c.s_b + 1e-9) & (p.s < c.s_c - 1e-9)
        r = np.hypot(p.x[on] - q.center[0], p.y[on] - q.center[1])
        np.testing.assert_allclose(r, q.R, rtol=1e-12)
        np.testing.assert_allclose(p.kappa[on], -q.sigma / q.R, rtol=1e-12)


def test_two_pulleys_json_round_trip(two):
    back = co.Solution.from_json(two.to_json())
    assert back.regime == two.regime and back.error == two.error
    assert _untested(back.summary()) == _untested(two.summary())
    np.testing.assert_array_equal(back.profile.n1, two.profile.n1)
    mu1 = two.sensitivities()["ratio"]["mu1"]
    assert back.sensitivities()["ratio"]["mu1"] == pytest.approx(mu1, rel=1e-12)


def test_a_route_json_of_release_011_reads_and_the_tag_is_the_types():
    """A solution is written as ``capstan_ocp.Solution/2``; a route's file of release 0.11, the same
    layout under ``capstan_ocp.RouteSolution/1``, reads back as the same solution."""
    sol = _solve(2e-2, 2.0)
    data = json.loads(sol.to_json())
    assert data["format"] == "capstan_ocp.Solution/2"
    data["format"] = "capstan_ocp.RouteSolution/1"
    back = co.Solution.from_dict(data)
    assert back.ratio == sol.ratio and back.scene == sol.scene
    half = co.solve(2e-2, D, 0.0, ell=ELL)  # (a half rod: its own type, the same tags)
    data = json.loads(half.to_json())
    data["format"] = "capstan_ocp.RouteSolution/1"
    assert co.Solution.from_dict(data).ratio == half.ratio


def test_a_one_pulley_route_shorter_than_a_cylinder_scene_reads_as_a_route():
    """A route over a small wrap may be shorter than a cylinder scene allows (Scene asks
    ell > pi R): its answer has no cylinder scene, and prints, tabulates and draws as a route."""
    short = co.solve_route(0.02, Route.single(D, MU, math.radians(60)), ell=8.5)
    assert short.cylinder_scene is None and not short.is_single
    with pytest.raises(ValueError, match="ell must exceed"):
        short.scene
    assert short.summary().startswith("capstan_ocp route:") and "pulley 0: point" in short.summary()
    assert "s_a" not in short.as_dict() and short.as_dict()["contacts"][0]["kind"] == "point"
    assert short.plot().figure is not None
