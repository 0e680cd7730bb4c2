"""A contact-agnostic check: the whole rod on a fine mesh with a distributed contact force.

The regimes of :mod:`capstan_ocp.regimes` assume the contact structure (a point, or an arc with
a concentrated force at lift-off). This module assumes none. The rod is discretised on a
uniform mesh of N intervals of its whole length; on every interval k a normal contact force per
unit length ``p2_k >= 0`` may act on the rod's inner face, with Amontons-Coulomb friction of
the sliding rod and its torque about the centre line. The rod and the cylinder satisfy the
complementarity conditions of contact, relaxed by eps::

    g_k = |r_k+1/2| - R >= 0,     p2_k >= 0,     p2_k g_k <= eps,

and eps is driven to zero by a homotopy, each IPOPT solve warm-started from the last (the
objective ``sum_k h p2_k g_k`` pulls every relaxed solution to the complementary one). A
concentrated force comes out as a spike of p2 on one or two intervals, of impulse
``sum h p2``, seen as the jump of the shear across it.

The equations, with midpoint values on interval k (``th_k+1/2``, ``d1, d2`` there) and
``h = ell / N`` (inextensible rod, units of the paper)::

    x_k+1 - x_k = h cos th,   y_k+1 - y_k = h sin th,   th_k+1 - th_k = h (m_k + m_k+1) / (2 xi),
    n_k+1 - n_k = -h p2_k (-mu d1 + d2),    m_k+1 - m_k = -h (n.d2 - mu p2_k / 2),

with ``n(0) = -f0 e0``, ``m(0) = 0``, ``n(ell) = fl eL``, ``m(ell) = 0`` and the closure
``r(0).e0 = r(ell).eL``. The scheme is second order where the solution is smooth and first
order across the contact's ends: about 1e-4 in fl/f0 at a few thousand intervals.

**Self-contact.** The equations know nothing of the rod's own thickness: a rod that loops
around, or whose arms cross, satisfies them as well as one that does not. Such a rod is no
equilibrium of the problem (self-contact is not modelled), so each answer is checked as the
regimes' are (:func:`capstan_ocp.margins.self_contact_margin`): the distance between the
centre lines of parts more than ``SELF_CONTACT_GAP`` thicknesses apart along the rod, less
one thickness, must be ``>= -ADMISSIBILITY_TOL``. A rod that crosses or touches itself is
refused with :class:`~capstan_ocp.errors.NoEquilibriumError`, which names where and keeps the
rod found as its ``rod`` attribute (for a study, never as an answer).

Requires nothing beyond CasADi; it is slow (seconds) and meant for tests and studies.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from .assembler import serialized
from .errors import ConvergenceError, NoEquilibriumError
from .routes import Route, default_length
from .scene import Scene
from .margins import ADMISSIBILITY_TOL, SELF_CONTACT_GAP, self_contact_margin

__all__ = ["WholeRod", "WholeRoute", "whole_rod", "whole_route", "contact_set", "refuse_self_contact"]

#: The relaxation eps of the complementarity, in units of f0 (times a thickness), step by step.
HOMOTOPY = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8, 1e-10)

#: A route's homotopy stops at 1e-8: its last step to 1e-10 took 203 IPOPT iterations (145 s) on
#: two pulleys at 1200 intervals, against about 20 for each other step, for a change far below
#: the scheme's first-order error.
ROUTE_HOMOTOPY = HOMOTOPY[:-1]


@dataclass(frozen=True)
class WholeRod:
    """An equilibrium of the whole rod found without a contact structure.

    Attributes
    ----------
    scene : Scene
    fl, ratio : float
        Driving force and fl/f0.
    s, x, y, theta, m : ndarray, shape (N + 1,)
        Nodes: arclength, centre line, tangent angle, moment.
    p2, gap : ndarray, shape (N,)
        Contact force per unit length and clearance ``|r| - R`` at each interval's midpoint.
    contact : ndarray of bool, shape (N,)
        Intervals in contact: ``gap`` below ``1e-6 (1 + d)`` with ``p2 > 0``.
    kind : {"none", "point", "arc"}
        No contact, a contact set shorter than a thickness, or longer.
    s_b, s_c : float or None
        First and last arclength in contact (for a point, both are the contact point).
    impulses : dict
        ``"b"`` and ``"c"``: the drop of the shear ``n2 = n.d2`` across three intervals each
        side of the first and last contact, ``-[n2]``: a concentrated force
        ``lambda2 (-mu d1 + d2)`` makes n2 jump by ``-lambda2`` (the regimes' lambda_b2,
        lambda_c2; at b of a sliding arc, the touch-down layer's share). A point contact has ``"c"``.
    complementarity : float
        ``max p2 g`` over f0 at the end of the homotopy.
    self_contact : float
        :func:`capstan_ocp.margins.self_contact_margin` of the centre line (``>= 0``: the rod
        clears itself by a thickness; a returned rod has it ``>= -ADMISSIBILITY_TOL``).
    """

    scene: Scene
    fl: float
    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    m: np.ndarray
    p2: np.ndarray
    gap: np.ndarray
    contact: np.ndarray
    kind: str
    s_b: float | None
    s_c: float | None
    impulses: dict
    complementarity: float
    self_contact: float
    w: np.ndarray = field(repr=False, default=None)

    @property
    def ratio(self) -> float:
        return self.fl / self.scene.f0


@lru_cache(maxsize=8)
def _nlp(n: int, pulleys: int = 1):
    """The NLP on n intervals, with the scene, the pulleys and eps as parameters; scaled unknowns.

    Parameters ``f0, xi, ell, e0x, e0y, eLx, eLy, eps, ks, ls`` and, per pulley j,
    ``R, mu, cx, cy, sigma``. Each pulley has its own contact force ``p2_j >= 0`` on every
    interval, acting as ``p2_j (-mu_j d1 + sigma_j d2)`` with the torque ``sigma_j mu_j p2_j / 2``
    of its friction on the inner face (``sigma = -1``: a pulley on the rod's left, the mirror image).
    """
    J = pulleys
    p = ca.SX.sym("p", 10 + 5 * J)
    f0, xi, ell, e0x, e0y, eLx, eLy, eps, ks, ls = (p[i] for i in range(10))
    pul = [tuple(p[10 + 5 * j + k] for k in range(5)) for j in range(J)]  # R, mu, cx, cy, sigma
    Rmin = pul[0][0] if J == 1 else ca.mmin(ca.vertcat(*[q[0] for q in pul]))  # scales the force balance
    h = ell / n
    X, Y, TH, M = (ca.SX.sym(k, n + 1) for k in ("x", "y", "th", "m"))  # x/ls, y/ls, th, m/(xi ks)
    NX, NY = ca.SX.sym("nx", n + 1), ca.SX.sym("ny", n + 1)  # by f0
    P2 = ca.SX.sym("p2", n, J)  # by f0 / R_j
    FL = ca.SX.sym("fl")  # by f0
    x, y, m, nx, ny = ls * X, ls * Y, xi * ks * M, f0 * NX, f0 * NY
    fl = f0 * FL
    thm = 0.5 * (TH[1:] + TH[:-1])
    c, s = ca.cos(thm), ca.sin(thm)
    nxm, nym = 0.5 * (nx[1:] + nx[:-1]), 0.5 * (ny[1:] + ny[:-1])
    n2 = -nxm * s + nym * c
    xm, ym = 0.5 * (x[1:] + x[:-1]), 0.5 * (y[1:] + y[:-1])
    fx = fy = torque = 0
    gaps, comps, p2s = [], [], []
    for j, (R, mu, cx, cy, sg) in enumerate(pul):
        p2 = f0 / R * P2[:, j]
        fx, fy = fx + p2 * (-mu * c - sg * s), fy + p2 * (-mu * s + sg * c)  # p2 (-mu d1 + sigma d2)
        torque = torque + sg * mu * p2 / 2
        gap = ca.sqrt((xm - cx) ** 2 + (ym - cy) ** 2) - R
        gaps.append(gap)
        comps.append(P2[:, j] * gap)  # (p2 R / f0) gap <= eps
        p2s.append(p2)
    eqs = [(x[1:] - x[:-1] - h * c) / h, (y[1:] - y[:-1] - h * s) / h,
           (TH[1:] - TH[:-1]) / (h * ks) - 0.5 * (M[1:] + M[:-1]),
           (nx[1:] - nx[:-1] + h * fx) / (h * f0 / Rmin), (ny[1:] - ny[:-1] + h * fy) / (h * f0 / Rmin),
           (m[1:] - m[:-1] + h * (n2 - torque)) / (h * f0)]
    c0, cL = pul[0][2:4], pul[-1][2:4]
    eqs += [M[0], NX[0] + e0x, NY[0] + e0y, M[-1], NX[-1] - FL * eLx, NY[-1] - FL * eLy,
            ((x[0] - c0[0]) * e0x + (y[0] - c0[1]) * e0y - (x[-1] - cL[0]) * eLx - (y[-1] - cL[1]) * eLy) / ls]
    g_eq = ca.vertcat(*[ca.vec(e) for e in eqs])
    comp = ca.vertcat(*comps)
    w = ca.vertcat(ca.vec(X), ca.vec(Y), ca.vec(TH), ca.vec(M), NX, NY, ca.vec(P2), FL)
    g = ca.vertcat(g_eq, *gaps, comp)
    f = ca.sum1(comp) / n
    solver = ca.nlpsol("whole_rod", "ipopt", {"x": w, "p": p, "f": f, "g": g},
                       {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-10,
                                                       "constr_viol_tol": 1e-10, "max_iter": 1000,
                                                       "mu_strategy": "adaptive", "mumps_pivot_order": 0}})
    out = ca.Function("out", [w, p], [x, y, TH, m, nx, ny, ca.horzcat(*p2s), ca.horzcat(*gaps), fl, ca.mmax(comp)])
    n_eq, n_gap = int(g_eq.numel()), n * J
    return solver, out, n_eq, n_gap


def _ls(route, ell: float) -> float:
    """The scale of positions: half the rod, or the route's extent if larger."""
    return max([ell / 2] + [math.hypot(*q.center) + q.R for q in route.pulleys])


def _route_parameters(route, f0: float, xi: float, ell: float, eps: float, ks: float) -> list:
    p = [f0, xi, ell, *route.pull0, *route.pullL, eps, ks, _ls(route, ell)]
    for q in route.pulleys:
        p += [q.R, q.mu, q.center[0], q.center[1], q.sigma]
    return p


def _route_string_guess(route, f0: float, xi: float, ell: float, n: int, ks: float) -> np.ndarray:
    """The string route (route_solver's path: tangent spans, arcs, tension by exp(mu phi)) on the grid."""
    from .route_paths import string_kinds, string_path  # the route solver's own string path
    from .routes import string_route

    string = string_route(route)
    path = string_path(route, string, f0, xi, ell, string_kinds(route, string))
    s = np.linspace(0, ell, n + 1)
    ls = _ls(route, ell)
    sm = 0.5 * (s[1:] + s[:-1])
    p2 = np.zeros((n, len(route.pulleys)))
    for j, (_, a, b, _) in path.contacts.items():
        on = (sm > a) & (sm < b)
        n1 = np.hypot(path.at("nx", sm[on]), path.at("ny", sm[on]))
        p2[on, j] = n1 / f0  # p2 = n1 / R on a string's arc, scaled by f0 / R
    cols = [path.at(k, s) for k in ("x", "y", "th", "kappa", "nx", "ny")]
    x, y, th, kappa, nx, ny = cols
    return np.concatenate([x / ls, y / ls, th, xi * kappa / (xi * ks), nx / f0, ny / f0, p2.ravel(order="F"),
                           [path.fl / f0]])


def _ks(scene: Scene) -> float:
    return max(1.0 / scene.R, math.sqrt(2 * scene.f0 / scene.xi))


@serialized
def whole_rod(f0: float, d: float, mu: float, xi: float = 1.0 / 12.0, ell: float = 40.0, *,
              phi: float = math.pi, n: int = 2000, start=None) -> WholeRod:
    """The equilibrium of the whole rod with a distributed contact force, no contact structure assumed.

    Parameters
    ----------
    f0, d, mu, xi, ell, phi : float
        The scene, as in :func:`capstan_ocp.solve` (inextensible rod).
    n : int, optional
        Intervals of the uniform mesh of the whole rod.
    start : WholeRod, optional
        A neighbouring solution on the same mesh to start from; otherwise the string.

    Returns
    -------
    WholeRod

    Raises
    ------
    ConvergenceError
        If IPOPT fails at a step of the homotopy.
    NoEquilibriumError
        If the rod found crosses or touches itself (:func:`refuse_self_contact`).
    """
    scene = Scene(f0, d, mu, xi, ell, phi)
    if not isinstance(n, int) or n < 10:
        raise ValueError(f"n must be an integer >= 10, got {n!r}")
    if ell <= scene.R * phi + 2.0:
        raise ValueError(f"ell must exceed R phi + 2 = {scene.R * phi + 2:.6g} for the string's shape to start "
                         f"from (a thickness of arm each side of the wrap), got {ell}")
    from .routes import Route

    solver, out, n_eq, n_gap = _nlp(n)
    ks = _ks(scene)
    route = Route.single(d, mu, phi)
    w = _route_string_guess(route, f0, xi, ell, n, ks) if start is None else start.w
    w, (x, y, th, m, nx, ny, p2, gap, fl, comp) = _homotopy(solver, out, n_eq, n_gap, w,
                                                           lambda eps: _route_parameters(route, f0, xi, ell, eps, ks))
    p2, gap = p2[:, 0], gap[:, 0]
    s = np.linspace(0, ell, n + 1)
    kind, s_b, s_c, idx = contact_set(s, gap, p2, d, f0)
    n2 = -nx * np.sin(th) + ny * np.cos(th)
    if kind == "none":
        imp = {}
    else:
        # A concentrated force lambda2 (-mu d1 + d2) makes the shear n2 = n.d2 jump by -lambda2;
        # across a few intervals the distributed force changes it by little.
        k = 3

        def jump(i):
            return float(n2[max(i - k, 0)] - n2[min(i + k, n)])

        imp = {"c": jump(idx[-1] + 1)} if kind == "point" else {"b": jump(idx[0]), "c": jump(idx[-1] + 1)}
    rod = WholeRod(scene, fl, s, x, y, th, m, p2, gap, _touching(gap, p2, d, f0), kind, s_b, s_c, imp, comp,
                   self_contact_margin(s, x, y), w)
    return refuse_self_contact(rod, f"whole rod at f0 = {f0:.6g}")


def refuse_self_contact(rod, what: str):
    """rod, unless its centre line crosses or touches itself: then NoEquilibriumError, the rod as its ``rod``.

    Touching is ``self_contact < -ADMISSIBILITY_TOL``: two parts more than ``SELF_CONTACT_GAP``
    thicknesses apart along the rod closer than one thickness; crossing is their distance 0. The
    reason names the arclengths of the closest such pair (:func:`_closest_parts`).
    """
    if rod.self_contact >= -ADMISSIBILITY_TOL:
        return rod
    a, b, dist = _closest_parts(rod.s, rod.x, rod.y)
    how = "crosses itself" if rod.self_contact <= -1.0 + 1e-9 else f"touches itself ({1 + rod.self_contact:.3g} apart)"
    exc = NoEquilibriumError(f"{what}: the rod {how} near s = {a:.4g} and s = {b:.4g}, and self-contact is not "
                             f"modelled (self-contact margin {rod.self_contact:.3g})")
    exc.rod = rod
    raise exc


def _closest_parts(s, x, y, spacing: float = 0.5, most: int = 3000) -> tuple:
    """The arclengths of the closest two nodes more than ``SELF_CONTACT_GAP`` apart along the rod, and
    their distance, among nodes about ``spacing`` thicknesses apart (at most ``most`` of them)."""
    k = np.unique(np.linspace(0, s.size - 1, min(most, max(2, int(s[-1] / spacing) + 1))).round().astype(int))
    ss, xx, yy = s[k], x[k], y[k]
    d = np.hypot(xx[:, None] - xx[None, :], yy[:, None] - yy[None, :])
    d[np.abs(ss[:, None] - ss[None, :]) <= SELF_CONTACT_GAP] = np.inf
    i, j = np.unravel_index(int(np.argmin(d)), d.shape)
    i, j = min(i, j), max(i, j)
    return float(ss[i]), float(ss[j]), float(d[i, j])


def _homotopy(solver, out, n_eq, n_gap, w, params, steps=HOMOTOPY):
    """IPOPT along the relaxation eps of ``steps``, each solve from the last; the outputs at the end."""
    inf = np.inf
    lbx = np.full(w.size, -inf)
    lbx[w.size - 1 - n_gap: w.size - 1] = 0.0  # p2 >= 0
    for eps in steps:
        p = params(eps)
        lbg = np.concatenate([np.zeros(n_eq), np.zeros(n_gap), np.full(n_gap, -inf)])
        ubg = np.concatenate([np.zeros(n_eq), np.full(n_gap, inf), np.full(n_gap, eps)])
        res = solver(x0=w, p=p, lbx=lbx, lbg=lbg, ubg=ubg)
        st = solver.stats()
        if st["return_status"] not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            raise ConvergenceError(f"whole rod: IPOPT returned {st['return_status']} at eps = {eps:g}")
        w = np.asarray(res["x"]).ravel()
    vals = [np.asarray(v) for v in out(w, p)]
    # x, y, th, m, nx, ny along the rod; p2 and gap as (intervals, pulleys); fl and max(p2 gap).
    return w, [v.ravel() for v in vals[:6]] + [vals[6], vals[7], float(vals[8][0, 0]), float(vals[9][0, 0])]


def _touching(gap, p2, d, f0):
    return (gap < 1e-6 * (1 + d)) & (p2 > 1e-9 * f0)


def contact_set(s, gap, p2, d, f0):
    """The kind of one pulley's contact set, its first and last arclengths, and its intervals.

    The set is the intervals where the rod lies on the pulley's contact circle and presses on it
    (``gap < 1e-6 (1 + d)`` and ``p2 > 1e-9 f0``); one shorter than the rod's thickness (1 in
    units of H) is a point contact, a longer one an arc. The whole drive reads its pulleys'
    contacts with it too (:mod:`capstan_ocp.whole_drive`).
    """
    idx = np.flatnonzero(_touching(gap, p2, d, f0))
    if idx.size == 0:
        return "none", None, None, idx
    s_b, s_c = float(s[idx[0]]), float(s[idx[-1] + 1])
    return ("point" if s_c - s_b < 1.0 else "arc"), s_b, s_c, idx


@dataclass(frozen=True)
class WholeRoute:
    """An equilibrium of a rod over a route found without a contact structure (:func:`whole_route`).

    Attributes
    ----------
    route : Route
    f0, fl, ratio : float
    s, x, y, theta, m : ndarray, shape (N + 1,)
    p2, gap : ndarray, shape (N, pulleys)
        Each pulley's contact force per unit length and clearance at each interval's midpoint.
    kinds : tuple of {"none", "point", "arc"}
        The contact set on each pulley: empty, shorter than a thickness, or longer.
    spans : tuple of (float, float) or None
        First and last arclength in contact with each pulley.
    complementarity : float
    self_contact : float
        As :attr:`WholeRod.self_contact`.
    """

    route: object
    f0: float
    fl: float
    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    m: np.ndarray
    p2: np.ndarray
    gap: np.ndarray
    kinds: tuple
    spans: tuple
    complementarity: float
    self_contact: float

    @property
    def ratio(self) -> float:
        return self.fl / self.f0


@serialized
def whole_route(f0: float, route, xi: float = 1.0 / 12.0, ell: float | None = None, *, n: int = 2000) -> WholeRoute:
    """The contact-agnostic check of a route: the whole rod over every pulley, no contact structure.

    As :func:`whole_rod`, with a contact force ``p2_j >= 0`` of each pulley on every interval, its
    own gap and complementarity, from the string route's shape (tangent spans, every pulley the
    taut string touches wrapped).

    Parameters
    ----------
    f0, xi, ell : float
        As in :func:`capstan_ocp.solve_route` (inextensible rod; ``ell`` by default the length
        rule :func:`capstan_ocp.routes.default_length`).
    route : Route
    n : int, optional
        Intervals of the uniform mesh of the whole rod.

    Returns
    -------
    WholeRoute

    Raises
    ------
    ValueError
        A bad route or rod (:func:`capstan_ocp.route_solver.check_route`), or n.
    ConvergenceError
        If IPOPT fails at a step of the homotopy.
    NoEquilibriumError
        If the rod found crosses or touches itself: a loop beside a pulley instead of its wrap
        satisfies the equations as well (:func:`refuse_self_contact`).
    """
    from .route_solver import check_route

    ell = default_length(route) if ell is None and isinstance(route, Route) else ell
    check_route(route, xi, ell)
    if not isinstance(n, int) or n < 10:
        raise ValueError(f"n must be an integer >= 10, got {n!r}")
    ks = max(1.0 / min(q.R for q in route.pulleys), math.sqrt(2 * f0 / xi))
    solver, out, n_eq, n_gap = _nlp(n, len(route.pulleys))
    w = _route_string_guess(route, f0, xi, ell, n, ks)
    w, (x, y, th, m, nx, ny, p2, gap, fl, comp) = _homotopy(solver, out, n_eq, n_gap, w,
                                                           lambda eps: _route_parameters(route, f0, xi, ell, eps, ks),
                                                           ROUTE_HOMOTOPY)
    s = np.linspace(0, ell, n + 1)
    sets = [contact_set(s, gap[:, j], p2[:, j], q.d, f0) for j, q in enumerate(route.pulleys)]
    rod = WholeRoute(route, f0, fl, s, x, y, th, m, p2, gap, tuple(c[0] for c in sets),
                     tuple(None if c[1] is None else (c[1], c[2]) for c in sets), comp, self_contact_margin(s, x, y))
    return refuse_self_contact(rod, f"whole route at f0 = {f0:.6g}")
