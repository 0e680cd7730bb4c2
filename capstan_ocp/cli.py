"""The command line: ``capstan-ocp`` (or ``python -m capstan_ocp``).

::

    capstan-ocp solve 0.02 5 0.35 [--xi 1/12] [--ell 40] [--json]
    capstan-ocp transition 5 0.35
    capstan-ocp sweep 5 0.35 --f0 1e-4 1e-1 --n 100 --out sweep.csv [--npz sweep.npz] [--plot sweep.png]
    capstan-ocp belt steel --F0 9.81
    capstan-ocp figures [--out figures] [--quick]

Bad arguments exit with status 2 and one line on stderr; a load with no
admissible equilibrium exits with status 1 and its reason.
"""
from __future__ import annotations

import argparse
import json
import sys
from fractions import Fraction

import numpy as np

from .errors import CapstanError

__all__ = ["main"]


def _number(text: str) -> float:
    """A float, also written as a fraction (``1/12``)."""
    try:
        return float(Fraction(text)) if "/" in text else float(text)
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, status 2, no usage dump
        self.exit(2, f"capstan-ocp: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="capstan-ocp", description="Elastic rods and belts on cylinders (generalized capstan).")
    sub = p.add_subparsers(dest="cmd", required=True, parser_class=_Parser)

    def scene_args(q, f0=True):
        if f0:
            q.add_argument("f0", type=_number, help="loading force / EA")
        q.add_argument("d", type=_number, help="cylinder diameter / rod thickness")
        q.add_argument("mu", type=_number, help="friction coefficient (0: static)")
        q.add_argument("--xi", type=_number, default=1 / 12, help="I/(A H^2): 1/12 rectangle, 1/16 circle")
        q.add_argument("--ell", type=_number, default=40.0, help="rod length / thickness")

    q = sub.add_parser("solve", help="solve one load and print the equilibrium")
    scene_args(q)
    q.add_argument("--json", action="store_true", help="print the solution's scalars as JSON")
    q = sub.add_parser("transition", help="print the transition force f0*")
    scene_args(q, f0=False)
    q = sub.add_parser("sweep", help="sweep loads by continuation, write CSV/npz")
    scene_args(q, f0=False)
    q.add_argument("--f0", nargs=2, type=_number, default=(1e-4, 1e-1), metavar=("MIN", "MAX"))
    q.add_argument("--n", type=int, default=100, help="number of loads (log-spaced)")
    q.add_argument("--out", default="sweep.csv", help="CSV file to write")
    q.add_argument("--npz", help="numpy archive to write")
    q.add_argument("--plot", help="PNG of fl/f0 and the wrap against f0")
    q = sub.add_parser("belt", help="a belt of Section 7 in SI units")
    q.add_argument("name", choices=("steel", "polyurethane"))
    q.add_argument("--F0", type=_number, default=9.81, help="load in newtons")
    q.add_argument("--json", action="store_true")
    q = sub.add_parser("figures", help="regenerate the figures")
    q.add_argument("--out", default="figures", help="directory for the PNGs")
    q.add_argument("--quick", action="store_true", help="coarse grids (a smoke run)")
    return p


def _plot_sweep(res, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(6, 6))
    a1.semilogx(res.f0, res.ratio, "k-")
    a1.set_ylabel("fl / f0")
    a2.semilogx(res.f0, np.degrees(res.wrap), "k-")
    a2.set_ylabel("wrap (deg)")
    a2.set_xlabel("f0")
    if res.f0_star:
        for a in (a1, a2):
            a.axvline(res.f0_star, color="0.6", ls=":", label="f0*")
        a1.legend()
    sc = res.scene
    a1.set_title(f"d={sc.d:g}, mu={sc.mu:g}, xi={sc.xi:.4g}, ell={sc.ell:g}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _run(args) -> int:
    from . import solver

    if args.cmd == "solve":
        sol = solver.solve(args.f0, args.d, args.mu, args.xi, args.ell)
        print(json.dumps(sol.as_dict(), indent=2) if args.json else sol.summary())
    elif args.cmd == "transition":
        print(f"{solver.transition_force(args.d, args.mu, args.xi, args.ell):.12g}")
    elif args.cmd == "sweep":
        from .sweeps import sweep

        if args.n < 1:
            raise ValueError(f"--n must be >= 1, got {args.n}")
        lo, hi = args.f0
        if not 0 < lo <= hi:
            raise ValueError(f"--f0 must satisfy 0 < MIN <= MAX, got {lo} {hi}")
        res = sweep(np.geomspace(lo, hi, args.n), args.d, args.mu, args.xi, args.ell)
        res.to_csv(args.out)
        if args.npz:
            res.to_npz(args.npz)
        if args.plot:
            _plot_sweep(res, args.plot)
        print(f"{int(res.ok.sum())}/{len(res)} loads solved; f0* = {res.f0_star:.6g}; wrote {args.out}")
    elif args.cmd == "belt":
        from .units import BELTS, solve_si

        out = solve_si(BELTS[args.name], args.F0)
        print(json.dumps(out.as_dict(), indent=2) if args.json else out.summary())
    elif args.cmd == "figures":
        from problems import run_all

        for path in run_all(args.out, quick=args.quick):
            print(path)
    return 0


def main(argv=None) -> int:
    """Entry point; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        return _run(args)
    except ValueError as exc:
        print(f"capstan-ocp: error: {exc}", file=sys.stderr)
        return 2
    except CapstanError as exc:
        print(f"capstan-ocp: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
