"""Sweeps by continuation along any scene parameter, and many sweeps at once in processes.

A sweep solves a line of scenes that differ in one parameter (``vary``: the
load f0 by default, or d, mu, xi, ell, phi), in the order given. Each point is
warm-started from the previous solution of the same regime, by Newton's
method on the regime's square system with IPOPT as the fallback
(``method="auto"``; ``"ipopt"`` uses IPOPT throughout). The regime is chosen
directly from the transition force f0*: once per line when f0 varies, and
for any other parameter by continuing the transition problem itself along
the line. The arc branch is taken up from the point solution at f0*, where
the arc has zero length. A point the continuation cannot reach is solved again
as :func:`capstan_ocp.solve` solves it: its answer fills the point, or its refusal is
recorded, in a single solve's words, and the sweep goes on.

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

from .display import progress_bar
from .errors import CapstanError
from .mesh import Mesh
from .scene import DEFAULTS, SCENE_FIELDS, Scene
from .solution import Solution
from .sweep_results import COLUMNS, VARY, SweepResult
from .solver import (DEFAULT_MESH, arc_at_transition, cached_transition, check_method, estimate_error,
                     solve_regime)

__all__ = ["SweepResult", "sweep", "sweep_many", "transition_sweep", "COLUMNS", "VARY"]

def _line_scenes(values, vary: str, fixed: dict) -> tuple[np.ndarray, list]:
    """Validate a sweep's line: every scene is built (and checked) before any work."""
    if vary not in VARY:
        raise ValueError(f"vary must be one of {', '.join(VARY)}, got {vary!r}")
    if fixed.get(vary) is not None:
        raise ValueError(f"{vary} is the swept parameter: give its values as the first argument, not {vary}=")
    for k in SCENE_FIELDS:
        if k not in DEFAULTS and k != vary and fixed.get(k) is None:  # a parameter with no default
            raise ValueError(f"{k} must be given (a number) when sweeping {vary}")
    vals = np.atleast_1d(np.asarray(values, dtype=float))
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
        Estimate every solution's error (:func:`capstan_ocp.solver.estimate_error`);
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
    vals, scenes = _line_scenes(values, vary, dict(f0=f0, d=d, mu=mu, xi=xi, ell=ell, phi=phi,
                                                   extensible=extensible))
    t0 = time.perf_counter()
    sols, reasons, stars, details = [], [], [], []
    last = {"point": None, "arc": None}
    seeds, transition = {"point": None, "arc": None}, None
    counts = {}
    bar = progress_bar(len(scenes), progress, f"sweep d={d:g} mu={mu:g}" if vary == "f0" else f"sweep {vary}",
                    unit="load" if vary == "f0" else "point")
    for i, scene in enumerate(scenes):
        if i == 0 or vary != "f0":
            transition = _transition_along(scene, transition, mesh, method)
            if transition is not None:
                seeds = {"point": transition, "arc": arc_at_transition(transition)}
        f_star = transition.f0 if transition is not None else np.nan
        # f0* orders the regimes to try either way; it is reported only where transition_force gives it
        # (its point solution admissible but for the active curvature bound).
        stars.append(f_star if transition is not None and set(transition.violations()) <= {"curvature_a"}
                     else np.nan)
        order = ("point", "arc") if (np.isnan(f_star) or scene.f0 <= f_star) else ("arc", "point")
        found, why = None, []
        for kind in order:
            candidates = []  # the neighbour, the branch at f0*, a cold start; each once
            for g in (last[kind], seeds[kind], None):
                if not any(g is c for c in candidates):
                    candidates.append(g)
            for guess in candidates:
                try:
                    sol = solve_regime(scene, kind, mesh=mesh, guess=guess, method=method)
                except CapstanError as exc:
                    why.append(f"{kind}: {exc}")
                    continue
                if sol.admissible:
                    found = sol
                else:
                    why.append(f"{kind}: violates " + ", ".join(sol.violations()))
                break
            if found is not None:
                break
        if found is not None:
            if error:
                estimate_error(found, method)
            last[found.regime] = found
            counts[found.stats["method"]] = counts.get(found.stats["method"], 0) + 1
            sols.append(found)
            reasons.append("")
            details.append("")
        else:
            tried = f"no admissible equilibrium at {vary}={vals[i]:.6g}: " + "; ".join(why)
            single, reason, detail = _single_solve(scene, mesh, error, method) if explain else (None, tried, tried)
            if single is not None:
                last[single.regime] = single
                sols.append(single)
                reasons.append("")
                details.append("")
            else:
                sols.append(None)
                reasons.append(reason)
                details.append(detail)
        if bar is not None:
            bar.update()
    if bar is not None:
        bar.close()
    return SweepResult(vary, vals, scenes, sols, reasons, np.array(stars, dtype=float),
                       stats={"wall_time": time.perf_counter() - t0, "methods": counts}, details=details)


def _single_solve(scene: Scene, mesh: Mesh, error: bool, method: str) -> tuple:
    """A point the continuation missed, solved as :func:`capstan_ocp.solve` solves it:
    ``(solution, "", "")``, or ``(None, its refusal's sentence, its detail)``."""
    import warnings

    from .errors import detail_of
    from .solver import solve

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a sweep's point warns nothing of its own
            sol = solve(scene.f0, scene.d, scene.mu, scene.xi, scene.ell, phi=scene.phi, extensible=scene.extensible,
                        mesh=mesh, error=error, method=method)
    except CapstanError as exc:
        return None, str(exc), detail_of(exc)
    sol.stats["start"] = "a single solve (the continuation found none here)"
    return sol, "", ""


def _transition_along(scene: Scene, prev: Solution | None, mesh: Mesh, method: str) -> Solution | None:
    """The transition solution (f0 unknown) at a scene: continued from ``prev``, else solved directly.

    Its sign conditions other than the active curvature bound are not asked
    for here: f0* orders the regimes to try, and the margins of each point's
    own solution judge it.
    """
    if prev is not None:
        try:
            return solve_regime(scene.with_f0(prev.f0), "point", mesh=mesh, guess=prev, free_f0=True, method=method)
        except CapstanError:
            pass
    try:
        return cached_transition(scene.key, mesh, "ipopt")  # cached per scene, as transition_force's
    except CapstanError:
        return None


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
    _, scenes = _line_scenes(values, vary, dict(f0=1.0, d=d, mu=mu, xi=xi, ell=ell, phi=phi,
                                                extensible=extensible))
    out, prev = [], None
    for scene in scenes:
        sol = _transition_along(scene, prev, mesh, method)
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
        _line_scenes(j["values"], vary, {k: j.get(k) for k in SCENE_FIELDS if k in j})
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
