"""Timing and check: the rows of the regression table past half a turn (phi > pi), on 2 processes.

Each row of ``tests/data/regression.json`` whose phi exceeds pi (62 in the table of 2026-12-17)
is re-solved as ``tests/test_regression.py`` does, and compared with its recorded answer at
1e-10; the script prints each row's time and the rows that differ, then the total. A row id
fragment as the argument keeps the rows that contain it.

Run: ``python bench/regression_rows_past_pi.py [FRAGMENT]``
"""
from __future__ import annotations

import math
import sys
import time
import warnings
from multiprocessing import Pool
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
import test_regression as tr  # noqa: E402


def one(row: dict) -> tuple:
    warnings.simplefilter("ignore")
    t = time.perf_counter()
    got = tr.run(row["call"])
    dt = time.perf_counter() - t
    if "refusal" in row or "refusal" in got:
        same = got == {"refusal": row.get("refusal")}
        return row["id"], [] if same else [f"recorded {row.get('refusal', 'an answer')}, now {got.get('refusal', 'an answer')}"], dt
    return row["id"], tr.differences(got["answer"], row["answer"]), dt


def main(fragment: str = "") -> None:
    rows = [r for r in tr.load_table()["rows"] if (r.get("phi") or math.pi) > math.pi + 1e-9 and fragment in r["id"]]
    with Pool(2) as pool:
        res = pool.map(one, rows, chunksize=1)
    for rid, diff, dt in res:
        print(f"{dt:6.2f} s  {rid}  {'OK' if not diff else diff[:2]}")
    bad = sum(1 for _, diff, _ in res if diff)
    print(f"{len(rows)} rows past half a turn, {bad} differ; {sum(dt for *_, dt in res):.1f} s of solves")


if __name__ == "__main__":
    main(*sys.argv[1:2])
