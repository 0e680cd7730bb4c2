"""Every figure script's main() runs on a reduced grid and writes a PNG, whatever the backend."""
import importlib
import subprocess
import sys

import pytest

import problems


@pytest.mark.parametrize("name", problems.SCRIPTS)
def test_figure_script_main(tmp_path, name):
    path = importlib.import_module(f"problems.{name}").main(out_dir=tmp_path, quick=True)
    assert path.parent == tmp_path and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size > 10_000


def test_drawing_leaves_the_users_backend_alone(tmp_path):
    """Figures are drawn on matplotlib Figure objects: the process's backend stays what the user set
    (a notebook keeps its own). Checked in a fresh interpreter that picks the 'pdf' backend first."""
    code = f"""
import matplotlib
matplotlib.use("pdf")
import numpy as np
import problems.phi_rods
from capstan_ocp.fit import fit_friction
from capstan_ocp.fit_result import plot_fit
import capstan_ocp as co
problems.phi_rods.main(out_dir={str(tmp_path)!r}, quick=True)
f0 = np.array([5e-3, 1e-2, 2e-2])
fit = fit_friction(f0, np.array([co.solve(f, 5.0, 0.35).fl for f in f0]), 5.0, mu0=0.3)
plot_fit(fit, {str(tmp_path / "fit.png")!r})
assert matplotlib.get_backend() == "pdf", matplotlib.get_backend()
"""
    root = __import__("pathlib").Path(__file__).resolve().parents[1]  # where problems/ is
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "fit.png").stat().st_size > 0 and (tmp_path / "phi_rods.png").stat().st_size > 0
