"""Draw a bguard-mesh v1 file like the papers' figures: curved elements with
black edges, input curves in red, parametric iso-curves in blue, and optional
colouring by a per-element value.

    python3 reports/plot_mesh.py MESH.json [--curves INPUT.json] -o OUT.png [--iso 4]
"""
import argparse
import json
from fractions import Fraction
from math import comb

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def num(v):
    if isinstance(v, str):
        return float(Fraction(v))
    return float(v)


def layout(n):
    """Bernstein indices (i, j, k) in the bguard-mesh order."""
    return [(i, j, n - i - j) for i in range(n, -1, -1) for j in range(n - i, -1, -1)]


def bezier_triangle(ctrl, n, u, v):
    """Evaluate at barycentric (w_a, w_b, w_c) = (1-u-v, u, v) arrays."""
    wa, wb, wc = 1.0 - u - v, u, v
    x = np.zeros_like(u)
    y = np.zeros_like(u)
    for (i, j, k), p in zip(layout(n), ctrl):
        b = comb(n, i) * comb(n - i, j) * wa**i * wb**j * wc**k
        x += b * p[0]
        y += b * p[1]
    return x, y


def bezier_curve(poles, t):
    n = len(poles) - 1
    x = np.zeros_like(t)
    y = np.zeros_like(t)
    for i, p in enumerate(poles):
        b = comb(n, i) * t**i * (1 - t) ** (n - i)
        x += b * p[0]
        y += b * p[1]
    return x, y


def draw(mesh, curves=None, ax=None, iso=4, values=None, cmap="viridis"):
    n = mesh["degree"]
    tris = mesh["control_points"]
    ax = ax or plt.gca()
    s = np.linspace(0.0, 1.0, 24)
    for t, raw in enumerate(tris):
        ctrl = [(num(p[0]), num(p[1])) for p in raw]
        if values is not None:
            uu, vv = np.meshgrid(np.linspace(0, 1, 8), np.linspace(0, 1, 8))
            mask = uu + vv <= 1
            x, y = bezier_triangle(ctrl, n, uu[mask], vv[mask])
            ax.scatter(x, y, c=[values[t]] * len(x), s=1, cmap=cmap)
        for lvl in np.linspace(0, 1, iso + 2)[1:-1]:
            for a, b in ((s * (1 - lvl), np.full_like(s, lvl)), (np.full_like(s, lvl), s * (1 - lvl)),
                         (s * (1 - lvl), (1 - s) * (1 - lvl))):
                x, y = bezier_triangle(ctrl, n, a, b)
                ax.plot(x, y, color="#4a7bd0", lw=0.3)
        for a, b in ((s, np.zeros_like(s)), (1 - s, s), (np.zeros_like(s), 1 - s)):
            x, y = bezier_triangle(ctrl, n, a, b)
            ax.plot(x, y, color="black", lw=0.5)
    if curves is not None:
        for c in curves:
            x, y = bezier_curve(c, np.linspace(0, 1, 200))
            ax.plot(x, y, color="red", lw=1.2)
    ax.set_aspect("equal")
    ax.axis("off")
    return ax


def load_curves(path):
    doc = json.load(open(path))
    items = doc if isinstance(doc, list) else doc["curves"]
    out = []
    for c in items:
        poles = c.get("poles") or [c["start"], c["end"]]
        out.append([(num(p[0]), num(p[1])) for p in poles])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("mesh")
    ap.add_argument("--curves")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--iso", type=int, default=4)
    ap.add_argument("--xlim", type=float, nargs=2)
    ap.add_argument("--ylim", type=float, nargs=2)
    a = ap.parse_args()
    mesh = json.load(open(a.mesh))
    fig = plt.figure(figsize=(8, 8))
    ax = draw(mesh, load_curves(a.curves) if a.curves else None, iso=a.iso)
    if a.xlim:
        ax.set_xlim(*a.xlim)
    if a.ylim:
        ax.set_ylim(*a.ylim)
    fig.savefig(a.out, dpi=150, bbox_inches="tight")
    print(a.out)


if __name__ == "__main__":
    main()
