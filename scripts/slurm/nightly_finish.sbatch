#!/usr/bin/env bash
# The end of the nightly benchmark on Slurm, after every shard task succeeded
# (submitted with --dependency=afterok:ARRAY_JOB by submit_nightly.sh): bench
# merge, report, history add, dashboard (nightly_steps.sh finish). Its exit
# code is the dashboard's: 1 when --fail-on-regression is exceeded, which
# Slurm shows as the job's state FAILED (sacct) for the cron job to mail.
#SBATCH --job-name=bguard-finish
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=00:30:00
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch nightly_finish.sbatch OUT HISTORY.sqlite [dashboard options]" >&2; exit 2; }
cd "${SLURM_SUBMIT_DIR:-.}"
exec bash scripts/nightly_steps.sh finish "$@"
