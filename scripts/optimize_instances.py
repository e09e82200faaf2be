#!/usr/bin/env python3
"""Remesh named or generated instances with `bguard optimize` and certify
every output with `bguard verify` (issue 12 acceptance on the BG / RBG figure
instances).

For every input file (or every instance of a `bguard gen` directory) and
backend: `bguard mesh`, then `bguard optimize` with a target length relative
to the input's bounding-box diagonal (--uniform F: L = F * diagonal, or
--adaptive F1,F2: [F1, F2] * diagonal, optionally --keep-straight), then
`bguard verify` (rounded conformance for float meshes). Prints one Markdown
row per run (elements, min scaled Jacobian, E_conf mean and max before ->
after, operations, certified) and writes OUT/rows.json; meshes stay in OUT.

    python3 scripts/optimize_instances.py INPUT_OR_DIR... --out OUT [--backends exact,float]
        [--uniform 0.05 | --adaptive 0.01,0.1] [--keep-straight] [--remesh-iterations 4] [--iterations 10]
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "bin", "bguard")
sys.path.insert(0, os.path.join(ROOT, "reports"))
import plot_mesh  # noqa: E402


def inputs(paths):
    for p in paths:
        if os.path.isdir(p):
            for f in sorted(os.listdir(p)):
                if f.endswith(".json") and f != "manifest.json":
                    yield os.path.join(p, f)
        else:
            yield p


def diagonal(curves_file):
    pts = [q for poles, _, _ in plot_mesh.load_curves(curves_file) for q in poles]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return math.hypot(max(xs) - min(xs), max(ys) - min(ys))


def fmt(x, spec):
    """A figure as text; null (a NaN or infinite figure in the stats) as n/a."""
    return "n/a" if x is None else format(x, spec)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inputs", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--backends", default="exact,float")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--uniform", type=float, default=0.05)
    g.add_argument("--adaptive")
    ap.add_argument("--keep-straight", action="store_true")
    ap.add_argument("--remesh-iterations", type=int, default=4)
    ap.add_argument("--iterations", type=int, default=10)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    print("| input | backend | L | elements | min SJ | E_conf mean | E_conf max | split / collapse / flip | ms | certified |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for f in inputs(a.inputs):
        name = os.path.splitext(os.path.basename(f))[0]
        d = diagonal(f)
        for backend in a.backends.split(","):
            mesh = os.path.join(a.out, f"{name}.{backend}.mesh.json")
            r = subprocess.run([BIN, "mesh", f, "-o", mesh, "--backend", backend], capture_output=True, text=True)
            if r.returncode != 0:
                print(f"| {name} | {backend} | - | meshing failed ({r.returncode}) | | | | | | |", flush=True)
                rows.append({"input": f, "backend": backend, "meshed": False})
                continue
            out = os.path.join(a.out, f"{name}.{backend}.opt.json")
            stats = out + ".stats.json"
            sizing = (["--adaptive", ",".join(str(float(x) * d) for x in a.adaptive.split(","))] if a.adaptive
                      else ["--target-length", str(a.uniform * d)])
            cmd = [BIN, "optimize", mesh, "--curves", f, "-o", out, "--stats", stats, "--remesh-iterations",
                   str(a.remesh_iterations), "--iterations", str(a.iterations)] + sizing
            if a.keep_straight:
                cmd.append("--keep-straight")
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                print(f"| {name} | {backend} | {sizing[1]} | optimize failed ({r.returncode}): "
                      f"{(r.stdout + r.stderr).strip().splitlines()[-1]} | | | | | | no |", flush=True)
                rows.append({"input": f, "backend": backend, "meshed": True, "optimized": False,
                             "code": r.returncode, "message": r.stdout + r.stderr})
                continue
            v = subprocess.run([BIN, "verify", out, "--curves", f] +
                               (["--conformance", "rounded"] if backend == "float" else []),
                               capture_output=True, text=True)
            s = json.load(open(stats))
            qb, qa, o = s["quality_before"], s["quality_after"], s["operations"]
            row = {"input": f, "backend": backend, "meshed": True, "optimized": True, "certified": v.returncode == 0,
                   "target": sizing[1], "quality_before": qb, "quality_after": qa, "operations": o, "ms": s["ms"]}
            rows.append(row)
            print(f"| {name} | {backend} | {sizing[1][:8]} | {qb['elements']} -> {qa['elements']} | "
                  f"{fmt(qb['min_scaled_jacobian'], '.2g')} -> {fmt(qa['min_scaled_jacobian'], '.2g')} | "
                  f"{fmt(qb['e_conf_mean'], '.3g')} -> {fmt(qa['e_conf_mean'], '.3g')} | "
                  f"{fmt(qb['e_conf_max'], '.3g')} -> {fmt(qa['e_conf_max'], '.3g')} | "
                  f"{o['split']['done']} / {o['collapse']['done']} / {o['flip']['done']} | {s['ms']['total']:.0f} | "
                  f"{'yes' if v.returncode == 0 else 'NO'} |", flush=True)
    json.dump(rows, open(os.path.join(a.out, "rows.json"), "w"), indent=1)
    done = [r for r in rows if r.get("optimized")]
    print(f"\n{sum(r['certified'] for r in done)} / {len(done)} optimized meshes certified; "
          f"{sum(1 for r in rows if r.get('meshed') and not r.get('optimized'))} optimisation failures; "
          f"{sum(1 for r in rows if not r.get('meshed'))} inputs not meshed")


if __name__ == "__main__":
    main()
