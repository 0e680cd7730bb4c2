"""The examples run as a user runs them, and say what their docstrings promise."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _run(name, tmp_path):
    proc = subprocess.run([sys.executable, str(EXAMPLES / name), str(tmp_path)], capture_output=True, text=True,
                          cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def _png(path):
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10_000


def test_solve_and_draw(tmp_path):
    out = _run("solve_and_draw.py", tmp_path)
    assert "fl/f0 = 2.19855144" in out and "point contact at s_a = 21.87" in out
    _png(tmp_path / "rod.png")


def test_sweep_table_plot(tmp_path):
    out = _run("sweep_table_plot.py", tmp_path)
    assert "f0* = 0.00348357" in out and "40 along f0: 40 admissible" in out
    _png(tmp_path / "sweep.png")
    assert (tmp_path / "sweep.csv").read_text().count("\n") == 41


def test_fit_friction_to_data(tmp_path):
    out = _run("fit_friction_to_data.py", tmp_path)
    mu, se = map(float, re.search(r"with bending: mu = ([\d.]+) \+- ([\d.]+)", out).groups())
    assert abs(mu - 0.15) < 3 * se and se < 0.005  # the data were made at mu = 0.15 with 1% noise
    median = float(re.search(r"\(median ([\d.]+)\)", out).group(1))
    assert median < mu - 0.01  # the classic estimate, blind to bending, is biased low
    _png(tmp_path / "fit.png")


def test_route_belt_drive(tmp_path):
    import capstan_ocp as co

    out = _run("route_belt_drive.py", tmp_path)
    assert "fl/f0 = 1.969089169" in out and "pulley 1: arc s = 285.5" in out
    scene = co.RouteScene.from_toml(EXAMPLES / "data" / "belt_route.toml")
    slope = float(re.search(r"d\(fl/f0\)/dmu1 = ([+\-\d.e]+)", out).group(1))
    assert slope == pytest.approx(co.solve_route(0.02, scene).sensitivities()["ratio"]["mu1"], rel=1e-3)
    stars = dict(map(lambda m: (int(m[0]), float(m[1])), re.findall(r"pulley (\d): point contact below f0 = ([\d.e-]+)", out)))
    assert stars.keys() == {0, 1} and stars[1] < stars[0]
    assert co.solve_route(stars[0] * 1.02, scene).kinds[0] == "arc"
    _png(tmp_path / "route.png")
    table = co.SweepResult.from_csv(tmp_path / "route_sweep.csv")  # the sweep's table, loaded back
    assert len(table) == 30 and table.transitions == pytest.approx(stars, rel=1e-5)


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.py")))
def test_every_example_has_a_test(name):
    tested = {"solve_and_draw.py", "sweep_table_plot.py", "fit_friction_to_data.py", "route_belt_drive.py"}
    assert name in tested
