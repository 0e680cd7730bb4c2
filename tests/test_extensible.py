"""The extensible rod (docs/model.md, "The extensible rod"): limits, reparametrisation, reference, estimates."""
import json
import math

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.cli import main
from capstan_ocp.collocation import cumulative
from capstan_ocp.reference import reference, reference_transition
from capstan_ocp.units import BELTS, solve_si

ROUNDOFF = 1e-11


def test_extensible_must_be_a_bool():
    with pytest.raises(ValueError, match="^extensible must be True or False"):
        co.Scene(2e-2, 5.0, 0.35, extensible="yes")
    with pytest.raises(ValueError, match="^extensible must be True or False"):
        co.solve(2e-2, 5.0, 0.35, extensible=2)


def test_default_is_the_inextensible_rod():
    sol = co.solve(2e-2, 5.0, 0.35)
    assert not sol.scene.extensible and np.all(sol.profile.strain == 0)
    assert sol.deformed == sol.lengths and np.array_equal(sol.profile.sigma, sol.profile.s)


@pytest.mark.parametrize("f0,mu,phi", [(2e-3, 0.35, math.pi), (2e-2, 0.35, math.pi), (5e-2, 0.35, 2.0),
                                       (2e-2, 0.0, math.pi), (3e-3, 0.0, 1.0), (2e-2, 1.0, 2.5)])
def test_an_extensible_solution_is_an_inextensible_one_of_a_longer_rod(f0, mu, phi):
    """In deformed arclength sigma (dsigma = (1 + n1) ds) every phase obeys the inextensible
    equations, and the loads, the cylinder and the closure do not see s. So the extensible
    solution is the inextensible one of a rod as long as its deformed length: same forces, angles
    and deformed phase lengths. Its material coordinates are s = int dsigma / (1 + n1), here
    integrated along the longer inextensible rod (on its own mesh) and compared with the extensible
    solve's s_a or s_b."""
    ext = co.solve(f0, 5.0, mu, phi=phi, extensible=True, error=False)
    longer = co.solve(f0, 5.0, mu, ell=sum(ext.deformed.values()), phi=phi, error=False)
    assert ext.regime == longer.regime
    assert abs(ext.ratio / longer.ratio - 1) < 1e-9 and abs(ext.wrap - longer.wrap) < 1e-9
    for k in ext.deformed:
        assert abs(ext.deformed[k] - longer.lengths[k]) < 1e-9 * ext.scene.ell
    for k in ext.alpha:
        assert abs(ext.alpha[k] - longer.alpha[k]) < 1e-9
    # Material length of the loaded arm, from the longer rod's tension on its first phase.
    p = longer.profile
    arm = p.phase == 0
    n1 = p.n1[arm][1:]  # at the collocation nodes (every node but the first)
    K = longer.stats["mesh"].degree
    material = longer.lengths["loaded_arm"] * cumulative(1.0 / (1.0 + n1), longer.widths[0], K)[-1]
    s_contact = ext.s_a if ext.regime == "point" and not ext.scene.static else (ext.s_b if ext.regime == "arc" else None)
    if s_contact is not None:
        assert abs(material - s_contact) < 1e-9 * ext.scene.ell
    assert abs(material - ext.lengths["loaded_arm"]) < 1e-9 * ext.scene.ell


@pytest.mark.parametrize("loads", [(1e-2, 2e-2, 4e-2, 8e-2)])
def test_differences_from_the_inextensible_rod_are_of_first_order_in_f0(loads):
    """Forces are in units of EA, so the strain n1 is of the order of the load: the rod is longer by
    about f0 times its length, and the material positions move by as much. In the arc regime the
    observed order of those differences (the loaded arm's deformed length, the touch-down s_b) is 1:
    halving f0 halves them. fl/f0 itself, fixed by the contact geometry in deformed arclength, moves
    only through the total length, by far less than f0."""
    diffs = []
    for f0 in loads:
        ext = co.solve(f0, 5.0, 0.35, extensible=True, error=False)
        ine = co.solve(f0, 5.0, 0.35, error=False)
        assert ext.regime == ine.regime == "arc"
        diffs.append([ext.deformed["loaded_arm"] - ine.deformed["loaded_arm"], ext.s_b - ine.s_b,
                      ext.deformed["driving_arm"] - ine.deformed["driving_arm"]])
        assert abs(ext.ratio / ine.ratio - 1) < 1e-3 * f0
    D = np.abs(np.array(diffs))
    orders = np.log2(D[1:] / D[:-1])
    assert np.all((orders > 0.8) & (orders < 1.4)), orders
    assert np.all(np.abs(orders[-1] - 1) < 0.1), orders  # tending to 1
    # ... and bounded by the elongation of the whole rod, at most the largest strain times ell.
    assert np.all(D < (2.5 * np.array(loads)[:, None]) * 40.0)


def test_at_small_loads_the_extensible_rod_tends_to_the_inextensible_one():
    """The point regime, f0 from 1.6e-3 down to 2e-4: every difference vanishes with f0, at least
    as fast as f0 (the scaled differences do not grow as f0 decreases)."""
    scaled = []
    for f0 in (1.6e-3, 8e-4, 4e-4, 2e-4):
        ext = co.solve(f0, 5.0, 0.35, extensible=True, error=False)
        ine = co.solve(f0, 5.0, 0.35, error=False)
        assert ext.regime == ine.regime == "point"
        scaled.append([abs(ext.s_a - ine.s_a) / f0, abs(ext.deformed["loaded_arm"] - ine.deformed["loaded_arm"]) / f0])
        assert abs(ext.ratio / ine.ratio - 1) < f0
    scaled = np.array(scaled)
    assert np.all(np.diff(scaled, axis=0) < 0)  # D / f0 decreases with f0: the differences are O(f0)
    assert np.all(scaled < 40.0)


CASES = [(2e-3, 5.0, 0.35, "point", math.pi), (2e-2, 5.0, 0.35, "arc", math.pi), (2e-2, 5.0, 0.0, "arc", math.pi),
         (2e-3, 5.0, 0.0, "point", math.pi), (4e-2, 5.0, 0.35, "arc", 2.0), (0.1, 1.0, 1.0, "arc", math.pi)]


@pytest.mark.parametrize("f0,d,mu,contact,phi", CASES)
def test_extensible_collocation_agrees_with_the_reference(f0, d, mu, contact, phi):
    """The reference integrates the arms' material lengths int dsigma / (1 + n1) with n1 = +-F sin th'
    from the first integral, and the arc's with n1(sigma) from the matrix exponential."""
    sol = co.solve(f0, d, mu, phi=phi, extensible=True)
    ref = reference(f0, d, mu, contact, phi=phi, extensible=True)
    assert sol.regime == contact
    assert abs(sol.ratio / ref.ratio - 1) < 1e-9 and abs(sol.wrap - ref.wrap) < 1e-9
    for k in ("s_a", "s_b", "s_c"):
        if getattr(ref, k) is not None:
            assert abs(getattr(sol, k) / getattr(ref, k) - 1) < 1e-9
    for got, want in zip(sol.deformed.values(), ref.deformed):
        assert abs(got - want) < 1e-9 * sol.scene.ell
    # The error estimate bounds the true error, as for the inextensible rod.
    assert abs(sol.ratio / ref.ratio - 1) <= sol.error["ratio"] + ROUNDOFF


@pytest.mark.parametrize("mu,phi", [(0.35, math.pi), (0.0, math.pi), (0.35, 1.2)])
def test_extensible_transition_force(mu, phi):
    f_star, sol = co.transition_force(5.0, mu, phi=phi, extensible=True, full_output=True)
    assert abs(f_star / reference_transition(5.0, mu, phi=phi, extensible=True) - 1) < 1e-9
    assert abs(f_star / reference_transition(5.0, mu, phi=phi, extensible=True) - 1) <= sol.error["f0"] + ROUNDOFF
    assert f_star != co.transition_force(5.0, mu, phi=phi)


def test_tol_refines_the_extensible_rod_too():
    ref = reference(0.1, 1.0, 1.0, "arc", extensible=True)
    for tol in (1e-5, 1e-9):
        sol = co.solve(0.1, 1.0, 1.0, extensible=True, tol=tol)
        assert max(v for k, v in sol.error.items() if k != "wrap") < tol
        assert abs(sol.ratio / ref.ratio - 1) < tol


def test_strain_and_deformed_arclength_along_the_profile():
    """The strain is n1; at the driving end it is fl along the load line, n1 = fl cos(eps) ~ fl; the
    deformed arclength ends at the sum of the deformed phase lengths."""
    sol = co.solve(2e-2, 5.0, 0.35, extensible=True)
    p = sol.profile
    assert np.array_equal(p.strain, p.n1)
    assert abs(p.strain[-1] / sol.fl - 1) < 1e-6 and abs(p.strain[0] / sol.f0 - 1) < 1e-6
    assert abs(p.sigma[-1] - sum(sol.deformed.values())) < 1e-9
    assert np.all(np.diff(p.sigma) >= 0) and p.s[-1] == pytest.approx(40.0, abs=1e-9)
    static = co.solve(2e-2, 5.0, 0.0, extensible=True)  # the mirrored half rod keeps sigma increasing
    assert np.all(np.diff(static.profile.sigma) >= -1e-12)
    assert abs(static.profile.sigma[-1] - sum(static.deformed.values())) < 1e-9


def test_extensible_with_phi_through_sweeps_cli_and_si(tmp_path, capsys):
    f0s = [2e-3, 2e-2]
    res = co.sweep(f0s, 5.0, 0.35, phi=2.0, extensible=True, error=False)
    assert res.ok.all() and all(s.scene.extensible and s.scene.phi == 2.0 for s in res)
    assert np.allclose(res.ratio, [co.solve(f, 5.0, 0.35, phi=2.0, extensible=True).ratio for f in f0s], rtol=1e-10)
    lines = co.sweep_many(f0s, [dict(d=5.0, mu=0.35, extensible=True), dict(d=5.0, mu=0.35)], error=False,
                          max_workers=2)
    assert lines[0].scene.extensible and not lines[1].scene.extensible
    assert lines[0].column("deformed_contact")[1] > lines[0].column("length_contact")[1]
    res.to_csv(tmp_path / "e.csv")
    assert "extensible" in (tmp_path / "e.csv").read_text().splitlines()[0]
    assert main(["solve", "0.02", "5", "0.35", "--extensible", "--phi", "120deg", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["extensible"] is True and d["deformed_contact"] > d["length_contact"]
    pu = solve_si(BELTS["polyurethane"], 9.81, extensible=True)
    assert pu.solution.scene.extensible and 0 < pu.strain < 0.1 and pu.elongation > 0


def test_strain_beyond_the_inextensible_model_warns():
    """Forces are in units of EA: a tension of 0.1 is a strain of 10%, past STRAIN_LIMIT."""
    import warnings

    from capstan_ocp.solver import STRAIN_LIMIT

    with pytest.warns(co.StrainWarning, match="extensible=True"):
        co.solve(0.1, 5.0, 0.35)
    with warnings.catch_warnings():
        warnings.simplefilter("error", co.StrainWarning)
        co.solve(0.1, 5.0, 0.35, extensible=True)  # the extensible rod carries its strain
        co.solve(0.5 * STRAIN_LIMIT / 2.2, 5.0, 0.35)  # fl/f0 ~ 2.2: below the limit
