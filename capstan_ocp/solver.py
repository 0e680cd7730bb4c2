"""Solving a regime, locating the transition force, and selecting the regime.

The regime selector works in one call at any load: the transition force f0*
of the scene is computed directly (one augmented NLP, cached per scene), the
regime on the load's side of f0* is solved first, and its admissibility
margins are checked; if they fail, the other regime is tried. A solution is
returned only if IPOPT succeeded and every margin holds.

If the cold start of the regime on the load's side of f0* fails to converge,
that regime's branch is followed from its solution at f0* to the load
(:func:`continue_from_transition`); what it reaches is judged by the margins
as any other solution. That is a way to reach a hard load, not the regime
selection, which stays direct.
"""
from __future__ import annotations

import time
from functools import lru_cache

import numpy as np

from .assembler import Mesh, Problem, problem
from .collocation import graded_widths, nodes
from .errors import CapstanError, ConvergenceError, NoEquilibriumError
from .guess import cold_guess
from .regimes import Arc, Arm, Regime, regime_for
from .scene import Scene
from .solution import Solution, margins_of, profile_of

__all__ = ["solve", "solve_regime", "transition_force", "estimate_error", "continue_from_transition",
           "arc_at_transition", "DEFAULT_MESH"]

DEFAULT_MESH = Mesh()


def _scales(scene: Scene) -> dict:
    """The NLP's scalar parameters: the scene, and the scales of the unknowns (forces by f0)."""
    fs = scene.f0
    return {"f0": scene.f0, "R": scene.R, "mu": scene.mu, "xi": scene.xi, "ell": scene.ell,
            "fs": fs, "ks": max(1.0 / scene.R, np.sqrt(2 * fs / scene.xi)), "ls": scene.ell / 2}


def _widths(regime: Regime, mesh: Mesh, scene: Scene, values: dict) -> list[np.ndarray]:
    """Mesh widths per phase, graded toward the contact ends.

    A free arm varies over the elastica length ``sqrt(xi / F)`` next to the
    cylinder; the frictional arc has a touch-down layer of width ``mu / 2``.
    The smallest interval is a fraction of that length (the NLP is the same
    for any widths: they are parameters).
    """
    out = []
    for ph in regime.phases:
        L = max(float(np.ravel(values[f"{ph.name}.L"])[0]), 1e-3)
        if isinstance(ph, Arm):
            F = scene.f0 if ph.force == "f0" else float(np.ravel(values["fl"])[0])
            lam = np.sqrt(scene.xi / max(F, 1e-300))
            toward = "end" if ph.force == "f0" else "start"
            out.append(graded_widths(mesh.arm, 0.5 * lam / L, toward))
        elif ph.friction:
            out.append(graded_widths(mesh.arc, 0.1 * scene.mu / L, "start"))
        else:
            out.append(graded_widths(mesh.arc, 1.0, "start"))
    return out


def _unknowns(prob: Problem, values: dict, sc: dict) -> np.ndarray:
    """Scaled unknown vector from physical values keyed as Problem.evaluate returns them."""
    fs, ks, ls, lnom = sc["fs"], sc["ks"], sc["ls"], sc["ell"] / 2
    v = {"f0": np.ravel(values["f0"])[0] / fs, "fl": np.ravel(values["fl"])[0] / fs}
    for ph in prob.regime.phases:
        n = ph.name
        if isinstance(ph, Arm):
            v[f"{n}.Z"] = np.vstack([values[f"{n}.x"] / ls, values[f"{n}.y"] / ls, values[f"{n}.th"],
                                     values[f"{n}.kappa"] / ks])
            v[f"{n}.L"] = np.ravel(values[f"{n}.L"])[0] / lnom
        else:
            v[f"{n}.wrap"] = np.ravel(values[f"{n}.wrap"])[0]
            v[f"{n}.n1"] = values[f"{n}.n1"] / fs
            v[f"{n}.p2"] = values[f"{n}.p2"] / fs
    for j in prob.regime.joints:
        v[f"{j.name}.alpha"] = np.ravel(values[f"{j.name}.alpha"])[0]
        v[f"{j.name}.lam"] = np.ravel(values[f"{j.name}.lambda2"])[0] / fs
    return prob.unknowns.pack(v)


def _resample(regime: Regime, values: dict, sigma_from: list, sigma_to: list) -> dict:
    """Carry a solution's phase profiles to other node coordinates (same regime)."""
    out = dict(values)
    for ph, sf, st in zip(regime.phases, sigma_from, sigma_to):
        keys = ("x", "y", "th", "kappa") if isinstance(ph, Arm) else ("n1", "p2")
        for k in keys:
            out[f"{ph.name}.{k}"] = np.interp(st, sf, values[f"{ph.name}.{k}"])
    return out


def _guess_values(regime: Regime, mesh: Mesh, scene: Scene, guess: Solution | None):
    """Physical starting values and the mesh widths built from them."""
    if guess is not None and guess.regime_name == regime.name:
        values = dict(guess.values)
        values["f0"] = np.array([scene.f0])
        # Scale the forces to the new load: the profile shapes are nearly self-similar.
        k = scene.f0 / guess.f0
        for key in list(values):
            if key.endswith((".n1", ".p2", ".n2", ".lambda2")) or key == "fl":
                values[key] = np.asarray(values[key]) * k
        widths = _widths(regime, mesh, scene, values)
        sigma = [nodes(w, mesh.degree) for w in widths]
        return _resample(regime, values, guess.sigma, sigma), widths, sigma
    # Cold start: guess lengths on a uniform mesh, then grade and evaluate the guess there.
    uniform = [np.full(mesh.intervals(p), 1.0 / mesh.intervals(p)) for p in regime.phases]
    sigma = [nodes(w, mesh.degree) for w in uniform]
    values = cold_guess(regime, scene, sigma)
    widths = _widths(regime, mesh, scene, values)
    sigma = [nodes(w, mesh.degree) for w in widths]
    return cold_guess(regime, scene, sigma), widths, sigma


def _finish(prob: Problem, scene: Scene, w: np.ndarray, params: np.ndarray, sigma: list, stats: dict) -> Solution:
    regime = prob.regime
    values = prob.evaluate(w, params)
    if prob.free_f0:
        scene = scene.with_f0(float(values["f0"][0]))
    half = profile_of(regime, scene, values, sigma, prob.mesh.degree)
    margins = margins_of(regime, scene, values, half)
    prof = half.mirrored(scene.ell) if regime.half else half
    f0 = float(values["f0"][0])
    fl = float(values["fl"][0])
    j = {jt.name: jt for jt in regime.joints}
    alpha = {k: float(values[f"{k}.alpha"][0]) for k in j}
    lambdas = {k: float(values[f"{k}.lambda2"][0]) for k, jt in j.items() if jt.force == "free"}
    s_a = s_b = s_c = None
    wrap = 0.0
    ell = scene.ell
    if regime.contact == "point":
        s_a = float(values[f"{regime.phases[0].name}.L"][0])
        if regime.half:
            s_a = ell / 2
            lambdas["a"] = 2 * f0  # the two mirrored halves each pull with f0 (vertical)
    else:
        arc = next(p for p in regime.phases if isinstance(p, Arc))
        s_b = float(values[f"{arc.name}.s0"][0])
        arc_len = float(values[f"{arc.name}.L"][0])
        wrap = float(values[f"{arc.name}.wrap"][0])
        if regime.half:
            s_c, wrap = ell - s_b, 2 * wrap
            lambdas["c"] = lambdas["b"]
            alpha["c"] = np.pi - alpha["b"]
            alpha.pop("top", None)
        else:
            s_c = s_b + arc_len
    stats = dict(stats, unknowns=prob.n_eq, mesh=prob.mesh, build_time=prob.build_time, free_f0=prob.free_f0)
    return Solution(regime=regime.contact, regime_name=regime.name, scene=scene, f0=f0, fl=fl,
                    s_a=s_a, s_b=s_b, s_c=s_c, wrap=wrap, alpha=alpha, lambdas=lambdas, profile=prof,
                    margins=margins, stats=stats, values=values, sigma=sigma)


def solve_regime(scene: Scene, contact: str, *, mesh: Mesh = DEFAULT_MESH, guess: Solution | None = None,
                 free_f0: bool = False, error: bool = False) -> Solution:
    """Solve one contact regime; the result may be inadmissible (check ``.admissible``).

    Parameters
    ----------
    scene : Scene
    contact : {"point", "arc"}
    mesh : Mesh, optional
    guess : Solution, optional
        A solution of the same regime to start from (warm start); otherwise
        the elastica-tail profile of :mod:`capstan_ocp.guess`.
    free_f0 : bool, optional
        Solve the transition problem instead: f0 unknown and the curvature
        bound active (point regime only); ``scene.f0`` is the starting guess.
    error : bool, optional
        Also estimate the error (:func:`estimate_error`).

    Raises
    ------
    ConvergenceError
        If IPOPT does not report success.
    """
    regime = regime_for(contact, scene.static)
    prob = problem(regime.name, mesh, free_f0)
    t0 = time.perf_counter()
    values, widths, sigma = _guess_values(regime, mesh, scene, guess)
    sc = _scales(scene)
    params = prob.parameters(sc, widths)
    t1 = time.perf_counter()
    w, stats = prob.solve(params, _unknowns(prob, values, sc))
    stats["solve_time"] = time.perf_counter() - t1
    sol = _finish(prob, scene, w, params, sigma, stats)
    sol.stats["wall_time"] = time.perf_counter() - t0
    if error:
        estimate_error(sol)
    return sol


def _differences(sol: Solution, other: Solution) -> dict:
    """Relative differences of fl/f0 (or f0*) and the contact arclengths; absolute of the wrap."""
    out = {"ratio": abs(sol.ratio / other.ratio - 1)}
    if sol.stats.get("free_f0"):
        out["f0"] = abs(sol.f0 / other.f0 - 1)
    for k in ("s_a", "s_b", "s_c"):
        a, b = getattr(sol, k), getattr(other, k)
        if a is not None and b is not None:
            out[k] = abs(a - b) / a
    if sol.regime == "arc":
        out["wrap"] = abs(sol.wrap - other.wrap)
    return out


def estimate_error(sol: Solution) -> dict:
    """Estimate the error of a solution by a second solve on the nested coarser mesh.

    The same regime is solved again, warm-started from ``sol``, on the mesh
    with every other knot (:meth:`Mesh.coarsened`); the estimate is the
    difference of the two:

        error[q] = |q(M) / q(M/2) - 1|  for q = fl/f0 (and f0* for the transition),
        error[s] = |s(M) - s(M/2)| / s(M)  for the contact arclengths s_a, s_b, s_c,
        error["wrap"] = |wrap(M) - wrap(M/2)|  (radians).

    Radau IIA of degree K converges as h^(2K-1) at the knots, so once the
    meshes resolve the solution this difference is about 2^(2K-1) times the
    error of ``sol`` itself: a conservative bound, not an estimate of the
    digits of ``sol``. (If the coarse solve fails, the refined mesh is used
    and the difference is then an estimate of the error of ``sol``.) Both
    solves also carry round-off of about 1e-12 (tests/test_stiff_scenes.py).

    The result is stored in ``sol.error``, and the time it took in
    ``sol.stats["error_time"]``.
    """
    t0 = time.perf_counter()
    mesh = sol.stats["mesh"]
    kind = sol.regime
    other, note = None, ""
    for m in ((mesh.coarsened(), mesh.refined()) if min(mesh.arm, mesh.arc) >= 2 else (mesh.refined(),)):
        try:
            other = solve_regime(sol.scene, kind, mesh=m, guess=sol, free_f0=bool(sol.stats.get("free_f0")))
            note = f"compared with {m}"
            break
        except CapstanError as exc:
            note = f"{m}: {exc}"
    sol.error = _differences(sol, other) if other is not None else {"ratio": np.inf}
    sol.stats["error_time"] = time.perf_counter() - t0
    sol.stats["error_method"] = note
    return sol.error


@lru_cache(maxsize=256)
def _transition(d: float, mu: float, xi: float, ell: float, mesh: Mesh) -> Solution:
    R = 0.5 * (1 + d)
    f_guess = xi / (2 * R * R)  # long-arm static value (FORMULATION.md)
    scene = Scene(f_guess, d, mu, xi, ell)
    return solve_regime(scene, "point", mesh=mesh, free_f0=True)


def transition_force(d: float, mu: float, xi: float = 1.0 / 12.0, ell: float = 40.0, *,
                     mesh: Mesh = DEFAULT_MESH, full_output: bool = False):
    """The load f0* at which a point contact turns into an extended arc.

    Computed directly as one augmented problem: the point regime with f0 as an
    unknown and the curvature bound at the contact active,

        kappa(a-) = -1/R,

    which is also where the arc regime's contact length reaches zero.

    Parameters
    ----------
    d, mu, xi, ell : float
        The scene (see :class:`Scene`).
    mesh : Mesh, optional
    full_output : bool, optional
        Also return the point solution at f0*, with its error estimate
        (``error["f0"]`` is that of f0* itself, relative; see :func:`estimate_error`).

    Returns
    -------
    f0_star : float
    solution : Solution
        Only if ``full_output``.

    Raises
    ------
    ValueError
        On a bad parameter.
    CapstanError
        If the augmented problem does not converge or its solution is inadmissible.
    """
    Scene(1.0, d, mu, xi, ell)  # validate the parameters
    sol = _transition(float(d), float(mu), float(xi), float(ell), mesh)
    bad = [k for k in sol.violations() if k != "curvature_a"]
    if bad:
        raise NoEquilibriumError(f"the point regime at f0*={sol.f0:.6g} violates {', '.join(bad)}")
    if full_output and sol.error is None:
        estimate_error(sol)  # once: the solution is cached with its estimate
    return (sol.f0, sol) if full_output else sol.f0


def solve(f0: float, d: float, mu: float, xi: float = 1.0 / 12.0, ell: float = 40.0, *,
          mesh: Mesh = DEFAULT_MESH, guess: Solution | None = None, contact: str | None = None,
          error: bool = True, tol: float | None = None) -> Solution:
    """The admissible equilibrium of an elastica wrapped on a cylinder at one load.

    Solves Section 4 of Grandgeorge, Sano & Reis (2022): an inextensible planar
    rod of bending stiffness ``xi`` (units: H, EA) hangs over a cylinder whose
    contact circle has radius ``R = (1 + d)/2``, with a vertical load f0 at
    ``s = 0`` and, at ``s = ell``, the vertical driving force fl that keeps
    ``y(ell) = y(0)`` while the rod slides (``mu > 0``); ``mu = 0`` is the
    static scene ``fl = f0``, solved on half a rod. The contact is a single
    point below the transition force f0* and an arc above it.

    Parameters
    ----------
    f0 : float
        Loading force, ``f0 > 0``.
    d : float
        Cylinder diameter over rod thickness, ``d > 0``.
    mu : float
        Friction coefficient, ``mu >= 0``.
    xi : float, optional
        Bending stiffness ``I / (A H^2)``, ``xi > 0`` (default 1/12, a rectangle).
    ell : float, optional
        Rod length, ``ell > pi (1 + d) / 2`` (default 40).
    mesh : Mesh, optional
        Intervals per phase and collocation degree (ignored with ``tol``).
    guess : Solution, optional
        A neighbouring solution to warm-start from.
    contact : {"point", "arc"}, optional
        Force one regime instead of selecting it; its admissibility is still checked.
    error : bool, optional
        Estimate the error (default): ``sol.error`` from a second solve on the
        nested coarser mesh (:func:`estimate_error`). ``False`` skips it.
    tol : float, optional
        Accuracy wanted in fl/f0 and the contact arclengths (relative), in
        (0, 1): the mesh is refined from 4 + 8 intervals, every interval split
        in two each time, until the difference between two successive meshes
        is below tol; ``sol.error`` is that difference.

    Returns
    -------
    Solution
        With ``regime``, ``fl``, ``ratio``, contact geometry ``s_a`` or
        ``s_b, s_c, wrap``, concentrated forces, the ``profile``, the
        admissibility ``margins``, ``error`` and ``stats``.

    Raises
    ------
    ValueError
        On a parameter outside its range.
    NoEquilibriumError
        If a regime converged but none is admissible at this load.
    ConvergenceError
        If no regime converged (IPOPT failed on each), or ``tol`` is not reached.

    Examples
    --------
    >>> import capstan_ocp as co
    >>> sol = co.solve(0.02, 5.0, 0.35)
    >>> sol.regime, round(sol.s_b, 2), round(sol.s_c, 2)
    ('arc', 17.4, 23.52)
    """
    scene = Scene(f0, d, mu, xi, ell)
    if tol is not None:
        tol = float(tol)
        if not 0 < tol < 1:
            raise ValueError(f"tol must be in (0, 1), got {tol}")
    if contact is not None:
        order = [contact]
    else:
        try:
            f_star = transition_force(d, mu, xi, ell, mesh=DEFAULT_MESH)
            order = ["point", "arc"] if scene.f0 <= f_star else ["arc", "point"]
        except CapstanError:
            order = ["point", "arc"]
    reasons, converged = [], False
    for kind in order:
        g = guess if (guess is not None and guess.regime == kind) else None
        try:
            try:
                sol = _refine_to(scene, kind, tol, g, mesh.degree) if tol is not None else \
                    solve_regime(scene, kind, mesh=mesh, guess=g, error=error)
            except ConvergenceError:
                if kind != order[0]:
                    raise
                # A cold start can miss a far-off point of the branch (e.g. beyond the point
                # branch's edge, where fl < 0): reach the load along the branch, from f0*. Only
                # for the regime on the load's side of f0*: the other one is inadmissible there.
                g = continue_from_transition(scene, kind, mesh if tol is None else DEFAULT_MESH)
                sol = _refine_to(scene, kind, tol, g, mesh.degree) if tol is not None else \
                    solve_regime(scene, kind, mesh=mesh, guess=g, error=error)
        except CapstanError as exc:
            reasons.append(f"{kind}: {exc}")
            continue
        converged = True
        if sol.admissible:
            return sol
        reasons.append(f"{kind}: violates " + ", ".join(f"{k}={sol.margins[k]:.3g}" for k in sol.violations()))
    where = f"at f0={scene.f0:.6g} (d={scene.d:g}, mu={scene.mu:g}): " + "; ".join(reasons)
    # Inadmissible solutions prove there is no equilibrium of this model; failed solves do not.
    raise (NoEquilibriumError("no admissible equilibrium " + where) if converged
           else ConvergenceError("no regime converged " + where))


def arc_at_transition(point: Solution) -> Solution:
    """The arc of zero length at f0*, built from the point solution there (a starting guess).

    At f0* the point contact has ``kappa(a-) = -1/R``: it is the arc regime
    with ``b = c = a``, ``n(b+) = n(a-)`` (so ``lambda_b = 0``) and
    ``lambda_c = lambda_a``.
    """
    arc_regime = regime_for("arc", point.scene.static)
    v = dict(point.values)
    th = point.alpha["a"] - np.pi / 2
    f0, mu, R = point.f0, point.scene.mu, point.scene.R
    arc = next(p for p in arc_regime.phases if isinstance(p, Arc))
    n1 = f0 * np.sin(th)
    p2 = 2 * f0 * np.cos(th) / mu if arc.friction else n1 / R
    sigma_arc = np.linspace(0.0, 1.0, 2)
    v.update({f"{arc.name}.wrap": np.array([0.0]), f"{arc.name}.L": np.array([0.0]),
              f"{arc.name}.n1": np.full(2, n1), f"{arc.name}.p2": np.full(2, p2),
              "b.alpha": np.array([point.alpha["a"]]), "b.lambda2": np.array([f0 * np.cos(th)]),
              "c.alpha": np.array([point.alpha["a"]]),
              "top.alpha": np.array([np.pi / 2]), "top.lambda2": np.array([0.0]),
              "c.lambda2": np.array([point.lambdas["a"]])})
    sigma = list(point.sigma)
    sigma.insert(1, sigma_arc)
    if arc_regime.half:
        sigma = sigma[:2]
    return Solution(regime="arc", regime_name=arc_regime.name, scene=point.scene, f0=f0, fl=point.fl,
                    s_a=None, s_b=point.s_a, s_c=point.s_a, wrap=0.0, alpha={}, lambdas={},
                    profile=point.profile, margins={}, values=v, sigma=sigma)


def continue_from_transition(scene: Scene, contact: str, mesh: Mesh = DEFAULT_MESH, *, max_steps: int = 80) -> Solution:
    """A regime's solution at ``scene.f0``, reached by continuation in f0 from f0*.

    The fallback of :func:`solve` when a cold start fails. The point branch
    starts from the transition solution, the arc branch from the arc of zero
    length there; steps are geometric in f0, grown by 1.5 after a success and
    halved after a failure. The result may be inadmissible: continuation
    reaches the branch, the margins judge it.

    Raises
    ------
    ConvergenceError
        If the steps shrink below a factor 1 + 1e-6 or ``max_steps`` is reached.
    """
    f_star, at_star = transition_force(scene.d, scene.mu, scene.xi, scene.ell, mesh=mesh, full_output=True)
    prev = at_star if contact == "point" else arc_at_transition(at_star)
    f, step = f_star, 0.25 * np.sign(np.log(scene.f0 / f_star))  # in log f0
    for _ in range(max_steps):
        if f == scene.f0:
            return prev
        f_next = scene.f0 if abs(np.log(scene.f0 / f)) <= abs(step) else f * np.exp(step)
        try:
            prev = solve_regime(scene.with_f0(f_next), contact, mesh=mesh, guess=prev)
            f, step = f_next, 1.5 * step
        except ConvergenceError:
            step *= 0.5
            if abs(step) < 1e-6:
                break
    raise ConvergenceError(f"{contact}: continuation from f0*={f_star:.6g} stalled at f0={f:.6g}")


#: The first mesh of the accuracy ladder of ``solve(..., tol=...)`` and its number of levels.
LADDER_START, LADDER_LEVELS = Mesh(4, 8), 7


def _refine_to(scene: Scene, kind: str, tol: float, guess: Solution | None, degree: int) -> Solution:
    """Solve on nested meshes, each twice as fine, until two successive ones agree to tol."""
    mesh = Mesh(LADDER_START.arm, LADDER_START.arc, degree)
    prev = None
    t0 = time.perf_counter()
    for _ in range(LADDER_LEVELS):
        sol = solve_regime(scene, kind, mesh=mesh, guess=prev if prev is not None else guess)
        if prev is not None:
            sol.error = _differences(sol, prev)
            sol.stats["error_method"] = f"compared with {prev.stats['mesh']}"
            # Stop when two meshes agree and the margins are settled: admissible, or violated by
            # the same amount on both meshes (a load of the other regime, or beyond the model's
            # edge). A violation that changes with the mesh (p2 < 0 in an unresolved touch-down
            # layer) is a discretisation error: refine further.
            bad = sol.violations()
            settled = not bad or (set(bad) == set(prev.violations()) and all(
                abs(sol.margins[k] - prev.margins[k]) <= 0.01 * abs(sol.margins[k]) for k in bad))
            if max(v for k, v in sol.error.items() if k != "wrap") < tol and settled:
                sol.stats["ladder_time"] = time.perf_counter() - t0
                return sol
        prev, mesh = sol, mesh.refined()
    raise ConvergenceError(f"{kind}: tol={tol:g} not reached up to {prev.stats['mesh']} "
                           f"(error estimate {max(prev.error.values()):.2e})")
