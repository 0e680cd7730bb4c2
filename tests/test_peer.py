"""The solve_bvp peer baseline solves the same model (so the benchmark compares like with like)."""
import warnings

import pytest

from capstan_ocp.peer_bvp import solve_bvp_regime
from capstan_ocp.reference import reference


@pytest.mark.parametrize("f0,contact", [(2e-2, "arc"), (2e-3, "point")])
def test_peer_agrees_with_the_reference(f0, contact):
    ref = reference(f0, 5.0, 0.35, contact)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        res = solve_bvp_regime(f0, 5.0, 0.35, contact, tol=1e-8)
    assert res.success
    assert abs(res.ratio / ref.ratio - 1) < 1e-8
    s = res.s_a if contact == "point" else res.s_b
    assert abs(s - (ref.s_a if contact == "point" else ref.s_b)) < 1e-6


def test_peer_is_for_sliding_scenes():
    with pytest.raises(ValueError, match="^mu must be > 0"):
        solve_bvp_regime(2e-2, 5.0, 0.0, "arc")


@pytest.mark.parametrize("f0,contact", [(2e-2, "arc"), (2e-3, "point")])
def test_peer_starts_from_a_solution(f0, contact):
    """Warm from capstan_ocp's answer (the one result type, its phases and joints the route's:
    arm0, arc0, arm1; b0, c0), the peer lands on the same root as from cold."""
    import capstan_ocp as co

    sol = co.solve(f0, 5.0, 0.35)
    assert sol.regime == contact
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        warm = solve_bvp_regime(f0, 5.0, 0.35, contact, tol=1e-8, guess=sol)
        cold = solve_bvp_regime(f0, 5.0, 0.35, contact, tol=1e-8)
    assert warm.success and abs(warm.ratio / cold.ratio - 1) < 1e-8 and abs(warm.ratio / sol.ratio - 1) < 1e-8
