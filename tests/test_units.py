"""SI units, on the two belts of Section 7."""
import math

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.units import BELTS, Belt, solve_si, sweep_si


def test_dimensionless_numbers_of_the_belts():
    steel, pu = BELTS["steel"], BELTS["polyurethane"]
    assert steel.xi == 1 / 12 and pu.xi == 1 / 16
    assert math.isclose(0.050 / steel.H, 250.0) and round(0.050 / pu.H, 2) == 8.40
    assert math.isclose(steel.L / steel.H, 3480.0)
    assert math.isclose(steel.EA, 155.8e9 * 9.95e-3 * 0.20e-3)
    assert math.isclose(pu.EA, 22.1e6 * math.pi * 5.95e-3 ** 2 / 4)


@pytest.mark.parametrize("name,classic", [("steel", 1.60), ("polyurethane", 2.26)])
def test_belts_at_one_kilogram(name, classic):
    """F0 = 9.81 N (the photographs of Fig. 16): the SI result is the dimensionless solve in
    newtons and millimetres, and stays below the classic capstan value."""
    belt = BELTS[name]
    out = solve_si(belt, 9.81)
    sol = co.solve(9.81 / belt.EA, 0.050 / belt.H, out.mu, belt.xi, belt.L / belt.H)
    assert out.regime == sol.regime == "arc"
    assert math.isclose(out.FL, sol.fl * belt.EA, rel_tol=1e-12)
    assert math.isclose(out.S_b, sol.s_b * belt.H * 1e3, rel_tol=1e-12)
    assert math.isclose(out.wrap_deg, math.degrees(sol.wrap), rel_tol=1e-12)
    assert round(out.classic, 2) == classic
    assert 1.0 < out.ratio < out.classic
    assert 0 < out.wrap_deg < 180


def test_belt_sweep_in_newtons():
    F0, FL, res = sweep_si(BELTS["steel"], [0.5, 9.81, 30.0])
    assert res.ok.all()
    assert np.all(np.diff(FL / F0) > 0)  # the force ratio grows with the load on this belt
    assert math.isclose(FL[1], solve_si(BELTS["steel"], 9.81).FL, rel_tol=1e-9)


def test_bad_si_input():
    with pytest.raises(ValueError, match="^E must be > 0"):
        Belt(E=-1, H=1e-3, L=0.5, W=1e-2)
    with pytest.raises(ValueError, match="^W must be > 0"):
        Belt(E=1e9, H=1e-3, L=0.5)
    with pytest.raises(ValueError, match="^F0 must be > 0"):
        solve_si(BELTS["steel"], 0.0)
    with pytest.raises(ValueError, match="^section must be"):
        Belt(E=1e9, H=1e-3, L=0.5, section="square", W=1e-3)
