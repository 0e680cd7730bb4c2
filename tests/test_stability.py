"""Stability of equilibria: the second variation of the potential energy (docs/stability.md).

Known answers: the Euler column (pinned ends: the lowest eigenvalue is xi pi^2/L^2 - P exactly in
the continuum), the column with the model's ends (free, dead loads, held at one point: unstable
at any compression), the buckled Euler elastica (first mode stable, second unstable: Born 1906,
Maddocks 1984), the rigid plank on a cylinder (rolling: stable; frictionless, sliding: unstable).
Then the model's scenes: the frictionless rod on the cylinder at phi = pi and the paper's sliding
scene are stable; the straight compressed lever at 359 degrees is not.
"""
import math
import warnings

import casadi as ca
import numpy as np
import pytest
import scipy.linalg
import scipy.special

import capstan_ocp as co
from capstan_ocp.second_variation import reduced_hessian
from capstan_ocp.stability import SEGMENTS, stability_of
from capstan_ocp.stability_rule import compression_of

XI = 1.0 / 12.0


def _column(P, L=10.0, N=400, theta=None):
    """A rod on y = 0 from x = 0, pushed by P at both ends; node 0 pinned, node N on the line."""
    h = np.full(N, L / N)
    th = np.zeros(N) if theta is None else theta
    loads = np.zeros((N + 1, 2))
    loads[0], loads[-1] = (P, 0.0), (-P, 0.0)
    lines = [(0, (0.0, 1.0), 0.0), (0, (1.0, 0.0), 0.0), (N, (0.0, 1.0), 0.0)]
    return reduced_hessian(th, np.zeros(2), h, XI, loads, lines=lines)


@pytest.mark.parametrize("factor", [0.99, 1.01])
def test_euler_column_pinned_ends(factor):
    """Pinned ends, dead load P: delta^2 V = int xi dtheta'^2 - P dtheta^2 ds with int dtheta = 0, so
    the lowest eigenvalue is xi pi^2 / L^2 - P (mode cos(pi s / L)): negative iff P > P_E."""
    L = 10.0
    PE = math.pi ** 2 * XI / L ** 2
    out = _column(factor * PE, L)
    e = out["eigenvalues"][0]
    assert (e > 0) == (factor < 1)
    assert abs(e - (PE - factor * PE)) < 1e-3 * PE  # second order in h: 5e-8 at N = 400
    # the second eigenvalue: the mode cos(2 pi s / L)
    assert abs(out["eigenvalues"][1] - (4 * PE - factor * PE)) < 1e-3 * PE


def test_euler_column_converges_in_the_grid():
    """The discretisation error of the lowest eigenvalue falls by 4 as N doubles (second order)."""
    PE = math.pi ** 2 * XI / 100.0
    errs = [abs(_column(0.5 * PE, N=N)["eigenvalues"][0] - 0.5 * PE) for N in (50, 100, 200)]
    assert 3.5 < errs[0] / errs[1] < 4.5 and 3.5 < errs[1] / errs[2] < 4.5


def test_column_with_the_models_ends_is_unstable_at_any_compression():
    """The model's ends are free (m = 0) and their loads dead along fixed lines; a straight rod held
    at one point only (a pin in its middle) turns about it: delta theta = const is admissible and
    delta^2 V = -P L dtheta^2 < 0 at any P > 0. Far below the Euler load it is unstable already."""
    L, N = 10.0, 400
    P = 0.05 * math.pi ** 2 * XI / L ** 2
    h = np.full(N, L / N)
    loads = np.zeros((N + 1, 2))
    loads[0], loads[-1] = (P, 0.0), (-P, 0.0)
    pin = [(N // 2, (1.0, 0.0), L / 2), (N // 2, (0.0, 1.0), 0.0)]
    out = reduced_hessian(np.zeros(N), np.zeros(2), h, XI, loads, lines=pin)
    # Bounds: the rigid turn's Rayleigh quotient is -P L / (L + L/4) (the metric adds |dr_0|^2 / L to
    # int dtheta^2 = L), an upper bound; delta^2 V >= -P int dtheta^2 >= -P (metric), a lower one.
    e = out["eigenvalues"][0]
    assert -P <= e <= -P / 1.25 * (1 - 1e-12)


def _buckled(k, waves, L=10.0, N=400):
    """The pinned elastica with ``waves`` half-waves: sin(theta/2) = k sn(w s + K, k), w L = 2 K waves,
    P = xi w^2 (theta'' + (P/xi) sin theta = 0, theta' = 0 at both ends)."""
    m = k * k
    K = scipy.special.ellipk(m)
    w = 2 * K * waves / L
    s = (np.arange(N) + 0.5) * L / N
    sn = scipy.special.ellipj(w * s + K, m)[0]
    theta = 2 * np.arcsin(k * sn)
    return _column(XI * w * w, L, N, theta)


@pytest.mark.parametrize("k", [0.3, 0.7])
def test_buckled_elastica_first_mode_stable_second_unstable(k):
    """The inflexional elastica of the pinned column: the first buckled mode is stable, the second
    unstable (Born 1906; Maddocks, Arch. Rational Mech. Anal. 85, 1984: conjugate points).
    The sampled state is the discrete equilibrium to second order in h."""
    one, two = _buckled(k, 1), _buckled(k, 2)
    assert one["residual"] < 1e-3 and two["residual"] < 1e-3
    assert one["eigenvalues"][0] > 0
    assert two["eigenvalues"][0] < 0 < two["eigenvalues"][1]  # one unstable direction


PLANK = dict(N=200, L=6.0, R=2.0, W=1e-3)


def _plank(slides):
    """A stiff straight rod across the top of a circle, its middle node on it, loaded down at both ends."""
    N, L, R, W = PLANK["N"], PLANK["L"], PLANK["R"], PLANK["W"]
    h = np.full(N, L / N)
    loads = np.zeros((N + 1, 2))
    loads[0] = loads[-1] = (0.0, -W / 2)
    r0 = np.array([-L / 2, R])
    # (The straight plank is the equilibrium to O(W L^2 / xi); its contact force is W.)
    return reduced_hessian(np.zeros(N), r0, h, 1e3, loads, circles=[(N // 2, (0.0, 0.0), R, slides)],
                           multipliers=[W])


def test_plank_on_a_frictionless_cylinder():
    """A stiff plank balanced on a frictionless cylinder (weight W at its ends), as two rigid degrees
    of freedom. Its contact sliding along it (a point contact): the plank tangent at the circle's
    point of angle w, its middle u along it, height R cos w + u sin w: Hessian W [[-R, 1], [1, 0]]
    (indefinite: it slides off), metric from dr_0 = w (-R, -L/2) + u (1, 0) and dtheta = w. Its
    middle a material point on the circle (a bead on a ring) with the plank turning freely about it
    by b: height R cos w, Hessian diag(-W R, 0), metric diag(R^2 / L, L + L/4): lowest -W L / R.
    The flexible rod (xi = 1000) differs from the rigid plank by O(W L^2 / xi)."""
    L, R, W = PLANK["L"], PLANK["R"], PLANK["W"]
    A = W * np.array([[-R, 1.0], [1.0, 0.0]])
    B = np.array([[L + (R * R + L * L / 4) / L, -R / L], [-R / L, 1 / L]])
    slide = scipy.linalg.eigh(A, B, eigvals_only=True)[0]
    assert abs(_plank(True)["eigenvalues"][0] / slide - 1) < 1e-4
    assert abs(_plank(False)["eigenvalues"][0] / (-W * L / R) - 1) < 1e-4


def test_hessian_against_casadi():
    """The gradient and the Lagrangian's Hessian of reduced_hessian against CasADi's derivatives of
    the same energy and constraints written out (material circles, a line, the closure)."""
    rng = np.random.default_rng(3)
    N = 9
    th, h = rng.normal(size=N) * 0.5, rng.uniform(0.5, 1.5, N)
    r0 = rng.normal(size=2)
    loads, couples = rng.normal(size=(N + 1, 2)), rng.normal(size=N)
    circles = [(3, (0.2, -0.1), 1.7), (6, (0.2, -0.1), 1.7)]
    lines = [(8, (0.6, 0.8), 0.0)]
    e0, eL = np.array([0.0, -1.0]), np.array([0.6, -0.8])
    closure = (e0, np.zeros(2), eL, np.array([1.0, 0.0]))
    lam = rng.normal(size=4)
    out = reduced_hessian(th, r0, h, 0.3, loads, couples, circles, lines, closure, multipliers=lam)
    q = ca.SX.sym("q", N + 2)
    r = [q[0:2]]
    for j in range(N):
        r.append(r[-1] + h[j] * ca.vertcat(ca.cos(q[2 + j]), ca.sin(q[2 + j])))
    V = sum(0.3 * (q[2 + j] - q[1 + j]) ** 2 / (0.5 * (h[j] + h[j - 1])) / 2 for j in range(1, N))
    V -= sum(ca.dot(ca.DM(loads[k]), r[k]) for k in range(N + 1)) + ca.dot(ca.DM(couples), q[2:])
    g = [(ca.sumsqr(r[k] - ca.DM(c)) - R * R) / (2 * R) for k, c, R in circles]
    g += [ca.dot(ca.DM(n), r[k]) for k, n, _a in lines]
    g += [ca.dot(ca.DM(e0), r[0]) - ca.dot(ca.DM(eL), r[N] - ca.DM(closure[3]))]
    Lag = V - ca.dot(ca.DM(lam), ca.vertcat(*g))
    x0 = np.concatenate([r0, th])
    grad = np.array(ca.Function("g", [q], [ca.gradient(V, q)])(x0)).ravel()
    hess = np.array(ca.Function("H", [q], [ca.hessian(Lag, q)[0]])(x0))
    assert np.allclose(out["gradient"], grad, rtol=1e-12, atol=1e-12)
    assert np.allclose(out["H"], hess, rtol=1e-11, atol=1e-11)


# ---------------------------------------------------------------------------------------------
# The model's scenes


def test_frictionless_rod_on_the_cylinder_is_stable_and_converges():
    """phi = pi, mu = 0 (the static arc, half a rod mirrored to the whole): positive definite, the
    lowest eigenvalue settling as the grid doubles (docs/stability.md gives the numbers)."""
    sol = co.solve(0.02, 5.0, 0.0)
    assert sol.stable is True and sol.stability.criterion == "potential energy"
    e = [stability_of(sol, n).eigenvalue for n in (200, 400, 800)]
    assert min(e) > 0.01 * sol.f0
    assert abs(e[2] - e[1]) < 0.01 * e[2] and abs(e[1] - e[0]) < 0.01 * e[2]
    assert sol.stability.segments == SEGMENTS


def test_paper_scene_is_stable_with_friction_as_dead_loads():
    sol = co.solve(0.02, 5.0, 0.35)
    rep = sol.stability
    assert rep.stable is True and rep.criterion == "friction as dead loads"
    assert rep.eigenvalue > 0.1 * sol.f0 and rep.multiplier_min > 0 and rep.residual < 0.05
    assert compression_of(sol) is None


def test_route_and_cylinder_agree():
    """The one-pulley route's solution and the cylinder's: the same equilibrium, the same verdict."""
    cyl = co.solve(0.02, 5.0, 0.35)
    route = co.solve_route(0.02, co.Route.single(5.0, 0.35), ell=40.0)
    assert route.stable is True
    assert abs(route.stability.eigenvalue / cyl.stability.eigenvalue - 1) < 1e-2


def test_segments_are_checked():
    sol = co.solve(0.02, 5.0, 0.0)
    for bad in (4, 10.5, True):
        with pytest.raises(ValueError, match="^segments must"):
            stability_of(sol, bad)


def test_straight_compressed_lever_at_359_degrees_is_refused():
    """The issue's case: at 359 degrees the rod lies straight over the cylinder in compression
    (n1 = -f0, about 40 times pi^2 xi / ell^2). It turns about the contact (the model's column):
    unstable, and with no stable alternative solve refuses the load."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.MultipleEquilibriaWarning)
        with pytest.raises(co.UnstableEquilibriumError, match="is unstable") as info:
            co.solve(0.02, 5.0, 0.35, phi=math.radians(359))
    found = (info.value.solution, *info.value.solution.alternatives)
    assert all(s.stable is False for s in found)
    # The straight rod is the one touching in the middle (each arm ell/2); the selection may meet it
    # first or as an alternative (a lever next to the loaded end, also unstable, is the other).
    straight = [s for s in found if abs(s.s_a - 20.0) < 0.5]
    assert len(straight) == 1
    bad = straight[0]
    assert bad.stability.eigenvalue < -0.5 * bad.f0
    comp = compression_of(bad)
    assert comp["n1"] < -0.99 * bad.f0 and -comp["n1"] / (math.pi ** 2 * XI / 40.0 ** 2) > 38
    assert abs(comp["length"] - 20.0) < 0.1  # each arm from the contact in the middle
    assert isinstance(info.value, co.NoEquilibriumError)


@pytest.mark.parametrize("phi, mu, f0", [(200, 0.1, 0.15), (250, 0.02, 0.04)])
def test_an_unstable_refusal_names_the_arms_that_cross_too(phi, mu, f0):
    """Past half a turn at d = 5, the load refused because the only admissible equilibrium found
    (a lever: the point contact next to the loaded end) is unstable, while the arc contact that the
    string route's starts and the transition branch reach has arms that cross below the cylinder:
    the one line names both reasons. The arc's margin is checked by the arc forced on the
    one-pulley route at the load (a solve of its own: no search), the lever's verdict by
    stability_of."""
    scene = dict(phi=math.radians(phi))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(co.UnstableEquilibriumError) as info:
            co.solve(f0, 5.0, mu, **scene)
        with pytest.raises(co.NoEquilibriumError) as arc:
            co.solve_route(f0, co.Route.single(5.0, mu, **scene), ell=40.0, contact="arc")
    lever = info.value.solution
    assert lever.regime == "point" and lever.admissible and stability_of(lever).stable is False
    crossed = arc.value.refused.margins["self_contact"]
    assert arc.value.refused.failing == ["self_contact"] and crossed < 0
    text = str(info.value)
    assert "\n" not in text and "is unstable" in text and f"{lever.stability.eigenvalue:.3g} EA" in text
    assert (f"a solution with an arc contact found there has a part that touches or crosses another "
            f"(self_contact = {crossed:.3g})") in text


def test_docstring_examples():
    import doctest

    import capstan_ocp.stability

    result = doctest.testmod(capstan_ocp.stability, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 2 and result.failed == 0


def test_an_unstable_answer_gives_way_to_a_stable_alternative():
    """phi = 200 degrees, f0 = 5e-4: the string route's start reaches a lever (fl/f0 = 0.004, the
    contact near the loaded end), unstable; the other admissible equilibrium (fl/f0 = 1.97) is
    stable. solve_route returns it, the lever first among its alternatives, with a
    StabilityWarning (and no MultipleEquilibriaWarning, whose wording names the selection's
    answer). Untested (stability=False), the lever is the answer."""
    route = co.Route.single(5.0, 0.35, math.radians(200))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sol = co.solve_route(5e-4, route, ell=40.0, error=False)
    kinds = [type(w.message) for w in caught]
    assert kinds == [co.StabilityWarning]
    assert sol.stable is True and sol.ratio > 1
    assert sol.alternatives[0].stable is False and sol.alternatives[0].ratio < 0.01
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", co.MultipleEquilibriaWarning)
        raw = co.solve_route(5e-4, route, ell=40.0, error=False, stability=False)
    assert raw.ratio < 0.01 and raw.stable is False


def test_a_stable_answer_with_a_compressed_span_is_reported():
    """phi = 200 degrees, mu = 1, f0 = f0*/2: the driving arm turns back toward the cylinder and a
    stretch of 5 thicknesses carries n1 = -1.1e-3 (0.033 of its pinned Euler load); the answer is
    stable and returned with a CompressionWarning. The short outward turn next to a lift-off at
    phi = pi is compressed far below its Euler load and reported by no one."""
    with pytest.warns(co.CompressionWarning, match="free span is in compression"):
        sol = co.solve(1.2387e-3, 5.0, 1.0, phi=math.radians(200), error=False)
    assert sol.stable is True
    comp = compression_of(sol)
    assert -comp["n1"] * comp["length"] ** 2 / XI > 0.25 and -comp["n1"] < comp["euler"]
    assert compression_of(co.solve(0.02, 5.0, 0.35)) is None


def test_extensible_rod_is_tested_on_its_deformed_length():
    """An extensible solution is the inextensible one of a longer rod in deformed arclength: its
    verdict and lowest eigenvalue are the inextensible scene's to about the strain (2% here)."""
    ext = co.solve(0.02, 5.0, 0.35, extensible=True, error=False)
    rep = ext.stability
    assert rep.stable is True and "deformed length" in rep.reason
    assert abs(rep.eigenvalue / co.solve(0.02, 5.0, 0.35).stability.eigenvalue - 1) < 0.05


def test_the_summary_says_why_a_swapped_answer_is_the_answer():
    """After the rule replaces an unstable answer, the summary does not call the new one the
    loading path's (phi = 300 degrees, f0 = 5.62e-4: tests/test_wrap_angle.py)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", (co.StabilityWarning, co.CompressionWarning))
        sol = co.solve(5.62e-4, 5.0, 0.35, phi=math.radians(300), error=False)
    text = sol.summary()
    assert "(the answer above is the one the stability rule returns)" in text and "stable   None" in text
    # the alternative, the unstable one the rule replaced, is shown with its tested verdict
    assert ", stable False (the answer above" in text
    assert "loading path" not in text


def test_the_dense_algebra_runs_on_one_blas_thread_and_restores_the_count():
    """second_variation.one_blas_thread limits numpy's BLAS to one thread inside its scope only."""
    from threadpoolctl import threadpool_info

    from capstan_ocp.second_variation import one_blas_thread

    def counts():
        return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]

    before = counts()
    assert before, "numpy's BLAS is not seen by threadpoolctl"
    with one_blas_thread():
        inside = counts()
    assert inside == [1] * len(before)
    assert counts() == before
