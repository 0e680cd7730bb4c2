"""Radau IIA collocation on a graded mesh.

On each mesh interval ``[sigma_i, sigma_i + h_i]`` of the unit phase coordinate
the state is the polynomial of degree K through its value at the interval
start (``tau_0 = 0``) and at the K Radau IIA points ``tau_1 < ... < tau_K = 1``.
Collocation asks ``M z'(tau_j) = f(z(tau_j))`` at ``tau_1..tau_K``:

    M sum_r C[r, j] z_r = h_i f(z_j),   j = 1..K,

with a constant diagonal mass matrix M (singular rows make it a DAE). The
scheme is L-stable and stiffly accurate (order 2K - 1 at the mesh points),
which is what the arc's fast touch-down mode of length ``mu/2`` needs: an
under-resolved layer is damped, not amplified, and the same equations hold
as a DAE at ``mu = 0``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from .kernels import graded_widths as kernel_widths, kernels

__all__ = ["Tableau", "tableau", "graded_widths", "nodes", "node_coordinates", "collocate", "differentiation_matrix",
           "quadrature", "cumulative"]


@dataclass(frozen=True)
class Tableau:
    """Radau IIA points, the derivative matrix of their Lagrange basis, and its integrals.

    Attributes
    ----------
    tau : ndarray, shape (K + 1,)
        ``0`` followed by the K Radau IIA points on ``(0, 1]``.
    C : ndarray, shape (K + 1, K)
        ``C[r, j]`` is the derivative of the r-th Lagrange basis polynomial (on
        all K + 1 points) at ``tau[j + 1]``.
    A : ndarray, shape (K, K)
        Radau IIA integration matrix: ``A[j, k] = int_0^tau_{j+1} l_k``, with
        ``l_k`` the Lagrange polynomials on the K collocation points alone, so
        that ``int_0^tau_{j+1} f = sum_k A[j, k] f(tau_{k+1})`` to order 2K - 1
        at ``tau_K = 1``.
    b : ndarray, shape (K,)
        Quadrature weights on [0, 1], the last row of A.
    """

    tau: np.ndarray
    C: np.ndarray
    A: np.ndarray
    b: np.ndarray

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
    A = np.zeros((degree, degree))
    pts = tau[1:]
    for k in range(degree):
        others = np.delete(pts, k)
        lk = (np.poly1d(others, r=True) / np.prod(pts[k] - others)).integ()
        A[:, k] = lk(pts) - lk(0.0)
    return Tableau(tau, C, A, A[-1].copy())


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
    if first * n_ref >= 1.0:
        w = _uniform_widths(n)
        return w.copy() if toward == "start" else w[::-1].copy()
    # g(1 / n_ref) = first, decreasing in beta: bisection on beta in (0, 700); 64 halvings
    # reach 700 / 2^64 ~ 4e-17, so the widths are exact to rounding. Scalar math, not numpy:
    # this runs on every solve (6 us instead of 50).
    lib = kernels()
    if lib is not None:  # (compiled evaluation on: kernels.c, the same operations, the same doubles)
        return kernel_widths(lib, n, first, toward, n_ref)
    lo, hi = 1e-9, 700.0
    expm1 = math.expm1
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        if expm1(mid / n_ref) / expm1(mid) > first:
            lo = mid
        else:
            hi = mid
    beta = 0.5 * (lo + hi)
    sigma = np.expm1(beta * _unit_grid(n)) / math.expm1(beta)
    w = np.diff(sigma)
    w /= w.sum()
    return w if toward == "start" else w[::-1].copy()


@lru_cache(maxsize=64)
def _unit_grid(n: int) -> np.ndarray:
    """``linspace(0, 1, n + 1)``, kept per n (read-only): :func:`graded_widths` runs on every solve."""
    t = np.linspace(0.0, 1.0, n + 1)
    t.flags.writeable = False
    return t


@lru_cache(maxsize=64)
def _uniform_widths(n: int) -> np.ndarray:
    """The uniform widths of :func:`graded_widths` (the same floats: the differences of the unit grid,
    normalised), kept per n (read-only)."""
    w = np.diff(_unit_grid(n))
    w /= w.sum()
    w.flags.writeable = False
    return w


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


def node_coordinates(h: ca.SX, degree: int) -> ca.SX:
    """:func:`nodes` as an expression in symbolic widths ``h`` (n,): a row of ``n degree + 1`` nodes."""
    tau = tableau(degree).tau
    n = h.numel()
    starts = ca.vertcat(0, ca.cumsum(h)[:-1]) if n > 1 else ca.SX(0)
    # start_i + h_i tau_j for j = 1..K, interval by interval: a (K, n) matrix read column by
    # column. Whole-matrix operations build the same expressions in 7 calls into CasADi, where
    # one node at a time took 4 calls a node (a call costs tens of microseconds).
    inner = ca.repmat(starts.T, degree, 1) + ca.repmat(h.T, degree, 1) * ca.repmat(ca.DM(tau[1:]), 1, n)
    return ca.horzcat(0, ca.reshape(inner, 1, n * degree))


@lru_cache(maxsize=None)
def differentiation_matrix(n: int, degree: int) -> ca.DM:
    """Sparse ``D`` of shape (n K + 1, n K): ``(Z @ D)[:, i K + j]`` is ``sum_r C[r, j] Z[:, i K + r]``.

    Interval i owns the node columns ``i K .. i K + K`` of Z (the first shared
    with the previous interval) and the collocation columns ``i K .. i K + K - 1``.
    """
    C = tableau(degree).C
    K = degree
    rows, cols, vals = [], [], []
    for i in range(n):
        for r in range(K + 1):
            for j in range(K):
                rows.append(i * K + r)
                cols.append(i * K + j)
                vals.append(C[r, j])
    return ca.DM.triplet(rows, cols, ca.DM(vals), n * K + 1, n * K)


def collocate(Z: ca.SX, h: ca.SX, rhs: ca.SX, degree: int, mass=None) -> ca.SX:
    """Radau residuals ``M sum_r C[r, j] Z_r - h_i rhs_j`` of one phase, interval by interval.

    Parameters
    ----------
    Z : SX, shape (nz, n K + 1)
        States at every node of the phase.
    h : SX, shape (n, 1)
        Interval widths in the unit phase coordinate.
    rhs : SX, shape (nz, n K)
        Right-hand side at the collocation nodes (every node but the first).
    degree : int
    mass : sequence of SX or float, optional
        Diagonal of M (default: identity).

    Returns
    -------
    SX, shape (nz n K, 1)
        Residuals ordered node by node, all states of a node together.
    """
    n = h.numel()
    dZ = ca.mtimes(Z, differentiation_matrix(n, degree))
    if mass is not None:
        dZ = ca.mtimes(ca.diag(ca.vertcat(*mass)), dZ)
    hrep = ca.repmat(ca.reshape(ca.repmat(h.T, degree, 1), 1, n * degree), Z.shape[0], 1)
    return ca.vec(dZ - hrep * rhs)


def quadrature(values: ca.SX, h: ca.SX, degree: int) -> ca.SX:
    """Radau quadrature ``int_0^1 f`` from f at the collocation nodes (shape (1, n K))."""
    n = h.numel()
    b = tableau(degree).b
    w = ca.reshape(ca.mtimes(ca.DM(b), h.T), 1, n * degree)  # b_j h_i, node by node
    return ca.dot(w, values)


def cumulative(values: np.ndarray, widths: np.ndarray, degree: int) -> np.ndarray:
    """``int_0^sigma f`` at every node (0 at the first) from f at the collocation nodes.

    Parameters
    ----------
    values : ndarray, shape (n K,)
        f at the collocation nodes (every node but the first).
    widths : ndarray, shape (n,)

    Returns
    -------
    ndarray, shape (n K + 1,)
        Accurate to order 2K - 1 at the knots, K + 1 between them.
    """
    tab = tableau(degree)
    n = widths.size
    F = values.reshape(n, degree)
    inner = widths[:, None] * (F @ tab.A.T)  # int over [sigma_i, sigma_i + h tau_j]
    starts = np.concatenate([[0.0], np.cumsum(widths * (F @ tab.b))[:-1]])
    return np.concatenate([[0.0], (starts[:, None] + inner).ravel()])
