#!/usr/bin/env bash
# The nightly benchmark on a Slurm cluster (issue 14): the steps of
# scripts/nightly_steps.sh as a job array of N shard tasks plus one job that
# starts when every task succeeded (afterok) and merges, reports, adds to the
# history and draws the dashboard. Run it from a cron job on the login node,
# inside a checkout with a built bguard:
#
#   scripts/slurm/submit_nightly.sh --shards 16 --out /scratch/$USER/nightly/$(date +%F) \
#       --db /project/bguard/history.sqlite [--fail-on-regression 10] [--baseline COMMIT]
#
# Datasets, backends and mu: the NIGHTLY_* variables of scripts/nightly_steps.sh
# (exported to the jobs; e.g. NIGHTLY_COUNT=100 NIGHTLY_JOBS=4). Extra sbatch
# options (partition, account): SBATCH_PARTITION, SBATCH_ACCOUNT, which sbatch
# reads from the environment itself. The datasets are generated here, before
# submission, so that every task reads the same files. The history database
# must be on a file system with working POSIX locks (SQLite); the finish job
# is the only writer.
# Prints the two job ids. SBATCH (default sbatch) names the submit command.
set -euo pipefail
cd "$(dirname "$0")/../.."
shards=4 out="" db="" finish=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --db) db="$2"; shift 2 ;;
    --baseline|--fail-on-regression) finish+=("$1" "$2"); shift 2 ;;
    --no-report) finish+=("$1"); shift ;;
    *) echo "submit_nightly: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] && [ -n "$db" ] || { echo "submit_nightly: --out DIR and --db HISTORY.sqlite are required" >&2; exit 2; }
sbatch="${SBATCH:-sbatch}"
export BGUARD_BIN="${BGUARD_BIN:-$PWD/build/bin/bguard}"
mkdir -p "$out/logs"
bash scripts/nightly_steps.sh gen "$out"
array=$("$sbatch" --parsable --export=ALL --array="1-$shards" --output="$out/logs/shard-%a.log" \
        scripts/slurm/nightly_shard.sbatch "$out")
finish_job=$("$sbatch" --parsable --export=ALL --dependency="afterok:${array%%;*}" \
             --output="$out/logs/finish.log" scripts/slurm/nightly_finish.sbatch "$out" "$db" "${finish[@]}")
echo "submit_nightly: shards job array ${array%%;*} (1-$shards), finish job ${finish_job%%;*}; logs in $out/logs"
