"""The phases of a regime: free arms and contact arcs, as collocation blocks.

Each builder registers its unknowns, its collocation residuals, its sign
conditions and its outputs with the :class:`~capstan_ocp.builder.Builder`, and
returns the two :class:`~capstan_ocp.builder.End` views that the joints see.
Equations, with ``' = d/ds`` along the material (reference) arclength s
(Grandgeorge, Sano & Reis 2022, Section 4; FORMULATION.md):

* **Free arm**, constant internal force ``n = (n_x, n_y)`` (:meth:`Builder.arm_force`),
  ``n1 = n.d1`` the tension, ``n2 = n.d2`` the shear::

      x' = e cos th,  y' = e sin th,  th' = e kappa,  xi kappa' = -e n2

  with ``e = 1`` for the paper's inextensible rod and ``e = 1 + n1`` (the
  stretch; forces are in units of EA, so the strain is n1) for the
  extensible one. kappa is the curvature of the deformed centre line and the
  moment is ``m = xi kappa`` (the constitutive law of FORMULATION.md, which keeps
  the paper's model as its small-strain limit; laws that couple stretch and
  curvature differ from it at relative order xi / R on the arc).

* **Contact arc** on the circle of radius R, collocated in the deformed
  arclength ``sigma = R (alpha_start - alpha)``, so that its geometry is exactly
  the circle (``th = alpha - pi/2``, ``kappa = -1/R``). With q2 the normal
  contact force per unit deformed length, friction ``q1 = -mu q2`` and the
  moment balance ``n2 = mu q2 / 2`` (Eq. 36)::

      dn1/dsigma = mu q2 (1 - 1/(2R)),     (mu/2) dq2/dsigma = n1 / R - q2

  a DAE that holds at ``mu = 0`` too (then q2 = n1/R is algebraic); without
  friction (``Arc(friction=False)``) ``dn1/dsigma = 0`` and ``q2 = n1/R``. The
  same equations hold for both rods: in deformed arclength every phase obeys
  the inextensible equations. The contact force per unit material length is
  ``p2 = e q2``, and the arc's material length is ``int dsigma / e``
  (Radau quadrature, the scheme's own order).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .builder import Builder, End
from .collocation import collocate, quadrature
from .regimes import Arc, Arm

__all__ = ["build_arm", "build_arc", "PHASE_BUILDERS"]


def build_arm(B: Builder, arm: Arm, ip: int, touches: tuple, alpha_start=None) -> tuple:
    """A free arm: states ``(x/ls, y/ls, th, kappa/ks)`` at every node, its length ``L/(ell/2)``.

    ``touches`` says which of its two ends lies on the cylinder (a joint), so
    that those nodes are left out of the clearance condition.
    """
    P, K = B.P, B.mesh.degree
    ls, ks, xi, R = P["ls"], P["ks"], P["xi"], P["R"]
    M = B.mesh.nodes(arm)
    Z = B.U.add(f"{arm.name}.Z", 4, M, phase=ip,
                physical=tuple(f"{arm.name}.{k}" for k in ("x", "y", "th", "kappa")), scale=(ls, ls, 1.0, ks))
    L = B.lnom * B.U.add(f"{arm.name}.L", scale=(B.lnom,))
    nx, ny = B.arm_force(arm.force == "f0")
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
    # No penetration: |r| >= R at the nodes off the cylinder (|r| = R at a joint by construction).
    first, last = (1 if touches[0] else 0), (M - 1 if touches[1] else M)
    r = ca.sqrt(Z[0, first:last] ** 2 + Z[1, first:last] ** 2) * ls
    B.sign("clearance", (r - R) / R)
    return tuple(End(th=Z[2, k], kappa=ks * Z[3, k], n=(nx, ny), pos=(ls * Z[0, k], ls * Z[1, k]))
                 for k in (0, M - 1))


def build_arc(B: Builder, arc: Arc, ip: int, touches: tuple, alpha_start=None) -> tuple:
    """A contact arc from angle ``alpha_start``: its wrap angle, ``n1/fs`` and ``q2/fs`` at every node."""
    P, K = B.P, B.mesh.degree
    R, mu, fs = P["R"], P["mu"], P["fs"]
    M = B.mesh.nodes(arc)
    wrap = B.U.add(f"{arc.name}.wrap")
    Ldef = R * wrap
    N1 = B.U.add(f"{arc.name}.n1", 1, M, phase=ip, scale=(fs,))
    n1 = fs * N1
    if arc.friction:
        Q = B.U.add(f"{arc.name}.q2", 1, M, phase=ip, scale=(fs,))
        rhs = ca.vertcat(Ldef * mu * Q[:, 1:] * (1 - 1 / (2 * R)), Ldef * (N1[:, 1:] / R - Q[:, 1:]))
        B.equation(collocate(ca.vertcat(N1, Q), B.h[ip], rhs, K, mass=(1, mu / 2)))
        q2 = fs * Q
        n2 = mu * q2 / 2
    else:
        B.equation(collocate(N1, B.h[ip], ca.SX.zeros(1, M - 1), K))
        q2 = n1 / R
        n2 = ca.SX.zeros(1, M)
    if B.form.extensible:
        p2 = (1 + n1) * q2
        L = Ldef * quadrature(1 / (1 + n1[:, 1:]), B.h[ip], K)  # material length: int dsigma / e
    else:
        p2, L = q2, Ldef
    B.out.update({f"{arc.name}.n2": n2, f"{arc.name}.p2": p2, f"{arc.name}.q2": q2,
                  f"{arc.name}.alpha0": alpha_start, f"{arc.name}.L": L, f"{arc.name}.Ldef": Ldef})
    B.sign("wrap", wrap)
    B.sign("p2", p2 / B.f0)
    views = []
    for k, alpha in ((0, alpha_start), (M - 1, alpha_start - wrap)):
        th = alpha - np.pi / 2
        c, s = ca.cos(th), ca.sin(th)
        views.append(End(th=th, kappa=-1 / R, n=(n1[k] * c - n2[k] * s, n1[k] * s + n2[k] * c), alpha=alpha))
    return tuple(views)


#: The builder of each kind of phase.
PHASE_BUILDERS = {Arm: build_arm, Arc: build_arc}
