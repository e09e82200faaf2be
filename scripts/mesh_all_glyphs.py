#!/usr/bin/env python3
"""Every glyph of a font through the whole pipeline: `bguard import font`,
`bguard clean`, then `bguard bench run` (mesh on the exact backend and the
verifier's exact certificate, each run its own worker process with the
harness's time and memory limits). Issue 13's glyph acceptance: every glyph
imports, cleans, meshes exact and is certified, except those listed with a
reason (at most 1 %).

    python3 scripts/mesh_all_glyphs.py --bin build/bin/bguard \
        --font /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf --out DIR \
        [--first N] [--jobs J] [--timeout S]

Writes DIR/clean/ (one cleaned instance per glyph with an outline, and a
bguard-dataset-manifest), DIR/bench/ (the harness's runs.jsonl) and
DIR/summary.json: glyph counts (empty glyphs -- space, control glyphs --
have no outline and are not failures), import / clean failures with their
messages, meshing failures by step with reasons, certified count, the list
of exceptions with reasons, and times (import, clean, mesh, verify: total
and median per glyph). Prints the figures.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

from clean_glyphs import glyph_arguments, glyphs_to_run  # shared with scripts/clean_glyphs.py


def run(cmd, timeout=600):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout + p.stderr, time.monotonic() - t0
    except subprocess.TimeoutExpired:
        return -9, "timeout after %s s" % timeout, time.monotonic() - t0


def prepare(binary, font, out, g, timeout):
    """Import and clean glyph g; returns its row."""
    raw = os.path.join(out, "raw", "g%05d.json" % g)
    clean = os.path.join(out, "clean", "g%05d.json" % g)
    log = os.path.join(out, "raw", "g%05d.log.json" % g)
    row = {"glyph": g, "status": None}
    code, msg, dt = run([binary, "import", "font", font, "--glyph", "gid:%d" % g, "-o", raw], timeout)
    row["import_s"] = dt
    if code != 0:
        empty = "nothing to import" in msg or "has no outline" in msg
        row.update(status="empty" if empty else "import_failed", message=msg.strip().splitlines()[-1] if msg.strip() else "")
        return row
    code, msg, dt = run([binary, "clean", raw, "-o", clean, "--log", log], timeout)
    row["clean_s"] = dt
    if code != 0:
        row.update(status="clean_failed", exit=code, message=msg.strip().splitlines()[-1] if msg.strip() else "")
        return row
    with open(log) as f:
        L = json.load(f)
    row["changes"] = Counter(c["kind"] for c in L["changes"])
    row["rejected"] = [c["reason"] for c in L["changes"] if c["rejected"]][:3]
    row["status"] = "cleaned"
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    glyph_arguments(ap)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=int, default=300, help="seconds per import, clean and bench run")
    a = ap.parse_args()
    for d in ("raw", "clean"):
        os.makedirs(os.path.join(a.out, d), exist_ok=True)
    n = glyphs_to_run(a)
    t0 = time.monotonic()
    with ThreadPoolExecutor(max_workers=a.jobs) as ex:
        rows = list(ex.map(lambda g: prepare(a.bin, a.font, a.out, g, a.timeout), range(n)))
    prep_s = time.monotonic() - t0
    cleaned = [r for r in rows if r["status"] == "cleaned"]
    stem = os.path.splitext(os.path.basename(a.font))[0]
    manifest = {"format": "bguard-dataset-manifest", "version": 1, "dataset": "glyphs-" + stem,
                "description": "every glyph of %s with an outline, imported and cleaned" % a.font,
                "generator": "scripts/mesh_all_glyphs.py",
                "instances": [{"file": "g%05d.json" % r["glyph"]} for r in cleaned]}
    with open(os.path.join(a.out, "clean", "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=1)
    bench = os.path.join(a.out, "bench")
    t1 = time.monotonic()
    code, msg, _ = run([a.bin, "bench", "run", "--datasets", os.path.join(a.out, "clean"), "--out", bench,
                        "--backends", "exact", "--jobs", str(a.jobs), "--timeout", str(a.timeout),
                        "--save-meshes", "0", "--no-progress"], timeout=None)
    bench_s = time.monotonic() - t1
    if code not in (0, 4):
        print(msg)
    runs = {}
    with open(os.path.join(bench, "runs.jsonl")) as f:
        for line in f:
            line = line.strip()
            if line:
                r = json.loads(line)
                runs[r["instance"]] = r
    by = {"g%05d" % r["glyph"]: r for r in cleaned}
    exceptions, certified, mesh_ms, verify_ms = [], 0, [], []
    fail_steps = Counter()
    for name, r in by.items():
        b = runs.get(name)
        if b is None:
            exceptions.append({"glyph": r["glyph"], "reason": "no bench row"})
            continue
        ms = b.get("ms") or {}
        if ms.get("pipeline") is not None:
            mesh_ms.append(ms["pipeline"])
        if ms.get("verify") is not None:
            verify_ms.append(ms["verify"])
        verdict = (b.get("verify") or {}).get("verdict")
        if b["outcome"] == "success" and verdict == "certified":
            certified += 1
            continue
        fail = b.get("failure") or {}
        fail_steps["%s/%s" % (fail.get("kind"), fail.get("step"))] += 1
        exceptions.append({"glyph": r["glyph"], "outcome": b["outcome"], "verdict": verdict,
                           "failure": fail.get("kind"), "step": fail.get("step"), "reason": fail.get("reason")})
    for r in rows:
        if r["status"] in ("import_failed", "clean_failed"):
            exceptions.append({"glyph": r["glyph"], "outcome": r["status"], "reason": r.get("message")})
    outlines = sum(1 for r in rows if r["status"] != "empty")
    changes = Counter()
    for r in cleaned:
        changes.update(r["changes"])
    s = {"font": a.font, "glyphs": n, "empty": n - outlines, "outlines": outlines, "cleaned": len(cleaned),
         "changed": sum(1 for r in cleaned if r["changes"]), "changes_by_kind": dict(changes),
         "glyphs_with_rejected_pieces": [{"glyph": r["glyph"], "reasons": r["rejected"]} for r in cleaned if r["rejected"]],
         "certified": certified, "exceptions": sorted(exceptions, key=lambda e: e["glyph"]),
         "failures_by_step": dict(fail_steps),
         "exception_rate": (len(exceptions) / outlines) if outlines else 0.0,
         "time_s": {"import_clean_wall": prep_s, "bench_wall": bench_s,
                    "import_total": sum(r.get("import_s", 0) for r in rows),
                    "clean_total": sum(r.get("clean_s", 0) for r in rows),
                    "mesh_total": sum(mesh_ms) / 1e3, "verify_total": sum(verify_ms) / 1e3,
                    "mesh_median_ms": statistics.median(mesh_ms) if mesh_ms else None,
                    "verify_median_ms": statistics.median(verify_ms) if verify_ms else None}}
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(s, f, indent=1)
    print("%s: %d glyphs, %d with an outline (%d empty)" % (a.font, n, outlines, n - outlines))
    print("  imported and cleaned: %d (%d changed: %s)" % (len(cleaned), s["changed"], dict(changes)))
    print("  meshed (exact) and certified: %d of %d outlines; exceptions: %d (%.2f %%)" %
          (certified, outlines, len(exceptions), 100.0 * s["exception_rate"]))
    for e in s["exceptions"][:50]:
        print("    glyph %d: %s" % (e["glyph"], json.dumps({k: v for k, v in e.items() if k != "glyph"})))
    t = s["time_s"]
    print("  time: import + clean %.0f s wall (per-glyph wall summed: import %.0f s, clean %.0f s); bench %.0f s wall "
          "(mesh %.1f s, median %.1f ms; verify %.1f s, median %.1f ms)" %
          (t["import_clean_wall"], t["import_total"], t["clean_total"], t["bench_wall"], t["mesh_total"],
           t["mesh_median_ms"] or 0, t["verify_total"], t["verify_median_ms"] or 0))
    return 0 if s["exception_rate"] <= 0.01 else 1


if __name__ == "__main__":
    sys.exit(main())
