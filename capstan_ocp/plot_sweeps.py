"""The picture of a sweep: one column of its table against the swept parameter, with f0* and the
classic capstan law (:meth:`capstan_ocp.SweepResult.plot`)."""
from __future__ import annotations

import math

import numpy as np

from .plot_parts import new_axes
from .scene import SCALARS

__all__ = ["plot_sweep", "AXIS_LABELS"]


#: Axis labels of the scene's parameters, with their units: forces in EA, lengths in rod thicknesses H.
AXIS_LABELS = {"f0": "f0 / EA", "d": "d / H", "ell": "ell / H", "xi": "xi = I / (A H^2)", "mu": "mu",
               "phi": "phi (deg)"}


def plot_sweep(res, y: str = "ratio", ax=None, classic: bool = True):
    """One column of a sweep against the swept parameter, with f0* and the classic capstan law.

    Parameters
    ----------
    res : SweepResult
        A cylinder's sweep or a route's (:class:`capstan_ocp.sweep_results.SweepResult`).
    y : str, optional
        A numeric column of the sweep's table (``res.columns``): ``"ratio"`` (fl/f0, the
        default), ``"wrap"`` (drawn in degrees, as every ``wrap<i>`` of a route), ``"s_b"``,
        ``"lambda_c"``, ..., on a route ``"s_b1"``, ``"tension_out0"``, ...
    ax : Axes, optional
    classic : bool, optional
        With ``y="ratio"``, the classic capstan law ``exp(mu phi)`` of each point (a route's
        ``exp(sum mu_i phi_i)``), dotted.

    Returns
    -------
    Axes
        One line per regime (``point``, ``arc``; a route's kinds, ``point+arc``), and a dashed
        vertical line at f0* (at each pulley's transition load on a route) when f0 is swept, at
        each crossing ``v*`` (:attr:`SweepResult.crossings`) when another parameter is.
    """
    name = res.column_name(y) if y in res.columns or f"{y}0" in res.columns else y  # (one pulley: s_b is s_b0)
    if name not in res.columns or name in res.text_columns:
        numeric = [c for c in res.columns if c not in res.text_columns]
        raise ValueError(f"y must be a numeric column of the sweep table ({', '.join(numeric[:16])}, ...), got {y!r}")
    ax = new_axes(figsize=(8.0, 4.8)) if ax is None else ax
    rows = res.rows()
    x = res.column(res.vary, rows)
    vals = res.column(y, rows)
    if res.vary == "phi":
        x = np.degrees(x)
    if y.startswith("wrap"):
        vals = np.degrees(vals)
    plot = ax.semilogx if res.vary == "f0" else ax.plot
    regime = res.column("regime", rows)
    colours = {"point": "tab:blue", "arc": "tab:green"}
    # Colours by the regimes' sorted names, not by their order along the sweep (the same regime
    # keeps its colour whichever way a sweep runs), and a marker at each point: a regime met at
    # one point alone is a marker, not an invisible line.
    others = [kind for kind in sorted({r for r in regime if r}) if kind not in colours]
    for kind in sorted({r for r in regime if r}):
        part = np.where(regime == kind, vals, np.nan)
        if np.isfinite(part).any():
            colour = colours.get(kind, f"C{(others.index(kind) + 4) % 10}" if kind in others else None)
            plot(x, part, "-o", color=colour, lw=1.5, ms=2.5, label=f"{kind} contact" if kind in colours else kind)
    if y == "ratio" and classic:
        plot(x, res.column("classic", rows), ":", color="k", lw=1,
             label="classic capstan exp(mu phi)" if res.pulleys is None else "classic exp(sum mu phi)")
    if res.vary == "f0":
        stars = {"f0*": res.f0_star} if res.pulleys is None else {f"f0* of pulley {i}": v
                                                                   for i, v in res.transitions.items()}
        for k, (name, star) in enumerate(stars.items()):
            if star:
                ax.axvline(star, color="0.35", ls="--" if k % 2 == 0 else "-.", lw=1, label=f"{name} = {star:.4g}")
    else:  # where the contact changes along the line, f0*(v*) = f0 (SweepResult.crossings)
        for c in res.crossings:
            if np.isfinite(c.value):
                at = math.degrees(c.value) if res.vary == "phi" else c.value  # (phi's axis is in degrees)
                ax.axvline(at, color="0.35", ls="--", lw=1,
                           label=f"{res.vary}* = {at:.4g}{' deg' if res.vary == 'phi' else ''} "
                                 f"({c.kind_before} to {c.kind_after})")
    ax.set_xlabel(AXIS_LABELS.get(res.vary, res.vary))
    ax.set_ylabel({"ratio": "fl / f0", "wrap": "wrap (deg)"}.get(y, f"{y} (deg)" if y.startswith("wrap") else y))
    sc = res.scene
    if res.pulleys is None:
        fixed = {k: getattr(sc, k) for k in SCALARS if k not in (res.vary, "phi")}
        ax.set_title(", ".join(f"{k} = {v:.4g}" for k, v in fixed.items())
                     + ("" if res.vary == "phi" else f", phi = {math.degrees(sc.phi):.4g} deg"), fontsize=9)
    else:
        ax.set_title(res.fixed().replace("=", " = "), fontsize=9)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)  # beside: hides no line
    return ax
