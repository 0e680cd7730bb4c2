"""Benchmark: error in fl/f0 against wall time, capstan_ocp against scipy's solve_bvp.

Three scenes (d = 5, mu = 0.35, f0 = 2e-2, arc; d = 5, f0 = 2e-3, point; the spring-steel
belt d = 250, ell = 3480, mu = 0.15, f0 = 1e-5, arc). In one process, side by side:

* capstan_ocp, ``solve_regime(..., error=False)`` from its cold guess, on nested meshes of
  degree 3, 4 and 5 (the NLP build is paid once per mesh and reported apart);
* the peer, :func:`capstan_ocp.peer_bvp.solve_bvp_regime` from the same cold profile, at
  ``tol`` = 1e-3 ... 1e-10 (201 uniform initial nodes, at most 30000 nodes).

The error is against :mod:`capstan_ocp.reference` (quadrature + matrix exponential). Times are
medians over repeats. For each accuracy level the fastest run of each solver that reaches it
is compared; the ratio is peer time / capstan_ocp time. Writes figures/error_vs_runtime.png
and bench/error_vs_runtime.md.

Run: ``python bench/bench_error_vs_runtime.py [--repeats 5]``
"""
from __future__ import annotations

import argparse
import statistics
import time
import warnings
from pathlib import Path

import capstan_ocp as co
from capstan_ocp.assembler import problem
from capstan_ocp.peer_bvp import solve_bvp_regime
from capstan_ocp.reference import reference

SCENES = {
    "arc d=5 f0=2e-2": dict(f0=2e-2, d=5.0, mu=0.35, contact="arc", xi=1 / 12, ell=40.0),
    "point d=5 f0=2e-3": dict(f0=2e-3, d=5.0, mu=0.35, contact="point", xi=1 / 12, ell=40.0),
    "steel belt f0=1e-5": dict(f0=1e-5, d=250.0, mu=0.15, contact="arc", xi=1 / 12, ell=3480.0),
}
MESHES = [co.Mesh(n, 2 * n, k) for k in (3, 4, 5) for n in (2, 4, 8, 16, 32)]
TOLS = [10.0 ** -k for k in range(3, 11)]
LEVELS = [10.0 ** -k for k in range(4, 11)]
ROOT = Path(__file__).resolve().parents[1]


def _median_time(fn, repeats):
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
        if times[-1] > 2.0:  # a slow configuration: one run is enough
            break
    return statistics.median(times), out


def run(repeats: int = 5) -> dict:
    results = {}
    for name, sc in SCENES.items():
        ref = reference(sc["f0"], sc["d"], sc["mu"], sc["contact"], sc["xi"], sc["ell"])
        scene = co.Scene(sc["f0"], sc["d"], sc["mu"], sc["xi"], sc["ell"])
        ocp, peer, builds = [], [], []
        for mesh in MESHES:
            prob = problem("sliding_" + sc["contact"], mesh)
            _ = prob.ipopt  # built on first use: build it here so that its construction counts as build
            builds.append(prob.build_time)
            try:
                t, sol = _median_time(lambda m=mesh: co.solve_regime(scene, sc["contact"], mesh=m), repeats)  # noqa: B023
            except co.CapstanError as exc:
                print(f"  {name} {mesh}: {exc}")
                continue
            ocp.append(dict(config=f"K={mesh.degree} N={mesh.arm}/{mesh.arc}", time=t,
                            error=abs(sol.ratio / ref.ratio - 1), unknowns=sol.stats["unknowns"]))
        for tol in TOLS:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                t, res = _median_time(lambda q=sc, t=tol: solve_bvp_regime(
                    q["f0"], q["d"], q["mu"], q["contact"], q["xi"], q["ell"], tol=t, max_nodes=30000), repeats)
            peer.append(dict(config=f"tol={tol:.0e}", time=t, error=abs(res.ratio / ref.ratio - 1),
                             success=res.success, nodes=res.nodes))
        results[name] = dict(ocp=ocp, peer=peer, build=builds)
    return results


def best_times(runs, level, need_success=False):
    ok = [r for r in runs if r["error"] <= level and (r.get("success", True) or not need_success)]
    return min(ok, key=lambda r: r["time"]) if ok else None


def table(results) -> str:
    lines = ["| scene | accuracy in fl/f0 | capstan_ocp (config) | solve_bvp (config) | ratio bvp/ocp |",
             "|---|---|---|---|---|"]
    for name, r in results.items():
        for level in LEVELS:
            a = best_times(r["ocp"], level)
            b = best_times(r["peer"], level, need_success=True)
            fa = f"{1e3 * a['time']:.1f} ms ({a['config']})" if a else "not reached"
            fb = f"{1e3 * b['time']:.1f} ms ({b['config']})" if b else "not reached"
            ratio = f"{b['time'] / a['time']:.1f}" if a and b else ("-" if not a else "ocp only")
            lines.append(f"| {name} | {level:.0e} | {fa} | {fb} | {ratio} |")
    return "\n".join(lines)


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    colors = dict(zip(results, ("tab:blue", "tab:green", "tab:red")))
    floor = 1e-16
    for name, r in results.items():
        for solver, runs, style in (("capstan_ocp", r["ocp"], "o-"), ("solve_bvp", r["peer"], "s--")):
            if solver == "capstan_ocp":
                for K in (3, 4, 5):
                    sel = [x for x in runs if x["config"].startswith(f"K={K}")]
                    ax.loglog([x["time"] for x in sel], [max(x["error"], floor) for x in sel], style,
                              color=colors[name], alpha=0.35 + 0.2 * (K - 3), ms=4,
                              label=f"capstan_ocp K={K}, {name}" if K == 5 else None)
            else:
                ok = [x for x in runs if x["success"]]
                ax.loglog([x["time"] for x in ok], [max(x["error"], floor) for x in ok], style, color=colors[name],
                          mfc="white", ms=5, label=f"solve_bvp, {name}")
    ax.set_xlabel("wall time per solve (s), cold start, median")
    ax.set_ylabel("relative error in fl/f0 (vs. quadrature reference)")
    ax.set_title("Error against run time (faint: capstan_ocp degree 3, 4; solid: 5)", fontsize=10)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)


def main(repeats: int = 5):
    results = run(repeats)
    md = table(results)
    builds = {name: (min(r["build"]), max(r["build"])) for name, r in results.items()}
    text = ("Error against run time, `python bench/bench_error_vs_runtime.py --repeats "
            f"{repeats}` (cold starts from the same profile, medians).\n\n{md}\n\n"
            "NLP build, paid once per mesh (not in the times above): "
            + ", ".join(f"{k}: {1e3 * a:.0f}-{1e3 * b:.0f} ms" for k, (a, b) in builds.items()) + "\n")
    (ROOT / "bench" / "error_vs_runtime.md").write_text(text)
    plot(results, ROOT / "figures" / "error_vs_runtime.png")
    print(text)
    for name, r in results.items():
        print(name)
        for x in r["ocp"]:
            print(f"   ocp  {x['config']:>14}  {1e3 * x['time']:8.2f} ms  err {x['error']:.1e}  n={x['unknowns']}")
        for x in r["peer"]:
            print(f"   bvp  {x['config']:>14}  {1e3 * x['time']:8.2f} ms  err {x['error']:.1e}  nodes={x['nodes']} "
                  f"{'ok' if x['success'] else 'FAILED'}")
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    main(ap.parse_args().repeats)
