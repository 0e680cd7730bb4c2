"""Today's answers, held at 1e-10 while the two drivers are merged into one (issue 24, step 1).

``tests/data/regression.json`` (written by ``bench/record_regression.py``, whose docstring lists
its scenes and says why each is there) holds, for every scene, the call (the function and its
arguments) and the answer the code gave when the table was recorded:

- ``co.solve``: the regime (``"point"`` or ``"arc"``), fl/f0, ``s_a`` or ``s_b``, ``s_c``,
  ``wrap``, and the alternatives (each its regime, fl/f0, arclengths and wrap);
- ``co.solve_route``: the contact kinds, fl/f0, each contact's ``s_a``, ``s_b``, ``s_c`` and
  ``wrap`` (null where a contact has none), and the alternatives likewise;
- ``co.transition_force``: f0*;
- or, when the call refused, the exception's class name.

Each row is re-solved here and compared: strings (regime, kinds, the exception class) exactly,
and every number ``x`` against its recorded value ``r`` by

    |x - r| <= max(1e-10 |r|, 1e-10),

relative at 1e-10, absolute at 1e-10 for values near zero (:func:`differences`). Alternatives are
compared in the order of :func:`answer_of` (by kinds, then fl/f0), so their number must agree too.

Which rows run:

- by default, a deterministic subset of the committed table that keeps this file within a few
  minutes with ``-n 2`` (:func:`default_rows`): every row that took less than :data:`SLOW`
  (1 s) when it was recorded (its ``seconds``), and every :data:`EVERY`-th (8th) of the slower
  rows of each group, in table order. The slow rows are the loads past half a turn
  (``phi > pi``) and the refusals near it: in the table of 2026-12-17 the subset is 1035 of
  1136 rows, 21 of the 62 past half a turn and 14 of the 39 refusals;
- every row with ``CAPSTAN_REGRESSION=full`` in the environment, e.g.
  ``CAPSTAN_REGRESSION=full pytest -n 2 tests/test_regression.py``.

With ``CAPSTAN_REGRESSION_DUMP=path`` each row's new answer is also appended to ``path`` as a JSON
line (``python bench/record_regression.py --compare tests/data/regression.json path`` then gives
the largest relative difference to the table, and the rows that differ in kind).
"""
from __future__ import annotations

import json
import math
import os
import warnings
from pathlib import Path

import pytest

import capstan_ocp as co

TABLE_PATH = Path(__file__).parent / "data" / "regression.json"

#: Relative tolerance, and the absolute one for values near zero.
RTOL = ATOL = 1e-10

#: Of the rows that took SLOW seconds or more when recorded, the default run keeps every EVERY-th
#: of each group (the full run keeps all).
SLOW = 1.0
EVERY = 8

FUNCTIONS = {"solve": lambda: co.solve, "solve_route": lambda: co.solve_route,
             "transition_force": lambda: co.transition_force}

#: The calls whose selection the table holds untested for stability (``stability=False``). The
#: table was recorded on release 0.6, which had no stability rule; since 0.7 an unstable answer
#: gives way to a stable alternative or is refused (docs/stability.md). The table pins the
#: selection that the drivers' merge moves; tests/test_stability.py and tests/test_wrap_angle.py
#: pin the rule. Run with the rule, two rows of the default subset change, both by design: the
#: levers at phi = 250 degrees, f0 = 1e-6 (fl/f0 = 0.558) and at 300 degrees, f0 = 0.01
#: (fl/f0 = 0.0299, the contact 1.1 from the end) are unstable and now refused.
UNTESTED = ("solve", "solve_route")

#: Rows of the table changed since it was recorded on 0.6, each a better answer, with the reason.
#: ``paths/contact=arc below f0* (refused)``: 0.6 refused the forced arc at f0 = 2e-3 < f0* with a
#: ConvergenceError after 40 s; since 0.7 it is a NoEquilibriumError at once, as the forced
#: point above f0* is (the arc's wrap would be negative there: tests/test_input_and_failure.py).
#: ``grid/d=20 mu=0.3 phi=200 f0=0.9f0*``, ``grid/d=20 mu=0.3 phi=300 f0=0.333f0*`` and
#: ``hard/phi=200 mu=0.35 0.5 f0* solve``: past half a turn 0.6's ``solve`` returned the equilibrium
#: of its own loading path and ``solve_route`` the string route's. Since 0.9.0 there is one rule, the
#: route's (docs/limits.md, "Two equilibria at one load"): in each of the three rows the answer and
#: the alternative swapped, each equal to its recorded value at 1e-10, and the row now gives what
#: ``solve_route`` gives on the same scene (the ``hard/... route`` row, unchanged).
#: ``paths/ipopt phi=200``: ``method="ipopt"`` is solved as a one-pulley route too, as the default
#: path is (since 0.9): the answer is unchanged at 1e-10, and it now lists the alternative that the
#: default path lists (the lever, fl/f0 = 7.7e-4: tests/test_route_solve.py).
CHANGED = ("paths/contact=arc below f0* (refused)", "grid/d=20 mu=0.3 phi=200 f0=0.9f0*",
           "grid/d=20 mu=0.3 phi=300 f0=0.333f0*", "hard/phi=200 mu=0.35 0.5 f0* solve", "paths/ipopt phi=200")


def route_as_data(route) -> dict:
    """A :class:`capstan_ocp.Route` as plain JSON data (the inverse of :func:`route_from_data`)."""
    return {"route": {"pulleys": [{"center": list(p.center), "d": p.d, "mu": p.mu, "side": p.side}
                                  for p in route.pulleys],
                      "pull0": list(route.pull0), "pullL": list(route.pullL)}}


def route_from_data(data: dict):
    """The :class:`capstan_ocp.Route` that :func:`route_as_data` wrote."""
    r = data["route"]
    return co.Route(tuple(co.Pulley(tuple(p["center"]), p["d"], p["mu"], p["side"]) for p in r["pulleys"]),
                    tuple(r["pull0"]), tuple(r["pullL"]))


def _number(x):
    """A float, or None for a missing value (None or NaN: JSON has no NaN)."""
    if x is None:
        return None
    x = float(x)
    return None if math.isnan(x) else x


def answer_of(function: str, result) -> dict:
    """What the table records of a call's result: plain data, NaN written as None.

    ``solve``: ``regime``, ``ratio`` (fl/f0), ``s_a``, ``s_b``, ``s_c``, ``wrap`` and
    ``alternatives`` (the same, each); ``solve_route``: ``kinds``, ``ratio``, ``contacts``
    (``kind``, ``s_a``, ``s_b``, ``s_c``, ``wrap`` of each pulley) and ``alternatives``;
    ``transition_force``: ``f0_star``. Alternatives are sorted by kinds, then fl/f0.
    """
    if function == "transition_force":
        return {"f0_star": _number(result)}
    if function == "solve":
        def one(s):
            return {"regime": s.regime, "ratio": _number(s.ratio), "s_a": _number(s.s_a), "s_b": _number(s.s_b),
                    "s_c": _number(s.s_c), "wrap": _number(s.wrap)}
        key = (lambda a: (a["regime"], a["ratio"]))
    elif function == "solve_route":
        def one(s):
            return {"kinds": list(s.kinds), "ratio": _number(s.ratio),
                    "contacts": [{"kind": c.kind, "s_a": _number(c.s_a), "s_b": _number(c.s_b),
                                  "s_c": _number(c.s_c), "wrap": _number(c.wrap)} for c in s.contacts]}
        key = (lambda a: (a["kinds"], a["ratio"]))
    else:
        raise ValueError(f"function must be one of {', '.join(FUNCTIONS)}, got {function!r}")
    out = one(result)
    out["alternatives"] = sorted((one(a) for a in result.alternatives), key=key)
    return out


def run(call: dict) -> dict:
    """Make a recorded call: ``{"answer": answer_of(...)}``, or ``{"refusal": class name}`` if it raised.

    ``call`` is ``{"function": name, "args": [...], "kwargs": {...}}``; an argument written as
    ``{"route": ...}`` is a route (:func:`route_from_data`). StrainWarning and
    MultipleEquilibriaWarning are silenced, as in tests/test_route_solve.py.
    """
    fun = FUNCTIONS[call["function"]]()
    args = [route_from_data(a) if isinstance(a, dict) and "route" in a else a for a in call["args"]]
    kwargs = dict(call["kwargs"])
    if call["function"] in UNTESTED:
        kwargs.setdefault("stability", False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", (co.StrainWarning, co.MultipleEquilibriaWarning, co.CompressionWarning,
                                         co.StabilityWarning, co.UntouchedPulleyWarning))
        try:
            result = fun(*args, **kwargs)
        except Exception as exc:  # a refusal is part of the answer; the class is recorded
            return {"refusal": type(exc).__name__}
    return {"answer": answer_of(call["function"], result)}


def differences(got, want, where: str = "") -> list:
    """Where ``got`` and ``want`` (plain data of :func:`answer_of`) differ: strings, None and lengths
    exactly, numbers beyond ``max(RTOL |want|, ATOL)``. An empty list when they agree."""
    if isinstance(want, dict):
        if not isinstance(got, dict) or set(got) != set(want):
            return [f"{where}: keys {sorted(got) if isinstance(got, dict) else got!r}, recorded {sorted(want)}"]
        return [d for k in want for d in differences(got[k], want[k], f"{where}.{k}")]
    if isinstance(want, list):
        if not isinstance(got, list) or len(got) != len(want):
            return [f"{where}: {got!r}, recorded {want!r}"]
        return [d for i, (g, w) in enumerate(zip(got, want)) for d in differences(g, w, f"{where}[{i}]")]
    if isinstance(want, float) and not isinstance(got, (str, bool)) and got is not None:
        if abs(got - want) <= max(RTOL * abs(want), ATOL):
            return []
        return [f"{where}: {got!r}, recorded {want!r} (relative difference {abs(got / want - 1):.2e})"
                if want else f"{where}: {got!r}, recorded 0"]
    return [] if got == want else [f"{where}: {got!r}, recorded {want!r}"]


def load_table(path: Path = TABLE_PATH) -> dict:
    """The recorded table."""
    return json.loads(path.read_text())


def default_rows(rows: list) -> list:
    """The default subset: every row recorded in less than :data:`SLOW` seconds, and every
    :data:`EVERY`-th of each group's slower rows, in table order."""
    out, seen = [], {}
    for row in rows:
        if row["seconds"] >= SLOW:
            k = seen.get(row["group"], 0)
            seen[row["group"]] = k + 1
            if k % EVERY:
                continue
        out.append(row)
    return out


def _rows() -> list:
    if not TABLE_PATH.exists():
        return []
    rows = load_table()["rows"]
    return rows if os.environ.get("CAPSTAN_REGRESSION") == "full" else default_rows(rows)


@pytest.mark.parametrize("row", _rows(), ids=lambda r: r["id"])
def test_recorded_answer(row):
    """The call gives the recorded answer (regime/kinds exactly, numbers to 1e-10), or refuses
    with the recorded exception class."""
    got = run(row["call"])
    if os.environ.get("CAPSTAN_REGRESSION_DUMP"):
        with open(os.environ["CAPSTAN_REGRESSION_DUMP"], "a") as f:  # one short write per row: O_APPEND
            f.write(json.dumps({"id": row["id"], **got}, allow_nan=False) + "\n")
    if "refusal" in row:
        assert got == {"refusal": row["refusal"]}, f"recorded a {row['refusal']}, now {got}"
        return
    assert "refusal" not in got, f"now refuses with {got.get('refusal')}; recorded {row['answer']}"
    found = differences(got["answer"], row["answer"])
    assert not found, "\n".join(found)


def test_table_is_there_and_plain():
    """The table exists, covers every group, and holds no NaN (JSON has none: a missing value is null)."""
    table = json.loads(TABLE_PATH.read_text(), parse_constant=lambda c: pytest.fail(f"{c} in the table"))
    groups = {r["group"] for r in table["rows"]}
    assert {"grid", "transition", "hard", "wrap", "routes", "paths"} <= groups
    assert table["version"] and table["commit"]


def test_a_difference_of_1e9_is_caught():
    """The comparison can fail: one stored number moved by 1e-9 relative, a regime, a kind or a
    missing alternative is each reported; the same answer is not."""
    want = {"regime": "arc", "ratio": 1.8, "s_a": None, "s_b": 17.4, "s_c": 23.5, "wrap": 2.6,
            "alternatives": [{"regime": "point", "ratio": 1.5, "s_a": 20.0, "s_b": None, "s_c": None, "wrap": 0.0}]}
    assert differences(json.loads(json.dumps(want)), want) == []
    for path, value in ((("s_b",), 17.4 * (1 + 1e-9)), (("ratio",), 1.8 * (1 - 1e-9)),
                        (("alternatives", 0, "s_a"), 20.0 * (1 + 1e-9)), (("regime",), "point"),
                        (("wrap",), 2.6 * (1 + 1e-9)), (("s_a",), 0.0)):
        got = json.loads(json.dumps(want))
        target = got
        for k in path[:-1]:
            target = target[k]
        target[path[-1]] = value
        assert differences(got, want), path
    assert differences({**want, "alternatives": []}, want)
    near_zero = {"wrap": 0.0}
    assert differences({"wrap": 5e-11}, near_zero) == [] and differences({"wrap": 2e-10}, near_zero)
