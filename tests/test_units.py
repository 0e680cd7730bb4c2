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


def test_a_refusal_in_si_units():
    """The solver's message, in units of H and EA, with its quantities in N, mm, m and degrees."""
    from capstan_ocp.units import si_message

    steel = BELTS["steel"]
    f0 = 1e-6 / steel.EA
    text = (f"no admissible equilibrium at f0={f0:.6g} (d=250, mu=0.15, phi=3.14159): point: violates "
            f"length_arm1=-21.1, fl=-1.05; the lift-off force fl = 0.5 EA is below f0* = {2 * f0:.6g} (units "
            f"of EA), the contact 0.5 thicknesses from s_a = 10, ell = 3480")
    si = si_message(text, steel)
    assert si.startswith("no admissible equilibrium at F0 = 1e-06 N (D = 50 mm, mu=0.15, phi = 180 deg)")
    assert "violates length_arm1, fl;" in si  # margins, not forces: their numbers are left out
    assert f"FL = {0.5 * steel.EA:.4g} N" in si and "F0* = 2e-06 N" in si
    assert "0.1 mm from S_a = 2 mm" in si and "L = 0.696 m" in si
    assert "EA" not in si and "f0" not in si and "thickness" not in si


def test_solve_si_refuses_in_si_and_keeps_the_solver_text(monkeypatch):
    """The same exception class and attributes; the message in N, the solver's own text as detail."""
    import capstan_ocp.units as units

    def refuse(f0, d, mu, *a, **k):
        raise co.ConvergenceError(f"IPOPT stopped at f0 = {f0:.6g} (d = {d:g})", last="w", residual=1.5)

    monkeypatch.setattr(units, "solve", refuse)
    with pytest.raises(co.ConvergenceError) as info:
        solve_si(BELTS["steel"], 2.0)
    exc = info.value
    assert str(exc) == "IPOPT stopped at F0 = 2 N (D = 50 mm)"
    assert exc.last == "w" and exc.residual == 1.5 and isinstance(exc.__cause__, co.ConvergenceError)
    assert exc.detail.startswith("in units of H and EA: IPOPT stopped at f0 = ")


def test_an_si_refusal_that_does_not_quote_the_load_says_which_it_is(monkeypatch):
    import capstan_ocp.units as units

    def refuse(*a, **k):
        raise co.NoEquilibriumError("no admissible equilibrium: the rod would touch itself")

    monkeypatch.setattr(units, "solve", refuse)
    with pytest.raises(co.NoEquilibriumError, match=r"touch itself \(F0 = 2 N on D = 50 mm\)$"):
        solve_si(BELTS["steel"], 2.0)


def test_a_belt_file_loads_into_one_object_and_the_pair_is_deprecated(tmp_path):
    """BeltScene.from_toml holds everything the file says (the belt, mu and D); Belt.from_toml's
    (Belt, dict) pair, where dropping the dict lost mu and D silently, warns."""
    path = tmp_path / "belt.toml"
    path.write_text('name = "mine"\nE = 2.1e9\nH = 1.0e-3\nW = 10e-3\nL = 0.6\nmu = 0.3\nD = 0.05\n')
    scene = co.BeltScene.from_toml(path)
    assert scene.belt == co.Belt(E=2.1e9, H=1.0e-3, L=0.6, W=10e-3, name="mine")
    assert (scene.mu, scene.D) == (0.3, 0.05)
    (tmp_path / "bare.toml").write_text("E = 2.1e9\nH = 1.0e-3\nW = 10e-3\nL = 0.6\n")
    bare = co.BeltScene.from_toml(tmp_path / "bare.toml")
    assert bare.mu is None and bare.D is None
    with pytest.warns(DeprecationWarning, match=r"BeltScene.from_toml\(path\)"):
        belt, defaults = co.Belt.from_toml(path)
    assert belt == scene.belt and defaults == {"mu": 0.3, "D": 0.05}
