# Nightly benchmark (issue 14): the steps of scripts/nightly_steps.sh, the
# shards as a job matrix. build: set-up script + build + datasets; shard K/N:
# `bguard bench run --shard K/N`; finish: bench merge, report, history add to
# the history database (kept between nights in the Actions cache, and
# uploaded), dashboard with the regression gate. The site and the report are
# artifacts; the regressions table goes into the job summary. The same chain
# runs locally with scripts/nightly_local.sh and on Slurm with
# scripts/slurm/submit_nightly.sh.
name: nightly

on:
  schedule:
    - cron: "17 2 * * *"
  workflow_dispatch:
    inputs:
      baseline:
        description: "commit to compare with besides the previous night (optional)"
        required: false
        default: ""
      gate:
        description: "--fail-on-regression PCT"
        required: false
        default: "10"

env:
  SHARDS: 4
  NIGHTLY_COUNT: 25          # instances per ABCD set (BG Sec. 5.2), plus NIGHTLY_SWEEP sweep-10 instances
  NIGHTLY_SWEEP: 10
  NIGHTLY_SEED: 1
  NIGHTLY_BACKENDS: exact,float
  NIGHTLY_MU: 1e-2
  NIGHTLY_JOBS: 2
  BGUARD_BIN: build/bin/bguard

concurrency:
  group: nightly             # one writer of the history at a time
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    container: debian:bookworm   # the packages of scripts/setup.sh are Debian's
    steps:
      - name: "git (the checkout must be a repository: results carry the commit)"
        run: apt-get update -qq && apt-get install -y -qq git ca-certificates
      - uses: actions/checkout@v4
      - name: trust the checkout (container user differs)
        run: git config --global --add safe.directory "$GITHUB_WORKSPACE"
      - name: set up and build
        run: bash scripts/setup.sh
      - name: datasets
        run: bash scripts/nightly_steps.sh gen out
      - uses: actions/upload-artifact@v4
        with:
          name: build
          path: |
            build/bin/bguard
            out/data
          retention-days: 2

  shard:
    needs: build
    runs-on: ubuntu-latest
    container: debian:bookworm
    strategy:
      fail-fast: false
      matrix:
        shard: [1, 2, 3, 4]     # keep in step with env.SHARDS
    steps:
      - run: apt-get update -qq && apt-get install -y -qq git ca-certificates
      - uses: actions/checkout@v4
      - run: git config --global --add safe.directory "$GITHUB_WORKSPACE"
      - name: dependencies (no build)
        run: bash scripts/setup.sh --no-build
      - uses: actions/download-artifact@v4
        with:
          name: build
      - name: bench run --shard ${{ matrix.shard }}/${{ env.SHARDS }}
        run: |
          chmod +x build/bin/bguard
          bash scripts/nightly_steps.sh shard out ${{ matrix.shard }} $SHARDS
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.shard }}
          path: out/shards/${{ matrix.shard }}
          retention-days: 7

  finish:
    needs: shard
    runs-on: ubuntu-latest
    container: debian:bookworm
    steps:
      - run: apt-get update -qq && apt-get install -y -qq git ca-certificates
      - uses: actions/checkout@v4
      - run: git config --global --add safe.directory "$GITHUB_WORKSPACE"
      - name: dependencies (no build)
        run: bash scripts/setup.sh --no-build
      - uses: actions/download-artifact@v4
        with:
          name: build
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-*
          path: out/shards-dl
      - name: shard artifacts into out/shards/K
        run: |
          chmod +x build/bin/bguard
          mkdir -p out/shards
          for d in out/shards-dl/shard-*; do mv "$d" "out/shards/${d##*/shard-}"; done
          ls out/shards
      - name: restore the history
        uses: actions/cache/restore@v4
        with:
          path: history/history.sqlite
          key: bguard-history-${{ github.run_id }}
          restore-keys: bguard-history-
      - name: merge, report, history add, dashboard
        id: finish
        run: |
          mkdir -p history
          args=(--fail-on-regression "${{ github.event.inputs.gate || '10' }}")
          [ -z "${{ github.event.inputs.baseline }}" ] || args+=(--baseline "${{ github.event.inputs.baseline }}")
          rc=0
          bash scripts/nightly_steps.sh finish out history/history.sqlite "${args[@]}" || rc=$?
          echo "rc=$rc" >> "$GITHUB_OUTPUT"
          [ ! -f out/site/regressions.md ] || cat out/site/regressions.md >> "$GITHUB_STEP_SUMMARY"
          # 1 = the regression gate: the history and the site are still saved below.
          [ "$rc" -eq 0 ] || [ "$rc" -eq 1 ]
      - name: save the history
        if: always() && hashFiles('history/history.sqlite') != ''
        uses: actions/cache/save@v4
        with:
          path: history/history.sqlite
          key: bguard-history-${{ github.run_id }}
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: nightly-site
          path: |
            out/site
            out/report
            history/history.sqlite
          retention-days: 30
      - name: regression gate (--fail-on-regression)
        if: steps.finish.outputs.rc == '1'
        run: |
          echo "the dashboard's regression gate was exceeded: see the job summary and the nightly-site artifact"
          exit 1
