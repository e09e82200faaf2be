"""Quality before -> after optimisation per dataset (issue 12 acceptance),
from two `bguard bench run` results directories of the same instances: one
without `--optimize` (before) and one with (after). Every after mesh is the
one the harness verified (`verify` block of the row).

    python3 reports/optimize_quality.py BEFORE_DIR AFTER_DIR [--json OUT.json]

Per dataset: runs certified (verdict certified or certified_rounded) of the
after rows; min scaled Jacobian: median and worst over instances of each
instance's min; E_conf (the verifier's per-element maxima): median over
instances of each instance's mean, and the worst max; elements: median.
"""
import argparse
import json
import os
import statistics


def rows(d):
    out = {}
    for line in open(os.path.join(d, "runs.jsonl")):
        line = line.strip()
        if line:
            r = json.loads(line)
            out[r["key"]] = r
    return out


def elements(r):
    v = r["verify"]
    return v["regular"] + v["irregular"] + v["undecided"]


def figures(rs):
    ok = [r for r in rs if r["outcome"] == "success" and r.get("verify")]
    if not ok:
        return None
    sj = [r["verify"]["scaled_jacobian"]["min"] for r in ok]
    return {"runs": len(rs), "success": len(ok),
            "certified": sum(r["verify"]["verdict"] in ("certified", "certified_rounded") for r in ok),
            "sj_min_median": statistics.median(sj), "sj_min_worst": min(sj),
            "econf_mean_median": statistics.median(r["verify"]["e_conf"]["mean"] for r in ok),
            "econf_max_worst": max(r["verify"]["e_conf"]["max"] for r in ok),
            "elements_median": statistics.median(elements(r) for r in ok),
            "optimize_ms_median": statistics.median(r["ms"].get("optimize", 0) for r in ok)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--json")
    a = ap.parse_args()
    before, after = rows(a.before), rows(a.after)
    out = {}
    print("| dataset | backend | certified after | min SJ median | min SJ worst | E_conf mean (median) | "
          "E_conf max (worst) | elements (median) | optimize ms (median) |")
    print("|---|---|---|---|---|---|---|---|---|")
    groups = sorted({(r["dataset"], r["backend"]) for r in after.values()})
    for ds, be in groups:
        keys = [k for k, r in after.items() if r["dataset"] == ds and r["backend"] == be]
        fa = figures([after[k] for k in keys])
        fb = figures([before[k] for k in keys if k in before])
        if not fa or not fb:
            continue
        out[f"{ds}/{be}"] = {"before": fb, "after": fa}
        print(f"| {ds} | {be} | {fa['certified']}/{fa['runs']} | {fb['sj_min_median']:.2g} -> {fa['sj_min_median']:.2g} | "
              f"{fb['sj_min_worst']:.2g} -> {fa['sj_min_worst']:.2g} | {fb['econf_mean_median']:.3g} -> "
              f"{fa['econf_mean_median']:.3g} | {fb['econf_max_worst']:.4g} -> {fa['econf_max_worst']:.4g} | "
              f"{fb['elements_median']:.0f} -> {fa['elements_median']:.0f} | {fa['optimize_ms_median']:.0f} |")
    if a.json:
        json.dump(out, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
