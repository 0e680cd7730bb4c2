"""The words of a refusal: one sentence naming the edge of the model, the solver's reasons as its detail.

A load below the small-load edge of the sliding point branch is refused before any solve
(:func:`refuse_below_the_edge`), and so is a forced arc below f0* (:func:`refuse_a_shrinking_arc`).
Otherwise :func:`capstan_ocp.solve` words the one-pulley route's refusal (:func:`route_refusal`,
:func:`forced_refusal`) with :func:`refusal`, which names the edge that the route's inadmissible
solutions show (:func:`edge_of`), or else the violated conditions in words.
"""
from __future__ import annotations

import math

from .edges import edge_sentence, point_branch_end, refused_below
from .errors import CapstanError, ConvergenceError, NoEquilibriumError, detail_of, plain_margins
from .mesh import Mesh
from .cylinder_as_route import arc_below_transition, route_transition_of
from .regime_solve import DEFAULT_MESH
from .scene import Scene

__all__ = ["refusal", "edge_of", "refuse_below_the_edge", "refuse_a_shrinking_arc", "forced_refusal", "route_refusal",
           "selection_f0_star", "arc_shrinks_below", "SELECT_MESH"]


def _scene_words(scene: Scene) -> str:
    """The load and the scene of a refusal, short: ``f0 = 1e-05 (d = 5, mu = 0.35)``, phi if not pi."""
    phi = "" if abs(scene.phi - math.pi) < 1e-12 else f", phi = {math.degrees(scene.phi):.4g} deg"
    return f"f0 = {scene.f0:.6g} (d = {scene.d:g}, mu = {scene.mu:g}{phi})"


def _kind_words(contact: str | None) -> str:
    return {"point": "point-contact ", "arc": "arc-contact "}.get(contact, "")


#: The mesh of the transition problem and of the arc below it that :func:`arc_shrinks_below` solves
#: (f0* there within ~1e-5 of the default mesh's, tests/test_selection.py).
SELECT_MESH = Mesh(4, 8)


def selection_f0_star(scene: Scene) -> float | None:
    """f0* for a refusal's words and the forced arc's check: :func:`capstan_ocp.transition_force`'s,
    the transition load of pulley 0 of the one-pulley route on the default mesh
    (:func:`capstan_ocp.cylinder_as_route.route_transition_of`), even if its margins fail
    (arms that cross at f0*: it still separates the two regimes); None if it does not converge.
    """
    try:
        return route_transition_of(scene.key, DEFAULT_MESH, "auto").f0
    except CapstanError:
        return None


def arc_shrinks_below(scene: Scene) -> bool:
    """Whether the arc branch through f0* has a negative wrap just below it: the one-pulley route's
    arc regime solved at ``f0* (1 - 1e-3)`` from the transition solution's path, on
    :data:`SELECT_MESH` (:func:`capstan_ocp.cylinder_as_route.arc_below_transition`).

    At f0* the wrap is zero; a negative wrap just below says that the branch's wrap grows with the
    load through zero there, so that below f0* the arc contact would have a negative length.
    """
    try:
        below = arc_below_transition(scene.key, SELECT_MESH)
    except CapstanError:
        return False
    return below.wrap < 0


def refuse_below_the_edge(scene: Scene) -> None:
    """Refuse, before any solve, a load below the small-load edge of the model (:mod:`capstan_ocp.edges`).

    Below ``f0_e = P_e(mu) xi / ell^2`` (phi = pi) the sliding point branch from f0* has passed the
    driving end, and the load is below f0*, where the arc's wrap is negative: no regime has an
    admissible equilibrium. Only loads below :data:`capstan_ocp.edges.EDGE_SHARE` of the edge are
    refused here; those nearer it are left to the search.

    Raises
    ------
    NoEquilibriumError
        If ``scene.f0`` is below that share of the edge.
    """
    edge = refused_below(scene)
    if edge is not None:
        P = edge * (scene.ell * (1 + scene.f0 * scene.extensible)) ** 2 / scene.xi
        raise NoEquilibriumError(
            f"no admissible equilibrium at {_scene_words(scene)}: {edge_sentence(edge)}.",
            detail=f"no admissible equilibrium at f0={scene.f0:.6g} (d={scene.d:g}, mu={scene.mu:g}, "
                   f"phi={scene.phi:.6g}): below the small-load edge of the sliding point branch, f0_e = P_e(mu) "
                   f"xi / ell^2 = {P:.8g} * {scene.xi:.6g} / {scene.ell:.6g}^2 = {edge:.6g} (capstan_ocp.edges), "
                   f"where the contact reaches s = ell; refused before any solve")



def edge_of(scene: Scene, refused: dict, reasons: list, f_star: float | None, contact: str | None = None,
            shrinks: bool = False) -> str | None:
    """Which edge of the model a refusal is, in words, from the solutions the margins refused and
    the reasons of the solves that failed; None if none is known.

    * a forced arc below f0* (``shrinks``): at f0* the arc of zero length is the point contact
      with its curvature bound active, and the arc branch's wrap grows with the load through zero
      there (:func:`arc_shrinks_below`), so below f0* its contact would have a negative length;
    * a forced point contact above f0*: its curvature ``R kappa(a-) + 1`` falls through zero at
      f0*, so above it the arm would enter the cylinder;
    * below the small-load edge of the point branch (:mod:`capstan_ocp.edges`), or its pole
      ("grows without bound");
    * arms that cross, where every refused solution touches itself.
    """
    violated = {k for sol in refused.values() for k in sol.violations()}
    star = f"f0* = {f_star:.4g}" if f_star is not None else "f0*"
    if shrinks:
        return f"below {star} an arc contact would have a negative length (it shrinks to a point at f0*)"
    if "point" in refused and set(refused["point"].violations()) <= {"curvature_a0", "clearance0"} and len(refused) == 1:
        return f"above {star} a point contact would penetrate the cylinder"
    if not scene.static and abs(scene.phi - math.pi) < 1e-12 and (f_star is None or scene.f0 < f_star):
        edge = point_branch_end(float(scene.mu)) * scene.xi / scene.ell ** 2
        if scene.f0 < edge:
            return edge_sentence(edge)
    if any("grows without bound" in r for r in reasons) or (
            f_star is not None and scene.f0 < f_star and "point" in refused
            and {"lambda_a0", "length_arm0", "length_arm1"} & set(refused["point"].violations())):
        return "the load is below the pole of the sliding point branch, where fl/f0 grows without bound"
    if "self_contact" in violated and all("self_contact" in sol.violations() for sol in refused.values()):
        where = " (its arms cross below the cylinder)" if scene.phi > math.pi else ""
        return f"the rod would touch itself{where}, and self-contact is not modelled"
    return None


def refusal(scene: Scene, refused: dict, reasons: list, edge: str | None, converged: bool,
            contact: str | None = None) -> CapstanError:
    """The exception of a refusal: one sentence, and the reasons as its detail.

    ``converged``: some start reached a solution (refused by its margins) or the edge is known:
    :class:`NoEquilibriumError`, naming ``edge`` (from :func:`edge_of`) or else the violated
    conditions of the ``refused`` solutions in words. Otherwise no start converged, which proves
    nothing: :class:`ConvergenceError`. A sweep can word its refusals the same way.
    """
    where = f"at f0={scene.f0:.6g} (d={scene.d:g}, mu={scene.mu:g}, phi={scene.phi:.6g}): "
    # Inadmissible solutions of these starts do not prove that there is no equilibrium: the route
    # driver's starts are tried before a refusal. Failed solves prove nothing.
    if converged:
        violated = [k for sol in refused.values() for k in sol.violations()]
        why = edge or (f"every solution found has {plain_margins(violated)}" if violated
                       else "no start reaches an admissible one")
        return NoEquilibriumError(f"no admissible {_kind_words(contact)}equilibrium at {_scene_words(scene)}: {why}.",
                                  detail="no admissible equilibrium " + where + "; ".join(reasons))
    forced = f", the {contact} contact forced" if contact else ""
    return ConvergenceError(f"no start converged at {_scene_words(scene)}{forced}: whether an equilibrium exists "
                            f"there is not known.", detail="no regime converged " + where + "; ".join(reasons))


def refuse_a_shrinking_arc(scene: Scene) -> None:
    """Refuse, before any solve, an arc contact forced below f0* where the arc branch from f0* has a
    negative wrap (:func:`arc_shrinks_below`), at phi <= pi: no start can reach an admissible arc there.

    Raises
    ------
    NoEquilibriumError
        Naming that edge (:func:`edge_of`).
    """
    f_star = selection_f0_star(scene)
    if f_star is None or not scene.f0 < f_star or scene.phi > math.pi or not arc_shrinks_below(scene):
        return
    reasons = [f"arc: below f0*={f_star:.6g}, where the arc branch from f0* has a negative wrap"]
    raise refusal(scene, {}, reasons, edge_of(scene, {}, reasons, f_star, "arc", True), True, "arc")


def forced_refusal(scene: Scene, contact: str, refused, failure: CapstanError) -> CapstanError:
    """The refusal of a regime forced on the cylinder (``solve(..., contact=...)``), in the words of
    :func:`refusal`: ``refused`` is the forced regime's inadmissible solution (a
    :class:`capstan_ocp.Solution`), or None if no start converged; ``failure`` what the solve raised."""
    f_star = selection_f0_star(scene)
    if refused is None:
        reasons = [f"{contact}: {getattr(failure, 'detail', None) or failure}"]
        return refusal(scene, {}, reasons, edge_of(scene, {}, reasons, f_star, contact), False, contact)
    found = {contact: refused}
    reasons = [f"{contact}: violates " + ", ".join(f"{k}={refused.margins[k]:.3g}" for k in refused.violations())]
    return refusal(scene, found, reasons, edge_of(scene, found, reasons, f_star, contact), True, contact)


def route_refusal(scene: Scene, failure: CapstanError) -> CapstanError:
    """The one-pulley route's refusal of a sliding load (its regime selected), in the words of
    :func:`refusal`: the edge of the model that the inadmissible solutions its starts reached at the
    load show (:func:`edge_of`: the pole of the point branch, arms that cross, ...), else their
    violated conditions in words; a :class:`ConvergenceError` where no start converged.

    ``failure`` is what :func:`capstan_ocp.solve_route` raised; its ``refused_all`` are those
    solutions, the first of each regime judged.
    """
    refused = {}
    for sol in getattr(failure, "refused_all", ()):
        refused.setdefault(sol.regime, sol)
    reasons = [f"{kind}: violates " + ", ".join(f"{k}={sol.margins[k]:.3g}" for k in sol.violations())
               for kind, sol in refused.items()]
    reasons.append(f"the one-pulley route's solve: {detail_of(failure)}")
    f_star = selection_f0_star(scene)
    edge = edge_of(scene, refused, reasons, f_star)
    return refusal(scene, refused, reasons, edge, isinstance(failure, NoEquilibriumError) or edge is not None)
