"""The papers' tables computed from a runs DataFrame (results_io.load), each
with the published numbers beside ours (paper.py). Every function accepts an
empty frame and returns an empty or placeholder table rather than failing."""
import numpy as np
import pandas as pd

import paper
from results_io import paper_dataset

BACKENDS = ["exact", "float"]


def _backends(df):
    seen = list(dict.fromkeys(df["backend"].dropna()))
    return [b for b in BACKENDS if b in seen] + [b for b in seen if b not in BACKENDS]


def mu_sort_key(mu):
    try:
        return -float(mu)
    except (TypeError, ValueError):
        return 0.0


def summary(df):
    """Per backend: runs, success, failures by kind, certified, verified share.
    "certified (rounded)": float meshes certified with rounded conformance (curve
    edges are the nearest doubles of the input curve pieces, not the pieces)."""
    rows = []
    for b in _backends(df):
        d = df[df.backend == b]
        ok = d[d.outcome == "success"]
        cert = int((d.verdict == "certified").sum())
        cert_r = int((d.verdict == "certified_rounded").sum())
        kinds = d[d.outcome != "success"].failure_kind.fillna("?").value_counts()
        rows.append({"backend": b, "runs": len(d), "success": len(ok), "failure": len(d) - len(ok),
                     "failure kinds": ", ".join(f"{k} {v}" for k, v in kinds.items()) or "–",
                     "certified": cert,
                     "certified (rounded)": cert_r,
                     "certified / success": f"{100.0 * cert / len(ok):.1f}%" if len(ok) else "–",
                     "certified / runs": f"{100.0 * cert / len(d):.1f}%" if len(d) else "–"})
    return pd.DataFrame(rows)


def table1(df):
    """BG Table 1: failure / success / total (and certified) per dataset x backend,
    ours next to the paper's where the dataset is one of A-D."""
    rows = []
    datasets = list(dict.fromkeys(df["dataset"].dropna()))
    for b in _backends(df):
        for meas in ("Failure", "Success", "Total", "Certified", "Certified (rounded)"):
            row = {"backend": b, "": meas}
            for ds in datasets:
                d = df[(df.backend == b) & (df.dataset == ds)]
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
                pub = paper.TABLE1.get(b, {}).get(pd_) if pd_ else None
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
    """BG Table 2: failures by step per backend. With clipart_only, only datasets
    whose name contains 'clipart'; returns (table, have_clipart)."""
    d = df[df.dataset.fillna("").str.lower().str.contains("clipart")] if clipart_only else df
    have = len(d) > 0
    labels = ["Input", "Step (1) failure", "Step (2) failure", "Step (3) failure", "Step (4) failure",
              "Step (5) failure", "Crash / timeout / OOM", "Success", "Total"]
    rows = []
    for lab in labels:
        row = {"": lab}
        for b in BACKENDS:
            x = d[d.backend == b]
            if lab == "Success":
                v = int((x.outcome == "success").sum())
            elif lab == "Total":
                v = len(x)
            elif lab == "Input":
                v = int(((x.outcome != "success") & (x.failed_step_number == 0)).sum())
            elif lab.startswith("Step"):
                v = int(((x.outcome != "success") & (x.failed_step_number == int(lab[6]))).sum())
            else:
                v = int(((x.outcome != "success") & x.failure_kind.isin(["crash", "timeout", "oom", "internal"])).sum())
            row[(b, "ours")] = v if have else "–"
            row[(b, "paper")] = paper.TABLE2[b].get(lab, "–") if clipart_only else "–"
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
    """BG Table 3: mean ms per step by size bucket x backend over successful
    runs, with the paper's numbers; also the per-bucket run counts."""
    d = df[df.outcome == "success"].copy()
    d["bucket"] = d.input_curves.map(size_bucket)
    rows = {r: {} for r in paper.TABLE3_ROWS + ["(runs)", "(input checks)", "(verify)"]}
    for b in BACKENDS:
        for k in paper.TABLE3_BUCKETS:
            x = d[(d.backend == b) & (d.bucket == k)]
            ours = _step_means(x) if len(x) else [float("nan")] * 5
            for r, v, pv in zip(paper.TABLE3_ROWS, ours, paper.TABLE3[b][k]):
                rows[r][(b, f"~{k}", "ours")] = v
                rows[r][(b, f"~{k}", "paper")] = pv
            rows["(runs)"][(b, f"~{k}", "ours")] = len(x)
            rows["(runs)"][(b, f"~{k}", "paper")] = "hundreds"
            rows["(input checks)"][(b, f"~{k}", "ours")] = x.ms_input_checks.mean() if len(x) else float("nan")
            rows["(input checks)"][(b, f"~{k}", "paper")] = "–"
            rows["(verify)"][(b, f"~{k}", "ours")] = x.ms_verify.mean() if len(x) else float("nan")
            rows["(verify)"][(b, f"~{k}", "paper")] = "–"
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.columns = pd.MultiIndex.from_tuples(out.columns)
    out.index.name = "ms"
    return out


def timing_by_dataset(df):
    """Mean ms per step for each dataset x backend (successful runs)."""
    d = df[df.outcome == "success"]
    rows = []
    for (ds, b), x in d.groupby(["dataset", "backend"], sort=False):
        s = _step_means(x)
        rows.append({"dataset": ds, "backend": b, "runs": len(x), "curves (mean)": x.input_curves.mean(),
                     "step (1)": s[0], "step (2)": s[1], "step (3)": s[2], "steps (4)+(5)": s[3], "total": s[4],
                     "verify": x.ms_verify.mean(), "elements (mean)": x.elements.mean()})
    return pd.DataFrame(rows)


def mu_table(df):
    """BG Sec. 5.6: total elements and % degenerate in double, per mu (and
    backend), over successful runs; the paper's row beside."""
    d = df[df.outcome == "success"]
    mus = sorted(set(df.mu.dropna()) | set(paper.MU_TABLE), key=mu_sort_key)
    rows = []
    for b in _backends(df):
        x = d[d.backend == b]
        for label in ("instances", "total elements", "degenerate in double"):
            row = {"backend": b, "": label}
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
        row = {"backend": "paper (clipart, 1000 inputs)", "": label}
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


def rbg_timing(df):
    """RBG Sec. 5 table shape: mean seconds of 'steps 1+2' (our steps 1, 2 and 4:
    curves and curved elements) and 'steps 3+4' (our steps 3 and 5: triangulation
    and straight elements) per ABCD dataset and backend."""
    d = df[df.outcome == "success"]
    rows = []
    for label, cols in (("Steps 1+2 (curved elements)", ["ms_step1", "ms_step2", "ms_step4"]),
                        ("Steps 3+4 (linear elements)", ["ms_step3", "ms_step5"])):
        for b in _backends(df):
            row = {"": label, "source": f"ours, {b} (polynomial)"}
            for k in "ABCD":
                x = d[(d.backend == b) & (d.dataset.map(paper_dataset) == k)]
                row[k] = float(x[cols].sum(axis=1).mean() / 1e3) if len(x) else float("nan")
            rows.append(row)
        pk = "Steps 1+2 (rational elements)" if "1+2" in label else "Steps 3+4 (linear elements)"
        rows.append({"": label, "source": "paper (rational, laptop)", **paper.RBG_TIMING[pk]})
    return pd.DataFrame(rows)


def log_hist(df, backend=None):
    """Aggregated Fig. 21 histogram: (bin edges in log10, counts, nonpositive, below)."""
    counts, lo, per, nonpos, below = None, None, None, 0, 0
    d = df if backend is None else df[df.backend == backend]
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
