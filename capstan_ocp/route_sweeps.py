"""Sweeps of a route by continuation: along the load, the rod, or any field of a pulley.

A route sweep solves a line of routes that differ in one parameter, in the order given, with the
one stepper of every sweep (:func:`follow_route`; :func:`capstan_ocp.sweep` steps a cylinder's line
as its one-pulley route's with it). The first point is solved cold (:func:`capstan_ocp.solve_route`);
each next one is warm-started from the last solution
(:func:`capstan_ocp.route_continuation.continuation_step`: Newton's method, the contacts changed as
their sign conditions ask, a step that fails taken in halves, on a mesh graded for the scene:
:func:`capstan_ocp.route_regime_solve.relaid` along f0, :func:`~capstan_ocp.route_regime_solve.regraded`
along another parameter), on a route with a half rod (one frictionless pulley) by the route
driver's half rod, warm from the last solution. Along f0, where a
pulley's contact changes between a point and an arc from one point to the next, its transition
load is located directly (:func:`capstan_ocp.route_transition`). A point the continuation cannot
reach is solved cold; if that fails too, its refusal is recorded and the sweep goes on from the
last solution.

The answer is the cylinder's :class:`~capstan_ocp.sweep_results.SweepResult`, its table
:func:`~capstan_ocp.sweep_results.route_columns`.
"""
from __future__ import annotations

import re
import time
import warnings

import numpy as np

from .assembler import Mesh
from .mesh import check_mesh
from .display import progress_bar
from .errors import CapstanError, StrainWarning, UnstableEquilibriumError, detail_of
from .half_rod import HalfRodSolution, half_frame
from .solution import Solution
from .route_continuation import PREDICTOR_POINTS, in_logs, jump, predicted
from .route_regime_solve import regraded, relaid, solved_relaid
from .route_solver import (DEFAULT_MESH, check_load, check_route, chosen_solvers, continuation_step, error_estimate,
                           route_method, route_strain_warning, route_transition, solve_route)
from .routes import Pulley, Route, RouteScene
from .scene import check_finite
from .stability_rule import untested_warning
from .sweep_results import LoadedRoute, SweepResult, route_columns

__all__ = ["sweep_route", "follow_route", "route_transitions", "varied", "VARY", "PULLEY_FIELDS"]

#: What a route sweep can vary: the load, the rod, or a field of pulley i, named with its index
#: (``d1``: pulley 1's diameter; ``mu0``, ``cx2``, ``cy2``: a friction, a centre's coordinates).
VARY = ("f0", "xi", "ell")
PULLEY_FIELDS = ("d", "mu", "cx", "cy")


def varied(route: Route, f0: float, xi: float, ell: float, vary: str, value: float) -> tuple:
    """The scene ``(route, f0, xi, ell)`` with the parameter ``vary`` set to ``value``.

    Raises
    ------
    ValueError
        If ``vary`` is none of :data:`VARY` nor a pulley field ``<d|mu|cx|cy><index>`` of the route.
    """
    if vary in VARY:
        scene = dict(f0=f0, xi=xi, ell=ell)
        scene[vary] = value
        return route, scene["f0"], scene["xi"], scene["ell"]
    m = re.fullmatch(r"(d|mu|cx|cy)(\d+)", str(vary))
    if m is None or int(m.group(2)) >= len(route.pulleys):
        raise ValueError(f"vary must be one of {', '.join(VARY)} or a pulley's field d<i>, mu<i>, cx<i>, cy<i> "
                         f"with i in 0..{len(route.pulleys) - 1}, got {vary!r}")
    field, i = m.group(1), int(m.group(2))
    q = route.pulleys[i]
    center = (value, q.center[1]) if field == "cx" else (q.center[0], value) if field == "cy" else q.center
    new = Pulley(center, value if field == "d" else q.d, value if field == "mu" else q.mu, q.side)
    pulleys = route.pulleys[:i] + (new,) + route.pulleys[i + 1:]
    return Route(pulleys, route.pull0, route.pullL, route.phi), f0, xi, ell  # (the load lines unchanged)


def sweep_route(values, route: Route | RouteScene, xi: float | None = None, ell: float | None = None, *,
                vary: str = "f0", f0: float | None = None, extensible: bool | None = None, mesh: Mesh = DEFAULT_MESH,
                error: bool = True, transitions: bool = True, progress: bool | None = None,
                method: str = "auto") -> SweepResult:
    """Solve a route along a list of values of one parameter by continuation, each step warm-started from the last.

    Every scene of the sweep is checked (:func:`capstan_ocp.route_solver.check_route`) before the
    first solve. The first point is solved as :func:`capstan_ocp.solve_route` solves it (without
    the search for other equilibria, unless its answer is unstable: then with it, so that a
    stable alternative takes its place as in :func:`capstan_ocp.solve_route`); each next point from the last solution, by Newton's method
    on the regime's square system, its contacts changed on the way where their sign conditions
    fail (the active set of :mod:`capstan_ocp.route_solver`), a step that fails taken in halves.
    A point that this continuation does not reach is solved cold; if that is refused too, the
    point fails with the refusal's one-line reason (``res.reasons[i]``, ``res.ok[i]`` False) and
    the sweep goes on from the last solution.

    Parameters
    ----------
    values : sequence of float
        The values of the swept parameter, in the order to follow (monotone is best): the loads
        f0 by default.
    route, xi, ell, extensible, mesh, method : as in :func:`capstan_ocp.solve_route`
        A :class:`~capstan_ocp.routes.RouteScene` brings its rod; ``ell`` is by default the length
        rule :func:`capstan_ocp.routes.default_length` of ``route``, once for the whole sweep.
    vary : str, optional
        The swept parameter: ``"f0"``, ``"xi"``, ``"ell"``, or a field of pulley i: ``"d<i>"``,
        ``"mu<i>"``, ``"cx<i>"``, ``"cy<i>"`` (:func:`varied`).
    f0 : float, optional
        The load when another parameter is swept (required then).
    error : bool, optional
        Estimate each point's discretisation error (default, as :func:`capstan_ocp.sweep`;
        :func:`capstan_ocp.route_solver.error_estimate`, ``res[i].error`` and the column
        ``error_ratio``); ``False`` skips the second solve per point.
    transitions : bool, optional
        Along f0: when pulley i's contact changes between a point and an arc from one point to
        the next, locate the load f0*_i where it does (:func:`capstan_ocp.route_transition`):
        the column ``f0_star<i>`` of the later point (and its ``stats["transitions"]``);
        ``res.transitions`` gathers them. NaN where a transition could not be located.
    progress : bool, optional
        A progress bar (tqdm); by default on sweeps of 20 points or more, on a terminal or in a
        notebook, as :func:`capstan_ocp.sweep`.

    Warns
    -----
    StrainWarning
        Once for the sweep, at its largest tension past the strain limit (inextensible rod).

    Returns
    -------
    SweepResult
        ``res[i]`` is point i's Solution (None where it failed). One table row per point
        (:func:`capstan_ocp.sweep_results.route_columns`): the scene (``f0, xi, ell``, the pull
        directions, each pulley's ``d<i>, mu<i>, cx<i>, cy<i>, side<i>``), ``status``,
        ``regime`` (the kinds joined by ``+``, ``Solution.regime``), ``fl``, ``ratio``, ``classic``, each pulley's
        ``kind<i>``, ``s_a<i>``, ``s_b<i>``, ``s_c<i>``, ``wrap<i>``, ``tension_in<i>``,
        ``tension_out<i>``, ``ratio<i>``, ``lambda_a<i>``, ``lambda_b<i>``, ``lambda_c<i>``,
        ``f0_star<i>``, then ``error_ratio``, ``stable`` (yes, no or undecided where the point was
        tested, else untested: :func:`capstan_ocp.stability_rule.stable_word`) and ``reason``: ``res.column(name)``,
        ``to_csv``/``from_csv``, ``to_npz``/``from_npz`` (the table), ``to_pandas``, ``plot``.

    Raises
    ------
    ValueError
        Before any solve: a ``vary`` that is no parameter of the route, ``f0`` missing (or given
        when f0 is swept), a value out of range, or a scene of the line that
        :func:`~capstan_ocp.route_solver.check_route` refuses.

    Examples
    --------
    >>> import numpy as np, capstan_ocp as co
    >>> route = co.Route.single(5.0, 0.35)
    >>> res = co.sweep_route(np.linspace(0.2, 0.5, 4), route, ell=40.0, vary="mu0", f0=0.02)
    >>> [round(s.ratio, 4) for s in res]
    [1.5656, 1.9642, 2.4586, 3.0627]
    >>> list(res.column("regime")), len(repr(res).splitlines()) <= 15
    (['arc', 'arc', 'arc', 'arc'], True)
    """
    method = route_method(method)
    # The rod is resolved once, from the route given (the length rule of
    # capstan_ocp.routes.default_length): a sweep along a pulley's place keeps one rod.
    route, xi, ell, extensible = RouteScene.of(route, xi, ell, extensible)
    values = [check_finite(vary, v) for v in np.atleast_1d(np.asarray(values, dtype=float))]
    if not values:
        raise ValueError(f"the values of {vary} must be a non-empty 1-d sequence")  # (as sweep's)
    if vary == "f0":
        if f0 is not None:
            raise ValueError("f0 is the swept parameter here: give its values, not f0=")
        f0 = values[0] if values else 1.0
    elif f0 is None:
        raise ValueError(f"f0 must be given when {vary!r} is swept (the load of every point)")
    check_mesh(mesh)
    scenes = [varied(route, check_load(f0), xi, ell, vary, v) for v in values]
    for r, f, x, e in scenes:
        check_load(f)
        check_route(r, x, e)
    t0 = time.perf_counter()
    bar = progress_bar(len(scenes), progress, f"route sweep {vary} ({len(route.pulleys)} pulleys)")
    try:
        with chosen_solvers(method), warnings.catch_warnings():
            warnings.simplefilter("ignore", StrainWarning)  # (said once for the sweep, below)
            sols, reasons, details = follow_route(scenes, vary=vary, extensible=extensible, mesh=mesh, error=error,
                                                  values=[float(v) for v in values],
                                                  transitions=transitions, bar=bar)
    finally:
        if bar is not None:
            bar.close()
    strained = route_strain_warning([s for s in sols if s is not None])
    if strained is not None:
        warnings.warn(strained, stacklevel=2)
    untested = untested_warning([s for s in sols if s is not None and s.stats.get("stepped")])
    if untested is not None:
        warnings.warn(untested, stacklevel=2)
    counts: dict = {}
    for s in sols:
        if s is not None:
            counts[s.stats.get("method")] = counts.get(s.stats.get("method"), 0) + 1
    return SweepResult(vary, np.array(values, dtype=float), [LoadedRoute(*sc, extensible) for sc in scenes], sols,
                       reasons, np.full(len(values), np.nan), details=details,
                       stats={"wall_time": time.perf_counter() - t0, "methods": counts},
                       columns=route_columns(len(route.pulleys)))


#: A sweep step keeps the last point's mesh while the widths graded afresh are all within this
#: relative difference of its own (0: regraded at every step): along f0 those graded for the last
#: point's geometry (no resampling), along another parameter with ``values`` those graded for the
#: step's answer (no second solve). 5% changes fl/f0 by 1.2e-13 at most along the 100 loads of the
#: d = 5, mu = 0.35 line of Fig. 15 (1.3e-12 at 20%).
GRADING_KEPT = 0.05


def follow_route(scenes: list, *, vary: str, extensible: bool, mesh: Mesh, error: bool, transitions: bool = True,
                 bar=None, missed=None, stability: bool = True, values=None) -> tuple[list, list, list]:
    """The one continuation stepper of the sweeps: each scene from the last solution, in the order given.

    A step is :func:`capstan_ocp.route_continuation.continuation_step` from the last solution
    (Newton's method, the contacts changed as their sign conditions ask, a step that fails taken
    in halves), on a mesh graded for the scene (a warm step keeps its start's widths, graded for
    another load or rod): along f0 the last solution is first resampled onto the mesh graded for
    its own geometry (:func:`capstan_ocp.route_regime_solve.relaid`, one Newton solve per point, as
    the cylinder's stepper graded from its guess); along another parameter the step's answer is
    solved again on the mesh graded for its own geometry, as a cold solve grades its fine rung
    (:func:`capstan_ocp.route_regime_solve.regraded`: the last point's rod is not this one's). Where
    those widths are all within :data:`GRADING_KEPT` of the mesh's own, the mesh is kept: no
    resampling along f0, no second solve along another parameter with ``values``. A step along f0
    that jumps, more than :data:`~capstan_ocp.route_continuation.STEP_GROWTH` times the last in ln
    f0 (:func:`~capstan_ocp.route_continuation.jump`; the second point of a sweep too), is solved
    again on the mesh graded for its own geometry, as along another parameter; on a
    route that has a half rod (one frictionless pulley,
    :func:`capstan_ocp.half_rod.half_frame`) it is the route driver's solve there, warm from the
    last solution (:func:`capstan_ocp.solve_route` with ``guess``: the half rod's Newton step,
    its active set and its error estimate). Each step's Newton solve starts from the polynomial
    through the last :data:`~capstan_ocp.route_continuation.PREDICTOR_POINTS` points reached by
    steps, at the next value, in ln v for a positive parameter
    (:func:`capstan_ocp.route_continuation.predicted`): along f0 always, along another parameter
    when its ``values`` are given; the earlier points are carried onto each new mesh with the last
    one, read as their collocation polynomials. The first point is solved cold
    (:func:`capstan_ocp.solve_route`, without the search for other equilibria; where its answer is
    unstable, :class:`~capstan_ocp.errors.UnstableEquilibriumError`, again with the search, whose
    stable alternative takes its place: solve_route's answer at the load), and so is a point
    that the step does not reach, or by ``missed`` if given (the first point by ``missed`` too, if
    its cold solve fails); if that fails too, the refusal's reason and detail are recorded and
    the next point steps from the last solution.

    Parameters
    ----------
    scenes : list of (Route, f0, xi, ell)
        The line, each scene checked (:func:`check_route`).
    vary : str
        The swept parameter (transition loads located along ``"f0"``; other crossings: :func:`capstan_ocp.sweep`).
    extensible : bool
    mesh : Mesh
    error : bool
        Estimate each point's error (:func:`capstan_ocp.route_regime_solve.error_estimate`; a half
        rod's by the driver's half-rod estimate).
    transitions : bool, optional
        Along f0, locate each pulley's transition load between two points whose contact kind
        changed between a point and an arc (:func:`capstan_ocp.route_transition`): the solution's
        ``stats["transitions"]``.
    bar : progress bar, optional
        Updated once per point.
    missed : callable, optional
        ``missed(i) -> (Solution or None, reason, detail)``: point i where the step failed,
        solved in place of the cold solve (:func:`capstan_ocp.sweep`'s single solve).
    stability : bool, optional
        The cold solves' (and the half rod's) ``stability`` (:func:`capstan_ocp.solve_route`): an
        unstable answer replaced by a stable alternative or refused (the route sweep's default);
        False follows the path the cold start reaches, untested (:func:`capstan_ocp.sweep`, whose
        points are a path's, as its stepper's always were; its single solves test).
    values : sequence of float, optional
        The swept parameter's value at each scene, for the predictor along a parameter other than
        f0 (along f0 the scenes' loads are its values).

    Returns
    -------
    (solutions, reasons, details) : three lists, one entry per scene
        None, and the reason and detail of the refusal, where a point fails; "" where it was solved.
        Each solution's ``stats["wall_time"]`` is its point's solve (the step, or the cold solve
        after it), without the error estimate.
    """
    sols, reasons, details = [], [], []
    # path: (f0, w) of the last points reached by steps along f0, every w on last's nodes (the predictor's)
    last, path = None, []
    before = None  # (the load of the point before last, for a jump along f0)
    for i, (r, f, x, e) in enumerate(scenes):
        sol, why, detail, on_path = None, "", "", False
        t0 = time.perf_counter()
        half = half_frame(r) is not None
        if last is not None:
            try:
                if half:  # the driver's half rod, warm from the last solution
                    sol = solve_route(f, r, x, e, extensible=extensible, mesh=mesh, error=error, alternatives=False,
                                      guess=last, stability=stability)
                else:
                    if vary == "f0":
                        # One Newton solve, on the mesh graded for the last point's geometry, from the
                        # polynomial through the last points in ln f0 (route_continuation.predicted),
                        # the earlier points carried with the last one, each read as its collocation
                        # polynomial where the mesh moved (piecewise-linear, the carry's own error,
                        # 3e-3 against 1.3e-7, would cost a factorisation a point there).
                        if path:
                            onto, carried = relaid(last, [w for _, w in path[:-1]], kept=GRADING_KEPT)
                            points = [(v, w) for (v, _), w in zip(path[:-1], carried)] + [(path[-1][0], onto.w)]
                        else:
                            onto, points = relaid(last, kept=GRADING_KEPT), []
                        sol = continuation_step(r, onto, f, x, e, mesh, extensible, "newton",
                                                start=predicted(points, f, onto, logs=True))
                        if jump(before, last.f0, f, logs=True):
                            # (a jump in f0: the mesh was graded for a point far from this one, so the
                            # point is solved again on its own graded mesh, as along another parameter,
                            # unless that grading is within GRADING_KEPT of the mesh)
                            sol = solved_relaid(sol, relaid(sol, kept=GRADING_KEPT))
                            sol = sol if sol.admissible else None  # (solved cold below)
                        if sol is not None and _same_nodes(sol, onto):  # the next step's points, on sol's nodes
                            path = points[max(0, len(points) - PREDICTOR_POINTS + 1):] + [(f, sol.w)]
                            on_path = True
                    elif values is None:  # the rod or a pulley changed: the mesh graded for this scene's, after the step
                        sol = regraded(continuation_step(r, last, f, x, e, mesh, extensible, "newton"))
                        sol = sol if sol.admissible else None  # (solved cold below)
                    else:  # the same, the step from the polynomial through the last points at this value
                        v = float(values[i])
                        step = continuation_step(r, last, f, x, e, mesh, extensible, "newton",
                                                 start=predicted(path, v, last, logs=in_logs(vary)))
                        points = path + [(v, step.w)] if _same_nodes(step, last) else []
                        onto, carried = relaid(step, [w for _, w in points[:-1]], kept=GRADING_KEPT)
                        sol = solved_relaid(step, onto)  # (step itself where its mesh is kept: no second solve)
                        sol = sol if sol.admissible else None  # (solved cold below)
                        if sol is not None and points and _same_nodes(sol, onto):
                            points = [(u, w) for (u, _), w in zip(points[:-1], carried)] + [(v, sol.w)]
                            path, on_path = points[max(0, len(points) - PREDICTOR_POINTS):], True
                if sol is not None and not half:
                    sol.stats["stepped"] = True  # (reached by a step: not tested for stability)
            except CapstanError:
                sol = None  # solved cold below
        if sol is None and (missed is None or last is None):
            # (a sweep is a path of its own: no search for other equilibria at its start, unless its
            # answer is unstable: then solve_route's, whose stable alternative takes its place)
            try:
                try:
                    sol = solve_route(f, r, x, e, extensible=extensible, mesh=mesh, error=error and half,
                                      alternatives=False, stability=stability)
                except UnstableEquilibriumError:
                    sol = solve_route(f, r, x, e, extensible=extensible, mesh=mesh, error=error and half,
                                      stability=stability)
            except CapstanError as exc:
                why, detail = str(exc), detail_of(exc)
        if sol is None and missed is not None:
            sol, why, detail = missed(i)
        if sol is not None:
            sol.stats["wall_time"] = time.perf_counter() - t0  # the point's solve, without its error estimate
            if transitions and vary == "f0" and last is not None:
                found = _transitions_between(r, last, sol)
                if found:
                    sol.stats["transitions"] = found
            if not isinstance(sol, HalfRodSolution):  # (a half rod's estimate is the driver's, above)
                sol.error = error_estimate(sol) if error else None
            if not on_path:  # (the path starts afresh: the points before may be another branch's, or NLP's)
                v = f if values is None or vary == "f0" else float(values[i])
                path = [(v, sol.w)] if sol.w is not None else []
            before = None if last is None else last.f0
            last = sol
        sols.append(sol)
        reasons.append(why)
        details.append(detail)
        if bar is not None:
            bar.update()
    return sols, reasons, details


def _same_nodes(sol: Solution, onto: Solution) -> bool:
    """Whether sol is a solution of onto's NLP on onto's nodes (the predictor's points must be)."""
    return (sol.w is not None and sol.nlp_regime == onto.nlp_regime and sol.mesh == onto.mesh and sol.cut == onto.cut
            and sol.extensible == onto.extensible
            and (sol.sigma is onto.sigma or all(np.array_equal(a, b) for a, b in zip(sol.sigma, onto.sigma))))


def _transitions_between(route: Route, a: Solution, b: Solution) -> dict:
    """The loads where pulleys went from a point to an arc (or back) between two solutions
    (NaN where the transition problem refuses: the columns ``f0_star<i>``)."""
    found = {}
    for i, (ka, kb) in enumerate(zip(a.kinds, b.kinds)):
        if {ka, kb} == {"point", "arc"}:
            point = a if ka == "point" else b
            try:
                found[i] = route_transition(point, i).f0
            except CapstanError as exc:
                warnings.warn(f"route sweep: pulley {i}'s transition between f0 = {a.f0:.6g} and {b.f0:.6g} "
                              f"was not located ({exc})", RuntimeWarning, stacklevel=4)
                found[i] = float("nan")
    return found


def route_transitions(route: Route | RouteScene, xi: float | None = None, ell: float | None = None, *,
                      f0_range=(1e-5, 1.0), points: int = 25, extensible: bool | None = None,
                      mesh: Mesh = DEFAULT_MESH, method: str = "auto") -> dict:
    """Every pulley's transition load in a range: where its contact changes between a point and an arc.

    Follows the route down from ``f0_range[1]`` to ``f0_range[0]`` in ``points`` geometric steps
    (:func:`sweep_route`) and locates each change of a pulley's contact directly
    (:func:`capstan_ocp.route_transition`).

    Parameters
    ----------
    route, xi, ell, extensible, mesh, method
        As in :func:`capstan_ocp.solve_route` (a :class:`RouteScene` brings its rod; ``ell`` by
        default the length rule :func:`capstan_ocp.routes.default_length`).
    f0_range : (float, float), optional
        The loads between which to look, > 0.
    points : int, optional
        The geometric steps of the sweep down.

    Returns
    -------
    dict
        pulley index -> transition load f0* (``SweepResult.transitions`` of that sweep).
    """
    lo, hi = (check_load(f) for f in f0_range)
    if not lo < hi:
        raise ValueError(f"f0_range must be (low, high) with 0 < low < high, got {tuple(f0_range)}")
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
        raise ValueError(f"points must be an integer >= 2, got {points!r}")
    method = route_method(method)
    scene = RouteScene.of(route, xi, ell, extensible)
    return sweep_route(np.geomspace(hi, lo, points), scene.route, scene.xi, scene.ell, extensible=scene.extensible,
                       mesh=mesh, method=method, error=False).transitions
