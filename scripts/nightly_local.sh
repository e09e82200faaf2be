#!/usr/bin/env bash
# The nightly chain of .github/workflows/nightly.yml on one machine, with N
# shard processes in parallel instead of N CI jobs (issue 14): the steps of
# scripts/nightly_steps.sh (gen, shard K/N for K = 1..N, finish: bench merge,
# report, history add, dashboard), the same ones the workflow and the Slurm
# example (scripts/slurm/) run, so that the whole chain is tested here
# (tests/scripts: 3 shards against one unsharded run).
#
# Usage: scripts/nightly_local.sh [--shards N] [--out DIR] [--db HISTORY.sqlite]
#            [--baseline COMMIT] [--fail-on-regression PCT] [--no-report]
# Defaults: 3 shards, out/nightly, DIR/history.sqlite. Datasets, backends, mu:
# the NIGHTLY_* variables of scripts/nightly_steps.sh (default: one instance
# per ABCD set plus 3 sweep-10 instances, both backends, mu 1e-2: 14 runs).
# Environment: BGUARD_BIN (default build/bin/bguard).
# Exit code: that of the first step that failed (the dashboard's 1 when the
# regression gate is exceeded), else 0. Prints where the site is.
set -euo pipefail
cd "$(dirname "$0")/.."
shards=3 out="out/nightly" db="" finish=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --db) db="$2"; shift 2 ;;
    --baseline|--fail-on-regression) finish+=("$1" "$2"); shift 2 ;;
    --no-report) finish+=("$1"); shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "nightly_local: unknown option '$1' (--help)" >&2; exit 2 ;;
  esac
done
case "$shards" in ''|*[!0-9]*|0) echo "nightly_local: --shards must be a positive integer, got '$shards'" >&2; exit 2 ;; esac
steps=scripts/nightly_steps.sh
bash "$steps" gen "$out"
rm -rf "$out/shards"
mkdir -p "$out/shards"
pids=()
for k in $(seq 1 "$shards"); do
  bash "$steps" shard "$out" "$k" "$shards" 2>"$out/shards/$k.log" &
  pids+=("$!")
done
rc=0
for k in $(seq 1 "$shards"); do
  code=0
  wait "${pids[$((k - 1))]}" || code=$?
  if [ "$code" -ne 0 ]; then
    echo "nightly_local: shard $k/$shards failed (exit $code); its log: $out/shards/$k.log" >&2
    [ "$rc" -ne 0 ] || rc=$code
  fi
done
[ "$rc" -eq 0 ] || exit "$rc"
echo "[nightly] $shards shards done" >&2
bash "$steps" finish "$out" "${db:-$out/history.sqlite}" "${finish[@]}"
