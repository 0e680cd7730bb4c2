"""The command line: output, JSON, files, and exit statuses."""
import json
import subprocess
import sys

import pytest

from capstan_ocp.cli import main


def test_solve_prints_regime_ratio_and_geometry(capsys):
    assert main(["solve", "0.02", "5", "0.35"]) == 0
    out = capsys.readouterr().out
    assert "regime   arc" in out and "fl/f0    2.19855144" in out and "s_b, s_c 17.398849, 23.523124" in out


def test_solve_json(capsys):
    assert main(["solve", "2e-3", "5", "0.35", "--xi", "1/12", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["regime"] == "point" and round(d["s_a"], 2) == 21.87


def test_transition(capsys):
    assert main(["transition", "5", "0"]) == 0
    assert abs(float(capsys.readouterr().out) - 0.004631671255) < 1e-11


def test_sweep_writes_files(tmp_path, capsys):
    csv, npz, png = tmp_path / "a.csv", tmp_path / "a.npz", tmp_path / "a.png"
    assert main(["sweep", "5", "0.35", "--f0", "1e-3", "2e-2", "--n", "5", "--out", str(csv),
                 "--npz", str(npz), "--plot", str(png)]) == 0
    assert "5/5 loads solved" in capsys.readouterr().out
    assert csv.stat().st_size > 0 and npz.stat().st_size > 0 and png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("argv", [["solve", "0.02", "5", "-1"], ["solve", "0.02", "5"], ["solve", "x", "5", "0.3"],
                                  ["sweep", "5", "0.3", "--n", "0"], ["bogus"]])
def test_bad_arguments_exit_2_with_one_line(argv):
    proc = subprocess.run([sys.executable, "-m", "capstan_ocp", *argv], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


def test_no_equilibrium_exits_1_with_the_reason():
    proc = subprocess.run([sys.executable, "-m", "capstan_ocp", "solve", "5e-5", "5", "0.35"], capture_output=True,
                          text=True)
    assert proc.returncode == 1 and "no admissible equilibrium" in proc.stderr and "Traceback" not in proc.stderr


def test_belt(capsys):
    assert main(["belt", "steel", "--F0", "9.81", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["belt"] == "steel" and 1.0 < d["ratio"] < d["classic"]
