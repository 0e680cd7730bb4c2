"""The loaded arm's curvature bound and the arc starts it rules out (route_starts.arc_reachable).

On the loaded arm (from s = 0 to the first contact) the force is the load, |n| = f0, and a free
arm has the first integral ``xi kappa^2 / 2 + n1 = n1(0)`` with ``kappa(0) = 0``; so
``xi kappa^2 / 2 <= 2 f0`` there. At an arc's touch-down the arm's curvature is the arc's, 1/R
(no moment jump), so an arc needs ``f0 >= xi / (4 R^2)``. These tests check each step on solved
rods, and that the cold solve no longer spends a start on an arc below that load.
"""
import contextlib
import math

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp import route_starts
from capstan_ocp.errors import ConvergenceError, NoEquilibriumError
from capstan_ocp.assembler import Mesh
from capstan_ocp.routes import Route, string_route

XI = 1.0 / 12.0
D, MU = 5.0, 0.35
R = 0.5 * (1.0 + D)
BOUND = XI / (4 * R ** 2)  # 2.31e-3


def _loaded_arm(sol):
    """The profile, and where it is the loaded arm (its first phase, up to s_a or s_b inclusive)."""
    p = sol.profile
    arm = p.phase == 0
    first = sol.s_a if sol.regime == "point" else sol.s_b
    assert np.isclose(p.s[arm][-1], first, rtol=0, atol=1e-9)
    return p, arm


@pytest.mark.parametrize("f0,phi_deg", [(2e-3, 90.0), (1e-3, 180.0), (0.02, 180.0), (0.3, 180.0), (1e-3, 300.0),
                                        (0.02, 90.0)])
def test_the_loaded_arm_keeps_its_first_integral_and_the_bound(f0, phi_deg):
    with pytest.warns(co.StrainWarning) if f0 > 0.05 else contextlib.nullcontext():
        sol = co.solve(f0, D, MU, phi=math.radians(phi_deg), stability=False, alternatives=False)
    p, arm = _loaded_arm(sol)
    assert arm.sum() > 10
    integral = XI * p.kappa[arm] ** 2 / 2 + p.n1[arm]
    assert np.allclose(integral, p.n1[0], rtol=0, atol=1e-7 * f0)
    assert abs(p.kappa[0]) < 1e-6 * math.sqrt(f0 / XI)  # the pulled end carries no moment
    assert np.max(np.abs(p.kappa[arm])) <= 2 * math.sqrt(f0 / XI) * (1 + 1e-9)


@pytest.mark.parametrize("f0", [0.02, 0.3])
def test_an_arc_touches_down_with_the_pulleys_curvature(f0):
    with pytest.warns(co.StrainWarning) if f0 > 0.05 else contextlib.nullcontext():
        sol = co.solve(f0, D, MU, stability=False, alternatives=False)
    assert sol.regime == "arc"
    p, arm = _loaded_arm(sol)
    assert np.isclose(abs(p.kappa[arm][-1]), 1 / R, rtol=1e-4)  # the arm's last node, at s_b
    assert f0 >= BOUND


def test_no_arc_below_the_bound():
    """Below xi / (4 R^2) the arc regime has no solution at all (IPOPT finds none), while just
    below the transition load, above the bound, it has one (of negative wrap)."""
    with pytest.raises(ConvergenceError):
        co.solve_regime(co.Scene(0.9 * BOUND, D, MU), "arc")
    f_star = co.transition_force(D, MU)
    assert f_star > BOUND
    assert co.solve_regime(co.Scene(0.95 * f_star, D, MU), "arc").margins["wrap"] < 0


def test_arc_reachable():
    route = Route.single(D, MU)
    assert not route_starts.arc_reachable(route, ("arc",), 0.9 * BOUND, XI)
    assert route_starts.arc_reachable(route, ("arc",), 1.01 * BOUND, XI)
    assert route_starts.arc_reachable(route, ("point",), 1e-6, XI)


def test_the_starts_skip_an_arc_below_the_bound(monkeypatch):
    """At phi = 250 degrees and f0 = 0.5 xi / (4 R^2) the string route's starts try the point alone
    and record the arc as not tried; above the bound the arc is tried."""
    tried = []
    select = route_starts.select

    def recording(route, kinds, f0, *args):
        tried.append((kinds, f0))
        return select(route, kinds, f0, *args)

    monkeypatch.setattr(route_starts, "select", recording)
    route = co.Route.single(D, MU, phi=math.radians(250))
    string = string_route(route)
    for f0, arc in ((0.5 * BOUND, False), (2 * BOUND, True)):
        tried.clear()
        failures = []
        try:
            route_starts._from_starts(route, string, f0, XI, 40.0, Mesh(), False, failures)
        except (ConvergenceError, NoEquilibriumError):
            pass
        assert (("arc",) in [k for k, _ in tried]) == arc
        assert any("not tried" in text for _, text in failures) == (not arc)
