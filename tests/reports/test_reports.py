"""Unit tests of reports/ on small frozen results sets (tests/reports/data):
empty, all-failed, mixed backends (ABCD names, two mus, a torn last line), and
a changed copy of mixed for --compare."""
import os
import re
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")
sys.path.insert(0, os.path.join(HERE, "..", "..", "reports"))

import bguard_report  # noqa: E402
import compare  # noqa: E402
import tables  # noqa: E402
from results_io import load, paper_dataset, run_wall_seconds  # noqa: E402


def d(name):
    return os.path.join(DATA, name)


def test_paper_dataset_names():
    assert [paper_dataset(n) for n in ("A", "abcd_B", "ABCD-c-seed1", "d_1000", "b")] == list("ABCDB")
    assert paper_dataset("clipart") is None and paper_dataset("fixtures") is None and paper_dataset(None) is None


def test_load_skips_torn_line_and_reads_context():
    df, ctx = load([d("mixed")])
    assert len(df) == 48
    assert run_wall_seconds(ctx[0]) == 12.5


@pytest.mark.parametrize("name", ["empty", "all_failed", "mixed"])
def test_report_writes_markdown_and_self_contained_html(tmp_path, name):
    assert bguard_report.main([d(name), "--out", str(tmp_path)]) == 0
    md = (tmp_path / "report.md").read_text()
    html = (tmp_path / "report.html").read_text()
    for title in ("Table 1", "Table 2", "Table 3", "Choice of mu", "Fig. 21", "RBG timing"):
        assert title in md and title in html
    assert "wall time of the run: 12.5 s" in md
    # Self-contained: no external references besides inlined data URIs.
    assert not re.search(r"(src|href)=['\"](?!data:)", html)


def test_empty_results():
    df, _ = load([d("empty")])
    assert len(df) == 0
    assert len(tables.summary(df)) == 0
    assert tables.log_hist(df) is None
    assert tables.mu_table(df).iloc[-1]["1e-6"] == "0.17%"  # paper row still there


def test_all_failed():
    df, _ = load([d("all_failed")])
    s = tables.summary(df).set_index("backend")
    assert s.loc["float", "success"] == 0 and s.loc["float", "failure"] == 3
    assert "timeout 1" in s.loc["float", "failure kinds"] and "oom 1" in s.loc["float", "failure kinds"]
    t2, have = tables.failures_by_step(df, clipart_only=False)
    t2 = t2.set_index(("", ""))
    assert t2.loc["Step (2) failure", ("exact", "ours")] == 1
    assert t2.loc["Crash / timeout / OOM", ("float", "ours")] == 3
    assert have  # over all datasets
    assert not tables.failures_by_step(df, clipart_only=True)[1]  # no clipart dataset


def test_mixed_table1_beside_paper():
    df, _ = load([d("mixed")])
    t1 = tables.table1(df)
    t1.index = [f"{b}:{m}" for b, m in zip(t1[("backend", "")], t1[("", "")])]
    assert t1.loc["float:Failure", ("D", "ours")] == 1
    assert t1.loc["float:Failure", ("D", "paper")] == 13
    assert t1.loc["float:Failure", ("B", "paper")] == 2
    assert t1.loc["exact:Success", ("A", "ours")] == 6
    assert t1.loc["exact:Certified", ("A", "ours")] == 6
    assert t1.loc["float:Certified", ("A", "ours")] == 4  # i0 is not_certified at both mus


def test_mixed_table3_buckets_and_means():
    df, _ = load([d("mixed")])
    t3 = tables.table3(df)
    # C (100 curves) and D (98) fall in the ~100 bucket, A/B (50) in none.
    assert t3.loc["(runs)", ("exact", "~100", "ours")] == 12
    assert t3.loc["Step (1)", ("exact", "~100", "ours")] == pytest.approx(11.0)
    assert t3.loc["Total", ("exact", "~100", "paper")] == 888.8
    assert t3.loc["(runs)", ("float", "~10", "ours")] == 0


def test_mixed_mu_table():
    df, _ = load([d("mixed")])
    mt = tables.mu_table(df)
    row = mt[(mt.backend == "float") & (mt[""] == "degenerate in double")].iloc[0]
    assert row["1e-1"] == f"{100 * 12 / (12 * 101):.2f}%"  # one degenerate element per float run at mu 1e-1
    assert row["1e-2"] == "0.00%"
    tot = mt[(mt.backend == "exact") & (mt[""] == "total elements")].iloc[0]
    assert tot["1e-2"] == 12 * 101


def test_histogram_aggregates():
    df, _ = load([d("mixed")])
    edges, counts, nonpos, below = tables.log_hist(df[df.outcome == "success"], "exact")
    # The frozen histograms hold elements - 4 values each; 3 instances x 4 datasets x 2 mus.
    assert counts.sum() == sum(100 + i - 4 for i in range(3)) * 8
    assert edges[0] == -16 and nonpos == 0


def test_compare_flags_regressions_and_outcome_changes(tmp_path):
    base, _ = load([d("mixed")])
    new, _ = load([d("mixed_new")])
    metrics, changes, n = compare.compare(base, new)
    flagged = metrics[metrics.flag == "REGRESSION"]
    assert set(zip(flagged.dataset, flagged.metric)) >= {("A", "total steps ms (mean, paired)"), ("C", "success")}
    assert "B" not in set(flagged.dataset)  # unchanged data: no false alarm
    assert set(changes.key) == {"C/i1|exact|1e-2", "D/i2|float|1e-2"}
    assert n >= 2
    assert bguard_report.main(["--compare", d("mixed"), d("mixed_new"), "--out", str(tmp_path)]) == 0
    assert bguard_report.main(["--compare", d("mixed"), d("mixed_new"), "--out", str(tmp_path),
                               "--fail-on-regression"]) == 1
    assert "Noise rule" in (tmp_path / "compare.md").read_text()


def test_time_rule():
    assert compare.time_verdict([10, 10, 10, 10], [10.2, 9.9, 10.1, 10])[1] == ""
    assert compare.time_verdict([10, 11, 10, 12], [13, 14, 13, 15])[1] == "REGRESSION"
    assert compare.time_verdict([10, 11, 10, 12], [5, 5, 5, 6])[1] == "faster"
    assert compare.time_verdict([10], [12])[1] == ""  # 1.2 < 1.25 with one pair
    assert compare.time_verdict([], [])[1] == "–"


def test_usage_errors(tmp_path):
    assert bguard_report.main(["--out", str(tmp_path)]) == 2
    assert bguard_report.main([str(tmp_path / "missing"), "--out", str(tmp_path)]) == 2
