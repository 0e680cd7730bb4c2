"""Friction (and bending stiffness) from measured forces: one NLP over every load.

Measured pairs (f0_i, fl_i) on one rod and cylinder are fitted by the model
(docs/model.md, "Sensitivities and fits"): each load's regime collocation
system ``G_i(w_i, p_i(mu)) = 0`` is a constraint block of a single IPOPT NLP,
the friction coefficient mu (and optionally xi) is shared, and the
objective is the sum of squared log residuals

    min_{mu, w_1..w_n}  sum_i (log fl_i(w_i) - log fl_i^measured)^2
    subject to  G_i(w_i, p_i(mu)) = 0,  S_i(w_i, p_i(mu)) >= 0,

where S_i are the regime's admissibility sign conditions (contact forces,
contact length, clearance, curvature bounds): IPOPT moves mu, and a load may
cross the transition force f0*. Each block is the one-pulley route's NLP
(:func:`capstan_ocp.assembler.route_problem` of ``Route.single(d, mu, phi)``), the one that
:func:`capstan_ocp.solve` solves: mu is its pulley's ``mu0``.

The start is ``mu0``, by default the median of the classic estimates, and at
it each load's admissible equilibrium as the model selects it (a sweep's, or
:func:`capstan_ocp.solve`'s where the sweep has none); every block of the NLP
starts from a converged, admissible solution with fl > 0, so no log residual
is evaluated at a meaningless start. A load with no admissible equilibrium at
the start is left out of the first round and taken in at the fitted mu; if no
load has one, larger and smaller starts are tried (:data:`START_LADDER`). At the
optimum each load's regime is checked against f0*(mu); a load whose regime
changed, or that was left out, is solved at the fitted mu and the fit is run
again, until the regimes settle.

The classic estimate is a poor start at high friction. On the arc branch the
rod's ratio lies far below ``exp(mu phi)``: at d = 5, mu = 2.5 and f0 = 0.01 the
contact wraps 2.23 rad, not pi, and fl/f0 = 33, not even ``exp(mu 2.23) = 264``.
The classic estimate there is 1.1 to 1.2. Before the joint NLP, a few
Gauss-Newton steps in mu (:func:`_approach`; not in a fit of xi as well), each
load re-solved warm along mu and its regime re-selected where its bound is
crossed, bring the start near the answer (from mu = 0.8 to the true 2.5 on
three point contacts at d = 5, IPOPT alone diverged). Large ratios put the KKT
error's rounding floor near IPOPT's ``tol`` (a fit at fl/f0 = 47 ends with a constraint violation of 1.9e-14
against ``tol = 1e-14``), and IPOPT then stops on a tiny step; such a stop is
taken as converged only at the floors of :data:`FLOORS` (:func:`_at_the_floor`).

The standard error is Gauss-Newton's, ``var(mu) = s^2 / (J^T J)`` with
``s^2 = sum r_i^2 / (n - p)`` for p fitted parameters and ``J_i = d r_i / d mu``
from the implicit function theorem on each load's converged system
(:meth:`capstan_ocp.Solution.sensitivities`).

The classic estimate ``ln(fl/f0) / phi`` of an ideal filament is reported
per load; it is biased wherever bending matters (below and near f0*).

The result, :class:`FitResult`, its refusal :class:`FitError` and its picture :func:`plot_fit` are
:mod:`capstan_ocp.fit_result`'s (importable from here as well).
"""
from __future__ import annotations

import math
import time
import warnings

import casadi as ca
import numpy as np

from .assembler import route_problem, serialized
from .errors import CapstanError, ConvergenceError
from .fit_result import FitError, FitResult, plot_fit
from .mesh import Mesh
from .cylinder_as_route import route_transition_of
from .regime_solve import DEFAULT_MESH
from .route_regime_solve import solve_route_regime
from .solution import Solution, margin_pulley, route_solution
from .routes import Route
from .scene import Scene
from .solver import solve
from .sweeps import sweep

__all__ = ["FitError", "FitResult", "fit_friction", "plot_fit", "MU_BOUNDS"]

#: The range the fitted friction is kept in: positive (the sliding arc needs mu > 0), and not absurd.
MU_BOUNDS = (1e-6, 10.0)

#: Sign conditions whose multipliers do not say that they bind. The clearance of the arm nodes
#: next to a tangent touch-down is zero to high order by construction, and IPOPT's barrier gives
#: it a multiplier (a fit of clean data at d = 50 was refused on it); the fitted solutions'
#: margins say whether it holds. (The one-pulley route's names: pulley 0's.)
DEGENERATE = ("clearance0",)

#: The bounds at which a load's regime changes: a point at its curvature bound, an arc of zero wrap.
REGIME_BOUNDS = ("curvature_a0", "wrap_arc0")


def _words(name: str) -> str:
    """A margin of the one-pulley route under the cylinder's name (``curvature_c0`` -> ``curvature_c``,
    ``wrap_arc0`` -> ``wrap``), as :attr:`capstan_ocp.Solution.margins` names it."""
    if margin_pulley(name) != 0:
        return name
    return {"wrap_arc0": "wrap", "p2_arc0": "p2"}.get(name, name[:-1])


def _route(scene: Scene) -> Route:
    """The one-pulley route of a scene: each load is solved on its NLP (the one driver's)."""
    return Route.single(scene.d, scene.mu, scene.phi)


def _warm(scene: Scene, kind: str, sol: Solution, mesh: Mesh) -> Solution:
    """One load's regime at the scene, warm from ``sol``: Newton's method, IPOPT where it fails
    (:func:`capstan_ocp.route_regime_solve.solve_route_regime`)."""
    args = (_route(scene), (kind,), scene.f0, scene.xi, scene.ell, mesh, scene.extensible)
    try:
        return solve_route_regime(*args, warm=sol, method="newton")
    except ConvergenceError:
        return solve_route_regime(*args, warm=sol, method="ipopt")


def _check_data(f0, fl):
    f0 = np.atleast_1d(np.asarray(f0, dtype=float))
    fl = np.atleast_1d(np.asarray(fl, dtype=float))
    if f0.ndim != 1 or fl.ndim != 1 or f0.shape != fl.shape:
        raise ValueError(f"f0 and fl must be 1-d sequences of the same length, got shapes {f0.shape} and {fl.shape}")
    if f0.size < 2:
        raise ValueError(f"at least 2 loads are needed to fit mu, got {f0.size}")
    for name, v in (("f0", f0), ("fl", fl)):
        if not np.all(np.isfinite(v)) or np.any(v <= 0):
            raise ValueError(f"{name} must be finite and > 0 at every load")
    low = np.flatnonzero(fl <= f0)
    if low.size:
        i = low[0]
        raise ValueError(f"fl must exceed f0 at every load: no mu >= 0 gives fl <= f0 "
                         f"(load {i}: fl/f0 = {fl[i] / f0[i]:.6g})")
    return f0, fl


def _regimes(f0: np.ndarray, scene: Scene, mesh: Mesh) -> tuple[list, float]:
    """Each load's regime from the transition force of the scene (point at or below f0*)."""
    star = route_transition_of(scene.key, mesh, "auto").f0  # transition_force's f0*
    return ["point" if f <= star else "arc" for f in f0], star


def _quietly(fn, *args, **kwargs):
    """``fn(...)`` with the solver's warnings (strain, multiple equilibria) held back: the fit's loads
    are trial solutions at a trial mu, not answers."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fn(*args, **kwargs)


def _selected(scene: Scene, mesh: Mesh, contact: str | None = None) -> tuple[Solution | None, str]:
    """The admissible equilibrium :func:`capstan_ocp.solve` selects at one load (in ``contact`` if
    given), on the one-pulley route's NLP, or None and the reason it gave."""
    try:
        sol = _quietly(solve, scene.f0, scene.d, scene.mu, scene.xi, scene.ell, phi=scene.phi,
                       extensible=scene.extensible, mesh=mesh, contact=contact, error=False)
    except CapstanError as exc:  # its first clause: the solver's detail after it is the solve's own business
        why = str(exc).splitlines()[0].split("; ")[0]
        return None, why if len(why) <= 240 else why[:237] + "..."
    return (sol, "") if sol.admissible and sol.w is not None else (None, "no admissible equilibrium")


def _start_loads(f0: np.ndarray, scene: Scene, mesh: Mesh) -> tuple[list, list]:
    """Each load's admissible equilibrium at the starting mu: a sweep's, else :func:`capstan_ocp.solve`'s.

    The regime of each load is the one the model selects there. A load with no admissible
    equilibrium at this mu is None (with the reason): the fit leaves it out of its first round,
    and takes it in once the fitted mu gives it one.
    """
    base = _quietly(sweep, f0, scene.d, scene.mu, scene.xi, scene.ell, phi=scene.phi, extensible=scene.extensible,
                    mesh=mesh, error=False)
    sols, reasons = [], []
    for f, s in zip(f0, base):
        s = s if s is not None and s.admissible and s.w is not None else None
        if s is not None:
            sols.append(s)
            reasons.append("")
        else:
            sol, why = _selected(scene.with_f0(float(f)), mesh)
            sols.append(sol)
            reasons.append(why)
    return sols, reasons


#: Factors on the starting mu tried, in turn, until enough loads have an admissible equilibrium: the
#: classic estimate is low on the arc branch (module docstring), so a larger value comes first.
START_LADDER = (1.0, 2.0, 0.5, 4.0, 0.25)


def _start(f0: np.ndarray, scene: Scene, mesh: Mesh, n_par: int, given: bool) -> tuple[Scene, list, list]:
    """The starting mu and each load's equilibrium there (:func:`_start_loads`).

    The first mu of :data:`START_LADDER` (only the given one, with ``mu0``) at which at least
    ``n_par`` loads have an admissible equilibrium; the fit's rounds take the others in.
    """
    tried = []
    for k in (1.0,) if given else START_LADDER:
        trial = scene.replace(mu=min(max(scene.mu * k, 1e-3), MU_BOUNDS[1]))
        sols, reasons = _start_loads(f0, trial, mesh)
        if sum(s is not None for s in sols) >= n_par:
            return trial, sols, reasons
        tried.append(trial.mu)
    i = next(i for i, s in enumerate(sols) if s is None)
    raise FitError(f"at no starting mu tried ({', '.join(f'{m:.4g}' for m in tried)}) do {n_par} of the loads "
                   f"have an admissible equilibrium (load {i}, f0={f0[i]:.6g}: {reasons[i]})")


#: Gauss-Newton steps in mu that bring the start near the answer before the joint NLP (:func:`_approach`),
#: and the largest factor by which one step may change mu.
APPROACH_STEPS, APPROACH_FACTOR = 8, 2.0


def _moved(scene: Scene, sol: Solution, mesh: Mesh) -> Solution | None:
    """One load's equilibrium at a nearby mu: warm in its regime, else (its regime's bound crossed)
    the model's own selection; None if neither gives an admissible one."""
    try:
        new = _warm(scene, sol.regime, sol, mesh)
        if new.admissible:
            return new
        crossed = set(new.violations()) & set(REGIME_BOUNDS)
    except ConvergenceError:
        return None
    return _selected(scene, mesh)[0] if crossed else None


def _approach(f0: np.ndarray, fl: np.ndarray, scene: Scene, guesses: list, mesh: Mesh) -> tuple[Scene, list]:
    """Continuation in mu from the start toward the least-squares mu, every load warm-started along mu.

    Gauss-Newton on the log residuals ``r_i(mu) = log(fl_i(mu) / fl_i)`` of the loads that
    have an equilibrium, with ``J_i = d log fl_i / d mu`` from each load's IFT sensitivity:

        mu <- mu - sum_i J_i r_i / sum_i J_i^2,

    the step limited to a factor :data:`APPROACH_FACTOR` in mu and halved until every load,
    warm-started from its solution at the previous mu, has an admissible equilibrium at the
    new one (a load whose regime's bound is crossed is re-selected). At most
    :data:`APPROACH_STEPS` steps, to a relative step of 1e-3: the joint NLP converges from
    there. The classic estimate at high friction is far from the answer (module docstring):
    from mu = 0.8 to the true 2.5 on three point contacts at d = 5, the NLP alone diverged.
    """
    idx = [i for i, g in enumerate(guesses) if g is not None]
    sols = {i: guesses[i] for i in idx}
    for _ in range(APPROACH_STEPS):
        r = np.array([math.log(sols[i].fl / fl[i]) for i in idx])
        J = np.array([sols[i].sensitivities()["fl"]["mu"] / sols[i].fl for i in idx])
        if not (np.all(np.isfinite(J)) and J @ J > 0):
            break
        mu = scene.mu
        target = float(np.clip(mu - (J @ r) / (J @ J), mu / APPROACH_FACTOR, mu * APPROACH_FACTOR))
        target = float(np.clip(target, MU_BOUNDS[0], MU_BOUNDS[1]))
        if abs(target - mu) < 1e-3 * mu:
            break  # near enough: the joint NLP converges from here
        for _halving in range(4):
            trial = scene.replace(mu=target)
            moved = {i: _moved(trial.with_f0(float(f0[i])), sols[i], mesh) for i in idx}
            if all(m is not None for m in moved.values()):
                break
            target = 0.5 * (mu + target)
        else:
            break  # no step that every load follows: the NLP starts from here
        scene, sols = trial, moved
    return scene, [sols.get(i) for i in range(len(f0))]


def _load_at(scene: Scene, kind: str, guess: Solution | None, mesh: Mesh) -> tuple[Solution | None, str]:
    """One load's admissible equilibrium in regime ``kind`` at the scene's mu, warm from ``guess`` if it
    is of that regime, else by the model's own selection (``kind`` first, then any regime)."""
    if guess is not None and guess.regime == kind:
        try:
            sol = _warm(scene, kind, guess, mesh)
            if sol.admissible:
                return sol, ""
        except ConvergenceError:
            pass
    sol, why = _selected(scene, mesh, kind)
    if sol is None:
        sol, why = _selected(scene, mesh)
    return sol, why


#: IPOPT's stopping tolerance of the fit (``tol``, on the overall KKT error) and the floors below
#: which a stop on a tiny step counts as converged: the primal infeasibility (the collocation
#: equations, scaled), the dual infeasibility and the barrier parameter of the last iterate.
FIT_TOL = 1e-14
FLOORS = {"inf_pr": 1e-11, "inf_du": 1e-10, "mu": 1e-9}


def _at_the_floor(stats: dict) -> bool:
    """Whether IPOPT's stop on a tiny step (``Search_Direction_Becomes_Too_Small``) is a converged fit.

    ``tol = 1e-14`` asks for an overall KKT error near the rounding floor of the
    stacked equations; with a few loads at large fl/f0 that floor is itself ~1e-14
    (a fit at mu = 2.5, fl/f0 = 47: objective 1e-23, dual infeasibility 3e-18,
    constraint violation 1.9e-14), IPOPT's steps shrink to ~1e-14 and it stops on the
    tiny step. That stop is convergence when the last iterate's primal and dual
    infeasibilities and its barrier parameter are all below :data:`FLOORS`.
    """
    it = stats.get("iterations") or {}
    if stats.get("return_status") != "Search_Direction_Becomes_Too_Small" or not it.get("inf_pr"):
        return False
    return all(float(it[k][-1]) <= v for k, v in FLOORS.items())


def _kkt_line(stats: dict) -> str:
    it = stats.get("iterations") or {}
    if not it.get("inf_pr"):
        return "no iterate"
    return ", ".join(f"{k} {float(it[k][-1]):.1e}" for k in FLOORS)


def _stacked_nlp(sols: list, fl: np.ndarray, fit_xi: bool, xi_scale: float):
    """The fit's NLP: shared (mu, xi), each load's square system and sign conditions, log residuals."""
    theta = ca.MX.sym("theta", 2 if fit_xi else 1)
    mu = theta[0]
    xi = theta[1] * xi_scale if fit_xi else None
    ws, g, s, obj, x0, fls, probs = [], [], [], 0, [], [], []
    for i, sol in enumerate(sols):
        prob = route_problem(sol.nlp_regime, sol.mesh, False, sol.extensible)
        w = ca.MX.sym(f"w{i}", prob.n_eq)
        p = ca.MX(sol.params)
        parts = [p[k] for k in range(p.numel())]
        parts[prob.param_names.index("mu0")] = mu
        if fit_xi:
            parts[prob.param_names.index("xi")] = xi
        gi, si, fli = prob.blocks(w, ca.vertcat(*parts))
        probs.append(prob)
        ws.append(w)
        g.append(gi)
        s.append(si)
        fls.append(fli)
        obj = obj + (ca.log(fli) - math.log(fl[i])) ** 2
        x0.append(sol.w)
    x = ca.vertcat(theta, *ws)
    G, S = ca.vertcat(*g), ca.vertcat(*s)
    nlp = {"x": x, "f": obj, "g": ca.vertcat(G, S)}
    # Every round starts from converged, admissible solutions of each load: a small initial barrier
    # parameter keeps IPOPT from pushing the sign conditions' slacks far off that start (with the
    # default 0.1, a fit of mu and xi took 114 diverging iterations and 100 s instead of 27 and 2 s).
    opts = {"print_time": False, "show_eval_warnings": False, "ipopt": {"print_level": 0, "sb": "yes", "tol": FIT_TOL, "constr_viol_tol": 1e-11,
                                           "max_iter": 200, "nlp_scaling_method": "none", "mu_init": 1e-6,
                                           "mumps_pivot_order": 0, "mumps_permuting_scaling": 0, "mumps_scaling": 0}}
    solver = ca.nlpsol("fit", "ipopt", nlp, opts)
    lbg = np.concatenate([np.zeros(G.numel()), np.zeros(S.numel())])
    ubg = np.concatenate([np.zeros(G.numel()), np.full(S.numel(), np.inf)])
    offsets = np.cumsum([theta.numel()] + [w.numel() for w in ws])
    sign_starts = G.numel() + np.cumsum([0] + [q.signs.numel() for q in probs])
    return solver, lbg, ubg, np.concatenate(x0), offsets, probs, sign_starts


@serialized
def fit_friction(f0, fl, d: float, *, xi: float = 1.0 / 12.0, ell: float = 40.0, phi: float = math.pi,
                 extensible: bool = False, mu0: float | None = None, fit_xi: bool = False,
                 mesh: Mesh = DEFAULT_MESH, max_rounds: int = 5) -> FitResult:
    """Fit the friction coefficient mu (and optionally xi) to measured loads.

    Parameters
    ----------
    f0, fl : array_like, shape (n,)
        Measured loading and driving forces in units of EA (n >= 2, fl > f0 > 0).
    d : float
        Cylinder diameter over rod thickness.
    xi : float, optional
        Bending stiffness ``I/(A H^2)`` (the starting value if ``fit_xi``).
    ell, phi, extensible
        The rod length, the angle between the load lines and the rod model (see :func:`capstan_ocp.solve`).
    mu0 : float, optional
        Starting friction; default the median of the classic estimates ``ln(fl/f0)/phi``.
    fit_xi : bool, optional
        Fit xi as well (two parameters; needs loads on both sides of f0* to be well determined).
    mesh : Mesh, optional
    max_rounds : int, optional
        Fits run, at most, until every load's regime agrees with f0* at the fitted parameters.

    Returns
    -------
    FitResult

    Raises
    ------
    ValueError
        On bad data: forces not finite or not positive, mismatched lengths,
        fewer than 2 loads, or ``fl <= f0`` at a load (no mu >= 0 gives it).
    FitError
        If no mu explains the data, with the reason: the fitted mu ends on a
        bound of :data:`MU_BOUNDS` (ratios that no friction in range gives), or
        on an admissibility bound other than a regime change (the data ask for
        what no admissible equilibrium gives); a load has no admissible
        equilibrium at the mu the other loads give, or none at any starting mu
        tried; or the regimes do not settle.
    ConvergenceError
        If IPOPT fails (its status and the last iterate's KKT errors are named).

    Notes
    -----
    Data that no single mu reproduces exactly (scatter, or a model that is not
    the experiment's) are fitted in least squares and returned: ``residuals``
    and ``se`` say how well. Only mu's own bounds, the
    admissibility of the equilibria and the existence of one at each load make
    a :class:`FitError`.
    """
    t0 = time.perf_counter()
    f0, fl = _check_data(f0, fl)
    if mu0 is not None and not mu0 > 0:
        raise ValueError(f"mu0 must be > 0, got {mu0}")
    classic = np.log(fl / f0) / phi
    mu = float(np.median(classic)) if mu0 is None else float(mu0)
    scene = Scene(float(f0[0]), d, min(max(mu, 1e-3), MU_BOUNDS[1]), xi, ell, phi, extensible)  # validates the scene
    n_par = 2 if fit_xi else 1
    scene, guesses, reasons = _start(f0, scene, mesh, n_par, mu0 is not None)
    if not fit_xi:
        scene, guesses = _approach(f0, fl, scene, guesses, mesh)
    total_iter, switched = 0, set()
    for rnd in range(1, max_rounds + 1):
        idx = [i for i, g in enumerate(guesses) if g is not None]
        sols = [guesses[i] for i in idx]
        solver, lbg, ubg, x0, off, probs, sign_starts = _stacked_nlp(sols, fl[idx], fit_xi, scene.xi)
        theta0 = [scene.mu, 1.0] if fit_xi else [scene.mu]
        lbx = np.full(x0.size + len(theta0), -np.inf)
        ubx = np.full_like(lbx, np.inf)
        lbx[0], ubx[0] = MU_BOUNDS
        if fit_xi:
            lbx[1], ubx[1] = 1e-3, 1e3
        res = solver(x0=np.concatenate([theta0, x0]), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        st = solver.stats()
        total_iter += int(st.get("iter_count", 0))
        converged = st["return_status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level") or _at_the_floor(st)
        g = np.asarray(res["g"]).ravel()
        infeasibility = float(np.max(np.maximum(lbg - g, 0) + np.maximum(g - ubg, 0), initial=0.0))
        # A tiny search direction at a feasible point above the floors may be a stationary point on a
        # bound: the active-set check below names the bound (or, if none binds, it is a failure after all).
        stalled = (not converged and st["return_status"] == "Search_Direction_Becomes_Too_Small"
                   and infeasibility < 1e-9)
        if not (converged or stalled):
            raise ConvergenceError(f"fit: IPOPT returned {st['return_status']} after {st.get('iter_count')} "
                                   f"iterations, {_kkt_line(st)}")
        x = np.asarray(res["x"]).ravel()
        theta = x[:len(theta0)]
        for bound, side in zip(MU_BOUNDS, ("lower", "upper")):
            if abs(theta[0] / bound - 1) < 1e-6:
                raise FitError(f"the fitted mu ends on its {side} bound {bound:g}: no mu in {MU_BOUNDS} "
                               f"reproduces these ratios (median fl/f0 = {np.median(fl / f0):.6g})")
        scene = scene.replace(mu=float(theta[0]), xi=float(theta[1] * scene.xi) if fit_xi else scene.xi)
        # Each fitted load's solution at the fitted parameters, from the NLP's own unknowns.
        fitted = {}
        for k, (i, sol, prob) in enumerate(zip(idx, sols, probs)):
            params = sol.params.copy()
            params[prob.param_names.index("mu0")] = scene.mu
            params[prob.param_names.index("xi")] = scene.xi
            w = x[off[k]:off[k + 1]]
            values = prob.evaluate(w, params)
            fitted[i] = route_solution(_route(scene), prob, w, params, sol.sigma, sol.widths, values,
                                       {"status": st["return_status"], "iterations": 0, "method": "fit",
                                        "residual": float(values["residual"][0])}, scene.xi, scene.ell,
                                       scene.extensible, sol.cut)
        # Sign conditions that bind at the optimum: a nonzero multiplier.
        lam = np.abs(np.asarray(res["lam_g"]).ravel())
        tol = 1e-8 * max(1.0, float(np.max(lam[:sign_starts[0]], initial=0.0)))
        active = [(idx[k], probs[k].sign_of(j - sign_starts[k]))
                  for k in range(len(sols)) for j in np.flatnonzero(lam[sign_starts[k]:sign_starts[k + 1]] > tol)
                  + sign_starts[k]]
        wanted, star = _regimes(f0, scene, mesh)
        for i, name in active:
            # A point load held at its curvature bound, or an arc held at zero length, wants the
            # other regime (the fit moved f0* past it): try it once.
            if name in REGIME_BOUNDS and i not in switched:
                wanted[i] = "arc" if fitted[i].regime == "point" else "point"
                switched.add(i)
        other = [(i, k) for i, k in active if k not in REGIME_BOUNDS + DEGENERATE]
        if other:
            i, k = other[0]
            raise FitError(f"the fit ends on the admissibility bound {_words(k)} of load {i} (f0={f0[i]:.6g}, "
                           f"fl/f0={fl[i] / f0[i]:.6g}): no admissible equilibrium reproduces these forces")
        settled = len(idx) == len(f0) and all(fitted[i].regime == wanted[i] for i in idx)
        if settled:
            if stalled:
                raise ConvergenceError(f"fit: IPOPT returned {st['return_status']} with no sign condition binding, "
                                       f"{_kkt_line(st)}")
            guesses = [fitted[i] for i in range(len(f0))]
            break
        # Loads that crossed f0* (or were left out): each solved at the fitted mu in the regime f0* gives
        # there, by the model's own selection if the warm start does not hold, and the fit run again.
        left_out, guesses, reasons = set(range(len(f0))) - set(idx), [], []
        for i in range(len(f0)):
            if i in fitted and fitted[i].regime == wanted[i]:
                sol, why = fitted[i], ""
            elif i in fitted:
                sol, why = _load_at(scene.with_f0(float(f0[i])), wanted[i], fitted[i], mesh)
            else:  # left out so far: the model's own selection at the fitted mu
                sol, why = _selected(scene.with_f0(float(f0[i])), mesh)
            if sol is None and i in left_out:
                raise FitError(f"load {i} (f0={f0[i]:.6g}, fl/f0={fl[i] / f0[i]:.6g}) has no admissible equilibrium "
                               f"at the mu = {scene.mu:.6g} that the other loads give ({why}): no mu explains "
                               f"every load")
            guesses.append(sol)
            reasons.append(why)
        if len([g for g in guesses if g is not None]) < n_par:
            i = next(i for i, g in enumerate(guesses) if g is None)
            raise FitError(f"at the fitted mu = {scene.mu:.6g} load {i} (f0={f0[i]:.6g}) has no admissible "
                           f"equilibrium in either regime ({reasons[i]})")
    else:
        raise FitError(f"the loads' regimes did not settle in {max_rounds} rounds (last f0* = {star:.6g})")
    # Gauss-Newton standard errors from the IFT sensitivities of each load at the optimum.
    sols = [_warm(scene.with_f0(float(f)), s.regime, s, mesh) for f, s in zip(f0, guesses)]
    bad = [(i, [_words(k) for k in s.violations()]) for i, s in enumerate(sols) if not s.admissible]
    if bad:  # every margin, the NLP's left-out ones too, holds at a fit that is returned
        i, v = bad[0]
        raise FitError(f"at the fitted mu = {scene.mu:.6g} load {i} (f0={f0[i]:.6g}) violates {', '.join(v)}: "
                       f"no admissible equilibrium reproduces these forces")
    fl_model = np.array([s.fl for s in sols])
    r = np.log(fl_model / fl)
    names = ["mu", "xi"] if fit_xi else ["mu"]
    J = np.array([[s.sensitivities()["fl"][k] / s.fl for k in names] for s in sols])
    dof = max(len(f0) - len(names), 1)
    cov = (r @ r / dof) * np.linalg.inv(J.T @ J)
    return FitResult(mu=scene.mu, se=float(math.sqrt(cov[0, 0])), xi=scene.xi,
                     se_xi=float(math.sqrt(cov[1, 1])) if fit_xi else None, cov=cov, f0=f0, fl=fl,
                     fl_model=fl_model, residuals=r, regimes=[s.regime for s in sols], mu_classic=classic,
                     f0_star=star, status=st["return_status"], iterations=int(st.get("iter_count", 0)), rounds=rnd,
                     scene=scene.with_f0(float(f0[0])), stats={"wall_time": time.perf_counter() - t0,
                                                               "iterations_total": total_iter})
