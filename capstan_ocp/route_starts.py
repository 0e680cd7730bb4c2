"""Where a route's cold solve starts, and the search for its other equilibria.

A lone pulley wrapped less than half a turn, below its estimated transition load, starts as a lone
cylinder always has: from the elastica tails of a point contact
(:func:`capstan_ocp.route_paths.tail_path`). Otherwise from the string route at the load: first
each pulley's contact as its estimated transition load says, then every pulley an arc, then
every one a point. The fine rung of a cold solve is graded from the coarse rung's answer. Where the
string route crosses itself (no rod's shape) and these fail, the same starts from the string
routes over fewer of its pulleys that clear every pulley and do not cross themselves, the largest
sets first: a rod that misses the others (:func:`capstan_ocp.route_clearance.fewer_pulleys`). If
none leads to an equilibrium (bending dominates: point contacts, arms far from the tangents), from a
pulley's transition load, located directly from the string route there, down to the load by
continuation; on one pulley far below its estimated transition load (a third of it), this comes
first when the elastica tails fail. (Not past half a turn of wrap on a pulley, where a load can
have more than one equilibrium and the string route's starts decide.) Last,
the string route's starts at loads 4, 16, ... times larger, up to the string-like load where the
elastica length is a twentieth of the smallest radius, and from the first that succeeds back
down to the load by continuation, each step warm-started from the last and halved where it fails
(:func:`cold_solve`).

Past half a turn of wrap, loading from small loads and each pulley's transition branch reach the
other admissible equilibria at the load (:func:`with_alternatives`).

A start whose first contact is an arc is not tried below ``f0 = xi / (4 R^2)``, where the loaded
arm cannot bend to the pulley's radius and the arc regime has no solution (:func:`arc_reachable`):
the loading starts past half a turn all lie below it.
"""
from __future__ import annotations

import contextlib

import copy
import math
from dataclasses import replace
from functools import lru_cache

import numpy as np

from .errors import ConvergenceError, NoEquilibriumError, detail_of
from .route_clearance import fewer_pulleys
from .route_continuation import carried, continuation_step, continued, followed
from .route_paths import Path, path_of, string_kinds, string_path, tail_path
from .solution import Solution
from .route_select import select
from .route_regime_solve import coarse_rung_only, cold_stats, solve_route_regime, solver_state
from .routes import Route, StringRoute, string_route, string_wraps


#: Loads below a scene's smallest transition load from which the loading path starts, in order:
#: the route's, and the cylinder's past half a turn (:func:`capstan_ocp.solve`, there times the
#: long-arm static f0*).
LOADING_STARTS = (1e-2, 3e-2, 1e-1)


#: A load is string-like when the elastica length ``sqrt(xi / f0)`` is below this fraction of
#: the smallest contact radius: there the string route is a guess IPOPT converges from.
STRING_LIKE = 0.05

#: A cold start that fails at a load is tried at loads this factor apart above it.
BRACKET = 4.0

#: Geometric step of the continuation from the string-like load toward the wanted one.
CONTINUATION_STEP = 1.6


def cold_solve(route, string, f0, xi, ell, mesh, extensible) -> Solution:
    """A cold solve: on a lone pulley wrapped less than half a turn and below its estimated
    transition load, first the elastica tails of a point contact (:func:`_from_tails`); then the
    starts from the string route at the load (:func:`_from_starts`); where that
    string route crosses itself, the starts from the string routes over fewer of its pulleys
    (:func:`fewer_pulleys`, a rod that misses the others); on a
    route wrapped less than half a turn on every pulley, the branches from each pulley's
    transition load (:func:`_from_transitions`), these first on one pulley far below its
    transition load (:data:`DEEP`); failing them, the string route's starts at loads
    :data:`BRACKET` times larger, one after the other up to the string-like load, and from the
    first that succeeds back down to the load by continuation."""
    failures, searched = [], []  # (searched: the inadmissible solutions the search reached)
    # Far below its estimated transition load the string route is a poor guess of a lone pulley's
    # point contact (the arms lie far from its tangents), and the branch from the transition load,
    # located directly, reaches it in a few Newton steps: 15 ms instead of 252 at f0 = 1e-3 on the
    # paper's cylinder. Over several pulleys the spans keep the arms near the tangents and the
    # string route's start is the faster (10 ms against 56 on the two-pulley belt, 17 against 630
    # on the serpentine at f0 = 1e-3: bench/bench_routes.py's routes). Past half a turn of wrap a
    # load can have several equilibria: there the string route's starts, at the load or above
    # it, keep the word, and the transition branches give alternatives (with_alternatives).
    single = not two_equilibria_possible(route, string)
    estimates = estimated_transitions(route, string, xi)
    # A lone pulley wrapped less than half a turn starts below its transition load as a lone
    # cylinder always has, from the elastica tails (tail_path): 4 or 5 IPOPT iterations on the
    # coarse rung, 2 to 4 times faster than the branch from the transition load (bench/tail_start.md).
    sol = _from_tails(route, f0, xi, ell, mesh, extensible, estimates, failures) if single else None
    deep = single and len(estimates) == 1 and all(f0 < DEEP * f for f in estimates.values())
    if sol is None and deep:
        sol = _from_transitions(route, string, f0, xi, ell, mesh, extensible, failures)
    if sol is None and single:
        sol = _from_starts(route, string, f0, xi, ell, mesh, extensible, failures)
    elif sol is None:
        with coarse_rung_only():  # the search below follows if they fail
            sol = _from_starts(route, string, f0, xi, ell, mesh, extensible, failures)
    # A string route that crosses itself is no rod's shape (its starts fail self_contact): the
    # natural start of a rod that misses a pulley is the string route over the others, e.g. the
    # drive pulley alone of tests/test_route_guards.py's DOWN. (Loading from small loads reached
    # that answer only while the string path's angle jumped by 2 pi: from the continuous angle its
    # point/point start is an admissible rod over both pulleys whose branch ends at the next step.)
    for fewer in fewer_pulleys(route, string, ell) if sol is None else ():
        sol = _from_starts(route, string, f0, xi, ell, mesh, extensible, failures, fewer)
        if sol is not None:
            break
    if sol is None and single and not deep:
        sol = _from_transitions(route, string, f0, xi, ell, mesh, extensible, failures)
    if sol is None and not single:
        # Past half a turn the string route's starts can miss every equilibrium (on one cylinder
        # at phi = 230 to 300 degrees, d = 5, mu = 0.35: levers, where the string route's arms
        # cross), which loading or a transition branch reaches: 0.3 s, where bracketing up to
        # the string-like load took 1.1 s to fail at phi = 250 degrees and f0 = 1e-3.
        found = _searched(route, string, f0, xi, ell, mesh, extensible, searched)
        if not found:
            found = _from_the_tails_past_half_a_turn(route, f0, xi, ell, mesh, extensible, estimates, failures)
        if found:
            sol, sol.alternatives = found[0], tuple(found[1:])
    if sol is not None:
        sol.stats.setdefault("steps", 0)
        return noted_refused(sol, (*_refused_at(failures), *searched))
    at_load = list(failures)
    Rmin = min(q.R for q in route.pulleys)
    f_s = xi / (STRING_LIKE * Rmin) ** 2
    f = f0
    while sol is None and f < f_s:
        f = min(f * BRACKET, f_s)
        # Past half a turn, as at the load: a start whose coarse rung converges to nothing is not
        # tried again by IPOPT on the fine mesh (0.2 s each time at phi = 200 deg, f0 = 0.5).
        with coarse_rung_only() if not single else contextlib.nullcontext():
            sol = _from_starts(route, string, f, xi, ell, mesh, extensible, failures)
    if sol is None:
        sol = _by_continuation_in_mu(route, f0, xi, ell, mesh, extensible, failures)
        f = f0 if sol is not None else f
    reasons = "; ".join(text for _, text in failures[:3])
    if sol is None:
        if not any(refused for refused, _ in failures):  # failed solves prove nothing
            raise ConvergenceError(f"no start converged for the route at f0 = {f0:.4g}: whether an equilibrium "
                                   f"exists there is not known.",
                                   detail=f"route at f0 = {f0:.6g}: no start converged ({reasons})")
        # Which edge of the model it is, when every start at the load says the same.
        touch = at_load and all("fail self_contact" in text for _, text in at_load)
        edge = ": the rod would touch itself, and self-contact is not modelled" if touch else ""
        why = edge or ": the solutions that its starts reach each violate a sign condition"
        exc = NoEquilibriumError(f"no admissible equilibrium of the route at f0 = {f0:.4g}{why}.",
                                 detail=f"route at f0 = {f0:.6g}: no admissible equilibrium{edge} ({reasons})")
        # The inadmissible solutions the starts at the load reached, for a caller's words (co.solve's
        # refusal names the cylinder's edges from them: capstan_ocp.refusals.edge_of).
        exc.refused_all = _refused_at(at_load)
        raise exc
    if f == f0:  # (reached at the load by continuation in mu)
        return noted_refused(sol, _refused_at(at_load))
    start, cold = sol.stats["start"], cold_stats(sol)
    step = math.log(CONTINUATION_STEP)
    try:
        sol = carried(route, sol, f0, xi, ell, mesh, extensible, step)
    except (ConvergenceError, NoEquilibriumError) as exc:
        ended = type(exc)(f"no admissible equilibrium of the route at f0 = {f0:.4g}: the branch from the larger load "
                          f"{f:.4g}, where a start succeeded, ends before it.",
                          detail=f"route at f0 = {f0:.6g}: no admissible equilibrium ({reasons}; by continuation from "
                                 f"f0 = {f:.4g}: {detail_of(exc)})")
        ended.refused_all = _refused_at(at_load)
        raise ended from None
    sol.stats.update(cold, steps=max(1, int(math.ceil(math.log(f / f0) / step))),
                     start=f"{start} at f0 = {f:.4g}, then continuation")
    return noted_refused(sol, _refused_at(at_load))


#: A cold solve over one pulley starts from its transition load first when the load is below this
#: fraction of its estimated transition load (:func:`cold_solve`).
DEEP = 1 / 3


def at_transition(route, string, i, f_est, xi, ell, mesh, extensible) -> tuple:
    """Pulley i's transition solution, located directly from the string route at its estimated
    load ``f_est`` (every other pulley's contact as estimated there), and those contact kinds."""
    first = string_kinds(route, string)
    path = string_path(route, string, f_est, xi, ell, first)
    kinds = list(_estimated_kinds(route, path, first, xi))
    kinds[i] = "point"
    at = solve_route_regime(route, tuple(kinds), f_est, xi, ell, mesh, extensible, path=path, transition=i)
    if not at.f0 > 0:
        raise ConvergenceError(f"the transition problem of pulley {i} converged to f0 = {at.f0:.3g}, not a load")
    return at, kinds


def _from_tails(route, f0, xi, ell, mesh, extensible, estimates: dict, failures: list) -> Solution | None:
    """A lone pulley's load below its estimated transition load, from the elastica-tail path
    (:func:`capstan_ocp.route_paths.tail_path`) of a point contact, the active set changing it
    if its sign conditions fail. None above that load (the string route is as good a start
    there: the same time, measured in bench/one_code_path.md), on a route with no such path, or
    if it fails."""
    if not estimates or f0 >= min(estimates.values()):
        return None
    kind = "point"
    path = tail_path(route, f0, xi, ell, kind)
    if path is None:
        return None
    try:
        sol = select(route, (kind,), f0, xi, ell, mesh, extensible, path, None, "ipopt")
    except (ConvergenceError, NoEquilibriumError) as exc:
        failures.append((_proof(exc), f"from the elastica tails ({kind}): {detail_of(exc)}"))
        return None
    sol.stats["start"] = f"elastica tails ({kind})"
    return sol


#: Friction from which :func:`_by_continuation_in_mu` follows the load, and its largest step (a factor in mu).
MU_FROM, MU_STEP = 1.0, 1.25


def _by_continuation_in_mu(route, f0, xi, ell, mesh, extensible, failures: list) -> Solution | None:
    """The load's equilibrium reached by continuation in mu, every pulley's mu scaled by one factor
    from a largest of :data:`MU_FROM`, in geometric steps of at most :data:`MU_STEP`; None if the
    route's largest mu is not above MU_FROM, or the path fails (its reason is appended to
    ``failures``).

    The last start before a refusal. At large mu the string route's guesses are far off (its
    tension grows as ``exp(mu phi)``, 1e68 at mu = 50, where IPOPT diverges at once), yet the
    equilibrium can be there: at d = 5, f0 = 0.02 on one cylinder the arc followed from mu = 0.35
    to 50 keeps every margin (fl/f0 = 610.69; the rod's tension is then 12 EA, far past the
    inextensible model's strains). Each step is the route's stepper
    (:func:`capstan_ocp.route_continuation.continuation_step`), its contacts changed where a margin asks.
    """
    top = max(q.mu for q in route.pulleys)
    if not top > MU_FROM * (1 + 1e-9):  # (the first route's largest mu is MU_FROM to round-off: no recursion)
        return None
    n = max(2, int(math.ceil(math.log(top / MU_FROM) / math.log(MU_STEP))) + 1)

    def scaled(t):
        return Route(tuple(replace(q, mu=q.mu * t) for q in route.pulleys), route.pull0, route.pullL, route.phi)

    factors = np.geomspace(MU_FROM / top, 1.0, n)
    try:
        first = scaled(factors[0])
        sol = cold_solve(first, string_route(first), f0, xi, ell, mesh, extensible)
        for t in factors[1:]:
            sol = continuation_step(scaled(float(t)), sol, f0, xi, ell, mesh, extensible, "newton")
    except (ConvergenceError, NoEquilibriumError) as exc:
        failures.append((False, f"continuation in mu from {MU_FROM:g}: {detail_of(exc)}"))
        return None
    sol.stats.update(start=f"continuation in mu from {MU_FROM:g} ({n} steps)", steps=n - 1)
    return sol


def noted_refused(sol: Solution, refused) -> Solution:
    """``sol`` with the inadmissible solutions that the starts and the search reached at its load
    (``refused``) noted in ``sol.stats["refused"]``: one entry per set of contact kinds,
    ``{"kinds": "arc", "violates": {margin: its worst value}}`` (each failing margin, e.g.
    ``{"self_contact": -0.049}``), for the words of a refusal of the load all the same
    (:func:`capstan_ocp.stability_rule.checked`: the answer unstable, the others refused by their
    margins). Solutions at another load (a bracket's) are left out."""
    notes = {n["kinds"]: n for n in sol.stats.get("refused", ())}
    for r in refused:
        if r is None or r.admissible or abs(r.f0 - sol.f0) > 1e-9 * abs(sol.f0):
            continue
        key = "+".join(r.kinds)
        worst = notes.setdefault(key, {"kinds": key, "violates": {}})["violates"]
        for k in r.failing:
            worst[k] = min(float(r.margins[k]), worst.get(k, math.inf))
    if notes:
        sol.stats["refused"] = list(notes.values())
    return sol


def _refused_at(failures: list) -> tuple:
    """The inadmissible solutions that the failed starts reached (each refusal's ``refused``)."""
    return tuple(r.refused for r, _ in failures if getattr(r, "refused", None) is not None)


def _proof(exc) -> "NoEquilibriumError | bool":
    """What a failed start proves, for ``failures``: the refusal itself (a NoEquilibriumError, its
    ``refused`` solution kept), or False for a solve that did not converge (which proves nothing)."""
    return exc if isinstance(exc, NoEquilibriumError) else False


def _from_the_tails_past_half_a_turn(route, f0, xi, ell, mesh, extensible, estimates: dict, failures: list) -> list:
    """A lone pulley wrapped past half a turn where the string route's starts and the search fail:
    the elastica tails' start (:func:`capstan_ocp.route_paths.tail_path`) at the load, the regime on
    its side of the estimated transition load first, then loading from the tails at
    :data:`LOADING_STARTS` times that estimate; the first admissible equilibrium reached, as a list
    (empty if none; the reasons are appended to ``failures``).

    These are the lone cylinder's own cold start and loading path. On the recorded loads they reach
    equilibria that no start from the string route does: at d = 1, mu = 1, phi = 200 degrees,
    f0 = f0*/3 the tails at the load; at d = 1, mu = 1, phi = 300 degrees, f0 = 3 f0* and
    f0 = 0.01, and at d = 5, mu = 2, phi = 250 degrees, f0 = 0.9 f0*, loading from the tails.
    """
    if len(route.pulleys) != 1 or not estimates:
        return []
    f_est = estimates[0]
    for kind in (("point", "arc") if f0 <= f_est else ("arc", "point")):
        if not arc_reachable(route, (kind,), f0, xi):
            failures.append((False, f"from the elastica tails ({kind}): not tried, {NO_ARC}"))
            continue
        path = tail_path(route, f0, xi, ell, kind)
        if path is None:
            return []
        try:
            with coarse_rung_only():  # the other kind and loading follow: no IPOPT retry on the fine mesh
                sol = select(route, (kind,), f0, xi, ell, mesh, extensible, path, None, "ipopt")
        except (ConvergenceError, NoEquilibriumError) as exc:
            failures.append((_proof(exc), f"from the elastica tails ({kind}): {detail_of(exc)}"))
            continue
        sol.stats["start"] = f"{SEARCHED}elastica tails ({kind})"
        return [sol]
    for k in LOADING_STARTS:
        start = k * f_est
        if start >= f0:
            break
        try:
            with coarse_rung_only():  # a higher start follows
                first = select(route, ("point",), start, xi, ell, mesh, extensible,
                               tail_path(route, start, xi, ell, "point"), None, "ipopt")
        except (ConvergenceError, NoEquilibriumError):
            continue  # no admissible equilibrium there (below the pole): start higher
        sol = continued(route, first, f0, xi, ell, mesh, extensible)
        if sol is None:
            failures.append((False, f"{LOADING} the elastica tails at f0 = {start:.4g}: the path ends before the load"))
            return []
        sol.stats["start"] = f"{SEARCHED}{LOADING} f0 = {start:.4g} (the elastica tails)"
        return [sol]
    return []


def _from_transitions(route, string, f0, xi, ell, mesh, extensible, failures: list) -> Solution | None:
    """The load reached from a pulley's transition solution by continuation in f0 (the active set
    changing contacts on the way), trying the pulleys from the largest estimated transition load
    down; None if none reaches it."""
    for i, f_est in sorted(estimated_transitions(route, string, xi).items(), key=lambda kv: -kv[1]):
        try:
            at, _ = at_transition(route, string, i, f_est, xi, ell, mesh, extensible)
        except ConvergenceError as exc:
            failures.append((False, f"transition of pulley {i}: {detail_of(exc)}"))
            continue
        sol = continued(route, at, f0, xi, ell, mesh, extensible)
        if sol is not None:
            sol.stats.update(cold_stats(at), start=f"transition of pulley {i} at f0 = {at.f0:.4g}, then continuation")
            return sol
        failures.append((False, f"from the transition of pulley {i} at f0 = {at.f0:.4g}: the path ends before "
                                f"the load"))
    return None


def _from_starts(route, string, f0, xi, ell, mesh, extensible, failures: list,
                 kinds: tuple | None = None) -> Solution | None:
    """The active set from the string route's path at f0, from each first active set in turn:
    the estimated one (:func:`_estimated_kinds`), every touched pulley an arc, every one a point
    (the bending-dominated start). None if all fail; their reasons are appended to ``failures``.

    ``kinds`` ("arc" or "none" on each pulley; default :func:`string_kinds`) chooses the pulleys
    touched: the path is then the string route over those alone (:func:`string_path`).
    """
    kinds = string_kinds(route, string) if kinds is None else tuple(kinds)
    path = string_path(route, string, f0, xi, ell, kinds)
    starts = [_estimated_kinds(route, path, kinds, xi), kinds, tuple("point" if k == "arc" else k for k in kinds)]
    for start in dict.fromkeys(starts):  # in order, each once
        if not arc_reachable(route, start, f0, xi):
            failures.append((False, f"at f0 = {f0:.4g} from {'+'.join(start)}: not tried, {NO_ARC}"))
            continue
        try:
            sol = select(route, start, f0, xi, ell, mesh, extensible, path, None, "ipopt")
            sol.stats["start"] = ",".join(start)
            return sol
        except (ConvergenceError, NoEquilibriumError) as exc:
            failures.append((_proof(exc), f"at f0 = {f0:.4g} from {'+'.join(start)}: {detail_of(exc)}"))
    return None


#: How a start :func:`arc_reachable` rules out is recorded among a cold solve's failures.
NO_ARC = "the first contact an arc below f0 = xi / (4 R^2), where the loaded arm cannot bend to the pulley's radius"

#: Fraction of the bound ``xi / (4 R^2)`` below which :func:`arc_reachable` rules an arc out: the
#: bound holds exactly for the equations, and on the mesh to the discretisation's error (far below 1%).
ARC_BOUND = 0.99


def arc_reachable(route: Route, kinds: tuple, f0: float, xi: float) -> bool:
    """Whether the regime ``kinds`` can have a solution at f0, as far as the loaded arm says: False
    where the first pulley it touches is an arc and ``f0 < ARC_BOUND xi / (4 R^2)`` (R that pulley's
    radius of the centre line).

    The loaded arm, from ``s = 0`` to the first contact, is free: its force is the load, ``|n| = f0``,
    and the first integral of a free arm (docs/model.md, "Equations") is
    ``xi kappa^2 / 2 + n1 = n1(0)``, with ``kappa(0) = 0`` at the pulled end. As ``|n1| <= f0``,
    ``xi kappa^2 / 2 <= 2 f0`` on the whole arm: ``|kappa| <= 2 sqrt(f0 / xi)``. An arc's touch-down
    carries no moment jump (no concentrated force there with friction, no friction moment without),
    so the arm's curvature there is the arc's, ``1/R``: an arc needs ``f0 >= xi / (4 R^2)``. (The
    extensible rod obeys the same equations in deformed arclength, with the deformed curvature.)
    Below that load the arc regime has no solution at all, admissible or not, and a start from it
    can only fail (IPOPT's 100 iterations on the coarse rung and then as many on the fine one: 0.3 s
    at phi = 250 degrees, d = 5, f0 = 3e-5). Its long-arm transition load ``xi / (4 R^2 sin^2(phi/4))``
    (:func:`estimated_transitions`) is above the bound: the loading starts at 0.01 to 0.1 times it
    (:data:`LOADING_STARTS`) are below it, past half a turn, on every pulley.
    """
    touched = [k for k in kinds if k != "none"]
    if not touched or touched[0] != "arc":
        return True
    q = route.pulleys[next(i for i, k in enumerate(kinds) if k != "none")]
    return 4 * q.R ** 2 * f0 / xi >= ARC_BOUND


def _estimated_kinds(route: Route, path: Path, kinds: tuple, xi: float) -> tuple:
    """The first active set: on each wrapped pulley a point below the long-arm static transition
    load ``xi / (4 R^2 sin^2(phi/4))`` of its string wrap phi, at its incoming string tension,
    an arc above it (:func:`capstan_ocp.guess.transition_guess` on one cylinder)."""
    out = list(kinds)
    for i, (kind, a, b, _) in path.contacts.items():
        q = route.pulleys[i]
        wrap = (b - a) / q.R
        tension = float(np.hypot(*path.force(a - 1e-9)))
        if wrap > 0 and tension < xi / (4 * q.R ** 2 * math.sin(wrap / 4) ** 2):
            out[i] = "point"
    return tuple(out)


# --------------------------------------------------------------------------- two equilibria

def _touched_wraps(route: Route, string: StringRoute) -> dict:
    """pulley index -> wrap angle of the string route over the pulleys it touches (those it
    clears, :func:`string_kinds`, left out: the string route then goes straight past them)."""
    return string_wraps(route, [i for i, k in enumerate(string_kinds(route, string)) if k != "none"])


def two_equilibria_possible(route: Route, string: StringRoute) -> bool:
    """Whether a load can have two admissible equilibria: some pulley that the string route wraps
    by more than half a turn (on one cylinder, load lines that meet below it, phi > pi, where a
    second equilibrium appears past phi ~ 200 degrees)."""
    return any(w > math.pi for w in _touched_wraps(route, string).values())


def estimated_transitions(route: Route, string: StringRoute, xi: float) -> dict:
    """Each touched pulley's estimated transition load, ``xi / (4 R^2 sin^2(phi/4))`` at its string wrap phi."""
    return {i: xi / (4 * route.pulleys[i].R ** 2 * math.sin(w / 4) ** 2)
            for i, w in _touched_wraps(route, string).items() if w > 0}


def with_alternatives(route, string, cold, xi, ell, mesh, extensible) -> Solution:
    """The cold solve, with the other admissible equilibria that :func:`_searched` reaches as
    ``alternatives`` (those different from it in a contact kind, or by 1e-7 in fl/f0)."""
    refused = []
    cold.alternatives = tuple(s for s in _searched(route, string, cold.f0, xi, ell, mesh, extensible, refused)
                              if not _same(s, cold))
    return noted_refused(cold, refused)


def _searched(route, string, f0, xi, ell, mesh, extensible, refused: list | None = None) -> list:
    """The admissible equilibria at f0 that two more ways than the cold solve reach, each once.

    1. Loading: continuation in f0 from a small load, the first of
       :data:`LOADING_STARTS` times the smallest estimated transition load
       of the route's pulleys (:func:`estimated_transitions`) at which a solve from the string
       route succeeds.
    2. Each pulley's transition branch: its transition load located directly (the problem of
       :func:`capstan_ocp.route_transition`, solved from the string route at its estimated load), then
       that branch followed in f0 to the load with its contacts fixed (on one cylinder, the
       branch through f0*).

    What they reach at the load is kept if admissible and different from the others (in a
    contact kind, or by 1e-7 in fl/f0), in that order; ``stats["start"]`` says which way. The
    inadmissible ones are appended to ``refused``, if given (:func:`noted_refused`).

    When the cold solve succeeds it stays the answer. Loading from small loads does not pick one equilibrium
    either: below the pole of the point branch a rod has two lever-like equilibria, with the
    contact next to one end or the other. On one cylinder at phi = 200 degrees and d = 5,
    mu = 0.35, the lever next to the loaded end (fl/f0 = 0.0203 at f0 = 1e-5) carries on by
    continuation to fl/f0 = 7.7e-4 at f0 = 3e-3, where the string route's equilibrium, the
    one that :func:`capstan_ocp.solve` returns, has fl/f0 = 1.748.
    """
    estimates = estimated_transitions(route, string, xi)
    found = []
    for k in LOADING_STARTS:
        start = k * min(estimates.values())
        if start >= f0:
            break
        sol = _kept(_loading_start(route, k, xi, ell, mesh, extensible, solver_state()))
        if sol is not None:
            found.append((continued(route, sol, f0, xi, ell, mesh, extensible), f"{LOADING} f0 = {start:.4g}"))
            break
    for i in estimates:
        kept = _transition_start(route, i, xi, ell, mesh, extensible, solver_state())
        if kept is None:
            continue
        at, kinds = _kept(kept[0]), list(kept[1])
        # The branch on the load's side of the transition, followed with its contacts fixed: its
        # solutions next to the transition may fail a margin (arms that cross there), what it
        # reaches at the load is judged by the margins.
        kinds[i] = "point" if f0 < at.f0 else "arc"
        first = _at_the_transition_in(route, at, tuple(kinds), xi, ell, mesh, extensible) if kinds[i] == "arc" else at
        found.append((followed(route, first, tuple(kinds), f0, xi, ell, mesh, extensible),
                      f"the transition branch of pulley {i} from f0 = {at.f0:.4g}"))
    out = []
    for s, start in found:
        if s is not None and not s.admissible and refused is not None:
            refused.append(s)
        if s is not None and s.admissible and not any(_same(s, o) for o in out):
            s.stats["start"] = f"{SEARCHED}{start}"
            out.append(s)
    return out


# The search's starts do not depend on the load: loading's first start (at a share of the smallest
# estimated transition load) and each pulley's transition solution are the same for every load of
# a scene. They are solved once per scene, mesh and solver choice and kept (past half a turn they
# cost 135 to 205 ms CPU a load at d = 5, mu = 0.35, phi = 250 degrees: bench/start_costs.md), and
# each use gets its own copy of the solution's stats (a caller writes its start there).
@lru_cache(maxsize=128)
def _loading_start(route, k, xi, ell, mesh, extensible, state) -> Solution | None:
    """Loading's start at ``k`` times the smallest estimated transition load, from the string route
    (:func:`_from_starts`), or None; ``state`` is :func:`solver_state` (part of the key)."""
    string = string_route(route)
    start = k * min(estimated_transitions(route, string, xi).values())
    return _from_starts(route, string, start, xi, ell, mesh, extensible, [])


@lru_cache(maxsize=128)
def _transition_start(route, i, xi, ell, mesh, extensible, state) -> tuple | None:
    """Pulley i's transition solution and contact kinds (:func:`at_transition` at its estimated
    load), or None where it does not converge; ``state`` is :func:`solver_state` (part of the key)."""
    string = string_route(route)
    try:
        at, kinds = at_transition(route, string, i, estimated_transitions(route, string, xi)[i], xi, ell, mesh,
                                  extensible)
    except ConvergenceError:
        return None
    return at, tuple(kinds)


def _kept(sol: Solution | None) -> Solution | None:
    """A kept solution for one use: the same values, its own stats."""
    if sol is None:
        return None
    out = copy.copy(sol)
    out.stats = dict(sol.stats)
    return out


#: Largest relative difference in fl/f0 of the transition solution and the same equilibrium solved in
#: the regime of its branch at the same load (:func:`_at_the_transition_in`): the two meshes are
#: graded apart, so they agree to the discretisation's error, not to round-off.
SAME_AT_TRANSITION = 1e-6


def _at_the_transition_in(route, at: Solution, kinds: tuple, xi, ell, mesh, extensible) -> Solution:
    """The transition solution ``at`` solved again in the regime ``kinds`` of the branch to follow, at
    its own load ``at.f0``: the first point of the branch, from which every step is warm.

    At the transition load the point contact at its curvature bound and the arc of zero wrap are one
    equilibrium, so both regimes have that root there, and their solve from ``at``'s path converges in
    a few iterations (6 at phi = 300 degrees, d = 5, mu = 0.35). From the transition problem's own
    solution (f0 an unknown: another NLP) every step of :func:`capstan_ocp.route_continuation.followed`
    would be a cold IPOPT solve of its own, and each failed step IPOPT's 100 iterations: 6 of them
    (0.7 s) before the step, halved six times, came close enough to f0* at that scene. ``at`` itself
    where that solve fails or lands on another equilibrium (fl/f0 apart by more than
    :data:`SAME_AT_TRANSITION`).

    Used for the arc side of the transition only. On the point side the first cold step from ``at``
    converges at once, and where it lands is what the search has always reported: at phi = 359
    degrees, d = 5, mu = 0.35 it leaves the branch through f0* for the lever (fl/f0 = 0.994), while
    the branch itself, followed warm from f0* = 2.54e-3 down, runs into a pole (fl/f0 past 7000 at
    f0 = 5.2e-4) and ends there after 300 steps (0.8 s), reaching nothing admissible."""
    try:
        with coarse_rung_only():
            sol = solve_route_regime(route, kinds, at.f0, xi, ell, mesh, extensible, path=path_of(at))
    except ConvergenceError:
        return at
    return sol if abs(sol.ratio / at.ratio - 1) < SAME_AT_TRANSITION else at


#: How ``stats["start"]`` of an equilibrium that :func:`_searched` found begins; ``LOADING`` follows
#: for the one that loading from small loads reached.
SEARCHED, LOADING = "searched: ", "loading from"


def found_by(start: str) -> str:
    """How the selection reached an answer, in words, from its ``stats["start"]``: the string
    route at the load (the rule's first way), else loading from small loads or a pulley's
    transition branch (:func:`_searched`). The words of :class:`capstan_ocp.MultipleEquilibriaWarning`
    for :func:`capstan_ocp.solve` and :func:`capstan_ocp.solve_route` alike."""
    if start.startswith(SEARCHED + LOADING):
        return "the one that loading from small loads reaches, the string route's starts failing"
    if start.startswith(SEARCHED):
        return "the one on the transition branch, the string route's starts failing"
    return "the one reached from the string route"


def tested_words(other) -> str:
    """What a :class:`capstan_ocp.MultipleEquilibriaWarning` says of the other equilibrium's stability:
    its verdict where the stability rule tested it, else how to test it (admissible is not stable)."""
    report = other.tested
    if report is None:
        return ", its stability not tested (sol.alternatives[0].stable tests it)"
    return f", stable = {report.stable}"


def _same(a: Solution, b: Solution) -> bool:
    return a.kinds == b.kinds and abs(a.ratio / b.ratio - 1) < 1e-7
