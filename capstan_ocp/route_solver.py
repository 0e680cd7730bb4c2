"""Solving a route: one rod over several pulleys, with bending, each pulley's contact found.

A route's regime is generated from the contact on each pulley (:func:`capstan_ocp.regimes.route_regime`)
and built by the one assembler, with every pulley's centre, radius, mu and side as NLP
parameters (:mod:`capstan_ocp.builder`). This module chooses the regime and solves it.

**Selection, as an active set.** The first guess is the string route (:func:`capstan_ocp.routes.string_route`):
straight common tangents, every pulley wrapped by an arc, the tension growing by ``exp(mu_i phi_i)``
on each, less the pulleys that the taut string clears on their own side ("none"). Each solve's sign
conditions then say which contact to change, pulley by pulley, until every margin holds:

=========  ==============================================  ============
contact    failing margin                                  becomes
=========  ==============================================  ============
arc        ``wrap < 0``, ``p2 < 0`` or ``lambda_c < 0``    point
point      ``R sigma kappa(a-) + 1 < 0`` (curvature)       arc
point      ``lambda_a < 0``                                none
none       clearance ``< 0``                               point
=========  ==============================================  ============

with a bounded number of rounds (a set of kinds seen twice is a cycle, refused). Any other
failing margin (a touched pulley's clearance, an arm of negative length, self-contact) refuses
the solution: :class:`~capstan_ocp.errors.NoEquilibriumError`.

**Guesses** come from *paths* (:mod:`capstan_ocp.route_paths`): the rod's state along its
arclength and where each contact lies on it, the string route's or a solution's. A contact that
changes kind moves its ends, and the new regime's phases are read off the path between them.

**Cold solves.** A lone pulley wrapped less than half a turn, below its estimated transition
load, starts as a lone cylinder always has: from the elastica tails of a point contact
(:func:`capstan_ocp.route_paths.tail_path`). Otherwise from the string route at the load: first
each pulley's contact as its estimated transition load says, then every pulley an arc, then
every one a point. The fine rung of a cold solve is graded from the coarse rung's answer. Where the
string route crosses itself (no rod's shape) and these fail, the same starts from the string
routes over fewer of its pulleys that clear every pulley and do not cross themselves, the largest
sets first: a rod that misses the others. If none leads
to an equilibrium (bending dominates: point contacts, arms far from the tangents), from a
pulley's transition load, located directly from the string route there, down to the load by
continuation; on one pulley far below its estimated transition load (a third of it), this comes
first when the elastica tails fail. (Not past half a turn of wrap on a pulley, where a load can have more than one
equilibrium and the string route's starts decide.) Last,
the string route's starts at loads 4, 16, ... times larger, up to the string-like load where the
elastica length is a twentieth of the smallest radius, and from the first that succeeds back
down to the load by continuation, each step warm-started from the last and halved where it fails.
:func:`capstan_ocp.route_sweeps.sweep_route` follows any list of loads, or of any other scalar of
the route, the same way (:func:`continuation_step`).
"""
from __future__ import annotations

import contextlib
import contextvars
import itertools
import math
import time
import warnings
from functools import lru_cache

import numpy as np

from .assembler import Mesh, Problem, route_problem
from .collocation import nodes
from .errors import (ConvergenceError, MultipleEquilibriaWarning, NoEquilibriumError, StrainWarning,
                     ToleranceNotReached, UntouchedPulleyWarning, detail_of, plain_margins, strain_warning)
from .regimes import Arc, route_regime
from .route_paths import (Path, cut_of, end_arms, layout, path_of, route_params, string_kinds, string_path, tail_path,
                          values_from_path)
from .route_results import RouteContact, RouteSolution, error_between, route_solution
from .routes import Pulley, Route, RouteScene, StringRoute, obstruction, string_route, string_wraps
from .scene import check_finite, check_method
from .solution import ADMISSIBILITY_TOL, self_contact_margin, straight_parts

__all__ = ["RouteContact", "RouteSolution", "solve_route", "sweep_route", "route_transition", "route_transitions",
           "check_route", "varied", "VARY", "PULLEY_FIELDS", "route_method", "chosen_solvers",
           "route_strain_warning"]

#: The default mesh of a route: that of :func:`capstan_ocp.solve`.
DEFAULT_MESH = Mesh()

#: Loads below a scene's smallest transition load from which the loading path starts, in order:
#: the route's, and the cylinder's past half a turn (:func:`capstan_ocp.solve`, there times the
#: long-arm static f0*).
LOADING_STARTS = (1e-2, 3e-2, 1e-1)

#: Largest number of regime changes in one solve, per pulley (and two more).
ROUNDS_PER_PULLEY = 3

#: A load is string-like when the elastica length ``sqrt(xi / f0)`` is below this fraction of
#: the smallest contact radius: there the string route is a guess IPOPT converges from.
STRING_LIKE = 0.05

#: A cold start that fails at a load is tried at loads this factor apart above it.
BRACKET = 4.0

#: Geometric step of the continuation from the string-like load toward the wanted one.
CONTINUATION_STEP = 1.6

#: Largest residual of a failed IPOPT iterate that Newton's method is tried from.
POLISH_FROM = 1e-5

#: Halvings of a continuation step that fails, before the step is given up.
STEP_HALVINGS = 4

#: True for the duration of a ``solve_route(..., method="ipopt")``: every NLP of that solve,
#: cold rungs, continuation steps, error estimate and ladder, is solved by IPOPT alone
#: (:func:`_solved`, :func:`_newton_then_ipopt`), the independent check of the default path.
_IPOPT_ONLY = contextvars.ContextVar("capstan_ocp_route_ipopt_only", default=False)


# --------------------------------------------------------------------------- the route, checked

def check_route(route: Route, xi: float, ell: float) -> StringRoute:
    """Check a route and a rod before any solve; return the route's string limit.

    Raises
    ------
    ValueError
        Naming the argument and the allowed range: pulleys that overlap, successive pulleys
        with no tangent span on their sides, a rod too short to reach from the first
        pulley's load line to the last one's, or bad ``xi`` / ``ell``.
    """
    if not isinstance(route, Route):
        raise ValueError(f"route must be a capstan_ocp.Route, got {type(route).__name__}")
    xi, ell = check_finite("xi", xi), check_finite("ell", ell)
    if xi <= 0:
        raise ValueError(f"xi must be > 0 (the bending stiffness EI / (EA H^2); 1/12 for a rectangle), got {xi}")
    if ell <= 0:
        raise ValueError(f"ell must be > 0 (rod length in thicknesses), got {ell}")
    p = route.pulleys
    for i in range(len(p)):
        for j in range(i + 1, len(p)):
            dist = math.dist(p[i].center, p[j].center)
            if dist <= 0.5 * (p[i].d + p[j].d):
                raise ValueError(f"pulleys {i} and {j} overlap: their centres are {dist:.6g} apart, which must "
                                 f"exceed the sum of their radii {0.5 * (p[i].d + p[j].d):.6g}")
    string = string_route(route)  # raises on successive pulleys too close for a span
    touched = list(_touched(route))
    sub = Route(tuple(p[i] for i in touched), route.pull0, route.pullL)
    L0, L1 = end_arms(sub, string_route(sub), ell)
    if min(L0, L1) <= 0:
        need = ell - min(L0, L1) * 2
        raise ValueError(f"ell must exceed {need:.6g} for this route (the string route's length between the load "
                         f"lines, with both end arms of positive length), got {ell}: give a longer ell (the "
                         f"default, routes.default_length, is 40 past the first pulley's lift-off)")
    return string


@lru_cache(maxsize=64)
def _touched(route: Route) -> tuple:
    """The pulleys the taut string touches (:func:`string_kinds`), once per route."""
    return tuple(i for i, k in enumerate(string_kinds(route, string_route(route))) if k != "none")


#: Largest number of smaller sets of pulleys :func:`_blocked` tries (every set on up to 10 pulleys).
BLOCKED_SETS = 1023


def _why_blocked(route: Route, string: StringRoute, ell: float) -> str:
    """The geometric reason a solve may have failed, or "": the string route over the pulleys
    the taut string touches passes through a pulley (to any depth), and which pulleys a rod
    would have to miss for its string route to clear them all."""
    touched = list(_touched(route))
    blocked = _blocked(route, touched, ell, 0.0) if len(route.pulleys) > 1 else None
    if not blocked:
        return ""
    reason, clear, complete = blocked
    left = [str(i) for i in range(len(route.pulleys)) if clear is not None and i not in clear]
    hint = (f"only a rod that misses pulley{'s' * (len(left) > 1)} {', '.join(left)} would clear them all"
            if clear is not None else "no string route over fewer of them clears every pulley" if complete else
            f"none of the first {BLOCKED_SETS} smaller sets of them clears every pulley")
    return (f"the string route over pulleys {', '.join(map(str, touched))} passes through a pulley ({reason}; "
            f"{hint})")


def _blocked(route: Route, touched: list, ell: float, depth: float) -> tuple | None:
    """``(reason, clear, complete)`` when the string route over the pulleys ``touched`` passes
    deeper than ``depth`` into a pulley of the route (:func:`capstan_ocp.routes.obstruction`),
    else None.

    ``clear`` is the largest smaller set of pulleys, in route order, whose string route exists
    (tangent spans on the sides), has end arms of positive length and passes no deeper than
    ``depth`` into any pulley (the pulleys left out passed by straight parts), or None if none
    does; ``complete`` says whether every set was tried (at most :data:`BLOCKED_SETS` are).
    """
    p = route.pulleys
    string = string_route(Route(tuple(p[i] for i in touched), route.pull0, route.pullL))
    L0, L1 = end_arms(string.route, string, ell)
    reason = obstruction(string, L0, L1, list(enumerate(p)), touched, depth)
    if reason is None:
        return None
    smaller = (list(c) for m in range(len(p), 0, -1) for c in itertools.combinations(range(len(p)), m))
    for count, keep in enumerate(k for k in smaller if k != touched):
        if count >= BLOCKED_SETS:
            return reason, None, False
        if _clearing(route, keep, ell, depth) is not None:
            return reason, keep, True
    return reason, None, True


def _clearing(route: Route, keep: list, ell: float, depth: float = 0.0) -> StringRoute | None:
    """The string route over the pulleys ``keep`` alone (in route order, the others passed by
    straight parts), if it exists (tangent spans on the sides), has end arms of positive length
    and passes no deeper than ``depth`` into any pulley of the route; else None."""
    p = route.pulleys
    try:
        sub = Route(tuple(p[i] for i in keep), route.pull0, route.pullL)
        st = string_route(sub)
    except ValueError:
        return None
    L0, L1 = end_arms(sub, st, ell)
    if min(L0, L1) > 0 and obstruction(st, L0, L1, list(enumerate(p)), keep, depth) is None:
        return st
    return None


def _crosses_itself(route: Route, string: StringRoute, kinds: tuple, ell: float) -> bool:
    """Whether the string route over the pulleys that ``kinds`` touches, as a rod of unit
    thickness, touches itself: :func:`capstan_ocp.solution.self_contact_margin` of its centre
    line ``< -ADMISSIBILITY_TOL`` (two parts more than ``SELF_CONTACT_GAP`` apart along it closer
    than one thickness; its shape does not depend on the load)."""
    path = string_path(route, string, 1.0, 1.0, ell, kinds)
    return self_contact_margin(path.s, path.x, path.y) < -ADMISSIBILITY_TOL


def _fewer_pulleys(route: Route, string: StringRoute, ell: float) -> list:
    """The first active sets of rods that miss some of the pulleys the taut string touches, for
    when the string route over all of them crosses itself (:func:`_crosses_itself`).

    Each proper, non-empty subset of the touched pulleys, the largest first and then in route
    order (at most :data:`BLOCKED_SETS`), whose string route clears every pulley of the route
    (:func:`_clearing`) and does not cross itself: ``"arc"`` on its pulleys, ``"none"`` on the
    others. Empty when the string route over the touched pulleys does not cross itself.
    """
    kinds = string_kinds(route, string)
    touched = [i for i, k in enumerate(kinds) if k != "none"]
    if len(touched) < 2 or not _crosses_itself(route, string, kinds, ell):
        return []
    out = []
    sets = (list(c) for m in range(len(touched) - 1, 0, -1) for c in itertools.combinations(touched, m))
    for keep in itertools.islice(sets, BLOCKED_SETS):
        fewer = tuple("arc" if i in keep else "none" for i in range(len(route.pulleys)))
        if _clearing(route, keep, ell) is not None and not _crosses_itself(route, string, fewer, ell):
            out.append(fewer)
    return out


def _solve_regime(route: Route, kinds: tuple, f0: float, xi: float, ell: float, mesh: Mesh, extensible: bool,
                  path: Path | None = None, warm: "RouteSolution | None" = None, method: str = "ipopt",
                  transition: int | None = None) -> "RouteSolution":
    """Solve one regime of a route from a warm solution of the same regime, or from a path.

    From a path (a cold start, or a regime just changed) the solve takes two rungs, as a cold
    ``co.solve`` does: IPOPT on the coarsened mesh, then Newton's method on ``mesh`` from that
    answer (IPOPT on ``mesh`` from the path if either fails). The two are the nested pair of the error
    estimate, which then costs no solve of its own (:func:`capstan_ocp.route_results.error_between`).
    """
    frictions = tuple(q.mu > 0 for q in route.pulleys)
    regime = route_regime(tuple(kinds), frictions, transition)
    free = transition is not None
    path = path_of(warm) if path is None else path
    if warm is not None and warm.nlp_regime == regime and warm.mesh == mesh and not free and (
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


def _two_rungs(route, regime, f0, xi, ell, mesh, extensible, path, free) -> "RouteSolution":
    """A regime solved from a path: IPOPT on the coarsened mesh, then Newton on ``mesh``.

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
        return _ipopt_alone(_from_path(rod, regime, mesh, scalars, path, f0, free))
    stats.update(cold_status=coarse.stats["status"], cold_iterations=coarse.stats["iterations"],
                 cold_mesh=coarse.mesh)
    sol = route_solution(route, fine, w, params, sigma, widths, values, stats, xi, ell, extensible, cut)
    sol.error = error_between(sol, coarse)
    sol.coarse = coarse
    return sol


def _ipopt_alone(sol: "RouteSolution") -> "RouteSolution":
    """A cold solve whose one rung was IPOPT on the mesh asked for: its cold-start stats say so."""
    sol.stats.update(cold_status=sol.stats["status"], cold_iterations=sol.stats["iterations"], cold_mesh=sol.mesh)
    return sol


#: The stats of a cold solve's IPOPT rung, which a continuation from it carries along.
COLD_STATS = ("cold_status", "cold_iterations", "cold_mesh")


def _cold_stats(sol: "RouteSolution") -> dict:
    return {k: sol.stats[k] for k in COLD_STATS if k in sol.stats}


def _from_path(rod: tuple, regime, mesh, scalars, path, f0, free) -> "RouteSolution":
    """IPOPT on one mesh from a path's guess of every unknown (the path of the NLP's rod, cut or not);
    ``rod = (route, xi, ell, extensible, cut)``."""
    route, xi, ell, extensible, cut = rod
    prob = route_problem(regime, mesh, free, extensible)
    widths, sigma = layout(regime, mesh, route, path, xi)
    params = prob.parameters(scalars, widths)
    w0 = prob.unknowns.pack(values_from_path(regime, route, path, sigma, f0), prob.scale_vector(params))
    w, stats, values = _solved(prob, params, w0, "ipopt")
    return route_solution(route, prob, w, params, sigma, widths, values, stats, xi, ell, extensible, cut)


def _solved(prob: Problem, params, w0, method):
    """``prob.solve``, and Newton's method from IPOPT's last iterate when it stopped a hair from the root.

    Under ``method="ipopt"`` (:data:`_IPOPT_ONLY`) IPOPT alone, with no Newton step at all."""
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


# --------------------------------------------------------------------------- selection

def _next_kinds(sol: RouteSolution) -> tuple | None:
    """The active-set step: the contact kinds that the failing margins call for (None: refuse)."""
    kinds = list(sol.kinds)
    changed = False
    regime = sol.nlp_regime
    for c in sol.contacts:
        bad = {m for m, v in c.margins.items() if v < -ADMISSIBILITY_TOL}
        i = c.pulley
        if c.kind == "arc":
            arc = next(ph.name for ph in regime.phases if isinstance(ph, Arc) and ph.pulley == i)
            ends = [regime.joint_of(role, i) for role in ("touchdown", "liftoff")]
            if bad & {f"wrap_{arc}", f"p2_{arc}", *(f"lambda_{j.name}" for j in ends)}:
                kinds[i], changed = "point", True
        elif c.kind == "point":
            a = regime.joint_of("point", i).name
            if f"curvature_{a}" in bad:
                kinds[i], changed = "arc", True
            elif f"lambda_{a}" in bad:
                kinds[i], changed = "none", True
        elif f"clearance{i}" in bad:
            kinds[i], changed = "point", True
    if not changed or all(k == "none" for k in kinds):
        return None
    return tuple(kinds)


def _select(route: Route, kinds: tuple, f0: float, xi: float, ell: float, mesh: Mesh, extensible: bool,
            path: Path | None, warm: RouteSolution | None, method: str) -> RouteSolution:
    """Solve, then change the contacts that the sign conditions call for, until all hold."""
    seen = {tuple(kinds)}
    rounds = 0
    for _ in range(ROUNDS_PER_PULLEY * len(route.pulleys) + 2):
        sol = _solve_regime(route, kinds, f0, xi, ell, mesh, extensible, path=path, warm=warm, method=method)
        if sol.admissible:
            sol = _as_points(sol, route, f0, xi, ell, mesh, extensible)
            sol.stats["rounds"] = rounds
            return sol
        nxt = _next_kinds(sol)
        if nxt is None or nxt in seen:
            why = "a cycle of regimes" if nxt in seen else "no contact change mends them"
            raise NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {f0:.4g}: with the contacts "
                                     f"({', '.join(sol.kinds)}) the rod has {plain_margins(sol.failing)}.",
                                     detail=f"route at f0 = {f0:.6g}: kinds {sol.kinds} fail {', '.join(sol.failing)} "
                                            f"({why})")
        seen.add(nxt)
        kinds, path, warm, rounds = nxt, path_of(sol), None, rounds + 1
    raise NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {f0:.4g}: its contacts changed {rounds} "
                             f"times without settling.",
                             detail=f"route at f0 = {f0:.6g}: no admissible regime in {rounds} rounds")


def _as_points(sol: RouteSolution, route, f0, xi, ell, mesh, extensible) -> RouteSolution:
    """An admissible solution whose arcs of zero wrap (within :data:`ADMISSIBILITY_TOL`) are point
    contacts at their transition load: those pulleys solved as points, kept if admissible.

    At a pulley's transition load the arc of zero length and the point contact at its curvature
    bound are the same equilibrium (fl/f0 equal to 2e-11 at d = 1, mu = 1); the point is reported,
    as :func:`capstan_ocp.solve` does up to f0* inclusive.
    """
    flat = [c.pulley for c in sol.contacts if c.kind == "arc" and abs(c.wrap) <= ADMISSIBILITY_TOL]
    if not flat:
        return sol
    kinds = tuple("point" if i in flat else k for i, k in enumerate(sol.kinds))
    try:
        point = _solve_regime(route, kinds, f0, xi, ell, mesh, extensible, path=path_of(sol))
    except ConvergenceError:
        return sol
    return point if point.admissible else sol


# --------------------------------------------------------------------------- the API

def check_load(f0) -> float:
    f0 = check_finite("f0", f0)
    if f0 <= 0:
        raise ValueError(f"f0 must be > 0 (the load at s = 0, in units of EA), got {f0}")
    return f0


def solve_route(f0: float, route: Route | RouteScene, xi: float | None = None, ell: float | None = None, *,
                extensible: bool | None = None, mesh: Mesh = DEFAULT_MESH, error: bool = True,
                tol: float | None = None, guess: RouteSolution | None = None, method: str = "auto",
                alternatives: bool = True, stability: bool = True) -> RouteSolution:
    """Equilibrium of a rod over a route of pulleys, pulled by f0 at ``s = 0``, sliding toward ``s = ell``.

    The contact on each pulley (none, a point, or an arc with its concentrated forces) is
    found by the active set of the module's docstring, from the string route at the load or,
    if that fails, from a larger load by continuation back down.

    When the string route wraps a pulley by more than half a turn, a load can have more than
    one admissible equilibrium (on one cylinder past phi ~ 200 degrees). The answer is then
    still the one reached from the string route at the load; the others that loading from
    small loads and each pulley's transition branch reach are in ``sol.alternatives``, with a
    :class:`MultipleEquilibriaWarning` (:func:`_with_alternatives`).

    Parameters
    ----------
    f0 : float
        Load at ``s = 0``, in units of EA, > 0.
    route : Route or RouteScene
        The pulleys (centres and diameters in rod thicknesses, mu, sides) and the pull directions;
        a :class:`RouteScene` (``RouteScene.from_toml``, a route file) brings its rod as well.
    xi : float, optional
        Bending stiffness ``I / (A H^2)``, > 0; default the RouteScene's, else 1/12 (a rectangle).
    ell : float, optional
        Rod length in thicknesses; it must reach from the first pulley's load line to the last's.
        Default the RouteScene's, else the length rule :func:`capstan_ocp.routes.default_length`:
        40 for one pulley (the cylinder's default), plus each later pulley's span and wrap on the
        string route. An ``ell`` given is used as given.
    extensible : bool, optional
        The extensible rod (forces in units of EA are the strain); default the RouteScene's, else
        False. An ``xi``, ``ell`` or ``extensible`` given overrides the RouteScene's.
    mesh : Mesh, optional
        The mesh (the first of the ladder with ``tol``).
    error : bool, optional
        Estimate the discretisation error of fl/f0 and the arclengths (``sol.error``, a dict): from the cold solve's two
        rungs, or one more Newton solve on the coarsened (or refined) mesh.
    tol : float, optional
        Accuracy wanted in fl/f0 and every contact's arclengths (relative), in (0, 1): from
        ``mesh`` every interval is split in two, up to :data:`LADDER_LEVELS` times, until two
        successive meshes agree to tol with the same contacts; ``sol.error`` is then their
        differences (:func:`_to_tolerance`).
    guess : RouteSolution, optional
        A solution at a nearby load (or route) to start from.
    method : {"auto", "ipopt"}, optional
        ``"auto"`` (default): the default path, as in :func:`capstan_ocp.solve`: IPOPT on the
        coarsened mesh then Newton's method on ``mesh`` for a cold start, Newton first for every
        warm step (from ``guess``, continuation, the error estimate, the ladder; IPOPT where it
        fails). ``"ipopt"``: IPOPT for every solve, the independent check of the default path.
        ``"newton"``, release 0.6's name for Newton's method from ``guess``, is ``"auto"``, with
        a :class:`DeprecationWarning`. (Release 0.6's default, ``"ipopt"``, solved the step from
        ``guess`` by IPOPT and everything else as ``"auto"`` does now.)
    alternatives : bool, optional
        On a route that wraps a pulley by more than half a turn, also look for other admissible
        equilibria at the load (default; two continuations more). False skips them.
    stability : bool, optional
        Test the answer's stability where an instability is possible (default; docs/stability.md,
        "The rule"): an unstable answer is replaced by a stable alternative, with a
        :class:`StabilityWarning`, or refused with :class:`UnstableEquilibriumError`; a free span in
        compression gives a :class:`CompressionWarning`. False returns the selection's answer untested.

    Returns
    -------
    RouteSolution

    Warns
    -----
    StrainWarning
        An inextensible answer whose largest tension (f0, fl, every contact's) passes
        :data:`capstan_ocp.errors.STRAIN_LIMIT`, with the text of :func:`capstan_ocp.solve`'s.
    MultipleEquilibriaWarning, UntouchedPulleyWarning, StabilityWarning, CompressionWarning
        As said above and in docs/routes.md.

    Raises
    ------
    ValueError
        Bad input (:func:`check_route`), before any solve.
    NoEquilibriumError
        No regime gives an admissible equilibrium: one sentence (the edge, or the failing
        margins in words, after where the string route passes through a pulley, that geometric
        reason); ``exc.detail`` holds each start's failing margins and statuses.
        :class:`UnstableEquilibriumError`, its subclass, when every one found is unstable.
    ToleranceNotReached
        ``tol`` was not reached on the finest mesh of the ladder.
    ConvergenceError
        The error estimate's nested mesh did not converge.

    Examples
    --------
    >>> import capstan_ocp as co
    >>> route = co.Route.single(5.0, 0.35)
    >>> sol = co.solve_route(0.02, route)  # ell = 40, as co.solve(0.02, 5.0, 0.35)
    >>> sol.kinds, round(sol.ratio, 6), round(sol.contacts[0].s_b, 2)
    (('arc',), 2.198551, 17.4)
    """
    f0 = check_load(f0)
    method = route_method(method)
    route, xi, ell, extensible = RouteScene.of(route, xi, ell, extensible)
    with chosen_solvers(method):
        return _solve_route(f0, route, xi, ell, extensible, mesh, error, tol, guess, alternatives, stability)


def route_method(method: str, stacklevel: int = 3) -> str:
    """The solver choice of a route's entry point, checked: one of :data:`capstan_ocp.scene.METHODS`.

    ``"newton"`` (release 0.6's name for the route's warm step) is read as ``"auto"``, with a
    :class:`DeprecationWarning` pointing at the caller's caller (``stacklevel``).

    Raises
    ------
    ValueError
        Naming ``method`` and the values allowed.
    """
    if method == "newton":
        warnings.warn("method='newton' is deprecated: it is method='auto' (Newton's method first for every warm "
                      "step, IPOPT where it fails), the one vocabulary of solve and solve_route",
                      DeprecationWarning, stacklevel=stacklevel)
        return "auto"
    check_method(method)
    return method


@contextlib.contextmanager
def chosen_solvers(method: str):
    """Inside, every route NLP is solved by IPOPT alone for ``method="ipopt"``, by the default path for ``"auto"``.

    ``with chosen_solvers(route_method(method)): ...`` is how an entry point (:func:`solve_route`,
    :func:`route_transitions`, a route sweep) applies its ``method`` to every solve it makes."""
    token = _IPOPT_ONLY.set(method == "ipopt")
    try:
        yield
    finally:
        _IPOPT_ONLY.reset(token)


def _solve_route(f0, route, xi, ell, extensible, mesh, error, tol, guess, alternatives, stability) -> RouteSolution:
    """:func:`solve_route` of a checked load and scene, its solvers chosen (:func:`chosen_solvers`).

    Its warnings point at the line that called :func:`solve_route` (``stacklevel=3``)."""
    string = check_route(route, xi, ell)
    if tol is not None:
        tol = check_finite("tol", tol)
        if not 0 < tol < 1:
            raise ValueError(f"tol must be in (0, 1) (relative accuracy of fl/f0 and the contact arclengths), "
                             f"got {tol}")
    _refuse_below_the_edge(route, f0, xi, ell, extensible)
    if guess is not None:
        warm = guess if guess.route == route else None
        try:  # Newton's method first from the guess, IPOPT if it fails (all IPOPT under method="ipopt")
            sol = _select(route, guess.kinds, f0, xi, ell, mesh, extensible, path_of(guess), warm, "newton")
        except ConvergenceError:
            sol = _select(route, guess.kinds, f0, xi, ell, mesh, extensible, path_of(guess), warm, "ipopt")
        sol.stats["steps"] = 0
    else:
        try:
            sol = _cold(route, string, f0, xi, ell, mesh, extensible)
        except (ConvergenceError, NoEquilibriumError) as exc:
            why = _why_blocked(route, string, ell)
            if why:  # the geometric reason is the sentence; the solver's own joins the detail
                exc.detail = f"{why}; {detail_of(exc)}"
                exc.args = (f"no equilibrium of the route found at f0 = {f0:.4g}: {why}.",)
            raise
        if not alternatives:
            sol.alternatives = ()  # (what a search for the answer itself found on the way)
        elif _two_equilibria_possible(route, string) and not sol.stats["start"].startswith(SEARCHED):
            sol = _with_alternatives(route, string, sol, xi, ell, mesh, extensible)
    if tol is not None:
        sol = _to_tolerance(sol, tol)
    elif error and sol.error is None:
        sol.error = error_estimate(sol)
    elif not error:
        sol.error = None
    reached = sol
    if stability:  # an unstable answer is replaced by a stable alternative, or refused
        from .stability import checked

        sol = checked(sol, stacklevel=3)
    if sol.alternatives and sol is reached:  # (after a swap the StabilityWarning said it)
        other = sol.alternatives[0]
        warnings.warn(MultipleEquilibriaWarning(
            f"a second admissible equilibrium at f0={f0:.6g}: kinds {other.kinds}, fl/f0 = {other.ratio:.6g} "
            f"(returned: the one reached from the string route, kinds {sol.kinds}, fl/f0 = {sol.ratio:.6g}; "
            f"sol.alternatives)"), stacklevel=3)
    for warning in _warnings(route, string, sol):
        warnings.warn(warning, stacklevel=3)
    return sol


def _warnings(route: Route, string: StringRoute, sol: RouteSolution) -> list:
    """The answer's StrainWarning (its largest tension past STRAIN_LIMIT, inextensible) and
    UntouchedPulleyWarning (a pulley the string route wraps, :func:`string_kinds`, left untouched)."""
    out = []
    strained = route_strain_warning([sol])
    if strained is not None:
        out.append(strained)
    missed = [i for i in _touched(route) if sol.kinds[i] == "none"] if "none" in sol.kinds else []
    if missed:
        which = ", ".join(map(str, missed))
        clear = ", ".join(f"{sol.contacts[i].margins[f'clearance{i}']:.3g} R" for i in missed)
        out.append(UntouchedPulleyWarning(
            f"pulley{'s' * (len(missed) > 1)} {which} untouched (clearance {clear}), where the string route wraps "
            f"{'them' if len(missed) > 1 else 'it'}: the answer is that of the route without "
            f"{'them' if len(missed) > 1 else 'it'}; classic exp(sum mu phi) = {sol.classic:.6g} over the "
            f"contacts it has (over every pulley of the string route: {string.ratio:.6g})"))
    return out


def route_strain_warning(solutions) -> StrainWarning | None:
    """The StrainWarning of route answers (one solve's, or a sweep's), or None: the text of :func:`capstan_ocp.solve`'s.

    The largest tension over the answers, ``max(f0, fl, every contact's tension_in and
    tension_out)`` in units of EA (the strain), against :data:`capstan_ocp.errors.STRAIN_LIMIT`
    (:func:`capstan_ocp.errors.strain_warning`): none for an extensible rod, none at or below the
    limit. On one pulley that is ``max(f0, fl)``, the tension :func:`capstan_ocp.solve` tests (a
    free arm carries ``|n| = f0`` or ``fl``, and ``n.d1 <= |n|``).

    Parameters
    ----------
    solutions : iterable of RouteSolution
        Of one rod (their ``extensible`` is the first one's).

    Returns
    -------
    StrainWarning or None
    """
    sols = list(solutions)
    if not sols:
        return None
    tension = max(max([s.f0, s.fl] + [t for c in s.contacts for t in (c.tension_in, c.tension_out)]) for s in sols)
    return strain_warning(tension, sols[0].extensible)


def _refuse_below_the_edge(route: Route, f0: float, xi: float, ell: float, extensible: bool) -> None:
    """Refuse, before any solve, a one-pulley route whose load lines are parallel (the cylinder's
    phi = pi, on either side) at a load below the small-load edge of its sliding point branch,
    ``P_e(mu) xi / ell^2`` (:func:`capstan_ocp.edges.small_load_edge`): the pulley's place and
    size do not enter it."""
    from .edges import EDGE_SHARE, small_load_edge
    from .scene import Scene

    if len(route.pulleys) != 1 or not np.allclose(route.pull0, route.pullL, rtol=0, atol=1e-12):
        return
    q = route.pulleys[0]
    try:
        scene = Scene(f0, q.d, q.mu, xi, ell, math.pi, extensible)
    except ValueError:
        return
    edge = small_load_edge(scene)
    if edge is not None and f0 < EDGE_SHARE * edge:
        raise NoEquilibriumError(
            f"no admissible equilibrium of the route at f0 = {f0:.4g}: the load is below {edge:.4g}, where the "
            f"sliding point contact reaches the driving end of the rod.",
            detail=f"route at f0 = {f0:.6g}: one pulley (d={q.d:g}, mu={q.mu:g}) with parallel load lines, below "
                   f"the small-load edge of the sliding point branch, f0_e = P_e(mu) xi / ell^2 = {edge:.6g} "
                   f"(capstan_ocp.edges); refused before any solve")


def _cold(route, string, f0, xi, ell, mesh, extensible) -> RouteSolution:
    """A cold solve: the starts from the string route at the load (:func:`_from_starts`); where that
    string route crosses itself, the starts from the string routes over fewer of its pulleys
    (:func:`_fewer_pulleys`, a rod that misses the others); on a
    route wrapped less than half a turn on every pulley, the branches from each pulley's
    transition load (:func:`_from_transitions`), these first on one pulley far below its
    transition load (:data:`DEEP`); failing them, the string route's starts at loads
    :data:`BRACKET` times larger, one after the other up to the string-like load, and from the
    first that succeeds back down to the load by continuation."""
    failures = []
    # Far below its estimated transition load the string route is a poor guess of a lone pulley's
    # point contact (the arms lie far from its tangents), and the branch from the transition load,
    # located directly, reaches it in a few Newton steps: 15 ms instead of 252 at f0 = 1e-3 on the
    # paper's cylinder. Over several pulleys the spans keep the arms near the tangents and the
    # string route's start is the faster (10 ms against 56 on the two-pulley belt, 17 against 630
    # on the serpentine at f0 = 1e-3: bench/bench_routes.py's routes). Past half a turn of wrap a
    # load can have several equilibria: there the string route's starts, at the load or above
    # it, keep the word, and the transition branches give alternatives (_with_alternatives).
    single = not _two_equilibria_possible(route, string)
    estimates = _estimated_transitions(route, string, xi)
    # A lone pulley wrapped less than half a turn starts below its transition load as a lone
    # cylinder always has, from the elastica tails (tail_path): 4 or 5 IPOPT iterations on the
    # coarse rung, 15 ms against 62 to 88 for the branch from the transition load (f0 = 1e-4).
    sol = _from_tails(route, f0, xi, ell, mesh, extensible, estimates, failures) if single else None
    deep = single and len(estimates) == 1 and all(f0 < DEEP * f for f in estimates.values())
    if sol is None and deep:
        sol = _from_transitions(route, string, f0, xi, ell, mesh, extensible, failures)
    if sol is None:
        sol = _from_starts(route, string, f0, xi, ell, mesh, extensible, failures)
    # A string route that crosses itself is no rod's shape (its starts fail self_contact): the
    # natural start of a rod that misses a pulley is the string route over the others, e.g. the
    # drive pulley alone of tests/test_route_guards.py's DOWN. (Loading from small loads reached
    # that answer only while the string path's angle jumped by 2 pi: from the continuous angle its
    # point/point start is an admissible rod over both pulleys whose branch ends at the next step.)
    for fewer in _fewer_pulleys(route, string, ell) if sol is None else ():
        sol = _from_starts(route, string, f0, xi, ell, mesh, extensible, failures, fewer)
        if sol is not None:
            break
    if sol is None and single and not deep:
        sol = _from_transitions(route, string, f0, xi, ell, mesh, extensible, failures)
    if sol is None and not single:
        # Past half a turn the string route's starts can miss every equilibrium (on one cylinder
        # at phi = 230 to 300 degrees, d = 5, mu = 0.35: levers, where the string route's arms
        # cross), which loading or a transition branch reaches: 0.3 s, where bracketing up to
        # the string-like load took 1.1 s to fail at phi = 250 degrees and f0 = 1e-3.
        found = _searched(route, string, f0, xi, ell, mesh, extensible)
        if found:
            sol, sol.alternatives = found[0], tuple(found[1:])
    if sol is not None:
        sol.stats.setdefault("steps", 0)
        return sol
    at_load = list(failures)
    Rmin = min(q.R for q in route.pulleys)
    f_s = xi / (STRING_LIKE * Rmin) ** 2
    f = f0
    while sol is None and f < f_s:
        f = min(f * BRACKET, f_s)
        sol = _from_starts(route, string, f, xi, ell, mesh, extensible, failures)
    reasons = "; ".join(text for _, text in failures[:3])
    if sol is None:
        if not any(refused for refused, _ in failures):  # failed solves prove nothing
            raise ConvergenceError(f"no start converged for the route at f0 = {f0:.4g}: whether an equilibrium "
                                   f"exists there is not known.",
                                   detail=f"route at f0 = {f0:.6g}: no start converged ({reasons})")
        # Which edge of the model it is, when every start at the load says the same.
        touch = at_load and all("fail self_contact" in text for _, text in at_load)
        edge = ": the rod would touch itself, and self-contact is not modelled" if touch else ""
        why = edge or ": the solutions that its starts reach each violate a sign condition"
        raise NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {f0:.4g}{why}.",
                                 detail=f"route at f0 = {f0:.6g}: no admissible equilibrium{edge} ({reasons})")
    start, cold = sol.stats["start"], _cold_stats(sol)
    step = math.log(CONTINUATION_STEP)
    try:
        sol = _carried(route, sol, f0, xi, ell, mesh, extensible, step)
    except (ConvergenceError, NoEquilibriumError) as exc:
        raise type(exc)(f"no admissible equilibrium of the route at f0 = {f0:.4g}: the branch from the larger load "
                        f"{f:.4g}, where a start succeeded, ends before it.",
                        detail=f"route at f0 = {f0:.6g}: no admissible equilibrium ({reasons}; by continuation from "
                               f"f0 = {f:.4g}: {detail_of(exc)})") from None
    sol.stats.update(cold, steps=max(1, int(math.ceil(math.log(f / f0) / step))),
                     start=f"{start} at f0 = {f:.4g}, then continuation")
    return sol


#: A cold solve over one pulley starts from its transition load first when the load is below this
#: fraction of its estimated transition load (:func:`_cold`).
DEEP = 1 / 3


def _at_transition(route, string, i, f_est, xi, ell, mesh, extensible) -> tuple:
    """Pulley i's transition solution, located directly from the string route at its estimated
    load ``f_est`` (every other pulley's contact as estimated there), and those contact kinds."""
    first = string_kinds(route, string)
    path = string_path(route, string, f_est, xi, ell, first)
    kinds = list(_estimated_kinds(route, path, first, xi))
    kinds[i] = "point"
    at = _solve_regime(route, tuple(kinds), f_est, xi, ell, mesh, extensible, path=path, transition=i)
    if not at.f0 > 0:
        raise ConvergenceError(f"the transition problem of pulley {i} converged to f0 = {at.f0:.3g}, not a load")
    return at, kinds


def _from_tails(route, f0, xi, ell, mesh, extensible, estimates: dict, failures: list) -> RouteSolution | None:
    """A lone pulley's load below its estimated transition load, from the elastica-tail path
    (:func:`capstan_ocp.route_paths.tail_path`) of a point contact, the active set changing it
    if its sign conditions fail. None above that load (the string route is as good a start
    there: the same time, measured in bench/one_code_path.md), on a route with no such path, or
    if it fails."""
    if not estimates or f0 >= min(estimates.values()):
        return None
    kind = "point"
    path = tail_path(route, f0, xi, ell, kind)
    if path is None:
        return None
    try:
        sol = _select(route, (kind,), f0, xi, ell, mesh, extensible, path, None, "ipopt")
    except (ConvergenceError, NoEquilibriumError) as exc:
        failures.append((isinstance(exc, NoEquilibriumError), f"from the elastica tails ({kind}): {detail_of(exc)}"))
        return None
    sol.stats["start"] = f"elastica tails ({kind})"
    return sol


def _from_transitions(route, string, f0, xi, ell, mesh, extensible, failures: list) -> RouteSolution | None:
    """The load reached from a pulley's transition solution by continuation in f0 (the active set
    changing contacts on the way), trying the pulleys from the largest estimated transition load
    down; None if none reaches it."""
    for i, f_est in sorted(_estimated_transitions(route, string, xi).items(), key=lambda kv: -kv[1]):
        try:
            at, _ = _at_transition(route, string, i, f_est, xi, ell, mesh, extensible)
        except ConvergenceError as exc:
            failures.append((False, f"transition of pulley {i}: {detail_of(exc)}"))
            continue
        sol = _continued(route, at, f0, xi, ell, mesh, extensible)
        if sol is not None:
            sol.stats.update(_cold_stats(at), start=f"transition of pulley {i} at f0 = {at.f0:.4g}, then continuation")
            return sol
        failures.append((False, f"from the transition of pulley {i} at f0 = {at.f0:.4g}: the path ends before "
                                f"the load"))
    return None


def _from_starts(route, string, f0, xi, ell, mesh, extensible, failures: list,
                 kinds: tuple | None = None) -> RouteSolution | None:
    """The active set from the string route's path at f0, from each first active set in turn:
    the estimated one (:func:`_estimated_kinds`), every touched pulley an arc, every one a point
    (the bending-dominated start). None if all fail; their reasons are appended to ``failures``.

    ``kinds`` ("arc" or "none" on each pulley; default :func:`string_kinds`) chooses the pulleys
    touched: the path is then the string route over those alone (:func:`string_path`).
    """
    kinds = string_kinds(route, string) if kinds is None else tuple(kinds)
    path = string_path(route, string, f0, xi, ell, kinds)
    starts = [_estimated_kinds(route, path, kinds, xi), kinds, tuple("point" if k == "arc" else k for k in kinds)]
    for start in dict.fromkeys(starts):  # in order, each once
        try:
            sol = _select(route, start, f0, xi, ell, mesh, extensible, path, None, "ipopt")
            sol.stats["start"] = ",".join(start)
            return sol
        except (ConvergenceError, NoEquilibriumError) as exc:
            failures.append((isinstance(exc, NoEquilibriumError),
                             f"at f0 = {f0:.4g} from {'/'.join(start)}: {detail_of(exc)}"))
    return None


def _estimated_kinds(route: Route, path: Path, kinds: tuple, xi: float) -> tuple:
    """The first active set: on each wrapped pulley a point below the long-arm static transition
    load ``xi / (4 R^2 sin^2(phi/4))`` of its string wrap phi, at its incoming string tension,
    an arc above it (:func:`capstan_ocp.guess.transition_guess` on one cylinder)."""
    out = list(kinds)
    for i, (kind, a, b, _) in path.contacts.items():
        q = route.pulleys[i]
        wrap = (b - a) / q.R
        tension = float(np.hypot(*path.force(a - 1e-9)))
        if wrap > 0 and tension < xi / (4 * q.R ** 2 * math.sin(wrap / 4) ** 2):
            out[i] = "point"
    return tuple(out)


def continuation_step(route, prev: RouteSolution, f0, xi, ell, mesh, extensible, method,
                      depth: int = 0) -> RouteSolution:
    """One continuation step: warm from the last solution, its regime changed if its margins ask;
    a step that fails is taken in two geometric halves (at most :data:`STEP_HALVINGS` times)."""
    try:
        try:
            return _select(route, prev.kinds, f0, xi, ell, mesh, extensible, path_of(prev), prev, method)
        except ConvergenceError:
            if method != "newton":
                raise
            return _select(route, prev.kinds, f0, xi, ell, mesh, extensible, path_of(prev), prev, "ipopt")
    except (ConvergenceError, NoEquilibriumError):
        if depth >= STEP_HALVINGS:
            raise
        mid = _midway(prev, route, f0, xi, ell)
        half = continuation_step(*mid[:1], prev, *mid[1:], mesh, extensible, method, depth + 1)
        return continuation_step(route, half, f0, xi, ell, mesh, extensible, method, depth + 1)


def _midway(prev: RouteSolution, route: Route, f0: float, xi: float, ell: float) -> tuple:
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


def _nested(sol: RouteSolution, mesh: Mesh, widths: list) -> tuple:
    """The NLP of sol's regime on a nested mesh, its parameters and node coordinates, and sol resampled there."""
    prob = route_problem(sol.nlp_regime, mesh, False, sol.extensible)
    sigma = [nodes(w, mesh.degree) for w in widths]
    params = prob.parameters(route_params(sol.route, sol.f0, sol.xi, sol.ell - sol.cut), widths)
    source = route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible).unknowns
    return prob, params, sigma, prob.unknowns.resample(source, sol.w, sol.sigma, sigma)


def _newton_then_ipopt(prob: Problem, params, w0) -> tuple:
    if _IPOPT_ONLY.get():
        return _solved(prob, params, w0, "ipopt")
    try:
        return prob.solve(params, w0, "newton")
    except ConvergenceError:
        return _solved(prob, params, w0, "ipopt")


def error_estimate(sol: RouteSolution) -> dict:
    """The discretisation error of fl/f0 and of the contact arclengths from a nested pair of meshes.

    :func:`capstan_ocp.route_results.error_between` of sol and its regime on the coarsened mesh
    (``error["ratio"] = |(fl/f0) / (fl/f0)_coarse - 1|``, ...): the coarse solution, of order
    2K - 1 lower in accuracy, bounds the fine one's error. Where the coarse mesh cannot carry
    the scene (a stiff one, on long spans), the pair is the mesh and its refinement instead,
    whose difference is the mesh's own error to leading order.
    """
    pairs = []
    if all(w.size % 2 == 0 for w in sol.widths):
        pairs.append((sol.mesh.coarsened(), [w.reshape(-1, 2).sum(axis=1) for w in sol.widths]))
    pairs.append((sol.mesh.refined(), [np.repeat(w / 2, 2) for w in sol.widths]))
    for other, widths in pairs:
        prob, params, sigma, w0 = _nested(sol, other, widths)
        try:
            w, stats, values = _newton_then_ipopt(prob, params, w0)
        except ConvergenceError:
            continue
        return error_between(sol, route_solution(sol.route, prob, w, params, sigma, widths, values, stats, sol.xi,
                                                 sol.ell, sol.extensible, sol.cut))
    # Last, the refined mesh laid out afresh from the solution's path and solved in two rungs:
    # on the stiffest scenes (spans of 2000 elastica lengths) that converges where Newton and
    # IPOPT from the resampled solution stall (bench/route_stiffness.py, xi = 1e-4).
    try:
        fine = _two_rungs(sol.route, sol.nlp_regime, sol.f0, sol.xi, sol.ell, sol.mesh.refined(), sol.extensible,
                          path_of(sol), False)
    except ConvergenceError:
        raise ConvergenceError("route: no nested mesh converged for the error estimate") from None
    return error_between(sol, fine)


# --------------------------------------------------------------------------- accuracy asked for

#: How many times ``solve_route(..., tol=...)`` can split every interval in two, past the mesh asked for.
LADDER_LEVELS = 5


def _differences(a: RouteSolution, b: RouteSolution) -> dict:
    """Relative differences of fl/f0 and of every contact's arclengths between two solutions of a route."""
    out = {"ratio": abs(a.ratio / b.ratio - 1)}
    for p, q in zip(a.contacts, b.contacts):
        for k in ("s_a", "s_b", "s_c"):
            x, y = getattr(p, k), getattr(q, k)
            if not (math.isnan(x) or math.isnan(y)):
                out[f"{k}{p.pulley}"] = abs(x - y) / x
    return out


def _refined(sol: RouteSolution) -> RouteSolution:
    """sol's regime on the nested mesh twice as fine (Newton from sol, IPOPT if that fails); where a
    margin fails there (a contact next to its transition), the active set goes on from it."""
    mesh = sol.mesh.refined()
    widths = [np.repeat(w / 2, 2) for w in sol.widths]
    prob, params, sigma, w0 = _nested(sol, mesh, widths)
    w, stats, values = _newton_then_ipopt(prob, params, w0)
    fine = route_solution(sol.route, prob, w, params, sigma, widths, values, stats, sol.xi, sol.ell, sol.extensible,
                          sol.cut)
    if not fine.admissible:
        fine = _select(sol.route, fine.kinds, sol.f0, sol.xi, sol.ell, mesh, sol.extensible, path_of(fine), fine,
                       "newton")
    return fine


def _to_tolerance(sol: RouteSolution, tol: float) -> RouteSolution:
    """Refine sol's mesh, every interval split in two each time, until two successive meshes agree.

    Agreement is ``|q(2M) / q(M) - 1| < tol`` for ``q`` = fl/f0 and every contact's s_a, s_b,
    s_c (:func:`_differences`), with the same contact on every pulley. ``sol.error`` is then
    :func:`capstan_ocp.route_results.error_between` of the two (``error["ratio"] =
    |fl/f0(2M) / fl/f0(M) - 1|``, ...), the error of the coarser of the two to leading order (a
    conservative estimate of the returned finer one's), and ``stats["ladder"]`` the fl/f0 of
    each mesh.
    """
    t0 = time.perf_counter()
    prev, ladder = sol, [(str(sol.mesh), sol.ratio)]
    for _ in range(LADDER_LEVELS):
        fine = _refined(prev)
        ladder.append((str(fine.mesh), fine.ratio))
        diffs = _differences(fine, prev)
        if fine.kinds == prev.kinds and max(diffs.values()) < tol:
            fine.error = error_between(fine, prev)
            fine.alternatives = sol.alternatives
            fine.stats.update(ladder=ladder, ladder_time=time.perf_counter() - t0,
                              error_method=f"compared with {prev.mesh}", start=sol.stats.get("start", "guess"))
            return fine
        prev = fine
    raise ToleranceNotReached(f"route: tol={tol:g} not reached: fl/f0 and the contact arclengths still change by "
                              f"{max(diffs.values()):.2e} between {ladder[-2][0]} and {ladder[-1][0]}, the finest "
                              f"meshes of the ladder")


# --------------------------------------------------------------------------- two equilibria

def _touched_wraps(route: Route, string: StringRoute) -> dict:
    """pulley index -> wrap angle of the string route over the pulleys it touches (those it
    clears, :func:`string_kinds`, left out: the string route then goes straight past them)."""
    return string_wraps(route, [i for i, k in enumerate(string_kinds(route, string)) if k != "none"])


def _two_equilibria_possible(route: Route, string: StringRoute) -> bool:
    """Whether a load can have two admissible equilibria: some pulley that the string route wraps
    by more than half a turn (on one cylinder, load lines that meet below it, phi > pi, where a
    second equilibrium appears past phi ~ 200 degrees)."""
    return any(w > math.pi for w in _touched_wraps(route, string).values())


def _estimated_transitions(route: Route, string: StringRoute, xi: float) -> dict:
    """Each touched pulley's estimated transition load, ``xi / (4 R^2 sin^2(phi/4))`` at its string wrap phi."""
    return {i: xi / (4 * route.pulleys[i].R ** 2 * math.sin(w / 4) ** 2)
            for i, w in _touched_wraps(route, string).items() if w > 0}


def _with_alternatives(route, string, cold, xi, ell, mesh, extensible) -> RouteSolution:
    """The cold solve, with the other admissible equilibria that :func:`_searched` reaches as
    ``alternatives`` (those different from it in a contact kind, or by 1e-7 in fl/f0)."""
    cold.alternatives = tuple(s for s in _searched(route, string, cold.f0, xi, ell, mesh, extensible)
                              if not _same(s, cold))
    return cold


def _searched(route, string, f0, xi, ell, mesh, extensible) -> list:
    """The admissible equilibria at f0 that two more ways than the cold solve reach, each once.

    1. Loading: continuation in f0 from a small load, the first of
       :data:`LOADING_STARTS` times the smallest estimated transition load
       of the route's pulleys (:func:`_estimated_transitions`) at which a solve from the string
       route succeeds.
    2. Each pulley's transition branch: its transition load located directly (the problem of
       :func:`route_transition`, solved from the string route at its estimated load), then
       that branch followed in f0 to the load with its contacts fixed (on one cylinder, the
       branch through f0*).

    What they reach at the load is kept if admissible and different from the others (in a
    contact kind, or by 1e-7 in fl/f0), in that order; ``stats["start"]`` says which way.

    When the cold solve succeeds it stays the answer. Loading from small loads does not pick one equilibrium
    either: below the pole of the point branch a rod has two lever-like equilibria, with the
    contact next to one end or the other. On one cylinder at phi = 200 degrees and d = 5,
    mu = 0.35, the lever next to the loaded end (fl/f0 = 0.0203 at f0 = 1e-5) carries on by
    continuation to fl/f0 = 7.7e-4 at f0 = 3e-3, where the string route's equilibrium, the
    one that :func:`capstan_ocp.solve` returns, has fl/f0 = 1.748.
    """
    estimates = _estimated_transitions(route, string, xi)
    found = []
    for k in LOADING_STARTS:
        start = k * min(estimates.values())
        if start >= f0:
            break
        sol = _from_starts(route, string, start, xi, ell, mesh, extensible, [])
        if sol is not None:
            found.append((_continued(route, sol, f0, xi, ell, mesh, extensible), f"{LOADING} f0 = {start:.4g}"))
            break
    for i, f_est in estimates.items():
        try:
            at, kinds = _at_transition(route, string, i, f_est, xi, ell, mesh, extensible)
        except ConvergenceError:
            continue
        # The branch on the load's side of the transition, followed with its contacts fixed: its
        # solutions next to the transition may fail a margin (arms that cross there), what it
        # reaches at the load is judged by the margins.
        kinds[i] = "point" if f0 < at.f0 else "arc"
        found.append((_followed(route, at, tuple(kinds), f0, xi, ell, mesh, extensible),
                      f"the transition branch of pulley {i} from f0 = {at.f0:.4g}"))
    out = []
    for s, start in found:
        if s is not None and s.admissible and not any(_same(s, o) for o in out):
            s.stats["start"] = f"{SEARCHED}{start}"
            out.append(s)
    return out


#: How ``stats["start"]`` of an equilibrium that :func:`_searched` found begins; ``LOADING`` follows
#: for the one that loading from small loads reached.
SEARCHED, LOADING = "searched: ", "loading from"


#: Largest step in log f0 of the continuations of :func:`_with_alternatives`.
PATH_STEP = 0.25


def _carried(route, sol, f0, xi, ell, mesh, extensible, step: float = PATH_STEP) -> RouteSolution:
    """sol carried to the load f0 by continuation in f0, in equal geometric steps of at most
    ``step`` in log f0, each a :func:`continuation_step`; raises what the step that fails raises."""
    n = max(2, int(math.ceil(abs(math.log(f0 / sol.f0)) / step)) + 1)
    for g in np.geomspace(sol.f0, f0, n)[1:]:
        sol = continuation_step(route, sol, float(g), xi, ell, mesh, extensible, "newton")
    return sol


def _continued(route, sol, f0, xi, ell, mesh, extensible) -> RouteSolution | None:
    """:func:`_carried` in steps of :data:`PATH_STEP`; None if the path ends before the load."""
    try:
        return _carried(route, sol, f0, xi, ell, mesh, extensible)
    except (ConvergenceError, NoEquilibriumError):
        return None


#: Halvings of a step of :func:`_followed` before the branch is given up.
FOLLOW_HALVINGS = 6


def _followed(route, sol, kinds, f0, xi, ell, mesh, extensible) -> RouteSolution | None:
    """The regime ``kinds`` followed by continuation in f0 from sol to the load, whatever its margins.

    Steps are geometric, at most :data:`PATH_STEP` in log f0, halved where a solve fails or moves
    fl/f0 by more than 10% (a step that may have jumped to a neighbouring root), grown by 1.5
    after a success; None if one step is halved :data:`FOLLOW_HALVINGS` times. The result may be
    inadmissible: the caller judges it.
    """
    step, f, halvings = PATH_STEP * np.sign(math.log(f0 / sol.f0)), sol.f0, 0
    while f != f0:
        g = f0 if abs(math.log(f0 / f)) <= abs(step) else f * math.exp(step)
        try:
            new = _solve_regime(route, kinds, g, xi, ell, mesh, extensible, path=path_of(sol), warm=sol,
                                method="newton")
            if abs(new.ratio / sol.ratio - 1) > 0.1:
                raise ConvergenceError("the step left the branch")
            sol, f, halvings = new, g, 0
            step = np.sign(step) * min(1.5 * abs(step), PATH_STEP)
        except ConvergenceError:
            step, halvings = 0.5 * step, halvings + 1
            if halvings > FOLLOW_HALVINGS:
                return None
    return sol


def _same(a: RouteSolution, b: RouteSolution) -> bool:
    return a.kinds == b.kinds and abs(a.ratio / b.ratio - 1) < 1e-7


def route_transition(point: RouteSolution, pulley: int) -> RouteSolution:
    """The load at which pulley ``pulley``'s point contact opens into an arc, located directly.

    The transition problem has f0 as an unknown and the curvature bound of that point contact
    active, ``R sigma kappa(a-) + 1 = 0``, every other contact as in ``point`` (the
    single-cylinder f0* of :func:`capstan_ocp.transition_force` is its one-pulley case).

    Parameters
    ----------
    point : RouteSolution
        A solution with a point contact on that pulley, near the transition.
    pulley : int

    Returns
    -------
    RouteSolution
        The solution at the transition load (``.f0``).
    """
    if point.kinds[pulley] != "point":
        raise ValueError(f"pulley {pulley} must be in point contact, got {point.kinds[pulley]!r}")
    sol = _solve_regime(point.route, point.kinds, point.f0, point.xi, point.ell, point.mesh, point.extensible,
                        path=path_of(point), transition=pulley)
    if not sol.f0 > 0:
        raise ConvergenceError(f"transition of pulley {pulley}: the problem converged to f0 = {sol.f0:.3g}, not a load")
    if not sol.admissible:
        raise NoEquilibriumError(f"no admissible equilibrium at pulley {pulley}'s transition load "
                                 f"{sol.f0:.4g}: the rod there has {plain_margins(sol.failing)}.",
                                 detail=f"transition of pulley {pulley}: margins {', '.join(sol.failing)} fail")
    return sol
