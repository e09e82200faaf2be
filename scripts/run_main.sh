#!/usr/bin/env bash
# Sets up (dependencies + build) and runs bguard's main job on its built-in
# default input, then prints where the output went.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/main_job.sh "${1:-out/main}"
