#!/usr/bin/env python3
"""End-to-end benchmark of `bguard mesh` (BG issue 2 performance figures).

Generates (with `bguard gen`, fixed seeds) an isolated-curves instance (C
style) and a network instance (D style) of about 100, 1,000 and 10,000
curves, then times the whole `bguard mesh` process (read, pipeline, write)
single-threaded on both backends. Reports medians over repeated runs, the
float/exact ratio, and the growth ratio per 10x curves. Writes
OUT/bench_pipeline.json (with a context block: commit, build type, host, CPU,
date) and prints a Markdown table.

    python3 scripts/bench_pipeline.py [--out out/bench] [--runs 5] [--sizes 100,1000,10000] [--vs OLD_BGUARD]

With --vs, the same instances also run on OLD_BGUARD, interleaved, and the
table gives the exact before/after ratio of ms.pipeline, element counts,
output size, number bits and verification time (issue 10).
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


def time_mesh(binary, path, backend, runs, out, tag):
    """Runs `bguard mesh --stats` `runs` times (after a warm-up); returns the
    medians of the whole process and of ms.pipeline, and the last run's
    element count, output size and number sizes."""
    mesh = os.path.join(out, f"last.{tag}.mesh.json")
    stats = os.path.join(out, f"last.{tag}.stats.json")
    cmd = [binary, "mesh", path, "-o", mesh, "--backend", backend, "--stats", stats]
    subprocess.run(cmd, check=True, capture_output=True)  # warm-up
    wall, pipe = [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        wall.append(time.perf_counter() - t0)
        pipe.append(json.load(open(stats))["ms"]["pipeline"] / 1000)
    st = json.load(open(stats))
    nums = st.get("numbers", {})
    row = {"median_s": statistics.median(wall), "min_s": min(wall), "max_s": max(wall),
           "pipeline_median_s": statistics.median(pipe), "elements": st["counts"]["elements"],
           "output_bytes": os.path.getsize(mesh),
           "bits_total": nums.get("numerator_bits_total", 0) + nums.get("denominator_bits_total", 0) if nums else None,
           "bits_max": max(nums.get("numerator_bits_max", 0), nums.get("denominator_bits_max", 0)) if nums else None}
    # Verification of the written mesh (the oracle), one run, whole process.
    vcmd = [BIN, "verify", mesh, "--curves", path] + (["--conformance", "rounded"] if backend == "float" else [])
    t0 = time.perf_counter()
    v = subprocess.run(vcmd, capture_output=True, text=True)
    row["verify_s"] = time.perf_counter() - t0
    row["certified"] = v.returncode == 0
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--sizes", default="100,1000,10000")
    ap.add_argument("--kinds", default="C,D")
    ap.add_argument("--vs", metavar="OLD_BGUARD", help="a second (before) binary, run interleaved on the same "
                    "instances: the table then gives before/after ratios")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    binaries = [("after", BIN)] + ([("before", a.vs)] if a.vs else [])
    rows = []
    for kind in a.kinds.split(","):
        for size in [int(s) for s in a.sizes.split(",")]:
            path, curves = generate(kind, size, a.out)
            for backend in ("float", "exact"):
                runs = a.runs if size <= 1000 or backend == "float" else max(1, a.runs // 2)
                for tag, binary in binaries:
                    r = time_mesh(binary, path, backend, runs, a.out, tag)
                    r.update({"dataset": kind, "curves": curves, "backend": backend, "binary": tag, "runs": runs})
                    rows.append(r)
                    print(f"{kind} {curves:6d} {backend:5s} {tag:6s} pipeline {r['pipeline_median_s']:8.3f} s, "
                          f"process {r['median_s']:8.3f} s ({runs} runs), {r['elements']} elements, "
                          f"{r['output_bytes'] / 1e6:.1f} MB, bits {r['bits_total']} (max {r['bits_max']}), "
                          f"verify {r['verify_s']:.2f} s {'certified' if r['certified'] else 'NOT CERTIFIED'}",
                          flush=True)
    doc = {"context": context(), "before_binary": a.vs, "benchmarks": rows}
    with open(os.path.join(a.out, "bench_pipeline.json"), "w") as f:
        json.dump(doc, f, indent=1)
    by = {(r["dataset"], r["curves"], r["backend"], r["binary"]): r for r in rows}
    print("\nms.pipeline medians (s); growth per 10x curves of exact pipeline time")
    print("| dataset | curves | float | exact | exact/float | exact growth per 10x |"
          + (" exact before | exact before/after | elements after (before) | MB after (before) | bits after (before) | verify s after (before) |" if a.vs else ""))
    print("|---|---|---|---|---|---|" + ("---|---|---|---|---|---|" if a.vs else ""))
    for kind in a.kinds.split(","):
        sizes = sorted({r["curves"] for r in rows if r["dataset"] == kind})
        prev = None
        for c in sizes:
            f, e = by[(kind, c, "float", "after")], by[(kind, c, "exact", "after")]
            growth = f"{e['pipeline_median_s'] / prev:.1f}x" if prev else "-"
            line = (f"| {kind} | {c} | {f['pipeline_median_s']:.3f} | {e['pipeline_median_s']:.3f} | "
                    f"{e['pipeline_median_s'] / f['pipeline_median_s']:.1f} | {growth} |")
            if a.vs:
                b = by[(kind, c, "exact", "before")]
                line += (f" {b['pipeline_median_s']:.3f} | {b['pipeline_median_s'] / e['pipeline_median_s']:.2f}x |"
                         f" {e['elements']} ({b['elements']}) | {e['output_bytes'] / 1e6:.1f} ({b['output_bytes'] / 1e6:.1f}) |"
                         f" {e['bits_total']} ({b['bits_total']}) | {e['verify_s']:.2f} ({b['verify_s']:.2f}) |")
            print(line)
            prev = e["pipeline_median_s"]
    print(f"\n{doc['context']['cpu']} ({doc['context']['cpus']} cores), {doc['context']['build_type']} build, "
          f"commit {doc['context']['commit']}; results in {os.path.join(a.out, 'bench_pipeline.json')}")


if __name__ == "__main__":
    main()
