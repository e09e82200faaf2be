#!/usr/bin/env python3
"""Benchmark of `bguard optimize` with a uniform target length (issue 12).

Generates C instances (`bguard gen C --count 1 --seed 1 --curves N`), meshes
them (`bguard mesh`, one backend), and times `bguard optimize --target-length
L` as a whole process (read, certify input, remesh + geometric phases,
quality, write), single-threaded, for each solver. Every output is checked
with `bguard verify` (rounded conformance for float meshes). Reports the
median wall time over --runs, the child's CPU time, the elements before and
after, the time per output element (cost growth) and the stats' phase times,
as OUT/bench_optimize.json and a Markdown table.

    python3 scripts/bench_optimize.py [--out out/bench_opt] [--sizes 100,1000] [--target 0.05,0.05]
                                      [--backend float] [--runs 3] [--solvers ceres,newton]
                                      [--remesh-iterations 8] [--iterations 50] [--bin BGUARD]

--bin times another bguard binary (a before/after comparison in one run:
build the old commit elsewhere and pass its binary; generation, meshing and
verification always use this tree's build/bin/bguard).
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "bin", "bguard")


def run(args, check=True, binary=None):
    r = subprocess.run([binary or BIN] + args, capture_output=True, text=True)
    if check and r.returncode != 0:
        sys.exit(f"bguard {' '.join(args)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    return r


def timed(args, binary=None):
    """Wall seconds and the child's CPU seconds of one bguard process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    r = run(args, binary=binary)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="out/bench_opt")
    ap.add_argument("--sizes", default="100,1000")
    ap.add_argument("--target", default="0.05,0.05", help="target length per size (the generated rectangle grows with the curve count, so equal L is equal density)")
    ap.add_argument("--backend", default="float")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--solvers", default="ceres,newton")
    ap.add_argument("--remesh-iterations", type=int, default=8)
    ap.add_argument("--iterations", type=int, default=50)
    ap.add_argument("--bin", default=None, help="the bguard binary to time (default: this tree's build)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    sizes = [int(s) for s in a.sizes.split(",")]
    targets = [float(t) for t in a.target.split(",")]
    if len(targets) != len(sizes):
        sys.exit("--target needs one length per size")
    rows = []
    for n, L in zip(sizes, targets):
        d = os.path.join(a.out, f"C{n}")
        run(["gen", "C", "--out", d, "--count", "1", "--seed", "1", "--curves", str(n)])
        curves = os.path.join(d, sorted(f for f in os.listdir(d) if f.endswith(".json") and f != "manifest.json")[0])
        mesh = os.path.join(a.out, f"C{n}_{a.backend}.mesh.json")
        run(["mesh", curves, "-o", mesh, "--backend", a.backend])
        for solver in a.solvers.split(","):
            out = os.path.join(a.out, f"C{n}_{a.backend}_{solver}.opt.json")
            stats = out + ".stats.json"
            walls, cpus = [], []
            for _ in range(a.runs):
                w, c, _ = timed(["optimize", mesh, "--curves", curves, "-o", out, "--stats", stats,
                                 "--target-length", str(L), "--solver", solver,
                                 "--remesh-iterations", str(a.remesh_iterations), "--iterations", str(a.iterations)],
                             binary=a.bin)
                walls.append(w)
                cpus.append(c)
            v = run(["verify", out, "--curves", curves] + (["--conformance", "rounded"] if a.backend == "float" else []),
                    check=False)
            s = json.load(open(stats))
            row = {"binary": a.bin or BIN, "curves": n, "target_length": L, "backend": a.backend, "solver": solver,
                   "elements_before": s["quality_before"]["elements"], "elements_after": s["quality_after"]["elements"],
                   "wall_s_median": statistics.median(walls), "cpu_s_median": statistics.median(cpus),
                   "ms": s["ms"], "operations": s["operations"], "certified": v.returncode == 0,
                   "quality_before": s["quality_before"], "quality_after": s["quality_after"]}
            row["us_per_output_element"] = 1e6 * row["wall_s_median"] / max(1, row["elements_after"])
            row["cpu_us_per_output_element"] = 1e6 * row["cpu_s_median"] / max(1, row["elements_after"])
            rows.append(row)
            print(f"C{n} {solver}: {row['elements_before']} -> {row['elements_after']} elements, "
                  f"wall {row['wall_s_median']:.2f} s (cpu {row['cpu_s_median']:.2f} s), certified {row['certified']}",
                  flush=True)
    json.dump({"rows": rows, "load_average": os.getloadavg(), "cpu_times": "children's user + system s"}, open(os.path.join(a.out, "bench_optimize.json"), "w"),
              indent=1)
    print("\n| curves | L | solver | elements before -> after | wall s (median) | CPU s | ms combinatorial / geometric | "
          "split / collapse / flip done | min SJ before -> after | E_conf max before -> after | certified |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        o = r["operations"]
        print(f"| {r['curves']} | {r['target_length']} | {r['solver']} | {r['elements_before']} -> {r['elements_after']} | "
              f"{r['wall_s_median']:.2f} | {r['cpu_s_median']:.2f} | {r['ms']['combinatorial']:.0f} / {r['ms']['geometric']:.0f} | "
              f"{o['split']['done']} / {o['collapse']['done']} / {o['flip']['done']} | "
              f"{r['quality_before']['min_scaled_jacobian']:.2g} -> {r['quality_after']['min_scaled_jacobian']:.2g} | "
              f"{r['quality_before']['e_conf_max']:.4g} -> {r['quality_after']['e_conf_max']:.4g} | {r['certified']} |")


if __name__ == "__main__":
    main()
