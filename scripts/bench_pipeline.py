#!/usr/bin/env python3
"""End-to-end benchmark of `bguard mesh` (BG issue 2 performance figures).

Generates (with `bguard gen`, fixed seeds) an isolated-curves instance (C
style) and a network instance (D style) of about 100, 1,000 and 10,000
curves, then times the whole `bguard mesh` process (read, pipeline, write)
single-threaded on both backends. Reports medians over repeated runs, the
float/exact ratio, and the growth ratio per 10x curves. Writes
OUT/bench_pipeline.json (with a context block: commit, build type, host, CPU,
date) and prints a Markdown table.

    python3 scripts/bench_pipeline.py [--out out/bench] [--runs 5] [--sizes 100,1000,10000]
"""
import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "bin", "bguard")


def context():
    def sh(*cmd):
        try:
            return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT).stdout.strip()
        except OSError:
            return ""
    cpu = ""
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    cache = {}
    try:
        for line in open(os.path.join(ROOT, "build", "CMakeCache.txt")):
            if line.startswith(("CMAKE_BUILD_TYPE:", "CMAKE_CXX_COMPILER:")):
                k, v = line.strip().split("=", 1)
                cache[k.split(":")[0]] = v
    except OSError:
        pass
    return {"commit": sh("git", "rev-parse", "--short=12", "HEAD"), "build_type": cache.get("CMAKE_BUILD_TYPE", ""),
            "compiler": cache.get("CMAKE_CXX_COMPILER", ""), "host": platform.node(), "cpu": cpu,
            "cpus": os.cpu_count(), "date": datetime.datetime.now(datetime.timezone.utc).isoformat(),
            "command": " ".join(sys.argv)}


def generate(kind, curves, out):
    d = os.path.join(out, f"{kind}{curves}")
    if not os.path.exists(os.path.join(d, "manifest.json")):
        subprocess.run([BIN, "gen", kind, "--count", "1", "--curves", str(curves), "--seed", "2020", "--out", d,
                        "--quiet"], check=True)
    files = sorted(f for f in os.listdir(d) if f.endswith(".json") and f != "manifest.json")
    path = os.path.join(d, files[0])
    return path, len(json.load(open(path))["curves"])


def time_mesh(path, backend, runs, out):
    mesh = os.path.join(out, "last.mesh.json")
    cmd = [BIN, "mesh", path, "-o", mesh, "--backend", backend]
    subprocess.run(cmd, check=True, capture_output=True)  # warm-up
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), max(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--sizes", default="100,1000,10000")
    ap.add_argument("--kinds", default="C,D")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for kind in a.kinds.split(","):
        for size in [int(s) for s in a.sizes.split(",")]:
            path, curves = generate(kind, size, a.out)
            for backend in ("float", "exact"):
                runs = a.runs if size <= 1000 or backend == "float" else max(1, a.runs // 2)
                med, lo, hi = time_mesh(path, backend, runs, a.out)
                rows.append({"dataset": kind, "curves": curves, "backend": backend, "median_s": med, "min_s": lo,
                             "max_s": hi, "runs": runs})
                print(f"{kind} {curves:6d} {backend:5s} median {med:8.3f} s  (min {lo:.3f}, max {hi:.3f}, {runs} runs)",
                      flush=True)
    doc = {"context": context(), "benchmarks": rows}
    with open(os.path.join(a.out, "bench_pipeline.json"), "w") as f:
        json.dump(doc, f, indent=1)
    print("\n| dataset | curves | float median s | exact median s | exact/float | growth per 10x (float, exact) |")
    print("|---|---|---|---|---|---|")
    by = {(r["dataset"], r["curves"], r["backend"]): r["median_s"] for r in rows}
    for kind in a.kinds.split(","):
        sizes = sorted({r["curves"] for r in rows if r["dataset"] == kind})
        prev = None
        for c in sizes:
            f, e = by[(kind, c, "float")], by[(kind, c, "exact")]
            growth = f"{f / prev[0]:.1f}x, {e / prev[1]:.1f}x" if prev else "-"
            print(f"| {kind} | {c} | {f:.3f} | {e:.3f} | {e / f:.1f} | {growth} |")
            prev = (f, e)
    print(f"\n{doc['context']['cpu']} ({doc['context']['cpus']} cores), {doc['context']['build_type']} build, "
          f"commit {doc['context']['commit']}; results in {os.path.join(a.out, 'bench_pipeline.json')}")


if __name__ == "__main__":
    main()
