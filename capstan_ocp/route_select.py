"""Choosing a route's contacts, as an active set, and refusing where none holds.

The first guess of the contact kinds is given by the caller (the string route's, a guess's, a
solution's); each solve's sign conditions (:func:`capstan_ocp.route_regime_solve.solve_route_regime`)
then say which contact to change, pulley by pulley, until every margin holds (:func:`select`):

=========  ==============================================  ============
contact    failing margin                                  becomes
=========  ==============================================  ============
arc        ``wrap < 0``, ``p2 < 0`` or ``lambda_c < 0``    point
point      ``R sigma kappa(a-) + 1 < 0`` (curvature)       arc
point      ``lambda_a < 0``                                none
none       clearance ``< 0``                               point
=========  ==============================================  ============

with a bounded number of rounds (a set of kinds seen twice is a cycle, refused). Any other
failing margin (a touched pulley's clearance, an arm of negative length, self-contact) refuses
the solution: :class:`~capstan_ocp.errors.NoEquilibriumError`. A contact that changes kind
moves its ends, and the new regime's phases are read off the path between them.
"""
from __future__ import annotations

from .assembler import Mesh
from .errors import ConvergenceError, NoEquilibriumError, plain_margins
from .regimes import Arc
from .route_paths import Path, path_of
from .solution import Solution
from .route_regime_solve import solve_route_regime
from .routes import Route
from .margins import ADMISSIBILITY_TOL


#: Largest number of regime changes in one solve, per pulley (and two more).
ROUNDS_PER_PULLEY = 3


# --------------------------------------------------------------------------- selection

def next_kinds(sol: Solution) -> tuple | None:
    """The active-set step: the contact kinds that the failing margins call for (None: refuse)."""
    kinds = list(sol.kinds)
    changed = False
    regime = sol.nlp_regime
    for c in sol.contacts:
        bad = {m for m, v in c.margins.items() if v < -ADMISSIBILITY_TOL}
        i = c.pulley
        if c.kind == "arc":
            arc = next(ph.name for ph in regime.phases if isinstance(ph, Arc) and ph.pulley == i)
            ends = [regime.joint_of(role, i) for role in ("touchdown", "liftoff")]
            if bad & {f"wrap_{arc}", f"p2_{arc}", *(f"lambda_{j.name}" for j in ends)}:
                kinds[i], changed = "point", True
        elif c.kind == "point":
            a = regime.joint_of("point", i).name
            if f"curvature_{a}" in bad:
                kinds[i], changed = "arc", True
            elif f"lambda_{a}" in bad:
                kinds[i], changed = "none", True
        elif f"clearance{i}" in bad:
            kinds[i], changed = "point", True
    if not changed or all(k == "none" for k in kinds):
        return None
    return tuple(kinds)


def select(route: Route, kinds: tuple, f0: float, xi: float, ell: float, mesh: Mesh, extensible: bool,
           path: Path | None, warm: Solution | None, method: str) -> Solution:
    """Solve, then change the contacts that the sign conditions call for, until all hold."""
    seen = {tuple(kinds)}
    rounds = 0
    for _ in range(ROUNDS_PER_PULLEY * len(route.pulleys) + 2):
        sol = solve_route_regime(route, kinds, f0, xi, ell, mesh, extensible, path=path, warm=warm, method=method)
        if sol.admissible:
            sol = _as_points(sol, route, f0, xi, ell, mesh, extensible)
            sol.stats["rounds"] = rounds
            return sol
        nxt = next_kinds(sol)
        if nxt is None or nxt in seen:
            why = "a cycle of regimes" if nxt in seen else "no contact change mends them"
            exc = NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {f0:.4g}: with the contacts "
                                     f"({', '.join(sol.kinds)}) the rod has {plain_margins(sol.failing)}.",
                                     detail=f"route at f0 = {f0:.6g}: kinds {sol.kinds} fail {', '.join(sol.failing)} "
                                            f"({why})")
            exc.refused = sol  # (the refused solution, for a caller's words: capstan_ocp.refusals)
            raise exc
        seen.add(nxt)
        kinds, path, warm, rounds = nxt, path_of(sol), None, rounds + 1
    exc = NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {f0:.4g}: its contacts changed {rounds} "
                             f"times without settling.",
                             detail=f"route at f0 = {f0:.6g}: no admissible regime in {rounds} rounds")
    exc.refused = sol
    raise exc


def _as_points(sol: Solution, route, f0, xi, ell, mesh, extensible) -> Solution:
    """An admissible solution whose arcs of zero wrap (within :data:`capstan_ocp.margins.ADMISSIBILITY_TOL`) are point
    contacts at their transition load: those pulleys solved as points, kept if admissible.

    At a pulley's transition load the arc of zero length and the point contact at its curvature
    bound are the same equilibrium (fl/f0 equal to 2e-11 at d = 1, mu = 1); the point is reported,
    as :func:`capstan_ocp.solve` does up to f0* inclusive.
    """
    flat = [c.pulley for c in sol.contacts if c.kind == "arc" and abs(c.wrap) <= ADMISSIBILITY_TOL]
    if not flat:
        return sol
    kinds = tuple("point" if i in flat else k for i, k in enumerate(sol.kinds))
    try:
        point = solve_route_regime(route, kinds, f0, xi, ell, mesh, extensible, path=path_of(sol))
    except ConvergenceError:
        return sol
    return point if point.admissible else sol
