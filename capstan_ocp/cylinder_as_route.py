"""The cylinder's scene solved as a one-pulley route, and the route's answer carried to the cylinder.

:func:`capstan_ocp.solve` solves a sliding load, its regime selected, from cold, with the sign
conditions as margins (:func:`as_a_route`), as a one-pulley route
(:func:`capstan_ocp.solve_route`): the route's selection picks the regime, and its answer is
carried to the cylinder's parameters by Newton's method on the same discrete equations, which
takes no iteration (:func:`by_the_route_driver`). The cylinder's own selection,
:mod:`capstan_ocp.cylinder_select`, asks the same before it refuses a sliding load.
"""
from __future__ import annotations

import math
import time
import warnings
from types import SimpleNamespace

import numpy as np

from .assembler import NEWTON_OPTIONS, problem
from .cylinder_rungs import refine_to, returned
from .errors import CapstanError, MultipleEquilibriaWarning, NoEquilibriumError, StrainWarning, UntouchedPulleyWarning
from .mesh import Mesh
from .regime_solve import differences, finish_solution, nlp_scalars
from .regimes import regime_for
from . import route_solver  # (route_solver.solve_route looked up at the call: a test's patch of it holds here too)
from .routes import Route
from .scene import Scene
from .solution import Solution

__all__ = ["as_a_route", "by_the_route_driver"]


def as_a_route(scene: Scene, contact, guess, method: str, sign_conditions: str) -> bool:
    """Whether :func:`capstan_ocp.solve` solves the scene as a one-pulley route: a sliding scene, the regime
    selected (no ``contact``), from cold (no ``guess``), with the sign conditions as margins, under
    either ``method`` (``"ipopt"``: the route's solves all by IPOPT, the independent check of the
    default path).

    The other calls solve one cylinder's regimes in
    :func:`capstan_ocp.cylinder_select.by_the_cylinder`: the static scene (half a rod, which only
    a lone cylinder has), a regime forced or warm-started, the sign conditions as NLP constraints.
    """
    return not scene.static and contact is None and guess is None and sign_conditions == "margins"


def by_the_route_driver(scene: Scene, mesh: Mesh, error: bool, tol: float | None, method: str,
                        alternatives: bool = True) -> tuple:
    """The scene solved as a one-pulley route (:func:`capstan_ocp.solve_route`): ``(solution, None)``,
    or ``(None, the route solver's exception)``.

    The route's selection (the string route's active set, the branches from the transition
    load) picks the regime; its answer is carried to the cylinder's parameters (tilts) by
    Newton's method on the same discrete equations, which takes no iteration
    (:func:`_from_route`). A cold solve's two rungs (IPOPT on the coarsened mesh, Newton on
    ``mesh``, each graded from the path it starts from) are the pair of the error estimate, as
    in :func:`capstan_ocp.cylinder_rungs.cold_by_steps`: ``error[q] = |q(mesh) / q(mesh/2) - 1|`` for fl/f0 and each
    contact arclength.
    """
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        # solve words its own warnings (capstan_ocp.solver._warned)
        warnings.simplefilter("ignore", (MultipleEquilibriaWarning, StrainWarning, UntouchedPulleyWarning))
        try:
            found = route_solver.solve_route(scene.f0, Route.single(scene.d, scene.mu, scene.phi), scene.xi,
                                             scene.ell, extensible=scene.extensible, mesh=mesh, error=False,
                                             method=method, stability=False, alternatives=alternatives)
            sol = _from_route(found, scene)
            others = [_from_route(a, scene) for a in found.alternatives]
            for a, route_alt in zip(others, found.alternatives):  # how each was found, as the route's keep it
                if "start" in route_alt.stats:
                    a.stats["start"] = route_alt.stats["start"]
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
        return returned(refine_to(scene, sol.regime, tol, sol, mesh.degree, method), False, method), None
    if error and coarse is not None:
        sol.error = differences(sol, coarse)
        sol.stats.update(error_time=0.0, error_method=f"compared with {found.coarse.mesh} (the cold start's rung)")
    return returned(sol, error, method), None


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
