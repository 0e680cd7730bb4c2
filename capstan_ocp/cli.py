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
    capstan-ocp drive drive.toml [--torque Q] [--xi 1/12 | --string] [--json] [--plot drive.png]
    capstan-ocp drive-sweep drive.toml [--xi 1/12 | --string] [--n 20] [--out s.csv] [--plot s.png]
    capstan-ocp figures [--out figures] [--quick]

Angles (``--phi``) are radians, a fraction, or degrees with a ``deg``
suffix. In ``sweep``, the swept parameter's positional argument is written
``-``; ``route-sweep`` sweeps f0, xi, ell or a field of pulley i (``--vary mu1``). Bad arguments (an option the command would ignore among them) and a
file that cannot be written exit with status 2 and one line on stderr; a load
with no admissible equilibrium exits with status 1 and its reason (the
solver's detail too with ``--verbose``), and so does a sweep in which any
point failed, unless ``--allow-failures`` is given.

The commands are here; the parser and the checks of the arguments are
:mod:`capstan_ocp.cli_parser`'s, the files read and written :mod:`capstan_ocp.cli_files`', and the
sweep commands :mod:`capstan_ocp.cli_sweeps`'.
"""
from __future__ import annotations

import importlib
import math
import os
import sys
import warnings
from pathlib import Path

from .cli_files import CannotWrite, check_outputs, drive_file, read_forces, route_file, write
from .cli_parser import build_parser, check_ignored, command_of, given_options, joined_negative_angles
from .errors import CapstanError, StrainWarning

__all__ = ["main", "run"]


def json_text(value, **kwargs) -> str:
    """:func:`capstan_ocp.files.json_text`, imported when a command prints JSON: the json module,
    like the sweeps' commands (:mod:`capstan_ocp.cli_sweeps`, imported where they run), is left out
    of a plain solve's start (2.4 ms)."""
    from .files import json_text as text

    return text(value, **kwargs)


def _belt(args, given: set[str] = frozenset()):
    """The belt of a command (built-in, from a TOML file, or from --E --H --W --L), and its scene defaults."""
    from dataclasses import replace

    from .belts import BELTS, FRICTION, Belt, BeltScene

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
    from .fit_result import plot_fit

    if (args.belt is None) == (args.d is None):
        raise ValueError("give either --d (forces f0,fl in units of EA) or --belt (forces F0,FL in newtons)")
    F0, FL = read_forces(args.data, args.belt is not None)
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
        write(args.plot, lambda p: plot_fit(res, p))
    return json_text(res.as_dict(), indent=2) if args.json else res.summary()


def _route(args) -> str:
    """Solve the route of a TOML file at the load; options override the file's rod (:class:`RouteScene`)."""
    from .route_solver import solve_route

    sol = solve_route(args.f0, route_file(args), tol=args.tol)
    if args.plot:
        fig = sol.plot().figure
        write(args.plot, lambda p: fig.savefig(p, dpi=130, bbox_inches="tight"))
        print(f"wrote {args.plot}", file=sys.stderr if args.json else sys.stdout)
    return json_text(sol.as_dict(), indent=2) if args.json else sol.summary()


def _drive_sweep(args) -> int:
    """A drive of a TOML file along its load (:func:`capstan_ocp.sweep_drive`; with ``--xi`` or the
    file's ``xi``, :func:`capstan_ocp.sweep_drive_bending`), the file's load torques times evenly
    spaced factors, by default from 0 to creep theory's gross-slip factor (with bending, which slips
    a little earlier, the table ends with its own gross-slip state); the table as CSV (stdout or
    ``--out``) or JSON, the creep curve as ``--plot``. Factors past gross slip are reported on
    stderr, not solved."""
    import numpy as np

    from .drive_bending_sweep import sweep_drive_bending
    from .drive_string import gross_slip
    from .drive_sweeps import sweep_drive

    drive, xi = drive_file(args)
    if args.n < 2:
        raise ValueError(f"--n must be >= 2 (points of the sweep), got {args.n}")
    if args.factors is None:
        top, _ = gross_slip(drive)
        if top is None:
            raise ValueError(f"{args.file} gives no pulley a torque: there is no load to sweep")
        lo, hi = 0.0, top
    else:
        lo, hi = args.factors
        if not (math.isfinite(hi) and 0 <= lo < hi):
            raise ValueError(f"--factors must be 0 <= MIN < MAX (factors on the file's load torques), got {lo} {hi}")
    factors = np.linspace(lo, hi, args.n)
    res = sweep_drive(drive, factors) if xi is None else sweep_drive_bending(drive, factors, xi=xi)
    if args.plot:
        fig = np.atleast_1d(res.plot())[0].figure
        write(args.plot, lambda p: fig.savefig(p, dpi=130, bbox_inches="tight"))
    if args.out:
        write(args.out, res.to_csv)
    if args.json:
        model = {"model": "string limit"} if xi is None else {"model": "bending", "xi": xi}
        print(json_text({**model, **res.as_dict()}, indent=2))
    elif not args.out:
        print(res.to_csv(), end="")
    for path in (args.plot, args.out):
        if path:
            print(f"wrote {path}", file=sys.stderr if (args.json or not args.out) else sys.stdout)
    if res.stopped:
        print(f"capstan-ocp: {res.stopped}", file=sys.stderr)
    return 0


def _drive(args) -> str:
    """Solve the belt drive of a TOML file: in the string limit (:func:`capstan_ocp.string_drive`), or
    with bending (:func:`capstan_ocp.solve_drive`) given ``--xi`` or the file's ``xi`` (not with
    ``--string``). ``--torque Q``: the driver's torque Q, the file's loads scaled in proportion
    (:func:`capstan_ocp.sweep_drive`'s rule); with bending the factor is then corrected until the
    driver's torque is Q (a secant step or two: with bending it is not linear in the load)."""
    from dataclasses import replace

    from .drive_bending import solve_drive
    from .drive_string import string_drive

    drive, xi = drive_file(args)
    if args.torque is not None:
        unit = drive.unit_driver_torque  # (at factor 1: the file's torques are the load's shares)
        if not math.isfinite(args.torque):
            raise ValueError(f"--torque must be a finite number (the driver's torque, EA H), got {args.torque}")
        if unit == 0:  # nothing to scale: the file's loads set the shares of the driver's torque
            raise ValueError(f"--torque needs load torques to scale: in {args.file} they ask a driver torque of 0 "
                             f"(no pulley has a torque, or the torques cancel)")
        if args.torque < 0:
            raise ValueError(f"--torque must be >= 0 (the driver's torque, EA H), got {args.torque}")
        drive = replace(drive, factor=args.torque / unit)  # (at 0 too: the limit keeps its direction)
    if xi is None:
        sol = string_drive(drive)
    elif args.torque:
        for _ in range(4):  # the factor whose driver torque is Q: secant steps from creep theory's
            trial = solve_drive(drive, xi=xi, limit=False)
            if abs(trial.driver_torque - args.torque) <= 1e-12 * args.torque:
                break
            drive = replace(drive, factor=drive.factor * args.torque / trial.driver_torque)
        sol = solve_drive(drive, xi=xi)
    else:
        sol = solve_drive(drive, xi=xi)
    if args.plot:
        fig = sol.plot().figure
        write(args.plot, lambda p: fig.savefig(p, dpi=130, bbox_inches="tight"))
        print(f"wrote {args.plot}", file=sys.stderr if args.json else sys.stdout)
    model = "string limit" if xi is None else "bending"
    return json_text({"model": model, **sol.as_dict()}, indent=2) if args.json else sol.summary()


def _run(args, given: set[str] = frozenset()) -> int:
    from . import solver

    check_ignored(args, given)
    check_outputs(args)
    if args.cmd == "solve":
        sol = solver.solve(args.f0, args.d, args.mu, args.xi, args.ell, phi=args.phi, extensible=args.extensible,
                           tol=args.tol)
        # The files first: a reader that leaves early (| head) must not cost them (BrokenPipeError below).
        if args.plot:
            fig = sol.plot(p2=True)[0].figure
            write(args.plot, lambda p: fig.savefig(p, dpi=130, bbox_inches="tight"))
        if args.profile:
            write(args.profile, sol.profile.to_csv)
        print(json_text(sol.as_dict(), indent=2) if args.json else sol.summary())
        for path in (args.plot, args.profile):
            if path:
                print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)
    elif args.cmd == "transition":
        print(f"{solver.transition_force(args.d, args.mu, args.xi, args.ell, phi=args.phi, extensible=args.extensible):.12g}")
    elif args.cmd == "sweep":
        from .cli_sweeps import run_sweep

        return run_sweep(args)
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
        from .cli_sweeps import run_route_sweep

        return run_route_sweep(args)
    elif args.cmd == "drive":
        print(_drive(args))
    elif args.cmd == "drive-sweep":
        return _drive_sweep(args)
    elif args.cmd == "figures":
        run_all = _figure_scripts().run_all
        write(args.out, lambda p: os.makedirs(p, exist_ok=True))  # a folder it cannot make: before the work
        try:
            paths = run_all(args.out, quick=args.quick)
        except OSError as exc:
            raise CannotWrite(exc.filename or args.out, exc.strerror or str(exc)) from None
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


def main(argv=None) -> int:
    """Entry point; returns the exit status.

    0: the answer. 1: a refusal (no admissible equilibrium, a solve that failed, a sweep in which
    a point failed unless ``--allow-failures``), or the reader of stdout gone before the output was
    all written (``| head``: the rest is not printed, nor the warnings after it). 2: a bad
    argument, an option the command would ignore, or a file that cannot be written.
    """
    argv = joined_negative_angles(list(sys.argv[1:] if argv is None else argv))
    parser = build_parser(command_of(argv))  # (that command's arguments only)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # a bad argument (its line is printed) or --help: the status, not an exception
        return int(exc.code or 0)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", StrainWarning)
            status = _run(args, given_options(argv, parser))
        for w in caught:  # one line each, after the answer, in the command line's words
            text = str(w.message).replace("solve with extensible=True", "solve with --extensible")
            print(f"capstan-ocp: warning: {text}", file=sys.stderr)
        return status
    except CannotWrite as exc:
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


def run() -> None:
    """The console script ``capstan-ocp`` (and ``python -m capstan_ocp``): :func:`main`, then exit.

    The process ends with ``os._exit`` once its output is flushed, without the interpreter's
    teardown: freeing a first solve's CasADi expression graphs alone takes about 16 ms of the
    command's 0.3 s, and the command ends 6% sooner in all (``farm-bench -n 40 --vs 'python -c
    "...main()"' -- python -m capstan_ocp solve 0.02 5 0.35``: a median ratio of 0.94). Every
    file the command writes is closed before :func:`main` returns (context managers, figures
    saved), the sweeps' process pools are shut down there, and nothing of the package registers
    an ``atexit`` handler. :func:`main` itself returns its status, for callers in Python.
    """
    status = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (BrokenPipeError, ValueError):  # (a reader gone, a stream closed: nothing left to say)
            pass
    os._exit(status)


if __name__ == "__main__":
    run()
