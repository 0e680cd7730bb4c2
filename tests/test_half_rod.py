"""The half rod of a symmetric route (capstan_ocp.half_rod, half_rod_solve): solve_route's answer on
it against the whole rod's (half=False) and the cylinder's own half rod (co.solve, mu = 0).

The whole rod's NLP has twice the unknowns and none of the symmetry built in: its fl/f0 is an
unknown, 1 only to round-off, and its contact is found on both sides. The two discretisations
differ (the half's arc has twice the intervals per unit length), so equality to 1e-10 says both
are within 1e-10 of the same equilibrium.
"""
import math
import warnings

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.guess import transition_guess
from capstan_ocp.half_rod import HALF_ROD, HalfRodSolution, half_frame
from capstan_ocp.route_regime_solve import error_estimate
from capstan_ocp.solution import Solution
from capstan_ocp.scene import Scene

TOL = 1e-10
XI = 1.0 / 12.0


def _f0(d, phi, k, ell):
    """k times the long-arm transition load: below 1 a point contact, above an arc."""
    return k * transition_guess(Scene(1.0, d, 0.0, XI, ell, phi))


# (d, phi, k, extensible): point and arc; phi below, at and past pi; each d; both rods. Loads at
# which the whole rod's own error estimate is below 1e-10 (at d = 1, phi = 1.2, f0 = 0.716 on the
# extensible rod, a strain of 72%, it is 7e-9 in fl/f0, and lambda_c0 differs by 1.1e-10).
CASES = [
    (1.0, 1.2, 0.2, False), (1.0, 1.2, 3.0, False), (1.0, math.pi, 0.2, True), (1.0, math.pi, 3.0, True),
    (1.0, math.pi, 30.0, False),
    (1.0, 3.5, 0.2, False),
    (5.0, 1.2, 30.0, True), (5.0, math.pi, 0.2, False), (5.0, math.pi, 3.0, True), (5.0, 3.5, 0.2, True),
    (5.0, 3.5, 3.0, False), (5.0, 4.2, 0.2, False),
    (20.0, 1.2, 0.2, True), (20.0, math.pi, 30.0, False), (20.0, 3.5, 3.0, True), (20.0, 3.5, 30.0, False),
    (20.0, 4.2, 0.2, True),
]


def _ell(d):
    return 40.0 if d < 20 else 120.0


def _same(a, b, tol=TOL):
    """Regime, fl/f0, the arclengths, the wrap and the concentrated forces of two answers, to tol
    (relative; the wrap absolute, in radians)."""
    ca, cb = a.contacts[0], b.contacts[0]
    assert a.regime == b.regime
    assert abs(a.ratio - b.ratio) <= tol
    for k in ("s_a", "s_b", "s_c"):
        x, y = getattr(ca, k), getattr(cb, k)
        assert math.isnan(x) == math.isnan(y), k
        if not math.isnan(y):
            assert abs(x / y - 1) <= tol, (k, x, y)
    assert abs(ca.wrap - cb.wrap) <= tol
    assert set(ca.lambdas) == set(cb.lambdas)
    for k, v in cb.lambdas.items():
        assert abs(ca.lambdas[k] / v - 1) <= tol, (k, ca.lambdas[k], v)


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.StrainWarning)
        yield


@pytest.mark.parametrize("d, phi, k, extensible", CASES)
def test_half_rod_is_the_whole_rod(d, phi, k, extensible):
    ell = _ell(d)
    f0, route = _f0(d, phi, k, ell), co.Route.single(d, 0.0, phi)
    half = co.solve_route(f0, route, ell=ell, extensible=extensible)
    whole = co.solve_route(f0, route, ell=ell, extensible=extensible, half=False)
    assert isinstance(half, HalfRodSolution) and half.stats["rod"] == HALF_ROD
    assert not isinstance(whole, HalfRodSolution) and "rod" not in whole.stats
    assert half.regime == ("point" if k < 1 else "arc")
    _same(half, whole)
    c = half.contacts[0]
    assert c.tension_in == c.tension_out == f0 and half.fl == f0
    if half.regime == "arc":
        assert abs(c.s_c - (ell - c.s_b)) <= 1e-12 * ell
        assert set(half.lambdas) == {"b", "c"}
    # Every margin of the whole rod's regime, each within 1e-6 of the whole rod's, but the
    # clearance (a minimum over the nodes, which differ) and self-contact.
    assert set(half.margins) == set(whole.margins)
    for m, v in whole.margins.items():
        if not m.startswith(("clearance", "self_contact")):
            assert abs(half.margins[m] - v) <= 1e-6 * max(1.0, abs(v)), m
    assert half.error is not None and whole.error is not None and set(half.error) == set(whole.error)


@pytest.mark.parametrize("d, phi, k, extensible", CASES)
def test_solve_answers_a_static_scene_on_the_half_rod(d, phi, k, extensible):
    """co.solve at mu = 0 is the half rod's answer (the cylinder's static half rod inside), and
    it is the whole rod's (solve_route(..., half=False), the sliding NLP with no friction)."""
    ell = _ell(d)
    f0 = _f0(d, phi, k, ell)
    cyl = co.solve(f0, d, 0.0, phi=phi, ell=ell, extensible=extensible)
    assert isinstance(cyl, HalfRodSolution) and cyl.stats["rod"] == HALF_ROD
    assert cyl.half.regime_name.startswith("static_")
    whole = co.solve_route(f0, co.Route.single(d, 0.0, phi), ell=ell, extensible=extensible, half=False)
    _same(cyl, whole)


def _moved(d, phi, turn, side, centre):
    """Route.single(d, 0, phi) turned by ``turn`` about its centre, mirrored in y for the rod's left, moved."""
    base = co.Route.single(d, 0.0, phi)
    c, s = math.cos(turn), math.sin(turn)
    sg = 1 if side == "right" else -1

    def move(e):
        return (c * e[0] - s * e[1], sg * (s * e[0] + c * e[1]))

    return co.Route((co.Pulley(centre, d, 0.0, side),), move(base.pull0), move(base.pullL))


@pytest.mark.parametrize("side, turn, k", [("right", 2.5, 0.2), ("left", -1.0, 3.0), ("left", 4.0, 0.2)])
def test_any_lone_frictionless_pulley_has_a_half_rod(side, turn, k):
    """Symmetry is not Route.single's alone: any pull directions and centre on either side."""
    d, phi, ell = 5.0, 2.4, 40.0
    route = _moved(d, phi, turn, side, (7.0, -3.0))
    frame = half_frame(route)
    assert frame is not None and abs(frame[0] - phi) < 1e-12
    f0 = _f0(d, phi, k, ell)
    half = co.solve_route(f0, route, ell=ell)
    whole = co.solve_route(f0, route, ell=ell, half=False)
    assert half.stats["rod"] == HALF_ROD
    _same(half, whole)
    # The whole rod's profile: its ends and contact where the whole rod has them.
    hp, wp = half.profile, whole.profile
    for key in ("x", "y", "theta", "n1"):
        assert abs(getattr(hp, key)[0] - getattr(wp, key)[0]) < 1e-8
        assert abs(getattr(hp, key)[-1] - getattr(wp, key)[-1]) < 1e-8
    # At the contact's ends, nodes of both profiles, the same point, tangent and tension.
    c = whole.contacts[0]
    for s in ((c.s_a,) if whole.regime == "point" else (c.s_b, c.s_c)):
        i, j = np.flatnonzero(np.abs(hp.s - s) < 1e-8)[0], np.flatnonzero(np.abs(wp.s - s) < 1e-8)[0]
        for key in ("x", "y", "theta", "n1"):
            assert abs(getattr(hp, key)[i] - getattr(wp, key)[j]) < 1e-8, (key, s)
    # Between, the same curve: linear interpolation between the nodes is off by h^2 kappa / 8.
    for key in ("x", "y"):
        assert np.allclose(np.interp(wp.s, hp.s, getattr(hp, key)), getattr(wp, key), atol=0.02)
    # and the same numbers as Route.single's (a rigid motion of the scene)
    _same(half, co.solve_route(f0, co.Route.single(d, 0.0, phi), ell=ell))


def test_no_half_rod_with_friction_or_several_pulleys():
    assert half_frame(co.Route.single(5.0, 0.1)) is None
    assert half_frame(co.Route.single(5.0, 0.0)) is not None
    two = co.Route((co.Pulley((0.0, 0.0), 5.0, 0.0, "right"), co.Pulley((20.0, 0.0), 5.0, 0.0, "right")),
                   (-1.0, 0.0), (1.0, 0.0))
    assert half_frame(two) is None
    sol = co.solve_route(0.02, co.Route.single(5.0, 0.35))
    assert sol.stats.get("rod") is None and not isinstance(sol, HalfRodSolution)
    with pytest.raises(ValueError, match="half=True"):
        co.solve_route(0.02, co.Route.single(5.0, 0.35), half=True)
    with pytest.raises(ValueError, match="half must be"):
        co.solve_route(0.02, co.Route.single(5.0, 0.0), half="yes")


def test_refusal_alike():
    """Where the arms cross (past pi at a large load), both rods refuse."""
    route = co.Route.single(5.0, 0.0, 4.0)
    with pytest.raises(co.NoEquilibriumError, match="the rod would touch itself") as exc:
        co.solve_route(0.05, route, half=True)
    assert "fail self_contact" in exc.value.detail and "half=False" in exc.value.detail
    with pytest.raises(co.NoEquilibriumError):
        co.solve_route(0.05, route, half=False)


@pytest.fixture(scope="module")
def arc():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.StrainWarning)
        route = _moved(5.0, 2.4, 0.7, "left", (2.0, 1.0))
        return co.solve_route(0.1, route), co.solve_route(0.1, route, half=False)


def test_sensitivities(arc):
    half, whole = arc
    h, w = half.sensitivities(), whole.sensitivities()
    assert set(h) == set(w)
    for q in ("s_b", "s_c", "wrap", "s_b0"):
        for p in ("f0", "xi", "ell", "d", "d0", "phi", "pull0", "pullL", "cx0", "cy0"):
            assert abs(h[q][p] - w[q][p]) <= 1e-6 * max(1.0, abs(w[q][p])), (q, p, h[q][p], w[q][p])
        assert math.isnan(h[q]["mu"]) and math.isnan(h[q]["mu0"])  # no friction on the half rod


def test_json_plot_stability(arc):
    half, whole = arc
    back = Solution.from_json(half.to_json())
    assert isinstance(back, HalfRodSolution)
    assert back.contacts == half.contacts and back.error == half.error
    assert np.array_equal(back.profile.x, half.profile.x)
    assert back.sensitivities()["s_b"]["f0"] == half.sensitivities()["s_b"]["f0"]
    rep, wrep = half.stability, whole.stability
    assert rep.stable is True and wrep.stable is True
    assert abs(rep.eigenvalue / wrep.eigenvalue - 1) < 1e-3
    import matplotlib
    matplotlib.use("Agg")
    assert half.plot() is not None
    assert "  regime   arc" in half.summary() and "s_b, s_c" in half.summary()
    with pytest.raises(ValueError, match="half rod"):
        error_estimate(half)


@pytest.mark.parametrize("k", [0.2, 3.0])
def test_guess_tol_and_ipopt(k):
    d, ell = 5.0, 40.0
    route = co.Route.single(d, 0.0, 2.0)
    f0 = _f0(d, 2.0, k, ell)
    cold = co.solve_route(f0, route, ell=ell)
    warm = co.solve_route(1.2 * f0, route, ell=ell, guess=cold)
    assert warm.stats["rod"] == HALF_ROD and "from the guess" in warm.stats["start"]
    assert warm.stats["method"] == "newton" and warm.error is not None
    _same(warm, co.solve_route(1.2 * f0, route, ell=ell, half=False))
    # a half rod's answer as the whole rod's guess (its path), and the other way round
    _same(co.solve_route(1.2 * f0, route, ell=ell, guess=cold, half=False), warm)
    whole = co.solve_route(f0, route, ell=ell, half=False)
    _same(co.solve_route(1.2 * f0, route, ell=ell, guess=whole), warm)
    fine = co.solve_route(f0, route, ell=ell, tol=1e-9)
    assert fine.stats["rod"] == HALF_ROD and max(fine.error.values()) < 1e-9 and len(fine.stats["ladder"]) >= 2
    _same(fine, co.solve_route(f0, route, ell=ell, tol=1e-9, half=False), 1e-9)
    ipopt = co.solve_route(f0, route, ell=ell, method="ipopt")
    assert ipopt.stats["method"] == "ipopt"
    _same(ipopt, cold)
    assert co.solve_route(f0, route, ell=ell, error=False).error is None
