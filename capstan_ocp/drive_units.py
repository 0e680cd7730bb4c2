"""A belt drive in SI units: the drive given in metres, newtons and newton-metres, solved in the
string limit (:func:`capstan_ocp.string_drive`) or with the belt's bending stiffness
(:func:`capstan_ocp.solve_drive`, ``xi`` the belt's section's), its answer in N, N m, rad and percent.

The belt is a :class:`capstan_ocp.Belt` (its E, H, W and section; its length L is not read: the
loop sets the belt's length). Its thickness H is the unit of length and its axial stiffness EA
the unit of force, so that the drive's numbers (docs/drives.md) are

    center_i / H,   d_i / H,   torque_i / (EA H),   pretension / EA,   length / H,

and a belt speed ``v`` (m/s, the speed of the unstretched belt) with the material's density
``rho`` (kg/m^3) is ``w = v / sqrt(E / rho)``: ``EA / m = E / rho`` with ``m = rho A``.
The answer scales back: tensions and shaft loads times EA (N), torques times EA H (N m), arcs
in rad (their arclengths times H, mm), the creep times 100 (percent).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .belts import Belt
from .drive_bending import solve_drive
from .drive_string import DriveSolution, gross_slip, gross_slip_refusal, string_drive
from .drives import BeltDrive, drive_loop
from .errors import NoEquilibriumError
from .routes import Pulley
from .scene import check_finite

__all__ = ["DriveSIResult", "drive_si"]


@dataclass(frozen=True, repr=False)
class DriveSIResult:
    """A belt drive's steady state in SI units, with the dimensionless solution it came from.

    Attributes
    ----------
    belt : Belt
    tensions_N : ndarray, shape (N,)
        Span j's tension (from pulley j to pulley j + 1), N.
    contacts : tuple of dict
        Per pulley: ``pulley``, ``wrap``, ``adhesion``, ``slip`` (rad), ``adhesion_mm``,
        ``slip_mm`` (their arclengths on the belt's centre line), ``T_in_N``, ``T_out_N`` and
        ``torque_Nm`` (the belt's torque on the pulley in its sense of rotation).
    driver_torque_Nm : float
        The motor's torque, N m.
    speed_ratio : ndarray, shape (N,)
        ``omega_k R_k / (omega_d R_d)``.
    creep_percent : ndarray, shape (N,)
        ``100 (1 - speed_ratio)``.
    max_torque_Nm : float or None
        The driver's torque at gross slip, N m; ``max_factor`` the factor on the loads there.
    max_factor : float or None
    slips_first : int or None
    shaft_loads_N : ndarray, shape (N, 2)
        The belt's force on each pulley, N.
    solution : DriveSolution or BendingDriveSolution
        The dimensionless solve (lengths in H, forces in EA); with bending its ``string`` is creep
        theory's on the same drive.
    """

    belt: Belt
    tensions_N: np.ndarray
    contacts: tuple
    driver_torque_Nm: float
    speed_ratio: np.ndarray
    creep_percent: np.ndarray
    max_torque_Nm: float | None
    max_factor: float | None
    slips_first: int | None
    shaft_loads_N: np.ndarray
    solution: DriveSolution

    def as_dict(self) -> dict:
        """Plain numbers, by name (the units in the names)."""
        return {"belt": self.belt.name, "EA_N": self.belt.EA, "H_m": self.belt.H,
                "tensions_N": self.tensions_N.tolist(), "contacts": [dict(c) for c in self.contacts],
                "driver_torque_Nm": self.driver_torque_Nm, "speed_ratio": self.speed_ratio.tolist(),
                "creep_percent": self.creep_percent.tolist(), "max_torque_Nm": self.max_torque_Nm,
                "max_factor": self.max_factor, "slips_first": self.slips_first,
                "shaft_loads_N": self.shaft_loads_N.tolist()}

    def summary(self) -> str:
        """A few lines: the driver's torque and the limit, the spans, then one line per pulley."""
        xi = getattr(self.solution, "xi", None)
        model = "string limit" if xi is None else f"with bending, xi = {xi:.4g}"
        lines = [f"{self.belt.name or 'belt'} drive ({model}): driver torque {self.driver_torque_Nm:.6g} N m"
                 + ("" if self.max_torque_Nm is None else
                    f", max {self.max_torque_Nm:.6g} N m (pulley {self.slips_first} slips first)")]
        lines.append("  span tensions " + ", ".join(f"{t:.6g}" for t in self.tensions_N) + " N")
        for c, creep, F in zip(self.contacts, self.creep_percent, self.shaft_loads_N):
            lines.append(f"  pulley {c['pulley']}: wrap {c['wrap']:.5g} rad = adhesion {c['adhesion']:.5g} + slip "
                         f"{c['slip']:.5g}; torque {c['torque_Nm']:.6g} N m; creep {creep:.5g} %; shaft load "
                         f"{math.hypot(*F):.5g} N")
        return "\n".join(lines)

    def __repr__(self) -> str:
        return "DriveSIResult " + self.summary()


def _check_in_si(belt: Belt, pulleys, driver: int, pretension, length, speed: float, density) -> None:
    """What :class:`capstan_ocp.BeltDrive` would refuse in units of H and EA, said in SI units first:
    a torque on the driver (N m), two pulleys that overlap (m), both or neither of the pretension
    (N) and the length (m), a length past the loop's (m), a speed past the one at which the belt
    leaves the pulleys (m/s)."""
    if isinstance(driver, int) and 0 <= driver < len(pulleys) and pulleys[driver].torque != 0:
        raise ValueError(f"the driver (pulley {driver}) has torque = {pulleys[driver].torque:.6g} N m: its torque "
                         f"is the unknown that balances the loads; give torque= on the other pulleys only")
    for i in range(len(pulleys)):
        for j in range(i + 1, len(pulleys)):
            a, b = pulleys[i], pulleys[j]
            gap = math.dist(a.center, b.center)
            reach = 0.5 * (a.d + belt.H) + 0.5 * (b.d + belt.H)  # the belt's centre line on each
            if gap < reach:
                raise ValueError(f"pulleys {i} and {j} overlap: their centres are {gap:.6g} m apart, less than "
                                 f"{reach:.6g} m (half of each diameter plus half the belt's thickness, each)")
    if (pretension is None) == (length is None):
        raise ValueError("give exactly one of pretension (the span tension at zero torque, N, >= 0) and length "
                         "(the belt's unstretched length, m)")
    t0 = None if pretension is None else pretension / belt.EA
    if length is not None:
        H = belt.H
        scaled = [Pulley((p.center[0] / H, p.center[1] / H), p.d / H, p.mu, p.side) for p in pulleys]
        loop_m = drive_loop(scaled).length * H  # the belt's centre line over the pulleys, m
        if not 0 < check_finite("length", length) <= loop_m:
            raise ValueError(f"length must be in (0, {loop_m:.10g}] m (the loop's length over these pulleys: a "
                             f"longer belt is slack), got {length} m")
        t0 = loop_m / length - 1.0  # the strain that stretches it over the loop, at zero torque
    if speed > 0 and density is not None:
        v_max = math.sqrt(t0 / (1.0 + t0)) * math.sqrt(belt.E / density)
        if speed >= v_max:
            at = (f"a pretension of {pretension:.6g} N" if pretension is not None else
                  f"a belt of {length:.6g} m (a pretension of {t0 * belt.EA:.6g} N)")
            raise ValueError(f"speed must be below {v_max:.6g} m/s for {at}, where the centrifugal tension takes "
                             f"all of it and the belt leaves the pulleys; got {speed:.6g} m/s")


def drive_si(belt: Belt, pulleys, driver: int = 0, *, pretension: float | None = None,
             length: float | None = None, speed: float = 0.0, density: float | None = None,
             bending: bool = False) -> DriveSIResult:
    """Solve a belt drive given in SI units, in the string limit (creep theory) or with bending.

    Parameters
    ----------
    belt : Belt
        Its H is the unit of length, its EA the unit of force (its L is not read).
    pulleys : sequence of Pulley
        ``center`` and ``d`` in metres (``d`` the pulley's diameter), ``torque`` in N m (the
        load torque, positive where the pulley takes power from the belt), ``mu`` and ``side``
        as in :class:`capstan_ocp.BeltDrive`.
    driver : int, optional
        The driving pulley (default 0).
    pretension : float, optional
        The span tension at zero torque, N (``>= 0``). Exactly one of ``pretension`` and
        ``length``.
    length : float, optional
        The belt's unstretched length, m.
    speed : float, optional
        The belt's speed, m/s (the speed of its unstretched length; default 0, quasi-static).
    density : float, optional
        The belt's density, kg/m^3: needed for a speed, ``w = speed / sqrt(E / density)``.
    bending : bool, optional
        Solve with the belt's bending stiffness (:func:`capstan_ocp.solve_drive`), ``xi`` its
        section's (:attr:`capstan_ocp.Belt.xi`: 1/12 for a rectangle, 1/16 for a circle); the arcs'
        lengths are then ``R beta H`` on the contact radius. Default: the string limit.

    Returns
    -------
    DriveSIResult

    Raises
    ------
    ValueError
        Naming the argument: a belt that is not a Belt, a speed without a density, a negative
        pretension or speed, or a drive that :class:`capstan_ocp.BeltDrive` refuses (its
        message in units of H and EA, which it gives).
    NoEquilibriumError
        Gross slip: the load torques exceed what friction can transmit, in N m.

    Examples
    --------
    The steel belt of the paper over two 50 mm pulleys 0.2 m apart, 20 N of pretension, a load of
    0.1 N m:

    >>> from capstan_ocp import BELTS, Pulley, drive_si
    >>> res = drive_si(BELTS["steel"], [Pulley((0, 0), 0.05, 0.15), Pulley((0.2, 0), 0.05, 0.15, torque=0.1)],
    ...                pretension=20.0)
    >>> round(res.driver_torque_Nm, 6), res.slips_first
    (0.1, 0)
    """
    if not isinstance(belt, Belt):
        raise ValueError(f"belt must be a capstan_ocp.Belt, got {type(belt).__name__}")
    H, EA = belt.H, belt.EA
    if not isinstance(pulleys, (list, tuple)) or not all(isinstance(p, Pulley) for p in pulleys):
        raise ValueError("pulleys must be a sequence of capstan_ocp.Pulley (center, d in m; torque in N m)")
    v = check_finite("speed", speed)
    if v < 0:
        raise ValueError(f"speed must be >= 0 (m/s), got {v}")
    w = 0.0
    if v > 0:
        if density is None or not check_finite("density", density) > 0:
            raise ValueError(f"density must be > 0 (kg/m^3) for a belt speed, got {density}")
        w = v / math.sqrt(belt.E / density)
    if pretension is not None and check_finite("pretension", pretension) < 0:
        raise ValueError(f"pretension must be >= 0 (N), got {pretension}")
    _check_in_si(belt, pulleys, driver, pretension, length, v, density)
    scaled = [Pulley((p.center[0] / H, p.center[1] / H), p.d / H, p.mu, p.side, p.torque / (EA * H)) for p in pulleys]
    try:
        drive = BeltDrive(scaled, driver, None if pretension is None else pretension / EA,
                          None if length is None else check_finite("length", length) / H, w)
    except ValueError as exc:
        raise ValueError(f"{exc} (the drive in units of the belt's H = {H:.4g} m and EA = {EA:.4g} N)") from None
    if bending:
        sol = solve_drive(drive, xi=belt.xi)
        lengths = [(c.adhesion * q.R, c.slip * q.R) for c, q in zip(sol.contacts, drive.pulleys)]
    else:
        lam, first = gross_slip(drive)
        if lam is not None and lam < drive.factor:  # (string_drive's refusal, its torque in N m)
            raise NoEquilibriumError(gross_slip_refusal(drive, lam, first, EA * H, "N m"))
        sol = string_drive(drive)
        lengths = [(c.adhesion_length, c.slip_length) for c in sol.contacts]
    contacts = tuple({"pulley": c.pulley, "wrap": c.wrap, "adhesion": c.adhesion, "slip": c.slip,
                      "adhesion_mm": a * H * 1e3, "slip_mm": s * H * 1e3,
                      "T_in_N": c.tension_in * EA, "T_out_N": c.tension_out * EA, "torque_Nm": c.torque * EA * H}
                     for c, (a, s) in zip(sol.contacts, lengths))
    return DriveSIResult(belt, sol.tensions * EA, contacts, sol.driver_torque * EA * H, np.array(sol.speed_ratio),
                         100.0 * np.array(sol.creep), None if sol.max_torque is None else sol.max_torque * EA * H,
                         sol.max_factor, sol.slips_first, np.asarray(sol.shaft_loads) * EA, sol)

