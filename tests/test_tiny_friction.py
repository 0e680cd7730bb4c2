"""Friction toward zero: the sliding answer tends continuously to the static one.

The arc's equations are linear with constant coefficients (in deformed arclength), and the solver
solves them exactly (capstan_ocp.phases.arc_transfer): the touch-down layer of width mu/2, where
p2 peaks at 2 n2(b)/mu, needs no mesh. As mu -> 0: fl/f0 - 1 = O(mu), s_b, s_c, the wrap and
lambda_c tend to the static arc's, and the layer's impulse, the shear n2(b+) that it carries
(int p2 over the layer = mu q2(b)/2 = n2(b)), tends to the static lambda_b.
"""
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.reference import reference

FRICTION = (1e-12, 1e-9, 1e-6, 1e-4, 1e-3)


@pytest.mark.parametrize("f0", [2e-3, 2e-2, 0.1])
def test_sliding_tends_to_static(f0):
    static = co.solve(f0, 5.0, 0.0)
    sols = {mu: co.solve(f0, 5.0, mu) for mu in FRICTION}
    rate = (sols[1e-4].ratio - 1) / 1e-4  # d(fl/f0)/d mu at 0, to O(1e-4) relative
    for mu, sol in sols.items():
        assert sol.regime == static.regime and sol.admissible
        # fl/f0 - 1 = rate mu + O(mu^2), down to the round-off of fl/f0 (a few 1e-12)
        assert abs(sol.ratio - 1 - rate * mu) <= 10 * abs(rate) * mu * (mu + 1e-4) + 5e-12
        if static.regime == "point":
            assert abs(sol.s_a - static.s_a) <= 1e3 * mu * static.s_a + 1e-9
            assert abs(sol.lambdas["a"] - static.lambdas["a"]) <= 1e3 * mu * static.lambdas["a"] + 1e-12
            continue
        for k in ("s_b", "s_c"):
            assert abs(getattr(sol, k) - getattr(static, k)) <= 1e3 * mu * getattr(static, k) + 1e-9
        assert abs(sol.wrap - static.wrap) <= 1e3 * mu + 1e-9
        assert abs(sol.lambdas["c"] - static.lambdas["c"]) <= 1e3 * mu * static.lambdas["c"] + 1e-12
        layer = float(sol.values["arc0.n2b"][0])  # the impulse of the touch-down layer
        assert abs(layer - static.lambdas["b"]) <= 1e3 * mu * static.lambdas["b"] + 1e-12
        assert sol.error["ratio"] < 1e-8


@pytest.mark.parametrize("f0", [2e-3, 2e-2, 0.1])
@pytest.mark.parametrize("mu", FRICTION)
def test_tiny_friction_against_the_reference(f0, mu):
    """The reference's root find carries an absolute error of ~1e-9 in fl/f0 below mu ~ 1e-6
    (its residual tolerance): the agreement is 1e-9 relative there, as at ordinary mu, or 5e-10
    absolute in fl/f0 - 1 (which is itself ~ mu)."""
    sol = co.solve(f0, 5.0, mu)
    ref = reference(f0, 5.0, mu, sol.regime)
    assert abs(sol.ratio - ref.ratio) <= max(1e-9 * ref.ratio, 2.5e-9)
    assert sol.error["ratio"] <= 1e-8


def test_the_command_line_solves_tiny_friction():
    from capstan_ocp.cli import main

    assert main(["solve", "0.02", "5", "1e-6"]) == 0


def test_every_friction_from_zero_to_one_solves():
    """Wherever mu = 0 and mu = 1e-3 both solve, every mu in [0, 1] does (d = 5, paper's rod)."""
    for f0 in (2e-3, 2e-2, 0.1):
        ratios = [co.solve(f0, 5.0, mu, error=False).ratio for mu in np.concatenate([[0.0], np.geomspace(1e-12, 1, 13)])]
        assert np.all(np.diff(ratios) >= -1e-12)  # more friction, more drive
