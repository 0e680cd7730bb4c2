"""The second variation of a discrete rod's potential energy, on the variations its constraints admit.

The rod: segments ``j = 0..N-1`` of material length ``h_j`` and tangent angle ``theta_j``, nodes
``r_k = r_0 + sum_{j<k} h_j d1(theta_j)``, unknowns ``q = (r_0, theta_0, ..., theta_{N-1})``; the energy

    V(q) = sum_i xi/2 ((theta_i - theta_{i-1}) / hbar_i)^2 hbar_i - sum_k F_k . r_k - sum_j Q_j theta_j

with dead loads ``F_k`` and couples ``Q_j``. The constraints hold nodes on circles (contacts) or
lines; the Hessian of the Lagrangian ``V - lambda.g``, projected on the null space Z of the
constraints' Jacobian G, is the reduced Hessian, and :func:`reduced_hessian` gives the smallest
eigenvalues of ``Z^T H Z v = e Z^T M Z v`` (M the metric ``int dtheta^2 ds + |dr_0|^2 / ell``).
What rod an equilibrium is, is :mod:`capstan_ocp.discrete_rod`'s; the verdict,
:mod:`capstan_ocp.stability`'s (docs/stability.md).
"""
from __future__ import annotations

import contextlib
import math
from functools import lru_cache

import numpy as np

__all__ = ["reduced_hessian", "one_blas_thread", "positions"]


@lru_cache(maxsize=1)
def _blas_controller():
    """threadpoolctl's view of the BLAS numpy calls (found once: 2 ms), or None without it."""
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:  # pragma: no cover - a declared dependency
        return None
    return ThreadpoolController()


def one_blas_thread():
    """A scope in which numpy's BLAS runs on one thread (20 us to enter).

    The test's dense algebra (an SVD, a Cholesky factor, its inverse and a symmetric
    eigenproblem, of order ~400) is too small to gain from threads, and OpenBLAS's threads spin
    when the cores are busy: on 2 cores shared with other work (pytest -n 2, a sweep over
    processes) one 400 x 400 ``eigh`` took 1655 ms with OpenBLAS's 2 threads and 173 ms on
    one (bench/stability_threads.md). The scope changes nothing outside it.
    """
    controller = _blas_controller()
    return contextlib.nullcontext() if controller is None else controller.limit(limits=1, user_api="blas")


def positions(r0, theta, h):
    """Node positions ``r_k = r_0 + sum_{j<k} h_j d1(theta_j)``, shape (N + 1, 2)."""
    steps = h[:, None] * np.stack([np.cos(theta), np.sin(theta)], axis=1)
    return np.vstack([r0, r0 + np.cumsum(steps, axis=0)])


def reduced_hessian(theta, r0, h, xi, loads, couples=None, circles=(), lines=(), closure=None, metric_length=None,
                    multipliers=None):
    """Smallest eigenvalues of the energy's second variation on the admissible variations.

    The discrete rod: segments ``j = 0..N-1`` of material length ``h_j`` and angle ``theta_j``,
    nodes ``k = 0..N`` at ``r_k = r_0 + sum_{j<k} h_j d1(theta_j)``; unknowns ``q = (r_0, theta)``.

    Parameters
    ----------
    theta : ndarray, shape (N,)
    r0 : ndarray, shape (2,)
    h : ndarray, shape (N,)
        Segment lengths.
    xi : float
        Bending stiffness: energy ``sum_k xi (theta_k - theta_{k-1})^2 / (2 hbar_k)``, ``hbar_k`` the
        mean of the two segments at interior node k.
    loads : ndarray, shape (N + 1, 2)
        Dead forces at the nodes (work ``F_k . r_k``).
    couples : ndarray, shape (N,), optional
        Dead couples on the segments (work ``Q_j theta_j``).
    circles : sequence of (k, centre, R) or (k, centre, R, slides)
        Node k held on the circle ``|r_k - c| = R``: ``g = (|r_k - c|^2 - R^2) / (2 R) = 0``, the
        multiplier the normal force pushing the rod outward. With ``slides`` true the contact is
        a point that slides along the rod (a point contact): its gap is ``min_s |r(s) - c| - R``.
    lines : sequence of (k, n, a)
        Node k held on the line ``n . r_k = a`` (unit n).
    closure : (e0, c0, eL, cL), optional
        ``(r_0 - c0).e0 - (r_N - cL).eL = 0``.
    metric_length : float, optional
        The length ``ell`` in the metric ``sum h_j dtheta_j^2 + |dr_0|^2 / ell`` (default sum h).
    multipliers : ndarray, optional
        The constraints' multipliers (circles, lines, closure, in order); by default the
        least-squares solution of ``grad V = G^T lambda``.

    Returns
    -------
    dict
        ``eigenvalues`` (the three smallest, ascending), ``mode`` (the lowest one's dtheta),
        ``multipliers``, ``residual`` (of the discrete equilibrium, relative), ``H`` (the
        Hessian of the Lagrangian, with the sliding points' envelope term), ``G`` (the constraints'
        Jacobian), ``gradient``.
    """
    with one_blas_thread():  # (the dense algebra of order ~400: one thread, see one_blas_thread)
        return _reduced_hessian(theta, r0, h, xi, loads, couples, circles, lines, closure, metric_length, multipliers)


def _reduced_hessian(theta, r0, h, xi, loads, couples, circles, lines, closure, metric_length, multipliers) -> dict:
    theta, h = np.asarray(theta, dtype=float), np.asarray(h, dtype=float)
    N = theta.size
    n = N + 2
    loads = np.asarray(loads, dtype=float)
    couples = np.zeros(N) if couples is None else np.asarray(couples, dtype=float)
    r = positions(np.asarray(r0, dtype=float), theta, h)
    d1 = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    d2 = np.stack([-np.sin(theta), np.cos(theta)], axis=1)
    # Energy: gradient and Hessian.
    k = xi / (0.5 * (h[1:] + h[:-1]))  # at the interior nodes 1..N-1
    dth = np.diff(theta)
    grad = np.zeros(n)
    H = np.zeros((n, n))
    ith = np.arange(2, n)
    bend = np.zeros(N)
    bend[1:] += k * dth
    bend[:-1] -= k * dth
    beyond = np.cumsum(loads[::-1], axis=0)[::-1][1:]  # T_j = sum_{k > j} F_k, shape (N, 2)
    grad[:2] = -loads.sum(axis=0)
    grad[2:] = bend - h * np.einsum("ij,ij->i", d2, beyond) - couples
    diag = np.zeros(N)
    diag[1:] += k
    diag[:-1] += k
    H[ith, ith] = diag + h * np.einsum("ij,ij->i", d1, beyond)
    H[ith[1:], ith[:-1]] = -k
    H[ith[:-1], ith[1:]] = -k
    # Constraints: their gradients (rows of G) and the multipliers' part of the Lagrangian's Hessian.
    rows = []
    for kk, c, R, *_slides in circles:
        u = (r[kk] - np.asarray(c, dtype=float)) / R
        rows.append(np.concatenate([u, (h * (d2 @ u)) * (np.arange(N) < kk)]))
    for kk, nrm, _a in lines:
        nrm = np.asarray(nrm, dtype=float)
        rows.append(np.concatenate([nrm, (h * (d2 @ nrm)) * (np.arange(N) < kk)]))
    if closure is not None:
        e0, _c0, eL, _cL = (np.asarray(v, dtype=float) for v in closure)
        rows.append(np.concatenate([e0 - eL, -h * (d2 @ eL)]))
    G = np.array(rows).reshape(len(rows), n)
    if multipliers is None:
        lam = np.linalg.lstsq(G.T, grad, rcond=None)[0] if rows else np.zeros(0)
    else:
        lam = np.asarray(multipliers, dtype=float)
    res = grad - G.T @ lam
    terms = max(np.abs(bend).max(initial=0), np.abs(h * np.einsum("ij,ij->i", d2, beyond)).max(initial=0),
                np.abs(grad[:2]).max(), 1e-300)
    # Hessians of the constraints: a node's position r_k(q) has second derivatives -h_j d1_j on the
    # diagonal (j < k); a circle adds J_k^T J_k / R, J_k = dr_k/dq. dg: sum_i lambda_i's diagonal part.
    HL = H.copy()
    dg = np.zeros(N)
    ic = 0
    if circles:
        J = np.zeros((2 * len(circles), n))
        for i, (kk, c, R, *_slides) in enumerate(circles):
            u = (r[kk] - np.asarray(c, dtype=float)) / R
            w = math.sqrt(abs(lam[i]) / R)
            J[2 * i:2 * i + 2, :2] = w * np.eye(2)
            J[2 * i:2 * i + 2, 2:2 + kk] = w * (h[:kk, None] * d2[:kk]).T
            dg[:kk] -= lam[i] * h[:kk] * (d1[:kk] @ u)
        sign = np.repeat(np.sign(lam[:len(circles)]), 2)
        HL -= (J * sign[:, None]).T @ J
        ic = len(circles)
        # A point contact slides along the rod: its gap is min_s |r(s) - c| - R, whose Hessian is the
        # material point's less phi_qs phi_qs^T / phi_ss (the envelope of the minimum over s), with
        # phi_ss = 1/R + kappa d2.u and phi_qs = (d2.u) dtheta*/dq + t^T J_k / R at node k.
        for i, entry in enumerate(circles):
            if len(entry) < 4 or not entry[3] or not 0 < entry[0] < N:
                continue
            kk, c, R = entry[:3]
            u = (r[kk] - np.asarray(c, dtype=float)) / R
            tmean = 0.5 * (theta[kk - 1] + theta[kk])
            t_, n_ = np.array([math.cos(tmean), math.sin(tmean)]), np.array([-math.sin(tmean), math.cos(tmean)])
            kappa = (theta[kk] - theta[kk - 1]) / (0.5 * (h[kk - 1] + h[kk]))
            phi_ss = max(1.0 / R + kappa * (n_ @ u), 1e-6 / R)
            phi_q = np.zeros(n)
            phi_q[:2] = t_ / R
            phi_q[2:2 + kk] = h[:kk] * (d2[:kk] @ t_) / R
            phi_q[2 + kk - 1] += 0.5 * (n_ @ u)
            phi_q[2 + kk] += 0.5 * (n_ @ u)
            HL += lam[i] * np.outer(phi_q, phi_q) / phi_ss
    for i, (kk, nrm, _a) in enumerate(lines):
        dg[:kk] -= lam[ic + i] * h[:kk] * (d1[:kk] @ np.asarray(nrm, dtype=float))
    if closure is not None:
        dg += lam[-1] * h * (d1 @ eL)
    HL[ith, ith] -= dg
    # The null space of G from its singular value decomposition, then the generalized
    # eigenproblem on it (numpy alone: scipy is not a run-time dependency).
    if rows:
        _U, sv, Vt = np.linalg.svd(G, full_matrices=True)
        rank = int(np.sum(sv > 1e-10 * max(sv[0], 1e-300)))
        Z = Vt[rank:].T
    else:
        Z = np.eye(n)
    ell = float(h.sum()) if metric_length is None else float(metric_length)
    Mdiag = np.concatenate([[1.0 / ell, 1.0 / ell], h])
    A, B = Z.T @ HL @ Z, (Z.T * Mdiag) @ Z
    A = 0.5 * (A + A.T)
    m = min(3, A.shape[0])
    # A v = e B v with B symmetric positive definite: with B = L L^T, the symmetric problem
    # (L^-1 A L^-T) w = e w, v = L^-T w (B-orthonormal eigenvectors, as scipy's eigh gives).
    L = np.linalg.cholesky(0.5 * (B + B.T))
    Linv = np.linalg.inv(L)
    vals, W = np.linalg.eigh(Linv @ A @ Linv.T)
    vals, vecs = vals[:m], Linv.T @ W[:, :m]
    return {"eigenvalues": vals, "mode": (Z @ vecs[:, 0])[2:], "multipliers": lam,
            "residual": float(np.abs(res).max() / terms), "H": HL, "G": G, "gradient": grad}

