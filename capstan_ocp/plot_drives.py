"""Pictures of a belt drive: the drive to scale, in the string limit (:func:`plot_drive`) and with
bending (:func:`plot_bending_drive`), and the creep curve of a torque sweep (:func:`plot_drive_sweep`).

The drive is drawn from its :class:`capstan_ocp.DriveSolution`: each pulley a circle of its
diameter, the belt's centre line on the contact radius ``R_i = (1 + d_i) / 2`` (thicknesses H),
every span a straight tangent with its tension, and on every pulley the adhesion arc (from the
touch-down point) and the slip arc (up to the lift-off point) in two colours (docs/drives.md,
(2)). The shaft loads, the belt's force on each pulley (7), are arrows from the centres.
No function here imports the drive modules: they read the solution's fields.
"""
from __future__ import annotations

import math

import numpy as np

from .plot_parts import frame, new_axes

__all__ = ["plot_drive", "plot_drive_sweep", "plot_drive_column", "plot_bending_drive", "ADHESION", "SLIP"]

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
        Label each pulley (its index and role, torque, slip arc and shaft load) and each span's
        tension (EA). The labels are placed by the route picture's rule
        (:class:`capstan_ocp.label_placer.Placer`), at every draw: where a label's box meets no
        other label, tick label, pulley, span or arrow; a pulley's label falls back to its index
        where its long form finds no room near it.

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
    centres = np.array([p.center for p in loop.pulleys], dtype=float)
    extent = float(np.ptp(centres, axis=0).max() + 2 * R.max())
    pts, P, Q = [], [], []          # every drawn point; the segments labels must not meet
    heads = []                      # arrowheads: (point, direction), crossed out below at their size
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
    tangents = loop.tangents
    for j in range(n):
        a, b = loop.liftoff[j], loop.touchdown[(j + 1) % n]
        ax.plot([a[0], b[0]], [a[1], b[1]], color="k", lw=1.2, zorder=2)
        mid = 0.5 * (a + b)
        t = tangents[j]
        ax.annotate("", mid + 0.02 * extent * t, mid - 0.02 * extent * t,
                    arrowprops=dict(arrowstyle="-|>", color="k", lw=1.0, mutation_scale=12), zorder=4)
        pts.append(np.vstack([a, b]))
        P.append(a)
        Q.append(b)
        heads.append((mid + 0.02 * extent * t, t))
    title = f"belt drive, string limit: driver torque {sol.driver_torque:.4g} EA H"
    if sol.max_torque is not None:
        title += f", max {sol.max_torque:.4g} (pulley {sol.slips_first} slips first)"
    F = np.asarray(sol.shaft_loads)
    if arrows:
        big = float(np.hypot(F[:, 0], F[:, 1]).max())
        scale = 0.25 * extent / big if big > 0 else 0.0
        for p, f in zip(loop.pulleys, F):
            if np.hypot(*f) > 0:
                tip = np.array(p.center) + scale * f
                ax.annotate("", tip, p.center,
                            arrowprops=dict(arrowstyle="-|>", color="tab:green", lw=1.6, mutation_scale=14), zorder=5)
                pts.append(np.array([p.center, tip]))
                P.append(np.array(p.center, dtype=float))
                Q.append(tip)
                heads.append((tip, f / np.hypot(*f)))
        ax.plot([], [], color="tab:green", lw=1.6, label="shaft load (belt's force on the pulley)")
        title += f"\ngreen arrows: the shaft loads, the belt's force on each pulley, 1 EA = {scale:.3g} H"
    ax.set_title(title, fontsize=9)
    pts = np.vstack(pts)
    # Room for the labels around the drive: about three lines of text (0.5 in).
    per_in = _per_inch(ax, pts, extent)
    room = (0.5 if labels else 0.0) * per_in
    frame(ax, np.vstack([pts, pts.min(axis=0) - room, pts.max(axis=0) + room]), extent)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.17), ncols=3, fontsize=7, frameon=False)
    if labels:
        # Each arrowhead as a cross of its size (about 6 points), so that no label covers it.
        size = 6.0 / 72.0 * per_in
        for tip, t in heads:
            normal = np.array([-t[1], t[0]])
            for e in (t, normal):
                P.append(tip - size * e)
                Q.append(tip + size * e)
        texts, anchors, radii = [], [], []
        for i, (p, c) in enumerate(zip(loop.pulleys, sol.contacts)):
            role = "driver" if i == drive.driver else ("idler" if c.torque == 0 else "load")
            full = (f"{i}: {role}\nQ = {c.torque:.3g} EA H" + (f"\nslip {c.slip:.3g} of {c.wrap:.3g} rad"
                                                                  if c.slip > 0 else "")
                    + (f"\n|F| = {np.hypot(*F[i]):.3g} EA" if arrows else ""))
            texts.append((full, str(i)))
            anchors.append(p.center)
            radii.append(R[i] + 0.5)  # (the belt on the contact radius, half a thickness out)
        for j, s in enumerate(sol.spans):
            texts.append((f"T{j} = {s.tension:.4e}",))
            anchors.append(0.5 * (loop.liftoff[j] + loop.touchdown[(j + 1) % n]))
            radii.append(0.0)
        _place_labels(ax, texts, anchors, radii, P, Q, centres.mean(axis=0))
    return ax


def _per_inch(ax, pts: np.ndarray, extent: float) -> float:
    """Data units per inch at the Axes' present size, for the points ``pts`` (equal aspect: the longer
    side sets the scale), as the route picture measures the room for its labels."""
    fig = ax.get_figure(root=True)
    box = ax.get_position()
    pad = 0.04 * extent + 1.0
    return max((np.ptp(pts[:, 0]) + 2 * pad) / (box.width * fig.get_figwidth()),
               (np.ptp(pts[:, 1]) + 2 * pad) / (box.height * fig.get_figheight()))


def _place_labels(ax, texts, anchors, radii, P, Q, centre) -> None:
    """One annotation per text (its long form first, its fallbacks after), placed at every draw by
    :class:`capstan_ocp.label_placer.Placer` clear of each other and of the segments ``P[k]-Q[k]``."""
    from .label_placer import Placer

    placed = []
    for text, anchor in zip(texts, anchors):
        lab = ax.annotate(text[0], anchor, xytext=(0.0, 0.0), textcoords="offset points", ha="center",
                          va="center", fontsize=7, zorder=6, annotation_clip=False,
                          color="k", arrowprops=dict(arrowstyle="-", color="0.45", lw=0.6, shrinkA=1.0),
                          bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none", alpha=0.85))
        lab.set_in_layout(False)
        placed.append(lab)
    placer = Placer(ax, placed, anchors, radii, texts, (np.array(P), np.array(Q)), centre)
    ax.add_artist(placer.artist)


def plot_drive_sweep(res, axes=None, string=None):
    """The creep curve of a torque sweep: creep and slip arcs against the driver's torque.

    Parameters
    ----------
    res : DriveSweep
        A sweep of the load torques (:func:`capstan_ocp.sweep_drive`, or with bending
        :func:`capstan_ocp.sweep_drive_bending`).
    axes : pair of matplotlib Axes, optional
        Where to draw the creep and the slip arcs (default: a new Figure's two panels, one x axis).
    string : DriveSweep, optional
        Creep theory's sweep of the same drive, drawn beside ``res`` in the same colours, thin and
        dashed, its gross-slip torque dotted (for a sweep with bending).

    Returns
    -------
    (Axes, Axes)
        Top: each driven pulley's creep ``1 - omega_k R_k / (omega_d R_d)`` in percent. Bottom:
        each pulley's slip arc, rad, with its wrap (dotted): gross slip comes when the first slip
        arc reaches its wrap (with bending, when the first adhesion arc is gone). The gross-slip
        torque :attr:`DriveSweep.max_torque` is the dashed vertical line in both.
    """
    if axes is None:
        axes = new_axes(2, 1, figsize=(6.4, 6.0), sharex=True)
    top, bottom = axes
    x = res.driver_torque
    n = res.slip.shape[1]
    colors = [f"C{i}" for i in range(n)]
    xi = getattr(res.solutions[0], "xi", None) if res.solutions else None
    for i in range(n):
        if i != res.drive.driver:
            top.plot(x, 100 * res.creep[:, i], "-", color=colors[i], label=f"pulley {i}")
            if string is not None:
                top.plot(string.driver_torque, 100 * string.creep[:, i], "--", color=colors[i], lw=1,
                         label=f"pulley {i}, creep theory")
        if np.any(res.slip[:, i] > 0):
            wide = i == res.drive.driver  # (drawn under the others: a load's slip arc may equal the driver's)
            bottom.plot(x, res.slip[:, i], "-", color=colors[i], lw=4.0 if wide else 1.5, alpha=0.6 if wide else 1.0,
                        label=f"pulley {i}" + (" (driver)" if wide else ""), zorder=1 if wide else 2)
            bottom.axhline(res.wraps[i], ls=":", color=colors[i], lw=1)
        if string is not None and np.any(string.slip[:, i] > 0):
            bottom.plot(string.driver_torque, string.slip[:, i], "--", color=colors[i], lw=1, zorder=3,
                        label=f"pulley {i}, creep theory")
    for ax in (top, bottom):
        if res.max_torque is not None:
            ax.axvline(res.max_torque, ls="--", color="k", lw=1,
                       label=f"gross slip, {res.max_torque:.4g} EA H" if ax is top else None)
        if string is not None and string.max_torque is not None:
            ax.axvline(string.max_torque, ls=":", color="k", lw=1,
                       label=f"creep theory's, {string.max_torque:.4g}" if ax is top else None)
        ax.legend(fontsize=7 if string is not None else 8)
    top.set_ylabel("creep, %")
    top.set_title("creep theory: speed loss and slip arcs against the driver torque" if xi is None else
                  f"with bending (xi = {xi:.4g}): speed loss and slip arcs against the driver torque"
                  + (", creep theory dashed" if string is not None else ""), fontsize=9)
    bottom.set_ylabel("slip arc, rad (dotted: the wrap)")
    bottom.set_xlabel("driver torque / (EA H)")
    return top, bottom


def plot_drive_column(res, y: str, ax=None):
    """One numeric column of a drive sweep's table against the driver's torque, gross slip dashed.

    Parameters
    ----------
    res : DriveSweep
    y : str
        A numeric column of ``res.columns`` (``"T1"``, ``"creep1"``, ``"shaft_x0"``, ...).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes

    Raises
    ------
    ValueError
        If ``y`` is not a numeric column of the table.
    """
    name = y if y in res.columns else None
    if name is None or name in res.text_columns:
        numeric = [c for c in res.columns if c not in res.text_columns]
        raise ValueError(f"y must be a numeric column of the drive sweep's table ({', '.join(numeric[:12])}, ...), "
                         f"got {y!r}")
    ax = new_axes(figsize=(6.4, 4.0)) if ax is None else ax
    rows = res.rows()
    ax.plot(res.column("driver_torque", rows), res.column(name, rows), "-o", ms=2.5, lw=1.5, label=name)
    if res.max_torque is not None:
        ax.axvline(res.max_torque, ls="--", color="k", lw=1, label=f"gross slip, {res.max_torque:.4g} EA H")
    ax.legend(fontsize=8)
    ax.set_xlabel("driver torque / (EA H)")
    ax.set_ylabel(name)
    return ax


def plot_bending_drive(sol, ax=None, string: bool = True, labels: bool = True):
    """Draw a drive with bending to scale: pulleys, the elastica spans, each contact's arcs coloured.

    Parameters
    ----------
    sol : BendingDriveSolution
        A drive solved with bending (:func:`capstan_ocp.solve_drive`).
    ax : matplotlib Axes, optional
        Where to draw (default: a new Figure's).
    string : bool, optional
        Also draw creep theory's spans (the string's tangents) dashed, over the belt, to show the
        contacts' shrinkage.
    labels : bool, optional
        Label each pulley (its index and role, torque, slip arc of its contact, and creep theory's
        beside it) and each span's tension, placed as :func:`plot_drive` places its labels.

    Returns
    -------
    matplotlib Axes
        Lengths in thicknesses H, equal aspect: each pulley a circle of diameter d, the belt's
        centre line (on the contact radius R in contact), the adhesion arc from the touch-down in
        :data:`capstan_ocp.plot_drives.ADHESION`, the slip arc to the lift-off in ``SLIP``.
    """
    from matplotlib.patches import Circle

    if ax is None:
        ax = new_axes(figsize=(8.0, 5.6))
    drive, pts = sol.drive, []
    P, Q = [], []  # the segments that labels must not meet
    for p in drive.pulleys:
        ax.add_patch(Circle(p.center, p.d / 2, fill=False, color="0.4", lw=1))
        pts += [np.asarray(p.center) + p.d / 2 * np.array(v) for v in ((1, 0), (-1, 0), (0, 1), (0, -1))]
    if string:
        loop = drive.loop
        for j in range(len(drive.pulleys)):
            a, b = loop.liftoff[j], loop.touchdown[(j + 1) % len(drive.pulleys)]
            # (on top of the belt, which lies within a few thicknesses of it: drawn under, it is hidden)
            ax.plot([a[0], b[0]], [a[1], b[1]], "--", color="tab:orange", lw=0.9, zorder=4)
    for j in range(len(sol.spans)):
        x, y = sol.profile[f"x{j}"], sol.profile[f"y{j}"]
        ax.plot(x, y, "-", color="k", lw=1.2)
        pts += list(np.column_stack([x, y]))
        k = np.unique(np.linspace(0, x.size - 1, 17).astype(int))
        P += list(np.column_stack([x[k[:-1]], y[k[:-1]]]))
        Q += list(np.column_stack([x[k[1:]], y[k[1:]]]))
    for c in sol.contacts:
        p = drive.pulleys[c.pulley]
        for start, angle, color in ((c.touchdown, c.adhesion, ADHESION),
                                    (c.touchdown - p.sigma * c.adhesion, c.slip, SLIP)):
            if angle > 0:
                a = start - p.sigma * np.linspace(0.0, angle, max(2, int(64 * angle)))
                ax.plot(p.center[0] + p.R * np.cos(a), p.center[1] + p.R * np.sin(a), "-", color=color, lw=3)
    pts = np.array(pts)
    extent = float(np.ptp(pts, axis=0).max())
    room = 0.5 * _per_inch(ax, pts, extent) if labels else 0.0  # (three lines of text)
    frame(ax, np.vstack([pts, pts.min(axis=0) - room, pts.max(axis=0) + room]), extent)
    ax.set_title(f"belt drive with bending, xi = {sol.xi:.4g}: adhesion (blue) and slip (red) arcs"
                 + ("; dashed: the string's spans" if string else ""), fontsize=9)
    if labels:
        s0 = sol.string
        texts, anchors, radii = [], [], []
        for i, (p, c) in enumerate(zip(drive.pulleys, sol.contacts)):
            role = "driver" if i == drive.driver else ("idler" if c.torque == 0 else "load")
            arcs = ("point contact" if c.wrap == 0 else f"slip {c.slip:.3g} of {c.wrap:.3g} rad")
            full = (f"{i}: {role}\nQ = {c.torque:.3g} EA H\n{arcs}"
                    + ("" if s0 is None else f"\n(string: {s0.contacts[i].slip:.3g} of {s0.contacts[i].wrap:.3g})"))
            texts.append((full, f"{i}: {arcs}", str(i)))
            anchors.append(p.center)
            radii.append(p.R + 0.5)
        for j, s in enumerate(sol.spans):
            x, y = sol.profile[f"x{j}"], sol.profile[f"y{j}"]
            texts.append((f"T{j} = {s.tension:.4e}",))
            anchors.append(np.array([x[x.size // 2], y[y.size // 2]]))
            radii.append(0.0)
        centres = np.array([p.center for p in drive.pulleys], dtype=float)
        _place_labels(ax, texts, anchors, radii, P, Q, centres.mean(axis=0))
    return ax
