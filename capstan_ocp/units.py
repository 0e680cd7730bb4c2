"""Real belts in SI units.

A belt of Young's modulus E and thickness H has the axial stiffness EA and
the bending stiffness EI; the model's numbers are (Section 4.1 of the paper)

    f0 = F0 / (E A),   d = D / H,   ell = L / H,   xi = I / (A H^2),

with ``A = W H, I = W H^3 / 12`` (rectangle, xi = 1/12) or
``A = pi H^2 / 4, I = pi H^4 / 64`` (circle of diameter H, xi = 1/16); the
wrap angle phi of the load lines and the friction mu have no units. Results
come back in newtons, millimetres and degrees.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from .display import html_table
from .errors import CapstanError
from .scene import check_finite as _check_finite
from .solution import Solution
from .solver import solve

__all__ = ["Belt", "BeltScene", "SIResult", "solve_si", "sweep_si", "fit_friction_si", "si_message", "BELTS", "FRICTION"]

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_FORCE_NAMES = {"f0": "F0", "f0*": "F0*", "f0_star": "F0*", "fl": "FL"}


def si_message(text: str, belt: "Belt") -> str:
    """A dimensionless message of the solver with its quantities in SI units.

    Forces ``f0 = x``, ``f0* = x``, ``fl = x`` and ``x EA`` become newtons (``F = x EA``),
    lengths ``d = x``, ``s = x``, ``s_a = x`` and ``x thicknesses`` millimetres (``x H``), the
    rod length ``ell = x`` metres, and ``phi = x`` (radians) degrees. The numbers of a list of
    violated margins (``violates a=-1, fl=-2``: margins, not forces) are left out; the
    solver's own text stays on the exception as its ``detail``.

    Parameters
    ----------
    text : str
        The message, in units of the rod thickness H and of EA.
    belt : Belt
        Its H and EA convert.
    """
    mm, EA = belt.H * 1e3, belt.EA
    # margins in a "violates" list: keep their names only
    text = re.sub(r"(violates\s+)([^;()]*)",
                  lambda m: m.group(1) + re.sub(rf"\s*=\s*{_NUM}", "", m.group(2)), text)

    def force(m):
        return f"{_FORCE_NAMES[m.group(1)]} {m.group(2)} {float(m.group(3)) * EA:.4g} N"

    ea = r"(?:\s*(?:\(in units of EA\)|\(units of EA\)|(?:in units of EA|units of EA|EA)\b))"
    text = re.sub(rf"\b(f0_star|f0\*|f0|fl)(?![\w*])\s*(=|<=|>=|<|>)\s*({_NUM}){ea}?", force, text)
    text = re.sub(rf"({_NUM}){ea}", lambda m: f"{float(m.group(1)) * EA:.4g} N", text)
    text = re.sub(rf"(the load is below)\s+({_NUM})", lambda m: f"{m.group(1)} {float(m.group(2)) * EA:.4g} N", text)
    text = re.sub(rf"\bd\s*(=|<=|>=|<|>)\s*({_NUM})",
                  lambda m: f"D {m.group(1)} {float(m.group(2)) * mm:.4g} mm", text)
    text = re.sub(rf"\bell\s*(=|<=|>=|<|>)\s*({_NUM})",
                  lambda m: f"L {m.group(1)} {float(m.group(2)) * belt.H:.4g} m", text)
    text = re.sub(rf"\bs(_[abc])?\s*(=|<=|>=|<|>)\s*({_NUM})",
                  lambda m: f"S{m.group(1) or ''} {m.group(2)} {float(m.group(3)) * mm:.4g} mm", text)
    text = re.sub(rf"({_NUM})\s*thickness(?:es)?\b", lambda m: f"{float(m.group(1)) * mm:.4g} mm", text)
    text = re.sub(rf"\bphi\s*=\s*({_NUM})(?!\s*deg)", lambda m: f"phi = {math.degrees(float(m.group(1))):.4g} deg",
                  text)
    return text.replace("(units of EA)", "").replace("units of EA", "newtons")


def _in_si(exc: Exception, belt: "Belt", where: str, quoted: str = " N") -> Exception:
    """The refusal ``exc`` of a dimensionless solve, its message in SI units (:func:`si_message`).

    The same exception class with the same attributes; ``detail`` holds the solver's own
    message (and its ``detail``, when it has one), in units of H and EA. A message that does not
    quote the load (``quoted``, as :func:`si_message` writes it) ends with ``(where)``.
    """
    text = si_message(str(exc), belt)
    if quoted not in text:
        text = f"{text} ({where})"
    try:
        new = type(exc)(text)
    except Exception:  # pragma: no cover - a class with another signature
        new = exc.__class__.__new__(exc.__class__)
        new.args = (text,)
    for k, v in vars(exc).items():
        if k not in ("detail", "message"):
            setattr(new, k, v)
    detail = getattr(exc, "detail", None)
    new.detail = f"in units of H and EA: {exc}" + (f"\n{detail}" if detail else "")
    return new


@dataclass(frozen=True)
class Belt:
    """An elastic belt or rod.

    Parameters
    ----------
    E : float
        Young's modulus, Pa (> 0).
    H : float
        Thickness (rectangle) or diameter (circle), m (> 0).
    L : float
        Length, m (> 0).
    section : {"rectangle", "circle"}
    W : float, optional
        Width of a rectangular section, m (> 0).
    name : str, optional
    """

    E: float
    H: float
    L: float
    section: str = "rectangle"
    W: float | None = None
    name: str = ""

    def __post_init__(self):
        for k in ("E", "H", "L"):
            v = _check_finite(k, getattr(self, k))
            if v <= 0:
                raise ValueError(f"{k} must be > 0 (SI units), got {v}")
        if self.section not in ("rectangle", "circle"):
            raise ValueError(f"section must be 'rectangle' or 'circle', got {self.section!r}")
        if self.section == "rectangle" and (self.W is None or not _check_finite("W", self.W) > 0):
            raise ValueError(f"W must be > 0 (m) for a rectangular section, got {self.W}")

    #: The fields a belt file may hold besides the belt's own: the scene's defaults.
    SCENE_KEYS = ("mu", "D")

    @classmethod
    def from_toml(cls, path) -> tuple["Belt", dict]:
        """Deprecated: a belt file's belt and its scene keys as a pair; use :meth:`BeltScene.from_toml`.

        Returns ``(scene.belt, {"mu": ..., "D": ...})`` with the scene keys the file gives.

        Warns
        -----
        DeprecationWarning
            Always.
        """
        import warnings

        warnings.warn("Belt.from_toml returns a (Belt, dict) pair and is deprecated: BeltScene.from_toml(path) "
                      "returns one object with the belt and the file's mu and D", DeprecationWarning, stacklevel=2)
        scene = BeltScene.from_toml(path)
        return scene.belt, {k: getattr(scene, k) for k in cls.SCENE_KEYS if getattr(scene, k) is not None}

    @property
    def area(self) -> float:
        """Cross-section area A, m^2."""
        return self.W * self.H if self.section == "rectangle" else math.pi * self.H ** 2 / 4

    @property
    def xi(self) -> float:
        """``I / (A H^2)``: 1/12 for a rectangle, 1/16 for a circle."""
        return 1 / 12 if self.section == "rectangle" else 1 / 16

    @property
    def EA(self) -> float:
        """Axial stiffness, N."""
        return self.E * self.area


@dataclass(frozen=True)
class BeltScene:
    """A belt and the scene of its file: everything a belt file says, in one object.

    Attributes
    ----------
    belt : Belt
    mu : float or None
        The friction on the cylinder, if the file gives it.
    D : float or None
        The cylinder's diameter, m, if the file gives it.
    """

    belt: Belt
    mu: float | None = None
    D: float | None = None

    @classmethod
    def from_toml(cls, path) -> "BeltScene":
        """A belt file, read::

            name = "my belt"        # optional
            E = 2.1e9               # Young's modulus, Pa
            H = 1.0e-3              # thickness (or diameter of a circle), m
            W = 10e-3               # width of a rectangle, m
            L = 0.6                 # length, m
            section = "rectangle"   # or "circle"; default rectangle
            mu = 0.3                # optional: the friction on the cylinder
            D = 0.05                # optional: the cylinder diameter, m

        Parameters
        ----------
        path : str or path-like

        Returns
        -------
        BeltScene
            ``mu`` and ``D`` None where the file leaves them out.

        Raises
        ------
        ValueError
            Naming the file and the key that is missing, unknown, of the wrong type (every value
            is a number but ``section`` and ``name``, strings) or out of range.
        """
        from .files import read_toml

        fields = ("E", "H", "L", "section", "W", "name")
        types = {"E": "number", "H": "number", "L": "number", "W": "number", "section": "string", "name": "string",
                 "mu": "number", "D": "number"}
        data = read_toml(path, "belt", fields + Belt.SCENE_KEYS, types)
        missing = [k for k in ("E", "H", "L") if k not in data]
        if missing:
            raise ValueError(f"belt file {path}: {', '.join(missing)} must be given (SI units)")
        try:
            belt = Belt(**{k: data[k] for k in fields if k in data})
        except ValueError as exc:
            raise ValueError(f"belt file {path}: {exc}") from None
        return cls(belt, data.get("mu"), data.get("D"))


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
        raise _in_si(exc, belt, f"F0 = {F0:.4g} N on D = {D * 1e3:.4g} mm", f"{F0:.4g} N") from exc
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
    solution : RouteSolution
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
        raise _in_si(exc, belt, f"F0 = {F0:.4g} N", f"{F0:.4g} N") from exc
    mm = H * 1e3

    def at(v):
        return None if math.isnan(v) else v * mm

    contacts = tuple({"pulley": c.pulley, "kind": c.kind, "S_a_mm": at(c.s_a), "S_b_mm": at(c.s_b),
                      "S_c_mm": at(c.s_c), "wrap_deg": math.degrees(c.wrap), "T_in_N": c.tension_in * belt.EA,
                      "T_out_N": c.tension_out * belt.EA} for c in sol.contacts)
    return RouteSIResult(belt, route, sol.f0 * belt.EA, sol.fl * belt.EA, contacts, sol)


#: The belts of Section 7, on a 50 mm steel cylinder.
BELTS = {
    "steel": Belt(E=155.8e9, H=0.20e-3, L=0.696, section="rectangle", W=9.95e-3, name="steel"),
    "polyurethane": Belt(E=22.1e6, H=5.95e-3, L=0.587, section="circle", name="polyurethane"),
}

#: Measured friction on the steel cylinder: (mu, uncertainty), Section 7.
FRICTION = {"steel": (0.15, 0.01), "polyurethane": (0.26, 0.02)}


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
        raise _in_si(exc, belt, f"loads {F0.min():.4g} to {F0.max():.4g} N on D = {D * 1e3:.4g} mm") from exc
    res.force_unit, res.force_label = belt.EA, "N"
    return res
