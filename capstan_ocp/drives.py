"""Belt drives: a closed loop over pulleys, one of them the driver (issue 27, the scene).

A belt drive is a route with no ends: the belt travels from pulley 0 to pulley 1, ..., from the
last pulley back to pulley 0. Every pulley follows the route's conventions (:mod:`capstan_ocp.routes`):
lengths in rod thicknesses H, the centre line on the contact radius ``R_i = (1 + d_i) / 2``,
``side`` the side of the belt on which the pulley lies in the direction of travel (``"right"``:
the belt runs, and the pulley turns, clockwise; ``"left"``: counter-clockwise). A pulley's
``torque`` is its load torque in EA H, positive when the pulley takes power from the belt (a
driven machine); the driver's torque is the unknown that balances the loads, so it is given none.

This module holds the scene and the loop's geometry in the string limit (tangent spans and
wraps, from the route's tangent machinery, :func:`capstan_ocp.routes.string_route`); the solve
of creep theory on it is :func:`capstan_ocp.drive_string.string_drive` (docs/drives.md).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .routes import Pulley, Route, obstruction, read_pulleys, string_route
from .scene import check_finite

__all__ = ["BeltDrive", "DriveLoop", "drive_loop", "FILE_TYPES", "SOLVE_TYPES"]

#: The type of every top-level key of a drive file (:meth:`BeltDrive.from_toml`).
FILE_TYPES = {"driver": "number", "pretension": "number", "length": "number", "speed": "number", "factor": "number"}
#: Keys of a drive file that are the solve's, not the drive's, which :meth:`BeltDrive.from_toml` reads
#: past: ``xi``, the belt's bending stiffness (``capstan-ocp drive`` then solves with bending).
SOLVE_TYPES = {"xi": "number"}


@dataclass(frozen=True)
class DriveLoop:
    """The string geometry of a closed belt loop: tangent spans, and an arc on every pulley.

    Span ``j`` runs from pulley ``j`` to pulley ``j + 1`` (the last one from pulley ``N - 1``
    back to pulley 0): pulley ``i`` is entered from span ``i - 1`` and left along span ``i``.

    Attributes
    ----------
    pulleys : tuple of Pulley
    directions : ndarray, shape (N,)
        Travel direction (angle, rad) of each span.
    touchdown, liftoff : ndarray, shape (N, 2)
        Where the centre line meets and leaves pulley i's contact circle.
    wraps : ndarray, shape (N,)
        The angle ``beta_i`` wrapped on each pulley, rad, in ``[0, 2 pi)``, turned clockwise on a
        right-hand pulley and counter-clockwise on a left-hand one.
    spans : ndarray, shape (N,)
        Length of each span.
    """

    pulleys: tuple
    directions: np.ndarray
    touchdown: np.ndarray
    liftoff: np.ndarray
    wraps: np.ndarray
    spans: np.ndarray

    @property
    def radii(self) -> np.ndarray:
        """``R_i = (1 + d_i) / 2``, shape (N,)."""
        return np.array([p.R for p in self.pulleys])

    @property
    def length(self) -> float:
        """The loop's length, ``sum_j L_j + sum_i R_i beta_i`` (the stretched length: it is the geometry's)."""
        return float(self.spans.sum() + (self.radii * self.wraps).sum())

    @property
    def tangents(self) -> np.ndarray:
        """Unit travel direction of each span, shape (N, 2)."""
        return np.column_stack([np.cos(self.directions), np.sin(self.directions)])


def crossed_spans(loop: DriveLoop) -> list:
    """The pairs ``(j, k)`` of the loop's spans that cross each other, ``j < k``.

    Span j runs from pulley j's lift-off point to pulley j+1's touch-down point (cyclically). Two
    spans cross when each one's end points lie strictly on opposite sides of the other's line
    (neighbours too: the spans into and out of a pulley wrapped past half a turn can cross below
    it, and the two spans of a crossed two-pulley belt are each other's neighbours): the signs of the cross products ``(b - a) x (c - a)`` and ``(b - a) x
    (d - a)`` differ, and those of ``(d - c) x (a - c)`` and ``(d - c) x (b - c)`` too.
    """
    n = len(loop.pulleys)
    ends = [(loop.liftoff[j], loop.touchdown[(j + 1) % n]) for j in range(n)]

    def side(a, b, c):
        return float(np.sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])))

    out = []
    for j in range(n):
        for k in range(j + 1, n):
            (a, b), (c, d) = ends[j], ends[k]
            if side(a, b, c) * side(a, b, d) < 0 and side(c, d, a) * side(c, d, b) < 0:
                out.append((j, k))
    return out


def drive_loop(pulleys) -> DriveLoop:
    """The closed loop's string geometry over ``pulleys``, in the order the belt meets them.

    The loop is the string route (:func:`capstan_ocp.routes.string_route`) over the pulleys and
    pulley 0 once more, arriving along the span from the last pulley to pulley 0 and leaving
    along the same line, so that the second visit of pulley 0 wraps nothing: its N spans are the
    loop's, and its first N wraps (pulley 0's from the closing span to the first one) too.

    Parameters
    ----------
    pulleys : sequence of Pulley
        At least two (their torques are not read).

    Returns
    -------
    DriveLoop

    Raises
    ------
    ValueError
        Naming ``pulleys``: two successive pulleys (cyclically) with no tangent span on their
        sides, or a span or an arc of the loop that passes through another pulley.
    """
    bare = tuple(replace(p, torque=0.0) for p in pulleys)
    n = len(bare)
    names = list(range(n)) + [0]
    # The closing span's direction, from a first string route whose end lines are arbitrary.
    try:
        probe = string_route(Route(bare + bare[:1], (1.0, 0.0), (1.0, 0.0)))
    except ValueError as exc:
        raise ValueError(f"pulleys: the loop cannot be closed: {exc}") from None
    theta = float(probe.directions[n])
    t = (math.cos(theta), math.sin(theta))
    string = string_route(Route(bare + bare[:1], (-t[0], -t[1]), t))
    where = obstruction(string, 0.0, 0.0, names=names)
    if where is not None:
        raise ValueError(f"pulleys: the loop cannot be closed on these sides: {where}")
    return DriveLoop(bare, np.array(string.directions[1:n + 1]), np.array(string.touchdown[:n]),
                     np.array(string.liftoff[:n]), np.array(string.wraps[:n]), np.array(string.spans))


@dataclass(frozen=True)
class BeltDrive:
    """A belt drive: a closed belt over pulleys, one of them the driver.

    Parameters
    ----------
    pulleys : sequence of Pulley
        At least two, in the order the belt travels over them (cyclically: from the last back to
        the first). ``side`` is the route's: the side of the belt on which the pulley lies in the
        direction of travel. ``torque`` is each pulley's load torque, EA H, positive where the
        pulley takes power from the belt; 0 for an idler.
    driver : int, optional
        Index of the driving pulley (default 0). Its torque is the unknown of the solve: it must
        be given none (``torque = 0``).
    pretension : float, optional
        The tension of every span at zero torque, units of EA, ``>= 0``. It fixes the belt's
        unstretched length ``L0 = L / (1 + pretension)``, ``L`` the loop's length
        (:attr:`DriveLoop.length`). Exactly one of ``pretension`` and ``length`` is given.
    length : float, optional
        The belt's unstretched length ``L0`` directly, thicknesses, ``0 < length <= L``: a belt
        longer than the loop is slack, and a string carries no compression.
    speed : float, optional
        The belt's speed ``w = c / sqrt(EA / m)`` (default 0, quasi-static): ``c`` the speed of its
        unstretched length (the flux ``v / (1 + T)``, the same everywhere), over the speed of
        longitudinal waves, ``m`` the mass per unstretched length. The centrifugal tension is
        ``w^2 (1 + T)`` EA (docs/drives.md, (9)); ``0 <= speed < sqrt(T0 / (1 + T0))``, ``T0`` the
        span tension at zero torque: faster, the centrifugal tension exceeds the tension and the
        belt leaves the pulleys.
    factor : float, optional
        The factor ``lambda >= 0`` on the pulleys' torques at which the drive runs (default 1):
        pulley i carries ``lambda Q_i``, ``Q_i`` its ``torque``. The torques are the load's
        shares, kept at every factor: at ``factor = 0`` (no torque, every span at the
        pretension) they still give the direction along which gross slip is located
        (:attr:`DriveSolution.max_torque`).

    Raises
    ------
    ValueError
        Naming the argument and its allowed range: fewer than two pulleys, pulleys that overlap
        (centre distance below ``R_i + R_j``), a loop that cannot be closed, a driver index out
        of range, a torque on the driver, both or neither of ``pretension`` and ``length``, or
        either out of range, a speed out of range, a factor that is negative or not finite.
    """

    pulleys: tuple
    driver: int = 0
    pretension: float | None = None
    length: float | None = None
    speed: float = 0.0
    factor: float = 1.0

    def __post_init__(self):
        pulleys = tuple(self.pulleys) if isinstance(self.pulleys, (list, tuple)) else None
        if pulleys is None or not all(isinstance(p, Pulley) for p in pulleys):
            raise ValueError("pulleys must be a sequence of capstan_ocp.Pulley")
        if len(pulleys) < 2:
            raise ValueError(f"pulleys must hold at least 2 pulleys for a closed belt, got {len(pulleys)}")
        object.__setattr__(self, "pulleys", pulleys)
        for i, a in enumerate(pulleys):
            for j in range(i + 1, len(pulleys)):
                b = pulleys[j]
                dist = math.dist(a.center, b.center)
                if dist < a.R + b.R:
                    raise ValueError(f"pulleys {i} and {j} overlap: their centre distance {dist:.6g} must be >= "
                                     f"R_{i} + R_{j} = {a.R + b.R:.6g} (contact radii (1 + d) / 2)")
        if isinstance(self.driver, bool) or not isinstance(self.driver, (int, np.integer)) \
                or not 0 <= self.driver < len(pulleys):
            raise ValueError(f"driver must be a pulley index in 0..{len(pulleys) - 1}, got {self.driver!r}")
        object.__setattr__(self, "driver", int(self.driver))
        if pulleys[self.driver].torque != 0:
            raise ValueError(f"pulleys: the driver (pulley {self.driver}) has torque={pulleys[self.driver].torque}; "
                             f"its torque is the unknown that balances the loads, give it torque=0")
        if (self.pretension is None) == (self.length is None):
            raise ValueError("give exactly one of pretension (the span tension at zero torque, units of EA, >= 0) "
                             "and length (the belt's unstretched length, thicknesses)")
        loop = drive_loop(pulleys)
        object.__setattr__(self, "_loop", loop)  # (not a field: the pulleys' geometry, built once)
        if self.pretension is not None:
            t0 = check_finite("pretension", self.pretension)
            if t0 < 0:
                raise ValueError(f"pretension must be >= 0 (units of EA; a string carries no compression), got {t0}")
            object.__setattr__(self, "pretension", t0)
        else:
            l0 = check_finite("length", self.length)
            if not 0 < l0 <= loop.length:
                raise ValueError(f"length must be in (0, {loop.length:.10g}] (the loop's length over these pulleys: a "
                                 f"longer belt is slack), got {l0}")
            object.__setattr__(self, "length", l0)
        w = check_finite("speed", self.speed)
        t0 = self.pretension if self.length is None else loop.length / self.length - 1.0
        if not 0 <= w or (w > 0 and not w * w < t0 / (1.0 + t0)):
            raise ValueError(f"speed must be >= 0 and below sqrt(T0 / (1 + T0)) = {math.sqrt(t0 / (1 + t0)):.6g} "
                             f"(T0 = {t0:.6g}, the span tension at zero torque: faster, the centrifugal tension "
                             f"w^2 (1 + T0) exceeds it and the belt leaves the pulleys), got {w}")
        object.__setattr__(self, "speed", w)
        f = check_finite("factor", self.factor)
        if f < 0:
            raise ValueError(f"factor must be >= 0 (the factor on the pulleys' torques; 0: no torque), got {f}")
        object.__setattr__(self, "factor", f)

    @property
    def loop(self) -> DriveLoop:
        """The loop's string geometry (:func:`drive_loop`), built once, when the drive is checked."""
        return self._loop

    @property
    def unstretched_length(self) -> float:
        """The belt's unstretched length ``L0``: ``length``, or ``L / (1 + pretension)``."""
        if self.length is not None:
            return self.length
        return self.loop.length / (1.0 + self.pretension)

    @property
    def driver_torque(self) -> float:
        """The motor's torque that balances the loads, EA H, by (1) and (8) of docs/drives.md:
        ``R_d sum_k lambda Q_k / R_k`` (linear in the loads; the solve's :attr:`DriveSolution.driver_torque`)."""
        return self.pulleys[self.driver].R * float(sum(t / q.R for t, q in zip(self.torques, self.pulleys)))

    @property
    def unit_driver_torque(self) -> float:
        """The driver's torque per unit factor, ``R_d sum_k Q_k / R_k``: at ``factor = 1``."""
        return self.pulleys[self.driver].R * float(sum(q.torque / q.R for q in self.pulleys))

    @property
    def torques(self) -> np.ndarray:
        """The load torques the drive runs at, ``factor`` times the pulleys', shape (N,) (0 on the driver)."""
        return np.array([self.factor * p.torque for p in self.pulleys])

    @classmethod
    def from_toml(cls, path) -> "BeltDrive":
        """The drive of a small TOML file: its pulleys, driver, pretension or length, and speed.

        ::

            driver = 0               # optional: the driving pulley's index (default 0)
            pretension = 1e-3        # the span tension at zero torque, EA (or length = L0, thicknesses)
            speed = 0.0              # optional: the belt speed c / sqrt(EA / m) (default 0)
            factor = 1.0             # optional: the factor on the pulleys' torques (default 1)
            xi = 0.0833              # optional: the belt's bending stiffness, for the solve (read past here)

            [[pulley]]               # in the order the belt travels over them, cyclically
            center = [0.0, 0.0]      # thicknesses
            d = 100.0                # diameter over the belt's thickness
            mu = 0.3                 # friction
            side = "right"           # "right" or "left", in the direction of travel

            [[pulley]]
            center = [400.0, 0.0]
            d = 200.0
            mu = 0.3
            side = "right"
            torque = 2e-2            # optional: the load torque, EA H (default 0: an idler)

        The pulleys are read as a route file's (:func:`capstan_ocp.routes.read_pulleys`): every
        one of ``center``, ``d``, ``mu`` and ``side`` is required, ``torque`` is optional. The
        driver is an integer; exactly one of ``pretension`` and ``length`` is given; the ranges
        are :class:`BeltDrive`'s.

        Parameters
        ----------
        path : str or os.PathLike

        Returns
        -------
        BeltDrive

        Raises
        ------
        ValueError
            Naming the file and the key that is missing, unknown, of the wrong type or out of range.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> from capstan_ocp import BeltDrive
        >>> path = pathlib.Path(tempfile.mkdtemp()) / "d.toml"
        >>> _ = path.write_text('pretension = 2e-3\\n'
        ...                     '[[pulley]]\\ncenter = [0, 0]\\nd = 99\\nmu = 0.3\\nside = "right"\\n'
        ...                     '[[pulley]]\\ncenter = [400, 0]\\nd = 99\\nmu = 0.3\\nside = "right"\\ntorque = 0.08\\n')
        >>> drive = BeltDrive.from_toml(path)
        >>> drive.driver, drive.pretension, drive.torques.tolist()
        (0, 0.002, [0.0, 0.08])
        """
        from .files import read_toml

        where = f"drive file {path}"
        keys = {**FILE_TYPES, **SOLVE_TYPES}
        data = read_toml(path, "drive", ("pulley",) + tuple(keys), keys)
        if "pulley" not in data:
            raise ValueError(f"{where}: at least two [[pulley]] tables must be given")
        pulleys = read_pulleys(data["pulley"], where, {"torque": "number"}, top=tuple(keys))
        driver = data.get("driver", 0)
        if not isinstance(driver, int):
            raise ValueError(f"{where}: driver must be an integer (a pulley index), got {driver!r}")
        try:
            return cls(pulleys, **{k: data[k] for k in FILE_TYPES if k in data})
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None

    def to_toml(self) -> str:
        """The drive as the text of a drive file (:meth:`from_toml` reads it back to an equal drive).

        Numbers are written with ``repr``, which round-trips a float exactly.
        """
        lines = [f"driver = {self.driver}"]
        lines += [f"{k} = {getattr(self, k)!r}" for k in ("pretension", "length") if getattr(self, k) is not None]
        lines.append(f"speed = {self.speed!r}")
        if self.factor != 1.0:
            lines.append(f"factor = {self.factor!r}")
        for p in self.pulleys:
            lines += ["", "[[pulley]]", f"center = [{p.center[0]!r}, {p.center[1]!r}]", f"d = {p.d!r}",
                      f"mu = {p.mu!r}", f'side = "{p.side}"', f"torque = {p.torque!r}"]
        return "\n".join(lines) + "\n"
