"""Sweeps by continuation along any scene parameter, and many sweeps at once in processes.

A sweep solves a line of scenes that differ in one parameter (``vary``: the load f0 by default,
or d, mu, xi, ell, phi), in the order given, as the sweep of the one-pulley route
``Route.single(d, mu, phi)`` (the cylinder's length rule: ell 40 by default). The stepper is the
route's, the one of every sweep (:func:`capstan_ocp.route_sweeps.follow_route`): the first point
is solved cold as :func:`capstan_ocp.solve_route` solves it (without the search for other
equilibria), each next one from the last solution by Newton's method on the regime's square
system, its contact changed between a point and an arc where its sign conditions ask
(:func:`capstan_ocp.route_continuation.continuation_step`), a step that fails taken in halves,
on a mesh graded for the scene (:func:`capstan_ocp.route_regime_solve.relaid`, ``regraded``);
a static scene (mu = 0) is stepped on the route's half rod (``solve_route(..., guess=last)``).
Each point is the route's :class:`~capstan_ocp.Solution`, the type :func:`capstan_ocp.solve`
returns. A point the stepper cannot reach is solved again
as :func:`capstan_ocp.solve` solves it: its answer fills the point, or its refusal is recorded,
in a single solve's words, and the sweep goes on. The column ``f0_star`` is each point's
:func:`capstan_ocp.transition_force` (the route's transition load of pulley 0, solved once per
scene). Where the contact changes between a point and an arc from one point to the next, the
value of the swept parameter at which it does is located (:func:`capstan_ocp.sweep_crossings.crossings_of`,
:attr:`SweepResult.crossings`).

The answer is a :class:`~capstan_ocp.sweep_results.SweepResult` (one table row per point), the
same as a route's sweep (:func:`capstan_ocp.sweep_route`).

Independent lines run in separate processes (MUMPS, inside IPOPT, is not
thread-safe): a local process pool by default, any
:class:`concurrent.futures.Executor` of processes, or a ``dask.distributed``
``Client`` to run a design map on a cluster.
"""
from __future__ import annotations

import numbers
import time
import warnings
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor, as_completed

import numpy as np

from .display import progress_bar
from .errors import CapstanError, StrainWarning, detail_of
from .mesh import Mesh, check_mesh
from .regime_solve import DEFAULT_MESH
from .route_regime_solve import chosen_solvers
from .route_solver import route_strain_warning
from .route_sweeps import follow_route
from .routes import Route
from .scene import DEFAULTS, SCALARS, SCENE_FIELDS, Scene, check_method
from .solver import solve
from .stability_rule import untested_warning
from . import sweep_crossings
from .sweep_results import COLUMNS, VARY, SweepResult

__all__ = ["SweepResult", "sweep", "sweep_many", "transition_sweep", "line_scenes", "COLUMNS", "VARY"]



def line_scenes(values, vary: str, fixed: dict) -> tuple[np.ndarray, list]:
    """The values and the scenes of a line, each built (and checked) before any work.

    ``fixed`` holds the other parameters (None: the scene's default, for those that have one).

    Raises
    ------
    ValueError
        If ``vary`` is not one of the scene's scalars, is also given in ``fixed``, a parameter
        without a default is missing, or ``values`` is not a non-empty 1-d sequence.
    """
    if vary not in SCALARS:
        raise ValueError(f"vary must be one of {', '.join(SCALARS)}, got {vary!r}")
    if fixed.get(vary) is not None:
        raise ValueError(f"{vary} is the swept parameter: give its values as the first argument, not {vary}=")
    for k in SCENE_FIELDS:
        if k not in DEFAULTS and k != vary and fixed.get(k) is None:  # a parameter with no default
            raise ValueError(f"{k} must be given (a number) when sweeping {vary}")
    try:
        raw = np.atleast_1d(np.asarray(values))
    except (TypeError, ValueError):  # (a ragged nest of lists)
        raise ValueError(f"the values of {vary} must be a non-empty 1-d sequence") from None
    if raw.dtype.kind in "USOc" and raw.size:  # (strings, objects, complex: numpy would read "0.3" as 0.3)
        bad = [v for v in raw.ravel() if not isinstance(v, numbers.Real)]
        if bad:
            bad = bad[0].item() if isinstance(bad[0], np.generic) else bad[0]
            raise ValueError(f"the values of {vary} must be finite real numbers, got {bad!r}")
    try:
        vals = raw.astype(float)
    except (TypeError, ValueError):
        raise ValueError(f"the values of {vary} must be finite real numbers, got {values!r}") from None
    if vals.ndim != 1 or vals.size == 0:
        raise ValueError(f"the values of {vary} must be a non-empty 1-d sequence")
    # A parameter left out (None) takes the scene's default, unless it is the swept one.
    base = {k: (DEFAULTS[k] if v is None else v) for k, v in {**DEFAULTS, **fixed}.items()
            if k != vary and (v is not None or k in DEFAULTS)}
    return vals, [Scene(**base, **{vary: float(v)}) for v in vals]


def sweep(values, d: float | None = None, mu: float | None = None, xi: float | None = None,
          ell: float | None = None, *, vary: str = "f0", f0: float | None = None, phi: float | None = None,
          extensible: bool = False,
          mesh: Mesh = DEFAULT_MESH, progress: bool | None = None, error: bool = True,
          method: str = "auto", explain: bool = True) -> SweepResult:
    """Solve a line of scenes by continuation: the sweep of the one-pulley route, each point its
    :class:`~capstan_ocp.Solution`.

    Parameters
    ----------
    values : array_like, shape (n,)
        Values of the swept parameter, solved in this order (sorted values
        continue best): the loads f0 by default.
    d, mu, xi, ell : float
        The scene, as in :func:`capstan_ocp.solve` (the swept one omitted;
        xi and ell default to 1/12 and 40, the length rule for one pulley,
        :func:`capstan_ocp.routes.default_length`).
    vary : {"f0", "d", "mu", "xi", "ell", "phi"}, optional
        The parameter that ``values`` holds.
    f0 : float, optional
        The load, when another parameter is swept.
    phi : float, optional
        Angle between the load lines (radians; default pi).
    extensible : bool, optional
    mesh : Mesh, optional
    progress : bool, optional
        Show a progress bar; by default for 20 points or more, on a terminal or in a notebook.
    error : bool, optional
        Estimate every solution's error (:func:`capstan_ocp.route_regime_solve.error_estimate`: the
        point's regime again on the nested coarser mesh; a static point's by the half rod's
        estimate); ``False`` skips the second solve per point.
    method : {"auto", "ipopt"}, optional
        ``"auto"``: the cold start's two rungs, then Newton's method for every step (IPOPT where
        it fails); ``"ipopt"``: IPOPT for every solve (:func:`capstan_ocp.route_regime_solve.chosen_solvers`).
    explain : bool, optional
        A point where the continuation finds no admissible equilibrium is solved again as
        :func:`capstan_ocp.solve` solves it (default): its answer fills the point if it finds
        one, and otherwise its refusal is the point's reason, in the words of a single solve
        (``res.reasons``; the solver's detail in ``res.details``). ``False`` keeps the
        stepper's own reasons: those of the one-pulley route's cold solve at the point
        (:func:`capstan_ocp.solve_route`, without the search for other equilibria).

    Returns
    -------
    SweepResult
        With :attr:`~SweepResult.crossings`: where the contact changes between a point and an
        arc, the value v* between two neighbouring points at which ``f0*(v*) = f0``
        (:func:`capstan_ocp.sweep_crossings.crossings_of`; a few transition solves per change of kind, none without one).

    Warns
    -----
    StrainWarning
        Once for the sweep, at its largest tension past the strain limit (inextensible rod), as
        :func:`capstan_ocp.sweep_route` says it; a point says nothing of its own.

    Examples
    --------
    >>> import numpy as np, capstan_ocp as co
    >>> res = co.sweep(np.geomspace(1e-3, 5e-2, 8), 5.0, 0.35, error=False)
    >>> len(res), list(res.column("regime")[[0, -1]])
    (8, ['point', 'arc'])
    >>> res = co.sweep([0.2, 0.3, 0.4], 5.0, vary="mu", f0=0.02, error=False)
    >>> [round(s.ratio, 4) for s in res]
    [1.5656, 1.9642, 2.4586]
    """
    check_method(method)
    check_mesh(mesh)
    vals, scenes = line_scenes(values, vary, dict(f0=f0, d=d, mu=mu, xi=xi, ell=ell, phi=phi,
                                                  extensible=extensible))
    t0 = time.perf_counter()
    bar = progress_bar(len(scenes), progress, f"sweep d={d:g} mu={mu:g}" if vary == "f0" else f"sweep {vary}",
                       unit="load" if vary == "f0" else "point")
    # One Route per pulley of the line (one for a sweep along f0, xi or ell): its points share it,
    # and what is kept on it (its string route, :func:`capstan_ocp.routes.string_route`).
    routes = {}

    def route_of(sc):
        key = (sc.d, sc.mu, sc.phi)
        if key not in routes:
            routes[key] = Route.single(*key)
        return routes[key]

    line = [(route_of(sc), sc.f0, sc.xi, sc.ell) for sc in scenes]
    singles = {}  # the points the stepper missed, solved as solve solves them

    def missed(i):
        sol, why, detail = _single_solve(scenes[i], mesh, error, method)
        if sol is None:
            return None, why, detail
        singles[i] = sol
        return sol, "", ""

    try:
        with chosen_solvers(method), warnings.catch_warnings():
            warnings.simplefilter("ignore", StrainWarning)  # a sweep's point warns nothing of its own
            found, reasons, details = follow_route(line, vary=vary, extensible=extensible, mesh=mesh, error=error,
                                                   values=[float(v) for v in vals],
                                                   transitions=False, bar=bar, missed=missed if explain else None,
                                                   stability=False)
    finally:
        if bar is not None:
            bar.close()
    sols, counts = [], {}
    for i, (scene, route_sol) in enumerate(zip(scenes, found)):
        sol = singles.get(i) or route_sol
        if sol is not None and i not in singles:
            counts[sol.stats["method"]] = counts.get(sol.stats["method"], 0) + 1
        sols.append(sol)
    stars = [sweep_crossings.f0_star_of(scene, mesh, method) for scene in scenes]
    crossed = sweep_crossings.crossings_of(vary, vals, scenes, sols, stars, mesh, method)
    # (the stepper's points, cold ones included, are not tested: its cold solves follow the path untested)
    untested = untested_warning([s for i, s in enumerate(sols) if s is not None and i not in singles])
    if untested is not None:
        warnings.warn(untested, stacklevel=2)
    strained = route_strain_warning([s for s in sols if s is not None])  # (its points' own are silenced above)
    if strained is not None:
        warnings.warn(strained, stacklevel=2)
    return SweepResult(vary, vals, scenes, sols, reasons, np.array(stars, dtype=float),
                       stats={"wall_time": time.perf_counter() - t0, "methods": counts}, details=details,
                       located=crossed)


def _single_solve(scene: Scene, mesh: Mesh, error: bool, method: str) -> tuple:
    """A point the continuation missed, solved as :func:`capstan_ocp.solve` solves it:
    ``(solution, "", "")``, or ``(None, its refusal's sentence, its detail)``."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a sweep's point warns nothing of its own
            sol = solve(scene.f0, scene.d, scene.mu, scene.xi, scene.ell, phi=scene.phi, extensible=scene.extensible,
                        mesh=mesh, error=error, method=method)
    except CapstanError as exc:
        return None, str(exc), detail_of(exc)
    sol.stats["start"] = "a single solve (the continuation found none here)"
    return sol, "", ""


def transition_sweep(values, d: float | None = None, mu: float | None = None, xi: float | None = None,
                     ell: float | None = None, *, vary: str = "d", phi: float | None = None,
                     extensible: bool = False, mesh: Mesh = DEFAULT_MESH, method: str = "auto") -> np.ndarray:
    """The transition force f0* along a line of scenes: :func:`capstan_ocp.transition_force` at each.

    Each point's f0* is the transition load of pulley 0 of its one-pulley route, solved directly
    from the string route (:func:`capstan_ocp.cylinder_as_route.route_transition_of`, once per
    scene and kept), not continued from the previous point.

    Parameters
    ----------
    values : array_like, shape (n,)
        Values of the swept parameter (any but f0), in the order solved.
    d, mu, xi, ell, phi, extensible
        The fixed scene (the swept one omitted), as in :func:`sweep`.
    vary : {"d", "mu", "xi", "ell", "phi"}, optional
    mesh : Mesh, optional
    method : {"auto", "ipopt"}, optional
        ``"auto"``: IPOPT on the coarsened mesh, then Newton's method on ``mesh``; ``"ipopt"``: IPOPT for both.

    Returns
    -------
    ndarray, shape (n,)
        f0* at each point; NaN where the transition problem has no solution
        whose sign conditions other than the active curvature bound hold (as
        :func:`capstan_ocp.transition_force` would refuse it).
    """
    check_method(method)
    if vary == "f0":
        raise ValueError("vary must be a parameter other than f0 for a transition sweep")
    _, scenes = line_scenes(values, vary, dict(f0=1.0, d=d, mu=mu, xi=xi, ell=ell, phi=phi,
                                                extensible=extensible))
    return np.array([sweep_crossings.f0_star_of(scene, mesh, method) for scene in scenes])


def _sweep_line(job: dict) -> SweepResult:
    job = dict(job)  # (an executor may run the job in this process: the caller's dict stays whole)
    keep = job.pop("keep", "solutions")
    res = sweep(**job)
    if keep == "table":  # the rows only: a few hundred bytes a point to send back, not the solutions
        res = SweepResult(res.vary, res.values, res.scenes, [None] * len(res), res.reasons, res.f0_stars,
                          stats=res.stats, table=res.rows(), located=res.located)
    return res

#: What :func:`sweep_many` sends back from each line.
KEEP = ("solutions", "table")


def sweep_many(values, lines: list[dict], *, vary: str = "f0", executor=None, max_workers: int | None = None,
               keep: str = "solutions",
               mesh: Mesh = DEFAULT_MESH, error: bool = True, method: str = "auto",
               progress: bool | None = None) -> list[SweepResult]:
    """Many independent sweeps, one per line, in separate processes.

    Parameters
    ----------
    values : array_like
        Values of the swept parameter, the same for every line.
    lines : list of dict
        The fixed parameters of each line: keys among ``f0, d, mu, xi, ell,
        phi, extensible`` (``f0``, ``d`` and ``mu`` required but for the swept one).
    vary : str, optional
        The swept parameter (see :func:`sweep`).
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Where to run the lines. It must run them in processes, not threads
        (IPOPT's MUMPS is not thread-safe): a ``ProcessPoolExecutor``, or a dask
        Client whose workers are processes with one thread each
        (``LocalCluster(processes=True, threads_per_worker=1)`` or a cluster's
        scheduler address). By default a local ProcessPoolExecutor of
        ``max_workers`` processes.
    max_workers : int, optional
    keep : {"solutions", "table"}, optional
        What each line sends back: its solutions (profiles, sensitivities), or only its table,
        every column of :data:`COLUMNS` (as :meth:`SweepResult.from_csv` gives it). A design map
        of 10^5 scenes needs the table: a few hundred bytes a point instead of a solution's ~50 kB.
    mesh : Mesh, optional
    error : bool, optional
        Estimate every solution's error (see :func:`sweep`).
    method : {"auto", "ipopt"}, optional
    progress : bool, optional
        A progress bar over the lines as they finish (default: for 20 lines or more, on a terminal or in a
        notebook).

    Returns
    -------
    list of SweepResult
        In the order of ``lines``.
    """
    check_method(method)
    if keep not in KEEP:
        raise ValueError(f"keep must be one of {', '.join(KEEP)}, got {keep!r}")
    jobs = [dict(values=np.asarray(values, dtype=float), vary=vary, mesh=mesh, progress=False, error=error,
                 method=method, keep=keep, **line) for line in lines]
    for j in jobs:  # validate every line before any work
        line_scenes(j["values"], vary, {k: j.get(k) for k in SCENE_FIELDS if k in j})
    bar = progress_bar(len(jobs), progress, f"sweep_many ({len(jobs)} lines)", unit="line")
    own = None
    if isinstance(executor, ThreadPoolExecutor):
        raise ValueError("executor must run processes (a ProcessPoolExecutor or a dask Client with "
                         "processes): IPOPT's MUMPS is not thread-safe, so capstan_ocp serialises its solves "
                         "and threads would gain nothing")
    if executor is None:
        executor = own = ProcessPoolExecutor(max_workers=max_workers)
    elif not isinstance(executor, Executor) and hasattr(executor, "get_executor"):
        executor = executor.get_executor()  # a dask.distributed Client
    try:
        futures = {executor.submit(_sweep_line, j): i for i, j in enumerate(jobs)}
        out = [None] * len(jobs)
        for fut in as_completed(futures):
            out[futures[fut]] = fut.result()
            if bar is not None:
                bar.update()
    finally:
        if bar is not None:
            bar.close()
        if own is not None:
            own.shutdown()
    return out
