"""Bad input raises ValueError naming the argument; no equilibrium raises a dedicated error."""
import math

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.assembler import problem


@pytest.mark.parametrize(
    "kwargs,name",
    [
        (dict(f0=0.0), "f0"), (dict(f0=-1e-3), "f0"), (dict(f0=math.nan), "f0"), (dict(f0="x"), "f0"),
        (dict(d=0.0), "d"), (dict(d=math.inf), "d"), (dict(mu=-0.1), "mu"), (dict(mu=math.nan), "mu"),
        (dict(xi=0.0), "xi"), (dict(xi=-1.0), "xi"), (dict(ell=5.0), "ell"), (dict(ell=math.inf), "ell"),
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


def test_rod_too_short_to_reach_over_the_cylinder():
    with pytest.raises(ValueError, match=r"ell must exceed pi\*\(1\+d\)/2 = 9.42478"):
        co.solve(2e-2, 5.0, 0.35, ell=9.4)


def test_below_the_fold_of_the_sliding_point_branch():
    """At mu = 0.35, ell = 40 the point branch folds just below f0 = 1e-4: fl/f0 -> infinity,
    then lambda_a2 < 0. No admissible equilibrium: an error, not an answer."""
    assert co.solve(1e-4, 5.0, 0.35).ratio > 4  # still there, steeply rising
    with pytest.raises(co.NoEquilibriumError, match="no admissible equilibrium at f0=5e-05"):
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
    assert np.isclose(arc.margins["curvature_c"], R * mu * arc.lambdas["c"] / (2 * xi), rtol=1e-9)
    prof = arc.profile
    after = np.flatnonzero(prof.phase == 2)[0]  # the first node past lift-off (the driving arm's)
    assert prof.kappa[after] > 0 and np.isclose(prof.kappa[after], -1 / R + mu * arc.lambdas["c"] / (2 * xi))
    assert np.min(np.hypot(prof.x, prof.y)) >= R * (1 - 1e-9) and arc.margins["self_contact"] > 0


def test_forced_wrong_regime_is_refused():
    with pytest.raises(co.NoEquilibriumError, match="point: violates curvature_a"):
        co.solve(2e-2, 5.0, 0.35, contact="point")


def test_ipopt_failure_raises_convergence_error():
    prob = problem("sliding_arc")
    sol = co.solve(2e-2, 5.0, 0.35)
    w0 = np.full_like(sol.w, np.nan)
    with pytest.raises(co.ConvergenceError, match="IPOPT returned"):
        prob.solve(sol.params, w0)
    with pytest.raises(co.ConvergenceError, match="Newton stopped"):
        prob.solve(sol.params, w0, method="newton")


def test_no_converged_regime_is_a_convergence_error(monkeypatch):
    """IPOPT failing on every regime is not proof that no equilibrium exists: ConvergenceError."""
    from capstan_ocp import solver

    from capstan_ocp.assembler import Problem

    def failing(*args, **kwargs):
        raise co.ConvergenceError("sliding_arc: IPOPT returned Maximum_Iterations_Exceeded after 100 iterations")

    monkeypatch.setattr(solver, "solve_regime", failing)
    monkeypatch.setattr(Problem, "solve", failing)  # the one-pulley route's solve, tried before a refusal
    with pytest.raises(co.ConvergenceError, match="^no regime converged at f0=0.02 .*Maximum_Iterations_Exceeded"
                                                  ".*the one-pulley route's solve: route at f0 = 0.02: no start converged"):
        co.solve(2e-2, 5.0, 0.35)
    with pytest.raises(co.ConvergenceError, match="^route at f0 = 0.02: no start converged"):
        co.solve_route(2e-2, co.Route.single(5.0, 0.35), ell=40.0)


def test_a_branch_continued_to_negative_arm_length_is_refused():
    """Beyond the point branch's edge (d = 2, mu = 1, f0 = 3.2e-5) continuation reaches a
    solution of the equations with a negative driving arm (s_a > ell): not an equilibrium."""
    with pytest.raises(co.NoEquilibriumError, match="length_arm1"):
        co.solve(3.1622776601683795e-05, 2.0, 1.0)


def test_below_the_pole_of_the_point_branch():
    """Far below the pole (d = 5, mu = 0.35, f0 = 3.2e-6) a cold start finds nothing, and the branch
    from f0* runs off: fl/f0 grows without bound as f0 approaches 5.25e-5 from above, and past
    the pole the branch comes back with fl < 0. That divergence is the reason given."""
    with pytest.raises(co.NoEquilibriumError, match="fl/f0 grows without bound toward the load"):
        co.solve(3.16228e-6, 5.0, 0.35)


@pytest.mark.parametrize("args,kw,edge", [
    ((5e-5, 5.0, 0.35), {}, "below the pole of the sliding point branch"),
    ((1e-6, 5.0, 1.0), {}, "below the pole of the sliding point branch"),
    ((2e-2, 5.0, 0.0), dict(phi=240 * math.pi / 180), "the rod would touch itself (its arms cross below"),
    ((2e-2, 5.0, 0.35), dict(contact="point"), "a point contact above f0* would penetrate the cylinder"),
])
def test_a_refusal_says_which_edge_of_the_model_it_is(args, kw, edge):
    with pytest.raises(co.NoEquilibriumError) as exc:
        co.solve(*args, **kw)
    assert edge in str(exc.value) and "violates" in str(exc.value)  # the edge, then the margins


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
