"""The peer baseline: the sliding regimes with scipy.integrate.solve_bvp.

What a Python user would reach for. The phases are mapped to one coordinate
``tau in [0, 1]`` and stacked (free arm, [arc], free arm); the unknown lengths,
contact angle, concentrated force and fl are the BVP's parameters. The unknowns
are scaled as in capstan_ocp (positions by ell/2, curvature by
``ks = max(1/R, sqrt(2 f0/xi))``, forces by f0). The ODE Jacobians are written
out by hand; the boundary conditions' Jacobian is exact, by CasADi's AD.

The peer solves the paper's scene (both loads straight down, phi = pi).
On the arc (mu > 0) the states are ``(n1, n2)`` with (Eqs. 37-38)
``n1' = (2 - 1/R) n2`` and ``n2' = n1/R - 2 n2/mu``: solve_bvp takes no DAE.
The starting profile is the one capstan_ocp gets (:func:`capstan_ocp.guess.cold_guess`),
on a uniform initial mesh that solve_bvp refines. Requires scipy.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .guess import cold_guess
from .regimes import regime_for
from .scene import Scene
from .layout import interp_columns

__all__ = ["PeerResult", "solve_bvp_regime"]


@dataclass
class PeerResult:
    """Outcome of one solve_bvp run."""

    ratio: float
    s_a: float | None
    s_b: float | None
    s_c: float | None
    wrap: float
    success: bool
    status: int
    message: str
    nodes: int
    wall_time: float


def _arm_f(Z, L, F, lnom, ls, ks, xi):
    th, kh = Z[2], Z[3]
    c, s = np.cos(th), np.sin(th)
    return np.vstack([L * c / ls, L * s / ls, L * ks * kh, -L * F * c / (xi * ks)])


def _arm_jac(Z, L, F, lnom, ls, ks, xi):
    """d f / d (x, y, th, kh) (4, 4, m) and d f / d L-hat (4, m), d f / d F (4, m)."""
    th, kh = Z[2], Z[3]
    c, s = np.cos(th), np.sin(th)
    m = Z.shape[1]
    J = np.zeros((4, 4, m))
    J[0, 2] = -L * s / ls
    J[1, 2] = L * c / ls
    J[2, 3] = L * ks
    J[3, 2] = L * F * s / (xi * ks)
    dL = lnom * np.vstack([c / ls, s / ls, ks * kh, -F * c / (xi * ks)])
    dF = np.vstack([np.zeros(m), np.zeros(m), np.zeros(m), -L * c / (xi * ks)])
    return J, dL, dF


def _bc_function(contact: str, sc: dict) -> tuple[ca.Function, ca.Function]:
    """Boundary residuals r(ya, yb, p) and their Jacobians, in CasADi (exact AD)."""
    R, mu, xi, ell, f0, fs, ks, ls = (sc[k] for k in ("R", "mu", "xi", "ell", "f0", "fs", "ks", "ls"))
    lnom = ell / 2
    n = 8 if contact == "point" else 10
    npar = 5 if contact == "point" else 6
    ya, yb, p = ca.SX.sym("ya", n), ca.SX.sym("yb", n), ca.SX.sym("p", npar)
    A0a, A0b = ya[0:4], yb[0:4]
    A1a, A1b = (ya[4:8], yb[4:8]) if contact == "point" else (ya[6:10], yb[6:10])

    def on_circle(Z, alpha):
        return [Z[0] * ls - R * ca.cos(alpha), Z[1] * ls - R * ca.sin(alpha), Z[2] - (alpha - np.pi / 2)]

    def jump(n_minus, n_plus, lam, th):
        d1, d2 = (ca.cos(th), ca.sin(th)), (-ca.sin(th), ca.cos(th))
        return [(n_plus[k] - n_minus[k] + lam * (-mu * d1[k] + d2[k])) / fs for k in range(2)]

    if contact == "point":
        L0, L1, alpha, lam, fl = lnom * p[0], lnom * p[1], p[2], fs * p[3], fs * p[4]
        th = alpha - np.pi / 2
        r = [A0a[3]] + [e / ls for e in on_circle(A0b, alpha)[:2]] + [on_circle(A0b, alpha)[2]]
        r += [e / ls for e in on_circle(A1a, alpha)[:2]] + [on_circle(A1a, alpha)[2]]
        r += [(xi * ks * (A1a[3] - A0b[3]) - mu * lam / 2) / (xi * ks)]
        r += jump((0, f0), (0, -fl), lam, th)
        total = L0 + L1
    else:
        L0, wrap, L1, alpha_b, lam, fl = lnom * p[0], p[1], lnom * p[2], p[3], fs * p[4], fs * p[5]
        th_b, th_c = alpha_b - np.pi / 2, alpha_b - wrap - np.pi / 2
        n1a, n2a, n1b, n2b = fs * ya[4], fs * ya[5], fs * yb[4], fs * yb[5]
        r = [A0a[3]] + [e / ls for e in on_circle(A0b, alpha_b)[:2]] + [on_circle(A0b, alpha_b)[2]]
        r += [(ks * A0b[3] + 1 / R) / ks]
        # n continuous at b: (0, f0) in the local frame is (f0 sin th_b, f0 cos th_b).
        r += [(n1a - f0 * ca.sin(th_b)) / fs, (n2a - f0 * ca.cos(th_b)) / fs]
        r += [e / ls for e in on_circle(A1a, alpha_b - wrap)[:2]] + [on_circle(A1a, alpha_b - wrap)[2]]
        r += [(xi * (ks * A1a[3] + 1 / R) - mu * lam / 2) / (xi * ks)]
        d1, d2 = (ca.cos(th_c), ca.sin(th_c)), (-ca.sin(th_c), ca.cos(th_c))
        n_minus = (n1b * d1[0] + n2b * d2[0], n1b * d1[1] + n2b * d2[1])
        r += jump(n_minus, (0, -fl), lam, th_c)
        total = L0 + R * wrap + L1
    r += [A1b[3], A1b[1] - A0a[1], (total - ell) / lnom]
    r = ca.vertcat(*r)
    f = ca.Function("bc", [ya, yb, p], [r])
    J = ca.Function("bc_jac", [ya, yb, p], [ca.jacobian(r, ya), ca.jacobian(r, yb), ca.jacobian(r, p)])
    return f, J


def solve_bvp_regime(f0: float, d: float, mu: float, contact: str, xi: float = 1 / 12, ell: float = 40.0, *,
                     tol: float = 1e-8, max_nodes: int = 200000, guess=None, n_nodes: int = 201) -> PeerResult:
    """Solve a sliding regime with scipy.integrate.solve_bvp.

    Parameters
    ----------
    f0, d, mu, xi, ell : float
        The scene; ``mu > 0`` (the sliding regimes).
    contact : {"point", "arc"}
    tol : float, optional
        solve_bvp's ``tol`` (relative residual of the collocation) and ``bc_tol``.
    max_nodes : int, optional
    n_nodes : int, optional
        Initial (uniform) nodes.
    guess : Solution, optional
        A capstan_ocp solution of the same regime to start from (resampled on
        the same knots); by default the cold profile capstan_ocp gets.

    Returns
    -------
    PeerResult
    """
    from scipy.integrate import solve_bvp

    from .regime_solve import nlp_scalars

    scene = Scene(f0, d, mu, xi, ell)
    if mu <= 0:
        raise ValueError(f"mu must be > 0 for the sliding regimes of the peer, got {mu}")
    regime = regime_for(contact, False)
    sc = nlp_scalars(scene, (0.0, 0.0))
    R, fs, ks, ls, lnom = sc["R"], sc["fs"], sc["ks"], sc["ls"], ell / 2
    # The starting profile capstan_ocp gets, on solve_bvp's own kind of initial mesh: uniform
    # nodes, which it then refines. (On capstan_ocp's graded knots, whose intervals span six
    # decades on the belt, solve_bvp stops with a singular collocation Jacobian.)
    tau = np.linspace(0.0, 1.0, n_nodes)
    if guess is None:
        g = cold_guess(regime, scene, [tau] * len(regime.phases))
    else:
        # The guess's values under this regime's names: a one-pulley Solution's phases and joints
        # (arm0, arc0, arm1; b0, c0) are the cylinder regime's (arm0, arc, arm1; b, c), in order.
        mine = guess.nlp_regime
        names = {a.name: b.name for a, b in zip(mine.phases + mine.joints, regime.phases + regime.joints)}
        g = {}
        for key, v in guess.values.items():
            head, dot, tail = key.partition(".")
            g[names.get(head, head) + dot + tail] = v
        for ip, ph in enumerate(regime.phases):
            for k in (("x", "y", "th", "kappa") if ph.name.startswith("arm") else ("n1", "p2")):
                g[f"{ph.name}.{k}"] = interp_columns(np.atleast_2d(g[f"{ph.name}.{k}"]), guess.sigma[ip], tau)[0]

    def arm_rows(name):
        return [g[f"{name}.x"] / ls, g[f"{name}.y"] / ls, g[f"{name}.th"], g[f"{name}.kappa"] / ks]

    if contact == "point":
        y0 = np.vstack(arm_rows("arm0") + arm_rows("arm1"))
        p0 = np.array([g["arm0.L"] / lnom, g["arm1.L"] / lnom, g["a.alpha"], g["a.lambda2"] / fs, g["fl"] / fs])
    else:
        n1 = g["arc.n1"]
        n2 = mu * g["arc.p2"] / 2
        y0 = np.vstack(arm_rows("arm0") + [n1 / fs, n2 / fs] + arm_rows("arm1"))
        p0 = np.array([g["arm0.L"] / lnom, g["arc.wrap"], g["arm1.L"] / lnom, g["b.alpha"], g["c.lambda2"] / fs,
                       g["fl"] / fs])
    p0 = np.array([float(np.ravel(v)[0]) for v in p0])
    bc_f, bc_J = _bc_function(contact, sc)

    def fun(x, y, p):
        if contact == "point":
            return np.vstack([_arm_f(y[0:4], lnom * p[0], f0, lnom, ls, ks, xi),
                              _arm_f(y[4:8], lnom * p[1], -fs * p[4], lnom, ls, ks, xi)])
        L0, wrap, L1, fl = lnom * p[0], p[1], lnom * p[2], fs * p[5]
        La = R * wrap
        arc = np.vstack([La * (2 - 1 / R) * y[5], La * (y[4] / R - 2 * y[5] / mu)])
        return np.vstack([_arm_f(y[0:4], L0, f0, lnom, ls, ks, xi), arc, _arm_f(y[6:10], L1, -fl, lnom, ls, ks, xi)])

    def fun_jac(x, y, p):
        m = y.shape[1]
        n, k = y.shape[0], p.size
        dfdy, dfdp = np.zeros((n, n, m)), np.zeros((n, k, m))
        if contact == "point":
            J0, dL0, _ = _arm_jac(y[0:4], lnom * p[0], f0, lnom, ls, ks, xi)
            J1, dL1, dF1 = _arm_jac(y[4:8], lnom * p[1], -fs * p[4], lnom, ls, ks, xi)
            dfdy[0:4, 0:4], dfdy[4:8, 4:8] = J0, J1
            dfdp[0:4, 0], dfdp[4:8, 1], dfdp[4:8, 4] = dL0, dL1, -fs * dF1
            return dfdy, dfdp
        L0, wrap, L1, fl = lnom * p[0], p[1], lnom * p[2], fs * p[5]
        La = R * wrap
        J0, dL0, _ = _arm_jac(y[0:4], L0, f0, lnom, ls, ks, xi)
        J1, dL1, dF1 = _arm_jac(y[6:10], L1, -fl, lnom, ls, ks, xi)
        dfdy[0:4, 0:4], dfdy[6:10, 6:10] = J0, J1
        dfdy[4, 5] = La * (2 - 1 / R)
        dfdy[5, 4] = La / R
        dfdy[5, 5] = -2 * La / mu
        dfdp[0:4, 0], dfdp[6:10, 2], dfdp[6:10, 5] = dL0, dL1, -fs * dF1
        dfdp[4, 1] = R * (2 - 1 / R) * y[5]
        dfdp[5, 1] = R * (y[4] / R - 2 * y[5] / mu)
        return dfdy, dfdp

    def bc(ya, yb, p):
        return np.asarray(bc_f(ya, yb, p)).ravel()

    def bc_jac(ya, yb, p):
        a, b, q = bc_J(ya, yb, p)
        return np.asarray(a), np.asarray(b), np.asarray(q)

    t0 = time.perf_counter()
    res = solve_bvp(fun, bc, tau, y0, p0, fun_jac=fun_jac, bc_jac=bc_jac, tol=tol, bc_tol=tol, max_nodes=max_nodes)
    wall = time.perf_counter() - t0
    p = res.p
    if contact == "point":
        s_a, s_b, s_c, wrap, ratio = lnom * p[0], None, None, 0.0, p[4]
    else:
        s_a, s_b, s_c, wrap, ratio = None, lnom * p[0], lnom * p[0] + R * p[1], p[1], p[5]
    return PeerResult(float(ratio), s_a, s_b, s_c, float(wrap), bool(res.success), int(res.status), res.message,
                      int(res.x.size), wall)
