"""Pictures of the answers: here the rod on its cylinder (:func:`plot_solution`).

The route's picture is :mod:`capstan_ocp.plot_routes`', the sweep's :mod:`capstan_ocp.plot_sweeps`',
and what every picture draws with (a new Axes without pyplot, the rod's faces, the frame)
:mod:`capstan_ocp.plot_parts`'; :func:`plot_route`, :func:`plot_sweep`, :func:`new_axes` and
:func:`rod_faces` are importable from here as well. Every function draws on a
:class:`matplotlib.axes.Axes` that it is given, or on a new :class:`matplotlib.figure.Figure`
(not pyplot's), and returns the Axes: nothing here chooses or changes the backend, so the same
calls work in a script, on a server and in a notebook (where the returned Axes' figure displays
itself).

Geometry (docs/model.md): the cylinder of diameter ``d`` is centred at the origin; the rod's
centre line ``(x, y)`` runs from ``s = 0`` (load f0) to ``s = ell`` (driving force fl), and its
faces lie at ``+-1/2`` along ``d2 = (-sin theta, cos theta)``, the rod being one thickness
thick. The end loads pull along ``e0 = (-sin b, -cos b)`` and ``eL = (sin b, -cos b)`` with
``b = (pi - phi) / 2``; a concentrated contact force ``lambda2 (-mu d1 + d2)`` acts on the
rod's inner face at the joint's angle ``alpha`` on the cylinder.
"""
from __future__ import annotations

import math

import numpy as np

from .plot_parts import draw_rod, frame, new_axes, rod_faces
from .plot_routes import plot_route
from .plot_sweeps import plot_sweep

__all__ = ["plot_solution", "plot_sweep", "plot_route", "rod_faces", "load_directions", "new_axes"]


def load_directions(scene) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors ``e0, eL`` along which f0 pulls the end s = 0 and fl the end s = ell."""
    b = scene.tilt
    return np.array([-math.sin(b), -math.cos(b)]), np.array([math.sin(b), -math.cos(b)])


def _contact_mask(sol, s: np.ndarray) -> np.ndarray:
    if sol.regime == "arc":
        return (s >= sol.s_b - 1e-12) & (s <= sol.s_c + 1e-12)
    return np.zeros(s.shape, dtype=bool)


def _arrow_key(legend, orig_handle, xdescent, ydescent, width, height, fontsize):
    """A legend key drawn as an arrow, in the colour of the proxy patch (``HandlerPatch``'s patch_func)."""
    from matplotlib.patches import FancyArrow

    return FancyArrow(-xdescent, -ydescent + height / 2, width, 0.0, width=0.12 * height, head_width=0.7 * height,
                      head_length=0.45 * height, length_includes_head=True, color=orig_handle.get_facecolor())


def _rod_legend(ax, sol, forces: bool):
    """The key of the rod picture: cylinder, centre line, contact, load lines, the arrows (proxies)."""
    from matplotlib.legend_handler import HandlerPatch
    from matplotlib.patches import Patch

    wanted = ("cylinder", "centre line", "contact arc", "contact point")
    handles = [h for h in ax.get_lines() + ax.patches if h.get_label() in wanted]
    handles.sort(key=lambda h: wanted.index(h.get_label()))
    handler = {}
    if forces:
        lines = [h for h in ax.get_lines() if h.get_label() == "load line"][:1]
        loads = Patch(color="k", label="end loads f0, fl (length ~ force)")
        handles += lines + [loads]
        handler[loads] = HandlerPatch(patch_func=_arrow_key)
        if sol.lambdas:
            lam = Patch(color="tab:red", label="concentrated contact force" + ("s" if len(sol.lambdas) > 1 else ""))
            handles.append(lam)
            handler[lam] = HandlerPatch(patch_func=_arrow_key)
    return ax.legend(handles=handles, handler_map=handler, fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                     borderaxespad=0.0, frameon=False)


def plot_solution(sol, ax=None, forces: bool = True, p2: bool = False, color: str = "tab:blue", legend: bool = True):
    """Draw the rod over the cylinder, to scale.

    Parameters
    ----------
    sol : Solution
    ax : Axes or (Axes, Axes), optional
        Where to draw the rod (and, with ``p2=True``, the contact force along the rod).
        New Axes of a new Figure by default (constrained layout).
    forces : bool, optional
        Draw the end loads along their load lines and the concentrated contact forces
        ``lambda2 (-mu d1 + d2)`` as arrows, their lengths proportional to the forces.
    p2 : bool, optional
        Also draw the distributed contact force ``p2(s)`` (units of EA/H) against the material
        arclength in a second Axes, and the concentrated forces ``lambda`` (units of EA) as stems
        at their arclengths on a twin y axis of their own, at the right.
    color : str, optional
        Colour of the rod.
    legend : bool, optional
        A key beside the rod's Axes: cylinder, centre line, contact arc or point, load lines, the
        end-load arrows f0 and fl, the concentrated-force arrows.

    Returns
    -------
    Axes, or (Axes, Axes) with ``p2=True``
        The rod's Axes (equal aspect, in units of the rod's thickness), and the p2 Axes (with
        concentrated forces, the stems' axis is its twin: ``ax_p2.twinx()`` made it, sharing x).
    """
    if ax is None:
        ax = new_axes(1, 2, figsize=(11.5, 5.0), width_ratios=(1.3, 1.0)) if p2 else new_axes(figsize=(7.0, 6.4))
    ax_rod, ax_p2 = (ax[0], ax[1]) if p2 else (ax, None)
    prof, sc = sol.profile, sol.scene
    t = np.linspace(0.0, 2 * np.pi, 721)
    ax_rod.fill(sc.d / 2 * np.cos(t), sc.d / 2 * np.sin(t), color="0.85", zorder=0, label="cylinder")
    xi_, yi_, xo_, yo_ = draw_rod(ax_rod, prof, color, label="centre line")
    on = _contact_mask(sol, prof.s)
    if on.any():
        ax_rod.plot(xi_[on], yi_[on], color="tab:red", lw=3, solid_capstyle="butt", label="contact arc")
    if sol.regime == "point":
        a = sol.alpha["a"]
        ax_rod.plot([sc.d / 2 * math.cos(a)], [sc.d / 2 * math.sin(a)], "o", color="tab:red", ms=6,
                    label="contact point")
    extent = max(float(np.ptp(prof.x)), float(np.ptp(prof.y)), sc.d)
    pts = [np.column_stack([prof.x, prof.y])]
    if forces:
        e0, eL = load_directions(sc)
        big = max([sol.f0, sol.fl, *sol.lambdas.values()])
        scale = 0.2 * extent / big
        for end, F, e in ((0, sol.f0, e0), (-1, sol.fl, eL)):
            base = np.array([prof.x[end], prof.y[end]])
            tip = base + scale * F * e
            ax_rod.plot(*np.column_stack([base - 0.15 * extent * e, base + 0.35 * extent * e]), color="0.5",
                        lw=0.6, ls="--", label="load line")
            ax_rod.annotate("", xy=tip, xytext=base, arrowprops=dict(arrowstyle="-|>", color="k", lw=1.2))
            pts.append(tip[None, :])
        for name, lam in sol.lambdas.items():
            alpha = sol.alpha[name]
            th = alpha - math.pi / 2
            d1, d2 = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
            base = sc.d / 2 * np.array([math.cos(alpha), math.sin(alpha)])
            tip = base + scale * lam * (-sc.mu * d1 + d2)
            ax_rod.annotate("", xy=tip, xytext=base, arrowprops=dict(arrowstyle="-|>", color="tab:red", lw=1.5))
            pts.append(tip[None, :])
    frame(ax_rod, np.concatenate(pts + [np.array([[-sc.d / 2, -sc.d / 2], [sc.d / 2, sc.d / 2]])]), extent)
    geo = f"s_a = {sol.s_a:.4g}" if sol.regime == "point" else f"wrap = {math.degrees(sol.wrap):.4g} deg"
    ax_rod.set_title(f"f0 = {sol.f0:.4g}, d = {sc.d:.4g}, mu = {sc.mu:.4g}, phi = {math.degrees(sc.phi):.4g} deg: "
                     f"{sol.regime} contact\nfl/f0 = {sol.ratio:.6g}, {geo}", fontsize=9)
    if legend:
        _rod_legend(ax_rod, sol, forces)
    if ax_p2 is not None:
        _plot_p2(ax_p2, sol)
        return ax_rod, ax_p2
    return ax_rod


def _plot_p2(ax, sol) -> None:
    """p2(s) on ax (left axis, EA/H); the concentrated forces as stems on a twin axis (right, EA), zeros level."""
    prof = sol.profile
    red = "tab:red"
    ax.plot(prof.s, prof.p2, color=red, lw=1.2, label="p2, distributed (left axis)")
    ax.set_xlabel("s / H (material arclength)")
    ax.set_ylabel("distributed contact force p2 / (EA/H)", color=red)
    ax.tick_params(axis="y", colors=red)
    ax.set_xlim(prof.s[0], prof.s[-1])
    ax.set_title("contact force along the rod", fontsize=9)
    handles = list(ax.get_lines())
    if sol.lambdas:
        tw = ax.twinx()
        for name, lam in sol.lambdas.items():
            s_j = sol.s_a if name == "a" else (sol.s_b if name == "b" else sol.s_c)
            tw.plot([s_j, s_j], [0.0, lam], color="k", lw=1.5, label="lambda, concentrated (right axis)")
            tw.plot([s_j], [lam], "kv", ms=5)
            tw.annotate(f"lambda_{name} = {lam:.3g}", (s_j, lam), textcoords="offset points", xytext=(4, 4), fontsize=7)
        handles += tw.get_lines()[:1]
        tw.set_ylabel("concentrated contact force lambda / EA")
        # Both zeros at one height: the right axis from lo/hi of its top to its top.
        lo, hi = ax.get_ylim()
        top = 1.2 * max(sol.lambdas.values())
        tw.set_ylim(top * lo / hi if hi > 0 else -top, top)
    ax.legend(handles=handles, fontsize=7, loc="upper right")
