"""A belt drive with bending stiffness: the closed extensible elastica, adhesion and slip on every pulley.

The belt is the project's extensible rod (docs/model.md): forces in EA (the strain is the
tension ``n1``), moments ``m = xi k`` with ``k`` the curvature of the deformed centre line,
lengths in thicknesses. docs/drives.md, "With bending", derives every equation below; (B1)-(B15)
are its numbers.

The loop, ``s = 0`` at the driver's touch-down (in fact at every pulley's, since the closure is
one more touch-down): for each pulley ``i`` in the order of travel,

- a touch-down joint at the unknown angle ``alpha_b,i`` with a purely normal concentrated force
  ``lambda_b,i >= 0`` (B2): the tension ``n1`` and the moment are continuous there;
- an adhesion arc of wrap ``beta_a,i``: no sliding, constant stretch, so ``n1 = n1a,i``
  constant, ``n2 = 0``, no friction, ``p2 = n1a / R`` (B1);
- a slip arc of wrap ``beta_s,i`` with friction at its limit against the sliding (B3):
  ``p1 = -s mu p2``, ``s = sign(Q_i)`` the sign of the tension change along travel; the arc's
  exact transfer :func:`capstan_ocp.phases.arc_transfer` with ``mu -> s mu``. For ``s = +1`` (a
  load) it is taken forward from the adhesion arc's state ``(n1a, 0)`` (its touch-down layer of
  width mu/2 sits at the boundary), and the lift-off carries a concentrated force
  ``lambda_c d2 sigma`` with friction ``f = mu lambda_c`` (B4). For ``s = -1`` (the driver) it
  is the mirror image: taken backward from its lift-off state, the layer sits at the lift-off,
  which carries no concentrated force, and the boundary with the adhesion arc a normal one
  ``lambda_ab >= 0`` (B5);
- a free span to the next pulley (constant force ``n``, the elastica).

A pulley of ``s = +1`` carrying less torque than its lift-off friction can hold
(``Q < mu lambda_c (R - 1/2)``) sticks: ``beta_s = 0`` and a lift-off friction ``0 <= f <= mu
lambda_c`` (B6); an idler (``Q = 0``) sticks with ``f = 0``. The torques (B7):
``Q_i = R_i (n1(c-) - n1a,i) + f_i (R_i - 1/2)``; each load's is given, the driver's balances
them. The unstretched length (B8) is fixed: ``length=``, or with ``pretension`` the length of the
bending loop whose spans carry ``pretension`` at zero torque (one more solve). The speeds (B9):
``omega_i R_i = c (1 + n1a,i + f_b,i)``, the strain where the contact sticks: its adhesion arc's, or
on the driver past its adhesion arc the arriving span's at touch-down (B14; ``f_b = 0`` before).

An idler never slips: one frictionless arc, or a frictionless point where it is wrapped by less
than the elastica's ``2 sqrt(xi / T) / R`` (B10). A load or the driver wrapped that little is a point
with friction: the force ``lambda sigma d2 - f d1``, ``|f| <= mu lambda``, jumps ``n1`` by ``f`` and the
curvature by ``sigma f / (2 xi)``; its torque is ``Q = f (R - 1/2)``; it sticks at its entry, so its
pulley turns at the arriving span's strain; its gross slip is ``s f = mu lambda`` (B10, B13). A point
whose curvature margin fails along the load becomes an arc. At a belt speed ``w`` the effective force
``N = n - w^2 (1 + n1) d1`` takes n's place in every balance (B12); the rotary inertia of the
sections is neglected. Gross slip (B13) is located directly, past each pulley's adhesion arc: on
the driver its touch-down's friction rises to its limit (B14), on a load its touch-down's normal
force passes into the slip arc's layer (B15); there the pulley's contact is the open route's
sliding arc. :func:`capstan_ocp.drive_bending_sweep.sweep_drive_bending` follows the load to it.

The module holds the results and :func:`solve_drive`; the loop's system is
:mod:`capstan_ocp.drive_bending_nlp`, the path along the load :mod:`capstan_ocp.drive_bending_path`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .collocation import nodes
from .drive_bending_nlp import DEGREE, POINTS, loop_parameters
from .drive_bending_path import locate_gross_slip, march, refuse_frictionless, start_at_zero_torque
from .drive_string import string_drive
from .drives import BeltDrive
from .errors import NoEquilibriumError, ToleranceNotReached
from .plot_drives import plot_bending_drive

__all__ = ["BendingSpan", "BendingContact", "BendingDriveSolution", "solve_drive", "bending_result"]


@dataclass(frozen=True)
class BendingSpan:
    """A free span of the loop with bending, from pulley ``start`` to pulley ``end``.

    Attributes
    ----------
    start, end : int
    tension : float
        The span's tension far from the pulleys, EA, where the curvature has decayed and
        ``N1 -> |N|``: ``T = (|N| + w^2) / (1 - w^2)`` (B12), ``|n|`` at rest.
    force : (float, float)
        ``N = (N_x, N_y)``, EA: the effective force (B12), ``n`` at rest.
    length : float
        The deformed length of the free elastica between lift-off and touch-down, thicknesses.
    unstretched : float
        Its material length ``int dsigma / (1 + n1)``.
    effective : float
        ``|N| = T - w^2 (1 + T)`` (B12); the tension at rest.
    """

    start: int
    end: int
    tension: float
    force: tuple
    length: float
    unstretched: float
    effective: float


@dataclass(frozen=True)
class BendingContact:
    """The belt on one pulley with bending: touch-down, adhesion arc, slip arc, lift-off.

    Attributes
    ----------
    pulley : int
    wrap : float
        ``beta_a + beta_s``, rad: the contact's angle (shorter than the string's, Kong and Parker).
    adhesion, slip : float
        The arcs' angles, rad.
    touchdown, liftoff : float
        The contact angles ``alpha_b``, ``alpha_c`` on the pulley (rad, from its centre).
    tension_in, tension_out : float
        The tension ``n1`` (the strain) on the adhesion arc and at the end of the slip arc
        (``n1(c-)``), EA; at a speed ``(N1 + w^2) / (1 - w^2)`` (B12). The other forces of a
        contact are the contact's own (what the pulley feels), as the effective force's jumps.
    lambda_touchdown, lambda_liftoff : float
        The normal concentrated forces at touch-down and at lift-off (for a pulley whose tension
        falls, the normal force at the adhesion-slip boundary instead, the lift-off being smooth), EA.
    friction_liftoff : float
        ``f``, the lift-off's concentrated friction along the travel's ``-d1``, EA (B4, B6); on a point
        contact the point's (B10): ``Q / (R - 1/2)``, > 0 on a load, < 0 on the driver, 0 on an idler.
    torque : float
        The belt's torque on the pulley in its sense of rotation (B7), EA H.
    sticks : bool
        True when the pulley has no slip arc (an idler, a small load held by the lift-off's friction, or
        a point contact, which sticks at its entry below its friction limit).
    friction_touchdown : float
        The touch-down's concentrated friction along travel, EA: 0 while an adhesion arc remains;
        on the driver past it (B14), up to ``mu (lambda_touchdown + lambda_liftoff)`` at gross slip.
    """

    pulley: int
    wrap: float
    adhesion: float
    slip: float
    touchdown: float
    liftoff: float
    tension_in: float
    tension_out: float
    lambda_touchdown: float
    lambda_liftoff: float
    friction_liftoff: float
    torque: float
    sticks: bool
    friction_touchdown: float = 0.0

    @property
    def kind(self) -> str:
        """``"point"`` (a pulley wrapped too little for an arc: no arc, wrap 0) or ``"arc"``, as a
        route's contact kinds (:attr:`capstan_ocp.RouteContact.kind`)."""
        return "point" if self.wrap == 0 else "arc"


@dataclass(frozen=True, repr=False)
class BendingDriveSolution:
    """A belt drive's steady state with bending stiffness (:func:`solve_drive`).

    Attributes
    ----------
    drive : BeltDrive
    xi : float
        The belt's bending stiffness ``I / (A H^2)``.
    spans : tuple of BendingSpan
    contacts : tuple of BendingContact
    driver_torque : float
        The motor's torque on the driver, EA H (``-contacts[driver].torque``).
    speed_ratio : tuple of float
        ``omega_k R_k / (omega_d R_d) = (1 + n1a,k + f_b,k) / (1 + n1a,d + f_b,d)`` (B9, B14): each
        pulley's surface speed is the belt's where it sticks, on its adhesion arc (``f_b = 0``), or
        on the driver past its adhesion arc at the stick end of its touch-down, the arriving span's
        strain ``n1a + f_b``; on a point contact at its entry, the arriving span's strain (B10).
    creep : tuple of float
        ``1 - speed_ratio``.
    shaft_loads : ndarray, shape (N, 2)
        The belt's force on each pulley, ``n_out - n_in`` (the spans' forces), EA.
    unstretched_length : float
        ``L0``, thicknesses.
    margins : dict
        The smallest value of each sign condition (all >= 0 on a returned solution).
    profile : dict
        Each span's nodes: ``x<j>, y<j>, th<j>, k<j>`` (arrays), and each slip arc's ``slip_n1<i>``.
    string : DriveSolution or None
        Creep theory on the same drive (:func:`capstan_ocp.string_drive`), for comparison; None
        where creep theory refuses the drive (its gross slip comes before the bending drive's).
    max_factor : float or None
        ``lambda*`` (B13): the factor on the pulleys' torques (:attr:`BeltDrive.factor`) at which
        the first adhesion arc vanishes (gross slip), whatever factor the drive runs at; None when
        not computed (``limit=False``) or no pulley has a torque.
    max_torque : float or None
        The driver's torque there, EA H: of the gross-slip state itself (with bending the torques
        are not quite linear in the load).
    slips_first : int or None
        The pulley whose adhesion arc vanishes at ``lambda*``.
    """

    drive: BeltDrive
    xi: float
    spans: tuple
    contacts: tuple
    driver_torque: float
    speed_ratio: tuple
    creep: tuple
    shaft_loads: np.ndarray
    unstretched_length: float
    margins: dict
    profile: dict = field(repr=False)
    string: object = field(repr=False, default=None)
    max_factor: float | None = None
    max_torque: float | None = None
    slips_first: int | None = None

    @property
    def tensions(self) -> np.ndarray:
        """The span tensions ``T_j`` (far from the pulleys), shape (N,)."""
        return np.array([s.tension for s in self.spans])

    @property
    def effective_tensions(self) -> np.ndarray:
        """``|N_j| = T_j - w^2 (1 + T_j)`` (B12), shape (N,); the tensions at rest."""
        return np.array([s.effective for s in self.spans])

    def as_dict(self) -> dict:
        """Plain numbers, by name (JSON-ready): ``xi``, ``driver``, ``speed``, ``factor``, ``driver_torque``,
        ``spans`` (each span's fields), ``contacts`` (each contact's, and its ``kind``), ``speed_ratio``, ``creep``,
        ``max_factor``, ``max_torque``, ``slips_first``, ``shaft_loads`` (``[x, y]`` per pulley, EA),
        ``unstretched_length``, ``margins``, and ``string``: creep theory's on the same drive
        (:meth:`capstan_ocp.DriveSolution.as_dict`, None where it refuses). The units are :class:`BeltDrive`'s."""
        return {"xi": self.xi, "driver": self.drive.driver, "speed": self.drive.speed, "factor": self.drive.factor,
                "driver_torque": self.driver_torque, "spans": [dict(vars(s)) for s in self.spans],
                "contacts": [dict(vars(c), kind=c.kind) for c in self.contacts], "speed_ratio": list(self.speed_ratio),
                "creep": list(self.creep), "max_factor": self.max_factor, "max_torque": self.max_torque,
                "slips_first": self.slips_first, "shaft_loads": self.shaft_loads.tolist(),
                "unstretched_length": self.unstretched_length, "margins": dict(self.margins),
                "string": None if self.string is None else self.string.as_dict()}

    def summary(self) -> str:
        """A few lines in the string solution's layout (:meth:`capstan_ocp.DriveSolution.summary`): the
        driver's torque and the limit, one line per span and per pulley; under each, creep theory's
        number and the bending's change against it (``sol.string``, where it holds)."""
        s0 = self.string
        lines = [f"capstan_ocp drive with bending (xi = {self.xi:.6g}): driver {self.drive.driver}, torque "
                 f"{self.driver_torque:.6g} EA H" + ("" if self.drive.speed == 0 else
                                                     f", belt speed w = {self.drive.speed:.6g}")]
        if self.max_factor is not None:
            times = (f"{self.max_factor:.6g} times the loads" if self.drive.factor == 1 else
                     f"factor {self.max_factor:.6g} on the pulleys' torques, against this drive's "
                     f"{self.drive.factor:.6g}")
            lines.append(f"  max torque {self.max_torque:.6g} EA H ({times}): pulley {self.slips_first} slips first"
                         + ("" if s0 is None or s0.max_torque is None else
                            f"; string limit {s0.max_torque:.6g} EA H (pulley {s0.slips_first})"))
        else:
            lines.append("  max torque: " + ("not located" if any(q.torque != 0 for q in self.drive.pulleys)
                                             else "none (no pulley is given a torque)"))
        for j, s in enumerate(self.spans):
            lines.append(f"  span {s.start}->{s.end}: tension {s.tension:.6e} EA, length {s.length:.6g} H"
                         + ("" if s0 is None else f"; string {s0.spans[j].tension:.6e} EA "
                                                  f"({s.tension - s0.spans[j].tension:+.3e})"))
        for c in self.contacts:
            i = c.pulley
            lines.append(f"  pulley {i}: wrap {c.wrap:.6g} rad = adhesion {c.adhesion:.6g} + slip {c.slip:.6g}"
                         f"{(' (a point contact)' if c.wrap == 0 else ' (sticks)') if c.sticks else ''}; torque "
                         f"{c.torque:.6e} EA H; speed ratio "
                         f"{self.speed_ratio[i]:.9g} (creep {self.creep[i]:.6e}); shaft load "
                         f"({self.shaft_loads[i, 0]:.6e}, {self.shaft_loads[i, 1]:.6e}) EA")
            if s0 is not None:
                k = s0.contacts[i]
                lines.append(f"    string limit: wrap {k.wrap:.6g} ({c.wrap - k.wrap:+.4g}), slip {k.slip:.6g} "
                             f"({c.slip - k.slip:+.4g}) rad; creep {s0.creep[i]:.6e} "
                             f"({self.creep[i] - s0.creep[i]:+.3e})")
        return "\n".join(lines)

    def plot(self, ax=None, string: bool = True, labels: bool = True):
        """Draw the drive to scale with its arcs coloured and labelled
        (:func:`capstan_ocp.plot_drives.plot_bending_drive`); returns the Axes."""
        return plot_bending_drive(self, ax=ax, string=string, labels=labels)

    def __repr__(self) -> str:
        def nums(v):
            return "[" + ", ".join(f"{x:.6g}" for x in v) + "]"
        return (f"BendingDriveSolution(xi {self.xi:.6g}; driver {self.drive.driver}: torque {self.driver_torque:.6g}; "
                f"span tensions {nums(self.tensions)}; adhesion {nums(c.adhesion for c in self.contacts)} rad, "
                f"slip {nums(c.slip for c in self.contacts)} rad; speed_ratio {nums(self.speed_ratio)})")


def solve_drive(drive: BeltDrive, xi: float = 1 / 12, mesh: int = 48, tol: float | None = None,
                steps: int = 4, limit: bool = True) -> BendingDriveSolution:
    """A belt drive's steady state with bending stiffness: the closed extensible elastica.

    Every pulley's contact is a touch-down with a normal force, an adhesion arc (frictionless,
    constant tension), a slip arc (friction at its limit against the sliding) and a lift-off;
    the spans are free elastica (the module's docstring, docs/drives.md "With bending"). The
    square system is solved by IPOPT: first at zero torque from the string loop (each contact
    shortened by the elastica length ``sqrt(xi / T0)``), where every pulley sticks; then along
    the load torques ``lambda Q`` for ``lambda`` from 0 to 1 in ``steps`` steps (halved on a
    failure), a load switching from sticking to slipping where its lift-off friction reaches
    ``mu lambda_c`` (B6).

    Parameters
    ----------
    drive : BeltDrive
        Its pretension (or the tension that its ``length`` gives the string) ``> 0``; at its
        ``speed`` the effective force of (B12) takes the force's place.
    xi : float, optional
        Bending stiffness ``I / (A H^2)``, ``> 0`` (1/12: a rectangular belt).
    mesh : int, optional
        Radau intervals per span (even, ``>= 8``), graded toward both ends.
    tol : float, optional
        If given, the mesh is doubled until two successive meshes agree on the span tensions
        (relative to the pretension), the arcs (rad) and the speed ratios to ``tol``.
    steps : int, optional
        Continuation steps in the load torques (``>= 1``).
    limit : bool, optional
        Also locate gross slip (B13): ``max_factor``, ``max_torque``, ``slips_first`` (a few
        more solves, continued from the answer).

    Returns
    -------
    BendingDriveSolution

    Raises
    ------
    ValueError
        Naming the argument: not a BeltDrive, a zero pretension, ``xi``, ``mesh``,
        ``tol`` or ``steps`` out of range.
    NoEquilibriumError
        Gross slip: an adhesion arc shrinks to nothing (the slip arc fills the contact), or a point
        contact's friction would pass mu times its normal force.
    ConvergenceError
        IPOPT failed (the reason and its status in one line).

    Examples
    --------
    Two pulleys of diameters 100 and 200, 400 apart, 1e-3 EA of pretension, a load of 0.02 EA H:
    the slip arcs and the contacts are shorter than creep theory's, the span tensions nearly its.

    >>> from capstan_ocp import BeltDrive, Pulley
    >>> from capstan_ocp.drive_bending import solve_drive
    >>> drive = BeltDrive([Pulley((0, 0), 100, 0.3), Pulley((400, 0), 200, 0.3, torque=0.02)], pretension=1e-3)
    >>> sol = solve_drive(drive, xi=1 / 12)
    >>> [round(c.slip, 3) for c in sol.contacts], [round(c.slip, 3) for c in sol.string.contacts]
    ([0.492, 0.577], [0.657, 0.657])
    >>> [round(c.wrap, 3) for c in sol.contacts], [round(c.wrap, 3) for c in sol.string.contacts]
    ([2.532, 3.21], [2.891, 3.392])
    >>> round(sol.max_factor, 3), sol.slips_first
    (4.212, 0)
    """
    if tol is not None and not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be None or a finite number > 0, got {tol!r}")
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise ValueError(f"steps must be an integer >= 1, got {steps!r}")
    T0 = effective_pretension(drive, xi, mesh)
    if tol is None:
        return _solve(drive, float(xi), mesh, steps, T0, bool(limit))
    prev = _solve(drive, float(xi), mesh, steps, T0, bool(limit))
    for _ in range(3):
        mesh *= 2
        sol = _solve(drive, float(xi), mesh, steps, T0, bool(limit))
        diff = _difference(prev, sol, T0)
        if diff <= tol:
            return sol
        prev = sol
    raise ToleranceNotReached(f"solve_drive: meshes up to {mesh} intervals per span still differ by {diff:.2e} "
                              f"> tol {tol}")


def _difference(a, b, T0) -> float:
    """The largest difference between two solutions: span tensions / T0, arcs (rad), speed ratios."""
    d = [np.max(np.abs(a.tensions - b.tensions)) / T0]
    d += [abs(x.adhesion - y.adhesion) for x, y in zip(a.contacts, b.contacts)]
    d += [abs(x.slip - y.slip) for x, y in zip(a.contacts, b.contacts)]
    d += [abs(x - y) for x, y in zip(a.speed_ratio, b.speed_ratio)]
    return float(max(d))


def effective_pretension(drive, xi, mesh) -> float:
    """The drive, ``xi`` and ``mesh`` of a solve with bending checked (:func:`solve_drive`,
    :func:`capstan_ocp.drive_bending_sweep.sweep_drive_bending`), and the effective pretension
    ``N0 = T0 - w^2 (1 + T0)`` of (B12) at the drive's belt speed w (> 0: BeltDrive checks the speed).

    Raises
    ------
    ValueError
        Naming ``drive``, ``xi`` or ``mesh`` and what each may be; a loaded pulley with no friction
        (:func:`capstan_ocp.drive_bending_path.refuse_frictionless`).
    """
    if not isinstance(drive, BeltDrive):
        raise ValueError(f"drive must be a capstan_ocp.BeltDrive, got {type(drive).__name__}")
    if not (isinstance(xi, (int, float)) and math.isfinite(xi) and xi > 0):
        raise ValueError(f"xi must be a finite number > 0 (I / (A H^2); 1/12 for a rectangle), got {xi!r}")
    if isinstance(mesh, bool) or not isinstance(mesh, int) or mesh < 8 or mesh % 2:
        raise ValueError(f"mesh must be an even integer >= 8 (Radau intervals per span), got {mesh!r}")
    T0 = drive.pretension if drive.length is None else drive.loop.length / drive.length - 1.0
    if not T0 > 0:
        raise ValueError("drive: pretension must be > 0 for a drive with bending (a belt with bending and no "
                         f"tension has no elastica length sqrt(xi / T0) to hold it to its pulleys), got {T0}")
    refuse_frictionless(drive)
    w2 = drive.speed ** 2
    return T0 - w2 * (1 + T0)


def _solve(drive, xi, mesh, steps, T0, limit=False):
    ctx, w = start_at_zero_torque(drive, xi, mesh, T0)
    # (2) along the load torques, lam from 0 to the drive's factor.
    saved = (ctx["nlp"], ctx["st"], ctx["slip"].copy(), w)
    try:
        w, par = march(ctx, w, 0.0, drive.factor, steps)
    except NoEquilibriumError as exc:
        if not str(exc).startswith("gross slip"):
            raise
        raise _past_gross_slip(ctx, saved, drive, xi) from None
    nlp, st = ctx["nlp"], ctx["st"]  # (an idler's point may have become an arc on the way)
    sol = bending_result(drive, xi, nlp, w, par, st, ctx["L0"])
    if limit and any(q.torque != 0 for q in drive.pulleys):
        factor, first, wg, gpar = locate_gross_slip(ctx, w, sol)
        # The driver's torque at gross slip, of that state (not linear in the factor with bending).
        top = -float(ctx["nlp"].values(wg, gpar)[f"Q{drive.driver}"])
        sol = replace(sol, max_factor=factor, max_torque=top, slips_first=first)
    return sol


def _past_gross_slip(ctx, saved, drive, xi) -> NoEquilibriumError:
    """The refusal of a drive asked past gross slip, at its limit: lam* located directly from the
    zero-torque state (B13, :func:`capstan_ocp.drive_bending_path.locate_gross_slip`; the march's
    step where it failed is no limit), in the words of the string drive's refusal (the share of the
    asked torques the drive holds and the driver's torque there)."""
    ctx["nlp"], ctx["st"], w0 = saved[0], saved[1], saved[3]
    ctx["slip"][:] = saved[2]
    at_rest = replace(drive, factor=0.0)
    par0 = loop_parameters(ctx["nlp"], at_rest, xi, ctx["L0"], ctx["T0"], 1.0, 0.0, ctx["slip"], ctx["ls"], ctx["ks"])
    sol0 = bending_result(at_rest, xi, ctx["nlp"], w0, par0, ctx["st"], ctx["L0"])
    factor, first, wg, gpar = locate_gross_slip(ctx, w0, sol0)
    top = -float(ctx["nlp"].values(wg, gpar)[f"Q{drive.driver}"])
    return NoEquilibriumError(f"gross slip: pulley {first} cannot transmit these torques, its contact slides whole; "
                              f"with bending the drive holds at most {factor / drive.factor:.6g} times them (a driver "
                              f"torque of {top:.6g} EA H)",
                              detail=f"solve_drive: lambda* = {factor:.8g} times the pulleys' torques (pulley {first} "
                                     f"slips first), asked {drive.factor:.8g}")


def bending_result(drive, xi, nlp, w, par, st, L0):
    """The :class:`BendingDriveSolution` of a solved system ``w`` (parameters ``par``, structure ``st``,
    unstretched length ``L0``): its named values read off, the tensions from the effective forces (B12),
    the speeds (B9), the shaft loads, and creep theory's answer beside it (None where that refuses)."""
    v = nlp.values(w, par)
    N, d = len(drive.pulleys), drive.driver
    w2 = drive.speed ** 2

    def actual(N1):  # (B12): the tension (the strain) from the effective force
        return float((N1 + w2) / (1 - w2))

    spans = tuple(BendingSpan(j, (j + 1) % N, actual(v[f"T{j}"]), (float(v[f"nx{j}"]), float(v[f"ny{j}"])),
                              float(v[f"Ld{j}"]), float(v[f"Lspan{j}"]), float(v[f"T{j}"])) for j in range(N))
    contacts = []
    for i in range(N):
        lamc = v[f"lc{i}"] if st.signs[i] > 0 else v[f"lab{i}"]
        sticks = st.kinds[i] in POINTS or par[nlp.param_names.index(f"slip{i}")] == 0
        contacts.append(BendingContact(i, float(v[f"wa{i}"] + v[f"ws{i}"]), float(v[f"wa{i}"]), float(v[f"ws{i}"]),
                                       float(v[f"ab{i}"]), float(v[f"ac{i}"]), actual(v[f"n1a{i}"]),
                                       actual(v[f"n1c{i}"]), float(v[f"lb{i}"]), float(lamc), float(v[f"fc{i}"]),
                                       float(v[f"Q{i}"]), bool(sticks), float(v[f"fb{i}"])))
    # (B9), (B14): the strain where each contact sticks, n1a + f_b (the arriving span's past the adhesion arc).
    n1s = np.array([actual(v[f"n1a{i}"] + v[f"fb{i}"]) for i in range(N)])
    speed = (1 + n1s) / (1 + n1s[d])
    creep = (n1s[d] - n1s) / (1 + n1s[d])
    forces = np.array([s.force for s in spans])
    shaft = forces - np.roll(forces, 1, axis=0)
    profile = {k: np.asarray(v[k]) for k in v
               if (k[:1] in "xyk" and k[1:].isdigit()) or (k[:2] == "th" and k[2:].isdigit()) or k.startswith("slip_")}
    for j in range(N):  # each span's nodes in deformed arclength from its lift-off
        profile[f"s{j}"] = spans[j].length * nodes(np.asarray(st.span_widths[j]), DEGREE)
    try:
        string = string_drive(drive)
    except Exception:  # the string's own refusal (gross slip) does not void the bending answer
        string = None
    return BendingDriveSolution(drive, xi, spans, tuple(contacts), -float(v[f"Q{d}"]), tuple(map(float, speed)),
                                tuple(map(float, creep)), shaft, L0, nlp.margins(w, par), profile, string)
