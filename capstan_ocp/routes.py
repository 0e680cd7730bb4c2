"""Routes over several pulleys: the scene, and its string limit (tangent lines, the classic law).

A route is one rod over pulleys in the order the rod meets them from ``s = 0`` to ``s = ell``.
This module holds the route's data and the geometry of the *string route*: the rod as a
filament with no bending stiffness and no thickness beyond the one that sets the centre line's
radius ``R_i = (1 + d_i) / 2`` on pulley i. There every free span is a straight common tangent,
every pulley is wrapped by an arc, and the tension grows by the classic capstan factor
``exp(mu_i phi_i)`` on each pulley, the whole rod sliding toward the driving end:

    fl / f0 = exp(sum_i mu_i phi_i).

That is what belt-drive and cable-routing tools compute, the law a route with bending is to
be compared with, and the starting point of a route's contact selection (each contact an arc).

Conventions (docs/model.md, "Geometry"): lengths in rod thicknesses H. ``side`` is the side of
the rod on which the pulley lies when one travels from ``s = 0`` to ``s = ell``: ``"right"``
(the paper's cylinder: the rod runs clockwise over it) or ``"left"`` (counter-clockwise). With
the travel direction ``t`` and ``J t`` its left normal (``t`` turned by +90 degrees), a tangent
line touches pulley i at ``c_i + sigma_i R_i J t``, ``sigma = +1`` on the right, ``-1`` on the
left. ``pull0`` is the direction in which f0 pulls the end ``s = 0`` (the rod arrives from
there, travelling along ``-pull0``); ``pullL`` the direction in which fl pulls the end
``s = ell`` (the rod leaves along it).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .scene import check_finite

__all__ = ["Pulley", "Route", "RouteScene", "StringRoute", "string_route", "string_wraps", "obstruction",
           "default_length", "read_pulleys", "ROD_LENGTH", "XI", "SIDES", "GRAZE"]

#: The paper's rod, in thicknesses: the default length of every one-pulley scene (:func:`default_length`).
ROD_LENGTH = 40.0

#: The default bending stiffness ``xi = I / (A H^2)``: 1/12, a rectangular section.
XI = 1.0 / 12.0

#: Keys of a route file beside the pulleys and pull directions: the rod's (:class:`RouteScene`).
ROD_KEYS = ("xi", "ell", "extensible")

#: The type of every key of a route file (:data:`capstan_ocp.files.TYPES`).
FILE_TYPES = {"pull0": "pair of numbers", "pullL": "pair of numbers", "xi": "number", "ell": "number",
              "extensible": "boolean"}

#: The type of every key of a ``[[pulley]]`` table; all four must be given.
PULLEY_TYPES = {"center": "pair of numbers", "d": "number", "mu": "number", "side": "string"}

#: The side of the rod on which a pulley lies, and its sign sigma (+1: clockwise travel).
SIDES = {"right": 1.0, "left": -1.0}


@dataclass(frozen=True)
class Pulley:
    """A pulley (a rigid cylinder) of a route.

    Parameters
    ----------
    center : (float, float)
        Position of its axis, in rod thicknesses.
    d : float
        Diameter over the rod's thickness, ``d > 0``.
    mu : float, optional
        Friction coefficient, ``mu >= 0`` (0: a free-turning idler).
    side : {"right", "left"}, optional
        The side of the rod on which the pulley lies, travelling from ``s = 0`` to ``s = ell``.
    torque : float, optional
        Load torque on the pulley's shaft, units of EA H (default 0), for a belt drive only
        (:class:`capstan_ocp.BeltDrive`); a :class:`Route` refuses a nonzero one.
    """

    center: tuple
    d: float
    mu: float = 0.0
    side: str = "right"
    torque: float = 0.0

    def __post_init__(self):
        try:
            cx, cy = self.center
        except (TypeError, ValueError):
            raise ValueError(f"center must be a pair (x, y) of numbers, got {self.center!r}") from None
        object.__setattr__(self, "center", (check_finite("center x", cx), check_finite("center y", cy)))
        object.__setattr__(self, "d", check_finite("d", self.d))
        object.__setattr__(self, "mu", check_finite("mu", self.mu))
        object.__setattr__(self, "torque", check_finite("torque", self.torque))
        if self.d <= 0:
            raise ValueError(f"d must be > 0 (pulley diameter in rod thicknesses), got {self.d}")
        if self.mu < 0:
            raise ValueError(f"mu must be >= 0, got {self.mu}")
        if self.side not in SIDES:
            raise ValueError(f"side must be 'right' or 'left', got {self.side!r}")

    @property
    def R(self) -> float:
        """Radius of the circle on which the rod's centre line lies in contact, ``(1 + d) / 2``."""
        return 0.5 * (1.0 + self.d)

    @property
    def sigma(self) -> float:
        """+1 for a pulley on the rod's right (clockwise travel), -1 on its left."""
        return SIDES[self.side]


def _unit(name: str, v) -> np.ndarray:
    try:
        a = np.array([check_finite(f"{name} x", v[0]), check_finite(f"{name} y", v[1])])
        if len(v) != 2:
            raise TypeError
    except (TypeError, IndexError):
        raise ValueError(f"{name} must be a direction (x, y), got {v!r}") from None
    n = float(np.hypot(*a))
    if n == 0:
        raise ValueError(f"{name} must be a non-zero direction, got {v!r}")
    return [float(c) for c in a / n]  # (plain floats: a route's repr reads as it was written)


@dataclass(frozen=True)
class Route:
    """One rod over pulleys, in the order it meets them from ``s = 0``.

    Parameters
    ----------
    pulleys : sequence of Pulley
        At least one.
    pull0 : (float, float)
        Direction in which f0 pulls the end ``s = 0`` (normalised here).
    pullL : (float, float)
        Direction in which fl pulls the end ``s = ell`` (normalised here).
    """

    pulleys: tuple
    pull0: tuple
    pullL: tuple

    def __post_init__(self):
        pulleys = tuple(self.pulleys)
        if not pulleys or not all(isinstance(p, Pulley) for p in pulleys):
            raise ValueError("pulleys must be a non-empty sequence of Pulley")
        loaded = [i for i, p in enumerate(pulleys) if p.torque != 0]
        if loaded:
            raise ValueError(f"pulleys: pulley {loaded[0]} has torque={pulleys[loaded[0]].torque}, but a torque only "
                             f"means something in a BeltDrive (a route's loads are f0 and fl): give torque=0")
        object.__setattr__(self, "pulleys", pulleys)
        object.__setattr__(self, "pull0", tuple(_unit("pull0", self.pull0)))
        object.__setattr__(self, "pullL", tuple(_unit("pullL", self.pullL)))

    @classmethod
    def from_toml(cls, path) -> tuple["Route", dict]:
        """Deprecated: the route of a file and its rod as a pair; use :meth:`RouteScene.from_toml`.

        Returns ``(scene.route, rod)`` with ``rod`` the rod keys the file gives (``xi``, ``ell``,
        ``extensible``), as before 0.7; a caller that drops the dict solves another rod than the
        file's. :meth:`RouteScene.from_toml` returns one object that holds both.

        Warns
        -----
        DeprecationWarning
            Always.
        """
        warnings.warn("Route.from_toml returns a (Route, dict) pair and is deprecated: RouteScene.from_toml(path) "
                      "returns one object with the route and its rod (xi, ell, extensible), which solve_route, "
                      "sweep_route and route_transitions take in place of the route", DeprecationWarning, stacklevel=2)
        scene, given = RouteScene._read(path)
        return scene.route, given

    @classmethod
    def single(cls, d: float, mu: float, phi: float = math.pi) -> "Route":
        """The one-cylinder scene of :func:`capstan_ocp.solve`: load lines at the angle phi.

        The cylinder is at the origin, on the rod's right; f0 pulls along
        ``e0 = (-sin b, -cos b)`` and fl along ``eL = (sin b, -cos b)``, ``b = (pi - phi) / 2``.
        """
        b = 0.5 * (math.pi - phi)
        return cls((Pulley((0.0, 0.0), d, mu, "right"),), (-math.sin(b), -math.cos(b)), (math.sin(b), -math.cos(b)))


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


def default_length(route: "Route | RouteScene") -> float:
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


@dataclass(frozen=True)
class RouteScene:
    """A route and the rod over it: everything a route file says, each default filled in.

    The scene of :func:`capstan_ocp.solve_route` but its load: :func:`capstan_ocp.solve_route`,
    :func:`capstan_ocp.sweep_route` and :func:`capstan_ocp.route_transitions` take one in place of
    the route, and ``capstan-ocp route FILE`` reads one (:meth:`from_toml`).

    Parameters
    ----------
    route : Route
        The pulleys and the pull directions.
    xi : float, optional
        Bending stiffness ``I / (A H^2)``, ``xi > 0`` (default 1/12, a rectangle).
    ell : float or None, optional
        Rod length in thicknesses, ``ell > 0``; None (default): :func:`default_length` of the
        route, 40 for one pulley. Stored as the number.
    extensible : bool, optional
        The extensible rod (default False).

    Raises
    ------
    ValueError
        Naming the field and its allowed range. (Whether the rod reaches from the first
        pulley's load line to the last one's is checked by the solve, ``check_route``.)

    Examples
    --------
    >>> from capstan_ocp.routes import Route, RouteScene
    >>> scene = RouteScene(Route.single(5.0, 0.35))
    >>> scene.xi == 1 / 12, scene.ell, scene.extensible
    (True, 40.0, False)
    >>> RouteScene.of(scene, ell=60.0).ell
    60.0

    It unpacks as its four fields, how an entry point reads its arguments:

    >>> route, xi, ell, extensible = RouteScene.of(Route.single(5.0, 0.35), ell=60.0)
    >>> ell, extensible
    (60.0, False)
    """

    route: Route
    xi: float = XI
    ell: float | None = None
    extensible: bool = False

    #: Keys of a route file beside the pulleys and pull directions: the rod's.
    ROD_KEYS = ROD_KEYS

    #: The type of every key of a route file (:data:`capstan_ocp.files.TYPES`).
    FILE_TYPES = FILE_TYPES

    #: The type of every key of a ``[[pulley]]`` table; all four must be given.
    PULLEY_TYPES = PULLEY_TYPES

    def __post_init__(self):
        if not isinstance(self.route, Route):
            raise ValueError(f"route must be a capstan_ocp.Route, got {type(self.route).__name__}")
        xi = check_finite("xi", self.xi)
        if xi <= 0:
            raise ValueError(f"xi must be > 0 (the bending stiffness I / (A H^2); 1/12 for a rectangle), got {xi}")
        ell = default_length(self.route) if self.ell is None else check_finite("ell", self.ell)
        if ell <= 0:
            raise ValueError(f"ell must be > 0 (rod length in thicknesses), got {ell}")
        if not isinstance(self.extensible, (bool, np.bool_)):
            raise ValueError(f"extensible must be True or False, got {self.extensible!r}")
        object.__setattr__(self, "xi", xi)
        object.__setattr__(self, "ell", ell)
        object.__setattr__(self, "extensible", bool(self.extensible))

    def __iter__(self):
        """``route, xi, ell, extensible = scene``."""
        return iter((self.route, self.xi, self.ell, self.extensible))

    @classmethod
    def of(cls, route, xi: float | None = None, ell: float | None = None,
           extensible: bool | None = None) -> "RouteScene":
        """The scene of a route or a route scene, with each rod value that is given (not None) in place of its own.

        How the entry points read their ``route, xi, ell, extensible``: from a :class:`Route`,
        the defaults of this class (``ell`` by :func:`default_length`); from a
        :class:`RouteScene`, its own values; an argument given overrides either.

        Raises
        ------
        ValueError
            If ``route`` is neither, or a value is out of range.
        """
        if isinstance(route, RouteScene):
            return cls(route.route, route.xi if xi is None else xi, route.ell if ell is None else ell,
                       route.extensible if extensible is None else extensible)
        if not isinstance(route, Route):
            raise ValueError(f"route must be a capstan_ocp.Route or RouteScene, got {type(route).__name__}")
        return cls(route, XI if xi is None else xi, ell, False if extensible is None else extensible)

    @classmethod
    def from_toml(cls, path) -> "RouteScene":
        """The route and the rod of a small TOML file: one object, every key the file gives in it.

        ::

            pull0 = [0.0, -1.0]      # direction in which f0 pulls the end s = 0
            pullL = [0.0, 1.0]       # direction in which fl pulls the end s = ell
            ell = 420.0              # optional: rod length, thicknesses (default: default_length)
            xi = 0.0833333           # optional: bending stiffness (default 1/12: a rectangle)
            extensible = false       # optional: true or false (a boolean, not a string; default false)

            [[pulley]]               # in the order the rod meets them from s = 0
            center = [0.0, 0.0]      # thicknesses
            d = 5.0                  # diameter over the rod's thickness
            mu = 0.35                # friction (0: a free-turning idler)
            side = "right"           # "right" or "left"

            [[pulley]]
            center = [150.0, 7.5]
            d = 8.0
            mu = 0.2
            side = "left"

        Every key of a pulley is required: a file that forgets ``mu`` or ``side`` is refused
        rather than read as a frictionless idler on the right. The types are checked
        (:data:`FILE_TYPES`, :data:`PULLEY_TYPES`): numbers are TOML integers or floats (a
        boolean is not a number), ``extensible`` a boolean, ``side`` a string, ``center`` and
        the pull directions arrays of two numbers.

        A key left out takes the default of :class:`RouteScene`: ``xi = 1/12``, ``extensible =
        false``, and ``ell`` by the length rule (:func:`default_length`), the length
        ``solve_route(f0, scene.route)`` gives the same route with no ``ell``: a file and a call
        that describe the same scene describe the same rod.

        Parameters
        ----------
        path : str or os.PathLike

        Returns
        -------
        RouteScene

        Raises
        ------
        ValueError
            Naming the file and the key that is missing, unknown, of the wrong type or out of range.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> from capstan_ocp.routes import RouteScene
        >>> path = pathlib.Path(tempfile.mkdtemp()) / "r.toml"
        >>> _ = path.write_text('pull0 = [0, -1]\\npullL = [0, -1]\\nxi = 0.05\\n'
        ...                     '[[pulley]]\\ncenter = [0, 0]\\nd = 5\\nmu = 0.35\\nside = "right"\\n')
        >>> scene = RouteScene.from_toml(path)
        >>> scene.xi, scene.ell, scene.extensible, len(scene.route.pulleys)
        (0.05, 40.0, False, 1)
        """
        return cls._read(path)[0]

    @classmethod
    def _read(cls, path) -> tuple["RouteScene", dict]:
        """The scene of a route file, and the rod keys the file itself gives."""
        from .files import read_toml

        data = read_toml(path, "route", ("pulley", "pull0", "pullL") + ROD_KEYS, FILE_TYPES)
        missing = [k for k in ("pulley", "pull0", "pullL") if k not in data]
        if missing:
            words = {"pulley": "at least one [[pulley]] table", "pull0": "pull0 (the direction f0 pulls)",
                     "pullL": "pullL (the direction fl pulls)"}
            raise ValueError(f"route file {path}: {', '.join(words[k] for k in missing)} must be given")
        made = read_pulleys(data["pulley"], f"route file {path}", top=("pull0", "pullL") + ROD_KEYS)
        try:
            route = Route(tuple(made), data["pull0"], data["pullL"])
            given = {k: data[k] for k in ROD_KEYS if k in data}
            scene = cls(route, **given)
        except ValueError as exc:
            raise ValueError(f"route file {path}: {exc}") from None
        return scene, given


def read_pulleys(tables, where: str, optional: dict | None = None, top=()) -> tuple:
    """The pulleys of a file's ``[[pulley]]`` tables (a route's or a drive's), each key checked.

    Parameters
    ----------
    tables : list of dict, or dict
        The parsed ``pulley`` value (one table or several).
    where : str
        The start of every message (``"route file r.toml"``).
    optional : dict, optional
        Keys a table may give besides :data:`PULLEY_TYPES`' four (all required), with their
        types (a drive's ``{"torque": "number"}``); a route allows none.
    top : sequence of str
        The file's top-level keys: one of them inside a table gets the hint that it belongs at
        the top of the file (TOML puts every key after a ``[[pulley]]`` header into that table).

    Returns
    -------
    tuple of Pulley

    Raises
    ------
    ValueError
        ``"<where>: pulley <i>: ..."`` naming the key that is unknown, missing, of the wrong type
        or out of range.
    """
    from .files import check_types

    optional = dict(optional or {})
    tables = tables if isinstance(tables, list) else [tables]
    keys, allowed = tuple(PULLEY_TYPES), tuple(PULLEY_TYPES) + tuple(optional)
    made = []
    for i, q in enumerate(tables):
        at = f"{where}: pulley {i}"
        if not isinstance(q, dict):
            raise ValueError(f"{at}: must be a table ([[pulley]]) of {', '.join(allowed)}, got {q!r}")
        unknown = sorted(set(q) - set(allowed))
        if unknown:
            here = [k for k in unknown if k in top]
            hint = (f"; {', '.join(here)} belong{'s' * (len(here) == 1)} at the top of the file, before the "
                    f"first [[pulley]] table" if here else "")
            raise ValueError(f"{at}: unknown keys {', '.join(unknown)} (allowed: {', '.join(allowed)}){hint}")
        absent = [k for k in keys if k not in q]
        if absent:
            raise ValueError(f"{at} needs {', '.join(keys)}: {', '.join(absent)} missing "
                             f"(mu = 0 for a free-turning idler; side = \"right\" or \"left\")")
        check_types(q, {**PULLEY_TYPES, **optional}, at)
        try:
            made.append(Pulley(**q))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{at}: {exc}") from None
    return tuple(made)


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
