"""Routes with bending (issue 17): one rod over several pulleys, each contact found.

Every fact is derived here from something independent of the route solver: the quadrature
reference of one cylinder (capstan_ocp.reference: first integrals and scipy, no collocation; co.solve
is a one-pulley route inside, so it is no check of one), the exact mirror symmetry of a pulley on the rod's left, the separation of far-apart
pulleys, the thick-rod string law, and the energy balance of a frictionless route.
"""
import math
import warnings

import numpy as np
import pytest

import capstan_ocp as co
import capstan_ocp.route_regime_solve
import capstan_ocp.route_solver
from capstan_ocp.limits import string_limit
from capstan_ocp.reference import reference
from capstan_ocp.route_solver import check_route
from capstan_ocp.route_sweeps import varied
from capstan_ocp.routes import Pulley, Route, string_route

DEG = math.pi / 180

#: The belt of the issue: a drive pulley on the rod's right, an idler 150 thicknesses on, on its left.
BELT = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((150.0, 7.5), 8.0, 0.2, "left")],
             (0.0, -1.0), (0.0, 1.0))

#: The same two pulleys closer together (spans of a few tens of elastica lengths).
SHORT = Route([Pulley((0.0, 0.0), 5.0, 0.35, "right"), Pulley((40.0, 5.0), 8.0, 0.2, "left")],
              (0.0, -1.0), (0.0, 1.0))


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", (co.StrainWarning, co.MultipleEquilibriaWarning))
        yield


# Loads where co.solve has one equilibrium (past 200 degrees a load can have two: tests/test_wrap_angle.py).
ONE_PULLEY = [(30, 3e-4), (30, 3e-2), (90, 3e-4), (90, 3e-2), (150, 3e-3), (180, 3e-4), (180, 3e-2),
              (200, 3e-3), (200, 3e-2), (250, 3e-4), (300, 3e-4)]


def test_the_cylinders_sliding_regimes_are_generated_as_one_pulley_routes():
    """The generator writes the sliding regimes as they were written by hand before it, and a
    one-pulley route's NLP has the very same unknowns and equations (the route's NLP only takes
    the pulley's centre, side and pull directions as parameters besides)."""
    from capstan_ocp.assembler import problem, route_problem
    from capstan_ocp.regimes import REGIMES, Arc, Arm, Contact, route_regime

    assert REGIMES["sliding_point"].phases == (Arm("arm0", "f0"), Arm("arm1", "fl"))
    assert REGIMES["sliding_point"].joints == (Contact("a", "free", "free"),)
    assert REGIMES["sliding_arc"].phases == (Arm("arm0", "f0"), Arc("arc", True), Arm("arm1", "fl"))
    assert REGIMES["sliding_arc"].joints == (Contact("b", "free", "none"), Contact("c", "free", "free"))
    for kind in ("point", "arc"):
        assert route_regime((kind,), (True,), cylinder=True) == REGIMES[f"sliding_{kind}"]
        one, route = problem(f"sliding_{kind}"), route_problem(route_regime((kind,), (True,)))
        assert one.n_eq == route.n_eq and [b.size for b in one.unknowns.blocks] == \
            [b.size for b in route.unknowns.blocks]


def _same_as_reference(sol, ref, ell: float) -> bool:
    """A one-pulley route's answer against the quadrature reference: the contact kind, fl/f0 to
    1e-9 and the contact's arclengths to 1e-9 ell (tests/test_independent_check.py's tolerances)."""
    (c,) = sol.contacts
    if c.kind != ref.regime or abs(sol.ratio / ref.ratio - 1) > 1e-9:
        return False
    if c.kind == "point":
        return abs(c.s_a - ref.s_a) < 1e-9 * ell
    return abs(c.s_b - ref.s_b) < 1e-9 * ell and abs(c.s_c - ref.s_c) < 1e-9 * ell and abs(c.wrap - ref.wrap) < 1e-9


@pytest.mark.parametrize("degrees, f0", ONE_PULLEY)
def test_a_one_pulley_route_agrees_with_the_reference(degrees, f0):
    """Route.single(d, mu, phi) is the cylinder of co.solve's scene, at the origin with its load
    lines: the route's answer is the reference's equilibrium of its contact kind on the branch
    through f0*, to 1e-9. At 250 degrees that branch's equilibrium is the alternative (the
    answer is the one the string route reaches; tests/test_wrap_angle.py), and it is found."""
    phi = degrees * DEG
    route = co.solve_route(f0, Route.single(5.0, 0.35, phi), ell=40.0, stability=False)  # the selection, untested
    assert route.admissible and route.error is not None and route.error["ratio"] * route.ratio < 1e-7
    found = [route, *route.alternatives]
    kinds = {s.contacts[0].kind for s in found}
    refs = [reference(f0, 5.0, 0.35, kind, phi=phi) for kind in sorted(kinds)]
    assert any(_same_as_reference(s, ref, 40.0) for s in found for ref in refs)
    if not route.alternatives:
        assert any(_same_as_reference(route, ref, 40.0) for ref in refs)


def _moved(route: Route, turn: float, centre: tuple, side: str) -> Route:
    """A one-pulley route moved rigidly: mirrored in the pulley's horizontal line onto ``side``,
    turned by ``turn`` about the pulley's centre, and the centre put at ``centre``."""
    (q,) = route.pulleys
    sg = 1.0 if side == "right" else -1.0
    c, s = math.cos(turn), math.sin(turn)

    def moved(v):
        x, y = v[0], sg * v[1]
        return (c * x - s * y, s * x + c * y)

    return Route((Pulley(centre, q.d, q.mu, side),), moved(route.pull0), moved(route.pullL))


@pytest.mark.parametrize("degrees, f0, turn, side", [(180, 1e-4, 0.0, "right"), (90, 3e-4, 2.0, "left"),
                                                     (30, 1e-3, -2.5, "right"), (170, 3e-4, 4.0, "left")])
def test_a_lone_pulley_far_below_its_transition_starts_from_the_elastica_tails(degrees, f0, turn, side):
    """Below its estimated transition load a lone pulley starts from the elastica tails
    (route_paths.tail_path), in whatever place and orientation, on either side of the rod: the
    rod moved rigidly is the same rod, so the answer is the reference's point contact of the
    cylinder's scene, to 1e-9."""
    route = _moved(Route.single(5.0, 0.35, degrees * DEG), turn, (7.0, -3.0), side)
    sol = co.solve_route(f0, route, ell=40.0, stability=False)
    assert sol.stats["start"] == "elastica tails (point)"
    assert _same_as_reference(sol, reference(f0, 5.0, 0.35, "point", phi=degrees * DEG), 40.0)


@pytest.mark.parametrize("degrees, f0", [(250, 1e-3), (300, 5.62e-4)])
def test_a_one_pulley_route_reports_the_second_equilibrium(degrees, f0):
    """Past 200 degrees these loads have two admissible point contacts: the one the string route
    reaches, and the reference's, on the branch through f0*. The route returns the first, reports
    the second as its alternative (to 1e-9 of the reference), and warns."""
    phi = degrees * DEG
    with pytest.warns(co.MultipleEquilibriaWarning, match="second admissible equilibrium"):
        route = co.solve_route(f0, Route.single(5.0, 0.35, phi), ell=40.0, stability=False)  # the selection
    ref = reference(f0, 5.0, 0.35, "point", phi=phi)
    (other,) = route.alternatives
    assert other.admissible and _same_as_reference(other, ref, 40.0)
    assert route.kinds == ("point",) and route.ratio < 0.5 * ref.ratio and route.contacts[0].s_a < ref.s_a - 5
    assert "also     point, fl/f0=" in route.summary() and route.as_dict()["alternatives"][0]["kinds"] == ["point"]
    assert co.solve_route(f0, Route.single(5.0, 0.35, phi), ell=40.0, alternatives=False,
                          stability=False).alternatives == ()


def test_the_lever_next_to_the_loaded_end_is_reported_as_a_second_equilibrium():
    """phi = 200 degrees, f0 = 3e-3: co.solve returns fl/f0 = 1.748. A sweep of co.solve from
    f0 = 1e-5, where the rod is a lever with its contact next to the loaded end, follows that
    lever up to this load (fl/f0 = 7.7e-4): a second admissible equilibrium, which the route
    reports (found by its loading path); its answer is the reference's, on the branch through f0*."""
    phi = 200 * DEG
    lever = co.sweep(np.geomspace(1e-5, 3e-3, 16), 5.0, 0.35, phi=phi, error=False)[-1]
    assert lever.admissible and lever.s_a < 1.0 and lever.ratio < 1e-3
    with pytest.warns(co.MultipleEquilibriaWarning,
                      match=r"second admissible equilibrium.*its stability not tested.*reached from the string route"):
        route = co.solve_route(3e-3, Route.single(5.0, 0.35, phi), ell=40.0)
    assert _same_as_reference(route, reference(3e-3, 5.0, 0.35, "point", phi=phi), 40.0)
    assert [a.ratio for a in route.alternatives] == pytest.approx([lever.ratio], rel=1e-9)
    assert route.alternatives[0].contacts[0].s_a == pytest.approx(lever.s_a, rel=1e-9)


def test_no_alternatives_are_looked_for_below_half_a_turn():
    route = co.solve_route(2e-2, BELT, ell=420.0)
    assert all(string_route(BELT).wraps < math.pi) and route.alternatives == ()


def test_tol_refines_until_two_meshes_agree_and_the_difference_bounds_the_error():
    """From a mesh of 2 + 4 intervals the ladder splits every interval until fl/f0 and the contact
    arclengths agree to tol on two successive meshes; the answer is then within tol of one on a
    mesh four times finer still."""
    tol = 1e-7
    sol = co.solve_route(2e-2, BELT, ell=420.0, mesh=co.Mesh(2, 4), tol=tol)
    ladder = sol.stats["ladder"]
    assert len(ladder) >= 3 and ladder[-1][0] == str(sol.mesh)
    assert sol.error["ratio"] == pytest.approx(abs(ladder[-1][1] / ladder[-2][1] - 1), rel=1e-12)
    assert sol.error["ratio"] < tol
    fine = co.solve_route(2e-2, BELT, ell=420.0, mesh=co.Mesh(4 * sol.mesh.arm, 4 * sol.mesh.arc))
    assert fine.kinds == sol.kinds
    assert abs(sol.ratio / fine.ratio - 1) < tol
    for a, b in zip(sol.contacts, fine.contacts):
        assert abs(a.s_b / b.s_b - 1) < tol and abs(a.s_c / b.s_c - 1) < tol


def test_a_tolerance_out_of_reach_is_said_so():
    with pytest.raises(co.ToleranceNotReached, match=r"^route: tol=1e-15 not reached"):
        co.solve_route(2e-2, BELT, ell=420.0, tol=1e-15)
    for bad in (0.0, 1.0, float("nan")):
        with pytest.raises(ValueError, match=r"^tol must be"):
            co.solve_route(2e-2, BELT, ell=420.0, tol=bad)


def test_a_one_pulley_route_extensible():
    route = co.solve_route(0.1, Route.single(5.0, 0.3), ell=40.0, extensible=True)
    assert _same_as_reference(route, reference(0.1, 5.0, 0.3, "arc", extensible=True), 40.0)


def _incoming_outgoing_angles(sol):
    """Travel directions of the straight parts of a two-pulley solution: in, the span, out."""
    v = sol.values
    th0 = math.atan2(-sol.route.pull0[1], -sol.route.pull0[0])
    th1 = math.atan2(float(v["arm1.ny"][0]), float(v["arm1.nx"][0]))
    thL = math.atan2(sol.route.pullL[1], sol.route.pullL[0])
    return th0, th1, thL


@pytest.mark.parametrize("f0", [2e-3, 2e-2])
def test_far_apart_pulleys_multiply(f0):
    """With spans and arms many elastica lengths long, each pulley sees straight lines far off:
    fl/f0 is the product of the single-pulley ratios, each at its own wrap (the angle between
    the solution's own incoming and outgoing force lines) and its own incoming tension, up to
    tails of exp(-60). The idler lies on the rod's left: its single-cylinder twin is its mirror
    image (same ratio), so this also checks the mirrored equations' signs."""
    sol = co.solve_route(f0, BELT, ell=420.0)
    th0, th1, thL = _incoming_outgoing_angles(sol)
    phi0 = (th0 - th1) % (2 * math.pi)  # right: clockwise
    phi1 = (thL - th1) % (2 * math.pi)  # left: counter-clockwise
    # Each pulley alone: the quadrature reference (no collocation) of the kind the route found.
    first = reference(f0, 5.0, 0.35, sol.kinds[0], phi=phi0, ell=260.0)
    second = reference(sol.contacts[0].tension_out, 8.0, 0.2, sol.kinds[1], phi=phi1, ell=260.0)
    assert sol.contacts[0].ratio == pytest.approx(first.ratio, rel=1e-10)
    assert sol.contacts[1].ratio == pytest.approx(second.ratio, rel=1e-10)
    assert sol.ratio == pytest.approx(first.ratio * second.ratio, rel=1e-10)
    assert sol.contacts[1].tension_out == pytest.approx(sol.fl, rel=1e-13)


def test_a_pulley_the_rod_passes_far_from_is_none_and_changes_nothing():
    """An idler 33 thicknesses to the side of the span (on the rod's left, as declared): the
    taut string clears it, so it is 'none'; its clearance is its margin and the answer is that
    of the route without it, to the last digits (the closure uses the first and last pulleys,
    the same in both)."""
    idler = Pulley((75.0, 40.0), 5.0, 0.3, "left")
    three = Route((BELT.pulleys[0], idler, BELT.pulleys[1]), BELT.pull0, BELT.pullL)
    for f0 in (2e-3, 2e-2):
        with_idler, without = co.solve_route(f0, three, ell=420.0), co.solve_route(f0, BELT, ell=420.0)
        assert with_idler.kinds[1] == "none" and with_idler.kinds[::2] == without.kinds
        assert with_idler.ratio == pytest.approx(without.ratio, rel=1e-12)
        gap = with_idler.contacts[1].margins["clearance1"]
        assert 10 < gap < 12  # about (33 - 3) / 2.75 contact radii
        assert with_idler.contacts[1].tension_in == with_idler.contacts[1].tension_out
    # On the wrong side the same idler must be touched: the rod goes round it, and its friction adds.
    wrong = Route((BELT.pulleys[0], Pulley((75.0, 40.0), 5.0, 0.3, "right"), BELT.pulleys[1]), BELT.pull0, BELT.pullL)
    round_it = co.solve_route(2e-2, wrong, ell=420.0)
    assert round_it.kinds[1] in ("point", "arc") and round_it.contacts[1].ratio > 1.1


def test_vanishing_bending_stiffness_gives_the_product_of_thick_rod_laws():
    """As xi -> 0 at a fixed load, the rod becomes a thick string: each pulley multiplies the
    tension by the thick-rod capstan law at its string wrap (capstan_ocp.limits, derived in
    tests/test_string_limit.py), and fl/f0 tends to their product, the deviation shrinking
    about as fast as xi."""
    w = string_route(SHORT).wraps
    law = string_limit(5.0, 0.35, w[0]).ratio * string_limit(8.0, 0.2, w[1]).ratio
    xis = [1e-2, 1e-3, 1e-4]
    dev = [abs(co.solve_route(0.02, SHORT, xi=xi, ell=120.0).ratio / law - 1) for xi in xis]
    assert dev[0] > dev[1] > dev[2] and dev[2] < 3e-4
    assert all(b / a < 0.25 for a, b in zip(dev, dev[1:]))  # a tenth of xi: at least 4 times closer
    assert string_route(SHORT).ratio > law  # the classic law, exp(sum mu phi), is not the limit


@pytest.mark.parametrize("f0", [1e-3, 5e-2])
def test_a_frictionless_route_gives_the_static_answers(f0):
    """mu = 0: the route's full rod (no symmetry imposed) gives the static half rod's answers.

    Over frictionless pulleys the elastica's first integral ``H = n.d1 + xi kappa^2 / 2`` (``H' =
    kappa n2 - kappa n2 = 0`` on a free arm) is continuous at every contact: n1 and kappa are
    (no friction, no moment jump) at a point, and on a frictionless arc both are constant. At the
    free ends ``kappa = 0``, so ``f0 cos psi0 = fl cos psiL`` exactly, psi being the angle between
    the end's tangent and its load line: fl = f0 up to the arms' tails, whatever the route."""
    route = co.solve_route(f0, Route.single(5.0, 0.0), ell=40.0)
    (c,) = route.contacts
    static = reference(f0, 5.0, 0.0, c.kind)  # the static half rod, by quadrature
    assert abs(route.ratio - 1) < 1e-11
    if c.kind == "point":
        assert c.s_a == pytest.approx(static.s_a, rel=1e-10)
    else:
        assert (c.s_b, c.wrap) == pytest.approx((static.s_b, static.wrap), rel=1e-9)
    idlers = Route([Pulley(q.center, q.d, 0.0, q.side) for q in SHORT.pulleys], SHORT.pull0, SHORT.pullL)
    both = co.solve_route(f0, idlers, ell=120.0)
    line = both.centre_line()
    e0, eL = np.array(idlers.pull0), np.array(idlers.pullL)
    h0 = f0 * float(-e0 @ [math.cos(line["th"][0]), math.sin(line["th"][0])])
    hL = both.fl * float(eL @ [math.cos(line["th"][-1]), math.sin(line["th"][-1])])
    assert both.admissible and hL == pytest.approx(h0, rel=1e-10)
    assert abs(both.ratio - 1) < (2e-4 if f0 < 1e-2 else 1e-10)  # the tails: arms of 4 or 30 elastica lengths


def test_contacts_change_kind_at_their_own_transition_loads():
    """Each pulley has its own transition load, located directly (f0 unknown, the curvature bound
    of that pulley's point contact active). On one pulley it is co.transition_force's f0*; on two,
    the sweep goes arc/arc -> point/arc -> point/point, and the kinds just either side of each
    located load are the ones it separates: a mixed route comes out between them."""
    one = co.route_transitions(Route.single(5.0, 0.35), ell=40.0, f0_range=(1e-4, 0.1), points=12)
    assert one.keys() == {0} and one[0] == pytest.approx(co.transition_force(5.0, 0.35), rel=1e-10)
    loads = co.route_transitions(SHORT, ell=120.0, f0_range=(1e-3, 5e-2), points=15)
    assert loads.keys() == {0, 1} and loads[1] < loads[0]
    for i, f in loads.items():
        above, below = (co.solve_route(f * k, SHORT, ell=120.0) for k in (1.01, 1 / 1.01))
        assert above.kinds[i] == "arc" and below.kinds[i] == "point"
    mixed = co.solve_route(math.sqrt(loads[0] * loads[1]), SHORT, ell=120.0)
    assert mixed.kinds == ("point", "arc") and mixed.admissible


def test_a_sweep_follows_the_cold_solves():
    f0s = np.geomspace(5e-2, 1e-3, 8)
    swept = co.sweep_route(f0s, SHORT, ell=120.0)
    assert [s.f0 for s in swept] == list(f0s)
    for s in swept:
        cold = co.solve_route(s.f0, SHORT, ell=120.0)
        assert s.kinds == cold.kinds and s.ratio == pytest.approx(cold.ratio, rel=1e-9)
    assert {tuple(s.kinds) for s in swept} == {("arc", "arc"), ("point", "arc"), ("point", "point")}


@pytest.mark.parametrize("vary, values", [("mu1", [0.1, 0.2, 0.3]), ("cx1", [40.0, 50.0, 60.0]),
                                          ("xi", [1 / 12, 0.05, 0.02]), ("d0", [5.0, 7.0, 9.0])])
def test_a_sweep_along_any_scalar_of_the_route(vary, values):
    """Any scalar of a route is swept by continuation (a pulley's field named with its index):
    each point is the cold solve of that scene."""
    swept = co.sweep_route(values, SHORT, ell=120.0, vary=vary, f0=2e-2)
    for v, s in zip(values, swept):
        route, f0, xi, ell = varied(SHORT, 2e-2, 1 / 12, 120.0, vary, v)
        assert s.route == route and s.xi == xi
        cold = co.solve_route(f0, route, xi, ell)
        assert s.kinds == cold.kinds and s.ratio == pytest.approx(cold.ratio, rel=1e-9)


def test_bad_sweeps_are_value_errors_before_any_solve():
    with pytest.raises(ValueError, match=r"^vary must be one of f0, xi, ell or a pulley's field .* 0\.\.1, got 'mu2'"):
        co.sweep_route([0.1], SHORT, ell=120.0, vary="mu2", f0=2e-2)
    with pytest.raises(ValueError, match=r"^f0 must be given when 'xi' is swept"):
        co.sweep_route([0.1], SHORT, ell=120.0, vary="xi")
    with pytest.raises(ValueError, match=r"^pulleys 0 and 1 overlap"):  # the last scene, checked first
        co.sweep_route([40.0, 2.0], SHORT, ell=120.0, vary="cx1", f0=2e-2)


def test_results_have_names():
    sol = co.solve_route(2e-2, BELT, ell=420.0)
    assert sol.kinds == ("arc", "arc") and len(sol.contacts) == 2
    c = sol.contacts[1]
    assert c.pulley == 1 and c.kind == "arc" and c.s_b < c.s_c and 0 < c.wrap < math.pi
    assert {"clearance1", "wrap_arc1", "p2_arc1", "lambda_c1", "curvature_c1"} <= set(c.margins)
    assert sol.classic == pytest.approx(math.exp(0.35 * math.pi / 2 + 0.2 * math.pi / 2), rel=1e-12)
    d = sol.as_dict()
    assert d["ratio"] == sol.ratio and [x["kind"] for x in d["contacts"]] == ["arc", "arc"]
    lines = sol.summary().splitlines()
    assert len(lines) == 3 and "pulley 1: arc" in lines[2]
    assert repr(sol).startswith("Solution f0 = 0.02")


@pytest.mark.parametrize("make, match", [
    (lambda: Route([Pulley((0, 0), 5.0, 0.3), Pulley((4, 0), 5.0, 0.3, "left")], (0, -1), (0, 1)), "overlap"),
    (lambda: Route([Pulley((0, 0), 5.0, 0.3), Pulley((6, 0), 5.0, 0.3, "left")], (0, -1), (0, 1)), "too close"),
    (lambda: Route([Pulley((0, 0), 5.0, 0.3)], (0, 0), (0, 1)), "pull0 must be a non-zero direction"),
    (lambda: Route([Pulley((0, 0), 5.0, 0.3)], (0, -1), (math.nan, 1)), "pullL x must be a finite"),
    (lambda: Route([Pulley((0, 0), -5.0, 0.3)], (0, -1), (0, 1)), "d must be > 0"),
    (lambda: Route([Pulley((0, 0), 5.0, 0.3, "up")], (0, -1), (0, 1)), "side must be"),
    (lambda: Route([], (0, -1), (0, 1)), "pulleys must be a non-empty"),
])
def test_bad_routes_are_value_errors(make, match):
    with pytest.raises(ValueError, match=match):
        check_route(make(), 1 / 12, 400.0)


def test_bad_rods_and_loads_are_value_errors_before_any_solve():
    with pytest.raises(ValueError, match=r"^ell must exceed 51\.859\d* for this route"):
        co.solve_route(2e-2, SHORT, ell=40.0)
    with pytest.raises(ValueError, match=r"^f0 must be > 0"):
        co.solve_route(-1.0, SHORT)
    with pytest.raises(ValueError, match=r"^xi must be > 0"):
        co.solve_route(2e-2, SHORT, xi=0.0)
    with pytest.raises(ValueError, match=r"^route must be"):
        co.solve_route(2e-2, [Pulley((0, 0), 5.0)])


# --------------------------------------------------------------------------- sensitivities

def _rotated(v, a):
    return (math.cos(a) * v[0] - math.sin(a) * v[1], math.sin(a) * v[0] + math.cos(a) * v[1])


@pytest.mark.parametrize("p", ["f0", "xi", "pull0", "pullL", "d0", "mu0", "d1", "mu1", "cx1", "cy1"])
def test_route_sensitivities_match_central_differences(p):
    """d(fl/f0)/dp and d(s_b1)/dp by the implicit function theorem against central differences of
    warm solves on the same mesh widths (Newton from the solution, method="auto"), every other parameter held."""
    sol = co.solve_route(2e-2, SHORT, ell=120.0)
    assert sol.kinds == ("arc", "arc")
    S = sol.sensitivities()
    scene = {"f0": 2e-2, "xi": 1 / 12, "ell": 120.0}

    def at(value):
        if p in scene:
            kw = dict(scene, **{p: value})
            return co.solve_route(kw["f0"], SHORT, kw["xi"], kw["ell"], guess=sol, error=False)
        if p.startswith("pull"):
            route = Route(SHORT.pulleys, _rotated(SHORT.pull0, value) if p == "pull0" else SHORT.pull0,
                          _rotated(SHORT.pullL, value) if p == "pullL" else SHORT.pullL)
        else:
            route = varied(SHORT, 2e-2, 1 / 12, 120.0, p, value)[0]
        return co.solve_route(2e-2, route, 1 / 12, 120.0, guess=sol, error=False)

    base = scene.get(p, 0.0 if p.startswith("pull") else None)
    if base is None:
        q = SHORT.pulleys[int(p[-1])]
        base = {"d": q.d, "mu": q.mu, "cx": q.center[0], "cy": q.center[1]}[p[:-1]]
    h = 1e-6 * max(abs(base), 1.0)
    up, down = at(base + h), at(base - h)
    assert abs((up.ratio - down.ratio) / (2 * h) / S["ratio"][p] - 1) < 1e-6
    fd = (up.contacts[1].s_b - down.contacts[1].s_b) / (2 * h)
    assert abs(fd - S["s_b1"][p]) < 1e-6 * max(abs(S["s_b1"][p]), 1.0)


@pytest.mark.parametrize("f0", [3e-4, 2e-2])
def test_one_pulley_route_sensitivities_are_the_references_differences(f0):
    """Route.single(d, mu, phi) pulls along e0 = (-sin b, -cos b), eL = (sin b, -cos b) with
    b = (pi - phi)/2: turning phi by dphi turns pull0 by +dphi/2 and pullL by -dphi/2
    counter-clockwise, so d/dphi = (d/dpull0 - d/dpullL)/2. Every derivative then equals the
    central difference of the quadrature reference (steps of 1e-5 relative: the difference's
    error is about 1e-8 relative, its round-off and truncation together), and those of the
    transition load the central differences of the reference's transition force."""
    from capstan_ocp.reference import reference_transition

    phi = 2.0
    route = co.solve_route(f0, Route.single(5.0, 0.35, phi), ell=40.0)
    kind = route.kinds[0]
    scene = {"f0": f0, "d": 5.0, "mu": 0.35, "xi": 1 / 12, "ell": 40.0, "phi": phi}
    lengths = ["s_a"] if kind == "point" else ["s_b", "s_c", "wrap"]

    def quantities(**kw):
        sc = {**scene, **kw}
        ref = reference(sc["f0"], sc["d"], sc["mu"], kind, sc["xi"], sc["ell"], phi=sc["phi"])
        return {"ratio": ref.ratio, "fl": ref.fl, **{q: getattr(ref, q) for q in lengths}}

    R = route.sensitivities()
    names = {"f0": "f0", "xi": "xi", "ell": "ell", "d": "d0", "mu": "mu0"}
    for p in [*names, "phi"]:
        h = 1e-5 * scene[p]
        up, down = quantities(**{p: scene[p] + h}), quantities(**{p: scene[p] - h})
        for q in ["ratio", "fl", *lengths]:
            fd = (up[q] - down[q]) / (2 * h)
            mine = R[q if q in ("ratio", "fl") else q + "0"]
            d_route = 0.5 * (mine["pull0"] - mine["pullL"]) if p == "phi" else mine[names[p]]
            assert d_route == pytest.approx(fd, rel=1e-6, abs=1e-8 * abs(up[q]) / scene[p]), (q, p)
    if kind == "point":
        at_star = co.route_transition(route, 0).sensitivities()["f0"]
        star = {"d": 5.0, "mu": 0.35, "xi": 1 / 12, "ell": 40.0, "phi": phi}
        for p, r in names.items():
            if p != "f0":
                h = 1e-5 * star[p]
                fd = (reference_transition(**{**star, p: star[p] + h}) - reference_transition(**{**star, p: star[p] - h})) / (2 * h)
                assert at_star[r] == pytest.approx(fd, rel=1e-6), p


# --------------------------------------------------------------------------- long end arms

@pytest.mark.parametrize("d, mu, phi, q", [(5.0, 0.35, math.pi, 1e6), (1.0, 1.0, 30 * DEG, 1e5),
                                           (1000.0, 1.0, math.pi, 1e4)])
def test_string_like_one_pulley_routes_are_the_cylinders(d, mu, phi, q):
    """End arms of 2e4 to 1e6 elastica lengths (f0/xi = q): the route leaves their straight far
    parts out of its NLP, and agrees with the quadrature reference (whose arms are exact
    elastica tails, of any length) to 1e-10, arclengths included; its centre line is still the
    whole rod."""
    ell, xi = math.pi * (1 + d) + 40.0, 0.01 / q
    route = co.solve_route(0.01, Route.single(d, mu, phi), xi, ell)
    ref = reference(0.01, d, mu, "arc", xi, ell, phi=phi)
    assert route.cut > 0 and route.kinds == ("arc",)
    assert route.ratio == pytest.approx(ref.ratio, rel=1e-10)
    (c,) = route.contacts
    assert (c.s_b, c.s_c, c.wrap) == pytest.approx((ref.s_b, ref.s_c, ref.wrap), rel=1e-10)
    line = route.centre_line()
    assert line["s"][0] == 0 and line["s"][-1] == pytest.approx(ell, rel=1e-14)
    assert route.error is not None and route.error["ratio"] * route.ratio < 1e-8


@pytest.mark.parametrize("extensible", [False, True])
def test_long_end_arms_of_a_route_change_nothing_but_where_the_contacts_are(extensible):
    """SHORT with a rod of 400 and of 20000 thicknesses: the end arms of the long rod are 5000
    elastica lengths long and are cut. The extra length goes to the end arms, S0 to the loaded
    one with S0 (1 + f0 eps) = S1 (1 + fl eps), so every contact moves by S0 along the rod and
    fl/f0 is unchanged (to the exponentially small tails, and the error estimates)."""
    short = co.solve_route(2e-2, SHORT, ell=400.0, extensible=extensible)
    long = co.solve_route(2e-2, SHORT, ell=20000.0, extensible=extensible)
    assert short.cut == 0 and long.cut > 0 and long.kinds == short.kinds == ("arc", "arc")
    assert abs(long.ratio - short.ratio) < long.error["ratio"] * long.ratio + short.error["ratio"] * short.ratio
    eps = 1.0 if extensible else 0.0
    S0 = 19600.0 * (1 + long.fl * eps) / (2 + (long.f0 + long.fl) * eps)
    for a, b in zip(long.contacts, short.contacts):
        assert a.s_b - b.s_b == pytest.approx(S0, abs=1e-6) and a.s_c - b.s_c == pytest.approx(S0, abs=1e-6)
        assert a.wrap == pytest.approx(b.wrap, abs=1e-8)


def test_a_sweep_keeps_its_cut_while_it_serves():
    """Along f0 the collocated end arms keep their cut while they stay within 1/4 and 4 times
    TAIL_LENGTHS elastica lengths, and each point equals a cold solve."""
    sols = co.sweep_route([2e-2, 2.5e-2, 3e-2], SHORT, ell=20000.0)
    assert len({s.cut for s in sols}) == 1 and sols[0].cut > 0
    cold = co.solve_route(3e-2, SHORT, ell=20000.0)
    assert sols[-1].ratio == pytest.approx(cold.ratio, rel=1e-9)


def test_a_driving_end_that_would_push_is_refused():
    """phi = pi, mu = 1, f0 = f0*/2: from the string route the point regime's equations converge to
    fl/f0 = -0.725, every other sign condition holding. The driving end is pulled (a cable or a
    load cell cannot push), so the margin fl/f0 >= 0 refuses it, and the active set goes on to
    the reference's point contact (quadrature)."""
    from capstan_ocp.route_paths import string_path

    f0 = 0.5 * co.transition_force(5.0, 1.0)
    route = Route.single(5.0, 1.0)
    path = string_path(route, string_route(route), f0, 1 / 12, 40.0, ("arc",))
    pushed = capstan_ocp.route_regime_solve.solve_route_regime(route, ("point",), f0, 1 / 12, 40.0, co.Mesh(), False, path=path)
    assert pushed.fl < 0 and pushed.failing == ["fl"]
    sol = co.solve_route(f0, route, ell=40.0)
    assert sol.fl > 0 and _same_as_reference(sol, reference(f0, 5.0, 1.0, "point"), 40.0)


def test_a_cut_that_the_contacts_moved_into_is_made_again():
    """d = 1, mu = 1, f0/xi = 1e6: the rod wraps 0.39 rad more than the string route, so a cut from
    the string route's lift-off leaves a driving arm of negative length. The cut is checked on
    the solution and made again from it; the route then agrees with the reference."""
    d, mu, xi = 1.0, 1.0, 1e-8
    ell = math.pi * (1 + d) + 40.0
    ref = reference(0.01, d, mu, "arc", xi, ell)
    route = co.solve_route(0.01, Route.single(d, mu), xi, ell)
    assert route.cut > 0 and route.margins["length_arm1"] > 0
    assert route.ratio == pytest.approx(ref.ratio, rel=1e-9)
    assert route.contacts[0].wrap == pytest.approx(ref.wrap, abs=1e-9) and ref.wrap - math.pi > 0.35


def test_a_refusal_by_self_contact_says_so():
    """phi = 240 degrees without friction: the arms cross below the pulley at every start, as on
    one cylinder (tests/test_input_and_failure.py), and the refusal names that edge of the model."""
    with pytest.raises(co.NoEquilibriumError, match=r"^no admissible equilibrium of the route at f0 = 0\.02: the rod "
                                                     r"would touch itself, and self-contact is not modelled\.$") as exc:
        co.solve_route(2e-2, Route.single(5.0, 0.0, 240 * DEG), ell=40.0)
    assert "fail self_contact" in exc.value.detail
    with pytest.raises(co.NoEquilibriumError, match="the rod would touch itself"):
        co.solve(2e-2, 5.0, 0.0, phi=240 * DEG)


def test_co_solve_is_a_one_pulley_route_inside():
    """phi = 200 degrees, f0 = 3e-5: the cylinder's own starts (the f0*-ordered regimes that
    method="ipopt" tries first) end on inadmissible roots, but the rod has an equilibrium, the
    lever with its contact next to the loaded end that co.solve returns at f0 = 1e-5 and that a
    sweep from there follows. co.solve solves a sliding load as a one-pulley route and finds
    it; method="ipopt" asks the route before it refuses. At phi = pi below the small-load edge of
    the point branch there is none, and the refusal says so before any search."""
    phi = 200 * DEG
    lever = co.sweep(np.geomspace(1e-5, 3e-5, 5), 5.0, 0.35, phi=phi, error=False)[-1]
    sol = co.solve(3e-5, 5.0, 0.35, phi=phi, stability=False)  # (the selection, untested: docs/stability.md)
    assert sol.admissible and sol.regime == "point" and sol.s_a < 1.0
    assert sol.ratio == pytest.approx(lever.ratio, rel=1e-9) and sol.s_a == pytest.approx(lever.s_a, rel=1e-9)
    assert "(the one-pulley route's start: " in sol.stats["cold_start"]
    assert sol.error["ratio"] < 1e-9
    # the cylinder's starts fail, then the route's
    checked = co.solve(3e-5, 5.0, 0.35, phi=phi, method="ipopt", stability=False)
    assert checked.ratio == pytest.approx(lever.ratio, rel=1e-9)
    with pytest.raises(co.NoEquilibriumError, match="the load is below 5.297e-05, where the sliding point contact"):
        co.solve(3e-5, 5.0, 0.35)


def test_sensitivities_of_arclengths_count_the_straight_part_left_out():
    """With a cut on the extensible rod S0 = cut (1 + fl)/(2 + f0 + fl) moves with the loads, and
    every arclength with it: d s_b/d f0 against central differences, on a route of 20000
    thicknesses (5026 thicknesses per unit load, mostly the stretch of the long loaded arm) and on
    the cylinder (f0/xi = 1e6)."""
    sol = co.solve_route(2e-2, SHORT, ell=20000.0, extensible=True)
    assert sol.cut > 0
    h = 1e-6
    up, down = (co.solve_route(2e-2 + k * h, SHORT, ell=20000.0, extensible=True, guess=sol,
                               error=False) for k in (1, -1))
    fd = (up.contacts[1].s_b - down.contacts[1].s_b) / (2 * h)
    assert sol.sensitivities()["s_b1"]["f0"] == pytest.approx(fd, rel=1e-6)
    ell = 6 * math.pi + 40.0
    cyl = co.solve(0.01, 5.0, 0.35, xi=1e-8, ell=ell, extensible=True)
    assert cyl.cut > 0
    up, down = (co.solve(0.01 + k * 1e-7, 5.0, 0.35, xi=1e-8, ell=ell, extensible=True, guess=cyl, error=False)
                for k in (1, -1))
    assert cyl.sensitivities()["s_b"]["f0"] == pytest.approx((up.s_b - down.s_b) / 2e-7, rel=1e-6)
