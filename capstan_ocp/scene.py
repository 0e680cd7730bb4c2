"""The scene: rod, cylinder, friction, load and the angle between the two load lines.

Lengths are in units of the rod thickness H, forces in units of EA, moments in
EAH (Grandgeorge, Sano & Reis 2022, Section 4.1).

The two end loads pull along the unit vectors (docs/model.md, "Geometry",
load lines at any angle)::

    e0 = (-sin b, -cos b)  at s = 0 (load f0),   eL = (sin b, -cos b)  at s = ell (fl),
    b  = (pi - phi) / 2,

so that ``phi`` is the wrap angle of the classic capstan ``fl/f0 = exp(mu phi)``;
``phi = pi`` (both ends pulled straight down) is the paper's scene.
"""
from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field, fields, replace

__all__ = ["Scene", "check_finite", "check_method", "METHODS", "SCENE_FIELDS", "SCALARS", "DEFAULTS", "HELP", "ANGLES"]


def check_finite(name: str, value) -> float:
    """``float(value)``, or a ValueError naming the argument if it is not a finite real number (a
    string is not one, even when it reads as a number: ``mu="0.35"`` is a slip to point out)."""
    if isinstance(value, (str, bytes)):
        raise ValueError(f"{name} must be a finite real number, got the string {value!r}")
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite real number, got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    return value


#: The solver choices of every entry point (:func:`capstan_ocp.solve`, :func:`capstan_ocp.solve_route`,
#: the sweeps, :func:`capstan_ocp.transition_force`): ``"auto"``, the default path (IPOPT for a cold
#: start, Newton's method first for every warm step, IPOPT where it fails), and ``"ipopt"``, IPOPT
#: for every solve, the independent check of the default path.
METHODS = ("auto", "ipopt")


def check_method(method: str, allowed: tuple = METHODS) -> None:
    """A ValueError naming ``method`` and the values allowed, unless it is one of ``allowed``."""
    if method not in allowed:
        raise ValueError(f"method must be one of {', '.join(map(repr, allowed))}, got {method!r}")


@dataclass(frozen=True)
class Scene:
    """A dimensionless capstan scene.

    Parameters
    ----------
    f0 : float
        Loading force at ``s = 0`` in units of EA, ``f0 > 0``.
    d : float
        Cylinder diameter in units of the rod thickness, ``d > 0``.
    mu : float
        Amontons-Coulomb friction coefficient, ``mu >= 0``; ``mu == 0`` is the
        frictionless static scene (``fl == f0``).
    xi : float, optional
        Normalised bending stiffness ``I / (A H^2)``: 1/12 for a rectangle,
        1/16 for a circle; ``xi > 0``.
    ell : float, optional
        Rod length in units of H (default 40, the paper's rod:
        :func:`capstan_ocp.routes.default_length` of one pulley). It must exceed half
        the circumference of the centre-line circle, ``ell > pi R`` with ``R = (1 + d) / 2``.
    phi : float, optional
        Angle between the two load lines, the wrap angle of the classic
        capstan, in radians, ``0 < phi < 2 pi`` (default pi: both ends pulled
        straight down, the paper's scene).
    extensible : bool, optional
        An extensible rod (axial strain ``n1``, forces being in units of EA)
        instead of the paper's inextensible one (see
        :mod:`capstan_ocp.phases`).

    Raises
    ------
    ValueError
        If a number is not finite or lies outside its allowed range.
    """

    # The one declaration of the scene's parameters: their order, defaults and one-line help.
    # Sweeps (the parameters they can run along, their table's first columns), the command
    # line's arguments, the tables' rows and the design maps are derived from these fields.
    f0: float = field(metadata={"help": "loading force / EA"})
    d: float = field(metadata={"help": "cylinder diameter / rod thickness"})
    mu: float = field(metadata={"help": "friction coefficient (0: static)"})
    xi: float = field(default=1.0 / 12.0, metadata={"help": "I/(A H^2): 1/12 rectangle, 1/16 circle"})
    ell: float = field(default=40.0, metadata={"help": "rod length / thickness"})
    phi: float = field(default=math.pi, metadata={
        "help": "angle between the load lines: radians or e.g. 90deg (default: 180deg)", "angle": True})
    extensible: bool = field(default=False, metadata={"help": "extensible rod (strain n1 = force / EA)"})

    def __post_init__(self) -> None:
        for name in SCALARS:
            object.__setattr__(self, name, check_finite(name, getattr(self, name)))
        if self.f0 <= 0:
            raise ValueError(f"f0 must be > 0 (a tensile load in units of EA), got {self.f0}")
        if self.d <= 0:
            raise ValueError(f"d must be > 0 (cylinder diameter in rod thicknesses), got {self.d}")
        if self.mu < 0:
            raise ValueError(f"mu must be >= 0, got {self.mu}")
        if self.xi <= 0:
            raise ValueError(f"xi must be > 0 (1/12 rectangle, 1/16 circle), got {self.xi}")
        if self.ell <= math.pi * self.R:
            raise ValueError(
                f"ell must exceed pi*(1+d)/2 = {math.pi * self.R:.6g} so that the rod reaches "
                f"over the cylinder, got {self.ell}"
            )
        if not 0 < self.phi < 2 * math.pi:
            raise ValueError(f"phi must be in (0, 2 pi) radians (angle between the load lines), got {self.phi}")
        if not isinstance(self.extensible, (bool, int)) or self.extensible not in (0, 1):
            raise ValueError(f"extensible must be True or False, got {self.extensible!r}")
        object.__setattr__(self, "extensible", bool(self.extensible))

    @property
    def R(self) -> float:
        """Radius of the circle on which the centre line lies in contact, ``(1 + d) / 2``."""
        return 0.5 * (1.0 + self.d)

    @property
    def tilt(self) -> float:
        """Tilt ``b = (pi - phi) / 2`` of each load line outward from straight down (radians)."""
        return 0.5 * (math.pi - self.phi)

    @property
    def static(self) -> bool:
        """True for the frictionless scene (``mu == 0``), solved on half a rod."""
        return self.mu == 0.0

    @property
    def classic(self) -> float:
        """The classic capstan ratio ``exp(mu phi)`` of an ideal filament with the same wrap."""
        return math.exp(self.mu * self.phi)

    def with_f0(self, f0: float) -> "Scene":
        """The same rod and cylinder at another load."""
        return replace(self, f0=f0)

    def replace(self, **changes) -> "Scene":
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    @property
    def key(self) -> tuple:
        """Every field but f0: the scene's identity for caches of f0*."""
        return (self.d, self.mu, self.xi, self.ell, self.phi, self.extensible)


#: The parameters that define a scene, in the order of :class:`Scene`'s arguments.
SCENE_FIELDS = tuple(f.name for f in fields(Scene))

#: The numbers among them (every field but the ``extensible`` switch): what a sweep can run along.
SCALARS = tuple(f.name for f in fields(Scene) if f.type in ("float", float))

#: The defaults of the optional parameters.
DEFAULTS = {f.name: f.default for f in fields(Scene) if f.default is not MISSING}

#: One line of help per parameter (the command line's).
HELP = {f.name: f.metadata["help"] for f in fields(Scene)}

#: The parameters that are angles (radians; the command line also takes degrees).
ANGLES = tuple(f.name for f in fields(Scene) if f.metadata.get("angle"))
