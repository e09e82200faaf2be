#!/usr/bin/env bash
# bguard's main job on its built-in default (issue 5, item 5): generate a small
# ABCD sample (BG Sec. 5.2, 10 instances per dataset) plus the BG figure
# instances, mesh every instance with both backends (mu = 1e-2) in isolated
# workers (construction auto: bg on these polynomial inputs), then the RBG figure
# instances (RBG Sec. 5, `bguard gen rbg-figures`) with the rbg construction on
# both backends into the same results, certify every output with the exact
# verifier, run the kernel micro-benchmarks briefly, and write the report
# (Markdown + self-contained HTML). About two minutes on a 2-core machine.
# Prints where the HTML is.
# Usage: scripts/main_job.sh [OUT_DIR]   (after scripts/setup.sh)
# Environment: BGUARD_BIN (default build/bin/bguard), BGUARD_MAIN_COUNT (default 10),
# BGUARD_MAIN_RBG_CONSTRUCTIONS (default rbg; e.g. rbg,rbg-conepair,rbg-visibility).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/main}"
bin="${BGUARD_BIN:-build/bin/bguard}"
count="${BGUARD_MAIN_COUNT:-10}"
rbg_constructions="${BGUARD_MAIN_RBG_CONSTRUCTIONS:-rbg}"
jobs="$(nproc)"
mkdir -p "$out"
rm -rf "$out/data" "$out/results" "$out/report"
datasets=()
rbg_datasets=()
if "$bin" gen --list >/dev/null 2>&1; then
  "$bin" gen ABCD --count "$count" --seed 1 --out "$out/data/abcd" >/dev/null
  "$bin" gen bg-figures --out "$out/data/figures" >/dev/null
  for d in A B C D; do datasets+=("$out/data/abcd/$d"); done
  for d in "$out"/data/figures/*/; do datasets+=("${d%/}"); done
  if "$bin" gen rbg-figures --out "$out/data/rbg_figures" >/dev/null; then
    for d in "$out"/data/rbg_figures/*/; do rbg_datasets+=("${d%/}"); done
  else
    echo "bguard main job: 'bguard gen rbg-figures' failed; no RBG figure runs" >&2
  fi
else
  # Without `bguard gen` in this build: the BG figure fixtures as one dataset.
  echo "bguard main job: 'bguard gen' not available; using tests/fixtures instead of an ABCD sample" >&2
  mkdir -p "$out/data/fixtures"
  for f in authors_scurve authors_blob decic fig3_quadratic fig3_cubic network17 spiral corner1e30; do
    cp "tests/fixtures/$f.json" "$out/data/fixtures/"
  done
  datasets+=("$out/data/fixtures")
fi
"$bin" bench run --datasets "${datasets[@]}" --backends exact,float --mu 1e-2 --jobs "$jobs" \
  --timeout 300 --memory 4G --save-meshes 1 --out "$out/results"
if [ "${#rbg_datasets[@]}" -gt 0 ]; then
  # Rational inputs: the rbg construction (RBG Sec. 3.3); a construction the
  # pipeline cannot run gives honest failure rows, and the report shows them.
  "$bin" bench run --datasets "${rbg_datasets[@]}" --constructions "$rbg_constructions" --backends exact,float \
    --mu 1e-2 --jobs "$jobs" --timeout 60 --memory 4G --save-meshes 1 --out "$out/results"
fi
kernels="$(dirname "$bin")/bench_kernels"
if [ -x "$kernels" ]; then
  "$kernels" --benchmark_min_time=0.02 --benchmark_out="$out/results/kernels.json" \
    --benchmark_out_format=json >/dev/null 2>&1 || echo "bguard main job: kernel benchmarks failed (report continues)" >&2
fi
"$bin" report "$out/results" --out "$out/report" \
  --title "bguard main job (ABCD sample and BG figures, both backends; RBG figures with $rbg_constructions)"
echo "bguard main job: results in $(cd "$out/results" && pwd)/, report: $(cd "$out/report" && pwd)/report.html"
