"""What ``import capstan_ocp`` and a first solve load and build (issue 26: the first solve's wait).

Each check runs in a fresh interpreter (a subprocess), since the test session has long since
imported everything. The package imports its submodules on first use of a name (PEP 562,
``capstan_ocp/__init__.py``); a plotting, table, scipy or progress-bar library is imported only
by the function that uses it. A first ``co.solve`` builds only the problems it solves
(bench/first_solve.md): the one-pulley route's on the coarse and the default mesh, and the
cylinder's on the default mesh, whose Newton solver is not built, since the route's answer passes
Newton's first test on it.
"""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

#: Libraries that no solve needs: each costs start-up time (matplotlib alone ~0.3 s).
HEAVY = ("matplotlib", "pandas", "scipy", "tqdm", "dask", "xarray", "IPython", "concurrent.futures")

#: Submodules that a solve does not use: the plots (and what they draw with), the sweeps' process
#: pools, the fits, the SI helpers, the reference solutions (scipy's solve_bvp) and the whole-rod check.
UNUSED = ("capstan_ocp.plotting", "capstan_ocp.plot_routes", "capstan_ocp.plot_sweeps", "capstan_ocp.plot_parts",
          "capstan_ocp.label_placer", "capstan_ocp.sweeps", "capstan_ocp.fit", "capstan_ocp.fit_result",
          "capstan_ocp.units", "capstan_ocp.belts", "capstan_ocp.si_messages", "capstan_ocp.reference",
          "capstan_ocp.peer_bvp", "capstan_ocp.whole_rod", "capstan_ocp.files", "capstan_ocp.drives",
          "capstan_ocp.drive_string", "capstan_ocp.drive_sweeps", "capstan_ocp.drive_units", "capstan_ocp.plot_drives")


def _run(code: str) -> dict:
    """Run ``code`` in a fresh interpreter; it prints one JSON line last."""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


LOADED = """
import json, sys
print(json.dumps(sorted(m for m in sys.modules if m.split('.')[0] in {top} or m.startswith('capstan_ocp'))))
"""


def _loaded(before: str) -> set:
    tops = sorted({m.split(".")[0] for m in HEAVY})
    return set(_run(before + LOADED.format(top=tops)))


def test_import_loads_no_submodule_and_no_heavy_library():
    loaded = _loaded("import capstan_ocp\n")
    assert loaded == {"capstan_ocp"}, sorted(loaded)


def test_a_name_loads_its_module_only():
    loaded = _loaded("import capstan_ocp as co\nco.Scene\n")
    assert "capstan_ocp.scene" in loaded
    assert not loaded & {"capstan_ocp.solver", "capstan_ocp.assembler", *HEAVY}, sorted(loaded)


@pytest.mark.parametrize("call", ["co.solve(0.02, 5, 0.35)", "co.solve(0.02, 5, 0.35).stable",
                                  "co.solve(0.02, 5, 0.35, phi=2.0, error=False)"])
def test_a_first_solve_loads_no_heavy_library(call):
    loaded = _loaded(f"import capstan_ocp as co\n{call}\n")
    assert "capstan_ocp.solver" in loaded
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))
    assert not loaded & set(UNUSED), sorted(loaded & set(UNUSED))


def test_the_command_line_solve_loads_no_heavy_library():
    loaded = _loaded("from capstan_ocp.cli import main\nassert main(['solve', '0.02', '5', '0.35']) == 0\n")
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))
    assert not loaded & (set(UNUSED) - {"capstan_ocp.files"}), sorted(loaded & set(UNUSED))


def test_a_first_solve_builds_only_what_it_solves():
    """No IPOPT solver (the route's coarse rung is Newton's method, which converges here: IPOPT is
    built only where it does not), the route's NLP on its two meshes; neither the cylinder's Newton
    solvers nor its NLP on the coarse mesh (the error estimate's rung) are built."""
    out = _run("""
import json
import casadi as ca
import capstan_ocp as co
from capstan_ocp import assembler

built = {"nlpsol": [], "rootfinder": [], "assemble": []}
for name in ("nlpsol", "rootfinder"):
    def counted(label, *args, _f=getattr(ca, name), _n=name):
        built[_n].append(label)
        return _f(label, *args)
    setattr(ca, name, counted)
assemble = assembler.assemble
def counted_assemble(regime, mesh, *args):
    built["assemble"].append(f"{regime.name} {mesh.arm}/{mesh.arc}")
    return assemble(regime, mesh, *args)
assembler.assemble = counted_assemble
sol = co.solve(0.02, 5, 0.35)
assert sol.regime == "arc" and sol.error["ratio"] > 0
print(json.dumps(built))
""")
    assert out["nlpsol"] == [], out
    # At most the route's Newton solver (none if Newton's method is not a CasADi rootfinder);
    # never the cylinder's: the answer is the route's own (one result type, no carry to the
    # cylinder's NLP since 0.12), so the cylinder's regime is not even assembled.
    assert len(out["rootfinder"]) <= 1 and all("route" in name for name in out["rootfinder"]), out
    assert sorted(out["assemble"]) == ["route_arc 16/32", "route_arc 8/16"], out
