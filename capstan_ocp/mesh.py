"""The collocation mesh: intervals per phase, the collocation degree, and the widths of the
intervals graded toward the contacts (:func:`graded_phase_widths`)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .collocation import graded_widths
from .regimes import Arm

__all__ = ["Mesh", "check_mesh", "graded_phase_widths"]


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


def check_mesh(mesh) -> "Mesh":
    """``mesh`` itself if it is a :class:`Mesh`; a ValueError naming the argument otherwise (a tuple
    ``(16, 32)`` read as one had failed later with an AttributeError)."""
    if not isinstance(mesh, Mesh):
        raise ValueError(f"mesh must be a capstan_ocp.Mesh(arm, arc, degree) (intervals per phase and the "
                         f"collocation degree), got {type(mesh).__name__} {mesh!r}")
    return mesh


def graded_phase_widths(regime, mesh: Mesh, lengths, tensions, mus, xi: float) -> list[np.ndarray]:
    """Mesh widths per phase of ``regime``, graded toward the contacts.

    A free arm of length ``L`` and tension ``T`` varies over the elastica length
    ``lambda = sqrt(xi / T)`` next to its contact: its first interval is ``lambda / (2 L)`` of it
    (:func:`capstan_ocp.collocation.graded_widths`), at its end for the loaded arm (``force="f0"``),
    at its start for the driving arm, and a route's span between two pulleys is two such halves,
    each graded toward its own contact. A frictional arc has a touch-down layer of width
    ``mu / 2``: its first interval is ``0.1 mu / L``; a frictionless arc is uniform. ``L`` is
    floored at 1e-3 and ``T`` at 1e-300. The NLP is the same for any widths (they are parameters).

    Parameters
    ----------
    regime : Regime
    mesh : Mesh
    lengths, tensions, mus : sequence of float
        Per phase, in order: its length, an arm's tension (ignored on an arc), an arc's friction
        coefficient (ignored on an arm).
    xi : float
        The bending stiffness.
    """
    out = []
    for ph, L, T, mu in zip(regime.phases, lengths, tensions, mus):
        L = max(L, 1e-3)
        if isinstance(ph, Arm):
            first = 0.5 * math.sqrt(xi / max(T, 1e-300)) / L
            if ph.force == "f0":
                out.append(graded_widths(mesh.arm, first, "end"))
            elif ph.force == "fl":
                out.append(graded_widths(mesh.arm, first, "start"))
            else:  # a span: each half graded toward its contact, as an end arm is
                half = graded_widths(mesh.arm, 2 * first, "start")
                out.append(0.5 * np.concatenate([half, half[::-1]]))
        elif ph.friction:
            out.append(graded_widths(mesh.arc, 0.1 * mu / L, "start"))
        else:
            out.append(graded_widths(mesh.arc, 1.0, "start"))
    return out
