"""The contact-agnostic check of a belt drive: the closed extensible loop with stick and slip.

:func:`capstan_ocp.solve_drive` assumes each pulley's contact structure (touch-down, adhesion
arc, slip arc, lift-off; docs/drives.md, "With bending", (B1)-(B15)). :func:`whole_drive`
assumes none. As :func:`capstan_ocp.whole_rod.whole_route`, the whole belt is discretised on a
uniform mesh of N intervals of its unstretched length L0, and every pulley j may push on every
interval k with a contact force per unit (unstretched) length ``p2_jk >= 0``, relaxed
complementarity ``g_jk = |r_k+1/2 - c_j| - R_j >= 0``, ``p2 g <= eps``. Friction knows no
adhesion or slip arc either: pulley j turns with an unknown surface speed ``u_j`` (at the
centre line's radius ``R_j``, per unit flux of unstretched length), the belt moves at
``1 + n1`` (its stretch), and the friction per unit length on the belt, along the travel ``d1``,
is a regularised Coulomb law against the relative sliding::

    slide_jk = (1 + n1_k) - u_j,        p1_jk = -mu_j p2_jk tanh(slide_jk / delta),

so ``|p1| < mu p2`` only where ``|slide| <~ delta`` (adhesion) and ``|p1| -> mu p2`` where the
belt slides. The homotopy drives eps and delta to zero together, each IPOPT solve from the last.

The equations, midpoint values on interval k (``h = L0 / N``, forces in EA, the extensible rod
of docs/model.md: ``m = xi k`` with k the deformed curvature)::

    x_k+1 - x_k = h (1 + n1) cos th,      y_k+1 - y_k = h (1 + n1) sin th,
    th_k+1 - th_k = h (1 + n1) (m_k + m_k+1) / (2 xi),
    n_k+1 - n_k = -h sum_j (sigma_j p2_j d2 + p1_j d1),
    m_k+1 - m_k = -h ((1 + n1) n.d2 + sum_j sigma_j p1_j / 2),

(the friction acts on the belt's inner face, half a thickness from the centre line toward the
pulley: the couple ``sigma p1 / 2``), closed periodically::

    r_N = r_0,  th_N = th_0 + 2 pi w (w the loop's winding),  n_N = n_0,  m_N = m_0,

with the material shift gauge fixed by ``(r_0 + shift (r_1 - r_0) - r*) . t* = 0``: s = 0 is where
the belt crosses the normal through the midpoint r* of the string loop's closing span (direction
t*), ``shift`` intervals past node 0 (0 unless asked: the mesh's offset on the belt). Each
pulley's torque, the moment of its contact forces about its centre in its sense of rotation,
the friction on the inner face (radius ``R - 1/2``)::

    Q_j = sigma_j h sum_k [ (r_k+1/2 - c_j) x F_jk + sigma_j p1_jk / 2 ],

is the drive's ``factor * torque_j`` on every pulley but the driver (an idler's is zero); the
driver's torque and all the speeds ``u_j`` are unknowns. There are as many unknowns as
equations: the closure is one more condition than the initial state has components (the
gauge), and the driver's speed is the one more unknown. The speed ratio is ``u_k / u_d`` (fixing
the driver's speed as the reference and leaving the flux free is the same problem).

The unstretched length L0 is :attr:`BendingDriveSolution.unstretched_length` of
:func:`capstan_ocp.solve_drive`'s answer, which also gives the start: its span tensions,
speeds and slip arcs laid on the string loop's geometry (every wrap an arc of the contact
circle, the tension constant on the adhesion arc and geometric across the slip arc at its end).
The start may be solve_drive's answer for the drive at other torques (for a drive solve_drive
refuses, e.g. past its gross slip): the loads are then continued to the drive's at the
homotopy's last eps and delta.

**Accuracy** (the two-pulley drive of tests/test_drive_bending.py, h = 2, 1, 0.5 thicknesses, delta =
1e-3 T0): the span tensions agree with solve_drive's to second order (2.3e-5, 5.3e-6, 1.3e-6 EA of
T0 = 1e-3), the driver's torque to first (3e-4, 1e-4, 2e-5 of it), the load's slip arc to
0.02, 0.01, 0.0002 rad; the driver's slip arc, whose ends carry spikes, only to an interval or two
(-0.016, +0.004, +0.014 rad). The speeds do not converge to solve_drive's: a touch-down is a spike
of p2 on one or two intervals, and the regularised law gives it friction (up to half its limit),
which solve_drive's purely normal touch-down (B2) has not; its impulse shifts the adhesion arc's
n1, hence u, by a few 1e-6 at any mesh, at one phase of it (the speed ratio's 1 to 2% of the
creep). The impulse depends on where the touch-down falls in its interval: moving the mesh along the belt by a
fraction of an interval (``shift``) moves the speed ratio's offset over -7.4e-6 .. +8.4e-6 at
h = 2 and -3.9e-6 .. +2.9e-6 at h = 1, a first-order error whose sign the mesh's phase sets. Its
mean over the phase (:func:`phase_averaged_speed_ratio`) converges where the touch-down's friction
is in the law's linear range, ``lambda h / (R delta) <~ 0.5`` (lambda the touch-down force): at
``delta = 0.1 T0`` the mean over 8 phases is +0.955e-6, +0.231e-6, +0.011e-6 off solve_drive's at
h = 2, 1, 0.5 (0.1% of the creep at most, extrapolated), and ``delta = 2e-2 T0`` moves it by less
than the mesh does. At the default ``1e-3 T0`` the friction of the spike's lightly loaded interval
saturates and the mean keeps about -0.9e-6 (docs/drives.md, "The contact-agnostic check", with the
discretisations tried against it).

Requires nothing beyond CasADi; slow (tens of seconds), for tests and studies.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import casadi as ca
import numpy as np

from .drive_bending import solve_drive
from .drives import BeltDrive
from .errors import ConvergenceError
from .margins import self_contact_margin
from .whole_rod import contact_set, refuse_self_contact

__all__ = ["WholeDrive", "phase_averaged_speed_ratio", "whole_drive"]

#: The homotopy: the relaxation eps of the complementarity (thicknesses, p2 in units of T0 / R)
#: and the regularisation delta of the friction law in units of the pretension T0, step by step.
DRIVE_HOMOTOPY = ((1e-2, 1e-1), (1e-3, 3e-2), (1e-4, 1e-2), (1e-5, 3e-3), (1e-6, 1e-3))

#: A contact interval slips where ``|p1| >= SLIP_FRICTION mu p2`` (``|slide| > 2.65 delta``). A lower
#: threshold reads the discrete touch-down's spike, which needs friction near its limit, as slip.
SLIP_FRICTION = 0.99

#: Steps of the loads from a start's to the drive's (a start at other torques), at the homotopy's end.
LOAD_STEPS = 4



@dataclass(frozen=True)
class WholeDrive:
    """A belt drive's steady state found without a contact structure (:func:`whole_drive`).

    Attributes
    ----------
    drive : BeltDrive
    xi, length : float
        Bending stiffness and the unstretched length L0 of the loop.
    s, x, y, theta, m, nx, ny : ndarray, shape (N + 1,)
        Nodes: unstretched arclength from the gauge point, centre line, tangent angle, moment, force.
    p2, p1, slide, gap : ndarray, shape (N, pulleys)
        Each pulley's contact force and friction per unit length, the relative sliding
        ``(1 + n1) - u_j`` and the clearance, at each interval's midpoint.
    speeds : ndarray, shape (pulleys,)
        The surface speeds ``u_j`` per unit flux of unstretched length.
    speed_ratio : tuple of float
        ``u_k / u_driver``.
    torques : ndarray, shape (pulleys,)
        ``Q_j``, the belt's torque on each pulley in its sense of rotation, EA H.
    driver_torque : float
        ``-Q_driver``.
    tensions : ndarray, shape (pulleys,)
        ``|n|`` at the node nearest the midpoint of each string span (span j from pulley j to j + 1).
    kinds : tuple of {"none", "point", "arc"}
    wraps, slips : ndarray, shape (pulleys,)
        Each contact's angle ``sum h (1 + n1) / R`` over its contact set, and that over the
        intervals that slip (``|p1| >= SLIP_FRICTION mu p2``), rad.
    complementarity : float
        ``max p2 g`` (p2 in units of T0 / R) at the end of the homotopy.
    delta : float
        The friction law's last regularisation, EA.
    self_contact : float
    """

    drive: BeltDrive
    xi: float
    length: float
    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    m: np.ndarray
    nx: np.ndarray
    ny: np.ndarray
    p2: np.ndarray
    p1: np.ndarray
    slide: np.ndarray
    gap: np.ndarray
    speeds: np.ndarray
    speed_ratio: tuple
    torques: np.ndarray
    driver_torque: float
    tensions: np.ndarray
    kinds: tuple
    wraps: np.ndarray
    slips: np.ndarray
    complementarity: float
    delta: float
    self_contact: float
    w: np.ndarray = field(repr=False, default=None)


@lru_cache(maxsize=4)
def _nlp(n: int, pulleys: int, driver: int):
    """The loop's NLP on n intervals; parameters the scene, eps and delta; scaled unknowns.

    Parameters ``T0, xi, L0, eps, delta, ks, ls, px, py, tx, ty, wind, shift`` and per pulley
    ``R, mu, cx, cy, sigma, Q``. Unknowns ``x/ls, y/ls, th, m/(xi ks), n/T0`` at the nodes,
    ``(u_j - 1) / T0``, each pulley's torque accumulated from s = 0 at the nodes by ``T0 R_j`` (so
    that no row of the Jacobian is a dense sum over the loop), ``p2_j R_j / T0`` on the intervals.
    """
    J = pulleys
    p = ca.SX.sym("p", 13 + 6 * J)
    T0, xi, L0, eps, delta, ks, ls, px, py, tx, ty, wind, shift = (p[i] for i in range(13))
    pul = [tuple(p[13 + 6 * j + k] for k in range(6)) for j in range(J)]
    Rmin = ca.mmin(ca.vertcat(*[q[0] for q in pul]))
    h = L0 / n
    X, Y, TH, M = (ca.SX.sym(k, n + 1) for k in ("x", "y", "th", "m"))
    NX, NY = ca.SX.sym("nx", n + 1), ca.SX.sym("ny", n + 1)
    P2 = ca.SX.sym("p2", n, J)
    U = ca.SX.sym("u", J)
    A = ca.SX.sym("a", n + 1, J)  # the torques accumulated from s = 0, by T0 R_j
    x, y, m, nx, ny = ls * X, ls * Y, xi * ks * M, T0 * NX, T0 * NY
    thm = 0.5 * (TH[1:] + TH[:-1])
    c, s = ca.cos(thm), ca.sin(thm)
    nxm, nym = 0.5 * (nx[1:] + nx[:-1]), 0.5 * (ny[1:] + ny[:-1])
    n1, n2 = nxm * c + nym * s, -nxm * s + nym * c
    xm, ym = 0.5 * (x[1:] + x[:-1]), 0.5 * (y[1:] + y[:-1])
    fx = fy = couple = 0
    gaps, comps, p2s, p1s, slides, torques = [], [], [], [], [], []
    for j, (R, mu, cx, cy, sg, Q) in enumerate(pul):
        p2 = T0 / R * P2[:, j]
        slide = n1 - T0 * U[j]  # (1 + n1) - u_j
        p1 = -mu * p2 * ca.tanh(slide / delta)
        Fx, Fy = -sg * p2 * s + p1 * c, sg * p2 * c + p1 * s  # sigma p2 d2 + p1 d1
        fx, fy, couple = fx + Fx, fy + Fy, couple + sg * p1 / 2
        torques.append(sg * ((xm - cx) * Fy - (ym - cy) * Fx + sg * p1 / 2))  # the moment per unit length
        gap = ca.sqrt((xm - cx) ** 2 + (ym - cy) ** 2) - R
        gaps.append(gap)
        comps.append(P2[:, j] * gap)
        p2s.append(p2)
        p1s.append(p1)
        slides.append(slide)
    st = 1 + n1
    eqs = [(x[1:] - x[:-1] - h * st * c) / h, (y[1:] - y[:-1] - h * st * s) / h,
           (TH[1:] - TH[:-1]) / (h * ks) - st * 0.5 * (M[1:] + M[:-1]),
           (nx[1:] - nx[:-1] + h * fx) / (h * T0 / Rmin), (ny[1:] - ny[:-1] + h * fy) / (h * T0 / Rmin),
           (m[1:] - m[:-1] + h * (st * n2 + couple)) / (h * T0)]
    eqs += [X[-1] - X[0], Y[-1] - Y[0], TH[-1] - TH[0] - wind, M[-1] - M[0], NX[-1] - NX[0], NY[-1] - NY[0],
            ((x[0] + shift * (x[1] - x[0]) - px) * tx + (y[0] + shift * (y[1] - y[0]) - py) * ty) / ls]
    # Each torque accumulated along the loop (local rows, not one dense sum): A_j(0) = 0, A_j(N) = Q_j.
    for j in range(J):
        sc = T0 * pul[j][0]
        eqs += [(A[1:, j] - A[:-1, j]) - h * torques[j] / sc, A[0, j]]
        if j != driver:
            eqs.append(A[-1, j] - pul[j][5] / sc)
    g_eq = ca.vertcat(*[ca.vec(e) for e in eqs])
    comp = ca.vertcat(*comps)
    w = ca.vertcat(ca.vec(X), ca.vec(Y), ca.vec(TH), ca.vec(M), NX, NY, U, ca.vec(A), ca.vec(P2))
    g = ca.vertcat(g_eq, *gaps, comp)
    solver = ca.nlpsol("whole_drive", "ipopt", {"x": w, "p": p, "f": ca.sum1(comp) / n, "g": g},
                       {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-10,
                                                       "constr_viol_tol": 1e-10, "max_iter": 1500,
                                                       "mu_strategy": "adaptive", "mumps_pivot_order": 0}})
    Q = ca.vertcat(*[T0 * pul[j][0] * A[-1, j] for j in range(J)])
    out = ca.Function("out", [w, p], [x, y, TH, m, nx, ny, ca.horzcat(*p2s), ca.horzcat(*p1s), ca.horzcat(*slides),
                                      ca.horzcat(*gaps), 1 + T0 * U, Q, ca.mmax(comp)])
    return solver, out, int(g_eq.numel()), n * J


def _unloaded(drive: BeltDrive) -> BeltDrive:
    """The drive with every torque 0 and factor 1: what a start of :func:`whole_drive` must share with it."""
    return replace(drive, pulleys=tuple(replace(q, torque=0.0) for q in drive.pulleys), factor=1.0)


def _geometry(drive: BeltDrive):
    """The gauge point and direction (the closing span's midpoint and direction) of the string loop."""
    loop = drive.loop
    N = len(drive.pulleys)
    a, b = np.asarray(loop.liftoff[N - 1]), np.asarray(loop.touchdown[0])
    return loop, 0.5 * (a + b), np.asarray(loop.tangents[N - 1])


def _start(drive: BeltDrive, sol, xi: float, L0: float, n: int, ks: float, ls: float, shift: float = 0.0) -> tuple:
    """solve_drive's tensions, speeds and slip arcs on the string loop's geometry, on the uniform mesh.

    Returns the scaled unknowns and the loop's winding ``2 pi w``."""
    loop, mid, t = _geometry(drive)
    N, T0 = len(drive.pulleys), sol.tensions.mean()
    pts, ten, p2 = [], [], []  # (x, y, theta, T, k) samples along the deformed loop; p2 per pulley

    def segment(a, b, T):
        for q in np.linspace(0, 1, max(int(np.hypot(*(b - a))), 2) + 1)[:-1]:
            r = a + q * (b - a)
            pts.append((r[0], r[1], math.atan2(b[1] - a[1], b[0] - a[0]), T, 0.0, -1))

    segment(mid, np.asarray(loop.touchdown[0]), sol.tensions[N - 1])
    for i, q in enumerate(drive.pulleys):
        c, R, sg, beta = np.asarray(q.center), q.R, q.sigma, loop.wraps[i]
        a0 = math.atan2(*(np.asarray(loop.touchdown[i]) - c)[::-1])
        Tin, Tout = sol.tensions[i - 1], sol.tensions[i]
        bs = min(sol.contacts[i].slip, beta)
        for phi in np.linspace(0, beta, max(int(R * beta), 2) + 1)[:-1]:
            a = a0 - sg * phi
            f = 0.0 if bs == 0 else max(0.0, (phi - (beta - bs)) / bs)
            T = Tin * (Tout / Tin) ** f
            pts.append((c[0] + R * math.cos(a), c[1] + R * math.sin(a), a - sg * math.pi / 2, T, -sg / R, i))
        end = np.asarray(loop.touchdown[(i + 1) % N]) if i < N - 1 else mid
        segment(np.asarray(loop.liftoff[i]), end, Tout)
    pts.append(pts[0])
    P = np.array(pts)
    th = np.unwrap(P[:, 2])
    wind = 2 * math.pi * round((th[-1] - th[0]) / (2 * math.pi))
    ds = np.hypot(np.diff(P[:, 0]), np.diff(P[:, 1]))
    sig = np.concatenate([[0], np.cumsum(ds / (1 + P[:-1, 3]))])
    sig *= L0 / sig[-1]
    s = np.linspace(0, L0, n + 1) - shift * L0 / n  # the nodes' material coordinates from the gauge point
    sm = 0.5 * (s[1:] + s[:-1])
    x, y, T, k = (np.interp(s, sig, P[:, col], period=L0) for col in (0, 1, 3, 4))
    th = np.interp(s % L0, sig, th) - wind * (s < 0)
    th[-1] = th[0] + wind
    own = np.rint(np.interp(sm % L0, sig, P[:, 5], left=-1, right=-1)).astype(int)
    Tm = np.interp(sm, sig, P[:, 3], period=L0)
    P2 = np.zeros((n, N))
    for j in range(N):
        P2[own == j, j] = Tm[own == j] * (1 + Tm[own == j]) / T0  # p2 R / T0 = T (1 + T) / T0
    m = xi * k
    cd = sol.contacts[drive.driver]
    U = np.array([sol.speed_ratio[j] * (1 + cd.tension_in + cd.friction_touchdown) - 1 for j in range(N)]) / T0
    A = np.zeros((n + 1, N))  # the accumulated torques by T0 R_j: from the guess's friction-free forces, 0
    w = np.concatenate([x / ls, y / ls, th, m / (xi * ks), T * np.cos(th) / T0, T * np.sin(th) / T0, U,
                        A.ravel(order="F"), P2.ravel(order="F")])
    return w, wind, (mid, t)


def _loop_margin(s, x, y) -> float:
    """:func:`capstan_ocp.margins.self_contact_margin` of a closed loop: the smallest over four windows of
    three quarters of the loop, starting a quarter apart (every pair of parts within half a loop of each
    other lies in one window, where the distance along the loop is the shorter way round)."""
    L, n = s[-1], s.size - 1
    out = []
    for k in range(4):
        i = (np.arange(3 * n // 4 + 1) + k * n // 4) % n
        out.append(self_contact_margin(s[: i.size] - s[0], x[i], y[i]))
    return float(min(out))


def _homotopy(delta: float) -> tuple:
    """The homotopy's steps ``(eps, delta / T0)`` ending at the friction law's regularisation ``delta`` (T0).

    ``DRIVE_HOMOTOPY`` with every delta below the asked one raised to it (eps still driven to its last,
    1e-6); below ``DRIVE_HOMOTOPY``'s last delta (1e-3) it is continued at that eps in steps of a factor
    ``sqrt(10)`` at most. ``delta = 1e-3`` is ``DRIVE_HOMOTOPY`` itself."""
    steps = [(eps, max(d, delta)) for eps, d in DRIVE_HOMOTOPY]
    eps, d = steps[-1]
    while d > delta:
        d = max(delta, d / math.sqrt(10))
        steps.append((eps, d))
    return tuple(steps)


def whole_drive(drive: BeltDrive, xi: float = 1 / 12, n: int = 1280, *, start=None, shift: float = 0.0,
                delta: float = 1e-3) -> WholeDrive:
    """A belt drive's steady state with bending, no contact structure and no adhesion or slip arc assumed.

    The closed extensible loop on a uniform mesh of its unstretched length, each pulley's contact
    force ``p2 >= 0`` on every interval with the relaxed complementarity of
    :func:`capstan_ocp.whole_rod.whole_route`, and the friction ``p1 = -mu p2 tanh(slide / delta)``
    against the relative sliding ``slide = (1 + n1) - u_j`` of the belt on pulley j (the module's
    docstring writes the equations out).

    Parameters
    ----------
    drive : BeltDrive
        At rest (``speed = 0``), a pretension (or length) as :func:`capstan_ocp.solve_drive` takes.
    xi : float, optional
        Bending stiffness ``I / (A H^2)``, ``> 0``.
    n : int, optional
        Intervals of the uniform mesh of the loop's unstretched length (``>= 100``).
    start : BendingDriveSolution, optional
        ``solve_drive(drive, xi)``'s answer, if already at hand: it gives L0 and the start. It may be
        the answer for the same drive at other torques (or factor), e.g. for a drive that solve_drive
        refuses: the homotopy then runs at the start's torques, and the torques are continued to the
        drive's at its last eps and delta (``LOAD_STEPS`` steps, halved on a failure). L0 is the
        start's, which with ``pretension`` is the drive's at every torque (the loop at zero torque).
    shift : float, optional
        Where the mesh sits on the belt, in ``[0, 1)`` intervals: node k is at unstretched arclength
        ``s_k = (k - shift) h`` from the gauge point, so the gauge row reads
        ``(r_0 + shift (r_1 - r_0) - r*) . t* = 0``. Every contact end then falls elsewhere in its
        interval; the answers' dependence on it is the mesh's sub-grid error (docs/drives.md, "The
        contact-agnostic check": the speed ratio's is first order, with a coefficient of either sign).
    delta : float, optional
        The friction law's last regularisation, in units of the pretension T0 (``[1e-5, 0.1]``): the
        homotopy stops at it (``DRIVE_HOMOTOPY``, every step's delta raised to it, eps still driven to
        1e-6), or is continued below 1e-3 in steps of ``sqrt(10)``. The default 1e-3 is
        ``DRIVE_HOMOTOPY`` itself.

    Returns
    -------
    WholeDrive

    Raises
    ------
    ValueError
        Naming the argument: not a BeltDrive, a belt speed, ``xi``, ``n``, ``shift`` or ``delta`` out of range, a
        ``start`` of another drive or xi.
    ConvergenceError
        If IPOPT fails at a step of the homotopy.
    NoEquilibriumError
        If the loop found crosses or touches itself, or solve_drive refuses the drive (gross slip).
    """
    if not isinstance(drive, BeltDrive):
        raise ValueError(f"drive must be a capstan_ocp.BeltDrive, got {type(drive).__name__}")
    if drive.speed != 0:
        raise ValueError(f"drive: whole_drive takes a drive at rest (speed 0), got speed {drive.speed!r}")
    if not (isinstance(xi, (int, float)) and math.isfinite(xi) and xi > 0):
        raise ValueError(f"xi must be a finite number > 0, got {xi!r}")
    if isinstance(n, bool) or not isinstance(n, int) or n < 100:
        raise ValueError(f"n must be an integer >= 100 (intervals of the loop), got {n!r}")
    if isinstance(shift, bool) or not (isinstance(shift, (int, float)) and 0 <= shift < 1):
        raise ValueError(f"shift must be a number in [0, 1) (intervals), got {shift!r}")
    if isinstance(delta, bool) or not (isinstance(delta, (int, float)) and 1e-5 <= delta <= 0.1):
        raise ValueError(f"delta must be a number in [1e-5, 0.1] (the friction law's last regularisation, "
                         f"units of the pretension T0), got {delta!r}")
    if start is not None and not (isinstance(getattr(start, "drive", None), BeltDrive)
                                  and _unloaded(start.drive) == _unloaded(drive) and getattr(start, "xi", None) == xi):
        raise ValueError("start must be solve_drive's answer for this drive (its torques may differ) and xi, got one "
                         f"for {getattr(start, 'drive', start)!r} at xi = {getattr(start, 'xi', None)!r}")
    sol = solve_drive(drive, xi=xi, limit=False) if start is None else start
    L0, N, d = float(sol.unstretched_length), len(drive.pulleys), drive.driver
    T0 = float(sol.tensions.mean())
    ks = max(1.0 / min(q.R for q in drive.pulleys), math.sqrt(2 * T0 / xi))
    ls = max(math.hypot(*q.center) + q.R for q in drive.pulleys)
    w, wind, (mid, t) = _start(drive, sol, xi, L0, n, ks, ls, shift)
    solver, out, n_eq, n_gap = _nlp(n, N, d)
    lbx = np.full(w.size, -np.inf)
    lbx[w.size - n_gap:] = 0.0
    lbg = np.concatenate([np.zeros(n_eq), np.zeros(n_gap), np.full(n_gap, -np.inf)])
    Q = drive.factor * np.array([q.torque for q in drive.pulleys])
    Q_start = sol.drive.factor * np.array([q.torque for q in sol.drive.pulleys])

    def params(eps, delta, loads):
        p = [T0, xi, L0, eps, delta * T0, ks, ls, mid[0], mid[1], t[0], t[1], wind, shift]
        for j, q in enumerate(drive.pulleys):
            p += [q.R, q.mu, q.center[0], q.center[1], q.sigma, loads[j]]
        return p

    def step(w, eps, delta, loads):
        ubg = np.concatenate([np.zeros(n_eq), np.full(n_gap, np.inf), np.full(n_gap, eps)])
        res = solver(x0=w, p=params(eps, delta, loads), lbx=lbx, lbg=lbg, ubg=ubg)
        status = solver.stats()["return_status"]
        return np.asarray(res["x"]).ravel(), status in ("Solve_Succeeded", "Solved_To_Acceptable_Level"), status

    homotopy = _homotopy(float(delta))
    for eps, delta in homotopy:  # at the start's loads
        w, ok, status = step(w, eps, delta, Q_start)
        if not ok:
            raise ConvergenceError(f"whole drive: IPOPT returned {status} at eps = {eps:g}, delta = {delta:g} T0")
    # A start at other loads: the loads continued from the start's to the drive's at the last eps and
    # delta, LOAD_STEPS steps, each halved on a failure down to 1/64 of the way.
    a, da = 0.0, 1.0 / LOAD_STEPS
    while a < 1.0 and np.any(Q != Q_start):
        b = min(1.0, a + da)
        w1, ok, status = step(w, eps, delta, Q_start + b * (Q - Q_start))
        if ok:
            w, a = w1, b
        elif da > 1 / 64:
            da /= 2
        else:
            raise ConvergenceError(f"whole drive: IPOPT returned {status} continuing the loads from the start's, "
                                   f"{a:.4g} of the way")
    vals = [np.asarray(v) for v in out(w, params(eps, delta, Q))]
    x, y, th, m, nx, ny = (v.ravel() for v in vals[:6])
    p2, p1, slide, gap = vals[6:10]
    u, torques, comp = vals[10].ravel(), vals[11].ravel(), float(vals[12][0, 0])
    s = np.linspace(0, L0, n + 1) - shift * L0 / n
    h = L0 / n
    loop = drive.loop
    tensions = []
    for j in range(N):
        a, b = np.asarray(loop.liftoff[j]), np.asarray(loop.touchdown[(j + 1) % N])
        c = 0.5 * (a + b)
        k = int(np.argmin(np.hypot(x - c[0], y - c[1])))
        tensions.append(math.hypot(nx[k], ny[k]))
    thm = 0.5 * (th[1:] + th[:-1])
    n1 = 0.5 * (nx[1:] + nx[:-1]) * np.cos(thm) + 0.5 * (ny[1:] + ny[:-1]) * np.sin(thm)
    kinds, wraps, slips = [], [], []
    for j, q in enumerate(drive.pulleys):
        kind, _, _, idx = contact_set(s, gap[:, j], p2[:, j], q.d, T0)
        kinds.append(kind)
        wraps.append(float(np.sum(h * (1 + n1[idx]) / q.R)))
        slipping = idx[np.abs(p1[idx, j]) >= SLIP_FRICTION * q.mu * p2[idx, j]]
        slips.append(float(np.sum(h * (1 + n1[slipping]) / q.R)))
    result = WholeDrive(drive, float(xi), L0, s, x, y, th, m, nx, ny, p2, p1, slide, gap, u,
                        tuple(float(v) for v in u / u[d]), torques, float(-torques[d]), np.array(tensions),
                        tuple(kinds), np.array(wraps), np.array(slips), comp, homotopy[-1][1] * T0,
                        _loop_margin(s, x, y), w)
    return refuse_self_contact(result, "whole drive")


#: The phase-averaged speed ratio's defaults (:func:`phase_averaged_speed_ratio`): the friction law's
#: regularisation in units of T0, and the shifts of the mesh averaged over.
PHASE_DELTA, PHASE_SHIFTS = 0.1, 4


def phase_averaged_speed_ratio(drive: BeltDrive, xi: float = 1 / 12, n: int = 1280, *, start=None,
                               delta: float = PHASE_DELTA, shifts: int = PHASE_SHIFTS):
    """The speed ratio of :func:`whole_drive` averaged over where the mesh sits on the belt.

    A touch-down is a spike of ``p2`` on one or two intervals, and its friction impulse, which shifts
    the pulley's speed, depends on where in its interval the touch-down falls: the speed ratio's
    offset from :func:`capstan_ocp.solve_drive`'s is a function of the mesh's phase ``shift`` of
    period one interval, of amplitude first order in h. Its mean over the phase::

        sr(n) = (1 / S) sum_{i=0}^{S-1} u_k / u_d (whole_drive(..., n, shift = i / S, delta)),

    the trapezoid rule of that periodic function on S equally spaced phases, removes the part that
    changes sign with the phase. The mean converges with the mesh once the spike's friction is in the
    law's linear range, ``x = lambda h / (R delta) <~ 0.5`` (lambda the touch-down's force): the
    friction impulse is then linear in the phase. At the default ``delta = 0.1 T0`` (x = 0.08 at h = 2
    on the two-pulley drive of the tests) four phases give the mean of eight to 0.05e-6 (docs/drives.md,
    "The contact-agnostic check").

    Parameters
    ----------
    drive, xi, n, start
        As :func:`whole_drive` (``start`` is solved once if not given).
    delta : float, optional
        The friction law's last regularisation in units of T0, ``[1e-5, 0.1]``.
    shifts : int, optional
        The number S of equally spaced phases ``i / S``, ``1 <= S <= 64``.

    Returns
    -------
    mean : tuple of float
        ``sr(n)``, one per pulley (the driver's 1).
    ratios : ndarray, shape (shifts, pulleys)
        Each phase's speed ratio.

    Raises
    ------
    ValueError
        ``shifts`` out of range, or any argument :func:`whole_drive` refuses.
    ConvergenceError, NoEquilibriumError
        As :func:`whole_drive`, at any of the phases.
    """
    if isinstance(shifts, bool) or not isinstance(shifts, int) or not 1 <= shifts <= 64:
        raise ValueError(f"shifts must be an integer in [1, 64] (phases of the mesh), got {shifts!r}")
    if start is None:
        if not isinstance(drive, BeltDrive):
            raise ValueError(f"drive must be a capstan_ocp.BeltDrive, got {type(drive).__name__}")
        start = solve_drive(drive, xi=xi, limit=False)
    ratios = np.array([whole_drive(drive, xi, n, start=start, shift=i / shifts, delta=delta).speed_ratio
                       for i in range(shifts)])
    return tuple(float(v) for v in ratios.mean(axis=0)), ratios
