#!/usr/bin/env bash
# The steps of the nightly benchmark (issue 14), one place for all three ways
# of running it: .github/workflows/nightly.yml (a CI job per shard),
# scripts/slurm/ (a Slurm array task per shard) and scripts/nightly_local.sh
# (a process per shard on this machine, the one that the tests run).
#
#   nightly_steps.sh gen OUT                 datasets into OUT/data (deterministic: seeded)
#   nightly_steps.sh shard OUT K N           bench run --shard K/N -> OUT/shards/K
#   nightly_steps.sh finish OUT DB [--baseline COMMIT] [--fail-on-regression PCT] [--no-report]
#                                            bench merge OUT/shards/* -> OUT/results, report -> OUT/report,
#                                            history add -> DB, dashboard -> OUT/site
#
# Environment: BGUARD_BIN (default build/bin/bguard); NIGHTLY_COUNT instances
# per ABCD set (default 1), NIGHTLY_SWEEP sweep-10 instances (default 3),
# NIGHTLY_SEED (1), NIGHTLY_BACKENDS (exact,float), NIGHTLY_MU (1e-2),
# NIGHTLY_JOBS worker processes per shard (1), NIGHTLY_TIMEOUT seconds per run
# (300).
# Exit code: that of the bguard command that failed (the dashboard's 1 when
# the regression gate is exceeded), 2 for a usage error here.
set -euo pipefail
bin="${BGUARD_BIN:-build/bin/bguard}"
count="${NIGHTLY_COUNT:-1}" sweep="${NIGHTLY_SWEEP:-3}" seed="${NIGHTLY_SEED:-1}"
backends="${NIGHTLY_BACKENDS:-exact,float}" mu="${NIGHTLY_MU:-1e-2}"
jobs="${NIGHTLY_JOBS:-1}" timeout="${NIGHTLY_TIMEOUT:-300}"

usage() { sed -n '7,12p' "$0" >&2; exit 2; }
step() { echo "[nightly] $*" >&2; }
[ $# -ge 2 ] || usage
cmd="$1" out="$2"
shift 2
mkdir -p "$out"
[ -x "$bin" ] || { echo "nightly_steps: $bin is not executable (build first, or set BGUARD_BIN)" >&2; exit 5; }

datasets() {
  local d
  for d in A B C D; do echo "$out/data/abcd/$d"; done
  echo "$out/data/sweep10"
}

case "$cmd" in
  gen)
    rm -rf "$out/data"
    step "gen: ABCD x $count and sweep-10 x $sweep, seed $seed -> $out/data"
    "$bin" gen ABCD --count "$count" --seed "$seed" --out "$out/data/abcd" >/dev/null 2>"$out.gen.log" || {
      cat "$out.gen.log" >&2; exit 4; }
    "$bin" gen sweep-10 --count "$sweep" --seed "$seed" --out "$out/data/sweep10" >/dev/null 2>>"$out.gen.log" || {
      cat "$out.gen.log" >&2; exit 4; }
    rm -f "$out.gen.log"
    ;;
  shard)
    [ $# -eq 2 ] || usage
    k="$1" n="$2"
    mkdir -p "$out/shards"
    rm -rf "$out/shards/$k"
    step "bench run --shard $k/$n -> $out/shards/$k"
    mapfile -t ds < <(datasets)
    "$bin" bench run --datasets "${ds[@]}" --backends "$backends" --mu "$mu" --jobs "$jobs" --timeout "$timeout" \
      --memory 4G --save-meshes 0 --no-progress --shard "$k/$n" --out "$out/shards/$k"
    ;;
  finish)
    [ $# -ge 1 ] || usage
    db="$1"
    shift
    report=1 dash=()
    while [ $# -gt 0 ]; do
      case "$1" in
        --baseline|--fail-on-regression) [ $# -ge 2 ] || usage; dash+=("$1" "$2"); shift 2 ;;
        --no-report) report=0; shift ;;
        *) echo "nightly_steps finish: unknown option '$1'" >&2; usage ;;
      esac
    done
    parts=("$out"/shards/*/)
    [ -d "${parts[0]}" ] || { echo "nightly_steps: no shard results under $out/shards" >&2; exit 5; }
    rm -rf "$out/results" "$out/report"
    step "bench merge: ${#parts[@]} parts -> $out/results"
    "$bin" bench merge --out "$out/results" "${parts[@]%/}"
    if [ "$report" -eq 1 ]; then
      step "report -> $out/report"
      "$bin" report "$out/results" --out "$out/report" >/dev/null
    fi
    step "history add -> $db"
    "$bin" history add "$out/results" --db "$db"
    step "dashboard -> $out/site"
    "$bin" dashboard --db "$db" --out "$out/site" "${dash[@]}"
    ;;
  *) usage ;;
esac
