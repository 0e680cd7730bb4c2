"""The rod drawn on the cylinder: shape, contact, and forces, for a few loads (d = 5, mu = 0.35)."""
from __future__ import annotations

import numpy as np

import capstan_ocp as co
from problems._plot import save, subplots

LOADS = (5e-4, 2e-3, 2e-2, 0.2)


def draw(ax, sol: co.Solution, arrow_scale: float) -> None:
    """Rod faces (thickness 1), centre line, contact, end loads and concentrated forces."""
    p, sc = sol.profile, sol.scene
    t = np.linspace(0, 2 * np.pi, 400)
    ax.fill(sc.d / 2 * np.cos(t), sc.d / 2 * np.sin(t), color="0.85", zorder=0)
    nx, ny = -np.sin(p.theta), np.cos(p.theta)  # d2
    for side in (-0.5, 0.5):
        ax.plot(p.x + side * nx, p.y + side * ny, color="tab:blue", lw=0.8)
    ax.plot(p.x, p.y, color="tab:blue", lw=0.5, ls=":")
    on = p.p2 > 0
    ax.plot(p.x[on], p.y[on], color="tab:red", lw=3, solid_capstyle="butt", label="contact arc")
    # End loads along their pull lines e0 = (-sin b, -cos b), eL = (sin b, -cos b), and the
    # concentrated contact forces.
    b = sc.tilt
    tips = []
    for (x, y), F, (ex, ey) in (((p.x[0], p.y[0]), sol.f0, (-np.sin(b), -np.cos(b))),
                                ((p.x[-1], p.y[-1]), sol.fl, (np.sin(b), -np.cos(b)))):
        tips.append((x + arrow_scale * F * ex, y + arrow_scale * F * ey))
        ax.annotate("", xy=tips[-1], xytext=(x, y), arrowprops=dict(arrowstyle="-|>", color="k", lw=1.2))
    for name, lam in sol.lambdas.items():
        alpha = sol.alpha[name]
        th = alpha - np.pi / 2
        mu = sc.mu
        vec = lam * (-mu * np.array([np.cos(th), np.sin(th)]) + np.array([-np.sin(th), np.cos(th)]))
        base = (sc.d / 2) * np.array([np.cos(alpha), np.sin(alpha)])
        tip = base + arrow_scale * vec
        ax.annotate("", xy=tip, xytext=base, arrowprops=dict(arrowstyle="-|>", color="tab:red", lw=1.5))
    ax.set_aspect("equal")
    xs = np.concatenate([p.x, [t[0] for t in tips], [-sc.R, sc.R]])
    ys = np.concatenate([p.y, [t[1] for t in tips], [sc.R + 0.8 * arrow_scale * max(sol.lambdas.values())]])
    ax.set_xlim(xs.min() - 2, xs.max() + 2)
    ax.set_ylim(ys.min() - 1, ys.max() + 1)
    geo = f"s_a = {sol.s_a:.2f}" if sol.regime == "point" else f"wrap = {np.degrees(sol.wrap):.1f} deg"
    ax.set_title(f"f0 = {sol.f0:g}: {sol.regime} contact\nfl/f0 = {sol.ratio:.3f}, {geo}", fontsize=9)
    ax.axis("off")


def main(out_dir="figures", quick: bool = False):
    loads = LOADS[1:3] if quick else LOADS
    fig, axes = subplots(1, len(loads), figsize=(2.9 * len(loads), 6.2))
    for ax, f0 in zip(np.atleast_1d(axes), loads):
        sol = co.solve(f0, 5.0, 0.35)
        draw(ax, sol, arrow_scale=5.0 / (sol.fl + sol.f0))
    fig.suptitle("Rod (thickness 1) on a cylinder, d = 5, mu = 0.35, xi = 1/12, ell = 40\n"
                 "black arrows: end loads f0 (left), fl (right); red: contact arc and concentrated forces",
                 fontsize=10)
    return save(fig, out_dir, "rod_on_cylinder.png")


if __name__ == "__main__":
    print(main())
