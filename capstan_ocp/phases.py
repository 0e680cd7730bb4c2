"""The phases of a regime: free arms and contact arcs, as collocation blocks.

Each builder registers its unknowns, its collocation residuals, its sign
conditions and its outputs with the :class:`~capstan_ocp.builder.Builder`, and
returns the two :class:`~capstan_ocp.builder.End` views that the joints see.
Equations, with ``' = d/ds`` along the material (reference) arclength s
(Grandgeorge, Sano & Reis 2022, Section 4; docs/model.md):

* **Free arm**, constant internal force ``n = (n_x, n_y)`` (:meth:`Builder.arm_force`),
  ``n1 = n.d1`` the tension, ``n2 = n.d2`` the shear::

      x' = e cos th,  y' = e sin th,  th' = e kappa,  xi kappa' = -e n2

  with ``e = 1`` for the paper's inextensible rod and ``e = 1 + n1`` (the
  stretch; forces are in units of EA, so the strain is n1) for the
  extensible one. kappa is the curvature of the deformed centre line and the
  moment is ``m = xi kappa`` (the constitutive law of docs/model.md, which keeps
  the paper's model as its small-strain limit; laws that couple stretch and
  curvature differ from it at relative order xi / R on the arc).

* **Contact arc** on the circle of radius R, in the deformed arclength
  ``sigma = R (alpha_start - alpha)``, so that its geometry is exactly the
  circle (``th = alpha - pi/2``, ``kappa = -1/R``). With q2 the normal contact
  force per unit deformed length, friction ``q1 = -mu q2`` and the moment
  balance ``n2 = mu q2 / 2`` (Eq. 36)::

      dn1/dsigma = 2 a n2,     dn2/dsigma = n1 / R - 2 n2 / mu,     a = 1 - 1/(2R),

  linear with constant coefficients, so it is solved exactly from its state at
  touch-down (:func:`arc_transfer`): no mesh has to resolve the touch-down layer
  of width mu/2, at any mu > 0. Without friction (``Arc(friction=False)``) n1
  is constant and ``q2 = n1/R``. The same equations hold for both rods: in
  deformed arclength every phase obeys the inextensible equations. The contact
  force per unit material length is ``p2 = e q2``, and the arc's material
  length is ``int dsigma / e`` (Radau quadrature on the arc's nodes, the
  scheme's own order).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .builder import Builder, End
from .collocation import collocate, node_coordinates, quadrature
from .regimes import Arc, Arm

__all__ = ["build_arm", "build_arc", "arc_transfer", "PHASE_BUILDERS"]


def build_arm(B: Builder, arm: Arm, ip: int, touches: tuple, alpha_start=None) -> tuple:
    """A free arm: states ``(x/ls, y/ls, th, kappa/ks)`` at every node, its length ``L/(ell/2)``.

    ``touches`` gives, for each of its two ends, the pulley it lies on (a joint) or None,
    so that those nodes are left out of that pulley's clearance condition.
    """
    P, K = B.P, B.mesh.degree
    ls, ks, xi = P["ls"], P["ks"], P["xi"]
    M = B.mesh.nodes(arm)
    Z = B.U.add(f"{arm.name}.Z", 4, M, phase=ip,
                physical=tuple(f"{arm.name}.{k}" for k in ("x", "y", "th", "kappa")), scale=(ls, ls, 1.0, ks))
    L = B.lnom * B.U.add(f"{arm.name}.L", scale=(B.lnom,))
    nx, ny = B.arm_force(arm)
    Zc = Z[:, 1:]  # the collocation nodes
    th, kh = Zc[2, :], Zc[3, :]
    c, s = ca.cos(th), ca.sin(th)
    n2 = -nx * s + ny * c
    e = 1 + (nx * c + ny * s) if B.form.extensible else 1
    rhs = ca.vertcat(L * e * c / ls, L * e * s / ls, L * e * ks * kh, -L * e * n2 / (xi * ks))
    B.equation(collocate(Z, B.h[ip], rhs, K))
    B.out.update({f"{arm.name}.nx": nx, f"{arm.name}.ny": ny, f"{arm.name}.L": L,
                  f"{arm.name}.Ldef": L * quadrature(e, B.h[ip], K) if B.form.extensible else L})
    B.sign(f"length_{arm.name}", L / P["ell"])
    # No penetration: |r - c| >= R at the nodes off each pulley (= R at a joint on it by construction).
    for j in range(B.n_pulleys):
        first, last = (1 if touches[0] == j else 0), (M - 1 if touches[1] == j else M)
        B.sign(_clearance(B, j), _gap(B, j, Z[0, first:last] * ls, Z[1, first:last] * ls))
    return tuple(End(th=Z[2, k], kappa=ks * Z[3, k], n=(nx, ny), pos=(ls * Z[0, k], ls * Z[1, k]))
                 for k in (0, M - 1))


def _clearance(B: Builder, j: int) -> str:
    """The margin of pulley j's clearance: ``clearance`` on one cylinder, ``clearance<j>`` on a route."""
    return f"clearance{j}" if B.regime.route else "clearance"


def _gap(B: Builder, j: int, x, y):
    """The relative clearance ``(|r - c_j| - R_j) / R_j`` of the points (x, y) from pulley j."""
    q = B.pulley(j)
    return (ca.sqrt((x - q.c[0]) ** 2 + (y - q.c[1]) ** 2) - q.R) / q.R


def arc_transfer(sigma, mu, R):
    """The exact solution of the frictional arc's linear system over ``sigma``: ``(n1, n2)(sigma) = E (n1, n2)(0)``.

    In deformed arclength, with ``n2 = mu q2 / 2`` (the moment balance),
    ``(n1, n2)' = A (n1, n2)`` with ``A = [[0, 2a], [1/R, -2/mu]]``, ``a = 1 - 1/(2R)``. Its
    eigenvalues are the slow ``r = q mu / (w + 1)`` and the fast ``s = -(1 + w) / mu`` (the
    touch-down layer, of width mu/2), with ``q = 4d/(1+d)^2 = 2a/R`` and ``w = sqrt(1 + q mu^2)``.
    For two distinct eigenvalues ``expm(A sigma) = [(r e^{s sigma} - s e^{r sigma}) I +
    (e^{r sigma} - e^{s sigma}) A] / (r - s)``; here every coefficient is written so that it stays
    finite as mu -> 0, where ``e^{s sigma}`` underflows to 0 past the layer. Exact at any mu > 0:
    no mesh has to resolve the layer.

    Returns
    -------
    (E11, E12, E21, E22) : expressions (or arrays) of the shape of ``sigma``
    """
    a = 1 - 1 / (2 * R)
    q = 2 * a / R
    w = ca.sqrt(1 + q * mu * mu)
    slow = ca.exp(q * mu / (w + 1) * sigma)
    fast = ca.exp(-(1 + w) / mu * sigma)
    rc = q * mu * mu / (2 * w * (w + 1))  # r / (r - s)
    sc = -(1 + w) / (2 * w)               # s / (r - s)
    diff = slow - fast
    e11 = rc * fast - sc * slow
    return e11, a * mu / w * diff, mu / (2 * w * R) * diff, e11 - diff / w


def build_arc(B: Builder, arc: Arc, ip: int, touches: tuple, alpha_start=None) -> tuple:
    """A contact arc from angle ``alpha_start``: its wrap angle and the forces where it starts.

    The arc's equations are linear with constant coefficients in deformed arclength, so they
    are solved exactly (:func:`arc_transfer`) from ``(n1, n2)`` at touch-down, unknowns scaled
    by f0; the mesh nodes only sample the solution (for p2 >= 0, the profile, and the extensible
    rod's material length). On ``[0, L]`` p2 is a sum of two exponentials, whose minimum is at an
    end or positive, so the nodes (both ends among them) check ``p2 >= 0`` exactly.

    On a pulley on the rod's left (``sigma = -1``, a route) the arc is the mirror image of one
    on the right: alpha grows along s, ``th = alpha + pi/2``, ``kappa = +1/R``, and the shear
    changes sign, ``n2 = sigma n2'`` with ``(n1, n2')`` the right-hand arc's solution.
    """
    P, K = B.P, B.mesh.degree
    q = B.pulley(arc.pulley)
    R, mu, sg, fs = q.R, q.mu, q.sigma, P["fs"]
    M = B.mesh.nodes(arc)
    wrap = B.U.add(f"{arc.name}.wrap")
    Ldef = R * wrap
    tau = node_coordinates(B.h[ip], K)  # every node on [0, 1], as a row (1, M)
    if arc.friction:
        start = B.U.add(f"{arc.name}.start", 2, phase=None, physical=(f"{arc.name}.n1b", f"{arc.name}.n2b"),
                        scale=(fs, fs))
        n1b, n2b = fs * start[0], fs * start[1]
        e11, e12, e21, e22 = arc_transfer(Ldef * tau, mu, R)
        n1 = e11 * n1b + e12 * n2b
        n2 = e21 * n1b + e22 * n2b  # the right-hand arc's shear n2'
        q2 = 2 * n2 / mu
        n2 = sg * n2
    else:
        n1b = fs * B.U.add(f"{arc.name}.start", 1, physical=(f"{arc.name}.n1b",), scale=(fs,))
        n1 = ca.repmat(n1b, 1, M)
        n2 = ca.SX.zeros(1, M)
        q2 = n1 / R
    if B.form.extensible:
        p2 = (1 + n1) * q2
        L = Ldef * quadrature(1 / (1 + n1[:, 1:]), B.h[ip], K)  # material length: int dsigma / e
    else:
        p2, L = q2, Ldef
    B.out.update({f"{arc.name}.n1": n1, f"{arc.name}.n2": n2, f"{arc.name}.p2": p2, f"{arc.name}.q2": q2,
                  f"{arc.name}.alpha0": alpha_start, f"{arc.name}.L": L, f"{arc.name}.Ldef": Ldef})
    tag = f"_{arc.name}" if B.regime.route else ""  # a route's margins are per contact
    B.sign(f"wrap{tag}", wrap)
    B.sign(f"p2{tag}", p2 / B.f0)
    if B.regime.route:  # the arc keeps clear of the other pulleys
        alpha = alpha_start - sg * wrap * tau
        for j in range(B.n_pulleys):
            if j != arc.pulley:
                B.sign(_clearance(B, j), _gap(B, j, q.c[0] + R * ca.cos(alpha), q.c[1] + R * ca.sin(alpha)))
    views = []
    for k, alpha in ((0, alpha_start), (M - 1, alpha_start - sg * wrap)):
        th = alpha - sg * np.pi / 2
        c, s = ca.cos(th), ca.sin(th)
        views.append(End(th=th, kappa=-sg / R, n=(n1[k] * c - n2[k] * s, n1[k] * s + n2[k] * c), alpha=alpha))
    return tuple(views)


#: The builder of each kind of phase.
PHASE_BUILDERS = {Arm: build_arm, Arc: build_arc}
