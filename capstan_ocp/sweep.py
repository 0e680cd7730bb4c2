"""Load sweeps by continuation, and many sweeps at once in separate processes.

A sweep solves the loads in the order given. Each solve is warm-started from
the previous solution of the same regime; the transition force f0* is found
once, directly (:func:`capstan_ocp.transition_force`), and the arc branch is
taken up from the point solution at f0*, where the arc has zero length. A
load that fails is recorded with its reason and the sweep goes on.

Independent lines (other d, mu, xi, ell) run in separate processes: MUMPS,
inside IPOPT, is not thread-safe. Any :class:`concurrent.futures.Executor`
may be passed, e.g. ``dask.distributed.Client(...).get_executor()`` to run a
design study on a cluster.
"""
from __future__ import annotations

import csv
import sys
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from .assembler import Mesh
from .errors import CapstanError
from .scene import Scene
from .solver import DEFAULT_MESH, arc_at_transition, estimate_error, solve_regime, transition_force

__all__ = ["SweepResult", "sweep", "sweep_many", "COLUMNS"]

#: Columns of a sweep table, one row per load.
COLUMNS = ("f0", "d", "mu", "xi", "ell", "status", "regime", "fl", "ratio", "s_a", "s_b", "s_c", "wrap",
           "lambda_a", "lambda_b", "lambda_c", "margin_curvature_a", "margin_curvature_c", "margin_wrap",
           "margin_p2", "margin_clearance", "error_ratio", "error_s_a", "error_s_b", "error_s_c", "reason")


@dataclass
class SweepResult:
    """Solutions of one load sweep, in the order of the loads.

    Attributes
    ----------
    f0 : ndarray, shape (n,)
        The loads.
    solutions : list of Solution or None
        None where the load failed.
    reasons : list of str
        Empty where it succeeded; otherwise the one-line reason.
    f0_star : float or None
        The transition force of the line (None if it could not be found).
    scene : Scene
        The line's scene at its first load.
    """

    f0: np.ndarray
    solutions: list
    reasons: list
    f0_star: float | None
    scene: Scene

    def __len__(self) -> int:
        return len(self.solutions)

    @property
    def ok(self) -> np.ndarray:
        """Boolean mask of the loads that have an admissible solution."""
        return np.array([s is not None for s in self.solutions])

    def column(self, name: str, rows: list[dict] | None = None) -> np.ndarray:
        """One column of :meth:`rows` (or of the ``rows`` given) as an array, NaN where absent."""
        vals = [r[name] for r in (self.rows() if rows is None else rows)]
        if name in ("status", "regime", "reason"):
            return np.array(["" if v is None else v for v in vals], dtype=object)
        return np.array([np.nan if v is None or v == "" else float(v) for v in vals])

    @property
    def ratio(self) -> np.ndarray:
        return self.column("ratio")

    @property
    def wrap(self) -> np.ndarray:
        return self.column("wrap")

    def rows(self) -> list[dict]:
        """One dict per load with the keys of :data:`COLUMNS`."""
        sc = self.scene
        out = []
        for f0, sol, why in zip(self.f0, self.solutions, self.reasons):
            row = dict.fromkeys(COLUMNS)
            row.update(f0=float(f0), d=sc.d, mu=sc.mu, xi=sc.xi, ell=sc.ell)
            if sol is None:
                row.update(status="failed", reason=why)
            else:
                row.update({k: v for k, v in sol.as_dict().items() if k in row})
                row.update(status="ok", reason="")
            out.append(row)
        return out

    def to_csv(self, path) -> None:
        """Write the table (one row per load) as CSV."""
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=COLUMNS)
            w.writeheader()
            for row in self.rows():
                w.writerow({k: ("" if v is None else v) for k, v in row.items()})

    def to_npz(self, path) -> None:
        """Write the table as a numpy archive: one array per column."""
        rows = self.rows()
        np.savez(path, **{k: self.column(k, rows) if k not in ("status", "regime", "reason")
                          else np.array(self.column(k, rows), dtype=str) for k in COLUMNS},
                 f0_star=np.nan if self.f0_star is None else self.f0_star)


def _progress(n: int, progress, desc: str):
    if progress is None:
        progress = n >= 20 and sys.stderr.isatty()
    if not progress:
        return None
    from tqdm import tqdm

    return tqdm(total=n, desc=desc, unit="load", leave=False)


def sweep(f0s, d: float, mu: float, xi: float = 1.0 / 12.0, ell: float = 40.0, *, mesh: Mesh = DEFAULT_MESH,
          progress: bool | None = None, error: bool = True) -> SweepResult:
    """Solve a line of loads by continuation.

    Parameters
    ----------
    f0s : array_like, shape (n,)
        Loads, solved in this order (sorted loads continue best).
    d, mu, xi, ell : float
        The scene, as in :func:`capstan_ocp.solve`.
    mesh : Mesh, optional
    progress : bool, optional
        Show a progress bar; by default only on a terminal and for 20 loads or more.
    error : bool, optional
        Estimate every solution's error (:func:`capstan_ocp.solver.estimate_error`);
        ``False`` skips the second solve per load.

    Returns
    -------
    SweepResult
    """
    f0s = np.atleast_1d(np.asarray(f0s, dtype=float))
    scene0 = Scene(f0s[0] if f0s.size else 1.0, d, mu, xi, ell)
    for f in f0s:
        Scene(f, d, mu, xi, ell)  # validate every load before any work
    try:
        f_star, at_star = transition_force(d, mu, xi, ell, mesh=mesh, full_output=True)
        last = {"point": at_star, "arc": arc_at_transition(at_star)}
    except CapstanError:
        f_star, last = None, {"point": None, "arc": None}
    sols, reasons = [], []
    bar = _progress(len(f0s), progress, f"sweep d={d:g} mu={mu:g}")
    for f0 in f0s:
        scene = scene0.with_f0(f0)
        order = ["point", "arc"] if (f_star is None or f0 <= f_star) else ["arc", "point"]
        found, why = None, []
        for kind in order:
            for guess in (last[kind], None):  # warm start from the neighbour, then cold
                try:
                    sol = solve_regime(scene, kind, mesh=mesh, guess=guess)
                except CapstanError as exc:
                    why.append(f"{kind}: {exc}")
                    continue
                if sol.admissible:
                    found = sol
                    if error:
                        estimate_error(sol)
                else:
                    why.append(f"{kind}: violates " + ", ".join(sol.violations()))
                break
            if found is not None:
                break
        if found is not None:
            last[found.regime] = found
            sols.append(found)
            reasons.append("")
        else:
            sols.append(None)
            reasons.append(f"no admissible equilibrium at f0={f0:.6g}: " + "; ".join(why))
        if bar is not None:
            bar.update()
    if bar is not None:
        bar.close()
    return SweepResult(f0s, sols, reasons, f_star, scene0)


def _sweep_line(job: dict) -> SweepResult:
    return sweep(**job)


def sweep_many(f0s, lines: list[dict], *, executor: Executor | None = None, max_workers: int | None = None,
               mesh: Mesh = DEFAULT_MESH, error: bool = True) -> list[SweepResult]:
    """Many independent load sweeps, one per line, in separate processes.

    Parameters
    ----------
    f0s : array_like
        Loads of every line.
    lines : list of dict
        Each with keys among ``d, mu, xi, ell`` (``d`` and ``mu`` required).
    executor : concurrent.futures.Executor, optional
        Where to run the lines; it must run them in processes, not threads
        (IPOPT's MUMPS is not thread-safe). By default a local
        ProcessPoolExecutor of ``max_workers`` processes.
    max_workers : int, optional
    mesh : Mesh, optional
    error : bool, optional
        Estimate every solution's error (see :func:`sweep`).

    Returns
    -------
    list of SweepResult
        In the order of ``lines``.
    """
    jobs = [dict(f0s=np.asarray(f0s, dtype=float), mesh=mesh, progress=False, error=error, **line) for line in lines]
    for j in jobs:
        Scene(1.0, j["d"], j["mu"], j.get("xi", 1 / 12), j.get("ell", 40.0))
    if executor is not None:
        return list(executor.map(_sweep_line, jobs))
    with ProcessPoolExecutor(max_workers=max_workers) as pool:
        return list(pool.map(_sweep_line, jobs))
