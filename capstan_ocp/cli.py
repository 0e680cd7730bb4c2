"""The command line: ``capstan-ocp`` (or ``python -m capstan_ocp``).

::

    capstan-ocp solve 0.02 5 0.35 [--xi 1/12] [--ell 40] [--phi 90deg] [--extensible] [--json]
                              [--plot rod.png] [--profile profile.csv]
    capstan-ocp transition 5 0.35 [--phi 1.5708]
    capstan-ocp sweep 5 0.35 --f0 1e-4 1e-1 --n 100 --out sweep.csv [--npz sweep.npz] [--plot sweep.png]
    capstan-ocp sweep 5 - --vary mu --range 0.1 0.6 --load 0.02 --n 20 --out mu.csv
    capstan-ocp belt steel --F0 9.81 [--phi 120deg] [--extensible] [--mu 0.2]
    capstan-ocp belt --E 2.1e9 --H 1e-3 --W 1e-2 --L 0.6 --mu 0.3 --F0 5 [--D 0.08]
    capstan-ocp belt my_belt.toml --F0 5                      (E, H, W, L, section, mu, D in SI)
    capstan-ocp fit data.csv --d 5 [--xi 1/12] [--ell 40] [--fit-xi] [--plot fit.png] [--json]
    capstan-ocp fit data.csv --belt polyurethane [--D 0.05]       (columns F0,FL in newtons; or --belt b.toml)
    capstan-ocp route route.toml 0.02 [--xi 1/12] [--ell 400] [--tol 1e-8] [--json] [--plot route.png]
    capstan-ocp route-sweep route.toml --f0 1e-3 5e-2 --n 20 --out sweep.csv [--npz s.npz] [--plot s.png]
    capstan-ocp route-sweep route.toml --vary mu1 --range 0.1 0.4 --load 0.02 --n 10 [--json]
    capstan-ocp figures [--out figures] [--quick]

Angles (``--phi``) are radians, a fraction, or degrees with a ``deg``
suffix. In ``sweep``, the swept parameter's positional argument is written
``-``; ``route-sweep`` sweeps f0, xi, ell or a field of pulley i (``--vary mu1``). Bad arguments (an option the command would ignore among them) and a
file that cannot be written exit with status 2 and one line on stderr; a load
with no admissible equilibrium exits with status 1 and its reason (the
solver's detail too with ``--verbose``), and so does a sweep in which any
point failed, unless ``--allow-failures`` is given.
"""
from __future__ import annotations

import argparse
import importlib
import io
import math
import os
import sys
import warnings
from fractions import Fraction
from pathlib import Path

import numpy as np

from .errors import CapstanError, StrainWarning
from .files import json_text
from .scene import DEFAULTS, HELP, SCALARS, SCENE_FIELDS

__all__ = ["main"]


def _number(text: str) -> float:
    """A float, also written as a fraction (``1/12``)."""
    try:
        return float(Fraction(text)) if "/" in text else float(text)
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def _radians(text: str) -> float:
    """An angle in radians: ``1.5708``, ``1/2``, ``pi/2``, ``3pi/4``, ``2*pi/3`` or ``90deg``."""
    t = text.strip().lower()
    if t.endswith(("deg", "°")):
        return math.radians(_number(t.rstrip("°").removesuffix("deg").strip()))
    if "pi" in t:
        head, _, tail = t.partition("pi")
        head = head.rstrip("*").strip()
        factor = _number(head) if head not in ("", "+", "-") else (-1.0 if head == "-" else 1.0)
        tail = tail.strip()
        if tail and not tail.startswith("/"):
            raise argparse.ArgumentTypeError(f"not an angle: {text!r}")
        return factor * math.pi / (_number(tail[1:]) if tail else 1.0)
    return _number(t)


def _angle(text: str) -> float:
    """A value of ``--phi``: an angle strictly between 0 and 360 degrees, with the hint for degrees."""
    value = _radians(text)
    if not 0 < value < 2 * math.pi:
        degrees = text.strip().lower().endswith(("deg", "°"))
        hint = f" (radians; for degrees write {text.strip()}deg)" if not degrees and 2 * math.pi <= value <= 360 else ""
        raise argparse.ArgumentTypeError(f"--phi must lie strictly between 0 and 360deg (2pi), got {text}{hint}")
    return value


def _swept(text: str):
    """A positional scene number, or ``-`` for the swept parameter."""
    return None if text == "-" else _number(text)


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, status 2, no usage dump; without a command, the commands
        if "required: COMMAND" in message:
            self.print_help(sys.stderr)
            message = "give a command (one of those above)"
        self.exit(2, f"capstan-ocp: error: {message}\n")


def _shown(value) -> str:
    """A default as the help shows it."""
    if isinstance(value, (tuple, list)):
        return " ".join(_shown(v) for v in value)
    return f"{value:.6g}" if isinstance(value, float) else str(value)


class _Help(argparse.HelpFormatter):
    """Help lines with the option's default, ``(default: ...)``, where it has one worth showing."""

    def _get_help_string(self, action):
        text = action.help or ""
        if (not action.option_strings or "default" in text or action.default in (None, False, True)
                or action.default is argparse.SUPPRESS):
            return text
        return f"{text} (default: {_shown(action.default).replace('%', '%%')})"


class _CannotWrite(Exception):
    """An output file that the operating system refused, with its path and reason."""

    def __init__(self, path, reason: str):
        super().__init__(f"cannot write {path}: {reason}")


def _write(path, write) -> None:
    """``write(path)``, an OSError at the write itself (a special or read-only filesystem, a full
    disk: cases that ``os.access`` passes, as root always) becoming :class:`_CannotWrite`."""
    try:
        write(path)
    except OSError as exc:
        raise _CannotWrite(exc.filename or path, exc.strerror or str(exc)) from None


def _parser() -> argparse.ArgumentParser:
    from . import __version__

    p = _Parser(prog="capstan-ocp", description="Elastic rods and belts on cylinders (generalized capstan).",
                formatter_class=_Help)
    p.add_argument("--version", action="version", version=f"capstan-ocp {__version__}")
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser, metavar="COMMAND",
                           title="commands (capstan-ocp COMMAND --help for each)")

    def add(name, **kw):
        q = sub.add_parser(name, formatter_class=_Help, description=kw.get("help"), **kw)
        q.add_argument("--verbose", action="store_true", help="with a refusal, also print the solver's detail")
        return q

    def rod_args(q):
        q.add_argument("--phi", type=_angle, default=DEFAULTS["phi"], help=HELP["phi"])
        q.add_argument("--extensible", action="store_true", help=HELP["extensible"])

    def belt_args(q):
        q.add_argument("--E", type=_number, help="Young's modulus, Pa")
        q.add_argument("--H", type=_number, help="thickness (rectangle) or diameter (circle), m")
        q.add_argument("--W", type=_number, help="width of a rectangular section, m")
        q.add_argument("--L", type=_number, help="belt length, m")
        q.add_argument("--section", choices=("rectangle", "circle"), help="cross-section (default rectangle)")

    def sweep_outputs(q, n):
        """The outputs of a sweep, and its failure counting (``sweep`` and ``route-sweep``)."""
        q.add_argument("--n", type=int, default=n, help="number of points")
        q.add_argument("--out", help="CSV file to write (without --out, --npz or --json: the CSV goes to stdout)")
        q.add_argument("--npz", help="numpy archive to write")
        q.add_argument("--json", action="store_true", help="print the table as JSON, one object per point")
        q.add_argument("--plot", help="image (PNG, PDF, SVG, ...) of fl/f0 and the wrap along the sweep")
        q.add_argument("--allow-failures", action="store_true",
                       help="exit 0 even when some points failed (they are reported all the same)")

    def route_rod(q):
        q.add_argument("--xi", type=_number, help="bending stiffness (default: the file's, else 1/12)")
        q.add_argument("--ell", type=_number, help="rod length / thickness (default: the file's, else 40 plus each "
                                                   "later pulley's span and wrap on the string route)")
        q.add_argument("--extensible", action=argparse.BooleanOptionalAction, default=None,
                       help=f"{HELP['extensible']} (default: the file's, else not)")

    def scene_args(q, f0=True, kind=_number):
        """The scene's parameters as the Scene declares them: those without a default are
        positional, the others options with the Scene's default (phi and extensible: rod_args)."""
        for name in SCENE_FIELDS:
            if name in ("phi", "extensible") or (name == "f0" and not f0):
                continue
            if name in DEFAULTS:
                q.add_argument(f"--{name}", type=_number, default=DEFAULTS[name], help=HELP[name])
            else:
                q.add_argument(name, type=kind, help=HELP[name])
        rod_args(q)

    q = add("solve", help="solve one load and print the equilibrium")
    scene_args(q)
    q.add_argument("--json", action="store_true", help="print the solution's scalars as JSON")
    q.add_argument("--plot", help="PNG (or PDF, SVG) of the rod on the cylinder, with its forces")
    q.add_argument("--profile", help="CSV of the fields along the rod (s, x, y, theta, kappa, n1, n2, m, p2, ...)")
    q = add("transition", help="print the transition force f0*")
    scene_args(q, f0=False)
    q = add("sweep", help="sweep a parameter by continuation, write CSV/npz")
    scene_args(q, f0=False, kind=_swept)
    q.add_argument("--vary", default="f0", choices=SCALARS,
                   help="the swept parameter (default f0; write - for its positional argument)")
    q.add_argument("--f0", nargs=2, type=_number, default=(1e-4, 1e-1), metavar=("MIN", "MAX"),
                   help="load range when sweeping f0 (log-spaced)")
    q.add_argument("--range", nargs=2, type=_radians, metavar=("MIN", "MAX"),
                   help="range of the swept parameter other than f0 (evenly spaced; angles may use deg)")
    q.add_argument("--load", type=_number, help="the load f0 when another parameter is swept")
    sweep_outputs(q, 100)
    q = add("belt", help="a belt in SI units: one the paper measured (steel, polyurethane), a TOML file, "
                         "or --E --H --W --L")
    q.add_argument("belt", nargs="?", help="steel, polyurethane, or a belt file (TOML); omit to give every field")
    q.add_argument("--F0", type=_number, default=9.81, help="load in newtons (default: %(default)s N)")
    q.add_argument("--D", type=_number, help="cylinder diameter in metres (default: the file's, else 0.05)")
    q.add_argument("--mu", type=_number, help="friction (default: the belt's measured or the file's value)")
    belt_args(q)
    rod_args(q)
    q.add_argument("--json", action="store_true", help="print the result (newtons, millimetres, degrees) as JSON")
    q = add("fit", help="fit mu to measured loads (CSV columns f0,fl; or F0,FL in N with --belt)")
    q.add_argument("data", help="CSV file with a header row")
    q.add_argument("--d", type=_number, help="cylinder diameter / rod thickness (not with --belt)")
    q.add_argument("--xi", type=_number, default=1 / 12, help="I/(A H^2) (the start value with --fit-xi)")
    q.add_argument("--ell", type=_number, default=40.0, help="rod length / thickness")
    rod_args(q)
    q.add_argument("--belt", help="forces in newtons on this belt: steel, polyurethane or a belt file (TOML)")
    q.add_argument("--D", type=_number, help="cylinder diameter in metres, with --belt (default 0.05)")
    q.add_argument("--mu0", type=_number, help="starting friction (default: median classic estimate)")
    q.add_argument("--fit-xi", action="store_true", help="fit the bending stiffness xi as well")
    q.add_argument("--plot", help="image (PNG, PDF, SVG, ...) of the data, the fitted model and the classic law")
    q.add_argument("--json", action="store_true", help="print the fit (mu, its error, the per-load columns) as JSON")
    q = add("route", help="a rod over several pulleys, with bending (the route in a TOML file)")
    q.add_argument("file", help="route file (TOML: pull0, pullL, [[pulley]] center, d, mu, side; xi, ell, "
                                "extensible)")
    q.add_argument("f0", type=_number, help=HELP["f0"])
    route_rod(q)
    q.add_argument("--tol", type=_number, help="accuracy wanted in fl/f0 and the contact arclengths (relative): "
                                             "the mesh is refined until two meshes agree to it")
    q.add_argument("--json", action="store_true", help="print the solution as JSON")
    q.add_argument("--plot", help="PNG (or PDF, SVG) of the rod over its pulleys, to scale")
    q = add("route-sweep", help="sweep a route's parameter by continuation, write CSV/npz (the route in a TOML file)")
    q.add_argument("file", help="route file (TOML), as for route")
    route_rod(q)
    q.add_argument("--vary", default="f0",
                   help="the swept parameter: f0, xi, ell, or pulley i's d<i>, mu<i>, cx<i>, cy<i> (default f0)")
    q.add_argument("--f0", nargs=2, type=_number, default=(1e-3, 1e-1), metavar=("MIN", "MAX"),
                   help="load range when sweeping f0 (log-spaced)")
    q.add_argument("--range", nargs=2, type=_number, metavar=("MIN", "MAX"),
                   help="range of the swept parameter other than f0 (evenly spaced)")
    q.add_argument("--load", type=_number, help="the load f0 when another parameter is swept")
    sweep_outputs(q, 20)
    q = add("figures", help="regenerate the figures")
    q.add_argument("--out", default="figures", help="directory for the PNGs (made if missing)")
    q.add_argument("--quick", action="store_true", help="coarse grids (a smoke run)")
    return p


def _plot_sweep(res, path: str) -> None:
    """fl/f0 and the wrap along the sweep, one above the other (:func:`capstan_ocp.plotting.plot_sweep`);
    on a route of several pulleys, each pulley's wrap."""
    from .plotting import new_axes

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
    _write(path, lambda p: a1.figure.savefig(p, dpi=120))


def _without_value(reason: str, name: str, value: float) -> str:
    """A reason with the point's own value of the swept parameter written as ``<name>``, so that
    the same reason at several points reads as one (``at f0=1e-05`` and ``at f0=2e-05``)."""
    import re

    shown = {f"{value:{f}}" for f in (".12g", ".6g", ".4g", ".3g", "g")} | {repr(float(value))}
    for text in sorted(shown, key=len, reverse=True):
        reason = re.sub(rf"(?<![\w.+-]){re.escape(text)}(?![\w.])", f"<{name}>", reason)
    return reason


def _failures(res, verbose: bool) -> list[str]:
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


def _sweep(args) -> int:
    from .sweeps import sweep

    fixed = {"d": args.d, "mu": args.mu}
    for k, v in fixed.items():
        if (v is None) != (k == args.vary):
            raise ValueError(f"write - for {k} exactly when sweeping it (--vary {k})" if v is None else
                             f"{k} is swept (--vary {k}): write - in its place")
    values, load = _sweep_values(args)
    kw = {k: v for k, v in dict(d=args.d, mu=args.mu, xi=args.xi, ell=args.ell, phi=args.phi).items()
          if k != args.vary}
    res = sweep(values, vary=args.vary, f0=load, extensible=args.extensible, **kw)
    return _sweep_report(res, args)


def _sweep_values(args) -> tuple:
    """The values of a sweep's parameter and the fixed load: ``--f0 MIN MAX`` log-spaced when f0 is
    swept, else ``--range MIN MAX`` evenly spaced and ``--load``; ``--n`` points."""
    if args.n < 1:
        raise ValueError(f"--n must be >= 1, got {args.n}")
    if args.vary == "f0":
        lo, hi = args.f0
        if not 0 < lo <= hi:
            raise ValueError(f"--f0 must satisfy 0 < MIN <= MAX, got {lo} {hi}")
        return np.geomspace(lo, hi, args.n), None
    if args.range is None or args.load is None:
        raise ValueError(f"--range MIN MAX and --load F0 are needed to sweep {args.vary}")
    return np.linspace(*args.range, args.n), args.load


def _sweep_report(res, args) -> int:
    """Write a sweep's outputs (--out CSV, --npz, --plot; the CSV on stdout, or --json, without a
    file), print its summary line and its failures; the exit status (1 if any point failed,
    unless --allow-failures; 1 if none solved)."""
    written = [path for path in (args.out, args.npz, args.plot) if path]
    if args.out:
        _write(args.out, res.to_csv)
    if args.npz:
        _write(args.npz, res.to_npz)
    if args.plot:
        _plot_sweep(res, args.plot)
    if args.json:
        print(json_text(res.rows(), indent=2))
    elif not (args.out or args.npz):
        sys.stdout.write(res.to_csv())
    if res.pulleys is None:
        star = f"; f0* = {res.f0_star:.6g}" if args.vary == "f0" and res.f0_star else ""
    else:
        star = "".join(f"; f0* of pulley {i} = {v:.6g}" for i, v in res.transitions.items())
    what = "loads" if args.vary == "f0" else f"values of {args.vary}"
    line = f"{int(res.ok.sum())}/{len(res)} {what} solved{star}" + (f"; wrote {', '.join(written)}" if written else "")
    # the summary goes to stderr when the table is on stdout, or when nothing solved
    table_out = args.json or not (args.out or args.npz)
    print(line, file=sys.stdout if not table_out and res.ok.any() else sys.stderr)
    report = _failures(res, args.verbose)
    for text in report:
        print(text, file=sys.stderr)
    if not res.ok.any():
        return 1
    return 1 if report and not args.allow_failures else 0


def _route_sweep(args) -> int:
    """Sweep the route of a TOML file (:func:`capstan_ocp.sweep_route`); options override the file's rod."""
    from .route_sweeps import sweep_route

    values, load = _sweep_values(args)
    res = sweep_route(values, _route_file(args), vary=args.vary, f0=load)
    return _sweep_report(res, args)


def _read_forces(path: str, newtons: bool) -> tuple[np.ndarray, np.ndarray]:
    """The two force columns of a CSV file: f0,fl (units of EA) or F0,FL (newtons).

    Reads what spreadsheets write: a UTF-8 byte-order mark, spaces around the column names, and
    semicolons instead of commas.
    """
    import csv

    want = ("F0", "FL") if newtons else ("f0", "fl")
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            text = fh.read()
    except OSError as exc:
        raise ValueError(f"data: cannot read {path!r} ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise ValueError(f"data: {path!r} is not a UTF-8 text file") from None
    first = text.splitlines()[0] if text.strip() else ""
    delimiter = ";" if first.count(";") > first.count(",") else ","
    reader = csv.reader(io.StringIO(text), delimiter=delimiter)
    header = [h.strip() for h in next(reader, [])]
    rows = [r for r in reader if any(c.strip() for c in r)]
    if any(c not in header for c in want):
        found = ", ".join(repr(h) for h in header) or "none"
        raise ValueError(f"data must have columns {want[0]},{want[1]}" + (" (newtons, with --belt)" if newtons else "")
                         + f"; found {found}")
    if not rows:
        raise ValueError(f"data: {path} has no rows (only the header {delimiter.join(header)})")
    cols = [header.index(c) for c in want]
    try:
        return tuple(np.array([float(r[i].strip()) for r in rows]) for i in cols)
    except (IndexError, ValueError):
        raise ValueError(f"data: every {want[0]} and {want[1]} must be a number") from None


def _check_plot_format(path: str) -> None:
    """``--plot``: a file name whose extension matplotlib can write, checked before any work."""
    from matplotlib.backend_bases import FigureCanvasBase

    kinds = FigureCanvasBase.get_supported_filetypes()
    ext = os.path.splitext(path)[1].lstrip(".").lower()
    if ext not in kinds:
        raise ValueError(f"--plot {path}: " + (f"no picture format .{ext}" if ext else "no file extension")
                         + f"; use one of {', '.join('.' + k for k in sorted(kinds))}")


def _check_output(path: str | None, option: str) -> None:
    """A file the command will write: its folder must exist and it must not be a folder itself.

    Only what can be told before the work; a write that the system refuses all the same (a
    read-only or special filesystem, a full disk, as root where permission bits do not apply)
    is caught at the write itself (:func:`_write`).
    """
    if path is None:
        return
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ValueError(f"{option} {path}: is a directory, not a file")
    if not os.path.isdir(folder):
        raise ValueError(f"{option} {path}: no such directory {folder}")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{option} {path}: cannot write in {folder}")


def _check_outputs(args) -> None:
    """Every output path of the command, and the picture format, before any work."""
    for option in ("out", "npz", "plot", "profile"):
        if getattr(args, option, None) is not None and not (args.cmd == "figures" and option == "out"):
            _check_output(getattr(args, option), f"--{option}")
    if getattr(args, "plot", None) is not None:
        _check_plot_format(args.plot)
    if args.cmd == "figures":
        if os.path.exists(args.out) and not os.path.isdir(args.out):
            raise ValueError(f"--out {args.out}: is a file, not a directory")
        parent = os.path.dirname(os.path.abspath(args.out))
        if not os.path.isdir(parent):
            raise ValueError(f"--out {args.out}: no such directory {parent}")


def _given(argv: list[str]) -> set[str]:
    """The options written on the command line (not those left at their defaults), by their dest."""
    p = _parser()
    commands = p._subparsers._group_actions[0].choices
    for q in (p, *commands.values()):
        for action in q._actions:
            if action.option_strings:
                action.default = argparse.SUPPRESS
    ns = vars(p.parse_args(argv))
    return set(ns) & {a.dest for a in commands[ns["cmd"]]._actions if a.option_strings}


def _check_ignored(args, given: set[str]) -> None:
    """An option that the chosen command would ignore is an error that names it, not dropped.

    ``sweep`` and ``route-sweep``: ``--range`` and ``--load`` when f0 is swept, ``--f0`` when another parameter is,
    and the option of the swept parameter itself (``--vary xi --xi 0.5``); ``fit``: ``--xi`` and
    ``--ell`` with ``--belt`` (the belt gives them), ``--D`` without it; ``belt``: ``--W`` on a
    circular section (:func:`_belt`).
    """
    def refuse(option, why):
        raise ValueError(f"--{option} would be ignored: {why}")

    if args.cmd in ("sweep", "route-sweep"):
        if args.vary == "f0":
            others = "d, mu, xi, ell or phi" if args.cmd == "sweep" else "xi, ell, or a pulley's d<i>, mu<i>, cx<i>, cy<i>"
            for option in ("range", "load"):
                if option in given:
                    refuse(option, f"it is for a sweep of another parameter (--vary {others}); "
                                   "the loads of an f0 sweep come from --f0 MIN MAX")
        else:
            if "f0" in given:
                refuse("f0", f"--f0 MIN MAX is the load range of an f0 sweep; sweeping {args.vary}, "
                             f"give the load with --load")
            if args.vary in given:
                refuse(args.vary, f"{args.vary} is swept (--vary {args.vary}): its values come from --range")
    elif args.cmd == "fit":
        if args.belt is not None:
            for option in ("xi", "ell"):
                if option in given:
                    refuse(option, f"with --belt, {option} comes from the belt (its section and length)")
        elif "D" in given:
            refuse("D", "the diameter in metres is for forces in newtons (--belt); without it give --d")


def _belt(args, given: set[str] = frozenset()):
    """The belt of a command (built-in, from a TOML file, or from --E --H --W --L), and its scene defaults."""
    from dataclasses import replace

    from .units import BELTS, FRICTION, Belt, BeltScene

    fields = {k: getattr(args, k, None) for k in ("E", "H", "W", "L", "section")}
    fields = {k: v for k, v in fields.items() if v is not None}
    name, defaults = args.belt, {}
    if name is None:
        missing = [f"--{k}" for k in ("E", "H", "L") if k not in fields]
        if missing:
            raise ValueError(f"give a belt (steel, polyurethane or a TOML file) or every one of --E --H --L "
                             f"(and --W for a rectangle); missing {' '.join(missing)}")
        belt = Belt(**{"section": "rectangle", **fields, "name": "belt"})
    elif name in BELTS:
        belt = replace(BELTS[name], **fields) if fields else BELTS[name]
        if fields:  # a changed belt no longer has the measured friction of Section 7
            belt = replace(belt, name=f"{name} (modified)")
        elif name in FRICTION:
            defaults["mu"] = FRICTION[name][0]
    elif name.endswith(".toml") or os.path.exists(name):
        scene = BeltScene.from_toml(name)
        defaults = {k: v for k, v in (("mu", scene.mu), ("D", scene.D)) if v is not None}
        belt = replace(scene.belt, **fields) if fields else scene.belt
    else:
        raise ValueError(f"belt must be steel, polyurethane or a TOML file, got {name!r}")
    if "W" in given and belt.section == "circle":
        raise ValueError(f"--W would be ignored: the belt's section is a circle of diameter H = {belt.H:g} m "
                         f"(a width is for --section rectangle)")
    D = args.D if args.D is not None else defaults.get("D", 0.050)
    return belt, D, (args.mu if getattr(args, "mu", None) is not None else defaults.get("mu"))


def _fit(args, given: set[str]) -> str:
    from .fit import plot_fit

    if (args.belt is None) == (args.d is None):
        raise ValueError("give either --d (forces f0,fl in units of EA) or --belt (forces F0,FL in newtons)")
    F0, FL = _read_forces(args.data, args.belt is not None)
    if args.belt is not None:
        from .units import fit_friction_si

        belt, D, _ = _belt(args, given)
        res = fit_friction_si(belt, F0, FL, D, phi=args.phi, extensible=args.extensible,
                              mu0=args.mu0, fit_xi=args.fit_xi)
    else:
        from .fit import fit_friction

        res = fit_friction(F0, FL, args.d, xi=args.xi, ell=args.ell, phi=args.phi, extensible=args.extensible,
                           mu0=args.mu0, fit_xi=args.fit_xi)
    if args.plot:
        _write(args.plot, lambda p: plot_fit(res, p))
    return json_text(res.as_dict(), indent=2) if args.json else res.summary()


def _route_file(args):
    """The route of a TOML file and its rod (:class:`capstan_ocp.RouteScene`): the options', else the
    file's, else the length rule's (:func:`capstan_ocp.default_length`)."""
    from .routes import RouteScene

    return RouteScene.of(RouteScene.from_toml(args.file), args.xi, args.ell, args.extensible)


def _route(args) -> str:
    """Solve the route of a TOML file at the load; options override the file's rod (:class:`RouteScene`)."""
    from .route_solver import solve_route

    sol = solve_route(args.f0, _route_file(args), tol=args.tol)
    if args.plot:
        fig = sol.plot().figure
        _write(args.plot, lambda p: fig.savefig(p, dpi=130, bbox_inches="tight"))
        print(f"wrote {args.plot}", file=sys.stderr if args.json else sys.stdout)
    return json_text(sol.as_dict(), indent=2) if args.json else sol.summary()


def _run(args, given: set[str] = frozenset()) -> int:
    from . import solver

    _check_ignored(args, given)
    _check_outputs(args)
    if args.cmd == "solve":
        sol = solver.solve(args.f0, args.d, args.mu, args.xi, args.ell, phi=args.phi, extensible=args.extensible)
        print(json_text(sol.as_dict(), indent=2) if args.json else sol.summary())
        if args.plot:
            fig = sol.plot(p2=True)[0].figure
            _write(args.plot, lambda p: fig.savefig(p, dpi=130, bbox_inches="tight"))
        if args.profile:
            _write(args.profile, sol.profile.to_csv)
        for path in (args.plot, args.profile):
            if path:
                print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)
    elif args.cmd == "transition":
        print(f"{solver.transition_force(args.d, args.mu, args.xi, args.ell, phi=args.phi, extensible=args.extensible):.12g}")
    elif args.cmd == "sweep":
        return _sweep(args)
    elif args.cmd == "belt":
        from .units import solve_si

        belt, D, mu = _belt(args, given)
        if mu is None:
            raise ValueError("--mu must be given for a belt with no measured friction (mu >= 0)")
        out = solve_si(belt, args.F0, D, mu, phi=args.phi, extensible=args.extensible)
        print(json_text(out.as_dict(), indent=2) if args.json else out.summary())
    elif args.cmd == "fit":
        print(_fit(args, given))
    elif args.cmd == "route":
        print(_route(args))
    elif args.cmd == "route-sweep":
        return _route_sweep(args)
    elif args.cmd == "figures":
        run_all = _figure_scripts().run_all
        _write(args.out, lambda p: os.makedirs(p, exist_ok=True))  # a folder it cannot make: before the work
        try:
            paths = run_all(args.out, quick=args.quick)
        except OSError as exc:
            raise _CannotWrite(exc.filename or args.out, exc.strerror or str(exc)) from None
        for path in paths:
            print(path)
    return 0


def _figure_scripts():
    """The repository's ``problems`` package (the figure sweeps), from the checkout this library
    is installed from; the installed library holds no figure scripts.

    Raises
    ------
    ValueError
        When this installation has no checkout beside it (a wheel in site-packages).
    """
    root = Path(__file__).resolve().parents[1]
    if not (root / "problems" / "__init__.py").exists():
        raise ValueError("capstan-ocp figures runs the sweeps of a checkout's problems/ folder "
                         f"(python -m problems.NAME), and this installation ({root}) has none: run it from a clone")
    if str(root) not in sys.path:
        sys.path.insert(0, str(root))
    return importlib.import_module("problems")


def _joined_negative_angles(argv: list[str]) -> list[str]:
    """``--phi -90deg`` as ``--phi=-90deg``: argparse would take ``-90deg`` for an option."""
    out, i = [], 0
    while i < len(argv):
        if argv[i] == "--phi" and i + 1 < len(argv) and argv[i + 1].startswith("-") and argv[i + 1][1:2].isdigit():
            out.append(f"--phi={argv[i + 1]}")
            i += 2
            continue
        out.append(argv[i])
        i += 1
    return out


def main(argv=None) -> int:
    """Entry point; returns the exit status.

    0: the answer. 1: a refusal (no admissible equilibrium, a solve that failed, a sweep in which
    a point failed unless ``--allow-failures``). 2: a bad argument, an option the command would
    ignore, or a file that cannot be written.
    """
    argv = _joined_negative_angles(list(sys.argv[1:] if argv is None else argv))
    try:
        args = _parser().parse_args(argv)
    except SystemExit as exc:  # a bad argument (its line is printed) or --help: the status, not an exception
        return int(exc.code or 0)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", StrainWarning)
            status = _run(args, _given(argv))
        for w in caught:  # one line each, after the answer, in the command line's words
            text = str(w.message).replace("solve with extensible=True", "solve with --extensible")
            print(f"capstan-ocp: warning: {text}", file=sys.stderr)
        return status
    except _CannotWrite as exc:
        print(f"capstan-ocp: {exc}", file=sys.stderr)
        return 2
    except ValueError as exc:
        print(f"capstan-ocp: error: {exc}", file=sys.stderr)
        return 2
    except CapstanError as exc:
        print(f"capstan-ocp: {exc}", file=sys.stderr)
        detail = getattr(exc, "detail", None)
        if args.verbose and detail:
            for line in str(detail).splitlines():
                print(f"  {line}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        # The reader of stdout has gone (``| head -1``): stop quietly; point stdout at devnull so
        # that the interpreter's final flush does not raise again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
