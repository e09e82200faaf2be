#!/usr/bin/env python3
"""Imports every glyph of a font with `bguard import font`, cleans it with
`bguard clean`, and counts how many pass the exact BG Sec. 3.1 input check
before and after; optionally meshes a sample of the cleaned glyphs that
changed with `bguard mesh --backend exact` and certifies them with
`bguard verify`.

    python3 scripts/clean_glyphs.py --bin build/bin/bguard \
        --font /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf --out DIR \
        [--first N] [--mesh-sample K]

Writes DIR/summary.json (counts, changes by kind, rejections, failures by
reason, the meshed sample) and prints the figures. Glyphs without an outline
(space, control glyphs) are counted as empty, not as failures.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time
from collections import Counter


def run(cmd, timeout=600):
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr, time.monotonic() - t0


def glyph_count(binary, font):
    _, out, _ = run([binary, "import", "font", font, "--glyph", "gid:999999999", "-o", os.devnull])
    m = re.search(r"beyond the font's (\d+) glyphs", out)
    if not m:
        sys.exit("cannot read the glyph count: " + out)
    return int(m.group(1))


def glyph_arguments(ap):
    """The arguments every glyph script takes: the binary, the font, the output directory, the glyph range."""
    ap.add_argument("--bin", required=True)
    ap.add_argument("--font", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--first", type=int, default=0, help="only glyph indices below N (default: all)")


def glyphs_to_run(a):
    """How many glyphs (indices 0..n-1) the parsed arguments ask for."""
    n = glyph_count(a.bin, a.font)
    return min(n, a.first) if a.first else n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    glyph_arguments(ap)
    ap.add_argument("--mesh-sample", type=int, default=0, help="mesh and verify K changed glyphs (every n-th)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    n = glyphs_to_run(a)
    s = {"font": a.font, "glyphs": n, "empty": 0, "import_failed": 0, "passed_before": 0, "failed_before": 0,
         "violations_before": Counter(), "clean_exit": Counter(), "passed_after": 0, "changed": 0,
         "changes": Counter(), "rejected_glyphs": [], "unchanged_roundtrip": 0, "import_s": 0.0, "clean_s": 0.0}
    changed = []
    for g in range(n):
        gid = "gid:%d" % g
        raw = os.path.join(a.out, "g%05d.json" % g)
        code, out, dt = run([a.bin, "import", "font", a.font, "--glyph", gid, "-o", raw])
        s["import_s"] += dt
        if code != 0:
            if "nothing to import" in out or "has no outline" in out:
                s["empty"] += 1
            else:
                s["import_failed"] += 1
            continue
        if "input check (BG Sec. 3.1): passed" in out:
            s["passed_before"] += 1
        else:
            s["failed_before"] += 1
            m = re.search(r"would refuse this file:(.*)", out)
            for cnt, kind in re.findall(r"(\d+) (\w+)", m.group(1) if m else ""):
                s["violations_before"][kind] += int(cnt)
        clean = os.path.join(a.out, "g%05d.clean.json" % g)
        log = os.path.join(a.out, "g%05d.log.json" % g)
        code, out, dt = run([a.bin, "clean", raw, "-o", clean, "--log", log])
        s["clean_s"] += dt
        s["clean_exit"][str(code)] += 1
        if code != 0:
            continue
        if "after: passed" in out:
            s["passed_after"] += 1
        with open(log) as f:
            L = json.load(f)
        if L["changes"]:
            s["changed"] += 1
            changed.append(g)
            for c in L["changes"]:
                s["changes"][c["kind"]] += 1
            rej = [c for c in L["changes"] if c["rejected"]]
            if rej:
                s["rejected_glyphs"].append({"glyph": g, "reasons": [c["reason"] for c in rej][:3]})
        else:
            with open(raw) as f1, open(clean) as f2:
                if f1.read() == f2.read():
                    s["unchanged_roundtrip"] += 1
    sample = []
    if a.mesh_sample and changed:
        step = max(1, len(changed) // a.mesh_sample)
        for g in changed[::step][: a.mesh_sample]:
            clean = os.path.join(a.out, "g%05d.clean.json" % g)
            mesh = os.path.join(a.out, "g%05d.mesh.json" % g)
            code, out, dt = run([a.bin, "mesh", clean, "-o", mesh, "--backend", "exact"])
            entry = {"glyph": g, "mesh_exit": code, "mesh_s": round(dt, 3)}
            if code == 0:
                vcode, vout, vdt = run([a.bin, "verify", mesh, "--curves", clean])
                entry.update({"verify_exit": vcode, "verify_s": round(vdt, 3)})
            else:
                entry["message"] = out.strip().splitlines()[-1] if out.strip() else ""
            sample.append(entry)
    s["mesh_sample"] = sample
    s["mesh_certified"] = sum(1 for e in sample if e.get("verify_exit") == 0)
    outlines = n - s["empty"] - s["import_failed"]
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(s, f, indent=1, default=dict)
    print("%s: %d glyphs, %d with an outline (%d empty, %d import failures)" %
          (a.font, n, outlines, s["empty"], s["import_failed"]))
    print("  before clean: %d of %d pass the Sec. 3.1 check; violations %s" %
          (s["passed_before"], outlines, dict(s["violations_before"])))
    print("  after clean:  %d of %d pass (clean exit codes %s); %d changed, %d unchanged byte for byte" %
          (s["passed_after"], outlines, dict(s["clean_exit"]), s["changed"], s["unchanged_roundtrip"]))
    print("  changes by kind: %s" % dict(s["changes"]))
    print("  glyphs with a rejection: %d" % len(s["rejected_glyphs"]))
    print("  time: import %.1f s, clean %.1f s" % (s["import_s"], s["clean_s"]))
    if sample:
        print("  meshed sample: %d of %d certified (exact backend + verify)" % (s["mesh_certified"], len(sample)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
