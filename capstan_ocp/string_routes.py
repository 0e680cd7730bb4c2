"""The string route: the rod over a route's pulleys as a filament with no bending stiffness.

The filament has no thickness beyond the one that sets the centre line's radius
``R_i = (1 + d_i) / 2`` on pulley i. Every free span is a straight common tangent, every pulley
is wrapped by an arc, and the tension grows by the classic capstan factor ``exp(mu_i phi_i)`` on
each pulley, the whole rod sliding toward the driving end:

    fl / f0 = exp(sum_i mu_i phi_i).

That is what belt-drive and cable-routing tools compute, the law a route with bending is to be
compared with, and the starting point of a route's contact selection (each contact an arc). With
the travel direction ``t`` and ``J t`` its left normal (``t`` turned by +90 degrees), a tangent
line touches pulley i at ``c_i + sigma_i R_i J t``, ``sigma = +1`` on the right, ``-1`` on the left
(:mod:`capstan_ocp.pulleys`). Also here: the one length rule of every entry point
(:func:`default_length`) and the test of a string route's spans and arcs against other pulleys
(:func:`obstruction`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .pulleys import Pulley, Route

__all__ = ["StringRoute", "string_route", "string_wraps", "default_length", "obstruction", "ROD_LENGTH", "XI",
           "GRAZE"]

#: The paper's rod, in thicknesses: the default length of every one-pulley scene (:func:`default_length`).
ROD_LENGTH = 40.0

#: The default bending stiffness ``xi = I / (A H^2)``: 1/12, a rectangular section.
XI = 1.0 / 12.0

@dataclass(frozen=True)
class StringRoute:
    """The string limit of a route: straight spans, every pulley wrapped by an arc.

    Attributes
    ----------
    route : Route
    touchdown, liftoff : ndarray, shape (n, 2)
        Where the centre line meets and leaves each pulley's contact circle.
    wraps : ndarray, shape (n,)
        The angle wrapped on each pulley, radians, in [0, 2 pi).
    spans : ndarray, shape (n - 1,)
        Lengths of the free spans between successive pulleys.
    directions : ndarray, shape (n + 1,)
        Travel direction (angle) of each straight part: the incoming line, the spans, the outgoing line.
    factors : ndarray, shape (n,)
        ``exp(mu_i phi_i)``: the tension's growth on each pulley.
    ratio : float
        ``fl / f0 = exp(sum mu_i phi_i)``.
    """

    route: Route
    touchdown: np.ndarray
    liftoff: np.ndarray
    wraps: np.ndarray
    spans: np.ndarray
    directions: np.ndarray
    factors: np.ndarray
    ratio: float

    @property
    def wrapped_length(self) -> np.ndarray:
        """Length of the centre line on each pulley, ``R_i phi_i``."""
        return np.array([p.R for p in self.route.pulleys]) * self.wraps


def _tangent_direction(a: Pulley, b: Pulley) -> float:
    """Travel direction of the common tangent from pulley a to pulley b.

    With ``D = c_b - c_a`` and ``k = sigma_b R_b - sigma_a R_a``, the line touching a at
    ``c_a + sigma_a R_a J t`` and b at ``c_b + sigma_b R_b J t`` is parallel to t exactly
    when ``D x t = k`` (``(J t) x t = -1``), so ``theta = theta_D + asin(k / |D|)``, the root
    with ``D . t > 0`` (travelling from a toward b).
    """
    D = np.subtract(b.center, a.center)
    dist = float(np.hypot(*D))
    k = b.sigma * b.R - a.sigma * a.R
    if dist <= abs(k):
        raise ValueError(f"pulleys at {a.center} and {b.center} are too close for a tangent span on these sides: "
                         f"their distance {dist:.6g} must exceed {abs(k):.6g} (the contact radii, "
                         f"{'summed' if a.sigma != b.sigma else 'differenced'})")
    return math.atan2(D[1], D[0]) + math.asin(k / dist)


def string_route(route: Route) -> StringRoute:
    """The route's string limit: tangent spans, the wraps, and the classic law ``exp(sum mu_i phi_i)``.

    Parameters
    ----------
    route : Route

    Returns
    -------
    StringRoute

    Raises
    ------
    ValueError
        If two successive pulleys are too close for a tangent span on their sides.

    Examples
    --------
    >>> import math, capstan_ocp.routes as rt
    >>> s = rt.string_route(rt.Route.single(5.0, 0.35, phi=math.pi / 2))
    >>> round(float(s.wraps[0]), 12) == round(math.pi / 2, 12), round(s.ratio, 6)
    (True, 1.73287)
    """
    # Kept on the route itself (a frozen Route's instance dictionary): a sweep's points share their
    # line's Route, and each asks for its string (the stability rule's half turn), 40 us a time.
    # By identity, not equality: routes equal as numbers may differ in the sign of a zero, and
    # atan2 reads it.
    kept = route.__dict__.get("_string")
    if kept is not None:
        return kept
    st = _string_route(route)
    for a in (st.touchdown, st.liftoff, st.wraps, st.spans, st.directions, st.factors):
        a.flags.writeable = False  # (shared by every caller)
    object.__setattr__(route, "_string", st)
    return st


def _string_route(route: Route) -> StringRoute:
    p = route.pulleys
    directions = [math.atan2(-route.pull0[1], -route.pull0[0])]
    directions += [_tangent_direction(a, b) for a, b in zip(p[:-1], p[1:])]
    directions.append(math.atan2(route.pullL[1], route.pullL[0]))

    def point(pulley: Pulley, theta: float) -> np.ndarray:
        t = np.array([math.cos(theta), math.sin(theta)])
        return np.asarray(pulley.center) + pulley.sigma * pulley.R * np.array([-t[1], t[0]])

    touchdown = np.array([point(q, directions[i]) for i, q in enumerate(p)])
    liftoff = np.array([point(q, directions[i + 1]) for i, q in enumerate(p)])
    # On a right-hand pulley the rod turns clockwise: the wrap is the clockwise angle from the
    # incoming to the outgoing direction (counter-clockwise on the left).
    wraps = np.array([(-q.sigma * (directions[i + 1] - directions[i])) % (2 * math.pi) for i, q in enumerate(p)])
    spans = np.array([float(np.hypot(*(touchdown[i + 1] - liftoff[i]))) for i in range(len(p) - 1)])
    factors = np.exp([q.mu * w for q, w in zip(p, wraps)])
    return StringRoute(route, touchdown, liftoff, wraps, spans, np.array(directions), factors,
                       float(np.prod(factors)))


def string_wraps(route: Route, touched) -> dict:
    """The wrap of each touched pulley in the string route of the touched pulleys alone.

    The pulleys left out are passed by straight parts: the string route of the route made of
    ``route.pulleys[i]`` for i in ``touched`` (in route order, the same pull directions).

    Parameters
    ----------
    route : Route
    touched : iterable of int
        Indices of the pulleys in contact.

    Returns
    -------
    dict
        pulley index -> its wrap ``phi_i``, radians (empty when nothing is touched).

    Raises
    ------
    ValueError
        If two successive touched pulleys have no tangent span on their sides.

    Examples
    --------
    Two pulleys pulled straight down at both ends: without the second, the first is wrapped by
    half a turn.

    >>> import math
    >>> from capstan_ocp.routes import Pulley, Route, string_wraps
    >>> r = Route([Pulley((0, 0), 5, 0.35, "right"), Pulley((150, 7.5), 8, 0.2, "left")], (0, -1), (0, -1))
    >>> {i: round(math.degrees(w), 9) for i, w in string_wraps(r, [0]).items()}
    {0: 180.0}
    """
    touched = sorted(set(int(i) for i in touched))
    if not touched:
        return {}
    sub = route if len(touched) == len(route.pulleys) else Route(
        tuple(route.pulleys[i] for i in touched), route.pull0, route.pullL)
    return {i: float(w) for i, w in zip(touched, string_route(sub).wraps)}


def default_length(route) -> float:
    """The rod length of a route scene whose ``ell`` is not given: the paper's rod past the first pulley.

    .. math::

        \\ell = 40 + \\sum_{i=1}^{n-1} \\left(L_{i-1,i} + R_i \\varphi_i\\right)

    on the string route over every pulley (:func:`string_route`): ``L_{i-1,i}`` the span from
    pulley i - 1 to pulley i, ``R_i phi_i`` the length wrapped on pulley i. One pulley gets
    :data:`ROD_LENGTH` = 40 thicknesses, the paper's rod and the default of
    :func:`capstan_ocp.solve` whatever d, mu and phi; more pulleys get the spans and wraps they
    add, so that the two end arms (``route_paths.end_arms``, each half of ``ell`` less the
    string route's length between the load lines) are those of the first pulley alone on the
    paper's rod, ``L0 = L1 = (40 - R_0 phi_0) / 2``. That is the one rule of every entry point
    given no ``ell`` (docs/routes.md, "The rod's length"): an explicit ``ell`` is used as given.

    The rule reads the string route over *every* pulley: where the taut string clears an
    intermediate pulley (a solve leaves it untouched), it still counts that pulley wrapped on
    its side, so the default is longer than the string route the solve uses, never shorter.
    The default is long enough for a solve (``check_route``: end arms of positive length)
    whenever ``R_0 phi_0 < 40`` on the first pulley; past that, give ``ell``.

    Parameters
    ----------
    route : Route or RouteScene
        A route, or a route scene (the rule for its route, whatever ``ell`` the scene holds).

    Returns
    -------
    float
        The rod length in thicknesses.

    Raises
    ------
    ValueError
        If two successive pulleys are too close for a tangent span on their sides.

    Examples
    --------
    >>> import math
    >>> from capstan_ocp.routes import Pulley, Route, default_length, string_route
    >>> default_length(Route.single(5.0, 0.35, phi=math.pi / 2))
    40.0
    >>> r = Route([Pulley((0, 0), 5, 0.35, "right"), Pulley((150, 7.5), 8, 0.2, "left")], (0, -1), (0, 1))
    >>> st = string_route(r)
    >>> math.isclose(default_length(r), 40 + st.spans[0] + r.pulleys[1].R * st.wraps[1], rel_tol=1e-15)
    True
    """
    string = string_route(getattr(route, "route", route))  # (a RouteScene holds its route)
    return ROD_LENGTH + float(string.spans.sum() + string.wrapped_length[1:].sum())


#: Relative depth below which a straight part or an arc of the string route that reaches into a
#: pulley's contact circle is taken to graze it (:func:`obstruction`): a tangent computed in
#: floating point touches its circle to about 1e-15 R.
GRAZE = 1e-6


def obstruction(string: StringRoute, L0: float, L1: float, obstacles=None, names=None, depth: float = 0.0) -> str | None:
    """Where the string route passes through a pulley, or None.

    The string route's centre line is the loaded arm (from ``r(0) = t_0 + L0 pull0`` to the
    first touch-down ``t_0``), the arcs of radius ``R_i`` about each of its pulleys, the spans,
    and the driving arm (from the last lift-off ``l_n`` to ``l_n + L1 pullL``). The rod of unit
    thickness passes through pulley j where that line comes closer than ``R_j = (1 + d_j) / 2``
    to ``c_j`` (by more than :data:`GRAZE` R_j, and by more than ``depth``). Straight parts are
    tested against every obstacle, an arc against every obstacle but its own pulley.

    Parameters
    ----------
    string : StringRoute
    L0, L1 : float
        Lengths of the loaded and the driving arm (``route_paths.end_arms``).
    obstacles : sequence of (int, Pulley), optional
        The pulleys to keep clear of, each with the index that names it (default: the string
        route's own, by their index in it).
    names : sequence of int, optional
        The index that names each of the string route's pulleys (default ``0, 1, ...``): its
        index in the whole route when the string route is that of the touched pulleys only.
    depth : float, optional
        Only a part that passes deeper than this into a contact circle counts (>= 0).

    Returns
    -------
    str or None
        The first obstruction found, as a phrase: ``"the loaded arm (along pull0) passes 0 from
        the centre of pulley 1, inside its contact radius 3"``.

    Examples
    --------
    >>> from capstan_ocp.routes import Pulley, Route, obstruction, string_route
    >>> r = Route([Pulley((0, 0), 5, 0.35, "right"), Pulley((-3, -40), 5, 0.2, "right")], (0, -1), (1, 0))
    >>> obstruction(string_route(r), 100.0, 100.0)
    'the loaded arm (along pull0) passes 0 from the centre of pulley 1, inside its contact radius 3'
    """
    route = string.route
    n = len(route.pulleys)
    names = list(range(n)) if names is None else list(names)
    obstacles = list(zip(names, route.pulleys)) if obstacles is None else list(obstacles)
    label = [j for j, _ in obstacles]
    c = np.array([q.center for _, q in obstacles], dtype=float)                   # (k, 2)
    limit = np.array([min(q.R * (1 - GRAZE), q.R - depth) for _, q in obstacles])  # (k,)
    e0, eL = np.asarray(route.pull0), np.asarray(route.pullL)
    # The straight parts, in order along the rod: segments from P to Q, shape (n + 1, 2) each.
    P = np.vstack([string.touchdown[0] + L0 * e0, string.liftoff[:-1], string.liftoff[-1]])
    Q = np.vstack([string.touchdown[0], string.touchdown[1:], string.liftoff[-1] + L1 * eL])
    D = Q - P
    n2 = np.einsum("mi,mi->m", D, D)
    u = np.einsum("mki,mi->mk", c[None, :, :] - P[:, None, :], D) / np.where(n2 > 0, n2, 1.0)[:, None]
    u = np.clip(u, 0.0, 1.0)
    dist = np.hypot(*np.moveaxis(P[:, None, :] + u[..., None] * D[:, None, :] - c[None, :, :], -1, 0))  # (n+1, k)
    names_of = (["the loaded arm (along pull0)"] + [f"the span from pulley {names[i]} to pulley {names[i + 1]}"
                                                     for i in range(n - 1)] + ["the driving arm (along pullL)"])
    for m, row in enumerate(dist < limit):
        if row.any():
            j = int(np.argmax(row))
            return (f"{names_of[m]} passes {dist[m, j]:.4g} from the centre of pulley {label[j]}, inside its "
                    f"contact radius {obstacles[j][1].R:.4g}")
    for i, q in enumerate(route.pulleys):
        # The arc, sampled every degree at most: the position angle turns by -sigma phi.
        w = float(string.wraps[i])
        start = math.atan2(string.touchdown[i][1] - q.center[1], string.touchdown[i][0] - q.center[0])
        a = start - q.sigma * np.linspace(0.0, w, max(2, int(math.degrees(w)) + 1))
        pts = np.asarray(q.center) + q.R * np.column_stack([np.cos(a), np.sin(a)])
        near = np.min(np.hypot(*np.moveaxis(pts[:, None, :] - c[None, :, :], -1, 0)), axis=0)  # (k,)
        hit = (near < limit) & (np.array(label) != names[i])
        if hit.any():
            j = int(np.argmax(hit))
            return (f"the arc on pulley {names[i]} passes {near[j]:.4g} from the centre of pulley {label[j]}, inside "
                    f"its contact radius {obstacles[j][1].R:.4g}")
    return None
