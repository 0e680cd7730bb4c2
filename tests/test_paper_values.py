"""The values Grandgeorge, Sano & Reis (2022) print (d = 5, xi = 1/12, ell = 40), to their digits."""
import numpy as np


def _at(profile, s, field):
    """Values of a field at the nodes with arclength s (two at a joint: before, after)."""
    idx = np.flatnonzero(np.isclose(profile.s, s, rtol=0, atol=1e-12))
    assert idx.size == 2, "a joint appears twice in the profile"
    return getattr(profile, field)[idx]


def test_sliding_point_contact_arclength(solve_cached):
    sol = solve_cached(2e-3, 5.0, 0.35)  # Fig. 14A
    assert sol.regime == "point"
    assert round(sol.s_a, 2) == 21.87


def test_sliding_arc_geometry_and_tension_jump(solve_cached):
    sol = solve_cached(2e-2, 5.0, 0.35)  # Fig. 14B
    assert sol.regime == "arc"
    assert round(sol.s_b, 2) == 17.40
    assert round(sol.s_c, 2) == 23.52
    n1_minus, n1_plus = _at(sol.profile, sol.s_c, "n1")
    assert float(f"{n1_minus:.1e}") == 3.4e-2
    assert float(f"{n1_plus:.0e}") == 4e-2
    # The jump is the friction of the lift-off force: n1(c+) - n1(c-) = mu lambda_c2 (Eq. 48).
    assert np.isclose(n1_plus - n1_minus, 0.35 * sol.lambdas["c"], rtol=1e-10)


def test_static_shear_before_touchdown(solve_cached):
    sol = solve_cached(2e-2, 5.0, 0.0)  # Section 5.1
    assert sol.regime == "arc"
    n2_minus, n2_plus = _at(sol.profile, sol.s_b, "n2")
    assert float(f"{n2_minus:.2g}") == 0.013
    # Frictionless arc: n2 = 0 inside, so the whole shear is taken by lambda_b (Eq. 26).
    assert abs(n2_plus) < 1e-14
    assert np.isclose(sol.lambdas["b"], n2_minus, rtol=1e-12)


def test_classic_capstan_values_of_the_belts():
    """Section 7: exp(mu pi) = 1.60 (steel, mu = 0.15) and 2.26 (polyurethane, mu = 0.26)."""
    assert round(np.exp(0.15 * np.pi), 2) == 1.60
    assert round(np.exp(0.26 * np.pi), 2) == 2.26
