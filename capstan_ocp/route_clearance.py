"""Which pulleys a route's taut string touches, and the string routes over fewer of them.

Geometry alone, no solve: :func:`touched_pulleys` (the pulleys the string route wraps,
:func:`capstan_ocp.route_paths.string_kinds`); :func:`why_blocked`, the geometric reason a solve
may have failed (the string route over the touched pulleys passes through a pulley); and
:func:`fewer_pulleys`, the first active sets of a rod that misses some of them, where the
string route over all of them crosses itself (:func:`crosses_itself`). The cold starts
(:mod:`capstan_ocp.route_starts`) and the entry point (:mod:`capstan_ocp.route_solver`) use them.
"""
from __future__ import annotations

import itertools
from functools import lru_cache

from .route_paths import end_arms, string_kinds, string_path
from .routes import Route, StringRoute, obstruction, string_route
from .margins import ADMISSIBILITY_TOL, self_contact_margin


@lru_cache(maxsize=64)
def touched_pulleys(route: Route) -> tuple:
    """The pulleys the taut string touches (:func:`string_kinds`), once per route."""
    return tuple(i for i, k in enumerate(string_kinds(route, string_route(route))) if k != "none")


#: Largest number of smaller sets of pulleys :func:`_blocked` tries (every set on up to 10 pulleys).
BLOCKED_SETS = 1023


def why_blocked(route: Route, string: StringRoute, ell: float) -> str:
    """The geometric reason a solve may have failed, or "": the string route over the pulleys
    the taut string touches passes through a pulley (to any depth), and which pulleys a rod
    would have to miss for its string route to clear them all."""
    touched = list(touched_pulleys(route))
    blocked = _blocked(route, touched, ell, 0.0) if len(route.pulleys) > 1 else None
    if not blocked:
        return ""
    reason, clear, complete = blocked
    left = [str(i) for i in range(len(route.pulleys)) if clear is not None and i not in clear]
    hint = (f"only a rod that misses pulley{'s' * (len(left) > 1)} {', '.join(left)} would clear them all"
            if clear is not None else "no string route over fewer of them clears every pulley" if complete else
            f"none of the first {BLOCKED_SETS} smaller sets of them clears every pulley")
    return (f"the string route over pulleys {', '.join(map(str, touched))} passes through a pulley ({reason}; "
            f"{hint})")


def _blocked(route: Route, touched: list, ell: float, depth: float) -> tuple | None:
    """``(reason, clear, complete)`` when the string route over the pulleys ``touched`` passes
    deeper than ``depth`` into a pulley of the route (:func:`capstan_ocp.routes.obstruction`),
    else None.

    ``clear`` is the largest smaller set of pulleys, in route order, whose string route exists
    (tangent spans on the sides), has end arms of positive length and passes no deeper than
    ``depth`` into any pulley (the pulleys left out passed by straight parts), or None if none
    does; ``complete`` says whether every set was tried (at most :data:`BLOCKED_SETS` are).
    """
    p = route.pulleys
    string = string_route(Route(tuple(p[i] for i in touched), route.pull0, route.pullL))
    L0, L1 = end_arms(string.route, string, ell)
    reason = obstruction(string, L0, L1, list(enumerate(p)), touched, depth)
    if reason is None:
        return None
    smaller = (list(c) for m in range(len(p), 0, -1) for c in itertools.combinations(range(len(p)), m))
    for count, keep in enumerate(k for k in smaller if k != touched):
        if count >= BLOCKED_SETS:
            return reason, None, False
        if _clearing(route, keep, ell, depth) is not None:
            return reason, keep, True
    return reason, None, True


def _clearing(route: Route, keep: list, ell: float, depth: float = 0.0) -> StringRoute | None:
    """The string route over the pulleys ``keep`` alone (in route order, the others passed by
    straight parts), if it exists (tangent spans on the sides), has end arms of positive length
    and passes no deeper than ``depth`` into any pulley of the route; else None."""
    p = route.pulleys
    try:
        sub = Route(tuple(p[i] for i in keep), route.pull0, route.pullL)
        st = string_route(sub)
    except ValueError:
        return None
    L0, L1 = end_arms(sub, st, ell)
    if min(L0, L1) > 0 and obstruction(st, L0, L1, list(enumerate(p)), keep, depth) is None:
        return st
    return None


def crosses_itself(route: Route, string: StringRoute, kinds: tuple, ell: float) -> bool:
    """Whether the string route over the pulleys that ``kinds`` touches, as a rod of unit
    thickness, touches itself: :func:`capstan_ocp.margins.self_contact_margin` of its centre
    line ``< -ADMISSIBILITY_TOL`` (two parts more than ``SELF_CONTACT_GAP`` apart along it closer
    than one thickness; its shape does not depend on the load)."""
    path = string_path(route, string, 1.0, 1.0, ell, kinds)
    return self_contact_margin(path.s, path.x, path.y) < -ADMISSIBILITY_TOL


def fewer_pulleys(route: Route, string: StringRoute, ell: float) -> list:
    """The first active sets of rods that miss some of the pulleys the taut string touches, for
    when the string route over all of them crosses itself (:func:`crosses_itself`).

    Each proper, non-empty subset of the touched pulleys, the largest first and then in route
    order (at most :data:`BLOCKED_SETS`), whose string route clears every pulley of the route
    (:func:`_clearing`) and does not cross itself: ``"arc"`` on its pulleys, ``"none"`` on the
    others. Empty when the string route over the touched pulleys does not cross itself.
    """
    kinds = string_kinds(route, string)
    touched = [i for i, k in enumerate(kinds) if k != "none"]
    if len(touched) < 2 or not crosses_itself(route, string, kinds, ell):
        return []
    out = []
    sets = (list(c) for m in range(len(touched) - 1, 0, -1) for c in itertools.combinations(touched, m))
    for keep in itertools.islice(sets, BLOCKED_SETS):
        fewer = tuple("arc" if i in keep else "none" for i in range(len(route.pulleys)))
        if _clearing(route, keep, ell) is not None and not crosses_itself(route, string, fewer, ell):
            out.append(fewer)
    return out
