"""The papers' tables computed from a runs DataFrame (results_io.load), each
with the published numbers beside ours (paper.py). Every function accepts an
empty frame and returns an empty or placeholder table rather than failing.
Runs are grouped by variant ("bg/exact", "rbg-visibility/float+o=p0", ...,
backends/variant.hpp); the BG paper's numbers stand beside the variants that
built BG elements (construction bg, or auto resolved to bg)."""
import numpy as np
import pandas as pd

import paper
from results_io import paper_dataset

BACKENDS = ["exact", "float"]
CONSTRUCTIONS = ["auto", "bg", "rbg", "rbg-conepair", "rbg-visibility"]
O_POINTS = ["midpoint", "p0", "below-w", "below-half-w"]
APPENDIX_A = ["rbg-conepair", "rbg-visibility"]  # RBG App. A: "less tall elements", fewer bisections than rbg
# Placeholders so that the paper-only tables keep their columns on empty results.
BG_VARIANTS = ["bg/exact", "bg/float"]


def _rank(xs, x):
    return xs.index(x) if x in xs else len(xs)


def split_variant(name):
    """'rbg/float+o=p0' -> ('rbg', 'float', 'p0'); a bare backend is ('auto', name, 'midpoint')."""
    if not isinstance(name, str):
        return (None, None, None)
    rest, _, o = name.partition("+o=")
    c, b = rest.split("/", 1) if "/" in rest else ("auto", rest)
    return c, b, o or "midpoint"


def variant_sort_key(name):
    c, b, o = split_variant(name)
    return (_rank(CONSTRUCTIONS, c), c or "", _rank(BACKENDS, b), b or "", _rank(O_POINTS, o), o or "")


def _variants(df, placeholder=None):
    seen = sorted(set(df["variant"].dropna()), key=variant_sort_key) if len(df) else []
    return seen or list(placeholder or [])


def bg_backend(df, variant):
    """The BG paper's backend for a variant whose runs built BG elements
    (construction bg, or auto with every resolved construction bg), else None."""
    c, b, o = split_variant(variant)
    if b not in BACKENDS or o != "midpoint":
        return None
    if c == "bg":
        return b
    if c == "auto":
        used = set(df[df.variant == variant].construction_used.dropna()) if len(df) else set()
        return b if used <= {"bg"} else None
    return None


def mu_sort_key(mu):
    try:
        return -float(mu)
    except (TypeError, ValueError):
        return 0.0


def summary(df):
    """Per variant: runs, success, failures by kind, certified, verified share.
    "certified (rounded)": float meshes certified with rounded conformance (curve
    edges are the nearest doubles of the input curve pieces, not the pieces)."""
    rows = []
    for b in _variants(df):
        d = df[df.variant == b]
        ok = d[d.outcome == "success"]
        cert = int((d.verdict == "certified").sum())
        cert_r = int((d.verdict == "certified_rounded").sum())
        kinds = d[d.outcome != "success"].failure_kind.fillna("?").value_counts()
        rows.append({"variant": b, "runs": len(d), "success": len(ok), "failure": len(d) - len(ok),
                     "failure kinds": ", ".join(f"{k} {v}" for k, v in kinds.items()) or "–",
                     "certified": cert,
                     "certified (rounded)": cert_r,
                     "certified / success": f"{100.0 * cert / len(ok):.1f}%" if len(ok) else "–",
                     "certified / runs": f"{100.0 * cert / len(d):.1f}%" if len(d) else "–"})
    return pd.DataFrame(rows)


def table1(df):
    """BG Table 1: failure / success / total (and certified) per dataset x variant,
    ours next to the paper's where the dataset is one of A-D and the variant
    built BG elements."""
    rows = []
    datasets = list(dict.fromkeys(df["dataset"].dropna()))
    for var in _variants(df):
        b = bg_backend(df, var)
        for meas in ("Failure", "Success", "Total", "Certified", "Certified (rounded)"):
            row = {"variant": var, "": meas}
            for ds in datasets:
                d = df[(df.variant == var) & (df.dataset == ds)]
                if meas == "Failure":
                    v = int((d.outcome != "success").sum())
                elif meas == "Success":
                    v = int((d.outcome == "success").sum())
                elif meas == "Total":
                    v = len(d)
                elif meas == "Certified":
                    v = int((d.verdict == "certified").sum())
                else:
                    v = int((d.verdict == "certified_rounded").sum())
                row[(ds, "ours")] = v
                pd_ = paper_dataset(ds)
                pub = paper.TABLE1.get(b, {}).get(pd_) if (pd_ and b) else None
                if pub is None:
                    row[(ds, "paper")] = "–"
                else:
                    row[(ds, "paper")] = {"Failure": pub[0], "Success": pub[1], "Total": sum(pub),
                                          "Certified": pub[1] if b == "exact" else "n/r",
                                          "Certified (rounded)": "n/r"}[meas]
            rows.append(row)
    out = pd.DataFrame(rows)
    if len(out):
        out.columns = [c if isinstance(c, tuple) else (c, "") for c in out.columns]
        out.columns = pd.MultiIndex.from_tuples(out.columns)
    return out


def failures_by_step(df, clipart_only=True):
    """BG Table 2: failures by step per variant. With clipart_only, only datasets
    whose name contains 'clipart'; returns (table, have_clipart)."""
    d = df[df.dataset.fillna("").str.lower().str.contains("clipart")] if clipart_only else df
    have = len(d) > 0
    labels = ["Input", "Step (1) failure", "Step (2) failure", "Step (3) failure", "Step (4) failure",
              "Step (5) failure", "Crash / timeout / OOM", "Success", "Total"]
    rows = []
    for lab in labels:
        row = {"": lab}
        for v in _variants(df, BG_VARIANTS):
            b = bg_backend(df, v)
            x = d[d.variant == v]
            if lab == "Success":
                n = int((x.outcome == "success").sum())
            elif lab == "Total":
                n = len(x)
            elif lab == "Input":
                n = int(((x.outcome != "success") & (x.failed_step_number == 0)).sum())
            elif lab.startswith("Step"):
                n = int(((x.outcome != "success") & (x.failed_step_number == int(lab[6]))).sum())
            else:
                n = int(((x.outcome != "success") & x.failure_kind.isin(["crash", "timeout", "oom", "internal"])).sum())
            row[(v, "ours")] = n if have else "–"
            row[(v, "paper")] = paper.TABLE2[b].get(lab, "–") if (clipart_only and b) else "–"
        rows.append(row)
    out = pd.DataFrame(rows)
    out.columns = pd.MultiIndex.from_tuples([c if isinstance(c, tuple) else (c, "") for c in out.columns])
    return out, have


def size_bucket(n):
    """10 / 100 / 1000 when n is within +-10% of it (BG Table 3), else None."""
    if n is None or n != n:
        return None
    for b in paper.TABLE3_BUCKETS:
        if abs(n - b) <= paper.TABLE3_TOLERANCE * b:
            return b
    return None


def _step_means(d):
    s = [d.ms_step1.mean(), d.ms_step2.mean(), d.ms_step3.mean(), (d.ms_step4 + d.ms_step5).mean()]
    return s + [float(np.nansum(s)) if len(d) else float("nan")]


def table3(df):
    """BG Table 3: mean ms per step by size bucket x variant over successful
    runs, with the paper's numbers (for the variants that built BG elements);
    also the per-bucket run counts."""
    d = df[df.outcome == "success"].copy()
    d["bucket"] = d.input_curves.map(size_bucket)
    rows = {r: {} for r in paper.TABLE3_ROWS + ["(runs)", "(input checks)", "(verify)"]}
    for b in _variants(df, BG_VARIANTS):
        pb = bg_backend(df, b)
        for k in paper.TABLE3_BUCKETS:
            x = d[(d.variant == b) & (d.bucket == k)]
            ours = _step_means(x) if len(x) else [float("nan")] * 5
            published = paper.TABLE3[pb][k] if pb else ["–"] * 5
            for r, v, pv in zip(paper.TABLE3_ROWS, ours, published):
                rows[r][(b, f"~{k}", "ours")] = v
                rows[r][(b, f"~{k}", "paper")] = pv
            rows["(runs)"][(b, f"~{k}", "ours")] = len(x)
            rows["(runs)"][(b, f"~{k}", "paper")] = "hundreds" if pb else "–"
            rows["(input checks)"][(b, f"~{k}", "ours")] = x.ms_input_checks.mean() if len(x) else float("nan")
            rows["(input checks)"][(b, f"~{k}", "paper")] = "–"
            rows["(verify)"][(b, f"~{k}", "ours")] = x.ms_verify.mean() if len(x) else float("nan")
            rows["(verify)"][(b, f"~{k}", "paper")] = "–"
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.columns = pd.MultiIndex.from_tuples(out.columns)
    out.index.name = "ms"
    return out


def timing_by_dataset(df):
    """Mean ms per step for each dataset x variant (successful runs)."""
    d = df[df.outcome == "success"]
    rows = []
    for (ds, b), x in d.groupby(["dataset", "variant"], sort=False):
        s = _step_means(x)
        rows.append({"dataset": ds, "variant": b, "runs": len(x), "curves (mean)": x.input_curves.mean(),
                     "step (1)": s[0], "step (2)": s[1], "step (3)": s[2], "steps (4)+(5)": s[3], "total": s[4],
                     "verify": x.ms_verify.mean(), "elements (mean)": x.elements.mean()})
    return pd.DataFrame(rows)


def mu_table(df):
    """BG Sec. 5.6: total elements and % degenerate in double, per mu (and
    variant), over successful runs; the paper's row beside."""
    d = df[df.outcome == "success"]
    mus = sorted(set(df.mu.dropna()) | set(paper.MU_TABLE), key=mu_sort_key)
    rows = []
    for b in _variants(df):
        x = d[d.variant == b]
        for label in ("instances", "total elements", "degenerate in double"):
            row = {"variant": b, "": label}
            for mu in mus:
                y = x[x.mu == mu]
                if label == "instances":
                    row[mu] = len(y) if len(y) else "–"
                elif label == "total elements":
                    row[mu] = int(y.elements.sum()) if len(y) else "–"
                else:
                    tot = y.elements.sum()
                    row[mu] = f"{100.0 * y.degenerate_in_double.sum() / tot:.2f}%" if len(y) and tot else "–"
            rows.append(row)
    for label, idx in (("total elements", 0), ("degenerate in double", 1)):
        row = {"variant": "paper (clipart, 1000 inputs)", "": label}
        for mu in mus:
            v = paper.MU_TABLE.get(_canon_mu(mu))
            row[mu] = "–" if v is None else (f"{v[0] / 1e3:.0f}K" if idx == 0 else f"{v[1]:.2f}%")
        rows.append(row)
    return pd.DataFrame(rows)


def _canon_mu(mu):
    """'0.01', '1e-2', '1E-02' -> '1e-2' (the paper table's keys)."""
    try:
        v = float(mu)
    except (TypeError, ValueError):
        return mu
    for k in paper.MU_TABLE:
        if abs(float(k) - v) <= 1e-12 * v:
            return k
    return mu


RBG_STEPS = (("Steps 1+2", "Steps 1+2 (rational elements)", ["ms_step1", "ms_step2"]),
             ("Steps 3+4", "Steps 3+4 (linear elements)", ["ms_step3", "ms_step4", "ms_step5"]))


def rbg_timing(df):
    """RBG Sec. 5 timing table: mean seconds per instance of 'steps 1+2'
    (ms.step1 + ms.step2) and 'steps 3+4' (ms.step3 + ms.step4 + ms.step5) per
    ABCD dataset and variant over successful runs, the paper's numbers
    (paper.RBG_TIMING) beside, and the speed-up paper / ours."""
    d = df[df.outcome == "success"]
    d = d[d.dataset.map(paper_dataset).notna()] if len(d) else d
    variants = _variants(d)
    ours, rows = {}, []
    for label, pk, cols in RBG_STEPS:
        for v in variants:
            row = {"": label, "source": f"ours, {v}"}
            for k in "ABCD":
                x = d[(d.variant == v) & (d.dataset.map(paper_dataset) == k)]
                row[k] = float(x[cols].sum(axis=1, min_count=len(cols)).mean() / 1e3) if len(x) else float("nan")
            ours[(label, v)] = row
            rows.append(row)
        rows.append({"": label, "source": "paper (rational ABCD, laptop)", **paper.RBG_TIMING[pk]})
    for label, pk, _ in RBG_STEPS:
        for v in variants:
            row = {"": label, "source": f"speed-up paper / ours, {v}"}
            for k in "ABCD":
                o = ours[(label, v)][k]
                row[k] = paper.RBG_TIMING[pk][k] / o if o == o and o > 0 else float("nan")
            rows.append(row)
    return pd.DataFrame(rows, columns=["", "source", "A", "B", "C", "D"])


def _weighted_mean(values, weights):
    v = pd.to_numeric(values, errors="coerce")
    w = pd.to_numeric(weights, errors="coerce")
    ok = v.notna() & w.notna() & (w > 0)
    return float((v[ok] * w[ok]).sum() / w[ok].sum()) if ok.any() else float("nan")


CC_COLUMNS = ["dataset", "construction", "used", "backend", "o-point", "mu", "runs", "success %", "certified %",
              "elements", "bisections (1)", "bisections (2)", "h/w max", "h/w mean", "min scaled Jacobian",
              "MIPS mean", "ms step1", "ms step2", "ms step3", "ms step4", "ms step5"]


def construction_comparison(df):
    """RBG Sec. 3.3 vs. App. A: per dataset x construction x backend (x o-point,
    mu). Over all runs: success % and certified % (certified or
    certified_rounded). Over successful runs: mean elements and bisections of
    steps 1 and 2; element height/width of the curved elements (max; mean
    weighted by curved elements); the minimum scaled Jacobian; the mean MIPS
    distortion (verify e_conf mean, weighted by elements); mean ms per step."""
    rows = []
    if not len(df):
        return pd.DataFrame(rows, columns=CC_COLUMNS)
    order = {ds: i for i, ds in enumerate(dict.fromkeys(df.dataset.dropna()))}
    groups = sorted(df.groupby(["dataset", "variant", "mu"], sort=False).groups.keys(),
                    key=lambda g: (order.get(g[0], 0), variant_sort_key(g[1]), mu_sort_key(g[2])))
    for ds, v, mu in groups:
        x = df[(df.dataset == ds) & (df.variant == v) & (df.mu == mu)]
        ok = x[x.outcome == "success"]
        c, b, o = split_variant(v)
        cert = int(x.verdict.isin(["certified", "certified_rounded"]).sum())
        used = ", ".join(sorted(set(ok.construction_used.dropna()))) or "–"
        row = {"dataset": ds, "construction": c, "used": used, "backend": b, "o-point": o, "mu": mu, "runs": len(x),
               "success %": 100.0 * len(ok) / len(x), "certified %": 100.0 * cert / len(x)}
        row["elements"] = ok.elements.mean() if len(ok) else float("nan")
        row["bisections (1)"] = ok.bisections_step1.mean() if len(ok) else float("nan")
        row["bisections (2)"] = ok.bisections_step2.mean() if len(ok) else float("nan")
        row["h/w max"] = ok.hw_max.max() if len(ok) else float("nan")
        row["h/w mean"] = _weighted_mean(ok.hw_mean, ok.hw_count)
        row["min scaled Jacobian"] = ok.sj_min.min() if len(ok) else float("nan")
        row["MIPS mean"] = _weighted_mean(ok.econf_mean, ok.elements)
        for k in range(1, 6):
            row[f"ms step{k}"] = ok[f"ms_step{k}"].mean() if len(ok) else float("nan")
        rows.append(row)
    return pd.DataFrame(rows, columns=CC_COLUMNS)


def construction_claim(df):
    """Lines stating, from the data, whether the App. A constructions give less
    tall elements and fewer bisections than rbg (RBG App. A). Compared on the
    runs successful under both rbg and the App. A construction with the same
    dataset, instance, backend, o-point and mu: height/width mean of the curved
    elements (weighted by curved elements) and the total bisections of steps 1+2.
    The first line is the verdict."""
    ok = df[df.outcome == "success"] if len(df) else df
    if len(ok):
        ok = ok.assign(_c=ok.variant.map(lambda v: split_variant(v)[0]),
                       _rest=ok.variant.map(lambda v: "/".join(split_variant(v)[1:])),
                       _bis=ok.bisections_step1 + ok.bisections_step2)
    details, yes, no = [], [], []
    on = ["dataset", "instance", "_rest", "mu"]
    base = ok[ok._c == "rbg"] if len(ok) else ok
    for c in APPENDIX_A:
        alt = ok[ok._c == c] if len(ok) else ok
        if not len(alt) or not len(base):
            continue
        p = base[on + ["hw_mean", "hw_count", "_bis"]].merge(alt[on + ["hw_mean", "hw_count", "_bis"]], on=on,
                                                             suffixes=("_rbg", "_alt"))
        if not len(p):
            continue
        h_rbg, h_alt = _weighted_mean(p.hw_mean_rbg, p.hw_count_rbg), _weighted_mean(p.hw_mean_alt, p.hw_count_alt)
        b_rbg, b_alt = int(p._bis_rbg.sum()), int(p._bis_alt.sum())
        taller = "less tall" if h_alt < h_rbg else ("as tall" if h_alt == h_rbg else "taller")
        fewer = "fewer" if b_alt < b_rbg else ("as many" if b_alt == b_rbg else "more")
        details.append(f"{c} vs rbg over {len(p)} run{'s' if len(p) != 1 else ''} successful under both: element height/width mean "
                       f"{h_alt:.3g} vs {h_rbg:.3g} ({taller}), bisections of steps 1+2 {b_alt} vs {b_rbg} ({fewer}).")
        (yes if (taller == "less tall" and fewer == "fewer") else no).append(c)
    if not yes and not no:
        return ["Claim of RBG App. A (rbg-conepair and rbg-visibility give less tall elements and fewer bisections "
                "than rbg): not testable on these results (no instance meshed successfully by both rbg and an "
                "App. A construction)."]
    verdict = "Claim of RBG App. A (less tall elements and fewer bisections than rbg): "
    parts = []
    if yes:
        parts.append("supported by the data for " + ", ".join(yes))
    if no:
        parts.append("not supported for " + ", ".join(no))
    return [verdict + "; ".join(parts) + "."] + details


def log_hist(df, variant=None):
    """Aggregated Fig. 21 histogram of one variant (all when None):
    (bin edges in log10, counts, nonpositive, below)."""
    counts, lo, per, nonpos, below = None, None, None, 0, 0
    d = df if variant is None else df[df.variant == variant]
    for h in d.sj_hist.dropna():
        c = np.asarray(h["counts"], float)
        if counts is None:
            counts, lo, per = c.copy(), h["lo"], h["per_decade"]
        elif len(c) == len(counts):
            counts += c
        nonpos += h.get("nonpositive", 0)
        below += h.get("below", 0)
    if counts is None:
        return None
    edges = lo + np.arange(len(counts) + 1) / per
    return edges, counts, nonpos, below
