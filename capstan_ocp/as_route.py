"""A cylinder's own solution (:class:`capstan_ocp.cylinder_solution.CylinderSolution`) as the
one-pulley route's: the same equilibrium under the route's names, in the one result type.

:func:`as_route_solution` turns a CylinderSolution (the static half rod's NLP answer, a
:func:`capstan_ocp.solve_regime` answer, or one that release 0.11 wrote to JSON) into the
:class:`capstan_ocp.Solution` of ``Route.single(d, mu, phi)`` without a solve, so that it serves
as a warm start; :func:`read_solution` reads a JSON file of either release into the one type.
"""
from __future__ import annotations

from .assembler import route_problem
from .half_rod import whole_rod
from .regimes import route_regime
from .result_json import json_source
from .route_paths import route_params
from .solution import Solution, route_solution
from .routes import Route
from .cylinder_solution import SERIAL_FORMAT, CylinderSolution

__all__ = ["as_route_solution", "read_solution"]


def as_route_solution(sol: CylinderSolution) -> Solution:
    """A sliding cylinder's solution as the one-pulley route's: the same unknowns renamed, on the
    route's NLP (its parameters the pulley and the pull vectors).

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


def read_solution(source):
    """A solution's JSON (a path, JSON text or its dict) in the one result type, :class:`capstan_ocp.Solution`,
    whichever release wrote it: this release's or a route's (``capstan_ocp.Solution/2``,
    ``capstan_ocp.RouteSolution/1``, as
    :meth:`capstan_ocp.Solution.from_json` reads it), or a cylinder's of release 0.11 and earlier
    (``capstan_ocp.Solution/1``), turned into the one-pulley route's answer with no solve
    (:func:`as_route_solution`; its alternatives likewise).

    Raises
    ------
    ValueError
        If ``source`` is neither.
    """
    import json  # (at first use: a solve reads no file)

    data = source if isinstance(source, dict) else json.loads(json_source(source))
    if data.get("format") != SERIAL_FORMAT:
        return Solution.from_dict(data)
    old = CylinderSolution.from_dict(data)
    sol = as_route_solution(old)
    sol.error = None if old.error is None else dict(old.error)
    sol.alternatives = tuple(read_solution(a) for a in data["alternatives"])
    return sol

