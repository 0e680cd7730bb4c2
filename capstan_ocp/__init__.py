"""capstan_ocp: the generalized capstan problem as multi-phase optimal control.

An elastic rod (Euler's elastica) wrapped on a rigid cylinder, with bending
stiffness and thickness, frictionless ("static") or sliding with
Amontons-Coulomb friction, after Grandgeorge, Sano & Reis, J. Mech. Phys.
Solids 2022, with the two load lines at any angle phi and an optional
extensible rod. Each contact regime is a multi-phase Radau collocation
problem in CasADi solved by IPOPT; the regime selector locates the
transition force directly.
"""
from .errors import (CapstanError, ConvergenceError, MultipleEquilibriaWarning, NoEquilibriumError,
                     StrainWarning)
from .fit import FitError, FitResult, fit_friction
from .grids import sweep_grid
from .limits import StringLimit, string_limit
from .mesh import Mesh
from .regimes import REGIMES, Arc, Arm, Contact, Regime
from .scene import Scene
from .solution import Profile, Solution
from .solver import solve, solve_regime, transition_force
from .sweeps import SweepResult, sweep, sweep_many, transition_sweep
from .units import BELTS, Belt, SIResult, fit_friction_si, solve_si, sweep_si

__all__ = [
    "solve", "solve_regime", "transition_force", "sweep", "sweep_many", "transition_sweep", "SweepResult", "Scene", "Mesh", "Solution", "Profile",
    "CapstanError", "ConvergenceError", "NoEquilibriumError", "StrainWarning", "MultipleEquilibriaWarning",
    "Regime", "Arm", "Arc", "Contact", "REGIMES", "string_limit", "StringLimit",
    "fit_friction", "FitResult", "FitError", "sweep_grid",
    "Belt", "BELTS", "SIResult", "solve_si", "sweep_si", "fit_friction_si", "__version__",
]
__version__ = "0.3.0"
