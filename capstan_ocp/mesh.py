"""The collocation mesh: intervals per phase and the collocation degree."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .regimes import Arm

__all__ = ["Mesh"]


@dataclass(frozen=True)
class Mesh:
    """Number of mesh intervals per phase and the collocation degree.

    Parameters
    ----------
    arm : int
        Intervals on each free arm (graded toward the contact); a route's span between two
        pulleys, graded toward both, has twice as many.
    arc : int
        Intervals on the contact arc (graded toward touch-down).
    degree : int
        Radau IIA points per interval (order ``2 degree - 1``).
    """

    arm: int = 16
    arc: int = 32
    degree: int = 5

    def __post_init__(self):
        for k in ("arm", "arc", "degree"):
            v = getattr(self, k)
            if not isinstance(v, (int, np.integer)) or isinstance(v, bool) or v < 1:
                raise ValueError(f"Mesh.{k} must be an integer >= 1, got {v!r}")

    def intervals(self, phase) -> int:
        """Intervals of a phase of a regime (an :class:`Arm` or an :class:`Arc`)."""
        if isinstance(phase, Arm):
            return 2 * self.arm if phase.force == "span" else self.arm
        return self.arc

    def nodes(self, phase) -> int:
        """Collocation nodes of a phase: ``intervals * degree + 1``."""
        return self.intervals(phase) * self.degree + 1

    def coarsened(self) -> "Mesh":
        """Every other knot of this mesh (the same graded map with half the intervals)."""
        return Mesh(max(1, self.arm // 2), max(1, self.arc // 2), self.degree)

    def refined(self) -> "Mesh":
        """Every interval of this mesh split in two."""
        return Mesh(2 * self.arm, 2 * self.arc, self.degree)
