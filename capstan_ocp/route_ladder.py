"""A route's solution refined to an accuracy asked for: the mesh ladder of ``solve_route(..., tol=...)``.

Every interval split in two, up to :data:`LADDER_LEVELS` times, until two successive meshes
agree to tol with the same contacts (:func:`to_tolerance`).
"""
from __future__ import annotations

import time

import numpy as np

from .errors import ToleranceNotReached
from .route_paths import path_of
from .solution import Solution, error_between, route_solution
from .route_select import select
from .route_regime_solve import newton_then_ipopt, on_nested_mesh


# --------------------------------------------------------------------------- accuracy asked for

#: How many times ``solve_route(..., tol=...)`` can split every interval in two, past the mesh asked for.
LADDER_LEVELS = 5


def _differences(a: Solution, b: Solution) -> dict:
    """What ``tol`` bounds: the relative differences of fl/f0 and of every contact's arclengths
    between two solutions, i.e. :func:`capstan_ocp.solution.error_between` less the wraps."""
    return {k: v for k, v in error_between(a, b).items() if not k.startswith("wrap")}


def _refined(sol: Solution) -> Solution:
    """sol's regime on the nested mesh twice as fine (Newton from sol, IPOPT if that fails); where a
    margin fails there (a contact next to its transition), the active set goes on from it."""
    mesh = sol.mesh.refined()
    widths = [np.repeat(w / 2, 2) for w in sol.widths]
    prob, params, sigma, w0 = on_nested_mesh(sol, mesh, widths)
    w, stats, values = newton_then_ipopt(prob, params, w0)
    fine = route_solution(sol.route, prob, w, params, sigma, widths, values, stats, sol.xi, sol.ell, sol.extensible,
                          sol.cut)
    if not fine.admissible:
        fine = select(sol.route, fine.kinds, sol.f0, sol.xi, sol.ell, mesh, sol.extensible, path_of(fine), fine,
                       "newton")
    return fine


def to_tolerance(sol: Solution, tol: float, refine=None, where: str = "") -> Solution:
    """Refine sol's mesh, every interval split in two each time, until two successive meshes agree.

    Agreement is ``|q(2M) / q(M) - 1| < tol`` for ``q`` = fl/f0 and every contact's s_a, s_b,
    s_c (:func:`_differences`), with the same contact on every pulley. ``sol.error`` is then
    :func:`capstan_ocp.solution.error_between` of the two (``error["ratio"] =
    |fl/f0(2M) / fl/f0(M) - 1|``, ...), the error of the coarser of the two to leading order (a
    conservative estimate of the returned finer one's), and ``stats["ladder"]`` the fl/f0 of
    each mesh.

    Parameters
    ----------
    sol : Solution
    tol : float
    refine : callable, optional
        ``refine(prev) -> fine``: prev's answer on the nested mesh twice as fine, the active set
        going on where a margin fails there. By default the whole rod's NLP (:func:`_refined`); the
        half rod passes its own (:func:`capstan_ocp.half_rod_solve.solve_half`), so that the two
        share this one ladder.
    where : str, optional
        Appended to ``stats["error_method"]`` and to the refusal: which rod was refined
        (``" (the half rod)"``).
    """
    refine = _refined if refine is None else refine
    t0 = time.perf_counter()
    prev, ladder = sol, [(str(sol.mesh), sol.ratio)]
    for _ in range(LADDER_LEVELS):
        fine = refine(prev)
        ladder.append((str(fine.mesh), fine.ratio))
        diffs = _differences(fine, prev)
        if fine.kinds == prev.kinds and max(diffs.values()) < tol:
            fine.error = error_between(fine, prev)
            fine.alternatives = sol.alternatives
            fine.stats.update(ladder=ladder, ladder_time=time.perf_counter() - t0,
                              error_method=f"compared with {prev.mesh}{where}", start=sol.stats.get("start", "guess"))
            return fine
        prev = fine
    raise ToleranceNotReached(f"route: tol={tol:g} not reached: fl/f0 and the contact arclengths still change by "
                              f"{max(diffs.values()):.2e} between {ladder[-2][0]} and {ladder[-1][0]}, the finest "
                              f"meshes of the ladder{where}")
