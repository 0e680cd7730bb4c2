"""A belt drive along its load: the torque sweep of creep theory, up to gross slip.

:func:`sweep_drive` solves a drive (:func:`capstan_ocp.string_drive`) with every load torque
scaled by each of a sequence of factors, and stops at gross slip, located directly
(:func:`capstan_ocp.drive_string.gross_slip`, docs/drives.md (6)); its :class:`DriveSweep` holds
the per-point solutions and their table, with the plot of the creep curve
(:func:`capstan_ocp.plot_drives.plot_drive_sweep`).
"""
from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field, replace

import numpy as np

from .display import html_table, number, span
from .drive_string import gross_slip, gross_slip_reason, string_drive
from .drives import BeltDrive
from .errors import NoEquilibriumError
from .pulleys import Pulley
from .sweep_results import SweepResult, text_column

__all__ = ["DriveSweep", "sweep_drive", "scaled_drive", "drive_columns", "drive_row"]

#: Up to how many ulps below ``lambda*`` the sweep's last point may sit: at ``lambda*`` itself the
#: limit of (6), recomputed on the scaled drive, can round a few ulps below 1 and be refused.
LIMIT_ULPS = 1024


def scaled_drive(drive: BeltDrive, factor: float) -> BeltDrive:
    """The drive with every load torque multiplied by ``factor``: its :attr:`BeltDrive.factor` times
    ``factor``, the pulleys' torques (the load's direction) kept, at ``factor = 0`` too."""
    return replace(drive, factor=drive.factor * factor)


#: A drive table's scene: the factor (the swept parameter), then the drive's numbers.
DRIVE_SCENE = ("factor", "driver", "pretension", "length", "speed")
#: A drive table's parameters of pulley i (``cx<i>``, ...: the pulleys' torques at factor 1 as
#: ``torque<i>``) and its results on pulley i (``wrap<i>``, ...; the shaft load's x and y).
DRIVE_PULLEY_PARAMETERS = ("cx", "cy", "d", "mu", "side", "torque")
DRIVE_CONTACT_COLUMNS = ("wrap", "slip", "adhesion", "creep", "speed_ratio", "shaft_x", "shaft_y")


def drive_columns(n: int) -> tuple:
    """The columns of the table of a sweep of a drive of ``n`` pulleys, one row a point.

    The scene, as :class:`~capstan_ocp.sweep_results.SweepResult`'s tables begin: ``factor`` (the
    swept parameter, :attr:`BeltDrive.factor`), ``driver``, ``pretension``, ``length`` (the one
    not given empty), ``speed``, and per pulley ``cx<i>, cy<i>, d<i>, mu<i>, side<i>, torque<i>``
    (its torque at factor 1); then ``status``, ``driver_torque`` (EA H), ``T<j>`` (span j's
    tension, EA), per pulley ``wrap<i>``, ``slip<i>``, ``adhesion<i>`` (rad), ``creep<i>``,
    ``speed_ratio<i>``, ``shaft_x<i>``, ``shaft_y<i>`` (the shaft load, EA), last ``at_limit``
    (1 on the gross-slip row, else 0) and ``reason``.
    """
    pulleys = [f"{k}{i}" for i in range(n) for k in DRIVE_PULLEY_PARAMETERS]
    contacts = [f"{k}{i}" for i in range(n) for k in DRIVE_CONTACT_COLUMNS]
    return (*DRIVE_SCENE, *pulleys, "status", "driver_torque", *(f"T{j}" for j in range(n)), *contacts,
            "at_limit", "reason")


def drive_row(drive: BeltDrive, sol, at_limit: bool) -> dict:
    """One row of a drive sweep's table (keys :func:`drive_columns`) from the drive at its factor and its solve."""
    n = len(drive.pulleys)
    row = dict.fromkeys(drive_columns(n))
    values = dict(factor=drive.factor, driver=drive.driver, pretension=drive.pretension, length=drive.length,
                  speed=drive.speed, driver_torque=sol.driver_torque, at_limit=1.0 if at_limit else 0.0)
    for i, (q, c) in enumerate(zip(drive.pulleys, sol.contacts)):
        row[f"side{i}"] = q.side
        values.update({f"cx{i}": q.center[0], f"cy{i}": q.center[1], f"d{i}": q.d, f"mu{i}": q.mu,
                       f"torque{i}": q.torque, f"wrap{i}": c.wrap, f"slip{i}": c.slip, f"adhesion{i}": c.adhesion,
                       f"creep{i}": sol.creep[i], f"speed_ratio{i}": sol.speed_ratio[i],
                       f"shaft_x{i}": sol.shaft_loads[i, 0], f"shaft_y{i}": sol.shaft_loads[i, 1]})
        values[f"T{i}"] = sol.spans[i].tension
    row.update({k: None if v is None else float(v) for k, v in values.items()})
    row.update(status="ok", reason="")
    return row


def _scene_of(r: dict, n: int) -> BeltDrive:
    """The drive of one row of a drive table (:func:`drive_columns`)."""
    pulleys = [Pulley((r[f"cx{i}"], r[f"cy{i}"]), r[f"d{i}"], r[f"mu{i}"], r[f"side{i}"], r[f"torque{i}"])
               for i in range(n)]
    return BeltDrive(pulleys, int(r["driver"]), r["pretension"], r["length"], r["speed"], r["factor"])


def _count(columns) -> int:
    """The number of pulleys of a drive table's columns (its ``side<i>`` columns)."""
    return sum(1 for c in columns if re.fullmatch(r"side\d+", c))


def _per_pulley(name: str, doc: str) -> property:
    """A DriveSweep attribute that is the table's columns ``<name>0 .. <name>N-1``, shape (n, N)."""
    return property(lambda self: self._per(name), doc=doc)


class _Columns(tuple):
    """The table's column names (:attr:`SweepResult.columns`), and, called, the columns by name
    (:meth:`DriveSweep.columns` of release 0.9: ``{name: array}``)."""

    def __new__(cls, names, sweep):
        out = super().__new__(cls, names)
        out.sweep = sweep
        return out

    def __call__(self) -> dict:
        rows = self.sweep.rows()
        return {name: self.sweep.column(name, rows) for name in self if not text_column(name)}


@dataclass(repr=False, eq=False)
class DriveSweep(SweepResult):
    """A drive's steady states along its load: a :class:`~capstan_ocp.sweep_results.SweepResult`
    along the factor on the pulleys' torques, one row a point (:func:`drive_columns`).

    As every sweep's: ``len(res)``, ``res[i]`` (the :class:`DriveSolution`; None read back from
    a file), ``res.column(name)``, ``rows()``, ``to_csv``/``from_csv``, ``to_npz``/``from_npz``
    (the table), ``to_pandas()``, ``plot()``. A table read back rebuilds each row's drive
    (``scenes``) and the limit from it (:func:`capstan_ocp.drive_string.gross_slip`); ``skipped``
    and ``stopped`` are not in the file.

    Attributes
    ----------
    drive : BeltDrive
        The drive swept (its pulleys' torques are the loads at factor 1).
    factors : ndarray, shape (n,)
        The factors solved, increasing (``values``, ``vary == "factor"``); the last one is
        ``max_factor`` (to a few ulps) when the factors asked reached past it (``at_limit``).
    solutions : tuple of DriveSolution
        One per factor.
    driver_torque : ndarray, shape (n,)
        The motor's torque, EA H: ``factor`` times the drive's at factor 1.
    tensions, slip, adhesion, creep, speed_ratio : ndarray, shape (n, N)
        Per point and per span (tensions, EA) or per pulley (the arcs in rad, the creep
        ``1 - omega_k R_k / (omega_d R_d)``, the speed ratio): the table's columns ``T<j>``,
        ``slip<i>``, ...
    shaft_loads : ndarray, shape (n, N, 2)
        The belt's force on each pulley, EA.
    wraps : ndarray, shape (N,)
        Each pulley's wrap, rad (the slip arc's ceiling).
    max_factor, max_torque : float
        Gross slip: ``lambda*`` and the driver's torque there (:attr:`DriveSolution.max_torque`).
    slips_first : int
        The pulley whose slip arc fills its wrap at ``lambda*``.
    at_limit : bool
        Whether the last row is the gross-slip state.
    skipped : ndarray
        The factors asked beyond ``lambda*``: not solved, since no steady state exists there.
    stopped : str or None
        Why the sweep ended before the last factor asked (gross slip), None if it reached it.
    columns : tuple of str
        The table's columns (:func:`drive_columns`); ``res.columns()`` gives them by name, as
        arrays (the text columns ``status``, ``side<i>``, ``reason`` left out).
    """

    drive: BeltDrive | None = None
    max_factor: float = math.nan
    max_torque: float = math.nan
    slips_first: int | None = None
    at_limit: bool = False
    skipped: np.ndarray = field(default_factory=lambda: np.zeros(0))
    stopped: str | None = None

    def __post_init__(self):
        self.columns = _Columns(self.columns, self)
        self._rows = None

    @property
    def pulleys(self) -> int:
        """The number of pulleys of the drive."""
        return _count(self.columns)

    def rows(self) -> list[dict]:
        """One dict per point with the keys of :attr:`columns`."""
        if self.table is not None:
            return [dict(r) for r in self.table]
        if self._rows is None:
            last = len(self.solutions) - 1
            self._rows = [drive_row(d, s, self.at_limit and k == last)
                          for k, (d, s) in enumerate(zip(self.scenes, self.solutions))]
        return [dict(r) for r in self._rows]

    def _per(self, name: str) -> np.ndarray:
        rows = self.rows()
        return np.column_stack([self.column(f"{name}{i}", rows) for i in range(self.pulleys)])

    @property
    def factors(self) -> np.ndarray:
        return np.asarray(self.values, dtype=float)

    @property
    def driver_torque(self) -> np.ndarray:
        return self.column("driver_torque")

    tensions = _per_pulley("T", "Span j's tension ``T<j>``, EA, shape (n, N).")
    slip = _per_pulley("slip", "Each pulley's slip arc ``slip<i>``, rad, shape (n, N).")
    adhesion = _per_pulley("adhesion", "Each pulley's adhesion arc ``adhesion<i>``, rad, shape (n, N).")
    creep = _per_pulley("creep", "Each pulley's creep ``creep<i>``, ``1 - omega_k R_k / (omega_d R_d)``, shape (n, N).")
    speed_ratio = _per_pulley("speed_ratio", "``omega_k R_k / (omega_d R_d)`` per pulley, shape (n, N).")

    @property
    def shaft_loads(self) -> np.ndarray:
        return np.stack([self._per("shaft_x"), self._per("shaft_y")], axis=-1)

    @property
    def wraps(self) -> np.ndarray:
        return self._per("wrap")[0]

    def as_dict(self) -> dict:
        """The table as plain lists, with the limit and the reason the sweep stopped."""
        return {"factor": self.factors.tolist(), "driver_torque": self.driver_torque.tolist(),
                "tensions": self.tensions.tolist(), "slip": self.slip.tolist(), "adhesion": self.adhesion.tolist(),
                "creep": self.creep.tolist(), "speed_ratio": self.speed_ratio.tolist(),
                "shaft_loads": self.shaft_loads.tolist(), "wraps": self.wraps.tolist(),
                "max_factor": self.max_factor, "max_torque": self.max_torque, "slips_first": self.slips_first,
                "at_limit": self.at_limit, "skipped": self.skipped.tolist(), "stopped": self.stopped}

    def to_csv(self, path=None) -> str:
        """The table as CSV (:meth:`SweepResult.to_csv`: one row a point, numbers by ``repr``, to the
        bit), written to ``path`` if given; returns the text. :meth:`from_csv` reads it back, and so
        does ``numpy.genfromtxt(path, delimiter=",", names=True)`` (its numeric columns)."""
        text = super().to_csv()
        if path is not None:
            with open(path, "w", newline="") as fh:
                fh.write(text)
        return text

    @staticmethod
    def _columns_of(names, what: str) -> tuple:
        """The table's columns from a file's column names, every expected one checked."""
        names = list(names or [])
        n = _count(names)
        missing = [c for c in drive_columns(max(n, 2)) if c not in names]
        if missing:
            raise ValueError(f"{what}: columns {', '.join(missing)} of a drive sweep are missing")
        return drive_columns(n)

    @classmethod
    def _from_rows(cls, rows: list[dict], vary: str | None, columns: tuple, solutions=None) -> "DriveSweep":
        """A sweep read back: each row's drive rebuilt, the limit located on the first (6)."""
        if not rows:
            raise ValueError("the table has no rows")
        if vary not in (None, "factor"):
            raise ValueError(f"vary must be 'factor' (a drive sweep runs along the factor on its torques), got {vary!r}")
        n = _count(columns)
        scenes = [_scene_of(r, n) for r in rows]
        drive = replace(scenes[0], factor=1.0)
        lam, first = gross_slip(drive)
        return cls("factor", np.array([r["factor"] for r in rows], dtype=float), scenes, [None] * len(rows),
                   [r["reason"] or "" for r in rows], np.full(len(rows), np.nan), table=rows, columns=columns,
                   drive=drive, max_factor=lam, max_torque=None if lam is None else lam * drive.unit_driver_torque,
                   slips_first=first, at_limit=bool(rows[-1]["at_limit"]))

    def plot(self, axes=None, *, y: str | None = None, ax=None):
        """The creep curve: creep and slip arcs against the driver torque, the gross-slip torque
        marked (:func:`capstan_ocp.plot_drives.plot_drive_sweep`); returns the two Axes. With a
        column's name (``res.plot("T1")`` or ``y="T1"``), that column against the driver torque on
        one Axes (``ax``), as :meth:`SweepResult.plot` draws a column."""
        from .plot_drives import plot_drive_column, plot_drive_sweep

        if isinstance(axes, str):
            y, axes = axes, None
        if y is None:
            return plot_drive_sweep(self, axes=axes)
        return plot_drive_column(self, y, ax=ax)

    def fixed(self) -> str:
        """The drive's numbers that do not vary along the line, as ``name=value`` text."""
        d = self.drive
        given = "pretension" if d.pretension is not None else "length"
        return (f"{len(d.pulleys)} pulleys, driver {d.driver}, {given}={number(getattr(d, given))}, "
                f"speed={number(d.speed)}")

    def _summary_rows(self) -> list[tuple[str, str]]:
        out = [("points", f"{len(self)} along the factor on the loads, {span(self.factors)}"),
               ("scene", self.fixed()),
               ("driver torque", f"{span(self.driver_torque)} EA H"),
               ("gross slip", "-" if self.slips_first is None else
                f"{number(self.max_torque)} EA H (x{number(self.max_factor)}, pulley {self.slips_first})")]
        if self.stopped:
            out.append(("stopped", self.stopped))
        if self.table is not None:
            out.append(("loaded", "table only (from a file): no solutions"))
        return out

    def _repr_html_(self) -> str:
        rows = self.rows()
        pick = list(range(len(rows))) if len(rows) <= 10 else [0, 1, 2, 3, 4, -5, -4, -3, -2, -1]
        cols = ("factor", "driver_torque", *(f"T{j}" for j in range(min(self.pulleys, 4))),
                *(f"slip{i}" for i in range(min(self.pulleys, 4))))
        body = [tuple(number(rows[i][c]) for c in cols) for i in pick]
        if len(rows) > 10:
            body.insert(5, ("...",) * len(cols))
        return html_table("capstan_ocp DriveSweep", self._summary_rows(), header=cols, body=body)

    def __repr__(self) -> str:
        # (the stop's reason restates the limit: only the factors left unsolved are added)
        end = f"; {len(self.skipped)} factors past it not solved" if len(self.skipped) else ""
        return (f"DriveSweep({len(self.factors)} points, driver torque {self.driver_torque[0]:.4g} .. "
                f"{self.driver_torque[-1]:.4g} EA H; gross slip at {self.max_torque:.6g} EA H "
                f"(x{self.max_factor:.6g}, pulley {self.slips_first}){end})")


def sweep_drive(drive: BeltDrive, factors, limit: bool = True) -> DriveSweep:
    """Solve a drive along its load, every load torque scaled by each factor, up to gross slip.

    The load is swept by a common factor on the given torques, not by setting one torque: a
    drive's machines keep the proportions of their loads as the duty rises (a serpentine's
    alternator, pump and compressor, or one load on two pulleys), and one factor is the
    parameter of the gross-slip limit itself. With the factor ``lambda`` the span tensions are
    ``t + lambda o`` (docs/drives.md (1), ``o`` the offsets at factor 1), each pulley's slip arc
    ``beta_s,i = |ln(T_out,i / T_in,i)| / mu_i`` grows with ``lambda``, and the drive slips grossly
    at ``lambda*``, where the first slip arc fills its wrap (6). A single load is swept by the
    same rule (its factor is its torque over the given one).

    Parameters
    ----------
    drive : BeltDrive
        At least one pulley with a load torque (the torques at factor 1; the drive's own
        :attr:`BeltDrive.factor` is not read).
    factors : array_like, shape (n,)
        Factors on the pulleys' torques (the drive's :attr:`BeltDrive.factor` at each point),
        finite, ``>= 0`` and increasing (0: no torque, every span at the pretension).
    limit : bool, optional
        When the factors reach past ``lambda*``, end the table with the gross-slip state itself
        (default True): a factor a few ulps (at most :data:`LIMIT_ULPS`) below ``lambda*``,
        where the first slip arc fills its wrap.

    Returns
    -------
    DriveSweep
        The points up to ``lambda*``; the factors beyond it are in ``skipped`` and ``stopped``
        says why (gross slip, the pulley, ``lambda*`` and the driver's torque there).

    Raises
    ------
    ValueError
        If ``drive`` is not a BeltDrive or carries no load torque, or ``factors`` is empty, not
        finite, negative or not increasing.
    NoEquilibriumError
        If not even the first factor holds (every factor is beyond gross slip; ``lambda* = 0``
        when a pulley that carries a torque has no friction or the belt no tension).

    Examples
    --------
    >>> import numpy as np
    >>> from capstan_ocp import BeltDrive, Pulley, sweep_drive
    >>> drive = BeltDrive([Pulley((0, 0), 99, 0.3), Pulley((400, 0), 99, 0.3, torque=0.08)], pretension=2e-3)
    >>> res = sweep_drive(drive, np.linspace(0, 2, 5))
    >>> res.factors[:3].tolist(), res.at_limit, res.skipped.tolist()
    ([0.0, 0.5, 1.0], True, [1.5, 2.0])
    >>> bool(np.isclose(res.driver_torque[-1], res.max_torque, rtol=1e-12)), round(res.max_torque, 4)
    (True, 0.0896)
    """
    if not isinstance(drive, BeltDrive):
        raise ValueError(f"drive must be a capstan_ocp.BeltDrive, got {type(drive).__name__}")
    t0 = time.perf_counter()
    lam, first = gross_slip(drive)
    if lam is None:
        raise ValueError("drive: no pulley carries a load torque, so there is nothing to sweep (give a pulley "
                         "a torque, EA H)")
    f = np.asarray(factors, dtype=float).ravel()
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f < 0) or np.any(np.diff(f) <= 0):
        raise ValueError(f"factors must be a non-empty increasing sequence of finite numbers >= 0 (factors on the "
                         f"load torques), got {np.asarray(factors).tolist()!r}")
    beyond = f[f > lam]
    near = lam * (1.0 - LIMIT_ULPS * np.finfo(float).eps)   # a factor at lambda* to rounding
    held, solutions, at_limit = [], [], False
    for x in f[f <= lam]:
        try:
            solutions.append(string_drive(replace(drive, factor=x)))
            held.append(x)
            at_limit = x >= near
        except NoEquilibriumError:
            if x < near:  # pragma: no cover - (6) holds every factor below lambda*
                raise
            end = _limit_state(drive, lam)  # x is lambda* itself, refused by a few ulps of rounding
            if end is not None:
                held.append(end[0])
                solutions.append(end[1])
                at_limit = True
            break
    if limit and beyond.size and not at_limit:
        end = _limit_state(drive, lam)
        if end is not None:
            held.append(end[0])
            solutions.append(end[1])
            at_limit = True
    held = np.array(held)
    why = gross_slip_reason(drive.pulleys[first].mu, lam, drive.loop.wraps[first])
    if not solutions:
        raise NoEquilibriumError(f"gross slip: every factor is beyond the limit {lam:.6g} times the loads "
                                 f"(pulley {first} slips first: {why})")
    max_torque = lam * drive.unit_driver_torque  # (the driver's torque is linear in the factor)
    stopped = None
    if beyond.size:
        clause = (f"pulley {first}'s slip arc fills its wrap" if why.startswith("its slip arc")
                  else f"pulley {first} holds no torque: {why}")
        stopped = (f"gross slip at {lam:.6g} times the loads (driver torque {max_torque:.6g} EA H): {clause}; "
                   f"{beyond.size} factor{'s' * (beyond.size != 1)} from {beyond[0]:.6g} not solved")
    k = len(solutions)
    return DriveSweep("factor", np.array(held, dtype=float), [s.drive for s in solutions], tuple(solutions),
                      [""] * k, np.full(k, np.nan), stats={"wall_time": time.perf_counter() - t0}, details=[""] * k,
                      columns=drive_columns(len(drive.pulleys)), drive=drive, max_factor=float(lam),
                      max_torque=float(max_torque), slips_first=int(first), at_limit=at_limit, skipped=beyond,
                      stopped=stopped)


def _limit_state(drive: BeltDrive, lam: float):
    """``(factor, DriveSolution)`` at the gross-slip factor, a few ulps below ``lam``; None if none holds."""
    if lam <= 0:
        return None
    k = 1
    while k <= LIMIT_ULPS:
        x = lam * (1.0 - k * np.finfo(float).eps)
        try:
            return x, string_drive(replace(drive, factor=x))
        except NoEquilibriumError:
            k *= 2
    return None  # pragma: no cover - not met in the drives tested
