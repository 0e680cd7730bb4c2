"""Newton's method (capstan_ocp.newton) against CasADi's fast_newton rootfinder, its reference.

The claim: the buffered Newton loop takes the iterates of ``fast_newton`` (the same residual, the
same sparse QR, the same update and stopping rules), so every answer it gives is the old one to
round-off, and its status and iteration count are the ones ``fast_newton`` reports.
"""
import math
import numpy as np
import pytest

import capstan_ocp as co
from capstan_ocp.assembler import problem
from capstan_ocp.newton import PREDICT_CONVERGED, _norm_inf
from capstan_ocp.scene import Scene
from capstan_ocp.regime_solve import _start, _tilts, solve_regime


def _warm(f0, d, mu, contact, step=1.07, extensible=False, mesh=co.Mesh()):
    """A warm sweep step: the solution at f0, and the start it gives at f0 * step."""
    prev = solve_regime(Scene(f0, d, mu, extensible=extensible), contact, mesh=mesh, method="ipopt")
    scene = Scene(f0 * step, d, mu, extensible=extensible)
    prob = problem(prev.regime_name, mesh, extensible=extensible)
    w0, params, _, _ = _start(prob, scene, prev, _tilts(scene, None, prob.regime))
    return prob, w0, params


SCENES = {
    "point": (2e-3, 5.0, 0.35, "point", False),
    "arc": (5e-2, 5.0, 0.35, "arc", False),
    "arc, extensible": (5e-2, 5.0, 0.35, "arc", True),
    "static arc (mu = 0, half rod)": (5e-2, 5.0, 0.0, "arc", False),
}


@pytest.mark.parametrize("name", SCENES)
def test_same_iterates_as_fast_newton(name):
    f0, d, mu, contact, ext = SCENES[name]
    prob, w0, params = _warm(f0, d, mu, contact, extensible=ext)
    w_new, st_new, v_new = prob.solve(params, w0, "newton")
    w_old, st_old, v_old = prob.solve(params, w0, "fast_newton")
    assert st_new["iterations"] >= 2  # a real warm step, not a start already at the root
    assert (st_new["status"], st_new["iterations"]) == (st_old["status"], st_old["iterations"])
    assert np.max(np.abs(w_new - w_old)) <= 1e-12 * np.max(np.abs(w_old))
    for k in prob.summary_names:
        a, b = v_new[f"summary.{k}"][0], v_old[f"summary.{k}"][0]
        assert (np.isnan(a) and np.isnan(b)) or abs(a - b) <= 1e-12 * max(1.0, abs(b)), k
    # The outputs handed back by the loop's last check are those of the solution it returns.
    fresh = prob.evaluate(w_new, params)
    assert all(np.array_equal(v_new[k], fresh[k], equal_nan=True) for k in fresh)


def test_the_last_check_uses_the_outputs_and_saves_a_jacobian():
    prob, w0, params = _warm(*SCENES["arc"][:4])
    nl = prob.newton_loop
    calls = []

    def finish(w):
        calls.append(w)
        values = prob.evaluate(w, params)
        return values, float(values["residual"][0])

    w, finished = nl.solve(w0, params, finish)
    assert nl.stats["return_status"] == "converged_abstol"
    # Each step factorises once; the check after the last one is the caller's, not a Jacobian's.
    assert nl.stats["factorizations"] == nl.stats["iter_count"]
    assert finished is not None and len(calls) == 1 and np.array_equal(calls[0], w)
    assert finished["residual"][0] <= nl.abstol
    # Without the caller's outputs the loop checks with its own evaluation, and lands on the same w.
    w2, none = nl.solve(w0, params)
    assert none is None and np.array_equal(w, w2)


def test_a_start_at_the_root_takes_no_step_and_a_far_one_fails_as_before():
    prob, w0, params = _warm(*SCENES["arc"][:4])
    w, st, _ = prob.solve(params, w0, "newton")
    again, st0, _ = prob.solve(params, w, "newton")
    assert st0["iterations"] == 0 and np.array_equal(again, w)
    # From a start far off (every unknown 3 times its value) both stop the same way.
    outcomes = []
    for method in ("newton", "fast_newton"):
        try:
            w_far, st_far, _ = prob.solve(params, 3 * w0, method)
            outcomes.append((st_far["status"], st_far["iterations"], w_far))
        except co.CapstanError as exc:
            outcomes.append((str(exc), None, None))
    assert outcomes[0][:2] == outcomes[1][:2]


@pytest.mark.parametrize("name", ["point", "arc"])
def test_a_singular_start_fails_as_before(name):
    """From w = 0 the Jacobian is singular (the QR meets zero pivots): the iterates turn non-finite
    exactly as fast_newton's do, at the same step and with the same status."""
    prob, w0, params = _warm(*SCENES[name][:4])
    outcomes = []
    for method in ("newton", "fast_newton"):
        with pytest.raises(co.CapstanError, match="non-finite iterate") as exc:
            prob.solve(params, np.zeros_like(w0), method)
        outcomes.append(str(exc.value))
    assert outcomes[0] == outcomes[1]


def test_norm_skips_nan_as_casadi_does():
    assert _norm_inf(np.array([np.nan, -2.0, 1.0])) == 2.0
    assert _norm_inf(np.array([np.nan, np.nan])) == 0.0
    assert _norm_inf(np.array([np.inf, 1.0])) == np.inf
    assert 0 < PREDICT_CONVERGED < 1e-3


def test_a_nan_equation_makes_the_residual_nan():
    """CasADi's norm_inf skips NaN entries (fmax), so equations that are NaN at a finite iterate would
    pass the residual test on the others; the assembler's residual_norm is NaN there, and equal to
    norm_inf to the bit otherwise."""
    import casadi as ca

    from capstan_ocp.assembler import residual_norm

    x = ca.SX.sym("x", 3)
    g = ca.vertcat(ca.sqrt(x[0]), x[1], -x[2])
    plain = ca.Function("plain", [x], [ca.norm_inf(g)])
    ours = ca.Function("ours", [x], [residual_norm(g)])
    bad = [-1.0, 1e-13, 2e-13]  # sqrt(-1) is NaN; the other entries are below RESIDUAL_TOL
    assert float(plain(bad)) == 2e-13  # the reason for residual_norm
    assert math.isnan(float(ours(bad)))
    for good in ([4.0, 1e-3, -2e-3], [0.0, 0.0, 0.0], [1e-30, -7.5, 3.25]):
        assert float(ours(good)) == float(plain(good))
    assert float(ours([float("inf"), 0.0, 0.0])) == float("inf")
