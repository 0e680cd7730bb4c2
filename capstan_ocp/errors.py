"""Exceptions and warnings of capstan_ocp.

Every failure of a solve carries a one-line reason. A solution that did not
converge, or that violates a sign condition of its contact regime, is never
returned as if it were good.

A refusal (:class:`NoEquilibriumError`, or :class:`ConvergenceError` when no start converged)
reads as one plain sentence, ``str(exc)``: what the model says at the load and which of its
edges was reached. What the solver tried on the way (each regime's violated margins, the
IPOPT statuses of the starts that failed) is kept on the exception as ``exc.detail``.
"""
from __future__ import annotations


class CapstanError(RuntimeError):
    """Base class of every solver failure in capstan_ocp.

    Parameters
    ----------
    message : str
        The reason, one sentence: ``str(exc)``.
    detail : str, optional
        The solver's detail behind it (the margins each start violated, the statuses of the
        solves that failed), ``exc.detail``; by default the message itself.
    """

    def __init__(self, message: str, *, detail: str | None = None):
        super().__init__(message)
        self.detail = str(message) if detail is None else str(detail)

    def __reduce__(self):  # keep the attributes through pickling (sweeps run in processes)
        return (_rebuilt, (type(self), str(self), dict(self.__dict__)))


def _rebuilt(cls, message: str, state: dict):
    exc = cls.__new__(cls)
    RuntimeError.__init__(exc, message)
    exc.__dict__.update(state)
    return exc


def detail_of(exc: BaseException) -> str:
    """The solver's detail of an exception: ``exc.detail`` of a CapstanError, ``str(exc)`` otherwise."""
    return getattr(exc, "detail", None) or str(exc)


#: Each sign condition that a refused solution violates, in words (by the margin's name's start).
_PLAIN = (("length_arm", "an arm of negative length"), ("fl", "a driving end that pushes"),
          ("lambda", "a contact force that pulls"), ("wrap", "a contact of negative length"),
          ("p2", "a contact pressure that pulls"), ("curvature", "an arm curved into the cylinder"),
          ("clearance", "an arm inside the cylinder"), ("self_contact", "a part that touches or crosses another"))


def plain_margins(names) -> str:
    """The violated sign conditions ``names`` (margins' names) in words, each once, in order."""
    words = []
    for name in names:
        w = next((w for prefix, w in _PLAIN if name.startswith(prefix)), name)
        if w not in words:
            words.append(w)
    return ", ".join(words)


def refused_words(notes) -> str:
    """The other solutions that a search reached at a load and the margins refused, in words, one
    clause per set of contact kinds, from ``stats["refused"]``
    (:func:`capstan_ocp.route_starts.noted_refused`): ``a solution with an arc contact found there
    has a part that touches or crosses another (self_contact = -0.0494)``; empty if there are none."""
    out = []
    for n in notes or ():
        kinds = n["kinds"].split("+")
        one = {"arc": "with an arc contact", "point": "with a point contact", "none": "with the pulley untouched"}
        which = one.get(kinds[0], "") if len(kinds) == 1 else f"with the contacts ({', '.join(kinds)})"
        values = ", ".join(f"{k} = {v:.3g}" for k, v in n["violates"].items())
        out.append(f"a solution {which} found there has {plain_margins(n['violates'])} ({values})")
    return "; ".join(out)


class ConvergenceError(CapstanError):
    """IPOPT did not report ``Solve_Succeeded`` (or the residual is too large).

    ``last`` is the solver's last iterate (scaled unknowns) when there is one, and
    ``residual`` its largest scaled equation residual, for a caller that polishes it.
    """

    def __init__(self, message: str, last=None, residual: float = float("nan"), *, detail: str | None = None):
        super().__init__(message, detail=detail)
        self.last, self.residual = last, residual


class ToleranceNotReached(ConvergenceError):
    """``tol=``: the mesh ladder ended before two successive meshes agreed to tol."""


class NoEquilibriumError(CapstanError):
    """No contact regime yields an admissible equilibrium at this load.

    Raised, for example, below the pole of the sliding point branch at small loads, for a
    regime forced on the wrong side of the transition force f0*, or where the rod would
    touch itself.
    """


#: Largest strain (= tension, forces being in units of EA) an inextensible solution is returned
#: without a StrainWarning. Past it the contact's place on the rod moves by more than a few
#: percent of the arm lengths (README, "The extensible rod"; fl/f0 itself hardly changes).
#: Also :data:`capstan_ocp.solver.STRAIN_LIMIT`.
STRAIN_LIMIT = 0.05


class StrainWarning(UserWarning):
    """An inextensible solution whose tension implies a strain the inextensible model should not carry.

    Forces are in units of EA, so the axial strain of the rod is its tension n1. Above a few
    percent (:data:`STRAIN_LIMIT`, also :data:`capstan_ocp.solver.STRAIN_LIMIT`) the inextensible
    rod's geometry is off by as much; ``extensible=True`` solves the same scene with the strain.
    """


def strain_warning(tension: float, extensible: bool) -> StrainWarning | None:
    """The StrainWarning of an answer whose largest tension is ``tension`` (units of EA), or None.

    Forces are in units of EA, so the tension is the strain: an inextensible answer with
    ``tension > STRAIN_LIMIT`` gets the warning; an extensible one never does. The one text of
    :func:`capstan_ocp.solve` and :func:`capstan_ocp.solve_route`.

    Examples
    --------
    >>> from capstan_ocp.errors import strain_warning
    >>> strain_warning(0.02, False) is None, strain_warning(0.3, True) is None
    (True, True)
    >>> print(strain_warning(0.3, False))
    the tension reaches 0.3 EA, a strain of 30% that the inextensible model ignores (above 5%): solve with extensible=True
    """
    if extensible or not tension > STRAIN_LIMIT:
        return None
    return StrainWarning(f"the tension reaches {tension:.3g} EA, a strain of {100 * tension:.3g}% that the inextensible "
                         f"model ignores (above {100 * STRAIN_LIMIT:g}%): solve with extensible=True")


class CrossedBeltWarning(UserWarning):
    """Two spans of a belt drive's loop cross (:func:`capstan_ocp.drives.crossed_spans`): a crossed
    belt, or a loop that winds round twice. The belt would touch itself where they cross; the
    model has no such contact, and the answer is that of spans that pass through each other."""


class UntouchedPulleyWarning(UserWarning):
    """:func:`capstan_ocp.solve_route`'s answer does not touch a pulley that the string route wraps.

    The load lines leave from the first and the last pulley, and the taut string wraps every
    intermediate pulley it cannot clear on its declared side (:func:`capstan_ocp.route_paths.string_kinds`);
    an answer with no contact there is an equilibrium of another geometry (a stiff rod over a
    high idler, a pulley on the wrong side, pull directions that lift the rod off an end pulley).
    Its ``classic`` is then the law of the contacts it has (:attr:`capstan_ocp.Solution.classic`).
    """


class MultipleEquilibriaWarning(UserWarning):
    """:func:`capstan_ocp.solve` or :func:`capstan_ocp.solve_route` found a second admissible
    equilibrium at the load.

    Both return the one reached from the string route at the load, or where its starts fail the
    first that loading from small loads or the transition branch reaches (docs/limits.md, "Two
    equilibria at one load"); the others are in ``sol.alternatives``.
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
