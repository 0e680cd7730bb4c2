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


def _cli(*argv, cwd=None, **kw):
    return subprocess.run([sys.executable, "-m", "capstan_ocp", *argv], capture_output=True, text=True, cwd=cwd, **kw)


@pytest.mark.parametrize("argv", [
    ["sweep", "5", "0.35", "--n", "3", "--out", "/nonexistent/dir/x.csv"],
    ["sweep", "5", "0.35", "--n", "3", "--out", "{tmp}/ok.csv", "--plot", "/nonexistent/dir/x.png"],
    ["sweep", "5", "0.35", "--n", "3", "--npz", "{tmp}"],
    ["fit", "{tmp}/data.csv", "--d", "5", "--plot", "/nonexistent/x.png"],
    ["figures", "--out", "{tmp}/data.csv"],
])
def test_output_paths_are_checked_before_any_work(argv, tmp_path):
    (tmp_path / "data.csv").write_text("f0,fl\n0.005,0.0097\n0.01,0.0196\n")
    proc = _cli(*[a.format(tmp=tmp_path) for a in argv])
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert not (tmp_path / "ok.csv").exists()  # nothing written before the check


def test_a_closed_pipe_is_not_a_traceback():
    proc = subprocess.run(f"{sys.executable} -m capstan_ocp solve 0.02 5 0.35 | head -1", shell=True,
                          capture_output=True, text=True)
    assert proc.stdout.startswith("capstan_ocp: f0=0.02") and proc.stdout.count("\n") == 1
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr


def test_a_sweep_with_no_solved_point_exits_1(tmp_path):
    proc = _cli("sweep", "5", "0.35", "--f0", "1e-6", "2e-6", "--n", "2", "--out", str(tmp_path / "x.csv"))
    assert proc.returncode == 1 and "0/2 loads solved" in proc.stderr


def test_a_sweep_without_out_writes_no_file(tmp_path):
    proc = _cli("sweep", "5", "0.35", "--f0", "1e-3", "2e-3", "--n", "2", cwd=tmp_path)
    assert proc.returncode == 0 and list(tmp_path.iterdir()) == []
    assert proc.stdout.splitlines()[0].startswith("f0,d,mu") and len(proc.stdout.splitlines()) == 3
    assert "2/2 loads solved" in proc.stderr


@pytest.mark.parametrize("text", [
    "\ufefff0,fl\n0.005,0.0097\n0.01,0.0196\n0.02,0.0440\n",      # Excel's "CSV UTF-8"
    " f0 , fl \n0.005,0.0097\n0.01,0.0196\n0.02,0.0440\n",        # spaces around the names
    "f0;fl\n0.005;0.0097\n0.01;0.0196\n0.02;0.0440\n",            # semicolons
])
def test_csv_as_spreadsheets_write_it(text, tmp_path):
    path = tmp_path / "d.csv"
    path.write_text(text, encoding="utf-8")
    proc = _cli("fit", str(path), "--d", "5", "--json")
    assert proc.returncode == 0, proc.stderr
    assert 0.3 < json.loads(proc.stdout)["mu"] < 0.4


def test_csv_without_the_columns_names_those_it_found(tmp_path):
    (tmp_path / "d.csv").write_text("load,drive\n1,2\n")
    proc = _cli("fit", str(tmp_path / "d.csv"), "--d", "5")
    assert proc.returncode == 2 and "found 'load', 'drive'" in proc.stderr


@pytest.mark.parametrize("phi,says", [("400deg", "got 400deg"), ("90", "for degrees write 90deg"),
                                      ("-90deg", "got -90deg"), ("=-90deg", "got -90deg")])
def test_angle_messages_echo_what_was_typed(phi, says):
    argv = ["solve", "0.02", "5", "0.35"] + ([f"--phi{phi}"] if phi.startswith("=") else ["--phi", phi])
    proc = _cli(*argv)
    assert proc.returncode == 2 and says in proc.stderr and proc.stderr.count("\n") == 1


def test_angles_in_multiples_of_pi(capsys):
    assert main(["solve", "0.02", "5", "0.35", "--phi", "pi/2", "--json"]) == 0
    assert abs(json.loads(capsys.readouterr().out)["phi"] - 1.5707963267948966) < 1e-15


def test_strain_beyond_the_inextensible_model_warns():
    """The steel belt at 100 kN: fl/f0 from the inextensible model at a strain of about 50%."""
    proc = _cli("belt", "steel", "--F0", "100000")
    assert proc.returncode == 0 and "warning:" in proc.stderr and "extensible" in proc.stderr
    quiet = _cli("belt", "steel", "--F0", "9.81")
    assert "warning" not in quiet.stderr
