"""One assembler that turns any regime description into a CasADi problem.

A regime (:mod:`capstan_ocp.regimes`) is a tuple of phases along s and the
joints between them. :func:`assemble` walks it once: each phase is built by
its builder (:data:`capstan_ocp.phases.PHASE_BUILDERS`), each joint by
:func:`capstan_ocp.joints.build_joint`, then the ends. No regime has code of
its own. The scene, the scales and the mesh widths are parameters
(:mod:`capstan_ocp.builder`), so each (regime, mesh, formulation) is built
once and serves every scene.

The result is a square system ``G(w, p) = 0`` (as many scaled equations as
scaled unknowns): the complementarity conditions are resolved by the choice
of regime, one active set each, and their signs are checked on the solution
as margins (:mod:`capstan_ocp.solution`). It is solved by IPOPT, or, for a
warm-started step, by Newton's method on the same system
(:meth:`Problem.solve`). With ``sign_conditions="nlp"`` the sign conditions
are inequality constraints of the NLP instead.
"""
from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from functools import lru_cache, wraps
from operator import itemgetter

import casadi as ca
import numpy as np

from .builder import SCALAR_PARAMS, SCENE_PARAMS, Builder, Formulation, scene_param_names
from .compiled import compiled
from .errors import ConvergenceError
from .joints import build_ends, build_joint, joint_angle
from .mesh import Mesh
from .newton import Newton
from .phases import PHASE_BUILDERS
from .regimes import REGIMES, Arc, Regime

__all__ = ["Mesh", "Formulation", "Problem", "problem", "assemble", "SCALAR_PARAMS", "SCENE_PARAMS",
           "SUMMARY", "RESIDUAL_TOL", "CASADI_LOCK", "serialized", "route_problem"]

#: IPOPT statuses that, for a square system, mean a solution when the residual is tiny.
SQUARE_FEASIBLE = ("Feasible_Point_Found", "Solved_To_Acceptable_Level")

#: Largest scaled equation residual accepted from a status other than Solve_Succeeded, or from Newton.
RESIDUAL_TOL = 1e-10

#: Scalar results of every regime, in order (NaN where a regime has no such quantity).
SUMMARY = ("f0", "fl", "s_a", "s_b", "s_c", "wrap", "L_loaded", "L_contact", "L_driving",
           "D_loaded", "D_contact", "D_driving")

IPOPT_OPTIONS = {
    "print_level": 0,
    "sb": "yes",
    "tol": 1e-12,
    "constr_viol_tol": 1e-11,
    "max_iter": 100,
    "nlp_scaling_method": "none",  # the unknowns and equations are scaled by hand
    # The KKT systems are small and banded: AMD ordering without MUMPS's own scaling
    # (the unknowns are scaled by hand) takes 6 ms a warm solve instead of 9 (bench/).
    "mumps_pivot_order": 0,
    "mumps_permuting_scaling": 0,
    "mumps_scaling": 0,
}

#: Held around every call into CasADi's solvers and functions. IPOPT's MUMPS, CasADi's function
#: buffers and the solvers' stats are not thread-safe: threads that solve at once take turns here
#: and get the answers of a serial run (for parallel speed, use processes).
CASADI_LOCK = threading.RLock()



def serialized(fun):
    """Run ``fun`` holding :data:`CASADI_LOCK` (for callers that drive their own CasADi solvers)."""
    @wraps(fun)
    def locked(*args, **kwargs):
        with CASADI_LOCK:
            return fun(*args, **kwargs)
    return locked


NEWTON_PLUGIN = "fast_newton"
NEWTON_OPTIONS = {"abstol": 1e-13, "abstolStep": 1e-15, "max_iter": 12, "error_on_fail": False}


class Outputs(dict):
    """:meth:`Problem.evaluate`'s values: each output's name and its 1-d view of ``flat``, the one
    array the output function wrote; ``layout`` (the problem's :class:`OutputLayout`) says where each
    lies in ``flat`` and in the parameters, for a kernel that reads ``flat`` whole
    (:func:`capstan_ocp.route_paths.path_of`). A copy or a pickle is a plain dict of the values."""

    __slots__ = ("flat", "layout")

    def __reduce__(self):
        return dict, (dict(self),)


def scalars(values, names: tuple) -> list:
    """The first entry of each output in ``names``, as floats: one gather from ``flat`` where
    ``values`` is a problem's own :class:`Outputs` (the indices kept in its layout's memo), else
    read one by one (a plain dict: a copy, or values read from a file)."""
    layout = getattr(values, "layout", None)
    if layout is None:
        return [float(values[k][0]) for k in names]
    at = layout.memo.get(names)
    if at is None:
        at = layout.memo[names] = np.array([layout.outputs[k][0] for k in names], dtype=np.intp)
    return values.flat[at].tolist()


@dataclass
class OutputLayout:
    """Where a problem's outputs and scalar parameters lie in its two arrays, and what kernels that
    read them keep of it (``memo``: :func:`capstan_ocp.route_paths.path_of`'s table).

    ``views(flat)`` is the tuple of every output's view of ``flat``, in the order of ``names``: one
    :func:`operator.itemgetter` of their slices, whose loop is C's (28 against 37 to 42 us for a
    route's 49 outputs, timeit, against a comprehension of ``flat[a:b]``)."""

    outputs: dict
    params: dict
    regime: Regime
    memo: dict = field(default_factory=dict)
    names: tuple = field(init=False, repr=False)
    views: object = field(init=False, repr=False)

    def __post_init__(self):
        self.names = tuple(self.outputs)
        slices = [slice(a, b) for a, b in self.outputs.values()]
        # (itemgetter of one item returns it bare: a one-output layout's tuple made here)
        self.views = itemgetter(*slices) if len(slices) > 1 else lambda flat, s=slices: tuple(flat[i] for i in s)


class _Evaluator:
    """A CasADi function called through its zero-copy buffer interface.

    ``Function.buffer`` binds preallocated numpy arrays to the function's
    inputs and output, so that a call costs the evaluation alone: 21 us for
    the output function of a 496-unknown regime instead of 105 us through the
    ordinary call and its DM conversions (bench/bench_evaluation.py). Not
    thread-safe, as IPOPT's MUMPS is not: capstan_ocp runs in processes.
    """

    def __init__(self, fun: ca.Function):
        self.fun = fun
        self.args = [np.zeros(fun.nnz_in(i)) for i in range(fun.n_in())]
        self.out = np.zeros(fun.nnz_out(0))
        self.buf, self.call = fun.buffer()
        for i, a in enumerate(self.args):
            self.buf.set_arg(i, memoryview(a))
        self.buf.set_res(0, memoryview(self.out))

    def __call__(self, *args) -> np.ndarray:
        with CASADI_LOCK:
            for a, v in zip(self.args, args):
                a[:] = v
            self.call()
            return self.out.copy()

    def stats(self) -> dict:
        """The statistics of the last call (the buffer has its own memory, not the function's)."""
        return self.buf.stats()


@dataclass
class Problem:
    """A regime's NLP on one mesh, built once and solved for any scene.

    Attributes
    ----------
    regime : Regime
    mesh : Mesh
    form : Formulation
    unknowns : Unknowns
        The named, scaled blocks of the unknown vector.
    n_eq : int
        Number of equations (= unknowns).
    sign_names : tuple of str
        Names of the sign conditions, in the order of the ``margin.<name>`` outputs.
    build_time : float
        Seconds spent building the expressions and the output function; the
        solvers are built on first use and add to it.
    """

    regime: Regime
    mesh: Mesh
    form: Formulation
    unknowns: object
    w: ca.SX
    p: ca.SX
    g: ca.SX
    signs: ca.SX
    sign_names: tuple
    outputs: ca.Function
    output_layout: dict
    scales: ca.Function
    summary: ca.SX
    n_eq: int
    sign_sizes: tuple = ()
    build_time: float = 0.0
    #: The scalar parameters, in order (:func:`capstan_ocp.builder.param_names`); the widths follow.
    param_names: tuple = SCALAR_PARAMS
    #: The names of the entries of ``summary`` (:data:`SUMMARY` on one cylinder).
    summary_names: tuple = SUMMARY
    _ipopt: object = field(default=None, repr=False)
    _blocks: object = field(default=None, repr=False)
    _newton: object = field(default=None, repr=False)
    _newton_loop: object = field(default=None, repr=False)
    _sensitivity: object = field(default=None, repr=False)
    _evaluators: dict = field(default_factory=dict, repr=False)
    _layout: OutputLayout | None = field(default=None, repr=False)

    def _evaluator(self, name: str, fun) -> _Evaluator:
        if name not in self._evaluators:
            # The output function runs at every solve's end (and as Newton's last check): compiled to C
            # where CAPSTAN_OCP_COMPILE=1 (capstan_ocp.compiled); the others are small.
            self._evaluators[name] = _Evaluator(compiled(fun) if name == "outputs" else fun)
        return self._evaluators[name]

    @property
    def free_f0(self) -> bool:
        return self.form.free_f0

    def parameters(self, scalars: dict, widths: list) -> np.ndarray:
        """NLP parameter vector from the scalar parameters and per-phase mesh widths."""
        return np.concatenate([[scalars[k] for k in self.param_names], *widths])

    def scale_vector(self, params: np.ndarray) -> np.ndarray:
        """The scale of every unknown at these parameters."""
        return self._evaluator("scales", self.scales)(params)

    def _timed_build(self, make):
        t0 = time.perf_counter()
        with CASADI_LOCK:
            out = make()
        self.build_time += time.perf_counter() - t0
        return out

    @property
    def ipopt(self) -> ca.Function:
        """IPOPT on ``G(w, p) = 0`` (and the sign conditions, with ``sign_conditions="nlp"``), built once.

        The Lagrangian's Hessian is given as zero: with no objective and a
        square, nonsingular Jacobian, the primal step solves ``G_w dw = -G``
        whatever the Hessian, and the multipliers stay exactly zero, so the
        iterates are those of Newton's method with IPOPT's line search. It
        saves the Hessian's construction (a quarter of the build) and its
        evaluation. Nor is the gradient of the Lagrangian built (``no_nlp_grad``):
        CasADi uses it only for the multipliers of the parameters (``lam_p``),
        which nothing reads; that saves about 40% of the nlpsol build (29.5 ms
        against 52.1 ms, the median of 10 builds of the coarse point and arc of
        one pulley on a busy machine, ``python bench/nlpsol_build.py``), and the
        iterates are the same to the bit.
        """
        if self._ipopt is None:
            def make():
                g = self.g if self.form.sign_conditions == "margins" else ca.vertcat(self.g, self.signs)
                n, lg = self.w.numel(), ca.SX.sym("lam_g", g.numel())
                zero = ca.Function("nlp_hess_l", [self.w, self.p, ca.SX.sym("lam_f"), lg], [ca.SX(n, n)],
                                   ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
                return ca.nlpsol(f"nlp_{self.regime.name}", "ipopt", {"x": self.w, "p": self.p, "f": 0, "g": g},
                                 # A trial step far off (a huge wrap) can overflow exp in the arc's exact
                                 # solution: IPOPT backtracks from it, and its status is checked.
                                 {"print_time": False, "hess_lag": zero, "show_eval_warnings": False,
                                  "no_nlp_grad": True, "calc_lam_p": False, "ipopt": IPOPT_OPTIONS})
            self._ipopt = self._timed_build(make)
        return self._ipopt

    @property
    def newton(self) -> ca.Function:
        """CasADi's ``fast_newton`` rootfinder on ``G(w, p) = 0`` (sparse QR), built once.

        The reference for :attr:`newton_loop`, which takes the same iterates
        at less cost per step; ``solve(..., method="fast_newton")`` uses it.
        """
        if self._newton is None:
            self._newton = self._timed_build(lambda: ca.rootfinder(
                f"newton_{self.regime.name}", NEWTON_PLUGIN, {"x": self.w, "p": self.p, "g": self.g}, NEWTON_OPTIONS))
        return self._newton

    @property
    def newton_loop(self) -> Newton:
        """Newton's method on ``G(w, p) = 0`` with :data:`NEWTON_OPTIONS` (:class:`capstan_ocp.newton.Newton`),
        built once: the iterates of :attr:`newton`, one buffered CasADi call per part of a step."""
        if self._newton_loop is None:
            self._newton_loop = self._timed_build(lambda: Newton(
                self.w, self.p, self.g, NEWTON_OPTIONS["abstol"], NEWTON_OPTIONS["abstolStep"],
                NEWTON_OPTIONS["max_iter"]))
        return self._newton_loop

    @property
    def blocks(self) -> ca.Function:
        """``(w, p) -> (G, sign conditions, fl)``: this regime as a block of a larger NLP (the fit).

        The sign conditions are ``>= 0`` when satisfied, in the order of
        :attr:`sign_names` with :attr:`sign_sizes` entries each.
        """
        if self._blocks is None:
            self._blocks = self._timed_build(lambda: ca.Function(
                f"blocks_{self.regime.name}", [self.w, self.p],
                [self.g, self.signs, self.summary[self.summary_names.index("fl")]]))
        return self._blocks

    def sign_of(self, index: int) -> str:
        """The name of the sign condition at an index of the sign vector."""
        return self.sign_names[int(np.searchsorted(np.cumsum(self.sign_sizes), index, side="right"))]

    def solve(self, params: np.ndarray, w0: np.ndarray, method: str = "ipopt") -> tuple[np.ndarray, dict, dict]:
        """Solve from ``w0`` by IPOPT or Newton; raise ConvergenceError unless it succeeded.

        ``method`` is ``"ipopt"``, ``"newton"`` (:attr:`newton_loop`) or
        ``"fast_newton"`` (CasADi's rootfinder, :attr:`newton`: the same
        iterates, kept as the reference of the tests and the bench).

        Holds :data:`CASADI_LOCK` throughout (the solver call and its statistics).

        IPOPT succeeds with ``Solve_Succeeded``, or, since a regime is a square
        system with no objective (a feasible point is the solution), with
        ``Feasible_Point_Found`` or ``Solved_To_Acceptable_Level`` when the
        largest scaled equation residual is below :data:`RESIDUAL_TOL`. Newton
        succeeds when that residual is below RESIDUAL_TOL. A non-finite
        solution, or a residual above 1e-7 after success, raises too.

        Returns
        -------
        w : ndarray
            The solution, scaled as the unknowns.
        stats : dict
            ``status``, ``iterations``, ``residual`` (largest scaled equation
            residual) and ``method``.
        values : dict
            :meth:`evaluate` at the solution.
        """
        with CASADI_LOCK:
            return self._solve(params, w0, method)

    def _solve(self, params, w0, method):
        if method in ("newton", "fast_newton"):
            if method == "newton":
                newton = self.newton_loop
                w, values = newton.solve(w0, params, lambda w: self._finished(w, params))
                st = newton.stats
            else:  # CasADi's rootfinder: the same iterates (the reference of tests/test_newton.py and bench/)
                newton = self._evaluator("newton", self.newton)
                w, values = newton(w0, params), None
                st = newton.stats()
            values = self.evaluate(w, params) if values is None else values
            resid = float(values["residual"][0])
            stats = {"status": st.get("return_status", ""), "iterations": int(st.get("iter_count", -1)),
                     "residual": resid, "method": "newton"}
            if not np.all(np.isfinite(w)):  # (a NaN equation makes the residual NaN: residual_norm)
                raise ConvergenceError(f"{self.regime.name}: Newton stopped at a non-finite iterate "
                                       f"({stats['status']}, {stats['iterations']} iterations)")
            if not resid <= RESIDUAL_TOL:
                raise ConvergenceError(f"{self.regime.name}: Newton stopped with residual {resid:.2e} "
                                       f"({stats['status']}, {stats['iterations']} iterations)")
            return w, stats, values
        solver = self.ipopt
        if self.form.sign_conditions == "nlp":
            ns = self.signs.numel()
            lbg = np.zeros(self.n_eq + ns)
            ubg = np.concatenate([np.zeros(self.n_eq), np.full(ns, np.inf)])
        else:
            lbg = ubg = 0.0
        res = solver(x0=w0, p=params, lbg=lbg, ubg=ubg)
        st = solver.stats()
        w = np.asarray(res["x"]).ravel()
        values = self.evaluate(w, params)
        resid = float(values["residual"][0])
        stats = {"status": st["return_status"], "iterations": int(st.get("iter_count", -1)), "residual": resid,
                 "method": "ipopt"}
        finite = bool(np.all(np.isfinite(w)))
        square_ok = st["return_status"] in SQUARE_FEASIBLE and resid <= RESIDUAL_TOL and finite
        if not square_ok and (not st["success"] or st["return_status"] != "Solve_Succeeded"):
            raise ConvergenceError(
                f"{self.regime.name}: IPOPT returned {st['return_status']} after "
                f"{stats['iterations']} iterations (residual {resid:.2e})", last=w if finite else None, residual=resid
            )
        if not finite or resid > 1e-7:
            raise ConvergenceError(f"{self.regime.name}: residual {resid:.2e} after IPOPT reported success")
        return w, stats, values

    def _finished(self, w: np.ndarray, params: np.ndarray) -> tuple[dict, float]:
        """:meth:`evaluate` at ``w`` and its residual ``||G(w)||_inf`` (Newton's last check)."""
        values = self.evaluate(w, params)
        return values, float(values["residual"][0])

    def residual(self, w: np.ndarray, params: np.ndarray) -> float:
        """Largest scaled equation residual ``max |G(w, p)|``."""
        return float(self.evaluate(w, params)["residual"][0])

    def evaluate(self, w: np.ndarray, params: np.ndarray) -> Outputs:
        """Physical values of every output: a dict name -> 1-d ndarray (views of one array,
        :class:`Outputs`)."""
        flat = self._evaluator("outputs", self.outputs)(w, params)
        layout = self._layout
        if layout is None:
            layout = self._layout = OutputLayout(self.output_layout, {k: i for i, k in enumerate(self.param_names)},
                                                 self.regime)
        out = Outputs(zip(layout.names, layout.views(flat)))
        out.flat, out.layout = flat, layout
        return out

    def sensitivity(self, w: np.ndarray, params: np.ndarray) -> np.ndarray:
        """``d summary / d scene`` at a solution, by the implicit function theorem.

        With ``G(w, p) = 0`` square and ``G_w`` nonsingular, ``dw/dp = -G_w^-1 G_p``,
        so the summary quantities S (:data:`SUMMARY`) move as
        ``dS/dp = S_p - S_w G_w^-1 G_p``, one sparse solve with the factorised
        Jacobian (``S_w`` has few rows: it is the adjoint that is solved). The
        scales and the mesh widths are held fixed: the discrete solution does
        not depend on the scales, and its dependence on the widths is of the
        order of the discretisation error.

        Returns
        -------
        ndarray, shape (len(summary_names), len(scene_param_names(regime)))
            Against :data:`SCENE_PARAMS` on one cylinder, a route's scene parameters on a route
            (:func:`capstan_ocp.builder.scene_param_names`).
        """
        if self._sensitivity is None:
            def make():
                theta = ca.vertcat(*[self.p[self.param_names.index(k)] for k in scene_param_names(self.regime)])
                # p is a vector of symbols: its entries can be differentiated against one by one.
                return ca.Function("sens", [self.w, self.p],
                                   [ca.jacobian(self.g, self.w), ca.jacobian(self.g, theta),
                                    ca.jacobian(self.summary, self.w), ca.jacobian(self.summary, theta)])
            self._sensitivity = self._timed_build(make)
        with CASADI_LOCK:
            Gw, Gp, Sw, Sp = self._sensitivity(w, params)
            ls = ca.Linsol("ls", "qr", Gw.sparsity())
            adj = np.asarray(ls.solve(Gw, Sw.T, True))  # G_w^T lambda = S_w^T
        return np.asarray(Sp) - adj.T @ np.asarray(Gp)


def _summary(B: Builder, regime: Regime) -> dict:
    """The regime's scalar results as expressions (NaN where it has no such quantity).

    A half rod is mirrored: its contact ends at ``ell - s_b``, its wrap and
    contact length are twice those of the half arc, and its driving arm is the
    mirror image of the loaded one.
    """
    out, nan = B.out, ca.SX(np.nan)
    ell = B.P["ell"]
    arm0 = regime.phases[0].name
    arms = [p for p in regime.phases if not isinstance(p, Arc)]
    driving = arms[-1].name if not regime.half else arm0
    s = {"f0": B.f0, "fl": B.fl, "s_a": nan, "s_b": nan, "s_c": nan, "wrap": ca.SX(0)}
    s["L_loaded"], s["D_loaded"] = out[f"{arm0}.L"], out[f"{arm0}.Ldef"]
    s["L_driving"], s["D_driving"] = out[f"{driving}.L"], out[f"{driving}.Ldef"]
    if regime.contact == "point":
        s["s_a"] = ell / 2 if regime.half else out[f"{arm0}.L"]
        s["L_contact"] = s["D_contact"] = ca.SX(0)
    else:
        arc = next(p for p in regime.phases if isinstance(p, Arc)).name
        k = 2 if regime.half else 1
        s["s_b"] = out[f"{arc}.s0"]
        s["s_c"] = ell - s["s_b"] if regime.half else s["s_b"] + out[f"{arc}.L"]
        s["wrap"] = k * B.U.physical[f"{arc}.wrap"]
        s["L_contact"], s["D_contact"] = k * out[f"{arc}.L"], k * out[f"{arc}.Ldef"]
    return s


def _route_summary(B: Builder, regime: Regime) -> dict:
    """A route's scalar results: f0, fl, and per pulley i where its contact starts and ends along s
    (``s_start<i> = s_end<i>`` at a point contact) and its wrap angle; NaN and 0 where it is untouched."""
    out, nan = B.out, ca.SX(np.nan)
    s = {"f0": B.f0, "fl": B.fl}
    for i, kind in enumerate(regime.kinds):
        s[f"s_start{i}"] = s[f"s_end{i}"] = nan
        s[f"wrap{i}"] = ca.SX(0)
        if kind == "point":
            arm = regime.phases[regime.joints.index(regime.joint_of("point", i))].name  # the arm before it
            s[f"s_start{i}"] = s[f"s_end{i}"] = out[f"{arm}.s0"] + out[f"{arm}.L"]
        elif kind == "arc":
            s[f"s_start{i}"] = out[f"arc{i}.s0"]
            s[f"s_end{i}"] = out[f"arc{i}.s0"] + out[f"arc{i}.L"]
            s[f"wrap{i}"] = B.U.physical[f"arc{i}.wrap"]
    return s


def residual_norm(g):
    """The residual's norm ``||g||_inf``, and NaN where an entry of ``g`` is NaN.

    CasADi's ``norm_inf`` is a max by ``fmax``, which skips NaN entries: equations that evaluate
    to NaN at a finite iterate (a root of a negative number, say) would pass the residual test
    on their other entries. ``||g||_1 >= 0`` is false exactly when some entry is NaN (a sum
    of absolute values propagates NaN, and a comparison with NaN is false); otherwise the value
    is ``norm_inf(g)`` to the bit. (``x == x`` would not do: CasADi simplifies it to 1.)
    """
    return ca.if_else(ca.norm_1(g) >= 0, ca.norm_inf(g), float("nan"))


def assemble(regime: Regime, mesh: Mesh, form: Formulation = Formulation()) -> Problem:
    """Build the NLP of a regime on a mesh: phases, then joints, then ends.

    Pass 1 walks the phases along s: each is built by its builder, and the
    joint after it gets its angle (a preceding arc's end angle, the symmetry
    plane, or a new unknown), which is where the next arc starts. Pass 2 adds
    each joint's conditions, which need the phases on both sides.
    """
    t0 = time.perf_counter()
    B = Builder(regime, mesh, form)
    ends, alphas, lengths = [], [], []
    alpha = None
    s0 = ca.SX(0)
    n_phases = len(regime.phases)
    for ip, ph in enumerate(regime.phases):
        touches = (regime.joints[ip - 1].pulley if ip > 0 else None,
                   regime.joints[ip].pulley if ip < len(regime.joints) else None)
        view = PHASE_BUILDERS[type(ph)](B, ph, ip, touches, alpha_start=alpha)
        B.out[f"{ph.name}.s0"] = s0
        s0 = s0 + B.out[f"{ph.name}.L"]
        lengths.append(B.out[f"{ph.name}.L"])
        ends.append(view)
        if ip < len(regime.joints):
            alpha = joint_angle(B, regime.joints[ip], view[1], ph)
            alphas.append(alpha)
    for ij, joint in enumerate(regime.joints):
        right = ends[ij + 1][0] if ij + 1 < n_phases else None
        right_phase = regime.phases[ij + 1] if ij + 1 < n_phases else None
        build_joint(B, joint, alphas[ij], ends[ij][1], right, regime.phases[ij], right_phase)
    build_ends(B, ends[0][0], ends[-1][1], lengths)
    if regime.has_fl:
        # The driving end is pulled, as the loaded one is: a cable, a hand or a load cell pulls,
        # it does not push. Past the pole of the point branch the equations go on to fl < 0.
        B.sign("fl", B.fl / B.P["fs"])

    g = ca.vertcat(*B.eqs)
    w = B.U.flat
    if g.numel() != w.numel():
        raise AssertionError(f"{regime.name}: {g.numel()} equations for {w.numel()} unknowns")
    summary = _route_summary(B, regime) if regime.route else _summary(B, regime)
    summary_names = tuple(summary)
    sign_names = tuple(B.signs)
    signs = ca.vertcat(*[ca.vertcat(*B.signs[k]) for k in sign_names])
    sign_sizes = tuple(int(ca.vertcat(*B.signs[k]).numel()) for k in sign_names)
    outs = dict(B.U.physical)
    outs.update(B.out)
    outs.update({f"summary.{k}": summary[k] for k in summary_names})
    outs.update({f"margin.{k}": ca.mmin(ca.vertcat(*B.signs[k])) for k in sign_names})
    outs["residual"] = residual_norm(g)
    layout, parts, start = {}, [], 0
    for k, v in outs.items():
        v = ca.vec(ca.SX(v))
        layout[k] = (start, start + v.numel())
        start += v.numel()
        parts.append(v)
    p = B.params
    outputs = ca.Function(f"out_{regime.name}", [w, p], [ca.vertcat(*parts)])
    scales = ca.Function(f"scales_{regime.name}", [p], [B.U.scale_vector])
    return Problem(regime, mesh, form, B.U, w, p, g, signs, sign_names, outputs, layout, scales,
                   ca.vertcat(*[summary[k] for k in summary_names]), int(g.numel()), sign_sizes,
                   build_time=time.perf_counter() - t0, param_names=B.param_names, summary_names=summary_names)


@lru_cache(maxsize=None)
def _cached(regime_name: str, mesh: Mesh, form: Formulation) -> Problem:
    return assemble(REGIMES[regime_name], mesh, form)


@lru_cache(maxsize=None)
def _cached_route(regime: Regime, mesh: Mesh, form: Formulation) -> Problem:
    return assemble(regime, mesh, form)


def route_problem(regime: Regime, mesh: Mesh = Mesh(), free_f0: bool = False, extensible: bool = False,
                  sign_conditions: str = "margins") -> Problem:
    """The cached problem of a route's regime (:func:`capstan_ocp.regimes.route_regime`) on a mesh.

    The route's geometry (centres, radii, mu, sides, pull directions) is in the parameters, so
    one problem serves every route with the same contact kinds and frictions. ``sign_conditions``:
    see :class:`~capstan_ocp.builder.Formulation`.
    """
    with CASADI_LOCK:
        return _cached_route(regime, mesh, Formulation(bool(free_f0), bool(extensible), sign_conditions))


def problem(regime_name: str, mesh: Mesh = Mesh(), free_f0: bool = False, extensible: bool = False,
            sign_conditions: str = "margins") -> Problem:
    """The cached problem of a regime on a mesh: built on first use, then reused.

    Parameters
    ----------
    regime_name : str
        A key of :data:`capstan_ocp.regimes.REGIMES`.
    mesh : Mesh
    free_f0 : bool
        Build the transition problem (f0 unknown, curvature bound active).
    extensible : bool
        The extensible rod.
    sign_conditions : {"margins", "nlp"}
        See :class:`~capstan_ocp.builder.Formulation`.
    """
    # One cache key however the arguments are passed (lru_cache keys on the call's form).
    with CASADI_LOCK:  # CasADi's symbolic construction is not thread-safe either
        return _cached(regime_name, mesh, Formulation(bool(free_f0), bool(extensible), sign_conditions))
