"""Reading bguard results directories (harness/README.md): context.json and
runs.jsonl (one bguard-run v2 object per line) into one pandas DataFrame.
v1 rows (no "variant") are read as variant "bg/BACKEND", as the harness does."""
import json
import os
import re

import pandas as pd

STEP_MS = ["input_checks", "step1", "step2", "step3", "step4", "step5"]
COUNTS = ["input_curves", "degree", "bisections_step1", "bisections_step2", "pieces", "curved_elements",
          "straight_elements", "elements", "vertices"]
COLUMNS = (["key", "results", "dataset", "instance", "file", "variant", "construction", "construction_used",
            "backend", "o_point", "mu", "outcome", "failure_kind",
            "failed_step", "failed_step_number", "reason", "verdict", "min_det_lower_bound",
            "degenerate_in_double", "sj_min", "sj_median", "sj_mean", "econf_median", "econf_mean", "econf_max",
            "hw_max", "hw_mean", "hw_count", "sj_hist", "mesh_file", "max_rss_mb", "worker_ms"]
           + ["ms_" + s for s in STEP_MS + ["pipeline", "verify", "total"]] + COUNTS)


def read_runs(path):
    """Rows of a runs.jsonl; a torn or non-object line (killed writer) is skipped."""
    rows = []
    if not os.path.exists(path):
        return rows
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                r = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(r, dict) and "key" in r:
                rows.append(r)
    return rows


def upgrade_row(r):
    """A bguard-run v1 row (no "variant", key DATASET/INSTANCE|BACKEND|MU) as the
    v2 row of variant bg/BACKEND (v1 built BG elements only); other rows as they are."""
    if "variant" in r or not all(isinstance(r.get(k), str) for k in ("dataset", "instance", "backend", "mu")):
        return r
    r = dict(r)
    r["variant"] = "bg/" + r["backend"]
    r["key"] = f"{r['dataset']}/{r['instance']}|{r['variant']}|{r['mu']}"
    r["construction"] = r["construction_used"] = "bg"
    r["o_point"] = "midpoint"
    return r


def flatten(r, results_dir):
    ms = r.get("ms") or {}
    counts = r.get("counts") or {}
    v = r.get("verify") or {}
    fail = r.get("failure") or {}
    sj = v.get("scaled_jacobian") or {}
    ec = v.get("e_conf") or {}
    hw = r.get("element_height_over_width") or {}
    out = {
        "key": r["key"], "results": results_dir, "dataset": r.get("dataset"), "instance": r.get("instance"),
        "file": r.get("file"), "variant": r.get("variant"), "construction": r.get("construction"),
        "construction_used": r.get("construction_used"), "backend": r.get("backend"),
        "o_point": r.get("o_point", "midpoint"), "mu": str(r.get("mu")),
        "outcome": r.get("outcome", "failure"), "failure_kind": fail.get("kind"), "failed_step": fail.get("step"),
        "failed_step_number": fail.get("step_number"), "reason": fail.get("reason"),
        "verdict": v.get("verdict", "not_run"), "min_det_lower_bound": v.get("min_det_lower_bound"),
        "degenerate_in_double": v.get("degenerate_in_double"), "sj_min": sj.get("min"),
        "sj_median": sj.get("median"), "sj_mean": sj.get("mean"), "econf_median": ec.get("median"),
        "econf_mean": ec.get("mean"), "econf_max": ec.get("max"), "hw_max": hw.get("max"),
        "hw_mean": hw.get("mean"), "hw_count": hw.get("count"), "sj_hist": v.get("sj_log_hist"),
        "mesh_file": os.path.join(results_dir, r["mesh_file"]) if r.get("mesh_file") else None,
        "max_rss_mb": (r.get("worker") or {}).get("max_rss_mb"), "worker_ms": (r.get("worker") or {}).get("wall_ms"),
    }
    for s in STEP_MS + ["pipeline", "verify", "total"]:
        out["ms_" + s] = ms.get(s)
    for c in COUNTS:
        out[c] = counts.get(c)
    return out


def load(dirs):
    """(DataFrame with one row per run, list of context dicts). Later directories
    do not override earlier ones: a key seen twice keeps its first row."""
    recs, contexts, seen = [], [], set()
    for d in dirs:
        ctx_path = os.path.join(d, "context.json")
        ctx = {}
        if os.path.exists(ctx_path):
            try:
                ctx = json.load(open(ctx_path))
            except json.JSONDecodeError:
                ctx = {}
        ctx["_dir"] = d
        contexts.append(ctx)
        for r in read_runs(os.path.join(d, "runs.jsonl")):
            r = upgrade_row(r)
            if r["key"] in seen:
                continue
            seen.add(r["key"])
            recs.append(flatten(r, d))
    df = pd.DataFrame(recs, columns=COLUMNS)
    numeric = [c for c in COLUMNS if c.startswith("ms_")] + COUNTS + [
        "min_det_lower_bound", "degenerate_in_double", "sj_min", "sj_median", "sj_mean", "econf_median",
        "econf_mean", "econf_max", "hw_max", "hw_mean", "hw_count", "max_rss_mb", "worker_ms", "failed_step_number"]
    for c in numeric:
        df[c] = pd.to_numeric(df[c], errors="coerce")
    return df, contexts


def run_wall_seconds(ctx):
    """Wall time of a results directory: the sum over its driver sessions
    (a resumed run has several), or of its merged parts; None if unknown."""
    if "merged_from" in ctx:
        vals = [run_wall_seconds(c) for c in ctx["merged_from"]]
        vals = [v for v in vals if v is not None]
        return sum(vals) if vals else None
    vals = [s.get("wall_s") for s in ctx.get("sessions", []) if s.get("wall_s") is not None]
    return sum(vals) if vals else None


def paper_dataset(name):
    """'A'..'D' when a dataset name denotes one of BG's four random sets
    (A, abcd_B, ABCD-c-seed1, a_1000, ...), else None."""
    if not isinstance(name, str):
        return None
    toks = [t for t in re.split(r"[-_ ./]+", name.lower()) if t and t not in ("abcd", "bg", "dataset", "set")]
    if toks and len(toks[0]) == 1 and toks[0] in "abcd":
        return toks[0].upper()
    return None


def load_kernels(paths):
    """Google Benchmark JSON files -> (DataFrame of benchmarks, list of contexts)."""
    rows, ctxs = [], []
    for p in paths:
        doc = json.load(open(p))
        ctxs.append(doc.get("context", {}))
        for b in doc.get("benchmarks", []):
            if b.get("run_type", "iteration") != "iteration":
                continue
            name = b.get("name", "")
            m = re.match(r"BM_(\w+)<(\w+)Backend>(.*)", name)
            kernel, backend, args = (m.group(1), m.group(2).lower(), m.group(3).lstrip("/")) if m else (name, "", "")
            unit = b.get("time_unit", "ns")
            scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}.get(unit, 1.0)
            rows.append({"kernel": kernel, "backend": backend, "args": args,
                         "ns": b.get("real_time", float("nan")) * scale,
                         "error": b.get("error_message") if b.get("error_occurred") else None})
    return pd.DataFrame(rows, columns=["kernel", "backend", "args", "ns", "error"]), ctxs
