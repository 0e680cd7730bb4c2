"""Regime selection and the transition force f0*."""
import re

import numpy as np
import pytest

import capstan_ocp as co


@pytest.mark.parametrize("d,mu", [(5.0, 0.0), (5.0, 0.35), (1.0, 0.35), (10.0, 0.35), (250.0, 0.15)])
def test_solve_and_transition_force_agree(d, mu):
    ell = 3480.0 if d > 100 else 40.0
    f_star, at_star = co.transition_force(d, mu, ell=ell, full_output=True)
    assert abs(at_star.margins["curvature_a0"]) < 1e-9  # the curvature bound is active at f0*
    below = co.solve(f_star * (1 - 1e-3), d, mu, ell=ell)
    above = co.solve(f_star * (1 + 1e-3), d, mu, ell=ell)
    assert below.regime == "point" and below.margins["curvature_a0"] > 0
    assert above.regime == "arc" and above.wrap > 0


@pytest.mark.parametrize("d,mu", [(5.0, 0.0), (5.0, 0.35)])
def test_the_two_regimes_meet_at_the_transition(d, mu):
    """At f0*, the point solution with kappa(a-) = -1/R is the arc solution of zero length."""
    f_star, point = co.transition_force(d, mu, full_output=True)
    arc = co.solve_regime(co.Scene(f_star, d, mu), "arc")
    assert abs(arc.wrap) < 1e-8
    assert np.isclose(arc.ratio, point.ratio, rtol=1e-9)
    assert np.isclose(arc.s_b, point.s_a, atol=1e-7) and np.isclose(arc.s_c, point.s_a, atol=1e-7)
    if mu > 0:
        # The point force becomes the lift-off force: lambda_b = 0 and lambda_c = lambda_a.
        assert np.isclose(arc.lambdas["c"], point.lambdas["a"], rtol=1e-7)


def test_regimes_on_both_sides_are_inadmissible_in_the_other():
    """Below f0* the arc would need a negative contact length; above it the point contact
    would be more curved than the cylinder (it would penetrate)."""
    f_star = co.transition_force(5.0, 0.35)
    arc_below = co.solve_regime(co.Scene(0.9 * f_star, 5.0, 0.35), "arc")
    assert arc_below.margins["wrap"] < 0 and not arc_below.admissible
    point_above = co.solve_regime(co.Scene(2 * f_star, 5.0, 0.35), "point")
    assert point_above.margins["curvature_a"] < 0 and not point_above.admissible


def test_one_call_at_any_load_no_sweep():
    """solve() picks the regime at any load directly, from a cold start."""
    for f0 in (1e-4, 1e-3, 1e-2, 1e-1, 0.5):
        sol = co.solve(f0, 5.0, 0.35)
        assert sol.admissible
        assert sol.regime == ("point" if f0 < co.transition_force(5.0, 0.35) else "arc")


def test_static_scene_is_half_a_rod_without_friction():
    sol = co.solve(2e-2, 5.0, 0.0)
    assert sol.half.regime_name == "static_arc" and sol.fl == sol.f0 and sol.ratio == 1.0
    regime = co.REGIMES["static_arc"]
    assert regime.half and not regime.friction and not any(getattr(p, "friction", False) for p in regime.phases)
    p = sol.profile
    # The mirrored profile is symmetric: x odd, y even, about s = ell/2.
    assert np.allclose(p.x, -p.x[::-1], atol=1e-13) and np.allclose(p.y, p.y[::-1], atol=1e-13)
    assert np.isclose(sol.s_b + sol.s_c, 40.0)


def test_warm_start_from_a_neighbour_gives_the_same_answer():
    cold = co.solve(2.1e-2, 5.0, 0.35)
    warm = co.solve(2.1e-2, 5.0, 0.35, guess=co.solve(2e-2, 5.0, 0.35))
    assert np.isclose(warm.ratio, cold.ratio, rtol=1e-11)
    # The cold start took IPOPT's iterations on the 8/16 mesh and Newton's on the default mesh.
    assert warm.stats["iterations"] <= cold.stats["cold_iterations"] + cold.stats["iterations"]


@pytest.mark.parametrize("d,mu,ell,phi", [(5.0, 0.35, 40.0, np.pi), (5.0, 0.0, 40.0, np.pi), (1.0, 1.0, 40.0, np.pi),
                                          (250.0, 0.15, 3480.0, np.pi), (5.0, 0.35, 40.0, 0.5), (5.0, 1e-4, 40.0, np.pi),
                                          (5.0, 0.35, 40.0, 3.5)])
def test_the_coarse_transition_force_that_orders_the_regimes(d, mu, ell, phi):
    """The transition problem on Mesh(4, 8) (refusals.SELECT_MESH, where a forced arc's check solves
    the arc below f0*): its f0* is within its own error estimate of the default mesh's (the route's
    two rungs, Mesh(2, 4) and Mesh(4, 8)), and the two regimes meet at the default mesh's f0*.
    (Up to 0.9 solve ordered its regimes by this f0*, and the test asked for 1e-5; since 0.10 the
    one-pulley route's coarse f0* is 1.25e-5 from the fine one and from the reference at d = 1,
    mu = 1, the cylinder's was 4.5e-6: both within their estimates, 8.4e-4 and 1.6e-3.)"""
    from capstan_ocp.solver import SELECT_MESH

    coarse, at = co.transition_force(d, mu, ell=ell, phi=phi, mesh=SELECT_MESH, full_output=True)
    fine = co.transition_force(d, mu, ell=ell, phi=phi)
    assert abs(coarse / fine - 1) <= at.error["f0"] and at.error["f0"] < 1e-3
    for f0, regime in ((fine, "point"), (fine * (1 + 2e-5), "arc"), (fine * (1 - 2e-5), "point")):
        assert co.solve(f0, d, mu, ell=ell, phi=phi, error=False).regime == regime


def test_a_regime_forced_on_the_wrong_side_of_f0_star_is_refused_alike():
    """The two mirror cases: a point contact forced above f0* and an arc forced below it are both
    NoEquilibriumErrors, each naming f0* and the sign condition that fails. Below f0* the arc of
    zero length at f0* (the point contact with its curvature bound active) continues with a
    negative wrap (the one-pulley route's arc solved from the transition solution's path, as the
    forced arc's check solves it); above it the point contact's R kappa(a-) + 1 is negative."""
    from capstan_ocp.cylinder_as_route import arc_below_transition
    from capstan_ocp.solver import DEFAULT_MESH

    f_star, at_star = co.transition_force(5.0, 0.35, full_output=True)
    below = arc_below_transition(co.Scene(f_star, 5.0, 0.35).key, DEFAULT_MESH)
    assert below.f0 == pytest.approx(f_star * (1 - 1e-3), rel=1e-14) and below.kinds == ("arc",)
    above = co.solve_regime(co.Scene(f_star * (1 + 1e-3), 5.0, 0.35), "point")
    assert below.wrap < 0 and above.margins["curvature_a"] < 0
    words = re.escape(f"f0* = {f_star:.4g}")
    with pytest.raises(co.NoEquilibriumError, match=f"below {words} an arc contact would have a negative length"):
        co.solve(1e-3, 5.0, 0.35, contact="arc")
    with pytest.raises(co.NoEquilibriumError, match=f"above {words} a point contact would penetrate the cylinder"):
        co.solve(2e-2, 5.0, 0.35, contact="point")
    # Forced on their own side, both are the answer.
    assert co.solve(1e-3, 5.0, 0.35, contact="point").admissible
    assert co.solve(2e-2, 5.0, 0.35, contact="arc").admissible
