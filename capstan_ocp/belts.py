"""Real belts: an elastic belt or rod in SI units (:class:`Belt`), a belt file with its scene
(:class:`BeltScene`), and the belts the paper measured (:data:`BELTS`, their friction :data:`FRICTION`).

A belt of Young's modulus E and thickness H has the axial stiffness EA and the bending stiffness
EI: ``A = W H, I = W H^3 / 12`` (rectangle, xi = 1/12) or ``A = pi H^2 / 4, I = pi H^4 / 64``
(circle of diameter H, xi = 1/16). The solves in SI units are :mod:`capstan_ocp.units`'.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .scene import check_finite as _check_finite

__all__ = ["Belt", "BeltScene", "BELTS", "FRICTION"]


@dataclass(frozen=True)
class Belt:
    """An elastic belt or rod.

    Parameters
    ----------
    E : float
        Young's modulus, Pa (> 0).
    H : float
        Thickness (rectangle) or diameter (circle), m (> 0).
    L : float
        Length, m (> 0).
    section : {"rectangle", "circle"}
    W : float, optional
        Width of a rectangular section, m (> 0).
    name : str, optional
    """

    E: float
    H: float
    L: float
    section: str = "rectangle"
    W: float | None = None
    name: str = ""

    def __post_init__(self):
        for k in ("E", "H", "L"):
            v = _check_finite(k, getattr(self, k))
            if v <= 0:
                raise ValueError(f"{k} must be > 0 (SI units), got {v}")
        if self.section not in ("rectangle", "circle"):
            raise ValueError(f"section must be 'rectangle' or 'circle', got {self.section!r}")
        if self.section == "rectangle" and (self.W is None or not _check_finite("W", self.W) > 0):
            raise ValueError(f"W must be > 0 (m) for a rectangular section, got {self.W}")

    #: The fields a belt file may hold besides the belt's own: the scene's defaults.
    SCENE_KEYS = ("mu", "D")

    @classmethod
    def from_toml(cls, path) -> tuple["Belt", dict]:
        """Deprecated: a belt file's belt and its scene keys as a pair; use :meth:`BeltScene.from_toml`.

        Returns ``(scene.belt, {"mu": ..., "D": ...})`` with the scene keys the file gives.

        Warns
        -----
        DeprecationWarning
            Always.
        """
        import warnings

        warnings.warn("Belt.from_toml returns a (Belt, dict) pair and is deprecated: BeltScene.from_toml(path) "
                      "returns one object with the belt and the file's mu and D", DeprecationWarning, stacklevel=2)
        scene = BeltScene.from_toml(path)
        return scene.belt, {k: getattr(scene, k) for k in cls.SCENE_KEYS if getattr(scene, k) is not None}

    @property
    def area(self) -> float:
        """Cross-section area A, m^2."""
        return self.W * self.H if self.section == "rectangle" else math.pi * self.H ** 2 / 4

    @property
    def xi(self) -> float:
        """``I / (A H^2)``: 1/12 for a rectangle, 1/16 for a circle."""
        return 1 / 12 if self.section == "rectangle" else 1 / 16

    @property
    def EA(self) -> float:
        """Axial stiffness, N."""
        return self.E * self.area


@dataclass(frozen=True)
class BeltScene:
    """A belt and the scene of its file: everything a belt file says, in one object.

    Attributes
    ----------
    belt : Belt
    mu : float or None
        The friction on the cylinder, if the file gives it.
    D : float or None
        The cylinder's diameter, m, if the file gives it.
    """

    belt: Belt
    mu: float | None = None
    D: float | None = None

    @classmethod
    def from_toml(cls, path) -> "BeltScene":
        """A belt file, read::

            name = "my belt"        # optional
            E = 2.1e9               # Young's modulus, Pa
            H = 1.0e-3              # thickness (or diameter of a circle), m
            W = 10e-3               # width of a rectangle, m
            L = 0.6                 # length, m
            section = "rectangle"   # or "circle"; default rectangle
            mu = 0.3                # optional: the friction on the cylinder
            D = 0.05                # optional: the cylinder diameter, m

        Parameters
        ----------
        path : str or path-like

        Returns
        -------
        BeltScene
            ``mu`` and ``D`` None where the file leaves them out.

        Raises
        ------
        ValueError
            Naming the file and the key that is missing, unknown, of the wrong type (every value
            is a number but ``section`` and ``name``, strings) or out of range.
        """
        from .files import read_toml

        fields = ("E", "H", "L", "section", "W", "name")
        types = {"E": "number", "H": "number", "L": "number", "W": "number", "section": "string", "name": "string",
                 "mu": "number", "D": "number"}
        data = read_toml(path, "belt", fields + Belt.SCENE_KEYS, types)
        missing = [k for k in ("E", "H", "L") if k not in data]
        if missing:
            raise ValueError(f"belt file {path}: {', '.join(missing)} must be given (SI units)")
        try:
            belt = Belt(**{k: data[k] for k in fields if k in data})
        except ValueError as exc:
            raise ValueError(f"belt file {path}: {exc}") from None
        return cls(belt, data.get("mu"), data.get("D"))


#: The belts of Section 7, on a 50 mm steel cylinder.
BELTS = {
    "steel": Belt(E=155.8e9, H=0.20e-3, L=0.696, section="rectangle", W=9.95e-3, name="steel"),
    "polyurethane": Belt(E=22.1e6, H=5.95e-3, L=0.587, section="circle", name="polyurethane"),
}

#: Measured friction on the steel cylinder: (mu, uncertainty), Section 7.
FRICTION = {"steel": (0.15, 0.01), "polyurethane": (0.26, 0.02)}
