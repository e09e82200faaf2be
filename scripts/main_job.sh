#!/usr/bin/env bash
# bguard's main job on its built-in default (issue 5, item 5): generate a small
# ABCD sample (BG Sec. 5.2, 10 instances per dataset) plus the BG figure
# instances, mesh every instance with both backends (mu = 1e-2) in isolated
# workers (construction auto: bg on these polynomial inputs), then the RBG figure
# instances (RBG Sec. 5, `bguard gen rbg-figures`) with the rbg construction on
# both backends into the same results, certify every output with the exact
# verifier, run the kernel micro-benchmarks briefly, and write the report
# (Markdown + self-contained HTML). The report's "RBG figures" section (RBG
# Figs. 7, 8, 10) reads its own results directory, OUT_DIR/results_rbg_figures:
# rbg-fig7 with every construction x every point o (exact, all 5 meshes kept),
# rbg-fig8 at mu 1e-2 and 1e-1, rbg-fig10 at mu 1e-2 (a few seconds; kept apart
# so that the grid's variants do not enter the main tables). About two minutes
# on a 2-core machine.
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
rm -rf "$out/data" "$out/results" "$out/results_rbg_figures" "$out/report"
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
  # The RBG figures section (reports/rbg_figures.py): Fig. 7's grid with every
  # construction (one that is not available gives failure rows: "failed" cells),
  # Fig. 8 at both mu, Fig. 10.
  fig="$out/data/rbg_figures"
  figres="$out/results_rbg_figures"
  figrun=(--backends exact --jobs "$jobs" --timeout 60 --memory 4G --no-progress --out "$figres")
  figwarn="bguard main job: a bench run for the RBG figures section failed (the report shows what is there)"
  if [ -d "$fig/rbg-fig7" ]; then
    "$bin" bench run --datasets "$fig/rbg-fig7" --constructions rbg,rbg-conepair,rbg-visibility \
      --o-points midpoint,p0,below-w,below-half-w --mu 1e-2 --save-meshes 5 "${figrun[@]}" || echo "$figwarn" >&2
  fi
  if [ -d "$fig/rbg-fig8" ]; then
    "$bin" bench run --datasets "$fig/rbg-fig8" --constructions rbg --mu 1e-2,1e-1 --save-meshes 1 \
      "${figrun[@]}" || echo "$figwarn" >&2
  fi
  if [ -d "$fig/rbg-fig10" ]; then
    "$bin" bench run --datasets "$fig/rbg-fig10" --constructions rbg --mu 1e-2 --save-meshes 1 \
      "${figrun[@]}" || echo "$figwarn" >&2
  fi
fi
figure_args=()
if [ -f "$out/results_rbg_figures/runs.jsonl" ]; then
  figure_args=(--rbg-figures "$out/results_rbg_figures")
fi
kernels="$(dirname "$bin")/bench_kernels"
if [ -x "$kernels" ]; then
  "$kernels" --benchmark_min_time=0.02 --benchmark_out="$out/results/kernels.json" \
    --benchmark_out_format=json >/dev/null 2>&1 || echo "bguard main job: kernel benchmarks failed (report continues)" >&2
fi
"$bin" report "$out/results" --out "$out/report" ${figure_args[@]+"${figure_args[@]}"} --bguard "$bin" \
  --title "bguard main job (ABCD sample and BG figures, both backends; RBG figures with $rbg_constructions)"
echo "bguard main job: results in $(cd "$out/results" && pwd)/, report: $(cd "$out/report" && pwd)/report.html"
