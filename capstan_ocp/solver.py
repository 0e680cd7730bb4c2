"""The cylinder's entry points: :func:`solve` at one load, and the transition force :func:`transition_force`.

Every scene, its regime selected or forced (``contact=``), cold or from a ``guess``, with
the sign conditions as margins or as NLP constraints, under either ``method``, is solved as a
one-pulley route (:mod:`capstan_ocp.cylinder_as_route`, :func:`capstan_ocp.solve_route`): the
route's selection picks the regime (or solves the forced one), its error estimate and its
``tol`` ladder are the answer's, and its answer, a :class:`capstan_ocp.Solution`, is the
cylinder's: one result type for every scene. A forced
regime that fails a sign condition is refused in the cylinder's words (:mod:`capstan_ocp.refusals`),
never replaced, and so is a load the route refuses (the edge of the model its solutions show).
The static scene is the route's half rod (:mod:`capstan_ocp.half_rod_solve`). Since 0.10 the
cylinder has no selection of its own, and since issue 24's stepper no transition problem or
stepper of its own either: :func:`transition_force` is the route's transition load of pulley 0
(:func:`capstan_ocp.cylinder_as_route.route_transition_of`), and the sweeps step with the
route's stepper (:func:`capstan_ocp.route_sweeps.follow_route`). One regime's solve is
:mod:`capstan_ocp.regime_solve` (the half rod's). :func:`solve` itself checks its arguments, refuses a load below
the small-load edge (and a forced arc below f0*, where its branch has a negative wrap) before any
solve, and gives the answer's warnings.

Solvers: a cold solve is solved on the nested mesh of half the intervals and carried to the mesh
asked for by Newton (:mod:`capstan_ocp.route_regime_solve`); the two rungs give its error
estimate. The coarse rung is Newton's method from the start's guess, and IPOPT from the same
guess where Newton does not converge (since 0.13); the transition problem's coarse rung and the
static scene's half rod are IPOPT's. A warm-started
step of the same regime (from a ``guess``, a continuation step, the nested-mesh solve of an
error estimate, a refinement of the ``tol`` ladder) first tries plain Newton on the same square
system (``method="auto"``), accepted only under the same residual test and margins; otherwise
IPOPT takes the step. ``method="ipopt"``, and ``sign_conditions="nlp"``, use IPOPT everywhere.

Past half a turn (phi > pi) a load can have two admissible equilibria; :func:`solve` returns the
one-pulley route's choice (:func:`capstan_ocp.solve_route`: the string route's at the load first)
and reports the others. (Release 0.8 and earlier returned the cylinder's own loading path's.)
"""
from __future__ import annotations

import math
import warnings

from .cylinder_as_route import by_the_route_driver, route_transition_of
from .errors import (STRAIN_LIMIT, MultipleEquilibriaWarning, NoEquilibriumError, ToleranceNotReached,
                     plain_margins, strain_warning)
# (STRAIN_LIMIT: the limit of both drivers' StrainWarning, kept importable as solver.STRAIN_LIMIT; and
# ToleranceNotReached, as before)
from .mesh import Mesh, check_mesh
from .refusals import SELECT_MESH, forced_refusal, refuse_a_shrinking_arc, refuse_below_the_edge, route_refusal
from .regime_solve import DEFAULT_MESH, estimate_error, finish_solution, nlp_scalars, solve_regime
# (the one-regime solve: solve_regime, estimate_error, finish_solution, nlp_scalars and DEFAULT_MESH live in
# regime_solve.py, SELECT_MESH in refusals.py; importable from here as before)
from .route_starts import found_by, tested_words
from .scene import METHODS, Scene, check_method
from .solution import Solution
from .stability_rule import checked

__all__ = ["solve", "solve_regime", "transition_force", "estimate_error", "check_method", "finish_solution", "nlp_scalars",
           "DEFAULT_MESH", "METHODS", "SELECT_MESH", "STRAIN_LIMIT", "ToleranceNotReached"]

# METHODS (``"auto"``: Newton first on warm steps; ``"ipopt"``: IPOPT everywhere) and check_method
# live in scene.py, the one vocabulary of every entry point; importable from here as before.


def transition_force(d: float, mu: float, xi: float = 1.0 / 12.0, ell: float = 40.0, *, phi: float = math.pi,
                     extensible: bool = False, mesh: Mesh = DEFAULT_MESH, full_output: bool = False,
                     method: str = "auto"):
    """The load f0* at which a point contact turns into an extended arc: the transition load of
    pulley 0 of the one-pulley route ``Route.single(d, mu, phi)`` (:meth:`capstan_ocp.routes.Route.single`).

    Computed directly as one augmented problem, the route's
    (:func:`capstan_ocp.route_transition`, solved from the string route at the long-arm estimate
    ``xi / (4 R^2 sin^2(phi/4))``, :func:`capstan_ocp.cylinder_as_route.route_transition_of`):
    the point regime with f0 as an unknown and the curvature bound at the contact active,

        kappa(a-) = -1/R,

    which is also where the arc regime's contact length reaches zero. It is solved in the
    route's two rungs, IPOPT on the coarsened mesh and Newton's method on ``mesh``, on the whole
    rod (a static scene's too).

    Parameters
    ----------
    d, mu, xi, ell : float
        The scene (see :class:`Scene`).
    phi : float, optional
        Angle between the load lines (radians), ``0 < phi < 2 pi``.
    extensible : bool, optional
    mesh : Mesh, optional
    full_output : bool, optional
        Also return the point solution at f0* (the :class:`Solution` of the route's transition
        problem), with its error estimate: the pair of the two rungs,
        ``error[q] = |q(mesh) / q(mesh/2) - 1|`` (:func:`capstan_ocp.solution.error_between`);
        ``error["f0"]`` is that of f0* itself, relative. Its ``sensitivities()["f0"]`` are the
        derivatives of f0* with respect to d, mu, xi, ell and phi.
    method : {"auto", "ipopt"}, optional
        ``"auto"``: IPOPT on the coarsened mesh, Newton's method on ``mesh``; ``"ipopt"``: IPOPT for both.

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
        If the augmented problem does not converge or its solution is inadmissible (a sign
        condition other than the active curvature bound fails).
    """
    check_method(method)
    scene = Scene(1.0, d, mu, xi, ell, phi, extensible)  # validate the parameters
    check_mesh(mesh)
    sol = route_transition_of(scene.key, mesh, method)
    bad = [k for k in sol.violations() if k != "curvature_a0"]
    if bad:
        raise NoEquilibriumError(f"no admissible point contact at the transition force f0* = {sol.f0:.4g} (d = {d:g}, "
                                 f"mu = {mu:g}): the rod there has {plain_margins(bad)}.",
                                 detail=f"the point regime at f0*={sol.f0:.6g} violates {', '.join(bad)}")
    return (sol.f0, sol) if full_output else sol.f0


def solve(f0: float, d: float, mu: float, xi: float = 1.0 / 12.0, ell: float = 40.0, *, phi: float = math.pi,
          extensible: bool = False, mesh: Mesh = DEFAULT_MESH, guess: Solution | None = None,
          contact: str | None = None, error: bool = True, tol: float | None = None, method: str = "auto",
          sign_conditions: str = "margins", stability: bool = True, alternatives: bool = True) -> Solution:
    """The admissible equilibrium of an elastica wrapped on a cylinder at one load.

    Solves Section 4 of Grandgeorge, Sano & Reis (2022): a planar rod of
    bending stiffness ``xi`` (units: H, EA) wrapped on a cylinder whose
    contact circle has radius ``R = (1 + d)/2``, with a load f0 at ``s = 0``
    pulling along ``e0`` and, at ``s = ell``, the driving force fl along ``eL``
    that keeps ``r(0).e0 = r(ell).eL`` while the rod slides (``mu > 0``); the two
    load lines meet at the angle ``phi`` (pi: both straight down, the paper).
    ``mu = 0`` is the static scene ``fl = f0``, solved on half a rod. The
    contact is a single point below the transition force f0* and an arc above it.

    Every scene, its regime selected or forced, is solved as a one-pulley route
    (:func:`capstan_ocp.solve_route`), whose answer is returned; a static
    scene on the route's half rod (:mod:`capstan_ocp.half_rod_solve`). The cylinder has no
    selection of its own. Past half a turn (phi > pi) a load can have
    more than one admissible equilibrium; the rule is the route's (docs/limits.md, "Two
    equilibria at one load"): the one reached from the string route at the load, else the first
    that loading from small loads or the branch through f0* reaches, the others in
    ``sol.alternatives`` with a :class:`MultipleEquilibriaWarning`.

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
        Rod length, ``ell > pi (1 + d) / 2`` (default 40, the paper's rod: the one length rule of
        every entry point, :func:`capstan_ocp.routes.default_length`, for one pulley).
    phi : float, optional
        Wrap angle of the load lines (radians), ``0 < phi < 2 pi`` (default pi).
    extensible : bool, optional
        An extensible rod (strain n1; see :mod:`capstan_ocp.phases`).
    mesh : Mesh, optional
        Intervals per phase and collocation degree. With ``tol``, the first mesh of the ladder when
        given (as :func:`capstan_ocp.solve_route`'s); left out, the ladder starts at
        :data:`capstan_ocp.cylinder_as_route.LADDER_START` (4 + 8 intervals) of the default degree.
    guess : Solution, optional
        A neighbouring solution to warm-start from (any one-pulley scene's). Where it
        leads to no admissible equilibrium (a guess from across f0*), the cold solve follows.
    contact : {"point", "arc"}, optional
        Force one regime instead of selecting it (:func:`capstan_ocp.route_forced.forced_solve`);
        its admissibility is still checked, and a regime that fails a sign condition is refused
        with :class:`NoEquilibriumError`, never replaced by the other.
    error : bool, optional
        Estimate the error (default): ``sol.error``, the difference to the solution
        on the nested coarser mesh (:func:`capstan_ocp.route_regime_solve.error_estimate`): the
        coarse rung of a cold solve, or a second solve after a warm one. ``False`` skips it.
    tol : float, optional
        Accuracy wanted in fl/f0 and the contact arclengths (relative), in
        (0, 1): the mesh is refined from ``mesh`` if given, else from 4 + 8
        intervals, every interval split in two each time, until the difference
        between two successive meshes is below tol; ``sol.error`` is that
        difference.
    method : {"auto", "ipopt"}, optional
        ``"auto"`` (default): Newton's method for the cold start on the nested coarser
        mesh (IPOPT where it does not converge), Newton first for every warm step (the mesh asked for, the error estimate,
        the ladder, continuation); ``"ipopt"``: IPOPT for all, on the mesh asked for.
    sign_conditions : {"margins", "nlp"}, optional
        ``"margins"`` (default): each regime is a square system and its sign
        conditions are checked on the solution. ``"nlp"``: they are inequality
        constraints of the regime's NLP, solved by IPOPT (slower; docs/accuracy.md,
        "Sign conditions inside IPOPT").
    stability : bool, optional
        Test the answer's stability where an instability is possible (default; docs/stability.md,
        "The rule"): an unstable answer is replaced by a stable alternative, with a
        :class:`StabilityWarning`, or refused with :class:`UnstableEquilibriumError`; a free span in
        compression gives a :class:`CompressionWarning`. False returns the selection's answer
        untested (``sol.stable`` still tests it on request).
    alternatives : bool, optional
        Past half a turn, also look for the other admissible equilibria at the load (default, as
        :func:`capstan_ocp.solve_route`): ``sol.alternatives``, and a stable one to return in
        place of an unstable answer. False skips the route's search for them and returns no
        alternatives; the answer is still the selection's.

    Returns
    -------
    Solution
        The one result type of every scene, the one-pulley route's answer: ``regime``, ``fl``,
        ``ratio``, ``contacts[0]`` and its short names (contact geometry ``s_a`` or ``s_b, s_c,
        wrap``, concentrated forces ``lambdas``, joint angles ``alpha``, ``lengths``), the
        ``scene``, the ``profile``, the admissibility ``margins`` (the route's names:
        ``wrap_arc0``, ``curvature_a0``, ...), ``error`` and ``stats``.

    Raises
    ------
    ValueError
        On a parameter outside its range.
    NoEquilibriumError
        If the one-pulley route's solve gives no admissible equilibrium at this load (with
        ``contact``, if the forced regime fails a sign condition). ``str(exc)`` is one sentence naming the edge of
        the model (or the violated conditions in words), ``exc.detail`` the failing margins and
        the statuses of the solves. A load below the small-load edge of the sliding point branch
        (phi = pi, :mod:`capstan_ocp.edges`) is refused before any solve.
        :class:`UnstableEquilibriumError`, its subclass, when every one found is unstable
        (tested where an instability is possible: a free span in compression, or phi > pi;
        docs/stability.md, "The rule").
    ConvergenceError
        If no regime converged (IPOPT failed on each), or ``tol`` is not reached.

    Examples
    --------
    >>> import math
    >>> import capstan_ocp as co
    >>> sol = co.solve(0.02, 5.0, 0.35)
    >>> sol.regime, round(sol.s_b, 2), round(sol.s_c, 2)
    ('arc', 17.4, 23.52)
    >>> round(co.solve(0.02, 5.0, 0.35, phi=math.pi / 2).ratio, 4)
    1.5056
    """
    scene = Scene(f0, d, mu, xi, ell, phi, extensible)
    check_mesh(mesh)
    check_method(method)  # not "newton": IPOPT solves the load itself
    if sign_conditions not in ("margins", "nlp"):
        raise ValueError(f"sign_conditions must be 'margins' or 'nlp', got {sign_conditions!r}")
    if tol is not None:
        tol = float(tol)
        if not 0 < tol < 1:
            raise ValueError(f"tol must be in (0, 1) (relative accuracy of fl/f0 and the contact arclengths), "
                             f"got {tol}")
    if contact is not None and contact not in ("point", "arc"):
        raise ValueError(f"contact must be 'point' or 'arc', got {contact!r}")
    refuse_below_the_edge(scene)
    if contact == "arc" and guess is None:
        refuse_a_shrinking_arc(scene)
    found, failure = by_the_route_driver(scene, mesh, error, tol, method, alternatives, contact, guess, sign_conditions)
    if found is not None:
        return _warned(_kept(found, alternatives), stability)
    if isinstance(failure, ToleranceNotReached):
        raise failure  # the load's regime converged; only the accuracy asked for is out of reach
    if contact is not None:  # a forced regime is refused, never replaced
        raise forced_refusal(scene, contact, getattr(failure, "refused", None), failure)
    raise route_refusal(scene, failure)  # the route's starts are every start a load has


def _kept(sol: Solution, alternatives: bool) -> Solution:
    """The answer, without the other equilibria the selection met on its way if none were asked for
    (as :func:`capstan_ocp.solve_route` with ``alternatives=False``)."""
    if not alternatives:
        sol.alternatives = ()
    return sol


def _warned(sol: Solution, stability: bool = True) -> Solution:
    """The warnings of :func:`solve`'s answer, pointing at the line that called solve; an unstable
    answer is replaced by a stable alternative or refused (:func:`capstan_ocp.stability.checked`)."""
    reached = sol
    if stability:
        sol = checked(sol, stacklevel=3)
    if sol.alternatives and sol is reached:  # (after a swap the StabilityWarning said it)
        other = sol.alternatives[0]
        warnings.warn(MultipleEquilibriaWarning(
            f"a second admissible equilibrium at f0={sol.f0:.6g}: {other.regime}, fl/f0 = {other.ratio:.6g}"
            f"{tested_words(other)} (returned: {found_by(sol.stats.get('start', ''))}, fl/f0 = {sol.ratio:.6g}; "
            f"sol.alternatives)"),
            stacklevel=3)
    strained = strain_warning(max(sol.f0, sol.fl), sol.scene.extensible)
    if strained is not None:
        warnings.warn(strained, stacklevel=3)
    return sol
