"""Figures of `bguard optimize` (issue 12) like BG 2020 Fig. 20 (initial and
optimised mesh side by side), Fig. 23 (several optimised variants of one
input side by side) and Fig. 21 (histogram of per-element E_conf, here after
beside before).

    python3 reports/optimize_figures.py --curves C.json --mesh "initial" M0.json --mesh "optimized" M1.json
                                        [--mesh LABEL M.json ...] -o OUT.png [--hist OUT_HIST.png] [--iso 2]

Per-element E_conf for the histogram: the max over a barycentric grid of
interior sample points (21 points) of tr(J^T J) / det J with J = J_phi J_psi
(BG App. A.1), J_phi from the Bernstein derivatives; a sampled figure like
the verifier's, not a certificate.
"""
import argparse
import json
import os
import sys
from math import comb

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_mesh  # noqa: E402


def _derivative_tables(n, u, v):
    """B, dB/du, dB/dv of every control point (layout of core/mesh.hpp) at points (u, v)."""
    idx = plot_mesh.layout(n)
    w = 1.0 - u - v
    B, Bu, Bv = [], [], []
    for i, j, k in idx:
        c = comb(n, i) * comb(n - i, j)
        # b = c * w^i u^j v^k (i counts toward corner a: barycentric la = 1 - u - v).
        b = c * w**i * u**j * v**k
        du = c * ((-i * w ** (i - 1) if i else 0) * u**j * v**k + (w**i) * (j * u ** (j - 1) if j else 0) * v**k)
        dv = c * ((-i * w ** (i - 1) if i else 0) * u**j * v**k + (w**i) * u**j * (k * v ** (k - 1) if k else 0))
        B.append(b), Bu.append(du), Bv.append(dv)
    return np.array(B), np.array(Bu), np.array(Bv)


def element_econf_max(mesh, grid=6):
    n = mesh["degree"]
    cps, ws = plot_mesh.mesh_arrays(mesh)
    pts = [(i / grid, j / grid) for i in range(1, grid) for j in range(1, grid) if i + j < grid]
    u = np.array([p[0] for p in pts])
    v = np.array([p[1] for p in pts])
    B, Bu, Bv = _derivative_tables(n, u, v)  # [q, s]
    W = ws if ws is not None else np.ones(cps.shape[:2])
    X, Y = cps[:, :, 0] * W, cps[:, :, 1] * W
    h, hu, hv = W @ B, W @ Bu, W @ Bv
    x, xu, xv = X @ B, X @ Bu, X @ Bv
    y, yu, yv = Y @ B, Y @ Bu, Y @ Bv
    Xu, Xv = (xu * h - x * hu) / h**2, (xv * h - x * hv) / h**2
    Yu, Yv = (yu * h - y * hu) / h**2, (yv * h - y * hv) / h**2
    s3 = np.sqrt(3.0)
    c1x, c1y = (2 * Xv - Xu) / s3, (2 * Yv - Yu) / s3
    det = (Xu * Yv - Xv * Yu) * (2 / s3)
    tr = Xu**2 + Yu**2 + c1x**2 + c1y**2
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.where(det > 0, tr / det, np.inf)
    return e.max(axis=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--curves", required=True)
    ap.add_argument("--mesh", nargs=2, action="append", metavar=("LABEL", "MESH"), required=True)
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--hist")
    ap.add_argument("--iso", type=int, default=2)
    ap.add_argument("--dpi", type=int, default=150)
    a = ap.parse_args()
    curves = plot_mesh.load_curves(a.curves)
    meshes = [(label, json.load(open(path))) for label, path in a.mesh]
    fig, axes = plt.subplots(1, len(meshes), figsize=(5 * len(meshes), 5))
    axes = np.atleast_1d(axes)
    for ax, (label, m) in zip(axes, meshes):
        plot_mesh.draw(m, curves, ax=ax, iso=a.iso)
        e = element_econf_max(m)
        ax.set_title(f"{label}: {len(m['triangles'])} elements\nE_conf mean {np.mean(e[np.isfinite(e)]):.3g}, "
                     f"max {np.max(e):.3g}", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=a.dpi)
    print(f"wrote {a.out}")
    if a.hist:
        fig, ax = plt.subplots(figsize=(6, 3.5))
        vals = [element_econf_max(m) for _, m in meshes]
        hi = max(np.max(v[np.isfinite(v)]) for v in vals)
        bins = np.logspace(np.log10(2.0), np.log10(max(hi, 3.0)) + 0.01, 40)
        for (label, _), v in zip(meshes, vals):
            ax.hist(v[np.isfinite(v)], bins=bins, histtype="step", linewidth=1.5, label=f"{label} ({len(v)})")
        ax.set_xscale("log")
        ax.set_xlabel("per-element max E_conf (sampled)")
        ax.set_ylabel("elements")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.hist, dpi=150)
        print(f"wrote {a.hist}")


if __name__ == "__main__":
    main()
