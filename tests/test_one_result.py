"""One result type (issue 24): a cylinder's answer and the one-pulley route's read alike.

``co.solve(f0, d, mu, ell=ELL, phi=phi)`` and ``co.solve_route(f0, co.Route.single(d, mu, phi),
ell=ELL)`` describe one scene. Every attribute of the common interface is compared by value:
regime, kinds, contacts[0] and the short names, the error estimate's keys and values, the
profile's columns, classic, the sensitivities (the route's pull-direction angles against the
cylinder's tilts, phi derived from them), and the JSON round trip of each. These are checks of
the interface, not of the answers (co.solve runs the route's selection inside): the answers
themselves are checked against capstan_ocp.reference in tests/test_route_solve.py. The profile's
tensions are checked against the loads, and a route of two pulleys against the rules for
several (indexed keys, no short names, the JSON result as a warm start).
"""
import math
import warnings

import matplotlib
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.routes import Pulley, Route

matplotlib.use("Agg")

#: One rod length for both calls (their defaults differ today).
ELL = 40.0
D, MU = 5.0, 0.35

#: (f0, phi): point contacts at small loads, arcs at larger ones, wraps below and past half a turn.
SCENES = [(8e-4, math.pi), (5e-3, 2.0), (2e-2, math.pi), (2e-2, 2.0), (1e-2, 3.6), (0.1, 1.2)]


def _pair(f0, phi):
    with warnings.catch_warnings():  # (a second equilibrium past half a turn, the strain at f0 = 0.1: both say it)
        warnings.simplefilter("ignore", (co.MultipleEquilibriaWarning, co.StrainWarning))
        cyl = co.solve(f0, D, MU, ell=ELL, phi=phi)
        route = co.solve_route(f0, Route.single(D, MU, phi), ell=ELL)
    return cyl, route


@pytest.fixture(scope="module", params=SCENES, ids=[f"f0={f:g},phi={p:g}" for f, p in SCENES])
def pair(request):
    return _pair(*request.param)


def _same(a, b, rel=1e-10, abs_=0.0):
    """Two numbers (None and NaN alike) equal to rel."""
    if a is None or b is None:
        return a is b
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == pytest.approx(b, rel=rel, abs=abs_)


def test_the_scenes_cover_both_contact_kinds():
    kinds = {_pair(f0, phi)[0].regime for f0, phi in SCENES[:3]}
    assert kinds == {"point", "arc"}


def test_regime_kinds_and_classic_are_the_same(pair):
    cyl, route = pair
    assert isinstance(route.regime, str) and route.regime == cyl.regime
    assert route.kinds == cyl.kinds == (cyl.regime,)
    assert route.regime_name == route.nlp_regime.name and cyl.nlp_regime.name == cyl.regime_name
    assert route.classic == pytest.approx(cyl.classic, rel=1e-12)
    assert route.ratio == pytest.approx(cyl.ratio, rel=1e-10)
    assert cyl.route == route.route and (cyl.xi, cyl.ell, cyl.extensible) == (route.xi, route.ell, route.extensible)
    assert cyl.untouched == route.untouched == () and cyl.failing == route.violations() == []


def test_contacts_and_the_short_names_are_the_same(pair):
    cyl, route = pair
    (a,), (b,) = cyl.contacts, route.contacts
    assert (a.pulley, a.kind) == (b.pulley, b.kind) == (0, cyl.regime)
    for k in ("s_a", "s_b", "s_c", "wrap", "tension_in", "tension_out"):
        assert _same(getattr(a, k), getattr(b, k)), k
    assert a.tension_in == pytest.approx(cyl.f0, rel=1e-12) and a.tension_out == pytest.approx(cyl.fl, rel=1e-12)
    assert a.lambdas.keys() == b.lambdas.keys()
    assert all(_same(a.lambdas[k], b.lambdas[k]) for k in a.lambdas)
    assert a.margins.keys() == b.margins.keys()
    assert all(_same(a.margins[k], b.margins[k], abs_=1e-9) for k in a.margins)
    # The short names are contacts[0]'s, with the cylinder's conventions on both.
    for k in ("s_a", "s_b", "s_c", "wrap"):
        assert _same(getattr(route, k), getattr(cyl, k)), k
        v = getattr(a, k)
        assert _same(getattr(cyl, k), None if math.isnan(v) else v), k
    assert route.lambdas.keys() == cyl.lambdas.keys()
    assert all(_same(route.lambdas[k], cyl.lambdas[k]) for k in cyl.lambdas)


def test_error_has_the_same_keys_and_values(pair):
    cyl, route = pair
    assert isinstance(route.error, dict) and route.error.keys() == cyl.error.keys()
    want = {"point": {"ratio", "s_a"}, "arc": {"ratio", "s_b", "s_c", "wrap"}}[cyl.regime]
    assert set(cyl.error) == want
    for k, v in cyl.error.items():
        # Estimates near round-off (1e-12) differ in their last digits between two coarse solves.
        assert route.error[k] == pytest.approx(v, rel=0.1, abs=1e-11), k


def test_profile_has_the_same_columns_and_values(pair):
    cyl, route = pair
    p, q = cyl.profile, route.profile
    assert isinstance(q, co.Profile) and len(p) == len(q)
    assert list(p.columns()) == list(q.columns())
    for k in ("s", "x", "y", "theta", "kappa", "n1", "n2", "m", "p2", "strain", "sigma"):
        np.testing.assert_allclose(getattr(q, k), getattr(p, k), rtol=1e-9, atol=1e-11, err_msg=k)
    assert (p.knot == q.knot).all() and (p.phase == q.phase).all()
    assert list(q.to_pandas().columns) == list(p.to_pandas().columns)
    assert q.to_csv().splitlines()[0] == p.to_csv().splitlines()[0]


def test_profile_tension_and_shear_make_the_load_at_each_end(pair):
    """n1 = n.d1 and n2 = n.d2 are the force's components in the rod's frame: on the loaded arm
    |n| = f0, on the driving arm |n| = fl, whatever the arm's angle; and the frame turns with
    theta (d1 = (cos theta, sin theta)), so n . (1, 0) = n1 cos theta - n2 sin theta is the
    same at every node of an arm."""
    _, route = pair
    p = route.profile
    assert math.hypot(p.n1[0], p.n2[0]) == pytest.approx(route.f0, rel=1e-10)
    assert math.hypot(p.n1[-1], p.n2[-1]) == pytest.approx(route.fl, rel=1e-10)
    first = p.phase == 0
    nx = p.n1[first] * np.cos(p.theta[first]) - p.n2[first] * np.sin(p.theta[first])
    np.testing.assert_allclose(nx, nx[0], rtol=1e-10, atol=1e-14)
    on_arc = p.p2 != 0
    assert on_arc.any() == (route.regime == "arc") and (p.p2 >= 0).all()


def test_sensitivities_have_the_same_keys_and_values(pair):
    cyl, route = pair
    a, b = cyl.sensitivities(), route.sensitivities()
    assert a.keys() == b.keys()
    for q in a:
        assert a[q].keys() == b[q].keys(), q
        for p in a[q]:
            assert b[q][p] == pytest.approx(a[q][p], rel=1e-6, abs=1e-9 * (1 + abs(a[q]["f0"]))), (q, p)
    # phi is a genuine derivative on both (the load lines move), not a copy of a zero.
    assert abs(a["ratio"]["phi"]) > 1e-3


def test_json_round_trip_keeps_every_value(pair, tmp_path):
    for sol in pair:
        back = type(sol).from_json(sol.to_json())
        path = tmp_path / "sol.json"
        sol.to_json(path)
        again = type(sol).from_json(str(path))
        for other in (back, again):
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


def test_loaded_route_solution_plots_and_warm_starts():
    cyl, route = _pair(2e-2, math.pi)
    back = co.RouteSolution.from_json(route.to_json())
    ax = back.plot()
    assert ax.figure is not None
    nxt = co.solve_route(2.1e-2, Route.single(D, MU), ell=ELL, guess=back)
    ref = co.solve_route(2.1e-2, Route.single(D, MU), ell=ELL, guess=route)
    assert nxt.ratio == ref.ratio and nxt.stats["steps"] == ref.stats["steps"]
    with pytest.raises(ValueError, match="not a capstan_ocp route solution"):
        co.RouteSolution.from_json(cyl.to_json())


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
    back = co.RouteSolution.from_json(two.to_json())
    assert back.regime == two.regime and back.error == two.error
    assert _untested(back.summary()) == _untested(two.summary())
    np.testing.assert_array_equal(back.profile.n1, two.profile.n1)
    mu1 = two.sensitivities()["ratio"]["mu1"]
    assert back.sensitivities()["ratio"]["mu1"] == pytest.approx(mu1, rel=1e-12)
