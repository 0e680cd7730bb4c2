"""The stability rule on the solvers' return paths (docs/stability.md, "The rule").

Where an instability is possible (:func:`instability_possible`: a free span in compression,
:func:`compression_of`, or load lines past half a turn) :func:`checked` tests a solve's answer
(``sol.stability``, :func:`capstan_ocp.stability.stability_of`), and never returns an unstable one:
a stable alternative takes its place, with a warning, or the load is refused.
"""
from __future__ import annotations

import math

import numpy as np

from .discrete_rod import on_a_route, rod_of
from .errors import CompressionWarning, StabilityWarning, UnstableEquilibriumError, refused_words

__all__ = ["checked", "instability_possible", "past_half_a_turn", "untested_warning", "compression_of",
           "COMPRESSION_NUMBER", "stable_word", "STABLE_WORDS"]

#: A compressed stretch of length L under P counts when P L^2 / xi reaches this (a tenth of pi^2/4).
COMPRESSION_NUMBER = 0.25


def compression_of(sol) -> dict | None:
    """The most compressed free span of an equilibrium, or None if no free span is in compression
    that matters.

    On a free arm ``n`` is constant and ``n1 = n.d1`` is its axial force; ``n1 < 0`` over a stretch
    of length L is a column that can buckle (docs/stability.md). It counts when
    ``|n1| L^2 / xi >= COMPRESSION_NUMBER`` (1/4: a tenth of the Euler load ``pi^2 xi / (4 L^2)``
    of a cantilever of that length); shorter or lighter compressed stretches, such as the turn
    of an arm next to its contact at large f0/xi, cannot buckle.

    Returns
    -------
    dict or None
        ``n1`` (the most negative axial force, units EA), ``s`` (where), ``length`` (the material
        length of the compressed stretch containing it) and ``euler`` (``pi^2 xi / length^2``, the
        Euler load of a pinned column of that length).
    """
    rod = rod_of(sol)
    s = np.asarray(rod.s)
    n1 = rod.nx * np.cos(rod.theta) + rod.ny * np.sin(rod.theta)
    free = np.ones(s.size, dtype=bool)
    for _c, _R, _kind, a, b, _mu in rod.contacts:
        free &= ~((s > a) & (s < b))
    scale = max(abs(rod.f0), abs(rod.fl))
    comp = np.flatnonzero(free & (n1 < -1e-9 * scale))
    # The compressed stretches: runs of consecutive compressed nodes, split at the joints (a
    # repeated arclength), found from the compressed nodes alone (a split at every node cost
    # 1 ms a solve).
    cuts = np.flatnonzero((np.diff(comp) != 1) | (np.diff(s[comp]) <= 0)) + 1
    best = None
    for run in np.split(comp, cuts) if comp.size else ():
        if run.size < 2:
            continue
        length = float(s[run[-1]] - s[run[0]])
        i = int(run[np.argmin(n1[run])])
        number = -n1[i] * length ** 2 / rod.xi
        if best is None or number > best[0]:
            best = (number, i, length)
    if best is None or best[0] < COMPRESSION_NUMBER:
        return None  # below a tenth of the Euler load of a cantilever of that length
    _number, i, length = best
    return {"n1": float(n1[i]), "s": float(s[i]), "length": length,
            "euler": math.pi ** 2 * rod.xi / length ** 2}


def past_half_a_turn(sol) -> bool:
    """Whether an equilibrium's load lines meet past half a turn (``phi > pi``; on a route, a pulley
    that the string route wraps by more than pi): where a rod can be unstable whatever its spans'
    compression (docs/stability.md, "The rule"). Cheap: no profile is built."""
    if on_a_route(sol):
        return any(w > math.pi for w in sol.string.wraps)
    return sol.scene.phi > math.pi


def untested_warning(sols) -> StabilityWarning | None:
    """The warning of a sweep whose points reached by its steps lie past half a turn: a sweep follows
    its branch and does not test stability (:func:`capstan_ocp.route_sweeps.follow_route`), so its
    table may hold unstable equilibria that :func:`capstan_ocp.solve` would refuse. ``sols``: the
    points reached by steps (None where a point failed). None where no such point is past half a turn."""
    past = sum(1 for s in sols if s is not None and past_half_a_turn(s))
    if not past:
        return None
    return StabilityWarning(f"{past} point(s) of this sweep lie past half a turn, where an equilibrium can be unstable, "
                            f"and a sweep does not test them: res.solutions[i].stable tests one (solve refuses "
                            f"an unstable answer; docs/stability.md)")


#: The words of a sweep table's ``stable`` column: the verdict of a point tested, or "untested".
STABLE_WORDS = {True: "yes", False: "no", None: "undecided"}


def stable_word(sol) -> str:
    """What is known of an equilibrium's stability, in the words of a sweep table's ``stable``
    column: ``"yes"``, ``"no"`` or ``"undecided"`` (marginal, or no criterion applies) where it was
    tested (``sol.tested``: by the stability rule of a cold solve, or on access to ``sol.stable``),
    ``"untested"`` where it was not (a point that a sweep's step reached, :func:`untested_warning`;
    or one where the rule saw no instability possible, :func:`instability_possible`); ``""`` for
    a failed point (None). The test itself is never run here. A solution read back from a sweep's
    npz archive has the verdict its table gave in ``stats["stable"]``
    (:meth:`capstan_ocp.SweepResult.from_npz`: a solution's JSON does not hold its test)."""
    if sol is None:
        return ""
    report = getattr(sol, "tested", None)
    return sol.stats.get("stable", "untested") if report is None else STABLE_WORDS[report.stable]


#: ``instability_possible``'s default: the compression not yet measured (None means none found).
_UNKNOWN = object()


def instability_possible(sol, compression=_UNKNOWN) -> bool:
    """Where :func:`capstan_ocp.solve` and :func:`capstan_ocp.solve_route` test their answer: a free
    span in compression (``compression``, :func:`compression_of`'s answer, when the caller has it),
    or load lines that meet past half a turn (``phi > pi``; on a route, a pulley that the string
    route wraps by more than pi). The test itself costs a fraction of a second
    (docs/stability.md, "Cost"); ``sol.stable`` runs it anywhere."""
    if past_half_a_turn(sol):
        return True
    return (compression_of(sol) if compression is _UNKNOWN else compression) is not None


def _described(sol) -> str:
    if on_a_route(sol):
        return f"kinds {sol.kinds}, fl/f0 = {sol.ratio:.6g}"
    where = f"s_a = {sol.s_a:.4g}" if sol.regime == "point" else f"s_b = {sol.s_b:.4g}, s_c = {sol.s_c:.4g}"
    return f"{sol.regime}, fl/f0 = {sol.ratio:.6g}, {where}"


def _the_others(sol) -> str:
    """What else an unstable refusal found at the load, in words, each clause after a ``"; "``: every
    alternative, unstable too (its eigenvalue), and the solutions that the search reached and the
    margins refused (``stats["refused"]``, :func:`capstan_ocp.errors.refused_words`: arms that
    cross, ...). Empty where there are none."""
    words = [f"the alternative ({_described(a)}) is unstable too, eigenvalue {a.stability.eigenvalue:.3g} EA"
             for a in sol.alternatives]
    refused = refused_words(sol.stats.get("refused"))
    words += [refused] if refused else []
    return "".join(f"; {w}" for w in words)


def checked(sol, stacklevel: int = 2):
    """The answer of a solve under the stability rule (docs/stability.md, "The rule").

    Where an instability is possible (:func:`instability_possible`) the answer is tested. An
    unstable answer is never returned: the first alternative found stable (or, failing that, not
    found unstable) takes its place, the unstable one moving to the front of its ``alternatives``,
    with a :class:`~capstan_ocp.errors.StabilityWarning`; with none, the load is refused with
    :class:`~capstan_ocp.errors.UnstableEquilibriumError`. An answer with a free span in
    compression that is returned carries a :class:`~capstan_ocp.errors.CompressionWarning`.

    Raises
    ------
    UnstableEquilibriumError
        If the answer is unstable and no alternative is not.
    """
    import warnings

    comp = compression_of(sol)
    if not instability_possible(sol, comp):
        return sol
    report = sol.stability
    if report.stable is False:
        others = [a for a in sol.alternatives if a.stability.stable is True]
        others = others or [a for a in sol.alternatives if a.stability.stable is None]
        if not others:
            raise UnstableEquilibriumError(
                f"the equilibrium found at f0={sol.f0:.6g} ({_described(sol)}) is unstable and no stable one was "
                f"found: the energy's second variation has the eigenvalue {report.eigenvalue:.3g} EA "
                f"({report.criterion}; docs/stability.md){_the_others(sol)}", solution=sol)
        new = others[0]
        new.alternatives = (sol, *(a for a in sol.alternatives if a is not new))
        sol.alternatives = ()
        new.stats["chosen"] = "stable alternative"  # (the summary says why it is the answer)
        warnings.warn(StabilityWarning(
            f"the equilibrium reached at f0={sol.f0:.6g} ({_described(sol)}) is unstable "
            f"(eigenvalue {report.eigenvalue:.3g}, {report.criterion}); returned the alternative "
            f"{_described(new)}, stable = {new.stability.stable}; the unstable one is sol.alternatives[0]"),
            stacklevel=stacklevel + 1)
        sol = new
        comp = compression_of(sol)
    if comp is not None:
        warnings.warn(CompressionWarning(
            f"a free span is in compression: n1 = {comp['n1']:.3g} EA at s = {comp['s']:.4g}, over a stretch of "
            f"{comp['length']:.4g} (pi^2 xi / L^2 = {comp['euler']:.3g}); sol.stable = {sol.stability.stable} "
            f"({sol.stability.criterion})"), stacklevel=stacklevel + 1)
    return sol
