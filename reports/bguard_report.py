"""bguard's reports (issue 5, item 3-4): the papers' tables and figures from
results directories written by `bguard bench run`, as Markdown plus one
self-contained HTML page, each table beside the published numbers.

    python3 reports/bguard_report.py RESULTS_DIR... --out REPORT_DIR [--kernels K.json...]
                                     [--rbg-figures FIG_RESULTS_DIR]... [--bguard BIN|none]
    python3 reports/bguard_report.py --compare BASE_DIR NEW_DIR --out REPORT_DIR [--fail-on-regression]

(`bguard report ...` runs this script.) Prints the path of the HTML page.

The "RBG figures" section (RBG Figs. 7, 8, 10; reports/rbg_figures.py) is drawn
from the results directories given with --rbg-figures (scripts/main_job.sh
writes them with its own bench runs of the `bguard gen rbg-figures` datasets),
else from RESULTS_DIR... when they hold runs of rbg-fig7, rbg-fig8 or rbg-fig10;
without either there is no such section. --bguard names the binary whose
`bguard verify --report` gives the per-element MIPS distortion (default:
$BGUARD_BIN, build/bin/bguard, bguard on PATH; `none`: computed in Python).
Exit codes: 0 ok, 1 regressions found with --fail-on-regression, 2 usage.
"""
import argparse
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare as cmp  # noqa: E402
import paper  # noqa: E402
import plot_mesh  # noqa: E402
import rbg_figures  # noqa: E402
import tables  # noqa: E402
from render import Doc  # noqa: E402
from results_io import load, load_kernels, paper_dataset, run_wall_seconds  # noqa: E402


def context_block(doc, contexts):
    for c in contexts:
        wall = run_wall_seconds(c)
        sessions = c.get("sessions", [])
        lines = [f"results: {c.get('_dir')}"]
        for k in ("commit", "source_commit", "build_type", "compiler", "host", "os", "cpu", "cpus", "date",
                  "command_line"):
            if k in c:
                lines.append(f"{k}: {c[k]}")
        if c.get("source_dirty"):
            lines.append("source_dirty: true (uncommitted changes in the source tree at run time)")
        if sessions:
            lines.append(f"driver sessions: {len(sessions)} (a resumed run has several)")
        if "merged_from" in c:
            lines.append(f"merged from {len(c['merged_from'])} parts")
        lines.append(f"wall time of the run: {wall:.1f} s" if wall is not None else "wall time of the run: unknown")
        doc.pre("\n".join(lines))


def fig21(doc, df):
    abcd = df[df.dataset.map(paper_dataset).notna()]
    sel, scope = (abcd, "the ABCD datasets") if len(abcd) else (df, "all datasets (no ABCD dataset in these results)")
    fig, ax = plt.subplots(figsize=(7, 3.2))
    any_data, lines = False, []
    colours = ["#1f6fb4", "#e07b00", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"]
    for i, b in enumerate(tables._variants(sel)):
        colour = colours[i % len(colours)]
        h = tables.log_hist(sel[sel.outcome == "success"], b)
        if h is None:
            continue
        edges, counts, nonpos, below = h
        any_data = True
        ax.stairs(counts, 10.0 ** edges, label=f"{b} ({int(counts.sum())} elements)", color=colour, fill=False, lw=1.5)
        nz = np.nonzero(counts)[0]
        smallest = 10.0 ** edges[nz[0]] if len(nz) else float("nan")
        lines.append(f"{b}: {int(counts.sum() + nonpos + below)} elements, smallest bin starts at {smallest:.1e}, "
                     f"{int(nonpos)} with scaled Jacobian <= 0, {int(below)} below 1e-16; "
                     f"paper: all > {paper.FIG21_MIN:g}")
    if not any_data:
        plt.close(fig)
        doc.p("No successful runs: no histogram.")
        return
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("scaled Jacobian (min det J / max det J per element)")
    ax.set_ylabel("elements")
    ax.axvline(paper.FIG21_MIN, color="grey", ls=":", lw=1)
    ax.text(paper.FIG21_MIN, ax.get_ylim()[1], " paper: all > 1e-9", va="top", fontsize=8, color="grey")
    ax.legend(fontsize=8)
    doc.image(fig, "fig21_scaled_jacobian", f"Fig. 21 analogue: logarithmic histogram of scaled-Jacobian values over "
                                            f"all elements of the successful meshes of {scope}.")
    plt.close(fig)
    for s in lines:
        doc.p(s)


def sample_meshes(doc, df, limit):
    d = df[df.mesh_file.notna() & (df.outcome == "success")]
    d = d[d.mesh_file.map(lambda p: isinstance(p, str) and os.path.exists(p))]
    if not len(d):
        doc.p("No saved meshes in these results (bguard bench run --save-meshes K keeps the first K per dataset).")
        return
    # One per dataset and variant, at the default mu when present.
    d = d.assign(_pref=(d.mu.map(tables._canon_mu) != "1e-2").astype(int)).sort_values(["_pref", "dataset", "instance"])
    picks = d.groupby(["dataset", "variant"], sort=False).head(1).head(limit)
    norm = Normalize(vmin=0.0, vmax=1.0)
    for r in picks.itertuples(index=False):
        try:
            mesh = json.load(open(r.mesh_file))
            q = r.mesh_file + ".quality.json"
            values = json.load(open(q))["min_scaled_jacobian"] if os.path.exists(q) else None
            curves = plot_mesh.load_curves(r.file) if isinstance(r.file, str) and os.path.exists(r.file) else None
        except (OSError, ValueError, KeyError) as e:
            doc.p(f"{r.key}: cannot draw ({e})")
            continue
        fig, ax = plt.subplots(figsize=(6, 6))
        _, m = plot_mesh.draw(mesh, curves, ax=ax, iso=3, values=values, norm=norm, cmap="viridis",
                              samples=10, edge_lw=0.3, iso_lw=0.2)
        if m is not None:
            fig.colorbar(m, ax=ax, shrink=0.6, label="scaled Jacobian")
        name = "mesh_" + "".join(ch if ch.isalnum() else "_" for ch in r.key)
        doc.image(fig, name, f"{r.dataset}/{r.instance}, {r.variant}, mu {r.mu}: {int(r.elements)} elements "
                             f"({int(r.curved_elements)} curved), {r.verdict}; input curves red, iso-curves blue, "
                             f"elements coloured by scaled Jacobian.", dpi=100)
        plt.close(fig)


def kernels_section(doc, paths):
    doc.h(1, "Kernel micro-benchmarks (Google Benchmark)")
    if not paths:
        doc.p("No kernel benchmark JSON given (build-*/bin/bench_kernels --benchmark_out=kernels.json "
              "--benchmark_out_format=json, then --kernels kernels.json or put it in a results directory).")
        return
    kdf, ctxs = load_kernels(paths)
    for c in ctxs:
        doc.pre("\n".join(f"{k}: {c[k]}" for k in ("date", "host_name", "executable", "num_cpus", "mhz_per_cpu",
                                                  "library_build_type", "load_avg") if k in c))
    if not len(kdf):
        doc.p("The kernel benchmark files hold no results.")
        return
    piv = kdf.pivot_table(index=["kernel", "args"], columns="backend", values="ns", aggfunc="first")
    if "exact" in piv and "float" in piv:
        piv["exact / float"] = piv["exact"] / piv["float"]
    piv = piv.reset_index()
    doc.table(piv, "ns per call (real time); args = bisection depth of the piece (and filter off = 1 for det J)",
              index=False)


def report(dirs, out, kernels, title, mesh_limit, figure_dirs=None, bguard=None):
    df, contexts = load(dirs)
    if figure_dirs:
        fig_df, fig_contexts = load(figure_dirs)
        fig_source = ", ".join(figure_dirs)
    else:
        fig_df, fig_contexts, fig_source = df, [], ", ".join(dirs)
    if not kernels:
        kernels = [p for d in dirs for p in sorted(glob.glob(os.path.join(d, "kernels*.json")))]
    doc = Doc(title)
    doc.p(f"{len(df)} runs from {len(dirs)} results director{'y' if len(dirs) == 1 else 'ies'}; "
          f"datasets: {', '.join(dict.fromkeys(df.dataset.dropna())) or 'none'}; "
          f"variants: {', '.join(tables._variants(df)) or 'none'}; "
          f"mu: {', '.join(sorted(set(df.mu.dropna()), key=tables.mu_sort_key)) or 'none'}.")
    doc.h(1, "Run context")
    context_block(doc, contexts + fig_contexts)
    doc.h(1, "Summary")
    doc.table(tables.summary(df), "Outcome and exact certification (verify/) per variant; 'certified (rounded)': "
                                  "a float mesh certified with rounded conformance (its curve edges are the nearest "
                                  "doubles of the input curve pieces)", index=False)
    if len(df) == 0:
        doc.note("These results hold no runs.")
    fails = df[df.outcome != "success"]
    if len(fails):
        show = fails[["key", "failure_kind", "failed_step", "reason"]].head(30)
        doc.table(show, f"Failures (first {len(show)} of {len(fails)})", index=False)
    notcert = df[(df.outcome == "success") & ~df.verdict.isin(["certified", "certified_rounded"])]
    if len(notcert):
        doc.table(notcert[["key", "verdict", "min_det_lower_bound", "degenerate_in_double"]].head(30),
                  f"Successful runs not certified by the verifier (first 30 of {len(notcert)})", index=False)

    doc.h(1, "Table 1: success and failure per dataset (BG Sec. 5.2)")
    doc.table(tables.table1(df), "ours vs. paper (paper: 1000 instances per ABCD dataset; 'Certified': exact "
                                 "verification of every output; paper's Exact meshes were all verified)", index=False)
    doc.h(1, "Table 2: failures by step (BG Sec. 5.3, clipart)")
    t2, have = tables.failures_by_step(df, clipart_only=True)
    if not have:
        doc.note("No clipart-type dataset in these results (the clipart data of Hu et al. 2019 is not part of "
                 "bguard yet): the paper's Table 2 is shown for reference, and our failures by step over all "
                 "datasets below.")
    doc.table(t2, "failures by step, clipart datasets: ours vs. paper", index=False)
    allsteps = tables.failures_by_step(df, clipart_only=False)[0]
    allsteps = allsteps[[c for c in allsteps.columns if c[1] != "paper"]]
    doc.table(allsteps, "failures by step, all datasets (ours)", index=False)
    doc.h(1, "Table 3: mean ms per step by size (BG Sec. 5.5)")
    doc.p("Size buckets as in the paper: ~10, ~100, ~1000 input curves (+-10 %). Successful runs only; "
          "the paper's numbers are on clipart inputs and a different machine.")
    doc.table(tables.table3(df), "ms per step, ours vs. paper", index=True)
    doc.table(tables.timing_by_dataset(df), "mean ms per step per dataset (all sizes)", index=False)
    doc.h(1, "Choice of mu (BG Sec. 5.6)")
    doc.p("Total elements over the successful runs, and the share of elements that are not regular once "
          "every control point is rounded to double (certified by the exact verifier on the rounded element).")
    doc.table(tables.mu_table(df), "elements and % degenerate in double per mu; paper row: 1000 clipart inputs",
              index=False)
    doc.h(1, "Fig. 21: scaled-Jacobian histogram (BG Sec. 5.2)")
    fig21(doc, df)
    doc.h(1, "Construction comparison (RBG Sec. 3.3 and App. A)")
    doc.p("Per dataset x construction x backend (x o-point, mu): 'used' is the construction the pipeline ran "
          "(auto resolved). Success % and certified % (certified or certified with rounded conformance) over "
          "all runs; the rest over successful runs: mean elements and bisections of steps 1 and 2, height/width "
          "of the curved elements (distance of the tip from the curve chord over the chord length; max, and mean "
          "over curved elements), the minimum scaled Jacobian, the mean MIPS distortion (weighted by elements) "
          "and mean ms per step.")
    doc.table(tables.construction_comparison(df), "construction comparison", index=False)
    for line in tables.construction_claim(df):
        doc.p(line)
    doc.h(1, "RBG timing table (RBG Sec. 5)")
    doc.note("RBG steps 1+2 = our ms.step1 + ms.step2, RBG steps 3+4 = our ms.step3 + ms.step4 + ms.step5; "
             "means over the successful runs of the ABCD datasets per variant. The paper's runs are on the "
             "ABCD sets with random weights in (0.1, 10) (rational) on a commodity laptop: variants on the "
             "polynomial sets are for orientation only. Speed-up = paper seconds / our seconds.")
    doc.table(tables.rbg_timing(df), "mean seconds per instance", index=False)
    if figure_dirs or rbg_figures.has_figures(fig_df):
        try:
            rbg_figures.section(doc, fig_df, bguard, fig_source)
        except Exception as e:  # noqa: BLE001 -- the rest of the report still stands; say what broke
            doc.note(f"The RBG figures section could not be drawn: {type(e).__name__}: {e}")
    doc.h(1, "Sample meshes")
    sample_meshes(doc, df, mesh_limit)
    kernels_section(doc, kernels)
    return doc.write(out)


def compare_report(base_dir, new_dir, out, fail_on_regression):
    base, bctx = load([base_dir])
    new, nctx = load([new_dir])
    metrics, changes, regressions = cmp.compare(base, new)
    doc = Doc("bguard comparison")
    doc.p(f"BASE: {base_dir} ({len(base)} runs). NEW: {new_dir} ({len(new)} runs).")
    doc.h(1, "Context")
    context_block(doc, bctx + nctx)
    doc.note(cmp.RULE)
    doc.h(1, f"Regressions: {regressions}")
    flagged = metrics[metrics.flag != ""]
    doc.table(flagged, "flagged metrics", index=False)
    doc.h(1, f"Outcome changes: {len(changes)} instances")
    doc.table(changes, "instances whose outcome, failure kind or verdict changed", index=False)
    doc.h(1, "All metrics")
    doc.table(metrics, "per dataset x variant x mu: base, new, delta, ratio, flag", index=False)
    paths = doc.write(out, "compare")
    return paths, regressions


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", nargs="*", help="results directories (bguard bench run --out)")
    ap.add_argument("--out", required=True, help="report directory (created)")
    ap.add_argument("--compare", nargs=2, metavar=("BASE", "NEW"))
    ap.add_argument("--kernels", nargs="*", default=[], help="Google Benchmark JSON of bench_kernels")
    ap.add_argument("--title", default="bguard report")
    ap.add_argument("--meshes", type=int, default=8, help="at most this many sample mesh pictures")
    ap.add_argument("--fail-on-regression", action="store_true")
    ap.add_argument("--rbg-figures", action="append", default=[], metavar="DIR",
                    help="results directory of bench runs on the rbg-figures datasets, for the RBG figures section "
                         "(repeatable)")
    ap.add_argument("--bguard", default=None, help="bguard binary for per-element MIPS (bguard verify --report); "
                                                   "'none': compute it in Python")
    a = ap.parse_args(argv)
    for d in (a.compare or []) + a.results + a.rbg_figures:
        if not os.path.isdir(d):
            print(f"bguard report: {d} is not a directory", file=sys.stderr)
            return 2
    if a.compare:
        (md, html), regressions = compare_report(a.compare[0], a.compare[1], a.out, a.fail_on_regression)
        print(f"bguard report: comparison ({regressions} regressions): {os.path.abspath(html)}")
        print(f"bguard report: markdown: {os.path.abspath(md)}")
        return 1 if (a.fail_on_regression and regressions) else 0
    if not a.results:
        print("bguard report: no results directories (or --compare BASE NEW)", file=sys.stderr)
        return 2
    bguard = rbg_figures.find_bguard(a.bguard)
    if a.bguard and a.bguard != "none" and bguard is None:
        print(f"bguard report: --bguard {a.bguard} is not executable; per-element MIPS computed in Python",
              file=sys.stderr)
    md, html = report(a.results, a.out, a.kernels, a.title, a.meshes, a.rbg_figures, bguard)
    print(f"bguard report: {os.path.abspath(html)}")
    print(f"bguard report: markdown: {os.path.abspath(md)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
