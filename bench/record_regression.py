"""Record today's answers in tests/data/regression.json, the table tests/test_regression.py holds at 1e-10.

Issue 24, step 1: before solver.py and route_solver.py are merged into one driver, every
scene below is solved with the code as it stands, and its call and answer are written down
(the answer's fields: tests/test_regression.py, :func:`answer_of`). The groups:

``transition`` (36 rows: f0* of each scene and angle below) and ``grid``: the 108-load grid of the 0.6 notes, reconstructed (the script that
    made it is lost; docs/routes.md and CHANGELOG 0.5/0.6 describe it: phi from 30 to 300
    degrees, d = 1 to 250, mu = 1e-4 to 2, the extensible rod). Six scenes (:data:`GRID_SCENES`):
    (d, mu) = (1, 1), (250, 0.15) on the long belt (ell = 3480), (5, 1e-4), (5, 2) and (20, 0.3),
    all at xi = 1/12, and (5, 0.35) at xi = 1/16 as the extensible rod; six angles
    (:data:`GRID_DEGREES`); three loads each, f0*/3, 0.9 f0* and 3 f0* (:data:`GRID_LOADS`), with
    f0* the transition load of the scene at that angle (``co.transition_force``, a ``transition``
    row of its own), or at 180 degrees where it is refused: 6 x 6 x 3 = 108 loads, each a
    ``co.solve`` call (default arguments otherwise: error estimate on). Past half a turn (200 to
    300 degrees) one load of the three is recorded per scene and angle, ``GRID_LOADS[(i + j) % 3]``
    for scene i and angle j (so each side of f0* is covered), and the belt only at 200 degrees:
    54 + 16 = 70 loads (``--all`` records all 108).
``hard``: the 68 hard scenes of bench/scan_one_pulley_routes.py (its ``scenes()``: 12 stiff
    scenes, 36 of the string limit, 20 of wrap angles at f0*/2 and 3 f0*/2), each as
    ``co.solve`` and as ``co.solve_route(f0, Route.single(d, mu, phi), xi, ell)``, as that
    scan calls them.
``wrap``: the wrap-angle scan of bench/scan_wrap_angle.py (its DEGREES, SCENES, FRICTION, LOADS;
    ``co.solve(..., error=False)`` as it calls it). From 10 to 180 degrees every point (6 x 117);
    past half a turn (200, 250 and 300 degrees: :data:`WRAP_PAST_PI`) d = 5 at mu = 0.35 at every
    4th load (1e-6, 1e-4, 1e-2, 1), and d = 1 at mu = 1 at 1e-4 and 1e-2: 18 points (``--all``:
    every angle past 180, d = 1 and d = 5, every mu, every 4th load, 120 points). The steel belt
    past half a turn is left out: at 250 degrees and mu = 0.35 one of its solves took 26 to 216 s
    (one of d = 1 or 5 there, up to 33 s), on the shared 2-core machine of the first recording.

Past half a turn is where the time goes: in the recording of 2026-12-17 (1136 rows, 1231 s on 2
processes, machine load about 12), the 62 rows past half a turn took 1402 s of the 2387 s of
solving, up to 130 s each; the other 1074 rows, 0.05 to 40 s (the refusals at 135 and 180
degrees are the slow ones). Each row's ``seconds`` is in the table.
``routes``: the route scan of bench/scan_routes.py (its POSITIONS, SIDES, IDLERS, LOADS, ELL and
    ``route_of``; ``co.solve_route(f0, route, ell=ELL)``), all 144 scenes.
``paths``: the calls that do not go through the one-pulley route today and that the merge
    moves (:data:`PATHS`): static scenes (mu = 0, the half rod), ``method="ipopt"``,
    ``contact=`` (admissible and refused), ``sign_conditions="nlp"``, ``tol=``, and
    ``solve_route(method="newton")``.

Rows are solved on ``--jobs`` processes (default 2), each row cold in whatever state its process
is in: the test re-solves them in another order, so a row whose answer depended on what its
process solved before would show there.

Run (from the repository root): ``PYTHONPATH=$PWD python bench/record_regression.py
[--out tests/data/regression.json] [--jobs 2] [--all]``; and to compare two recordings,
``python bench/record_regression.py --compare A.json B.json`` (the largest relative difference of
any number, and every row whose regime, kinds or refusal differ). B may also be the JSON lines
that ``CAPSTAN_REGRESSION_DUMP=B pytest tests/test_regression.py`` writes.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import itertools
import json
import math
import multiprocessing
import subprocess
import sys
import time
from pathlib import Path

import capstan_ocp as co
from tests.test_regression import TABLE_PATH, route_as_data, run

import scan_one_pulley_routes
import scan_routes
import scan_wrap_angle

DEG = math.pi / 180

#: The grid's scenes: name -> (d, mu, xi, ell, extensible).
GRID_SCENES = {"d=1 mu=1": (1.0, 1.0, 1 / 12, 40.0, False), "d=250 mu=0.15": (250.0, 0.15, 1 / 12, 3480.0, False),
               "d=5 mu=1e-4": (5.0, 1e-4, 1 / 12, 40.0, False), "d=5 mu=2": (5.0, 2.0, 1 / 12, 40.0, False),
               "d=20 mu=0.3": (20.0, 0.3, 1 / 12, 100.0, False),
               "d=5 mu=0.35 xi=1/16 extensible": (5.0, 0.35, 1 / 16, 40.0, True)}
GRID_DEGREES = (30, 90, 180, 200, 250, 300)
#: Loads as multiples of f0*: both sides of it, one close below.
GRID_LOADS = (1 / 3, 0.9, 3.0)

#: Past half a turn the wrap-angle scan keeps every 4th load, and these (scene, mu, loads).
WRAP_PAST_PI_LOADS = scan_wrap_angle.LOADS[::4]
WRAP_PAST_PI = {200: None, 250: None, 300: None}  # every such angle: the same points
WRAP_PAST_PI_POINTS = (("d=5", 0.35, WRAP_PAST_PI_LOADS), ("d=1", 1.0, WRAP_PAST_PI_LOADS[1:3]))

#: The paths the merge moves: (name, function, args, kwargs).
PATHS = [
    ("static d=5 f0=0.02", "solve", [0.02, 5.0, 0.0], {}),
    ("static d=5 f0=2e-3 phi=90", "solve", [2e-3, 5.0, 0.0], {"phi": 90 * DEG}),
    ("static d=1 f0=0.3 phi=250", "solve", [0.3, 1.0, 0.0], {"phi": 250 * DEG}),
    ("static belt f0=1e-4", "solve", [1e-4, 250.0, 0.0], {"ell": 3480.0}),
    ("static extensible f0=0.1", "solve", [0.1, 5.0, 0.0], {"extensible": True}),
    ("static tol=1e-8", "solve", [0.02, 5.0, 0.0], {"tol": 1e-8}),
    ("ipopt arc", "solve", [0.02, 5.0, 0.35], {"method": "ipopt"}),
    ("ipopt point", "solve", [2e-3, 5.0, 0.35], {"method": "ipopt"}),
    ("ipopt phi=90", "solve", [0.02, 5.0, 0.35], {"phi": 90 * DEG, "method": "ipopt"}),
    ("ipopt phi=200", "solve", [3e-3, 5.0, 0.35], {"phi": 200 * DEG, "method": "ipopt"}),
    ("ipopt static", "solve", [0.02, 5.0, 0.0], {"method": "ipopt"}),
    ("ipopt transition_force", "transition_force", [5.0, 0.35], {"method": "ipopt"}),
    ("contact=arc above f0*", "solve", [0.02, 5.0, 0.35], {"contact": "arc"}),
    ("contact=point below f0*", "solve", [2e-3, 5.0, 0.35], {"contact": "point"}),
    ("contact=point above f0* (refused)", "solve", [0.02, 5.0, 0.35], {"contact": "point"}),
    ("contact=arc below f0* (refused)", "solve", [2e-3, 5.0, 0.35], {"contact": "arc"}),
    ("contact=arc phi=90", "solve", [0.05, 5.0, 0.35], {"phi": 90 * DEG, "contact": "arc"}),
    ("contact=point static", "solve", [2e-3, 5.0, 0.0], {"contact": "point"}),
    ("nlp arc", "solve", [0.02, 5.0, 0.35], {"sign_conditions": "nlp"}),
    ("nlp point", "solve", [2e-3, 5.0, 0.35], {"sign_conditions": "nlp"}),
    ("nlp phi=90", "solve", [0.02, 5.0, 0.35], {"phi": 90 * DEG, "sign_conditions": "nlp"}),
    ("nlp static", "solve", [0.02, 5.0, 0.0], {"sign_conditions": "nlp"}),
    ("nlp ipopt", "solve", [0.02, 5.0, 0.35], {"sign_conditions": "nlp", "method": "ipopt"}),
    ("tol=1e-8 arc", "solve", [0.02, 5.0, 0.35], {"tol": 1e-8}),
    ("tol=1e-8 point", "solve", [2e-3, 5.0, 0.35], {"tol": 1e-8}),
    ("error=False", "solve", [0.02, 5.0, 0.35], {"error": False}),
    ("route newton", "solve_route", [0.02, route_as_data(co.Route.single(5.0, 0.35))], {"ell": 40.0, "method": "newton"}),
    ("route tol=1e-8", "solve_route", [0.02, route_as_data(co.Route.single(5.0, 0.35))], {"ell": 40.0, "tol": 1e-8}),
    # (ell = 400 was solve_route's default before 0.7; the default is now 40 for one pulley, routes.default_length)
    ("route ell=400 (the default before 0.7)", "solve_route", [0.02, route_as_data(co.Route.single(5.0, 0.35))],
     {"ell": 400.0}),
    ("route extensible", "solve_route", [0.02, route_as_data(co.Route.single(5.0, 0.35))],
     {"ell": 40.0, "extensible": True}),
]


def _row(group: str, name: str, function: str, args: list, kwargs: dict, phi: float | None) -> dict:
    return {"id": f"{group}/{name}", "group": group, "phi": phi,
            "call": {"function": function, "args": args, "kwargs": kwargs}}


def transition_rows() -> list:
    """f0* of every scene and angle of the grid."""
    rows = []
    for (name, (d, mu, xi, ell, ext)), deg in itertools.product(GRID_SCENES.items(), GRID_DEGREES):
        rows.append(_row("transition", f"{name} phi={deg}", "transition_force", [d, mu],
                         {"xi": xi, "ell": ell, "phi": deg * DEG, "extensible": ext}, deg * DEG))
    return rows


def grid_rows(stars: dict, every: bool = False) -> list:
    """The 108-load grid; ``stars[(scene name, deg)]`` is f0* there (None if refused). Past half a
    turn one load per scene and angle, and the belt at 200 degrees only, unless ``every``."""
    rows = []
    for (i, (name, (d, mu, xi, ell, ext))), (j, deg) in itertools.product(enumerate(GRID_SCENES.items()),
                                                                          enumerate(GRID_DEGREES)):
        star = stars[(name, deg)] if stars[(name, deg)] is not None else stars[(name, 180)]
        for k in GRID_LOADS:
            if deg > 180 and not every and (k != GRID_LOADS[(i + j) % 3] or (d == 250.0 and deg > 200)):
                continue
            rows.append(_row("grid", f"{name} phi={deg} f0={k:.3g}f0*", "solve", [k * star, d, mu],
                             {"xi": xi, "ell": ell, "phi": deg * DEG, "extensible": ext}, deg * DEG))
    return rows


def hard_rows() -> list:
    """bench/scan_one_pulley_routes.py's scenes, by co.solve and as a one-pulley route."""
    rows = []
    for name, f0, d, mu, xi, ell, phi in scan_one_pulley_routes.scenes():
        rows.append(_row("hard", f"{name} solve", "solve", [f0, d, mu], {"xi": xi, "ell": ell, "phi": phi}, phi))
        rows.append(_row("hard", f"{name} route", "solve_route", [f0, route_as_data(co.Route.single(d, mu, phi)), xi,
                                                                   ell], {}, phi))
    return rows


def wrap_rows(every: bool = False) -> list:
    """bench/scan_wrap_angle.py's points (past half a turn, the subset of the module docstring,
    or with ``every`` d = 1 and 5 at every mu and every 4th load)."""
    rows = []
    for deg in scan_wrap_angle.DEGREES:
        phi = math.radians(deg)
        if deg <= 180:
            points = [(name, mu, scan_wrap_angle.LOADS) for name in scan_wrap_angle.SCENES
                      for mu in scan_wrap_angle.FRICTION]
        elif every:
            points = [(name, mu, WRAP_PAST_PI_LOADS) for name in ("d=1", "d=5") for mu in scan_wrap_angle.FRICTION]
        elif deg in WRAP_PAST_PI:
            points = WRAP_PAST_PI_POINTS
        else:
            continue
        for name, mu, loads in points:
            sc = scan_wrap_angle.SCENES[name]
            for f0 in loads:
                rows.append(_row("wrap", f"phi={deg} {name} mu={mu:g} f0={f0:.3g}", "solve",
                                 [float(f0), sc["d"], mu], {"ell": sc["ell"], "phi": phi, "error": False}, phi))
    return rows


def route_rows() -> list:
    """bench/scan_routes.py's grid of two-pulley routes."""
    rows = []
    for pos, side, (d1, mu1), f0 in itertools.product(scan_routes.POSITIONS, scan_routes.SIDES, scan_routes.IDLERS,
                                                      scan_routes.LOADS):
        route = scan_routes.route_of(pos, side, d1, mu1)
        rows.append(_row("routes", f"idler at {pos[0]:g},{pos[1]:g} {side} d1={d1:g} mu1={mu1:g} f0={f0:.3g}",
                         "solve_route", [float(f0), route_as_data(route)], {"ell": scan_routes.ELL}, None))
    return rows


def path_rows() -> list:
    rows = []
    for name, function, args, kwargs in PATHS:
        phi = kwargs.get("phi", math.pi)
        rows.append(_row("paths", name, function, args, kwargs, phi))
    return rows


def record(row: dict) -> dict:
    """Solve one row: the row with ``answer`` or ``refusal``, and ``seconds``."""
    t = time.perf_counter()
    out = run(row["call"])
    return {**row, **out, "seconds": round(time.perf_counter() - t, 3)}


def record_all(rows: list, jobs: int, log) -> list:
    """Every row, on ``jobs`` processes, the slowest first (past half a turn); returned in the given order."""
    order = sorted(range(len(rows)), key=lambda i: not (rows[i]["phi"] or 0) > math.pi)
    done = [None] * len(rows)
    with cf.ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {pool.submit(record, rows[i]): i for i in order}
        for n, fut in enumerate(cf.as_completed(futures), 1):
            i = futures[fut]
            done[i] = fut.result()
            r = done[i]
            what = r.get("refusal") or r["answer"].get("regime") or r["answer"].get("kinds") \
                or r["answer"].get("f0_star")
            print(f"{n:4d}/{len(rows)} {r['seconds']:7.2f} s  {r['id']}: {what}", file=log, flush=True)
    return done


def _commit() -> str:
    root = Path(__file__).resolve().parent.parent
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "capstan_ocp"], cwd=root, capture_output=True,
                           text=True).stdout.strip()
    return head + (" (capstan_ocp/ modified)" if dirty else "")


def main(out: Path, jobs: int, every: bool) -> None:
    t0 = time.perf_counter()
    stars_rows = record_all(transition_rows(), jobs, sys.stdout)
    stars = {}
    for r, (name, deg) in zip(stars_rows, itertools.product(GRID_SCENES, GRID_DEGREES)):
        stars[(name, deg)] = r["answer"]["f0_star"] if "answer" in r else None
    rows = grid_rows(stars, every) + hard_rows() + wrap_rows(every) + route_rows() + path_rows()
    rows = stars_rows + record_all(rows, jobs, sys.stdout)
    ids = [r["id"] for r in rows]
    assert len(set(ids)) == len(ids), "row ids must be unique"
    table = {"version": co.__version__, "commit": _commit(),
             "made": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
             "how": f"PYTHONPATH=$PWD python bench/record_regression.py --jobs {jobs}{' --all' * every} "
                    f"({time.perf_counter() - t0:.0f} s)",
             "rows": rows}
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(table, indent=1, allow_nan=False) + "\n")
    count = {}
    for r in rows:
        key = "refusal" if "refusal" in r else "answer"
        count[key] = count.get(key, 0) + 1
    print(f"{len(rows)} rows in {time.perf_counter() - t0:.0f} s: {count}; written to {out}")


def _numbers(a, b, where=""):
    """(relative difference, where) of every number of two answers of the same shape; strings that
    differ give (inf, where)."""
    if isinstance(a, dict) and isinstance(b, dict) and set(a) == set(b):
        return [x for k in a for x in _numbers(a[k], b[k], f"{where}.{k}")]
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [x for i, (p, q) in enumerate(zip(a, b)) for x in _numbers(p, q, f"{where}[{i}]")]
    if isinstance(a, float) and isinstance(b, float):
        return [(abs(a - b) / max(abs(b), 1e-300) if abs(b) > 1e-10 else abs(a - b), where)]
    return [] if a == b else [(math.inf, where)]


def _rows_of(path: Path) -> list:
    """The rows of a recorded table, or of the JSON lines of a test run (CAPSTAN_REGRESSION_DUMP)."""
    text = Path(path).read_text()
    try:
        return json.loads(text)["rows"]
    except json.JSONDecodeError:
        return [json.loads(line) for line in text.splitlines() if line.strip()]


def compare(path_a: Path, path_b: Path) -> None:
    """The largest relative difference between two recordings, and the rows whose answers differ in kind."""
    rows_a, rows_b = (_rows_of(p) for p in (path_a, path_b))
    rows_b = {r["id"]: r for r in rows_b}
    worst, differ, both = (0.0, ""), [], 0
    for ra in rows_a:
        rb = rows_b.get(ra["id"])
        if rb is None:
            continue
        both += 1
        pa = {k: ra[k] for k in ("answer", "refusal") if k in ra}
        pb = {k: rb[k] for k in ("answer", "refusal") if k in rb}
        for diff, where in _numbers(pa, pb):
            if diff == math.inf:
                differ.append(f"{ra['id']}{where}")
            elif diff > worst[0]:
                worst = (diff, f"{ra['id']}{where}")
    print(f"{both} rows in both: largest relative difference {worst[0]:.2e} ({worst[1] or '-'}); "
          f"{len(differ)} differ in regime, kinds, refusal or shape")
    for line in differ:
        print("   ", line)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=TABLE_PATH)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--all", action="store_true", help="every load past half a turn (docstring)")
    ap.add_argument("--compare", nargs=2, type=Path, metavar=("A", "B"), help="compare two recordings instead")
    args = ap.parse_args()
    if args.compare:
        compare(*args.compare)
    else:
        main(args.out, args.jobs, args.all)
