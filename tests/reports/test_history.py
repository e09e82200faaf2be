"""Tests of the run history (reports/history_db.py) and the dashboard
(reports/dashboard.py) on small synthetic results directories written here
with exact numbers: schema, idempotence, bad input, transactions, migrations;
frozen histories (empty, one night, a 20 % regression in one stage, a new
failure and a lost certification, noisy nights that must not be flagged,
repeats), the --fail-on-regression exit codes, and the site in headless
Chromium."""
import json
import math
import os
import shutil
import sqlite3
import subprocess
import sys

import pandas as pd
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "reports"))

import dashboard  # noqa: E402
import history_db  # noqa: E402

BASE_MS = {"read": 0.5, "input_checks": 2.0, "step1": 100.0, "step2": 50.0, "step3": 20.0, "step4": 10.0,
           "step5": 5.0, "pipeline": 187.0, "verify": 30.0, "write": 1.0, "total": 220.0}
STAGES = ["input_checks", "step1", "step2", "step3", "step4", "step5", "verify", "total"]


def run_row(dataset, instance, variant="bg/exact", mu="1e-2", scale=None, elements=100, sj_min=0.25,
            outcome="success", verdict="certified", failure=None, version=2):
    """A bguard-run row; scale: {stage: factor} applied to BASE_MS."""
    scale = scale or {}
    ms = {k: v * scale.get(k, 1.0) for k, v in BASE_MS.items()}
    backend = variant.split("/")[1]
    r = {"format": "bguard-run", "version": version, "key": f"{dataset}/{instance}|{variant}|{mu}",
         "dataset": dataset, "instance": instance, "file": f"/data/{dataset}/{instance}.json", "variant": variant,
         "construction": variant.split("/")[0], "construction_used": variant.split("/")[0], "backend": backend,
         "o_point": "midpoint", "mu": mu, "outcome": outcome, "failure": failure, "domain": "bbox",
         "ms": ms if outcome == "success" else {"read": 0.5},
         "counts": {"input_curves": 10, "degree": 3, "bisections_step1": 4, "bisections_step2": 2,
                    "pieces": 16, "curved_elements": elements // 2, "straight_elements": elements - elements // 2,
                    "elements": elements, "vertices": elements // 2 + 2} if outcome == "success" else {},
         "verify": {"verdict": verdict if outcome == "success" else "not_run", "conformance_mode": "exact",
                    "min_det_lower_bound": 1e-6, "regular": elements, "irregular": 0, "undecided": 0,
                    "degenerate_in_double": 0,
                    "scaled_jacobian": {"min": sj_min, "p01": sj_min, "median": 0.5, "mean": 0.5, "max": 1.0},
                    "e_conf": {"median": 2.5, "mean": 3.0, "max": 9.0}} if outcome == "success" else None,
         "element_height_over_width": {"max": 0.8, "mean": 0.4, "count": elements // 2},
         "worker": {"wall_ms": 250.0, "max_rss_mb": 40.0, "exit_code": 0, "signal": 0}}
    if version == 1:
        r.pop("variant")
        r["key"] = f"{dataset}/{instance}|{backend}|{mu}"
    return r


def results_dir(path, commit, date, rows, host="frozen", extra_ctx=None):
    os.makedirs(path, exist_ok=True)
    ctx = {"commit": commit, "source_commit": commit, "source_dirty": False, "build_type": "Release",
           "compiler": "GNU 12.2.0", "host": host, "os": "Linux 6 x86_64", "cpu": "Frozen CPU", "cpus": 2,
           "date": date, "command_line": "bguard bench run --datasets A --out R", "format": "bguard-results",
           "version": 1, "sessions": [{"date": date, "wall_s": 3.5}]}
    ctx.update(extra_ctx or {})
    with open(os.path.join(path, "context.json"), "w") as f:
        json.dump(ctx, f)
    with open(os.path.join(path, "runs.jsonl"), "w") as f:
        for r in rows:
            f.write(json.dumps(r) + "\n")
    return str(path)


def night_date(n):
    return f"2026-02-{n + 1:02d}T02:00:00Z"


def rows_for(instances, scale_of=lambda i: {}, **kw):
    return [run_row("A", f"i{i}", scale=scale_of(i), **kw) for i in range(instances)]


def add(db, *dirs):
    return history_db.main(["add", *dirs, "--db", str(db)])


def dash(db, out, *extra):
    return dashboard.main(["--db", str(db), "--out", str(out), *extra])


def regressions(out):
    with open(os.path.join(out, "regressions.json")) as f:
        return json.load(f)


def flagged(out, title_start):
    rep = regressions(out)
    for c in rep["comparisons"]:
        if c["title"].startswith(title_start):
            return [r for r in c["metrics"] if r["flag"]], c["instances"]
    raise AssertionError(f"no comparison '{title_start}' in {[c['title'] for c in rep['comparisons']]}")


# ------------------------------------------------------------------ history add

def test_schema_and_one_row_per_run(tmp_path):
    d = results_dir(tmp_path / "r", "c0ffee000001", night_date(0),
                    [run_row("A", "i0", scale={"step2": 2.0}), run_row("A", "i1", variant="rbg/float", mu="1e-3"),
                     run_row("B", "i0", outcome="failure",
                             failure={"kind": "step", "step": "step2", "step_number": 2, "reason": "no progress"})])
    db = tmp_path / "h.sqlite"
    assert add(db, d) == 0
    con = sqlite3.connect(db)
    assert con.execute("PRAGMA application_id").fetchone()[0] == history_db.APPLICATION_ID == 0x42474853
    assert [r[0] for r in con.execute("SELECT version FROM schema_version")] == [1]
    assert {r[0] for r in con.execute("SELECT name FROM sqlite_master")} >= {
        "schema_version", "result_sets", "runs", "runs_view"}
    df = pd.read_sql("SELECT * FROM runs_view ORDER BY key", con)  # what pandas users do
    assert list(df.key) == ["A/i0|bg/exact|1e-2", "A/i1|rbg/float|1e-3", "B/i0|bg/exact|1e-2"]
    r = df.iloc[0]
    assert (r.git_commit, r.date, r.host, r.cpu, r.cpus, r.build_type) == (
        "c0ffee000001", "2026-02-01T02:00:00Z", "frozen", "Frozen CPU", 2, "Release")
    assert (r.dataset, r.instance, r.variant, r.construction, r.backend, r.mu) == (
        "A", "i0", "bg/exact", "bg", "exact", "1e-2")
    assert (r.outcome, r.verdict, r.ms_step1, r.ms_step2, r.ms_total, r.elements, r.sj_min, r.econf_mean) == (
        "success", "certified", 100.0, 100.0, 220.0, 100, 0.25, 3.0)
    f = df.iloc[2]
    assert (f.outcome, f.failure_kind, f.failed_step, f.failed_step_number, f.reason, f.verdict) == (
        "failure", "step", "step2", 2, "no progress", "not_run")
    assert math.isnan(f.ms_step1)
    s = con.execute("SELECT shards, wall_s, source_dirty, results_dir FROM result_sets").fetchone()
    assert s == (1, 3.5, 0, os.path.abspath(d))


def test_add_is_idempotent_copies_and_resumes_too(tmp_path, capsys):
    d = results_dir(tmp_path / "r", "c1", night_date(0), rows_for(4))
    db = tmp_path / "h.sqlite"
    assert add(db, d) == 0
    assert add(db, d, d) == 0
    out = capsys.readouterr().out
    assert out.count("4 rows added, 0 already present") == 1
    assert out.count("0 rows added, 4 already present") == 2
    copy = shutil.copytree(d, tmp_path / "copy")  # the same results elsewhere
    assert add(db, str(copy)) == 0
    con = sqlite3.connect(db)
    assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 4
    assert con.execute("SELECT COUNT(*) FROM result_sets").fetchone()[0] == 1
    with open(os.path.join(d, "runs.jsonl"), "a") as f:  # a resumed run appended one row
        f.write(json.dumps(run_row("A", "i9")) + "\n")
    assert add(db, d) == 0
    assert "1 rows added, 4 already present" in capsys.readouterr().out
    assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 5
    assert con.execute("SELECT COUNT(*) FROM result_sets").fetchone()[0] == 1


def test_v1_rows_are_read_as_bg_and_torn_last_line_skipped(tmp_path, capsys):
    d = results_dir(tmp_path / "r", "c1", night_date(0), [run_row("A", "i0", variant="bg/float", version=1)])
    with open(os.path.join(d, "runs.jsonl"), "a") as f:
        f.write('{"format": "bguard-run", "vers')  # killed writer
    db = tmp_path / "h.sqlite"
    assert add(db, d) == 0
    assert "runs.jsonl:2: torn last line skipped" in capsys.readouterr().err
    row = sqlite3.connect(db).execute("SELECT key, variant, construction, row_version FROM runs").fetchall()
    assert row == [("A/i0|bg/float|1e-2", "bg/float", "bg", 1)]


@pytest.mark.parametrize("case, message", [
    ("newer_row", "runs.jsonl:1: bguard-run version 3, written by a newer bguard (this history reads versions 1, 2)"),
    ("foreign_row", "runs.jsonl:1: not a bguard-run row (format 'something-else')"),
    ("damaged_line", "runs.jsonl:1: not a JSON row"),
    ("no_context", "context.json: missing"),
    ("no_runs", "not a results directory (no runs.jsonl"),
])
def test_bad_results_dirs_are_refused_and_add_nothing(tmp_path, capsys, case, message):
    good = results_dir(tmp_path / "good", "c1", night_date(0), rows_for(2))
    bad = results_dir(tmp_path / "bad", "c2", night_date(1), rows_for(2))
    runs, ctx = os.path.join(bad, "runs.jsonl"), os.path.join(bad, "context.json")
    if case == "newer_row":
        open(runs, "w").write(json.dumps({**run_row("A", "i0"), "version": 3}) + "\n")
    elif case == "foreign_row":
        open(runs, "w").write(json.dumps({**run_row("A", "i0"), "format": "something-else"}) + "\n")
    elif case == "damaged_line":
        open(runs, "w").write("{garbage\n" + json.dumps(run_row("A", "i1")) + "\n")
    elif case == "no_context":
        os.remove(ctx)
    elif case == "no_runs":
        os.remove(runs)
    db = tmp_path / "h.sqlite"
    assert add(db, good, bad) == 3
    assert message in capsys.readouterr().err
    assert not db.exists()  # checked before the first write: not even created


def test_corrupt_foreign_newer_and_unwritable_databases(tmp_path, capsys):
    d = results_dir(tmp_path / "r", "c1", night_date(0), rows_for(1))
    corrupt = tmp_path / "corrupt.sqlite"
    corrupt.write_bytes(b"SQLite format 2\0" + bytes(range(256)) * 8)
    before = corrupt.read_bytes()
    assert add(corrupt, d) == 3
    assert "corrupt.sqlite: not an SQLite database (file is not a database)" in capsys.readouterr().err
    assert corrupt.read_bytes() == before
    foreign = tmp_path / "foreign.sqlite"
    sqlite3.connect(foreign).execute("CREATE TABLE customers (name TEXT)")
    assert add(foreign, d) == 3
    assert ("foreign.sqlite: an SQLite database but not a bguard history (application_id 0x0, tables: customers)"
            in capsys.readouterr().err)
    assert dash(foreign, tmp_path / "site") == 3
    newer = tmp_path / "newer.sqlite"
    assert add(newer, d) == 0
    with sqlite3.connect(newer) as con:
        con.execute("INSERT INTO schema_version VALUES (7, '2030-01-01T00:00:00Z', 'future')")
    assert add(newer, d) == 3
    assert "a history of schema 7, written by a newer bguard (this one reads schemas up to 1)" in \
        capsys.readouterr().err
    assert dash(newer, tmp_path / "site") == 3
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert add(blocker / "h.sqlite", d) == 5  # the parent is a regular file
    assert "cannot open" in capsys.readouterr().err
    assert dash(tmp_path / "missing.sqlite", tmp_path / "site") == 5
    assert "no such history database" in capsys.readouterr().err


def test_a_failure_mid_transaction_leaves_the_history_as_it_was(tmp_path, capsys):
    db = tmp_path / "h.sqlite"
    assert add(db, results_dir(tmp_path / "r0", "c0", night_date(0), rows_for(2))) == 0
    with sqlite3.connect(db) as con:  # a write that fails half-way through the second directory
        con.execute("CREATE TRIGGER boom BEFORE INSERT ON runs WHEN NEW.instance = 'i1' "
                    "BEGIN SELECT RAISE(ABORT, 'disk full (simulated)'); END")
    d1 = results_dir(tmp_path / "r1", "c1", night_date(1), rows_for(1))
    d2 = results_dir(tmp_path / "r2", "c2", night_date(2), rows_for(2))
    assert add(db, d1, d2) == 5
    assert "cannot write the history, nothing added (disk full (simulated))" in capsys.readouterr().err
    con = sqlite3.connect(db)
    assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2
    assert con.execute("SELECT COUNT(*) FROM result_sets").fetchone()[0] == 1


def test_migration_rule(tmp_path, monkeypatch, capsys):
    db = tmp_path / "h.sqlite"
    assert add(db, results_dir(tmp_path / "r", "c0", night_date(0), rows_for(2))) == 0
    # A future schema 2: one appended migration step.
    monkeypatch.setattr(history_db, "SCHEMA_VERSION", 2)
    monkeypatch.setitem(history_db.MIGRATIONS, 2, ["ALTER TABLE runs ADD COLUMN peak_gpu_mb REAL"])
    assert dash(db, tmp_path / "site") == 3  # the dashboard reads, never migrates
    assert "a history of schema 1; `bguard history upgrade" in capsys.readouterr().err
    assert history_db.main(["upgrade", "--db", str(db)]) == 0
    con = sqlite3.connect(db)
    assert [r[0] for r in con.execute("SELECT version FROM schema_version ORDER BY version")] == [1, 2]
    assert "peak_gpu_mb" in [r[1] for r in con.execute("PRAGMA table_info(runs)")]
    assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2


# -------------------------------------------------------------------- dashboard

def history(tmp_path, nights, name="h.sqlite"):
    """nights: list of (commit, rows); one results set per night."""
    db = tmp_path / name
    dirs = [results_dir(tmp_path / f"night{n}", c, night_date(n), rows) for n, (c, rows) in enumerate(nights)]
    assert add(db, *dirs) == 0
    return db


def test_empty_history(tmp_path, capsys):
    db = tmp_path / "h.sqlite"
    assert history_db.main(["upgrade", "--db", str(db)]) == 0
    site = tmp_path / "site"
    assert dash(db, site, "--fail-on-regression", "10") == 0
    assert "empty history: nothing to show" in capsys.readouterr().out
    page = (site / "index.html").read_text()
    assert "The history holds no runs yet" in page
    assert regressions(site)["comparisons"] == [] and regressions(site)["gate"] == {"pct": 10.0, "reasons": []}


def test_one_night(tmp_path, capsys):
    db = history(tmp_path, [("c0", rows_for(3))])
    site = tmp_path / "site"
    assert dash(db, site, "--fail-on-regression", "10") == 0
    assert "one commit (c0): nothing to compare" in capsys.readouterr().out
    assert (site / "img" / "A_bg_exact_mu1e_2.png").stat().st_size > 5000
    page = (site / "index.html").read_text()
    assert "img/A_bg_exact_mu1e_2.png" in page and "One commit only" in page


def quiet(n, i):
    """Deterministic run-to-run jitter of instance i on night n: -2 % .. +2 %."""
    return 1.0 + 0.01 * ((3 * i + 7 * n) % 5 - 2)


def test_a_20_percent_regression_in_one_stage_is_flagged(tmp_path, capsys):
    nights = []
    for n in range(5):
        slow = 1.2 if n == 4 else 1.0

        def scale(i, n=n, slow=slow):
            return {**{s: quiet(n, i) for s in STAGES}, "step2": quiet(n, i) * slow}
        nights.append((f"c{n}", rows_for(6, scale)))
    db = history(tmp_path, nights)
    site = tmp_path / "site"
    assert dash(db, site, "--baseline", "c0", "--fail-on-regression", "10") == 1
    cap = capsys.readouterr()
    assert "since the previous night (c3 -> c4): 1 timing regressions, 0 new failures, 0 lost certifications" in \
        cap.out
    assert "since the baseline (c0 -> c4): 1 timing regressions" in cap.out
    assert "FAILED" in cap.err and "step (2) ms (median)" in cap.err
    metrics, instances = flagged(site, "since the previous night")
    assert instances == []
    assert [(r["metric"], r["flag"]) for r in metrics] == [("step (2) ms (median)", "REGRESSION")]
    # Expected change: exp(median_i ln((now_i + 0.05) / (ref_i + 0.05))), now_i = 50 * 1.2 * quiet(4, i).
    r = sorted(math.log((50 * 1.2 * quiet(4, i) + 0.05) / (50 * quiet(3, i) + 0.05)) for i in range(6))
    expected = math.exp((r[2] + r[3]) / 2)
    assert metrics[0]["ratio"] == pytest.approx(expected, rel=1e-12)
    assert metrics[0]["change"] == f"{100 * (expected - 1):+.1f}%" == "+22.4%"  # 20 % plus that night's jitter
    assert metrics[0]["n"] == 6
    # Below the gate: flagged, but not failing.
    assert dash(db, tmp_path / "site2", "--fail-on-regression", "25") == 0
    # Without a gate the dashboard always exits 0.
    assert dash(db, tmp_path / "site3") == 0


def test_new_failure_and_lost_certification_always_flagged(tmp_path, capsys):
    night1 = rows_for(4)
    night1[3] = run_row("A", "i3", outcome="failure",
                        failure={"kind": "step", "step": "step2", "step_number": 2, "reason": "envelope test"})
    night1[1] = run_row("A", "i1", verdict="not_certified")
    db = history(tmp_path, [("c0", rows_for(4)), ("c1", night1)])
    site = tmp_path / "site"
    # However large the threshold and the gate, these fail it.
    assert dash(db, site, "--threshold", "1000", "--fail-on-regression", "1000") == 1
    err = capsys.readouterr().err
    assert "NEW FAILURE A/i3|bg/exact|1e-2 (step, step step2: envelope test)" in err
    assert "LOST CERTIFICATION A/i1|bg/exact|1e-2 (not_certified)" in err
    metrics, instances = flagged(site, "since the previous night")
    assert [(r["key"], r["flag"], r["reference"]) for r in instances] == [
        ("A/i3|bg/exact|1e-2", "NEW FAILURE", "success, certified"),
        ("A/i1|bg/exact|1e-2", "LOST CERTIFICATION", "certified")]
    by = {r["metric"]: r for r in metrics}
    assert (by["success %"]["reference"], by["success %"]["now"], by["success %"]["flag"]) == (100.0, 75.0,
                                                                                                 "REGRESSION")
    assert (by["certified %"]["reference"], by["certified %"]["now"], by["certified %"]["flag"]) == (
        100.0, 50.0, "REGRESSION")
    # Fixed again on the next night: reported as fixed, gate passes.
    db2 = history(tmp_path, [("c0", rows_for(4)), ("c1", night1), ("c2", rows_for(4))], name="h2.sqlite")
    assert dash(db2, tmp_path / "site2", "--fail-on-regression", "10") == 0
    _, instances = flagged(tmp_path / "site2", "since the previous night")
    assert [(r["key"], r["flag"]) for r in instances] == [("A/i3|bg/exact|1e-2", "fixed")]
    # A new instance that fails on its first night is a new failure too.
    db3 = history(tmp_path, [("c0", rows_for(2)), ("c1", rows_for(2) + [
        run_row("A", "i7", outcome="failure", failure={"kind": "timeout", "reason": "600 s"})])], name="h3.sqlite")
    assert dash(db3, tmp_path / "site3", "--fail-on-regression", "10") == 1
    _, instances = flagged(tmp_path / "site3", "since the previous night")
    assert [(r["key"], r["flag"], r["reference"], r["now"]) for r in instances] == [
        ("A/i7|bg/exact|1e-2", "NEW FAILURE", "not run", "timeout: 600 s")]


NOISE = [1.0, 1.15, 0.87, 1.12, 0.9, 1.14, 0.86, 1.13]  # the machine's speed, night by night


def noisy(n, i):
    return NOISE[n] * (1.0 + 0.02 * ((5 * i + 3 * n) % 9 - 4))  # plus -8 % .. +8 % per instance


def test_noisy_nights_are_not_flagged(tmp_path, capsys):
    nights = [(f"c{n}", rows_for(8, lambda i, n=n: {s: noisy(n, i) for s in STAGES})) for n in range(len(NOISE))]
    db = history(tmp_path, nights)
    site = tmp_path / "site"
    assert dash(db, site, "--baseline", "c0", "--fail-on-regression", "10") == 0
    out = capsys.readouterr().out
    assert "since the previous night (c6 -> c7): 0 timing regressions, 0 new failures" in out
    assert "passed" in out
    metrics, _ = flagged(site, "since the previous night")
    assert metrics == []
    total = [r for r in regressions(site)["comparisons"][0]["metrics"] if r["metric"] == "total ms (median)"][0]
    assert total["ratio"] > 1.25  # the last night is 31 % slower than the one before ...
    assert total["spread"].startswith("±") and float(total["spread"][1:-1]) > 40  # ... well inside the spread
    # The same two nights alone (no history to learn the spread from) would be flagged: the spread is what
    # keeps the noisy nights quiet.
    db2 = history(tmp_path, nights[-2:], name="h2.sqlite")
    assert dash(db2, tmp_path / "site2", "--fail-on-regression", "10") == 1


def test_medians_over_repeats(tmp_path, capsys):
    # c1 ran three times (repeats); one repeat hit a loaded machine (x3). The median over repeats ignores it.
    db = tmp_path / "h.sqlite"
    dirs = [results_dir(tmp_path / "n0", "c0", night_date(0), rows_for(4)),
            results_dir(tmp_path / "n1", "c1", night_date(1), rows_for(4)),
            results_dir(tmp_path / "n2", "c1", night_date(2), rows_for(4, lambda i: {s: 3.0 for s in STAGES})),
            results_dir(tmp_path / "n3", "c1", night_date(3), rows_for(4, lambda i: {s: 1.01 for s in STAGES}))]
    assert add(db, *dirs) == 0
    site = tmp_path / "site"
    assert dash(db, site, "--fail-on-regression", "10") == 0
    rep = regressions(site)
    assert rep["points"] == ["c0", "c1"]
    total = [r for r in rep["comparisons"][0]["metrics"] if r["metric"] == "total ms (median)"][0]
    assert total["now"] == pytest.approx(220.0 * 1.01) and total["reference"] == 220.0
    assert total["flag"] == ""
    page = (site / "index.html").read_text()
    assert page.count("<td>c1</td>") == 3  # the results sets table lists the three repeats


def test_usage_and_output_errors(tmp_path, capsys):
    db = history(tmp_path, [("aaaa1111", rows_for(2)), ("aaaa2222", rows_for(2))])
    assert dash(db, tmp_path / "s", "--baseline", "bbbb") == 2
    assert "--baseline bbbb: no such commit in the history (commits: aaaa1111, aaaa2222)" in capsys.readouterr().err
    assert dash(db, tmp_path / "s", "--baseline", "aaaa") == 2
    assert "ambiguous" in capsys.readouterr().err
    assert dash(db, tmp_path / "s", "--baseline", "aaaa1") == 0
    with pytest.raises(SystemExit) as e:
        dash(db, tmp_path / "s", "--fail-on-regression", "ten")
    assert e.value.code == 2
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert dash(db, blocker / "site") == 5
    assert "cannot write the site" in capsys.readouterr().err
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("precious")
    assert dash(db, mine) == 5
    assert "is not empty and is not a bguard dashboard" in capsys.readouterr().err
    assert os.listdir(mine) == ["thesis.tex"]
    # An earlier dashboard is replaced whole: no stale files survive.
    site = tmp_path / "s"
    (site / "img" / "stale.png").write_bytes(b"old")
    assert dash(db, site) == 0
    assert not (site / "img" / "stale.png").exists() and (site / "index.html").exists()
    assert [p for p in os.listdir(tmp_path) if ".tmp-" in p] == []


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


def test_site_renders_in_headless_chromium_without_console_errors(tmp_path):
    exe = _chromium()
    if exe is None:
        pytest.skip("chromium not installed (scripts/setup.sh installs it)")
    nights = []
    for n in range(4):
        def scale(i, n=n):
            return {**{s: quiet(n, i) for s in STAGES}, "step2": quiet(n, i) * (1.3 if n == 3 else 1.0)}
        rows = rows_for(5, scale) + [run_row("B", f"j{i}", variant="rbg/float", scale=scale(i)) for i in range(3)]
        if n == 3:
            rows[0] = run_row("A", "i0", outcome="failure", failure={"kind": "crash", "reason": "SIGSEGV"})
        nights.append((f"c{n}", rows))
    db = history(tmp_path, nights)
    site = tmp_path / "site"
    assert dash(db, site, "--baseline", "c0") == 0
    shot = tmp_path / "shot.png"
    p = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                        "--enable-logging=stderr", "--v=0", "--window-size=1280,2400", f"--screenshot={shot}",
                        "--virtual-time-budget=5000", (site / "index.html").as_uri()],
                       capture_output=True, text=True, timeout=120)
    log = p.stdout + p.stderr
    assert p.returncode == 0, log
    console = [line for line in log.splitlines() if "CONSOLE" in line or "Failed to load resource" in line
               or "ERR_FILE_NOT_FOUND" in line]
    assert console == [], "\n".join(console)
    import matplotlib.image as mpimg
    img = mpimg.imread(str(shot))
    assert img.shape[0] == 2400 and img.shape[1] == 1280
    rgb = img[..., :3]
    # Not blank: text, tables and the plots' lines leave dark pixels, the flagged rows' pink background too.
    assert (rgb.mean(axis=2) < 0.3).mean() > 0.002
    pink = (abs(rgb[..., 0] - 0xfd / 255) < 0.02) & (abs(rgb[..., 1] - 0xe0 / 255) < 0.02)
    assert pink.sum() > 1000
    # Every image the page references exists.
    page = (site / "index.html").read_text()
    import re
    srcs = re.findall(r"src='([^']+)'", page)
    assert len(srcs) == 2 and all((site / s).is_file() for s in srcs)


def test_results_sets_with_the_same_header_but_other_rows_are_two_sets(tmp_path, capsys):
    # Frozen or copied headers: the first row (its timings) tells the runs apart.
    a = results_dir(tmp_path / "a", "c1", night_date(0), rows_for(2))
    b = results_dir(tmp_path / "b", "c1", night_date(0), rows_for(2, lambda i: {"step1": 1.5}))
    empty = results_dir(tmp_path / "e", "c1", night_date(0), [])
    db = tmp_path / "h.sqlite"
    assert add(db, a, b, empty) == 0
    out = capsys.readouterr().out
    assert out.count("2 rows added, 0 already present") == 2 and "e: 0 rows added, 0 already present" in out
    con = sqlite3.connect(db)
    assert con.execute("SELECT COUNT(*) FROM result_sets").fetchone()[0] == 2
    assert con.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 4


def test_an_internal_error_is_exit_6_and_keeps_the_old_site(tmp_path, monkeypatch, capsys):
    db = history(tmp_path, [("c0", rows_for(2)), ("c1", rows_for(2))])
    site = tmp_path / "site"
    assert dash(db, site) == 0
    before = (site / "index.html").read_text()

    def broken(*a, **k):
        raise ZeroDivisionError("a bug")
    monkeypatch.setattr(dashboard, "plot_group", broken)
    assert dash(db, site, "--fail-on-regression", "10") == 6  # never 1, the gate's code
    assert "internal error" in capsys.readouterr().err
    assert (site / "index.html").read_text() == before
    assert [p for p in os.listdir(tmp_path) if ".tmp-" in p] == []
