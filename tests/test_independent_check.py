"""Independent checks of collocation solutions: an ODE integrator and a second method."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import capstan_ocp as co
from capstan_ocp.reference import reference, reference_transition


def _arm_rhs(F, xi):
    def rhs(s, z):
        x, y, th, k = z
        return [np.cos(th), np.sin(th), k, -F * np.cos(th) / xi]

    return rhs


def _arms(sol):
    """(s, states, F) of each computed free arm, in increasing s."""
    p = sol.profile
    for i in np.unique(p.phase):
        sel = p.phase == i
        s = p.s[sel]
        if np.any(p.p2[sel] != 0) or s[-1] < s[0]:
            continue  # the contact arc, or the mirrored half of a static rod
        # n = (0, F) on the arm: F = n_y = n1 sin th + n2 cos th.
        F = p.n1[sel][0] * np.sin(p.theta[sel][0]) + p.n2[sel][0] * np.cos(p.theta[sel][0])
        Z = np.vstack([p.x[sel], p.y[sel], p.theta[sel], p.kappa[sel]])
        yield s, Z, p.knot[sel], F


SCENES = [(2e-3, 5.0, 0.35), (2e-2, 5.0, 0.35), (2e-2, 5.0, 0.0), (1e-2, 1.0, 1.0), (1e-5, 250.0, 0.15, 1 / 12, 3480.0)]


@pytest.mark.parametrize("args", SCENES)
def test_each_mesh_interval_reintegrated_with_solve_ivp(solve_cached, args):
    """Start at every knot of a free arm from the collocated state and integrate x' = cos th,
    y' = sin th, th' = kappa, xi kappa' = -F cos th over the interval with DOP853 at tight
    tolerances: it must arrive at the next knot's collocated state."""
    sol = solve_cached(*args)
    xi = sol.scene.xi
    scale = np.array([sol.scene.ell, sol.scene.ell, 1.0, 1 / sol.scene.R])[:, None]
    worst = 0.0
    for s, Z, knot, F in _arms(sol):
        ks = np.flatnonzero(knot)
        for a, b in zip(ks[:-1], ks[1:]):
            ivp = solve_ivp(_arm_rhs(F, xi), (s[a], s[b]), Z[:, a], method="DOP853", rtol=1e-13, atol=1e-15)
            assert ivp.success
            worst = max(worst, np.max(np.abs(ivp.y[:, -1:] - Z[:, b:b + 1]) / scale))
    assert worst < 1e-10


@pytest.mark.parametrize("args", SCENES[:4])
def test_whole_arms_reintegrated_with_solve_ivp(solve_cached, args):
    """One integration per arm through all its nodes. The vertical tail is a saddle of the
    elastica, so start errors grow like exp(L / sqrt(xi/F)) along the arm: the bound is looser."""
    sol = solve_cached(*args)
    for s, Z, _, F in _arms(sol):
        ivp = solve_ivp(_arm_rhs(F, sol.scene.xi), (s[0], s[-1]), Z[:, 0], method="DOP853", t_eval=s,
                        rtol=1e-13, atol=1e-15)
        assert ivp.success
        assert np.max(np.abs(ivp.y[:3] - Z[:3])) < 1e-6


CASES = [
    (2e-3, 5.0, 0.35, "point", 1 / 12, 40.0),
    (2e-2, 5.0, 0.35, "arc", 1 / 12, 40.0),
    (2e-2, 5.0, 0.0, "arc", 1 / 12, 40.0),
    (2e-2, 5.0, 0.35, "arc", 1 / 16, 40.0),
    (1e-5, 250.0, 0.15, "arc", 1 / 12, 3480.0),
    (0.1, 1.0, 1.0, "arc", 1 / 12, 40.0),
]


@pytest.mark.parametrize("f0,d,mu,contact,xi,ell", CASES)
def test_collocation_agrees_with_the_quadrature_reference(f0, d, mu, contact, xi, ell):
    """Two different methods on the same model: Radau collocation (IPOPT) and first-integral
    quadrature + matrix exponential (scipy). The default mesh agrees to ~1e-11."""
    sol = co.solve(f0, d, mu, xi, ell)
    ref = reference(f0, d, mu, contact, xi, ell)
    assert sol.regime == contact
    assert abs(sol.ratio / ref.ratio - 1) < 1e-9
    if contact == "point":
        assert abs(sol.s_a - ref.s_a) < 1e-9 * ell
    else:
        assert abs(sol.s_b - ref.s_b) < 1e-9 * ell
        assert abs(sol.s_c - ref.s_c) < 1e-9 * ell
        assert abs(sol.wrap - ref.wrap) < 1e-9


@pytest.mark.parametrize("d,mu", [(5.0, 0.0), (5.0, 0.35), (10.0, 0.35), (1.0, 1.0),
                                  # high friction, where the string route's starts of the transition problem
                                  # reach no root or a wrong one, and its start from a point contact's branch
                                  # follows (cylinder_as_route.POINT_STARTS)
                                  (5.0, 2.9), (5.0, 3.1), (5.0, 3.2)])
def test_transition_force_agrees_with_the_reference(d, mu):
    assert abs(co.transition_force(d, mu) / reference_transition(d, mu) - 1) < 1e-9
