"""Selecting the regime of one cylinder's scene and locating its transition force.

One regime's solve is :mod:`capstan_ocp.regime_solve`; the continuation stepper is
:mod:`capstan_ocp.continuation`. A sliding load, its regime selected, from cold, with the sign
conditions as margins (under either ``method``), is solved as a one-pulley route
(:func:`_by_the_route_driver`, :func:`capstan_ocp.solve_route`): the route's selection picks the
regime, and its answer is carried to the cylinder's parameters. What follows is the cylinder's
own selection, which serves the static half rod, a forced or warm-started regime and the sign
conditions as NLP constraints, and is asked before a sliding load is refused
(:func:`_by_the_cylinder`).

The cylinder's selector works in one call at any load: the transition force f0*
of the scene is computed directly (one augmented NLP, cached per scene), the
regime on the load's side of f0* is solved first, and its admissibility
margins are checked; if they fail, the other regime is tried. A solution is
returned only if its solver succeeded and every margin holds.

Solvers: IPOPT solves every cold start and the transition problem. A cold
:func:`solve` is solved by IPOPT on the nested mesh of half the intervals and
carried to the mesh asked for by Newton (:func:`_cold_by_steps`); the two
rungs give its error estimate. A warm-started step of the same regime (a continuation
step of a sweep or of :func:`continue_from_transition`, the nested-mesh solve
of an error estimate, a refinement of the ``tol`` ladder) first tries plain
Newton on the same square system (``method="auto"``), accepted only under the
same residual test and margins; otherwise IPOPT takes the step.
``method="ipopt"`` uses IPOPT everywhere.

If the cold start of the regime on the load's side of f0* fails to converge,
that regime's branch is followed from its solution at f0* to the load
(:func:`continue_from_transition`); what it reaches is judged by the margins
as any other solution. That is a way to reach a hard load, not the regime
selection, which stays direct.

Past half a turn (phi > pi) a load can have two admissible equilibria; :func:`solve` returns the
one-pulley route's choice (:func:`capstan_ocp.solve_route`: the string route's at the load first)
and reports the others. (Release 0.8 and earlier returned the cylinder's own loading path's.)
"""
from __future__ import annotations

import math
import time
import warnings
from types import SimpleNamespace

import numpy as np

from .assembler import NEWTON_OPTIONS, Mesh, problem
from .continuation import follow, line_scenes
from .edges import edge_sentence, point_branch_end, refused_below
from .errors import (STRAIN_LIMIT, CapstanError, ConvergenceError, MultipleEquilibriaWarning, NoEquilibriumError,
                     StrainWarning, ToleranceNotReached, UntouchedPulleyWarning, detail_of, plain_margins,
                     strain_warning)
# (STRAIN_LIMIT: the limit of both drivers' StrainWarning, kept importable as solver.STRAIN_LIMIT)
from .guess import transition_guess
from .regime_solve import (DEFAULT_MESH, arc_at_transition, cached_transition, differences, estimate_error,
                           finish_solution, nlp_scalars, solve_regime)
# (the one-regime solve: solve_regime, estimate_error, cached_transition, arc_at_transition, finish_solution,
# nlp_scalars and DEFAULT_MESH live in regime_solve.py; importable from here as before)
from .regimes import regime_for
from . import route_solver  # (route_solver.solve_route looked up at the call: a test's patch of it holds here too)
from .route_starts import LOADING, LOADING_STARTS, SEARCHED, found_by
from .routes import Route
from .scene import METHODS, Scene, check_method
from .solution import Solution
from .stability_rule import checked

__all__ = ["solve", "solve_regime", "transition_force", "estimate_error", "continue_from_transition",
           "arc_at_transition", "cached_transition", "check_method", "finish_solution", "nlp_scalars",
           "DEFAULT_MESH", "METHODS"]

# METHODS (``"auto"``: Newton first on warm steps; ``"ipopt"``: IPOPT everywhere) and check_method
# live in scene.py, the one vocabulary of every entry point; importable from here as before.


class _Stall(ConvergenceError):
    """A continuation that could not reach its load; ``last`` is the last solution on the branch."""

    def __init__(self, message: str, last: Solution | None):
        super().__init__(message)
        self.last = last


def _beyond_a_pole(last: Solution | None, f0: float) -> str | None:
    """Why a branch ends before ``f0`` when fl/f0 runs off to infinity on the way, or None.

    The sliding point branch has a pole: approaching a small load (5.25e-5 at d = 5, mu = 0.35)
    fl/f0 grows without bound, d ln(fl/f0) / d ln f0 from -0.05 at ordinary loads to -73 at
    f0 = 5.3e-5, and past the pole the branch comes back with fl < 0. No admissible equilibrium
    lies beyond it on the branch from f0*. The evidence asked for: at the last point reached,
    fl/f0 > 10 and moving on toward f0 raises ln(fl/f0) at least 10 times as fast as ln f0.
    """
    if last is None or not last.ratio > 10:
        return None
    rate = last.sensitivities()["ratio"]["f0"] * last.f0 / last.ratio  # d ln(fl/f0) / d ln f0
    if np.sign(np.log(f0 / last.f0)) * rate > 10:
        return (f"fl/f0 grows without bound toward the load (fl/f0 = {last.ratio:.4g} at f0 = {last.f0:.6g}, "
                f"d ln(fl/f0)/d ln f0 = {rate:.3g}): the branch from f0* has no admissible equilibrium at f0 = {f0:.6g}")
    return None


def transition_force(d: float, mu: float, xi: float = 1.0 / 12.0, ell: float = 40.0, *, phi: float = math.pi,
                     extensible: bool = False, mesh: Mesh = DEFAULT_MESH, full_output: bool = False,
                     method: str = "auto"):
    """The load f0* at which a point contact turns into an extended arc.

    Computed directly as one augmented problem, solved by IPOPT: the point
    regime with f0 as an unknown and the curvature bound at the contact active,

        kappa(a-) = -1/R,

    which is also where the arc regime's contact length reaches zero.

    Parameters
    ----------
    d, mu, xi, ell : float
        The scene (see :class:`Scene`).
    phi : float, optional
        Angle between the load lines (radians), ``0 < phi < 2 pi``.
    extensible : bool, optional
    mesh : Mesh, optional
    full_output : bool, optional
        Also return the point solution at f0*, with its error estimate
        (``error["f0"]`` is that of f0* itself, relative; see
        :func:`estimate_error`). Its ``sensitivities()["f0"]`` are the
        derivatives of f0* with respect to d, mu, xi, ell and phi.
    method : {"auto", "ipopt"}, optional
        Solver of the error estimate's warm step (the transition problem itself is IPOPT's).

    Returns
    -------
    f0_star : float
    solution : Solution
        Only if ``full_output``.

    Raises
    ------
    ValueError
        On a bad parameter.
    CapstanError
        If the augmented problem does not converge or its solution is inadmissible.
    """
    check_method(method)
    scene = Scene(1.0, d, mu, xi, ell, phi, extensible)  # validate the parameters
    sol = cached_transition(scene.key, mesh, "ipopt")
    bad = [k for k in sol.violations() if k != "curvature_a"]
    if bad:
        raise NoEquilibriumError(f"no admissible point contact at the transition force f0* = {sol.f0:.4g} (d = {d:g}, "
                                 f"mu = {mu:g}): the rod there has {plain_margins(bad)}.",
                                 detail=f"the point regime at f0*={sol.f0:.6g} violates {', '.join(bad)}")
    if full_output and (sol.error is None or np.isinf(sol.error["f0"])):
        estimate_error(sol, method)  # once: the solution is cached with its estimate
    return (sol.f0, sol) if full_output else sol.f0


#: The mesh of the transition problem that orders the regimes in :func:`solve` (f0* to ~5e-6).
SELECT_MESH = Mesh(4, 8)


def _selection_f0_star(scene: Scene) -> float | None:
    """f0* to order the regimes: on a coarse mesh, and on the default one within 1e-4 of it.

    The order only says which regime is tried first (the margins of each
    solution decide), so f0* from the coarse transition problem (accurate to
    ~5e-6, tests/test_selection.py) orders every load but those next to f0*,
    for which the default mesh's f0* decides (there both regimes are
    admissible and the point contact is the answer up to f0*). The raw
    transition solution serves even if its other margins fail (arms that
    cross at f0*): it still separates the two regimes.
    """
    try:
        f_star = cached_transition(scene.key, SELECT_MESH, "ipopt").f0
        if abs(scene.f0 / f_star - 1) < 1e-4:
            f_star = cached_transition(scene.key, DEFAULT_MESH, "ipopt").f0
        return f_star
    except CapstanError:
        return None


def solve(f0: float, d: float, mu: float, xi: float = 1.0 / 12.0, ell: float = 40.0, *, phi: float = math.pi,
          extensible: bool = False, mesh: Mesh = DEFAULT_MESH, guess: Solution | None = None,
          contact: str | None = None, error: bool = True, tol: float | None = None, method: str = "auto",
          sign_conditions: str = "margins", stability: bool = True, alternatives: bool = True) -> Solution:
    """The admissible equilibrium of an elastica wrapped on a cylinder at one load.

    Solves Section 4 of Grandgeorge, Sano & Reis (2022): a planar rod of
    bending stiffness ``xi`` (units: H, EA) wrapped on a cylinder whose
    contact circle has radius ``R = (1 + d)/2``, with a load f0 at ``s = 0``
    pulling along ``e0`` and, at ``s = ell``, the driving force fl along ``eL``
    that keeps ``r(0).e0 = r(ell).eL`` while the rod slides (``mu > 0``); the two
    load lines meet at the angle ``phi`` (pi: both straight down, the paper).
    ``mu = 0`` is the static scene ``fl = f0``, solved on half a rod. The
    contact is a single point below the transition force f0* and an arc above it.

    A sliding load (with ``contact``, ``guess`` and ``sign_conditions`` left alone) is solved as a one-pulley route (:func:`capstan_ocp.solve_route`,
    carried to the cylinder's parameters); the cylinder's own selection serves the other
    calls, and is asked before a load is refused. Past half a turn (phi > pi) a load can have
    more than one admissible equilibrium; the rule is the route's (docs/limits.md, "Two
    equilibria at one load"): the one reached from the string route at the load, else the first
    that loading from small loads or the branch through f0* reaches, the others in
    ``sol.alternatives`` with a :class:`MultipleEquilibriaWarning`.

    Parameters
    ----------
    f0 : float
        Loading force, ``f0 > 0``.
    d : float
        Cylinder diameter over rod thickness, ``d > 0``.
    mu : float
        Friction coefficient, ``mu >= 0``.
    xi : float, optional
        Bending stiffness ``I / (A H^2)``, ``xi > 0`` (default 1/12, a rectangle).
    ell : float, optional
        Rod length, ``ell > pi (1 + d) / 2`` (default 40, the paper's rod: the one length rule of
        every entry point, :func:`capstan_ocp.routes.default_length`, for one pulley).
    phi : float, optional
        Wrap angle of the load lines (radians), ``0 < phi < 2 pi`` (default pi).
    extensible : bool, optional
        An extensible rod (strain n1; see :mod:`capstan_ocp.phases`).
    mesh : Mesh, optional
        Intervals per phase and collocation degree (ignored with ``tol``).
    guess : Solution, optional
        A neighbouring solution to warm-start from.
    contact : {"point", "arc"}, optional
        Force one regime instead of selecting it; its admissibility is still checked.
    error : bool, optional
        Estimate the error (default): ``sol.error``, the difference to the solution
        on the nested coarser mesh (:func:`estimate_error`): the IPOPT rung of a cold
        solve (:func:`_cold_by_steps`), or a second solve after a warm one. ``False``
        skips it.
    tol : float, optional
        Accuracy wanted in fl/f0 and the contact arclengths (relative), in
        (0, 1): the mesh is refined from 4 + 8 intervals, every interval split
        in two each time, until the difference between two successive meshes
        is below tol; ``sol.error`` is that difference.
    method : {"auto", "ipopt"}, optional
        ``"auto"`` (default): IPOPT for the cold start on the nested coarser mesh,
        Newton first for every warm step (the mesh asked for, the error estimate,
        the ladder, continuation); ``"ipopt"``: IPOPT for all, on the mesh asked for.
    sign_conditions : {"margins", "nlp"}, optional
        ``"margins"`` (default): each regime is a square system and its sign
        conditions are checked on the solution. ``"nlp"``: they are inequality
        constraints of the regime's NLP, solved by IPOPT (slower; README).
    stability : bool, optional
        Test the answer's stability where an instability is possible (default; docs/stability.md,
        "The rule"): an unstable answer is replaced by a stable alternative, with a
        :class:`StabilityWarning`, or refused with :class:`UnstableEquilibriumError`; a free span in
        compression gives a :class:`CompressionWarning`. False returns the selection's answer
        untested (``sol.stable`` still tests it on request).
    alternatives : bool, optional
        Past half a turn, also look for the other admissible equilibria at the load (default, as
        :func:`capstan_ocp.solve_route`): ``sol.alternatives``, and a stable one to return in
        place of an unstable answer. False skips the route's search for them and returns no
        alternatives; the answer is still the selection's.

    Returns
    -------
    Solution
        With ``regime``, ``fl``, ``ratio``, contact geometry ``s_a`` or
        ``s_b, s_c, wrap``, concentrated forces, the ``profile``, the
        admissibility ``margins``, ``error`` and ``stats``.

    Raises
    ------
    ValueError
        On a parameter outside its range.
    NoEquilibriumError
        If neither the one-pulley route's solve nor the cylinder's own regimes give an
        admissible equilibrium at this load. ``str(exc)`` is one sentence naming the edge of
        the model (or the violated conditions in words), ``exc.detail`` the failing margins and
        the statuses of the solves. A load below the small-load edge of the sliding point branch
        (phi = pi, :mod:`capstan_ocp.edges`) is refused before any solve.
        :class:`UnstableEquilibriumError`, its subclass, when every one found is unstable
        (tested where an instability is possible: a free span in compression, or phi > pi;
        docs/stability.md, "The rule").
    ConvergenceError
        If no regime converged (IPOPT failed on each), or ``tol`` is not reached.

    Examples
    --------
    >>> import math
    >>> import capstan_ocp as co
    >>> sol = co.solve(0.02, 5.0, 0.35)
    >>> sol.regime, round(sol.s_b, 2), round(sol.s_c, 2)
    ('arc', 17.4, 23.52)
    >>> round(co.solve(0.02, 5.0, 0.35, phi=math.pi / 2).ratio, 4)
    1.5056
    """
    scene = Scene(f0, d, mu, xi, ell, phi, extensible)
    check_method(method)  # not "newton": IPOPT solves the load itself
    if sign_conditions not in ("margins", "nlp"):
        raise ValueError(f"sign_conditions must be 'margins' or 'nlp', got {sign_conditions!r}")
    if tol is not None:
        tol = float(tol)
        if not 0 < tol < 1:
            raise ValueError(f"tol must be in (0, 1), got {tol}")
    if contact is not None and contact not in ("point", "arc"):
        raise ValueError(f"contact must be 'point' or 'arc', got {contact!r}")
    _refuse_below_the_edge(scene)
    route_failure = None
    if _as_a_route(scene, contact, guess, method, sign_conditions):
        found, route_failure = _by_the_route_driver(scene, mesh, error, tol, method, alternatives)
        if found is not None:
            return _warned(_kept(found, alternatives), stability)
    sol = _by_the_cylinder(scene, mesh, guess, contact, error, tol, method, sign_conditions, route_failure)
    if route_failure is not None:  # the route refused what the cylinder's own starts found
        sol.stats["route_failure"] = detail_of(route_failure)
    return _warned(_kept(sol, alternatives), stability)


def _kept(sol: Solution, alternatives: bool) -> Solution:
    """The answer, without the other equilibria the selection met on its way if none were asked for
    (as :func:`capstan_ocp.solve_route` with ``alternatives=False``)."""
    if not alternatives:
        sol.alternatives = ()
    return sol


def _as_a_route(scene: Scene, contact, guess, method: str, sign_conditions: str) -> bool:
    """Whether :func:`solve` solves the scene as a one-pulley route: a sliding scene, the regime
    selected (no ``contact``), from cold (no ``guess``), with the sign conditions as margins, under
    either ``method`` (``"ipopt"``: the route's solves all by IPOPT, the independent check of the
    default path).

    The other calls solve one cylinder's regimes in :func:`_by_the_cylinder`: the static scene
    (half a rod, which only a lone cylinder has), a regime forced or warm-started, the sign
    conditions as NLP constraints.
    """
    return not scene.static and contact is None and guess is None and sign_conditions == "margins"


def _by_the_cylinder(scene: Scene, mesh: Mesh, guess, contact, error: bool, tol, method: str, sign_conditions: str,
                     route_failure: CapstanError | None) -> Solution:
    """:func:`solve` by the cylinder's own selection: the regime on the load's side of f0* first.

    ``route_failure`` is what the one-pulley route's solve raised when it was tried first
    (:func:`_as_a_route`); it joins the reasons of a refusal. Otherwise a sliding load
    is solved as a route before it is refused (:func:`_by_the_route_driver`).
    """
    if contact is not None:
        order = [contact]
        # A forced arc below f0* is refused without following its branch (_edge_of says why).
        f_star = _selection_f0_star(scene) if contact == "arc" else None
    else:
        f_star = _selection_f0_star(scene)
        order = ["point", "arc"] if (f_star is None or scene.f0 <= f_star) else ["arc", "point"]
    reasons, converged, refused = [], False, {}

    def attempt(kind, g):
        if tol is not None:
            return _refine_to(scene, kind, tol, g, mesh.degree, method, sign_conditions)
        if g is None and method == "auto" and sign_conditions == "margins":
            return _cold_by_steps(scene, kind, mesh, error)
        return solve_regime(scene, kind, mesh=mesh, guess=g, method="ipopt", sign_conditions=sign_conditions)

    shrinks = (contact == "arc" and guess is None and f_star is not None and scene.f0 < f_star
               and scene.phi <= math.pi and _arc_shrinks_below(scene))
    if shrinks:
        order = []  # no cold start: the arc branch from f0* has a negative wrap below it (_edge_of)
        reasons.append(f"arc: below f0*={f_star:.6g}, where the arc branch from f0* has a negative wrap")
    for kind in order:
        g = guess if (guess is not None and guess.regime == kind) else None
        try:
            try:
                sol = attempt(kind, g)
            except ConvergenceError:
                if kind != order[0] or (contact == "arc" and f_star is not None and scene.f0 < f_star):
                    raise
                # A cold start can miss a far-off point of the branch: reach the load along the
                # branch, from f0*. Only for the regime on the load's side of f0*: the other one is
                # inadmissible there. If the branch runs off to infinity before the load (the pole
                # of the point branch at small loads), that is the answer: no equilibrium there.
                try:
                    g = continue_from_transition(scene, kind, mesh if tol is None else DEFAULT_MESH, method=method)
                except _Stall as stall:
                    pole = _beyond_a_pole(stall.last, scene.f0)
                    if pole is None:
                        raise
                    reasons.append(f"{kind}: {pole}")
                    converged = True
                    continue
                sol = attempt(kind, g)
        except ToleranceNotReached:
            raise  # the load's regime converged; only the accuracy asked for is out of reach
        except CapstanError as exc:
            reasons.append(f"{kind}: {detail_of(exc)}")
            continue
        converged = True
        if sol.admissible:
            return _returned(sol, error and tol is None, method)
        refused[kind] = sol
        reasons.append(f"{kind}: violates " + ", ".join(f"{k}={sol.margins[k]:.3g}" for k in sol.violations()))
    if scene.phi > math.pi and converged and guess is None and contact is None and tol is None:
        reached = _by_the_loading_path(scene, mesh, method)  # the last start of the rule's second way
        if reached is not None:
            return _returned(reached, error, method)
    if route_failure is None and not scene.static and contact is None and sign_conditions == "margins" \
            and guess is None:
        found, route_failure = _by_the_route_driver(scene, mesh, error, tol, method)
        if found is not None:
            return found
    if route_failure is not None:
        reasons.append(f"the one-pulley route's solve: {detail_of(route_failure)}")
        converged = converged or isinstance(route_failure, NoEquilibriumError)
    if contact is not None and f_star is None:
        f_star = _selection_f0_star(scene)  # (cached) to say on which side of f0* a forced regime was
    edge = _edge_of(scene, refused, reasons, f_star, contact, shrinks)
    if edge is None and contact is None and guess is None and tol is None and scene.mu > MU_FROM:
        reached = _by_continuation_in_mu(scene, mesh, method)  # no edge known: the starts may have missed it
        if reached is not None:
            return _returned(reached, error, method)
        reasons.append(f"continuation in mu from {MU_FROM:g}: ends before mu={scene.mu:g} or is refused there")
    raise _refusal(scene, refused, reasons, edge, converged or edge is not None, contact)


def _refusal(scene: Scene, refused: dict, reasons: list, edge: str | None, converged: bool,
             contact: str | None = None) -> CapstanError:
    """The exception of a refusal: one sentence, and the reasons as its detail.

    ``converged``: some start reached a solution (refused by its margins) or the edge is known:
    :class:`NoEquilibriumError`, naming ``edge`` (from :func:`_edge_of`) or else the violated
    conditions of the ``refused`` solutions in words. Otherwise no start converged, which proves
    nothing: :class:`ConvergenceError`. A sweep can word its refusals the same way.
    """
    where = f"at f0={scene.f0:.6g} (d={scene.d:g}, mu={scene.mu:g}, phi={scene.phi:.6g}): "
    # Inadmissible solutions of these starts do not prove that there is no equilibrium: the route
    # driver's starts are tried before a refusal. Failed solves prove nothing.
    if converged:
        violated = [k for sol in refused.values() for k in sol.violations()]
        why = edge or (f"every solution found has {plain_margins(violated)}" if violated
                       else "no start reaches an admissible one")
        return NoEquilibriumError(f"no admissible {_kind_words(contact)}equilibrium at {_scene_words(scene)}: {why}.",
                                  detail="no admissible equilibrium " + where + "; ".join(reasons))
    forced = f", the {contact} contact forced" if contact else ""
    return ConvergenceError(f"no start converged at {_scene_words(scene)}{forced}: whether an equilibrium exists "
                            f"there is not known.", detail="no regime converged " + where + "; ".join(reasons))


def _by_the_route_driver(scene: Scene, mesh: Mesh, error: bool, tol: float | None, method: str,
                         alternatives: bool = True) -> tuple:
    """The scene solved as a one-pulley route (:func:`capstan_ocp.solve_route`): ``(solution, None)``,
    or ``(None, the route solver's exception)``.

    The route's selection (the string route's active set, the branches from the transition
    load) picks the regime; its answer is carried to the cylinder's parameters (tilts) by
    Newton's method on the same discrete equations, which takes no iteration
    (:func:`_from_route`). A cold solve's two rungs (IPOPT on the coarsened mesh, Newton on
    ``mesh``, each graded from the path it starts from) are the pair of the error estimate, as
    in :func:`_cold_by_steps`: ``error[q] = |q(mesh) / q(mesh/2) - 1|`` for fl/f0 and each
    contact arclength.
    """
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        # solve words its own warnings (_warned)
        warnings.simplefilter("ignore", (MultipleEquilibriaWarning, StrainWarning, UntouchedPulleyWarning))
        try:
            found = route_solver.solve_route(scene.f0, Route.single(scene.d, scene.mu, scene.phi), scene.xi,
                                             scene.ell, extensible=scene.extensible, mesh=mesh, error=False,
                                             method=method, stability=False, alternatives=alternatives)
            sol = _from_route(found, scene)
            others = [_from_route(a, scene) for a in found.alternatives]
            coarse = None if found.coarse is None else _rung_scalars(found.coarse)
        except CapstanError as exc:
            return None, exc
    solve_time = time.perf_counter() - t0
    if not sol.admissible:
        return None, NoEquilibriumError(f"its answer violates {', '.join(sol.violations())} here")
    sol.alternatives = tuple(a for a in others if a.admissible)
    start = found.stats.get("start", "string route")
    keep = ("status", "iterations", "residual", "method", "polished", "cold_status", "cold_iterations", "cold_mesh",
            "rounds", "steps", "start")
    sol.stats.update({k: found.stats[k] for k in keep if k in found.stats}, solve_time=solve_time,
                     wall_time=time.perf_counter() - t0)
    cold_mesh = sol.stats.pop("cold_mesh", None)
    if cold_mesh is None:  # reached by continuation from a search's start (route_starts._searched)
        sol.stats["cold_start"] = f"the one-pulley route's solve ({start})"
    else:
        fine = "ipopt" if method == "ipopt" else "newton"
        then = f", then {fine} on {mesh}" if cold_mesh != mesh else ""
        sol.stats["cold_start"] = (f"ipopt on {cold_mesh} ({found.stats['cold_iterations']} iterations){then} "
                                   f"(the one-pulley route's start: {start})")
    if tol is not None:
        return _returned(_refine_to(scene, sol.regime, tol, sol, mesh.degree, method), False, method), None
    if error and coarse is not None:
        sol.error = differences(sol, coarse)
        sol.stats.update(error_time=0.0, error_method=f"compared with {found.coarse.mesh} (the cold start's rung)")
    return _returned(sol, error, method), None


def _rung_scalars(coarse) -> SimpleNamespace:
    """What :func:`capstan_ocp.regime_solve.differences` reads of the one-pulley route's coarse rung: fl/f0, the
    contact arclengths (None where the regime has none) and the wrap.

    They are the cylinder's numbers without carrying the rung over (:func:`_from_route`, which
    builds the cylinder's NLP on the coarse mesh for nothing else): the same unknowns and the
    same expressions (arclengths ``S0 + s0``, ``S0 + s0 + L``) give the same floats, and the
    ratio is fl/f0 of the same two unknowns.
    """
    c = coarse.contacts[0]

    def opt(v):
        return None if math.isnan(v) else v

    return SimpleNamespace(ratio=coarse.ratio, f0=coarse.f0, s_a=opt(c.s_a), s_b=opt(c.s_b), s_c=opt(c.s_c),
                           wrap=c.wrap)


def _from_route(found, scene: Scene) -> Solution:
    """A one-pulley route's solution as the cylinder's: the same unknowns renamed, and Newton's
    method on the cylinder's NLP (its parameters the tilts, not pull vectors) from them.

    The discrete equations are the same, so the route's answer already has the cylinder's
    residual ``max |G| <= abstol``: the test that Newton makes before its first step. It is made
    here on the output function alone, and the Newton solver (a Jacobian and its factorisation)
    is built only if it fails.

    Raises
    ------
    ConvergenceError
        If Newton does not converge (it takes no iteration: the discrete equations are the same).
    """
    regime = regime_for(found.kinds[0], scene.static)
    prob = problem(regime.name, found.mesh, False, scene.extensible)
    # The two regimes are generated alike (route_regime): their phases and joints match in order.
    mine = found.nlp_regime
    names = {a.name: b.name for a, b in zip(mine.phases + mine.joints, regime.phases + regime.joints)}

    def renamed(key):
        head, dot, tail = key.partition(".")
        return names.get(head, head) + dot + tail

    tilts = (scene.tilt, scene.tilt)
    params = prob.parameters(nlp_scalars(scene, tilts, found.cut), found.widths)
    w0 = prob.unknowns.pack({renamed(k): v for k, v in found.values.items()}, prob.scale_vector(params))

    values = prob.evaluate(w0, params)
    resid = float(values["residual"][0])
    if resid <= NEWTON_OPTIONS["abstol"] and np.all(np.isfinite(w0)):
        # Newton's own first test (max |G| <= abstol) stops here with w0 unchanged: its
        # solver need not be built (half the build of this problem, bench/first_solve.md).
        stats = {"status": "converged_abstol", "iterations": 0, "residual": resid, "method": "newton"}
        return finish_solution(prob, scene, w0, params, found.sigma, found.widths, stats, tilts, values)
    w, stats, values = prob.solve(params, w0, "newton")
    return finish_solution(prob, scene, w, params, found.sigma, found.widths, stats, tilts, values)


def _cold_by_steps(scene: Scene, kind: str, mesh: Mesh, error: bool) -> Solution:
    """A cold solve: IPOPT on the nested mesh of half the intervals, then Newton on ``mesh``.

    IPOPT is the solver of the cold start (from the elastica-tail guess of
    :mod:`capstan_ocp.guess`), on the nested coarser mesh (:meth:`Mesh.coarsened`: 8 + 16
    intervals for the default mesh), where each of its iterations costs half as much.
    Newton's method on the square system of ``mesh`` takes that answer, resampled, to the
    accuracy asked for. Newton's answer is accepted only under IPOPT's own residual test and
    only if it is admissible (:func:`solve_regime`, ``method="auto"``); otherwise IPOPT solves
    on ``mesh`` from the coarse answer, or from the cold guess if the coarse solve failed.

    The two rungs are the nested pair of the error estimate (:func:`estimate_error`), which
    thus costs no solve of its own: ``error[q] = |q(mesh) / q(mesh/2) - 1|`` as before, the
    coarse rung being solved from the cold guess instead of from the fine answer (each mesh
    graded from the arm lengths of the solution it starts from).

    ``sol.stats["cold_start"]`` says how the start was made; ``"cold_status"`` and
    ``"cold_iterations"`` are IPOPT's return status and iterations on the coarse mesh, and
    ``"status"``, ``"iterations"`` and ``"method"`` those of the final solve.
    """
    if min(mesh.arm, mesh.arc) < 2:
        sol = solve_regime(scene, kind, mesh=mesh, method="ipopt", error=error)
        sol.stats.update(cold_start=f"ipopt on {mesh}", cold_status=sol.stats["status"], cold_iterations=0)
        return sol
    coarse_mesh = mesh.coarsened()
    t0 = time.perf_counter()
    try:
        coarse = solve_regime(scene, kind, mesh=coarse_mesh, method="ipopt")
    except ConvergenceError:
        sol = solve_regime(scene, kind, mesh=mesh, method="ipopt", error=error)
        sol.stats.update(cold_start=f"ipopt on {mesh} (ipopt failed on {coarse_mesh})",
                         cold_status=sol.stats["status"], cold_iterations=0)
        return sol
    sol = solve_regime(scene, kind, mesh=mesh, guess=coarse, method="auto")
    sol.stats.update(cold_start=f"ipopt on {coarse_mesh} ({coarse.stats['iterations']} iterations), "
                                f"then {sol.stats['method']} on {mesh}",
                     cold_status=coarse.stats["status"], cold_iterations=coarse.stats["iterations"],
                     wall_time=time.perf_counter() - t0)
    if error:
        sol.error = differences(sol, coarse)
        sol.stats.update(error_time=0.0, error_method=f"compared with {coarse_mesh} (the cold start's rung)")
    return sol


def _returned(sol: Solution, error: bool, method: str) -> Solution:
    """An admissible solution on its way out of :func:`solve`: its error estimate."""
    if error and sol.error is None:  # (a cold solve's two rungs already gave it)
        estimate_error(sol, method)
    return sol


def _warned(sol: Solution, stability: bool = True) -> Solution:
    """The warnings of :func:`solve`'s answer, pointing at the line that called solve; an unstable
    answer is replaced by a stable alternative or refused (:func:`capstan_ocp.stability.checked`)."""
    reached = sol
    if stability:
        sol = checked(sol, stacklevel=3)
    if sol.alternatives and sol is reached:  # (after a swap the StabilityWarning said it)
        other = sol.alternatives[0]
        warnings.warn(MultipleEquilibriaWarning(
            f"a second admissible equilibrium at f0={sol.f0:.6g}: {other.regime}, fl/f0 = {other.ratio:.6g} "
            f"(returned: {found_by(sol.stats.get('start', ''))}, fl/f0 = {sol.ratio:.6g}; sol.alternatives)"),
            stacklevel=3)
    strained = strain_warning(max(sol.f0, sol.fl), sol.scene.extensible)
    if strained is not None:
        warnings.warn(strained, stacklevel=3)
    return sol


def _by_the_loading_path(scene: Scene, mesh: Mesh, method: str) -> Solution | None:
    """The load's equilibrium reached by loading from small loads with the cylinder's own starts, or None.

    A start of last resort past half a turn, where the one-pulley route's starts (the string
    route's at the load, its loading path, the branch through f0*) and the cylinder's cold starts
    at the load find no admissible equilibrium. The path is a continuation in f0
    (:func:`capstan_ocp.continuation.follow`, as a sweep) from the first of
    :data:`capstan_ocp.route_starts.LOADING_STARTS` times the long-arm f0* at which the cylinder's
    cold solve is admissible; the route's loading path starts from the string route there, and
    the two can reach different equilibria (docs/limits.md, "Two equilibria at one load"). On
    3 of the 62 recorded loads past half a turn only this path reaches one (at d = 1, mu = 1,
    phi = 300 degrees, f0 = 3 f0* and f0 = 0.01; at d = 5, mu = 2, phi = 250 degrees, f0 = 0.9 f0*).
    """
    for k in LOADING_STARTS:
        start = k * transition_guess(scene)
        if start >= scene.f0:
            return None
        loads = np.geomspace(start, scene.f0, max(2, int(np.ceil(np.log(scene.f0 / start) / 0.25)) + 1))
        kw = {name: getattr(scene, name) for name in ("xi", "ell", "phi", "extensible")}
        path = _followed(loads, "f0", dict(d=scene.d, mu=scene.mu, **kw), mesh, method)
        if path[0] is None:
            continue  # no admissible equilibrium there (below the pole): start higher
        reached = path[-1]
        if reached is not None:
            reached.stats["start"] = f"{SEARCHED}{LOADING} f0 = {start:.4g} (the cylinder's starts)"
        return reached  # (None: the path ends before the load, a fold)
    return None


#: Friction from which :func:`_by_continuation_in_mu` starts, and its largest step (a factor in mu).
MU_FROM, MU_STEP = 1.0, 1.25


def _by_continuation_in_mu(scene: Scene, mesh: Mesh, method: str) -> Solution | None:
    """The load's equilibrium reached by continuation in mu from :data:`MU_FROM`, or None.

    The last start before a refusal that names no edge. At large mu the cold starts' guesses are
    far off (the string route's tension grows as ``exp(mu phi)``, 1e68 at mu = 50, where IPOPT
    diverges at once), yet the equilibrium can be there: at d = 5, f0 = 0.02 the arc followed from
    mu = 0.35 to 50 keeps every margin (fl/f0 = 610.69; the rod's tension is then 12 EA, far past
    the inextensible model's strains). A continuation in mu (:func:`capstan_ocp.continuation.follow`,
    the stepper of :func:`capstan_ocp.sweep`), in geometric steps of at most :data:`MU_STEP`,
    reaches it; its answer is judged by the margins as any other.
    """
    n = max(2, int(np.ceil(np.log(scene.mu / MU_FROM) / np.log(MU_STEP))) + 1)
    kw = {name: getattr(scene, name) for name in ("xi", "ell", "phi", "extensible")}
    path = _followed(np.geomspace(MU_FROM, scene.mu, n), "mu", dict(f0=scene.f0, d=scene.d, **kw), mesh, method)
    reached = path[-1]
    if reached is None or not reached.admissible:
        return None
    reached.stats["cold_start"] = f"continuation in mu from {MU_FROM:g} ({n} steps)"
    return reached


def _followed(values, vary: str, fixed: dict, mesh: Mesh, method: str) -> list:
    """The solutions along a line of scenes by continuation (:func:`capstan_ocp.continuation.follow`,
    the stepper of :func:`capstan_ocp.sweep`, without its error estimates and with the
    continuation's own reasons): None where it found no admissible equilibrium."""
    vals, scenes = line_scenes(values, vary, fixed)
    return follow(vary, vals, scenes, mesh=mesh, error=False, method=method).sols


def _scene_words(scene: Scene) -> str:
    """The load and the scene of a refusal, short: ``f0 = 1e-05 (d = 5, mu = 0.35)``, phi if not pi."""
    phi = "" if abs(scene.phi - math.pi) < 1e-12 else f", phi = {math.degrees(scene.phi):.4g} deg"
    return f"f0 = {scene.f0:.6g} (d = {scene.d:g}, mu = {scene.mu:g}{phi})"


def _kind_words(contact: str | None) -> str:
    return {"point": "point-contact ", "arc": "arc-contact "}.get(contact, "")


def _refuse_below_the_edge(scene: Scene) -> None:
    """Refuse, before any solve, a load below the small-load edge of the model (:mod:`capstan_ocp.edges`).

    Below ``f0_e = P_e(mu) xi / ell^2`` (phi = pi) the sliding point branch from f0* has passed the
    driving end, and the load is below f0*, where the arc's wrap is negative: no regime has an
    admissible equilibrium. Only loads below :data:`capstan_ocp.edges.EDGE_SHARE` of the edge are
    refused here; those nearer it are left to the search.

    Raises
    ------
    NoEquilibriumError
        If ``scene.f0`` is below that share of the edge.
    """
    edge = refused_below(scene)
    if edge is not None:
        P = edge * (scene.ell * (1 + scene.f0 * scene.extensible)) ** 2 / scene.xi
        raise NoEquilibriumError(
            f"no admissible equilibrium at {_scene_words(scene)}: {edge_sentence(edge)}.",
            detail=f"no admissible equilibrium at f0={scene.f0:.6g} (d={scene.d:g}, mu={scene.mu:g}, "
                   f"phi={scene.phi:.6g}): below the small-load edge of the sliding point branch, f0_e = P_e(mu) "
                   f"xi / ell^2 = {P:.8g} * {scene.xi:.6g} / {scene.ell:.6g}^2 = {edge:.6g} (capstan_ocp.edges), "
                   f"where the contact reaches s = ell; refused before any solve")


def _edge_of(scene: Scene, refused: dict, reasons: list, f_star: float | None, contact: str | None = None,
             shrinks: bool = False) -> str | None:
    """Which edge of the model a refusal is, in words, from the solutions the margins refused and
    the reasons of the solves that failed; None if none is known.

    * a forced arc below f0* (``shrinks``): at f0* the arc of zero length is the point contact
      with its curvature bound active, and the arc branch's wrap grows with the load through zero
      there (:func:`_arc_shrinks_below`), so below f0* its contact would have a negative length;
    * a forced point contact above f0*: its curvature ``R kappa(a-) + 1`` falls through zero at
      f0*, so above it the arm would enter the cylinder;
    * below the small-load edge of the point branch (:mod:`capstan_ocp.edges`), or its pole
      ("grows without bound");
    * arms that cross, where every refused solution touches itself.
    """
    violated = {k for sol in refused.values() for k in sol.violations()}
    star = f"f0* = {f_star:.4g}" if f_star is not None else "f0*"
    if shrinks:
        return f"below {star} an arc contact would have a negative length (it shrinks to a point at f0*)"
    if "point" in refused and set(refused["point"].violations()) <= {"curvature_a", "clearance"} and len(refused) == 1:
        return f"above {star} a point contact would penetrate the cylinder"
    if not scene.static and abs(scene.phi - math.pi) < 1e-12 and (f_star is None or scene.f0 < f_star):
        edge = point_branch_end(float(scene.mu)) * scene.xi / scene.ell ** 2
        if scene.f0 < edge:
            return edge_sentence(edge)
    if any("grows without bound" in r for r in reasons) or (
            f_star is not None and scene.f0 < f_star and "point" in refused
            and {"lambda_a", "length_arm0", "length_arm1"} & set(refused["point"].violations())):
        return "the load is below the pole of the sliding point branch, where fl/f0 grows without bound"
    if "self_contact" in violated and all("self_contact" in sol.violations() for sol in refused.values()):
        where = " (its arms cross below the cylinder)" if scene.phi > math.pi else ""
        return f"the rod would touch itself{where}, and self-contact is not modelled"
    return None


def _arc_shrinks_below(scene: Scene) -> bool:
    """Whether the arc branch through f0* has a negative wrap just below it: the arc solved at
    ``f0* (1 - 1e-3)`` from the arc of zero length at f0* (:func:`arc_at_transition`), one warm solve
    on the mesh of the f0* that orders the regimes (:data:`SELECT_MESH`).

    At f0* the wrap is zero; a negative wrap just below says that the branch's wrap grows with the
    load through zero there, so that below f0* the arc contact would have a negative length.
    """
    try:
        at_star = cached_transition(scene.key, SELECT_MESH, "ipopt")  # (cached: the f0* that orders the regimes)
        below = solve_regime(scene.with_f0(at_star.f0 * (1 - 1e-3)), "arc", mesh=SELECT_MESH,
                             guess=arc_at_transition(at_star), method="auto")
    except CapstanError:
        return False
    return below.wrap < 0


def continue_from_transition(scene: Scene, contact: str, mesh: Mesh = DEFAULT_MESH, *, max_steps: int = 200,
                             method: str = "auto", max_step: float = 0.25) -> Solution:
    """A regime's solution at ``scene.f0``, reached by continuation in f0 from f0*.

    The fallback of :func:`solve` when a cold start fails. The point branch
    starts from the transition solution, the arc branch from the arc of zero
    length there; steps are geometric in f0, at most ``max_step`` in log f0,
    grown by 1.5 after a success and halved after a failure or after a step
    that moved fl/f0 by more than 10% or the wrap by more than 0.2 rad (there a
    Newton step can land on a neighbouring root, e.g. one whose driving arm
    curves back near the large-load edge). The result may be inadmissible:
    continuation reaches the branch, the margins judge it.

    Raises
    ------
    ConvergenceError
        If the steps shrink below a factor 1 + 1e-6 or ``max_steps`` is reached.
    """
    # The transition solution is only the branch's starting point here: its own margins (e.g. arms
    # that cross at f0*) do not matter, the margins of what the continuation reaches do.
    at_star = cached_transition(scene.key, mesh, "ipopt")
    f_star = at_star.f0
    prev = at_star if contact == "point" else arc_at_transition(at_star)
    f, step = f_star, 0.25 * np.sign(np.log(scene.f0 / f_star))  # in log f0
    for _ in range(max_steps):
        if f == scene.f0:
            return prev
        f_next = scene.f0 if abs(np.log(scene.f0 / f)) <= abs(step) else f * np.exp(step)
        try:
            new = solve_regime(scene.with_f0(f_next), contact, mesh=mesh, guess=prev, method=method)
            if abs(new.ratio / prev.ratio - 1) > 0.1 or abs(new.wrap - prev.wrap) > 0.2:
                raise ConvergenceError("step left the branch")
            prev, f = new, f_next
            step = np.sign(step) * min(1.5 * abs(step), max_step)
        except ConvergenceError:
            step *= 0.5
            if abs(step) < 1e-6:
                break
    raise _Stall(f"{contact}: continuation from f0*={f_star:.6g} stalled at f0={f:.6g} "
                 f"(the branch ends or turns there, or every step leaves it)", prev if f != f_star else None)


#: The first mesh of the accuracy ladder of ``solve(..., tol=...)`` and its number of levels.
LADDER_START, LADDER_LEVELS = Mesh(4, 8), 7


def _refine_to(scene: Scene, kind: str, tol: float, guess: Solution | None, degree: int, method: str = "auto",
               sign_conditions: str = "margins") -> Solution:
    """Solve on nested meshes, each twice as fine, until two successive ones agree to tol."""
    mesh = Mesh(LADDER_START.arm, LADDER_START.arc, degree)
    prev = None
    t0 = time.perf_counter()
    for _ in range(LADDER_LEVELS):
        start = prev if prev is not None else guess
        sol = solve_regime(scene, kind, mesh=mesh, guess=start, sign_conditions=sign_conditions,
                           method="ipopt" if (method == "ipopt" or prev is None) else "auto")
        if prev is not None:
            sol.error = differences(sol, prev)
            sol.stats["error_method"] = f"compared with {prev.stats['mesh']}"
            # Stop when two meshes agree and the margins are settled: admissible, or violated by
            # the same amount on both meshes (a load of the other regime, or beyond the model's
            # edge). A violation that changes with the mesh (p2 < 0 in an unresolved touch-down
            # layer) is a discretisation error: refine further.
            bad = sol.violations()
            settled = not bad or (set(bad) == set(prev.violations()) and all(
                abs(sol.margins[k] - prev.margins[k]) <= 0.01 * abs(sol.margins[k]) for k in bad))
            if max(v for k, v in sol.error.items() if k != "wrap") < tol and settled:
                sol.stats["ladder_time"] = time.perf_counter() - t0
                return sol
        prev, mesh = sol, mesh.refined()
    raise ToleranceNotReached(f"tol={tol:g} not reached: the {kind} regime's error estimate stops at "
                              f"{max(prev.error.values()):.2e} on the finest mesh of the ladder, {prev.stats['mesh']}")

