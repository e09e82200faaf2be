"""The nightly chain end to end (scripts/nightly_local.sh, issue 14): 3 shard
processes -> bench merge -> report -> history add -> dashboard, then the same
datasets unsharded into the same history. The two results sets must give the
same history rows (every deterministic column: outcome, verdict, counts,
quality figures), and adding the sharded results again must add nothing.
Needs the bguard binary: $BGUARD_BIN (CTest passes it)."""
import os
import sqlite3
import subprocess

import pandas as pd
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("BGUARD_BIN", os.path.join(ROOT, "build", "bin", "bguard"))
SCRIPT = os.path.join(ROOT, "scripts", "nightly_local.sh")

# Every column of runs_view that does not depend on timing, machine or path.
DETERMINISTIC = ["git_commit", "key", "dataset", "instance", "variant", "construction", "construction_used",
                 "backend", "o_point", "mu", "row_version", "outcome", "failure_kind", "failed_step",
                 "failed_step_number", "reason", "domain", "verdict", "conformance_mode", "input_curves", "degree",
                 "bisections_step1", "bisections_step2", "pieces_after_step1", "pieces", "max_depth",
                 "envelope_tests", "curved_elements", "straight_elements", "elements", "split_triangles",
                 "vertices", "min_det_lower_bound", "regular", "irregular", "undecided", "degenerate_in_double",
                 "sj_min", "sj_p01", "sj_median", "sj_mean", "econf_median", "econf_mean", "econf_max", "hw_max",
                 "hw_mean", "hw_count"]


def run(*args):
    env = dict(os.environ, BGUARD_BIN=BIN, MPLBACKEND="Agg")
    return subprocess.run(["bash", SCRIPT, *args], capture_output=True, text=True, env=env, timeout=300)


def test_three_shards_give_the_rows_of_one_unsharded_run(tmp_path):
    if not os.access(BIN, os.X_OK):
        pytest.skip(f"no bguard binary at {BIN} (build first or set BGUARD_BIN)")
    db = tmp_path / "history.sqlite"
    p = run("--shards", "3", "--out", str(tmp_path / "sharded"), "--db", str(db))
    assert p.returncode == 0, p.stdout + p.stderr
    assert "bguard bench merge: 3 parts, 14 rows" in p.stderr
    assert "14 rows added, 0 already present" in p.stdout
    assert (tmp_path / "sharded" / "report" / "report.html").is_file()
    assert (tmp_path / "sharded" / "site" / "index.html").is_file()
    p = run("--shards", "1", "--out", str(tmp_path / "single"), "--db", str(db), "--no-report",
            "--fail-on-regression", "10")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "14 rows added, 0 already present" in p.stdout
    # Idempotent through the CLI as well.
    again = subprocess.run([BIN, "history", "add", str(tmp_path / "sharded" / "results"), "--db", str(db)],
                           capture_output=True, text=True, timeout=120)
    assert again.returncode == 0 and "0 rows added, 14 already present" in again.stdout
    con = sqlite3.connect(db)
    sets = con.execute("SELECT set_id, shards FROM result_sets ORDER BY set_id").fetchall()
    assert [s[1] for s in sets] == [3, 1]
    df = pd.read_sql("SELECT set_id, " + ", ".join(DETERMINISTIC) + " FROM runs_view ORDER BY set_id, key", con)
    a = df[df.set_id == sets[0][0]].drop(columns="set_id").reset_index(drop=True)
    b = df[df.set_id == sets[1][0]].drop(columns="set_id").reset_index(drop=True)
    names = [f"{d}/{d}_0000" for d in "ABCD"] + [f"sweep-10/sweep-10_{i:04d}" for i in range(3)]
    assert list(a.key) == sorted(f"{n}|auto/{be}|1e-2" for n in names for be in ("exact", "float"))
    pd.testing.assert_frame_equal(a, b)
    assert (a.outcome == "success").all() and a.verdict.isin(["certified", "certified_rounded"]).all()
    # Same commit twice: one point with two repeats, nothing to compare, the gate passes.
    assert "nothing to compare" in p.stdout and "passed" in p.stdout


FAKE_SBATCH = r"""#!/usr/bin/env bash
# Stands in for Slurm's sbatch: runs the job at once (an array's tasks one by
# one, with the SLURM_ARRAY_* variables Slurm sets), refuses a dependency on a
# job it did not run successfully, prints a job id as --parsable does.
set -u
state="$(dirname "$0")/jobs"; mkdir -p "$state"
array="" output="/dev/null" dep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --array=*) array="${1#--array=}" ;;
    --output=*) output="${1#--output=}" ;;
    --dependency=afterok:*) dep="${1#--dependency=afterok:}" ;;
    --parsable|--export=*) ;;
    -*) echo "fake sbatch: unexpected option $1" >&2; exit 1 ;;
    *) break ;;
  esac
  shift
done
id=$(( $(ls "$state" | wc -l) + 100 ))
if [ -n "$dep" ] && [ "$(cat "$state/$dep")" != 0 ]; then echo 1 > "$state/$id"; echo "$id"; exit 0; fi
rc=0
if [ -n "$array" ]; then
  n="${array#1-}"
  for k in $(seq 1 "$n"); do
    SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_COUNT=$n SLURM_SUBMIT_DIR="$PWD" bash "$@" \
      > "${output//%a/$k}" 2>&1 || rc=$?
  done
else
  SLURM_SUBMIT_DIR="$PWD" bash "$@" > "$output" 2>&1 || rc=$?
fi
echo "$rc" > "$state/$id"
echo "$id"
"""


def test_slurm_job_array_example_runs_the_same_steps(tmp_path):
    if not os.access(BIN, os.X_OK):
        pytest.skip(f"no bguard binary at {BIN} (build first or set BGUARD_BIN)")
    fake = tmp_path / "sbatch"
    fake.write_text(FAKE_SBATCH)
    fake.chmod(0o755)
    out, db = tmp_path / "night", tmp_path / "history.sqlite"
    env = dict(os.environ, BGUARD_BIN=BIN, MPLBACKEND="Agg", SBATCH=str(fake))
    p = subprocess.run(["bash", os.path.join(ROOT, "scripts", "slurm", "submit_nightly.sh"), "--shards", "2",
                        "--out", str(out), "--db", str(db), "--no-report", "--fail-on-regression", "10"],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "shards job array 100 (1-2), finish job 101" in p.stdout
    assert (tmp_path / "jobs" / "100").read_text() == "0\n" and (tmp_path / "jobs" / "101").read_text() == "0\n"
    log = (out / "logs" / "finish.log").read_text()
    assert "bguard bench merge: 2 parts, 14 rows" in log and "14 rows added, 0 already present" in log
    assert "--fail-on-regression 10: passed" in log
    rows = sqlite3.connect(db).execute("SELECT COUNT(*), SUM(outcome = 'success') FROM runs").fetchone()
    assert rows == (14, 14)
    assert (out / "site" / "index.html").is_file()
