"""The cylinder's own selection of a regime at one load, for the static scene: f0* orders the regimes, the margins judge.

:func:`by_the_cylinder` serves the calls of :func:`capstan_ocp.solve` that the one-pulley route
does not take (:func:`capstan_ocp.cylinder_as_route.as_a_route`): a static scene with a regime
forced or the sign conditions as NLP constraints; and a static scene that the route's half rod
refused, before it is refused. (Since 0.10 a sliding scene is the route's alone: its starts,
the elastica tails and the continuation in mu among them, are every start it has.)

The selector works in one call at any load: the transition force f0* of the scene is computed
directly (one augmented NLP, cached per scene), the regime on the load's side of f0* is solved
first, and its admissibility margins are checked; if they fail, the other regime is tried. A
solution is returned only if its solver succeeded and every margin holds.

If the cold start of the regime on the load's side of f0* fails to converge, that regime's branch
is followed from its solution at f0* to the load (:func:`continue_from_transition`); what it
reaches is judged by the margins as any other solution. That is a way to reach a hard load, not
the regime selection, which stays direct. Past half a turn the loading path from small loads is
the last start before a refusal (worded by :mod:`capstan_ocp.refusals`).
"""
from __future__ import annotations

import math

import numpy as np

from .continuation import follow, line_scenes
from .cylinder_rungs import cold_by_steps, refine_to, returned
from .errors import CapstanError, ConvergenceError, NoEquilibriumError, ToleranceNotReached, detail_of
from .guess import transition_guess
from .mesh import Mesh
from .refusals import SELECT_MESH, arc_shrinks_below, edge_of, refusal, selection_f0_star
from .regime_solve import DEFAULT_MESH, arc_at_transition, cached_transition, solve_regime
from .route_starts import LOADING, LOADING_STARTS, SEARCHED
from .scene import Scene
from .solution import Solution

__all__ = ["by_the_cylinder", "continue_from_transition", "SELECT_MESH"]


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


def by_the_cylinder(scene: Scene, mesh: Mesh, guess, contact, error: bool, tol, method: str, sign_conditions: str,
                    route_failure: CapstanError | None) -> Solution:
    """:func:`capstan_ocp.solve` by the cylinder's own selection: the regime on the load's side of f0* first.

    A static scene only (a sliding one is the route's: :func:`capstan_ocp.cylinder_as_route.as_a_route`).
    ``route_failure`` is what the route's half rod raised when it was tried first; it joins the
    reasons of a refusal.
    """
    if contact is not None:
        order = [contact]
        # A forced arc below f0* is refused without following its branch (edge_of says why).
        f_star = selection_f0_star(scene) if contact == "arc" else None
    else:
        f_star = selection_f0_star(scene)
        order = ["point", "arc"] if (f_star is None or scene.f0 <= f_star) else ["arc", "point"]
    reasons, converged, refused = [], False, {}

    def attempt(kind, g):
        if tol is not None:
            return refine_to(scene, kind, tol, g, mesh.degree, method, sign_conditions)
        if g is None and method == "auto" and sign_conditions == "margins":
            return cold_by_steps(scene, kind, mesh, error)
        return solve_regime(scene, kind, mesh=mesh, guess=g, method="ipopt", sign_conditions=sign_conditions)

    shrinks = (contact == "arc" and guess is None and f_star is not None and scene.f0 < f_star
               and scene.phi <= math.pi and arc_shrinks_below(scene))
    if shrinks:
        order = []  # no cold start: the arc branch from f0* has a negative wrap below it (edge_of)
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
            return returned(sol, error and tol is None, method)
        refused[kind] = sol
        reasons.append(f"{kind}: violates " + ", ".join(f"{k}={sol.margins[k]:.3g}" for k in sol.violations()))
    if scene.phi > math.pi and converged and guess is None and contact is None and tol is None:
        reached = _by_the_loading_path(scene, mesh, method)  # the last start of the rule's second way
        if reached is not None:
            return returned(reached, error, method)
    # (A call that is a one-pulley route, cylinder_as_route.as_a_route, has been solved as one before
    # it came here: route_failure is what that solve raised.)
    if route_failure is not None:
        reasons.append(f"the one-pulley route's solve: {detail_of(route_failure)}")
        converged = converged or isinstance(route_failure, NoEquilibriumError)
    if contact is not None and f_star is None:
        f_star = selection_f0_star(scene)  # (cached) to say on which side of f0* a forced regime was
    edge = edge_of(scene, refused, reasons, f_star, contact, shrinks)
    raise refusal(scene, refused, reasons, edge, converged or edge is not None, contact)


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


def _followed(values, vary: str, fixed: dict, mesh: Mesh, method: str) -> list:
    """The solutions along a line of scenes by continuation (:func:`capstan_ocp.continuation.follow`,
    the stepper of :func:`capstan_ocp.sweep`, without its error estimates and with the
    continuation's own reasons): None where it found no admissible equilibrium."""
    vals, scenes = line_scenes(values, vary, fixed)
    return follow(vary, vals, scenes, mesh=mesh, error=False, method=method).sols


def continue_from_transition(scene: Scene, contact: str, mesh: Mesh = DEFAULT_MESH, *, max_steps: int = 200,
                             method: str = "auto", max_step: float = 0.25) -> Solution:
    """A regime's solution at ``scene.f0``, reached by continuation in f0 from f0*.

    The fallback of :func:`capstan_ocp.solve` when a cold start fails. The point branch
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
