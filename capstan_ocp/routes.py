"""Routes over several pulleys: a route with its rod (:class:`RouteScene`), and the route file.

A route is one rod over pulleys in the order the rod meets them from ``s = 0`` to ``s = ell``. Its
data (:class:`Pulley`, :class:`Route`) are :mod:`capstan_ocp.pulleys`'; the geometry of the string
route over them (tangent spans, wraps, the classic law, the length rule, the obstruction test)
is :mod:`capstan_ocp.string_routes`'. Both are importable from here as well. This module adds the
rod (``xi``, ``ell``, ``extensible``) and reads a route file (TOML) into one object.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .pulleys import SIDES, Pulley, Route
from .scene import check_finite
from .string_routes import (GRAZE, ROD_LENGTH, XI, StringRoute, default_length, obstruction, string_route,
                            string_wraps)

__all__ = ["Pulley", "Route", "RouteScene", "StringRoute", "string_route", "string_wraps", "obstruction",
           "default_length", "read_pulleys", "ROD_LENGTH", "XI", "SIDES", "GRAZE"]

#: Keys of a route file beside the pulleys and pull directions: the rod's (:class:`RouteScene`).
ROD_KEYS = ("xi", "ell", "extensible")

#: The type of every key of a route file (:data:`capstan_ocp.files.TYPES`).
FILE_TYPES = {"pull0": "pair of numbers", "pullL": "pair of numbers", "xi": "number", "ell": "number",
              "extensible": "boolean"}

#: The type of every key of a ``[[pulley]]`` table; all four must be given.
PULLEY_TYPES = {"center": "pair of numbers", "d": "number", "mu": "number", "side": "string"}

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
