"""Which recorded loads the cylinder's own selection still serves after the one-pulley route fails.

``co.solve`` asks :func:`capstan_ocp.cylinder_select.by_the_cylinder` before it refuses a sliding
load that the route's solve refused. This script runs the regression table's ``solve`` rows
(tests/data/regression.json) with that call watched, and lists every row that reached it: whether
the cylinder's selection rescued the load (and by which start) or refused it too, and its time.

    PYTHONPATH=$PWD python bench/cylinder_fallback.py                # every solve row, 2 processes
    PYTHONPATH=$PWD python bench/cylinder_fallback.py --rows ID,ID   # those rows, timed
    PYTHONPATH=$PWD python bench/cylinder_fallback.py --rows ID,ID --without   # with no fallback

``--without`` raises the route's failure instead of asking the cylinder (what deleting the
fallback would do), and says whether each row still gives its recorded answer.
"""
from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import test_regression as T  # noqa: E402  (the table and its runner)

from capstan_ocp import solver  # noqa: E402

_ORIGINAL = solver.by_the_cylinder


def _watched(hits: list, without: bool):
    def by_the_cylinder(scene, mesh, guess, contact, error, tol, method, sign_conditions, route_failure):
        if scene.static or route_failure is None:
            return _ORIGINAL(scene, mesh, guess, contact, error, tol, method, sign_conditions, route_failure)
        if without:
            hits.append(("raised", 0.0, ""))
            raise route_failure
        t = time.perf_counter()
        try:
            sol = _ORIGINAL(scene, mesh, guess, contact, error, tol, method, sign_conditions, route_failure)
        except Exception as exc:
            hits.append(("refused", time.perf_counter() - t, type(exc).__name__))
            raise
        hits.append(("rescued", time.perf_counter() - t, sol.stats.get("start") or sol.stats.get("cold_start")))
        return sol
    return by_the_cylinder


def _run(rows: list, without: bool) -> list:
    hits, out = [], []
    solver.by_the_cylinder = _watched(hits, without)
    for row in rows:
        hits.clear()
        t = time.perf_counter()
        got = T.run(row["call"])
        total = time.perf_counter() - t
        want = {k: row[k] for k in ("answer", "refusal") if k in row}
        out.append((row["id"], total, tuple(hits[0]) if hits else None, not T.differences(got, want)))
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rows", help="comma-separated row ids (default: every solve row)")
    ap.add_argument("--without", action="store_true", help="raise the route's failure instead of the fallback")
    ap.add_argument("--processes", type=int, default=2)
    args = ap.parse_args(argv)
    table = [r for r in T.load_table()["rows"] if r["call"]["function"] == "solve"]
    if args.rows:
        wanted = args.rows.split(",")
        table = [r for r in table if r["id"] in wanted]
    parts = [table[k::args.processes] for k in range(args.processes)]
    with ProcessPoolExecutor(args.processes) as pool:
        results = [r for part in pool.map(_run, parts, [args.without] * len(parts)) for r in part]
    shown = results if args.rows else [r for r in results if r[2] is not None]
    print(f"{len(table)} solve rows; {sum(r[2] is not None for r in results)} reached the cylinder's selection")
    for rid, total, hit, same in shown:
        what = "-" if hit is None else f"{hit[0]} ({hit[1]:.2f} s{', ' + str(hit[2]) if hit[2] else ''})"
        print(f"{rid:45s} {total:7.2f} s  {what}  {'recorded answer' if same else 'DIFFERS from the record'}")


if __name__ == "__main__":
    main()
