"""Stiff and extreme scenes: convergence, regime, error against the reference, and sol.error.

The error estimate is the difference to the nested coarser mesh (estimate_error): it must
bound the true error, measured against the quadrature reference. Both methods carry
round-off: they agree to ROUNDOFF at best (measured: <= 5e-12 on the default mesh).
"""
import warnings

import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.reference import reference, reference_transition

ROUNDOFF = 1e-11

SCENES = {
    "static arc (mu = 0)": (2e-2, 5.0, 0.0, 1 / 12, 40.0),
    "static point (mu = 0)": (2e-3, 5.0, 0.0, 1 / 12, 40.0),
    "mu = 1e-4 arc": (2e-2, 5.0, 1e-4, 1 / 12, 40.0),
    "mu = 1e-4 point": (2e-3, 5.0, 1e-4, 1 / 12, 40.0),
    "mu = 1, d = 1 arc": (0.1, 1.0, 1.0, 1 / 12, 40.0),
    "mu = 1, d = 1 point": (0.01, 1.0, 1.0, 1 / 12, 40.0),
    "thin belt arc": (1e-5, 250.0, 0.15, 1 / 12, 3480.0),
    "thin belt point": (1e-6, 250.0, 0.15, 1 / 12, 3480.0),
    "xi = 1/16 arc": (2e-2, 5.0, 0.35, 1 / 16, 40.0),
    "xi = 1/16 point": (2e-3, 5.0, 0.35, 1 / 16, 40.0),
    "f0 = 1e-4": (1e-4, 5.0, 0.35, 1 / 12, 40.0),
    "f0 = 1e-3": (1e-3, 5.0, 0.35, 1 / 12, 40.0),
    "f0 = 1e-1": (1e-1, 5.0, 0.35, 1 / 12, 40.0),
    "f0 = 0.5": (0.5, 5.0, 0.35, 1 / 12, 40.0),
}


def _ipopt_started_and_converged(sol):
    """A cold solve: its coarse rung converged (Newton's method from the path's guess, or IPOPT where
    Newton does not converge), and the final solve (Newton on the default mesh, or IPOPT as the
    fallback) passed the residual test."""
    from capstan_ocp.assembler import RESIDUAL_TOL

    st = sol.stats
    converged = {"ipopt": "Solve_Succeeded", "newton": "converged_abstol"}[st.get("cold_method", st["method"])]
    assert st.get("cold_status", st["status"]) in (converged, "converged_abstol_step"), st.get("cold_start")
    assert st["status"] in ("Solve_Succeeded", "converged_abstol") and st["residual"] <= RESIDUAL_TOL


def _check_against_reference(sol, f0, d, mu, xi, ell):
    f_star = reference_transition(d, mu, xi, ell)
    expected = "point" if f0 < f_star else "arc"
    assert sol.regime == expected and sol.admissible
    _ipopt_started_and_converged(sol)
    ref = reference(f0, d, mu, expected, xi, ell)
    true = {"ratio": abs(sol.ratio / ref.ratio - 1)}
    for k in ("s_a", "s_b", "s_c"):
        if getattr(ref, k) is not None:
            true[k] = abs(getattr(sol, k) - getattr(ref, k)) / getattr(ref, k)
    return true


@pytest.mark.parametrize("name", SCENES)
def test_scene_converges_in_the_right_regime_and_the_estimate_bounds_the_error(name):
    f0, d, mu, xi, ell = SCENES[name]
    sol = co.solve(f0, d, mu, xi, ell)
    true = _check_against_reference(sol, f0, d, mu, xi, ell)
    assert true["ratio"] < 1e-10
    for k, err in true.items():
        assert err <= sol.error[k] + ROUNDOFF, (k, err, sol.error[k])
        assert sol.error[k] < 1e-7


@pytest.mark.parametrize("mesh", [co.Mesh(2, 4, 3), co.Mesh(4, 8, 3), co.Mesh(4, 8, 4), co.Mesh(8, 16, 4)])
@pytest.mark.parametrize("name", ["mu = 1, d = 1 arc", "thin belt arc", "mu = 1e-4 point", "xi = 1/16 arc"])
def test_estimate_bounds_the_error_on_coarse_meshes(name, mesh):
    """Where the discretisation error dominates round-off, the estimate must still bound it."""
    f0, d, mu, xi, ell = SCENES[name]
    scene = co.Scene(f0, d, mu, xi, ell)
    ref = reference(f0, d, mu, "arc" if "arc" in name else "point", xi, ell)
    sol = co.solve_regime(scene, ref.regime, mesh=mesh, error=True)
    err = abs(sol.ratio / ref.ratio - 1)
    assert err > 100 * ROUNDOFF  # a coarse mesh: the estimate is tested, not round-off
    assert err <= sol.error["ratio"]


@pytest.mark.parametrize("d,mu", [(5.0, 0.35), (5.0, 0.0), (250.0, 0.15)])
def test_loads_exactly_at_the_transition(d, mu):
    ell = 3480.0 if d > 100 else 40.0
    f_star = co.transition_force(d, mu, ell=ell)
    sol = co.solve(f_star, d, mu, ell=ell)
    assert sol.admissible
    assert sol.regime == "point" and abs(sol.margins["curvature_a0"]) < 1e-8
    ref = reference(f_star, d, mu, "point", ell=ell)
    assert abs(sol.ratio / ref.ratio - 1) < 1e-10
    arc = co.solve(f_star, d, mu, ell=ell, contact="arc")  # the arc of zero length is admissible too
    assert abs(arc.wrap) < 1e-7 and np.isclose(arc.ratio, sol.ratio, rtol=1e-8)


def test_tol_refines_until_the_estimate_is_below_it():
    f0, d, mu, xi, ell = SCENES["mu = 1, d = 1 arc"]
    ref = reference(f0, d, mu, "arc", xi, ell)
    meshes = []
    for tol in (1e-4, 1e-7, 1e-10):
        sol = co.solve(f0, d, mu, xi, ell, tol=tol)
        assert max(v for k, v in sol.error.items() if k != "wrap") < tol
        assert abs(sol.ratio / ref.ratio - 1) < tol
        meshes.append(sol.stats["mesh"].arm)
    assert meshes[0] < meshes[-1]


def test_a_mesh_given_with_tol_starts_the_ladder():
    """solve(..., tol=, mesh=) starts the ladder at the mesh given, as solve_route does (until 0.14
    the mesh's intervals were dropped without a word, and the ladder started at 4 + 8): at tol = 1e-3,
    met on the first pair, the default ladder stops at 8 + 16, the given 32 + 64 at 64 + 128, with an
    estimate below tol both ways and the same answer to the looser one's estimate."""
    low = co.solve(2e-2, 5.0, 0.35, tol=1e-3)
    high = co.solve(2e-2, 5.0, 0.35, tol=1e-3, mesh=co.Mesh(32, 64))
    assert low.stats["mesh"] == co.Mesh(8, 16) and high.stats["mesh"] == co.Mesh(64, 128)
    assert max(high.error.values()) < max(low.error.values()) < 1e-3
    assert abs(high.ratio / low.ratio - 1) < 10 * low.error["ratio"]


def test_tol_resolves_the_touchdown_layer_before_it_stops():
    """At mu = 1e-4 fl/f0 converges on meshes too coarse for the 5e-5 wide layer, where p2
    dips below zero at a node; the ladder refines until that margin has settled."""
    sol = co.solve(2e-2, 5.0, 1e-4, tol=1e-4)
    assert sol.admissible and sol.margins["p2_arc0"] > 0


def test_bad_tol():
    with pytest.raises(ValueError, match=r"^tol must be in \(0, 1\)"):
        co.solve(2e-2, 5.0, 0.35, tol=0.0)


def test_stats_report_build_solve_iterations_and_mesh():
    sol = co.solve(2.2e-2, 5.0, 0.35)
    st = sol.stats
    _ipopt_started_and_converged(sol)
    assert st["iterations"] >= 1 and st["cold_iterations"] >= 1
    assert st["build_time"] > 0 and 0 < st["solve_time"] <= st["wall_time"]
    assert st["mesh"] == co.Mesh() and st["unknowns"] > 0
    # A cold solve's error estimate is its own two rungs: no solve of its own.
    assert st["error_method"] == "compared with Mesh(arm=8, arc=16, degree=5) (the cold start's rung)"
    assert st["error_time"] == 0.0
    warm = co.solve(2.21e-2, 5.0, 0.35, guess=sol).stats  # a warm solve estimates by a second solve
    assert warm["error_method"] == "compared with Mesh(arm=8, arc=16, degree=5)" and warm["error_time"] > 0
    assert co.solve(2.2e-2, 5.0, 0.35, error=False).error is None


@pytest.mark.parametrize("d,mu,ell", [(5.0, 0.35, 40.0), (1.0, 1.0, 40.0), (250.0, 0.15, 3480.0), (5.0, 0.0, 40.0)])
def test_transition_force_error_estimate_bounds_its_error(d, mu, ell):
    f_star, sol = co.transition_force(d, mu, ell=ell, full_output=True)
    true = abs(f_star / reference_transition(d, mu, ell=ell) - 1)
    assert true <= sol.error["f0"] + ROUNDOFF and sol.error["f0"] < 1e-7


@pytest.mark.parametrize("d", [5000.0, 1e4])
def test_thin_belts_on_big_drums(d):
    """d up to 1e4 with ell = 8 d: arms tens of thousands of elastica lengths long at f0 = 0.1 (they
    used to stall the continuation: ConvergenceError after 5 s at d = 5000, f0 = 0.03). Every load from
    1e-6 to 0.1 solves, with an honest estimate, and matches the reference at the ends of the range."""
    ell = 8 * d
    for f0 in (1e-6, 1e-4, 3e-2, 0.1):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", co.StrainWarning)  # 0.1 EA: a 20% strain, not the point here
            sol = co.solve(f0, d, 0.3, ell=ell)
        assert sol.admissible and sol.error["ratio"] < 1e-9
        if f0 in (1e-6, 3e-2):
            ref = reference(f0, d, 0.3, sol.regime, ell=ell)
            assert abs(sol.ratio / ref.ratio - 1) <= sol.error["ratio"] + 1e-11


@pytest.mark.parametrize("name", ["f0 = 1e-3", "f0 = 0.5", "thin belt arc", "mu = 1, d = 1 point", "static arc (mu = 0)"])
def test_ipopt_from_the_cold_guess_on_the_fine_mesh(name):
    """The default cold path (IPOPT on the 8/16 mesh, then Newton on the default one, graded from the
    coarse answer) against one IPOPT solve of the selected regime on the default mesh from the cold
    guess (co.solve_regime, graded from the guess's arm lengths): the same equilibrium. The two
    meshes differ, so the answers differ by the discretisation error, which the estimate bounds;
    both match the reference."""
    f0, d, mu, xi, ell = SCENES[name]
    a = co.solve(f0, d, mu, xi, ell)
    b = co.solve_regime(co.Scene(f0, d, mu, xi, ell), a.regime, method="ipopt")
    assert b.stats["method"] == "ipopt" and b.admissible
    assert abs(a.ratio / b.ratio - 1) <= a.error["ratio"] + ROUNDOFF
    for k in ("s_a", "s_b", "s_c"):
        if getattr(a, k) is not None:
            assert abs(getattr(a, k) / getattr(b, k) - 1) <= a.error[k] + ROUNDOFF
    assert _check_against_reference(b, f0, d, mu, xi, ell)["ratio"] < 1e-10


@pytest.mark.parametrize("name", ["f0 = 1e-3", "f0 = 0.5", "thin belt arc", "mu = 1, d = 1 point", "static arc (mu = 0)"])
def test_cold_start_on_the_coarse_mesh_gives_the_same_solution(name):
    """Newton's method on the 8/16 mesh (IPOPT where it does not converge) then Newton on the default
    one (the default cold path) against IPOPT on both rungs (method="ipopt", every NLP of the call by
    IPOPT): the same equilibrium, to the error
    estimate; both match the reference. (Until 0.8 method="ipopt" took the cylinder's own path, one
    IPOPT solve on the default mesh from the cold guess: tests/test_stiff_scenes.py's
    test_ipopt_from_the_cold_guess_on_the_fine_mesh keeps that comparison.)"""
    f0, d, mu, xi, ell = SCENES[name]
    a = co.solve(f0, d, mu, xi, ell)
    b = co.solve(f0, d, mu, xi, ell, method="ipopt")
    assert a.stats["cold_start"].startswith((f"{a.stats['cold_method']} on Mesh(arm=8, arc=16")) and (
        "then newton" in a.stats["cold_start"])
    # A one-pulley route's two rungs, both by IPOPT (on the static scene the route's half rod, since 0.10).
    assert b.stats["cold_start"].startswith("ipopt on Mesh(arm=8, arc=16") and "then ipopt" in b.stats["cold_start"]
    assert a.regime == b.regime and abs(a.ratio / b.ratio - 1) <= a.error["ratio"] + ROUNDOFF
    for k in ("s_a", "s_b", "s_c"):
        if getattr(a, k) is not None:
            assert abs(getattr(a, k) / getattr(b, k) - 1) <= a.error[k] + ROUNDOFF
    for sol in (a, b):
        assert _check_against_reference(sol, f0, d, mu, xi, ell)["ratio"] < 1e-10
