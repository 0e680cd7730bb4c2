"""Bad input raises ValueError naming the argument; no equilibrium raises a dedicated error."""
import math
import pickle
import re

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.assembler import route_problem


@pytest.mark.parametrize(
    "kwargs,name",
    [
        (dict(f0=0.0), "f0"), (dict(f0=-1e-3), "f0"), (dict(f0=math.nan), "f0"), (dict(f0="x"), "f0"),
        (dict(d=0.0), "d"), (dict(d=math.inf), "d"), (dict(mu=-0.1), "mu"), (dict(mu=math.nan), "mu"),
        (dict(xi=0.0), "xi"), (dict(xi=-1.0), "xi"), (dict(ell=5.0), "ell"), (dict(ell=math.inf), "ell"),
        (dict(mu="0.35"), "mu"), (dict(d=b"5"), "d"),  # (a string is no number, even one that reads as one)
    ],
)
def test_bad_input_names_the_argument(kwargs, name):
    args = dict(f0=2e-2, d=5.0, mu=0.35, xi=1 / 12, ell=40.0)
    args.update(kwargs)
    with pytest.raises(ValueError, match=rf"^{name} must"):
        co.solve(**args)
    if name != "f0":
        args.pop("f0")
        with pytest.raises(ValueError, match=rf"^{name} must"):
            co.transition_force(**args)


@pytest.mark.parametrize("call", [
    lambda m: co.solve(2e-2, 5.0, 0.35, mesh=m), lambda m: co.transition_force(5.0, 0.35, mesh=m),
    lambda m: co.solve_route(2e-2, co.Route.single(5.0, 0.35), mesh=m),
    lambda m: co.sweep([1e-2, 2e-2], 5.0, 0.35, mesh=m),
    lambda m: co.sweep_route([1e-2, 2e-2], co.Route.single(5.0, 0.35), mesh=m)])
def test_a_mesh_that_is_not_a_mesh_is_refused_by_name(call):
    """mesh=(16, 32) (the trial's guess at the mesh's form) gets a ValueError naming mesh, where it had
    failed inside the solve with an AttributeError."""
    with pytest.raises(ValueError, match=r"^mesh must be a capstan_ocp.Mesh\(arm, arc, degree\).*got tuple \(16, 32\)"):
        call((16, 32))


@pytest.mark.parametrize("values", [["a", "b"], ["0.1", "0.2"], [0.1, "0.2"], [0.1, None]])
def test_sweep_values_that_are_not_numbers_are_named(values):
    with pytest.raises(ValueError, match=r"^the values of mu must be finite real numbers, got "):
        co.sweep(values, 5.0, vary="mu", f0=0.02)


def test_rod_too_short_to_reach_over_the_cylinder():
    with pytest.raises(ValueError, match=r"ell must exceed pi\*\(1\+d\)/2 = 9.42478"):
        co.solve(2e-2, 5.0, 0.35, ell=9.4)


def test_below_the_edge_of_the_sliding_point_branch():
    """At mu = 0.35, ell = 40 the point branch's contact reaches the driving end at f0 = 5.297e-5,
    fl/f0 rising steeply toward it. No admissible equilibrium below: an error, not an answer."""
    assert co.solve(1e-4, 5.0, 0.35).ratio > 4  # still there, steeply rising
    with pytest.raises(co.NoEquilibriumError, match="^no admissible equilibrium at f0 = 5e-05 "):
        co.solve(5e-5, 5.0, 0.35)


def test_loads_of_order_one_lift_off_turning_outward():
    """At f0 ~ 1.2 (d = 5, mu = 0.35) the lift-off force exceeds 2 xi / (mu R): by the moment jump
    kappa(c+) = -1/R + mu lambda_c2 / (2 xi) (Eq. 41) the arm turns outward after lift-off,
    kappa(c+) > 0, to line up with its load. That is admissible (an earlier sign condition
    kappa(c+) <= 0 refused it): the arm neither penetrates the cylinder nor touches itself.
    The margin that holds is the true one, R kappa(c+) + 1 >= 0 (no penetration past lift-off)."""
    arc = co.solve(1.2, 5.0, 0.35)
    R, xi, mu = arc.scene.R, arc.scene.xi, arc.scene.mu
    assert arc.regime == "arc" and arc.lambdas["c"] > 2 * xi / (mu * R)
    assert np.isclose(arc.margins["curvature_c0"], R * mu * arc.lambdas["c"] / (2 * xi), rtol=1e-9)
    prof = arc.profile
    after = np.flatnonzero(prof.phase == 2)[0]  # the first node past lift-off (the driving arm's)
    assert prof.kappa[after] > 0 and np.isclose(prof.kappa[after], -1 / R + mu * arc.lambdas["c"] / (2 * xi))
    assert np.min(np.hypot(prof.x, prof.y)) >= R * (1 - 1e-9) and arc.margins["self_contact"] > 0


def test_forced_wrong_regime_is_refused():
    with pytest.raises(co.NoEquilibriumError, match="above f0\\* = 0.003484 a point contact would penetrate") as exc:
        co.solve(2e-2, 5.0, 0.35, contact="point")
    assert "point: violates " in exc.value.detail and "curvature_a0=-" in exc.value.detail


def test_ipopt_failure_raises_convergence_error():
    sol = co.solve(2e-2, 5.0, 0.35)
    prob = route_problem(sol.nlp_regime, sol.mesh, False, False)
    w0 = np.full_like(sol.w, np.nan)
    with pytest.raises(co.ConvergenceError, match="IPOPT returned"):
        prob.solve(sol.params, w0)
    with pytest.raises(co.ConvergenceError, match="Newton stopped"):
        prob.solve(sol.params, w0, method="newton")


def test_no_converged_regime_is_a_convergence_error(monkeypatch):
    """IPOPT failing on every regime is not proof that no equilibrium exists: ConvergenceError, in the
    cylinder's words for solve (its one-pulley route's starts are every start it has), the route's
    for solve_route."""
    from capstan_ocp.assembler import Problem

    def failing(*args, **kwargs):
        raise co.ConvergenceError("sliding_arc: IPOPT returned Maximum_Iterations_Exceeded after 100 iterations")

    monkeypatch.setattr(Problem, "solve", failing)  # every NLP's solve
    with pytest.raises(co.ConvergenceError, match="^no start converged at f0 = 0.02 .*is not known[.]$") as exc:
        co.solve(2e-2, 5.0, 0.35)
    assert re.match("^no regime converged at f0=0.02 .*the one-pulley route's solve: route at f0 = 0.02: no start "
                    "converged.*Maximum_Iterations_Exceeded", exc.value.detail)
    with pytest.raises(co.ConvergenceError, match="^no start converged for the route at f0 = 0.02") as exc:
        co.solve_route(2e-2, co.Route.single(5.0, 0.35), ell=40.0)
    assert exc.value.detail.startswith("route at f0 = 0.02: no start converged")


def test_a_branch_continued_to_negative_arm_length_is_refused():
    """Beyond the point branch's edge (d = 2, mu = 1: 1.273e-4) continuation reaches a solution of
    the equations with a negative driving arm (s_a > ell): not an equilibrium. A load far below
    (3.2e-5) is refused, naming the edge."""
    f0 = 3.1622776601683795e-05
    below = co.solve_regime(co.Scene(1.26e-4, 2.0, 1.0), "point",
                            guess=co.sweep(np.geomspace(1e-3, 1.28e-4, 8), 2.0, 1.0, error=False)[-1])
    assert below.margins["length_arm1"] < 0 and not below.admissible
    with pytest.raises(co.NoEquilibriumError, match="below 0.0001273, where the sliding point contact reaches"):
        co.solve(f0, 2.0, 1.0)


def test_off_the_paper_the_pole_is_the_reason():
    """phi = 177.6 degrees, where the edge is not known in closed form (capstan_ocp.edges): below
    the edge the search's roots are refused, and the sentence says the load is below the pole."""
    with pytest.raises(co.NoEquilibriumError, match="below the pole of the sliding point branch") as exc:
        co.solve(4.4e-5, 5.0, 0.35, phi=3.1)
    assert "violates length_arm1" in exc.value.detail


#: Refusals: the scene, and the edge the sentence names; then what the solver's detail holds.
REFUSALS = [
    ((5e-5, 5.0, 0.35), {}, "the load is below 5.297e-05, where the sliding point contact reaches the driving end",
     "below the small-load edge"),
    ((1e-9, 5.0, 0.35), {}, "the load is below 5.297e-05, where the sliding point contact", "P_e(mu) xi / ell^2"),
    ((1e-6, 5.0, 1.0), {}, "the load is below 0.0001273, where the sliding point contact", "P_e(mu)"),
    ((1e-5, 5.0, 0.35), dict(extensible=True), "the load is below 5.297e-05, where the sliding point", "P_e(mu)"),
    ((2e-2, 5.0, 0.0), dict(phi=240 * math.pi / 180), "the rod would touch itself (its arms cross below",
     "violates self_contact"),
    ((2e-2, 5.0, 0.35), dict(contact="point"), "above f0* = 0.003484 a point contact would penetrate the cylinder",
     "curvature_a0=-"),
    ((1e-3, 5.0, 0.35), dict(contact="arc"), "below f0* = 0.003484 an arc contact would have a negative length",
     "arc branch from f0* has a negative wrap"),
]

#: What a refusal's sentence must not hold: solver statuses, the names of regimes and phases.
SOLVER_WORDS = re.compile(r"IPOPT|Newton|Maximum_Iterations|Diverging|Infeasible|Restoration|Search_Direction|"
                          r"Invalid_Number|Solve_Succeeded|converged_|route_|sliding_|static_|arm\d|arc\d|"
                          r"violates|residual")


@pytest.mark.parametrize("args,kw,edge,detail", REFUSALS)
def test_a_refusal_says_which_edge_of_the_model_it_is(args, kw, edge, detail):
    """One plain sentence naming the edge; the solver's detail on the exception."""
    with pytest.raises(co.NoEquilibriumError) as exc:
        co.solve(*args, **kw)
    message = str(exc.value)
    assert edge in message and message.endswith(".") and "\n" not in message and len(message) < 200
    assert not SOLVER_WORDS.search(message), message
    assert detail in exc.value.detail and exc.value.detail != message


def test_the_sentence_of_a_refusal_with_no_known_edge_names_the_margins_in_words(monkeypatch):
    """A refusal whose edge is not known says what the solutions found violate, in words."""
    from capstan_ocp import refusals

    monkeypatch.setattr(refusals, "edge_of", lambda *args, **kwargs: None)
    with pytest.raises(co.NoEquilibriumError) as exc:
        co.solve(2e-2, 5.0, 0.0, phi=240 * math.pi / 180)
    # (The route's half rod solves the arc its transition estimate says, which only crosses itself: no
    # contact change mends that. 0.9's cylinder selection also tried the point, curved into the cylinder.)
    assert str(exc.value).endswith(": every solution found has a part that touches or crosses another.")
    assert not SOLVER_WORDS.search(str(exc.value))


def test_the_detail_survives_pickling():
    """Sweeps run in processes: a refusal crosses them with its sentence and its detail."""
    exc = co.NoEquilibriumError("one sentence.", detail="the solver's detail")
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is co.NoEquilibriumError and str(back) == "one sentence." and back.detail == "the solver's detail"
    conv = pickle.loads(pickle.dumps(co.ConvergenceError("no.", residual=2.0, detail="why")))
    assert conv.residual == 2.0 and conv.detail == "why" and co.CapstanError("x").detail == "x"


@pytest.mark.parametrize("mu", [1e-9, 1e-3, 0.02, 0.1, 0.35, 1.0, 3.0])
def test_the_edge_load_solves_its_two_conditions(mu):
    """P_e(mu): the free arm th'' = -P cos th, th'(0) = 0, reaches tan th(1) = -mu with y(1) = y(0)
    (integrated here by scipy, independently of the quadrature); P_e = 3 mu for small mu."""
    from scipy.integrate import solve_ivp

    from capstan_ocp.edges import _integrals, point_branch_end

    P = point_branch_end(mu)
    beta = math.atan(mu)
    lo, hi = 0.0, math.pi / 2 - 1e-9
    while hi - lo > 1e-15 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _integrals(mid, beta)[1] < 0 else (lo, mid)
    ode = solve_ivp(lambda s, y: [y[1], -P * math.cos(y[0]), math.sin(y[0])], (0, 1), [lo, 0.0, 0.0],
                    rtol=1e-12, atol=1e-14, method="DOP853")
    th1, _, y1 = ode.y[:, -1]
    assert abs(th1 + beta) < 1e-9 * max(beta, 1e-3) and abs(y1) < 1e-9 * max(beta, 1e-3)
    if mu < 0.03:
        assert P == pytest.approx(3 * mu, rel=mu)


@pytest.mark.parametrize("d,mu", [(5.0, 0.35), (20.0, 0.35), (5.0, 1.0)])
def test_the_point_branch_reaches_the_driving_end_at_the_edge(d, mu):
    """The collocated point branch, followed from above, has its contact at the driving end
    (length_arm1 = 0) at f0_e = P_e(mu) xi / ell^2, whatever d: just above it every margin holds,
    just below it the driving arm has a negative length. The sweep's own selection (which knows
    no edge) finds nothing admissible below it."""
    from capstan_ocp.edges import point_branch_end

    edge = point_branch_end(mu) / 12 / 40 ** 2
    res = co.sweep(np.geomspace(3e-4, edge * (1 + 1e-5), 12), d, mu, error=False)
    above = res[-1]
    assert above.admissible and above.regime == "point" and 0 < above.margins["length_arm1"] < 1e-4
    below = co.solve_regime(co.Scene(edge * (1 - 1e-5), d, mu), "point", guess=above, method="auto")
    assert below.margins["length_arm1"] < 0 and not below.admissible
    assert co.sweep([above.f0, edge * 0.9, edge * 0.5], d, mu, error=False)[1:] == [None, None]


def test_a_large_friction_is_solved_not_refused():
    """d = 5, f0 = 0.02, mu = 50: the cold starts fail or land on roots the margins refuse, yet
    the arc followed in mu from the paper's 0.35 keeps every margin up to mu = 50. solve reaches
    it (by continuation in mu) instead of refusing the load."""
    path = co.sweep(np.geomspace(0.35, 50.0, 40), 5.0, vary="mu", f0=0.02, error=False)[-1]
    assert path.admissible and path.regime == "arc"
    with pytest.warns(co.StrainWarning):
        sol = co.solve(0.02, 5.0, 50.0)
    # The sweep (the route's stepper from mu = 0.35) and solve (the route's continuation in mu from 1)
    # reach it on meshes graded apart: the same equilibrium within the solve's own error estimate.
    assert sol.admissible and sol.ratio == pytest.approx(path.ratio, rel=sol.error["ratio"])
    assert sol.stats["start"].startswith("continuation in mu from 1")


def test_an_accuracy_out_of_reach_says_so_once():
    """tol = 1e-14 is below round-off: the regime converged, the accuracy did not. One reason, the
    accuracy's, and not "no regime converged"."""
    from capstan_ocp.solver import ToleranceNotReached

    with pytest.raises(ToleranceNotReached) as exc:
        co.solve(0.02, 5.0, 0.35, tol=1e-14)
    message = str(exc.value)
    assert message.count("tol=1e-14 not reached") == 1 and "no regime converged" not in message


def test_si_errors_are_in_si_units():
    from capstan_ocp.units import BELTS, solve_si

    with pytest.raises(ValueError, match=r"^F0 must be > 0 \(N\)"):
        solve_si(BELTS["steel"], -1.0)
    with pytest.raises(ValueError, match=r"^D = 5 m is too large for a belt 0.696 m long"):
        solve_si(BELTS["steel"], 1.0, D=5.0)


@pytest.mark.parametrize("route", [co.Route.single(5.0, 0.35),
                                   co.Route((co.Pulley((3.0, 1.0), 5.0, 0.35, "left"),), (0.0, -1.0), (0.0, -1.0))])
def test_a_one_pulley_route_below_the_edge_is_refused_alike(route):
    """A one-pulley route with parallel load lines is the cylinder at phi = pi, on either side and
    anywhere: the same edge, refused before any solve; just above it the route solves."""
    with pytest.raises(co.NoEquilibriumError, match=r"^no admissible equilibrium of the route at f0 = 1e-05: the "
                                                     r"load is below 5\.297e-05, where the sliding point") as exc:
        co.solve_route(1e-5, route, ell=40.0)
    assert "P_e(mu)" in exc.value.detail and not SOLVER_WORDS.search(str(exc.value))
    assert co.solve_route(1e-4, route, ell=40.0, error=False).ratio == pytest.approx(co.solve(1e-4, 5.0, 0.35).ratio,
                                                                                        rel=1e-8)


@pytest.mark.parametrize("d,mu", [(5.0, 3.0), (0.5, 3.0), (5.0, 1.0), (50.0, 0.35)])
def test_the_edge_refused_before_any_solve_lies_below_f0_star(d, mu):
    """solve refuses at once only an edge below a tenth of the long-arm f0* xi / (2 R^2): on the
    shortest rod that allows (ell = R sqrt(20 P_e)) the edge is still well below the true f0*, so
    the load is below f0* too, where the arc is not admissible."""
    from capstan_ocp.edges import point_branch_end, small_load_edge

    R, P = (1 + d) / 2, point_branch_end(mu)
    ell = max(R * math.sqrt(20 * P) * 1.001, math.pi * (1 + d) / 2 + 1)
    edge = small_load_edge(co.Scene(1e-6, d, mu, ell=ell))
    assert edge == pytest.approx(P / 12 / ell ** 2, rel=1e-12)
    assert edge < 0.25 * co.transition_force(d, mu, ell=ell)
    assert small_load_edge(co.Scene(1e-6, d, mu, ell=0.98 * ell)) is None  # (past the rule: searched)


@pytest.mark.parametrize("n", [2, 5, 80])
def test_the_edge_quadrature_is_gauss_legendre(n):
    """edges.gauss_legendre (Newton on the Legendre recurrence) integrates every polynomial of degree <= 2n - 1 on [-1, 1]
    exactly, ``int x^k = 2 / (k + 1)`` for even k and 0 for odd, and equals numpy's leggauss."""
    from capstan_ocp.edges import gauss_legendre

    x, w = gauss_legendre(n)
    for k in range(2 * n):
        assert abs(w @ x ** k - (2.0 / (k + 1) if k % 2 == 0 else 0.0)) <= 1e-14 * n
    X, W = np.polynomial.legendre.leggauss(n)
    assert np.max(np.abs(x - X)) <= 1e-15 and np.max(np.abs(w - W)) <= 1e-14
