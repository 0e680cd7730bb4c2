"""One assembler that turns any regime description into a CasADi NLP.

The unknowns of a regime are the collocated states of its phases, the phase
lengths, the contact angles and concentrated forces of its joints, and the
driving force fl. All are scaled to O(1) by numbers passed as NLP parameters:

===================  =======================================================
unknown              scaled by
===================  =======================================================
arm x, y             ``ls`` (half the rod length)
arm theta            1 (radians)
arm curvature kappa  ``ks = max(1/R, sqrt(2 f0 / xi))``
arm length           ``ell / 2``
arc length           R (the unknown is the wrap angle of the arc)
n1, p2, lambda2, fl  ``fs = f0`` (the load itself)
===================  =======================================================

Equations, with ``' = d/ds`` (Grandgeorge, Sano & Reis 2022, Section 4):

* free arm, internal force ``n = (0, F)`` constant (``F = f0`` on the loaded
  arm, ``F = -fl`` on the driving arm, so ``n_x = 0`` at both ends)::

      x' = cos th,  y' = sin th,  th' = kappa,  xi kappa' = -F cos th

* contact arc, on the circle of radius R: ``th' = -1/R`` exactly, so the
  geometry is that of the circle and only the forces are collocated. With
  ``n2 = mu p2 / 2`` (moment balance, Eq. 36) the force balance reads::

      n1' = mu p2 (1 - 1/(2R)),     (mu/2) p2' = n1 / R - p2

  a DAE that holds at ``mu = 0`` too (then p2 = n1/R is algebraic). Without
  friction (``Arc(friction=False)``) only ``n1' = 0`` is kept and
  ``p2 = n1 / R``.

* contact joint at angle alpha, with a concentrated force
  ``lambda = lambda2 (-mu d1 + d2)`` (Eqs. 18-19, 33, 48)::

      (x, y) = R (cos alpha, sin alpha),  th = alpha - pi/2   (each free arm)
      n(+) = n(-) - lambda,  xi kappa(+) = xi kappa(-) + mu lambda2 / 2

  where an arc side has ``kappa = -1/R``.

* ends: ``kappa(0) = 0``; ``kappa(ell) = 0`` and ``y(ell) = y(0)`` on a full
  rod; the phase lengths add up to ``ell`` (``ell/2`` on a half rod).

Every regime is a square system of equations: the complementarity conditions
are resolved by the choice of regime (one active set each), and their signs
are checked on the solution (:mod:`capstan_ocp.admissibility`). Putting them
into the NLP as barrier inequalities would fail exactly where they matter:
at f0* the solution lies on the bound.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from .collocation import tableau
from .errors import ConvergenceError
from .regimes import REGIMES, Arc, Arm, Regime

__all__ = ["Mesh", "Problem", "problem", "SCALAR_PARAMS"]

#: IPOPT statuses that, for a square system, mean a solution when the residual is tiny.
SQUARE_FEASIBLE = ("Feasible_Point_Found", "Solved_To_Acceptable_Level")

#: Names of the scalar NLP parameters, in order; the mesh widths follow.
SCALAR_PARAMS = ("f0", "R", "mu", "xi", "ell", "fs", "ks", "ls")


@dataclass(frozen=True)
class Mesh:
    """Number of mesh intervals per phase and the collocation degree.

    Parameters
    ----------
    arm : int
        Intervals on each free arm (graded toward the contact).
    arc : int
        Intervals on the contact arc (graded toward touch-down).
    degree : int
        Radau IIA points per interval (order ``2 degree - 1``).
    """

    arm: int = 16
    arc: int = 32
    degree: int = 5

    def __post_init__(self):
        for k in ("arm", "arc", "degree"):
            v = getattr(self, k)
            if not isinstance(v, (int, np.integer)) or v < 1:
                raise ValueError(f"Mesh.{k} must be an integer >= 1, got {v!r}")

    def intervals(self, phase) -> int:
        return self.arm if isinstance(phase, Arm) else self.arc

    def coarsened(self) -> "Mesh":
        """Every other knot of this mesh (the same graded map with half the intervals)."""
        return Mesh(max(1, self.arm // 2), max(1, self.arc // 2), self.degree)

    def refined(self) -> "Mesh":
        """Every interval of this mesh split in two."""
        return Mesh(2 * self.arm, 2 * self.arc, self.degree)


class _Unknowns:
    """Registry of named decision variables, packed in registration order."""

    def __init__(self):
        self.names: list[str] = []
        self.syms: list[ca.SX] = []

    def add(self, name: str, rows: int = 1, cols: int = 1) -> ca.SX:
        sym = ca.SX.sym(name, rows, cols)
        self.names.append(name)
        self.syms.append(sym)
        return sym

    @property
    def flat(self) -> ca.SX:
        return ca.vertcat(*[ca.vec(s) for s in self.syms])

    def pack(self, values: dict) -> np.ndarray:
        """Flat vector from a dict name -> array of the symbol's shape."""
        parts = []
        for name, sym in zip(self.names, self.syms):
            v = np.broadcast_to(np.asarray(values[name], dtype=float), sym.shape)
            parts.append(np.asarray(v).ravel(order="F"))
        return np.concatenate(parts)


@dataclass
class _End:
    """What a phase shows at one of its ends to the joint there."""

    th: ca.SX
    kappa: ca.SX
    n: tuple
    pos: tuple | None = None  # (x, y) for a free arm; None on an arc (on the circle by construction)


@dataclass
class Problem:
    """A regime's NLP on one mesh, built once and solved for any scene.

    Attributes
    ----------
    regime : Regime
    mesh : Mesh
    free_f0 : bool
        True for the transition problem: f0 is unknown and the curvature
        bound at the point contact is active, ``kappa(a-) = -1/R``.
    build_time : float
        Seconds spent building the NLP and its derivatives.
    """

    regime: Regime
    mesh: Mesh
    free_f0: bool
    unknowns: _Unknowns
    solver: ca.Function
    outputs: ca.Function
    n_eq: int
    build_time: float = 0.0
    output_names: tuple = field(default_factory=tuple)

    def parameters(self, scalars: dict, widths: list[np.ndarray]) -> np.ndarray:
        """NLP parameter vector from the scalar parameters and per-phase mesh widths."""
        return np.concatenate([[scalars[k] for k in SCALAR_PARAMS], *widths])

    def solve(self, params: np.ndarray, w0: np.ndarray) -> tuple[np.ndarray, dict]:
        """Run IPOPT from ``w0``; raise ConvergenceError unless it succeeded.

        Success is ``Solve_Succeeded``, or, since a regime is a square system
        with no objective (a feasible point is the solution),
        ``Feasible_Point_Found`` or ``Solved_To_Acceptable_Level`` when the
        largest scaled equation residual is below 1e-10. Any other status, a
        non-finite solution, or a residual above 1e-7 after success raises.

        Returns
        -------
        w : ndarray
            The solution, scaled as the unknowns.
        stats : dict
            IPOPT's return status, iteration count and the largest equation residual.
        """
        res = self.solver(x0=w0, p=params, lbg=0.0, ubg=0.0)
        st = self.solver.stats()
        g = np.asarray(res["g"]).ravel()
        resid = float(np.max(np.abs(g))) if g.size else 0.0
        stats = {
            "status": st["return_status"],
            "iterations": int(st.get("iter_count", -1)),
            "residual": resid,
        }
        w = np.asarray(res["x"]).ravel()
        square_ok = st["return_status"] in SQUARE_FEASIBLE and resid <= 1e-10 and np.all(np.isfinite(w))
        if not square_ok and (not st["success"] or st["return_status"] != "Solve_Succeeded"):
            raise ConvergenceError(
                f"{self.regime.name}: IPOPT returned {st['return_status']} after "
                f"{stats['iterations']} iterations (residual {resid:.2e})"
            )
        if not np.all(np.isfinite(w)) or resid > 1e-7:
            raise ConvergenceError(f"{self.regime.name}: residual {resid:.2e} after IPOPT reported success")
        return w, stats

    def evaluate(self, w: np.ndarray, params: np.ndarray) -> dict:
        """Physical values of every unknown: a dict name -> ndarray."""
        out = self.outputs(w, params)
        return {k: np.asarray(v, dtype=float).ravel() for k, v in zip(self.output_names, out)}


def _collocate(Z: ca.SX, h: ca.SX, rhs, C: np.ndarray, mass=None) -> list[ca.SX]:
    """Radau residuals ``M sum_r C[r, j] Z_r - h_i rhs(Z_j)`` on every interval."""
    K = C.shape[1]
    res = []
    for i in range(h.numel()):
        Zi = Z[:, i * K: i * K + K + 1]
        dZ = ca.mtimes(Zi, ca.DM(C))
        if mass is not None:
            dZ = ca.mtimes(ca.diag(mass), dZ)
        res.append(ca.vec(dZ - h[i] * rhs(Zi[:, 1:])))
    return res


def _build(regime: Regime, mesh: Mesh, free_f0: bool) -> Problem:
    import time

    t0 = time.perf_counter()
    tab = tableau(mesh.degree)
    K = mesh.degree
    # Parameters.
    P = {k: ca.SX.sym(k) for k in SCALAR_PARAMS}
    widths = [ca.SX.sym(f"h_{p.name}", mesh.intervals(p)) for p in regime.phases]
    p_flat = ca.vertcat(*[P[k] for k in SCALAR_PARAMS], *widths)
    R, mu, xi, ell, fs, ks, ls = (P[k] for k in ("R", "mu", "xi", "ell", "fs", "ks", "ls"))
    lnom = ell / 2
    U = _Unknowns()
    eqs: list[ca.SX] = []
    out: dict[str, ca.SX] = {}

    f0 = fs * U.add("f0") if free_f0 else P["f0"]
    fl = fs * U.add("fl") if regime.has_fl else f0
    out["f0"], out["fl"] = f0, fl
    friction = regime.friction

    def d1(th):
        return ca.cos(th), ca.sin(th)

    def d2(th):
        return -ca.sin(th), ca.cos(th)

    # Phases: collocation and end views.
    ends: list[tuple[_End, _End]] = []
    arc_alpha0: dict[int, ca.SX] = {}
    lengths = []
    s0 = 0
    for ip, ph in enumerate(regime.phases):
        n_int = mesh.intervals(ph)
        M = n_int * K + 1
        h = widths[ip]
        if isinstance(ph, Arm):
            Z = U.add(f"{ph.name}.Z", 4, M)
            L = lnom * U.add(f"{ph.name}.L")
            F = f0 if ph.force == "f0" else -fl

            def arm_rhs(Zc, L=L, F=F):
                th, kh = Zc[2, :], Zc[3, :]
                return ca.vertcat(L * ca.cos(th) / ls, L * ca.sin(th) / ls, L * ks * kh,
                                  -L * F * ca.cos(th) / (xi * ks))

            eqs += _collocate(Z, h, arm_rhs, tab.C)
            view = [_End(th=Z[2, k], kappa=ks * Z[3, k], n=(0, F), pos=(ls * Z[0, k], ls * Z[1, k]))
                    for k in (0, M - 1)]
            out.update({f"{ph.name}.x": ls * Z[0, :], f"{ph.name}.y": ls * Z[1, :],
                        f"{ph.name}.th": Z[2, :], f"{ph.name}.kappa": ks * Z[3, :], f"{ph.name}.F": F})
        else:
            wrap = U.add(f"{ph.name}.wrap")
            L = R * wrap
            alpha0 = ca.SX.sym("alpha0_placeholder")  # replaced by the preceding joint's angle
            arc_alpha0[ip] = alpha0
            N1 = U.add(f"{ph.name}.n1", 1, M)
            if ph.friction:
                P2 = U.add(f"{ph.name}.p2", 1, M)
                Zarc = ca.vertcat(N1, P2)

                def arc_rhs(Zc, L=L):
                    return ca.vertcat(L * mu * Zc[1, :] * (1 - 1 / (2 * R)), L * (Zc[0, :] / R - Zc[1, :]))

                eqs += _collocate(Zarc, h, arc_rhs, tab.C, mass=ca.vertcat(1, mu / 2))
                n2 = mu * fs * P2 / 2
                p2 = fs * P2
            else:
                eqs += _collocate(N1, h, lambda Zc: ca.SX.zeros(1, Zc.shape[1]), tab.C)
                n2 = ca.SX.zeros(1, M)
                p2 = fs * N1 / R
            n1 = fs * N1
            view = []
            for k, alpha in ((0, alpha0), (M - 1, alpha0 - wrap)):
                th = alpha - np.pi / 2
                a1, a2 = d1(th), d2(th)
                view.append(_End(th=th, kappa=-1 / R,
                                 n=(n1[k] * a1[0] + n2[k] * a2[0], n1[k] * a1[1] + n2[k] * a2[1])))
            out.update({f"{ph.name}.n1": n1, f"{ph.name}.n2": n2, f"{ph.name}.p2": p2,
                        f"{ph.name}.alpha0": alpha0, f"{ph.name}.wrap": wrap})
        out[f"{ph.name}.L"] = L
        out[f"{ph.name}.s0"] = s0
        s0 = s0 + L
        lengths.append(L)
        ends.append(tuple(view))

    # Joints.
    subs_from, subs_to = [], []
    for ij, joint in enumerate(regime.joints):
        left = regime.phases[ij]
        right = regime.phases[ij + 1] if ij + 1 < len(regime.phases) else None
        L_end = ends[ij][1]
        if isinstance(left, Arc):
            alpha = arc_alpha0[ij] - U.syms[U.names.index(f"{left.name}.wrap")]
            if joint.angle == "top":
                eqs.append(alpha - np.pi / 2)
        elif joint.angle == "top":
            alpha = ca.SX(np.pi / 2)
        else:
            alpha = U.add(f"{joint.name}.alpha")
        if isinstance(right, Arc):
            subs_from.append(arc_alpha0[ij + 1])
            subs_to.append(alpha)
        lam = fs * U.add(f"{joint.name}.lam") if joint.force == "free" else ca.SX(0)
        out[f"{joint.name}.alpha"] = alpha
        out[f"{joint.name}.lambda2"] = lam
        th_c = alpha - np.pi / 2
        sides = [L_end] + ([ends[ij + 1][0]] if right is not None else [])
        for side in sides:
            if side.pos is not None:
                eqs += [(side.pos[0] - R * ca.cos(alpha)) / ls, (side.pos[1] - R * ca.sin(alpha)) / ls,
                        side.th - th_c]
        if free_f0 and regime.contact == "point":
            eqs.append((L_end.kappa + 1 / R) / ks)  # curvature bound active: f0 = f0*
        if right is None:
            continue  # symmetry plane of a half rod: the mirror half carries the rest
        R_start = ends[ij + 1][0]
        jump = mu * lam / 2 if friction else 0
        eqs.append((xi * (R_start.kappa - L_end.kappa) - jump) / (xi * ks))
        a1, a2 = d1(th_c), d2(th_c)
        lam_vec = ((-mu * a1[0] + a2[0]) * lam, (-mu * a1[1] + a2[1]) * lam) if friction else \
            (a2[0] * lam, a2[1] * lam)
        for c in range(2):
            eqs.append((R_start.n[c] - L_end.n[c] + lam_vec[c]) / fs)

    # Ends and total length.
    first, last = ends[0][0], ends[-1][1]
    eqs.append(first.kappa / ks)
    if not regime.half:
        eqs += [last.kappa / ks, (last.pos[1] - first.pos[1]) / ls]
    total = sum(lengths)
    eqs.append((total - (ell / 2 if regime.half else ell)) / lnom)

    g = ca.vertcat(*eqs)
    w = U.flat
    if subs_from:
        g = ca.substitute(g, ca.vertcat(*subs_from), ca.vertcat(*subs_to))
        for k in out:
            out[k] = ca.substitute(ca.SX(out[k]), ca.vertcat(*subs_from), ca.vertcat(*subs_to))
    if g.numel() != w.numel():
        raise AssertionError(f"{regime.name}: {g.numel()} equations for {w.numel()} unknowns")
    nlp = {"x": w, "p": p_flat, "f": ca.SX(0), "g": g}
    opts = {
        "print_time": False,
        "ipopt": {
            "print_level": 0,
            "sb": "yes",
            "tol": 1e-12,
            "constr_viol_tol": 1e-11,
            "max_iter": 100,
            "nlp_scaling_method": "none",  # the unknowns are scaled by hand
            "hessian_approximation": "exact",
            # The KKT systems are small and banded: AMD ordering without MUMPS's own scaling
            # (the unknowns are scaled by hand) takes 6 ms a warm solve instead of 9 (bench/).
            "mumps_pivot_order": 0,
            "mumps_permuting_scaling": 0,
            "mumps_scaling": 0,
        },
    }
    solver = ca.nlpsol(f"nlp_{regime.name}", "ipopt", nlp, opts)
    names = tuple(out)
    outputs = ca.Function(f"out_{regime.name}", [w, p_flat], [ca.SX(out[k]) for k in names])
    return Problem(regime, mesh, free_f0, U, solver, outputs, int(g.numel()),
                   build_time=time.perf_counter() - t0, output_names=names)


@lru_cache(maxsize=None)
def _cached(regime_name: str, mesh: Mesh, free_f0: bool) -> Problem:
    return _build(REGIMES[regime_name], mesh, free_f0)


def problem(regime_name: str, mesh: Mesh = Mesh(), free_f0: bool = False) -> Problem:
    """The cached NLP of a regime on a mesh: built on first use, then reused.

    Parameters
    ----------
    regime_name : str
        A key of :data:`capstan_ocp.regimes.REGIMES`.
    mesh : Mesh
    free_f0 : bool
        Build the transition problem (f0 unknown, curvature bound active).
    """
    # One cache key however the arguments are passed (lru_cache keys on the call's form).
    return _cached(regime_name, mesh, bool(free_f0))
