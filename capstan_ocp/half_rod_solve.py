"""A route solved on its half rod: the active set between point and arc, the cold solve, a warm
start, the error estimate and the ``tol`` ladder.

:func:`capstan_ocp.solve_route` solves a route that has a half rod (:func:`capstan_ocp.half_rod.half_frame`:
one frictionless pulley) on it, unless ``half=False``. Each regime is the cylinder's static half rod,
``"static_point"`` or ``"static_arc"`` (:data:`capstan_ocp.regimes.REGIMES`), built by the one
assembler and solved by :func:`capstan_ocp.regime_solve.solve_regime` in the cylinder's frame of the
route; the answer is the whole rod's (:func:`capstan_ocp.half_rod.whole_rod`). The steps are the
route driver's, on half the unknowns:

- the active set (:func:`_select`), the route's step (:func:`capstan_ocp.route_select.next_kinds`)
  on the whole rod's margins: a point whose curvature bound fails, ``R kappa(a-) + 1 < 0``,
  becomes an arc; an arc with ``wrap < 0``, ``p2 < 0`` or ``lambda_b < 0`` becomes a point; an
  admissible arc of zero wrap is reported as the point (as :func:`capstan_ocp.route_select.select`
  does). The first regime is the one the long-arm transition load
  ``xi / (4 R^2 sin^2(phi/4))`` (:func:`capstan_ocp.guess.transition_guess`) puts on the load's side,
  or a guess's;
- a cold solve's two rungs (:func:`_two_rungs`): IPOPT on the coarsened mesh from the elastica
  tails (:func:`capstan_ocp.guess.cold_guess`), then Newton's method on ``mesh`` (IPOPT where it
  fails), the pair of the error estimate;
- a warm start from a half rod's answer: Newton's method first, IPOPT where it fails;
- the error estimate (:func:`_estimate`): the regime again on the coarsened (or refined) mesh,
  :func:`capstan_ocp.solution.error_between` of the two, in the route's one loop
  (:func:`capstan_ocp.route_regime_solve.nested_error`);
- the ladder: the route's (:func:`capstan_ocp.route_ladder.to_tolerance`), every interval split in
  two up to :data:`capstan_ocp.route_ladder.LADDER_LEVELS` times until two successive meshes agree
  to tol, with the half rod's step (:func:`_refined`).

The two cold rungs and the active set's loop stay the half rod's own: their NLP is the cylinder's
static half rod (:func:`capstan_ocp.regime_solve.solve_regime`), not the route's, so the route's
paths, cuts and mesh grading do not apply to them.

Under ``method="ipopt"`` every solve is IPOPT's.
"""
from __future__ import annotations

import time

from .errors import ConvergenceError, NoEquilibriumError, plain_margins
from .guess import transition_guess
from .half_rod import HalfRodSolution, whole_rod
from .margins import ADMISSIBILITY_TOL
from .mesh import Mesh
from .regime_solve import solve_regime
from .route_ladder import to_tolerance
from .route_regime_solve import nested_error, nlp_form
from .solution import Solution, error_between
from .route_select import next_kinds
from .routes import Route
from .scene import Scene
from .cylinder_solution import CylinderSolution

__all__ = ["solve_half"]


def _regime(scene: Scene, kind: str, **kw) -> CylinderSolution:
    """One regime of the half rod (:func:`capstan_ocp.regime_solve.solve_regime`), with the sign
    conditions as the route's call has them: margins, or inequality constraints of the NLP
    (``solve_route(..., sign_conditions="nlp")``, :func:`capstan_ocp.route_regime_solve.nlp_form`;
    every solve is then IPOPT's)."""
    return solve_regime(scene, kind, sign_conditions="nlp" if nlp_form() else "margins", **kw)


def _select(route: Route, scene: Scene, kind: str, solve_kind) -> tuple:
    """Solve ``kind`` (``solve_kind(kind) -> (half, coarse or None)``), then the other regime while the
    sign conditions call for it; ``(half, coarse, rounds)`` of the admissible answer.

    Raises
    ------
    NoEquilibriumError
        Where neither regime holds, in the route's words (:func:`capstan_ocp.route_select.select`).
    """
    tried, crossed, refused = [], True, []
    while True:
        sol, coarse = solve_kind(kind)
        if sol.admissible:
            if sol.regime == "arc" and abs(sol.wrap) <= ADMISSIBILITY_TOL and "point" not in tried:
                try:  # the arc of zero wrap is the point at its transition load: the point is reported
                    point, rung = solve_kind("point")
                except ConvergenceError:
                    point = None
                if point is not None and point.admissible:
                    return point, rung, len(tried) + 1
            return sol, coarse, len(tried)
        tried.append(kind)
        refused.append(whole_rod(route, sol))
        failing = refused[-1].failing
        crossed = crossed and "self_contact" in failing
        # The route's active-set step (route_select.next_kinds) on the whole rod's margins; a half
        # rod's point contact cannot lift off (its lambda_a = 2 f0 cos b > 0), so "none" ends it.
        step = next_kinds(refused[-1])
        nxt = None if step is None or step[0] == "none" else step[0]
        if nxt is None or nxt in tried:
            # Every regime's rod crossing itself is that edge of the model (route_starts.cold_solve's words).
            why = ("the rod would touch itself, and self-contact is not modelled" if crossed else
                   f"with the contacts ({kind}) the rod has {plain_margins(failing)}")
            exc = NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {scene.f0:.4g}: {why}.",
                                     detail=f"route at f0 = {scene.f0:.6g} (the half rod): kinds ('{kind}',) fail "
                                            f"{', '.join(failing)} (tried {', '.join(tried)}; symmetric equilibria only: half=False "
                                            f"searches the whole rod)")
            exc.refused_all = tuple(refused)  # (for a caller's words: capstan_ocp.refusals.route_refusal)
            raise exc
        kind = nxt


def _refuse_unless(route: Route, half: CylinderSolution, contact: str) -> None:
    """Refuse a forced regime's solution unless it is admissible and of that regime (the route's words,
    :func:`capstan_ocp.route_solver.solve_route`'s ``contact``; ``exc.refused`` is the whole rod's)."""
    if half.admissible and half.regime == contact:
        return
    whole = whole_rod(route, half)
    failing = whole.failing if not half.admissible else [f"the contacts ({half.regime})"]
    exc = NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {half.f0:.4g} with the contacts forced "
                             f"({contact}): the rod has {plain_margins(failing)}.",
                             detail=f"route at f0 = {half.f0:.6g} (the half rod): forced kinds ('{contact}',) fail "
                                    f"{', '.join(failing)}")
    exc.refused = whole
    raise exc


def _two_rungs(scene: Scene, kind: str, mesh: Mesh, ipopt: bool) -> tuple:
    """A cold solve of one half-rod regime: IPOPT on the coarsened mesh from the elastica tails, then
    Newton's method on ``mesh`` from that answer (IPOPT where it fails, or alone under ``ipopt``);
    ``(fine, coarse)``, coarse None where there was one rung (IPOPT on ``mesh``)."""
    if min(mesh.arm, mesh.arc) < 2:
        return _regime(scene, kind, mesh=mesh, method="ipopt"), None
    try:
        coarse = _regime(scene, kind, mesh=mesh.coarsened(), method="ipopt")
    except ConvergenceError:
        return _regime(scene, kind, mesh=mesh, method="ipopt"), None
    return _regime(scene, kind, mesh=mesh, guess=coarse, method="ipopt" if ipopt else "auto"), coarse


def _stats(half: CylinderSolution, rounds: int, start: str, coarse: CylinderSolution | None) -> dict:
    """The route's stats of a half rod's answer: the last solve's, the selection's, the cold rung's."""
    out = {k: half.stats[k] for k in ("status", "iterations", "residual", "method") if k in half.stats}
    out.update(rounds=rounds, steps=0, start=start)
    if coarse is not None:
        out.update(cold_status=coarse.stats["status"], cold_iterations=coarse.stats["iterations"],
                   cold_method=coarse.stats["method"], cold_mesh=coarse.stats["mesh"])
    return out


def _estimate(route: Route, sol: HalfRodSolution, method: str) -> dict:
    """The error of a half rod's answer: its regime on the coarsened mesh (or, failing that or below
    two intervals a phase, the refined one), warm from it, and
    :func:`capstan_ocp.solution.error_between` of the two; infinite in every quantity where
    neither converges. The route's one loop (:func:`capstan_ocp.route_regime_solve.nested_error`) on
    the half rod's meshes."""
    t0 = time.perf_counter()
    half, mesh = sol.half, sol.mesh

    def solve_on(other):
        return whole_rod(route, _regime(half.scene, half.regime, mesh=other, guess=half, method=method))

    others = (mesh.coarsened(), mesh.refined()) if min(mesh.arm, mesh.arc) >= 2 else (mesh.refined(),)
    return nested_error(sol, [(other, solve_on, "") for other in others], t0, " (the half rod)")


def _refined(route: Route, method: str):
    """The half rod's step of the route's ladder (:func:`capstan_ocp.route_ladder.to_tolerance`):
    ``refine(prev)``, prev's regime on the nested mesh twice as fine, warm from prev's answer, the
    active set going on where a margin fails there."""
    def refine(prev: HalfRodSolution) -> HalfRodSolution:
        mesh, scene, last = prev.mesh.refined(), prev.half.scene, prev.half

        def warm(kind):
            if kind == last.regime:
                return _regime(scene, kind, mesh=mesh, guess=last, method=method), None
            return _two_rungs(scene, kind, mesh, method == "ipopt")

        half, _, rounds = _select(route, scene, last.regime, warm)
        return whole_rod(route, half, _stats(half, rounds, prev.stats.get("start", "guess"), None))
    return refine


def solve_half(route: Route, scene: Scene, mesh: Mesh, error: bool, tol: float | None,
               guess: Solution | None, ipopt: bool, contact: str | None = None) -> HalfRodSolution:
    """A route that has a half rod, solved on it at the scene's load (:mod:`capstan_ocp.half_rod_solve`).

    Parameters
    ----------
    route : Route
        One frictionless pulley (:func:`capstan_ocp.half_rod.half_frame`).
    scene : Scene
        Its static scene in the cylinder's frame (:func:`capstan_ocp.half_rod.half_scene`).
    mesh : Mesh
    error : bool
        Estimate the error (``sol.error``): from the cold solve's two rungs, else :func:`_estimate`.
    tol : float or None
        Refine to this accuracy: the route's ladder (:func:`capstan_ocp.route_ladder.to_tolerance`) with
        the half rod's step (:func:`_refined`).
    guess : Solution or None
        A half rod's answer is a warm start (Newton first); a whole rod's gives the first regime.
    ipopt : bool
        Every solve by IPOPT (``method="ipopt"``).
    contact : {"point", "arc"}, optional
        That regime forced (``solve_route(..., contact=...)``): solved alone and refused, never
        replaced, where a sign condition fails (``exc.refused``, the whole rod's solution).

    Returns
    -------
    HalfRodSolution

    Raises
    ------
    ConvergenceError, NoEquilibriumError, ToleranceNotReached
    """
    method = "ipopt" if ipopt else "auto"
    warm = guess.half if isinstance(guess, HalfRodSolution) else None
    if guess is not None and guess.kinds[0] != "none":
        first = guess.kinds[0]
    else:
        first = "point" if scene.f0 <= transition_guess(scene) else "arc"

    def solve_kind(kind):
        if warm is not None and kind == warm.regime:
            return _regime(scene, kind, mesh=mesh, guess=warm, method=method), None
        return _two_rungs(scene, kind, mesh, ipopt)

    if contact is None:
        half, coarse, rounds = _select(route, scene, first, solve_kind)
    else:
        (half, coarse), rounds = solve_kind(contact), 0
        _refuse_unless(route, half, contact)
    start = f"half rod, {half.regime}" + (" (from the guess)" if warm is not None else "")
    sol = whole_rod(route, half, _stats(half, rounds, start, coarse))
    if coarse is not None:
        sol.coarse = whole_rod(route, coarse, _stats(coarse, 0, start, None))
    if tol is not None:
        fine = to_tolerance(sol, tol, _refined(route, method), " (the half rod)")
        if contact is not None:
            _refuse_unless(route, fine.half, contact)  # (the ladder's active set may have changed it)
        return fine
    if error and sol.coarse is not None:
        sol.error = error_between(sol, sol.coarse)
        sol.stats["error_method"] = f"compared with {sol.coarse.mesh} (the cold start's rung, the half rod)"
    elif error:
        sol.error = _estimate(route, sol, method)
    return sol
