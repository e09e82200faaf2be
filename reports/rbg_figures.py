"""The report's "RBG figures" section: pictures like RBG 2022 Figs. 7, 8 and 10
(Sec. 5) drawn from `bguard bench run` results of the `bguard gen rbg-figures`
datasets, every element coloured by its MIPS distortion.

* Fig. 7: the cubic (0,0),(1,1),(2,-1),(3,0) with the paper's five weight
  vectors (rows; dataset `rbg-fig7`, one instance per vector) x the four points
  o of RBG Def. 5 (columns, the paper's order: `p0`, `below-w`, `below-half-w`,
  `midpoint`). One grid per construction: `rbg` always, and `rbg-conepair` /
  `rbg-visibility` when the results hold runs of them. A cell shows the curved
  (guarding) elements of that run's mesh (mesh.curved[t] == 1; the straight
  elements of the bbox domain are left out, as in the paper's figure) on the red
  input curve. A run that failed is a cell reading "failed (KIND, STEP): REASON"
  (the row's failure), a run missing from the results reads "not run", a
  successful run whose mesh was not saved reads "mesh not saved". One colour
  scale for every Fig. 7 grid.
* Fig. 8: `rbg-fig8` (ellipse and circle, 8 exact rational quadratics) at mu =
  0.01 and mu = 0.1 side by side, the whole mesh, one colour scale; plus a line
  computed from the two runs on the paper's remark (larger mu: taller elements,
  more bisections).
* Fig. 10: `rbg-fig10` (7 zig-zag cubics, inner weights 1e-3 .. 1e3) at mu =
  0.01, the whole mesh; plus a per-curve table (pieces, curved elements, height
  over width of the curved elements, MIPS) and a line on the paper's remark
  (larger weights: taller elements, more bisections).

Runs are picked per cell from the rows (results_io.load) by dataset, instance,
construction (or `auto` resolved to it), point o and mu (0.01 preferred for
Figs. 7 and 10), the exact backend preferred over float.

Per-element MIPS distortion (E_conf, verify/quality.hpp; Hormann & Greiner's
MIPS energy, BG 2020 App. C.1 Eq. (2)): the bench worker writes only the
scaled Jacobian per element (`*.mesh.json.quality.json`), so the section runs
the verifier on every mesh it draws, `bguard verify MESH --curves INPUT
--report R.json` (into a temporary directory), and takes its
`elements[].max_conformal_distortion`. Without a bguard binary (`--bguard
none`, or none found), or if that fails, it computes the same quantity in
Python (`python_mips`): at the barycentric grid (i, j, k)/s, i+j+k = s,
s = max(2n, 6), with J_phi the Jacobian of the (rational) Bézier map in
(u, v) = (lambda_b, lambda_c) (quotient rule) and J_psi = [[1, -1/sqrt3],
[0, 2/sqrt3]] (equilateral reference triangle), J = J_phi J_psi,
E_conf = tr(J^T J) / det J (2 for a map conformal to the equilateral
triangle), the element's value the maximum over the grid, +inf if det J <= 0
at a grid point. Each picture's caption names where its values came from.
"""
import json
import math
import os
import shutil
import subprocess
import tempfile
import textwrap
from math import comb

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

import plot_mesh  # noqa: E402

FIG7, FIG8, FIG10 = "rbg-fig7", "rbg-fig8", "rbg-fig10"
FIG_DATASETS = (FIG7, FIG8, FIG10)
# RBG Fig. 7, top to bottom.
FIG7_WEIGHTS = [(1, 1, 1, 1), (1, 0.5, 0.5, 1), (1, 2, 2, 1), (1, 1, 0.5, 1), (1, 1, 2, 1)]
# RBG Fig. 7, left to right ("point o is chosen at p0, at distance w below the
# midpoint, at distance w/2 below the midpoint, at the midpoint").
FIG7_O_POINTS = ["p0", "below-w", "below-half-w", "midpoint"]
FIG7_CONSTRUCTIONS = ["rbg", "rbg-conepair", "rbg-visibility"]
FIG8_MUS = ["1e-2", "1e-1"]
FIG7_CELL_RATIO = 1.5  # width / height of a Fig. 7 cell
E_MIN = 2.0  # E_conf of a map conformal to the equilateral reference triangle


# --- per-element MIPS distortion -------------------------------------------

def _float(v):
    """A number of a verify report ("inf" for non-finite values) or None."""
    if v is None:
        return None
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return None
    return float(v)


def _pw(x, e):
    return x ** e if e > 0 else (np.ones_like(x) if e == 0 else np.zeros_like(x))


def python_mips(mesh):
    """Per element: max over the barycentric grid (i, j, k)/s, s = max(2n, 6),
    of E_conf = tr(J^T J) / det J, J = J_phi J_psi (verify/quality.hpp); +inf
    where det J <= 0 at a grid point. Doubles."""
    n = mesh["degree"]
    cps, ws = plot_mesh.mesh_arrays(mesh)
    if not len(cps):
        return []
    s = max(2 * n, 6)
    pts = [(i / s, j / s, (s - i - j) / s) for i in range(s, -1, -1) for j in range(s - i, -1, -1)]
    la = np.array([p[0] for p in pts])
    u = np.array([p[1] for p in pts])  # lambda_b
    v = np.array([p[2] for p in pts])  # lambda_c
    b, bu, bv = [], [], []
    for (i, j, k) in plot_mesh.layout(n):
        c = comb(n, i) * comb(n - i, j)
        b.append(c * _pw(la, i) * _pw(u, j) * _pw(v, k))
        # d/du, d/dv with lambda_a = 1 - u - v.
        bu.append(c * (j * _pw(la, i) * _pw(u, j - 1) * _pw(v, k) - i * _pw(la, i - 1) * _pw(u, j) * _pw(v, k)))
        bv.append(c * (k * _pw(la, i) * _pw(u, j) * _pw(v, k - 1) - i * _pw(la, i - 1) * _pw(u, j) * _pw(v, k)))
    b, bu, bv = (np.stack(x, axis=-1) for x in (b, bu, bv))  # (S, m)
    w = ws if ws is not None else np.ones(cps.shape[:2])
    hx = cps * w[..., None]  # homogeneous (w x, w y)
    X, Xu, Xv = (np.einsum("sm,tmd->tsd", bb, hx) for bb in (b, bu, bv))
    W, Wu, Wv = (np.einsum("sm,tm->ts", bb, w) for bb in (b, bu, bv))
    xu = (Xu * W[..., None] - X * Wu[..., None]) / (W * W)[..., None]
    xv = (Xv * W[..., None] - X * Wv[..., None]) / (W * W)[..., None]
    r3 = math.sqrt(3.0)
    a11, a21 = xu[..., 0], xu[..., 1]
    a12 = -xu[..., 0] / r3 + 2 * xv[..., 0] / r3
    a22 = -xu[..., 1] / r3 + 2 * xv[..., 1] / r3
    det = a11 * a22 - a12 * a21
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.where(det > 0, (a11 ** 2 + a12 ** 2 + a21 ** 2 + a22 ** 2) / det, np.inf)
    return [float(x) for x in e.max(axis=1)]


def find_bguard(explicit=None):
    """The bguard binary for `bguard verify`: `explicit` ("none": no binary),
    else $BGUARD_BIN, else build/bin/bguard next to reports/, else bguard on PATH."""
    if explicit:
        if explicit == "none":
            return None
        return os.path.abspath(explicit) if os.access(explicit, os.X_OK) else None
    here = os.path.dirname(os.path.abspath(__file__))
    for c in (os.environ.get("BGUARD_BIN"), os.path.join(here, "..", "build", "bin", "bguard")):
        if c and os.access(c, os.X_OK):
            return os.path.abspath(c)
    return shutil.which("bguard")


def verifier_mips(bguard, mesh_path, curves_path, mesh=None, backend=None):
    """elements[].max_conformal_distortion of `bguard verify --report` (verify/quality.hpp)."""
    with tempfile.TemporaryDirectory(prefix="bguard_rbgfig_") as td:
        rep = os.path.join(td, "verify.json")
        cmd = [bguard, "verify", mesh_path, "--curves", curves_path, "--report", rep]
        mode = ((mesh or {}).get("domain") or {}).get("mode")
        if mode in ("closed", "bbox"):
            cmd += ["--domain", mode]  # the mode the mesh was built with
        if backend == "float":
            cmd += ["--conformance", "rounded"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        if not os.path.exists(rep):
            raise RuntimeError(f"bguard verify exit {p.returncode}: {(p.stderr or p.stdout).strip()[:200]}")
        els = json.load(open(rep)).get("elements", [])
    vals = [_float(e.get("max_conformal_distortion")) for e in els]
    if any(x is None for x in vals):
        raise RuntimeError("bguard verify wrote no per-element quality")
    return vals


def element_mips(mesh, mesh_path, curves_path, bguard, backend=None):
    """(per-element E_conf, source): the verifier's when possible, else Python's."""
    n = len(mesh.get("triangles", []))
    if bguard and curves_path:
        try:
            vals = verifier_mips(bguard, mesh_path, curves_path, mesh, backend)
            if len(vals) == n:
                return vals, "verifier"
        except (OSError, ValueError, RuntimeError, subprocess.SubprocessError):
            pass
    return python_mips(mesh), "python"


# --- picking runs -------------------------------------------------------------

def _mu_eq(a, b):
    try:
        return abs(float(a) - float(b)) <= 1e-12 * abs(float(b))
    except (TypeError, ValueError):
        return a == b


def _resolve(path, results_dir):
    """An input path of a row: as written (bench writes absolute paths), else
    relative to the results directory or its parent."""
    if not isinstance(path, str) or not path:
        return None
    cands = [path]
    if not os.path.isabs(path) and isinstance(results_dir, str):
        cands += [os.path.join(results_dir, path), os.path.join(os.path.dirname(os.path.abspath(results_dir)), path)]
    for c in cands:
        if os.path.exists(c):
            return c
    return None


def pick(df, dataset, instance=None, construction="rbg", o_point=None, mu=None):
    """The row of one figure cell, or None: exact backend preferred, then float."""
    d = df[df.dataset == dataset]
    if instance is not None:
        d = d[d.instance == instance]
    d = d[(d.construction == construction) | ((d.construction == "auto") & (d.construction_used == construction))]
    if o_point is not None:
        d = d[d.o_point == o_point]
    if mu is not None:
        d = d[d.mu.map(lambda m: _mu_eq(m, mu))]
    if not len(d):
        return None
    rank = {"exact": 0, "float": 1}
    d = d.assign(_r=d.backend.map(lambda b: rank.get(b, 2)), _c=(d.construction != construction).astype(int))
    return d.sort_values(["_r", "_c", "key"]).iloc[0]


def _preferred_mu(df, dataset, want="1e-2"):
    mus = list(dict.fromkeys(df[df.dataset == dataset].mu.dropna()))
    for m in mus:
        if _mu_eq(m, want):
            return m
    return mus[0] if mus else want


def instance_weights(row_file, instance, results_dir=None):
    """The weight vector of a Fig. 7 instance: its input file's curve, else the
    name's code (`rbg-fig7_w1hh1`: (1, 0.5, 0.5, 1); h = 1/2)."""
    p = _resolve(row_file, results_dir)
    if p:
        try:
            curves = plot_mesh.load_curves(p)
            if len(curves) == 1:
                poles, w, _ = curves[0]
                return tuple(float(x) for x in (w or [1.0] * len(poles)))
        except (OSError, ValueError, KeyError, IndexError, TypeError):
            pass
    code = str(instance).rsplit("_w", 1)[-1]
    table = {"1": 1.0, "h": 0.5, "2": 2.0}
    if code and all(ch in table for ch in code):
        return tuple(table[ch] for ch in code)
    return None


def _wtxt(w):
    return "(" + ", ".join(f"{x:g}" for x in w) + ")"


# --- cells --------------------------------------------------------------------

def _failure_text(r):
    kind = r.failure_kind if isinstance(r.failure_kind, str) else "?"
    step = r.failed_step if isinstance(r.failed_step, str) and r.failed_step != kind else None
    where = f"{kind}, {step}" if step else kind
    reason = r.reason if isinstance(r.reason, str) and r.reason else "no reason recorded"
    return f"failed ({where}): {reason}"


def make_cell(row, what, bguard):
    """A figure cell from a row (or None = not run): status 'drawn', 'failed',
    'not run', 'no mesh' or 'cannot draw', and the text that says so."""
    cell = {"what": what, "row": row, "status": None, "text": "", "mesh": None, "curves": None, "mips": None,
            "mips_source": None}
    if row is None:
        cell.update(status="not run", text="not run (no such run in these results)")
        return cell
    rdir = row.results
    curves_path = _resolve(row.file, rdir)
    if curves_path:
        try:
            cell["curves"] = plot_mesh.load_curves(curves_path)
        except (OSError, ValueError, KeyError, TypeError):
            cell["curves"] = None
    if row.outcome != "success":
        cell.update(status="failed", text=_failure_text(row))
        return cell
    mesh_path = row.mesh_file if isinstance(row.mesh_file, str) and os.path.exists(row.mesh_file) else None
    if not mesh_path:
        cell.update(status="no mesh", text=f"meshed ({_int(row.elements)} elements, {row.verdict}); "
                                           f"mesh not saved (bench --save-meshes)")
        return cell
    try:
        mesh = json.load(open(mesh_path))
        mips, src = element_mips(mesh, mesh_path, curves_path, bguard, row.backend)
    except (OSError, ValueError, KeyError, TypeError, IndexError) as e:
        cell.update(status="cannot draw", text=f"meshed, cannot draw: {e}")
        return cell
    cell.update(status="drawn", mesh=mesh, mips=mips, mips_source=src)
    return cell


def _int(x):
    try:
        return int(x)
    except (TypeError, ValueError):
        return "?"


def _bis(row):
    b1, b2 = row.bisections_step1, row.bisections_step2
    return f"{_int(b1)}+{_int(b2)}"


def _curved_only(mesh, values):
    curved = mesh.get("curved") or [0] * len(mesh["control_points"])
    keep = [t for t, c in enumerate(curved) if c]
    sub = {"degree": mesh["degree"], "control_points": [mesh["control_points"][t] for t in keep]}
    if mesh.get("weights"):
        sub["weights"] = [mesh["weights"][t] for t in keep]
    return sub, [values[t] for t in keep]


def _finite_max(values):
    f = [x for x in values if x is not None and math.isfinite(x)]
    return max(f) if f else None


def _cmap():
    # over: E_conf = +inf (det J <= 0 at a sample point) or beyond the scale; bad: no value.
    return matplotlib.colormaps["Reds"].with_extremes(over="#2b0000", bad="#9e9e9e")


def _norm(values):
    hi = max([x for x in values if x is not None and math.isfinite(x)] + [E_MIN * 1.01])
    return LogNorm(vmin=E_MIN, vmax=max(hi, E_MIN * 1.01))


def _plot_values(values, norm):
    out = []
    for x in values:
        if x is None:
            out.append(np.nan)
        elif not math.isfinite(x):
            out.append(norm.vmax * 10)
        else:
            out.append(x)
    return out


def _cell_text(ax, text, colour):
    ax.text(0.5, 0.03, "\n".join(textwrap.wrap(text, 34)), transform=ax.transAxes, ha="center", va="bottom",
            fontsize=6, color=colour, zorder=10,
            bbox=dict(boxstyle="round", fc="white", ec=colour, lw=0.6, alpha=0.9))


def _draw(ax, cell, norm, cmap, curved_only=False, iso=2, samples=20):
    """Draws a cell; returns its data limits ((x0, y0), (x1, y1)) or None."""
    if cell["status"] == "drawn":
        mesh, vals = cell["mesh"], cell["mips"]
        if curved_only:
            mesh, vals = _curved_only(mesh, vals)
        plot_mesh.draw(mesh, cell["curves"], ax=ax, iso=iso, values=_plot_values(vals, norm), norm=norm, cmap=cmap,
                       samples=samples, edge_lw=0.5, iso_lw=0.2, curve_lw=1.0)
        return ax.dataLim.get_points()
    if cell["curves"]:
        plot_mesh.draw({"degree": 1, "control_points": []}, cell["curves"], ax=ax, iso=0, curve_lw=0.8)
    ax.axis("off")
    colour = "#b00000" if cell["status"] in ("failed", "cannot draw") else "#555555"
    _cell_text(ax, cell["text"], colour)
    return None


def _mips_source_note(cells):
    srcs = [c["mips_source"] for c in cells if c["status"] == "drawn"]
    if not srcs:
        return "No mesh drawn"
    v, p = srcs.count("verifier"), srcs.count("python")
    parts = []
    if v:
        parts.append(f"{v} mesh{'es' if v > 1 else ''} from the verifier (bguard verify --report, "
                     f"elements[].max_conformal_distortion)")
    if p:
        parts.append(f"{p} mesh{'es' if p > 1 else ''} computed in Python (reports/rbg_figures.py python_mips, "
                     f"the verifier's formula)")
    return "MIPS per element: " + "; ".join(parts)


def _status_text(cell, curved_only):
    r = cell["row"]
    if cell["status"] != "drawn":
        return cell["text"]
    vals = cell["mips"]
    if curved_only:
        vals = _curved_only(cell["mesh"], vals)[1]
    m = _finite_max(vals)
    inf = sum(1 for x in vals if x is not None and not math.isfinite(x))
    s = f"{r.verdict}; max MIPS {m:.3g}" if m is not None else f"{r.verdict}"
    return s + (f", {inf} with det J <= 0 at a sample" if inf else "")


# --- Fig. 7 -------------------------------------------------------------------

def fig7_cells(df, bguard):
    """({construction: [[cell per o-point] per weight vector]}, the mu used, the
    instances matched to no weight vector of the figure)."""
    d = df[df.dataset == FIG7]
    mu = _preferred_mu(df, FIG7)
    by_w = {}
    for r in d.drop_duplicates("instance").itertuples(index=False):
        w = instance_weights(r.file, r.instance, r.results)
        if w is not None:
            by_w.setdefault(tuple(w), r.instance)
    present = set(d.construction.dropna()) | set(d[d.construction == "auto"].construction_used.dropna())
    constructions = ["rbg"] + [c for c in FIG7_CONSTRUCTIONS[1:] if c in present]
    unmatched = sorted(set(d.instance.dropna()) - set(by_w.values()))
    grids = {}
    for c in constructions:
        grid = []
        for w in FIG7_WEIGHTS:
            inst = by_w.get(w)
            row = []
            for o in FIG7_O_POINTS:
                r = pick(df, FIG7, inst, c, o, mu) if inst is not None else None
                cell = make_cell(r, {"construction": c, "weights": w, "o_point": o, "instance": inst, "mu": mu},
                                 bguard)
                row.append(cell)
            grid.append(row)
        grids[c] = grid
    return grids, mu, unmatched


def _fig7_row_limits(grids):
    """Per weight vector: ((x0, x1), (y0, y1)) over the drawn cells of that row in
    every grid (one scale per row, comparable across o and constructions), or None."""
    out = []
    for i in range(len(FIG7_WEIGHTS)):
        boxes = []
        for grid in grids.values():
            for cell in grid[i]:
                if cell["status"] == "drawn":
                    cps, _ = plot_mesh.mesh_arrays(_curved_only(cell["mesh"], cell["mips"])[0])
                    if len(cps):
                        boxes.append((cps[..., 0].min(), cps[..., 1].min(), cps[..., 0].max(), cps[..., 1].max()))
                if cell["curves"]:
                    poles = np.array([p for c in cell["curves"] for p in c[0]], float)
                    boxes.append((poles[:, 0].min(), poles[:, 1].min(), poles[:, 0].max(), poles[:, 1].max()))
        if not boxes:
            out.append(None)
            continue
        x0, y0 = min(b[0] for b in boxes), min(b[1] for b in boxes)
        x1, y1 = max(b[2] for b in boxes), max(b[3] for b in boxes)
        px, py = 0.04 * (x1 - x0) + 1e-9, 0.04 * (y1 - y0) + 1e-9
        x0, x1, y0, y1 = x0 - px, x1 + px, y0 - py, y1 + py
        # One width / height ratio for every cell, so that every cell box has the same size.
        cx, cy, wd, ht = (x0 + x1) / 2, (y0 + y1) / 2, x1 - x0, y1 - y0
        wd, ht = max(wd, ht * FIG7_CELL_RATIO), max(ht, wd / FIG7_CELL_RATIO)
        out.append(((cx - wd / 2, cx + wd / 2), (cy - ht / 2, cy + ht / 2)))
    return out


def fig7(doc, df, bguard):
    doc.h(2, "Fig. 7: weights x point o (single curved elements)")
    grids, mu, unmatched = fig7_cells(df, bguard)
    missing = [c for c in FIG7_CONSTRUCTIONS[1:] if c not in grids]
    cells = [c for g in grids.values() for row in g for c in row]
    allv = []
    for c in cells:
        if c["status"] == "drawn":
            allv += _curved_only(c["mesh"], c["mips"])[1]
    norm, cmap = _norm(allv), _cmap()
    doc.p(f"The cubic (0,0),(1,1),(2,-1),(3,0) of RBG Fig. 7 (dataset {FIG7}), mu = {mu}: rows are the paper's "
          f"weight vectors (top to bottom), columns the point o (left to right as in the paper: "
          f"{', '.join(FIG7_O_POINTS)}). Each drawn cell shows the curved elements of the run's mesh (both sides "
          f"of the curve; the straight elements of the bounding-box domain are not drawn) on the red input curve, "
          f"coloured by the element's MIPS distortion E_conf (maximum over the element's sample points; 2 = "
          f"conformal, white) on one logarithmic colour scale for every grid below, and at one length scale per row (the "
          f"same in every grid); the title gives the curved elements, "
          f"the bisections of steps 1+2 and the largest E_conf. Cells of runs that failed say so with the run's "
          f"reason. {len(cells)} cells, {sum(c['status'] == 'drawn' for c in cells)} drawn, "
          f"{sum(c['status'] == 'failed' for c in cells)} failed, "
          f"{sum(c['status'] not in ('drawn', 'failed') for c in cells)} not run or without a saved mesh.")
    if unmatched:
        doc.note(f"{FIG7} instances in these results whose weights are none of the figure's (or whose input file "
                 f"is not readable), left out of the grid: {', '.join(unmatched)}.")
    if missing:
        doc.note(f"{', '.join(missing)}: no runs on {FIG7} in these results (bguard bench run --datasets "
                 f".../{FIG7} --constructions rbg,rbg-conepair,rbg-visibility --o-points "
                 f"midpoint,p0,below-w,below-half-w --save-meshes 5).")
    row_lims = _fig7_row_limits(grids)
    for c, grid in grids.items():
        fig, axes = plt.subplots(len(FIG7_WEIGHTS), len(FIG7_O_POINTS), figsize=(12, 11), squeeze=False,
                                 layout="constrained")
        for i, row in enumerate(grid):
            for j, cell in enumerate(row):
                ax = axes[i][j]
                if _draw(ax, cell, norm, cmap, curved_only=True, iso=2) is not None:
                    r = cell["row"]
                    m = _finite_max(_curved_only(cell["mesh"], cell["mips"])[1])
                    cert = "" if r.verdict in ("certified", "certified_rounded") else f", {r.verdict}"
                    ax.set_title(f"{_int(r.curved_elements)} curved, bis. {_bis(r)}, "
                                 f"max E {m:.3g}{cert}" if m is not None else f"{_int(r.curved_elements)} curved",
                                 fontsize=7)
                if row_lims[i] is not None:
                    ax.set_xlim(*row_lims[i][0])
                    ax.set_ylim(*row_lims[i][1])
                if i == 0:
                    ax.set_title(f"o = {FIG7_O_POINTS[j]}\n" + ax.get_title(), fontsize=7)
            axes[i][0].text(-0.04, 0.5, f"w = {_wtxt(FIG7_WEIGHTS[i])}", transform=axes[i][0].transAxes,
                            ha="right", va="center", fontsize=8, rotation=90)
        fig.suptitle(f"RBG Fig. 7 analogue, construction {c}, mu {mu}", fontsize=10)
        fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes.ravel().tolist(), shrink=0.6, extend="max",
                     label="MIPS distortion E_conf (max per element)")
        gcells = [x for row in grid for x in row]
        doc.image(fig, f"rbg_fig7_{c.replace('-', '_')}",
                  f"RBG Fig. 7 analogue, construction {c}: {len(gcells)} cells "
                  f"({sum(x['status'] == 'drawn' for x in gcells)} drawn, "
                  f"{sum(x['status'] == 'failed' for x in gcells)} failed); curved elements coloured by MIPS "
                  f"distortion (shared scale, dark red: beyond it or +inf). {_mips_source_note(gcells)}.", dpi=100)
        plt.close(fig)
    rows = []
    for c in cells:
        r, w = c["row"], c["what"]
        rows.append({"construction": w["construction"], "weights": _wtxt(w["weights"]), "o-point": w["o_point"],
                     "run": r.variant if r is not None else "–",
                     "cell": c["status"],
                     "curved elements": _int(r.curved_elements) if r is not None and r.outcome == "success" else "–",
                     "bisections (1+2)": _bis(r) if r is not None and r.outcome == "success" else "–",
                     "result": _status_text(c, curved_only=True)})
    doc.table(pd.DataFrame(rows), "Fig. 7 cells (max MIPS over the curved elements)", index=False)
    return cells


# --- Fig. 8 -------------------------------------------------------------------

def _panels(doc, cells, name, title, caption, figsize, limits=None, widths=None):
    """One row of whole-mesh panels on one colour scale; limits: per panel
    ((x0, x1), (y0, y1)) or None (the whole mesh)."""
    allv = [x for c in cells if c["status"] == "drawn" for x in c["mips"]]
    norm, cmap = _norm(allv), _cmap()
    fig, axes = plt.subplots(1, len(cells), figsize=figsize, squeeze=False, layout="constrained",
                             gridspec_kw={"width_ratios": widths} if widths else None)
    for k, (ax, c) in enumerate(zip(axes[0], cells)):
        _draw(ax, c, norm, cmap, iso=3, samples=24)
        r = c["row"]
        head = c["what"]["label"]
        if c["status"] == "drawn":
            m = _finite_max(c["mips"])
            ax.set_title(f"{head}\n{_int(r.elements)} elements ({_int(r.curved_elements)} curved), bisections "
                         f"{_bis(r)}, {r.verdict}" + (f", max E {m:.3g}" if m is not None else ""), fontsize=8)
        else:
            ax.set_title(head, fontsize=8)
        if limits and limits[k] is not None:
            ax.set_xlim(*limits[k][0])
            ax.set_ylim(*limits[k][1])
    fig.suptitle(title, fontsize=10)
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes.ravel().tolist(), shrink=0.8, extend="max",
                 label="MIPS distortion E_conf (max per element)")
    doc.image(fig, name, caption + " " + _mips_source_note(cells[:1] if limits else cells) + ".", dpi=100)
    plt.close(fig)


def _curves_box(curves, pad_y):
    """((x0, x1), (y0, y1)) around the curves' control polygons, y padded by pad_y
    times the width of the box (so that tall elements show where they start)."""
    poles = np.array([p for c in curves for p in c[0]], float)
    x0, x1 = poles[:, 0].min(), poles[:, 0].max()
    y0, y1 = poles[:, 1].min(), poles[:, 1].max()
    px = 0.03 * (x1 - x0)
    py = pad_y * (x1 - x0)
    return (x0 - px, x1 + px), (y0 - py, y1 + py)


def _hw_elements(mesh):
    """Per curved element with a curve edge: (curve, t0, t1, height / width), in doubles."""
    num = plot_mesh.num
    verts = [(num(p[0]), num(p[1])) for p in mesh["vertices"]]
    out = []
    for ce in mesh.get("curve_edges", []):
        t = ce["triangle"]
        if not (mesh.get("curved") or [0] * (t + 1))[t]:
            continue
        tri = mesh["triangles"][t]
        e = ce["edge"]
        a, b, c = verts[tri[e]], verts[tri[(e + 1) % 3]], verts[tri[(e + 2) % 3]]
        ab = math.hypot(b[0] - a[0], b[1] - a[1])
        h = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / ab if ab > 0 else float("nan")
        out.append((ce["curve"], num(ce["t0"]), num(ce["t1"]), t, h / ab if ab > 0 else float("nan")))
    return out


def fig8(doc, df, bguard):
    doc.h(2, "Fig. 8: circle and ellipse, mu = 0.01 and mu = 0.1")
    cells = []
    for mu in FIG8_MUS:
        r = pick(df, FIG8, None, "rbg", "midpoint", mu)
        cells.append(make_cell(r, {"mu": mu, "label": f"mu = {float(mu):g}"}, bguard))
    doc.p(f"The region between an ellipse and a circle (dataset {FIG8}, 8 exact rational quadratics), construction "
          f"rbg, point o = midpoint, at mu = 0.01 (left) and mu = 0.1 (right); every element coloured by its MIPS "
          f"distortion on one logarithmic scale for both.")
    _panels(doc, cells, "rbg_fig8", "RBG Fig. 8 analogue (construction rbg)",
            "RBG Fig. 8 analogue: mu = 0.01 (left), mu = 0.1 (right); input curves red, iso-curves blue.",
            (12, 5))
    rows = []
    for c in cells:
        r = c["row"]
        ok = r is not None and r.outcome == "success"
        rows.append({"mu": c["what"]["mu"], "run": r.variant if r is not None else "–", "cell": c["status"],
                     "elements": _int(r.elements) if ok else "–",
                     "curved elements": _int(r.curved_elements) if ok else "–",
                     "bisections (1+2)": _bis(r) if ok else "–",
                     "h/w max": r.hw_max if ok else float("nan"), "h/w mean": r.hw_mean if ok else float("nan"),
                     "result": _status_text(c, curved_only=False)})
    doc.table(pd.DataFrame(rows), "Fig. 8 runs (h/w: height over width of the curved elements, bench row)",
              index=False)
    doc.p(fig8_claim(cells))
    return cells


def fig8_claim(cells):
    """The paper's remark on Fig. 8 (larger mu: taller elements, more bisections), tested on the two runs."""
    lo, hi = (c["row"] for c in cells)
    if lo is None or hi is None or lo.outcome != "success" or hi.outcome != "success":
        return ("RBG Sec. 5 on Fig. 8 (a larger mu gives taller elements which need more bisections): not testable "
                "on these results (both runs must have succeeded).")
    b_lo = (lo.bisections_step1 or 0) + (lo.bisections_step2 or 0)
    b_hi = (hi.bisections_step1 or 0) + (hi.bisections_step2 or 0)
    taller = hi.hw_mean > lo.hw_mean
    more = b_hi > b_lo
    verdict = "supported" if (taller and more) else ("partly supported" if (taller or more) else "not supported")
    return (f"RBG Sec. 5 on Fig. 8 (a larger mu gives taller elements which need more bisections): {verdict} by "
            f"these runs: curved-element height/width mean {hi.hw_mean:.3g} at mu 0.1 vs {lo.hw_mean:.3g} at "
            f"mu 0.01 ({'taller' if taller else 'not taller'}), bisections of steps 1+2 {int(b_hi)} vs {int(b_lo)} "
            f"({'more' if more else 'not more'}).")


# --- Fig. 10 ------------------------------------------------------------------

def fig10(doc, df, bguard):
    doc.h(2, "Fig. 10: zig-zag curves with inner weights 1e-3 .. 1e3")
    mu = _preferred_mu(df, FIG10)
    r = pick(df, FIG10, None, "rbg", "midpoint", mu)
    cell = make_cell(r, {"mu": mu, "label": f"mu = {float(mu):g}" if _is_num(mu) else f"mu = {mu}"}, bguard)
    doc.p(f"Seven consecutive rational cubics with the same zig-zag control polygon (dataset {FIG10}), inner "
          f"weights 1e-3 (left) to 1e3 (right), construction rbg, o = midpoint, mu = {mu}; every element coloured "
          f"by its MIPS distortion. (The generator's Fig. 9 instances, rbg-fig9-spiral and rbg-fig9-gear, are not "
          f"part of this section; the sample meshes below may show them.)")
    if cell["status"] == "drawn" and cell["curves"]:
        zoom = dict(cell, what=dict(cell["what"], label=cell["what"]["label"] + ", near the curves"))
        whole = dict(cell, what=dict(cell["what"], label=cell["what"]["label"] + ", whole mesh"))
        _panels(doc, [zoom, whole], "rbg_fig10", "RBG Fig. 10 analogue (construction rbg)",
                "RBG Fig. 10 analogue: near the curves (left; the taller elements are cut) and the whole mesh "
                "(right); input curves red (inner weights 1e-3 .. 1e3 left to right), iso-curves blue.",
                (14, 4.5), limits=[_curves_box(cell["curves"], 0.12), None], widths=[3, 1])
    else:
        _panels(doc, [cell], "rbg_fig10", "RBG Fig. 10 analogue (construction rbg)",
                "RBG Fig. 10 analogue: input curves red (inner weights 1e-3 .. 1e3 left to right).", (8, 4))
    if cell["status"] != "drawn":
        doc.p(f"Fig. 10 run: {cell['text']}.")
        return [cell]
    per = {}
    for curve, t0, t1, t, hw in _hw_elements(cell["mesh"]):
        p = per.setdefault(curve, {"pieces": set(), "curved": 0, "hw": [], "mips": []})
        p["pieces"].add((min(t0, t1), max(t0, t1)))
        p["curved"] += 1
        p["hw"].append(hw)
        p["mips"].append(cell["mips"][t])
    rows = []
    for k in sorted(per):
        p = per[k]
        w = None
        if cell["curves"] and k < len(cell["curves"]):
            ws = cell["curves"][k][1]
            w = ws[1] if ws else 1.0
        rows.append({"curve": k, "inner weight": w if w is not None else float("nan"), "pieces": len(p["pieces"]),
                     "curved elements": p["curved"], "h/w max": max(p["hw"]), "MIPS max": _finite_max(p["mips"])})
    t = pd.DataFrame(rows)
    doc.table(t, "Fig. 10 per input curve: pieces after bisection, curved elements, height/width of its curved "
                 "elements (tip distance from the chord over the chord length), largest MIPS", index=False)
    doc.p(fig10_claim(t))
    return [cell]


def _is_num(x):
    try:
        float(x)
        return True
    except (TypeError, ValueError):
        return False


def fig10_claim(t):
    """The paper's remark on Fig. 10 (larger weights: taller elements, more bisections), tested per curve."""
    t = t.dropna(subset=["inner weight"]).sort_values("inner weight")
    if len(t) < 2:
        return "RBG Sec. 5 on Fig. 10: not testable (fewer than two curves with known weights)."
    hw = list(t["h/w max"])
    pieces = list(t["pieces"])
    taller = all(b >= a for a, b in zip(hw, hw[1:])) and hw[-1] > hw[0]
    more = all(b >= a for a, b in zip(pieces, pieces[1:])) and pieces[-1] > pieces[0]
    return (f"RBG Sec. 5 on Fig. 10 (larger weights push the auxiliary points away: taller elements, more "
            f"bisections): element height/width max from weight {t['inner weight'].iloc[0]:g} to "
            f"{t['inner weight'].iloc[-1]:g}: {', '.join(f'{x:.3g}' for x in hw)} "
            f"({'increasing' if taller else 'not increasing'}); pieces per curve: "
            f"{', '.join(str(int(x)) for x in pieces)} ({'increasing' if more else 'not increasing'}).")


# --- the section --------------------------------------------------------------

def has_figures(df):
    return bool(len(df)) and bool(df.dataset.isin(FIG_DATASETS).any())


def section(doc, df, bguard=None, source=None):
    """Writes the section into doc; returns {'fig7': cells, 'fig8': cells, 'fig10': cells}."""
    doc.h(1, "RBG figures (RBG Sec. 5: Figs. 7, 8, 10)")
    doc.p(f"Meshes of the `bguard gen rbg-figures` instances from bench runs"
          f"{' in ' + source if source else ''}; the exact backend where both ran. MIPS distortion per element: "
          f"E_conf = tr(J^T J) / det J of the element map composed with the map from the equilateral triangle "
          f"(Hormann & Greiner; verify/quality.hpp), maximum over the element's sample points, from "
          f"`bguard verify --report` when a bguard binary runs "
          f"({'here: ' + bguard if bguard else 'none given or found here'}), else computed in Python with the "
          f"verifier's formula (reports/rbg_figures.py); each picture's caption says which.")
    return {"fig7": fig7(doc, df, bguard), "fig8": fig8(doc, df, bguard), "fig10": fig10(doc, df, bguard)}
