"""Continuation along a line of scenes: the one stepper of the sweeps and of the cylinder's selection.

A line is a sequence of scenes that differ in one parameter (``vary``: the load f0, or d, mu,
xi, ell, phi), solved in the order given (:func:`follow`). Each point is warm-started from the
previous solution of the same regime (:func:`capstan_ocp.regime_solve.solve_regime`: Newton's
method on the regime's square system first with ``method="auto"``, IPOPT as the fallback). The
regime is chosen from the transition force f0*: once per line when f0 varies, and for any other
parameter by continuing the transition problem itself along the line (:func:`transition_along`).
The arc branch is taken up from the point solution at f0*, where the arc has zero length.

:func:`capstan_ocp.sweep` is built on :func:`follow`. :func:`continue_from_transition` follows one
regime's branch from f0* to a load.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .errors import CapstanError, ConvergenceError
from .mesh import Mesh
from .regime_solve import DEFAULT_MESH, arc_at_transition, cached_transition, estimate_error, solve_regime
from .scene import DEFAULTS, SCALARS, SCENE_FIELDS, Scene
from .solution import Solution

__all__ = ["Line", "follow", "line_scenes", "transition_along", "continue_from_transition"]

class Line(NamedTuple):
    """What :func:`follow` reaches along a line: per point the solution (None where none was
    found), the reason and its detail ("" where one was), and f0* (NaN where not reported);
    ``methods`` counts the points that each solver (``stats["method"]``) solved."""

    sols: list
    reasons: list
    stars: list
    details: list
    methods: dict


def line_scenes(values, vary: str, fixed: dict) -> tuple[np.ndarray, list]:
    """The values and the scenes of a line, each built (and checked) before any work.

    ``fixed`` holds the other parameters (None: the scene's default, for those that have one).

    Raises
    ------
    ValueError
        If ``vary`` is not one of the scene's scalars, is also given in ``fixed``, a parameter
        without a default is missing, or ``values`` is not a non-empty 1-d sequence.
    """
    if vary not in SCALARS:
        raise ValueError(f"vary must be one of {', '.join(SCALARS)}, got {vary!r}")
    if fixed.get(vary) is not None:
        raise ValueError(f"{vary} is the swept parameter: give its values as the first argument, not {vary}=")
    for k in SCENE_FIELDS:
        if k not in DEFAULTS and k != vary and fixed.get(k) is None:  # a parameter with no default
            raise ValueError(f"{k} must be given (a number) when sweeping {vary}")
    vals = np.atleast_1d(np.asarray(values, dtype=float))
    if vals.ndim != 1 or vals.size == 0:
        raise ValueError(f"the values of {vary} must be a non-empty 1-d sequence")
    # A parameter left out (None) takes the scene's default, unless it is the swept one.
    base = {k: (DEFAULTS[k] if v is None else v) for k, v in {**DEFAULTS, **fixed}.items()
            if k != vary and (v is not None or k in DEFAULTS)}
    return vals, [Scene(**base, **{vary: float(v)}) for v in vals]


def follow(vary: str, vals: np.ndarray, scenes: list, *, mesh: Mesh, error: bool, method: str,
           missed=None, bar=None) -> Line:
    """Solve a line of scenes by continuation, in the order given.

    At each point the regime on the load's side of f0* is tried first (point for
    ``f0 <= f0*``, else arc), each from the last solution of its regime, then from its branch at
    f0* (the transition solution, or the arc of zero length there), then cold; the first of these
    that converges is judged by its margins, and an inadmissible one passes the point to the
    other regime.

    Parameters
    ----------
    vary : str
        The parameter that differs along the line (``"f0"``: f0* is solved once, at the first point).
    vals : ndarray, shape (n,)
        Its values (for the reasons' words).
    scenes : list of Scene
        The line (:func:`line_scenes`).
    mesh : Mesh
    error : bool
        Estimate each solution's error (:func:`capstan_ocp.regime_solve.estimate_error`).
    method : {"auto", "ipopt"}
    missed : callable, optional
        ``missed(scene) -> (solution or None, reason, detail)``, asked at a point where the
        continuation found no admissible equilibrium (:func:`capstan_ocp.sweep`'s ``explain``:
        the point solved as a single solve); its solution, if any, fills the point and serves the
        next ones as a warm start. Without it, the continuation's own reasons stand.
    bar : progress bar, optional
        Updated once per point.

    Returns
    -------
    Line
    """
    sols, reasons, stars, details = [], [], [], []
    last = {"point": None, "arc": None}
    seeds, transition = {"point": None, "arc": None}, None
    counts = {}
    for i, scene in enumerate(scenes):
        if i == 0 or vary != "f0":
            transition = transition_along(scene, transition, mesh, method)
            if transition is not None:
                seeds = {"point": transition, "arc": arc_at_transition(transition)}
        f_star = transition.f0 if transition is not None else np.nan
        # f0* orders the regimes to try either way; it is reported only where transition_force gives it
        # (its point solution admissible but for the active curvature bound).
        stars.append(f_star if transition is not None and set(transition.violations()) <= {"curvature_a"}
                     else np.nan)
        order = ("point", "arc") if (np.isnan(f_star) or scene.f0 <= f_star) else ("arc", "point")
        found, why = None, []
        for kind in order:
            candidates = []  # the neighbour, the branch at f0*, a cold start; each once
            for g in (last[kind], seeds[kind], None):
                if not any(g is c for c in candidates):
                    candidates.append(g)
            for guess in candidates:
                try:
                    sol = solve_regime(scene, kind, mesh=mesh, guess=guess, method=method)
                except CapstanError as exc:
                    why.append(f"{kind}: {exc}")
                    continue
                if sol.admissible:
                    found = sol
                else:
                    why.append(f"{kind}: violates " + ", ".join(sol.violations()))
                break
            if found is not None:
                break
        if found is not None:
            if error:
                estimate_error(found, method)
            last[found.regime] = found
            counts[found.stats["method"]] = counts.get(found.stats["method"], 0) + 1
            sols.append(found)
            reasons.append("")
            details.append("")
        else:
            tried = f"no admissible equilibrium at {vary}={vals[i]:.6g}: " + "; ".join(why)
            single, reason, detail = missed(scene) if missed is not None else (None, tried, tried)
            if single is not None:
                last[single.regime] = single
                sols.append(single)
                reasons.append("")
                details.append("")
            else:
                sols.append(None)
                reasons.append(reason)
                details.append(detail)
        if bar is not None:
            bar.update()
    return Line(sols, reasons, stars, details, counts)


def transition_along(scene: Scene, prev: Solution | None, mesh: Mesh, method: str) -> Solution | None:
    """The transition solution (f0 unknown) at a scene: continued from ``prev``, else solved directly.

    Its sign conditions other than the active curvature bound are not asked
    for here: f0* orders the regimes to try, and the margins of each point's
    own solution judge it.
    """
    if prev is not None:
        try:
            return solve_regime(scene.with_f0(prev.f0), "point", mesh=mesh, guess=prev, free_f0=True, method=method)
        except CapstanError:
            pass
    try:
        return cached_transition(scene.key, mesh, "ipopt")  # cached per scene, as transition_force's
    except CapstanError:
        return None


class _Stall(ConvergenceError):
    """A continuation that could not reach its load; ``last`` is the last solution on the branch."""

    def __init__(self, message: str, last: Solution | None):
        super().__init__(message)
        self.last = last


def continue_from_transition(scene: Scene, contact: str, mesh: Mesh = DEFAULT_MESH, *, max_steps: int = 200,
                             method: str = "auto", max_step: float = 0.25) -> Solution:
    """A regime's solution at ``scene.f0``, reached by continuation in f0 from f0*.

    Up to 0.9 the fallback of :func:`capstan_ocp.solve` when a cold start failed (its one-pulley
    route's :func:`capstan_ocp.route_continuation.followed` does that since). The point branch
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
