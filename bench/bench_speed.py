"""Benchmark: the speed targets of sweeps and solves, against the old path, solve_bvp and the reference.

All in one process, side by side, medians over repeats (NLPs built beforehand unless said):

* a warm sweep point (the d = 5, mu = 0.35 line of Fig. 15, 100 loads): capstan_ocp's Newton
  steps (``method="auto"``) and IPOPT steps (``method="ipopt"``, the old path) on Mesh(8, 16, 5) and
  on the default mesh; solve_bvp warm-started from the neighbouring solution; the quadrature
  reference; errors in fl/f0 against the reference on every 5th load; the Newton steps also with the
  0.6 Newton (CasADi's fast_newton, bench/bench_newton_step.py's ``old_newton``), in turns with the new;
* the Fig. 15 sweep, 4 diameters x 100 loads, serial;
* a cold ``solve`` at 12 loads from 1e-4 to 0.5 (with its error estimate), capstan_ocp both ways
  (and with the 0.6 Newton),
  solve_bvp from the same cold profile (tol = 1e-8), and the reference;
* ``import capstan_ocp`` and the first solve in a fresh interpreter, timed after ``import casadi,
  numpy`` (subprocesses), and the wall time of ``capstan-ocp solve 0.02 5 0.35`` (subprocesses),
  both with the package's bytecode compiled, as an installed package has it (a private
  ``PYTHONPYCACHEPREFIX``, written by an untimed first run: this environment sets
  ``PYTHONDONTWRITEBYTECODE``, under which every run would compile the sources again);
* what bounds those two: the build of each NLP a first solve needs (assembly, IPOPT, Newton), and
  two other ways to a cold solve, measured but not used (three rungs, IPOPT on the 4/8 mesh and
  Newton up the nested meshes; Newton alone from the cold guess, which would take IPOPT out of
  ``solve``);
* the targets of issue 26 in one table: the cold solve (Newton on 8/16, IPOPT where it fails,
  Newton on 16/32, the error estimate from the two rungs), its median and its worst load, the
  import and first solve, the CLI against ``python -c "import casadi, numpy"``, the warm sweep
  point, and a design map of 10^5 scenes on 2 processes.

Run: ``python bench/bench_speed.py [--repeats 5] [--map-scenes 100000]``
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from contextlib import nullcontext

import numpy as np

import capstan_ocp as co
from capstan_ocp.peer_bvp import solve_bvp_regime
from capstan_ocp.reference import reference

from bench_newton_step import old_newton  # noqa: E402  (bench/ is the script's directory)

DIAMETERS = (1.0, 2.0, 5.0, 10.0)
F0S = np.geomspace(1e-4, 1e-1, 100)
LIGHT = co.Mesh(8, 16, 5)
MESHES = {"Mesh(8, 16, 5)": LIGHT, "default Mesh(16, 32, 5)": co.Mesh()}

FIRST_SOLVE = """
import time, json
import casadi, numpy  # what any CasADi program pays first: not counted (issue 26)
t = time.perf_counter(); import capstan_ocp as co; co.solve; t_imp = time.perf_counter() - t  # co.solve: the lazy import of the solver
t = time.perf_counter(); co.solve(0.02, 5.0, 0.35); t_first = time.perf_counter() - t
t = time.perf_counter(); co.solve(0.021, 5.0, 0.35); t_second = time.perf_counter() - t
print(json.dumps(dict(import_s=t_imp, first_s=t_first, second_s=t_second)))
"""


#: The 0.6 Newton (CasADi's fast_newton rootfinder) in place of capstan_ocp.newton's loop: the baseline row.
AUTO_06 = "auto, 0.6 Newton (fast_newton)"


def _method(method: str) -> str:
    return "auto" if method == AUTO_06 else method


def _newton_of(method: str):
    """The context a row runs in: the 0.6 Newton for AUTO_06, the package as it is otherwise."""
    return old_newton() if method == AUTO_06 else nullcontext()


def _median(fn, repeats):
    out, times = None, []
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def _ref_ratio(f0, d, mu, regime):
    return reference(float(f0), d, mu, regime).ratio


def warm_points(repeats):
    """Per-point cost of a sweep step, both solvers, both meshes; peer and reference on a subsample."""
    rows = {}
    for label, mesh in MESHES.items():
        methods = ("auto", AUTO_06, "ipopt")
        for method in methods:
            with _newton_of(method):
                co.sweep(F0S, 5.0, 0.35, mesh=mesh, error=False, method=_method(method))  # builds
        per, res = {m: [] for m in methods}, {}
        for _ in range(repeats):  # the three paths in turns
            for method in methods:
                with _newton_of(method):
                    res[method] = co.sweep(F0S, 5.0, 0.35, mesh=mesh, error=False, method=_method(method))
                per[method].append(statistics.median(s.stats["wall_time"] for s in res[method].solutions[1:]))
        for method in methods:
            errs = [abs(s.ratio / _ref_ratio(f, 5.0, 0.35, s.regime) - 1) for f, s in list(zip(F0S, res[method]))[::5]]
            rows[(label, method)] = dict(ms=1e3 * statistics.median(per[method]), err=max(errs),
                                         methods=res[method].stats["methods"])
    # solve_bvp, warm-started from the neighbouring capstan_ocp solution, and the reference.
    line = co.sweep(F0S, 5.0, 0.35, error=False)
    peer, ref, peer_err = [], [], []
    for i in range(5, len(F0S), 5):
        prev, sol = line[i - 1], line[i]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            p = solve_bvp_regime(F0S[i], 5.0, 0.35, sol.regime, tol=1e-8, guess=prev if prev.regime == sol.regime else None)
        peer.append(p.wall_time)
        t = time.perf_counter()
        r = reference(float(F0S[i]) * (1 + 1e-9), 5.0, 0.35, sol.regime)  # a fresh load: not the memoised one
        ref.append(time.perf_counter() - t)
        if p.success:
            peer_err.append(abs(p.ratio / r.ratio - 1))
    rows[("solve_bvp warm, tol=1e-8", "")] = dict(ms=1e3 * statistics.median(peer), err=max(peer_err), methods={})
    rows[("reference (quadrature + root find)", "")] = dict(ms=1e3 * statistics.median(ref), err=0.0, methods={})
    return rows


def fig15(repeats):
    out = {}
    for label, mesh in MESHES.items():
        for method in ("auto", "ipopt"):
            def run(m=mesh, meth=method):
                for d in DIAMETERS:
                    assert co.sweep(F0S, d, 0.35, mesh=m, error=False, method=meth).ok.all()
            run()
            out[(label, method)] = _median(run, repeats)[0]
    return out


def cold(repeats):
    """The cold solve both ways, interleaved load by load and repeat by repeat (a machine whose speed
    drifts during the run biases neither), with the error against the reference."""
    loads = np.geomspace(1e-4, 0.5, 12)
    out = {}
    methods = ("auto", AUTO_06, "ipopt")
    for f in loads:
        for method in methods:
            with _newton_of(method):
                co.solve(f, 5.0, 0.35, method=_method(method))  # builds
    times = {m: {i: [] for i in range(len(loads))} for m in methods}
    sols = {}
    for _ in range(repeats):
        for i, f in enumerate(loads):
            for method in methods:
                with _newton_of(method):
                    t = time.perf_counter()
                    sols[(method, i)] = co.solve(f, 5.0, 0.35, method=_method(method))
                    times[method][i].append(time.perf_counter() - t)
    for method in methods:
        per = [statistics.median(times[method][i]) for i in range(len(loads))]
        errs = [abs(sols[(method, i)].ratio / _ref_ratio(f, 5.0, 0.35, sols[(method, i)].regime) - 1)
                for i, f in enumerate(loads)]
        out[method] = dict(median=1e3 * statistics.median(per), max=1e3 * max(per), err=max(errs))
    peer, ref, peer_err = [], [], []
    for f in loads:
        regime = co.solve(f, 5.0, 0.35).regime
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            t, p = _median(lambda f=f, r=regime: solve_bvp_regime(f, 5.0, 0.35, r, tol=1e-8), max(1, repeats // 2))
        peer.append(t)
        t = time.perf_counter()
        r = reference(float(f) * (1 + 1e-9), 5.0, 0.35, regime)
        ref.append(time.perf_counter() - t)
        if p.success:
            peer_err.append(abs(p.ratio / r.ratio - 1))
    out["solve_bvp"] = dict(median=1e3 * statistics.median(peer), max=1e3 * max(peer), err=max(peer_err),
                            success=len(peer_err))
    out["reference"] = dict(median=1e3 * statistics.median(ref), max=1e3 * max(ref), err=0.0)
    return out


def _bytecode_env(cache: str) -> dict:
    """The environment of a fresh interpreter that imports compiled bytecode, as an installed package
    does: a private ``PYTHONPYCACHEPREFIX`` and bytecode writing on (this environment sets
    ``PYTHONDONTWRITEBYTECODE=1``, under which every run compiles the package's sources again)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    return env | {"PYTHONPYCACHEPREFIX": cache}


def fresh(repeats):
    """Fresh interpreters: the import and first solve (after ``import casadi, numpy``), and the CLI's
    wall time, each after one untimed run that writes the bytecode; the CLI runs in turns with the
    bare ``import casadi, numpy`` of the CLI row's ratio (``base_s``), in the same environment."""
    cli = shutil.which("capstan-ocp") or [sys.executable, "-m", "capstan_ocp"]
    cmd = ([cli] if isinstance(cli, str) else cli) + ["solve", "0.02", "5", "0.35"]
    with tempfile.TemporaryDirectory() as cache:
        env = _bytecode_env(cache)
        for warmup in ([sys.executable, "-c", FIRST_SOLVE], cmd):
            subprocess.run(warmup, capture_output=True, check=True, env=env)
        runs = [json.loads(subprocess.run([sys.executable, "-c", FIRST_SOLVE], capture_output=True, text=True,
                                          check=True, env=env).stdout) for _ in range(repeats)]
        walls, bases = [], []
        for _ in range(repeats):
            for argv, out in ((cmd, walls), ([sys.executable, "-c", BASELINE], bases)):
                t = time.perf_counter()
                subprocess.run(argv, capture_output=True, check=True, env=env)
                out.append(time.perf_counter() - t)
    return {k: statistics.median(r[k] for r in runs) for k in runs[0]} | {
        "cli_s": statistics.median(walls), "base_s": statistics.median(bases),
        "cli_ratio": statistics.median(w / b for w, b in zip(walls, bases))}


BASELINE = "import casadi, numpy"


def machine() -> dict:
    """The machine's speed while the bench runs: a pure-Python loop of 10^7 additions, and a
    200 x 200 numpy product (medians of 3). Absolute times scale with these; ratios in one run do not."""
    def loop():
        s = 0
        for i in range(10_000_000):
            s += i
        return s

    a = np.random.default_rng(0).standard_normal((200, 200))
    return {"python_loop_s": _median(loop, 3)[0], "matmul_ms": 1e3 * _median(lambda: a @ a, 3)[0]}


def design_map(n_f0: int, n_d: int, keep: str = "table") -> dict:
    """A design map of n_f0 x n_d scenes (d = 1 to 20, mu = 0.35) on 2 local processes, timed whole."""
    f0s, ds = np.geomspace(1e-4, 0.3, n_f0), np.geomspace(1.0, 20.0, n_d)
    t = time.perf_counter()
    lines = co.sweep_many(f0s, [dict(d=d, mu=0.35) for d in ds], error=False, max_workers=2, keep=keep)
    wall = time.perf_counter() - t
    ok = sum(int(line.ok.sum()) for line in lines)
    return dict(scenes=n_f0 * n_d, wall=wall, ok=ok, per_minute=60 * n_f0 * n_d / wall)


def builds() -> list:
    """Build times of the NLPs a first solve needs (the one-pulley route's arc regime on the cold rung's
    mesh and on the default mesh, each with its Newton loop), and of IPOPT's on the cold rung's mesh,
    which a first solve no longer builds (since 0.13), assembled afresh (not from the cache)."""
    from capstan_ocp.assembler import Formulation, assemble
    from capstan_ocp.regimes import route_regime

    arc = route_regime(("arc",), (True,))
    rows = []
    for label, mesh, solver in (
            ("arc regime, 8/16 mesh (the cold rung, and the estimate's)", co.Mesh(8, 16), "newton_loop"),
            ("arc regime, default mesh (Newton to the answer)", co.Mesh(), "newton_loop"),
            ("arc regime, 8/16 mesh, IPOPT (where Newton's cold rung fails; not built by a first solve)",
             co.Mesh(8, 16), "ipopt")):
        t = time.perf_counter()
        prob = assemble(arc, mesh, Formulation())
        t_asm = time.perf_counter() - t
        t = time.perf_counter()
        getattr(prob, solver)
        rows.append((label, t_asm, solver, time.perf_counter() - t))
    return rows


def caching() -> list:
    """What a cache of built solvers would save: build against deserialize (CasADi's own format),
    for the default-mesh arc regime's Newton solver and IPOPT solver."""
    import casadi as ca

    from capstan_ocp.assembler import Formulation, assemble
    from capstan_ocp.regimes import REGIMES

    prob = assemble(REGIMES["sliding_arc"], co.Mesh(), Formulation())
    rows = []
    for label, make in (("Newton solver (rootfinder: Jacobian, its sparsity and colouring)", lambda: prob.newton),
                        ("IPOPT solver (nlpsol: Jacobian, its sparsity and colouring)", lambda: prob.ipopt)):
        t = time.perf_counter()
        fun = make()
        t_build = time.perf_counter() - t
        text = fun.serialize()
        t = time.perf_counter()
        ca.Function.deserialize(text)
        rows.append((label, t_build, time.perf_counter() - t, len(text)))
    return rows


def cold_alternatives(repeats) -> dict:
    """Two other ways to a cold solve: three rungs from 4/8, and Newton alone (medians over the 12 loads)."""
    from capstan_ocp.solver import solve_regime

    loads = np.geomspace(1e-4, 0.5, 12)
    f_star = co.transition_force(5.0, 0.35)

    def ladder(f):
        scene, kind = co.Scene(f, 5.0, 0.35), ("point" if f <= f_star else "arc")
        sol = solve_regime(scene, kind, mesh=co.Mesh(4, 8), method="ipopt")
        for mesh in (co.Mesh(8, 16), co.Mesh()):
            sol = solve_regime(scene, kind, mesh=mesh, guess=sol, method="auto")
        return sol

    def newton(f):
        return solve_regime(co.Scene(f, 5.0, 0.35), "point" if f <= f_star else "arc", method="newton")

    out = {}
    for label, fn in (("IPOPT on 4/8, Newton on 8/16 and 16/32", ladder), ("Newton alone from the cold guess", newton)):
        per, errs = [], []
        for f in loads:
            try:
                fn(f)
                t, sol = _median(lambda f=f, fn=fn: fn(f), repeats)
            except co.CapstanError:
                continue
            per.append(t)
            errs.append(abs(sol.ratio / _ref_ratio(f, 5.0, 0.35, sol.regime) - 1))
        out[label] = dict(median=1e3 * statistics.median(per), converged=len(per), err=max(errs))
    return out


def main(repeats: int = 5, map_scenes: int = 100_000):
    # (the Fig. 15 line's loads reach 24% strain, and the cold solves' 0.5 more: said once a sweep,
    # and a solve at a time, which would fill the report)
    warnings.simplefilter("ignore", co.StrainWarning)
    print(f"Medians of {repeats} runs (NLPs built beforehand unless said), d = 5, mu = 0.35")
    speed = machine()
    print(f"Machine speed at the start: 10^7 Python additions {speed['python_loop_s']:.2f} s, "
          f"a 200x200 matmul {speed['matmul_ms']:.2f} ms")
    w, c, f = warm_points(repeats), cold(repeats), fresh(repeats)
    targets = summary(repeats, map_scenes, w, c, f)
    print("\nThe targets (issue 26), each beside the solve_bvp figure of the same run where there is one")
    print("| measure | target | capstan_ocp | solve_bvp, same run | met |")
    print("|---|---|---|---|---|")
    for row in targets:
        print("| " + " | ".join(row) + " |")
    print("\nA warm sweep point (the Fig. 15 line, 100 loads; errors in fl/f0 against the reference, every 5th load)")
    print("| solver | mesh | per point | error in fl/f0 | steps taken |")
    print("|---|---|---|---|---|")
    for (label, method), r in w.items():
        solver = {"auto": "capstan_ocp, Newton steps (auto)", "ipopt": "capstan_ocp, IPOPT steps (old path)",
                  AUTO_06: "capstan_ocp, Newton steps (auto), 0.6 Newton (fast_newton), same run"}.get(method, label)
        mesh = label if method else "-"
        print(f"| {solver} | {mesh} | {r['ms']:.2f} ms | {r['err']:.1e} | {r['methods'] or ''} |")
    print("\nThe Fig. 15 sweep, 4 diameters x 100 loads, serial")
    print("| mesh | Newton steps (auto) | IPOPT steps (old path) | ratio |")
    print("|---|---|---|---|")
    f15 = fig15(repeats)
    for label in MESHES:
        a, b = f15[(label, "auto")], f15[(label, "ipopt")]
        print(f"| {label} | {a:.3f} s | {b:.3f} s | {b / a:.1f}x |")
    print("\nA cold solve at 12 loads from 1e-4 to 0.5 (default mesh; capstan_ocp with its error estimate;"
          " the two capstan_ocp paths interleaved)")
    print("| solver | median | max | worst error in fl/f0 |")
    print("|---|---|---|---|")
    labels = {"auto": "capstan_ocp solve (Newton on 8/16, IPOPT where it fails; Newton on 16/32; the estimate "
                      "from the two)",
              AUTO_06: "capstan_ocp solve, its Newton the 0.6 one (fast_newton), same run",
              "ipopt": "capstan_ocp solve(method='ipopt') (IPOPT on 16/32, and again for the estimate)",
              "solve_bvp": "solve_bvp from the same cold profile, tol = 1e-8",
              "reference": "reference (quadrature + root find)"}
    for k, r in c.items():
        print(f"| {labels[k]} | {r['median']:.1f} ms | {r['max']:.1f} ms | {r['err']:.1e} |")
    print("\nOther ways to the same cold solves (measured, not used)")
    for label, r in cold_alternatives(repeats).items():
        print(f"  {label}: median {r['median']:.1f} ms, converged at {r['converged']} of 12 loads, "
              f"worst error {r['err']:.1e}")
    print("\nBuild of each NLP a first solve needs, and of the one it no longer needs (assembled afresh)")
    for label, t_asm, solver, t_solver in builds():
        print(f"  {label}: assembly {1e3 * t_asm:.0f} ms, {solver} construction {1e3 * t_solver:.0f} ms")
    print("\nWhat a cache of built CasADi functions would give (build, against loading it back)")
    for label, t_build, t_load, size in caching():
        print(f"  {label}: build {1e3 * t_build:.0f} ms, deserialize {1e3 * t_load:.0f} ms ({size / 1e6:.1f} MB)")
    speed = machine()
    print(f"\nMachine speed at the end: 10^7 Python additions {speed['python_loop_s']:.2f} s, "
          f"a 200x200 matmul {speed['matmul_ms']:.2f} ms")
    print(f"\nFresh interpreter, bytecode compiled (medians of {repeats} subprocesses): after import casadi, "
          f"numpy, import capstan_ocp {f['import_s']:.3f} s; first solve {f['first_s']:.3f} s (builds NLPs); "
          f"second solve {1e3 * f['second_s']:.1f} ms; `capstan-ocp solve 0.02 5 0.35` wall time "
          f"{f['cli_s']:.3f} s, `python -c \"{BASELINE}\"` {f['base_s']:.3f} s")


def summary(repeats: int, map_scenes: int, w: dict, c: dict, f: dict) -> list:
    """The rows of the targets' table: each measure, its target, today's value, solve_bvp's, met or not."""
    n_d = 400 if map_scenes >= 100_000 else max(2, map_scenes // 250)
    m = design_map(map_scenes // n_d, n_d)
    warm = w[("default Mesh(16, 32, 5)", "auto")]
    bvp_warm = w[("solve_bvp warm, tol=1e-8", "")]
    rows = [
        ("cold solve, default accuracy (error estimate included)", "<= 5 ms", f"{c['auto']['median']:.1f} ms "
         f"(worst error {c['auto']['err']:.0e})", f"{c['solve_bvp']['median']:.1f} ms "
         f"({c['solve_bvp']['median'] / c['auto']['median']:.0f}x)", c["auto"]["median"] <= 5.0),
        ("cold solve, worst of the 12 loads", "<= 50 ms", f"{c['auto']['max']:.1f} ms",
         f"{c['solve_bvp']['max']:.1f} ms", c["auto"]["max"] <= 50.0),
        ("import capstan_ocp + first solve, after import casadi, numpy (bytecode compiled)", "<= 0.15 s",
         f"{f['import_s']:.3f} + {f['first_s']:.3f} = {f['import_s'] + f['first_s']:.3f} s", "-",
         f["import_s"] + f["first_s"] <= 0.15),
        (f"`capstan-ocp solve 0.02 5 0.35` wall, over `python -c \"{BASELINE}\"` wall (in turns)", "<= 2x",
         f"{f['cli_s']:.3f} s / {f['base_s']:.3f} s = {f['cli_ratio']:.2f}x", "-", f["cli_ratio"] <= 2.0),
        ("warm sweep point, default mesh, error <= 1e-10", "<= 0.5 ms",
         f"{warm['ms']:.2f} ms (error {warm['err']:.0e})", f"{bvp_warm['ms']:.1f} ms "
         f"({bvp_warm['ms'] / warm['ms']:.0f}x)", warm["ms"] <= 0.5 and warm["err"] <= 1e-10),
        (f"{m['scenes']:.0e}-scene design map on 2 processes".replace("e+0", "e"), "<= 60 s",
         f"{m['wall']:.1f} s ({m['ok']} admissible)", "-", m["wall"] * 1e5 / m["scenes"] <= 60.0),
    ]
    return [(a, b, cc, d, "yes" if ok else "no") for a, b, cc, d, ok in rows]


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--map-scenes", type=int, default=100_000, help="scenes of the timed design map")
    a = ap.parse_args()
    main(a.repeats, a.map_scenes)
