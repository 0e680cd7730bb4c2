"""Pictures of a belt drive in the string limit: the drive to scale (:func:`plot_drive`), and the
creep curve of a torque sweep (:func:`plot_drive_sweep`).

The drive is drawn from its :class:`capstan_ocp.DriveSolution`: each pulley a circle of its
diameter, the belt's centre line on the contact radius ``R_i = (1 + d_i) / 2`` (thicknesses H),
every span a straight tangent with its tension, and on every pulley the adhesion arc (from the
touch-down point) and the slip arc (up to the lift-off point) in two colours (docs/drives.md,
(2)). The shaft loads, the belt's force on each pulley (7), are arrows from the centres.
Neither function imports the drive modules: they read the solution's fields.
"""
from __future__ import annotations

import math

import numpy as np

from .plot_parts import frame, new_axes

__all__ = ["plot_drive", "plot_drive_sweep", "ADHESION", "SLIP"]

#: The colours of the two arcs on a pulley.
ADHESION, SLIP = "tab:blue", "tab:red"


def _arc_points(center, start, sigma: float, angle: float, R: float, n: int) -> np.ndarray:
    """``n`` points of the circle of radius R about ``center``, from the point ``start`` through
    ``angle`` rad, clockwise on a right-hand pulley (``sigma = +1``) and counter-clockwise on a left one."""
    c = np.asarray(center, dtype=float)
    a0 = math.atan2(start[1] - c[1], start[0] - c[0])
    a = a0 - sigma * np.linspace(0.0, angle, n)
    return c + R * np.column_stack([np.cos(a), np.sin(a)])


def plot_drive(sol, ax=None, arrows: bool = True, labels: bool = True):
    """Draw a belt drive to scale: pulleys, spans, each pulley's adhesion and slip arcs, the loads.

    Parameters
    ----------
    sol : DriveSolution
        A solved drive (:func:`capstan_ocp.string_drive`).
    ax : matplotlib Axes, optional
        Where to draw (default: a new Figure's, :func:`capstan_ocp.plot_parts.new_axes`).
    arrows : bool, optional
        Draw the shaft loads ``F_i = T_out,i t_i - T_in,i t_{i-1}`` (docs/drives.md, (7)) as arrows
        from the centres, all to one scale, given in the title.
    labels : bool, optional
        Label each span's tension (EA) and each pulley's torque and slip arc.

    Returns
    -------
    matplotlib Axes
        Lengths in thicknesses H, equal aspect. The direction of travel is marked by an
        arrowhead at the middle of each span.
    """
    from matplotlib.patches import Circle

    if ax is None:
        ax = new_axes(figsize=(8.0, 5.6))
    loop, drive = sol.loop, sol.drive
    n = len(loop.pulleys)
    R = loop.radii
    extent = float(np.ptp(np.vstack([np.array(p.center) for p in loop.pulleys]), axis=0).max() + 2 * R.max())
    pts = []
    for i, (p, c) in enumerate(zip(loop.pulleys, sol.contacts)):
        ax.add_patch(Circle(p.center, 0.5 * p.d, facecolor="0.9", edgecolor="0.4", lw=0.8, zorder=1))
        ax.plot(*p.center, "+", color="0.3", ms=6, zorder=2)
        steps = max(8, int(60 * max(c.adhesion, c.slip) / math.pi) + 2)
        adh = _arc_points(p.center, loop.touchdown[i], p.sigma, c.adhesion, R[i], steps)
        ax.plot(adh[:, 0], adh[:, 1], color=ADHESION, lw=2.6, solid_capstyle="butt", zorder=3,
                label="adhesion arc" if i == 0 else None)
        if c.slip > 0:
            slip = _arc_points(p.center, adh[-1], p.sigma, c.slip, R[i], steps)
            ax.plot(slip[:, 0], slip[:, 1], color=SLIP, lw=2.6, solid_capstyle="butt", zorder=3,
                    label="slip arc" if not any(q.slip > 0 for q in sol.contacts[:i]) else None)
            pts.append(slip)
        pts.append(adh)
        pts.append(np.array(p.center) + 0.5 * p.d * np.array([[1, 1], [-1, -1], [1, -1], [-1, 1]]))
        if labels:
            role = "driver" if i == drive.driver else ("idler" if c.torque == 0 else "load")
            text = f"{i}: {role}\nQ = {c.torque:.3g} EA H" + (f"\nslip {c.slip:.3g} of {c.wrap:.3g} rad"
                                                               if c.slip > 0 else "")
            ax.annotate(text, p.center, textcoords="offset points", xytext=(0, 5), ha="center", va="bottom",
                        fontsize=7, zorder=6)
    tangents = loop.tangents
    turn = 1.0 if sum(p.sigma * b for p, b in zip(loop.pulleys, loop.wraps)) >= 0 else -1.0  # clockwise: +1
    for j, s in enumerate(sol.spans):
        a, b = loop.liftoff[j], loop.touchdown[(j + 1) % n]
        ax.plot([a[0], b[0]], [a[1], b[1]], color="k", lw=1.2, zorder=2)
        mid = 0.5 * (a + b)
        t = tangents[j]
        ax.annotate("", mid + 0.02 * extent * t, mid - 0.02 * extent * t,
                    arrowprops=dict(arrowstyle="-|>", color="k", lw=1.0, mutation_scale=12), zorder=4)
        if labels:
            normal = turn * np.array([-t[1], t[0]])  # outside the loop: its left on a clockwise loop
            ax.annotate(f"T = {s.tension:.4e}", mid, textcoords="offset points", xytext=tuple(10 * normal),
                        ha="center", va="center", fontsize=7, zorder=6,
                        rotation=math.degrees(math.atan(t[1] / t[0])) if abs(t[0]) > 0.2 else 0.0,
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
        pts.append(np.vstack([a, b]))
    title = f"belt drive, string limit: driver torque {sol.driver_torque:.4g} EA H"
    if sol.max_torque is not None:
        title += f", max {sol.max_torque:.4g} (pulley {sol.slips_first} slips first)"
    if arrows:
        F = np.asarray(sol.shaft_loads)
        big = float(np.hypot(F[:, 0], F[:, 1]).max())
        scale = 0.25 * extent / big if big > 0 else 0.0
        for p, f in zip(loop.pulleys, F):
            if np.hypot(*f) > 0:
                ax.annotate("", np.array(p.center) + scale * f, p.center,
                            arrowprops=dict(arrowstyle="-|>", color="tab:green", lw=1.6, mutation_scale=14), zorder=5)
                tip = np.array(p.center) + scale * f
                ax.annotate(f"|F| = {np.hypot(*f):.3g} EA", p.center, textcoords="offset points", xytext=(0, -6),
                            ha="center", va="top", fontsize=7, color="tab:green", zorder=6)
                pts.append(np.array([p.center, tip]))
        ax.plot([], [], color="tab:green", lw=1.6, label="shaft load (belt's force on the pulley)")
        title += f"\ngreen arrows: the shaft loads, the belt's force on each pulley, 1 EA = {scale:.3g} H"
    ax.set_title(title, fontsize=9)
    frame(ax, np.vstack(pts), extent)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.17), ncols=3, fontsize=7, frameon=False)
    return ax


def plot_drive_sweep(res, axes=None):
    """The creep curve of a torque sweep: creep and slip arcs against the driver's torque.

    Parameters
    ----------
    res : DriveSweep
        A sweep of the load torques (:func:`capstan_ocp.sweep_drive`).
    axes : pair of matplotlib Axes, optional
        Where to draw the creep and the slip arcs (default: a new Figure's two panels, one x axis).

    Returns
    -------
    (Axes, Axes)
        Top: each driven pulley's creep ``1 - omega_k R_k / (omega_d R_d)`` in percent. Bottom:
        each pulley's slip arc, rad, with its wrap (dotted): gross slip comes when the first slip
        arc reaches its wrap. The gross-slip torque :attr:`DriveSweep.max_torque` is the dashed
        vertical line in both.
    """
    if axes is None:
        axes = new_axes(2, 1, figsize=(6.4, 6.0), sharex=True)
    top, bottom = axes
    x = res.driver_torque
    n = res.slip.shape[1]
    colors = [f"C{i}" for i in range(n)]
    for i in range(n):
        if i != res.drive.driver:
            top.plot(x, 100 * res.creep[:, i], "-", color=colors[i], label=f"pulley {i}")
        if np.any(res.slip[:, i] > 0):
            wide = i == res.drive.driver  # (drawn under the others: a load's slip arc may equal the driver's)
            bottom.plot(x, res.slip[:, i], "-", color=colors[i], lw=4.0 if wide else 1.5, alpha=0.6 if wide else 1.0,
                        label=f"pulley {i}" + (" (driver)" if wide else ""), zorder=1 if wide else 2)
            bottom.axhline(res.wraps[i], ls=":", color=colors[i], lw=1)
    for ax in (top, bottom):
        if res.max_torque is not None:
            ax.axvline(res.max_torque, ls="--", color="k", lw=1,
                       label=f"gross slip, {res.max_torque:.4g} EA H" if ax is top else None)
        ax.legend(fontsize=8)
    top.set_ylabel("creep, %")
    top.set_title("creep theory: speed loss and slip arcs against the driver torque", fontsize=9)
    bottom.set_ylabel("slip arc, rad (dotted: the wrap)")
    bottom.set_xlabel("driver torque / (EA H)")
    return top, bottom
