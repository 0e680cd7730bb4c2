"""Optional compiled evaluation (capstan_ocp.compiled, CAPSTAN_OCP_COMPILE=1): the same answers as
CasADi's own evaluation, a cache that a second process reuses, and a fallback that says why."""
import json
import os
import shutil
import subprocess
import sys
import warnings

import casadi as ca
import numpy as np
import pytest

from capstan_ocp import compiled as cm

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOLVE = """
import json, warnings
warnings.simplefilter("ignore")
import capstan_ocp as co
from capstan_ocp.assembler import route_problem
from capstan_ocp.regimes import route_regime
s = co.solve(0.02, 5, 0.35, mesh=co.Mesh(4, 8, 3))
prob = route_problem(route_regime(("arc",), (True,)), co.Mesh(4, 8, 3))
kind = [prob.newton_loop._gj.fun.class_name(), prob._evaluators["outputs"].fun.class_name(),
        "lu" if prob.newton_loop.lu is not None else "qr"]
print(json.dumps(dict(ratio=s.ratio, fl=s.fl, wrap=s.wrap, error=s.error["ratio"], w=list(s.w), kind=kind)))
"""


def _solve(env: dict) -> dict:
    """co.solve on a small mesh (a 2.5 s compilation) in a fresh interpreter: the problems a process
    has built keep the evaluation they were built with."""
    full = {k: v for k, v in os.environ.items() if k not in (cm.ENV, cm.CACHE_ENV)} | env
    full["PYTHONPATH"] = ROOT + os.pathsep + full.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, "-c", SOLVE], capture_output=True, text=True, env=full, check=True)
    return json.loads(out.stdout)


def test_off_by_default(monkeypatch):
    monkeypatch.delenv(cm.ENV, raising=False)
    f = ca.Function("f", [ca.SX.sym("x")], [ca.SX.sym("x") * 0 + 1])
    assert cm.compiled(f) is f and not cm.enabled()


@pytest.mark.skipif(shutil.which("gcc") is None, reason="no gcc")
def test_compiled_evaluation_gives_the_same_answer_and_a_second_process_reuses_it(tmp_path):
    """Compiled, the answer is CasADi's own to round-off; a second process loads the same libraries
    (none compiled again), and so does a third with no compiler at all."""
    vm = _solve({})
    first = _solve({cm.ENV: "1", cm.CACHE_ENV: str(tmp_path)})
    assert vm["kind"] == ["SXFunction", "SXFunction", "qr"], vm
    assert first["kind"] == ["External", "External", "lu"], first
    libs = sorted(tmp_path.rglob("*.so"))
    # The Newton loop's residual and Jacobian and the output function, on the two rungs' meshes, and
    # one library each for every problem: the sparse LU of the Newton steps (capstan_ocp.sparse_lu)
    # and the kernels of a sweep step (capstan_ocp.kernels).
    assert {p.name.split("_")[0] for p in libs} == {"newton", "out", "sparse", "kernels"} and len(libs) == 6, libs
    stamps = [p.stat().st_mtime_ns for p in libs]
    second = _solve({cm.ENV: "1", cm.CACHE_ENV: str(tmp_path)})
    assert sorted(tmp_path.rglob("*.so")) == libs and [p.stat().st_mtime_ns for p in libs] == stamps
    # A filled cache needs no compiler.
    assert _solve({cm.ENV: "1", cm.CACHE_ENV: str(tmp_path), "CC": "/nonexistent/cc"}) == second
    for run in (first, second):
        # The C compiler may contract or reorder operations: round-off, far below the error estimate.
        for k in ("ratio", "fl", "wrap"):
            assert abs(run[k] / vm[k] - 1) <= 1e-12, (k, run[k], vm[k])
        assert np.max(np.abs(np.subtract(run["w"], vm["w"]))) <= 1e-10
        assert abs(run["error"] / vm["error"] - 1) <= 1e-3
    assert first == second


@pytest.mark.parametrize("cc, reason", [("/nonexistent/cc", "no C compiler"), ("false", "compiling f failed")])
def test_without_a_working_compiler_the_solve_goes_on_and_says_why(monkeypatch, tmp_path, cc, reason):
    monkeypatch.setenv(cm.ENV, "1")
    monkeypatch.setenv(cm.CACHE_ENV, str(tmp_path))
    monkeypatch.setenv("CC", cc)
    monkeypatch.setattr(cm, "_warned", set())
    monkeypatch.setattr(cm, "_failed", set())
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [2 * x])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        line = sys._getframe().f_lineno + 1
        assert cm.compiled(f) is f
        assert cm.compiled(f) is f  # once per process
    # Each points at the caller's line outside the package (here, the first compiled(f) above).
    assert {(w.filename, w.lineno) for w in caught} == {(__file__, line)}, caught
    said = [str(w.message) for w in caught if issubclass(w.category, cm.CompileWarning)]
    assert len(said) == 1 and reason in said[0] and "runs as without it (CasADi's evaluation" in said[0], said
    # A compiler that failed is not tried again in the process: one notice at most, before the failure.
    assert sum(issubclass(w.category, cm.CompileNotice) for w in caught) == (reason != "no C compiler"), caught
