"""A belt drive along its load: the torque sweep of creep theory, up to gross slip.

:func:`sweep_drive` solves a drive (:func:`capstan_ocp.string_drive`) with every load torque
scaled by each of a sequence of factors, and stops at gross slip, located directly
(:func:`capstan_ocp.drive_string.gross_slip`, docs/drives.md (6)); its :class:`DriveSweep` holds
the per-point solutions and their table, with the plot of the creep curve
(:func:`capstan_ocp.plot_drives.plot_drive_sweep`).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .drive_string import gross_slip, gross_slip_reason, string_drive
from .drives import BeltDrive
from .errors import NoEquilibriumError

__all__ = ["DriveSweep", "sweep_drive", "scaled_drive"]

#: Up to how many ulps below ``lambda*`` the sweep's last point may sit: at ``lambda*`` itself the
#: limit of (6), recomputed on the scaled drive, can round a few ulps below 1 and be refused.
LIMIT_ULPS = 1024


def scaled_drive(drive: BeltDrive, factor: float) -> BeltDrive:
    """The drive with every load torque multiplied by ``factor``: its :attr:`BeltDrive.factor` times
    ``factor``, the pulleys' torques (the load's direction) kept, at ``factor = 0`` too."""
    return replace(drive, factor=drive.factor * factor)


@dataclass(frozen=True, repr=False)
class DriveSweep:
    """A drive's steady states along its load, as a table (one row a factor on the load torques).

    Attributes
    ----------
    drive : BeltDrive
        The drive at factor 1.
    factors : ndarray, shape (n,)
        The factors solved, increasing; the last one is ``max_factor`` (to a few ulps) when the
        factors asked reached past it (``at_limit``).
    solutions : tuple of DriveSolution
        One per factor.
    driver_torque : ndarray, shape (n,)
        The motor's torque, EA H: ``factor`` times the drive's.
    tensions, slip, adhesion, creep, speed_ratio : ndarray, shape (n, N)
        Per point and per span (tensions, EA) or per pulley (the arcs in rad, the creep
        ``1 - omega_k R_k / (omega_d R_d)``, the speed ratio).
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
    """

    drive: BeltDrive
    factors: np.ndarray
    solutions: tuple
    driver_torque: np.ndarray
    tensions: np.ndarray
    slip: np.ndarray
    adhesion: np.ndarray
    creep: np.ndarray
    speed_ratio: np.ndarray
    wraps: np.ndarray
    max_factor: float
    max_torque: float
    slips_first: int
    at_limit: bool
    skipped: np.ndarray
    stopped: str | None

    def as_dict(self) -> dict:
        """The table as plain lists, with the limit and the reason the sweep stopped."""
        return {"factor": self.factors.tolist(), "driver_torque": self.driver_torque.tolist(),
                "tensions": self.tensions.tolist(), "slip": self.slip.tolist(), "adhesion": self.adhesion.tolist(),
                "creep": self.creep.tolist(), "speed_ratio": self.speed_ratio.tolist(), "wraps": self.wraps.tolist(),
                "max_factor": self.max_factor, "max_torque": self.max_torque, "slips_first": self.slips_first,
                "at_limit": self.at_limit, "skipped": self.skipped.tolist(), "stopped": self.stopped}

    def columns(self) -> dict:
        """The table's columns by name, one entry a point: ``factor``, ``driver_torque`` (EA H), then
        ``T<j>`` (span j's tension, EA), ``slip<i>``, ``adhesion<i>`` (rad) and ``creep<i>`` per
        pulley i, and ``at_limit`` (1 on the gross-slip row, else 0)."""
        cols = {"factor": self.factors, "driver_torque": self.driver_torque}
        for name, table in (("T", self.tensions), ("slip", self.slip), ("adhesion", self.adhesion),
                            ("creep", self.creep)):
            cols.update({f"{name}{i}": table[:, i] for i in range(table.shape[1])})
        flags = np.zeros(len(self.factors), dtype=bool)
        if self.at_limit:
            flags[-1] = True
        cols["at_limit"] = flags
        return cols

    def to_pandas(self):
        """The table as a pandas DataFrame (pandas is an optional extra): one row a point, the
        columns of :meth:`columns` (``at_limit`` a boolean)."""
        try:
            import pandas as pd
        except ImportError:  # pragma: no cover - pandas is installed where the tests run
            raise ImportError("DriveSweep.to_pandas needs pandas (pip install pandas); the table is also "
                              "in the sweep's arrays (factors, tensions, slip, creep) and to_csv") from None
        return pd.DataFrame(self.columns())

    def to_csv(self, path=None) -> str:
        """The table as CSV, the columns of :meth:`columns` (numbers to 17 digits, ``at_limit`` 0 or 1),
        written to ``path`` if given; returns the text. ``numpy.genfromtxt(path, delimiter=",",
        names=True)`` reads it back."""
        cols = self.columns()
        rows = [",".join(cols)]
        for k in range(len(self.factors)):
            rows.append(",".join(str(int(v[k])) if name == "at_limit" else repr(float(v[k]))
                                 for name, v in cols.items()))
        text = "\n".join(rows) + "\n"
        if path is not None:
            with open(path, "w") as f:
                f.write(text)
        return text

    def plot(self, axes=None):
        """The creep curve: creep and slip arcs against the driver torque, the gross-slip torque
        marked (:func:`capstan_ocp.plot_drives.plot_drive_sweep`); returns the two Axes."""
        from .plot_drives import plot_drive_sweep
        return plot_drive_sweep(self, axes=axes)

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
    rows = lambda get: np.array([get(s) for s in solutions], dtype=float)  # noqa: E731
    return DriveSweep(drive, held, tuple(solutions), rows(lambda s: s.driver_torque), rows(lambda s: s.tensions),
                      rows(lambda s: [c.slip for c in s.contacts]), rows(lambda s: [c.adhesion for c in s.contacts]),
                      rows(lambda s: s.creep), rows(lambda s: s.speed_ratio), np.array(solutions[0].loop.wraps),
                      float(lam), float(max_torque), int(first), at_limit, beyond, stopped)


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
