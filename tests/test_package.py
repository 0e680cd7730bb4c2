"""The files every package has, the version, and what the wheel installs."""
import subprocess
import sys
import tomllib
from pathlib import Path

import capstan_ocp as co
from capstan_ocp.cli import main

ROOT = Path(__file__).resolve().parents[1]


def test_version_is_single_sourced(capsys):
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert "version" in meta["dynamic"] and "version" not in meta
    from importlib.metadata import version

    assert version("capstan_ocp") == co.__version__
    try:
        main(["--version"])
    except SystemExit as exc:  # argparse's version action exits 0
        assert exc.code == 0
    assert capsys.readouterr().out.strip() == f"capstan-ocp {co.__version__}"
    assert f"## {co.__version__} " in (ROOT / "CHANGELOG.md").read_text()


def test_license_and_typing():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert meta["project"]["license"] == "MIT"  # the SPDX form
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert (Path(co.__file__).parent / "py.typed").exists()
    assert "py.typed" in meta["tool"]["setuptools"]["package-data"]["capstan_ocp"]


def test_only_capstan_ocp_is_installed():
    """``problems`` is the folder of scripts, not an installed package; the library imports nothing from it."""
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert all(p.split(".")[0] == "capstan_ocp" for p in meta["tool"]["setuptools"]["packages"])
    for path in Path(co.__file__).parent.rglob("*.py"):
        text = path.read_text()
        assert "from problems" not in text and "import problems" not in text, path
    code = "import sys; sys.path = [p for p in sys.path if p not in ('', '.')]; import capstan_ocp.cli, " \
           "capstan_ocp.plotting, capstan_ocp.sweeps; print('problems' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/")
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


def test_a_figure_script_reproduces_its_figure(tmp_path):
    """Running a figure script twice writes the same bytes: nothing in a figure depends on the run
    (the design map's title held its run time)."""
    from problems import design_map

    a = design_map.main(out_dir=tmp_path / "a", quick=True).read_bytes()
    b = design_map.main(out_dir=tmp_path / "b", quick=True).read_bytes()
    assert a == b


def test_the_command_line_imports_only_what_a_solve_uses():
    """`capstan-ocp solve` loads no plotting, table, scipy or progress-bar library, nor the sweeps'
    process pools: they cost start-up time that a solve does not need."""
    code = """
import sys
from capstan_ocp.cli import main
assert main(["solve", "0.02", "5", "0.35"]) == 0
heavy = ("matplotlib", "pandas", "scipy", "tqdm", "xarray", "concurrent.futures", "capstan_ocp.sweeps",
         "capstan_ocp.fit", "capstan_ocp.units")
print("heavy:" + ",".join(m for m in heavy if m in sys.modules))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "heavy:", out.stdout


def test_a_patch_of_the_route_solver_before_solver_is_imported_does_not_stick():
    """co.solve looks the route's solve up at the call: a test that patched
    route_solver.solve_route (the CLI's tests do) before capstan_ocp.solver was first imported
    left co.solve calling the fake for the rest of the session (five tests failed in one order)."""
    import subprocess
    import sys

    code = (
        "import capstan_ocp.route_solver as rs\n"
        "real = rs.solve_route\n"
        "rs.solve_route = lambda *a, **k: (_ for _ in ()).throw(RuntimeError('the fake'))\n"
        "import capstan_ocp.solver\n"
        "rs.solve_route = real\n"
        "import capstan_ocp as co\n"
        "print(round(co.solve(0.02, 5.0, 0.35, error=False).ratio, 6))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0 and out.stdout.strip() == "2.198551", out.stderr[-300:]
