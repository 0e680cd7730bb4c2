"""Continuation of a route's solution: one warm step, and paths of steps in f0.

:func:`continuation_step` is the one stepper (the route sweeps', the cold starts'): warm from the
last solution, its contacts changed if its margins ask (:func:`capstan_ocp.route_select.select`),
a step that fails taken in two halves. :func:`carried` and :func:`continued` follow a solution to
a load in geometric steps; :func:`followed` follows one regime with its contacts fixed.
"""
from __future__ import annotations

import copy
import math

import numpy as np

from .errors import ConvergenceError, NoEquilibriumError
from .route_paths import path_of
from .solution import Solution
from .route_select import select
from .route_regime_solve import coarse_rung_only, solve_route_regime
from .routes import Pulley, Route


#: Halvings of a continuation step that fails, before the step is given up.
STEP_HALVINGS = 4

#: How many points of a path the predictor passes through (:func:`predicted`): 6, a quintic. Along
#: four lines of the design map's kind (d = 1, 2, 5, 20, mu = 0.35, 250 loads to 0.3;
#: ``python bench/warm_start.py --predictor``) 920 of the 1012 Newton solves of the 1000 points take
#: one factorisation, against 7 with 0.15's parabola in f0 and its earlier points carried
#: piecewise-linear (1158 factorisations against 2079; 1177 through 5 points, 1327 through 4). Along
#: the 100 loads of Fig. 15's d = 5 line: 156 factorisations through 6, 201 through 5, 226 through 4.
PREDICTOR_POINTS = 6

#: The swept parameters that the predictor follows in ln v rather than v: those a scene requires
#: positive (the load, the diameters, the rod's xi and ell), whose sweeps span decades and are
#: often spaced geometrically. Through 5 points, in ln f0 899 of the Newton solves above take one
#: factorisation, in f0 489 (1177 factorisations against 1592, the same lines, ad hoc); along 100
#: diameters from 1 to 20, 202 factorisations against 258. The friction (>= 0), the angle and a
#: centre's coordinates (any sign) are followed in v.
LOG_VARIABLES = ("f0", "xi", "ell", "d")


def in_logs(vary: str) -> bool:
    """Whether the predictor follows the swept parameter ``vary`` in ln v: one of
    :data:`LOG_VARIABLES`, or a pulley's diameter ``d<i>``."""
    vary = str(vary)
    return vary in LOG_VARIABLES or (vary[:1] == "d" and vary[1:].isdigit())


#: A step more than this many times the path's last, in the predictor's variable, is a jump: no
#: polynomial is extrapolated that far (:func:`predicted`), and along f0 the point is solved again
#: on the mesh graded for its own geometry (:func:`capstan_ocp.route_sweeps.follow_route`).
STEP_GROWTH = 2.0


def _variable(v: float, logs: bool) -> float:
    """The predictor's variable of a value: ``ln v`` with ``logs``, else ``v``."""
    return math.log(v) if logs else v


def jump(before: float | None, last: float, at: float, logs: bool = False) -> bool:
    """Whether the step from ``last`` to ``at`` is more than :data:`STEP_GROWTH` times the step
    from ``before`` to ``last`` (values of the swept parameter; True without ``before``):
    ``|u* - u_k| > STEP_GROWTH |u_k - u_(k-1)|`` in the variable ``u = ln v`` with ``logs``, else
    ``u = v``."""
    if before is None:
        return True
    u0, u1 = _variable(before, logs), _variable(last, logs)
    return abs(_variable(at, logs) - u1) > STEP_GROWTH * abs(u1 - u0)


def predicted(points: list, at: float, onto: Solution, logs: bool = False) -> Solution:
    """The next step's start: the polynomial through the last points of a path, at the next value.

    ``points`` holds ``(v, w)`` pairs: the swept parameter's value and the unknowns of a solution of
    ``onto``'s NLP, all on ``onto``'s nodes (carried there by
    :func:`capstan_ocp.route_regime_solve.relaid`), the last being ``onto``'s own. In the variable
    ``u = ln v`` with ``logs`` (positive values: :func:`in_logs`), else ``u = v``, through them

        w(u*) = sum_i w_i prod_{j != i} (u* - u_j) / (u_i - u_j)

    (Lagrange). Through two points it is the secant, with an error of second order in the step;
    through k points of order k, where the last point alone is off by the first. The step
    predicted is at most twice the last (:func:`jump`, :data:`STEP_GROWTH`), as a continuation's
    step is let grow, where the weights stay small (``sum |l_i|`` = 63 for six evenly spaced points
    one step on, 321 two steps on); a longer step (a sweep's values far apart after close ones)
    starts from ``onto`` alone, the last point. Only the unknowns are predicted:
    the values, path and margins stay ``onto``'s, and the step's Newton solve replaces them all.
    ``onto`` itself too with fewer than two distinct values, or where the prediction is not finite;
    of a value given twice, its last point.
    """
    if onto.w is None:
        return onto
    distinct = {}
    for v, wv in reversed(points):  # (a value given twice: its last point), latest first
        distinct.setdefault(v, wv)
    values = list(distinct)
    if len(values) < 2 or jump(values[1], values[0], at, logs):
        return onto
    u = _variable(at, logs)
    us = [_variable(v, logs) for v in values]
    du = [u - uj for uj in us]
    weights = []
    for i, ui in enumerate(us):  # (the products in math.prod's order, without its generator)
        l = 1.0
        for j, uj in enumerate(us):
            if j != i:
                l *= du[j] / (ui - uj)
        weights.append(l)
    w = np.dot(weights, list(distinct.values()))  # (one product of the stacked points: 23 us a call, 31 term by term)
    if not np.isfinite(w).all():
        return onto
    start = copy.copy(onto)  # (a start only: onto's values and margins, shared; 3 us against replace's 15)
    start.w = w
    return start


def continuation_step(route, prev: Solution, f0, xi, ell, mesh, extensible, method,
                      depth: int = 0, start: Solution | None = None) -> Solution:
    """One continuation step: warm from the last solution, its regime changed if its margins ask;
    a step that fails is taken in two geometric halves (at most :data:`STEP_HALVINGS` times).

    Parameters
    ----------
    route, f0, xi, ell, mesh, extensible
        The scene to step to (any of them may differ from ``prev``'s: :func:`_midway` halves each).
    prev : Solution
        The last solution.
    method : {"newton", "ipopt"}
        The solver of the step (``"newton"`` falls back to IPOPT where Newton's method fails).
    depth : int, optional
        The halvings taken so far.
    start : Solution, optional
        The first try's warm start in prev's place (:func:`predicted`); the halvings start from
        prev.

    Returns
    -------
    Solution
        Admissible.

    Raises
    ------
    ConvergenceError, NoEquilibriumError
        What the step raises after :data:`STEP_HALVINGS` halvings.
    """
    warm = prev if start is None else start
    try:
        try:
            return select(route, prev.kinds, f0, xi, ell, mesh, extensible, path_of(prev), warm, method)
        except ConvergenceError:
            if method != "newton":
                raise
            return select(route, prev.kinds, f0, xi, ell, mesh, extensible, path_of(prev), prev, "ipopt")
    except (ConvergenceError, NoEquilibriumError):
        if depth >= STEP_HALVINGS:
            raise
        mid = _midway(prev, route, f0, xi, ell)
        half = continuation_step(*mid[:1], prev, *mid[1:], mesh, extensible, method, depth + 1)
        return continuation_step(route, half, f0, xi, ell, mesh, extensible, method, depth + 1)


def _midway(prev: Solution, route: Route, f0: float, xi: float, ell: float) -> tuple:
    """The scene halfway from a solution's to another: geometric in f0 and xi, arithmetic in the
    rod's length and every pulley's centre, diameter and mu (the pull directions' bisectors)."""
    def between(a, b):
        return 0.5 * (np.asarray(a, dtype=float) + np.asarray(b, dtype=float))

    if prev.route != route:
        pulleys = tuple(Pulley(tuple(between(p.center, q.center)), float(between(p.d, q.d)), float(between(p.mu, q.mu)),
                               q.side) for p, q in zip(prev.route.pulleys, route.pulleys))
        route = Route(pulleys, tuple(between(prev.route.pull0, route.pull0)),
                      tuple(between(prev.route.pullL, route.pullL)))
    return route, math.sqrt(prev.f0 * f0), math.sqrt(prev.xi * xi), 0.5 * (prev.ell + ell)


#: Largest step in log f0 of the continuations of :func:`capstan_ocp.route_starts.with_alternatives`.
PATH_STEP = 0.25


def carried(route, sol, f0, xi, ell, mesh, extensible, step: float = PATH_STEP) -> Solution:
    """sol carried to the load f0 by continuation in f0, in equal geometric steps of at most
    ``step`` in log f0, each a :func:`continuation_step`; raises what the step that fails raises."""
    n = max(2, int(math.ceil(abs(math.log(f0 / sol.f0)) / step)) + 1)
    for g in np.geomspace(sol.f0, f0, n)[1:]:
        sol = continuation_step(route, sol, float(g), xi, ell, mesh, extensible, "newton")
    return sol


def continued(route, sol, f0, xi, ell, mesh, extensible) -> Solution | None:
    """:func:`carried` in steps of :data:`PATH_STEP`; None if the path ends before the load."""
    try:
        return carried(route, sol, f0, xi, ell, mesh, extensible)
    except (ConvergenceError, NoEquilibriumError):
        return None


def _trend(before, f: float, ratio: float, g: float) -> float:
    """log fl/f0 at the load g on the secant through ``before`` (log f0, log fl/f0) and the last
    point (f, ratio); the last point's own where there is no point before it."""
    x, y = math.log(f), math.log(ratio) if ratio > 0 else math.nan
    if before is None or not math.isfinite(y):
        return y
    slope = (y - before[1]) / (x - before[0])
    return y + slope * (math.log(g) - x)


#: Halvings of a step of :func:`followed` before the branch is given up.
FOLLOW_HALVINGS = 6


def followed(route, sol, kinds, f0, xi, ell, mesh, extensible) -> Solution | None:
    """The regime ``kinds`` followed by continuation in f0 from sol to the load, whatever its margins.

    Steps are geometric, at most :data:`PATH_STEP` in log f0, halved where a solve fails or lands
    more than 10% in fl/f0 from the branch's trend (a step that may have jumped to a neighbouring
    root), grown by 1.5 after a success; None if one step is halved :data:`FOLLOW_HALVINGS` times.
    The trend is the secant through the last two points in (log f0, log fl/f0); on the first step,
    the last point's fl/f0 itself. The result may be inadmissible: the caller judges it.
    """
    step, f, halvings = PATH_STEP * np.sign(math.log(f0 / sol.f0)), sol.f0, 0
    before = None  # (log f0, log fl/f0) of the point before the last
    while f != f0:
        g = f0 if abs(math.log(f0 / f)) <= abs(step) else f * math.exp(step)
        try:
            with coarse_rung_only():  # a step that fails is halved: no second rung from the same path
                new = solve_route_regime(route, kinds, g, xi, ell, mesh, extensible, path=path_of(sol), warm=sol,
                                         method="newton")
            if not new.ratio > 0 or abs(math.log(new.ratio) - _trend(before, f, sol.ratio, g)) > math.log(1.1):
                raise ConvergenceError("the step left the branch")
            before = (math.log(f), math.log(sol.ratio)) if sol.ratio > 0 else None
            sol, f, halvings = new, g, 0
            step = np.sign(step) * min(1.5 * abs(step), PATH_STEP)
        except ConvergenceError:
            step, halvings = 0.5 * step, halvings + 1
            if halvings > FOLLOW_HALVINGS:
                return None
    return sol
