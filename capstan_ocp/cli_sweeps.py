"""The sweep commands of the command line, ``sweep`` and ``route-sweep``: the swept values, the
outputs (CSV, npz, JSON, a picture), the summary line and the failed points grouped by reason
(:func:`failures`).
"""
from __future__ import annotations

import math
import sys

import numpy as np

from .cli_files import route_file, write
from .files import json_text

__all__ = ["run_sweep", "run_route_sweep", "failures"]


def _plot_sweep(res, path: str) -> None:
    """fl/f0 and the wrap along the sweep, one above the other (:func:`capstan_ocp.plot_sweeps.plot_sweep`);
    on a route of several pulleys, each pulley's wrap."""
    from .plot_parts import new_axes

    a1, a2 = new_axes(2, 1, figsize=(6, 6), sharex=True)
    res.plot(ax=a1)
    if res.pulleys is None or res.pulleys == 1:
        res.plot(y="wrap", ax=a2)
    else:
        x, draw = res.column(res.vary), (a2.semilogx if res.vary == "f0" else a2.plot)
        for i in range(res.pulleys):
            draw(x, np.degrees(res.column(f"wrap{i}")), label=f"pulley {i}")
        a2.set_xlabel(a1.get_xlabel())
        a2.set_ylabel("wrap (deg)")
        a2.legend(fontsize=8)
    a1.set_xlabel("")
    a2.set_title("")  # (new_axes' constrained layout places the panels: tight_layout would warn)
    write(path, lambda p: a1.figure.savefig(p, dpi=120))


def _without_value(reason: str, name: str, value: float) -> str:
    """A reason with the point's own value of the swept parameter written as ``<name>``, so that
    the same reason at several points reads as one (``at f0=1e-05`` and ``at f0=2e-05``)."""
    import re

    shown = {f"{value:{f}}" for f in (".12g", ".6g", ".4g", ".3g", "g")} | {repr(float(value))}
    for text in sorted(shown, key=len, reverse=True):
        reason = re.sub(rf"(?<![\w.+-]){re.escape(text)}(?![\w.])", f"<{name}>", reason)
    return reason


def failures(res, verbose: bool) -> list[str]:
    """Lines on the failed points of a sweep: how many, then one line per distinct reason with its values.

    A reason that names the point's own value (as most refusals do) counts as the same at every
    point; alone, a point's reason is shown as written.
    """
    failed = [i for i, ok in enumerate(res.ok) if not ok]
    if not failed:
        return []
    groups: dict[str, list] = {}
    for i in failed:
        # (the sweep words a failed point as a single solve does: sweeps.sweep's explain)
        reason, detail = res.reasons[i], (res.details[i] if i < len(res.details) else None)
        key = _without_value(reason, res.vary, res.values[i])
        groups.setdefault(key, []).append((res.values[i], reason, detail))
    what = "loads" if res.vary == "f0" else f"values of {res.vary}"
    lines = [f"capstan-ocp: {len(failed)} of {len(res)} {what} failed"
             + (f", for {len(groups)} reasons" if len(groups) > 1 else "") + ":"]
    for key, points in groups.items():
        values = ", ".join(f"{v:.6g}" for v, _, _ in points)
        lines.append(f"  {res.vary} = {values}: {points[0][1] if len(points) == 1 else key}")
        if verbose:
            for v, _, detail in points:
                if detail:
                    head = f"    at {res.vary} = {v:.6g}: " if len(points) > 1 else "    "
                    lines += [head + line if k == 0 else f"    {line}"
                              for k, line in enumerate(str(detail).splitlines())]
    return lines


def run_sweep(args) -> int:
    from .sweeps import sweep

    fixed = {"d": args.d, "mu": args.mu}
    for k, v in fixed.items():
        if (v is None) != (k == args.vary):
            raise ValueError(f"{k} is not swept (--vary {args.vary}): give it a number; write - for {k} only "
                             f"with --vary {k}" if v is None else
                             f"{k} is swept (--vary {k}): write - in its place")
    values, load = _sweep_values(args)
    kw = {k: v for k, v in dict(d=args.d, mu=args.mu, xi=args.xi, ell=args.ell, phi=args.phi).items()
          if k != args.vary}
    res = sweep(values, vary=args.vary, f0=load, extensible=args.extensible, **kw)
    return _sweep_report(res, args)


def _sweep_values(args) -> tuple:
    """The values of a sweep's parameter and the fixed load: ``--f0 FROM TO`` log-spaced when f0 is
    swept, else ``--range FROM TO`` evenly spaced and ``--load``; ``--n`` points, from the first
    value to the second (either order: a sweep continues from each point to the next, as
    :func:`capstan_ocp.sweep` takes its values in the order given)."""
    if args.n < 1:
        raise ValueError(f"--n must be >= 1, got {args.n}")
    if args.vary == "f0":
        lo, hi = args.f0
        if not (lo > 0 and hi > 0):
            raise ValueError(f"--f0 FROM TO must both be > 0 (loads), got {lo} {hi}")
        return np.geomspace(lo, hi, args.n), None
    missing = [o for o, v in (("--range FROM TO", args.range), ("--load F0", args.load)) if v is None]
    if missing:
        raise ValueError(f"{' and '.join(missing)} {'is' if len(missing) == 1 else 'are'} needed to sweep {args.vary}")
    return np.linspace(*args.range, args.n), args.load


def _sweep_report(res, args) -> int:
    """Write a sweep's outputs (--out CSV, --npz, --plot; the CSV on stdout, or --json, without a
    file), print its summary line and its failures; the exit status (1 if any point failed,
    unless --allow-failures; 1 if none solved)."""
    written = [path for path in (args.out, args.npz, args.plot) if path]
    if args.out:
        write(args.out, res.to_csv)
    if args.npz:
        write(args.npz, res.to_npz)
    if args.plot:
        _plot_sweep(res, args.plot)
    if args.json:
        print(json_text(res.rows(), indent=2))
    elif not (args.out or args.npz):
        sys.stdout.write(res.to_csv())
    if res.pulleys is None:
        star = f"; f0* = {res.f0_star:.6g}" if args.vary == "f0" and res.f0_star else ""
        if args.vary != "f0":  # where the contact changes along the line (SweepResult.crossings)
            unit = (lambda v: f" rad ({math.degrees(v):.6g} deg)") if args.vary == "phi" else (lambda v: "")
            star = "".join(f"; {args.vary}* = {c.value:.10g}{unit(c.value)} ({c.kind_before} to {c.kind_after})"
                           for c in res.crossings)
    else:
        star = "".join(f"; f0* of pulley {i} = {v:.6g}" for i, v in res.transitions.items())
    what = "loads" if args.vary == "f0" else f"values of {args.vary}"
    line = f"{int(res.ok.sum())}/{len(res)} {what} solved{star}" + (f"; wrote {', '.join(written)}" if written else "")
    # the summary goes to stderr when the table is on stdout, or when nothing solved
    table_out = args.json or not (args.out or args.npz)
    print(line, file=sys.stdout if not table_out and res.ok.any() else sys.stderr)
    report = failures(res, args.verbose)
    for text in report:
        print(text, file=sys.stderr)
    if not res.ok.any():
        return 1
    return 1 if report and not args.allow_failures else 0


def run_route_sweep(args) -> int:
    """Sweep the route of a TOML file (:func:`capstan_ocp.sweep_route`); options override the file's rod."""
    from .route_sweeps import sweep_route

    values, load = _sweep_values(args)
    res = sweep_route(values, route_file(args), vary=args.vary, f0=load)
    return _sweep_report(res, args)
