"""A belt drive with bending stiffness: the closed extensible elastica, adhesion and slip on every pulley.

The belt is the project's extensible rod (docs/model.md): forces in EA (the strain is the
tension ``n1``), moments ``m = xi k`` with ``k`` the curvature of the deformed centre line,
lengths in thicknesses. docs/drives.md, "With bending", derives every equation below; (B1)-(B15)
are its numbers.

The loop, ``s = 0`` at the driver's touch-down (in fact at every pulley's, since the closure is
one more touch-down): for each pulley ``i`` in the order of travel,

- a touch-down joint at the unknown angle ``alpha_b,i`` with a purely normal concentrated force
  ``lambda_b,i >= 0`` (B2): the tension ``n1`` and the moment are continuous there;
- an adhesion arc of wrap ``beta_a,i``: no sliding, constant stretch, so ``n1 = n1a,i``
  constant, ``n2 = 0``, no friction, ``p2 = n1a / R`` (B1);
- a slip arc of wrap ``beta_s,i`` with friction at its limit against the sliding (B3):
  ``p1 = -s mu p2``, ``s = sign(Q_i)`` the sign of the tension change along travel; the arc's
  exact transfer :func:`capstan_ocp.phases.arc_transfer` with ``mu -> s mu``. For ``s = +1`` (a
  load) it is taken forward from the adhesion arc's state ``(n1a, 0)`` (its touch-down layer of
  width mu/2 sits at the boundary), and the lift-off carries a concentrated force
  ``lambda_c d2 sigma`` with friction ``f = mu lambda_c`` (B4). For ``s = -1`` (the driver) it
  is the mirror image: taken backward from its lift-off state, the layer sits at the lift-off,
  which carries no concentrated force, and the boundary with the adhesion arc a normal one
  ``lambda_ab >= 0`` (B5);
- a free span to the next pulley (constant force ``n``, the elastica).

A pulley of ``s = +1`` carrying less torque than its lift-off friction can hold
(``Q < mu lambda_c (R - 1/2)``) sticks: ``beta_s = 0`` and a lift-off friction ``0 <= f <= mu
lambda_c`` (B6); an idler (``Q = 0``) sticks with ``f = 0``. The torques (B7):
``Q_i = R_i (n1(c-) - n1a,i) + f_i (R_i - 1/2)``; each load's is given, the driver's balances
them. The unstretched length (B8) is fixed: ``length=``, or with ``pretension`` the length of the
bending loop whose spans carry ``pretension`` at zero torque (one more solve). The speeds (B9):
``omega_i R_i = c (1 + n1a,i)``.

An idler never slips: one frictionless arc, or a frictionless point where it is wrapped by less
than the elastica's ``2 sqrt(xi / T) / R`` (B10). At a belt speed ``w`` the effective force
``N = n - w^2 (1 + n1) d1`` takes n's place in every balance (B12); the rotary inertia of the
sections is neglected. Gross slip (B13) is located directly, past each pulley's adhesion arc: on
the driver its touch-down's friction rises to its limit (B14), on a load its touch-down's normal
force passes into the slip arc's layer (B15); there the pulley's contact is the open route's
sliding arc. :func:`sweep_drive_bending` follows the load to it.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from .collocation import collocate, nodes, quadrature
from .drive_string import string_drive
from .drive_sweeps import DriveSweep, drive_columns, scaled_drive
from .drives import BeltDrive
from .errors import ConvergenceError, NoEquilibriumError, ToleranceNotReached
from .layout import Unknowns
from .phases import arc_transfer
from .plot_drives import ADHESION, SLIP
from .plot_parts import frame, new_axes

__all__ = ["BendingSpan", "BendingContact", "BendingDriveSolution", "solve_drive", "sweep_drive_bending",
           "plot_bending_drive"]

DEGREE = 3
IPOPT = {"print_level": 0, "sb": "yes", "tol": 1e-12, "constr_viol_tol": 1e-12, "max_iter": 200,
         "nlp_scaling_method": "none"}
#: Largest scaled equation residual accepted from IPOPT.
RESIDUAL_TOL = 1e-9


def _two_sided_widths(n: int, first: float) -> np.ndarray:
    """Interval widths on [0, 1] refined toward both ends: a geometric grading on each half.

    ``n`` intervals (even), the first and last of width about ``first`` (capped at uniform).
    """
    half = n // 2
    if first * half >= 0.5:
        return np.full(n, 1.0 / n)
    # widths first * q^k, k = 0..half-1, summing to 1/2: solve for q by bisection.
    lo, hi = 1.0, 10.0
    for _ in range(200):
        q = 0.5 * (lo + hi)
        total = first * (q ** half - 1) / (q - 1)
        lo, hi = (q, hi) if total < 0.5 else (lo, q)
    w = first * q ** np.arange(half)
    w *= 0.5 / w.sum()
    return np.concatenate([w, w[::-1]])


@dataclass(frozen=True)
class _Structure:
    """What the NLP is built for: the sides, the signs s of the tension change, the mesh."""

    sides: tuple      # sigma_i
    signs: tuple      # s_i = +1 (rises along travel) or -1
    offsets: tuple    # 2 pi k added to the touch-down angle of the span arriving at pulley i+1
    span_widths: tuple
    arc_intervals: int
    driver: int
    # "arc" (touch-down, adhesion, slip, lift-off), or for an idler "idler" (one frictionless arc) or "point"
    kinds: tuple = ()


class _NLP:
    """The closed loop's square system G(w, p) = 0, built once per structure."""

    def __init__(self, st: _Structure):
        self.st = st
        N = len(st.sides)
        K = DEGREE
        names = ["xi", "w2", "L0", "T0", "mode", "fs", "ls", "ks"]
        for i in range(N):
            names += [f"R{i}", f"mu{i}", f"cx{i}", f"cy{i}", f"Q{i}", f"slip{i}", f"sel{i}", f"td{i}"]
        names += ["lam", "gross"]
        self.param_names = tuple(names)
        P = {k: ca.SX.sym(k) for k in names}
        xi, fs, ls, ks = P["xi"], P["fs"], P["ls"], P["ks"]
        stretch = 1 / (1 - P["w2"])  # (B12): 1 + n1 = (1 + N1) / (1 - w^2), the forces being the effective N
        U = Unknowns()
        eqs, out, signs = [], {}, {}
        lam = U.add("lam")  # the factor on the load torques
        tau_arc = ca.DM(nodes(np.full(st.arc_intervals, 1.0 / st.arc_intervals), K)).T
        h_arc = ca.DM(np.full(st.arc_intervals, 1.0 / st.arc_intervals))
        pul = []
        # Pulleys: contact unknowns and the state where the belt lifts off.
        for i in range(N):
            sg, s = st.sides[i], st.signs[i]
            R, mu, cx, cy = P[f"R{i}"], P[f"mu{i}"], P[f"cx{i}"], P[f"cy{i}"]
            if st.kinds and st.kinds[i] == "point":
                # (B10) A frictionless point contact: the spans meet on the circle, tangent, at one
                # curvature kp (the moment is continuous), and the force jumps by the normal lb.
                ab = U.add(f"ab{i}")
                lb = fs * U.add(f"lb{i}", scale=(fs,))
                kp = ks * U.add(f"kp{i}", scale=(ks,))
                nout = U.add(f"nout{i}", 2, physical=(f"noutx{i}", f"nouty{i}"), scale=(fs, fs))
                thc = ab - sg * np.pi / 2
                zero = ca.SX(0)
                out.update({f"ab{i}": ab, f"ac{i}": ab, f"lb{i}": lb, f"wa{i}": zero, f"ws{i}": zero, f"Q{i}": zero,
                            f"lab{i}": zero, f"lc{i}": zero, f"fc{i}": zero, f"kp{i}": kp, f"fb{i}": zero})
                signs[f"lambda_b{i}"] = lb / fs
                signs[f"curvature{i}"] = R * sg * kp + 1
                pul.append(dict(R=R, mu=mu, c=(cx, cy), sg=sg, ab=ab, ac=ab, thc=thc, n=(fs * nout[0], fs * nout[1]),
                                k=kp, lb=lb, point=True, Q=zero, wa=zero, Lslip=zero, n1a=None))
                continue
            if st.kinds and st.kinds[i] == "idler":
                # (B10) An idler carries no torque, so it never slips: one frictionless arc (B1), its
                # lift-off force normal too (B6 with f = 0). Holds at mu = 0 as well.
                ab = U.add(f"ab{i}")
                lb = fs * U.add(f"lb{i}", scale=(fs,))
                n1a = fs * U.add(f"n1a{i}", scale=(fs,))
                wa = U.add(f"wa{i}")
                lc = fs * U.add(f"lc{i}", scale=(fs,))
                ac = ab - sg * wa
                thc = ac - sg * np.pi / 2
                d1, d2 = (ca.cos(thc), ca.sin(thc)), (-ca.sin(thc), ca.cos(thc))
                zero = ca.SX(0)
                out.update({f"ab{i}": ab, f"ac{i}": ac, f"lb{i}": lb, f"n1a{i}": n1a, f"wa{i}": wa, f"ws{i}": zero,
                            f"Q{i}": zero, f"n1c{i}": n1a, f"n2c{i}": zero, f"lab{i}": zero, f"lc{i}": lc,
                            f"fc{i}": zero, f"fb{i}": zero})
                signs[f"lambda_b{i}"] = lb / fs
                signs[f"lambda_c{i}"] = lc / fs
                signs[f"wrap_adhesion{i}"] = wa
                pul.append(dict(R=R, mu=mu, c=(cx, cy), sg=sg, ab=ab, ac=ac, thc=thc,
                                n=[n1a * d1[k] - lc * sg * d2[k] for k in range(2)], k=-sg / R, n1a=n1a, lb=lb,
                                wa=wa, Q=zero, Lslip=zero, point=False, fb=zero, gc=wa, lab_td=zero, idler=True))
                continue
            ab = U.add(f"ab{i}")
            lb = fs * U.add(f"lb{i}", scale=(fs,))
            n1a = fs * U.add(f"n1a{i}", scale=(fs,))
            wa = U.add(f"wa{i}")
            ws = U.add(f"ws{i}")
            ac = ab - sg * (wa + ws)
            thc = ac - sg * np.pi / 2
            d1, d2 = (ca.cos(thc), ca.sin(thc)), (-ca.sin(thc), ca.cos(thc))
            Ls = R * ws
            if s > 0:
                lc = fs * U.add(f"lc{i}", scale=(fs,))
                fc = fs * U.add(f"fc{i}", scale=(fs,))
                # (B15) Past its adhesion arc (td = 1) the slip arc starts at the touch-down with a shear
                # n2s >= 0 of its own (its layer takes over the touch-down's normal force); else n2s = 0.
                n2s = fs * U.add(f"n2s{i}", scale=(fs,))
                td = P[f"td{i}"]
                eqs.append((1 - td) * n2s / fs + td * wa)
                e11, e12, e21, e22 = arc_transfer(Ls * tau_arc, mu, R)
                n1 = e11 * n1a + e12 * n2s
                n2p = e21 * n1a + e22 * n2s                # the right-hand arc's shear
                n1c, n2c = n1[-1], n2p[-1]
                slip = P[f"slip{i}"]
                eqs.append(slip * (fc - mu * lc) / fs + (1 - slip) * ws)   # (B4) or (B6)
                n_out = [n1c * d1[k] + sg * n2c * d2[k] + fc * d1[k] - lc * sg * d2[k] for k in range(2)]
                k_out = -sg / R + sg * fc / (2 * xi)
                q2 = 2 * n2p / mu
                lab = n2s
                fb = ca.SX(0)
                gc = (1 - td) * wa + td * lb / fs          # (B13): exhausted when the touch-down's force is gone
                signs[f"shear_touchdown{i}"] = n2s / fs
                out[f"lc{i}"], out[f"fc{i}"] = lc, fc
            else:
                end = U.add(f"end{i}", 2, physical=(f"n1e{i}", f"nte{i}"), scale=(fs, fs))
                n1e, nte = fs * end[0], fs * end[1]
                e11, e12, e21, e22 = arc_transfer(Ls * (1 - tau_arc), mu, R)
                n1 = e11 * n1e + e12 * nte
                nt = e21 * n1e + e22 * nte                # minus the right-hand arc's shear
                n2p = -nt
                n1c, n2c = n1e, -nte
                eqs.append((n1[0] - n1a) / fs)             # (B5): n1 continuous at the boundary
                lab = nt[0]                                # the boundary's normal force
                fc = ca.SX(0)
                n_out = [n1c * d1[k] + sg * n2c * d2[k] for k in range(2)]
                k_out = -sg / R
                q2 = 2 * nt / mu                           # = 2 n2' / (s mu)
                out[f"lc{i}"], out[f"fc{i}"] = ca.SX(0), ca.SX(0)
                # (B14) Past its adhesion arc (td = 1) the touch-down's point friction fb takes the rest,
                # up to mu times the normal force there, lb + lab (the boundary's force has joined the
                # touch-down's); before it (td = 0) fb = 0.
                fb = fs * U.add(f"fb{i}", scale=(fs,))
                td = P[f"td{i}"]
                eqs.append((1 - td) * fb / fs + td * wa)
                gc = (1 - td) * wa + td * (mu * (lb + lab) - fb) / fs
                signs[f"friction_touchdown{i}"] = fb / fs
                signs[f"friction_limit_touchdown{i}"] = (1 - td) + td * (mu * (lb + lab) - fb) / fs
            Q = R * (n1c - n1a) + (fc - fb) * (R - 0.5)    # (B7), (B14)
            Lslip = Ls * quadrature(1 / (stretch * (1 + n1[:, 1:])), h_arc, K)
            out.update({f"ab{i}": ab, f"ac{i}": ac, f"lb{i}": lb, f"n1a{i}": n1a, f"wa{i}": wa, f"ws{i}": ws,
                        f"Q{i}": Q, f"n1c{i}": n1c, f"n2c{i}": sg * n2c, f"lab{i}": lab, f"fb{i}": fb,
                        f"slip_n1{i}": n1, f"slip_p2{i}": stretch * (1 + n1) * q2, f"Lslip{i}": Lslip})
            signs[f"lambda_b{i}"] = lb / fs
            signs[f"wrap_adhesion{i}"] = wa
            signs[f"wrap_slip{i}"] = ws
            signs[f"p2_slip{i}"] = (1 + n1) * q2 / fs
            if s > 0:
                signs[f"lambda_c{i}"] = lc / fs
            else:
                signs[f"lambda_ab{i}"] = lab / fs
            lab_td = lab if s > 0 else ca.SX(0)           # a load's slip-arc shear at the touch-down (B15)
            pul.append(dict(R=R, mu=mu, c=(cx, cy), sg=sg, ab=ab, ac=ac, thc=thc, n=n_out, k=k_out, n1a=n1a,
                            lb=lb, wa=wa, Q=Q, Lslip=Lslip, point=False, fb=fb, gc=gc, lab_td=lab_td))
        # Spans: span j from pulley j's lift-off to pulley j+1's touch-down.
        Lmat = 0
        for j in range(N):
            a, b = pul[j], pul[(j + 1) % N]
            widths = np.asarray(st.span_widths[j])
            h = ca.DM(widths)
            M = widths.size * K + 1
            Z = U.add(f"Z{j}", 4, M, phase=j, physical=tuple(f"Z{j}.{k}" for k in ("x", "y", "th", "k")),
                      scale=(ls, ls, 1.0, ks))
            Ld = ls * U.add(f"Ld{j}", scale=(ls,))
            nx, ny = a["n"]
            th, kh = Z[2, 1:], Z[3, 1:]
            c, sn = ca.cos(th), ca.sin(th)
            n2 = -nx * sn + ny * c
            e = stretch * (1 + nx * c + ny * sn)
            eqs.append(collocate(Z, h, ca.vertcat(Ld * c / ls, Ld * sn / ls, Ld * ks * kh, -Ld * n2 / (xi * ks)), K))
            # Lift-off of pulley j: the span starts on its circle, tangent, at the jumped curvature.
            eqs += [Z[0, 0] - (a["c"][0] + a["R"] * ca.cos(a["ac"])) / ls,
                    Z[1, 0] - (a["c"][1] + a["R"] * ca.sin(a["ac"])) / ls,
                    Z[2, 0] - a["thc"], Z[3, 0] - a["k"] / ks]
            # Touch-down on pulley j+1 (B2): on its circle, tangent, at its curvature, n1 continuous.
            thb = b["ab"] - b["sg"] * np.pi / 2
            eqs += [Z[0, -1] - (b["c"][0] + b["R"] * ca.cos(b["ab"])) / ls,
                    Z[1, -1] - (b["c"][1] + b["R"] * ca.sin(b["ab"])) / ls,
                    Z[2, -1] - (thb + st.offsets[j]),
                    (ks * Z[3, -1] + b["sg"] / b["R"] - (0 if b["point"] else b["sg"] * b["fb"] / (2 * xi))) / ks]
            if b["point"]:  # the curvature is the point's; the next span's force is this one less the normal force
                eqs[-1] = (ks * Z[3, -1] - b["k"]) / ks
                eqs += [(b["n"][0] - (nx + b["lb"] * b["sg"] * ca.sin(thb))) / fs,
                        (b["n"][1] - (ny - b["lb"] * b["sg"] * ca.cos(thb))) / fs]
                out[f"n1a{(j + 1) % N}"] = nx * ca.cos(thb) + ny * ca.sin(thb)
                out[f"n1c{(j + 1) % N}"] = out[f"n1a{(j + 1) % N}"]
                out[f"n2c{(j + 1) % N}"] = ca.SX(0)
            else:
                eqs += [(nx * ca.cos(thb) + ny * ca.sin(thb) - b["n1a"] - b["fb"]) / fs,
                        (-nx * ca.sin(thb) + ny * ca.cos(thb) - b["sg"] * (b["lb"] + b["lab_td"])) / fs]
            Lj = Ld * quadrature(1 / e, h, K)
            Lmat = Lmat + Lj
            out.update({f"nx{j}": nx, f"ny{j}": ny, f"T{j}": ca.sqrt(nx * nx + ny * ny), f"Ld{j}": Ld,
                        f"Lspan{j}": Lj, f"x{j}": ls * Z[0, :], f"y{j}": ls * Z[1, :], f"th{j}": Z[2, :],
                        f"k{j}": ks * Z[3, :]})
        for i in range(N):
            q = pul[i]
            if not q["point"]:
                Lmat = Lmat + q["R"] * q["wa"] / (stretch * (1 + q["n1a"])) + q["Lslip"]
            if i != st.driver and not q["point"] and not q.get("idler"):  # each load's torque is given
                eqs.append((q["Q"] - lam * P[f"Q{i}"]) / (fs * q["R"]))
        # The factor lam on the loads: given, or (gross slip, B13) where the selected adhesion arc vanishes.
        gross = P["gross"]
        eqs.append((1 - gross) * (lam - P["lam"])
                   + gross * sum(P[f"sel{i}"] * pul[i]["gc"] for i in range(N) if not pul[i]["point"]))
        out["lam"] = lam
        # The driver's row: (B8) the length, or the pretension at zero torque on span 0.
        mode = P["mode"]
        # Scaled by L0 fs: a relative length error of fs is a tension error of the tensions' own size.
        eqs.append(mode * (Lmat - P["L0"]) / (P["L0"] * fs) + (1 - mode) * (out["T0"] - P["T0"]) / fs)
        out["L"] = Lmat
        self.U = U
        self.w = U.flat
        self.p = ca.vertcat(*[P[k] for k in names])
        self.g_full = ca.vertcat(*[ca.vec(ca.SX(e)) for e in eqs])
        self.out_names = tuple(out)
        self.outputs = ca.Function("drive_out", [self.w, self.p], [ca.vertcat(*[ca.vec(ca.SX(out[k])) for k in out])])
        self.out_sizes = [ca.SX(out[k]).numel() for k in out]
        self.sign_names = tuple(signs)
        self.signs = ca.Function("drive_signs", [self.w, self.p],
                                 [ca.vertcat(*[ca.vec(ca.SX(v)) for v in signs.values()])])
        self.sign_sizes = [ca.SX(v).numel() for v in signs.values()]
        self.scales = ca.Function("drive_scales", [self.p], [U.scale_vector])
        self._solver = None

    def solver(self):
        if self._solver is None:
            g = self.g_full
            self.G = ca.Function("G", [self.w, self.p], [g])
            nz = self.w.numel()
            if g.numel() != nz:
                raise RuntimeError(f"drive NLP: {g.numel()} equations for {nz} unknowns")
            lg = ca.SX.sym("lam_g", g.numel())
            zero = ca.Function("nlp_hess_l", [self.w, self.p, ca.SX.sym("lam_f"), lg], [ca.SX(nz, nz)],
                               ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
            self._solver = ca.nlpsol("drive_bending", "ipopt", {"x": self.w, "p": self.p, "f": 0, "g": g},
                                     {"print_time": False, "hess_lag": zero, "ipopt": IPOPT})
        return self._solver

    def values(self, w, p) -> dict:
        v = np.asarray(self.outputs(w, p)).ravel()
        res, k = {}, 0
        for name, size in zip(self.out_names, self.out_sizes):
            res[name] = v[k] if size == 1 else v[k:k + size]
            k += size
        return res

    def margins(self, w, p) -> dict:
        v = np.asarray(self.signs(w, p)).ravel()
        res, k = {}, 0
        for name, size in zip(self.sign_names, self.sign_sizes):
            res[name] = float(v[k:k + size].min())
            k += size
        return res


@dataclass(frozen=True)
class BendingSpan:
    """A free span of the loop with bending, from pulley ``start`` to pulley ``end``.

    Attributes
    ----------
    start, end : int
    tension : float
        The span's tension far from the pulleys, EA, where the curvature has decayed and
        ``N1 -> |N|``: ``T = (|N| + w^2) / (1 - w^2)`` (B12), ``|n|`` at rest.
    force : (float, float)
        ``N = (N_x, N_y)``, EA: the effective force (B12), ``n`` at rest.
    length : float
        The deformed length of the free elastica between lift-off and touch-down, thicknesses.
    unstretched : float
        Its material length ``int dsigma / (1 + n1)``.
    effective : float
        ``|N| = T - w^2 (1 + T)`` (B12); the tension at rest.
    """

    start: int
    end: int
    tension: float
    force: tuple
    length: float
    unstretched: float
    effective: float


@dataclass(frozen=True)
class BendingContact:
    """The belt on one pulley with bending: touch-down, adhesion arc, slip arc, lift-off.

    Attributes
    ----------
    pulley : int
    wrap : float
        ``beta_a + beta_s``, rad: the contact's angle (shorter than the string's, Kong and Parker).
    adhesion, slip : float
        The arcs' angles, rad.
    touchdown, liftoff : float
        The contact angles ``alpha_b``, ``alpha_c`` on the pulley (rad, from its centre).
    tension_in, tension_out : float
        The tension ``n1`` (the strain) on the adhesion arc and at the end of the slip arc
        (``n1(c-)``), EA; at a speed ``(N1 + w^2) / (1 - w^2)`` (B12). The other forces of a
        contact are the contact's own (what the pulley feels), as the effective force's jumps.
    lambda_touchdown, lambda_liftoff : float
        The normal concentrated forces at touch-down and at lift-off (for a pulley whose tension
        falls, the normal force at the adhesion-slip boundary instead, the lift-off being smooth), EA.
    friction_liftoff : float
        ``f``, the lift-off's concentrated friction along the travel's ``-d1``, EA (B4, B6).
    torque : float
        The belt's torque on the pulley in its sense of rotation (B7), EA H.
    sticks : bool
        True when the pulley has no slip arc (an idler, or a small load held by the lift-off's friction).
    friction_touchdown : float
        The touch-down's concentrated friction along travel, EA: 0 while an adhesion arc remains;
        on the driver past it (B14), up to ``mu (lambda_touchdown + lambda_liftoff)`` at gross slip.
    """

    pulley: int
    wrap: float
    adhesion: float
    slip: float
    touchdown: float
    liftoff: float
    tension_in: float
    tension_out: float
    lambda_touchdown: float
    lambda_liftoff: float
    friction_liftoff: float
    torque: float
    sticks: bool
    friction_touchdown: float = 0.0


@dataclass(frozen=True, repr=False)
class BendingDriveSolution:
    """A belt drive's steady state with bending stiffness (:func:`solve_drive`).

    Attributes
    ----------
    drive : BeltDrive
    xi : float
        The belt's bending stiffness ``I / (A H^2)``.
    spans : tuple of BendingSpan
    contacts : tuple of BendingContact
    driver_torque : float
        The motor's torque on the driver, EA H (``-contacts[driver].torque``).
    speed_ratio : tuple of float
        ``omega_k R_k / (omega_d R_d) = (1 + n1a,k) / (1 + n1a,d)`` (B9).
    creep : tuple of float
        ``1 - speed_ratio``.
    shaft_loads : ndarray, shape (N, 2)
        The belt's force on each pulley, ``n_out - n_in`` (the spans' forces), EA.
    unstretched_length : float
        ``L0``, thicknesses.
    margins : dict
        The smallest value of each sign condition (all >= 0 on a returned solution).
    profile : dict
        Each span's nodes: ``x<j>, y<j>, th<j>, k<j>`` (arrays), and each slip arc's ``slip_n1<i>``.
    string : DriveSolution
        Creep theory on the same drive (:func:`capstan_ocp.string_drive`), for comparison.
    max_factor : float or None
        ``lambda*`` (B13): the factor on every load torque at which the first adhesion arc
        vanishes (gross slip); None when not computed (``limit=False``) or no pulley has a torque.
    max_torque : float or None
        The driver's torque there, EA H.
    slips_first : int or None
        The pulley whose adhesion arc vanishes at ``lambda*``.
    """

    drive: BeltDrive
    xi: float
    spans: tuple
    contacts: tuple
    driver_torque: float
    speed_ratio: tuple
    creep: tuple
    shaft_loads: np.ndarray
    unstretched_length: float
    margins: dict
    profile: dict = field(repr=False)
    string: object = field(repr=False, default=None)
    max_factor: float | None = None
    max_torque: float | None = None
    slips_first: int | None = None

    @property
    def tensions(self) -> np.ndarray:
        """The span tensions ``T_j`` (far from the pulleys), shape (N,)."""
        return np.array([s.tension for s in self.spans])

    @property
    def effective_tensions(self) -> np.ndarray:
        """``|N_j| = T_j - w^2 (1 + T_j)`` (B12), shape (N,); the tensions at rest."""
        return np.array([s.effective for s in self.spans])

    def as_dict(self) -> dict:
        """Plain numbers, by name (JSON-ready): ``xi``, ``driver``, ``speed``, ``driver_torque``, ``spans``
        (each span's fields), ``contacts`` (each contact's), ``speed_ratio``, ``creep``, ``max_factor``,
        ``max_torque``, ``slips_first``, ``shaft_loads`` (``[x, y]`` per pulley, EA), ``unstretched_length``
        and ``margins``. The units are :class:`BeltDrive`'s."""
        return {"xi": self.xi, "driver": self.drive.driver, "speed": self.drive.speed,
                "driver_torque": self.driver_torque, "spans": [dict(vars(s)) for s in self.spans],
                "contacts": [dict(vars(c)) for c in self.contacts], "speed_ratio": list(self.speed_ratio),
                "creep": list(self.creep), "max_factor": self.max_factor, "max_torque": self.max_torque,
                "slips_first": self.slips_first, "shaft_loads": self.shaft_loads.tolist(),
                "unstretched_length": self.unstretched_length, "margins": dict(self.margins)}

    def summary(self) -> str:
        """A few lines: the driver's torque and the limit, then one line per span and per pulley."""
        lines = [f"capstan_ocp drive with bending (xi = {self.xi:.6g}): driver {self.drive.driver}, torque "
                 f"{self.driver_torque:.6g} EA H"]
        if self.max_factor is not None:
            lines.append(f"  max torque {self.max_torque:.6g} EA H ({self.max_factor:.6g} times the loads): pulley "
                         f"{self.slips_first} slips first")
        for s in self.spans:
            lines.append(f"  span {s.start}->{s.end}: tension {s.tension:.6e} EA, length {s.length:.6g} H")
        for c in self.contacts:
            lines.append(f"  pulley {c.pulley}: contact {c.wrap:.6g} rad = adhesion {c.adhesion:.6g} + slip "
                         f"{c.slip:.6g}{' (sticks)' if c.sticks else ''}; torque {c.torque:.6e} EA H; speed ratio "
                         f"{self.speed_ratio[c.pulley]:.9g}")
        return "\n".join(lines)

    def plot(self, ax=None, string: bool = True):
        """Draw the drive to scale with its arcs coloured (:func:`plot_bending_drive`); returns the Axes."""
        return plot_bending_drive(self, ax=ax, string=string)

    def __repr__(self) -> str:
        def nums(v):
            return "[" + ", ".join(f"{x:.6g}" for x in v) + "]"
        return (f"BendingDriveSolution(xi {self.xi:.6g}; driver {self.drive.driver}: torque {self.driver_torque:.6g}; "
                f"span tensions {nums(self.tensions)}; adhesion {nums(c.adhesion for c in self.contacts)} rad, "
                f"slip {nums(c.slip for c in self.contacts)} rad; speed_ratio {nums(self.speed_ratio)})")


_CACHE: dict = {}


def _nlp(st: _Structure) -> _NLP:
    if st not in _CACHE:
        _CACHE[st] = _NLP(st)
    return _CACHE[st]


def _walk(drive: BeltDrive):
    """The string loop's contact angles, unwrapped along travel: ``alpha_b, alpha_c`` per pulley, the
    span directions, and the closing span's 2 pi offset."""
    loop, p = drive.loop, drive.pulleys
    N = len(p)
    sg = np.array([q.sigma for q in p])
    ab, ac, th = np.zeros(N), np.zeros(N), np.zeros(N)
    t0 = loop.touchdown[0] - np.asarray(p[0].center)
    ab[0] = math.atan2(t0[1], t0[0])
    for i in range(N):
        ac[i] = ab[i] - sg[i] * loop.wraps[i]
        th[i] = ac[i] - sg[i] * np.pi / 2
        if i + 1 < N:
            ab[i + 1] = th[i] + sg[i + 1] * np.pi / 2
            td = loop.touchdown[i + 1] - np.asarray(p[i + 1].center)
            if abs(math.remainder(ab[i + 1] - math.atan2(td[1], td[0]), 2 * np.pi)) > 1e-6:
                raise RuntimeError("drive_bending: the string loop's touch-down angles do not chain")
    close = th[N - 1] + sg[0] * np.pi / 2 - ab[0]
    offset = 2 * np.pi * round(close / (2 * np.pi))
    return ab, ac, th, offset


def _guess(drive, nlp, st, params, xi, T0, ab, ac, th):
    """The start: the string loop at tension T0, each contact shortened by the elastica length
    ``l = sqrt(xi / T0)`` at both ends, the spans' curvature decaying as ``exp(-distance / l)``."""
    p, N = drive.pulleys, len(drive.pulleys)
    ell = math.sqrt(xi / T0)
    vals = {}
    R = np.array([q.R for q in p])
    sg = np.array([q.sigma for q in p])
    c = np.array([q.center for q in p], dtype=float)
    wraps = drive.loop.wraps
    point = np.array([bool(st.kinds) and st.kinds[i] == "point" for i in range(N)])
    delta = np.where(point, wraps / 2, ell / R)           # each end's turn taken by the elastica
    amp = np.where(point, -sg * wraps / (2 * ell), -sg / R)  # the spans' curvature at each end
    abg, acg = ab - sg * delta, ac + sg * delta
    for i in range(N):
        lam = math.sqrt(xi * T0) / R[i]
        if point[i]:
            t_out = th[i]
            vals.update({f"ab{i}": abg[i], f"lb{i}": 2 * T0 * math.sin(wraps[i] / 2), f"kp{i}": amp[i],
                         f"noutx{i}": T0 * math.cos(t_out), f"nouty{i}": T0 * math.sin(t_out)})
            continue
        vals.update({f"ab{i}": abg[i], f"lb{i}": lam, f"n1a{i}": T0 - xi / (2 * R[i] ** 2),
                     f"wa{i}": max(wraps[i] - 2 * delta[i], 0.05 * wraps[i]), f"ws{i}": 0.0})
        if st.signs[i] > 0:
            vals.update({f"lc{i}": lam, f"fc{i}": 0.0, f"n2s{i}": 0.0})
        else:
            vals.update({f"n1e{i}": T0 - xi / (2 * R[i] ** 2), f"nte{i}": lam, f"fb{i}": 0.0})
    for j in range(N):
        k = (j + 1) % N
        P0 = c[j] + R[j] * np.array([math.cos(acg[j]), math.sin(acg[j])])
        P1 = c[k] + R[k] * np.array([math.cos(abg[k]), math.sin(abg[k])])
        Ld = float(np.linalg.norm(P1 - P0))
        tau = nodes(np.asarray(st.span_widths[j]), DEGREE)
        sig = Ld * tau
        kap = amp[j] * np.exp(-sig / ell) + amp[k] * np.exp(-(Ld - sig) / ell)
        thg = (th[j] + sg[j] * delta[j] - sg[j] * delta[j] * (1 - np.exp(-sig / ell))
               - sg[k] * delta[k] * np.exp(-(Ld - sig) / ell))
        dx, dy = np.cos(thg), np.sin(thg)
        x = P0[0] + np.concatenate([[0], np.cumsum(0.5 * (dx[1:] + dx[:-1]) * np.diff(sig))])
        y = P0[1] + np.concatenate([[0], np.cumsum(0.5 * (dy[1:] + dy[:-1]) * np.diff(sig))])
        x += (P1[0] - x[-1]) * tau
        y += (P1[1] - y[-1]) * tau
        vals.update({f"Z{j}.x": x, f"Z{j}.y": y, f"Z{j}.th": thg, f"Z{j}.k": kap, f"Ld{j}": Ld})
    vals["lam"] = 0.0
    scale = np.asarray(nlp.scales(params)).ravel()
    return nlp.U.pack(vals, scale)


def _params(nlp, drive, xi, L0, T0, mode, lam, slip, ls, ks, gross=None):
    """The NLP's parameters; ``T0`` is the effective pretension ``N0 = T0 - w^2 (1 + T0)`` (B12),
    ``lam`` the factor on the load torques, ``gross`` the pulley whose adhesion arc is made to vanish
    (lam then an unknown, B13)."""
    P = {"xi": xi, "w2": drive.speed ** 2, "L0": L0, "T0": T0, "mode": mode, "fs": T0, "ls": ls, "ks": ks,
         "lam": lam, "gross": 0.0 if gross is None else 1.0}
    for i, q in enumerate(drive.pulleys):
        P.update({f"R{i}": q.R, f"mu{i}": q.mu, f"cx{i}": q.center[0], f"cy{i}": q.center[1],
                  f"Q{i}": q.torque, f"slip{i}": float(min(slip[i], 1)), f"sel{i}": float(gross == i),
                  f"td{i}": float(slip[i] == 2)})
    return np.array([P[k] for k in nlp.param_names])


def _solve_once(nlp, w0, params):
    """IPOPT on the square system; its status checked, the residual checked."""
    solver = nlp.solver()
    res = solver(x0=w0, p=params, lbg=0, ubg=0)
    st = solver.stats()
    w = np.asarray(res["x"]).ravel()
    resid = float(np.max(np.abs(np.asarray(nlp.G(w, params)).ravel()))) if np.all(np.isfinite(w)) else math.inf
    ok = st["return_status"] == "Solve_Succeeded" or (
        st["return_status"] in ("Solved_To_Acceptable_Level", "Feasible_Point_Found") and resid <= RESIDUAL_TOL)
    if not ok or not resid <= RESIDUAL_TOL:
        raise ConvergenceError(f"solve_drive: IPOPT returned {st['return_status']} after {st.get('iter_count', -1)} "
                               f"iterations (residual {resid:.2e})", last=w, residual=resid)
    return w


#: Margins below this are violations (the sign conditions are scaled to order one).
MARGIN_TOL = -1e-9
#: How negative a slip arc (rad) may come out and count as none: the discretisation's error in a
#: torque that is exactly 0 (the driver's at zero load) makes it about +-1e-8 rad on small pulleys.
SLIP_TOL = 1e-6


def solve_drive(drive: BeltDrive, xi: float = 1 / 12, mesh: int = 48, tol: float | None = None,
                steps: int = 4, limit: bool = True) -> BendingDriveSolution:
    """A belt drive's steady state with bending stiffness: the closed extensible elastica.

    Every pulley's contact is a touch-down with a normal force, an adhesion arc (frictionless,
    constant tension), a slip arc (friction at its limit against the sliding) and a lift-off;
    the spans are free elastica (the module's docstring, docs/drives.md "With bending"). The
    square system is solved by IPOPT: first at zero torque from the string loop (each contact
    shortened by the elastica length ``sqrt(xi / T0)``), where every pulley sticks; then along
    the load torques ``lambda Q`` for ``lambda`` from 0 to 1 in ``steps`` steps (halved on a
    failure), a load switching from sticking to slipping where its lift-off friction reaches
    ``mu lambda_c`` (B6).

    Parameters
    ----------
    drive : BeltDrive
        Its pretension (or the tension that its ``length`` gives the string) ``> 0``; at its
        ``speed`` the effective force of (B12) takes the force's place.
    xi : float, optional
        Bending stiffness ``I / (A H^2)``, ``> 0`` (1/12: a rectangular belt).
    mesh : int, optional
        Radau intervals per span (even, ``>= 8``), graded toward both ends.
    tol : float, optional
        If given, the mesh is doubled until two successive meshes agree on the span tensions
        (relative to the pretension), the arcs (rad) and the speed ratios to ``tol``.
    steps : int, optional
        Continuation steps in the load torques (``>= 1``).
    limit : bool, optional
        Also locate gross slip (B13): ``max_factor``, ``max_torque``, ``slips_first`` (a few
        more solves, continued from the answer).

    Returns
    -------
    BendingDriveSolution

    Raises
    ------
    ValueError
        Naming the argument: not a BeltDrive, a zero pretension, ``xi``, ``mesh``,
        ``tol`` or ``steps`` out of range.
    NoEquilibriumError
        Gross slip: an adhesion arc shrinks to nothing (the slip arc fills the contact).
    ConvergenceError
        IPOPT failed (the reason and its status in one line).

    Examples
    --------
    Two pulleys of diameters 100 and 200, 400 apart, 1e-3 EA of pretension, a load of 0.02 EA H:
    the slip arcs and the contacts are shorter than creep theory's, the span tensions nearly its.

    >>> from capstan_ocp import BeltDrive, Pulley
    >>> from capstan_ocp.drive_bending import solve_drive
    >>> drive = BeltDrive([Pulley((0, 0), 100, 0.3), Pulley((400, 0), 200, 0.3, torque=0.02)], pretension=1e-3)
    >>> sol = solve_drive(drive, xi=1 / 12)
    >>> [round(c.slip, 3) for c in sol.contacts], [round(c.slip, 3) for c in sol.string.contacts]
    ([0.492, 0.577], [0.657, 0.657])
    >>> [round(c.wrap, 3) for c in sol.contacts], [round(c.wrap, 3) for c in sol.string.contacts]
    ([2.532, 3.21], [2.891, 3.392])
    >>> round(sol.max_factor, 3), sol.slips_first
    (4.212, 0)
    """
    if not isinstance(drive, BeltDrive):
        raise ValueError(f"drive must be a capstan_ocp.BeltDrive, got {type(drive).__name__}")
    if not (isinstance(xi, (int, float)) and math.isfinite(xi) and xi > 0):
        raise ValueError(f"xi must be a finite number > 0 (I / (A H^2); 1/12 for a rectangle), got {xi!r}")
    if isinstance(mesh, bool) or not isinstance(mesh, int) or mesh < 8 or mesh % 2:
        raise ValueError(f"mesh must be an even integer >= 8 (Radau intervals per span), got {mesh!r}")
    if tol is not None and not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be None or a finite number > 0, got {tol!r}")
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise ValueError(f"steps must be an integer >= 1, got {steps!r}")
    T0 = drive.pretension if drive.length is None else drive.loop.length / drive.length - 1.0
    if not T0 > 0:
        raise ValueError("drive: pretension must be > 0 for solve_drive (a belt with bending and no tension has no "
                         f"elastica length sqrt(xi / T0) to hold it to its pulleys), got {T0}")
    w2 = drive.speed ** 2
    T0 = T0 - w2 * (1 + T0)  # (B12): the effective pretension N0 (> 0: BeltDrive checks the speed)
    _refuse_frictionless(drive)
    if tol is None:
        return _solve(drive, float(xi), mesh, steps, T0, bool(limit))
    prev = _solve(drive, float(xi), mesh, steps, T0, bool(limit))
    for _ in range(3):
        mesh *= 2
        sol = _solve(drive, float(xi), mesh, steps, T0, bool(limit))
        diff = _difference(prev, sol, T0)
        if diff <= tol:
            return sol
        prev = sol
    raise ToleranceNotReached(f"solve_drive: meshes up to {mesh} intervals per span still differ by {diff:.2e} "
                              f"> tol {tol}")


def _refuse_frictionless(drive) -> None:
    """NoEquilibriumError where a pulley that must carry a torque (a load, or the driver of loads) has mu = 0."""
    loaded = drive.driver_torque != 0
    for i, q in enumerate(drive.pulleys):
        if q.mu == 0 and (q.torque != 0 or (i == drive.driver and loaded)):
            raise NoEquilibriumError(f"gross slip: pulley {i} cannot transmit its torque, it has no friction (mu = 0)")


def _difference(a, b, T0) -> float:
    """The largest difference between two solutions: span tensions / T0, arcs (rad), speed ratios."""
    d = [np.max(np.abs(a.tensions - b.tensions)) / T0]
    d += [abs(x.adhesion - y.adhesion) for x, y in zip(a.contacts, b.contacts)]
    d += [abs(x.slip - y.slip) for x, y in zip(a.contacts, b.contacts)]
    d += [abs(x - y) for x, y in zip(a.speed_ratio, b.speed_ratio)]
    return float(max(d))


def _signs(drive) -> tuple:
    """``s_i``: +1 where the tension rises along travel (a load, an idler), -1 where it falls (the driver)."""
    out = []
    for i, q in enumerate(drive.pulleys):
        Q = -drive.driver_torque if i == drive.driver else q.torque
        out.append(-1 if (Q < 0 or (i == drive.driver and Q == 0)) else 1)
    return tuple(out)


def _solve(drive, xi, mesh, steps, T0, limit=False):
    ctx, w = _setup(drive, xi, mesh, T0)
    # (2) along the load torques, lam from 0 to 1.
    w, par = _march(ctx, w, 0.0, 1.0, steps)
    nlp, st = ctx["nlp"], ctx["st"]  # (an idler's point may have become an arc on the way)
    sol = _result(drive, xi, nlp, w, par, st, ctx["L0"])
    if limit and any(q.torque != 0 for q in drive.pulleys):
        factor, first, _, _ = _gross_slip(ctx, w, sol)
        sol = replace(sol, max_factor=factor, max_torque=factor * sol.driver_torque, slips_first=first)
    return sol


def _setup(drive, xi, mesh, T0):
    """The system for this drive and mesh, solved at zero torque (B8): ``(ctx, w)``."""
    p, N, d = drive.pulleys, len(drive.pulleys), drive.driver
    R = np.array([q.R for q in p])
    ell = math.sqrt(xi / T0)
    ab, ac, th, offset = _walk(drive)
    spans = drive.loop.spans
    # The first and last intervals a quarter of the elastica length at mesh = 48, shrinking as 1 / mesh.
    widths = tuple(tuple(_two_sided_widths(mesh, min(1.0 / mesh, 12.0 / mesh * ell / max(L, 1e-9)))) for L in spans)
    # An idler is one frictionless arc; wrapped by less than the elastica can follow (2 l / R), a point (B10).
    kinds = tuple(("point" if drive.loop.wraps[i] < 2 * ell / q.R else "idler") if (i != d and q.torque == 0)
                  else "arc" for i, q in enumerate(p))
    ls = float(max(spans.max(), R.max()))
    ks = float(1 / R.min())
    for _attempt in range(N + 1):
        st = _Structure(tuple(float(q.sigma) for q in p), _signs(drive), tuple([0.0] * (N - 1) + [offset]), widths,
                        8, d, kinds)
        nlp = _nlp(st)
        slip = np.array([0.0 if (s > 0) else 1.0 for s in st.signs])
        # (1) zero torque, span 0 at the pretension (mode 0): its length is L0.
        par = _params(nlp, drive, xi, 1.0, T0, 0.0, 0.0, slip, ls, ks)
        w = _solve_once(nlp, _guess(drive, nlp, st, par, xi, T0, ab, ac, th), par)
        v = nlp.values(w, par)
        # An idler's arc that comes out negative is a point after all.
        flat = [i for i in range(N) if kinds[i] == "idler" and v[f"wa{i}"] < 0]
        if not flat:
            break
        kinds = tuple("point" if k == flat[0] else kind for k, kind in enumerate(kinds))
    ctx = dict(nlp=nlp, drive=drive, xi=xi, T0=T0, slip=slip, ls=ls, ks=ks, st=st)
    short = [i for i in range(N) if kinds[i] == "arc" and v[f"wa{i}"] < 0]
    if short:
        i = short[0]
        raise NoEquilibriumError(f"solve_drive: pulley {i} is wrapped by {drive.loop.wraps[i]:.4g} rad, less than the "
                                 f"elastica needs for a contact arc (about 2 sqrt(xi / T0) / R = "
                                 f"{2 * ell / R[i]:.4g} rad); a point contact is built for idlers only")
    _check(nlp, w, par, st, "at zero torque")
    L0 = float(nlp.values(w, par)["L"]) if drive.length is None else float(drive.length)
    ctx["L0"] = L0
    if drive.length is not None:
        w = _solve_once(nlp, w, _params(nlp, drive, xi, L0, T0, 1.0, 0.0, slip, ls, ks))
    return ctx, w


def _march(ctx, w, lam, target, steps, check=True):
    """Continuation in the load factor from ``lam`` to ``target`` (steps halved on a failure), each
    rising pulley switched between sticking and slipping where it leaves its regime (B6).

    Returns the solution and its parameters at ``target``; raises NoEquilibriumError where a margin
    fails (``check``), ConvergenceError where the steps shrink below 1e-3 of the way.
    """
    nlp, st, slip, N = ctx["nlp"], ctx["st"], ctx["slip"], len(ctx["st"].signs)
    step = (target - lam) / steps
    while (target - lam) * step > 0:
        nxt = target if abs(target - lam) <= abs(step) * (1 + 1e-12) else lam + step
        for _switch in range(2 * N + 1):
            par = _params(nlp, ctx["drive"], ctx["xi"], ctx["L0"], ctx["T0"], 1.0, nxt, slip, ctx["ls"], ctx["ks"])
            try:
                w1 = _solve_once(nlp, w, par)
            except ConvergenceError:
                w1 = None
                break
            m = nlp.margins(w1, par)
            bent = [i for i, k in enumerate(st.kinds) if k == "point" and m[f"curvature{i}"] < MARGIN_TOL]
            if bent:  # (B10) the idler's point would bend the belt into it: it becomes an arc
                w = _point_to_arc(ctx, w1, par, bent[0])
                nlp, st = ctx["nlp"], ctx["st"]
                continue
            if not _switch_regimes(nlp, w1, par, st, slip, ctx["drive"].pulleys):
                break
        if w1 is None:
            step /= 2
            if abs(step) < 1e-3 * abs(target):
                raise ConvergenceError(f"solve_drive: IPOPT failed along the load torques at {lam:.4g} times them "
                                       f"(the step was halved to {step:.1e})")
            continue
        w, lam = w1, nxt
        if check:
            _check(nlp, w, par, st, "at the given torques" if lam == 1 else f"at {lam:.4g} times the load torques")
    return w, par


def _point_to_arc(ctx, w, par, i):
    """The structure with idler i's point contact made a (frictionless) arc (B10), and the start on it from a point
    solution ``w``: a frictionless arc of 1e-3 rad centred on the point, its normal force split
    between touch-down and lift-off, the spans unchanged."""
    nlp, st = ctx["nlp"], ctx["st"]
    scale = np.asarray(nlp.scales(par)).ravel()
    vals = {}
    for b in nlp.U.blocks:
        block = b.view(w * scale)
        for r, name in enumerate(b.physical):
            vals[name] = block[r] if b.cols > 1 else float(block[r, 0])
    out = nlp.values(w, par)
    q = ctx["drive"].pulleys[i]
    sg, eps, j = q.sigma, 1e-3, (i - 1) % len(st.kinds)
    alpha = vals.pop(f"ab{i}")
    lam = vals.pop(f"lb{i}")
    for k in (f"kp{i}", f"noutx{i}", f"nouty{i}"):
        vals.pop(k)
    th = alpha - sg * np.pi / 2
    vals.update({f"ab{i}": alpha + sg * eps / 2, f"wa{i}": eps, f"ws{i}": 0.0, f"lb{i}": lam / 2, f"lc{i}": lam / 2,
                 f"fc{i}": 0.0, f"n2s{i}": 0.0,
                 f"n1a{i}": float(out[f"nx{j}"] * math.cos(th) + out[f"ny{j}"] * math.sin(th))})
    kinds = tuple("idler" if k == i else kind for k, kind in enumerate(st.kinds))
    st = replace(st, kinds=kinds)
    nlp = _nlp(st)
    ctx.update(nlp=nlp, st=st)
    return nlp.U.pack(vals, np.asarray(nlp.scales(par)).ravel())


def _gross_slip(ctx, w, sol):
    """(B13) The factor lam* on the load torques at gross slip, and the pulley that slips first.

    March past lam = 1 toward creep theory's lam* (halving the step) until one more step would
    exhaust a pulley (:func:`_exhaustion` < 0) or fail; take the pulley nearest to exhaustion; solve
    for lam with its exhaustion = 0 (``gross``); check every other margin there.
    """
    nlp, st, drive = ctx["nlp"], ctx["st"], ctx["drive"]
    string_factor = sol.string.max_factor if sol.string is not None and sol.string.max_factor else 2.0
    lam = 1.0
    par = _params(nlp, drive, ctx["xi"], ctx["L0"], ctx["T0"], 1.0, lam, ctx["slip"], ctx["ls"], ctx["ks"])
    step = max(string_factor - 1.0, 0.05) / 4
    while step > 1e-3:
        saved = ctx["slip"].copy()
        try:
            w1, par1 = _march(ctx, w, lam, lam + step, 1, check=False)
        except ConvergenceError:
            ctx["slip"][:] = saved
            step /= 2
            continue
        if min(_exhaustion(nlp, w1, par1, st).values()) < 0:
            ctx["slip"][:] = saved
            step /= 2
            continue
        w, lam, par = w1, lam + step, par1
    left = _exhaustion(nlp, w, par, st)
    first = min(left, key=left.get)
    gpar = _params(nlp, drive, ctx["xi"], ctx["L0"], ctx["T0"], 1.0, lam, ctx["slip"], ctx["ls"], ctx["ks"],
                   gross=first)
    wg = _solve_once(nlp, w, gpar)
    _check(nlp, wg, gpar, st, "at the gross-slip limit")
    factor = float(nlp.values(wg, gpar)["lam"])
    return factor, first, wg, gpar


def _switch_regimes(nlp, w, par, st, slip, pulleys) -> bool:
    """Switch each pulley's regime where its solution leaves it: a rising one between sticking (0) and
    slipping (1) (B6); a falling one from its adhesion arc (1) to its touch-down's point friction (2)
    where the adhesion arc would turn negative, and back where that friction would (B14)."""
    v = nlp.values(w, par)
    changed = False
    for i, s in enumerate(st.signs):
        if st.kinds[i] != "arc":
            continue
        if s < 0:
            if slip[i] == 1 and v[f"wa{i}"] < 0:
                slip[i], changed = 2.0, True
            elif slip[i] == 2 and v[f"fb{i}"] < 0:
                slip[i], changed = 1.0, True
            continue
        mu = pulleys[i].mu
        if slip[i] == 0 and v[f"fc{i}"] > mu * v[f"lc{i}"] * (1 + 1e-12):
            slip[i], changed = 1.0, True
        elif slip[i] == 1 and v[f"ws{i}"] < 0:
            slip[i], changed = 0.0, True
        elif slip[i] == 1 and v[f"wa{i}"] < 0:
            slip[i], changed = 2.0, True
        elif slip[i] == 2 and v[f"lab{i}"] < 0:
            slip[i], changed = 1.0, True
    return changed


def _exhaustion(nlp, w, par, st) -> dict:
    """Each arc pulley's remaining hold, normalised, <= 0 at gross slip (B13, B14): a rising pulley's
    adhesion arc (rad); a falling one's ``1 - fb / (mu lb)`` once its adhesion arc is gone (1 before)."""
    v = nlp.values(w, par)
    out = {}
    for i, s in enumerate(st.signs):
        if st.kinds[i] != "arc":
            continue
        if s > 0 and par[nlp.param_names.index(f"td{i}")] == 1:
            out[i] = float(v[f"lb{i}"] / (v[f"lb{i}"] + v[f"lab{i}"]))
        elif s > 0:
            out[i] = 1.0 + float(v[f"wa{i}"])
        elif par[nlp.param_names.index(f"td{i}")] == 1:
            mu = par[nlp.param_names.index(f"mu{i}")]
            out[i] = float(1 - v[f"fb{i}"] / (mu * (v[f"lb{i}"] + v[f"lab{i}"]))) if mu > 0 else -1.0
        else:
            out[i] = 1.0 + float(v[f"wa{i}"])
    return out


def _check(nlp, w, par, st, where):
    """Raise NoEquilibriumError where a sign condition fails: gross slip first, then any other."""
    m = nlp.margins(w, par)
    for i in range(len(st.signs)):
        if st.kinds[i] == "arc" and st.signs[i] > 0 and m[f"lambda_b{i}"] < MARGIN_TOL:
            raise NoEquilibriumError(f"gross slip {where}: the whole contact of pulley {i} slides (its slip arc "
                                     f"fills it and its touch-down's normal force would pull), friction cannot "
                                     f"hold the torques")
        if st.kinds[i] == "arc" and st.signs[i] < 0 and m[f"friction_limit_touchdown{i}"] < MARGIN_TOL:
            raise NoEquilibriumError(f"gross slip {where}: the whole contact of pulley {i} slides (its touch-down's "
                                     f"friction would pass mu times its normal force), friction cannot hold "
                                     f"the torques")
    # A slip arc's wrap is held to SLIP_TOL rad: at zero torque the driver's is the discretisation's
    # error in its torque (about 1e-8 rad on small pulleys), of either sign.
    bad = [k for k, v in m.items() if v < (-SLIP_TOL if k.startswith("wrap_slip") else MARGIN_TOL)]
    # No penetration: every span's nodes stay outside every pulley's contact circle.
    v = nlp.values(w, par)
    names = nlp.param_names
    for j in range(len(st.signs)):
        x, y = v[f"x{j}"], v[f"y{j}"]
        for i in range(len(st.signs)):
            R, cx, cy = (par[names.index(f"{k}{i}")] for k in ("R", "cx", "cy"))
            if np.min(np.hypot(x - cx, y - cy) - R) / R < MARGIN_TOL:
                bad.append(f"clearance of span {j} from pulley {i}")
    if bad:
        raise NoEquilibriumError(f"solve_drive: no admissible equilibrium of this contact structure {where}: "
                                 f"{', '.join(bad)} < 0")


def _result(drive, xi, nlp, w, par, st, L0):
    v = nlp.values(w, par)
    N, d = len(drive.pulleys), drive.driver
    w2 = drive.speed ** 2

    def actual(N1):  # (B12): the tension (the strain) from the effective force
        return float((N1 + w2) / (1 - w2))

    spans = tuple(BendingSpan(j, (j + 1) % N, actual(v[f"T{j}"]), (float(v[f"nx{j}"]), float(v[f"ny{j}"])),
                              float(v[f"Ld{j}"]), float(v[f"Lspan{j}"]), float(v[f"T{j}"])) for j in range(N))
    contacts = []
    for i in range(N):
        lamc = v[f"lc{i}"] if st.signs[i] > 0 else v[f"lab{i}"]
        sticks = st.kinds[i] == "point" or par[nlp.param_names.index(f"slip{i}")] == 0
        contacts.append(BendingContact(i, float(v[f"wa{i}"] + v[f"ws{i}"]), float(v[f"wa{i}"]), float(v[f"ws{i}"]),
                                       float(v[f"ab{i}"]), float(v[f"ac{i}"]), actual(v[f"n1a{i}"]),
                                       actual(v[f"n1c{i}"]), float(v[f"lb{i}"]), float(lamc), float(v[f"fc{i}"]),
                                       float(v[f"Q{i}"]), bool(sticks), float(v[f"fb{i}"])))
    n1a = np.array([c.tension_in for c in contacts])
    speed = (1 + n1a) / (1 + n1a[d])
    creep = (n1a[d] - n1a) / (1 + n1a[d])
    forces = np.array([s.force for s in spans])
    shaft = forces - np.roll(forces, 1, axis=0)
    profile = {k: np.asarray(v[k]) for k in v
               if (k[:1] in "xyk" and k[1:].isdigit()) or (k[:2] == "th" and k[2:].isdigit()) or k.startswith("slip_")}
    for j in range(N):  # each span's nodes in deformed arclength from its lift-off
        profile[f"s{j}"] = spans[j].length * nodes(np.asarray(st.span_widths[j]), DEGREE)
    try:
        string = string_drive(drive)
    except Exception:  # the string's own refusal (gross slip) does not void the bending answer
        string = None
    return BendingDriveSolution(drive, xi, spans, tuple(contacts), -float(v[f"Q{d}"]), tuple(map(float, speed)),
                                tuple(map(float, creep)), shaft, L0, nlp.margins(w, par), profile, string)


def sweep_drive_bending(drive: BeltDrive, factors, xi: float = 1 / 12, mesh: int = 48,
                        limit: bool = True):
    """The drive with bending along its load, every load torque scaled by each factor, up to gross slip.

    One continuation (:func:`solve_drive`'s) from zero torque through the factors in order; where
    a factor is past gross slip the sweep locates ``lambda*`` directly (B13) and, with ``limit``,
    ends with that state. The table is :class:`capstan_ocp.DriveSweep`'s (its ``solutions`` are
    :class:`BendingDriveSolution`, its ``wraps`` the contacts' at the first factor, which shrink a
    little as the spans tighten).

    Parameters
    ----------
    drive : BeltDrive
        At least one pulley with a load torque.
    factors : array_like, shape (n,)
        Factors on the load torques, finite, ``>= 0`` and increasing.
    xi, mesh
        As for :func:`solve_drive`.
    limit : bool, optional
        End with the gross-slip state when the factors reach past it (default True).

    Returns
    -------
    DriveSweep

    Raises
    ------
    ValueError
        Naming ``drive``, ``factors``, ``xi`` or ``mesh``.
    NoEquilibriumError
        If not even the first factor holds.
    """
    t0 = time.perf_counter()

    f = np.asarray(factors, dtype=float).ravel()
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f < 0) or np.any(np.diff(f) <= 0):
        raise ValueError(f"factors must be a non-empty increasing sequence of finite numbers >= 0 (factors on the "
                         f"load torques), got {np.asarray(factors).tolist()!r}")
    if isinstance(drive, BeltDrive) and not any(q.torque != 0 for q in drive.pulleys):
        raise ValueError("drive: no pulley carries a load torque, so there is nothing to sweep")
    if not isinstance(drive, BeltDrive):
        raise ValueError(f"drive must be a capstan_ocp.BeltDrive, got {type(drive).__name__}")
    if not (isinstance(xi, (int, float)) and math.isfinite(xi) and xi > 0):
        raise ValueError(f"xi must be a finite number > 0 (I / (A H^2); 1/12 for a rectangle), got {xi!r}")
    if isinstance(mesh, bool) or not isinstance(mesh, int) or mesh < 8 or mesh % 2:
        raise ValueError(f"mesh must be an even integer >= 8 (Radau intervals per span), got {mesh!r}")
    T0 = drive.pretension if drive.length is None else drive.loop.length / drive.length - 1.0
    if not T0 > 0:
        raise ValueError(f"drive: pretension must be > 0 for a drive with bending, got {T0}")
    _refuse_frictionless(drive)
    w2 = drive.speed ** 2
    ctx, w = _setup(drive, float(xi), mesh, T0 - w2 * (1 + T0))
    lam, held, solutions, stopped, at_limit = 0.0, [], [], None, False
    for x in f:
        saved = (ctx["nlp"], ctx["st"], ctx["slip"].copy())
        try:
            w1, par = (w, _params(ctx["nlp"], drive, xi, ctx["L0"], ctx["T0"], 1.0, 0.0, ctx["slip"], ctx["ls"],
                                  ctx["ks"])) if x == 0 else _march(ctx, w, lam, float(x), 2)
        except NoEquilibriumError as exc:  # past gross slip: back to the last state that held
            ctx["nlp"], ctx["st"] = saved[:2]
            ctx["slip"][:] = saved[2]
            stopped = str(exc)
            break
        w, lam = w1, float(x)
        held.append(lam)
        solutions.append(_result(drive, xi, ctx["nlp"], w, par, ctx["st"], ctx["L0"]))
    if not solutions:
        raise NoEquilibriumError(f"sweep_drive_bending: not even the first factor holds: {stopped}")
    beyond = f[len(held):]
    factor, first, wg, gpar = _gross_slip(ctx, w, solutions[-1])
    end = _result(drive, xi, ctx["nlp"], wg, gpar, ctx["st"], ctx["L0"])
    if beyond.size and limit:
        held.append(factor)
        solutions.append(end)
        at_limit = True
    max_torque = end.driver_torque  # (the driver's torque at lambda*)
    solutions = [replace(s, max_factor=factor, max_torque=max_torque, slips_first=first) for s in solutions]
    if beyond.size:
        stopped = (f"gross slip at {factor:.6g} times the loads (driver torque {max_torque:.6g} EA H): pulley "
                   f"{first}'s contact slides; {beyond.size} factor{'s' * (beyond.size != 1)} from "
                   f"{beyond[0]:.6g} not solved")

    k = len(solutions)
    return DriveSweep("factor", np.array(held, dtype=float), [scaled_drive(drive, x) for x in held], tuple(solutions),
                      [""] * k, np.full(k, np.nan), stats={"wall_time": time.perf_counter() - t0}, details=[""] * k,
                      columns=drive_columns(len(drive.pulleys)), drive=drive, max_factor=float(factor),
                      max_torque=float(max_torque), slips_first=int(first), at_limit=at_limit,
                      skipped=np.asarray(beyond, dtype=float), stopped=stopped)


def plot_bending_drive(sol: BendingDriveSolution, ax=None, string: bool = True):
    """Draw a drive with bending to scale: pulleys, the elastica spans, each contact's arcs coloured.

    Parameters
    ----------
    sol : BendingDriveSolution
    ax : matplotlib Axes, optional
        Where to draw (default: a new Figure's).
    string : bool, optional
        Also draw creep theory's loop (straight spans, the string's wraps) dashed grey, to show
        the contacts' shrinkage.

    Returns
    -------
    matplotlib Axes
        Lengths in thicknesses H, equal aspect: each pulley a circle of diameter d, the belt's
        centre line (on the contact radius R in contact), the adhesion arc from the touch-down in
        :data:`capstan_ocp.plot_drives.ADHESION`, the slip arc to the lift-off in ``SLIP``.
    """
    from matplotlib.patches import Circle


    if ax is None:
        ax = new_axes(figsize=(8.0, 5.6))
    drive, pts = sol.drive, []
    for p in drive.pulleys:
        ax.add_patch(Circle(p.center, p.d / 2, fill=False, color="0.4", lw=1))
        pts += [np.asarray(p.center) + p.d / 2 * np.array(v) for v in ((1, 0), (-1, 0), (0, 1), (0, -1))]
    if string:
        loop = drive.loop
        for j in range(len(drive.pulleys)):
            a, b = loop.liftoff[j], loop.touchdown[(j + 1) % len(drive.pulleys)]
            ax.plot([a[0], b[0]], [a[1], b[1]], "--", color="0.6", lw=0.8)
    for j in range(len(sol.spans)):
        x, y = sol.profile[f"x{j}"], sol.profile[f"y{j}"]
        ax.plot(x, y, "-", color="k", lw=1.2)
        pts += list(np.column_stack([x, y]))
    for c in sol.contacts:
        p = drive.pulleys[c.pulley]
        for start, angle, color in ((c.touchdown, c.adhesion, ADHESION),
                                    (c.touchdown - p.sigma * c.adhesion, c.slip, SLIP)):
            if angle > 0:
                a = start - p.sigma * np.linspace(0.0, angle, max(2, int(64 * angle)))
                ax.plot(p.center[0] + p.R * np.cos(a), p.center[1] + p.R * np.sin(a), "-", color=color, lw=3)
    frame(ax, np.array(pts), float(np.ptp(np.array(pts), axis=0).max()))
    ax.set_title(f"belt drive with bending, xi = {sol.xi:.4g}: adhesion (blue) and slip (red) arcs; "
                 f"dashed: the string", fontsize=9)
    return ax
