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

Requires nothing beyond CasADi; it is slow (seconds) and meant for tests and studies.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from .assembler import serialized
from .errors import ConvergenceError
from .scene import Scene

__all__ = ["WholeRod", "whole_rod"]

#: The relaxation eps of the complementarity, in units of f0 (times a thickness), step by step.
HOMOTOPY = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8, 1e-10)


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
    w: np.ndarray = field(repr=False, default=None)

    @property
    def ratio(self) -> float:
        return self.fl / self.scene.f0


@lru_cache(maxsize=8)
def _nlp(n: int):
    """The NLP on n intervals, with the scene and eps as parameters; scaled unknowns."""
    p = ca.SX.sym("p", 8)  # f0, R, mu, xi, ell, b, eps, ks
    f0, R, mu, xi, ell, b, eps, ks = (p[i] for i in range(8))
    h = ell / n
    ls = ell / 2
    X, Y, TH, M = (ca.SX.sym(k, n + 1) for k in ("x", "y", "th", "m"))  # x/ls, y/ls, th, m/(xi ks)
    NX, NY = ca.SX.sym("nx", n + 1), ca.SX.sym("ny", n + 1)  # by f0
    P2 = ca.SX.sym("p2", n)  # by f0 / R
    FL = ca.SX.sym("fl")  # by f0
    x, y, m, nx, ny, p2 = ls * X, ls * Y, xi * ks * M, f0 * NX, f0 * NY, f0 / R * P2
    fl = f0 * FL
    thm = 0.5 * (TH[1:] + TH[:-1])
    c, s = ca.cos(thm), ca.sin(thm)
    nxm, nym = 0.5 * (nx[1:] + nx[:-1]), 0.5 * (ny[1:] + ny[:-1])
    n2 = -nxm * s + nym * c
    fx, fy = p2 * (-mu * c - s), p2 * (-mu * s + c)  # p2 (-mu d1 + d2)
    eqs = [(x[1:] - x[:-1] - h * c) / h, (y[1:] - y[:-1] - h * s) / h,
           (TH[1:] - TH[:-1]) / (h * ks) - 0.5 * (M[1:] + M[:-1]),
           (nx[1:] - nx[:-1] + h * fx) / (h * f0 / R), (ny[1:] - ny[:-1] + h * fy) / (h * f0 / R),
           (m[1:] - m[:-1] + h * (n2 - mu * p2 / 2)) / (h * f0)]
    e0 = (-ca.sin(b), -ca.cos(b))
    eL = (ca.sin(b), -ca.cos(b))
    eqs += [M[0], NX[0] - ca.sin(b), NY[0] - ca.cos(b), M[-1], NX[-1] - FL * eL[0], NY[-1] - FL * eL[1],
            (x[0] * e0[0] + y[0] * e0[1] - x[-1] * eL[0] - y[-1] * eL[1]) / ls]
    g_eq = ca.vertcat(*[ca.vec(e) for e in eqs])
    xm, ym = 0.5 * (x[1:] + x[:-1]), 0.5 * (y[1:] + y[:-1])
    gap = ca.sqrt(xm ** 2 + ym ** 2) - R
    comp = P2 * gap  # (p2 R / f0) gap <= eps
    w = ca.vertcat(ca.vec(X), ca.vec(Y), ca.vec(TH), ca.vec(M), NX, NY, P2, FL)
    g = ca.vertcat(g_eq, gap, comp)
    f = ca.sum1(comp) / n
    solver = ca.nlpsol("whole_rod", "ipopt", {"x": w, "p": p, "f": f, "g": g},
                       {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-10,
                                                       "constr_viol_tol": 1e-10, "max_iter": 1000,
                                                       "mu_strategy": "adaptive", "mumps_pivot_order": 0}})
    out = ca.Function("out", [w, p], [x, y, TH, m, nx, ny, p2, gap, fl, ca.mmax(comp)])
    n_eq, n_gap = int(g_eq.numel()), n
    return solver, out, n_eq, n_gap


def _string_guess(scene: Scene, n: int) -> np.ndarray:
    """The string over the cylinder: straight arms tangent to it and the arc between, as a start."""
    R, f0, ell, b, ks = scene.R, scene.f0, scene.ell, scene.tilt, _ks(scene)
    ls = ell / 2
    wrap = scene.phi
    arc = R * wrap
    arm = (ell - arc) / 2
    s = np.linspace(0, ell, n + 1)
    a_b = math.pi - b  # the string's tangent points
    th = np.where(s < arm, math.pi / 2 - b, np.where(s > arm + arc, -(math.pi / 2 - b),
                                                      a_b - (s - arm) / R - math.pi / 2))
    alpha = a_b - np.clip(s - arm, 0, arc) / R
    x = R * np.cos(alpha) + np.minimum(s - arm, 0) * math.sin(b) + np.maximum(s - arm - arc, 0) * math.sin(b)
    y = R * np.sin(alpha) + np.minimum(s - arm, 0) * math.cos(b) - np.maximum(s - arm - arc, 0) * math.cos(b)
    ratio = math.exp(scene.mu * wrap)
    n1 = f0 * np.exp(scene.mu * (np.clip(s - arm, 0, arc)) / R)
    nx, ny = n1 * np.cos(th), n1 * np.sin(th)
    sm = 0.5 * (s[1:] + s[:-1])
    p2 = np.where((sm > arm) & (sm < arm + arc), f0 * np.exp(scene.mu * (sm - arm) / R) / R, 0.0)
    m = np.where((s > arm) & (s < arm + arc), -scene.xi / R, 0.0)
    return np.concatenate([x / ls, y / ls, th, m / (scene.xi * ks), nx / f0, ny / f0, p2 * R / f0, [ratio]])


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
    """
    scene = Scene(f0, d, mu, xi, ell, phi)
    if not isinstance(n, int) or n < 10:
        raise ValueError(f"n must be an integer >= 10, got {n!r}")
    if ell <= scene.R * phi + 2.0:
        raise ValueError(f"ell must exceed R phi + 2 = {scene.R * phi + 2:.6g} for the string's shape to start "
                         f"from (a thickness of arm each side of the wrap), got {ell}")
    solver, out, n_eq, n_gap = _nlp(n)
    ks = _ks(scene)
    w = _string_guess(scene, n) if start is None else start.w
    inf = np.inf
    lbx = np.full(w.size, -inf)
    lbx[w.size - 1 - n: w.size - 1] = 0.0  # p2 >= 0
    for eps in HOMOTOPY:
        p = [f0, scene.R, mu, xi, ell, scene.tilt, eps, ks]
        lbg = np.concatenate([np.zeros(n_eq), np.zeros(n_gap), np.full(n_gap, -inf)])
        ubg = np.concatenate([np.zeros(n_eq), np.full(n_gap, inf), np.full(n_gap, eps)])
        res = solver(x0=w, p=p, lbx=lbx, lbg=lbg, ubg=ubg)
        st = solver.stats()
        if st["return_status"] not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            raise ConvergenceError(f"whole rod: IPOPT returned {st['return_status']} at eps = {eps:g}")
        w = np.asarray(res["x"]).ravel()
    x, y, th, m, nx, ny, p2, gap, fl, comp = (np.asarray(v).ravel() for v in out(w, p))
    s = np.linspace(0, ell, n + 1)
    touching = (gap < 1e-6 * (1 + d)) & (p2 > 1e-9 * f0)
    idx = np.flatnonzero(touching)
    n2 = -nx * np.sin(th) + ny * np.cos(th)
    if idx.size == 0:
        kind, s_b, s_c, imp = "none", None, None, {}
    else:
        s_b, s_c = float(s[idx[0]]), float(s[idx[-1] + 1])
        kind = "point" if s_c - s_b < 1.0 else "arc"
        # A concentrated force lambda2 (-mu d1 + d2) makes the shear n2 = n.d2 jump by -lambda2;
        # across a few intervals the distributed force changes it by little.
        k = 3

        def jump(i):
            return float(n2[max(i - k, 0)] - n2[min(i + k, n)])

        imp = {"c": jump(idx[-1] + 1)} if kind == "point" else {"b": jump(idx[0]), "c": jump(idx[-1] + 1)}
    return WholeRod(scene, float(fl[0]), s, x, y, th, m, p2, gap, touching, kind, s_b, s_c, imp,
                    float(comp[0]), w)
