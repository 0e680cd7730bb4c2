"""capstan_ocp: the generalized capstan problem as multi-phase optimal control.

An elastic rod (Euler's elastica) wrapped on a rigid cylinder, with bending
stiffness and thickness, frictionless ("static") or sliding with
Amontons-Coulomb friction, after Grandgeorge, Sano & Reis, J. Mech. Phys.
Solids 2022, with the two load lines at any angle phi and an optional
extensible rod. Each contact regime is a multi-phase Radau collocation
problem in CasADi solved by IPOPT; the regime selector locates the
transition force directly. A route (one rod over several pulleys) is solved
the same way, its regimes generated from the pulleys (:func:`solve_route`).
"""
from __future__ import annotations

import importlib
import warnings
from typing import TYPE_CHECKING

__version__ = "0.19.0"

#: Where each public name lives. The submodules are imported on first use of a name (PEP 562),
#: so that ``import capstan_ocp`` and a command of the CLI load only what they use: a solve
#: needs neither the fits, nor the sweeps' process pools, nor the SI helpers.
_LAZY = {
    "belts": ("BELTS", "Belt", "BeltScene"),
    "drive_bending": ("BendingDriveSolution", "solve_drive"),
    "drive_bending_sweep": ("sweep_drive_bending",),
    "drive_string": ("DriveSolution", "string_drive"),
    "drive_sweeps": ("DriveSweep", "sweep_drive"),
    "drive_units": ("DriveSIResult", "drive_si"),
    "drives": ("BeltDrive",),
    "errors": ("CapstanError", "CompressionWarning", "ConvergenceError", "CrossedBeltWarning", "MultipleEquilibriaWarning",
               "NoEquilibriumError", "StabilityWarning", "StrainWarning", "ToleranceNotReached",
               "UnstableEquilibriumError", "UntouchedPulleyWarning"),
    "fit": ("fit_friction",),
    "fit_result": ("FitError", "FitResult"),
    "grids": ("sweep_grid",),
    "limits": ("StringLimit", "string_limit"),
    "mesh": ("Mesh",),
    "profile": ("Profile",),
    "regime_solve": ("solve_regime",),
    "regimes": ("REGIMES", "Arc", "Arm", "Contact", "Regime"),
    "solution": ("RouteContact", "Solution"),
    "route_solver": ("route_transition", "solve_route"),
    "route_sweeps": ("route_transitions", "sweep_route"),
    "routes": ("Pulley", "Route", "RouteScene", "default_length", "string_route"),
    "scene": ("Scene",),
    "solver": ("solve", "transition_force"),
    "stability": ("StabilityReport", "stability_of"),
    "sweep_results": ("Crossing", "SweepResult"),
    "sweeps": ("sweep", "sweep_many", "transition_sweep"),
    "units": ("RouteSIResult", "SIResult", "fit_friction_si", "solve_route_si", "solve_si", "sweep_si"),
}
_WHERE = {name: module for module, names in _LAZY.items() for name in names}

__all__ = [*_WHERE, "__version__"]


#: Names of release 0.11 that still work, each with a DeprecationWarning: name -> its name now.
_RENAMED = {"RouteSolution": "Solution"}


def __getattr__(name: str):
    if name in _RENAMED:
        warnings.warn(f"capstan_ocp.{name} is capstan_ocp.{_RENAMED[name]} since release 0.12 (one result type "
                      f"for every scene)", DeprecationWarning, stacklevel=2)
        return __getattr__(_RENAMED[name])
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'capstan_ocp' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # once imported, an ordinary attribute
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))


if TYPE_CHECKING:  # for type checkers and the API reference (static analysis sees the names)
    from .belts import BELTS, Belt, BeltScene
    from .drive_bending import BendingDriveSolution, solve_drive
    from .drive_bending_sweep import sweep_drive_bending
    from .drive_string import DriveSolution, string_drive
    from .drive_sweeps import DriveSweep, sweep_drive
    from .drive_units import DriveSIResult, drive_si
    from .drives import BeltDrive
    from .errors import (CapstanError, CompressionWarning, ConvergenceError, CrossedBeltWarning, MultipleEquilibriaWarning,
                         NoEquilibriumError, StabilityWarning, StrainWarning, ToleranceNotReached,
                         UnstableEquilibriumError, UntouchedPulleyWarning)
    from .fit import fit_friction
    from .fit_result import FitError, FitResult
    from .grids import sweep_grid
    from .limits import StringLimit, string_limit
    from .mesh import Mesh
    from .profile import Profile
    from .regime_solve import solve_regime
    from .regimes import REGIMES, Arc, Arm, Contact, Regime
    from .solution import RouteContact, Solution
    from .route_solver import route_transition, solve_route
    from .route_sweeps import route_transitions, sweep_route
    from .routes import Pulley, Route, RouteScene, default_length, string_route
    from .scene import Scene
    from .solver import solve, transition_force
    from .stability import StabilityReport, stability_of
    from .sweep_results import Crossing, SweepResult
    from .sweeps import sweep, sweep_many, transition_sweep
    from .units import RouteSIResult, SIResult, fit_friction_si, solve_route_si, solve_si, sweep_si
