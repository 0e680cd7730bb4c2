"""The command line's arguments: the parser of ``capstan-ocp`` and the checks of what was given.

:func:`build_parser` declares every command and option (the scene's parameters as
:mod:`capstan_ocp.scene` declares them, with their help and defaults); :func:`given_options` tells the
options written from those left at their defaults, and :func:`check_ignored` refuses an option
the chosen command would ignore. The commands themselves are :mod:`capstan_ocp.cli`'s.
"""
from __future__ import annotations

import argparse
import math
import sys

from .scene import DEFAULTS, HELP, SCALARS, SCENE_FIELDS

__all__ = ["build_parser", "given_options", "check_ignored", "joined_negative_angles"]


def _number(text: str) -> float:
    """A float, also written as a fraction (``1/12``)."""
    try:
        if "/" in text:
            from fractions import Fraction  # (only for a value written as a fraction, e.g. 1/12)

            return float(Fraction(text))
        return float(text)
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
        raise argparse.ArgumentTypeError(f"must lie strictly between 0 and 360deg (2pi), got {text}{hint}")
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


class _Unbuilt:
    """A command's parser left without its arguments (:func:`build_parser` with another command)."""

    def add_argument(self, *args, **kwargs):
        pass


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser; with ``command``, only that command's arguments are added.

    Every command is listed with its help line either way (``capstan-ocp --help``). The whole
    parser takes about 8.8 ms to build in a fresh process, with the solve command's arguments
    alone 6.9 ms (medians of 5; argparse's first use is most of the rest), and the command being
    run needs only its own (:func:`command_of`).
    """
    from . import __version__

    p = _Parser(prog="capstan-ocp", description="Elastic rods and belts on cylinders (generalized capstan).",
                formatter_class=_Help)
    p.add_argument("--version", action="version", version=f"capstan-ocp {__version__}")
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser, metavar="COMMAND",
                           title="commands (capstan-ocp COMMAND --help for each)")

    def add(name, **kw):
        q = sub.add_parser(name, formatter_class=_Help, description=kw.get("help"), **kw)
        if command is not None and name != command:
            return _Unbuilt()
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

    def swept_range(q, vary: dict, f0_range: tuple, kind, spacing: str):
        """What a sweep sweeps (``sweep`` and ``route-sweep``): ``--vary`` (its ``choices`` and
        ``help``), the f0 range, the range of another parameter (read by ``kind``) and its load."""
        q.add_argument("--vary", default="f0", **vary)
        q.add_argument("--f0", nargs=2, type=_number, default=f0_range, metavar=("FROM", "TO"),
                       help="load range when sweeping f0 (log-spaced), swept from the first to the second "
                            "(either order)")
        q.add_argument("--range", nargs=2, type=kind, metavar=("FROM", "TO"),
                       help=f"range of the swept parameter other than f0 ({spacing}), swept from the first "
                            f"to the second (either order)")
        q.add_argument("--load", type=_number, help="the load f0 when another parameter is swept")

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
    q.add_argument("--tol", type=_number, help="accuracy wanted in fl/f0 and the contact arclengths (relative): "
                                             "the mesh is refined until two meshes agree to it")
    q.add_argument("--json", action="store_true", help="print the solution's scalars as JSON")
    q.add_argument("--plot", help="PNG (or PDF, SVG) of the rod on the cylinder, with its forces")
    q.add_argument("--profile", help="CSV of the fields along the rod (s, x, y, theta, kappa, n1, n2, m, p2, ...)")
    q = add("transition", help="print the transition force f0*")
    scene_args(q, f0=False)
    q = add("sweep", help="sweep a parameter by continuation, write CSV/npz")
    scene_args(q, f0=False, kind=_swept)
    swept_range(q, dict(choices=SCALARS, help="the swept parameter (default f0; write - for its positional argument)"),
                (1e-4, 1e-1), _radians, "evenly spaced; angles may use deg")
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
    swept_range(q, dict(help="the swept parameter: f0, xi, ell, or pulley i's d<i>, mu<i>, cx<i>, cy<i> "
                             "(default f0)"), (1e-3, 1e-1), _number, "evenly spaced")
    sweep_outputs(q, 20)
    def drive_model(q):
        q.add_argument("--xi", type=_number, help="the belt's bending stiffness I / (A H^2): solve with bending "
                                                  "(default: the file's xi, else the string limit)")
        q.add_argument("--string", action="store_true", help="the string limit (creep theory), also where the "
                                                             "file gives xi")

    q = add("drive", help="a belt drive: the string limit (creep theory), or with bending given xi (a TOML file)")
    q.add_argument("file", help="drive file (TOML: driver, pretension or length, speed, xi; [[pulley]] center, d, "
                                "mu, side, torque)")
    q.add_argument("--torque", type=_number, help="the driver's torque, EA H: the file's load torques scaled in "
                                                  "proportion to give it (default: the file's torques)")
    drive_model(q)
    q.add_argument("--json", action="store_true", help="print the solution (spans, arcs, torques, creep, limit) as JSON")
    q.add_argument("--plot", help="PNG (or PDF, SVG) of the drive to scale, its adhesion and slip arcs")
    q = add("drive-sweep", help="a belt drive along its load to gross slip, write CSV (creep theory, or with "
                                "bending given xi; a TOML file)")
    q.add_argument("file", help="drive file (TOML), as for drive")
    drive_model(q)
    q.add_argument("--factors", nargs=2, type=_number, metavar=("MIN", "MAX"),
                   help="the range of the factor on the file's load torques (evenly spaced; default 0 to gross slip)")
    q.add_argument("--n", type=int, default=20, help="number of points (default %(default)s)")
    q.add_argument("--out", help="CSV file to write (without --out or --json: the CSV goes to stdout)")
    q.add_argument("--json", action="store_true", help="print the table, the limit and why it stopped, as JSON")
    q.add_argument("--plot", help="PNG (or PDF, SVG) of the creep curve: creep and slip arcs against the torque")
    q = add("figures", help="regenerate the figures")
    q.add_argument("--out", default="figures", help="directory for the PNGs (made if missing)")
    q.add_argument("--quick", action="store_true", help="coarse grids (a smoke run)")
    return p


def command_of(argv: list[str]) -> str | None:
    """The command that ``argv`` runs: its first word that is not an option (the top level has
    only ``--help`` and ``--version``, which take no value); None without one."""
    return next((a for a in argv if not a.startswith("-")), None)


def given_options(argv: list[str], parser: argparse.ArgumentParser | None = None) -> set[str]:
    """The options written on the command line (not those left at their defaults), by their dest.

    ``argv`` is parsed once more by ``parser`` (:func:`build_parser`'s, built anew if not given)
    with every option's default suppressed, then the defaults are put back: building the parser
    costs more than parsing (about 10 ms of the CLI's start)."""
    p = build_parser(command_of(argv)) if parser is None else parser
    commands = p._subparsers._group_actions[0].choices
    options = [a for q in (p, *commands.values()) for a in q._actions if a.option_strings]
    defaults = [a.default for a in options]
    for action in options:
        action.default = argparse.SUPPRESS
    try:
        ns = vars(p.parse_args(argv))
    finally:
        for action, default in zip(options, defaults):
            action.default = default
    return set(ns) & {a.dest for a in commands[ns["cmd"]]._actions if a.option_strings}


def check_ignored(args, given: set[str]) -> None:
    """An option that the chosen command would ignore is an error that names it, not dropped.

    ``sweep`` and ``route-sweep``: ``--range`` and ``--load`` when f0 is swept, ``--f0`` when another parameter is,
    and the option of the swept parameter itself (``--vary xi --xi 0.5``); ``fit``: ``--xi`` and
    ``--ell`` with ``--belt`` (the belt gives them), ``--D`` without it; ``belt``: ``--W`` on a
    circular section (the ``belt`` command).
    """
    def refuse(option, why):
        raise ValueError(f"--{option} would be ignored: {why}")

    if args.cmd in ("sweep", "route-sweep"):
        if args.vary == "f0":
            others = "d, mu, xi, ell or phi" if args.cmd == "sweep" else "xi, ell, or a pulley's d<i>, mu<i>, cx<i>, cy<i>"
            for option in ("range", "load"):
                if option in given:
                    refuse(option, f"it is for a sweep of another parameter (--vary {others}); "
                                   "the loads of an f0 sweep come from --f0 FROM TO")
        else:
            if "f0" in given:
                refuse("f0", f"--f0 FROM TO is the load range of an f0 sweep; sweeping {args.vary}, "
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
    elif args.cmd in ("drive", "drive-sweep") and "string" in given and "xi" in given:
        refuse("xi", "--string asks for the string limit (creep theory), which has no bending")


def joined_negative_angles(argv: list[str]) -> list[str]:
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
