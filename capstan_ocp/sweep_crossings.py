"""Where a cylinder sweep's contact changes between a point and an arc, along any parameter.

:func:`crossings_of` locates, between two neighbouring points of a line whose contacts are a
point and an arc, the value v* of the swept parameter at which the line's load is the scene's
transition force, ``f0*(v*) = f0`` (:class:`~capstan_ocp.sweep_results.Crossing`,
:attr:`capstan_ocp.SweepResult.crossings`), each f0* one transition solve
(:func:`f0_star_of`, kept per scene).
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from .cylinder_as_route import route_transition_of
from .errors import CapstanError
from .mesh import Mesh
from .roots import brent_root
from .scene import Scene
from .sweep_results import Crossing

__all__ = ["crossings_of", "f0_star_of", "CROSSING_RTOL"]

#: The relative tolerance in the swept parameter of a located crossing (:func:`crossings_of`):
#: ``|v* - v_root| <= CROSSING_RTOL |v*|``, up to rounding.
CROSSING_RTOL = 1e-10


def f0_star_of(scene: Scene, mesh: Mesh, method: str) -> float:
    """f0* of a point's scene where :func:`capstan_ocp.transition_force` gives it (its point solution
    admissible but for the active curvature bound), else NaN; one solve per scene (cached)."""
    try:
        at = route_transition_of(scene.key, mesh, method)
    except CapstanError:
        return np.nan
    return at.f0 if set(at.violations()) <= {"curvature_a0"} else np.nan



def crossings_of(vary: str, values, scenes: list, sols: list, stars, mesh: Mesh, method: str) -> list[Crossing]:
    """Where a line's contact changes between a point and an arc: one :class:`Crossing` per pair
    of neighbouring points with solutions (a failed point between them skipped) whose kinds are
    a point and an arc.

    Along a parameter v other than f0, the crossing is the root in the bracket of

        h(v) = f0*(v) - f0,

    f0*(v) the transition force of the scene at v (the line's other fields; its own
    :class:`Scene` checks apply), f0 the line's load: h > 0 at a point contact, h < 0 at an arc.
    It is found by :func:`brent_root` on ``g(v) = ln(f0*(v) / f0)`` (the same zero and signs,
    nearer linear: f0* goes about as ``(1 + d)^-2``), from the two points' ``stars``, to
    :data:`CROSSING_RTOL` in v; each iterate is one transition solve
    (:func:`capstan_ocp.cylinder_as_route.route_transition_of`, kept per scene). Along f0 the
    line's f0* is the crossing (no solve), if it lies in the bracket.

    Parameters
    ----------
    vary : str
        The swept parameter.
    values : ndarray, shape (n,)
        Its values, in the order solved.
    scenes : list of Scene, length n
    sols : list of Solution or None, length n
    stars : sequence of float, length n
        f0* of each point's scene (NaN where not found).
    mesh, method
        Those of the transition solves, as the sweep's.

    Returns
    -------
    list of Crossing
        In the order of the points. A crossing's ``value`` and ``f0_star`` are NaN, with a
        RuntimeWarning naming its bracket, where f0* is not found at an end or an iterate,
        h has one sign over the bracket, or its signs disagree with the kinds.
    """
    done = [i for i, s in enumerate(sols) if s is not None]
    out = []
    for i, j in zip(done, done[1:]):
        ki, kj = sols[i].regime, sols[j].regime
        if {ki, kj} != {"point", "arc"}:
            continue
        vi, vj = float(values[i]), float(values[j])
        where = f"{vary} = {vi:.6g} ({ki}) and {vj:.6g} ({kj})"
        value, star, spent, why = _crossing(vary, scenes[i], vi, vj, float(stars[i]), float(stars[j]),
                                            ki == "point", mesh, method)
        if why:
            warnings.warn(f"sweep: the change of contact between {where} was not located ({why})",
                          RuntimeWarning, stacklevel=3)
            value = star = np.nan
        out.append(Crossing(value, i, j, ki, kj, star, spent))
    return out


def _crossing(vary: str, scene: Scene, vi: float, vj: float, si: float, sj: float, point_first: bool,
              mesh: Mesh, method: str) -> tuple[float, float, int, str]:
    """``(v*, f0*(v*), transition solves, "")`` in the bracket ``[vi, vj]``, or ``(nan, nan, solves, why)``."""
    if vary == "f0":  # f0* does not depend on f0: the crossing is the line's f0* (si == sj)
        if not np.isfinite(si):
            return np.nan, np.nan, 0, "f0* of the line was not found"
        if not min(vi, vj) <= si <= max(vi, vj):
            return np.nan, np.nan, 0, f"f0* = {si:.6g} lies outside the bracket"
        return si, si, 0, ""
    f0 = scene.f0
    if not (np.isfinite(si) and np.isfinite(sj)):
        return np.nan, np.nan, 0, "f0* was not found at " + ("both ends" if not (np.isfinite(si) or np.isfinite(sj))
                                                            else f"{vary} = {vi if not np.isfinite(si) else vj:.6g}")
    gi, gj = math.log(si / f0), math.log(sj / f0)
    if (gi > 0) == (gj > 0) and gi != 0 and gj != 0:
        return np.nan, np.nan, 0, (f"f0* - f0 has one sign over the bracket: f0* = {si:.6g}, {sj:.6g} at "
                                   f"f0 = {f0:.6g}; the contact changed otherwise than at its transition force")
    if (gi < 0 if point_first else gj < 0) or (gj > 0 if point_first else gi > 0):
        return np.nan, np.nan, 0, (f"the kinds disagree with f0*: f0* = {si:.6g}, {sj:.6g} at f0 = {f0:.6g} "
                                   "(a point contact needs f0 < f0*)")
    found = {}

    def g(v):
        try:
            star = f0_star_of(scene.replace(**{vary: v}), mesh, method)
        except ValueError as exc:  # (a scene that its checks refuse: none between two valid ones, but said)
            raise _NotFound(f"the scene at {vary} = {v:.6g}: {exc}") from exc
        if not np.isfinite(star) or star <= 0:
            raise _NotFound(f"f0* was not found at {vary} = {v:.10g}")
        found[v] = star
        return math.log(star / f0)

    try:
        v, _ = brent_root(g, vi, vj, gi, gj, rtol=CROSSING_RTOL)
    except _NotFound as exc:
        return np.nan, np.nan, len(found) + 1, str(exc)
    except RuntimeError as exc:
        return np.nan, np.nan, len(found), str(exc)
    star = found.get(v, si if v == vi else sj if v == vj else np.nan)
    return v, star, len(found), ""


class _NotFound(Exception):
    """An evaluation of f0* that failed inside :func:`brent_root`."""
