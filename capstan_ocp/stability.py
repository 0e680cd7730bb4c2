"""Is an equilibrium stable? The second variation of the rod's potential energy (docs/stability.md).

An equilibrium of :func:`capstan_ocp.solve` or :func:`capstan_ocp.solve_route` solves the rod's
equations; it is stable when it is a strict local minimum of the total potential energy on
the variations that the contacts admit. The rod is discretised on a fine grid of material
arclength by the tangent angles of its segments (the inextensible rod); the energy

    V(q) = sum_i xi/2 ((theta_i - theta_{i-1}) / hbar_i)^2 hbar_i - sum_k F_k . r_k - sum_j Q_j theta_j

with ``q = (r_0, theta_0, ..., theta_{N-1})``, ``r_k = r_0 + sum_{j<k} h_j d1(theta_j)``, the end loads
``F_0 = f0 e0`` and ``F_N = fl eL`` dead, and (sliding scenes) the friction forces and couples of the
equilibrium held as dead loads ``F_k, Q_j`` at the contact nodes. The constraints are the active
contacts (each node of a contact arc on the circle of its pulley; a point contact's gap
``min_s |r(s) - c| - R``, the contact sliding along the rod) and the closure
``(r_0 - c_first).e0 = (r_N - c_last).eL``, the model's gauge of the rod's position along its
route. The multipliers are the equilibrium's normal contact forces (the jump of the profile's
internal force at each contact node, along the normal; zero for the closure); the Hessian of the Lagrangian
``V - lambda.g``, projected on the null space Z of the constraints' Jacobian G, is the reduced
Hessian. The smallest eigenvalue of ``Z^T H Z v = e Z^T M Z v`` (M the metric ``int dtheta^2 ds
+ |dr_0|^2 / ell``) is reported; its sign is the verdict.

:func:`stability_of` is the entry point; ``sol.stability`` and ``sol.stable`` (:class:`Tested`) call it
once. The reduced Hessian is :mod:`capstan_ocp.second_variation`'s, the discrete rod of an equilibrium
:mod:`capstan_ocp.discrete_rod`'s, and the rule that acts on the verdict :mod:`capstan_ocp.stability_rule`'s
(:func:`checked`, :func:`compression_of` and :func:`reduced_hessian` are importable from here as well).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .discrete_rod import discrete_problem, rod_of
from .second_variation import one_blas_thread, reduced_hessian
from .stability_rule import checked, compression_of, instability_possible

__all__ = ["StabilityReport", "stability_of", "Tested", "compression_of", "reduced_hessian", "SEGMENTS", "STABILITY_TOL",
           "checked", "instability_possible", "one_blas_thread"]

#: Segments of the uniform grid of material arclength on which the rod is discretised (the joints
#: of the contacts are added as nodes). docs/stability.md shows the smallest eigenvalue converge
#: as this doubles.
SEGMENTS = 400

#: An eigenvalue within this fraction of the load scale ``max(f0, fl)`` of zero is marginal
#: (``stable = None``): the grid's error on the lowest eigenvalue is below it at SEGMENTS.
STABILITY_TOL = 1e-4

#: A contact node whose multiplier is below ``-MULTIPLIER_TOL`` times the largest is not active.
MULTIPLIER_TOL = 1e-3

POTENTIAL = "potential energy"
DEAD_FRICTION = "friction as dead loads"


@dataclass(frozen=True)
class StabilityReport:
    """The verdict of :func:`stability_of` on one equilibrium.

    Attributes
    ----------
    stable : bool or None
        True when the reduced Hessian is positive definite (its smallest eigenvalue above
        ``STABILITY_TOL * scale``), False when it has a negative eigenvalue (below
        ``-STABILITY_TOL * scale``, and, with friction held as dead loads, below ``-friction``),
        None when the eigenvalue is marginal or no criterion applies.
    eigenvalue : float
        The smallest eigenvalue of the reduced Hessian in the metric ``int dtheta^2 ds + |dr_0|^2 / ell``
        (units of force, EA): for a pinned column of length L under P it tends to
        ``xi pi^2 / L^2 - P``.
    criterion : str
        ``"potential energy"`` (frictionless: the exact second-order test),
        ``"friction as dead loads"`` (sliding: an approximation, docs/stability.md), or ``"none"``.
    reason : str
        One line.
    scale : float
        The load scale ``max(f0, fl)`` of the tolerance.
    segments : int
        Segments of the grid.
    residual : float
        Largest residual of the discrete equilibrium ``grad V - G^T lambda`` of the sampled state,
        relative to the largest term of ``grad V`` (the sampling's error, O(h^2)).
    multiplier_min : float
        The smallest contact multiplier (force per node) over the largest.
    friction : float
        The total friction force held dead, ``sum_k |f_k|`` (0 without friction). A negative
        eigenvalue smaller in size than this is not called unstable (docs/stability.md).
    mode : ndarray
        The lowest mode's angle field ``dtheta`` at the segments' midpoints ``s_mode``.
    """

    stable: bool | None
    eigenvalue: float
    criterion: str
    reason: str
    scale: float = math.nan
    segments: int = 0
    residual: float = math.nan
    multiplier_min: float = math.nan
    friction: float = 0.0
    s_mode: np.ndarray = field(default=None, repr=False)
    mode: np.ndarray = field(default=None, repr=False)

    def __bool__(self) -> bool:  # a report is not a verdict: ask .stable
        raise TypeError("use report.stable (True, False or None), not the report itself")



def stability_of(sol, segments: int = SEGMENTS) -> StabilityReport:
    """The stability of an equilibrium: the second variation of its potential energy.

    The whole rod is tested (a static half-rod solution is mirrored first), so an antisymmetric
    mode is not hidden. See the module docstring and docs/stability.md for the energy, the
    constraints and the reduced Hessian.

    Parameters
    ----------
    sol : Solution
        An equilibrium of :func:`capstan_ocp.solve` or :func:`capstan_ocp.solve_route`.
    segments : int, optional
        Segments of the uniform grid of material arclength (default :data:`SEGMENTS`), at least 8.

    Returns
    -------
    StabilityReport
        ``stable`` (True, False, or None when marginal), ``eigenvalue``, ``criterion``
        (``"potential energy"`` when every contact is frictionless, ``"friction as dead loads"``
        otherwise: an approximation) and a one-line ``reason``.

    Raises
    ------
    ValueError
        If ``segments`` is not an integer of at least 8.

    Examples
    --------
    >>> import capstan_ocp as co
    >>> from capstan_ocp.stability import stability_of
    >>> stability_of(co.solve(0.02, 5.0, 0.0)).stable
    True
    """
    if isinstance(segments, bool) or not isinstance(segments, (int, np.integer)) or segments < 8:
        raise ValueError(f"segments must be an integer >= 8, got {segments!r}")
    rod = rod_of(sol)
    sliding = any(c[5] > 0 for c in rod.contacts)
    criterion = DEAD_FRICTION if sliding else POTENTIAL
    data, mid, friction = discrete_problem(rod, int(segments), sliding)
    out = reduced_hessian(**data)
    lam = out["multipliers"][:len(data["circles"])]
    lam_max = float(np.abs(lam).max()) if lam.size else 0.0
    lam_min = float(lam.min() / lam_max) if lam_max > 0 else math.nan
    scale = max(abs(rod.f0), abs(rod.fl))
    e = float(out["eigenvalues"][0])
    note = rod.note + ("friction held as dead loads (an approximation); " if sliding else "")
    if lam.size and lam_min < -MULTIPLIER_TOL:
        verdict, why = None, (f"a contact node's multiplier is negative ({lam_min:.2g} of the largest): "
                              f"the sampled contact set is not active, no verdict")
    elif e > STABILITY_TOL * scale:
        verdict, why = True, f"the reduced Hessian is positive definite (smallest eigenvalue {e:.3g} EA)"
    elif e < -max(STABILITY_TOL * scale, friction):
        verdict, why = False, f"the reduced Hessian has a negative eigenvalue ({e:.3g} EA): a buckling mode"
    elif e < -STABILITY_TOL * scale:
        verdict, why = None, (f"the reduced Hessian's negative eigenvalue {e:.3g} EA is within the total friction "
                              f"force {friction:.3g} of zero: the dead-load approximation does not decide")
    else:
        verdict, why = None, f"marginal: the smallest eigenvalue {e:.3g} EA is within {STABILITY_TOL:g} max(f0, fl)"
    return StabilityReport(verdict, e, criterion, note + why, scale, int(segments), out["residual"], lam_min,
                           friction, mid, out["mode"])



class Tested:
    """``stability`` and ``stable`` of an equilibrium, for every result type (Solution and
    Solution): the test runs once, on first access, and is kept in ``_stability``."""

    @property
    def stability(self):
        """The stability test of this equilibrium (:func:`capstan_ocp.stability.stability_of`), run once
        on first access: a :class:`~capstan_ocp.stability.StabilityReport` (docs/stability.md)."""
        if self._stability is None:
            self._stability = stability_of(self)
        return self._stability

    @property
    def stable(self) -> bool | None:
        """True, False, or None (marginal, or no criterion applies): ``self.stability.stable``."""
        return self.stability.stable

    @property
    def tested(self):
        """The stability report if the test has run (on access to ``stability`` or ``stable``, or by
        the stability rule), else None: what a summary or a warning may quote without running it."""
        return self._stability

