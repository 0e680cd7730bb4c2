"""Example 3: friction from measured forces, with bending, against the classic estimate.

``data/measured_forces.csv`` holds pairs (F0, FL) in newtons for the spring-steel belt of the
paper's Section 7 (E = 155.8 GPa, 0.20 x 9.95 mm, 0.696 m) on a 50 mm cylinder. They are synthetic:
made by this model at mu = 0.15 with 1% seeded log-normal noise (``--make-data`` writes them
again), so the answer is known. The classic capstan estimate ln(FL/F0)/pi ignores bending and
comes out low at small loads; the fit with the elastica recovers mu.

Run: ``python examples/fit_friction_to_data.py [OUT_DIR]`` (writes fit.png);
``python examples/fit_friction_to_data.py --make-data`` rewrites the CSV.
"""
import csv
import sys
from pathlib import Path

import numpy as np

import capstan_ocp as co

DATA = Path(__file__).with_name("data") / "measured_forces.csv"
belt = co.BELTS["steel"]

if "--make-data" in sys.argv:
    F0 = np.geomspace(0.5, 40.0, 12)
    FL = np.array([co.solve_si(belt, F, mu=0.15).FL for F in F0])
    FL *= np.exp(0.01 * np.random.default_rng(7).standard_normal(F0.size))
    with open(DATA, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["F0", "FL"])
        w.writerows([[f"{a:.6g}", f"{b:.6g}"] for a, b in zip(F0, FL)])
    print(f"wrote {DATA}")
    sys.exit(0)

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)
with open(DATA, newline="") as fh:
    rows = list(csv.DictReader(fh))
F0 = np.array([float(r["F0"]) for r in rows])
FL = np.array([float(r["FL"]) for r in rows])

fit = co.fit_friction_si(belt, F0, FL, D=0.050)
print(fit.summary())
print(f"\nwith bending: mu = {fit.mu:.4f} +- {fit.se:.4f}  (the data were made at mu = 0.15)")
print(f"classic capstan estimates ln(FL/F0)/pi: {fit.mu_classic.min():.4f} to {fit.mu_classic.max():.4f} "
      f"(median {np.median(fit.mu_classic):.4f})")

ax = fit.plot()
ax.figure.savefig(out / "fit.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'fit.png'}")
