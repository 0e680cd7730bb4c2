"""From the stiff rod to the string: the f0/xi scaling, the thick rod's capstan law, long arms.

The inextensible model has one length, the elastica length sqrt(xi/F), through which xi enters:
scaling every force and moment by c (f0 -> c f0, xi -> c xi) leaves every equation, joint and end
condition unchanged. So fl/f0 and the contact geometry depend on f0 and xi only through f0/xi.
As f0/xi -> infinity the arms straighten but for boundary layers of width sqrt(xi/F), the
concentrated force at lift-off vanishes like sqrt(xi), and fl/f0 tends to the thick rod's capstan
law of :func:`capstan_ocp.string_limit` (derived in its module docstring).
"""
import math

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.mesh import Mesh
from capstan_ocp.reference import reference

DEG = math.pi / 180


@pytest.mark.parametrize("f0,mu,phi", [(2e-3, 0.35, math.pi), (2e-2, 0.35, math.pi), (2e-2, 0.0, math.pi),
                                       (2e-2, 0.6, 120 * DEG), (0.5, 0.35, math.pi)])
def test_ratio_depends_on_f0_and_xi_only_through_their_quotient(f0, mu, phi):
    a = co.solve(f0, 5.0, mu, phi=phi)
    for c in (1e-3, 7.0):
        b = co.solve(c * f0, 5.0, mu, xi=c / 12, phi=phi)
        assert b.regime == a.regime and np.isclose(b.ratio, a.ratio, rtol=1e-10, atol=0)
        for k in ("s_a", "s_b", "s_c"):
            if getattr(a, k) is not None:
                assert np.isclose(getattr(b, k), getattr(a, k), rtol=1e-9)
        assert np.isclose(b.wrap, a.wrap, rtol=1e-9, atol=1e-12)
        assert all(np.isclose(b.lambdas[j], c * a.lambdas[j], rtol=1e-8) for j in a.lambdas)


def test_the_transition_force_scales_with_xi():
    """f0* is a force: f0*(c xi) = c f0*(xi)."""
    assert np.isclose(co.transition_force(5.0, 0.35, xi=1e-4), 12e-4 * co.transition_force(5.0, 0.35), rtol=1e-9)


def test_the_limit_law_is_its_fixed_point():
    """The law's three facts, checked on its own numbers: the arc starts from (f0, p2 = 0), grows by
    the matrix exponential of the arc system over R W, and wraps phi + atan(n2/n1)."""
    from scipy.linalg import expm

    for d, mu, phi in [(5.0, 0.35, math.pi), (1.0, 1.0, 30 * DEG), (100.0, 0.1, 90 * DEG)]:
        lim = co.string_limit(d, mu, phi)
        R = (1 + d) / 2
        A = np.array([[0, mu * (1 - 1 / (2 * R))], [2 / (mu * R), -2 / mu]])
        n1, p2 = expm(A * R * lim.wrap) @ [1.0, 0.0]
        n2 = mu * p2 / 2
        assert np.isclose(lim.ratio, math.hypot(n1, n2), rtol=1e-13)
        assert np.isclose(lim.wrap, phi + math.atan2(n2, n1), rtol=1e-13) and lim.psi > 0
    assert co.string_limit(5.0, 0.0).ratio == 1.0
    assert math.isclose(co.string_limit(5.0, 0.35).ratio, 2.46693, abs_tol=5e-6)  # the formulation's value: ~2.4669


@pytest.mark.parametrize("mu,phi", [(0.1, math.pi), (0.35, math.pi), (1.0, 90 * DEG), (0.5, 30 * DEG)])
def test_large_cylinders_tend_to_the_classic_capstan(mu, phi):
    """As d grows the slow rate r R -> mu, the lean psi -> 0 and the layer's loss -> 0: exp(mu phi),
    with an error of order 1/d."""
    gaps = [abs(co.string_limit(d, mu, phi).ratio / math.exp(mu * phi) - 1) for d in (1e1, 1e2, 1e3, 1e4, 1e6)]
    assert all(b < a for a, b in zip(gaps, gaps[1:])) and gaps[-1] < 1e-5
    assert 5 < gaps[2] / gaps[3] < 20  # first order in 1/d


SCENES = [(d, mu, phi) for d in (1.0, 10.0, 1000.0) for mu in (0.1, 1.0) for phi in (30 * DEG, 180 * DEG)]


@pytest.mark.parametrize("d,mu,phi", SCENES)
def test_convergence_to_the_thick_rod_capstan_law(d, mu, phi):
    """fl/f0 -> string_limit(d, mu, phi) at first order in xi/f0 (the square of the elastica length),
    for f0/xi from 1e2 to 1e6, d from 1 to 1000, phi from 30 to 180 degrees, mu from 0.1 to 1. At
    d = 1000 the difference at f0/xi = 1e6 reaches the collocation's own error (below 1e-9)."""
    lim = co.string_limit(d, mu, phi)
    ell = math.pi * (1 + d) + 40.0
    ratios = {q: co.solve(0.01, d, mu, xi=0.01 / q, ell=ell, phi=phi) for q in (1e2, 1e4, 1e6)}
    gap = {q: abs(s.ratio / lim.ratio - 1) for q, s in ratios.items()}
    assert gap[1e4] < 0.05 * gap[1e2]
    assert gap[1e6] <= 1.2e-2 * gap[1e4] + 1e-9  # gap ~ C xi / f0 once asymptotic
    sol = ratios[1e6]
    assert sol.regime == "arc" and abs(sol.wrap - lim.wrap) < 3e-3 / ((1 + d) / 2)  # touch-down lambda / R short
    assert sol.margins["curvature_c0"] > 0 and sol.admissible


@pytest.mark.parametrize("d,mu,phi,q", [(5.0, 0.35, math.pi, 1e3), (5.0, 0.35, math.pi, 1e6),
                                        (1.0, 1.0, 30 * DEG, 1e5), (1000.0, 1.0, math.pi, 1e4),
                                        (126.331, 0.8148, math.pi, 0.17276 * 16)])
def test_error_estimate_stays_honest_on_string_like_scenes(d, mu, phi, q):
    """The elastica lengths sqrt(xi/F) are tiny here (1e-3 of a thickness at f0/xi = 1e6) and the
    arms are up to a million of them long. The estimate still bounds the error, checked against a
    mesh refined twice and against the independent reference."""
    ell = math.pi * (1 + d) + 40.0
    kw = dict(xi=0.01 / q, ell=ell, phi=phi)
    sol = co.solve(0.01, d, mu, **kw)
    fine = co.solve(0.01, d, mu, mesh=Mesh(64, 128), error=False, **kw)
    ref = reference(0.01, d, mu, "arc", phi=phi, xi=kw["xi"], ell=ell)
    true = abs(sol.ratio / ref.ratio - 1)
    assert abs(fine.ratio / ref.ratio - 1) < 1e-10
    assert true <= sol.error["ratio"] + 1e-11  # a bound, up to the round-off of both solves
    assert np.isclose(sol.s_b, ref.s_b, rtol=1e-8) and np.isclose(sol.s_c, ref.s_c, rtol=1e-8)


def test_ropes_and_cords_solve():
    """The scenes that the false lift-off condition refused: a cord (xi = 1e-5), loads up to f0/xi
    of order 10 at d = 5, a wide drum at mu = 0.81. Values from the independent whole-rod check of
    the issue that found them: 12.5113 and 9.1155 (first-order accurate, 1e-4)."""
    cord = co.solve(0.01, 5.0, 0.35, xi=1e-5)
    assert cord.regime == "arc" and cord.margins["curvature_c0"] > 0
    assert abs(cord.ratio / co.string_limit(5.0, 0.35).ratio - 1) < 1e-4
    branch = co.sweep(np.linspace(1.0, 1.2, 5), 5.0, 0.35)  # smooth through 1.15, where the refusal began
    assert branch.ok.all() and np.all(np.diff(branch.ratio) > 0)
    assert np.isclose(co.solve(0.17276, 126.331, 0.8148, xi=1 / 16, ell=321.1).ratio, 12.5113, rtol=2e-4)
    assert np.isclose(co.solve(0.08258, 23.91, 0.7493, xi=1 / 16, ell=643.6).ratio, 9.1155, rtol=2e-4)


def test_very_long_arms_are_prolonged_straight():
    """An arm tens of thousands of elastica lengths long is solved as 300 of them and a straight
    part: fl/f0 does not depend on the rod's length but through tails of exp(-300); the contact
    moves by half the added length, and the profile reaches both ends of the whole rod."""
    short = co.solve(0.01, 5.0, 0.35, xi=1e-8, ell=11.0)
    long = co.solve(0.01, 5.0, 0.35, xi=1e-8, ell=40.0)
    assert long.cut > 0 and np.isclose(long.ratio, short.ratio, rtol=1e-12)
    assert np.isclose(long.s_b - short.s_b, 14.5, rtol=1e-9) and np.isclose(long.s_c - short.s_c, 14.5, rtol=1e-9)
    prof = long.profile
    assert prof.s[0] == 0 and np.isclose(prof.s[-1], 40.0, rtol=1e-12)
    e0 = np.array([0.0, -1.0])  # both ends equally far down their pull lines
    assert np.isclose(np.array([prof.x[0], prof.y[0]]) @ e0, np.array([prof.x[-1], prof.y[-1]]) @ e0, atol=1e-9)
    assert sum(long.lengths.values()) == pytest.approx(40.0, rel=1e-12)
