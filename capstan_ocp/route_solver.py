"""Solving a route: one rod over several pulleys, with bending, each pulley's contact found.

A route's regime is generated from the contact on each pulley (:func:`capstan_ocp.regimes.route_regime`)
and built by the one assembler, with every pulley's centre, radius, mu and side as NLP
parameters (:mod:`capstan_ocp.builder`). This module is the entry point, :func:`solve_route`: it
checks the route (:func:`check_route`), refuses a load below the small-load edge before any solve,
starts cold (:mod:`capstan_ocp.route_starts`) or from a guess, chooses the contacts as an active
set (:mod:`capstan_ocp.route_select`), estimates the error (:mod:`capstan_ocp.route_regime_solve`)
or refines to an accuracy asked for (:mod:`capstan_ocp.route_ladder`), tests stability, and gives
the answer's warnings. Where no start reaches an equilibrium and the string route passes through a
pulley, that geometric reason is the refusal's sentence (:mod:`capstan_ocp.route_clearance`).

**Guesses** come from *paths* (:mod:`capstan_ocp.route_paths`): the rod's state along its
arclength and where each contact lies on it, the string route's or a solution's.
:func:`capstan_ocp.route_sweeps.sweep_route` follows any list of loads, or of any other scalar of
the route, the same way (:func:`capstan_ocp.route_continuation.continuation_step`).
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from .assembler import Mesh
from .mesh import check_mesh
from .edges import edge_sentence, refused_below
from .errors import (ConvergenceError, MultipleEquilibriaWarning, NoEquilibriumError, StrainWarning,
                     UntouchedPulleyWarning, detail_of, plain_margins, strain_warning)
from .half_rod import half_scene
from .half_rod_solve import solve_half
from .as_route import as_route_solution
from .route_clearance import touched_pulleys, why_blocked
from .route_continuation import continuation_step
from .route_forced import forced_kinds, forced_solve
from .route_ladder import LADDER_LEVELS, to_tolerance
from .route_paths import end_arms, path_of
from .route_regime_solve import chosen_solvers, error_estimate, ipopt_only, route_transition
from .solution import RouteContact, Solution
from .route_select import select
from .route_starts import (LOADING_STARTS, SEARCHED, cold_solve, found_by, tested_words, two_equilibria_possible,
                           with_alternatives)
from .routes import Route, RouteScene, StringRoute, string_route
from .scene import Scene, check_finite, check_method
from .cylinder_solution import CylinderSolution

__all__ = ["RouteContact", "Solution", "solve_route", "route_transition",
           "check_route", "route_method", "chosen_solvers",
           "route_strain_warning", "continuation_step", "error_estimate", "check_load", "LOADING_STARTS",
           "LADDER_LEVELS"]


#: The default mesh of a route: that of :func:`capstan_ocp.solve`.
DEFAULT_MESH = Mesh()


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
    touched = list(touched_pulleys(route))
    sub = Route(tuple(p[i] for i in touched), route.pull0, route.pullL)
    L0, L1 = end_arms(sub, string_route(sub), ell)
    if min(L0, L1) <= 0:
        need = ell - min(L0, L1) * 2
        raise ValueError(f"ell must exceed {need:.6g} for this route (the string route's length between the load "
                         f"lines, with both end arms of positive length), got {ell}: give a longer ell (the "
                         f"default, routes.default_length, is 40 past the first pulley's lift-off)")
    return string


# --------------------------------------------------------------------------- the API

def check_load(f0) -> float:
    """The load f0 at s = 0 of a route's scene, checked.

    Parameters
    ----------
    f0 : float
        The load, in units of EA.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If f0 is not a finite number > 0.
    """
    f0 = check_finite("f0", f0)
    if f0 <= 0:
        raise ValueError(f"f0 must be > 0 (the load at s = 0, in units of EA), got {f0}")
    return f0


def solve_route(f0: float, route: Route | RouteScene, xi: float | None = None, ell: float | None = None, *,
                extensible: bool | None = None, mesh: Mesh = DEFAULT_MESH, error: bool = True,
                tol: float | None = None, guess: Solution | None = None, method: str = "auto",
                alternatives: bool = True, stability: bool = True, contact=None,
                sign_conditions: str = "margins", half: bool | None = None) -> Solution:
    """Equilibrium of a rod over a route of pulleys, pulled by f0 at ``s = 0``, sliding toward ``s = ell``.

    The contact on each pulley (none, a point, or an arc with its concentrated forces) is
    found by the active set of the module's docstring, from the string route at the load or,
    if that fails, from a larger load by continuation back down.

    When the string route wraps a pulley by more than half a turn, a load can have more than
    one admissible equilibrium (on one cylinder past phi ~ 200 degrees). The answer is then
    still the one reached from the string route at the load, or where its starts fail the first
    that loading from small loads or a pulley's transition branch reaches; the others that these
    reach are in ``sol.alternatives``, with a :class:`MultipleEquilibriaWarning`
    (:func:`capstan_ocp.route_starts.with_alternatives`). :func:`capstan_ocp.solve` applies the
    same rule (docs/limits.md, "Two equilibria at one load").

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
        ``mesh`` every interval is split in two, up to :data:`capstan_ocp.route_ladder.LADDER_LEVELS` times, until two
        successive meshes agree to tol with the same contacts; ``sol.error`` is then their
        differences (:func:`capstan_ocp.route_ladder.to_tolerance`).
    guess : Solution, optional
        A solution at a nearby load (or route) to start from (a cylinder's own result,
        :class:`~capstan_ocp.cylinder_solution.CylinderSolution`, is read as the one-pulley
        route's, :func:`capstan_ocp.as_route.as_route_solution`). Where it leads to no
        admissible equilibrium (a guess from across a transition load), the cold solve follows.
    method : {"auto", "ipopt"}, optional
        ``"auto"`` (default): the default path, as in :func:`capstan_ocp.solve`: the coarsened
        mesh (Newton's method, IPOPT where it fails) then Newton's method on ``mesh`` for a cold
        start, Newton first for every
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
    contact : tuple of {"none", "point", "arc"}, or str, optional
        Force the contact on each pulley instead of selecting it (a str on a one-pulley route):
        that regime alone is solved (:func:`capstan_ocp.route_forced.forced_solve`), and refused
        with :class:`NoEquilibriumError` if a sign condition fails, never replaced by another
        (``exc.refused`` is the inadmissible solution). No alternatives are searched for.
    sign_conditions : {"margins", "nlp"}, optional
        ``"margins"`` (default): each regime is a square system, its sign conditions checked on
        the solution. ``"nlp"``: every NLP at the load is solved by IPOPT with the sign conditions
        as inequality constraints (slower; the independent check of the margins,
        :func:`capstan_ocp.route_regime_solve.chosen_solvers`).
    half : bool, optional
        Solve on the half rod (with ``contact`` and ``sign_conditions`` as on the whole rod): the
        default (None) where the route has one, one frictionless pulley
        (:func:`capstan_ocp.half_rod.half_frame`, the cylinder's ``ell > pi R``), and the whole rod
        elsewhere, or where the half rod's solve does not converge (its refusal stands: no
        admissible symmetric equilibrium, as ``co.solve`` refuses a static scene). The answer describes the whole rod
        (:class:`capstan_ocp.half_rod.HalfRodSolution`, ``stats["rod"] == "half"``) and equals the whole
        rod's to the discretisation's round-off (tests/test_half_rod.py); its alternatives are empty
        (a half rod has no other equilibria than the symmetric ones). ``True`` asks for the half rod
        (a ValueError where the route has none), ``False`` for the whole rod.

    Returns
    -------
    Solution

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
    if sign_conditions not in ("margins", "nlp"):
        raise ValueError(f"sign_conditions must be 'margins' or 'nlp', got {sign_conditions!r}")
    if half is not None and not isinstance(half, bool):
        raise ValueError(f"half must be None (chosen from the route's symmetry), True or False, got {half!r}")
    route, xi, ell, extensible = RouteScene.of(route, xi, ell, extensible)
    kinds = None if contact is None else forced_kinds(contact, route)
    with chosen_solvers(method, sign_conditions):
        return _solve_route(f0, route, xi, ell, extensible, mesh, error, tol, guess, alternatives, stability, kinds,
                            half)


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


def _solve_route(f0, route, xi, ell, extensible, mesh, error, tol, guess, alternatives, stability,
                 kinds=None, half=None) -> Solution:
    """:func:`solve_route` of a checked load and scene, its solvers chosen (:func:`chosen_solvers`);
    ``kinds``: the contacts forced (:func:`capstan_ocp.route_forced.forced_kinds`), or None.

    Its warnings point at the line that called :func:`solve_route` (``stacklevel=3``)."""
    string = check_route(route, xi, ell)
    check_mesh(mesh)
    if isinstance(guess, CylinderSolution):  # the cylinder's answer: the one-pulley route's under its names
        guess = as_route_solution(guess)
    if tol is not None:
        tol = check_finite("tol", tol)
        if not 0 < tol < 1:
            raise ValueError(f"tol must be in (0, 1) (relative accuracy of fl/f0 and the contact arclengths), "
                             f"got {tol}")
    _refuse_below_the_edge(route, f0, xi, ell, extensible)
    sol, failed = _on_the_half_rod(route, f0, xi, ell, extensible, mesh, error, tol, guess, half, kinds)
    if sol is not None:
        pass  # (its error estimate and ladder are the half rod's)
    elif kinds is not None:
        sol = _forced(route, string, kinds, f0, xi, ell, mesh, extensible, guess, tol)
    elif guess is not None and (sol := _from_the_guess(route, guess, f0, xi, ell, mesh, extensible)) is not None:
        sol.stats["steps"] = 0
    else:  # (a guess that leads nowhere is no refusal: the cold solve follows)
        try:
            sol = cold_solve(route, string, f0, xi, ell, mesh, extensible)
        except (ConvergenceError, NoEquilibriumError) as exc:
            why = why_blocked(route, string, ell)
            if why:  # the geometric reason is the sentence; the solver's own joins the detail
                exc.detail = f"{why}; {detail_of(exc)}"
                exc.args = (f"no equilibrium of the route found at f0 = {f0:.4g}: {why}.",)
            raise
        if not alternatives:
            sol.alternatives = ()  # (what a search for the answer itself found on the way)
        elif two_equilibria_possible(route, string) and not sol.stats["start"].startswith(SEARCHED):
            sol = with_alternatives(route, string, sol, xi, ell, mesh, extensible)
    if failed:
        sol.stats["half_rod"] = f"failed, solved on the whole rod: {failed}"
    if sol.stats.get("rod") == "half":
        pass
    elif tol is not None:
        if kinds is None:  # (forced contacts were refined in _forced, and checked there)
            sol = to_tolerance(sol, tol)
    elif error and sol.error is None:
        sol.error = error_estimate(sol)
    elif not error:
        sol.error = None
    if error and tol is None:  # (an alternative may be returned in the answer's place: stability_rule)
        for other in sol.alternatives:
            if other.error is None and other.stats.get("rod") != "half":
                other.error = error_estimate(other)
    reached = sol
    if stability:  # an unstable answer is replaced by a stable alternative, or refused
        from .stability_rule import checked

        sol = checked(sol, stacklevel=3)
    if sol.alternatives and sol is reached:  # (after a swap the StabilityWarning said it)
        other = sol.alternatives[0]
        warnings.warn(MultipleEquilibriaWarning(
            f"a second admissible equilibrium at f0={f0:.6g}: {other.regime}, fl/f0 = {other.ratio:.6g}"
            f"{tested_words(other)} (returned: {found_by(sol.stats.get('start', ''))}, {sol.regime}, "
            f"fl/f0 = {sol.ratio:.6g}; sol.alternatives)"), stacklevel=3)
    for warning in _warnings(route, string, sol):
        warnings.warn(warning, stacklevel=3)
    return sol


def _from_the_guess(route, guess, f0, xi, ell, mesh, extensible) -> Solution | None:
    """The active set from a guess (its contacts and path; warm where it is of the same route):
    Newton's method first, IPOPT if it fails (all IPOPT under ``method="ipopt"``). None where neither
    converges or the contacts found fail (a guess from across a transition load, say): the cold solve
    follows, since a guess is a start, not a claim."""
    warm = guess if guess.route == route else None
    for method in ("newton", "ipopt"):
        try:
            sol = select(route, guess.kinds, f0, xi, ell, mesh, extensible, path_of(guess), warm, method)
            sol.stats["start"] = "the guess"
            return sol
        except ConvergenceError:
            continue
        except NoEquilibriumError:
            return None
    return None


def _forced(route, string, kinds, f0, xi, ell, mesh, extensible, guess, tol) -> Solution:
    """The forced contacts' solution at the load (:func:`capstan_ocp.route_forced.forced_solve`), refined
    to ``tol`` if asked; refused if a sign condition fails (on the mesh asked for, or on the ladder's)."""
    sol = forced_solve(route, string, kinds, f0, xi, ell, mesh, extensible, guess)
    if sol.admissible and tol is not None:
        sol = to_tolerance(sol, tol)  # (its active set may change a contact whose margin fails there)
    if not sol.admissible or sol.kinds != kinds:
        failing = sol.failing if not sol.admissible else [f"the contacts ({', '.join(sol.kinds)})"]
        exc = NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {f0:.4g} with the contacts forced "
                                 f"({', '.join(kinds)}): the rod has {plain_margins(failing)}.",
                                 detail=f"route at f0 = {f0:.6g}: forced kinds {kinds} fail {', '.join(failing)}")
        exc.refused = sol
        raise exc
    return sol


def _on_the_half_rod(route, f0, xi, ell, extensible, mesh, error, tol, guess, half, kinds=None) -> tuple:
    """``(the answer solved on the half rod, None)`` where ``half`` asks for it or leaves it to the
    route's symmetry (:func:`capstan_ocp.half_rod.half_scene`); ``(None, None)`` where the whole rod is
    solved; ``(None, why)`` where the half rod's solve failed to converge and ``half`` is None. A
    refusal on the half rod (:class:`NoEquilibriumError`: no admissible symmetric equilibrium, the
    whole rod's search refusing alike on tests/test_half_rod.py's scene in 2.5 s where the half
    takes 20 ms) is the answer, as the cylinder's static scene has always been refused.

    Raises
    ------
    ValueError
        ``half=True`` on a route with no half rod.
    """
    scene = None if half is False else half_scene(route, f0, xi, ell, extensible)
    if scene is None:
        if half:
            raise ValueError("half=True needs a route with a half rod: one pulley with mu = 0, load lines at an "
                             "angle phi in (0, 2 pi) and ell > pi R (capstan_ocp.half_rod.half_frame); this one "
                             "has none, give half=None or False")
        return None, None
    try:
        return solve_half(route, scene, mesh, error, tol, guess, ipopt_only(), None if kinds is None else kinds[0]), None
    except ConvergenceError as exc:  # (a failed solve proves nothing: the whole rod is tried)
        if half:
            raise
        return None, detail_of(exc)


def _warnings(route: Route, string: StringRoute, sol: Solution) -> list:
    """The answer's StrainWarning (its largest tension past STRAIN_LIMIT, inextensible) and
    UntouchedPulleyWarning (a pulley the string route wraps, :func:`string_kinds`, left untouched)."""
    out = []
    strained = route_strain_warning([sol])
    if strained is not None:
        out.append(strained)
    missed = [i for i in touched_pulleys(route) if sol.kinds[i] == "none"] if "none" in sol.kinds else []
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
    solutions : iterable of Solution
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
    if len(route.pulleys) != 1 or not np.allclose(route.pull0, route.pullL, rtol=0, atol=1e-12):
        return
    q = route.pulleys[0]
    try:
        scene = Scene(f0, q.d, q.mu, xi, ell, math.pi, extensible)
    except ValueError:
        return
    edge = refused_below(scene)
    if edge is not None:
        raise NoEquilibriumError(
            f"no admissible equilibrium of the route at f0 = {f0:.4g}: {edge_sentence(edge)}.",
            detail=f"route at f0 = {f0:.6g}: one pulley (d={q.d:g}, mu={q.mu:g}) with parallel load lines, below "
                   f"the small-load edge of the sliding point branch, f0_e = P_e(mu) xi / ell^2 = {edge:.6g} "
                   f"(capstan_ocp.edges); refused before any solve")
