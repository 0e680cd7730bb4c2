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

:func:`stability_of` is the entry point; ``sol.stability`` and ``sol.stable`` call it once.
"""
from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .errors import CompressionWarning, StabilityWarning, UnstableEquilibriumError
from .route_paths import path_of

__all__ = ["StabilityReport", "stability_of", "Tested", "compression_of", "reduced_hessian", "SEGMENTS", "STABILITY_TOL"]

#: Segments of the uniform grid of material arclength on which the rod is discretised (the joints
#: of the contacts are added as nodes). docs/stability.md shows the smallest eigenvalue converge
#: as this doubles.
SEGMENTS = 400

#: An eigenvalue within this fraction of the load scale ``max(f0, fl)`` of zero is marginal
#: (``stable = None``): the grid's error on the lowest eigenvalue is below it at SEGMENTS.
STABILITY_TOL = 1e-4

#: A compressed stretch of length L under P counts when P L^2 / xi reaches this (a tenth of pi^2/4).
COMPRESSION_NUMBER = 0.25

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


# ----------------------------------------------------------------------------------------------
# The discrete rod: energy, constraints, the reduced Hessian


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


def _positions(r0, theta, h):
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
    r = _positions(np.asarray(r0, dtype=float), theta, h)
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


# ----------------------------------------------------------------------------------------------
# From a solution to the discrete rod


@dataclass
class _Rod:
    """What the discrete test needs of an equilibrium, read off its profile or path."""

    s: np.ndarray          # nodes of the profile (material arclength, joints repeated)
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    kappa: np.ndarray
    nx: np.ndarray
    ny: np.ndarray
    xi: float
    f0: float
    fl: float
    e0: np.ndarray
    eL: np.ndarray
    c_first: np.ndarray
    c_last: np.ndarray
    contacts: list         # (centre, R, kind, s_start, s_end, mu)
    ell: float
    note: str = ""
    straight: tuple = (0.0, 0.0)  # the end arms' straight far parts (sol.cut): one segment each


#: The note of an extensible rod's verdict (docs/stability.md, "The discretisation").
_EXTENSIBLE = "the inextensible rod of the deformed length, the axial mode left out; "


def _rod_of_solution(sol) -> _Rod:
    p = sol.profile
    sc = sol.scene
    b = sc.tilt
    s = p.sigma if sc.extensible else p.s
    c, sn = np.cos(p.theta), np.sin(p.theta)
    where = (lambda v: float(np.interp(v, p.s, s))) if sc.extensible else float
    if sol.regime == "point":
        contacts = [((0.0, 0.0), sc.R, "point", where(sol.s_a), where(sol.s_a), sc.mu)]
    else:
        contacts = [((0.0, 0.0), sc.R, "arc", where(sol.s_b), where(sol.s_c), sc.mu)]
    return _Rod(s, p.x, p.y, p.theta, p.kappa, p.n1 * c - p.n2 * sn, p.n1 * sn + p.n2 * c, sc.xi, sol.f0, sol.fl,
                np.array([-math.sin(b), -math.cos(b)]), np.array([math.sin(b), -math.cos(b)]), np.zeros(2),
                np.zeros(2), contacts, float(s[-1]), _EXTENSIBLE if sc.extensible else "", _straight(sol, s))


def _rod_of_route(sol) -> _Rod:
    p = path_of(sol)
    s = p.s
    note = ""
    if sol.extensible:  # the deformed arclength, along the polyline of the nodes
        s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(p.x), np.diff(p.y)))])
        note = _EXTENSIBLE.replace("length", "length (along the nodes' polyline)")
    where = (lambda v: float(np.interp(v, p.s, s)))
    contacts = []
    for ct in sol.contacts:
        q = sol.route.pulleys[ct.pulley]
        if ct.kind == "point":
            contacts.append((q.center, q.R, "point", where(ct.s_a), where(ct.s_a), q.mu))
        elif ct.kind == "arc":
            contacts.append((q.center, q.R, "arc", where(ct.s_b), where(ct.s_c), q.mu))
    pulleys, vec = sol.route.pulleys, (lambda v: np.asarray(v, dtype=float))
    return _Rod(s, p.x, p.y, p.th, p.kappa, p.nx, p.ny, sol.xi, sol.f0, sol.fl, vec(sol.route.pull0),
                vec(sol.route.pullL), vec(pulleys[0].center), vec(pulleys[-1].center), contacts, float(s[-1]), note,
                _straight(sol, s))


def _straight(sol, s) -> tuple:
    """The lengths (in the rod's arclength s) of the straight far parts that the solver left out."""
    if not sol.cut:
        return (0.0, 0.0)
    return (float(s[1] - s[0]), float(s[-1] - s[-2]))  # (the profile prolongs each end by one node)


def _on_a_route(sol) -> bool:
    """Whether ``sol`` is a route's answer (:class:`capstan_ocp.RouteSolution`, read through its
    ``route``, ``contacts`` and the route's string) rather than the cylinder's
    (:class:`capstan_ocp.Solution`, read through its ``scene``): the one result interface, tested
    by what the result carries, so that this module sits below both result types."""
    return not hasattr(sol, "scene")


def _rod_of(sol) -> _Rod:
    if _on_a_route(sol):
        return _rod_of_route(sol)
    return _rod_of_solution(sol)


def _grid(rod: _Rod, segments: int) -> np.ndarray:
    """Nodes: a uniform grid of ``segments`` on [0, ell], each contact's ends added (a grid node
    closer than a third of a segment to one of them is dropped)."""
    ell = rod.ell
    lo, hi = rod.straight[0], ell - rod.straight[1]
    uni = np.linspace(lo, hi, segments + 1)
    uni = np.unique(np.concatenate([[0.0], uni, [ell]]))
    joints = sorted({v for c in rod.contacts for v in (c[3], c[4]) if 0 < v < ell})
    if not joints:
        return uni
    h = (hi - lo) / segments
    keep = np.ones(uni.size, dtype=bool)
    for v in joints:
        keep[1:-1] &= np.abs(uni[1:-1] - v) > h / 3
    return np.unique(np.concatenate([uni[keep], joints]))


def _pieces(s_prof):
    """Index ranges of the profile between its repeated joints (where s does not increase)."""
    cuts = np.flatnonzero(np.diff(s_prof) <= 0) + 1
    return list(zip(np.concatenate([[0], cuts]), np.concatenate([cuts, [s_prof.size]])))


def _sample(s_prof, values, s_at, slope=None):
    """Values at ``s_at`` inside the profile's pieces: cubic Hermite with ``slope`` (theta with its
    curvature, so that the moments of the sampled angles are smooth), else linear."""
    out = np.interp(s_at, s_prof, values)
    if slope is None:
        return out
    for a, b in _pieces(s_prof):
        if b - a < 2:
            continue
        inside = (s_at >= s_prof[a]) & (s_at <= s_prof[b - 1])
        if inside.any():
            out[inside] = _hermite(s_prof[a:b], values[a:b], slope[a:b], s_at[inside])
    return out


def _hermite(x: np.ndarray, y: np.ndarray, dy: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The cubic Hermite interpolant of ``(x, y, dy)`` at ``at`` (``x`` increasing, ``at`` inside):
    on ``[x_k, x_k+1]`` with ``t = (at - x_k) / w``, ``w = x_k+1 - x_k``,
    ``y_k h00 + w dy_k h10 + y_k+1 h01 + w dy_k+1 h11``, with ``h00 = (1 + 2t)(1 - t)^2``,
    ``h10 = t (1 - t)^2``, ``h01 = t^2 (3 - 2t)``, ``h11 = t^2 (t - 1)``."""
    k = np.clip(np.searchsorted(x, at, side="right") - 1, 0, len(x) - 2)
    w = x[k + 1] - x[k]
    t = np.where(w > 0, (at - x[k]) / np.where(w > 0, w, 1.0), 0.0)
    h00, h10 = (1 + 2 * t) * (1 - t) ** 2, t * (1 - t) ** 2
    h01, h11 = t * t * (3 - 2 * t), t * t * (t - 1)
    return y[k] * h00 + w * dy[k] * h10 + y[k + 1] * h01 + w * dy[k + 1] * h11


def _problem(rod: _Rod, segments: int, friction: bool):
    """The discrete rod of an equilibrium: angles, loads, couples, constraints."""
    nodes = _grid(rod, segments)
    h = np.diff(nodes)
    mid = 0.5 * (nodes[1:] + nodes[:-1])
    theta = _sample(rod.s, rod.theta, mid, rod.kappa)
    r0 = np.array([rod.x[0], rod.y[0]])
    N = theta.size
    loads = np.zeros((N + 1, 2))
    loads[0] = rod.f0 * rod.e0
    loads[-1] = rod.fl * rod.eL
    couples = np.zeros(N)
    n_mid = np.stack([_sample(rod.s, rod.nx, mid), _sample(rod.s, rod.ny, mid)], axis=1)
    r = _positions(r0, theta, h)
    circles, normal, total = [], [], 0.0
    for centre, R, kind, s_start, s_end, mu in rod.contacts:
        tol = 1e-9 * max(rod.ell, 1.0)
        on = np.flatnonzero((nodes >= s_start - tol) & (nodes <= s_end + tol))
        on = on[(on > 0) & (on < N)]
        for k in on:
            circles.append((int(k), centre, R, kind == "point"))
            F = n_mid[k - 1] - n_mid[k]  # the contact's force on the node, from the profile
            nu = r[k] - np.asarray(centre, dtype=float)
            nu /= np.hypot(*nu)
            normal.append(F @ nu)  # the multiplier: the normal force
            if friction and mu > 0:
                ft = F - (F @ nu) * nu  # its tangential part: the friction, held dead
                total += math.hypot(*ft)
                loads[k] += ft
                C = 0.5 * (-nu[0] * ft[1] + nu[1] * ft[0])  # applied on the inner face: (-nu/2) x ft
                couples[k - 1] += 0.5 * C
                couples[k] += 0.5 * C
    closure = (rod.e0, rod.c_first, rod.eL, rod.c_last)
    return dict(theta=theta, r0=r0, h=h, xi=rod.xi, loads=loads, couples=couples, circles=circles,
                closure=closure, metric_length=rod.ell, multipliers=np.array(normal + [0.0])), mid, total


def compression_of(sol) -> dict | None:
    """The most compressed free span of an equilibrium, or None if no free span is in compression
    that matters.

    On a free arm ``n`` is constant and ``n1 = n.d1`` is its axial force; ``n1 < 0`` over a stretch
    of length L is a column that can buckle (docs/stability.md). It counts when
    ``|n1| L^2 / xi >= COMPRESSION_NUMBER`` (1/4: a tenth of the Euler load ``pi^2 xi / (4 L^2)``
    of a cantilever of that length); shorter or lighter compressed stretches, such as the turn
    of an arm next to its contact at large f0/xi, cannot buckle.

    Returns
    -------
    dict or None
        ``n1`` (the most negative axial force, units EA), ``s`` (where), ``length`` (the material
        length of the compressed stretch containing it) and ``euler`` (``pi^2 xi / length^2``, the
        Euler load of a pinned column of that length).
    """
    rod = _rod_of(sol)
    s = np.asarray(rod.s)
    n1 = rod.nx * np.cos(rod.theta) + rod.ny * np.sin(rod.theta)
    free = np.ones(s.size, dtype=bool)
    for _c, _R, _kind, a, b, _mu in rod.contacts:
        free &= ~((s > a) & (s < b))
    scale = max(abs(rod.f0), abs(rod.fl))
    comp = free & (n1 < -1e-9 * scale)
    # The compressed stretches: runs of compressed nodes, split at the joints (repeated arclength).
    edge = np.concatenate([[True], ~comp[:-1] | ~comp[1:] | (np.diff(s) <= 0)])
    best = None
    for run in np.split(np.arange(s.size), np.flatnonzero(edge)):
        run = run[comp[run]]
        if run.size < 2:
            continue
        length = float(s[run[-1]] - s[run[0]])
        i = int(run[np.argmin(n1[run])])
        number = -n1[i] * length ** 2 / rod.xi
        if best is None or number > best[0]:
            best = (number, i, length)
    if best is None or best[0] < COMPRESSION_NUMBER:
        return None  # below a tenth of the Euler load of a cantilever of that length
    _number, i, length = best
    return {"n1": float(n1[i]), "s": float(s[i]), "length": length,
            "euler": math.pi ** 2 * rod.xi / length ** 2}


def stability_of(sol, segments: int = SEGMENTS) -> StabilityReport:
    """The stability of an equilibrium: the second variation of its potential energy.

    The whole rod is tested (a static half-rod solution is mirrored first), so an antisymmetric
    mode is not hidden. See the module docstring and docs/stability.md for the energy, the
    constraints and the reduced Hessian.

    Parameters
    ----------
    sol : Solution or RouteSolution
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
    rod = _rod_of(sol)
    sliding = any(c[5] > 0 for c in rod.contacts)
    criterion = DEAD_FRICTION if sliding else POTENTIAL
    data, mid, friction = _problem(rod, int(segments), sliding)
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
    RouteSolution): the test runs once, on first access, and is kept in ``_stability``."""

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


# ----------------------------------------------------------------------------------------------
# The rule on the solvers' return paths (docs/stability.md, "The rule")


def instability_possible(sol, compression: dict | None = None) -> bool:
    """Where :func:`capstan_ocp.solve` and :func:`capstan_ocp.solve_route` test their answer: a free
    span in compression (``compression``, :func:`compression_of`'s answer, when the caller has it),
    or load lines that meet past half a turn (``phi > pi``; on a route, a pulley that the string
    route wraps by more than pi). The test itself costs a fraction of a second
    (docs/stability.md, "Cost"); ``sol.stable`` runs it anywhere."""
    if _on_a_route(sol):
        past_half = any(w > math.pi for w in sol.string.wraps)
    else:
        past_half = sol.scene.phi > math.pi
    return past_half or (compression if compression is not None else compression_of(sol)) is not None


def _described(sol) -> str:
    if _on_a_route(sol):
        return f"kinds {sol.kinds}, fl/f0 = {sol.ratio:.6g}"
    where = f"s_a = {sol.s_a:.4g}" if sol.regime == "point" else f"s_b = {sol.s_b:.4g}, s_c = {sol.s_c:.4g}"
    return f"{sol.regime}, fl/f0 = {sol.ratio:.6g}, {where}"


def checked(sol, stacklevel: int = 2):
    """The answer of a solve under the stability rule (docs/stability.md, "The rule").

    Where an instability is possible (:func:`instability_possible`) the answer is tested. An
    unstable answer is never returned: the first alternative found stable (or, failing that, not
    found unstable) takes its place, the unstable one moving to the front of its ``alternatives``,
    with a :class:`~capstan_ocp.errors.StabilityWarning`; with none, the load is refused with
    :class:`~capstan_ocp.errors.UnstableEquilibriumError`. An answer with a free span in
    compression that is returned carries a :class:`~capstan_ocp.errors.CompressionWarning`.

    Raises
    ------
    UnstableEquilibriumError
        If the answer is unstable and no alternative is not.
    """
    import warnings

    comp = compression_of(sol)
    if not instability_possible(sol, comp):
        return sol
    report = sol.stability
    if report.stable is False:
        others = [a for a in sol.alternatives if a.stability.stable is True]
        others = others or [a for a in sol.alternatives if a.stability.stable is None]
        if not others:
            raise UnstableEquilibriumError(
                f"the equilibrium found at f0={sol.f0:.6g} ({_described(sol)}) is unstable and no stable one was "
                f"found: the energy's second variation has the eigenvalue {report.eigenvalue:.3g} EA "
                f"({report.criterion}; docs/stability.md)", solution=sol)
        new = others[0]
        new.alternatives = (sol, *(a for a in sol.alternatives if a is not new))
        sol.alternatives = ()
        new.stats["chosen"] = "stable alternative"  # (the summary says why it is the answer)
        warnings.warn(StabilityWarning(
            f"the equilibrium reached at f0={sol.f0:.6g} ({_described(sol)}) is unstable "
            f"(eigenvalue {report.eigenvalue:.3g}, {report.criterion}); returned the alternative "
            f"{_described(new)}, stable = {new.stability.stable}; the unstable one is sol.alternatives[0]"),
            stacklevel=stacklevel + 1)
        sol = new
        comp = compression_of(sol)
    if comp is not None:
        warnings.warn(CompressionWarning(
            f"a free span is in compression: n1 = {comp['n1']:.3g} EA at s = {comp['s']:.4g}, over a stretch of "
            f"{comp['length']:.4g} (pi^2 xi / L^2 = {comp['euler']:.3g}); sol.stable = {sol.stability.stable} "
            f"({sol.stability.criterion})"), stacklevel=stacklevel + 1)
    return sol
