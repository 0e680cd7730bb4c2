"""The cut of long end arms: the straight far parts of the two end arms, left out of the NLP.

An end arm is straight to round-off past :data:`TAIL_LENGTHS` elastica lengths ``sqrt(xi / F)``
from its contact: its angle to its force line decays as ``exp(-r / lambda)``. A rod with an end
arm longer than ``4 TAIL_LENGTHS`` of them, and both longer than ``TAIL_LENGTHS``, is solved as a
shorter one (the shorter arm left ``TAIL_LENGTHS`` long), and its two end
arms are then prolonged along their force lines by ``S0`` (the loaded arm) and ``S1`` (the driving
arm), with

    S0 (1 + f0) = S1 (1 + fl),    S0 + S1 = cut

(deformed lengths; ``1`` for the inextensible rod), so that each end moves along its own pull
direction and the closure and every equation of the shorter rod still hold, up to
``exp(-TAIL_LENGTHS)``. The cylinder (:mod:`capstan_ocp.regime_solve`) and the route
(:func:`capstan_ocp.route_paths.cut_of`) apply the one rule, :func:`cut_length`; the cylinder's half
rod (a static scene) has one end arm, and only ``S0`` of the cut prolongs it.
"""
from __future__ import annotations

import math

from .regimes import Arm

__all__ = ["TAIL_LENGTHS", "straight_parts", "straight_part_rate", "cut_length", "prolonged_lengths"]

#: Elastica lengths ``sqrt(xi / F)`` of each end arm that are collocated. Past them an arm is
#: straight to round-off (its angle to its force line decays as ``exp(-r / lambda)``), so a longer
#: rod is solved as a shorter one whose two end arms are then prolonged along their force lines.
TAIL_LENGTHS = 300.0


def straight_parts(cut: float, f0: float, fl: float, extensible: bool) -> tuple[float, float]:
    """The material lengths ``(S0, S1)`` by which the loaded and driving arms are prolonged:
    ``S0 = cut (1 + fl) / (2 + f0 + fl)`` on the extensible rod, ``cut / 2`` on the inextensible
    one, and ``S1 = cut - S0``."""
    if cut == 0:
        return 0.0, 0.0
    e0, eL = (1 + f0, 1 + fl) if extensible else (1.0, 1.0)
    s0 = cut * eL / (e0 + eL)
    return s0, cut - s0


def straight_part_rate(cut: float, f0: float, fl: float, extensible: bool, df0, dfl):
    """``dS0`` for changes ``df0, dfl`` of the loads: ``S0 = cut (1 + fl) / (2 + f0 + fl)`` moves
    with them on the extensible rod (by ``cut (dfl (1 + f0) - df0 (1 + fl)) / (2 + f0 + fl)^2``),
    not on the inextensible one (``S0 = cut / 2``). The arclengths of a cut solution are the
    NLP's plus S0, so their sensitivities are too."""
    if cut == 0 or not extensible:
        return 0.0 * df0
    return cut * (dfl * (1 + f0) - df0 * (1 + fl)) / (2 + f0 + fl) ** 2


def cut_length(lengths, forces, xi: float, f0: float, fl: float, extensible: bool, old: float = 0.0) -> float:
    """Material length to leave out of the collocated rod: 0 unless an end arm is very long.

    Parameters
    ----------
    lengths : sequence of float
        The whole material lengths of the end arms, the loaded one first: two on a full rod, one
        (the loaded arm) on the cylinder's half rod.
    forces : sequence of float
        The force along each of those arms (``f0``, ``fl``), setting its elastica length
        ``lambda = sqrt(xi / F)`` (``F`` floored at 1e-300).
    xi, f0, fl, extensible
        The scene; ``f0, fl`` split the cut ``old`` into its straight parts (:func:`straight_parts`).
    old : float, optional
        The cut of a warm start's guess.

    Returns
    -------
    float
        With ``t = TAIL_LENGTHS lambda`` per arm and ``k`` an arm's collocated length under the cut
        ``old`` (``L - S0``, ``L - S1``): ``old`` while every ``t / 4 <= k <= 4 t`` (so that a sweep
        does not re-mesh its arms at every step), or, from no cut, while every ``k <= 4 t``;
        otherwise ``2 min(L - t)`` if positive, else 0.
    """
    tails = [TAIL_LENGTHS * math.sqrt(xi / max(F, 1e-300)) for F in forces]
    kept = [L - S for L, S in zip(lengths, straight_parts(old, f0, fl, extensible))]
    if all(0.25 * t <= k <= 4 * t for k, t in zip(kept, tails)) or (
            old == 0 and all(k <= 4 * t for k, t in zip(kept, tails))):
        return old  # hysteresis: a warm start keeps its guess's cut while it serves
    spare = min(L - t for L, t in zip(lengths, tails))
    return 2 * spare if spare > 0 else 0.0


def prolonged_lengths(regime, lengths: dict, straight: tuple, sign: int = 1) -> dict:
    """Phase lengths (by phase name) with the end arms prolonged by ``straight = (S0, S1)``
    (``sign=-1``: shortened); on a half rod (``regime.half``) the loaded arm alone, by ``S0``."""
    out = dict(lengths)
    arms = [p for p in regime.phases if isinstance(p, Arm)]
    out[arms[0].name] += sign * straight[0]
    if not regime.half:
        out[arms[-1].name] += sign * straight[1]
    return out
