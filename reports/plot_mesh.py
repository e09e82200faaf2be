"""Draw a bguard-mesh v1 file like the papers' figures (BG 2020 Figs. 15-19):
curved elements with black edges, input curves in red, parametric iso-curves in
blue, and optionally each element filled by a per-element value (the report
colours by scaled Jacobian).

    python3 reports/plot_mesh.py MESH.json [--curves INPUT.json] -o OUT.png [--iso 4]
                                 [--values MESH.json.quality.json]

Everything is evaluated with numpy for all elements at once and drawn as one
LineCollection / PolyCollection per layer, so meshes with tens of thousands of
elements draw in seconds (the per-element ax.plot version took minutes).
"""
import argparse
import json
from math import comb

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402


def num(v):
    """An exact bguard number ("p/q", "p" or a JSON number) as the nearest double."""
    if isinstance(v, str):
        p, _, q = v.partition("/")
        return int(p) / int(q) if q else float(int(p))
    return float(v)


def layout(n):
    """Bernstein indices (i, j, k) in the bguard-mesh order (docs/formats.md)."""
    return [(i, j, n - i - j) for i in range(n, -1, -1) for j in range(n - i, -1, -1)]


def basis(n, u, v):
    """Bernstein basis of degree n at barycentric (1-u-v, u, v): shape (len(u), m)."""
    wa, wb, wc = 1.0 - u - v, u, v
    cols = [comb(n, i) * comb(n - i, j) * wa**i * wb**j * wc**k for (i, j, k) in layout(n)]
    return np.stack(cols, axis=-1)


def mesh_arrays(mesh):
    """Control points (T, m, 2) and weights (T, m) or None as float arrays."""
    cps = np.array([[(num(p[0]), num(p[1])) for p in tri] for tri in mesh["control_points"]], dtype=float)
    w = mesh.get("weights")
    ws = np.array([[num(x) for x in tri] for tri in w], dtype=float) if w else None
    if cps.size == 0:
        cps = cps.reshape(0, (mesh["degree"] + 1) * (mesh["degree"] + 2) // 2, 2)
    return cps, ws


def evaluate(cps, ws, n, u, v):
    """Points of every element at parameters (u, v): shape (T, S, 2)."""
    b = basis(n, np.asarray(u, float), np.asarray(v, float))  # (S, m)
    if ws is None:
        return np.einsum("sm,tmd->tsd", b, cps)
    hw = np.einsum("sm,tm->ts", b, ws)
    return np.einsum("sm,tmd->tsd", b, cps * ws[..., None]) / hw[..., None]


def _edge_params(s):
    z = np.zeros_like(s)
    return [(s, z), (1 - s, s), (z, 1 - s)]  # a->b, b->c, c->a


def _iso_params(s, iso):
    out = []
    for lvl in np.linspace(0, 1, iso + 2)[1:-1]:
        out += [(s * (1 - lvl), np.full_like(s, lvl)), (np.full_like(s, lvl), s * (1 - lvl)),
                (s * (1 - lvl), (1 - s) * (1 - lvl))]
    return out


def bezier_curve(poles, t, weights=None):
    """Points of a (rational) Bézier curve at parameters t: shape (len(t), 2)."""
    poles = np.asarray(poles, float)
    n = len(poles) - 1
    b = np.stack([comb(n, i) * t**i * (1 - t) ** (n - i) for i in range(n + 1)], axis=-1)
    if weights is None:
        return b @ poles
    w = np.asarray(weights, float)
    return (b @ (poles * w[:, None])) / (b @ w)[:, None]


def draw(mesh, curves=None, ax=None, iso=4, values=None, cmap="viridis", norm=None, samples=16,
         edge_lw=0.4, iso_lw=0.25, curve_lw=1.2):
    """Draws the mesh into ax (created if None) and returns (ax, mappable or None).
    curves: list of (poles, weights or None, (t0, t1)); values: one float per element."""
    n = mesh["degree"]
    cps, ws = mesh_arrays(mesh)
    ax = ax or plt.gca()
    s = np.linspace(0.0, 1.0, samples)
    mappable = None
    if len(cps):
        # Element outlines, counter-clockwise, as filled polygons.
        outline = np.concatenate([evaluate(cps, ws, n, u, v)[:, :-1] for u, v in _edge_params(s)], axis=1)
        if values is not None:
            vals = np.array([np.nan if x is None else x for x in values], float)
            pc = PolyCollection(outline, array=vals, cmap=cmap, norm=norm, edgecolors="none", zorder=1)
            ax.add_collection(pc)
            mappable = pc
        if iso > 0:
            segs = np.concatenate([evaluate(cps, ws, n, u, v) for u, v in _iso_params(s, iso)], axis=0)
            ax.add_collection(LineCollection(segs, colors="#4a7bd0", linewidths=iso_lw, zorder=2))
        edges = np.concatenate([evaluate(cps, ws, n, u, v) for u, v in _edge_params(s)], axis=0)
        ax.add_collection(LineCollection(edges, colors="black", linewidths=edge_lw, zorder=3))
        ax.update_datalim(outline.reshape(-1, 2))
    if curves:
        t = np.linspace(0, 1, 200)
        segs = []
        for poles, weights, (t0, t1) in curves:
            segs.append(bezier_curve(poles, t0 + (t1 - t0) * t, weights))
        ax.add_collection(LineCollection(segs, colors="red", linewidths=curve_lw, zorder=4))
        ax.update_datalim(np.concatenate(segs))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.axis("off")
    return ax, mappable


def load_curves(path):
    """Input curves (both formats of docs/formats.md) as (poles, weights, (t0, t1))."""
    doc = json.load(open(path))
    items = doc if isinstance(doc, list) else doc["curves"]
    out = []
    for c in items:
        poles = c.get("poles") or [c["start"], c["end"]]
        w = c.get("weights", c.get("weigths"))
        iv = c.get("interval", c.get("paras", [0, 1]))
        out.append(([(num(p[0]), num(p[1])) for p in poles], [num(x) for x in w] if w else None,
                    (num(iv[0]), num(iv[1]))))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mesh")
    ap.add_argument("--curves")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--iso", type=int, default=4)
    ap.add_argument("--values", help="bguard-quality JSON (written by bguard bench next to saved meshes)")
    ap.add_argument("--xlim", type=float, nargs=2)
    ap.add_argument("--ylim", type=float, nargs=2)
    a = ap.parse_args()
    mesh = json.load(open(a.mesh))
    values = json.load(open(a.values))["min_scaled_jacobian"] if a.values else None
    fig = plt.figure(figsize=(8, 8))
    ax, m = draw(mesh, load_curves(a.curves) if a.curves else None, iso=a.iso, values=values)
    if m is not None:
        fig.colorbar(m, ax=ax, shrink=0.6, label="scaled Jacobian")
    if a.xlim:
        ax.set_xlim(*a.xlim)
    if a.ylim:
        ax.set_ylim(*a.ylim)
    fig.savefig(a.out, dpi=150, bbox_inches="tight")
    print(a.out)


if __name__ == "__main__":
    main()
