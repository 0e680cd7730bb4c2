"""Radau IIA collocation on a graded mesh.

On each mesh interval ``[sigma_i, sigma_i + h_i]`` of the unit phase coordinate
the state is the polynomial of degree K through its value at the interval
start (``tau_0 = 0``) and at the K Radau IIA points ``tau_1 < ... < tau_K = 1``.
Collocation asks ``z'(tau_j) = f(z(tau_j))`` at ``tau_1..tau_K``:

    sum_r C[r, j] z_r = h_i f(z_j),   j = 1..K.

The scheme is L-stable and stiffly accurate (order 2K - 1 at the mesh points),
which is what the arc's fast touch-down mode of length ``mu/2`` needs: an
under-resolved layer is damped, not amplified, and the same equations hold
as a DAE at ``mu = 0``.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

__all__ = ["Tableau", "tableau", "graded_widths", "nodes"]


@dataclass(frozen=True)
class Tableau:
    """Radau IIA points and the derivative matrix of their Lagrange basis.

    Attributes
    ----------
    tau : ndarray, shape (K + 1,)
        ``0`` followed by the K Radau IIA points on ``(0, 1]``.
    C : ndarray, shape (K + 1, K)
        ``C[r, j]`` is the derivative of the r-th Lagrange basis polynomial at
        ``tau[j + 1]``.
    """

    tau: np.ndarray
    C: np.ndarray

    @property
    def degree(self) -> int:
        return len(self.tau) - 1


@lru_cache(maxsize=None)
def tableau(degree: int) -> Tableau:
    """Radau IIA tableau of a given degree (number of collocation points).

    Parameters
    ----------
    degree : int
        Number K >= 1 of collocation points per interval.
    """
    if degree < 1:
        raise ValueError(f"degree must be >= 1, got {degree}")
    # Radau IIA points: roots of P_K(2t-1) - P_{K-1}(2t-1) (right Radau, includes t = 1).
    from numpy.polynomial import legendre as L

    c = np.zeros(degree + 1)
    c[degree] = 1.0
    c[degree - 1] = -1.0
    roots = np.sort(np.real(L.legroots(c)))
    tau = np.concatenate([[0.0], 0.5 * (roots + 1.0)])
    tau[-1] = 1.0
    C = np.zeros((degree + 1, degree))
    for r in range(degree + 1):
        others = np.delete(tau, r)
        basis = np.poly1d(others, r=True) / np.prod(tau[r] - others)
        C[r, :] = basis.deriv()(tau[1:])
    return Tableau(tau, C)


def graded_widths(n: int, first: float, toward: str = "start", n_ref: int = 10) -> np.ndarray:
    """Interval widths on [0, 1] from an exponential map of a uniform grid.

    The nodes are ``sigma_k = g(k / n)`` with ``g(t) = expm1(beta t) / expm1(beta)``,
    beta chosen so that on ``n_ref`` intervals the smallest interval would be
    ``first``. Since the map is fixed, raising n refines every interval alike
    (the first one is about ``first * n_ref / n``), and the scheme keeps its
    order of convergence under refinement.

    Parameters
    ----------
    n : int
        Number of intervals.
    first : float
        Wanted smallest width at ``n_ref`` intervals, e.g. a boundary-layer
        width over the phase length; ``first >= 1/n_ref`` gives a uniform mesh.
    toward : {"start", "end"}
        The end of [0, 1] toward which the mesh is refined.
    n_ref : int, optional
        The number of intervals ``first`` refers to.

    Returns
    -------
    ndarray, shape (n,)
        Positive widths summing to one.
    """
    t = np.linspace(0.0, 1.0, n + 1)
    target = first * n_ref
    if target >= 1.0:
        sigma = t
    else:
        # g(1 / n_ref) = first, decreasing in beta: bisection on beta in (0, 700); 64 halvings
        # reach 700 / 2^64 ~ 4e-17, so the widths are exact to rounding (this runs every solve).
        lo, hi = 1e-9, 700.0
        for _ in range(64):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if np.expm1(mid / n_ref) / np.expm1(mid) > first else (lo, mid)
        beta = 0.5 * (lo + hi)
        sigma = np.expm1(beta * t) / np.expm1(beta)
    w = np.diff(sigma)
    w /= w.sum()
    return w if toward == "start" else w[::-1].copy()


def nodes(widths: np.ndarray, degree: int) -> np.ndarray:
    """All collocation nodes on [0, 1]: 0 and then K Radau points per interval.

    Returns
    -------
    ndarray, shape (n * degree + 1,)
    """
    tau = tableau(degree).tau
    starts = np.concatenate([[0.0], np.cumsum(widths)[:-1]])
    inner = (starts[:, None] + widths[:, None] * tau[None, 1:]).ravel()
    out = np.concatenate([[0.0], inner])
    out[-1] = 1.0
    return out
