"""Example 2: sweep the load, read the table, and plot fl/f0 with the transition force.

A continuation sweep over 40 loads from 3e-4 to 0.1 EA at d = 5, mu = 0.35: the regime changes from a contact
point to a contact arc at the transition force f0*, located directly. The table goes to CSV (and
to a pandas DataFrame when pandas is installed), and loads back.

Run: ``python examples/sweep_table_plot.py [OUT_DIR]`` (writes sweep.csv and sweep.png).
"""
import sys
from pathlib import Path

import numpy as np

import capstan_ocp as co

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

res = co.sweep(np.geomspace(3e-4, 0.1, 40), 5.0, 0.35)
print(repr(res))
print(f"\nf0* = {res.f0_star:.8f}; regimes: {', '.join(sorted(set(res.column('regime'))))}")
i = int(np.argmax(res.ratio))
print(f"largest fl/f0 = {res.ratio[i]:.6f} at f0 = {res.f0[i]:.4g}; "
      f"worst estimated error {np.nanmax(res.column('error_ratio')):.1e}")

res.to_csv(out / "sweep.csv")
back = co.SweepResult.from_csv(out / "sweep.csv")
assert np.array_equal(back.ratio, res.ratio)
try:
    df = res.to_pandas()
    print("\n" + df[["f0", "regime", "ratio", "wrap", "s_b", "s_c"]].tail(5).to_string(index=False))
except ImportError:
    print("(pandas is not installed: pip install 'capstan_ocp[pandas]' for DataFrames)")

ax = res.plot()  # fl/f0 against f0, f0* marked, the classic law dotted
ax.figure.savefig(out / "sweep.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'sweep.csv'}, {out / 'sweep.png'}")
