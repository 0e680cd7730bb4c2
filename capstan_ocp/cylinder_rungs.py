"""One regime of the cylinder solved on nested meshes: the cold start's two rungs and the ``tol`` ladder.

A cold solve is IPOPT on the nested mesh of half the intervals, carried to the mesh asked for by
Newton's method (:func:`cold_by_steps`); the two rungs give its error estimate.
``solve(..., tol=...)`` splits every interval in two until two successive meshes agree to tol
(:func:`refine_to`). An admissible answer on its way out of :func:`capstan_ocp.solve` gets its
error estimate where its rungs did not give one (:func:`returned`). The one-regime solve itself
is :func:`capstan_ocp.regime_solve.solve_regime`.
"""
from __future__ import annotations

import time

from .errors import ConvergenceError, ToleranceNotReached
from .mesh import Mesh
from .regime_solve import differences, estimate_error, solve_regime
from .scene import Scene
from .solution import Solution

__all__ = ["cold_by_steps", "refine_to", "returned", "LADDER_START", "LADDER_LEVELS"]


def cold_by_steps(scene: Scene, kind: str, mesh: Mesh, error: bool) -> Solution:
    """A cold solve: IPOPT on the nested mesh of half the intervals, then Newton on ``mesh``.

    IPOPT is the solver of the cold start (from the elastica-tail guess of
    :mod:`capstan_ocp.guess`), on the nested coarser mesh (:meth:`Mesh.coarsened`: 8 + 16
    intervals for the default mesh), where each of its iterations costs half as much.
    Newton's method on the square system of ``mesh`` takes that answer, resampled, to the
    accuracy asked for. Newton's answer is accepted only under IPOPT's own residual test and
    only if it is admissible (:func:`capstan_ocp.regime_solve.solve_regime`, ``method="auto"``);
    otherwise IPOPT solves on ``mesh`` from the coarse answer, or from the cold guess if the coarse
    solve failed.

    The two rungs are the nested pair of the error estimate
    (:func:`capstan_ocp.regime_solve.estimate_error`), which thus costs no solve of its own:
    ``error[q] = |q(mesh) / q(mesh/2) - 1|`` as before, the coarse rung being solved from the cold
    guess instead of from the fine answer (each mesh graded from the arm lengths of the solution
    it starts from).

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


def returned(sol: Solution, error: bool, method: str) -> Solution:
    """An admissible solution on its way out of :func:`capstan_ocp.solve`: its error estimate."""
    if error and sol.error is None:  # (a cold solve's two rungs already gave it)
        estimate_error(sol, method)
    return sol


#: The first mesh of the accuracy ladder of ``solve(..., tol=...)`` and its number of levels.
LADDER_START, LADDER_LEVELS = Mesh(4, 8), 7


def refine_to(scene: Scene, kind: str, tol: float, guess: Solution | None, degree: int, method: str = "auto",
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
