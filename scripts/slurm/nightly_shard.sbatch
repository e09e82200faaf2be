#!/usr/bin/env bash
# One shard of the nightly benchmark, as a task of a Slurm job array
# (scripts/slurm/submit_nightly.sh submits it with --array=1-N): task K of N
# runs `bguard bench run --shard K/N` into OUT/shards/K.
#SBATCH --job-name=bguard-shard
#SBATCH --cpus-per-task=1
#SBATCH --mem=6G
#SBATCH --time=02:00:00
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: sbatch --array=1-N nightly_shard.sbatch OUT" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?not a Slurm array task (submit with --array=1-N)}"
# SLURM_ARRAY_TASK_COUNT is the number of tasks; the ids run 1..N.
cd "${SLURM_SUBMIT_DIR:-.}"
exec bash scripts/nightly_steps.sh shard "$1" "$SLURM_ARRAY_TASK_ID" "${SLURM_ARRAY_TASK_COUNT:?}"
