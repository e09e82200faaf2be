#!/usr/bin/env bash
# The built-in default job: mesh the BG figure fixtures with both backends,
# certify every mesh with the exact verifier, and draw them.
# Usage: scripts/main_job.sh [OUT_DIR]   (after scripts/setup.sh)
set -uo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/main}"
mkdir -p "$out"
bin=build/bin/bguard
status=0
printf '%-16s %-6s %-8s %9s %9s %10s  %s\n' fixture backend outcome curved straight ms verifier > "$out/summary.txt"
for f in authors_scurve authors_blob decic fig3_quadratic fig3_cubic network17 spiral corner1e30; do
  for b in exact float; do
    in="tests/fixtures/$f.json"
    mesh="$out/$f.$b.mesh.json"
    "$bin" mesh "$in" -o "$mesh" --backend "$b" --stats "$out/$f.$b.stats.json" >/dev/null 2>"$out/$f.$b.log"
    verdict="-"
    if [ -f "$mesh" ]; then
      if "$bin" verify "$mesh" --curves "$in" --report "$out/$f.$b.verify.json" >/dev/null 2>>"$out/$f.$b.log"; then
        verdict="certified"
      else
        verdict="not certified: $(grep -E 'failed|undecided' "$out/$f.$b.log" | grep -v '^bguard' | head -n 3 | sed 's/^ *//' | tr '\n' ';')"
      fi
      python3 reports/plot_mesh.py "$mesh" --curves "$in" -o "$out/$f.$b.png" >/dev/null 2>&1 || true
    fi
    python3 - "$out/$f.$b.stats.json" "$f" "$b" "$verdict" >> "$out/summary.txt" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); c = s["counts"]
print(f"{sys.argv[2]:<16} {sys.argv[3]:<6} {s['outcome']:<8} {c['curved_elements']:>9} {c['straight_elements']:>9} "
      f"{s['ms']['pipeline']:>10.1f}  {sys.argv[4] if s['outcome'] == 'success' else s.get('failed_step', '') + ': ' + s.get('reason', '')}")
PY
  done
done
cat "$out/summary.txt"
echo
echo "bguard main job: meshes, stats, verifier reports and pictures are in $(cd "$out" && pwd)/"
echo "summary: $(cd "$out" && pwd)/summary.txt"
exit $status
