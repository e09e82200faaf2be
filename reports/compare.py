"""bguard report --compare BASE NEW: two results sets side by side.

Noise rule (stated in the report):
  * outcomes are deterministic: any drop in the number of successful or of
    certified runs of a (dataset, variant, mu) group is a REGRESSION, a rise is
    an improvement, and every instance whose outcome, failure kind or verdict
    changed is listed;
  * counts (elements, bisections) are deterministic: any change is reported as
    "changed" (neither good nor bad by itself);
  * timings are noisy: for the instances successful in both sets, take the
    per-instance log ratio r = ln((new + 0.05 ms) / (base + 0.05 ms)); the group
    is a REGRESSION if the geometric-mean ratio exp(mean r) > 1.10 AND
    mean r - 2 * stderr(r) > 0 (slower by more than 10 % and beyond two
    standard errors), "faster" by the mirror rule; with fewer than 3 paired
    instances the ratio must exceed 1.25 (no error estimate).
"""
import math

import numpy as np
import pandas as pd

TIME_METRICS = [("ms_step1", "step (1) ms"), ("ms_step2", "step (2) ms"), ("ms_step3", "step (3) ms"),
                ("ms_step45", "steps (4)+(5) ms"), ("ms_steps", "total steps ms"), ("ms_verify", "verify ms")]
COUNT_METRICS = [("elements", "elements"), ("bisections_step1", "bisections (1)"),
                 ("bisections_step2", "bisections (2)")]
RATIO, RATIO_FEW, FLOOR_MS = 1.10, 1.25, 0.05

RULE = ("Noise rule: success/certified counts are deterministic, any drop is a REGRESSION. Element and "
        "bisection counts are deterministic: any change is 'changed'. Timings: per-instance log ratios "
        "r = ln((new+0.05 ms)/(base+0.05 ms)) over instances successful in both; REGRESSION if "
        "exp(mean r) > 1.10 and mean r - 2 stderr(r) > 0 ('faster' mirrored); with < 3 pairs the ratio "
        "must exceed 1.25.")


def _prep(df):
    d = df.copy()
    d["ms_step45"] = d.ms_step4 + d.ms_step5
    d["ms_steps"] = d[["ms_step1", "ms_step2", "ms_step3", "ms_step4", "ms_step5"]].sum(axis=1)
    return d


def time_verdict(base, new):
    """(ratio, verdict) for paired arrays of ms."""
    b = np.asarray(base, float)
    n = np.asarray(new, float)
    ok = np.isfinite(b) & np.isfinite(n)
    b, n = b[ok], n[ok]
    if len(b) == 0:
        return float("nan"), "–"
    r = np.log((n + FLOOR_MS) / (b + FLOOR_MS))
    m = float(r.mean())
    g = math.exp(m)
    if len(r) < 3:
        return g, "REGRESSION" if g > RATIO_FEW else ("faster" if g < 1 / RATIO_FEW else "")
    se = float(r.std(ddof=1) / math.sqrt(len(r)))
    if g > RATIO and m - 2 * se > 0:
        return g, "REGRESSION"
    if g < 1 / RATIO and m + 2 * se < 0:
        return g, "faster"
    return g, ""


def compare(base_df, new_df):
    """(metrics table, outcome changes table, number of regressions)."""
    base, new = _prep(base_df), _prep(new_df)
    rows, regressions = [], 0
    groups = list(dict.fromkeys(list(zip(base.dataset, base.variant, base.mu)) +
                                list(zip(new.dataset, new.variant, new.mu))))
    for ds, b, mu in groups:
        gb = base[(base.dataset == ds) & (base.variant == b) & (base.mu == mu)]
        gn = new[(new.dataset == ds) & (new.variant == b) & (new.mu == mu)]
        head = {"dataset": ds, "variant": b, "mu": mu}
        for label, fb, fn in (("runs", len(gb), len(gn)),
                              ("success", int((gb.outcome == "success").sum()), int((gn.outcome == "success").sum())),
                              ("certified", int((gb.verdict == "certified").sum()),
                               int((gn.verdict == "certified").sum()))):
            flag = ""
            if label != "runs" and fn < fb:
                flag = "REGRESSION"
            elif label != "runs" and fn > fb:
                flag = "improved"
            elif label == "runs" and fn != fb:
                flag = "changed"
            regressions += flag == "REGRESSION"
            rows.append({**head, "metric": label, "base": fb, "new": fn, "delta": fn - fb, "ratio": "", "flag": flag})
        pair = gb[gb.outcome == "success"].merge(gn[gn.outcome == "success"], on="key", suffixes=("_b", "_n"))
        for col, label in COUNT_METRICS:
            vb, vn = float(pair[col + "_b"].sum()), float(pair[col + "_n"].sum())
            rows.append({**head, "metric": label + " (sum, paired)", "base": vb, "new": vn, "delta": vn - vb,
                         "ratio": f"{vn / vb:.3f}" if vb else "", "flag": "changed" if vb != vn else ""})
        for col, label in TIME_METRICS:
            g, flag = time_verdict(pair[col + "_b"], pair[col + "_n"])
            regressions += flag == "REGRESSION"
            mb, mn = pair[col + "_b"].mean(), pair[col + "_n"].mean()
            rows.append({**head, "metric": label + " (mean, paired)", "base": mb, "new": mn, "delta": mn - mb,
                         "ratio": "" if g != g else f"{g:.3f}", "flag": flag})
    metrics = pd.DataFrame(rows, columns=["dataset", "variant", "mu", "metric", "base", "new", "delta", "ratio", "flag"])
    # Outcome changes, instance by instance.
    cols = ["key", "outcome", "failure_kind", "verdict", "reason"]
    m = base[cols].merge(new[cols], on="key", how="outer", suffixes=("_base", "_new"), indicator="side")
    changes = []
    for r in m.itertuples(index=False):
        if r.side == "left_only":
            changes.append({"key": r.key, "base": _state(r, "_base"), "new": "(missing)", "reason": ""})
        elif r.side == "right_only":
            changes.append({"key": r.key, "base": "(missing)", "new": _state(r, "_new"), "reason": r.reason_new or ""})
        elif _state(r, "_base") != _state(r, "_new"):
            changes.append({"key": r.key, "base": _state(r, "_base"), "new": _state(r, "_new"),
                            "reason": (r.reason_new or r.reason_base or "")})
    return metrics, pd.DataFrame(changes, columns=["key", "base", "new", "reason"]), regressions


def _state(r, suf):
    o = getattr(r, "outcome" + suf)
    k = getattr(r, "failure_kind" + suf)
    v = getattr(r, "verdict" + suf)
    if o == "success":
        return f"success, {v}"
    return f"failure ({k})" if isinstance(k, str) else "failure"
