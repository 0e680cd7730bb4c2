"""The cylinder's scene solved as a one-pulley route: its load (:func:`by_the_route_driver`) and its
transition load (:func:`route_transition_of`).

:func:`capstan_ocp.solve` solves every scene as the one-pulley route ``Route.single(d, mu, phi)``
(:func:`capstan_ocp.solve_route`): the route's selection picks the regime (or solves the forced
one), on the half rod for a static scene; its error estimate and ``tol`` ladder are the answer's,
and its answer is the route's :class:`capstan_ocp.Solution` itself, the one result type of every
scene (since release 0.12; releases 0.10 and 0.11 carried it to the cylinder's own NLP by a
Newton step). Since 0.10 the cylinder has no selection of its own.
"""
from __future__ import annotations

import time
import warnings
from functools import lru_cache

from .errors import (CapstanError, ConvergenceError, MultipleEquilibriaWarning, NoEquilibriumError, StrainWarning,
                     UntouchedPulleyWarning)
from .as_route import as_route_solution
from .mesh import Mesh
from .route_paths import path_of
from .route_regime_solve import chosen_solvers, error_estimate, solve_route_regime
from .solution import Solution
from .route_starts import at_transition, estimated_transitions
from . import route_solver  # (route_solver.solve_route looked up at the call: a test's patch of it holds here too)
from .routes import Route
from .scene import Scene
from .cylinder_solution import CylinderSolution

__all__ = ["by_the_route_driver", "route_transition_of", "arc_below_transition", "as_route_solution",
           "LADDER_START"]  # (as_route_solution: as_route's)


#: The first mesh of ``solve(..., tol=...)``'s ladder (the route's, :func:`capstan_ocp.route_ladder.to_tolerance`):
#: 4 + 8 intervals, as the cylinder's ladder always started.
LADDER_START = Mesh(4, 8)


def by_the_route_driver(scene: Scene, mesh: Mesh, error: bool, tol: float | None, method: str,
                        alternatives: bool = True, contact: str | None = None,
                        guess: Solution | CylinderSolution | None = None,
                        sign_conditions: str = "margins") -> tuple:
    """The scene solved as a one-pulley route (:func:`capstan_ocp.solve_route`): ``(solution, None)``,
    or ``(None, the route solver's exception)``.

    The route's selection (the string route's active set, the branches from the transition
    load) picks the regime, or ``contact`` forces it; a ``guess`` is the route's warm start (a
    cylinder's own :class:`CylinderSolution` read as the route's, :func:`as_route_solution`). The answer is the
    route's solution, with the solve's times and the cold start in ``stats``. The error estimate
    and the ``tol`` ladder are the route's
    (:func:`capstan_ocp.route_regime_solve.error_estimate`, :func:`capstan_ocp.route_ladder.to_tolerance`,
    the ladder from 4 + 8 intervals as the cylinder's always was): a cold solve's two rungs (IPOPT
    on the coarsened mesh, Newton on ``mesh``, each graded from the path it starts from) are its
    pair, ``error[q] = |q(mesh) / q(mesh/2) - 1|`` for fl/f0 and each contact arclength.
    """
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        # solve words its own warnings (capstan_ocp.solver._warned)
        warnings.simplefilter("ignore", (MultipleEquilibriaWarning, StrainWarning, UntouchedPulleyWarning))
        try:
            warm = guess if guess is None or isinstance(guess, Solution) else as_route_solution(guess)
            # (with tol, a mesh the caller gave starts the ladder, as solve_route's does; the
            # default mesh is not a choice, and the ladder starts lower, where it always started)
            first = mesh if tol is None or mesh != Mesh() else LADDER_START
            found = route_solver.solve_route(scene.f0, Route.single(scene.d, scene.mu, scene.phi), scene.xi,
                                             scene.ell, extensible=scene.extensible, mesh=first, error=error,
                                             tol=tol, method=method, stability=False, alternatives=alternatives,
                                             contact=contact, guess=warm, sign_conditions=sign_conditions)
            sol = found
        except CapstanError as exc:
            return None, exc
    solve_time = time.perf_counter() - t0
    if not sol.admissible:
        return None, NoEquilibriumError(f"its answer violates {', '.join(sol.violations())} here")
    sol.alternatives = tuple(a for a in sol.alternatives if a.admissible)
    start = found.stats.get("start", "string route")
    sol.stats.update(solve_time=solve_time, wall_time=time.perf_counter() - t0)
    cold_mesh = sol.stats.pop("cold_mesh", None)
    if found.stats.get("start") == "the guess" or (guess is not None and found.stats.get("rod") == "half"
                                                   and contact is None):
        sol.stats["start"] = "the guess"  # a warm start: no cold start to tell of
    elif cold_mesh is None:  # reached by continuation from a search's start (route_starts._searched)
        sol.stats["cold_start"] = f"the one-pulley route's solve ({start})"
    else:
        fine = "ipopt" if method == "ipopt" else "newton"
        then = f", then {fine} on {mesh}" if cold_mesh != mesh else ""
        cold = found.stats.get("cold_method", "ipopt")
        sol.stats["cold_start"] = (f"{cold} on {cold_mesh} ({found.stats['cold_iterations']} iterations){then} "
                                   f"(the one-pulley route's start: {start})")
    # The error estimate is the route's (route_regime_solve.error_estimate, route_ladder.to_tolerance):
    # the same keys and formulas as the cylinder's, the pair of a cold solve's two rungs (no solve of
    # its own), a solve on a nested mesh after a warm one, or the last two meshes of the ladder.
    if found.coarse is not None and tol is None and error:
        sol.stats.update(error_time=0.0, error_method=f"compared with {found.coarse.mesh} (the cold start's rung)")
    return sol, None


#: The loads the transition problem is started from, as shares of the long-arm static estimate
#: ``xi / (4 R^2 sin^2(phi/4))``, in order until one converges to an admissible solution: friction
#: lowers f0* (to 0.75 of the estimate at d = 5, mu = 0.35; 0.53 at d = 5, mu = 2, where IPOPT's
#: coarse rung from the estimate itself exceeds its iterations; 0.61 at d = 20, mu = 3, where the
#: start at the estimate converges to a root with fl/f0 = -1, not a rod's equilibrium).
TRANSITION_STARTS = (1.0, 0.5, 0.25, 2.0)

#: Where none of those gives an admissible solution, the loads (shares of the same estimate) at
#: which a point contact is solved and the transition problem started from it (its branch).
POINT_STARTS = (0.25, 0.1)


@lru_cache(maxsize=256)
def route_transition_of(key: tuple, mesh: Mesh, method: str) -> Solution:
    """The transition solution of pulley 0 of the one-pulley route of the scene ``key``
    (:attr:`Scene.key`), solved once per scene, mesh and method and kept.

    The route's transition problem (f0 unknown, the point contact's curvature bound active,
    ``R kappa(a-) + 1 = 0``: :func:`capstan_ocp.route_starts.at_transition`, the problem of
    :func:`capstan_ocp.route_transition`) is solved from the string route at the long-arm
    estimate ``xi / (4 R^2 sin^2(phi/4))`` (else at the other shares :data:`TRANSITION_STARTS` of it,
    until one is admissible but for its active curvature bound; else from a point contact solved at
    :data:`POINT_STARTS` of it, :func:`capstan_ocp.route_transition`) in the route's two rungs:
    IPOPT on the coarsened mesh, Newton's method on ``mesh`` (IPOPT for both under
    ``method="ipopt"``), on the whole rod (a static scene's too). Its ``error`` is the
    pair of the two rungs (``error["f0"] = |f0*(mesh) / f0*(mesh/2) - 1|``), or, where the coarse
    rung failed, :func:`capstan_ocp.route_regime_solve.error_estimate`. Where no start gives an
    admissible solution, the first that converged is returned: the caller judges its margins.

    Raises
    ------
    ConvergenceError
        If the transition problem converges from none of the starts, or to no load (f0 <= 0).
    """
    d, mu, xi, ell, phi, extensible = key
    route = Route.single(d, mu, phi)
    with chosen_solvers(method):
        string = route_solver.check_route(route, xi, ell)
        estimate = estimated_transitions(route, string, xi)[0]
        found, failure = [], None
        for share in TRANSITION_STARTS:
            try:
                at, _ = at_transition(route, string, 0, share * estimate, xi, ell, mesh, extensible)
            except ConvergenceError as exc:
                failure = exc
                continue
            found.append(at)
            if at.admissible:
                break
        if not any(a.admissible for a in found):
            # From a point contact on its own branch, below f0* (capstan_ocp.route_transition): at high
            # friction the string route's starts reach no root, or a root that is no equilibrium of the
            # rod (d = 5, mu = 2.875 to 3.2: IPOPT out of iterations, or f0 = -0.0024 and 0.0045 with a
            # margin failing, where f0* = 0.00238), and the branch leads to the one f0* (equal to the
            # release 0.10 cylinder's to 1e-12 at mu = 2.875 to 3.2).
            for share in POINT_STARTS:
                try:
                    point = route_solver.solve_route(share * estimate, route, xi, ell, extensible=extensible, mesh=mesh,
                                                     error=False, contact="point", alternatives=False, stability=False)
                    found.insert(0, route_solver.route_transition(point, 0))
                    break
                except CapstanError as exc:
                    failure = exc
        if not found:
            raise failure
        # The first admissible one; else the first that converged, for the caller's refusal.
        at = next((a for a in found if a.admissible), found[0])
        if at.error is None:
            at.error = error_estimate(at)
        elif at.coarse is not None:
            at.stats.update(error_time=0.0, error_method=f"compared with {at.coarse.mesh} (the cold start's rung)")
    return at


def arc_below_transition(key: tuple, mesh: Mesh) -> Solution:
    """The arc regime of the scene ``key``'s one-pulley route at ``f0* (1 - 1e-3)``, solved from the
    transition solution's path (:func:`route_transition_of` on ``mesh``; the arc of zero length
    there), whatever its margins: its wrap says which way the arc branch through f0* runs.

    Raises
    ------
    ConvergenceError
        If the transition problem or the arc's solve does not converge.
    """
    at = route_transition_of(key, mesh, "auto")
    return solve_route_regime(at.route, ("arc",), at.f0 * (1 - 1e-3), at.xi, at.ell, mesh, at.extensible,
                              path=path_of(at))
