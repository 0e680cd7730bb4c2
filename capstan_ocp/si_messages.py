"""A solver's message in SI units: forces in newtons, lengths in millimetres and metres, angles in
degrees (:func:`si_message`), and a refusal reworded so (:func:`in_si`), for the solves of
:mod:`capstan_ocp.units`."""
from __future__ import annotations

import math
import re

from .belts import Belt

__all__ = ["si_message", "in_si"]

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_FORCE_NAMES = {"f0": "F0", "f0*": "F0*", "f0_star": "F0*", "fl": "FL"}


def si_message(text: str, belt: "Belt") -> str:
    """A dimensionless message of the solver with its quantities in SI units.

    Forces ``f0 = x``, ``f0* = x``, ``fl = x`` and ``x EA`` become newtons (``F = x EA``),
    lengths ``d = x``, ``s = x``, ``s_a = x`` and ``x thicknesses`` millimetres (``x H``), the
    rod length ``ell = x`` metres, and ``phi = x`` (radians) degrees. The numbers of a list of
    violated margins (``violates a=-1, fl=-2``: margins, not forces) are left out; the
    solver's own text stays on the exception as its ``detail``.

    Parameters
    ----------
    text : str
        The message, in units of the rod thickness H and of EA.
    belt : Belt
        Its H and EA convert.
    """
    mm, EA = belt.H * 1e3, belt.EA
    # margins in a "violates" list: keep their names only
    text = re.sub(r"(violates\s+)([^;()]*)",
                  lambda m: m.group(1) + re.sub(rf"\s*=\s*{_NUM}", "", m.group(2)), text)

    def force(m):
        return f"{_FORCE_NAMES[m.group(1)]} {m.group(2)} {float(m.group(3)) * EA:.4g} N"

    ea = r"(?:\s*(?:\(in units of EA\)|\(units of EA\)|(?:in units of EA|units of EA|EA)\b))"
    text = re.sub(rf"\b(f0_star|f0\*|f0|fl)(?![\w*])\s*(=|<=|>=|<|>)\s*({_NUM}){ea}?", force, text)
    text = re.sub(rf"({_NUM}){ea}", lambda m: f"{float(m.group(1)) * EA:.4g} N", text)
    text = re.sub(rf"(the load is below)\s+({_NUM})", lambda m: f"{m.group(1)} {float(m.group(2)) * EA:.4g} N", text)
    text = re.sub(rf"\bd\s*(=|<=|>=|<|>)\s*({_NUM})",
                  lambda m: f"D {m.group(1)} {float(m.group(2)) * mm:.4g} mm", text)
    text = re.sub(rf"\bell\s*(=|<=|>=|<|>)\s*({_NUM})",
                  lambda m: f"L {m.group(1)} {float(m.group(2)) * belt.H:.4g} m", text)
    text = re.sub(rf"\bs(_[abc])?\s*(=|<=|>=|<|>)\s*({_NUM})",
                  lambda m: f"S{m.group(1) or ''} {m.group(2)} {float(m.group(3)) * mm:.4g} mm", text)
    text = re.sub(rf"({_NUM})\s*thickness(?:es)?\b", lambda m: f"{float(m.group(1)) * mm:.4g} mm", text)
    text = re.sub(rf"\bphi\s*=\s*({_NUM})(?!\s*deg)", lambda m: f"phi = {math.degrees(float(m.group(1))):.4g} deg",
                  text)
    return text.replace("(units of EA)", "").replace("units of EA", "newtons")


def in_si(exc: Exception, belt: "Belt", where: str, quoted: str = " N") -> Exception:
    """The refusal ``exc`` of a dimensionless solve, its message in SI units (:func:`si_message`).

    The same exception class with the same attributes; ``detail`` holds the solver's own
    message (and its ``detail``, when it has one), in units of H and EA. A message that does not
    quote the load (``quoted``, as :func:`si_message` writes it) ends with ``(where)``.
    """
    text = si_message(str(exc), belt)
    if quoted not in text:
        text = f"{text} ({where})"
    try:
        new = type(exc)(text)
    except Exception:  # pragma: no cover - a class with another signature
        new = exc.__class__.__new__(exc.__class__)
        new.args = (text,)
    for k, v in vars(exc).items():
        if k not in ("detail", "message"):
            setattr(new, k, v)
    detail = getattr(exc, "detail", None)
    new.detail = f"in units of H and EA: {exc}" + (f"\n{detail}" if detail else "")
    return new
