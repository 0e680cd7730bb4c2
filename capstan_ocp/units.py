"""Solves of real belts in SI units.

A belt of Young's modulus E and thickness H has the axial stiffness EA and
the bending stiffness EI; the model's numbers are (Section 4.1 of the paper)

    f0 = F0 / (E A),   d = D / H,   ell = L / H,   xi = I / (A H^2),

with ``A = W H, I = W H^3 / 12`` (rectangle, xi = 1/12) or
``A = pi H^2 / 4, I = pi H^4 / 64`` (circle of diameter H, xi = 1/16); the
wrap angle phi of the load lines and the friction mu have no units. Results
come back in newtons, millimetres and degrees.

The belts themselves are :mod:`capstan_ocp.belts`' (:class:`Belt`, :class:`BeltScene`,
:data:`BELTS` and :data:`FRICTION`, importable from here as well), the messages in SI units
:mod:`capstan_ocp.si_messages`' (:func:`si_message`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .belts import BELTS, FRICTION, Belt, BeltScene
from .display import html_table
from .errors import CapstanError
from .scene import check_finite as _check_finite
from .si_messages import in_si, si_message
from .solution import Solution
from .solver import solve

__all__ = ["Belt", "BeltScene", "SIResult", "solve_si", "sweep_si", "fit_friction_si", "si_message", "BELTS", "FRICTION"]


@dataclass
class SIResult:
    """An equilibrium in SI units, with the dimensionless solution it came from.

    Attributes
    ----------
    belt : Belt
    D : float
        Cylinder diameter, m.
    mu : float
    phi : float
        Angle between the load lines, radians (pi: both pulled straight down).
    F0, FL : float
        Loading and driving forces, N.
    ratio : float
        ``FL / F0``.
    classic : float
        The classic capstan ratio ``exp(mu phi)`` for the same friction and wrap.
    regime : {"point", "arc"}
    S_a, S_b, S_c : float or None
        Contact point, touch-down and lift-off arclengths along the unstretched belt, mm.
    wrap_deg : float
        Wrapping angle of the contact, degrees.
    strain : float
        Largest axial strain along the belt (extensible scenes; 0 for the inextensible model).
    elongation : float
        Deformed minus material length of the belt, mm (0 for the inextensible model).
    solution : Solution
    """

    belt: Belt
    D: float
    mu: float
    phi: float
    F0: float
    FL: float
    regime: str
    S_a: float | None
    S_b: float | None
    S_c: float | None
    wrap_deg: float
    strain: float
    elongation: float
    solution: Solution

    @property
    def ratio(self) -> float:
        return self.FL / self.F0

    @property
    def classic(self) -> float:
        return math.exp(self.mu * self.phi)

    @property
    def error(self) -> dict | None:
        """The solution's error estimate in SI: ``FL_N`` (newtons), ``S_a_mm``/``S_b_mm``/``S_c_mm``
        (millimetres) and ``wrap_deg`` (degrees); None if the solve estimated none."""
        err = self.solution.error
        if not err:
            return None
        out = {"FL_N": err["ratio"] * abs(self.FL)}
        for k in ("a", "b", "c"):
            v = getattr(self, f"S_{k}")
            if f"s_{k}" in err and v is not None:
                out[f"S_{k}_mm"] = err[f"s_{k}"] * abs(v)
        if "wrap" in err:
            out["wrap_deg"] = math.degrees(err["wrap"])
        return out

    def __repr__(self) -> str:
        return "SIResult " + self.summary()

    def _repr_html_(self) -> str:
        rows = [("belt", f"{self.belt.name or 'belt'}: E={self.belt.E:.4g} Pa, H={self.belt.H * 1e3:.4g} mm, "
                         f"L={self.belt.L:.4g} m, {self.belt.section}"),
                ("cylinder", f"D={self.D * 1e3:.4g} mm, mu={self.mu:.4g}, phi={math.degrees(self.phi):.4g} deg"),
                ("F0 -> FL", f"{self.F0:.6g} N -> {self.FL:.6g} N (FL/F0 = {self.ratio:.6g}, classic {self.classic:.4g})"),
                ("contact", self.regime + (f" at S = {self.S_a:.4g} mm" if self.regime == "point" else
                                           f" from S = {self.S_b:.4g} to {self.S_c:.4g} mm, wrap {self.wrap_deg:.4g} deg"))]
        if self.error:
            rows.append(("error", ", ".join(f"{k}={v:.2g}" for k, v in self.error.items())))
        return html_table("capstan_ocp SIResult", rows)

    def as_dict(self) -> dict:
        return {"belt": self.belt.name, "D_mm": self.D * 1e3, "mu": self.mu, "phi_deg": math.degrees(self.phi),
                "extensible": self.solution.scene.extensible, "F0_N": self.F0, "FL_N": self.FL,
                "ratio": self.ratio, "classic": self.classic, "regime": self.regime, "S_a_mm": self.S_a,
                "S_b_mm": self.S_b, "S_c_mm": self.S_c, "wrap_deg": self.wrap_deg, "strain": self.strain,
                "elongation_mm": self.elongation,
                **({f"error_{k}": v for k, v in self.error.items()} if self.error else {})}

    def summary(self) -> str:
        geo = (f"contact point at S = {self.S_a:.2f} mm" if self.regime == "point"
               else f"contact from S = {self.S_b:.2f} to {self.S_c:.2f} mm, wrap {self.wrap_deg:.2f} deg")
        ext = (f"\n  extensible: largest strain {self.strain:.3e}, elongation {self.elongation:.4g} mm"
               if self.solution.scene.extensible else "")
        return (f"{self.belt.name or 'belt'} on D = {self.D * 1e3:g} mm, mu = {self.mu:g}, "
                f"load lines at phi = {math.degrees(self.phi):g} deg\n"
                f"  F0 = {self.F0:.6g} N  ->  FL = {self.FL:.6g} N   (FL/F0 = {self.ratio:.5g}; "
                f"classic capstan exp(mu phi) = {self.classic:.3g})\n  {geo}{ext}"
                + ("\n  error    " + ", ".join(f"{k}={v:.2g}" for k, v in self.error.items()) if self.error else ""))


def _friction(belt: Belt, mu):
    if mu is None:
        mu = FRICTION.get(belt.name, (None,))[0]
        if mu is None:
            raise ValueError("mu must be given for a belt with no measured friction")
    return mu


def _diameter(D, belt: Belt) -> float:
    """The cylinder diameter in metres, checked in SI units (the belt must reach over the cylinder)."""
    D = _check_finite("D", D)
    if D <= 0:
        raise ValueError(f"D must be > 0 (m), got {D}")
    half_turn = math.pi * (D + belt.H) / 2  # the centre line's half circumference on the cylinder
    if belt.L <= half_turn:
        raise ValueError(f"D = {D:g} m is too large for a belt {belt.L:g} m long: it must reach over half the "
                         f"cylinder, L > pi (D + H) / 2 = {half_turn:.4g} m")
    return D


def solve_si(belt: Belt, F0: float, D: float = 0.050, mu: float | None = None, *, phi: float = math.pi,
             extensible: bool = False, **kwargs) -> SIResult:
    """Solve a belt on a cylinder in SI units.

    Parameters
    ----------
    belt : Belt
    F0 : float
        Load, N (> 0).
    D : float, optional
        Cylinder diameter, m (default 50 mm, the steel cylinder of Section 7).
    mu : float, optional
        Friction coefficient; default: the belt's measured value in :data:`FRICTION`.
    phi : float, optional
        Angle between the two load lines, radians (default pi, the paper's
        belts pulled straight down; a belt drive's wrap on a pulley).
    extensible : bool, optional
        The extensible belt (strain ``F / EA``).
    **kwargs
        Passed to :func:`capstan_ocp.solve` (mesh, guess, tol, ...).

    Returns
    -------
    SIResult
    """
    F0 = _check_finite("F0", F0)
    if F0 <= 0:
        raise ValueError(f"F0 must be > 0 (N), got {F0}")
    D, mu = _diameter(D, belt), _friction(belt, mu)
    try:
        sol = solve(F0 / belt.EA, D / belt.H, mu, belt.xi, belt.L / belt.H, phi=phi, extensible=extensible,
                    **kwargs)
    except CapstanError as exc:  # the refusal in newtons and millimetres, the solver's text as its detail
        raise in_si(exc, belt, f"F0 = {F0:.4g} N on D = {D * 1e3:.4g} mm", f"{F0:.4g} N") from exc
    return _si_result(belt, D, sol)


def _si_result(belt: Belt, D: float, sol: Solution) -> SIResult:
    mm = belt.H * 1e3

    def scale(v):
        return None if v is None else v * mm

    sc = sol.scene
    strain = float(np.max(np.abs(sol.profile.strain))) if sc.extensible else 0.0
    elong = (sum(sol.deformed.values()) - sum(sol.lengths.values())) * mm
    return SIResult(belt, D, sc.mu, sc.phi, sol.f0 * belt.EA, sol.fl * belt.EA, sol.regime, scale(sol.s_a),
                    scale(sol.s_b), scale(sol.s_c), math.degrees(sol.wrap), strain, elong, sol)


@dataclass(frozen=True)
class RouteSIResult:
    """A belt over a route of pulleys, in SI units, with the dimensionless solution it came from.

    Attributes
    ----------
    belt : Belt
    route : Route
        The route as given: centres and diameters in metres.
    F0, FL : float
        The loads at the two ends, N.
    contacts : tuple of dict
        Per pulley: ``pulley``, ``kind``, ``S_a_mm``/``S_b_mm``/``S_c_mm`` (arclengths along the
        unstretched belt; None where not in contact), ``wrap_deg``, ``T_in_N`` and ``T_out_N``
        (the tensions of the free belt on either side).
    solution : Solution
    """

    belt: Belt
    route: object
    F0: float
    FL: float
    contacts: tuple
    solution: object

    @property
    def ratio(self) -> float:
        return self.FL / self.F0

    @property
    def classic(self) -> float:
        """``exp(sum mu_i phi_i)`` at the string route's wraps."""
        return self.solution.classic

    @property
    def error(self) -> dict | None:
        """The error estimate of FL, N: ``error["ratio"] |FL|`` (None if the solve estimated none)."""
        err = self.solution.error
        return None if err is None else {"FL_N": err["ratio"] * abs(self.FL)}

    def as_dict(self) -> dict:
        return {"belt": self.belt.name, "F0_N": self.F0, "FL_N": self.FL, "ratio": self.ratio,
                "classic": self.classic, "contacts": [dict(c) for c in self.contacts],
                **({f"error_{k}": v for k, v in self.error.items()} if self.error else {})}

    def summary(self) -> str:
        lines = [f"{self.belt.name or 'belt'} over {len(self.contacts)} pulleys: F0 = {self.F0:.6g} N  ->  "
                 f"FL = {self.FL:.6g} N   (FL/F0 = {self.ratio:.5g}; classic exp(sum mu phi) = {self.classic:.3g})"]
        for c in self.contacts:
            where = {"point": lambda: f"point at S = {c['S_a_mm']:.2f} mm",
                     "arc": lambda: f"arc S = {c['S_b_mm']:.2f} .. {c['S_c_mm']:.2f} mm, wrap {c['wrap_deg']:.2f} deg",
                     "none": lambda: "no contact"}[c["kind"]]()
            lines.append(f"  pulley {c['pulley']}: {where}; tension {c['T_in_N']:.5g} -> {c['T_out_N']:.5g} N")
        if self.error:
            lines.append("  error    " + ", ".join(f"{k}={v:.2g}" for k, v in self.error.items()))
        return "\n".join(lines)

    def __repr__(self) -> str:
        return "RouteSIResult " + self.summary()


def solve_route_si(belt: Belt, F0: float, route, **kwargs) -> RouteSIResult:
    """Solve a belt over a route of pulleys in SI units.

    Parameters
    ----------
    belt : Belt
        Its thickness H sets the unit of length, its EA the unit of force, its length L the rod's.
    F0 : float
        Load at the end ``s = 0``, N (> 0).
    route : Route
        Pulley centres and diameters in metres (each pulley's mu and side as usual).
    **kwargs
        Passed to :func:`capstan_ocp.solve_route` (extensible, mesh, guess, ...).

    Returns
    -------
    RouteSIResult
    """
    from .route_solver import solve_route
    from .routes import Pulley, Route

    F0 = _check_finite("F0", F0)
    if F0 <= 0:
        raise ValueError(f"F0 must be > 0 (N), got {F0}")
    if not isinstance(route, Route):
        raise ValueError(f"route must be a capstan_ocp.Route (centres and diameters in metres), got "
                         f"{type(route).__name__}")
    H = belt.H
    scaled = Route(tuple(Pulley((q.center[0] / H, q.center[1] / H), q.d / H, q.mu, q.side) for q in route.pulleys),
                   route.pull0, route.pullL)
    try:
        sol = solve_route(F0 / belt.EA, scaled, belt.xi, belt.L / H, **kwargs)
    except CapstanError as exc:
        raise in_si(exc, belt, f"F0 = {F0:.4g} N", f"{F0:.4g} N") from exc
    mm = H * 1e3

    def at(v):
        return None if math.isnan(v) else v * mm

    contacts = tuple({"pulley": c.pulley, "kind": c.kind, "S_a_mm": at(c.s_a), "S_b_mm": at(c.s_b),
                      "S_c_mm": at(c.s_c), "wrap_deg": math.degrees(c.wrap), "T_in_N": c.tension_in * belt.EA,
                      "T_out_N": c.tension_out * belt.EA} for c in sol.contacts)
    return RouteSIResult(belt, route, sol.f0 * belt.EA, sol.fl * belt.EA, contacts, sol)


def sweep_si(belt: Belt, F0s, D: float = 0.050, mu: float | None = None, *, phi: float = math.pi,
             extensible: bool = False, **kwargs):
    """A load sweep in SI units: F_L in newtons for each F0 in newtons.

    Parameters
    ----------
    belt : Belt
    F0s : array_like
        Loads, N.
    D : float, optional
        Cylinder diameter, m.
    mu : float, optional
        Friction; default the belt's measured value.
    phi : float, optional
        Angle between the load lines, radians.
    extensible : bool, optional
    **kwargs
        Passed to :func:`capstan_ocp.sweeps.sweep`.

    Returns
    -------
    F0, FL : ndarray
        Loads and driving forces, N (NaN where a load failed).
    result : SweepResult
        The dimensionless sweep.
    """
    from .sweeps import sweep

    F0s = np.asarray(F0s, dtype=float)
    if np.any(~np.isfinite(F0s)) or np.any(F0s <= 0):
        raise ValueError("F0 must be > 0 (N) and finite")
    D, mu = _diameter(D, belt), _friction(belt, mu)
    res = sweep(F0s / belt.EA, D / belt.H, mu, belt.xi, belt.L / belt.H, phi=phi, extensible=extensible, **kwargs)
    return F0s, res.column("fl") * belt.EA, res


def fit_friction_si(belt: Belt, F0, FL, D: float = 0.050, *, phi: float = math.pi, extensible: bool = False,
                    mu0: float | None = None, fit_xi: bool = False, **kwargs):
    """Fit mu to forces measured in newtons on a belt of known geometry (:func:`capstan_ocp.fit.fit_friction`).

    Parameters
    ----------
    belt : Belt
    F0, FL : array_like
        Measured loading and driving forces, N.
    D : float, optional
        Cylinder diameter, m.
    phi, extensible, mu0, fit_xi, **kwargs
        As in :func:`capstan_ocp.fit.fit_friction`.

    Returns
    -------
    FitResult
        Forces reported in newtons (``force_unit = EA``).
    """
    from .fit import fit_friction

    D = _diameter(D, belt)
    F0, FL = np.asarray(F0, dtype=float), np.asarray(FL, dtype=float)
    try:
        res = fit_friction(F0 / belt.EA, FL / belt.EA, D / belt.H, xi=belt.xi, ell=belt.L / belt.H, phi=phi,
                           extensible=extensible, mu0=mu0, fit_xi=fit_xi, **kwargs)
    except CapstanError as exc:
        raise in_si(exc, belt, f"loads {F0.min():.4g} to {F0.max():.4g} N on D = {D * 1e3:.4g} mm") from exc
    res.force_unit, res.force_label = belt.EA, "N"
    return res
