"""A belt drive with bending along its load torques, to gross slip: :func:`sweep_drive_bending`.

One continuation (:func:`capstan_ocp.drive_bending_path.march`) through the factors on the load
torques, its states tabled as :class:`capstan_ocp.DriveSweep` (docs/drives.md, "With bending").
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from .drive_bending import bending_result, effective_pretension
from .drive_bending_nlp import loop_parameters
from .drive_bending_path import locate_gross_slip, march, start_at_zero_torque
from .drive_sweeps import DriveSweep, drive_columns
from .drives import BeltDrive
from .errors import NoEquilibriumError

__all__ = ["sweep_drive_bending"]


def sweep_drive_bending(drive: BeltDrive, factors, xi: float = 1 / 12, mesh: int = 48,
                        limit: bool = True):
    """The drive with bending along its load, every load torque scaled by each factor, up to gross slip.

    One continuation (:func:`capstan_ocp.solve_drive`'s) from zero torque through the factors in order; where
    a factor is past gross slip the sweep locates ``lambda*`` directly (B13) and, with ``limit``,
    ends with that state. The table is :class:`capstan_ocp.DriveSweep`'s (its ``solutions`` are
    :class:`capstan_ocp.BendingDriveSolution`, its ``wraps`` the contacts' at the first factor, which shrink a
    little as the spans tighten).

    Parameters
    ----------
    drive : BeltDrive
        At least one pulley with a load torque (the torques at factor 1; the drive's own
        :attr:`BeltDrive.factor` is not read, as in :func:`capstan_ocp.sweep_drive`).
    factors : array_like, shape (n,)
        Factors on the pulleys' torques (the drive's :attr:`BeltDrive.factor` at each point),
        finite, ``>= 0`` and increasing.
    xi, mesh
        As for :func:`capstan_ocp.solve_drive`.
    limit : bool, optional
        End with the gross-slip state when the factors reach past it (default True).

    Returns
    -------
    DriveSweep

    Raises
    ------
    ValueError
        Naming ``drive``, ``factors``, ``xi`` or ``mesh``.
    NoEquilibriumError
        If not even the first factor holds.
    """
    t0 = time.perf_counter()

    f = np.asarray(factors, dtype=float).ravel()
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f < 0) or np.any(np.diff(f) <= 0):
        raise ValueError(f"factors must be a non-empty increasing sequence of finite numbers >= 0 (factors on the "
                         f"load torques), got {np.asarray(factors).tolist()!r}")
    if isinstance(drive, BeltDrive) and not any(q.torque != 0 for q in drive.pulleys):
        raise ValueError("drive: no pulley carries a load torque, so there is nothing to sweep")
    ctx, w = start_at_zero_torque(drive, float(xi), mesh, effective_pretension(drive, xi, mesh))
    lam, held, solutions, stopped, at_limit = 0.0, [], [], None, False
    for x in f:
        saved = (ctx["nlp"], ctx["st"], ctx["slip"].copy())
        try:
            w1, par = (w, loop_parameters(ctx["nlp"], drive, xi, ctx["L0"], ctx["T0"], 1.0, 0.0, ctx["slip"], ctx["ls"],
                                  ctx["ks"])) if x == 0 else march(ctx, w, lam, float(x), 2)
        except NoEquilibriumError as exc:  # past gross slip: back to the last state that held
            ctx["nlp"], ctx["st"] = saved[:2]
            ctx["slip"][:] = saved[2]
            stopped = str(exc)
            break
        w, lam = w1, float(x)
        held.append(lam)
        solutions.append(bending_result(replace(drive, factor=lam), xi, ctx["nlp"], w, par, ctx["st"], ctx["L0"]))
    if not solutions:
        raise NoEquilibriumError(f"sweep_drive_bending: not even the first factor holds: {stopped}")
    beyond = f[len(held):]
    factor, first, wg, gpar = locate_gross_slip(ctx, w, solutions[-1])
    end = bending_result(replace(drive, factor=factor), xi, ctx["nlp"], wg, gpar, ctx["st"], ctx["L0"])
    if beyond.size and limit:
        held.append(factor)
        solutions.append(end)
        at_limit = True
    max_torque = end.driver_torque  # (the driver's torque at lambda*)
    solutions = [replace(s, max_factor=factor, max_torque=max_torque, slips_first=first) for s in solutions]
    if beyond.size:
        stopped = (f"gross slip at {factor:.6g} times the loads (driver torque {max_torque:.6g} EA H): pulley "
                   f"{first}'s contact slides; {beyond.size} factor{'s' * (beyond.size != 1)} from "
                   f"{beyond[0]:.6g} not solved")

    k = len(solutions)
    return DriveSweep("factor", np.array(held, dtype=float), [s.drive for s in solutions], tuple(solutions),
                      [""] * k, np.full(k, np.nan), stats={"wall_time": time.perf_counter() - t0}, details=[""] * k,
                      columns=drive_columns(len(drive.pulleys)), drive=drive, max_factor=float(factor),
                      max_torque=float(max_torque), slips_first=int(first), at_limit=at_limit,
                      skipped=np.asarray(beyond, dtype=float), stopped=stopped)
