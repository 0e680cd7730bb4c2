"""Exceptions raised by capstan_ocp.

Every failure of a solve carries a one-line reason. A solution that did not
converge, or that violates a sign condition of its contact regime, is never
returned as if it were good.
"""


class CapstanError(RuntimeError):
    """Base class of every solver failure in capstan_ocp."""


class ConvergenceError(CapstanError):
    """IPOPT did not report ``Solve_Succeeded`` (or the residual is too large).

    ``last`` is the solver's last iterate (scaled unknowns) when there is one, and
    ``residual`` its largest scaled equation residual, for a caller that polishes it.
    """

    def __init__(self, message: str, last=None, residual: float = float("nan")):
        super().__init__(message)
        self.last, self.residual = last, residual


class ToleranceNotReached(ConvergenceError):
    """``tol=``: the mesh ladder ended before two successive meshes agreed to tol."""


class NoEquilibriumError(CapstanError):
    """No contact regime yields an admissible equilibrium at this load.

    Raised, for example, below the fold of the sliding point branch, or at
    loads of order one where the lift-off force of the arc regime turns
    negative.
    """


class StrainWarning(UserWarning):
    """An inextensible solution whose tension implies a strain the inextensible model should not carry.

    Forces are in units of EA, so the axial strain of the rod is its tension n1. Above a few
    percent (:data:`capstan_ocp.solver.STRAIN_LIMIT`) the inextensible rod's geometry is off by as
    much; ``extensible=True`` solves the same scene with the strain.
    """


class MultipleEquilibriaWarning(UserWarning):
    """:func:`capstan_ocp.solve` or :func:`capstan_ocp.solve_route` found a second admissible
    equilibrium at the load.

    ``solve`` returns the one that quasi-static loading from small loads reaches, ``solve_route``
    the one reached from the string route; the others are in ``sol.alternatives``.
    """


class UnstableEquilibriumError(NoEquilibriumError):
    """Every equilibrium found at the load is unstable (docs/stability.md).

    The second variation of the potential energy has a negative eigenvalue on the variations the
    contacts admit (:func:`capstan_ocp.stability.stability_of`): the rod would buckle, or turn off
    the cylinder, rather than stay there. ``solution`` is the unstable equilibrium (its
    ``stability`` says why), for a caller who wants it all the same.
    """

    def __init__(self, message: str, solution=None):
        super().__init__(message)
        self.solution = solution


class StabilityWarning(UserWarning):
    """The equilibrium that the selection reached is unstable; a stable alternative was returned.

    The unstable one is first in ``sol.alternatives`` (docs/stability.md, "The rule").
    """


class CompressionWarning(UserWarning):
    """A free span of the returned equilibrium is in compression (``n1 = n.d1 < 0``).

    A compressed span is a column: the equilibrium was tested for stability (``sol.stability``)
    and is returned because the test found it stable, or could not decide (docs/stability.md).
    """
