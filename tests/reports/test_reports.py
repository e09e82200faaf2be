"""Unit tests of reports/ on small frozen results sets (tests/reports/data):
empty, all-failed, mixed backends (ABCD names, two mus, a torn last line; v1
rows, read as bg), a changed copy of mixed for --compare, constructions
(v2 rows: rbg vs. the RBG App. A constructions, auto, o = p0, one v1 row), and
rbg_figures (bench rows and saved meshes of the rbg-fig7 grid, rbg-fig8 at two
mu and rbg-fig10 from a real `bguard bench run`, inputs copied next to them;
edited: rbg-visibility kept for two cells only, rewritten as a crash and a step
failure, and one rbg cell's mesh dropped, so that failed, not-run and
no-mesh cells all occur)."""
import os
import re
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")
sys.path.insert(0, os.path.join(HERE, "..", "..", "reports"))

import bguard_report  # noqa: E402
import compare  # noqa: E402
import rbg_figures  # noqa: E402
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


@pytest.mark.parametrize("name", ["empty", "all_failed", "mixed", "constructions", "rbg_figures"])
def test_report_writes_markdown_and_self_contained_html(tmp_path, name):
    assert bguard_report.main([d(name), "--out", str(tmp_path)]) == 0
    md = (tmp_path / "report.md").read_text()
    html = (tmp_path / "report.html").read_text()
    for title in ("Table 1", "Table 2", "Table 3", "Choice of mu", "Fig. 21", "Construction comparison",
                  "RBG timing"):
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
    s = tables.summary(df).set_index("variant")
    assert list(s.index) == ["bg/exact", "bg/float"]  # v1 rows read as bg
    assert s.loc["bg/float", "success"] == 0 and s.loc["bg/float", "failure"] == 3
    assert "timeout 1" in s.loc["bg/float", "failure kinds"] and "oom 1" in s.loc["bg/float", "failure kinds"]
    t2, have = tables.failures_by_step(df, clipart_only=False)
    t2 = t2.set_index(("", ""))
    assert t2.loc["Step (2) failure", ("bg/exact", "ours")] == 1
    assert t2.loc["Crash / timeout / OOM", ("bg/float", "ours")] == 3
    assert have  # over all datasets
    assert not tables.failures_by_step(df, clipart_only=True)[1]  # no clipart dataset


def test_mixed_table1_beside_paper():
    df, _ = load([d("mixed")])
    t1 = tables.table1(df)
    t1.index = [f"{b}:{m}" for b, m in zip(t1[("variant", "")], t1[("", "")])]
    assert t1.loc["bg/float:Failure", ("D", "ours")] == 1
    assert t1.loc["bg/float:Failure", ("D", "paper")] == 13
    assert t1.loc["bg/float:Failure", ("B", "paper")] == 2
    assert t1.loc["bg/exact:Success", ("A", "ours")] == 6
    assert t1.loc["bg/exact:Certified", ("A", "ours")] == 6
    assert t1.loc["bg/float:Certified", ("A", "ours")] == 4  # i0 is not_certified at both mus


def test_mixed_table3_buckets_and_means():
    df, _ = load([d("mixed")])
    t3 = tables.table3(df)
    # C (100 curves) and D (98) fall in the ~100 bucket, A/B (50) in none.
    assert t3.loc["(runs)", ("bg/exact", "~100", "ours")] == 12
    assert t3.loc["Step (1)", ("bg/exact", "~100", "ours")] == pytest.approx(11.0)
    assert t3.loc["Total", ("bg/exact", "~100", "paper")] == 888.8
    assert t3.loc["(runs)", ("bg/float", "~10", "ours")] == 0


def test_mixed_mu_table():
    df, _ = load([d("mixed")])
    mt = tables.mu_table(df)
    row = mt[(mt.variant == "bg/float") & (mt[""] == "degenerate in double")].iloc[0]
    assert row["1e-1"] == f"{100 * 12 / (12 * 101):.2f}%"  # one degenerate element per float run at mu 1e-1
    assert row["1e-2"] == "0.00%"
    tot = mt[(mt.variant == "bg/exact") & (mt[""] == "total elements")].iloc[0]
    assert tot["1e-2"] == 12 * 101


def test_histogram_aggregates():
    df, _ = load([d("mixed")])
    edges, counts, nonpos, below = tables.log_hist(df[df.outcome == "success"], "bg/exact")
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
    assert set(changes.key) == {"C/i1|bg/exact|1e-2", "D/i2|bg/float|1e-2"}  # v1 keys read as bg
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


def test_constructions_rows_and_v1_upgrade():
    df, _ = load([d("constructions")])
    assert len(df) == 10
    v1 = df[df.key == "A/i0|bg/exact|1e-2"].iloc[0]  # the v1 row "A/i0|exact|1e-2"
    assert (v1.variant, v1.construction, v1.construction_used, v1.o_point) == ("bg/exact", "bg", "bg", "midpoint")
    auto = df[df.key == "rbg-fig7/fig7|auto/exact|1e-2"].iloc[0]
    assert (auto.construction, auto.construction_used) == ("auto", "rbg")
    assert tables.split_variant("rbg/float+o=p0") == ("rbg", "float", "p0")
    assert tables.split_variant("exact") == ("auto", "exact", "midpoint")
    assert list(tables.summary(df).variant) == ["auto/exact", "bg/exact", "rbg/exact", "rbg/exact+o=p0", "rbg/float",
                                                "rbg-conepair/exact", "rbg-visibility/exact"]
    # The BG paper's numbers stand beside bg variants only (auto resolved to rbg here).
    assert tables.bg_backend(df, "bg/exact") == "exact"
    assert tables.bg_backend(df, "auto/exact") is None
    assert tables.bg_backend(df, "rbg/exact") is None


def test_construction_comparison_table():
    df, _ = load([d("constructions")])
    cc = tables.construction_comparison(df)
    assert list(zip(cc.dataset, cc.construction, cc.backend, cc["o-point"])) == [
        ("A", "bg", "exact", "midpoint"), ("A", "rbg", "exact", "midpoint"), ("A", "rbg", "float", "midpoint"),
        ("A", "rbg-conepair", "exact", "midpoint"), ("A", "rbg-visibility", "exact", "midpoint"),
        ("rbg-fig7", "auto", "exact", "midpoint"), ("rbg-fig7", "rbg", "exact", "p0")]
    r = cc.set_index(["dataset", "construction", "backend", "o-point"])
    rbg = r.loc[("A", "rbg", "exact", "midpoint")]
    assert (rbg.runs, rbg["success %"], rbg["certified %"]) == (2, 100.0, 100.0)
    assert (rbg.elements, rbg["bisections (1)"], rbg["bisections (2)"]) == (150.0, 15.0, 5.0)
    assert rbg["h/w max"] == 1.0
    assert rbg["h/w mean"] == pytest.approx((0.4 * 50 + 0.5 * 150) / 200)  # weighted by curved elements
    assert rbg["min scaled Jacobian"] == 0.05
    assert rbg["MIPS mean"] == pytest.approx((3.0 * 100 + 4.0 * 200) / 300)  # weighted by elements
    assert [rbg[f"ms step{k}"] for k in range(1, 6)] == [1500.0, 300.0, 45.0, 30.0, 15.0]
    cp = r.loc[("A", "rbg-conepair", "exact", "midpoint")]
    assert (cp.elements, cp["h/w max"]) == (115.0, 0.6)
    assert cp["h/w mean"] == pytest.approx((0.25 * 40 + 0.3 * 120) / 160)
    vis = r.loc[("A", "rbg-visibility", "exact", "midpoint")]
    assert (vis.runs, vis["success %"], vis["certified %"], vis.elements) == (2, 50.0, 50.0, 70.0)
    assert r.loc[("A", "rbg", "float", "midpoint")]["certified %"] == 100.0  # certified_rounded counts
    assert r.loc[("rbg-fig7", "auto", "exact", "midpoint")].used == "rbg"
    assert r.loc[("rbg-fig7", "rbg", "exact", "p0")]["h/w mean"] == 1.5
    assert tables.construction_comparison(load([d("empty")])[0]).empty


def test_construction_claim_is_computed_from_the_data():
    df, _ = load([d("constructions")])
    assert tables.construction_claim(df) == [
        "Claim of RBG App. A (less tall elements and fewer bisections than rbg): supported by the data for "
        "rbg-conepair, rbg-visibility.",
        "rbg-conepair vs rbg over 2 runs successful under both: element height/width mean 0.287 vs 0.475 "
        "(less tall), bisections of steps 1+2 22 vs 40 (fewer).",
        "rbg-visibility vs rbg over 1 run successful under both: element height/width mean 0.2 vs 0.4 "
        "(less tall), bisections of steps 1+2 5 vs 16 (fewer)."]
    taller = df.copy()
    taller.loc[taller.key == "A/i0|rbg-visibility/exact|1e-2", "hw_mean"] = 0.9
    lines = tables.construction_claim(taller)
    assert lines[0] == ("Claim of RBG App. A (less tall elements and fewer bisections than rbg): supported by the "
                        "data for rbg-conepair; not supported for rbg-visibility.")
    assert "0.9 vs 0.4 (taller)" in lines[2]
    assert tables.construction_claim(df[df.variant != "rbg/exact"])[0].endswith(
        "not testable on these results (no instance meshed successfully by both rbg and an App. A construction).")
    assert "not testable" in tables.construction_claim(load([d("mixed")])[0])[0]


def test_rbg_timing_beside_the_paper():
    df, _ = load([d("constructions")])
    t = tables.rbg_timing(df).set_index(["", "source"])
    assert t.loc[("Steps 1+2", "ours, rbg/exact"), "A"] == pytest.approx(1.8)  # (1200 + 2400) / 2 ms
    assert t.loc[("Steps 3+4", "ours, rbg/exact"), "A"] == pytest.approx(0.09)  # steps 3, 4, 5
    assert t.loc[("Steps 1+2", "paper (rational ABCD, laptop)"), "A"] == 3.2
    assert t.loc[("Steps 3+4", "paper (rational ABCD, laptop)"), "D"] == 0.03
    assert t.loc[("Steps 1+2", "speed-up paper / ours, rbg/exact"), "A"] == pytest.approx(3.2 / 1.8)
    assert t.loc[("Steps 3+4", "speed-up paper / ours, rbg/exact"), "A"] == pytest.approx(0.3 / 0.09)
    assert t.loc[("Steps 1+2", "ours, rbg-visibility/exact"), "A"] == pytest.approx(0.7)  # successful run only
    assert t.loc[("Steps 1+2", "ours, rbg/exact"), "B"] != t.loc[("Steps 1+2", "ours, rbg/exact"), "B"]  # no B: NaN
    assert not any("rbg/exact+o=p0" in s for s in t.index.get_level_values("source"))  # fig7 is not ABCD
    empty = tables.rbg_timing(load([d("empty")])[0])
    assert list(empty.source) == ["paper (rational ABCD, laptop)"] * 2


def test_report_has_the_construction_comparison(tmp_path):
    assert bguard_report.main([d("constructions"), "--out", str(tmp_path)]) == 0
    md = (tmp_path / "report.md").read_text()
    assert "Claim of RBG App. A (less tall elements and fewer bisections than rbg): supported by the data" in md
    assert "rbg-visibility/exact" in md and "speed-up paper / ours" in md


# --- RBG figures section (reports/rbg_figures.py) ------------------------------

_FIGURES = {}


def _figure_cells():
    """The section's cells on the rbg_figures data (drawn once per session; MIPS in Python)."""
    if not _FIGURES:
        from render import Doc
        df, _ = load([d("rbg_figures")])
        _FIGURES.update(rbg_figures.section(Doc("t"), df, bguard=None))
    return _FIGURES


def _by(cells, construction):
    return [c for c in cells if c["what"]["construction"] == construction]


def test_rbg_figures_fig7_grid_has_every_cell():
    cells = _figure_cells()["fig7"]
    assert len(cells) == 3 * 5 * 4  # constructions x weight vectors x points o
    rbg = _by(cells, "rbg")
    assert [c["what"]["weights"] for c in rbg[::4]] == rbg_figures.FIG7_WEIGHTS
    assert [c["what"]["o_point"] for c in rbg[:4]] == ["p0", "below-w", "below-half-w", "midpoint"]
    assert sum(c["status"] == "drawn" for c in rbg) == 19
    nomesh = [c for c in rbg if c["status"] == "no mesh"]
    assert len(nomesh) == 1 and nomesh[0]["what"]["o_point"] == "below-half-w"
    assert nomesh[0]["what"]["weights"] == (1, 1, 0.5, 1) and "mesh not saved" in nomesh[0]["text"]
    # The (1,2,2,1) curve with o = p0 is bisected once: two pieces, four curved elements.
    r = [c for c in rbg if c["what"]["weights"] == (1, 2, 2, 1) and c["what"]["o_point"] == "p0"][0]["row"]
    assert (r.curved_elements, r.bisections_step1) == (4, 1)
    for c in rbg:
        if c["status"] == "drawn":
            assert c["mips_source"] == "python" and len(c["mips"]) == len(c["mesh"]["triangles"])
            assert all(x >= 2.0 - 1e-9 for x in c["mips"])


def test_rbg_figures_failed_cells_say_why():
    cells = _figure_cells()["fig7"]
    cp = _by(cells, "rbg-conepair")
    assert all(c["status"] == "failed" for c in cp)
    assert all(c["text"] == "failed (input): construction rbg-conepair (RBG App. A) is not implemented in this "
                            "version; rbg and bg are" for c in cp)
    vis = _by(cells, "rbg-visibility")
    assert sum(c["status"] == "not run" for c in vis) == 18
    texts = sorted(c["text"] for c in vis if c["status"] == "failed")
    assert texts == ["failed (crash): worker killed by signal 11 (SIGSEGV)",
                     "failed (step, step4_curved_elements): visibility region of piece 0 is empty"]


def test_rbg_figures_failed_cell_is_drawn_as_text():
    import matplotlib.pyplot as plt
    cell = [c for c in _figure_cells()["fig7"] if c["what"]["construction"] == "rbg-conepair"][0]
    fig, ax = plt.subplots()
    assert rbg_figures._draw(ax, cell, rbg_figures._norm([3.0]), rbg_figures._cmap(), curved_only=True) is None
    shown = [" ".join(t.get_text().split()) for t in ax.texts]
    assert any(s.startswith("failed (input): construction rbg-") and "is not implemented" in s for s in shown)
    from matplotlib.collections import PolyCollection
    assert not any(isinstance(c, PolyCollection) for c in ax.collections)  # no element drawn, only the curve
    plt.close(fig)


def test_rbg_figures_fig8_and_fig10():
    out = _figure_cells()
    f8 = out["fig8"]
    assert [c["what"]["mu"] for c in f8] == ["1e-2", "1e-1"] and all(c["status"] == "drawn" for c in f8)
    assert [int(c["row"].elements) for c in f8] == [30, 36]
    assert rbg_figures.fig8_claim(f8).startswith("RBG Sec. 5 on Fig. 8 (a larger mu gives taller elements which "
                                                 "need more bisections): partly supported")
    (f10,) = out["fig10"]
    assert f10["status"] == "drawn" and len(f10["mips"]) == 70


def test_rbg_figures_in_the_report(tmp_path):
    assert bguard_report.main([d("rbg_figures"), "--out", str(tmp_path), "--bguard", "none"]) == 0
    md = (tmp_path / "report.md").read_text()
    sec = md[md.index("## RBG figures"):md.index("## Sample meshes")]
    for name in ("rbg_fig7_rbg", "rbg_fig7_rbg_conepair", "rbg_fig7_rbg_visibility", "rbg_fig8", "rbg_fig10"):
        assert f"img/{name}.png" in sec and (tmp_path / "img" / f"{name}.png").exists()
    fig7 = sec[sec.index("*Fig. 7 cells"):sec.index("### Fig. 8")]
    rows = [line for line in fig7.splitlines() if line.startswith("| rbg")]
    assert len(rows) == 60
    assert sum("| failed |" in line for line in rows) == 22 and sum("| not run |" in line for line in rows) == 18
    assert "failed (input): construction rbg-conepair (RBG App. A) is not implemented" in fig7
    assert "MIPS per element: 19 meshes computed in Python" in sec
    assert "pieces per curve: 1, 1, 1, 1, 1, 1, 1" in sec  # Fig. 10, per-curve line
    assert "0.0085, 0.0173, 0.0849, 0.26, 2.51, 25, 250 (increasing)" in sec


def test_rbg_figures_from_a_separate_results_dir(tmp_path):
    assert bguard_report.main([d("mixed"), "--rbg-figures", d("rbg_figures"), "--out", str(tmp_path),
                               "--bguard", "none"]) == 0
    md = (tmp_path / "report.md").read_text()
    assert "## RBG figures" in md and "rbg_fig7_rbg_conepair.png" in md
    # Without figure datasets, no such section.
    assert bguard_report.main([d("mixed"), "--out", str(tmp_path / "plain")]) == 0
    assert "RBG figures" not in (tmp_path / "plain" / "report.md").read_text()


def test_python_mips_formula():
    s3 = 3 ** 0.5
    # Affine elements (degree 1): the equilateral triangle is conformal (E = 2); the unit right triangle is not.
    eq = {"degree": 1, "control_points": [[[0, 0], [1, 0], [0.5, s3 / 2]]]}
    assert rbg_figures.python_mips(eq) == [pytest.approx(2.0)]
    right = {"degree": 1, "control_points": [[[0, 0], [1, 0], [0, 1]]]}
    # J = [[1, -1/sqrt3 + 0], [0, 2/sqrt3]] -> (1 + 1/3 + 4/3) / (2/sqrt3) = (8/3) (sqrt3 / 2)
    assert rbg_figures.python_mips(right) == [pytest.approx(4 / s3)]
    # A degree-2 net of the same triangle with unit weights gives the same value; an inverted one +inf.
    n2 = [[[0, 0], [0.5, 0], [0.25, s3 / 4], [1, 0], [0.75, s3 / 4], [0.5, s3 / 2]]]
    assert rbg_figures.python_mips({"degree": 2, "control_points": n2, "weights": [[1] * 6]}) == [pytest.approx(2.0)]
    flipped = {"degree": 1, "control_points": [[[0, 0], [0.5, s3 / 2], [1, 0]]]}
    assert rbg_figures.python_mips(flipped) == [float("inf")]


def test_python_mips_matches_the_verifier():
    import json
    bguard = rbg_figures.find_bguard()
    if not bguard:
        pytest.skip("no bguard binary (build/bin/bguard, $BGUARD_BIN or PATH)")
    for m, inp in (("meshes/rbg-fig8/rbg-fig8.rbg.exact.mu1e-1.mesh.json", "inputs/rbg-fig8/rbg-fig8.json"),
                   ("meshes/rbg-fig7/rbg-fig7_w1221.rbg.exact.o-p0.mu1e-2.mesh.json",
                    "inputs/rbg-fig7/rbg-fig7_w1221.json")):
        path = os.path.join(d("rbg_figures"), m)
        mesh = json.load(open(path))
        try:
            ver = rbg_figures.verifier_mips(bguard, path, os.path.join(d("rbg_figures"), inp), mesh)
        except RuntimeError as e:
            pytest.skip(f"this bguard writes no per-element quality: {e}")
        assert rbg_figures.python_mips(mesh) == pytest.approx(ver, rel=1e-6)
