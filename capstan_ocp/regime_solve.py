"""Solving one contact regime of the cylinder: the start, the NLP solve, the error estimate.

:func:`solve_regime` solves one regime (``"point"`` or ``"arc"``) at one scene, cold or from a
guess, by IPOPT or by Newton's method on the square system (``method="auto"``: Newton first on a
warm step, IPOPT if it fails or its answer is inadmissible); the result may be inadmissible and
is judged by its margins. :func:`estimate_error` solves the same regime again on the nested
coarser mesh. Its users: the route's half rod (:mod:`capstan_ocp.half_rod_solve`, the static
scene's regimes), the fit, and :func:`capstan_ocp.solve_regime` (one regime forced, for checks).
:func:`finish_solution` builds the cylinder's own result
(:class:`~capstan_ocp.cylinder_solution.CylinderSolution`) of a converged NLP. The transition
problem is the one-pulley route's (:func:`capstan_ocp.transition_force`).
"""
from __future__ import annotations

import math
import time

import numpy as np

from .assembler import SCALAR_PARAMS, SUMMARY, Mesh, Problem, problem
from .collocation import nodes
from .errors import CapstanError, ConvergenceError
from .guess import cold_guess
from .layout import interp_columns
from .margins import centre_line, margins_of, self_contact_margin
from .mesh import graded_phase_widths
from .regimes import ROLES, Arm, Regime, regime_for
from .scene import METHODS, Scene, check_method
from .cylinder_solution import CylinderSolution
from .tails import cut_length, prolonged_lengths, straight_parts

__all__ = ["solve_regime", "estimate_error", "finish_solution",
           "nlp_scalars", "differences", "DEFAULT_MESH"]

#: The default mesh of every solve (:class:`capstan_ocp.Mesh`).
DEFAULT_MESH = Mesh()

#: Suffixes of the force unknowns, scaled by the ratio of the loads when a guess at another load
#: is carried over through its physical values (:func:`_start`).
_FORCES = (".n1", ".p2", ".q2", ".n2", ".n1b", ".n2b", ".lambda2")


def _tilts(scene: Scene, tilts, regime: Regime) -> tuple:
    """The two load-line tilts: the scene's symmetric ``(b, b)``, or given ones on a full rod."""
    if tilts is None:
        return (scene.tilt, scene.tilt)
    b0, bL = (float(t) for t in tilts)
    if regime.half:
        raise ValueError("tilts must be symmetric for a static scene (mu = 0 is solved on half a rod)")
    if not abs(b0) < math.pi / 2 or not abs(bL) < math.pi / 2 or not 0 < math.pi - b0 - bL < 2 * math.pi:
        raise ValueError(f"tilts must satisfy |b| < pi/2 and 0 < pi - b0 - bL < 2 pi, got {tilts}")
    return (b0, bL)


def nlp_scalars(scene: Scene, tilts: tuple, cut: float = 0.0) -> dict:
    """The NLP's scalar parameters: the scene, and the scales of the unknowns (forces by f0).

    ``cut`` is the material length left out of the collocated rod (:func:`_cut`): the NLP's
    rod is ``ell - cut`` long.
    """
    fs, ell = scene.f0, scene.ell - cut
    return {"f0": scene.f0, "R": scene.R, "mu": scene.mu, "xi": scene.xi, "ell": ell,
            "b0": tilts[0], "bL": tilts[1],
            "fs": fs, "ks": max(1.0 / scene.R, math.sqrt(2 * fs / scene.xi)),
            "ls": ell / 2 if cut == 0 else max(ell / 2, scene.R)}


def _cut(regime: Regime, scene: Scene, lengths: dict, fl: float, old: float = 0.0) -> float:
    """Material length to leave out of the collocated rod (:func:`capstan_ocp.tails.cut_length`, the
    one rule of the cylinder and the route): 0 unless an end arm is very long.

    Without it, an arm tens of thousands of elastica lengths long (a string-like rod, f0/xi ~ 1e6,
    or a big drum) leaves intervals a thousand elastica lengths wide, where the collocation of the
    arm's growing mode is near-singular (the Jacobian's condition number reaches 1e20 and IPOPT
    stalls). The cylinder's own part: its end arms are the regime's first and last (the first
    alone on the half rod of a static scene), by phase name in ``lengths``.
    """
    arms = [p for p in regime.phases if isinstance(p, Arm)]
    ends = (arms[0],) if regime.half else (arms[0], arms[-1])
    return cut_length([lengths[ph.name] for ph in ends], [scene.f0 if ph.force == "f0" else fl for ph in ends],
                      scene.xi, scene.f0, fl, scene.extensible, old)


def _widths(regime: Regime, mesh: Mesh, scene: Scene, lengths: dict, fl: float) -> list[np.ndarray]:
    """Mesh widths per phase, graded toward the contact ends
    (:func:`capstan_ocp.mesh.graded_phase_widths`): the loaded arm under f0, the driving arm under
    ``fl``, the arc with the scene's mu."""
    tensions = [(scene.f0 if ph.force == "f0" else fl) if isinstance(ph, Arm) else 0.0 for ph in regime.phases]
    return graded_phase_widths(regime, mesh, [lengths[ph.name] for ph in regime.phases], tensions,
                               [scene.mu] * len(regime.phases), scene.xi)


def _lengths(regime: Regime, values: dict) -> dict:
    return {ph.name: float(np.ravel(values[f"{ph.name}.L"])[0]) for ph in regime.phases}


def _same_layout(prob: Problem, guess: CylinderSolution) -> bool:
    """The guess is a solution of this very NLP family (same regime and formulation, any mesh)."""
    return (guess.w is not None and guess.problem_key is not None and guess.problem_key[0] == prob.regime.name
            and guess.problem_key[2] == prob.form)


def _start(prob: Problem, scene: Scene, guess: CylinderSolution | None, tilts: tuple):
    """Starting vector, parameters, node coordinates and widths for one solve.

    A guess of the same NLP family is carried over in scaled form (forces in
    units of f0 and curvatures in units of ``ks``, so that the profile is
    taken as self-similar in the load) and resampled phase by phase onto the
    new nodes; a guess of another family (the arc of zero length at f0*, the
    transition solution) goes through its physical values; without a guess,
    the elastica-tail profile of :mod:`capstan_ocp.guess`.
    """
    regime, mesh = prob.regime, prob.mesh
    if guess is not None and guess.regime_name == regime.name:
        k = scene.f0 / guess.f0
        full = prolonged_lengths(regime, _lengths(regime, guess.values),
                                 straight_parts(guess.cut, guess.f0, guess.fl, scene.extensible))
        cut = _cut(regime, scene, full, guess.fl * k, guess.cut)
        lengths = prolonged_lengths(regime, full, straight_parts(cut, scene.f0, guess.fl * k, scene.extensible), -1)
        widths = _widths(regime, mesh, scene, lengths, guess.fl * k)
        sigma = [nodes(w, mesh.degree) for w in widths]
        params = prob.parameters(nlp_scalars(scene, tilts, cut), widths)
        if _same_layout(prob, guess) and cut == guess.cut:
            name, gmesh, form = guess.problem_key
            source = problem(name, gmesh, form.free_f0, form.extensible, form.sign_conditions).unknowns
            return prob.unknowns.resample(source, guess.w, guess.sigma, sigma), params, sigma, widths
        values = {key: (np.asarray(v) * k if key.endswith(_FORCES) or key == "fl" else v)
                  for key, v in guess.values.items()}
        values["f0"] = np.array([scene.f0])
        values.update({f"{ph.name}.L": np.array([lengths[ph.name]]) for ph in regime.phases if isinstance(ph, Arm)})
        for b in prob.unknowns.blocks:
            if b.phase is not None:
                for name in b.physical:
                    values[name] = interp_columns(np.atleast_2d(values[name]), guess.sigma[b.phase],
                                                  sigma[b.phase])[0]
        return prob.unknowns.pack(values, prob.scale_vector(params)), params, sigma, widths
    # Cold start: guess lengths on a uniform mesh, then grade and evaluate the guess there.
    uniform = [np.full(mesh.intervals(p), 1.0 / mesh.intervals(p)) for p in regime.phases]
    values = cold_guess(regime, scene, [nodes(w, mesh.degree) for w in uniform], tilts)
    fl = float(np.ravel(values["fl"])[0])
    cut = _cut(regime, scene, _lengths(regime, values), fl)
    if cut:
        values = cold_guess(regime, scene, [nodes(w, mesh.degree) for w in uniform], tilts, ell=scene.ell - cut)
    widths = _widths(regime, mesh, scene, _lengths(regime, values), fl)
    sigma = [nodes(w, mesh.degree) for w in widths]
    values = cold_guess(regime, scene, sigma, tilts, ell=scene.ell - cut)
    params = prob.parameters(nlp_scalars(scene, tilts, cut), widths)
    return prob.unknowns.pack(values, prob.scale_vector(params)), params, sigma, widths


def finish_solution(prob: Problem, scene: Scene, w, params, sigma, widths, stats: dict, tilts: tuple,
                    values: dict | None = None) -> CylinderSolution:
    """The CylinderSolution of a converged NLP ``prob`` at the unknowns ``w``: the regime's scalars
    (contact arclengths, wrap, concentrated forces), its margins and the solve's ``stats``."""
    regime = prob.regime
    values = prob.evaluate(w, params) if values is None else values
    if prob.free_f0:
        scene = scene.with_f0(float(values["f0"][0]))
    s = {k: float(values[f"summary.{k}"][0]) for k in SUMMARY}
    cut = scene.ell - float(params[SCALAR_PARAMS.index("ell")])
    S0, S1 = straight_parts(cut, s["f0"], s["fl"], scene.extensible)
    if cut:  # the straight far parts of the end arms, left out of the NLP (_cut)
        for k in ("s_a", "s_b", "s_c", "L_loaded"):
            s[k] += S0
        s["L_driving"] += S1
        s["D_loaded"] += S0 * (1 + s["f0"] * scene.extensible)
        s["D_driving"] += S1 * (1 + s["fl"] * scene.extensible)
    alpha = {j.name: float(values[f"{j.name}.alpha"][0]) for j in regime.joints}
    lambdas = {j.name: float(values[f"{j.name}.lambda2"][0]) for j in regime.joints if j.force == "free"}
    if regime.half:  # the mirror image carries the rest of the rod
        alpha.pop(ROLES["top"], None)
        if regime.contact == "point":
            lambdas[ROLES["point"]] = 2 * s["f0"] * math.cos(tilts[0])  # the mirrored halves each pull with f0
        else:
            b, c = ROLES["touchdown"], ROLES["liftoff"]
            lambdas[c], alpha[c] = lambdas[b], math.pi - alpha[b]

    def opt(k):
        return None if math.isnan(s[k]) else s[k]

    stats = dict(stats, unknowns=prob.n_eq, mesh=prob.mesh, build_time=prob.build_time, free_f0=prob.free_f0)
    names = ("loaded_arm", "contact", "driving_arm")
    sol = CylinderSolution(regime=regime.contact, regime_name=regime.name, scene=scene, f0=s["f0"], fl=s["fl"],
                    s_a=opt("s_a"), s_b=opt("s_b"), s_c=opt("s_c"), wrap=s["wrap"], alpha=alpha,
                    lambdas=lambdas,
                    lengths={n: s[k] for n, k in zip(names, ("L_loaded", "L_contact", "L_driving"))},
                    deformed={n: s[k] for n, k in zip(names, ("D_loaded", "D_contact", "D_driving"))},
                    stats=stats, values=values, sigma=sigma, widths=widths, w=w, params=params,
                    problem_key=(regime.name, prob.mesh, prob.form), cut=cut,
                    margins=margins_of(prob, values))
    sol.margins["self_contact"] = self_contact_margin(*centre_line(regime, scene, values, sigma, prob.mesh.degree, cut))
    return sol


def solve_regime(scene: Scene, contact: str, *, mesh: Mesh = DEFAULT_MESH, guess: CylinderSolution | None = None,
                 free_f0: bool = False, error: bool = False, method: str = "ipopt", tilts=None,
                 sign_conditions: str = "margins") -> CylinderSolution:
    """Solve one contact regime; the result may be inadmissible (check ``.admissible``).

    Parameters
    ----------
    scene : Scene
    contact : {"point", "arc"}
    mesh : Mesh, optional
    guess : CylinderSolution, optional
        A solution of the same regime to start from (warm start); otherwise
        the elastica-tail profile of :mod:`capstan_ocp.guess`.
    free_f0 : bool, optional
        Solve the transition problem instead: f0 unknown and the curvature
        bound active (point regime only); ``scene.f0`` is the starting guess.
    error : bool, optional
        Also estimate the error (:func:`estimate_error`).
    method : {"ipopt", "auto", "newton"}, optional
        ``"auto"``: with a guess of the same regime, try Newton on the square
        system first and fall back to IPOPT if it does not converge or its
        solution is inadmissible; ``"newton"``: Newton only.
    tilts : (b0, bL), optional
        Tilt each load line by its own angle outward from straight down
        (a full rod only). The physics depends on ``phi = pi - b0 - bL``
        alone (the loading turned as a whole is the same problem); this is
        the level at which that invariance can be checked. Default: the
        scene's ``b0 = bL = (pi - phi) / 2``.
    sign_conditions : {"margins", "nlp"}, optional
        Put the sign conditions into the NLP as inequality constraints
        (IPOPT only).

    Raises
    ------
    ConvergenceError
        If no solver converged.
    """
    check_method(method, METHODS + ("newton",))
    regime = regime_for(contact, scene.static)
    tilts = _tilts(scene, tilts, regime)
    if sign_conditions == "nlp" and method == "newton":
        raise ValueError("method='newton' solves the square system only; use sign_conditions='margins'")
    prob = problem(regime.name, mesh, free_f0, scene.extensible, sign_conditions)
    t0 = time.perf_counter()
    w0, params, sigma, widths = _start(prob, scene, guess, tilts)
    warm = guess is not None and guess.regime_name == regime.name
    if method == "auto":
        order = ("newton", "ipopt") if warm and sign_conditions == "margins" else ("ipopt",)
    else:
        order = (method,)
    sol = None
    for m in order:
        t1 = time.perf_counter()
        try:
            w, stats, values = prob.solve(params, w0, m)
        except ConvergenceError as exc:
            if sign_conditions == "nlp":
                return _refusal_of_nlp_form(scene, regime, mesh, free_f0, w0, params, sigma, widths, tilts, exc)
            if m == order[-1]:
                if sol is not None:
                    break  # Newton's solution (inadmissible) stands: IPOPT found nothing better
                raise
            continue
        stats["solve_time"] = time.perf_counter() - t1
        sol = finish_solution(prob, scene, w, params, sigma, widths, stats, tilts, values)
        if sol.admissible:
            break
    sol.stats["wall_time"] = time.perf_counter() - t0
    if error:
        estimate_error(sol, method="auto" if method == "auto" else "ipopt")
    return sol


def _refusal_of_nlp_form(scene, regime, mesh, free_f0, w0, params, sigma, widths, tilts, exc) -> CylinderSolution:
    """IPOPT failed on the NLP with the sign conditions as constraints: find out why.

    Mostly the equations' solution violates a sign condition, and IPOPT reports
    the NLP infeasible (or wanders in its restoration phase). The square
    system alone, solved from the same start, then shows which condition:
    that inadmissible solution is returned, to be refused exactly as with
    ``sign_conditions="margins"``. If it is admissible, the failure was the NLP
    form's own, and it is reported as such.
    """
    square = problem(regime.name, mesh, free_f0, scene.extensible, "margins")
    w, stats, values = square.solve(params, w0, "ipopt")
    sol = finish_solution(square, scene, w, params, sigma, widths, stats, tilts, values)
    if sol.admissible:
        raise ConvergenceError(f"{exc} with the sign conditions in the NLP, although the square system's "
                               f"solution satisfies them") from None
    sol.stats["sign_conditions"] = f"nlp: {exc}"
    return sol


def differences(sol: CylinderSolution, other: CylinderSolution) -> dict:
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


def estimate_error(sol: CylinderSolution, method: str = "auto") -> dict:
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
    The second solve is a warm step: Newton first with ``method="auto"``.

    The result is stored in ``sol.error``, and the time it took in
    ``sol.stats["error_time"]``.
    """
    t0 = time.perf_counter()
    mesh = sol.stats["mesh"]
    form = sol.problem_key[2]
    other, note = None, ""
    for m in ((mesh.coarsened(), mesh.refined()) if min(mesh.arm, mesh.arc) >= 2 else (mesh.refined(),)):
        try:
            other = solve_regime(sol.scene, sol.regime, mesh=m, guess=sol, free_f0=form.free_f0, method=method,
                                 tilts=_solution_tilts(sol), sign_conditions=form.sign_conditions)
            note = f"compared with {m}"
            break
        except CapstanError as exc:
            note = f"{m}: {exc}"
    # A failed estimate is infinite in every quantity (and transition_force tries again later).
    sol.error = differences(sol, other if other is not None else sol)
    if other is None:
        sol.error = dict.fromkeys(sol.error, np.inf)
    sol.stats["error_time"] = time.perf_counter() - t0
    sol.stats["error_method"] = note
    return sol.error


def _solution_tilts(sol: CylinderSolution):
    """The tilts a solution was solved with, or None when they are the scene's own."""
    b0, bL = sol.params[SCALAR_PARAMS.index("b0")], sol.params[SCALAR_PARAMS.index("bL")]
    return None if (b0 == sol.scene.tilt and bL == sol.scene.tilt) else (b0, bL)
