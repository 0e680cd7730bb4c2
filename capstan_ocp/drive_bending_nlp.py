"""The closed belt loop with bending as one square system: its structure, unknowns and equations.

docs/drives.md, "With bending", derives every equation; (B1)-(B15) are its numbers, and
:mod:`capstan_ocp.drive_bending` states the model. Here is what a solve needs of it:

- :class:`Structure`: what one system is built for (the pulleys' sides, the signs of their
  tension change, each pulley's contact kind, the mesh);
- :class:`LoopNLP`: the system ``G(w, p) = 0`` for a structure, every span collocated (Radau,
  degree :data:`DEGREE`) and every slip arc taken by its exact transfer, with the drive's
  numbers as parameters, its mesh widths among them; built once per topology and mesh
  (:attr:`Structure.shape`, :func:`loop_nlp`), its IPOPT solver once when first asked for;
- :func:`string_walk` and :func:`string_start`: the start from the string loop;
- :func:`loop_parameters`: the parameter vector of a state of the load (factor, regimes);
- :func:`solve_once`: IPOPT on the system, its status and residual checked.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .collocation import collocate, nodes, quadrature
from .errors import ConvergenceError
from .layout import Unknowns
from .phases import arc_transfer

__all__ = ["Structure", "LoopNLP", "MeshedLoop", "loop_nlp", "string_walk", "string_start", "loop_parameters",
           "solve_once", "two_sided_widths", "split_jacobian", "DEGREE", "POINTS"]

DEGREE = 3
IPOPT = {"print_level": 0, "sb": "yes", "tol": 1e-12, "constr_viol_tol": 1e-12, "max_iter": 200,
         "nlp_scaling_method": "none"}
#: Largest scaled equation residual accepted from IPOPT.
RESIDUAL_TOL = 1e-9
#: The kinds of a point contact (B10): an idler's, frictionless, and a load's or the driver's, with friction.
POINTS = ("point", "loaded_point")


def two_sided_widths(n: int, first: float) -> np.ndarray:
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
class Structure:
    """What one solve's system is: the sides, the signs s of the tension change, the mesh.

    The NLP is built for its :attr:`shape` (every field but the widths, of which it keeps each
    span's number of intervals); the widths are parameters of it (:func:`loop_parameters`), so
    one NLP serves every drive of the same topology and mesh.
    """

    sides: tuple      # sigma_i
    signs: tuple      # s_i = +1 (rises along travel) or -1
    offsets: tuple    # 2 pi k added to the touch-down angle of the span arriving at pulley i+1
    span_widths: tuple  # each span's interval widths on [0, 1]
    arc_intervals: int
    driver: int
    # "arc" (touch-down, adhesion, slip, lift-off), or for an idler "idler" (one frictionless arc) or "point"
    # (a frictionless point), or for a load or the driver "loaded_point" (a point with friction below its limit)
    kinds: tuple = ()

    @property
    def shape(self) -> tuple:
        """What the NLP is built for: the structure with each span's widths reduced to their number."""
        return (self.sides, self.signs, self.offsets, tuple(len(w) for w in self.span_widths), self.arc_intervals,
                self.driver, self.kinds)


class LoopNLP:
    """The closed loop's square system G(w, p) = 0, built once per :attr:`Structure.shape`.

    ``p`` is the scalars of :attr:`param_names`, then each span's interval widths in turn.
    """

    def __init__(self, st: Structure):
        self.shape = st.shape
        N = len(st.sides)
        K = DEGREE
        names = ["xi", "w2", "L0", "T0", "mode", "fs", "ls", "ks"]
        for i in range(N):
            names += [f"R{i}", f"mu{i}", f"cx{i}", f"cy{i}", f"Q{i}", f"slip{i}", f"sel{i}", f"td{i}"]
        names += ["lam", "gross"]
        self.param_names = tuple(names)
        P = {k: ca.SX.sym(k) for k in names}
        hs = [ca.SX.sym(f"h{j}", len(w)) for j, w in enumerate(st.span_widths)]  # each span's widths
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
            if st.kinds and st.kinds[i] in POINTS:
                # (B10) A point contact: the spans meet on the circle at ab, tangent; the concentrated
                # force is the normal lb and, on a loaded point, a friction f along -d1 (B4's sense, |f| <=
                # mu lb): the force jumps by f d1 - lb sigma d2 and the curvature by sigma f / (2 xi) (the
                # friction on the inner face), from the arriving kp. Its torque is Q = f (R - 1/2) (B7).
                # An idler's point has f = 0: one curvature kp.
                loaded = st.kinds[i] == "loaded_point"
                ab = U.add(f"ab{i}")
                lb = fs * U.add(f"lb{i}", scale=(fs,))
                kp = ks * U.add(f"kp{i}", scale=(ks,))
                nout = U.add(f"nout{i}", 2, physical=(f"noutx{i}", f"nouty{i}"), scale=(fs, fs))
                thc = ab - sg * np.pi / 2
                zero = ca.SX(0)
                fp = fs * U.add(f"fp{i}", scale=(fs,)) if loaded else zero
                Q = fp * (R - 0.5) if loaded else zero
                k_out = kp + sg * fp / (2 * xi) if loaded else kp
                out.update({f"ab{i}": ab, f"ac{i}": ab, f"lb{i}": lb, f"wa{i}": zero, f"ws{i}": zero, f"Q{i}": Q,
                            f"lab{i}": zero, f"lc{i}": zero, f"fc{i}": fp, f"kp{i}": kp, f"fb{i}": zero})
                signs[f"lambda_b{i}"] = lb / fs
                gc = zero
                if loaded:
                    # Neither side's curvature bends the belt into the pulley; the friction's sign is the
                    # torque's, s; below its limit the point sticks at its entry (B3), at the limit it slides.
                    signs[f"curvature{i}"] = ca.vertcat(R * sg * kp + 1, R * sg * k_out + 1)
                    signs[f"friction_sign{i}"] = s * fp / fs
                    signs[f"friction_limit_point{i}"] = (mu * lb - s * fp) / fs
                    gc = (mu * lb - s * fp) / fs                   # (B13): exhausted when the whole point slides
                else:
                    signs[f"curvature{i}"] = R * sg * kp + 1
                pul.append(dict(R=R, mu=mu, c=(cx, cy), sg=sg, ab=ab, ac=ab, thc=thc, n=(fs * nout[0], fs * nout[1]),
                                k=k_out, kin=kp, lb=lb, fp=fp, point=True, loaded=loaded, Q=Q, wa=zero, Lslip=zero,
                                n1a=None, gc=gc))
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
            h = hs[j]
            M = h.numel() * K + 1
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
            if b["point"]:  # the arriving curvature is the point's; the next span's force is this one less its force
                eqs[-1] = (ks * Z[3, -1] - b["kin"]) / ks
                if b["loaded"]:  # n_out = n_in + f d1 - lb sigma d2
                    eqs += [(b["n"][0] - (nx + b["fp"] * ca.cos(thb) + b["lb"] * b["sg"] * ca.sin(thb))) / fs,
                            (b["n"][1] - (ny + b["fp"] * ca.sin(thb) - b["lb"] * b["sg"] * ca.cos(thb))) / fs]
                else:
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
            if i != st.driver and (q.get("loaded") or not (q["point"] or q.get("idler"))):  # each load's torque
                eqs.append((q["Q"] - lam * P[f"Q{i}"]) / (fs * q["R"]))
        # The factor lam on the loads: given, or (gross slip, B13) where the selected pulley is exhausted (its
        # adhesion arc vanishes, or its touch-down's or its point's friction reaches its limit).
        gross = P["gross"]
        eqs.append((1 - gross) * (lam - P["lam"])
                   + gross * sum(P[f"sel{i}"] * pul[i]["gc"] for i in range(N)
                                 if pul[i].get("loaded") or not pul[i]["point"]))
        out["lam"] = lam
        # The driver's row: (B8) the length, or the pretension at zero torque on span 0.
        mode = P["mode"]
        # Scaled by L0 fs: a relative length error of fs is a tension error of the tensions' own size.
        eqs.append(mode * (Lmat - P["L0"]) / (P["L0"] * fs) + (1 - mode) * (out["T0"] - P["T0"]) / fs)
        out["L"] = Lmat
        self.U = U
        self.w = U.flat
        self.p = ca.vertcat(*[P[k] for k in names], *hs)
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
            jac = ca.Function("nlp_jac_g", [self.w, self.p], [g, split_jacobian(g, self.w)], ["x", "p"],
                              ["g", "jac_g_x"])
            # No "nlp_grad" (the Lagrangian's gradient in w and p, for lam_p, which no solve reads): its
            # reverse sweep cost 0.15-0.2 s of the build, and IPOPT's iterates do not use it.
            self._solver = ca.nlpsol("drive_bending", "ipopt", {"x": self.w, "p": self.p, "f": 0, "g": g},
                                     {"print_time": False, "hess_lag": zero, "jac_g": jac, "no_nlp_grad": True,
                                      "calc_lam_p": False, "ipopt": IPOPT})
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


#: Rows of G with more nonzeros in dw than this are differentiated on their own (:func:`split_jacobian`).
DENSE_ROW = 32


def split_jacobian(g: ca.SX, w: ca.SX) -> ca.SX:
    """The Jacobian ``dG/dw``, its dense rows taken apart: the same matrix, built some 20 times faster.

    CasADi differentiates an SX expression in as many sweeps as its Jacobian's sparsity needs
    colours: forward sweeps colour the columns, and no two columns that meet in a row share one;
    reverse sweeps colour the rows. The loop's length row (B8) touches every span node (about
    ``3 (3 mesh + 1)`` unknowns), and each span's force enters every collocation row of its span:
    about 450 colours forward and 580 in reverse at mesh 48, each a sweep of the whole graph (1.7 s
    of the build, where the rest costs 0.1 s). Apart, the rows with more than :data:`DENSE_ROW`
    nonzeros take one reverse sweep each, and the others a few tens of forward sweeps; the rows are
    put back in their order, so the Jacobian's sparsity is that of ``jacobian(g, w)`` and its
    entries are the same derivatives, to round-off.
    """
    per_row = np.diff(np.asarray(ca.jacobian_sparsity(g, w).T.colind()))
    dense = np.flatnonzero(per_row > DENSE_ROW)
    if dense.size == 0:
        return ca.jacobian(g, w)
    rest = np.flatnonzero(per_row <= DENSE_ROW)
    J = ca.vertcat(ca.jacobian(g[rest.tolist()], w), ca.jacobian(g[dense.tolist()], w))
    return J[np.argsort(np.concatenate([rest, dense])).tolist(), :]


class MeshedLoop:
    """A :class:`LoopNLP` and one solve's :class:`Structure`: its attributes are the NLP's, and
    ``widths`` the span widths that :func:`loop_parameters` appends to the parameters."""

    def __init__(self, nlp: LoopNLP, st: Structure):
        self.nlp, self.st = nlp, st
        self.widths = np.concatenate([np.asarray(w, dtype=float) for w in st.span_widths])

    def __getattr__(self, name):
        if name == "nlp":  # (not yet set: a copy or an unpickling in the making)
            raise AttributeError(name)
        return getattr(self.nlp, name)


_CACHE: dict = {}


def loop_nlp(st: Structure) -> MeshedLoop:
    """The NLP of a structure, built once per :attr:`Structure.shape` (the drive's topology and mesh)
    and cached; the drive's numbers, the span widths among them, are its parameters."""
    if st.shape not in _CACHE:
        _CACHE[st.shape] = LoopNLP(st)
    return MeshedLoop(_CACHE[st.shape], st)


def string_walk(drive):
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


def string_start(drive, nlp, st, params, xi, T0, ab, ac, th):
    """The start: the string loop at tension T0, each contact shortened by the elastica length
    ``l = sqrt(xi / T0)`` at both ends, the spans' curvature decaying as ``exp(-distance / l)``."""
    p, N = drive.pulleys, len(drive.pulleys)
    ell = math.sqrt(xi / T0)
    vals = {}
    R = np.array([q.R for q in p])
    sg = np.array([q.sigma for q in p])
    c = np.array([q.center for q in p], dtype=float)
    wraps = drive.loop.wraps
    point = np.array([bool(st.kinds) and st.kinds[i] in POINTS for i in range(N)])
    delta = np.where(point, wraps / 2, ell / R)           # each end's turn taken by the elastica
    amp = np.where(point, -sg * wraps / (2 * ell), -sg / R)  # the spans' curvature at each end
    abg, acg = ab - sg * delta, ac + sg * delta
    for i in range(N):
        lam = math.sqrt(xi * T0) / R[i]
        if point[i]:
            t_out = th[i]
            vals.update({f"ab{i}": abg[i], f"lb{i}": 2 * T0 * math.sin(wraps[i] / 2), f"kp{i}": amp[i],
                         f"noutx{i}": T0 * math.cos(t_out), f"nouty{i}": T0 * math.sin(t_out)})
            if st.kinds[i] == "loaded_point":
                vals[f"fp{i}"] = 0.0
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


def loop_parameters(nlp, drive, xi, L0, T0, mode, lam, slip, ls, ks, gross=None):
    """The NLP's parameters, the span widths of ``nlp``'s structure last; ``T0`` is the effective
    pretension ``N0 = T0 - w^2 (1 + T0)`` (B12), ``lam`` the factor on the load torques, ``gross``
    the pulley whose adhesion arc is made to vanish (lam then an unknown, B13)."""
    P = {"xi": xi, "w2": drive.speed ** 2, "L0": L0, "T0": T0, "mode": mode, "fs": T0, "ls": ls, "ks": ks,
         "lam": lam, "gross": 0.0 if gross is None else 1.0}
    for i, q in enumerate(drive.pulleys):
        P.update({f"R{i}": q.R, f"mu{i}": q.mu, f"cx{i}": q.center[0], f"cy{i}": q.center[1],
                  f"Q{i}": q.torque, f"slip{i}": float(min(slip[i], 1)), f"sel{i}": float(gross == i),
                  f"td{i}": float(slip[i] == 2)})
    return np.concatenate([[P[k] for k in nlp.param_names], nlp.widths])


def solve_once(nlp, w0, params):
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
