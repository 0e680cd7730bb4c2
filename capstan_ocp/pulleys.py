"""A route's data: its pulleys (centre, diameter, friction, side) and the directions its ends are pulled.

Conventions (docs/model.md, "Geometry"): lengths in rod thicknesses H. ``side`` is the side of
the rod on which the pulley lies when one travels from ``s = 0`` to ``s = ell``: ``"right"``
(the paper's cylinder: the rod runs clockwise over it) or ``"left"`` (counter-clockwise).
``pull0`` is the direction in which f0 pulls the end ``s = 0`` (the rod arrives from there,
travelling along ``-pull0``); ``pullL`` the direction in which fl pulls the end ``s = ell`` (the
rod leaves along it). The geometry of the string over them is :mod:`capstan_ocp.string_routes`;
a route with its rod, and a route file, :mod:`capstan_ocp.routes`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .scene import check_finite

__all__ = ["Pulley", "Route", "SIDES"]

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
    phi : float or None
        The angle between the load lines that :meth:`single` built the route from, kept so that
        the answer's scene (:attr:`capstan_ocp.Solution.scene`) has it to the last digit, not
        recovered from the pull directions with their round-off; None otherwise. It is not
        compared: two routes with the same pulleys and pull directions are equal.
    """

    pulleys: tuple
    pull0: tuple
    pullL: tuple
    phi: float | None = field(default=None, compare=False, repr=False)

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
    def single(cls, d: float, mu: float, phi: float = math.pi) -> "Route":
        """The one-cylinder scene of :func:`capstan_ocp.solve`: load lines at the angle phi.

        The cylinder is at the origin, on the rod's right; f0 pulls along
        ``e0 = (-sin b, -cos b)`` and fl along ``eL = (sin b, -cos b)``, ``b = (pi - phi) / 2``.
        """
        b = 0.5 * (math.pi - phi)
        return cls((Pulley((0.0, 0.0), d, mu, "right"),), (-math.sin(b), -math.cos(b)), (math.sin(b), -math.cos(b)),
                   float(phi))
