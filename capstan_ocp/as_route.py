"""A cylinder's solution as the one-pulley route's: the same equilibrium under the route's names.

:func:`as_route_solution` turns a :class:`capstan_ocp.Solution` into the
:class:`capstan_ocp.RouteSolution` of ``Route.single(d, mu, phi)`` without a solve, so that either
serves as the other's warm start (``solve_route(..., guess=co.solve(...))``, ``co.solve(...,
guess=...)``). The inverse, the route's answer carried to the cylinder's parameters, is
:func:`capstan_ocp.cylinder_as_route.by_the_route_driver`'s.
"""
from __future__ import annotations

from .assembler import route_problem
from .half_rod import whole_rod
from .regimes import route_regime
from .route_paths import route_params
from .route_results import RouteSolution, route_solution
from .routes import Route
from .solution import Solution

__all__ = ["as_route_solution"]


def as_route_solution(sol: Solution) -> RouteSolution:
    """A sliding cylinder's solution as the one-pulley route's: the same unknowns renamed, on the
    route's NLP (its parameters the pulley and the pull vectors), the inverse of the carry in
    :func:`capstan_ocp.cylinder_as_route.by_the_route_driver`.

    The discrete equations are the same, so the values are the route's solution too; it is not
    solved again (a warm start checks its residual before any step).
    """
    route = Route.single(sol.scene.d, sol.scene.mu, sol.scene.phi)
    if sol.scene.static:  # a half rod: the route's half-rod answer wraps it (half_rod.whole_rod)
        return whole_rod(route, sol, dict(sol.stats))
    regime = route_regime((sol.regime,), (True,))
    mesh = sol.stats["mesh"]
    prob = route_problem(regime, mesh, False, sol.extensible)
    mine = sol.nlp_regime
    names = {a.name: b.name for a, b in zip(mine.phases + mine.joints, regime.phases + regime.joints)}

    def renamed(key):
        head, dot, tail = key.partition(".")
        return names.get(head, head) + dot + tail

    params = prob.parameters(route_params(route, sol.f0, sol.xi, sol.ell - sol.cut), sol.widths)
    w = prob.unknowns.pack({renamed(k): v for k, v in sol.values.items()}, prob.scale_vector(params))
    return route_solution(route, prob, w, params, sol.sigma, sol.widths, prob.evaluate(w, params), dict(sol.stats),
                          sol.xi, sol.ell, sol.extensible, sol.cut)
