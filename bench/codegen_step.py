"""What compiled code would save on the Newton step (issue 26): the step's two CasADi functions,
generated as C, compiled by gcc and loaded with ``casadi.external``, against CasADi's virtual machine.

The functions are those of :class:`capstan_ocp.newton.Newton` for the arc regime on the default
mesh (656 unknowns, 5245 Jacobian nonzeros), at the Fig. 15 load f0 = 0.02, d = 5, mu = 0.35:

* ``newton_gj``: the residual G and the Jacobian's nonzeros, one SX function;
* ``newton_qr``: the factorisation and solve by CasADi's "qr" Linsol (sparse Householder QR).

Each is called through ``Function.buffer`` (no conversion per call, as the Newton loop calls it);
the median of 300 calls is printed with the code generation and gcc times. The generated and
compiled files go to a temporary directory. Needs gcc on the PATH.

Run: ``python bench/codegen_step.py [--levels 0 1 2]`` (gcc's -O levels). Results: bench/newton_step.md.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import tempfile
import time
import warnings

import casadi as ca
import numpy as np

import capstan_ocp as co
from capstan_ocp.assembler import route_problem
from capstan_ocp.newton import _Buffered
from capstan_ocp.regimes import route_regime


def _median_us(call, n=300) -> float:
    times = []
    for _ in range(n):
        t = time.perf_counter()
        call()
        times.append(time.perf_counter() - t)
    return 1e6 * statistics.median(times)


def main(opts) -> None:
    warnings.simplefilter("ignore")
    co.solve(0.02, 5.0, 0.35)  # builds the arc regime's Newton loop on the default mesh
    nl = route_problem(route_regime(("arc",), (True,)), co.Mesh(), False, False).newton_loop
    nl.x[:] = np.linspace(0.1, 1.0, nl.n)  # any point: the cost does not depend on the values
    nl._gj.call()
    nl._qr.call()
    print(f"unknowns {nl.n}, Jacobian nonzeros {nl._jnz.size}")
    print(f"virtual machine: newton_gj {_median_us(nl._gj.call):.1f} us, newton_qr {_median_us(nl._qr.call):.1f} us")
    with tempfile.TemporaryDirectory() as tmp:
        for name, vm, args, ref in (("gj", nl._gj, [nl.x, nl.p], nl._gj_out), ("qr", nl._qr, [nl._jnz, nl.g], nl.dx)):
            src = os.path.join(tmp, f"cg_{name}.c")
            t0 = time.perf_counter()
            gen = ca.CodeGenerator(f"cg_{name}.c", {"with_header": False})  # (a plain name: written to prefix)
            gen.add(vm.fun)
            gen.generate(tmp + os.sep)
            t_gen = time.perf_counter() - t0
            for opt in opts:
                lib = os.path.join(tmp, f"cg_{name}{opt}.so")
                t0 = time.perf_counter()
                subprocess.run(["gcc", "-shared", "-fPIC", opt, "-march=native", src, "-o", lib], check=True)
                t_gcc = time.perf_counter() - t0
                out = np.zeros_like(ref)
                compiled = _Buffered(ca.external(vm.fun.name(), lib), args, out)
                compiled.call()
                print(f"compiled newton_{name} {opt}: code generation {1e3 * t_gen:.0f} ms, gcc {t_gcc:.1f} s, "
                      f"call {_median_us(compiled.call):.1f} us, max |difference| {np.max(np.abs(out - ref)):.1e}, "
                      f"source {os.path.getsize(src) / 1e6:.2f} MB")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", nargs="+", type=int, default=[1, 2], help="gcc's optimisation levels (-O<n>)")
    main([f"-O{n}" for n in ap.parse_args().levels])
