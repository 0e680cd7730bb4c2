"""The command line: output, JSON, files, and exit statuses."""
import json
import subprocess
import sys

import numpy as np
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


def test_solve_writes_the_picture_and_the_profile(tmp_path, capsys):
    png, prof = tmp_path / "rod.png", tmp_path / "profile.csv"
    assert main(["solve", "0.02", "5", "0.35", "--plot", str(png), "--profile", str(prof)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    import capstan_ocp as co

    p = co.solve(0.02, 5, 0.35).profile
    lines = prof.read_text().splitlines()
    assert lines[0] == ",".join([*p.FIELDS, "phase", "knot"]) and len(lines) == len(p.s) + 1
    assert np.array_equal([float(r.split(",")[2]) for r in lines[1:]], p.y)
    assert main(["solve", "0.02", "5", "0.35", "--plot", str(tmp_path / "no" / "r.png")]) == 2  # checked first


BELT_FIELDS = ["--E", "155.8e9", "--H", "0.20e-3", "--W", "9.95e-3", "--L", "0.696"]


def test_a_users_own_belt_is_the_built_in_one_with_the_same_numbers(tmp_path, capsys):
    assert main(["belt", "steel", "--F0", "9.81", "--json"]) == 0
    steel = json.loads(capsys.readouterr().out)
    assert main(["belt", *BELT_FIELDS, "--mu", "0.15", "--F0", "9.81", "--json"]) == 0
    own = json.loads(capsys.readouterr().out)
    (tmp_path / "b.toml").write_text('name = "my steel"\nE = 155.8e9\nH = 0.20e-3\nW = 9.95e-3\nL = 0.696\n'
                                     'section = "rectangle"\nmu = 0.15\nD = 0.05\n')
    assert main(["belt", str(tmp_path / "b.toml"), "--F0", "9.81", "--json"]) == 0
    from_file = json.loads(capsys.readouterr().out)
    for d in (own, from_file):
        for k in ("FL_N", "ratio", "S_b_mm", "S_c_mm", "wrap_deg", "error_FL_N"):
            assert d[k] == steel[k], k
    assert from_file["belt"] == "my steel"
    import capstan_ocp as co

    mine = co.Belt(E=155.8e9, H=0.20e-3, W=9.95e-3, L=0.696)
    assert co.solve_si(mine, 9.81, mu=0.15).FL == co.solve_si(co.BELTS["steel"], 9.81).FL
    assert main(["belt", "steel", "--mu", "0.3", "--F0", "9.81", "--json"]) == 0  # --mu overrides
    assert json.loads(capsys.readouterr().out)["mu"] == 0.3


@pytest.mark.parametrize("argv,says", [
    (["--E", "1e9", "--H", "1e-3", "--W", "1e-2"], "missing --L"),
    (BELT_FIELDS, "--mu must be given"),
    (["--E", "-1", "--H", "1e-3", "--W", "1e-2", "--L", "1", "--mu", "0.2"], "E must be > 0 (SI units)"),
    (["steel", "--H", "1e-3"], "--mu must be given"),  # a modified belt has no measured friction
    (["nylon"], "belt must be steel, polyurethane or a TOML file"),
    (["steel", "--D", "1.0"], "D = 1 m is too large"),
])
def test_belt_errors_name_the_argument_in_si(argv, says):
    proc = _cli("belt", *argv)
    assert proc.returncode == 2 and says in proc.stderr and "Traceback" not in proc.stderr


def test_belt_file_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("E = 1e9\nH = 1e-3\nthickness = 2\n")
    proc = _cli("belt", str(bad))
    assert proc.returncode == 2 and "unknown keys thickness" in proc.stderr
    bad.write_text("E = 1e9\n")
    assert "H, L must be given" in _cli("belt", str(bad)).stderr
    bad.write_text("E = = 1\n")
    assert "not TOML" in _cli("belt", str(bad)).stderr
