"""What the scans share: the sign conditions a refusal names."""
from __future__ import annotations

import re

#: Margin names, today's and those of earlier versions (``crossing`` became ``self_contact``).
_MARGINS = r"(self_contact|crossing|curvature_a|curvature_c|clearance|lambda_\w|length_arm\d|wrap|p2)="


def violated(message: str) -> set:
    """The sign conditions named in a NoEquilibriumError's reason (or the pole, if that is the reason)."""
    found = set(re.findall(_MARGINS, message))
    if "grows without bound" in message:
        found.add("pole")
    return found


def reference_admissible(ref, d: float) -> bool:
    """The reference's root passes the sign conditions it can check (its continuation does not ask)."""
    R = (1 + d) / 2
    return ref.lambda2 >= 0 and (ref.kappa_out is None or R * ref.kappa_out + 1 >= 0)
