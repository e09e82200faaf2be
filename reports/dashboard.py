"""bguard dashboard (issue 14): a static site (HTML + PNG plots, no server, no
script) from a run history (reports/history_db.py):

    bguard dashboard --db HISTORY.sqlite --out SITE/ [--baseline COMMIT]
                     [--threshold PCT] [--fail-on-regression PCT]

* trends over commits, per dataset x variant x mu: success %, certified %,
  median ms per stage, median elements, minimum scaled Jacobian;
* regressions since the previous night and since --baseline, with the noise
  rule below; every new failure and every lost certification is flagged.

Points and repeats. A point is a commit; its results sets (nights, CI runs, or
repeated runs of the same commit) are its repeats. The points are ordered by
the date of their first results set; "now" is the commit of the newest results
set, "the previous night" the point before it.

Noise rule (stated on the site):
  * outcomes are deterministic: an instance (a run key: dataset, instance,
    variant, mu) that fails now and did not fail at the reference (or was not
    run there) is a NEW FAILURE; one certified at the reference and run
    successfully but not certified now is a LOST CERTIFICATION. Both are always
    flagged, whatever the threshold;
  * timings are noisy: per instance the median over the repeats of a point;
    r_i = ln((now_i + 0.05 ms) / (ref_i + 0.05 ms)) over the instances
    successful at both; the change is exp(median r_i). The run-to-run spread
    sigma is 1.4826 x median |d| over the same statistic d computed between
    consecutive points before now and between consecutive repeats of a commit
    (robust: a past real change does not widen it); s_e = 1.2533 x 1.4826 x
    MAD(r_i) / sqrt(n) is the standard error of the median over n >= 3
    instances. A stage is a REGRESSION when the change exceeds the threshold
    (--threshold, default 10 %) AND ln(change) > 3 max(sigma, s_e); "faster"
    mirrors it. Without any spread estimate (no history, fewer than 3
    instances) the change must exceed twice the threshold;
  * elements and the minimum scaled Jacobian are deterministic: any change over
    the instances successful at both is shown ("changed", "lower"), not gated.

Exit codes: 0 ok (or gate not exceeded), 1 --fail-on-regression exceeded (a new
failure, a lost certification, or a flagged stage slower by more than PCT %,
since the previous night or since the baseline), 2 usage (including a
--baseline that names no commit of the history, or more than one), 3 invalid
input (not a bguard history, a newer schema), 5 I/O (history missing, SITE
not writable or not a dashboard directory), 6 internal error.
"""
import argparse
import html
import json
import math
import os
import shutil
import sys
import tempfile
import traceback
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import history_db  # noqa: E402

STAGES = [("ms_input_checks", "input checks"), ("ms_step1", "step (1)"), ("ms_step2", "step (2)"),
          ("ms_step3", "step (3)"), ("ms_step4", "step (4)"), ("ms_step5", "step (5)"), ("ms_verify", "verify"),
          ("ms_total", "total")]
STAGE_COLS = [c for c, _ in STAGES]
FLOOR_MS = 0.05       # ms added to both sides of a ratio: sub-0.1 ms stages are timer noise
SPREAD_K = 3.0        # a flagged change lies beyond 3 spreads
MAD_TO_SD = 1.4826    # a normal distribution's SD per unit of median absolute deviation
MEDIAN_SE = 1.2533    # SE of a normal sample's median over that of its mean (sqrt(pi/2))
CERTIFIED = ("certified", "certified_rounded")
MARKER = ".bguard-dashboard"

RULE = ("Noise rule. Outcomes are deterministic: an instance that fails now and did not fail at the reference "
        "(or was not run there) is a NEW FAILURE, one certified at the reference and run successfully but not "
        "certified now is a LOST CERTIFICATION; both are always flagged. Timings are noisy: per instance the "
        "median over the repeats (results sets) of a commit, r_i = ln((now_i + 0.05 ms)/(ref_i + 0.05 ms)) over "
        "the instances successful at both, change = exp(median r_i). Run-to-run spread sigma = 1.4826 x median "
        "|d| over the same statistic between consecutive earlier commits and between repeats of a commit; "
        "s_e = 1.2533 x 1.4826 x MAD(r_i)/sqrt(n) (n >= 3). REGRESSION when the change exceeds the threshold "
        "and ln(change) > 3 max(sigma, s_e) ('faster' mirrored); with no spread estimate the change must exceed "
        "twice the threshold. Elements and the minimum scaled Jacobian are deterministic: changes are shown, "
        "not gated.")


def _nanmedian(a, axis=None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmedian(a, axis=axis)


def _nanmin(a, axis=None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmin(a, axis=axis)


# --------------------------------------------------------------------- history

class Group:
    """The runs of one dataset x variant x mu as arrays over its instances
    (keys) x points (commits) and keys x results sets, medians over repeats."""

    def __init__(self, name, df, points, sets):
        self.dataset, self.variant, self.mu = name
        self.keys = sorted(df.key.unique())
        kidx = {k: i for i, k in enumerate(self.keys)}
        pidx = {c: i for i, c in enumerate(points)}
        sidx = {s: i for i, s in enumerate(sets.set_id)}
        nk, npt, ns = len(self.keys), len(points), len(sets)
        df = df.assign(k_=df.key.map(kidx), p_=df.git_commit.map(pidx), s_=df.set_id.map(sidx),
                       ok_=df.outcome == "success", cert_=df.verdict.isin(CERTIFIED))
        g = df.groupby(["k_", "p_"])
        cnt = g.size()
        fails = g["ok_"].apply(lambda s: int((~s).sum()))
        certs = g["cert_"].sum()
        self.n = np.zeros((nk, npt), int)         # rows (repeats) per instance and point
        self.fail = np.zeros((nk, npt), int)      # of which failed
        self.cert = np.zeros((nk, npt), int)      # of which certified
        for (k, p), v in cnt.items():
            self.n[k, p] = v
        for (k, p), v in fails.items():
            self.fail[k, p] = v
        for (k, p), v in certs.items():
            self.cert[k, p] = v
        ok = df[df.ok_]
        cols = STAGE_COLS + ["elements", "sj_min"]
        self.med = {c: np.full((nk, npt), np.nan) for c in cols}  # over the successful repeats
        self.by_set = {c: np.full((nk, ns), np.nan) for c in STAGE_COLS}
        if len(ok):
            gm = ok.groupby(["k_", "p_"])
            agg = gm[STAGE_COLS + ["elements"]].median()
            agg["sj_min"] = gm.sj_min.min()
            kk, pp = agg.index.get_level_values(0).to_numpy(), agg.index.get_level_values(1).to_numpy()
            for c in cols:
                self.med[c][kk, pp] = agg[c].to_numpy(float)
            ks, ss = ok.k_.to_numpy(), ok.s_.to_numpy()
            for c in STAGE_COLS:
                self.by_set[c][ks, ss] = ok[c].to_numpy(float)
        # Failure detail of the newest failing row per instance and point.
        last = df[~df.ok_].sort_values("date").groupby(["k_", "p_"]).tail(1)
        self.fail_text = {(int(r.k_), int(r.p_)): _fail_text(r) for r in last.itertuples()}
        self.verdict_text = {}
        for r in df[df.ok_ & ~df.cert_].sort_values("date").groupby(["k_", "p_"]).tail(1).itertuples():
            self.verdict_text[(int(r.k_), int(r.p_))] = str(r.verdict)
        self.set_point = sets.git_commit.map(pidx).to_numpy()

    @property
    def label(self):
        return f"{self.dataset} | {self.variant} | mu {self.mu}"

    @property
    def slug(self):
        return "".join(ch if ch.isalnum() else "_" for ch in f"{self.dataset}_{self.variant}_mu{self.mu}")

    def present(self, p):
        return self.n[:, p] > 0

    def trend(self):
        """Per point: runs, success %, certified %, median ms per stage, median
        elements, min scaled Jacobian (NaN where the group did not run)."""
        runs = self.n.sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            succ = np.where(runs > 0, 100.0 * (runs - self.fail.sum(axis=0)) / runs, np.nan)
            cert = np.where(runs > 0, 100.0 * self.cert.sum(axis=0) / runs, np.nan)
        out = {"runs": runs, "success_pct": succ, "certified_pct": cert}
        for c in STAGE_COLS + ["elements"]:
            out[c] = _nanmedian(self.med[c], axis=0) if len(self.keys) else np.full(self.n.shape[1], np.nan)
        out["sj_min"] = _nanmin(self.med["sj_min"], axis=0) if len(self.keys) else np.full(self.n.shape[1], np.nan)
        return out


def _fail_text(r):
    kind = r.failure_kind if isinstance(r.failure_kind, str) else "failure"
    step = f", step {r.failed_step}" if isinstance(r.failed_step, str) and r.failed_step else ""
    reason = f": {r.reason}" if isinstance(r.reason, str) and r.reason else ""
    return f"{kind}{step}{reason}"


class History:
    def __init__(self, runs, sets):
        self.sets = sets.sort_values(["date", "set_id"]).reset_index(drop=True)
        self.points = list(dict.fromkeys(self.sets.git_commit))
        first = self.sets.groupby("git_commit").date.min()
        self.point_date = [first[c] for c in self.points]
        self.repeats = [int((self.sets.git_commit == c).sum()) for c in self.points]
        self.runs = runs
        self.groups = []
        if len(runs):
            for name, d in runs.groupby(["dataset", "variant", "mu"], sort=True):
                self.groups.append(Group(name, d, self.points, self.sets))

    def find_commit(self, prefix):
        hits = [i for i, c in enumerate(self.points) if c.startswith(prefix) or prefix.startswith(c)]
        return hits


def load(db):
    con = history_db.open_history(db, write=False)
    try:
        runs = pd.read_sql("SELECT * FROM runs_view", con)
        sets = pd.read_sql("SELECT set_id, git_commit, date, host, cpu, shards FROM result_sets", con)
    except Exception as e:  # pandas wraps sqlite3 errors
        raise history_db.HistoryError(history_db.EXIT_INPUT, f"{db}: cannot read the history ({e})")
    finally:
        con.close()
    for c in STAGE_COLS + ["elements", "sj_min"]:
        runs[c] = pd.to_numeric(runs[c], errors="coerce")
    return History(runs, sets)


# ----------------------------------------------------------------- comparisons

def _log_ratio(ref, now):
    """Per-instance r = ln((now + f) / (ref + f)); NaN where either is missing."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.log((now + FLOOR_MS) / (ref + FLOOR_MS))


def _median_change(ref, now):
    """(median r, MAD of r, n) over the paired instances, along axis 0."""
    r = _log_ratio(ref, now)
    n = np.isfinite(r).sum(axis=0)
    m = _nanmedian(r, axis=0)
    mad = _nanmedian(np.abs(r - m), axis=0)
    return m, mad, n


def spread_samples(g, col, new_p):
    """The change statistic between consecutive points before new_p and between
    consecutive repeats of every commit up to new_p: what run-to-run noise
    (plus the odd real change, which the median absolute value shrugs off)
    looks like in this group."""
    out = []
    P = g.med[col]
    if new_p >= 2:
        m, _, n = _median_change(P[:, :new_p - 1], P[:, 1:new_p])
        out += [float(x) for x, k in zip(np.atleast_1d(m), np.atleast_1d(n)) if k > 0]
    S = g.by_set[col]
    for p in range(new_p + 1):
        cols = np.nonzero(g.set_point == p)[0]
        for a, b in zip(cols[:-1], cols[1:]):
            m, _, n = _median_change(S[:, a], S[:, b])
            if n > 0:
                out.append(float(m))
    return out


def compare(h, ref_p, new_p, threshold_pct):
    """(metric rows, instance rows) of every group between points ref_p and new_p."""
    thr = math.log1p(threshold_pct / 100.0)
    metrics, instances = [], []
    for g in h.groups:
        if not g.present(new_p).any() and not g.present(ref_p).any():
            continue
        head = {"dataset": g.dataset, "variant": g.variant, "mu": g.mu}
        in_ref, in_now = g.present(ref_p), g.present(new_p)
        failed_ref, failed_now = g.fail[:, ref_p] > 0, g.fail[:, new_p] > 0
        cert_ref = in_ref & (g.cert[:, ref_p] == g.n[:, ref_p])
        cert_now = in_now & (g.cert[:, new_p] == g.n[:, new_p])
        new_fail = in_now & failed_now & ~(in_ref & failed_ref)
        fixed = in_now & ~failed_now & in_ref & failed_ref
        lost = in_now & ~failed_now & cert_ref & ~cert_now
        for i in np.nonzero(new_fail)[0]:
            was = "not run" if not in_ref[i] else ("success, certified" if cert_ref[i] else "success")
            instances.append({**head, "key": g.keys[i], "flag": "NEW FAILURE", "reference": was,
                              "now": g.fail_text.get((i, new_p), "failure")})
        for i in np.nonzero(lost)[0]:
            instances.append({**head, "key": g.keys[i], "flag": "LOST CERTIFICATION", "reference": "certified",
                              "now": g.verdict_text.get((i, new_p), "not certified")})
        for i in np.nonzero(fixed)[0]:
            instances.append({**head, "key": g.keys[i], "flag": "fixed", "reference":
                              g.fail_text.get((i, ref_p), "failure"), "now": "success"})
        t = g.trend()
        for name, col, bad in (("success %", "success_pct", int(new_fail.sum())),
                               ("certified %", "certified_pct", int((cert_ref & ~cert_now & in_now).sum()))):
            a, b = float(t[col][ref_p]), float(t[col][new_p])
            flag = "REGRESSION" if bad else ("improved" if b > a else "")
            metrics.append({**head, "metric": name, "reference": a, "now": b, "change": _pp(a, b),
                            "spread": "deterministic", "flag": flag, "n": int(in_now.sum())})
        for col, label in STAGES:
            P = g.med[col]
            m, mad, n = _median_change(P[:, ref_p], P[:, new_p])
            m, mad, n = float(m), float(mad), int(n)
            if n == 0:
                continue
            samples = spread_samples(g, col, new_p)
            sigma = MAD_TO_SD * float(np.median(np.abs(samples))) if samples else None
            se = MEDIAN_SE * MAD_TO_SD * mad / math.sqrt(n) if n >= 3 else None
            band = SPREAD_K * max(sigma or 0.0, se or 0.0) if (sigma is not None or se is not None) \
                else math.log1p(2 * threshold_pct / 100.0)
            flag = ""
            if m > thr and m > band:
                flag = "REGRESSION"
            elif m < -thr and -m > band:
                flag = "faster"
            paired = np.isfinite(_log_ratio(P[:, ref_p], P[:, new_p]))
            metrics.append({**head, "metric": label + " ms (median)", "reference": float(np.median(P[paired, ref_p])),
                            "now": float(np.median(P[paired, new_p])), "change": _pct(math.exp(m)),
                            "spread": (f"±{100 * math.expm1(band):.1f}%" if (sigma is not None or se is not None)
                                       else f"none (needs >{2 * threshold_pct:g}%)"),
                            "flag": flag, "n": n, "ratio": math.exp(m)})
        both = (g.fail[:, ref_p] == 0) & (g.fail[:, new_p] == 0) & in_ref & in_now
        if both.any():
            ea, eb = float(np.nansum(g.med["elements"][both, ref_p])), float(np.nansum(g.med["elements"][both, new_p]))
            metrics.append({**head, "metric": "elements (sum, paired)", "reference": ea, "now": eb,
                            "change": _pct(eb / ea) if ea else "", "spread": "deterministic",
                            "flag": "changed" if ea != eb else "", "n": int(both.sum())})
            sa, sb = float(_nanmin(g.med["sj_min"][both, ref_p])), float(_nanmin(g.med["sj_min"][both, new_p]))
            if math.isfinite(sa) and math.isfinite(sb):
                metrics.append({**head, "metric": "min scaled Jacobian (paired)", "reference": sa, "now": sb,
                                "change": _pct(sb / sa) if sa else "", "spread": "deterministic",
                                "flag": "lower" if sb < sa else ("changed" if sb != sa else ""), "n": int(both.sum())})
    return metrics, instances


def _pct(ratio):
    return f"{100 * (ratio - 1):+.1f}%"


def _pp(a, b):
    if not (math.isfinite(a) and math.isfinite(b)):
        return ""
    return f"{b - a:+.1f} pp"


def gate(comparisons, pct):
    """Reasons the --fail-on-regression PCT gate fails (empty: passes)."""
    reasons = []
    for title, (metrics, instances) in comparisons:
        for r in instances:
            if r["flag"] in ("NEW FAILURE", "LOST CERTIFICATION"):
                reasons.append(f"{title}: {r['flag']} {r['key']} ({r['now']})")
        for r in metrics:
            if r["flag"] == "REGRESSION" and "ratio" in r and 100 * (r["ratio"] - 1) > pct:
                reasons.append(f"{title}: {r['dataset']} {r['variant']} mu {r['mu']} {r['metric']} {r['change']} "
                               f"(spread {r['spread']})")
    return reasons


# ------------------------------------------------------------------------ site

def _fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        if v != v:
            return "–"
        if v == 0:
            return "0"
        if abs(v) >= 1e5 or abs(v) < 1e-3:
            return f"{v:.3g}"
        return f"{v:.4g}"
    return str(v)


def _table(rows, cols, caption):
    e = html.escape
    if not rows:
        return f"<p><i>{e(caption)}</i>: none.</p>"
    out = [f"<table><caption>{e(caption)}</caption><tr>" + "".join(f"<th>{e(c)}</th>" for c in cols) + "</tr>"]
    for r in rows:
        cls = {"REGRESSION": "bad", "NEW FAILURE": "bad", "LOST CERTIFICATION": "bad", "faster": "good",
               "improved": "good", "fixed": "good"}.get(r.get("flag", ""), "")
        out.append(f"<tr class='{cls}'>" + "".join(f"<td>{e(_fmt(r.get(c)))}</td>" for c in cols) + "</tr>")
    return "".join(out) + "</table>"


def _md_table(rows, cols):
    if not rows:
        return "(none)\n"
    out = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        out.append("| " + " | ".join(_fmt(r.get(c)).replace("|", "\\|") for c in cols) + " |")
    return "\n".join(out) + "\n"


METRIC_COLS = ["dataset", "variant", "mu", "metric", "reference", "now", "change", "spread", "n", "flag"]
INSTANCE_COLS = ["key", "flag", "reference", "now"]


def plot_group(h, g, path):
    t = g.trend()
    x = np.arange(len(h.points))
    labels = [f"{c[:8]}\n{d[5:10]}" for c, d in zip(h.points, h.point_date)]
    fig, axs = plt.subplots(2, 2, figsize=(11, 6.5))
    ax = axs[0, 0]
    ax.plot(x, t["success_pct"], "o-", label="success %")
    ax.plot(x, t["certified_pct"], "s--", label="certified %")
    ax.set_ylim(-5, 105)
    ax.set_title("success and certified %")
    ax.legend(fontsize=8)
    ax = axs[0, 1]
    any_ms = False
    for col, label in STAGES:
        y = t[col]
        if np.isfinite(y).any() and np.nanmax(y) > 0:
            ax.plot(x, y, "o-", label=label, lw=2 if col == "ms_total" else 1, ms=3)
            any_ms = True
    if any_ms:
        ax.set_yscale("log")
        ax.legend(fontsize=7, ncol=2, loc="best")
    ax.set_title("median ms per stage (successful runs)")
    ax = axs[1, 0]
    ax.plot(x, t["elements"], "o-")
    ax.set_title("median elements per run")
    ax = axs[1, 1]
    y = t["sj_min"]
    ax.plot(x, y, "o-")
    if np.isfinite(y).any() and np.nanmin(y) > 0:
        ax.set_yscale("log")
    ax.set_title("min scaled Jacobian")
    step = max(1, len(x) // 12)
    for a in axs.flat:
        a.set_xticks(x[::step])
        a.set_xticklabels(labels[::step], fontsize=7)
        a.set_xlim(-0.5, len(x) - 0.5)
        a.grid(alpha=0.3)
    fig.suptitle(g.label)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


CSS = ("body{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;color:#222}"
       "table{border-collapse:collapse;margin:.5em 0 1.5em;font-size:13px}"
       "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eef}"
       "td:first-child,th:first-child{text-align:left}caption{caption-side:top;text-align:left;font-style:italic;"
       "padding:4px 0}tr.bad td{background:#fde0e0}tr.good td{background:#e4f6e4}.note{background:#fff8e0;"
       "border-left:4px solid #e0b000;padding:6px 10px}img{max-width:100%}pre{background:#f4f4f4;padding:8px}"
       ".gate-fail{color:#b00;font-weight:bold}.gate-pass{color:#070;font-weight:bold}")


def build(h, out_dir, baseline, threshold_pct, fail_pct, db):
    """Writes the site into out_dir (an empty directory); returns (summary lines, gate reasons or None)."""
    e = html.escape
    img = os.path.join(out_dir, "img")
    os.makedirs(img)
    body, md, lines, comparisons = [], ["# bguard dashboard", ""], [], []
    new_p = len(h.points) - 1
    sections = []
    if new_p >= 1:
        sections.append((f"since the previous night ({h.points[new_p - 1]} -> {h.points[new_p]})", new_p - 1))
    if baseline is not None and baseline != new_p:
        sections.append((f"since the baseline ({h.points[baseline]} -> {h.points[new_p]})", baseline))
    for title, ref_p in sections:
        comparisons.append((title, compare(h, ref_p, new_p, threshold_pct)))
    reasons = gate(comparisons, fail_pct) if fail_pct is not None else None

    body.append(f"<h1>bguard dashboard</h1><p>History: {e(db)}: {len(h.sets)} results sets, {len(h.points)} commits, "
                f"{len(h.runs)} runs, {len(h.groups)} dataset x variant x mu groups.</p>")
    if len(h.sets):
        last = h.sets.iloc[-1]
        body.append(f"<pre>now: commit {e(str(last.git_commit))}, {e(str(last.date))}, host {e(str(last.host))}, "
                    f"cpu {e(str(last.cpu))}, {int(last.shards)} shard(s)</pre>")
    if reasons is not None:
        cls, txt = ("gate-fail", f"FAILED ({len(reasons)} reasons)") if reasons else ("gate-pass", "passed")
        body.append(f"<p class='{cls}'>--fail-on-regression {fail_pct:g}%: {txt}</p>")
        if reasons:
            body.append("<ul>" + "".join(f"<li>{e(r)}</li>" for r in reasons) + "</ul>")
    body.append(f"<p class='note'>{e(RULE)} Threshold: {threshold_pct:g} %.</p>")
    md += [RULE, ""]
    if not len(h.runs):
        body.append("<p>The history holds no runs yet (<code>bguard history add RESULTS_DIR --db ...</code>).</p>")
        lines.append("empty history: nothing to show")
    elif new_p == 0:
        body.append("<p>One commit only: nothing to compare yet; the trends start here.</p>")
        lines.append(f"one commit ({h.points[0]}): nothing to compare")
    if baseline is None and len(h.points):
        body.append("<p>No --baseline given: only the comparison with the previous night.</p>")
    elif baseline == new_p:
        body.append(f"<p>The baseline {e(h.points[baseline])} is the newest commit: nothing to compare.</p>")
    report = {"threshold_pct": threshold_pct, "points": h.points, "comparisons": []}
    for title, (metrics, instances) in comparisons:
        flagged = [r for r in metrics if r["flag"]]
        body.append(f"<h2>Regressions {e(title)}</h2>")
        body.append(_table(instances, INSTANCE_COLS, "new failures, lost certifications (always flagged), fixed"))
        body.append(_table(flagged, METRIC_COLS, "flagged metrics"))
        body.append("<details><summary>all metrics</summary>" + _table(metrics, METRIC_COLS, "all metrics")
                    + "</details>")
        md += [f"## Regressions {title}", "", _md_table(instances, INSTANCE_COLS), _md_table(flagged, METRIC_COLS)]
        nreg = sum(r["flag"] == "REGRESSION" for r in metrics if "ratio" in r)
        nnew = sum(r["flag"] == "NEW FAILURE" for r in instances)
        nlost = sum(r["flag"] == "LOST CERTIFICATION" for r in instances)
        lines.append(f"{title}: {nreg} timing regressions, {nnew} new failures, {nlost} lost certifications")
        report["comparisons"].append({"title": title, "metrics": metrics, "instances": instances})
    if h.groups:
        body.append("<h2>Latest values</h2>")
        latest = []
        for g in h.groups:
            t = g.trend()
            latest.append({"dataset": g.dataset, "variant": g.variant, "mu": g.mu, "runs": int(t["runs"][new_p]),
                           "success %": float(t["success_pct"][new_p]), "certified %": float(t["certified_pct"][new_p]),
                           "total ms (median)": float(t["ms_total"][new_p]), "elements (median)":
                           float(t["elements"][new_p]), "min scaled Jacobian": float(t["sj_min"][new_p])})
        cols = list(latest[0].keys())
        body.append(_table(latest, cols, f"commit {h.points[new_p]}"))
        body.append("<h2>Trends per dataset x variant x mu</h2><ul>"
                    + "".join(f"<li><a href='#{g.slug}'>{e(g.label)}</a></li>" for g in h.groups) + "</ul>")
        for g in h.groups:
            name = g.slug + ".png"
            plot_group(h, g, os.path.join(img, name))
            body.append(f"<h3 id='{g.slug}'>{e(g.label)}</h3><img src='img/{name}' alt='{e(g.label)}: trends'>")
    sets_rows = [{"set": int(r.set_id), "commit": r.git_commit, "date": r.date, "host": r.host,
                  "shards": int(r.shards)} for r in h.sets.itertuples()]
    body.append("<h2>Results sets</h2>" + _table(sets_rows, ["set", "commit", "date", "host", "shards"],
                                                  "in date order"))
    page = ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>bguard dashboard</title>"
            f"<style>{CSS}</style></head><body>" + "\n".join(body) + "</body></html>\n")
    with open(os.path.join(out_dir, "index.html"), "w") as f:
        f.write(page)
    with open(os.path.join(out_dir, "regressions.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    report["gate"] = None if reasons is None else {"pct": fail_pct, "reasons": reasons}
    with open(os.path.join(out_dir, "regressions.json"), "w") as f:
        json.dump(report, f, indent=1, default=_json_default)
    with open(os.path.join(out_dir, MARKER), "w") as f:
        f.write("written by bguard dashboard; the whole directory is replaced on the next run\n")
    return lines, reasons


def _json_default(v):
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.floating,)):
        return float(v)
    raise TypeError(type(v).__name__)


def write_site(h, out, baseline, threshold_pct, fail_pct, db):
    """Builds the site in a temporary sibling of out and swaps it into place, so
    that out is either the old site or the new one, never half of each. An
    existing out must be empty or an earlier dashboard (it holds MARKER)."""
    out = os.path.abspath(out)
    if os.path.lexists(out):
        if not os.path.isdir(out):
            raise history_db.HistoryError(history_db.EXIT_IO, f"{out}: exists and is not a directory")
        if os.listdir(out) and not os.path.exists(os.path.join(out, MARKER)):
            raise history_db.HistoryError(history_db.EXIT_IO, f"{out}: exists, is not empty and is not a bguard "
                                                              f"dashboard (no {MARKER}); not replacing it")
    parent = os.path.dirname(out)
    try:
        os.makedirs(parent, exist_ok=True)
        tmp = tempfile.mkdtemp(prefix="." + os.path.basename(out) + ".tmp-", dir=parent)
    except OSError as e:
        raise history_db.HistoryError(history_db.EXIT_IO, f"{out}: cannot write the site ({e.strerror or e})")
    try:
        lines, reasons = build(h, tmp, baseline, threshold_pct, fail_pct, db)
        os.chmod(tmp, 0o755)
        old = None
        if os.path.lexists(out):
            old = tmp + ".old"
            os.rename(out, old)
        os.rename(tmp, out)
        if old:
            shutil.rmtree(old, ignore_errors=True)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        raise history_db.HistoryError(history_db.EXIT_IO, f"{out}: cannot write the site ({e})")
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return lines, reasons


def main(argv=None):
    ap = argparse.ArgumentParser(prog="bguard dashboard", description="Static trend and regression site from a "
                                                                      "bguard history.")
    ap.add_argument("--db", required=True, metavar="HISTORY.sqlite")
    ap.add_argument("--out", required=True, metavar="SITE")
    ap.add_argument("--baseline", metavar="COMMIT", help="commit (or unique prefix) to compare the newest with")
    ap.add_argument("--threshold", type=float, default=10.0, metavar="PCT",
                    help="smallest timing change flagged, in percent (default 10)")
    ap.add_argument("--fail-on-regression", type=float, default=None, metavar="PCT",
                    help="exit 1 on a new failure, a lost certification or a flagged stage slower by more than PCT %%")
    a = ap.parse_args(argv)
    if not a.threshold >= 0 or (a.fail_on_regression is not None and not a.fail_on_regression >= 0):
        print("bguard dashboard: --threshold and --fail-on-regression take a percentage >= 0", file=sys.stderr)
        return history_db.EXIT_USAGE
    try:
        h = load(a.db)
        baseline = None
        if a.baseline is not None:
            hits = h.find_commit(a.baseline)
            if len(hits) != 1:
                print(f"bguard dashboard: --baseline {a.baseline}: "
                      + ("no such commit" if not hits else "ambiguous") + " in the history (commits: "
                      + (", ".join(h.points) or "none") + ")", file=sys.stderr)
                return history_db.EXIT_USAGE
            baseline = hits[0]
        lines, reasons = write_site(h, a.out, baseline, a.threshold, a.fail_on_regression, a.db)
    except history_db.HistoryError as e:
        print(f"bguard dashboard: {e}", file=sys.stderr)
        return e.code
    except Exception:  # a bug: exit 6, never 1 (the gate's code); the old site stays in place
        traceback.print_exc()
        print("bguard dashboard: internal error (please report it with the history file)", file=sys.stderr)
        return history_db.EXIT_INTERNAL
    for s in lines:
        print(f"bguard dashboard: {s}")
    print(f"bguard dashboard: {os.path.join(os.path.abspath(a.out), 'index.html')}")
    if reasons:
        print(f"bguard dashboard: --fail-on-regression {a.fail_on_regression:g}: FAILED", file=sys.stderr)
        for r in reasons:
            print(f"  {r}", file=sys.stderr)
        return 1
    if reasons is not None:
        print(f"bguard dashboard: --fail-on-regression {a.fail_on_regression:g}: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
