"""Pictures of the answers: the rod on its cylinder, a sweep, a fit.

Every function draws on a :class:`matplotlib.axes.Axes` that it is given, or on a new
:class:`matplotlib.figure.Figure` (not pyplot's), and returns the Axes: nothing here chooses
or changes the backend, so the same calls work in a script, on a server and in a notebook
(where the returned Axes' figure displays itself).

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

__all__ = ["plot_solution", "plot_sweep", "plot_route", "rod_faces", "load_directions", "new_axes"]


def new_axes(nrows: int = 1, ncols: int = 1, figsize=(6.4, 4.8), **kw):
    """A new Figure's Axes, as ``pyplot.subplots`` gives them, without pyplot."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    return fig.subplots(nrows, ncols, **kw)


def rod_faces(profile) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The rod's two faces ``r -+ d2 / 2``: ``(x_inner, y_inner, x_outer, y_outer)``.

    The inner face is the one toward ``-d2``, the side that touches the cylinder
    (in contact ``theta = alpha - pi/2``, so ``-d2`` points to the cylinder's axis).
    """
    nx, ny = -np.sin(profile.theta), np.cos(profile.theta)
    return (profile.x - 0.5 * nx, profile.y - 0.5 * ny, profile.x + 0.5 * nx, profile.y + 0.5 * ny)


def _draw_rod(ax, prof, color: str, **centre) -> tuple:
    """The rod between its two faces (filled, outlined) and its dotted centre line; the faces."""
    xi_, yi_, xo_, yo_ = rod_faces(prof)
    ax.fill(np.concatenate([xi_, xo_[::-1]]), np.concatenate([yi_, yo_[::-1]]), color=color, alpha=0.25, lw=0)
    ax.plot(xi_, yi_, color=color, lw=0.8)
    ax.plot(xo_, yo_, color=color, lw=0.8)
    ax.plot(prof.x, prof.y, color=color, lw=0.6, ls=":", **centre)
    return xi_, yi_, xo_, yo_


def _frame(ax, pts: np.ndarray, extent: float) -> None:
    """Limits around every drawn point with a margin, equal aspect, lengths in thicknesses."""
    pad = 0.04 * extent + 1.0
    ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
    ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x / H")
    ax.set_ylabel("y / H")


def plot_route(sol, ax=None, forces: bool = True, color: str = "tab:blue"):
    """Draw a rod over its route of pulleys, to scale.

    Each pulley is a grey disc of its diameter, labelled with its index, side, mu and contact;
    the rod's faces are one thickness apart; arcs of contact are red on the face toward their
    pulley (``-d2`` on the rod's right, ``+d2`` on its left), point contacts are red dots.

    Parameters
    ----------
    sol : RouteSolution
    ax : Axes, optional
    forces : bool, optional
        The end loads along ``pull0`` and ``pullL`` and the concentrated contact forces
        ``lambda2 (-mu d1 + sigma d2)``, as arrows proportional to the forces.
    color : str, optional

    Returns
    -------
    Axes
    """
    from types import SimpleNamespace

    if ax is None:
        ax = new_axes(figsize=(7.5, 6.4))
    line = sol.centre_line()
    prof = SimpleNamespace(x=line["x"], y=line["y"], theta=line["th"])
    t = np.linspace(0.0, 2 * np.pi, 721)
    v = sol.values
    for c, q in zip(sol.contacts, sol.route.pulleys):
        ax.fill(q.center[0] + q.d / 2 * np.cos(t), q.center[1] + q.d / 2 * np.sin(t), color="0.85", zorder=0)
        ax.annotate(f"{c.pulley}: {q.side}, mu = {q.mu:.3g}\n{c.kind}", q.center, ha="center", va="center",
                    fontsize=7)
    xi_, yi_, xo_, yo_ = _draw_rod(ax, prof, color)
    pts = [np.column_stack([line["x"], line["y"]])]
    arrows = []
    for c, q in zip(sol.contacts, sol.route.pulleys):
        if c.kind == "arc":
            on = (line["s"] >= c.s_b - 1e-12) & (line["s"] <= c.s_c + 1e-12)
            fx, fy = (xi_, yi_) if q.sigma > 0 else (xo_, yo_)
            ax.plot(fx[on], fy[on], color="tab:red", lw=3, solid_capstyle="butt")
        for name, lam in c.lambdas.items():
            alpha = float(v[f"{name}.alpha"][0])
            base = np.asarray(q.center) + q.d / 2 * np.array([math.cos(alpha), math.sin(alpha)])
            if c.kind == "point":
                ax.plot(*base, "o", color="tab:red", ms=5)
            th = alpha - q.sigma * math.pi / 2
            d1, d2 = np.array([math.cos(th), math.sin(th)]), np.array([-math.sin(th), math.cos(th)])
            arrows.append((base, lam * (-q.mu * d1 + q.sigma * d2), "tab:red"))
    extent = max(float(np.ptp(line["x"])), float(np.ptp(line["y"])), 1.0)
    if forces:
        for k, F, e in ((0, sol.f0, sol.route.pull0), (-1, sol.fl, sol.route.pullL)):
            arrows.append((np.array([line["x"][k], line["y"][k]]), F * np.asarray(e), "k"))
        big = max(float(np.hypot(*f)) for _, f, _ in arrows)
        for base, f, col in arrows:
            tip = base + 0.15 * extent / big * f
            ax.annotate("", xy=tip, xytext=base, arrowprops=dict(arrowstyle="-|>", color=col, lw=1.3))
            pts.append(tip[None, :])
    for q in sol.route.pulleys:
        pts.append(np.asarray(q.center)[None, :] + np.array([[-q.d / 2, -q.d / 2], [q.d / 2, q.d / 2]]))
    _frame(ax, np.concatenate(pts), extent)
    ax.set_title(f"f0 = {sol.f0:.4g}, xi = {sol.xi:.4g}: fl/f0 = {sol.ratio:.6g} "
                 f"(string law exp(sum mu phi) = {sol.classic:.4g})\ncontacts: {', '.join(sol.kinds)}", fontsize=9)
    return ax


def load_directions(scene) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors ``e0, eL`` along which f0 pulls the end s = 0 and fl the end s = ell."""
    b = scene.tilt
    return np.array([-math.sin(b), -math.cos(b)]), np.array([math.sin(b), -math.cos(b)])


def _contact_mask(sol, s: np.ndarray) -> np.ndarray:
    if sol.regime == "arc":
        return (s >= sol.s_b - 1e-12) & (s <= sol.s_c + 1e-12)
    return np.zeros(s.shape, dtype=bool)


def plot_solution(sol, ax=None, forces: bool = True, p2: bool = False, color: str = "tab:blue"):
    """Draw the rod over the cylinder, to scale.

    Parameters
    ----------
    sol : Solution
    ax : Axes or (Axes, Axes), optional
        Where to draw the rod (and, with ``p2=True``, the contact force along the rod).
        New Axes of a new Figure by default.
    forces : bool, optional
        Draw the end loads along their load lines and the concentrated contact forces
        ``lambda2 (-mu d1 + d2)`` as arrows, their lengths proportional to the forces.
    p2 : bool, optional
        Also draw the distributed contact force ``p2(s)`` against the material arclength in a
        second Axes, with the concentrated forces as stems at their arclengths.
    color : str, optional
        Colour of the rod.

    Returns
    -------
    Axes, or (Axes, Axes) with ``p2=True``
        The rod's Axes (equal aspect, in units of the rod's thickness), and the p2 Axes.
    """
    if ax is None:
        ax = new_axes(1, 2, figsize=(10.5, 4.8), width_ratios=(1.3, 1.0)) if p2 else new_axes(figsize=(6.4, 6.4))
    ax_rod, ax_p2 = (ax[0], ax[1]) if p2 else (ax, None)
    prof, sc = sol.profile, sol.scene
    t = np.linspace(0.0, 2 * np.pi, 721)
    ax_rod.fill(sc.d / 2 * np.cos(t), sc.d / 2 * np.sin(t), color="0.85", zorder=0, label="cylinder")
    xi_, yi_, xo_, yo_ = _draw_rod(ax_rod, prof, color, label="centre line")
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
                        lw=0.6, ls="--")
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
    _frame(ax_rod, np.concatenate(pts + [np.array([[-sc.d / 2, -sc.d / 2], [sc.d / 2, sc.d / 2]])]), extent)
    geo = f"s_a = {sol.s_a:.4g}" if sol.regime == "point" else f"wrap = {math.degrees(sol.wrap):.4g} deg"
    ax_rod.set_title(f"f0 = {sol.f0:.4g}, d = {sc.d:.4g}, mu = {sc.mu:.4g}, phi = {math.degrees(sc.phi):.4g} deg: "
                     f"{sol.regime} contact\nfl/f0 = {sol.ratio:.6g}, {geo}", fontsize=9)
    if ax_p2 is not None:
        ax_p2.plot(prof.s, prof.p2, color="tab:red", lw=1.2, label="p2 (distributed)")
        for name, lam in sol.lambdas.items():
            s_j = sol.s_a if name == "a" else (sol.s_b if name == "b" else sol.s_c)
            ax_p2.plot([s_j, s_j], [0.0, lam], color="k", lw=1.5)
            ax_p2.plot([s_j], [lam], "kv", ms=5)
            ax_p2.annotate(f"lambda_{name} = {lam:.3g}", (s_j, lam), textcoords="offset points", xytext=(4, 4),
                           fontsize=7)
        ax_p2.set_xlabel("s / H (material arclength)")
        ax_p2.set_ylabel("contact force per unit length, p2 / (EA/H)")
        ax_p2.set_xlim(prof.s[0], prof.s[-1])
        ax_p2.set_title("contact force along the rod (stems: concentrated forces)", fontsize=9)
        return ax_rod, ax_p2
    return ax_rod


def plot_sweep(res, y: str = "ratio", ax=None, classic: bool = True):
    """One column of a sweep against the swept parameter, with f0* and the classic capstan law.

    Parameters
    ----------
    res : SweepResult
    y : str, optional
        A column of the sweep's table (:data:`capstan_ocp.sweeps.COLUMNS`): ``"ratio"`` (fl/f0,
        the default), ``"wrap"`` (drawn in degrees), ``"s_b"``, ``"lambda_c"``, ...
    ax : Axes, optional
    classic : bool, optional
        With ``y="ratio"``, the classic capstan law ``exp(mu phi)`` of each point, dotted.

    Returns
    -------
    Axes
    """
    from .scene import SCALARS
    from .sweeps import COLUMNS

    if y not in COLUMNS or y in ("status", "regime", "reason"):
        raise ValueError(f"y must be a numeric column of the sweep table ({', '.join(COLUMNS[:16])}, ...), got {y!r}")
    ax = new_axes() if ax is None else ax
    rows = res.rows()
    x = res.column(res.vary, rows)
    vals = res.column(y, rows)
    if res.vary == "phi":
        x = np.degrees(x)
    if y == "wrap":
        vals = np.degrees(vals)
    plot = ax.semilogx if res.vary == "f0" else ax.plot
    regime = res.column("regime", rows)
    for kind, style in (("point", "-"), ("arc", "-")):
        part = np.where(regime == kind, vals, np.nan)
        if np.isfinite(part).any():
            plot(x, part, style, color="tab:blue" if kind == "point" else "tab:green", lw=1.5, label=f"{kind} contact")
    if y == "ratio" and classic:
        plot(x, res.column("classic", rows), ":", color="k", lw=1, label="classic capstan exp(mu phi)")
    star = res.f0_star if res.vary == "f0" else None
    if star:
        ax.axvline(star, color="tab:red", ls="--", lw=1, label=f"f0* = {star:.4g}")
    ax.set_xlabel(res.vary + (" (deg)" if res.vary == "phi" else ""))
    ax.set_ylabel({"ratio": "fl / f0", "wrap": "wrap (deg)"}.get(y, y))
    sc = res.scene
    fixed = {k: getattr(sc, k) for k in SCALARS if k not in (res.vary, "phi")}
    ax.set_title(", ".join(f"{k} = {v:.4g}" for k, v in fixed.items())
                 + ("" if res.vary == "phi" else f", phi = {math.degrees(sc.phi):.4g} deg"), fontsize=9)
    ax.legend(fontsize=8)
    return ax
