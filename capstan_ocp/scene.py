"""The scene: rod, cylinder, friction and load, in the paper's units.

Lengths are in units of the rod thickness H, forces in units of EA, moments in
EAH (Grandgeorge, Sano & Reis 2022, Section 4.1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Scene"]


def _check_finite(name: str, value: float) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite real number, got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    return value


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
        Rod length in units of H. It must exceed half the circumference of the
        centre-line circle, ``ell > pi R`` with ``R = (1 + d) / 2``.

    Raises
    ------
    ValueError
        If a number is not finite or lies outside its allowed range.
    """

    f0: float
    d: float
    mu: float
    xi: float = 1.0 / 12.0
    ell: float = 40.0

    def __post_init__(self) -> None:
        for name in ("f0", "d", "mu", "xi", "ell"):
            object.__setattr__(self, name, _check_finite(name, getattr(self, name)))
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

    @property
    def R(self) -> float:
        """Radius of the circle on which the centre line lies in contact, ``(1 + d) / 2``."""
        return 0.5 * (1.0 + self.d)

    @property
    def static(self) -> bool:
        """True for the frictionless scene (``mu == 0``), solved on half a rod."""
        return self.mu == 0.0

    def with_f0(self, f0: float) -> "Scene":
        """The same rod and cylinder at another load."""
        return Scene(f0, self.d, self.mu, self.xi, self.ell)
