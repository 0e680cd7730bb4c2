"""The joints of a regime (contacts on the cylinder) and the rod's two ends.

* **Contact joint** at angle alpha, with a concentrated force
  ``lambda = lambda2 (-mu d1 + d2)`` on the inner face (Eqs. 18-19, 33, 48)::

      (x, y) = R (cos alpha, sin alpha),  th = alpha - pi/2   (each free-arm side)
      n(+) = n(-) - lambda,  xi kappa(+) = xi kappa(-) + mu lambda2 / 2

  where an arc side has ``kappa = -1/R``. A symmetry plane (``angle="top"``)
  ends a half rod at ``alpha = pi/2``; the mirror half carries the rest.

* **Ends** (Eqs. 29-30, generalised to load lines at an angle): ``m = 0`` at
  both ends, the internal forces of the end arms are the loads
  (:meth:`~capstan_ocp.builder.Builder.arm_force`), the ends are equally far
  along their pull lines, ``r(0).e0 = r(ell).eL`` (``y(ell) = y(0)`` at
  phi = pi), and the phase lengths add up to ``ell`` (``ell/2`` on a half rod).
  A half rod needs neither the driving end nor the closure: the mirror image
  of the loaded end is the driving end.

Sign conditions of the joints: ``lambda2 >= 0``; where a free arm leaves a
point contact, its curvature is not beyond the cylinder's,
``R kappa(a-) + 1 >= 0``; past lift-off the rod does not curve back,
``-R kappa(c+) >= 0``.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .builder import Builder, End
from .regimes import Arc, Arm, Contact

__all__ = ["joint_angle", "build_joint", "build_ends"]


def joint_angle(B: Builder, joint: Contact, left_end: End, left_phase):
    """The angle of a joint on the cylinder: the end angle of a preceding arc, pi/2, or an unknown."""
    if isinstance(left_phase, Arc):
        alpha = left_end.alpha
        if joint.angle == "top":
            B.equation(alpha - np.pi / 2)
        return alpha
    if joint.angle == "top":
        return ca.SX(np.pi / 2)
    return B.U.add(f"{joint.name}.alpha")


def build_joint(B: Builder, joint: Contact, alpha, left: End, right: End | None, left_phase, right_phase) -> None:
    """Conditions at a contact joint between two phases (``right`` None: a symmetry plane).

    On pulley i of a route, with centre c, radius R and side sigma (+1: on the rod's right),
    the joint lies at ``c + R (cos alpha, sin alpha)`` with ``th = alpha - sigma pi/2``; the
    concentrated force pushes the rod off the pulley, ``lambda2 (-mu d1 + sigma d2)``, and its
    friction's moment about the centre line jumps the moment by ``sigma mu lambda2 / 2``; the
    curvature bound reads ``R sigma kappa + 1 >= 0``. On the single cylinder ``c = 0``,
    ``sigma = 1``: the equations of the module's docstring.
    """
    P = B.P
    q = B.pulley(joint.pulley)
    R, mu, sg = q.R, q.mu, q.sigma
    xi, fs, ks, ls = (P[k] for k in ("xi", "fs", "ks", "ls"))
    friction = B.regime.friction if joint.friction is None else joint.friction
    lam = fs * B.U.add(f"{joint.name}.lam", physical=(f"{joint.name}.lambda2",), scale=(fs,)) \
        if joint.force == "free" else ca.SX(0)
    B.out[f"{joint.name}.alpha"] = alpha
    B.out[f"{joint.name}.lambda2"] = lam
    th_c = alpha - sg * np.pi / 2
    for side in (left, right):
        if side is not None and side.pos is not None:
            B.equation((side.pos[0] - q.c[0] - R * ca.cos(alpha)) / ls,
                       (side.pos[1] - q.c[1] - R * ca.sin(alpha)) / ls, side.th - th_c)
    point = isinstance(left_phase, Arm) and (right_phase is None or isinstance(right_phase, Arm))
    if point:
        if B.form.free_f0 and (joint.transition or not B.regime.route):
            B.equation((sg * left.kappa + 1 / R) / ks)  # curvature bound active: f0 = f0*
        B.sign(f"curvature_{joint.name}", R * (sg * left.kappa) + 1)
    if isinstance(left_phase, Arc) and isinstance(right_phase, Arm):
        B.sign(f"curvature_{joint.name}", R * (sg * right.kappa) + 1)
    if joint.force == "free":
        B.sign(f"lambda_{joint.name}", lam / B.f0)
    if right is None:
        return
    jump = sg * (mu * lam / 2) if friction else 0
    B.equation((xi * (right.kappa - left.kappa) - jump) / (xi * ks))
    d1, d2 = (ca.cos(th_c), ca.sin(th_c)), (-ca.sin(th_c), ca.cos(th_c))
    direction = [(-mu * d1[c] + sg * d2[c]) if friction else sg * d2[c] for c in range(2)]
    B.equation(*[(right.n[c] - left.n[c] + lam * direction[c]) / fs for c in range(2)])


def build_ends(B: Builder, first: End, last: End, lengths: list) -> None:
    """Free ends (no moment), the closure ``(r(0) - c_first).e0 = (r(ell) - c_last).eL`` and the total length.

    ``c_first`` and ``c_last`` are the centres of a route's first and last pulleys (the
    origin on one cylinder).
    """
    ks, ls = B.P["ks"], B.P["ls"]
    B.equation(first.kappa / ks)
    if not B.regime.half:
        e0, eL = B.load_directions()
        c0, cL = B.pulley(0).c, B.pulley(B.n_pulleys - 1).c
        B.equation(last.kappa / ks,
                   ((first.pos[0] - c0[0]) * e0[0] + (first.pos[1] - c0[1]) * e0[1]
                    - (last.pos[0] - cL[0]) * eL[0] - (last.pos[1] - cL[1]) * eL[1]) / ls)
    total = sum(lengths)
    B.equation((total - (B.P["ell"] / 2 if B.regime.half else B.P["ell"])) / B.lnom)
