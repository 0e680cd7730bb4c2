"""The words of a refusal: one sentence naming the edge of the model, the solver's reasons as its detail.

A load below the small-load edge of the sliding point branch is refused before any solve
(:func:`refuse_below_the_edge`). Otherwise the cylinder's selection
(:mod:`capstan_ocp.cylinder_select`) refuses with :func:`refusal`, which names the edge that its
solutions and reasons show (:func:`edge_of`), or else the violated conditions in words.
"""
from __future__ import annotations

import math

from .edges import edge_sentence, point_branch_end, refused_below
from .errors import CapstanError, ConvergenceError, NoEquilibriumError, plain_margins
from .scene import Scene

__all__ = ["refusal", "edge_of", "refuse_below_the_edge"]


def _scene_words(scene: Scene) -> str:
    """The load and the scene of a refusal, short: ``f0 = 1e-05 (d = 5, mu = 0.35)``, phi if not pi."""
    phi = "" if abs(scene.phi - math.pi) < 1e-12 else f", phi = {math.degrees(scene.phi):.4g} deg"
    return f"f0 = {scene.f0:.6g} (d = {scene.d:g}, mu = {scene.mu:g}{phi})"


def _kind_words(contact: str | None) -> str:
    return {"point": "point-contact ", "arc": "arc-contact "}.get(contact, "")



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
      there (``capstan_ocp.cylinder_select._arc_shrinks_below``), so below f0* its contact would have a negative length;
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
    if "point" in refused and set(refused["point"].violations()) <= {"curvature_a", "clearance"} and len(refused) == 1:
        return f"above {star} a point contact would penetrate the cylinder"
    if not scene.static and abs(scene.phi - math.pi) < 1e-12 and (f_star is None or scene.f0 < f_star):
        edge = point_branch_end(float(scene.mu)) * scene.xi / scene.ell ** 2
        if scene.f0 < edge:
            return edge_sentence(edge)
    if any("grows without bound" in r for r in reasons) or (
            f_star is not None and scene.f0 < f_star and "point" in refused
            and {"lambda_a", "length_arm0", "length_arm1"} & set(refused["point"].violations())):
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
