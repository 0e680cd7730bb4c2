"""The words of a :class:`capstan_ocp.Solution`: its terminal summary and its notebook table.

On the cylinder's scene (one pulley) the summary keeps the cylinder's layout, one quantity a line
(what ``capstan-ocp solve`` prints); on several pulleys it gives the loads and a line per pulley.
The functions read the result's public attributes only, so that this module sits below it.
"""
from __future__ import annotations

import math

from .display import html_table, number

__all__ = ["summary_of", "html_of", "over_words"]


def summary_of(sol) -> str:
    """A few lines for a terminal: on a cylinder scene (``sol.cylinder_scene``) the scene, the
    regime, fl/f0 and the contact's geometry, forces and margins, one per line (the cylinder's
    layout); on any other route, the loads and then one line per pulley."""
    if sol.cylinder_scene is not None:
        return _one_pulley_summary(sol)
    err = f", error {sol.error['ratio']:.1e}" if sol.error else ""
    lines = [f"capstan_ocp route: f0 = {sol.f0:.6g}, fl = {sol.fl:.10g}, fl/f0 = {sol.ratio:.10g}{err} "
             f"(classic exp(sum mu phi) = {sol.classic:.6g}{over_words(sol)})"]
    for c in sol.contacts:
        if c.kind == "arc":
            where = f"arc s = {c.s_b:.6g} .. {c.s_c:.6g}, wrap {math.degrees(c.wrap):.4g} deg"
        elif c.kind == "point":
            where = f"point at s = {c.s_a:.6g}, lambda = {next(iter(c.lambdas.values())):.4g}"
        else:
            where = f"none, clearance {c.margins[f'clearance{c.pulley}']:.4g} R"
        lines.append(f"  pulley {c.pulley}: {where}; tension {c.tension_in:.6g} -> {c.tension_out:.6g}")
    rep = sol.tested
    if rep is not None:  # (shown once tested: docs/stability.md)
        lines.append(f"  stable: {rep.stable} (smallest eigenvalue {rep.eigenvalue:.3g}, {rep.criterion})")
    lines += [f"  also: {o.regime}, fl/f0 = {o.ratio:.10g}" for o in sol.alternatives]
    return "\n".join(lines)


def _one_pulley_summary(sol) -> str:
    """The summary of a one-pulley scene: the cylinder's scene and one line per quantity."""
    sc = sol.cylinder_scene
    ext = ", extensible" if sc.extensible else ""
    lines = [
        f"capstan_ocp: f0={sc.f0:.6g} d={sc.d:.6g} mu={sc.mu:.6g} xi={sc.xi:.6g} ell={sc.ell:.6g} "
        f"phi={sc.phi:.6g} ({math.degrees(sc.phi):.6g} deg){ext}",
        f"  regime   {sol.regime} ({sol.regime_name})",
        f"  fl       {sol.fl:.10g}",
        f"  fl/f0    {sol.ratio:.10g}   (classic capstan exp(mu phi) = {sc.classic:.6g})",
    ]
    if sol.regime == "point":
        lines.append(f"  s_a      {sol.s_a:.8g}   lambda_a2 = {sol.lambdas['a']:.6g}")
    elif sol.regime == "arc":
        lines.append(f"  s_b, s_c {sol.s_b:.8g}, {sol.s_c:.8g}")
        lines.append(f"  wrap     {sol.wrap:.8g} rad ({math.degrees(sol.wrap):.6g} deg)")
        lines.append("  lambdas  " + ", ".join(f"{k}={v:.6g}" for k, v in sol.lambdas.items()))
    if sc.extensible and sol.regime != "none":
        lines.append("  deformed " + ", ".join(f"{k}={v:.8g}" for k, v in sol.deformed.items()))
    lines.append("  margins  " + ", ".join(f"{k}={v:.3g}" for k, v in sol.margins.items()))
    if sol.error:
        lines.append("  error    " + ", ".join(f"{k}={v:.2g}" for k, v in sol.error.items()))
    rep = sol.tested
    if rep is not None:  # (shown once tested: docs/stability.md)
        lines.append(f"  stable   {rep.stable} (smallest eigenvalue {rep.eigenvalue:.3g}, {rep.criterion})")
    for other in sol.alternatives:
        where = f"s_a={other.s_a:.6g}" if other.regime == "point" else f"s_b={other.s_b:.6g}, s_c={other.s_c:.6g}"
        mine = ("the one the stability rule returns" if sol.stats.get("chosen") == "stable alternative"
                else "the one selected")
        # (its stability only where already tested: a summary does not run the test)
        tested = "" if other.tested is None else f", stable {other.tested.stable}"
        lines.append(f"  also     {other.regime}, fl/f0={other.ratio:.10g}, {where}: another admissible "
                     f"equilibrium{tested} (the answer above is {mine})")
    return "\n".join(lines)


def over_words(sol) -> str:
    """What the classic law of the summary is taken over, when the rod misses a pulley."""
    if not sol.untouched:
        return ""
    touched = [c.pulley for c in sol.contacts if c.kind != "none"]
    miss = ", ".join(map(str, sol.untouched))
    return (f" over the contacts on pulley{'s' * (len(touched) != 1)} {', '.join(map(str, touched)) or '(none)'}; "
            f"untouched: pulley{'s' * (len(sol.untouched) > 1)} {miss}")


def html_of(sol) -> str:
    rows = [("loads", f"f0 = {sol.f0:.6g}, fl = {sol.fl:.10g}, fl/f0 = {sol.ratio:.10g}"),
            ("string law", f"exp(sum mu phi) = {sol.classic:.6g}{over_words(sol)}"),
            ("rod", f"xi = {sol.xi:.6g}, ell = {sol.ell:.6g}, extensible = {sol.extensible}"),
            ("error", ", ".join(f"{k}={v:.2g}" for k, v in sol.error.items()) if sol.error else "-")]
    body = [(c.pulley, c.kind, number(c.s_a), number(c.s_b), number(c.s_c), number(math.degrees(c.wrap), 5),
             number(c.tension_in), number(c.tension_out)) for c in sol.contacts]
    return html_table("capstan_ocp Solution", rows,
                      ("pulley", "kind", "s_a", "s_b", "s_c", "wrap (deg)", "tension in", "tension out"), body)
