"""Exact facts of the model (docs/model.md, "Exact facts the tests derive"), each derived here and checked on computed solutions."""
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.profile import Profile


def _nx_ny(p: Profile):
    # n = n1 d1 + n2 d2 with d1 = (cos th, sin th), d2 = (-sin th, cos th).
    return p.n1 * np.cos(p.theta) - p.n2 * np.sin(p.theta), p.n1 * np.sin(p.theta) + p.n2 * np.cos(p.theta)


@pytest.mark.parametrize("mu", [0.1, 0.35, 1.0])
def test_single_contact_force_is_vertical(solve_cached, mu):
    """Both end forces are vertical and n is constant on each free arm, so n_x = 0 along the
    whole rod in the point regime; the force jump lambda2 (-mu d1 + d2) at a then has no x
    component: -mu cos th_a - sin th_a = 0, i.e. tan(theta_a) = -mu, and its vertical part
    balances the two end loads, lambda2 (cos th_a - mu sin th_a) = f0 + fl."""
    sol = solve_cached(1e-3, 5.0, mu)
    assert sol.regime == "point"
    nx, _ = _nx_ny(sol.profile)
    assert np.max(np.abs(nx)) < 1e-12 * sol.f0
    th_a = sol.alpha["a"] - np.pi / 2
    assert np.isclose(np.tan(th_a), -mu, rtol=1e-10)
    lam = sol.lambdas["a"]
    assert np.isclose(lam * (np.cos(th_a) - mu * np.sin(th_a)), sol.f0 + sol.fl, rtol=1e-10)


def test_static_point_force_is_twice_the_load(solve_cached):
    """Static, by symmetry: the two halves each pull with f0, so lambda_a = 2 f0, seen as the
    jump of n2 at the top from +f0 to -f0."""
    sol = solve_cached(2e-3, 5.0, 0.0)
    assert sol.regime == "point" and sol.s_a == 20.0
    idx = np.flatnonzero(np.isclose(sol.profile.s, 20.0))
    n2_minus, n2_plus = sol.profile.n2[idx]
    assert np.isclose(n2_minus - n2_plus, 2 * sol.f0, rtol=1e-12)
    assert sol.lambdas["a"] == 2 * sol.f0


def test_point_regime_does_not_depend_on_d():
    """In the point regime the cylinder only fixes the contact position, and the problem is
    invariant under translation: the arms, fl/f0 and s_a are the same for every d (as long as
    the point is admissible, i.e. below each d's f0*)."""
    f0, mu = 5e-4, 0.35
    sols = [co.solve(f0, d, mu) for d in (2.0, 5.0, 10.0)]
    assert all(s.regime == "point" for s in sols)
    for s in sols[1:]:
        assert np.isclose(s.ratio, sols[0].ratio, rtol=1e-10, atol=0)
        assert np.isclose(s.s_a, sols[0].s_a, rtol=1e-10, atol=0)
    assert co.transition_force(10.0, mu) > f0


def test_long_arm_static_transition_force():
    """Static point at the top (theta = 0): the first integral xi kappa^2/2 + f0 sin theta is
    constant on the arm and equals f0 sin theta(0) at the free end (kappa = 0). A long arm
    hangs vertically, sin theta(0) -> 1, so xi kappa_a^2 / 2 = f0; the transition kappa_a =
    -1/R = -2/(1+d) gives f0* = 2 xi / (1+d)^2."""
    xi = 1 / 12
    for d in (5.0, 10.0):
        long = 2 * xi / (1 + d) ** 2
        assert np.isclose(co.transition_force(d, 0.0, ell=400.0), long, rtol=1e-9)
    # A finite rod shifts it: ~3% at d = 10, ell = 40 (docs/model.md).
    shift = co.transition_force(10.0, 0.0) / (2 * xi / 121) - 1
    assert 0.02 < shift < 0.04


def test_first_integral_on_free_arms(solve_cached):
    """On a free arm n is constant and xi kappa' = -(n_y cos th - n_x sin th); then
    d/ds [xi kappa^2/2 + n_y sin th + n_x cos th] = kappa (xi kappa' + n_y cos th - n_x sin th) = 0.
    Checked at the knots, where Radau IIA has its full order 2K - 1."""
    for args in ((2e-3, 5.0, 0.35), (2e-2, 5.0, 0.35), (2e-2, 5.0, 0.0)):
        sol = solve_cached(*args)
        p = sol.profile
        nx, ny = _nx_ny(p)
        H = sol.scene.xi * p.kappa ** 2 / 2 + ny * np.sin(p.theta) + nx * np.cos(p.theta)
        arms = [i for i in np.unique(p.phase) if np.all(p.p2[p.phase == i] == 0)]
        assert len(arms) >= 2
        for i in arms:
            h = H[(p.phase == i) & p.knot]
            assert np.ptp(h) < 1e-10 * sol.f0


@pytest.mark.parametrize("mu", [1e-2, 1e-3, 1e-4])
def test_small_friction_tends_to_static(mu):
    """As mu -> 0 the sliding equations lose their friction terms and lambda_b's layer shrinks
    to the static concentrated force: fl/f0 - 1 and the geometry change are O(mu)."""
    for f0 in (2e-3, 2e-2):
        static = co.solve(f0, 5.0, 0.0)
        sliding = co.solve(f0, 5.0, mu)
        assert sliding.regime == static.regime
        assert 0 < sliding.ratio - 1 < 3 * mu
        if static.regime == "arc":
            assert abs(sliding.s_b - static.s_b) < 0.2 * mu
            assert abs(sliding.wrap - static.wrap) < 1.5 * mu
        else:
            assert abs(sliding.s_a - static.s_a) < 10 * mu


def test_thick_rod_rate_inside_the_arc(solve_cached):
    """On the arc (n1, n2)' = A (n1, n2), A = [[0, 2d/(1+d)], [1/R, -2/mu]]: eigenvalues
    -1/mu +- sqrt(1/mu^2 + 4d/(1+d)^2). Past the touch-down layer only the slow one is left:
    n1'/n1 = r = sqrt(1/mu^2 + 4d/(1+d)^2) - 1/mu, and n2/n1 is its eigenvector's ratio
    r (1+d)/(2d)."""
    d, mu = 5.0, 0.35
    sol = solve_cached(0.1, d, mu)
    p = sol.profile
    r = np.sqrt(1 / mu ** 2 + 4 * d / (1 + d) ** 2) - 1 / mu
    arc = (p.p2 > 0) & (p.s > sol.s_b + 20 * mu / 2)  # 20 layer widths: fast mode ~ exp(-40)
    assert np.count_nonzero(arc) > 20
    R = sol.scene.R
    n1_rate = mu * p.p2[arc] * (1 - 1 / (2 * R)) / p.n1[arc]  # n1' from the arc equations
    assert np.allclose(n1_rate, r, rtol=1e-8)
    assert np.allclose(p.n2[arc] / p.n1[arc], r * (1 + d) / (2 * d), rtol=1e-8)
    # ... so the growth is far below the classic capstan law on the paper's range.
    assert sol.ratio < np.exp(mu * np.pi)
    # The thick-rod rate ~ 2 mu d/(1+d)^2 is below the ideal filament's mu/R = 2 mu/(1+d).
    assert np.isclose(r, 2 * mu * d / (1 + d) ** 2, rtol=0.1)
    assert r < mu / R


def test_touchdown_layer_carries_the_static_concentrated_force():
    """With friction lambda_b = 0, but p2 peaks at touch-down, ~2 n2(b-)/mu, and relaxes over
    ~mu/2: its integral over the layer is the shear n2(b-) it takes up, which tends to the
    static lambda_b = n2(b-) as mu -> 0."""
    static = co.solve(2e-2, 5.0, 0.0)
    mu = 1e-4
    sol = co.solve(2e-2, 5.0, mu)
    p = sol.profile
    layer = (p.p2 > 0) & (p.s <= sol.s_b + 40 * mu / 2)
    bulk = (p.s[layer].max() - sol.s_b) * p.p2[layer][-1]  # the slow part under the layer
    assert np.isclose(np.trapezoid(p.p2[layer], p.s[layer]) - bulk, static.lambdas["b"], rtol=5e-3)
