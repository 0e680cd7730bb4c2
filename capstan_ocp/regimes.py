"""Contact regimes as data: phases and the joints between them.

A regime is an ordered tuple of phases along the arclength (free arms and
contact arcs) and the contact joints between them. The assembler
(:mod:`capstan_ocp.assembler`) turns any such description into one CasADi NLP;
no regime carries collocation code of its own.

The four regimes of Grandgeorge, Sano & Reis (2022), Sections 4.2-4.3:

=================  =====================================  ==============================
regime             phases (joints)                        scalar unknowns
=================  =====================================  ==============================
``static_point``   arm  | top                             (lambda_a = 2 f0)
``static_arc``     arm (b, lambda_b free) half-arc | top  b, wrap, lambda_b2
``sliding_point``  arm (a, lambda_a free) arm             a, alpha_a, lambda_a2, fl
``sliding_arc``    arm (b) arc (c, lambda_c free) arm     b, c, alpha_b, alpha_c, lambda_c2, fl
=================  =====================================  ==============================
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Union

__all__ = ["Arm", "Arc", "Contact", "Regime", "REGIMES", "regime_for", "route_regime", "KINDS"]

#: The kinds of contact a pulley of a route can have with the rod.
KINDS = ("none", "point", "arc")


@dataclass(frozen=True)
class Arm:
    """A free arm: no contact, constant internal force n.

    ``force="f0"`` is the arm attached to the loaded end (``n = -f0 e0``);
    ``force="fl"`` the arm attached to the driving end (``n = fl eL``);
    ``force="span"`` a free span of a route between two contacts, whose constant
    force ``(n_x, n_y)`` is an unknown of the regime.
    """

    name: str
    force: Literal["f0", "fl", "span"]


@dataclass(frozen=True)
class Arc:
    """A contact arc on the circle of radius R of a pulley; ``friction=False`` drops the friction terms."""

    name: str
    friction: bool
    pulley: int = 0


@dataclass(frozen=True)
class Contact:
    """A joint on the cylinder at angle ``alpha``.

    ``angle="free"``: alpha is an unknown (or, after an arc, the arc's end angle);
    ``angle="top"``: the symmetry plane ``alpha = pi/2`` of a half rod, where the
    rod ends. ``force="free"``: a concentrated normal force ``lambda2`` acts
    (with friction ``lambda1 = -mu lambda2``); ``force="none"``: it vanishes.
    ``pulley`` is the index of the pulley it lies on (0 on a single cylinder);
    ``friction`` whether that pulley has friction (None: the regime's).
    ``transition=True`` marks the point contact whose curvature bound is
    active in a transition problem (``Formulation.free_f0``) of a route.
    """

    name: str
    angle: Literal["free", "top"]
    force: Literal["free", "none"]
    pulley: int = 0
    friction: bool | None = None
    transition: bool = False


Phase = Union[Arm, Arc]


@dataclass(frozen=True)
class Regime:
    """A contact regime: phases along s, and a joint after each phase but a free end.

    ``joints[i]`` sits between ``phases[i]`` and ``phases[i + 1]``; a half rod
    (``half=True``) has one more joint, the symmetry plane at its end.
    """

    name: str
    contact: Literal["point", "arc", "route"]
    friction: bool
    half: bool
    phases: tuple
    joints: tuple
    #: The contact kind on each pulley of a route (``"none" | "point" | "arc"``); empty on one cylinder.
    kinds: tuple = ()

    def __post_init__(self) -> None:
        expected = len(self.phases) - 1 + (1 if self.half else 0)
        if len(self.joints) != expected:
            raise ValueError(f"regime {self.name}: {len(self.joints)} joints for {len(self.phases)} phases")
        if not isinstance(self.phases[0], Arm) or self.phases[0].force != "f0":
            raise ValueError(f"regime {self.name}: the rod starts with the loaded arm")
        if self.half != (self.joints[-1].angle == "top"):
            raise ValueError(f"regime {self.name}: a half rod ends at the symmetry plane")

    @property
    def route(self) -> bool:
        """True for a route's regime: its NLP takes every pulley's centre, radius, mu and side as parameters."""
        return bool(self.kinds)

    @property
    def has_fl(self) -> bool:
        """True when the driving force fl is an unknown (sliding regimes)."""
        return any(isinstance(p, Arm) and p.force == "fl" for p in self.phases)


REGIMES = {
    r.name: r
    for r in (
        Regime("static_point", "point", False, True,
               (Arm("arm0", "f0"),),
               (Contact("a", "top", "none"),)),  # lambda_a = 2 f0 by symmetry
        Regime("static_arc", "arc", False, True,
               (Arm("arm0", "f0"), Arc("arc", friction=False)),
               (Contact("b", "free", "free"), Contact("top", "top", "none"))),
        Regime("sliding_point", "point", True, False,
               (Arm("arm0", "f0"), Arm("arm1", "fl")),
               (Contact("a", "free", "free"),)),
        Regime("sliding_arc", "arc", True, False,
               (Arm("arm0", "f0"), Arc("arc", friction=True), Arm("arm1", "fl")),
               (Contact("b", "free", "none"), Contact("c", "free", "free"))),
    )
}


def regime_for(contact: str, static: bool) -> Regime:
    """The regime of a contact kind (``"point"`` or ``"arc"``) in a static or sliding scene."""
    if contact not in ("point", "arc"):
        raise ValueError(f"contact must be 'point' or 'arc', got {contact!r}")
    return REGIMES[("static_" if static else "sliding_") + contact]


def route_regime(kinds: tuple, frictions: tuple, transition: int | None = None) -> Regime:
    """The regime of a route with the given contact on each pulley, generated as data.

    Along s: the loaded arm, then for each touched pulley i its contact (a point joint
    ``a<i>``, or a touch-down joint ``b<i>``, an arc ``arc<i>`` and a lift-off joint
    ``c<i>``) followed by an arm: a span (force unknown) or, after the last contact, the
    driving arm. A frictional arc's touch-down carries no concentrated force (its layer of
    width mu/2 is in the arc's exact solution); a frictionless one's does.

    Parameters
    ----------
    kinds : tuple of {"none", "point", "arc"}
        The contact on each pulley, in route order; at least one is touched.
    frictions : tuple of bool
        Whether each pulley has friction (mu > 0).
    transition : int, optional
        Index of a pulley in point contact whose curvature bound is active: the
        regime of that pulley's transition problem (``free_f0``).
    """
    kinds, frictions = tuple(kinds), tuple(bool(f) for f in frictions)
    if len(kinds) != len(frictions) or any(k not in KINDS for k in kinds):
        raise ValueError(f"kinds must be a tuple of {KINDS} with one friction flag each, got {kinds}")
    touched = [i for i, k in enumerate(kinds) if k != "none"]
    if not touched:
        raise ValueError("a route regime needs at least one pulley in contact")
    if transition is not None and kinds[transition] != "point":
        raise ValueError(f"the transition pulley {transition} must be in point contact")
    phases, joints = [Arm("arm0", "f0")], []
    for n, i in enumerate(touched):
        f = frictions[i]
        if kinds[i] == "point":
            joints.append(Contact(f"a{i}", "free", "free", i, f, transition == i))
        else:
            joints.append(Contact(f"b{i}", "free", "none" if f else "free", i, f))
            phases.append(Arc(f"arc{i}", f, i))
            joints.append(Contact(f"c{i}", "free", "free", i, f))
        phases.append(Arm(f"arm{n + 1}", "fl" if n == len(touched) - 1 else "span"))
    name = "route_" + "_".join(k if k == "none" else f"{k}{'' if f else '0'}" for k, f in zip(kinds, frictions))
    if transition is not None:
        name += f"_t{transition}"
    return Regime(name, "route", any(frictions[i] for i in touched), False, tuple(phases), tuple(joints), kinds)
