"""The result of a sweep, for every scene: one table row per point, with CSV, npz and pandas.

A sweep of the cylinder (:func:`capstan_ocp.sweep`) and of a route
(:func:`capstan_ocp.sweep_route`) both return a :class:`SweepResult`. Its
table has one row per point: the scene's parameters, then the results. The
cylinder's columns are :data:`COLUMNS`; a route of n pulleys has
:func:`route_columns` ``(n)``, the same words with the pulley's index appended
(``s_b0``, ``wrap1``, the index of :func:`capstan_ocp.route_sweeps.varied`'s
``mu1`` and of the route's margins ``lambda_c1``), so that a column keeps its
name whatever the number of pulleys. On a one-pulley route the cylinder's
short name reads the same column (``res.column("s_b")`` is ``s_b0``).
"""
from __future__ import annotations

import collections
import contextlib
import csv
import io
import json
import math
import os
import re
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .as_route import read_solution
from .display import clipped, html_table, number, span
from .files import json_text
from .plot_sweeps import plot_sweep
from .routes import Pulley, Route
from .scene import SCALARS, SCENE_FIELDS, Scene
from .stability_rule import stable_word

__all__ = ["SweepResult", "Crossing", "COLUMNS", "VARY", "LoadedRoute", "route_columns", "route_row", "text_column"]

#: Parameters a sweep can run along: every number of the scene (:data:`capstan_ocp.scene.SCALARS`).
VARY = SCALARS

#: Columns of a sweep table, one row per point: the scene's parameters, then the results.
COLUMNS = (*SCENE_FIELDS, "status", "regime", "fl", "ratio", "classic",
           "s_a", "s_b", "s_c", "wrap", "lambda_a", "lambda_b", "lambda_c",
           "length_loaded_arm", "length_contact", "length_driving_arm",
           "deformed_loaded_arm", "deformed_contact", "deformed_driving_arm",
           "margin_length_arm0", "margin_length_arm1", "margin_fl", "margin_lambda_a0", "margin_lambda_b0",
           "margin_lambda_c0", "margin_curvature_a0", "margin_curvature_c0", "margin_wrap_arc0", "margin_p2_arc0",
           "margin_clearance0", "margin_self_contact", "error_ratio", "error_s_a", "error_s_b", "error_s_c", "error_wrap", "f0_star",
           "stable", "reason")
_TEXT = ("status", "regime", "stable", "reason")

#: Release 0.11's names of the margin columns (the cylinder's), read back as the route's names that
#: a table has since 0.12 (:attr:`capstan_ocp.Solution.margins`); an older table has no ``margin_fl``.
_OLD_NAMES = {"margin_" + new: "margin_" + old for old, new in (
    ("lambda_a", "lambda_a0"), ("lambda_b", "lambda_b0"), ("lambda_c", "lambda_c0"), ("curvature_a", "curvature_a0"),
    ("curvature_c", "curvature_c0"), ("wrap", "wrap_arc0"), ("p2", "p2_arc0"), ("clearance", "clearance0"))}
#: Columns an older table may lack: read back empty.
_NEWER = ("stable", "margin_fl")
_BOOL = ("extensible",)

#: A route table's parameters of pulley i (``d<i>``, ...) and its results on pulley i (``kind<i>``, ...).
ROUTE_PULLEY_PARAMETERS = ("d", "mu", "cx", "cy", "side")
ROUTE_CONTACT_COLUMNS = ("kind", "s_a", "s_b", "s_c", "wrap", "tension_in", "tension_out", "ratio",
                         "lambda_a", "lambda_b", "lambda_c", "f0_star")


def route_columns(n: int) -> tuple:
    """The columns of the table of a route of ``n`` pulleys, one row per point.

    The scene: ``f0, xi, ell, extensible``, the pull directions ``pull0x, pull0y, pullLx,
    pullLy`` and per pulley ``d<i>, mu<i>, cx<i>, cy<i>, side<i>``; then ``status``, ``regime``
    (the kinds joined by ``+``: ``"point+arc"``, ``Solution.regime``), ``fl``, ``ratio`` (fl/f0), ``classic``
    (``exp(sum mu_i phi_i)`` over the touched pulleys) and per pulley ``kind<i>``, ``s_a<i>``,
    ``s_b<i>``, ``s_c<i>``, ``wrap<i>``, ``tension_in<i>``, ``tension_out<i>``, ``ratio<i>``
    (their quotient), ``lambda_a<i>``, ``lambda_b<i>``, ``lambda_c<i>`` and ``f0_star<i>``: the
    load at which pulley i's contact changed between a point and an arc on the way from the
    previous point to this one (NaN where it did not); last ``error_ratio``, ``stable``
    (:func:`capstan_ocp.stability_rule.stable_word`: yes, no, undecided or untested) and ``reason``.
    """
    pulleys = [f"{k}{i}" for i in range(n) for k in ROUTE_PULLEY_PARAMETERS]
    contacts = [f"{k}{i}" for i in range(n) for k in ROUTE_CONTACT_COLUMNS]
    return ("f0", "xi", "ell", "extensible", "pull0x", "pull0y", "pullLx", "pullLy", *pulleys,
            "status", "regime", "fl", "ratio", "classic", *contacts, "error_ratio", "stable", "reason")


def text_column(name: str) -> bool:
    """Whether a column of a sweep table holds text (``status``, ``regime``, ``reason``, ``kind<i>``, ``side<i>``)."""
    return name in _TEXT or re.fullmatch(r"(kind|side)\d+", name) is not None


class Crossing(NamedTuple):
    """Where a cylinder sweep's contact changes between a point and an arc: the value ``v*`` of
    the swept parameter v between two neighbouring points of different kinds at which the line's
    load is the scene's transition force,

        f0*(v*) = f0,

    (:attr:`SweepResult.crossings`; along f0 itself ``v* = f0*``).

    Attributes
    ----------
    value : float
        ``v*``; NaN where it could not be located (a RuntimeWarning said why).
    before, after : int
        The indices of the two points that bracket it, in the order solved (``after`` is the
        next point with a solution: a failed point between them is skipped).
    kind_before, kind_after : str
        Their contacts, ``"point"`` and ``"arc"`` (one each).
    f0_star : float
        The transition force of the scene at ``v*``, ``f0*(v*)``: the line's load to the
        tolerance of the root (NaN where ``value`` is).
    solves : int
        The transition solves spent on it (0 along f0: the line's f0* is already known).
    """

    value: float
    before: int
    after: int
    kind_before: str
    kind_after: str
    f0_star: float
    solves: int = 0


class LoadedRoute(NamedTuple):
    """The scene of one point of a route sweep: a route and its rod at one load (the cylinder's
    :class:`~capstan_ocp.scene.Scene` holds f0 too; a :class:`~capstan_ocp.routes.RouteScene` does not)."""

    route: Route
    f0: float
    xi: float
    ell: float
    extensible: bool = False


def route_row(scene: LoadedRoute, sol, reason: str = "") -> dict:
    """One row of a route sweep's table (keys :func:`route_columns`), from a Solution or None.

    Numbers are floats, None where the point has none (an arc's ``s_a<i>``, a failed point's
    results), as in the cylinder's rows.
    """
    n = len(scene.route.pulleys)
    row = dict.fromkeys(route_columns(n))
    (e0x, e0y), (eLx, eLy) = scene.route.pull0, scene.route.pullL
    values = dict(f0=scene.f0, xi=scene.xi, ell=scene.ell, pull0x=e0x, pull0y=e0y, pullLx=eLx, pullLy=eLy)
    for i, q in enumerate(scene.route.pulleys):
        values.update({f"d{i}": q.d, f"mu{i}": q.mu, f"cx{i}": q.center[0], f"cy{i}": q.center[1]})
        row[f"side{i}"] = q.side
    row.update(extensible=bool(scene.extensible), status="failed" if sol is None else "ok",
               reason=reason if sol is None else "", stable=stable_word(sol))
    if sol is not None:
        values.update(fl=sol.fl, ratio=sol.ratio, classic=sol.classic,
                      error_ratio=sol.error["ratio"] if sol.error else math.nan)
        row["regime"] = sol.regime  # (the kinds joined by "+": Solution.regime)
        crossed = sol.stats.get("transitions", {})
        for c in sol.contacts:
            i = c.pulley
            row[f"kind{i}"] = c.kind
            values.update({f"s_a{i}": c.s_a, f"s_b{i}": c.s_b, f"s_c{i}": c.s_c, f"wrap{i}": c.wrap,
                           f"tension_in{i}": c.tension_in, f"tension_out{i}": c.tension_out,
                           f"ratio{i}": c.ratio, f"f0_star{i}": crossed.get(i)})
            values.update({f"lambda_{j[0]}{i}": v for j, v in c.lambdas.items()})  # joints a<i>, b<i>, c<i>
    row.update({k: None if v is None or math.isnan(v) else float(v) for k, v in values.items()})
    return row


def _route_scene(r: dict, n: int) -> LoadedRoute:
    pulleys = [Pulley((r[f"cx{i}"], r[f"cy{i}"]), r[f"d{i}"], r[f"mu{i}"], r[f"side{i}"]) for i in range(n)]
    route = Route(pulleys, (r["pull0x"], r["pull0y"]), (r["pullLx"], r["pullLy"]))
    return LoadedRoute(route, r["f0"], r["xi"], r["ell"], bool(r["extensible"]))


def _pulleys_of(columns) -> int | None:
    """The number of pulleys of a route table's columns, or None for the cylinder's table."""
    n = sum(1 for c in columns if re.fullmatch(r"kind\d+", c))
    return n or None


@dataclass
class SweepResult:
    """Solutions of one sweep, in the order of its points; a sequence of solutions or None.

    ``len(res)``, ``res[i]`` (the Solution, or None where the point failed) and
    iteration work as on a list; columns come as arrays (``res.ratio``,
    ``res.column("s_b")``), tables as CSV, npz or a pandas DataFrame, and
    :meth:`plot` draws a column against the swept parameter.

    The table's columns (:attr:`columns`) are :data:`COLUMNS` for the cylinder and
    :func:`route_columns` for a route.

    A result read back with :meth:`from_csv` holds the table only: every column is
    there, the profiles are not (``res[i]`` is None, ``res.ok`` comes from the
    ``status`` column). :meth:`from_npz` restores the cylinder's solutions themselves
    (:meth:`Solution.to_dict` is stored beside the table); a route's archive holds its table.

    Attributes
    ----------
    vary : str
        The parameter that varies along the line (``"f0"``, ``"d"``, ..., on a route ``"mu1"``, ...).
    values : ndarray, shape (n,)
        Its values, in the order solved.
    scenes : list of Scene or LoadedRoute
        The scene of each point.
    solutions : list of Solution or None
    reasons : list of str
        Empty where a point succeeded; otherwise the one-line reason, in the words of a single
        solve (:func:`capstan_ocp.sweep`'s ``explain``).
    details : list of str
        The solver's detail behind each reason (empty where a point succeeded, or read back
        from a table).
    f0_stars : ndarray, shape (n,)
        The cylinder's transition force at each point's scene (NaN where it was not found, and on
        a route: its transitions are the columns ``f0_star<i>``, :attr:`transitions`).
    stats : dict
        ``wall_time`` of the sweep and the ``method`` counts of the accepted solves.
    columns : tuple of str
        The table's columns.
    located : list of Crossing or None
        What :attr:`crossings` returns (None: not located, as on a route or from a CSV file).

    Examples
    --------
    >>> import capstan_ocp as co
    >>> res = co.sweep([0.002, 0.02], 5.0, 0.35, error=False)
    >>> back = co.SweepResult.from_csv(res.to_csv())
    >>> list(back.column("regime")), bool((back.ratio == res.ratio).all()), back[0] is None
    (['point', 'arc'], True, True)
    """

    vary: str
    values: np.ndarray
    scenes: list
    solutions: list
    reasons: list
    f0_stars: np.ndarray
    stats: dict = field(default_factory=dict)
    table: list | None = field(default=None, repr=False)
    details: list = field(default_factory=list, repr=False)
    columns: tuple = field(default=COLUMNS, repr=False)
    located: list | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return len(self.solutions)

    def __getitem__(self, i):
        return self.solutions[i]

    def __iter__(self):
        return iter(self.solutions)

    @property
    def pulleys(self) -> int | None:
        """The number of pulleys of a route sweep; None for the cylinder's."""
        return _pulleys_of(self.columns)

    @property
    def scene(self):
        """The scene of the first point."""
        return self.scenes[0]

    @property
    def f0(self) -> np.ndarray:
        """The load at each point."""
        return np.array([s.f0 for s in self.scenes])

    @property
    def f0_star(self):
        """The line's transition force: a float when f0 varies (one scene), else the array per point."""
        if self.vary == "f0":
            v = self.f0_stars[0] if len(self.f0_stars) else np.nan
            return None if np.isnan(v) else float(v)
        return self.f0_stars

    @property
    def transitions(self) -> dict:
        """Along f0: pulley index -> the load at which its contact changed between a point and an
        arc (the last, if it changed more than once); on the cylinder ``{0: f0*}`` (its one
        pulley, as a one-pulley route's), empty if f0* is not known or f0 is not swept.

        Its values are loads: along another parameter it is empty, and the value of that
        parameter at which the contact changes is :attr:`crossings`."""
        if self.pulleys is None:
            star = self.f0_star if self.vary == "f0" else None
            return {} if star is None else {0: star}
        rows = self.rows()
        out = {}
        for i in range(self.pulleys):
            found = self.column(f"f0_star{i}", rows)
            found = found[np.isfinite(found)]
            if found.size:
                out[i] = float(found[-1])
        return out

    @property
    def crossings(self) -> list:
        """Where the cylinder's contact changes between a point and an arc along the line: one
        :class:`Crossing` per pair of neighbouring points (with solutions) of different kinds.

        Along a parameter v other than f0 (d, mu, xi, ell, phi) at the line's load f0, the
        crossing is the value v* between the two points at which that load is the transition
        force of the scene at v*,

            h(v*) = f0*(v*) - f0 = 0,

        with f0*(v) the scene's :func:`capstan_ocp.transition_force` (a point contact below it,
        f0 < f0*, an arc above). :func:`capstan_ocp.sweep` locates it by Brent's method
        (:func:`capstan_ocp.roots.brent_root`, on ``ln(f0*(v)/f0)``, whose zero and sign are
        h's) from the two points' own f0*, to ``|dv*| <= 1e-10 |v*|``
        (:data:`capstan_ocp.sweep_crossings.CROSSING_RTOL`): one transition solve per iteration, about
        five per crossing, none on a line without a change of kind. Along f0, v* is the line's
        f0* itself (:attr:`transitions`, no solve). NaN (with a RuntimeWarning naming the
        bracket) where f0* is not found at a point or an iterate, or h has no change of sign
        over the bracket, or its signs disagree with the kinds: never a wrong number.

        Returns
        -------
        list of Crossing
            In the order of the points; empty where the kind does not change. Empty on a
            route's sweep (:func:`capstan_ocp.sweep_route`: not located there; its transition
            loads along f0 are :attr:`transitions`) and on a table read back from a CSV file
            (the table's rows hold no crossing; :meth:`to_npz` keeps them).

        Examples
        --------
        >>> import capstan_ocp as co
        >>> res = co.sweep([1.5, 2.5], vary="d", mu=0.35, f0=0.02, error=False)
        >>> [(c.kind_before, c.kind_after, round(c.value, 6)) for c in res.crossings]
        [('point', 'arc', 1.502801)]
        """
        return list(self.located or [])

    @property
    def ok(self) -> np.ndarray:
        """Boolean mask of the points that have an admissible solution."""
        if self.table is not None:
            return np.array([r["status"] == "ok" for r in self.table], dtype=bool)
        return np.array([s is not None for s in self.solutions], dtype=bool)

    @property
    def text_columns(self) -> tuple:
        """The columns that hold text, not numbers."""
        return tuple(c for c in self.columns if text_column(c))

    def column_name(self, name: str) -> str:
        """A column's name in this table: on a one-pulley route the cylinder's ``s_b`` is ``s_b0``."""
        if name not in self.columns and self.pulleys == 1 and f"{name}0" in self.columns:
            return f"{name}0"
        if name not in self.columns:
            shown = ", ".join(self.columns[:50]) + (", ..." if len(self.columns) > 50 else "")
            raise ValueError(f"name must be a column of the sweep table ({shown}), got {name!r}")
        return name

    def column(self, name: str, rows: list[dict] | None = None) -> np.ndarray:
        """One column of :meth:`rows` (or of the ``rows`` given) as an array, NaN where absent."""
        name = self.column_name(name)
        vals = [r[name] for r in (self.rows() if rows is None else rows)]
        if text_column(name):
            return np.array(["" if v is None else v for v in vals], dtype=object)
        if name in _BOOL:
            return np.array([bool(v) for v in vals], dtype=bool)
        return np.array([np.nan if v is None or v == "" else float(v) for v in vals])

    @property
    def ratio(self) -> np.ndarray:
        return self.column("ratio")

    @property
    def wrap(self) -> np.ndarray:
        return self.column("wrap")

    def rows(self) -> list[dict]:
        """One dict per point with the keys of :attr:`columns`."""
        if self.table is not None:
            return [dict(r) for r in self.table]
        if self.pulleys is not None:
            return [route_row(sc, sol, why) for sc, sol, why in zip(self.scenes, self.solutions, self.reasons)]
        out = []
        for sc, sol, why, fs in zip(self.scenes, self.solutions, self.reasons, self.f0_stars):
            row = dict.fromkeys(COLUMNS)
            row.update({k: getattr(sc, k) for k in SCENE_FIELDS})
            row.update(classic=sc.classic, f0_star=None if np.isnan(fs) else float(fs))
            if sol is None:
                row.update(status="failed", reason=why, stable="")
            else:
                row.update({k: v for k, v in sol.as_dict().items() if k in row and k != "extensible"})
                row.update(status="ok", reason="", stable=stable_word(sol))
            out.append(row)
        return out

    def to_csv(self, path=None) -> str | None:
        """Write the table (one row per point) as CSV to ``path``; without a path, return it as text."""
        buf = io.StringIO() if path is None else None
        with (contextlib.nullcontext(buf) if path is None else open(path, "w", newline="")) as fh:
            w = csv.DictWriter(fh, fieldnames=self.columns)
            w.writeheader()
            for row in self.rows():
                w.writerow({k: ("" if v is None else repr(v) if isinstance(v, float) else v) for k, v in row.items()})
        return None if buf is None else buf.getvalue()

    def to_npz(self, path) -> None:
        """Write the table as a numpy archive: one array per column, ``vary``, each of the
        cylinder's solutions as JSON (a route's archive holds its table), and the cylinder's
        :attr:`crossings` as JSON (``crossings``: a list of :class:`Crossing` fields)."""
        rows = self.rows()
        keep = self.table is None and self.pulleys is None
        sols = ["" if s is None else json_text(s.to_dict()) for s in self.solutions] if keep else []
        extra = {} if self.located is None else {"crossings": np.array(json.dumps([c._asdict() for c in self.located]))}
        np.savez(path, **{k: np.array(self.column(k, rows), dtype=str) if text_column(k) else self.column(k, rows)
                          for k in self.columns}, vary=np.array(self.vary), solutions=np.array(sols, dtype=str), **extra)

    @classmethod
    def _from_rows(cls, rows: list[dict], vary: str | None, columns: tuple,
                   solutions: list | None = None) -> "SweepResult":
        if not rows:
            raise ValueError("the table has no rows")
        n = _pulleys_of(columns)
        # The parameters the line may run along: the scene's numbers (a route's: f0, xi, ell, d<i>, ...).
        params = VARY if n is None else ("f0", "xi", "ell", *(f"{k}{i}" for i in range(n) for k in ("d", "mu", "cx", "cy")))
        if vary is None:  # the parameter that changes along the line (f0 for a single point)
            moving = [k for k in params if len({r[k] for r in rows}) > 1]
            vary = moving[0] if len(moving) == 1 else "f0"
        if vary not in params:
            raise ValueError(f"vary must be one of {', '.join(params)}, got {vary!r}")
        if n is None:
            scenes = [Scene(**{k: r[k] for k in SCENE_FIELDS}) for r in rows]
            stars = np.array([np.nan if r["f0_star"] is None else r["f0_star"] for r in rows], dtype=float)
        else:
            scenes = [_route_scene(r, n) for r in rows]
            stars = np.full(len(rows), np.nan)
        values = np.array([r[vary] for r in rows], dtype=float)
        reasons = [r["reason"] or "" for r in rows]
        if solutions is not None:
            return cls(vary, values, scenes, solutions, reasons, stars, columns=columns)
        return cls(vary, values, scenes, [None] * len(rows), reasons, stars, table=rows, columns=columns)

    @staticmethod
    def _columns_of(names, what: str) -> tuple:
        """The table's columns from a file's column names, every expected one checked."""
        names = list(names or [])
        n = _pulleys_of(names)
        want = COLUMNS if n is None else route_columns(n)
        missing = [c for c in want if c not in names and _OLD_NAMES.get(c) not in names and c not in _NEWER]
        if missing:
            raise ValueError(f"{what}: columns {', '.join(missing)} are missing")
        return want

    @staticmethod
    def _parsed(name: str, v):
        """A cell read back: text, a bool, or a float (None where empty or NaN)."""
        if text_column(name):
            return str(v)
        if name in _BOOL:
            return v in ("True", "1") if isinstance(v, str) else bool(v)
        if isinstance(v, str):
            return None if v == "" else float(v)
        return None if np.isnan(v) else float(v)

    @classmethod
    def from_csv(cls, source, vary: str | None = None) -> "SweepResult":
        """The table that :meth:`to_csv` wrote, from a path or CSV text (the profiles are not in it).

        Parameters
        ----------
        source : str or path-like
            A CSV file, or its text: a cylinder's table (:data:`COLUMNS`) or a route's
            (:func:`route_columns`, the number of pulleys read from its ``kind<i>`` columns).
        vary : str, optional
            The swept parameter; by default the one parameter column that changes along the rows.
        """
        text = str(source)
        if "\n" not in text:
            if not os.path.exists(text):
                raise ValueError(f"source: no such file {text!r}, and not CSV text")
            with open(text, newline="") as fh:
                text = fh.read()
        reader = csv.DictReader(io.StringIO(text))
        columns = cls._columns_of(reader.fieldnames, "source is not a sweep table")
        rows = [{k: cls._parsed(k, raw.get(k, raw.get(_OLD_NAMES.get(k, ""), ""))) for k in columns} for raw in reader]
        return cls._from_rows(rows, vary, columns)

    @classmethod
    def from_npz(cls, path) -> "SweepResult":
        """The sweep that :meth:`to_npz` wrote, with the cylinder's solutions (profiles,
        sensitivities) and :attr:`crossings` restored (an archive older than release 0.15 has
        none); a route's holds its table."""
        with np.load(path, allow_pickle=False) as z:
            columns = cls._columns_of([k for k in z.files if k not in ("vary", "solutions", "crossings")],
                                      "path is not a sweep archive")
            cols = {k: z[k] if k in z.files else z[_OLD_NAMES[k]] if _OLD_NAMES.get(k) in z.files
                    else np.full(len(z["f0"]), "") for k in columns}
            vary = str(z["vary"])
            sols = [str(v) for v in z["solutions"]] if "solutions" in z.files else []
            located = [Crossing(**c) for c in json.loads(str(z["crossings"]))] if "crossings" in z.files else None
        n = len(cols[columns[0]])  # (the rows of the first column: f0's, a drive's factor)
        rows = [{k: cls._parsed(k, cols[k][i]) for k in columns} for i in range(n)]
        solutions = None
        if len(sols) == n and columns == COLUMNS:
            solutions = [read_solution(json.loads(t)) if t else None for t in sols]  # (release 0.11's too)
            for sol, r in zip(solutions, rows):  # (a verdict is not in a solution's JSON: the table's is kept)
                if sol is not None and r["stable"] not in ("", "untested"):
                    sol.stats["stable"] = r["stable"]
        res = cls._from_rows(rows, vary, columns, solutions)
        res.located = located
        return res

    def plot(self, y: str = "ratio", ax=None, classic: bool = True):
        """Draw a column against the swept parameter, f0* (each pulley's, on a route) marked and
        the classic law dotted.

        See :func:`capstan_ocp.plot_sweeps.plot_sweep`; returns the Axes.
        """
        return plot_sweep(self, y=y, ax=ax, classic=classic)

    def fixed(self) -> str:
        """The scene's numbers that do not vary along the line, as ``name=value`` text."""
        sc = self.scene
        if self.pulleys is None:
            fixed = {k: getattr(sc, k) for k in SCALARS if k != self.vary}
            return (", ".join(f"{k}={number(v)}" for k, v in fixed.items())
                    + (", extensible" if sc.extensible else ""))
        fixed = {k: getattr(sc, k) for k in ("f0", "xi", "ell") if k != self.vary}
        return (f"{self.pulleys} pulle{'y' if self.pulleys == 1 else 'ys'}, "
                + ", ".join(f"{k}={number(v)}" for k, v in fixed.items())
                + (", extensible" if sc.extensible else ""))

    def _summary_rows(self) -> list[tuple[str, str]]:
        rows = self.rows()
        regimes = collections.Counter(r["regime"] for r in rows if r["status"] == "ok")
        ok = int(self.ok.sum())
        out = [("points", f"{len(rows)} along {self.vary}: {ok} admissible ("
                          + ", ".join(f"{k} {v}" for k, v in sorted(regimes.items())) + f"), {len(rows) - ok} failed"),
               (self.vary, span(self.column(self.vary, rows))),
               ("scene", self.fixed()),
               ("fl/f0", span(self.column("ratio", rows)))]
        if self.pulleys is None:
            out.append(("f0*", number(self.f0_star) if self.vary == "f0" else span(self.f0_stars)))
            if self.vary != "f0" and self.crossings:  # (along f0 the crossing is f0* itself)
                deg = (lambda v: f" rad ({number(math.degrees(v))} deg)") if self.vary == "phi" else (lambda v: "")
                out.append((f"{self.vary}*", ", ".join(
                    f"{number(c.value)}{deg(c.value)} ({c.kind_before} to {c.kind_after}, points {c.before}-{c.after})"
                    for c in self.crossings)))
        elif self.transitions:
            out.append(("f0*", ", ".join(f"pulley {i} {number(v)}" for i, v in self.transitions.items())))
        if self.table is not None:
            out.append(("loaded", "table only (from a file): no solutions"))
        if "wall_time" in self.stats:
            out.append(("wall time", f"{self.stats['wall_time']:.3g} s"))
        return out

    def __repr__(self) -> str:
        lines = ["SweepResult (.rows(), .column(name), .to_csv(), .to_pandas(), .plot())"]
        lines += [f"  {k:<9s} {v}" for k, v in self._summary_rows()]
        fails = [r for r in self.reasons if r]
        if fails:
            lines.append(f"  first failure: {fails[0][:110]}")
        return clipped(lines)

    def _repr_html_(self) -> str:
        rows = self.rows()
        pick = list(range(len(rows))) if len(rows) <= 10 else [0, 1, 2, 3, 4, -5, -4, -3, -2, -1]
        if self.pulleys is None:
            cols = (self.vary, "status", "regime", "ratio", "wrap", "s_a", "s_b", "s_c")
        else:
            cols = (self.vary, "status", "regime", "ratio", *(f"wrap{i}" for i in range(min(self.pulleys, 4))))
        body = [tuple(number(rows[i][c]) if not text_column(c) else (rows[i][c] or "") for c in cols) for i in pick]
        if len(rows) > 10:
            body.insert(5, ("...",) * len(cols))
        return html_table("capstan_ocp SweepResult", self._summary_rows(), header=cols, body=body)

    def to_pandas(self):
        """The table as a pandas DataFrame (needs the optional extra: ``pip install capstan_ocp[pandas]``)."""
        try:
            import pandas as pd
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas needs pandas: pip install 'capstan_ocp[pandas]'") from exc
        rows = self.rows()
        return pd.DataFrame({k: self.column(k, rows) if not text_column(k) else [r[k] or "" for r in rows]
                             for k in self.columns})
