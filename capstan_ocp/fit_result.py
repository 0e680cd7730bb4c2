"""The result of a friction fit (:class:`FitResult`, :func:`capstan_ocp.fit.fit_friction`'s answer),
its refusal (:class:`FitError`) and its picture (:func:`plot_fit`)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .display import html_table
from .errors import CapstanError
from .scene import Scene
from .sweeps import sweep

__all__ = ["FitError", "FitResult", "plot_fit"]


class FitError(CapstanError):
    """The data cannot be fitted by the model (e.g. no mu >= 0 reproduces a ratio), with one line of reason."""


@dataclass
class FitResult:
    """A fit of mu (and xi) to measured loads.

    Attributes
    ----------
    mu, se : float
        Fitted friction coefficient and its standard error (Gauss-Newton).
    xi, se_xi : float, float or None
        Bending stiffness (fitted when ``fit_xi``, else the given value) and
        its standard error (None when not fitted).
    cov : ndarray, shape (p, p)
        Covariance of the fitted parameters (mu, then xi).
    f0, fl, fl_model : ndarray, shape (n,)
        Loads, measured and fitted driving forces (units of EA).
    residuals : ndarray, shape (n,)
        ``log(fl_model / fl)``.
    regimes : list of str
        Each load's contact regime at the optimum (``"point"`` or ``"arc"``).
    mu_classic : ndarray, shape (n,)
        The classic estimate of mu from each load, ``ln(fl/f0) / phi`` (what an ideal
        filament would need). ``classic`` is, as in every result, the classic capstan
        ratio ``exp(mu phi)``, here at the fitted mu.
    f0_star : float
        The transition force at the fitted parameters.
    status : str
        IPOPT's return status of the last round (``Search_Direction_Becomes_Too_Small`` only
        where the last iterate's KKT errors are at their rounding floor, :func:`capstan_ocp.fit._at_the_floor`).
    iterations, rounds : int
        IPOPT iterations of the last round, and rounds run (one more per regime change).
    scene : Scene
        The fitted scene at the first load.
    """

    mu: float
    se: float
    xi: float
    se_xi: float | None
    cov: np.ndarray
    f0: np.ndarray
    fl: np.ndarray
    fl_model: np.ndarray
    residuals: np.ndarray
    regimes: list
    mu_classic: np.ndarray
    f0_star: float
    status: str
    iterations: int
    rounds: int
    scene: Scene
    stats: dict = field(default_factory=dict)
    force_unit: float = 1.0
    force_label: str = "EA"

    @property
    def classic(self) -> float:
        """The classic capstan ratio ``exp(mu phi)`` at the fitted mu (as ``Solution.classic``)."""
        return math.exp(self.mu * self.scene.phi)

    def plot(self, ax=None, path=None, n: int = 80):
        """The data, the fitted model and the classic law, fl/f0 against f0 (:func:`plot_fit`); returns the Axes."""
        return plot_fit(self, path=path, ax=ax, n=n)

    @property
    def _status_text(self) -> str:
        if self.status == "Search_Direction_Becomes_Too_Small":  # accepted only at the floors (_at_the_floor)
            return f"{self.status} at the KKT error's rounding floor"
        return self.status

    def _summary_rows(self) -> list[tuple[str, str]]:
        sc = self.scene
        rows = [("loads", f"{len(self.f0)}: " + ", ".join(f"{k} {self.regimes.count(k)}" for k in ("point", "arc")
                                                          if k in self.regimes)),
                ("mu", f"{self.mu:.8g} +- {self.se:.2g} (classic estimate, median: {np.median(self.mu_classic):.4g})")]
        if self.se_xi is not None:
            rows.append(("xi", f"{self.xi:.8g} +- {self.se_xi:.2g}"))
        rows += [("scene", f"d={sc.d:g}, xi={sc.xi:.6g}, ell={sc.ell:g}, phi={math.degrees(sc.phi):.6g} deg"
                           + (", extensible" if sc.extensible else "")),
                 ("f0*", f"{self.f0_star:.6g} at the fit"),
                 ("residuals", f"rms {np.sqrt(np.mean(self.residuals ** 2)):.3g}, largest {np.max(np.abs(self.residuals)):.3g}"),
                 ("IPOPT", f"{self._status_text}, {self.iterations} iterations, {self.rounds} round(s)")]
        return rows

    def __repr__(self) -> str:
        return "\n".join(["FitResult (.summary() for every load, .plot())"]
                         + [f"  {k:<9s} {v}" for k, v in self._summary_rows()])

    def _repr_html_(self) -> str:
        u = self.force_unit
        body = [(f"{f * u:.6g}", f"{g * u:.6g}", r, f"{res:+.3e}", f"{c:.4g}") for f, g, r, res, c in
                zip(self.f0[:10], self.fl[:10], self.regimes[:10], self.residuals[:10], self.mu_classic[:10])]
        if len(self.f0) > 10:
            body.append(("...",) * 5)
        lab = self.force_label
        return html_table("capstan_ocp FitResult", self._summary_rows(),
                          header=(f"f0 ({lab})", f"fl ({lab})", "regime", "residual", "mu classic"), body=body)

    def summary(self) -> str:
        sc = self.scene
        lines = [f"fit of {len(self.f0)} loads: d={sc.d:g} xi={sc.xi:.6g} ell={sc.ell:g} phi={sc.phi:.6g}"
                 f"{' (extensible)' if sc.extensible else ''}",
                 f"  mu = {self.mu:.8g} +- {self.se:.2g}   (classic ln(fl/f0)/phi: median {np.median(self.mu_classic):.4g})"]
        if self.se_xi is not None:
            lines.append(f"  xi = {self.xi:.8g} +- {self.se_xi:.2g}")
        lines.append(f"  f0* = {self.f0_star:.6g} at the fit; IPOPT {self._status_text} ({self.iterations} iterations, "
                     f"{self.rounds} round{'s' if self.rounds > 1 else ''})")
        u, lab = self.force_unit, self.force_label
        lines.append(f"  {'f0 (' + lab + ')':<12s} {'fl (' + lab + ')':<12s} regime  residual     mu classic")
        for f, g, r, res, c in zip(self.f0, self.fl, self.regimes, self.residuals, self.mu_classic):
            lines.append(f"  {f * u:<12.6g} {g * u:<12.6g} {r:<7s} {res:+.3e}  {c:.4g}")
        return "\n".join(lines)

    def as_dict(self) -> dict:
        """Scalars and per-load columns, for JSON."""
        u = self.force_unit
        return {"mu": self.mu, "se": self.se, "xi": self.xi, "se_xi": self.se_xi, "f0_star": self.f0_star,
                "status": self.status, "rounds": self.rounds, "force_unit": self.force_label,
                "f0": list(self.f0 * u), "fl": list(self.fl * u), "fl_model": list(self.fl_model * u),
                "residuals": list(self.residuals), "regimes": self.regimes, "mu_classic": list(self.mu_classic), "classic": self.classic}


def plot_fit(res: FitResult, path=None, ax=None, n: int = 80):
    """The data, the fitted model and the classic law: fl/f0 against f0 (one PNG if ``path``).

    The model curve is a sweep at the fitted parameters over the data's loads;
    the classic capstan law appears twice, with the fitted mu and with the mu
    it would give from the data itself (the median of ``ln(fl/f0)/phi``). The x axis is in
    units of EA (``f0 / EA``), or in newtons for a fit in SI units (``f0 / N``,
    :func:`capstan_ocp.units.fit_friction_si`); the y limits leave every line a margin of a
    tenth of their span; the key stands beside the Axes.
    """
    from matplotlib.figure import Figure  # not pyplot: the backend stays the user's

    sc = res.scene
    own = ax is None
    if own:
        fig = Figure(figsize=(8.5, 4.5), layout="constrained")
        ax = fig.subplots()
    u = res.force_unit
    lo, hi = res.f0.min(), res.f0.max()
    grid = np.geomspace(lo / 1.3, hi * 1.3, n)
    curve = sweep(grid, sc.d, sc.mu, sc.xi, sc.ell, phi=sc.phi, extensible=sc.extensible, error=False,
                  explain=False)
    ax.semilogx(res.f0 * u, res.fl / res.f0, "ko", ms=4, label="data")
    ax.semilogx(grid * u, curve.ratio, "-", color="tab:blue", label=f"model, mu = {res.mu:.4g} +- {res.se:.1g}")
    ax.axhline(math.exp(res.mu * sc.phi), color="tab:blue", ls=":", lw=1, label="classic exp(mu phi), fitted mu")
    mc = float(np.median(res.mu_classic))
    ax.axhline(math.exp(mc * sc.phi), color="tab:red", ls="--", lw=1,
               label=f"classic law fitted to the data, mu = {mc:.3g}")
    ax.axvline(res.f0_star * u, color="0.6", ls=":", lw=1, label="f0* at the fit")
    ax.set_xlabel(f"f0 / {res.force_label}")  # EA, or N for a fit in SI units (units.fit_friction_si)
    ax.set_ylabel("fl / f0")
    # Every line drawn inside the limits, with a margin of 10% of their span on either side (1/12 of the height).
    ys = np.concatenate([np.asarray(ln.get_ydata(), float) for ln in ax.get_lines()
                         if ln.get_transform().contains_branch_seperately(ax.transData)[1]])
    ys = ys[np.isfinite(ys)]
    span = max(float(np.ptp(ys)), 1e-3 * float(np.max(np.abs(ys))), 1e-12)
    ax.set_ylim(ys.min() - 0.1 * span, ys.max() + 0.1 * span)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)  # beside: no line hidden
    if own:
        ax.set_title(f"Friction fitted to {len(res.f0)} loads, d = {sc.d:g}, xi = {sc.xi:.4g}", fontsize=9)
        if path is not None:
            fig.savefig(path, dpi=130, bbox_inches="tight")
    return ax
