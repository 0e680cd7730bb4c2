"""Solving one regime of a route: the two rungs of a cold solve, the solvers chosen, the error estimate.

:func:`solve_route_regime` solves one regime (a contact kind on each pulley) at one scene, warm
from a solution of the same regime or from a path (:mod:`capstan_ocp.route_paths`): the
coarsened mesh (Newton's method from the path's guess, IPOPT where it fails), then Newton's method
on the mesh asked for. The result may be inadmissible and
is judged by its margins (the active set, :mod:`capstan_ocp.route_select`). :func:`error_estimate`
solves the same regime again on a nested mesh; :func:`route_transition` solves the transition
problem (f0 unknown, one point contact's curvature bound active). :func:`chosen_solvers` makes
every NLP of an entry point's solve IPOPT alone under ``method="ipopt"``.
"""
from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import math
import time

import numpy as np

from .assembler import Mesh, Problem, route_problem
from .collocation import nodes
from .errors import ConvergenceError, NoEquilibriumError, plain_margins
from .margins import ADMISSIBILITY_TOL
from .regimes import route_regime
from .route_paths import Path, cut_of, layout, layout_widths, path_of, route_params, values_from_path
from .solution import Solution, error_between, route_solution
from .routes import Route
from .tails import straight_parts


#: Largest residual of a failed IPOPT iterate that Newton's method is tried from.
POLISH_FROM = 1e-5


#: True for the duration of a ``solve_route(..., method="ipopt")``: every NLP of that solve,
#: cold rungs, continuation steps, error estimate and ladder, is solved by IPOPT alone
#: (:func:`_solved`, :func:`newton_then_ipopt`), the independent check of the default path.
_IPOPT_ONLY = contextvars.ContextVar("capstan_ocp_route_ipopt_only", default=False)

#: True for the duration of a ``solve_route(..., sign_conditions="nlp")``: every NLP of a given
#: load (not a transition problem's) is solved by IPOPT with its sign conditions as inequality
#: constraints (:func:`_with_sign_constraints`); set with :data:`_IPOPT_ONLY`.
_NLP_FORM = contextvars.ContextVar("capstan_ocp_route_nlp_form", default=False)

#: True while a start that has a fallback is tried (:func:`coarse_rung_only`): a coarse rung that
#: fails, or a fine rung whose Newton's method fails, is not tried again by IPOPT on the fine mesh.
_NO_FINE_RETRY = contextvars.ContextVar("capstan_ocp_route_no_fine_retry", default=False)


@contextlib.contextmanager
def coarse_rung_only():
    """Inside, a cold solve whose coarse rung fails, or whose fine rung (Newton's method from the
    coarse answer) fails, fails (:func:`_two_rungs`), with no second try by IPOPT on the fine mesh
    from the same path. For the string route's starts past half a turn, where the search (loading
    from small loads, the transition branch) follows when they fail, and for the steps of
    :func:`capstan_ocp.route_continuation.followed`, halved when they fail. (That second try, after
    a coarse rung that converged, failed on the bench's scenes past half a turn after IPOPT's 100
    iterations: 0.2 s at phi = 250 degrees, d = 5, mu = 0.35, f0 = 0.106.)"""
    token = _NO_FINE_RETRY.set(True)
    try:
        yield
    finally:
        _NO_FINE_RETRY.reset(token)


def solve_route_regime(route: Route, kinds: tuple, f0: float, xi: float, ell: float, mesh: Mesh, extensible: bool,
                       path: Path | None = None, warm: "Solution | None" = None, method: str = "ipopt",
                       transition: int | None = None) -> "Solution":
    """Solve one regime of a route from a warm solution of the same regime, or from a path.

    From a path (a cold start, or a regime just changed) the solve takes two rungs, as a cold
    ``co.solve`` does: the coarsened mesh (:func:`_cold_solved`: Newton's method, IPOPT where it
    fails), then Newton's method on ``mesh`` from that answer (IPOPT on ``mesh`` from the path if
    either fails). The two are the pair of the error
    estimate, which then costs no solve of its own (:func:`capstan_ocp.solution.error_between`):
    the coarse mesh has half the intervals, graded from the start's path, the fine one is graded
    from the coarse answer (each mesh graded from the path it starts from, as a cold ``co.solve``
    does), so the two are not nested; the coarse answer's error, of order 2K - 1 lower, bounds
    the fine one's.
    """
    frictions = tuple(q.mu > 0 for q in route.pulleys)
    regime = route_regime(tuple(kinds), frictions, transition)
    free = transition is not None
    path = path_of(warm) if path is None else path
    if warm is not None and warm.w is not None and warm.nlp_regime == regime and warm.mesh == mesh and not free and (
            cut_of(regime, route, path, f0, xi, extensible, warm.cut) == warm.cut):
        prob = route_problem(regime, mesh, False, extensible)
        params = prob.parameters(route_params(route, f0, xi, ell - warm.cut), warm.widths)
        w, stats, values = _solved(prob, params, warm.w, method)  # w: scaled by f0
        return route_solution(route, prob, w, params, warm.sigma, warm.widths, values, stats, xi, ell, extensible,
                              warm.cut)
    sol = _two_rungs(route, regime, f0, xi, ell, mesh, extensible, path, free)
    if sol.cut and cut_of(regime, route, path_of(sol), f0, xi, extensible, sol.cut) != sol.cut:
        # The contact ends moved from where the path put them, into (or far from) the part left
        # out: the thick rod wraps more than the string route (0.4 R more at d = 1, mu = 1).
        sol = _two_rungs(route, regime, f0, xi, ell, mesh, extensible, path_of(sol), free)
    return sol


def _two_rungs(route, regime, f0, xi, ell, mesh, extensible, path, free) -> "Solution":
    """A regime solved from a path: the coarsened mesh (:func:`_cold_solved`), then Newton on ``mesh``.

    Long straight end arms are left out of the NLP (:func:`capstan_ocp.route_paths.cut_of`)
    and prolonged afterwards.
    """
    cut = cut_of(regime, route, path, f0, xi, extensible)
    rod = (route, xi, ell, extensible, cut)
    scalars = route_params(route, f0, xi, ell - cut)
    path = path.trimmed(*straight_parts(cut, f0, path.fl, extensible)) if cut else path
    try:
        coarse = _from_path(rod, regime, mesh.coarsened(), scalars, path, f0, free)
    except ConvergenceError:  # a stiff scene can need the finer mesh from the start
        if _NO_FINE_RETRY.get():
            raise
        return _ipopt_alone(_from_path(rod, regime, mesh, scalars, path, f0, free))
    fine = route_problem(regime, mesh, free, extensible)
    # The fine mesh is graded from the coarse answer's geometry, not from the start's: a start far
    # from the answer (the elastica tails' equal arms) would leave a mesh graded for another rod.
    # (path_of gives the whole rod: the part the NLP leaves out is trimmed again.)
    answer = path_of(coarse)
    answer = answer.trimmed(*straight_parts(cut, f0, coarse.fl, extensible)) if cut else answer
    widths, sigma = layout(regime, mesh, route, answer, xi)
    params = fine.parameters(scalars, widths)
    w0 = fine.unknowns.resample(route_problem(regime, coarse.mesh, free, extensible).unknowns, coarse.w,
                                coarse.sigma, sigma)
    try:
        w, stats, values = _solved(fine, params, w0, "newton")
    except ConvergenceError:
        if _NO_FINE_RETRY.get():
            raise
        return _ipopt_alone(_from_path(rod, regime, mesh, scalars, path, f0, free))
    stats.update(cold_status=coarse.stats["status"], cold_iterations=coarse.stats["iterations"],
                 cold_method=coarse.stats["method"], cold_mesh=coarse.mesh)
    sol = route_solution(route, fine, w, params, sigma, widths, values, stats, xi, ell, extensible, cut)
    sol.error = error_between(sol, coarse)
    sol.coarse = coarse
    return sol


def _ipopt_alone(sol: "Solution") -> "Solution":
    """A cold solve whose one rung was IPOPT on the mesh asked for: its cold-start stats say so."""
    sol.stats.update(cold_status=sol.stats["status"], cold_iterations=sol.stats["iterations"],
                     cold_method=sol.stats["method"], cold_mesh=sol.mesh)
    return sol


#: The stats of a cold solve's IPOPT rung, which a continuation from it carries along.
COLD_STATS = ("cold_status", "cold_iterations", "cold_method", "cold_mesh")


def cold_stats(sol: "Solution") -> dict:
    return {k: sol.stats[k] for k in COLD_STATS if k in sol.stats}


def _from_path(rod: tuple, regime, mesh, scalars, path, f0, free) -> "Solution":
    """IPOPT on one mesh from a path's guess of every unknown (the path of the NLP's rod, cut or not);
    ``rod = (route, xi, ell, extensible, cut)``."""
    route, xi, ell, extensible, cut = rod
    prob = route_problem(regime, mesh, free, extensible)
    widths, sigma = layout(regime, mesh, route, path, xi)
    params = prob.parameters(scalars, widths)
    w0 = prob.unknowns.pack(values_from_path(regime, route, path, sigma, f0), prob.scale_vector(params))
    w, stats, values = _cold_solved(prob, params, w0, newton_first=not free)
    return route_solution(route, prob, w, params, sigma, widths, values, stats, xi, ell, extensible, cut)


def _cold_solved(prob: Problem, params, w0, newton_first: bool = True):
    """The cold rung's solve from a path's guess: Newton's method first, IPOPT if it fails.

    With the sign conditions checked as margins (the default), IPOPT's NLP is the square system
    ``G(w, p) = 0`` with no objective, no bounds on ``w`` and a zero Hessian, so its steps are
    Newton's, taken through a filter line search and a KKT factorisation by MUMPS. Pure Newton from
    the same guess costs a fifth of that (3.5 against 8.2 ms CPU a cold solve at d = 5, mu = 0.35).
    It ends at the same root whenever it converges: on the 48 loads of the four scenes of
    ``bench/bench_against_06.py`` (phi = 90, 180, 200, 250 deg, 12 loads each) every ratio and
    refusal is the same, to 2.3e-15. Where Newton does not converge (its residual above
    ``RESIDUAL_TOL`` after ``max_iter`` steps, or a non-finite iterate: 28 of 150 rungs there, all
    point contacts from far guesses), IPOPT's line search starts from the guess as before. Under
    ``method="ipopt"`` or ``sign_conditions="nlp"`` the rung is IPOPT's alone.

    A transition problem (f0 free, ``newton_first=False``) keeps IPOPT's rung. There, Newton can
    reach a root that IPOPT's line search does not: at d = 5, mu = 1e-4, phi = 250 deg it found a
    point at its curvature bound, f0 = 0.005724, grazing the pulley (clearance 1e-6), where IPOPT's
    rung finds none and the loads on either side are refused (the arms cross). A transition force
    whose two sides have no equilibrium is no answer, so that root is not taken.
    """
    if newton_first and not (_IPOPT_ONLY.get() or _NLP_FORM.get()):
        try:
            return prob.solve(params, w0, "newton")
        except ConvergenceError:
            pass
    return _solved(prob, params, w0, "ipopt")


def _solved(prob: Problem, params, w0, method):
    """``prob.solve``, and Newton's method from IPOPT's last iterate when it stopped a hair from the root.

    Under ``method="ipopt"`` (:data:`_IPOPT_ONLY`) IPOPT alone, with no Newton step at all; under
    ``sign_conditions="nlp"`` (:data:`_NLP_FORM`) IPOPT with the sign conditions as constraints."""
    if _NLP_FORM.get() and not prob.form.free_f0:
        return _with_sign_constraints(prob, params, w0)
    if _IPOPT_ONLY.get():
        return prob.solve(params, w0, "ipopt")
    try:
        return prob.solve(params, w0, method)
    except ConvergenceError as exc:
        # IPOPT can stop a hair from the root of a stiff scene (a tiny elastica length), calling
        # it infeasible at residuals of 1e-9: Newton's method from there, checked as always.
        if exc.last is None or not exc.residual < POLISH_FROM:
            raise
        w, stats, values = prob.solve(params, exc.last, "newton")
        stats["polished"] = True
        return w, stats, values


def _with_sign_constraints(prob: Problem, params, w0) -> tuple:
    """IPOPT on the regime's NLP with its sign conditions as inequality constraints, from ``w0``.

    Mostly when IPOPT fails there, the equations' solution violates a sign condition and IPOPT
    reports the NLP infeasible (or wanders in its restoration phase). The square system alone,
    solved by IPOPT from the same start, then shows which: that inadmissible solution is returned,
    for the active set to change the contact or refuse exactly as with the margins
    (``stats["sign_conditions"]`` keeps IPOPT's word). If it is admissible, the failure was the NLP
    form's own, and is raised as such.

    Raises
    ------
    ConvergenceError
        If the square system fails too, or its solution satisfies every sign condition.
    """
    constrained = route_problem(prob.regime, prob.mesh, False, prob.form.extensible, "nlp")
    try:
        return constrained.solve(params, w0, "ipopt")
    except ConvergenceError as exc:
        w, stats, values = prob.solve(params, w0, "ipopt")
        if all(float(values[f"margin.{k}"][0]) >= -ADMISSIBILITY_TOL for k in prob.sign_names):
            raise ConvergenceError(f"{exc} with the sign conditions in the NLP, although the square system's "
                                   f"solution satisfies them") from None
        stats["sign_conditions"] = f"nlp: {exc}"
        return w, stats, values


def nlp_form() -> bool:
    """Whether every NLP at the load has its sign conditions as constraints here, inside
    ``chosen_solvers(method, "nlp")`` (:func:`chosen_solvers`)."""
    return _NLP_FORM.get()


def solver_state() -> tuple:
    """The solver choices in force here (:func:`chosen_solvers`, :func:`coarse_rung_only`): a key
    under which a solve's result may be kept, since the same NLP from the same start gives the
    same answer under the same choices."""
    return _IPOPT_ONLY.get(), _NLP_FORM.get(), _NO_FINE_RETRY.get()


def ipopt_only() -> bool:
    """Whether every NLP is IPOPT's here, inside ``chosen_solvers("ipopt")`` (:func:`chosen_solvers`)."""
    return _IPOPT_ONLY.get()


@contextlib.contextmanager
def chosen_solvers(method: str, sign_conditions: str = "margins"):
    """Inside, every route NLP is solved by IPOPT alone for ``method="ipopt"``, by the default path for ``"auto"``;
    with ``sign_conditions="nlp"`` by IPOPT with the sign conditions as constraints (:func:`_with_sign_constraints`).

    ``with chosen_solvers(route_method(method)): ...`` is how an entry point (:func:`capstan_ocp.solve_route`,
    :func:`capstan_ocp.route_transitions`, a route sweep) applies its ``method`` to every solve it makes."""
    nlp = sign_conditions == "nlp"
    token = _IPOPT_ONLY.set(method == "ipopt" or nlp)
    form = _NLP_FORM.set(nlp)
    try:
        yield
    finally:
        _NLP_FORM.reset(form)
        _IPOPT_ONLY.reset(token)


def on_nested_mesh(sol: Solution, mesh: Mesh, widths: list) -> tuple:
    """The NLP of sol's regime on a nested mesh, its parameters and node coordinates, and sol resampled there.

    Raises
    ------
    ValueError
        If sol has no NLP of the whole rod (``sol.w is None``: an answer solved on the half rod,
        :class:`capstan_ocp.half_rod.HalfRodSolution`, whose estimate and ladder are the half rod's).
    """
    if sol.w is None:
        raise ValueError("sol was solved on the half rod (sol.half): it has no NLP of the whole rod to put on a "
                         "nested mesh; solve_route(..., half=False) solves the whole rod")
    prob = route_problem(sol.nlp_regime, mesh, False, sol.extensible)
    sigma = [nodes(w, mesh.degree) for w in widths]
    params = prob.parameters(route_params(sol.route, sol.f0, sol.xi, sol.ell - sol.cut), widths)
    source = route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible).unknowns
    return prob, params, sigma, prob.unknowns.resample(source, sol.w, sol.sigma, sigma)


def newton_then_ipopt(prob: Problem, params, w0) -> tuple:
    if _IPOPT_ONLY.get():
        return _solved(prob, params, w0, "ipopt")
    try:
        return prob.solve(params, w0, "newton")
    except ConvergenceError:
        return _solved(prob, params, w0, "ipopt")


def error_estimate(sol: Solution) -> dict:
    """The discretisation error of fl/f0 and of the contact arclengths from a nested pair of meshes.

    :func:`capstan_ocp.solution.error_between` of sol and its regime on the coarsened mesh
    (``error["ratio"] = |(fl/f0) / (fl/f0)_coarse - 1|``, ...): the coarse solution, of order
    2K - 1 lower in accuracy, bounds the fine one's error. Where the coarse mesh cannot carry
    the scene (a stiff one, on long spans), the pair is the mesh and its refinement instead,
    whose difference is the mesh's own error to leading order.

    Parameters
    ----------
    sol : Solution
        A converged solution.

    Returns
    -------
    dict
        The error of each quantity (the keys of :func:`capstan_ocp.solution.error_between`);
        infinite in every one where no second mesh converged, as the cylinder's
        :func:`capstan_ocp.regime_solve.estimate_error` records it (``sol.stats["error_method"]``
        says so), never a solution's failure.
    """
    t0 = time.perf_counter()
    pairs = []
    if all(w.size % 2 == 0 for w in sol.widths):
        pairs.append((sol.mesh.coarsened(), [w.reshape(-1, 2).sum(axis=1) for w in sol.widths]))
    pairs.append((sol.mesh.refined(), [np.repeat(w / 2, 2) for w in sol.widths]))

    def on(widths):
        def solve_on(other):
            prob, params, sigma, w0 = on_nested_mesh(sol, other, widths)
            w, stats, values = newton_then_ipopt(prob, params, w0)
            # (read for its scalars alone: error_between; its self-contact margin is not needed)
            return route_solution(sol.route, prob, w, params, sigma, widths, values, stats, sol.xi, sol.ell,
                                  sol.extensible, sol.cut, self_contact=False)
        return solve_on

    # Last, the refined mesh laid out afresh from the solution's path and solved in two rungs:
    # on the stiffest scenes (spans of 2000 elastica lengths) that converges where Newton and
    # IPOPT from the resampled solution stall (bench/route_stiffness.py, xi = 1e-4).
    def afresh(other):
        return _two_rungs(sol.route, sol.nlp_regime, sol.f0, sol.xi, sol.ell, other, sol.extensible, path_of(sol),
                          False)

    tries = [(other, on(widths), "") for other, widths in pairs] + [(sol.mesh.refined(), afresh, " (laid out afresh)")]
    return nested_error(sol, tries, t0)


def nested_error(sol: "Solution", tries: list, t0: float, where: str = "") -> dict:
    """sol's error against the first of ``tries`` that converges: the estimate's one loop, the whole
    rod's (:func:`error_estimate`) and the half rod's (:func:`capstan_ocp.half_rod_solve.solve_half`).

    Parameters
    ----------
    sol : Solution
        A converged solution.
    tries : list of (Mesh, callable, str)
        ``(mesh, solve_on, label)``: ``solve_on(mesh)`` is sol's regime solved on that nested mesh
        (raising :class:`ConvergenceError` where it fails), ``label`` a note for the record.
    t0 : float
        When the estimate began (``time.perf_counter()``), for ``stats["error_time"]``.
    where : str, optional
        Appended to every record (``" (the half rod)"``).

    Returns
    -------
    dict
        :func:`capstan_ocp.solution.error_between` of sol and that solution, with
        ``stats["error_method"]`` naming its mesh; infinite in every quantity where none converges
        (``stats["error_method"]`` says so): the answer stands, its accuracy unknown.
    """
    for other, solve_on, label in tries:
        try:
            second = solve_on(other)
        except ConvergenceError:
            continue
        sol.stats.update(error_time=time.perf_counter() - t0, error_method=f"compared with {other}{label}{where}")
        return error_between(sol, second)
    sol.stats.update(error_time=time.perf_counter() - t0,
                     error_method=f"no second mesh converged: the error is not known{where}")
    return dict.fromkeys(error_between(sol, sol), math.inf)


def route_transition(point: Solution, pulley: int) -> Solution:
    """The load at which pulley ``pulley``'s point contact opens into an arc, located directly.

    The transition problem has f0 as an unknown and the curvature bound of that point contact
    active, ``R sigma kappa(a-) + 1 = 0``, every other contact as in ``point`` (the
    single-cylinder f0* of :func:`capstan_ocp.transition_force` is its one-pulley case).

    Parameters
    ----------
    point : Solution
        A solution with a point contact on that pulley, near the transition.
    pulley : int

    Returns
    -------
    Solution
        The solution at the transition load (``.f0``).
    """
    if point.kinds[pulley] != "point":
        raise ValueError(f"pulley {pulley} must be in point contact, got {point.kinds[pulley]!r}")
    sol = solve_route_regime(point.route, point.kinds, point.f0, point.xi, point.ell, point.mesh, point.extensible,
                        path=path_of(point), transition=pulley)
    if not sol.f0 > 0:
        raise ConvergenceError(f"transition of pulley {pulley}: the problem converged to f0 = {sol.f0:.3g}, not a load")
    if not sol.admissible:
        raise NoEquilibriumError(f"no admissible equilibrium at pulley {pulley}'s transition load "
                                 f"{sol.f0:.4g}: the rod there has {plain_margins(sol.failing)}.",
                                 detail=f"transition of pulley {pulley}: margins {', '.join(sol.failing)} fail")
    return sol


def regraded(sol: Solution) -> Solution:
    """sol on its mesh graded afresh from its own geometry, as a cold solve grades its fine rung.

    A warm step keeps the widths of the solution it starts from (:func:`solve_route_regime`), graded
    for that scene: along a line they fit less and less, and the answer's error grows (against the
    reference, d = 5, mu = 0.35: 5.5e-9 in fl/f0 at ell = 80, f0 = 0.02, stepped from ell = 40, 1.9e-12
    regraded; 2.5e-9 at most along 100 loads from 1e-4 to 0.1, 7.8e-12 regraded, as release 0.10's
    cylinder stepper, which graded every step afresh). The widths are laid out from sol's path
    (:func:`capstan_ocp.route_paths.layout`, the part left out trimmed as in :func:`_two_rungs`), sol
    resampled onto them, and Newton's method (IPOPT where it fails, IPOPT alone under
    ``method="ipopt"``) solves the same regime there; sol itself where the widths are its own.

    Raises
    ------
    ConvergenceError
        If neither solver converges on the regraded mesh.
    """
    return solved_relaid(sol, relaid(sol))


def solved_relaid(sol: Solution, start: Solution) -> Solution:
    """:func:`regraded`'s solve: sol's regime on ``start``'s widths (``relaid(sol)``, perhaps with
    other points carried), from ``start``'s unknowns; sol itself where ``start`` is sol."""
    if start is sol:
        return sol
    prob = route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible)
    widths, sigma = start.widths, start.sigma
    params = prob.parameters(route_params(sol.route, sol.f0, sol.xi, sol.ell - sol.cut), widths)
    w, stats, values = newton_then_ipopt(prob, params, start.w)
    return route_solution(sol.route, prob, w, params, sigma, widths, values, dict(sol.stats, **stats), sol.xi, sol.ell,
                          sol.extensible, sol.cut)


def relaid(sol: Solution, carry=None, polynomial: bool = True, kept: float = 0.0):
    """sol's unknowns resampled onto its mesh graded afresh from its own geometry, not solved: a warm
    start only (its ``values``, margins and contacts are sol's, on the old widths); sol itself where
    the widths are its own. The start of :func:`regraded`, and of a sweep's next step along f0
    (:func:`capstan_ocp.route_sweeps.follow_route`: one Newton solve per point on a mesh graded for
    the last point's geometry, as the cylinder's stepper graded from its guess).

    With ``carry``, k other unknown vectors of sol's NLP on sol's nodes (the predictor's earlier
    points: a sequence of arrays, or a stack ``(k, size)``), returns ``(relaid, carried)``: them
    carried with sol's own unknowns, in one interpolation per phase (``carry`` itself where the
    mesh is kept; stacked only where it moves). ``polynomial`` reads the nodes as the collocation
    polynomial (:meth:`capstan_ocp.layout.Unknowns.resample`), else piecewise-linear. ``kept > 0``
    keeps sol's mesh (sol itself) while every width graded afresh is within that relative
    difference of sol's: ``max |w_new / w_old - 1| <= kept``."""
    answer = path_of(sol)
    if sol.cut:
        answer = answer.trimmed(*straight_parts(sol.cut, sol.f0, sol.fl, sol.extensible))
    widths = layout_widths(sol.nlp_regime, sol.mesh, sol.route, answer, sol.xi)
    # (with kept > 0 the widths' own test alone: equal widths pass it, widths being positive)
    if (all(a.shape == b.shape and np.abs(a / b - 1.0).max() <= kept for a, b in zip(widths, sol.widths)) if kept > 0
            else all(a.shape == b.shape and (a == b).all() for a, b in zip(widths, sol.widths))):
        return sol if carry is None else (sol, carry)
    sigma = [nodes(w, sol.mesh.degree) for w in widths]
    unknowns = route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible).unknowns
    stack = sol.w if carry is None else np.vstack([sol.w, *carry])
    moved = unknowns.resample(unknowns, stack, sol.sigma, sigma, polynomial=polynomial)
    out = dataclasses.replace(sol, w=moved if carry is None else moved[0], widths=widths, sigma=sigma, coarse=None,
                              alternatives=())
    return out if carry is None else (out, moved[1:])
