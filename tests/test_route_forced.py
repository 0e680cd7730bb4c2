"""The one driver's forced contacts, sign conditions as NLP constraints and warm starts.

``solve_route(..., contact=...)`` solves one regime and refuses it where a sign condition fails;
``sign_conditions="nlp"`` puts the sign conditions into IPOPT's NLP; ``co.solve`` takes both (and
``guess=``) through the one-pulley route. The forced regimes are checked against the independent
quadrature reference (:mod:`capstan_ocp.reference`), which solves a given regime whatever its
admissibility.
"""
import math
import re
import warnings

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp import Pulley, Route
from capstan_ocp.assembler import NEWTON_OPTIONS
from capstan_ocp.as_route import as_route_solution
from capstan_ocp.reference import reference

TWO = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")], (0.0, -1.0), (0.0, 1.0))
R = (1 + 5.0) / 2


@pytest.mark.parametrize("f0,contact", [(2e-3, "point"), (2e-2, "arc"), (0.1, "arc")])
def test_a_forced_admissible_regime_is_the_references(f0, contact):
    sol = co.solve_route(f0, Route.single(5.0, 0.35), contact=contact)
    ref = reference(f0, 5.0, 0.35, contact)
    c = sol.contacts[0]
    assert sol.kinds == (contact,) and sol.alternatives == ()
    assert abs(sol.ratio / ref.ratio - 1) < 1e-9
    if contact == "point":
        assert abs(c.s_a - ref.s_a) < 1e-9 * 40
    else:
        assert abs(c.s_b - ref.s_b) < 1e-9 * 40 and abs(c.s_c - ref.s_c) < 1e-9 * 40
        assert abs(c.wrap - ref.wrap) < 1e-9
    assert sol.error["ratio"] < 1e-8


@pytest.mark.parametrize("f0", [5e-3, 2e-2])
def test_a_forced_point_above_the_transition_is_refused_with_the_references_solution(f0):
    """Above f0* = 0.003484 the point regime still has a solution, the reference's too: its driving
    arm leaves the contact curved into the cylinder, R kappa(a-) + 1 < 0. The refusal carries that
    solution, and names the curvature, not another regime's answer."""
    ref = reference(f0, 5.0, 0.35, "point")
    assert R * ref.kappa_out + 1 < 0  # the reference's own verdict
    with pytest.raises(co.NoEquilibriumError, match=r"contacts forced \(point\).*curved into the cylinder") as exc:
        co.solve_route(f0, Route.single(5.0, 0.35), contact="point")
    refused = exc.value.refused
    assert refused.kinds == ("point",) and "curvature_a0" in refused.failing
    assert abs(refused.ratio / ref.ratio - 1) < 1e-9 and abs(refused.contacts[0].s_a - ref.s_a) < 1e-9 * 40


@pytest.mark.parametrize("f0", [2e-2, 2e-3])
def test_forcing_the_selected_contacts_of_two_pulleys_gives_the_same_answer(f0):
    chosen = co.solve_route(f0, TWO)
    forced = co.solve_route(f0, TWO, contact=chosen.kinds)
    assert forced.kinds == chosen.kinds
    assert abs(forced.ratio / chosen.ratio - 1) < 1e-10
    for a, b in zip(forced.contacts, chosen.contacts):
        for k in ("s_a", "s_b", "s_c"):
            x, y = getattr(a, k), getattr(b, k)
            assert (math.isnan(x) and math.isnan(y)) or abs(x - y) < 1e-10 * 200


def test_forcing_points_where_the_rod_wraps_both_pulleys_is_refused():
    assert co.solve_route(2e-2, TWO).kinds == ("arc", "arc")
    with pytest.raises(co.NoEquilibriumError, match="contacts forced") as exc:
        co.solve_route(2e-2, TWO, contact=("point", "point"))
    assert {"curvature_a0", "curvature_a1"} <= set(exc.value.refused.failing)


@pytest.mark.parametrize("bad", ["arc", ("arc",), ("none", "none"), ("arc", "slide"), 3])
def test_a_bad_contact_is_a_value_error(bad):
    with pytest.raises(ValueError, match="^contact must"):
        co.solve_route(2e-2, TWO, contact=bad)


@pytest.mark.parametrize("f0", [2e-2, 2e-3])
def test_sign_conditions_in_the_nlp_of_a_route_give_the_margins_answer(f0):
    a = co.solve_route(f0, TWO)
    b = co.solve_route(f0, TWO, sign_conditions="nlp")
    assert a.kinds == b.kinds and b.stats["method"] == "ipopt" and b.stats["status"] == "Solve_Succeeded"
    assert abs(a.ratio / b.ratio - 1) < 1e-10


def test_sign_conditions_in_the_nlp_refuse_a_forced_regime_alike():
    """IPOPT finds the constrained NLP infeasible; the square system from the same start shows which
    condition fails, and the refusal is the margins' one."""
    with pytest.raises(co.NoEquilibriumError) as margins:
        co.solve_route(2e-2, TWO, contact=("point", "point"))
    with pytest.raises(co.NoEquilibriumError) as nlp:
        co.solve_route(2e-2, TWO, contact=("point", "point"), sign_conditions="nlp")
    assert str(margins.value) == str(nlp.value)
    assert set(margins.value.refused.failing) == set(nlp.value.refused.failing)
    assert nlp.value.refused.stats["sign_conditions"].startswith("nlp: ")


def test_bad_sign_conditions_is_a_value_error():
    with pytest.raises(ValueError, match="^sign_conditions must be 'margins' or 'nlp'"):
        co.solve_route(2e-2, TWO, sign_conditions="barrier")


def test_a_cylinders_solution_is_the_one_pulley_routes_without_a_solve():
    """The same unknowns renamed: the route's NLP residual at them is already below Newton's tolerance."""
    sol = co.solve(2e-2, 5.0, 0.35, phi=2.0)
    as_route = as_route_solution(sol)
    assert float(as_route.values["residual"][0]) <= NEWTON_OPTIONS["abstol"]
    assert as_route.ratio == sol.ratio and as_route.kinds == (sol.regime,)
    c = as_route.contacts[0]
    assert (c.s_b, c.s_c, c.wrap) == (sol.s_b, sol.s_c, sol.wrap)
    assert np.allclose(as_route.profile.x, sol.profile.x, rtol=0, atol=1e-12)


def test_solve_with_a_guess_and_forced_contacts_goes_by_the_route():
    cold = co.solve(2.1e-2, 5.0, 0.35)
    warm = co.solve(2.1e-2, 5.0, 0.35, guess=co.solve(2e-2, 5.0, 0.35))
    assert warm.stats["start"] == "the guess" and abs(warm.ratio / cold.ratio - 1) < 1e-10
    forced = co.solve(2.1e-2, 5.0, 0.35, contact="arc")
    assert "the contacts forced" in forced.stats["start"] and abs(forced.ratio / cold.ratio - 1) < 1e-10


def test_a_guess_of_either_type_serves_either_entry_point():
    """A cylinder's Solution warm-starts solve_route, and a one-pulley RouteSolution co.solve: the same
    answer as from cold (0.10 raised KeyError and AttributeError)."""
    route = Route.single(5.0, 0.35)
    cold = co.solve(2.2e-2, 5.0, 0.35)
    from_cylinder = co.solve_route(2.2e-2, route, ell=40.0, guess=co.solve(2e-2, 5.0, 0.35))
    from_route = co.solve(2.2e-2, 5.0, 0.35, guess=co.solve_route(2e-2, route, ell=40.0))
    assert from_cylinder.stats["start"] == "the guess" and from_route.stats["start"] == "the guess"
    assert abs(from_cylinder.ratio / cold.ratio - 1) < 1e-10 and abs(from_route.ratio / cold.ratio - 1) < 1e-10


def test_a_guess_from_across_the_transition_load_falls_back_to_the_cold_solve():
    """An arc's guess at a load below f0* (0.003484) leads to no admissible arc; the point contact
    there is still found, from cold, where 0.10's first draft refused with a ConvergenceError."""
    sol = co.solve(2e-3, 5.0, 0.35, guess=co.solve(2e-2, 5.0, 0.35))
    cold = co.solve(2e-3, 5.0, 0.35)
    assert sol.regime == "point" and sol.stats["start"] != "the guess"
    assert abs(sol.ratio / cold.ratio - 1) < 1e-10


def test_an_alternative_returned_in_the_answers_place_has_its_error_estimate():
    """Past half a turn the stability rule may return a stable alternative instead of the selection's
    answer; it carries an error estimate as every answer does (error=True)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sol = co.solve(1e-3, 5.0, 0.35, phi=math.radians(200))
    assert sol.error is not None and sol.error["ratio"] < 1e-8


@pytest.mark.parametrize("mu", [0.35, 0.0])
def test_a_forced_arc_below_the_transition_load_is_refused_naming_it(mu):
    """As co.solve's: the arc's branch just below the transition load has a negative wrap, so below
    it the contact would have a negative length; the load named is transition_force's f0*."""
    with pytest.raises(co.NoEquilibriumError, match="would have a negative length") as exc:
        co.solve_route(1e-3, Route.single(5.0, mu), ell=40.0, contact="arc")
    named = float(re.search(r"transition load ([0-9.e-]+)", str(exc.value)).group(1))
    assert named == pytest.approx(co.transition_force(5.0, mu), rel=1e-3)
    assert exc.value.refused.contacts[0].wrap < 0
