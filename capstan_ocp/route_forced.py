"""A route's regime forced: the contact on each pulley given by the caller, no active set.

``solve_route(..., contact=...)`` (and ``co.solve(..., contact=...)``, its one-pulley case) solves
the one regime asked for, from the starts of a cold solve, and its margins judge the answer:
an inadmissible one is refused, never replaced by another regime. :func:`forced_solve` reaches
the regime's solution at the load whatever its margins; the caller refuses it
(:func:`capstan_ocp.route_solver.solve_route`, or :func:`capstan_ocp.solve` in the cylinder's
words of :mod:`capstan_ocp.refusals`).
"""
from __future__ import annotations

from .errors import ConvergenceError, NoEquilibriumError, detail_of
from .regimes import KINDS
from .route_continuation import followed
from .route_paths import path_of, string_kinds, string_path, tail_path
from .route_regime_solve import cold_stats, solve_route_regime
from .solution import Solution
from .route_starts import at_transition, estimated_transitions
from .routes import Route, StringRoute

__all__ = ["forced_kinds", "forced_solve"]


def _refuse_a_shrinking_arc(route, at, i, kinds, f0, xi, ell, mesh, extensible) -> None:
    """Refuse an arc forced on pulley i below its transition load ``at.f0`` where the arc's branch
    there has a negative wrap: the arc of zero length at the transition (the point contact with its
    curvature bound active) solved at ``at.f0 (1 - 1e-3)``, one step. Its wrap grows with the load
    through zero at the transition, so below it the contact would have a negative length (the
    cylinder's words: :func:`capstan_ocp.refusals.refuse_a_shrinking_arc`). Nothing is raised where
    that step does not converge or the wrap is positive."""
    try:
        below = followed(route, at, kinds, at.f0 * (1 - 1e-3), xi, ell, mesh, extensible)
    except ConvergenceError:
        return
    if below is None or not below.contacts[i].wrap < 0:
        return
    exc = NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {f0:.4g} with the contacts forced "
                             f"({', '.join(kinds)}): below pulley {i}'s transition load {at.f0:.4g} an arc contact "
                             f"would have a negative length (it shrinks to a point there).",
                             detail=f"route at f0 = {f0:.6g}, contacts forced {kinds}: the arc branch of pulley {i} "
                                    f"has wrap {below.contacts[i].wrap:.3g} at f0 = {below.f0:.6g}, just below its "
                                    f"transition load {at.f0:.6g}")
    exc.refused = below
    raise exc


def forced_kinds(contact, route: Route) -> tuple:
    """The contact kinds asked for, checked: a kind per pulley, or one kind (a str) on a one-pulley route.

    Raises
    ------
    ValueError
        Naming ``contact`` and what it may be.
    """
    n = len(route.pulleys)
    kinds = (contact,) if isinstance(contact, str) and n == 1 else contact
    if isinstance(kinds, str) or not isinstance(kinds, (tuple, list)):
        raise ValueError(f"contact must be a tuple of one kind per pulley ({n}), each one of {KINDS}, "
                         f"or 'point' or 'arc' on a one-pulley route; got {contact!r}")
    kinds = tuple(kinds)
    if len(kinds) != n or any(k not in KINDS for k in kinds) or all(k == "none" for k in kinds):
        raise ValueError(f"contact must give one of {KINDS} on each of the {n} pulleys, touching at least one; "
                         f"got {contact!r}")
    return kinds


def forced_solve(route: Route, string: StringRoute, kinds: tuple, f0: float, xi: float, ell: float, mesh,
                 extensible: bool, guess: Solution | None = None) -> Solution:
    """The regime ``kinds`` at the load f0, whatever its margins (the caller judges it).

    The starts, in order, each a solve of that regime alone (no contact changes):

    1. the guess: warm (Newton's method, then IPOPT) if it has the same contacts, else its path;
    2. on one pulley in point contact, the elastica tails (:func:`capstan_ocp.route_paths.tail_path`);
    3. the string route at the load (:func:`capstan_ocp.route_paths.string_path`);
    4. each pulley's transition branch: its transition load located directly from the string
       route, then the regime followed from there to the load with its contacts fixed
       (:func:`capstan_ocp.route_continuation.followed`; on one cylinder, the branch through f0*).

    Raises
    ------
    ConvergenceError
        If no start converges; its detail holds each start's reason.
    """
    failures = []

    def attempt(what, **kw):
        try:
            sol = solve_route_regime(route, kinds, f0, xi, ell, mesh, extensible, **kw)
        except ConvergenceError as exc:
            failures.append(f"{what}: {detail_of(exc)}")
            return None
        sol.stats.update(start=f"{what} (the contacts forced)", steps=0)
        return sol

    sol = None
    if guess is not None:
        warm = guess if (guess.route == route and guess.kinds == kinds) else None
        sol = attempt("the guess", path=path_of(guess), warm=warm, method="newton")
        if sol is None and warm is not None:
            sol = attempt("the guess, by IPOPT", path=path_of(guess), warm=warm, method="ipopt")
    if sol is None and kinds == ("point",):
        path = tail_path(route, f0, xi, ell, "point")
        sol = None if path is None else attempt("elastica tails (point)", path=path)
    if sol is None:
        sol = attempt("the string route at the load",
                      path=string_path(route, string, f0, xi, ell, string_kinds(route, string)))
    for i, f_est in estimated_transitions(route, string, xi).items() if sol is None else ():
        if kinds[i] == "none":
            continue
        try:
            at, _ = at_transition(route, string, i, f_est, xi, ell, mesh, extensible)
        except ConvergenceError as exc:
            failures.append(f"transition of pulley {i}: {detail_of(exc)}")
            continue
        sol = followed(route, at, kinds, f0, xi, ell, mesh, extensible)
        if sol is not None:
            sol.stats.update(cold_stats(at), start=f"the transition branch of pulley {i} from f0 = {at.f0:.4g} "
                                                   f"(the contacts forced)")
            break
        if kinds[i] == "arc" and f0 < at.f0:
            _refuse_a_shrinking_arc(route, at, i, kinds, f0, xi, ell, mesh, extensible)
        failures.append(f"the transition branch of pulley {i} from f0 = {at.f0:.4g}: it ends before the load")
    if sol is None:
        raise ConvergenceError(f"no start of the forced contacts ({', '.join(kinds)}) converged at f0 = {f0:.4g}",
                               detail=f"route at f0 = {f0:.6g}, contacts forced {kinds}: " + "; ".join(failures))
    return sol
