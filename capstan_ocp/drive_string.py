"""A belt drive in the string limit: Euler-Grashof creep theory on an extensible string.

The belt is a string of axial stiffness EA (tensions in units of EA, so the strain is the
tension T), the loop's geometry the string's (:func:`capstan_ocp.drives.drive_loop`): straight
tangent spans, and on pulley i an arc of wrap ``beta_i`` on the contact radius
``R_i = (1 + d_i) / 2``. docs/drives.md derives each equation below; the numbers (1)-(8) are
its.

Span j runs from pulley j to pulley j + 1 at tension ``T_j``; pulley i is entered at
``T_in,i = T_{i-1}`` and left at ``T_out,i = T_i``. With each pulley's load torque ``Q_i`` (the
belt's torque on it in its sense of rotation, EA H):

(1) ``Q_i = R_i (T_out,i - T_in,i)``, whatever the side, so ``T_i = T_{i-1} + Q_i / R_i``
    around the loop from the driver, and the driver's ``Q_d = -R_d sum_{k != d} Q_k / R_k``;
(2) an adhesion arc at entry at constant tension ``T_in,i``, then a slip arc at exit of angle
    ``beta_s,i = |ln(T_out,i / T_in,i)| / mu_i <= beta_i``;
(3) the tension on the slip arc ``T(phi) = T_in exp(k phi)``, ``k = mu sign(T_out - T_in)``;
(4) the unstretched length, fixed: ``L0 = sum_j L_j / (1 + T_j) + sum_i R_i [(beta_i - beta_s,i)
    / (1 + T_in,i) + beta_s,i - ln((1 + T_out,i) / (1 + T_in,i)) / k_i]``;
(5) the pulleys' surface speeds ``omega_i R_i = c (1 + T_in,i)``, c the unstretched length's flux;
(6) gross slip: with every load torque scaled by lambda, pulley i slips when the span tensions
    are ``T = lambda tau``, ``tau = c_i + o`` (o the tension offsets of (1) per unit lambda),
    ``c_i = (o_high - o_low) / expm1(mu_i beta_i) - o_low``; the first to slip is the pulley of
    the largest ``c_i``, and lambda* the root of (4) on that ray;
(7) the belt's force on pulley i, ``F_i = T_out,i t_i - T_in,i t_{i-1}``;
(8) the belt's balance: ``sum_i F_i = 0``, ``sum_i Q_i / R_i = 0`` (not ``sum_i Q_i``: pulleys
    of unlike radii are a reduction).

At a belt speed ``w`` (:class:`capstan_ocp.BeltDrive`'s ``speed``) the momentum flux enters:

(9) the effective tension ``N = T - w^2 (1 + T)`` takes T's place in (1)-(3) and (5)-(7):
    ``(T_high - w^2 (1 + T_high)) / (T_low - w^2 (1 + T_low)) = exp(mu beta_s)``;
(10) (4) reads ``L0 = (1 - w^2) L0_N``, ``L0_N`` the right side of (4) in N, since
    ``1 / (1 + T) = (1 - w^2) / (1 + N)``.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .drives import BeltDrive, DriveLoop, crossed_spans
from .errors import ConvergenceError, CrossedBeltWarning, NoEquilibriumError

__all__ = ["DriveSpan", "DriveContact", "DriveSolution", "string_drive", "gross_slip", "gross_slip_refusal",
           "span_offsets", "unstretched_length"]


@dataclass(frozen=True)
class DriveSpan:
    """A free span of the loop, from pulley ``start`` to pulley ``end``.

    Attributes
    ----------
    start, end : int
        The pulley the span leaves and the one it reaches (``end = start + 1``, cyclically).
    tension : float
        Units of EA (also the span's strain).
    length : float
        Its length between the two tangent points, thicknesses.
    unstretched : float
        ``length / (1 + tension)``.
    """

    start: int
    end: int
    tension: float
    length: float
    unstretched: float


@dataclass(frozen=True)
class DriveContact:
    """The belt on one pulley: an adhesion arc at entry, then a slip arc at exit.

    Attributes
    ----------
    pulley : int
    wrap : float
        ``beta_i``, rad.
    adhesion, slip : float
        The arcs' angles, rad, ``adhesion + slip = wrap`` (``slip = 0``: a pulley that
        transmits no torque, an idler).
    adhesion_length, slip_length : float
        Their arclengths on the contact radius, ``R_i`` times the angle.
    tension_in, tension_out : float
        The tension where the belt arrives and where it leaves (direction of travel), EA.
    torque : float
        The belt's torque on the pulley in its sense of rotation, ``R_i (T_out - T_in)``, EA H
        (``R_i (N_out - N_in)`` at a speed, (9)): the load torque on a load, the opposite of the
        motor's torque on the driver.
    """

    pulley: int
    wrap: float
    adhesion: float
    slip: float
    adhesion_length: float
    slip_length: float
    tension_in: float
    tension_out: float
    torque: float


@dataclass(frozen=True, repr=False)
class DriveSolution:
    """A belt drive's steady state in the string limit (:func:`string_drive`).

    Attributes
    ----------
    drive : BeltDrive
    loop : DriveLoop
        The loop's geometry.
    spans : tuple of DriveSpan
        Span j from pulley j to pulley j + 1.
    contacts : tuple of DriveContact
        One per pulley, in the drive's order.
    driver_torque : float
        The motor's torque on the driver, in its sense of rotation, EA H:
        ``R_d sum_{k != d} Q_k / R_k`` (= ``-contacts[driver].torque``).
    speed_ratio : tuple of float
        ``omega_k R_k / (omega_d R_d) = (1 + T_in,k) / (1 + T_in,d)`` per pulley (1 on the driver).
    creep : tuple of float
        ``1 - speed_ratio``: each pulley's speed loss against the driver.
    max_factor : float or None
        ``lambda*``: the factor on the pulleys' torques (:attr:`BeltDrive.factor`) at which the
        first slip arc fills its wrap (None when no pulley is given a torque; 0 when one of them
        has no friction). It does not depend on the factor the drive runs at: at ``factor = 0``
        (no torque) the pulleys' torques still give the load's direction.
    max_torque : float or None
        The driver's torque there, ``lambda* R_d sum_k Q_k / R_k`` (the driver torque at
        factor 1, :attr:`BeltDrive.unit_driver_torque`, times ``lambda*``).
    slips_first : int or None
        The pulley whose slip arc fills its wrap at ``lambda*``.
    shaft_loads : ndarray, shape (N, 2)
        The belt's force on each pulley, ``T_out t_out - T_in t_in``, EA (in the effective
        tensions N at a speed, (9)).
    unstretched_length : float
        ``L0``, thicknesses.
    """

    drive: BeltDrive
    loop: DriveLoop
    spans: tuple
    contacts: tuple
    driver_torque: float
    speed_ratio: tuple
    creep: tuple
    max_factor: float | None
    max_torque: float | None
    slips_first: int | None
    shaft_loads: np.ndarray
    unstretched_length: float

    @property
    def tensions(self) -> np.ndarray:
        """The span tensions ``T_j``, shape (N,)."""
        return np.array([s.tension for s in self.spans])

    @property
    def effective_tensions(self) -> np.ndarray:
        """``N_j = T_j - w^2 (1 + T_j)``, shape (N,): the tension less the centrifugal one (9); T at rest."""
        w2 = self.drive.speed ** 2
        return self.tensions - w2 * (1.0 + self.tensions)

    def as_dict(self) -> dict:
        """Plain numbers, by name: the spans, each pulley's arcs, the speeds, the limit and the shaft loads.

        Keys: ``driver``, ``speed`` (the belt's, :class:`BeltDrive`), ``factor`` (on the pulleys'
        torques, :class:`BeltDrive`), ``driver_torque``,
        ``spans`` (``start``, ``end``, ``tension``, ``length``, ``unstretched``), ``contacts``
        (``pulley``, ``wrap``, ``adhesion``, ``slip`` in rad, their arclengths, ``tension_in``,
        ``tension_out``, ``torque``), ``speed_ratio``, ``creep``, ``max_factor``, ``max_torque``,
        ``slips_first``, ``shaft_loads`` (``[x, y]`` per pulley, EA), ``unstretched_length`` and
        ``loop_length`` (thicknesses). The units are :class:`BeltDrive`'s.
        """
        return {"driver": self.drive.driver, "speed": self.drive.speed, "factor": self.drive.factor,
                "driver_torque": self.driver_torque,
                "spans": [dict(vars(s)) for s in self.spans], "contacts": [dict(vars(c)) for c in self.contacts],
                "speed_ratio": list(self.speed_ratio), "creep": list(self.creep), "max_factor": self.max_factor,
                "max_torque": self.max_torque, "slips_first": self.slips_first,
                "shaft_loads": self.shaft_loads.tolist(), "unstretched_length": self.unstretched_length,
                "loop_length": self.loop.length}

    def summary(self) -> str:
        """A few lines: the driver's torque and the limit, then one line per span and per pulley."""
        lines = [f"capstan_ocp drive (string limit): driver {self.drive.driver}, torque {self.driver_torque:.6g} EA H"
                 + ("" if self.drive.speed == 0 else f", belt speed w = {self.drive.speed:.6g}")]
        if self.slips_first is None:
            lines.append("  max torque: none (no pulley is given a torque)")
        else:
            times = (f"{self.max_factor:.6g} times the loads" if self.drive.factor == 1 else
                     f"factor {self.max_factor:.6g} on the pulleys' torques, against this drive's "
                     f"{self.drive.factor:.6g}")
            lines.append(f"  max torque {self.max_torque:.6g} EA H ({times}): pulley {self.slips_first} slips first")
        for s in self.spans:
            lines.append(f"  span {s.start}->{s.end}: tension {s.tension:.6e} EA, length {s.length:.6g} H")
        for c in self.contacts:
            i = c.pulley
            lines.append(f"  pulley {i}: wrap {c.wrap:.6g} rad = adhesion {c.adhesion:.6g} + slip {c.slip:.6g}; "
                         f"torque {c.torque:.6e} EA H; speed ratio {self.speed_ratio[i]:.9g} "
                         f"(creep {self.creep[i]:.6e}); shaft load ({self.shaft_loads[i, 0]:.6e}, "
                         f"{self.shaft_loads[i, 1]:.6e}) EA")
        return "\n".join(lines)

    def plot(self, ax=None, **kw):
        """Draw the drive to scale (:func:`capstan_ocp.plot_drives.plot_drive`); returns the Axes.

        Save with ``ax.figure.savefig(path)``.
        """
        from .plot_drives import plot_drive
        return plot_drive(self, ax=ax, **kw)

    def __repr__(self) -> str:
        def nums(v):
            return "[" + ", ".join(f"{x:.6g}" for x in v) + "]"
        first = ("none" if self.slips_first is None else
                 f"{self.max_torque:.6g} (x{self.max_factor:.4g}, pulley {self.slips_first} slips first)")
        return (f"DriveSolution(driver {self.drive.driver}: torque {self.driver_torque:.6g}; "
                f"span tensions {nums(self.tensions)}; slip arcs {nums(c.slip for c in self.contacts)} rad "
                f"of wraps {nums(c.wrap for c in self.contacts)}; speed_ratio {nums(self.speed_ratio)}; "
                f"max_torque {first})")


def span_offsets(drive: BeltDrive, per_factor: bool = False) -> np.ndarray:
    """Each span's tension less that of the span leaving the driver, from the torque balance (1).

    ``o_d = 0`` and ``o_j = o_{j-1} + lambda Q_j / R_j`` for ``j = d + 1, ..., d + N - 1`` (mod N),
    ``lambda Q_j`` the torques the drive runs at (:attr:`BeltDrive.torques`).

    Parameters
    ----------
    drive : BeltDrive
    per_factor : bool, optional
        The offsets per unit factor instead (``lambda = 1``: the pulleys' torques ``Q_j``), the
        direction of the ray of (6) whatever the drive's factor.

    Returns
    -------
    ndarray, shape (N,)
    """
    p, n, d = drive.pulleys, len(drive.pulleys), drive.driver
    torques = [q.torque for q in p] if per_factor else drive.torques
    off = np.zeros(n)
    for k in range(1, n):
        j = (d + k) % n
        off[j] = off[j - 1] + torques[j] / p[j].R
    return off


def _arcs(mu: np.ndarray, T: np.ndarray):
    """Each pulley's ``T_in, T_out, T_out - T_in`` and slip arc (2) at span tensions T (nan where a low side is slack)."""
    T_in, T_out = np.roll(T, 1), T
    dT = T_out - T_in
    moving = dT != 0
    with np.errstate(divide="ignore", invalid="ignore"):
        low, high = np.minimum(T_in, T_out), np.maximum(T_in, T_out)
        ratio = np.where(moving, np.log(high / np.where(low > 0, low, np.nan)), 0.0)
        slip = np.where(moving, ratio / mu, 0.0)
    return T_in, T_out, dT, slip


def unstretched_length(loop: DriveLoop, mu, T, v=None, speed: float = 0.0):
    """The belt's unstretched length at span tensions T (4), and its derivative along v.

    Parameters
    ----------
    loop : DriveLoop
    mu : array_like, shape (N,)
        Each pulley's friction coefficient.
    T : array_like, shape (N,)
        Span tensions, EA; each pulley's low side above the centrifugal tension where its
        tension changes, and its slip arc (2) at most its wrap (not checked here).
    v : array_like, shape (N,), optional
        A direction of change of T.
    speed : float, optional
        The belt speed ``w`` of (9) (default 0): the slip arcs' profile is that of the
        effective tension ``N = T - w^2 (1 + T)``.

    Returns
    -------
    float, or (float, float) when v is given
        ``L0(T)``, and ``d L0(T + x v) / dx`` at ``x = 0``.

    Notes
    -----
    On a slip arc ``1 / (1 + T_in e^{k phi})`` integrates to ``phi - ln(1 + T_in e^{k phi}) / k``,
    so the arc contributes ``R [(beta - beta_s) / (1 + T_in) + beta_s - ln((1 + T_out) / (1 + T_in)) / k]``,
    ``k = mu sign(T_out - T_in)`` and ``T_in e^{k beta_s} = T_out``. At a speed, the same in N,
    times ``1 - w^2`` (10): ``1 / (1 + T) = (1 - w^2) / (1 + N)``.
    """
    w2 = float(speed) ** 2
    T = np.asarray(T, dtype=float)
    N = T - w2 * (1.0 + T)
    if v is None:
        return (1.0 - w2) * _effective_length(loop, mu, N)
    value, slope = _effective_length(loop, mu, N, (1.0 - w2) * np.asarray(v, dtype=float))
    return (1.0 - w2) * value, (1.0 - w2) * slope


def _effective_length(loop: DriveLoop, mu, T, v=None):
    """(4) at span tensions T (the effective ones at a speed, without the factor 1 - w^2), and its derivative along v."""
    mu, T = np.asarray(mu, dtype=float), np.asarray(T, dtype=float)
    R, beta, L = loop.radii, loop.wraps, loop.spans
    T_in, T_out, dT, slip = _arcs(mu, T)
    moving = dT != 0
    k = np.where(moving, mu * np.sign(dT), 1.0)
    logs = np.where(moving, np.log1p(dT / (1.0 + T_in)), 0.0)
    arcs = R * ((beta - slip) / (1.0 + T_in) + slip - logs / k)
    value = float(np.sum(L / (1.0 + T)) + np.sum(arcs))
    if v is None:
        return value
    v = np.asarray(v, dtype=float)
    v_in, v_out = np.roll(v, 1), v
    with np.errstate(divide="ignore", invalid="ignore"):
        dslip = np.where(moving, (v_out / T_out - v_in / T_in) / k, 0.0)
    dlogs = np.where(moving, v_out / (1.0 + T_out) - v_in / (1.0 + T_in), 0.0)
    darcs = R * (-dslip / (1.0 + T_in) - (beta - slip) * v_in / (1.0 + T_in) ** 2 + dslip - dlogs / k)
    return value, float(-np.sum(L * v / (1.0 + T) ** 2) + np.sum(darcs))


def _decreasing_root(f, lo: float, scale: float, size: float, rtol: float = 1e-15) -> float:
    """The root of a decreasing function on ``[lo, inf)`` with ``f(lo) >= 0``: safeguarded Newton.

    ``f(x)`` returns ``(value, derivative)``. The bracket ``[lo, hi]`` (``hi`` found by doubling
    the step ``scale``) shrinks at every step; a Newton step that leaves it, or a derivative that
    is not negative, is replaced by bisection. Stops when ``|value| <= rtol * size`` (``size``
    the magnitude of the terms of f) or the bracket is down to a few ulps.
    """
    f_lo, _ = f(lo)
    if f_lo <= 0:
        return lo
    step = max(scale, 1e-300)
    hi = lo + step
    while f(hi)[0] > 0:
        lo, step = hi, 2 * step
        hi = lo + step
        if not math.isfinite(hi):
            raise ConvergenceError("string_drive: the length equation has no root (it stays positive)")
    x = 0.5 * (lo + hi)
    for _ in range(200):
        fx, dfx = f(x)
        if abs(fx) <= rtol * size:
            return x
        if fx > 0:
            lo = x
        else:
            hi = x
        x_new = x - fx / dfx if dfx < 0 else math.nan
        if not lo < x_new < hi:
            x_new = 0.5 * (lo + hi)
        if x_new == x or hi - lo <= 4 * np.spacing(max(abs(lo), abs(hi))):
            return x_new
        x = x_new
    raise ConvergenceError("string_drive: the length equation's root was not reached in 200 steps")


def gross_slip_reason(mu: float, max_factor: float, wrap: float) -> str:
    """Why the pulley that slips first cannot hold the loads, in words (the clause of
    :func:`gross_slip_refusal` and of the sweep's stop): no friction, no wrap, no tension, or a
    slip arc that would pass its wrap (in rad)."""
    if mu == 0:
        return "it has no friction (mu = 0)"
    if wrap == 0:
        return "the belt does not wrap it (a wrap of 0 rad holds no torque)"
    if max_factor == 0:
        return ("the belt carries no tension to hold a torque (no pretension, or the centrifugal tension "
                "takes all of it)")
    return f"its slip arc would exceed its wrap of {wrap:.6g} rad"


def gross_slip_refusal(drive: BeltDrive, max_factor: float, first: int, scale: float = 1.0,
                       unit: str = "EA H") -> str:
    """The refusal of a drive run past gross slip, one sentence for every layer (:func:`string_drive`,
    :func:`capstan_ocp.drive_si`): the pulley that slips first, why (:func:`gross_slip_reason`),
    the share of the asked loads the drive holds (``lambda* / factor``) and the driver's torque
    there, ``lambda*`` times :attr:`BeltDrive.unit_driver_torque`, times ``scale`` in ``unit``
    (the SI layer's ``EA H`` in N m).

    Parameters
    ----------
    drive : BeltDrive
        The drive asked, at a factor ``> max_factor``.
    max_factor : float
        ``lambda*`` of (6) (:func:`gross_slip`).
    first : int
        The pulley that slips first.
    scale : float, optional
        The unit of torque of ``unit`` in EA H (default 1).
    unit : str, optional
        The torque's unit's name (default ``"EA H"``).
    """
    why = gross_slip_reason(drive.pulleys[first].mu, max_factor, drive.loop.wraps[first])
    return (f"gross slip: pulley {first} cannot transmit these torques, {why}; the drive holds at most "
            f"{max_factor / drive.factor:.6g} times them (a driver torque of "
            f"{max_factor * drive.unit_driver_torque * scale:.6g} {unit})")


def string_drive(drive: BeltDrive) -> DriveSolution:
    """A belt drive's steady state by creep theory on an extensible string (Euler-Grashof).

    The loop's geometry is the string's (:func:`capstan_ocp.drives.drive_loop`). Around the
    loop the span tensions follow from the load torques (1), up to one level, the tension
    ``t`` of the span leaving the driver; on each pulley an adhesion arc at entry carries the
    tension in, and a slip arc at exit of angle ``beta_s = |ln(T_out / T_in)| / mu`` changes it
    exponentially (2, 3). The level ``t`` is the root of the unstretched length (4), fixed by
    the drive's ``pretension`` (``L0 = L / (1 + pretension)``) or ``length``; the root is
    located by safeguarded Newton's method, the length being decreasing in ``t``. The speeds
    follow from the conservation of the unstretched length's flux (5), the limit of gross slip
    from (6). At a belt speed the effective tension of (9) takes the tension's place.

    Parameters
    ----------
    drive : BeltDrive

    Returns
    -------
    DriveSolution

    Raises
    ------
    ValueError
        If ``drive`` is not a BeltDrive.
    NoEquilibriumError
        If the load torques exceed what friction can transmit (gross slip: a slip arc would
        exceed its wrap), naming the pulley that slips first.

    Examples
    --------
    Two pulleys of equal diameter 400 apart, 2e-3 EA of pretension, a load torque of 0.08 EA H
    on the second:

    >>> import math
    >>> from capstan_ocp import BeltDrive, Pulley, string_drive
    >>> drive = BeltDrive([Pulley((0, 0), 99, 0.3), Pulley((400, 0), 99, 0.3, torque=0.08)], pretension=2e-3)
    >>> sol = string_drive(drive)
    >>> tight, slack = sol.contacts[0].tension_in, sol.contacts[0].tension_out
    >>> math.isclose((tight - slack) * 50, 0.08), math.isclose(math.log(tight / slack) / 0.3, sol.contacts[1].slip)
    (True, True)
    >>> round(sol.max_torque, 4), sol.slips_first
    (0.0896, 0)
    """
    if not isinstance(drive, BeltDrive):
        raise ValueError(f"drive must be a capstan_ocp.BeltDrive, got {type(drive).__name__}")
    loop = drive.loop
    crossed = crossed_spans(loop)
    if crossed:
        pairs = ", ".join(f"{j} and {k}" for j, k in crossed)
        warnings.warn(CrossedBeltWarning(
            f"spans {pairs} of the loop cross: the belt would touch itself there, which the model does not "
            f"include (a crossed belt, or a loop that winds round twice: wraps sum to {loop.wraps.sum():.6g} rad)"),
            stacklevel=2)
    p, n, d = drive.pulleys, len(drive.pulleys), drive.driver
    R, beta = loop.radii, loop.wraps
    mu = np.array([q.mu for q in p])
    L0 = drive.unstretched_length
    w2 = drive.speed ** 2
    target = L0 / (1.0 - w2)                       # (10): (4) in the effective tensions N
    lam = drive.factor
    off = span_offsets(drive)                      # at the drive's factor lambda
    # (6): the factor lambda* on the pulleys' torques at which the first pulley slips grossly,
    # along the ray of the pulleys' torques (known at lambda = 0 too).
    max_factor, slips_first, c_top = _gross_slip(loop, mu, span_offsets(drive, per_factor=True), target)
    if max_factor is not None and max_factor < lam:
        raise NoEquilibriumError(gross_slip_refusal(drive, max_factor, slips_first))

    # (4): the tension level t, from t = lambda c_top (the gross-slip bound at lambda) up; at
    # lambda = 0 every span is at t >= 0.
    lower = lam * c_top if lam > 0 else 0.0
    ones = np.ones(n)
    t = _decreasing_root(lambda x: _shifted(loop, mu, x + off, ones, target), lower, max(1.0, abs(lower)) * 1e-3,
                         target)
    N = t + off                                    # the effective tensions (9); T = N at rest
    N_in, N_out, dN, slip = _arcs(mu, N)
    T = (N + w2) / (1.0 - w2)
    T_in, T_out = np.roll(T, 1), T
    # On the binding ray at lambda* = 1 exactly the slip may overshoot its wrap by rounding.
    slip = np.minimum(slip, beta)
    spans = tuple(DriveSpan(j, (j + 1) % n, float(T[j]), float(loop.spans[j]), float(loop.spans[j] / (1 + T[j])))
                  for j in range(n))
    torque = R * dN
    contacts = tuple(DriveContact(i, float(beta[i]), float(beta[i] - slip[i]), float(slip[i]),
                                  float(R[i] * (beta[i] - slip[i])), float(R[i] * slip[i]), float(T_in[i]),
                                  float(T_out[i]), float(torque[i])) for i in range(n))
    speed = (1.0 + N_in) / (1.0 + N_in[d])         # (5): 1 + T = (1 + N) / (1 - w^2)
    creep = (N_in[d] - N_in) / (1.0 + N_in[d])      # (1 - speed, without the cancellation)
    tangents = loop.tangents
    shaft = N_out[:, None] * tangents - N_in[:, None] * np.roll(tangents, 1, axis=0)
    return DriveSolution(drive, loop, spans, contacts, drive.driver_torque, tuple(float(s) for s in speed),
                         tuple(float(s) for s in creep), max_factor,
                         None if max_factor is None else max_factor * drive.unit_driver_torque, slips_first, shaft, L0)


def gross_slip(drive: BeltDrive) -> tuple:
    """The factor on the pulleys' torques at which the first pulley slips grossly, and that pulley (6).

    The drive's :attr:`DriveSolution.max_factor` and :attr:`DriveSolution.slips_first`, without
    the solve at the drive's torques: this one holds for a drive run beyond the limit
    (``lambda* < factor``), which :func:`string_drive` refuses. Along the ray of the pulleys'
    torques, whatever the drive's :attr:`BeltDrive.factor` (0 too).

    Returns
    -------
    (float or None, int or None)
        ``(lambda*, the pulley)``; ``(None, None)`` when no pulley is given a torque.
    """
    if not isinstance(drive, BeltDrive):
        raise ValueError(f"drive must be a capstan_ocp.BeltDrive, got {type(drive).__name__}")
    mu = np.array([q.mu for q in drive.pulleys])
    factor, first, _ = _gross_slip(drive.loop, mu, span_offsets(drive, per_factor=True),
                                   drive.unstretched_length / (1.0 - drive.speed ** 2))
    return factor, first


def _gross_slip(loop: DriveLoop, mu, off, target):
    """(6): ``(lambda*, the first pulley to slip, c_top)`` at the offsets ``off`` and the length ``target`` of (10)."""
    beta = loop.wraps
    o_in, o_out = np.roll(off, 1), off
    moving = o_out != o_in
    # The ray on which each pulley's slip arc fills its wrap, and the first to slip.
    max_factor = slips_first = None
    c_top = -float(off.min())                      # (no torque: t >= 0 keeps every span taut)
    if moving.any():
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(moving, (np.abs(o_out - o_in) / np.expm1(mu * beta) - np.minimum(o_in, o_out)), -np.inf)
        slips_first = int(np.argmax(c))
        c_top = float(c[slips_first])
        if not math.isfinite(c_top):
            max_factor = 0.0
        else:
            tau = c_top + off
            max_factor = _decreasing_root(lambda lam: _shifted(loop, mu, lam * tau, tau, target), 0.0,
                                          1.0 / max(float(tau.max()), 1e-300), target)
    return max_factor, slips_first, c_top


def _shifted(loop, mu, T, v, L0):
    """``(L0(T) - L0, d/dx L0(T + x v))``: the length equation (4) and its derivative."""
    value, slope = _effective_length(loop, mu, T, v)
    return value - L0, slope
