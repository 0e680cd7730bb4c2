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

__all__ = ["Arm", "Arc", "Contact", "Regime", "REGIMES", "regime_for"]


@dataclass(frozen=True)
class Arm:
    """A free arm: no contact, constant internal force ``n = (0, F)``.

    ``force="f0"`` is the arm attached to the loaded end (``n_y = f0``);
    ``force="fl"`` the arm attached to the driving end (``n_y = -fl``).
    """

    name: str
    force: Literal["f0", "fl"]


@dataclass(frozen=True)
class Arc:
    """A contact arc on the circle of radius R; ``friction=False`` drops the friction terms."""

    name: str
    friction: bool


@dataclass(frozen=True)
class Contact:
    """A joint on the cylinder at angle ``alpha``.

    ``angle="free"``: alpha is an unknown (or, after an arc, the arc's end angle);
    ``angle="top"``: the symmetry plane ``alpha = pi/2`` of a half rod, where the
    rod ends. ``force="free"``: a concentrated normal force ``lambda2`` acts
    (with friction ``lambda1 = -mu lambda2``); ``force="none"``: it vanishes.
    """

    name: str
    angle: Literal["free", "top"]
    force: Literal["free", "none"]


Phase = Union[Arm, Arc]


@dataclass(frozen=True)
class Regime:
    """A contact regime: phases along s, and a joint after each phase but a free end.

    ``joints[i]`` sits between ``phases[i]`` and ``phases[i + 1]``; a half rod
    (``half=True``) has one more joint, the symmetry plane at its end.
    """

    name: str
    contact: Literal["point", "arc"]
    friction: bool
    half: bool
    phases: tuple
    joints: tuple

    def __post_init__(self) -> None:
        expected = len(self.phases) - 1 + (1 if self.half else 0)
        if len(self.joints) != expected:
            raise ValueError(f"regime {self.name}: {len(self.joints)} joints for {len(self.phases)} phases")
        if not isinstance(self.phases[0], Arm) or self.phases[0].force != "f0":
            raise ValueError(f"regime {self.name}: the rod starts with the loaded arm")
        if self.half != (self.joints[-1].angle == "top"):
            raise ValueError(f"regime {self.name}: a half rod ends at the symmetry plane")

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
