"""Sweeps by continuation along any scene parameter, and many sweeps at once in processes.

A sweep solves a line of scenes that differ in one parameter (``vary``: the
load f0 by default, or d, mu, xi, ell, phi), in the order given. Each point is
warm-started from the previous solution of the same regime, by Newton's
method on the regime's square system with IPOPT as the fallback
(``method="auto"``; ``"ipopt"`` uses IPOPT throughout). The regime is chosen
directly from the transition force f0*: once per line when f0 varies, and
for any other parameter by continuing the transition problem itself along
the line. The arc branch is taken up from the point solution at f0*, where
the arc has zero length (the one stepper, :func:`capstan_ocp.continuation.follow`). A point the
continuation cannot reach is solved again as :func:`capstan_ocp.solve` solves it: its answer fills
the point, or its refusal is recorded, in a single solve's words, and the sweep goes on.

The answer is a :class:`~capstan_ocp.sweep_results.SweepResult` (one table row per point), the
same as a route's sweep (:func:`capstan_ocp.sweep_route`).

Independent lines run in separate processes (MUMPS, inside IPOPT, is not
thread-safe): a local process pool by default, any
:class:`concurrent.futures.Executor` of processes, or a ``dask.distributed``
``Client`` to run a design map on a cluster.
"""
from __future__ import annotations

from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor, as_completed

import numpy as np

from .continuation import follow, line_scenes, transition_along
from .display import progress_bar
from .errors import CapstanError, detail_of
from .mesh import Mesh
from .regime_solve import DEFAULT_MESH
from .scene import SCENE_FIELDS, Scene, check_method
from .solver import solve
from .sweep_results import COLUMNS, VARY, SweepResult

__all__ = ["SweepResult", "sweep", "sweep_many", "transition_sweep", "COLUMNS", "VARY"]


def sweep(values, d: float | None = None, mu: float | None = None, xi: float | None = None,
          ell: float | None = None, *, vary: str = "f0", f0: float | None = None, phi: float | None = None,
          extensible: bool = False,
          mesh: Mesh = DEFAULT_MESH, progress: bool | None = None, error: bool = True,
          method: str = "auto", explain: bool = True) -> SweepResult:
    """Solve a line of scenes by continuation.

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
        Estimate every solution's error (:func:`capstan_ocp.regime_solve.estimate_error`);
        ``False`` skips the second solve per point.
    method : {"auto", "ipopt"}, optional
        ``"auto"``: Newton first on each warm step (IPOPT if it fails or its
        solution is inadmissible); ``"ipopt"``: IPOPT for every step.
    explain : bool, optional
        A point where the continuation finds no admissible equilibrium is solved again as
        :func:`capstan_ocp.solve` solves it (default): its answer fills the point if it finds
        one, and otherwise its refusal is the point's reason, in the words of a single solve
        (``res.reasons``; the solver's detail in ``res.details``). ``False`` keeps the
        continuation's own reasons (a path that must stay a path, as the loading path of
        :func:`capstan_ocp.solve` past half a turn).

    Returns
    -------
    SweepResult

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
    import time

    check_method(method)
    vals, scenes = line_scenes(values, vary, dict(f0=f0, d=d, mu=mu, xi=xi, ell=ell, phi=phi,
                                                  extensible=extensible))
    t0 = time.perf_counter()
    bar = progress_bar(len(scenes), progress, f"sweep d={d:g} mu={mu:g}" if vary == "f0" else f"sweep {vary}",
                       unit="load" if vary == "f0" else "point")
    missed = (lambda scene: _single_solve(scene, mesh, error, method)) if explain else None
    try:
        line = follow(vary, vals, scenes, mesh=mesh, error=error, method=method, missed=missed, bar=bar)
    finally:
        if bar is not None:
            bar.close()
    return SweepResult(vary, vals, scenes, line.sols, line.reasons, np.array(line.stars, dtype=float),
                       stats={"wall_time": time.perf_counter() - t0, "methods": line.methods}, details=line.details)


def _single_solve(scene: Scene, mesh: Mesh, error: bool, method: str) -> tuple:
    """A point the continuation missed, solved as :func:`capstan_ocp.solve` solves it:
    ``(solution, "", "")``, or ``(None, its refusal's sentence, its detail)``."""
    import warnings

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
    """The transition force f0* along a line of scenes, by continuing the transition problem.

    Parameters
    ----------
    values : array_like, shape (n,)
        Values of the swept parameter (any but f0), in the order solved.
    d, mu, xi, ell, phi, extensible
        The fixed scene (the swept one omitted), as in :func:`sweep`.
    vary : {"d", "mu", "xi", "ell", "phi"}, optional
    mesh : Mesh, optional
    method : {"auto", "ipopt"}, optional
        ``"auto"``: Newton first on each step from the previous f0*.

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
    out, prev = [], None
    for scene in scenes:
        sol = transition_along(scene, prev, mesh, method)
        ok = sol is not None and not [k for k in sol.violations() if k != "curvature_a"]
        out.append(sol.f0 if ok else np.nan)
        prev = sol if sol is not None else prev
    return np.array(out)


def _sweep_line(job: dict) -> SweepResult:
    job = dict(job)  # (an executor may run the job in this process: the caller's dict stays whole)
    keep = job.pop("keep", "solutions")
    res = sweep(**job)
    if keep == "table":  # the rows only: a few hundred bytes a point to send back, not the solutions
        res = SweepResult(res.vary, res.values, res.scenes, [None] * len(res), res.reasons, res.f0_stars,
                          stats=res.stats, table=res.rows())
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
