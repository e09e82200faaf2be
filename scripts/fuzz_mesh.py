#!/usr/bin/env python3
"""fuzz_mesh.py -- randomised robustness campaign for `bguard mesh` and `bguard verify`.

Python 3, standard library only.

What it does
------------
For each of --count inputs it picks an input *family* (round robin over
--families), generates a random curve file in the bguard-curves v1 format or
the authors' array format (docs/formats.md), and runs, one process at a time,

    bguard mesh IN -o OUT --backend B --stats S [--mu MU]        for B in --backends
    bguard verify OUT --curves IN --report R                     when meshing succeeded

(15 % of the inputs get a random --mu, 10 % --self-check always, 15 % of the
valid closed-domain inputs --domain bbox.)

Families (each randomised):
  isolated    non-intersecting curves of degree 1..8 (arbitrary double coordinates),
              one per cell of a grid, random rotation / scale / offset
  mixed       mixed degrees 1..12 in one file, authors' types Line / BezierCurve /
              RationalBezier with unit weights (also the misspelt "weigths")
  crop        curves with "paras"/"interval" crops: random crops, a crossing made
              valid by a crop, two crops of the same poles, curves starting exactly
              ("p/q") at a cropped end point
  loops       closed C0 chains (star-shaped loops, 1..12 curves), holes and islands,
              random orientation and file order, domain closed/auto
  network     branch points: curved triangulations of a jittered grid (boundary,
              interface, feature curves, holes, dangling features; closed or bbox)
              and stars of curves leaving one point
  degenerate  sharp corners (1e-8 .. 1e-40 degrees), sharp spikes in loops,
              almost touching curves (gaps 1e-6 .. 1e-15), end points 1e-12 apart,
              parallel copies at tiny distance, 1e-10 curves next to big ones,
              coordinates scaled to ~1e+-99, mixed 1e-90 / 1e90 clusters, closed domains
              whose hole / interface / feature curve comes within 1e-3 .. 1e-30 of the
              boundary (exact rationals)
  rational    exact "p/q" coordinates and crops, exact rational rotations, gaps
              of 1e-30 that no double can represent
  invalid     crossings, tangential touching, T junctions, overlaps, self loops,
              zero-angle corners, coincident control points, cusps, NaN / Infinity /
              overflow literals, coordinates 1e200 / 1e-200 / 1e101, non-unit or
              non-positive weights, bad crops, single poles, open "closed" domains,
              feature curves outside the closed domain; all must exit 3
  free        unconstrained random control points (validity unknown: exit 3 is fine,
              accepted inputs must mesh)

Validity of every input labelled "valid" is certified by an independent exact
(fractions.Fraction) checker in this script: each curve restricted to its crop
is split into pieces whose control vectors lie in an open half-plane (so the
piece is regular and simple), and every pair of pieces is proven disjoint by
separating directions with subdivision, or, at a permitted shared end point,
by disjoint tangent cones.  Inputs that cannot be certified are regenerated.

Moved copies (issue 11): every valid input that the exact backend meshes is
also meshed, on both backends, as --moved copies (default 4): shifted by
(0, -317), by (1000, 0) and by minus its bounding-box centre (across 0),
scaled by 2^-20 and 2^12 (exact "p/q" arithmetic; the float backend rounds).
They run as family "<family>+moved" with the same checks.

What is flagged as a BUG (input kept in BUGS/ with a README line):
  crash / signal / exit 6; timeout; exit code outside {0,3,4,5}; an output file
  left behind on failure (or stray temporary files); an invalid input accepted;
  a valid input refused (exit 3); exact backend exit 4 on a valid input (reason
  containing "budget" is tagged exact-budget); exact mesh not certified by
  verify; float mesh not certified with `--conformance rounded` (with
  --exact-conformance: failing regularity / continuity, or partition in bbox mode);
  exact and float disagreeing on exit 3; a curve-specific refusal whose message
  does not name an offending curve ("curve N"); verify exit not in {0,1}.
float exit 4 where exact meshes the same input (float-only-failure), unless the reason
is one of the measured unrepresentable kinds (the exact net rounded to doubles certified
irregular, envelopes below the float resolution, the rounded input violating Sec. 3.1):
those are listed in summary.json as "unrepresentable".
Recorded, not flagged: float exit 4 (honest failure, rate and step reported);
with --exact-conformance, float conformance findings (edge_not_on_curve /
coverage / area_mismatch ...), counted per check code.

Usage
-----
  python3 scripts/fuzz_mesh.py --out out/fuzz --seed 1 --count 300 --timeout 60 --backends exact,float

Options: --bin bguard binary (default build/bin/bguard); --out work directory (cases/, bugs/, summary.json);
--seed RNG seed (the campaign is reproducible); --count number of inputs;
--timeout seconds per bguard process; --backends comma list; --families comma
list (default all); --time-budget stop starting new inputs after this many
seconds; --keep-meshes keep mesh files of passing cases; --bugs-dir override.
"""

import argparse
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time
from fractions import Fraction as F

# ----------------------------------------------------------------------------
# exact geometry helpers (Fraction)
# ----------------------------------------------------------------------------


def fr(v):
    if isinstance(v, F):
        return v
    if isinstance(v, bool):
        raise TypeError(v)
    if isinstance(v, (int, float)):
        return F(v)
    if isinstance(v, str):
        return F(v)
    raise TypeError(repr(v))


def fpt(p):
    return (fr(p[0]), fr(p[1]))


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1]


def bez_split(P, t):
    """de Casteljau: (left, right) control polygons of P split at t."""
    left = [P[0]]
    right = [P[-1]]
    cur = list(P)
    s = 1 - t
    while len(cur) > 1:
        cur = [(s * cur[i][0] + t * cur[i + 1][0], s * cur[i][1] + t * cur[i + 1][1]) for i in range(len(cur) - 1)]
        left.append(cur[0])
        right.append(cur[-1])
    right.reverse()
    return left, right


def bez_eval(P, t):
    return bez_split(P, t)[0][-1]


def bez_restrict(P, a, b):
    P = list(P)
    if b != 1:
        P = bez_split(P, b)[0]
    if a != 0:
        P = bez_split(P, a / b)[1]
    return P


def open_halfplane_dir(vecs):
    """A direction u with u.v > 0 for all v in vecs, or None (exact, complete)."""
    if not vecs or any(v[0] == 0 and v[1] == 0 for v in vecs):
        return None
    rots = [(-v[1], v[0]) for v in vecs]
    cands = list(vecs)
    for r in rots:
        cands.append(r)
        cands.append((-r[0], -r[1]))
    n = len(rots)
    for i in range(n):
        for j in range(i + 1, n):
            for s1 in (1, -1):
                for s2 in (1, -1):
                    cands.append((s1 * rots[i][0] + s2 * rots[j][0], s1 * rots[i][1] + s2 * rots[j][1]))
    for u in cands:
        if all(dot(u, v) > 0 for v in vecs):
            return u
    return None


def legs(P):
    return [sub(P[i + 1], P[i]) for i in range(len(P) - 1)]


def is_monotone(P):
    return open_halfplane_dir(legs(P)) is not None


def bbox(P):
    xs = [p[0] for p in P]
    ys = [p[1] for p in P]
    return min(xs), min(ys), max(xs), max(ys)


def separated(A, B):
    ax0, ay0, ax1, ay1 = bbox(A)
    bx0, by0, bx1, by1 = bbox(B)
    if ax1 < bx0 or bx1 < ax0 or ay1 < by0 or by1 < ay0:
        return True
    dirs = []
    for P in (A, B):
        for c in (sub(P[-1], P[0]), sub(P[1], P[0]), sub(P[-1], P[-2])):
            if c != (0, 0):
                dirs.append((-c[1], c[0]))
    for d in dirs:
        pa = [dot(d, p) for p in A]
        pb = [dot(d, p) for p in B]
        if max(pa) < min(pb) or max(pb) < min(pa):
            return True
    return False


def in_arc(v, amin, amax):
    c1 = cross(amin, v)
    c2 = cross(v, amax)
    if c1 < 0 or c2 < 0:
        return False
    if c1 == 0 and dot(amin, v) < 0:
        return False
    if c2 == 0 and dot(amax, v) < 0:
        return False
    return True


def cone(vecs):
    """(amin, amax) extreme vectors of a pointed set of vectors, or None."""
    if open_halfplane_dir(vecs) is None:
        return None
    amin = amax = None
    for v in vecs:
        if all(cross(v, w) >= 0 for w in vecs):
            amin = v
        if all(cross(w, v) >= 0 for w in vecs):
            amax = v
    if amin is None or amax is None:
        return None
    return amin, amax


class Piece:
    __slots__ = ("P", "curve", "s0", "s1", "end_is_curve_end")

    def __init__(self, P, curve, s0, s1, ends):
        self.P, self.curve, self.s0, self.s1, self.end_is_curve_end = P, curve, s0, s1, ends

    def end(self, e):
        return self.P[0] if e == 0 else self.P[-1]

    def split(self):
        l, r = bez_split(self.P, F(1, 2))
        m = (self.s0 + self.s1) / 2
        return (Piece(l, self.curve, self.s0, m, (self.end_is_curve_end[0], False)),
                Piece(r, self.curve, m, self.s1, (False, self.end_is_curve_end[1])))

    def size(self):
        x0, y0, x1, y1 = bbox(self.P)
        return max(x1 - x0, y1 - y0)


class Undecided(Exception):
    pass


class Intersect(Exception):
    pass


def end_vectors(pc, e):
    P = pc.P if e == 0 else pc.P[::-1]
    return [sub(q, P[0]) for q in P[1:]]


def permitted(a, ea, b, eb, closed):
    if a.curve != b.curve:
        return a.end_is_curve_end[ea] and b.end_is_curve_end[eb]
    # same curve: adjacent pieces, or the two ends of a closed curve
    pa = a.s0 if ea == 0 else a.s1
    pb = b.s0 if eb == 0 else b.s1
    if pa == pb:
        return True
    return closed[a.curve] and {pa, pb} == {F(0), F(1)}


def pair_check(a, b, closed, budget, maxd=170, maxd_shared=420):
    stack = [(a, b, 0)]
    while stack:
        a, b, d = stack.pop()
        budget[0] -= 1
        if budget[0] < 0:
            raise Undecided("pair budget")
        shared = [(ea, eb) for ea in (0, 1) for eb in (0, 1) if a.end(ea) == b.end(eb)]
        if not shared:
            if separated(a.P, b.P):
                continue
            if d > maxd:
                raise Undecided("separation depth")
            if a.size() >= b.size():
                a0, a1 = a.split()
                stack.append((a0, b, d + 1))
                stack.append((a1, b, d + 1))
            else:
                b0, b1 = b.split()
                stack.append((a, b0, d + 1))
                stack.append((a, b1, d + 1))
            continue
        for ea, eb in shared:
            if not permitted(a, ea, b, eb, closed):
                raise Intersect("curves %d/%d meet at a non-end point" % (a.curve, b.curve))
        if len(shared) == 1:
            ea, eb = shared[0]
            ca = cone(end_vectors(a, ea))
            cb = cone(end_vectors(b, eb))
            if ca and cb and not in_arc(cb[0], ca[0], ca[1]) and not in_arc(ca[0], cb[0], cb[1]):
                continue
        if d > maxd_shared:
            raise Undecided("shared end point depth (zero angle?)")
        a0, a1 = a.split()
        b0, b1 = b.split()
        for x in (a0, a1):
            for y in (b0, b1):
                stack.append((x, y, d + 1))


def monotone_pieces(P, curve, closed, maxdepth=14):
    out = []
    stack = [(P, F(0), F(1), 0)]
    while stack:
        Q, s0, s1, d = stack.pop()
        if is_monotone(Q):
            out.append(Piece(Q, curve, s0, s1, (s0 == 0, s1 == 1)))
            continue
        if d >= maxdepth:
            raise Undecided("curve %d: no monotone decomposition (irregular?)" % curve)
        l, r = bez_split(Q, F(1, 2))
        m = (s0 + s1) / 2
        stack.append((l, s0, m, d + 1))
        stack.append((r, m, s1, d + 1))
    out.sort(key=lambda p: p.s0)
    return out


def certify(curves, budget=60000):
    """Exact certificate of BG Sec. 3.1 (a)(b)(c) for generator curves.
    Returns (True, '') or (False, reason)."""
    try:
        pieces = []
        closed = []
        for i, c in enumerate(curves):
            P = [fpt(p) for p in c["poles"]]
            iv = c.get("interval")
            if iv is not None:
                P = bez_restrict(P, fr(iv[0]), fr(iv[1]))
            closed.append(P[0] == P[-1])
            pieces.extend(monotone_pieces(P, i, None))
        boxes = [bbox(p.P) for p in pieces]
        bud = [budget]
        for i in range(len(pieces)):
            bi = boxes[i]
            for j in range(i + 1, len(pieces)):
                bj = boxes[j]
                if bi[2] < bj[0] or bj[2] < bi[0] or bi[3] < bj[1] or bj[3] < bi[1]:
                    continue
                pair_check(pieces[i], pieces[j], closed, bud)
        return True, ""
    except Undecided as e:
        return False, "undecided: %s" % e
    except Intersect as e:
        return False, "intersect: %s" % e


# ----------------------------------------------------------------------------
# output formatting
# ----------------------------------------------------------------------------


def qstr(x):
    x = fr(x)
    return str(x.numerator) if x.denominator == 1 else "%d/%d" % (x.numerator, x.denominator)


def num_out(v):
    if isinstance(v, F):
        return qstr(v)
    if isinstance(v, float):
        if v == int(v) and abs(v) < 2 ** 53 and rnd_global.random() < 0.3:
            return int(v)
        return v
    return v


def pt_out(p):
    return [num_out(p[0]), num_out(p[1])]


def write_input(path, curves, fmt, domain="auto", raw=None):
    """curves: list of dicts {poles, id, role, interval, weights, weights_key, type}."""
    if raw is not None:
        with open(path, "w") as f:
            f.write(raw)
        return
    if fmt == "authors":
        doc = []
        for c in curves:
            o = {}
            typ = c.get("type")
            if typ is None:
                typ = "BezierCurve"
                if c.get("weights") is not None:
                    typ = "RationalBezier"
            o["type"] = typ
            if typ == "Line" and len(c["poles"]) == 2 and c.get("interval") is None:
                o["start"] = pt_out(c["poles"][0])
                o["end"] = pt_out(c["poles"][1])
            else:
                if typ == "Line":
                    o["type"] = "BezierCurve"
                o["poles"] = [pt_out(p) for p in c["poles"]]
            if c.get("weights") is not None:
                o[c.get("weights_key", "weights")] = [num_out(w) for w in c["weights"]]
            if c.get("interval") is not None:
                o["paras"] = [num_out(t) for t in c["interval"]]
            if c.get("id") is not None:
                o["curve_id"] = c["id"]
            doc.append(o)
    else:
        cs = []
        for c in curves:
            o = {}
            if c.get("id") is not None:
                o["id"] = c["id"]
            o["role"] = c.get("role", "boundary")
            o["poles"] = [pt_out(p) for p in c["poles"]]
            if c.get("weights") is not None:
                o["weights"] = [num_out(w) for w in c["weights"]]
            if c.get("interval") is not None:
                o["interval"] = [num_out(t) for t in c["interval"]]
            cs.append(o)
        doc = {"format": "bguard-curves", "version": 1, "domain": domain, "curves": cs}
    with open(path, "w") as f:
        json.dump(doc, f, indent=None if rnd_global.random() < 0.5 else 1)
        f.write("\n")


rnd_global = random.Random(0)

# ----------------------------------------------------------------------------
# generators
# ----------------------------------------------------------------------------


class Gen:
    """Base: returns a case dict:
    {family, variant, curves, fmt, domain, expect: valid|invalid|unknown,
     offending: [curve indices] or None (file level), raw: text or None, note}"""


def rdouble(rng, lo, hi):
    return rng.uniform(lo, hi)


def log_uniform(rng, lo_exp, hi_exp):
    return 10.0 ** rng.uniform(lo_exp, hi_exp)


def local_monotone(rng, deg, turn=None):
    """Control points (floats) of a curve monotone in x, x from 0 to 1."""
    if turn is None:
        turn = rng.choice([0.3, 0.8, 1.2, 1.45, 1.55])
    pts = [(0.0, 0.0)]
    style = rng.random()
    for i in range(deg):
        if style < 0.15:
            phi = rng.uniform(-turn, turn)  # zigzag
        elif style < 0.3:
            phi = 0.0 if rng.random() < 0.5 else rng.uniform(-0.05, 0.05)  # almost straight
        else:
            # smooth turning: angles increasing from -turn to turn (convex) or S shape
            a = -turn + 2 * turn * (i + rng.uniform(0.2, 0.8)) / deg
            phi = a if rng.random() < 0.8 else -a
        ln = rng.uniform(0.05, 1.0)
        x, y = pts[-1]
        pts.append((x + ln * math.cos(phi), y + ln * math.sin(phi)))
    w = pts[-1][0] - pts[0][0]
    return [(p[0] / w, p[1] / w) for p in pts]


def place_in_box(rng, pts, box, fill=None, angle=None):
    """Rotate pts by a random angle and fit into box=(x0,y0,x1,y1) (floats)."""
    if angle is None:
        angle = rng.uniform(0, 2 * math.pi)
    c, s = math.cos(angle), math.sin(angle)
    r = [(c * x - s * y, s * x + c * y) for x, y in pts]
    xs = [p[0] for p in r]
    ys = [p[1] for p in r]
    w = max(xs) - min(xs)
    h = max(ys) - min(ys)
    bw, bh = box[2] - box[0], box[3] - box[1]
    if fill is None:
        fill = rng.uniform(0.3, 1.0)
    sc = fill * min(bw / w if w > 0 else 1e300, bh / h if h > 0 else 1e300)
    if sc > 1e300:
        sc = fill * min(bw, bh)
    ox = box[0] + rng.uniform(0, bw - sc * w) - sc * min(xs)
    oy = box[1] + rng.uniform(0, bh - sc * h) - sc * min(ys)
    return [(ox + sc * x, oy + sc * y) for x, y in r]


def random_transform(rng, scale_exp=(-3, 3), offset=1e3, rotate=True):
    ang = rng.uniform(0, 2 * math.pi) if rotate else 0.0
    sc = log_uniform(rng, *scale_exp)
    ox = rng.uniform(-offset, offset) if offset else 0.0
    oy = rng.uniform(-offset, offset) if offset else 0.0
    c, s = math.cos(ang), math.sin(ang)

    def T(p):
        x, y = float(p[0]), float(p[1])
        return (ox + sc * (c * x - s * y), oy + sc * (s * x + c * y))
    return T


def apply(T, curves):
    for c in curves:
        c["poles"] = [T(p) for p in c["poles"]]


def in_range(curves):
    for c in curves:
        for p in c["poles"]:
            for v in p:
                if v == 0:
                    continue
                a = abs(fr(v))
                if a < F(1e-100) or a > F(1e100):
                    return False
    return True


def gen_isolated(rng, degrees=None, max_cells=4):
    rows, cols = rng.randint(1, max_cells), rng.randint(1, max_cells)
    base = log_uniform(rng, -3, 3)
    cw, ch = base * rng.uniform(0.5, 2), base * rng.uniform(0.5, 2)
    ox, oy = rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)
    curves = []
    k = 0
    for i in range(cols):
        for j in range(rows):
            if rng.random() < 0.15 and (i, j) != (0, 0):
                continue
            deg = degrees[k % len(degrees)] if degrees else rng.randint(1, 8)
            k += 1
            m = 0.08 * min(cw, ch)
            box = (ox + i * cw + m, oy + j * ch + m, ox + (i + 1) * cw - m, oy + (j + 1) * ch - m)
            curves.append({"poles": place_in_box(rng, local_monotone(rng, deg), box), "id": "c%d" % len(curves)})
    return curves


def fam_isolated(rng):
    curves = gen_isolated(rng)
    for c in curves:
        c["role"] = rng.choice(["boundary", "feature", "boundary"])
    fmt = rng.choice(["authors", "bguard"])
    return dict(variant="grid", curves=curves, fmt=fmt, domain=rng.choice(["auto", "bbox"]), expect="valid")


def fam_mixed(rng):
    degs = list(range(1, 9))
    rng.shuffle(degs)
    if rng.random() < 0.3:
        degs.append(rng.randint(9, 12))
        rng.shuffle(degs)
    curves = gen_isolated(rng, degrees=degs, max_cells=3)
    fmt = "authors" if rng.random() < 0.7 else "bguard"
    for c in curves:
        n = len(c["poles"])
        r = rng.random()
        if n == 2 and r < 0.5:
            c["type"] = "Line"
        elif r < 0.25:
            c["type"] = "RationalBezier"
            c["weights"] = [1] * n
            c["weights_key"] = rng.choice(["weights", "weigths"])
        elif r < 0.35:
            c["weights"] = [1.0] * n
            c["weights_key"] = "weigths"
        if rng.random() < 0.3:
            c["id"] = rng.randint(0, 10 ** 6)
        elif rng.random() < 0.2:
            c["id"] = None
        if fmt == "bguard" and c.get("id") is None:
            c["id"] = "m%d" % rng.randint(0, 999)
    return dict(variant="mixed-degrees", curves=curves, fmt=fmt, domain="auto", expect="valid")


def rand_param(rng):
    r = rng.random()
    if r < 0.5:
        return rng.random()
    if r < 0.8:
        q = rng.choice([3, 7, 10, 1000, 999983, 2 ** 20 + 1])
        return F(rng.randint(0, q), q)
    return rng.choice([0.0, 0.5, 0.25, 1.0])


def rand_interval(rng):
    for _ in range(100):
        a, b = sorted([rand_param(rng), rand_param(rng)])
        if a < b and (b - a) > 1e-6:
            return [a, b]
    return [0.25, 0.75]


def fam_crop(rng):
    v = rng.choice(["random-crops", "crossing-cropped", "same-poles", "crop-shared-end"])
    fmt = rng.choice(["authors", "bguard"])
    if v == "random-crops":
        curves = gen_isolated(rng)
        for c in curves:
            if rng.random() < 0.8:
                c["interval"] = rand_interval(rng)
        return dict(variant=v, curves=curves, fmt=fmt, domain="auto", expect="valid")
    deg = rng.randint(2, 8)
    A = local_monotone(rng, deg)
    ys = [p[1] for p in A]
    xs = [p[0] for p in A]
    AP = [fpt(p) for p in A]
    if v == "crossing-cropped":
        cx = rng.uniform(0.3, 0.7)
        big = (max(ys) - min(ys)) + 1.0
        B = [(cx, min(ys) - big * rng.uniform(0.1, 1)), (cx, max(ys) + big * rng.uniform(0.1, 1))]
        # find t with x_A(t) = cx (x monotone) numerically, crop a bit before
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = (lo + hi) / 2
            if float(bez_eval(AP, F(mid))[0]) < cx:
                lo = mid
            else:
                hi = mid
        tc = lo * rng.choice([0.999999, 0.99, 0.9, 0.5])
        curves = [{"poles": A, "interval": [0.0, tc], "id": "A"}, {"poles": B, "id": "B", "type": "Line"}]
        if rng.random() < 0.5:
            curves.append({"poles": A, "interval": [min(1.0, hi + (1 - hi) * rng.choice([1e-6, 0.01, 0.3])), 1.0],
                           "id": "A2"})
            if curves[-1]["interval"][0] >= 1.0:
                curves.pop()
    elif v == "same-poles":
        t1 = rng.uniform(0.05, 0.95)
        gap = rng.choice([0.0, 1e-9, 1e-3, 0.1])
        curves = [{"poles": A, "interval": [0.0, t1], "id": "left"}]
        if gap == 0.0:
            # the two crops share the end point A(t1): an (allowed) C1 joint
            curves.append({"poles": A, "interval": [t1, 1.0], "id": "right"})
        elif t1 + gap < 1:
            curves.append({"poles": A, "interval": [t1 + gap, 1.0], "id": "right"})
    else:  # crop-shared-end: B starts exactly at A(t0) and heads in -x
        t0 = rand_param(rng)
        if t0 <= 0 or t0 >= 1:
            t0 = F(1, 3)
        P0 = bez_eval(AP, fr(t0))
        degb = rng.randint(1, 6)
        Bl = local_monotone(rng, degb)
        sc = rng.uniform(0.2, 2.0)
        ang = rng.uniform(-1.2, 1.2)
        c, s = math.cos(ang), math.sin(ang)
        B = [P0] + [(P0[0] - F(sc * (c * x - s * y)), P0[1] + F(sc * (s * x + c * y))) for x, y in Bl[1:]]
        curves = [{"poles": A, "interval": [t0, 1.0], "id": "A"}, {"poles": B, "id": "B"}]
        if rng.random() < 0.5:
            t1 = fr(t0) + (1 - fr(t0)) * F(rng.randint(1, 9), 10)
            P1 = bez_eval(AP, t1)
            Cl = local_monotone(rng, rng.randint(1, 5))
            ang = rng.uniform(-1.2, 1.2)
            c, s = math.cos(ang), math.sin(ang)
            C = [P1] + [(P1[0] + F(sc * (c * x - s * y)), P1[1] + F(sc * (s * x + c * y))) for x, y in Cl[1:]]
            curves[0]["interval"] = [t0, t1]
            curves.append({"poles": C, "id": "C"})
        T = None
    if v != "crop-shared-end":
        T = random_transform(rng)
        apply(T, curves)
    return dict(variant=v, curves=curves, fmt=fmt, domain="auto", expect="valid")


def star_loop(rng, center, R, K, degmax=6, sharp=None, rho=None, prefix="L"):
    """Closed star-shaped loop of K curves around center (floats). Each curve lies in
    its own wedge; sharp = (vertex index, eps_rad, 'in'|'out') makes a spike."""
    cx, cy = center
    while True:
        angs = sorted(rng.uniform(0, 2 * math.pi) for _ in range(K))
        gaps = [(angs[(i + 1) % K] - angs[i]) % (2 * math.pi) for i in range(K)]
        if K == 1 or (max(gaps) < math.radians(150) and min(gaps) > 0.02):
            break
        if K <= 2:
            break
    rad = [R * rng.uniform(0.7, 1.0) for _ in range(K)]
    V = [(cx + rad[i] * math.cos(angs[i]), cy + rad[i] * math.sin(angs[i])) for i in range(K)]
    curves = []
    for k in range(K):
        a, b = V[k], V[(k + 1) % K]
        deg = rng.randint(1, degmax)
        chord = (b[0] - a[0], b[1] - a[1])
        nrm = (chord[1], -chord[0])  # points outward for ccw order
        pts = [a]
        ss = sorted(rng.uniform(0.05, 0.95) for _ in range(deg - 1))
        amp = rng.choice([0.0, 0.05, 0.2, 0.4])
        for s in ss:
            h = rng.uniform(-amp, amp) * math.sin(math.pi * s)
            pts.append((a[0] + s * chord[0] + h * nrm[0], a[1] + s * chord[1] + h * nrm[1]))
        pts.append(b)
        curves.append({"poles": pts, "id": "%s%d" % (prefix, k), "role": "boundary"})
    if sharp is not None and K >= 3:
        k, eps, kind = sharp
        Vk = V[k]
        dirc = (cx - Vk[0], cy - Vk[1]) if kind == "in" else (Vk[0] - cx, Vk[1] - cy)
        ln = math.hypot(*dirc)
        dirc = (dirc[0] / ln, dirc[1] / ln)
        L = 0.3 * rad[k]
        nxt = curves[k]
        prv = curves[(k - 1) % K]
        # make degrees >= 2 so that p1 / p_{n-1} exist
        for c in (nxt, prv):
            if len(c["poles"]) < 3:
                p0, p1 = c["poles"]
                c["poles"] = [p0, ((p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2), p1]
        for sgn, c, idx in ((1, nxt, 1), (-1, prv, -2)):
            e = sgn * eps
            d = (dirc[0] * math.cos(e) - dirc[1] * math.sin(e), dirc[0] * math.sin(e) + dirc[1] * math.cos(e))
            c["poles"][idx] = (Vk[0] + L * d[0], Vk[1] + L * d[1])
    return curves, V


def wedge_ok(curves, V, center, rho):
    """Exact: every non-end control point of curve k strictly inside wedge k and beyond
    the line at distance rho (holes zone)."""
    C = fpt(center)
    K = len(V)
    if K < 3:
        return True
    for k, c in enumerate(curves):
        a, b = fpt(V[k]), fpt(V[(k + 1) % K])
        ra, rb = sub(a, C), sub(b, C)
        if cross(ra, rb) <= 0:
            return False
        for p in c["poles"][1:-1]:
            rp = sub(fpt(p), C)
            if not (cross(ra, rp) > 0 and cross(rp, rb) > 0):
                return False
        if rho is not None:
            bis = (ra[0] + rb[0], ra[1] + rb[1])
            nb2 = dot(bis, bis)
            for p in c["poles"]:
                rp = sub(fpt(p), C)
                t = dot(bis, rp)
                if t <= 0 or t * t <= F(rho) ** 2 * nb2:
                    return False
    return True


def gen_loops(rng, sharp_eps=None, max_holes=3):
    R = log_uniform(rng, -2, 3)
    center = (rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3))
    r = rng.random()
    if r < 0.08:
        # teardrop: one closed cubic (affine image of (0,0),(1,1),(-1,1),(0,0))
        T = random_transform(rng)
        p0 = T((0, 0))
        curves = [{"poles": [p0, T((1, 1)), T((-1, 1)), p0], "id": "drop", "role": "boundary"}]
        return curves, "teardrop"
    if r < 0.16:
        # two curves between the same pair of points, one on each side of the chord
        a = center
        b = (center[0] + R * rng.uniform(-1, 1), center[1] + R * rng.uniform(-1, 1))
        ch = (b[0] - a[0], b[1] - a[1])
        n = (-ch[1], ch[0])
        curves = []
        for side in (1, -1):
            deg = rng.randint(2, 7)
            pts = [a]
            for s in sorted(rng.uniform(0.05, 0.95) for _ in range(deg - 1)):
                h = side * rng.uniform(0.05, 0.6)
                pts.append((a[0] + s * ch[0] + h * n[0], a[1] + s * ch[1] + h * n[1]))
            pts.append(b)
            curves.append({"poles": pts, "id": "lens%d" % len(curves), "role": "boundary"})
        curves[1]["poles"].reverse() if rng.random() < 0.5 else None
        return curves, "lens"
    K = rng.randint(3, 12)
    for attempt in range(30):
        sharp = None
        if sharp_eps is not None:
            sharp = (rng.randrange(K), sharp_eps, rng.choice(["in", "in", "out"]))
        outer, V = star_loop(rng, center, R, K, sharp=sharp)
        rmin = min(math.hypot(v[0] - center[0], v[1] - center[1]) for v in V)
        rho = 0.4 * rmin * min(1.0, math.cos(math.radians(75)) * 1.5) if max_holes else None
        if wedge_ok(outer, V, center, rho):
            break
    else:
        return None, None
    curves = list(outer)
    nholes = rng.randint(0, max_holes) if max_holes else 0
    if nholes:
        # holes in a grid inside the disk of radius 0.7 rho
        rr = 0.7 * rho
        g = 1 if nholes == 1 else 2
        cell = 2 * rr / math.sqrt(2) / g
        x0 = center[0] - g * cell / 2
        y0 = center[1] - g * cell / 2
        slots = [(i, j) for i in range(g) for j in range(g)]
        rng.shuffle(slots)
        for h, (i, j) in enumerate(slots[:nholes]):
            hc = (x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell)
            hr = 0.4 * cell
            for attempt in range(30):
                hole, HV = star_loop(rng, hc, hr, rng.randint(3, 7), degmax=5, prefix="H%d." % h)
                if wedge_ok(hole, HV, hc, None) and all(
                        (fr(p[0]) - fr(hc[0])) ** 2 + (fr(p[1]) - fr(hc[1])) ** 2 < fr(hr) ** 2 * F(121, 100)
                        for c in hole for p in c["poles"]):
                    break
            else:
                continue
            curves.extend(hole)
            if rng.random() < 0.3:
                # an island inside the hole
                for attempt in range(30):
                    isl, IV = star_loop(rng, hc, 0.3 * hr, rng.randint(3, 5), degmax=4, prefix="I%d." % h)
                    if wedge_ok(isl, IV, hc, None):
                        break
                else:
                    continue
                curves.extend(isl)
    return curves, "star%d+%dholes" % (K, nholes)


def finish_loops(rng, curves):
    # random orientation per loop, random file order
    loops = {}
    for c in curves:
        key = c["id"].rstrip("0123456789")
        loops.setdefault(key, []).append(c)
    for key, cs in loops.items():
        if rng.random() < 0.5:
            cs.reverse()
            for c in cs:
                c["poles"] = c["poles"][::-1]
        if rng.random() < 0.2:
            for c in cs:  # some curves of the chain against the loop direction
                if rng.random() < 0.4:
                    c["poles"] = c["poles"][::-1]
    out = [c for cs in loops.values() for c in cs]
    if rng.random() < 0.3:
        rng.shuffle(out)
    return out


def fam_loops(rng):
    curves, v = gen_loops(rng)
    if curves is None:
        return None
    curves = finish_loops(rng, curves)
    fmt = rng.choice(["authors", "bguard"])
    return dict(variant=v, curves=curves, fmt=fmt, domain=rng.choice(["closed", "auto"]), expect="valid",
                closed=True)


def tri_region_curve(rng, v, w, a, m, deg):
    """Curve from v to w with inner control points strictly inside triangle (v, w, a),
    monotone in the affine coordinate along v->w. m is the midpoint of v, w."""
    pts = [v]
    ss = sorted(rng.uniform(0.04, 0.96) for _ in range(deg - 1))
    amp = rng.choice([0.02, 0.3, 0.9])
    d = (a[0] - m[0], a[1] - m[1])
    for s in ss:
        hmax = min(2 * s, 2 * (1 - s))
        h = hmax * rng.uniform(0.02, amp)
        pts.append((v[0] + s * (w[0] - v[0]) + h * d[0], v[1] + s * (w[1] - v[1]) + h * d[1]))
    pts.append(w)
    return pts


def fam_network(rng):
    if rng.random() < 0.3:
        return star_network(rng)
    nx, ny = rng.randint(2, 5), rng.randint(2, 5)
    T = random_transform(rng, scale_exp=(-2, 2))
    P = {}
    for i in range(nx):
        for j in range(ny):
            jx = rng.uniform(-0.25, 0.25) if 0 < i < nx - 1 else 0.0
            jy = rng.uniform(-0.25, 0.25) if 0 < j < ny - 1 else 0.0
            P[(i, j)] = T((i + jx, j + jy))
    tris = []
    for i in range(nx - 1):
        for j in range(ny - 1):
            a, b, c, d = (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)
            if rng.random() < 0.5:
                tris += [(a, b, c), (a, c, d)]
            else:
                tris += [(a, b, d), (b, c, d)]
    mode = rng.choice(["closed", "closed", "bbox"])
    interior = lambda q: 0 < q[0] < nx - 1 and 0 < q[1] < ny - 1
    removed = set()
    if mode == "closed":
        used = set()
        for t in rng.sample(range(len(tris)), len(tris)):
            if len(removed) >= 2:
                break
            if all(interior(q) for q in tris[t]) and not (set(tris[t]) & used) and rng.random() < 0.5:
                removed.add(t)
                used |= set(tris[t])
    edges = {}
    for t, tri in enumerate(tris):
        for e in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            key = tuple(sorted(e))
            third = [q for q in tri if q not in key][0]
            edges.setdefault(key, []).append((t, third))
    curves = []
    feature_tris = []
    for key, adj in edges.items():
        kept = [(t, x) for t, x in adj if t not in removed]
        if not kept:
            continue
        t, x = rng.choice(kept)
        v, w = P[key[0]], P[key[1]]
        if rng.random() < 0.5:
            v, w = w, v
        m = ((v[0] + w[0]) / 2, (v[1] + w[1]) / 2)
        X = P[x]
        s = rng.uniform(0.05, 0.25)
        a = (m[0] + s * (X[0] - m[0]), m[1] + s * (X[1] - m[1]))
        deg = rng.choice([1, 1, 2, 3, 3, 4, 5, 6, 7, 8])
        if mode == "bbox":
            role = rng.choice(["feature", "boundary", "interface"])
        else:
            role = "boundary" if len(kept) == 1 else "interface"
        curves.append({"poles": tri_region_curve(rng, v, w, a, m, deg), "id": "e%d" % len(curves), "role": role})
    # features inside kept triangles: a free curve near the centroid, or dangling from a vertex
    for t, tri in enumerate(tris):
        if t in removed or rng.random() > 0.25:
            continue
        A, B, C = (P[q] for q in tri)
        G = ((A[0] + B[0] + C[0]) / 3, (A[1] + B[1] + C[1]) / 3)
        deg = rng.randint(1, 6)
        if rng.random() < 0.5:
            # core: inside the triangle homothetic to (A,B,C) about G by 0.08
            f = 0.08
            core = [(G[0] + f * (q[0] - G[0]), G[1] + f * (q[1] - G[1])) for q in (A, B, C)]
            xs = [q[0] for q in core]
            ys = [q[1] for q in core]
            # an axis box inside the core triangle: use its incircle-ish box around G
            rr = 0.25 * min(math.hypot(q[0] - G[0], q[1] - G[1]) for q in core)
            box = (G[0] - rr, G[1] - rr, G[0] + rr, G[1] + rr)
            pts = place_in_box(rng, local_monotone(rng, deg), box)
        else:
            Bv = [A, B, C][rng.randrange(3)]
            E = (Bv[0] + rng.uniform(0.3, 0.6) * (G[0] - Bv[0]), Bv[1] + rng.uniform(0.3, 0.6) * (G[1] - Bv[1]))
            ch = (E[0] - Bv[0], E[1] - Bv[1])
            n = (-ch[1], ch[0])
            pts = [Bv]
            for s in sorted(rng.uniform(0.05, 0.95) for _ in range(deg - 1)):
                h = rng.uniform(-0.05, 0.05) * s
                pts.append((Bv[0] + s * ch[0] + h * n[0], Bv[1] + s * ch[1] + h * n[1]))
            pts.append(E)
            if rng.random() < 0.5:
                pts.reverse()
        curves.append({"poles": pts, "id": "f%d" % len(curves), "role": "feature"})
    if rng.random() < 0.3:
        rng.shuffle(curves)
    return dict(variant="triangulation-%s-%dx%d-%dholes" % (mode, nx, ny, len(removed)), curves=curves,
                fmt="bguard", domain=mode if (mode == "bbox" or rng.random() < 0.7) else "auto", expect="valid",
                closed=(mode == "closed"))


def star_network(rng):
    O = (rng.uniform(-100, 100), rng.uniform(-100, 100))
    k = rng.randint(2, 12)
    angs = sorted(rng.uniform(0, 2 * math.pi) for _ in range(k))
    sc = log_uniform(rng, -2, 2)
    curves = []
    for i, a in enumerate(angs):
        deg = rng.randint(1, 8)
        loc = local_monotone(rng, deg, turn=rng.choice([0.2, 0.6, 1.0]))
        ln = sc * rng.uniform(0.3, 1.0)
        c, s = math.cos(a), math.sin(a)
        pts = [O] + [(O[0] + ln * (c * x - s * y), O[1] + ln * (s * x + c * y)) for x, y in loc[1:]]
        if rng.random() < 0.5:
            pts.reverse()
        curves.append({"poles": pts, "id": "ray%d" % i, "role": rng.choice(["feature", "boundary"])})
    return dict(variant="star%d" % k, curves=curves, fmt=rng.choice(["bguard", "authors"]), domain="auto",
                expect="valid")


def float_bez(ys, t):
    c = list(ys)
    while len(c) > 1:
        c = [(1 - t) * c[i] + t * c[i + 1] for i in range(len(c) - 1)]
    return c[0]


def float_extremum(ys, sign):
    """max (sign=1) or min (sign=-1) of the Bezier function with coefficients ys."""
    ts = [k / 256 for k in range(257)]
    vals = [sign * float_bez(ys, t) for t in ts]
    k = max(range(len(ts)), key=lambda i: vals[i])
    lo, hi = ts[max(0, k - 1)], ts[min(len(ts) - 1, k + 1)]
    for _ in range(200):
        m1, m2 = lo + (hi - lo) / 3, hi - (hi - lo) / 3
        if sign * float_bez(ys, m1) < sign * float_bez(ys, m2):
            lo = m1
        else:
            hi = m2
    best = max(vals[k], sign * float_bez(ys, (lo + hi) / 2))
    return sign * best


def fam_degenerate(rng):
    v = rng.choice(["sharp-corner", "sharp-corner", "sharp-loop", "near-touch", "near-touch", "endpoint-gap",
                    "parallel-gap", "tiny-curve", "tiny-attached", "extreme-scale", "extreme-scale",
                    "mixed-scale", "closed-near-touch", "closed-near-touch"])
    fmt = rng.choice(["authors", "bguard"])
    if v == "sharp-corner":
        eps_deg = rng.choice([1e-8, 1e-8, 1e-12, 1e-20, 1e-30, 1e-40, log_uniform(rng, -40, -2)])
        axis = rng.random() < 0.5 or eps_deg < 1e-11
        eps = math.radians(eps_deg)
        dA, dB = rng.randint(1 if not axis else 2, 8), rng.randint(1, 8)
        la = local_monotone(rng, dA, turn=0.6)
        # A: p1 on the x axis, others strictly below; B: p1 at angle eps, others above
        A = [(0.0, 0.0)]
        x1 = rng.uniform(0.05, 0.4)
        if dA >= 2:
            A.append((x1, 0.0))
            for i in range(2, dA + 1):
                A.append((x1 + (1 - x1) * i / dA * rng.uniform(0.9, 1.0) if i < dA else 1.0,
                          -rng.uniform(0.01, 0.5)))
        else:
            A.append((1.0, 0.0))
        B = [(0.0, 0.0)]
        xb = rng.uniform(0.05, 0.4)
        B.append((xb, xb * math.tan(eps)))
        for i in range(2, dB + 1):
            B.append((xb + (1 - xb) * i / dB * rng.uniform(0.9, 1.0), rng.uniform(0.01, 0.5)))
        curves = [{"poles": A, "id": "flat"}, {"poles": B, "id": "steep"}]
        if rng.random() < 0.3:
            curves.append({"poles": [(0.0, 0.0), (-0.3, 0.2), (-1.0, 0.1)][:rng.randint(2, 3)], "id": "third"})
        if not axis:
            apply(random_transform(rng, scale_exp=(-1, 1), offset=rng.choice([0, 1, 100])), curves)
        for c in curves:
            if rng.random() < 0.5:
                c["poles"] = c["poles"][::-1]
        return dict(variant="%s eps=%.3g deg%s" % (v, eps_deg, " axis" if axis else ""), curves=curves, fmt=fmt,
                    domain="auto", expect="valid")
    if v == "closed-near-touch":
        # closed domain: a hole (or an interface / feature curve) whose lowest point is exactly g above
        # the outer boundary's bottom edge (one-sided envelopes meet two-sided ones at distance g)
        g = F(1, 10 ** rng.choice([3, 6, 9, 12, 15, 20, 30]))
        c = F(rng.randint(1, 9), 10)
        d = rng.choice([F(0), F(1, 2)])
        outer = [[(0, 0), (2, 2 * d), (4, 0)] if d else [(0, 0), (F(4, 3), 0), (F(8, 3), 0), (4, 0)],
                 [(4, 0), (5, F(3, 2)), (4, 3)], [(4, 3), (2, 4), (0, 3)], [(0, 3), (-1, F(3, 2)), (0, 0)]]
        # lowest point of the near curve: (2, d + g); quadratic (1, y0 + c), (2, y0 - c), (3, y0 + c) has min y0
        y0 = d + g
        near = [(1, y0 + c), (2, y0 - c), (3, y0 + c)]
        kind = rng.choice(["hole", "hole", "feature", "interface-branch"])
        curves = [{"poles": [(F(x), F(y)) for x, y in p], "id": "outer%d" % i, "role": "boundary"}
                  for i, p in enumerate(outer)]
        if kind == "hole":
            curves += [{"poles": near, "id": "hole0", "role": "boundary"},
                       {"poles": [near[-1], (F(5, 2), F(2)), (F(2), F(5, 2))], "id": "hole1", "role": "boundary"},
                       {"poles": [(F(2), F(5, 2)), near[0]], "id": "hole2", "role": "boundary"}]
        elif kind == "feature":
            curves.append({"poles": near, "id": "feature", "role": "feature"})
        else:
            # an interface curve from the outer loop's corner (4, 3) down to near the bottom edge and back up
            # to (0, 3): splits the domain; its lowest point is g above the bottom edge
            curves.append({"poles": [(F(4), F(3)), (F(3), y0 - F(1)), (F(1), y0 - F(1)), (F(0), F(3))],
                           "id": "interface", "role": "interface"})
            # min of the cubic's y: y(t) = 3 - 3*(4 - y0)*... computed exactly below and shifted
            P = curves[-1]["poles"]
            # y(1/2) = (3 + 3*(y0-1) + 3*(y0-1) + 3) / 8 = (6*y0) / 8; shift the two middle points so y(1/2) = y0
            sh = y0 - (P[0][1] + 3 * P[1][1] + 3 * P[2][1] + P[3][1]) / 8
            P[1] = (P[1][0], P[1][1] + sh * 8 / 6)
            P[2] = (P[2][0], P[2][1] + sh * 8 / 6)
        if rng.random() < 0.5:
            co, si = pythagorean_rotation(rng)
            tx, ty = rand_rational(rng, -100, 100), rand_rational(rng, -100, 100)
            for cc in curves:
                cc["poles"] = [(tx + co * x - si * y, ty + si * x + co * y) for x, y in cc["poles"]]
        elif g >= F(1, 10 ** 12) and rng.random() < 0.5:
            T = random_transform(rng, scale_exp=(-1, 1), offset=rng.choice([0, 1]))
            apply(T, curves)
        for cc in curves:
            if rng.random() < 0.3:
                cc["poles"] = cc["poles"][::-1]
        if rng.random() < 0.5:
            rng.shuffle(curves)
        return dict(variant="closed-near-touch-%s gap=%s" % (kind, qstr(g)), curves=curves, fmt="bguard",
                    domain=rng.choice(["closed", "auto"]), expect="valid", closed=True)
    if v == "sharp-loop":
        eps_deg = rng.choice([1e-8, 1e-6, 1e-10, 1e-4])
        curves, vv = gen_loops(rng, sharp_eps=math.radians(eps_deg), max_holes=1)
        if curves is None or not vv.startswith("star"):
            return None
        curves = finish_loops(rng, curves)
        return dict(variant="sharp-loop eps=%g deg" % eps_deg, curves=curves, fmt=fmt,
                    domain=rng.choice(["closed", "auto"]), expect="valid", closed=True)
    if v == "near-touch":
        g = rng.choice([1e-6, 1e-9, 1e-12, 1e-12, 1e-15])
        dA, dB = rng.randint(2, 8), rng.randint(2, 8)
        # A: concave-down arc with apex near y = -g/2, B: convex arc with bottom near +g/2
        def arc(deg, sign, off):
            c = rng.uniform(0.1, 1.0)
            pts = []
            for i in range(deg + 1):
                x = -1 + 2 * i / deg
                pts.append((x * rng.uniform(0.9, 1.1) if 0 < i < deg else x, sign * (c * x * x)))
            # shift so that the curve extremum (close to x = 0) lies at off (approx.)
            ext = float_extremum([p[1] for p in pts], -sign)
            return [(p[0], p[1] - ext + off) for p in pts]
        A = arc(dA, -1, -g / 2)
        B = arc(dB, 1, g / 2)
        curves = [{"poles": A, "id": "lower"}, {"poles": B, "id": "upper"}]
        if rng.random() < 0.5:
            apply(random_transform(rng, scale_exp=(-1, 1), offset=rng.choice([0, 0, 1])), curves)
        return dict(variant="near-touch gap=%g" % g, curves=curves, fmt=fmt, domain="auto", expect="valid")
    if v == "endpoint-gap":
        g = rng.choice([1e-12, 1e-10, 1e-14])
        A = local_monotone(rng, rng.randint(1, 6))
        A = [(x - 1.0, y - A[-1][1]) for x, y in A]  # ends at origin
        Bl = local_monotone(rng, rng.randint(1, 6))
        ang = rng.uniform(0.3, 2.5)
        c, s = math.cos(ang), math.sin(ang)
        B = [(g * c + (c * x - s * y), g * s + (s * x + c * y)) for x, y in Bl]
        curves = [{"poles": A, "id": "A"}, {"poles": B, "id": "B"}]
        if rng.random() < 0.4:
            apply(random_transform(rng, scale_exp=(-1, 1), offset=0), curves)
        return dict(variant="endpoint-gap g=%g" % g, curves=curves, fmt=fmt, domain="auto", expect="valid")
    if v == "parallel-gap":
        g = F(rng.choice([1, 1, 3, 7]), 10 ** rng.choice([3, 6, 9, 12]))
        A = local_monotone(rng, rng.randint(1, 5), turn=0.5)
        AP = [fpt(p) for p in A]
        # translate perpendicular to the exact monotone direction u=(1,0): by (0, g)
        B = [(p[0], p[1] + g) for p in AP]
        if not all(d[0] > 0 for d in legs(AP)):
            return None
        curves = [{"poles": A, "id": "A"}, {"poles": B, "id": "B"}]
        # valid by construction: A is strictly monotone in x (checked exactly) and B = A + (0, g)
        return dict(variant="parallel-gap g=%s" % qstr(g), curves=curves, fmt=fmt, domain="auto", expect="valid",
                    trusted="B = A + (0, g), A strictly x-monotone (exact)")
    if v == "tiny-curve":
        big = local_monotone(rng, rng.randint(1, 8))
        sz = rng.choice([1e-10, 1e-10, 1e-8, 1e-12])
        dist = sz * rng.choice([0.5, 2.0, 10.0])
        BP = [fpt(p) for p in big]
        t = rng.uniform(0.2, 0.8)
        q = bez_eval(BP, F(t))
        qq = (float(q[0]), float(q[1]) + dist + sz)
        tiny = place_in_box(rng, local_monotone(rng, rng.randint(1, 5)),
                            (qq[0] - sz / 2, qq[1] - sz / 2, qq[0] + sz / 2, qq[1] + sz / 2))
        curves = [{"poles": big, "id": "big"}, {"poles": tiny, "id": "tiny"}]
        return dict(variant="tiny-curve size=%g dist=%g" % (sz, dist), curves=curves, fmt=fmt, domain="auto",
                    expect="valid")
    if v == "tiny-attached":
        sz = rng.choice([1e-10, 1e-10, 1e-7])
        big = local_monotone(rng, rng.randint(1, 8))
        end = big[-1]
        tl = local_monotone(rng, rng.randint(1, 5), turn=0.4)
        ang = rng.uniform(-2.5, 2.5)
        c, s = math.cos(ang), math.sin(ang)
        tiny = [end] + [(end[0] + sz * (c * x - s * y), end[1] + sz * (s * x + c * y)) for x, y in tl[1:]]
        curves = [{"poles": big, "id": "big"}, {"poles": tiny, "id": "tiny"}]
        if rng.random() < 0.5:
            # and a second big curve from the tiny one's far end
            e2 = tiny[-1]
            b2 = local_monotone(rng, rng.randint(1, 5))
            a2 = ang + rng.uniform(-1.0, 1.0)
            c, s = math.cos(a2), math.sin(a2)
            curves.append({"poles": [e2] + [(e2[0] + (c * x - s * y), e2[1] + (s * x + c * y)) for x, y in b2[1:]],
                           "id": "big2"})
        return dict(variant="tiny-attached size=%g" % sz, curves=curves, fmt=fmt, domain="auto", expect="valid")
    if v == "extreme-scale":
        e = rng.choice([99, 99, 90, 50, -50, -90, -99, -99])
        sub_v = rng.choice(["isolated", "loops", "network"])
        if sub_v == "isolated":
            curves = gen_isolated(rng, max_cells=3)
            closed = False
            dom = "auto"
        elif sub_v == "loops":
            curves, _ = gen_loops(rng, max_holes=1)
            if curves is None:
                return None
            closed = True
            dom = "closed"
        else:
            c = fam_network(rng)
            curves, closed, dom = c["curves"], c.get("closed", False), c["domain"]
        # normalise to a unit box around the origin, then scale
        xs = [float(p[0]) for cc in curves for p in cc["poles"]]
        ys = [float(p[1]) for cc in curves for p in cc["poles"]]
        cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
        s0 = max(max(xs) - min(xs), max(ys) - min(ys))
        sc = 10.0 ** e / s0 * (0.9 if e > 0 else 1.0)
        off = rng.choice([0.0, 3.0]) * 10.0 ** e if e < 0 else 0.0
        if e < 0:
            off = 10.0 ** e * 2.0  # keep every coordinate away from 0 (>= 1e-100)
        for cc in curves:
            cc["poles"] = [(off + (float(p[0]) - cx) * sc, off + (float(p[1]) - cy) * sc) for p in cc["poles"]]
        exp = "valid" if in_range(curves) else "invalid"
        return dict(variant="extreme-scale 1e%d %s" % (e, sub_v), curves=curves,
                    fmt="bguard" if sub_v == "network" else fmt, domain=dom, expect=exp,
                    offending=None if exp == "valid" else "range", closed=closed)
    # mixed-scale: a cluster of curves of size 1e-90 near the origin and one of size 1e90
    small = gen_isolated(rng, max_cells=2)
    xs = [p[0] for c in small for p in c["poles"]]
    ys = [p[1] for c in small for p in c["poles"]]
    s0 = max(max(xs) - min(xs), max(ys) - min(ys))
    es = rng.choice([-90, -60, -30])
    for c in small:
        c["poles"] = [(1e-90 * 5 + (x - min(xs)) / s0 * 10.0 ** es, 1e-90 * 5 + (y - min(ys)) / s0 * 10.0 ** es)
                      for x, y in c["poles"]]
    big = local_monotone(rng, rng.randint(1, 6))
    eb = rng.choice([90, 60, 30])
    bigc = {"poles": [(10.0 ** eb * (2 + x), 10.0 ** eb * (2 + y)) for x, y in big], "id": "huge"}
    curves = small + [bigc]
    exp = "valid" if in_range(curves) else "invalid"
    return dict(variant="mixed-scale 1e%d/1e%d" % (es, eb), curves=curves, fmt=fmt, domain="auto", expect=exp,
                offending=None if exp == "valid" else "range")


def rand_rational(rng, lo, hi):
    """A random rational in about [lo, hi] with a 'nasty' denominator."""
    q = rng.choice([3, 7, 10 ** rng.randint(1, 30), 999983, 2 ** 61 - 1, 3 ** 40, rng.randint(2, 10 ** 12)])
    x = F(rng.uniform(lo, hi))
    return F(round(x * q), q)


def rational_near(rng, x, tol):
    """A rational with a non-dyadic denominator within tol of x (tol > 0)."""
    base = rng.choice([3, 7, 999983, 3 ** 40, 10 ** 7 + 19, rng.randint(2, 10 ** 6) | 1])
    q = base
    while F(1, q) > F(tol):
        q *= rng.choice([3, 7, 10, 11, 13])
    return F(round(F(x) * q), q)


def pythagorean_rotation(rng):
    a, b = rng.randint(1, 10 ** 6), rng.randint(1, 10 ** 6)
    n = a * a + b * b
    return F(a * a - b * b, n), F(2 * a * b, n)


def fam_rational(rng):
    v = rng.choice(["isolated-pq", "loops-rotated", "near-touch-1e-30", "crop-pq", "network-rotated"])
    fmt = rng.choice(["authors", "bguard"])
    if v == "isolated-pq":
        curves = gen_isolated(rng, max_cells=3)
        for c in curves:
            x0, y0, x1, y1 = bbox([fpt(p) for p in c["poles"]])
            tol = float(max(x1 - x0, y1 - y0)) * 1e-9
            c["poles"] = [(rational_near(rng, p[0], tol), rational_near(rng, p[1], tol))
                          if rng.random() < 0.7 else p for p in c["poles"]]
        return dict(variant=v, curves=curves, fmt=fmt, domain="auto", expect="valid")
    if v in ("loops-rotated", "network-rotated"):
        if v == "loops-rotated":
            curves, _ = gen_loops(rng, max_holes=2)
            if curves is None:
                return None
            curves = finish_loops(rng, curves)
            closed, dom = True, "closed"
        else:
            c = fam_network(rng)
            curves, closed, dom = c["curves"], c.get("closed", False), c["domain"]
            fmt = c["fmt"]
        co, si = pythagorean_rotation(rng)
        tx, ty = rand_rational(rng, -10, 10), rand_rational(rng, -10, 10)
        sc = F(rng.randint(1, 10 ** 9), rng.randint(1, 10 ** 9))
        for cc in curves:
            cc["poles"] = [(tx + sc * (co * fr(p[0]) - si * fr(p[1])), ty + sc * (si * fr(p[0]) + co * fr(p[1])))
                           for p in cc["poles"]]
        return dict(variant=v, curves=curves, fmt=fmt, domain=dom, expect="valid", closed=closed)
    if v == "near-touch-1e-30":
        g = F(1, 10 ** rng.choice([20, 30, 40]))
        c1, c2 = F(rng.randint(1, 9), 10), F(rng.randint(1, 9), 10)
        # quadratics y = -g/2 - c1 + 2 c1 * 2t(1-t)... apex exactly at -g/2 / +g/2
        A = [(F(-1), -g / 2 - c1), (F(0), -g / 2 + c1), (F(1), -g / 2 - c1)]
        B = [(F(-1), g / 2 + c2), (F(0), g / 2 - c2), (F(1), g / 2 + c2)]
        co, si = pythagorean_rotation(rng)
        curves = []
        for P, name in ((A, "lower"), (B, "upper")):
            curves.append({"poles": [(co * x - si * y, si * x + co * y) for x, y in P], "id": name})
        return dict(variant="near-touch gap=%s" % qstr(g), curves=curves, fmt=fmt, domain="auto", expect="valid")
    # crop-pq
    c = fam_crop(rng)
    for cc in c["curves"]:
        if cc.get("interval") is not None:
            cc["interval"] = [fr(t) for t in cc["interval"]]
            if cc["interval"][0] > 0 and rng.random() < 0.5:
                cc["interval"][0] = cc["interval"][0].limit_denominator(10 ** 9)
            if cc["interval"][0] >= cc["interval"][1]:
                return None
        cc["poles"] = [(fr(p[0]), fr(p[1])) for p in cc["poles"]]
    c["variant"] = "crop-pq/" + c["variant"]
    return c


def decoys(rng, n, at=(1e4, 1e4)):
    out = []
    for i in range(n):
        box = (at[0] + 10 * i, at[1], at[0] + 10 * i + 5, at[1] + 5)
        out.append({"poles": place_in_box(rng, local_monotone(rng, rng.randint(1, 5)), box), "id": "ok%d" % i})
    return out


def fam_invalid(rng):
    v = rng.choice(["crossing", "tangent-touch", "t-junction", "overlap-crops", "duplicate", "self-loop",
                    "zero-angle", "p0-eq-p1", "all-coincident", "cusp", "nan-literal", "inf-literal",
                    "overflow-literal", "nan-string", "coord-1e200", "coord-1e-200", "coord-1e101", "tiny-pq",
                    "bad-weights", "bad-paras", "single-pole", "open-closed",
                    "feature-outside", "loop-zero-angle"])
    fmt = rng.choice(["authors", "bguard"])
    nd = rng.randint(0, 3)
    pre = decoys(rng, nd)
    bad = []
    domain = "auto"
    raw = None
    file_level = False
    if v == "crossing":
        A = local_monotone(rng, rng.randint(1, 8), turn=0.5)
        ymin, ymax = min(p[1] for p in A), max(p[1] for p in A)
        cx = rng.uniform(0.3, 0.7)
        # B: x within a strip around cx narrower than A's x range, y from below to above A's band
        Bl = local_monotone(rng, rng.randint(1, 8), turn=0.5)
        B = [(cx + 0.05 * y, ymin - 0.5 + (ymax - ymin + 1.0) * x) for x, y in Bl]
        bad = [{"poles": A, "id": "A"}, {"poles": B, "id": "B"}]
        # exact checks of the topological argument (A's band / B's strip)
        AP = [fpt(p) for p in A]
        BP = [fpt(p) for p in B]
        sx0 = min(p[0] for p in BP)
        sx1 = max(p[0] for p in BP)
        if not (AP[0][0] < sx0 and AP[-1][0] > sx1 and BP[0][1] < min(p[1] for p in AP) and
                BP[-1][1] > max(p[1] for p in AP)):
            return None
    elif v == "tangent-touch":
        x0 = rng.uniform(-1, 1)
        bad = [{"poles": [(x0 - 1.0, 0.0), (x0 + 1.0, 0.0)], "id": "line"},
               {"poles": [(x0 - 0.5, 1.0), (x0, -1.0), (x0 + 0.5, 1.0)], "id": "parabola"}]
    elif v == "t-junction":
        A = local_monotone(rng, rng.randint(1, 6))
        AP = [fpt(p) for p in A]
        t = F(rng.randint(1, 9), 10)
        q = bez_eval(AP, t)
        B = [q, (q[0] + F(0.1), q[1] + F(1)), (q[0] + F(0.3), q[1] + F(2))]
        bad = [{"poles": A, "id": "bar"}, {"poles": B, "id": "stem"}]
    elif v == "overlap-crops":
        A = local_monotone(rng, rng.randint(1, 8))
        t = rng.uniform(0.3, 0.7)
        bad = [{"poles": A, "interval": [0.0, t + 0.1], "id": "first"},
               {"poles": A, "interval": [t, 1.0], "id": "second"}]
    elif v == "duplicate":
        A = local_monotone(rng, rng.randint(1, 8))
        bad = [{"poles": A, "id": "orig"}, {"poles": list(A) if rng.random() < 0.5 else A[::-1], "id": "copy"}]
    elif v == "self-loop":
        # cubic (0,0),(2,2),(-1,2),(1,0): the control polygon crosses itself and the curve loops
        s = rng.uniform(0.5, 5)
        bad = [{"poles": [(0.0, 0.0), (2 * s, 2 * s), (-s, 2 * s), (s, 0.0)], "id": "loop"}]
    elif v == "zero-angle":
        d = (rng.uniform(0.1, 1), rng.uniform(-1, 1))
        O = (F(rng.randint(-100, 100)), F(rng.randint(-100, 100)))
        dd = (fr(d[0]), fr(d[1]))
        n = (-dd[1], dd[0])
        A = [O, (O[0] + dd[0], O[1] + dd[1]), (O[0] + 2 * dd[0] + n[0], O[1] + 2 * dd[1] + n[1])]
        B = [O, (O[0] + 2 * dd[0], O[1] + 2 * dd[1]), (O[0] + 3 * dd[0] - n[0], O[1] + 3 * dd[1] - n[1])]
        bad = [{"poles": A, "id": "up"}, {"poles": B, "id": "down"}]
    elif v == "loop-zero-angle":
        # closed loop where two consecutive curves leave their common vertex in the same direction
        O = (F(0), F(0))
        A = [(F(2), F(0)), (F(1), F(0)), O]          # arrives at O from +x
        B = [O, (F(2), F(0)), (F(3), F(1)), (F(0), F(3))]  # leaves O towards +x: zero angle at O
        C = [(F(0), F(3)), (F(3), F(-2)), (F(2), F(0))]
        bad = [{"poles": A, "id": "in"}, {"poles": B, "id": "out"}, {"poles": C, "id": "back"}]
        domain = "closed"
        pre = []
    elif v == "p0-eq-p1":
        A = local_monotone(rng, rng.randint(2, 8))
        A = [A[0]] + A if rng.random() < 0.5 else A + [A[-1]]
        bad = [{"poles": A, "id": "doubled"}]
    elif v == "all-coincident":
        p = (rng.uniform(-5, 5), rng.uniform(-5, 5))
        bad = [{"poles": [p] * rng.randint(2, 6), "id": "point"}]
    elif v == "cusp":
        s = F(rng.randint(1, 100), rng.randint(1, 100))
        bad = [{"poles": [(F(0), F(0)), (s, s), (F(0), s), (s, F(0))], "id": "cusp"}]
    elif v in ("nan-literal", "inf-literal", "overflow-literal", "nan-string"):
        tok = {"nan-literal": "NaN", "inf-literal": rng.choice(["Infinity", "-Infinity"]),
               "overflow-literal": rng.choice(["1e400", "-1e309"]),
               "nan-string": rng.choice(['"nan"', '"inf"', '"1/0"', '"0/0"', '"1e5"', '"0x10"'])}[v]
        A = local_monotone(rng, rng.randint(1, 5))
        bad = [{"poles": A, "id": "poisoned"}]
        curves = pre + bad
        idx = len(pre)
        path_tmp = None
        # build the text by hand
        import io
        objs = []
        for i, c in enumerate(curves):
            pts = [[repr(float(p[0])), repr(float(p[1]))] for p in c["poles"]]
            if i == idx:
                k = rng.randrange(len(pts))
                pts[k][rng.randrange(2)] = tok
            ptxt = "[" + ", ".join("[%s, %s]" % (a, b) for a, b in pts) + "]"
            if fmt == "authors":
                objs.append('{"type": "BezierCurve", "poles": %s, "curve_id": "%s"}' % (ptxt, c["id"]))
            else:
                objs.append('{"id": "%s", "role": "boundary", "poles": %s}' % (c["id"], ptxt))
        if fmt == "authors":
            raw = "[" + ", ".join(objs) + "]\n"
        else:
            raw = '{"format": "bguard-curves", "version": 1, "domain": "auto", "curves": [%s]}\n' % ", ".join(objs)
        # JSON-level errors (NaN literal, overflow) cannot name a curve; string numbers can
        off = [idx] if v == "nan-string" else None
        return dict(variant="%s %s" % (v, tok), curves=curves, fmt=fmt, domain="auto", expect="invalid",
                    offending=off, raw=raw)
    elif v in ("coord-1e200", "coord-1e-200", "coord-1e101"):
        val = {"coord-1e200": 1e200, "coord-1e-200": 1e-200, "coord-1e101": 1e101}[v]
        A = local_monotone(rng, rng.randint(1, 5))
        if rng.random() < 0.5:
            A = [(x * val, y * val) for x, y in A]  # the whole curve at that scale
        else:
            k = rng.randrange(len(A))
            A[k] = (A[k][0], val * rng.choice([1, -1]))
        bad = [{"poles": A, "id": "far"}]
    elif v == "tiny-pq":
        A = local_monotone(rng, rng.randint(1, 5))
        A[-1] = (F(1, 10 ** rng.choice([101, 150, 300])), F(1))
        bad = [{"poles": A, "id": "tinypq"}]
    elif v == "nonunit-weights":  # not drawn: positive non-unit weights are valid rational curves (RBG) since rbg exists
        A = local_monotone(rng, rng.randint(2, 6))
        w = [1] * len(A)
        w[rng.randrange(1, len(A) - 1)] = rng.choice([2, 0.5, "3/2"])
        bad = [{"poles": A, "weights": w, "id": "rat"}]
    elif v == "bad-weights":
        A = local_monotone(rng, rng.randint(2, 6))
        w = [1] * len(A)
        w[rng.randrange(len(A))] = rng.choice([0, -1, -0.5, "-1/3", "0/5"])
        if rng.random() < 0.3:
            w = w[:-1]  # wrong count
        bad = [{"poles": A, "weights": w, "id": "badw"}]
    elif v == "bad-paras":
        A = local_monotone(rng, rng.randint(1, 6))
        iv = rng.choice([[0.5, 0.5], [0.7, 0.2], [-0.1, 0.5], [0.2, 1.5], ["1/2", "1/3"], [0, 2]])
        bad = [{"poles": A, "interval": iv, "id": "badcrop"}]
    elif v == "single-pole":
        bad = [{"poles": [(rng.uniform(-1, 1), rng.uniform(-1, 1))], "id": "dot"}]
    elif v == "open-closed":
        curves, _ = gen_loops(rng, max_holes=0)
        if curves is None or len(curves) < 3:
            return None
        drop = rng.randrange(len(curves))
        curves = [c for i, c in enumerate(curves) if i != drop]
        return dict(variant=v, curves=curves, fmt="bguard", domain="closed", expect="invalid",
                    offending=list(range(len(curves))))
    elif v == "feature-outside":
        curves, _ = gen_loops(rng, max_holes=0)
        if curves is None:
            return None
        xs = [float(p[0]) for c in curves for p in c["poles"]]
        ys = [float(p[1]) for c in curves for p in c["poles"]]
        w = max(xs) - min(xs)
        box = (max(xs) + w, min(ys), max(xs) + 2 * w, max(ys))
        role = rng.choice(["feature", "interface"])
        curves.append({"poles": place_in_box(rng, local_monotone(rng, rng.randint(1, 5)), box), "id": "outside",
                       "role": role})
        return dict(variant=v + "-" + role, curves=curves, fmt="bguard", domain="closed", expect="invalid",
                    offending=[len(curves) - 1])
    curves = pre + bad
    offending = list(range(len(pre), len(curves)))
    if rng.random() < 0.5 and v not in ("loop-zero-angle",):
        # move the bad curves to random positions
        order = list(range(len(curves)))
        rng.shuffle(order)
        curves = [curves[i] for i in order]
        offending = [order.index(i) for i in offending]
    if fmt == "authors" and v in ("loop-zero-angle",):
        fmt = "bguard"
    return dict(variant=v, curves=curves, fmt=fmt, domain=domain, expect="invalid", offending=offending)


def fam_free(rng):
    n = rng.randint(1, 3)
    curves = []
    for i in range(n):
        deg = rng.randint(2, 8)
        cx, cy = rng.uniform(-3, 3), rng.uniform(-3, 3)
        curves.append({"poles": [(cx + rng.gauss(0, 1), cy + rng.gauss(0, 1)) for _ in range(deg + 1)],
                       "id": "free%d" % i})
    return dict(variant="free%d" % n, curves=curves, fmt=rng.choice(["authors", "bguard"]), domain="auto",
                expect="unknown")


FAMILIES = {
    "isolated": fam_isolated,
    "mixed": fam_mixed,
    "crop": fam_crop,
    "loops": fam_loops,
    "network": fam_network,
    "degenerate": fam_degenerate,
    "rational": fam_rational,
    "invalid": fam_invalid,
    "free": fam_free,
}


def generate(rng, family):
    """Generate a case of the given family; valid cases are certified exactly."""
    last = None
    for attempt in range(25):
        case = FAMILIES[family](rng)
        if case is None:
            continue
        case["family"] = family
        if case.get("trusted"):
            case["certificate"] = "by construction: " + case["trusted"]
        elif case["expect"] in ("valid", "unknown") and case.get("raw") is None:
            ok, why = certify(case["curves"])
            case["certificate"] = "certified" if ok else why
            if case["expect"] == "unknown":
                if ok:
                    case["expect"] = "valid"
                return case
            if not ok:
                last = (case["variant"], why)
                continue
            if not in_range(case["curves"]):
                case["expect"] = "invalid"
                case["offending"] = "range"
        return case
    raise RuntimeError("could not generate a certified %s input: %s" % (family, last))


# ----------------------------------------------------------------------------
# running bguard
# ----------------------------------------------------------------------------


MOVES = [("shift (0, -317)", F(1), (F(0), F(-317))), ("shift (1000, 0)", F(1), (F(1000), F(0))),
         ("shift across 0", F(1), None), ("scale 2^-20", F(1, 2 ** 20), (F(0), F(0))),
         ("scale 2^12", F(2 ** 12), (F(0), F(0)))]


def moved_case(case, k):
    """The k-th moved copy of a valid case (MOVES), or None when out of range."""
    name, sc, off = MOVES[k % len(MOVES)]
    pts = [fr(v) for c in case["curves"] for p in c["poles"] for v in p]
    xs = [fr(p[0]) for c in case["curves"] for p in c["poles"]]
    ys = [fr(p[1]) for c in case["curves"] for p in c["poles"]]
    if not pts:
        return None
    if off is None:  # minus the bounding-box centre, plus a third of its extent: straddles both axes
        off = (-(min(xs) + max(xs)) / 2 + (max(xs) - min(xs)) / 3, -(min(ys) + max(ys)) / 2 + (max(ys) - min(ys)) / 3)
    out = dict(case)
    out["curves"] = []
    for c in case["curves"]:
        d = dict(c)
        d["poles"] = [(sc * fr(p[0]) + off[0], sc * fr(p[1]) + off[1]) for p in c["poles"]]
        if d.get("type") == "Line":
            d["type"] = None
        out["curves"].append(d)
    if not in_range(out["curves"]):
        return None
    out["variant"] = case["variant"] + " moved:" + name
    out["fmt"] = "bguard"
    out["domain"] = case.get("domain") or "auto"
    return out


UNREPRESENTABLE = ("certified irregular", "backend's resolution", "rounded to the float backend's numbers")


def run(cmd, timeout):
    """Runs cmd; on timeout sends SIGTERM (as `timeout` or Ctrl-C would, so
    bguard can remove its temporary file), then SIGKILL after 10 s."""
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        so, se = p.communicate(timeout=timeout)
        return p.returncode, so.decode(errors="replace"), se.decode(errors="replace"), time.time() - t0
    except subprocess.TimeoutExpired:
        p.terminate()
        try:
            so, se = p.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
            so, se = p.communicate()
        return "timeout", so.decode(errors="replace"), se.decode(errors="replace"), time.time() - t0


DOCUMENTED = {0, 1, 2, 3, 4, 5, 6}
# With rounded conformance (the default) a float mesh must pass every check;
# with --exact-conformance only these (its edges are rounded).
FLOAT_MUST_PASS = {"regularity", "continuity"}
FLOAT_MUST_PASS_ROUNDED = {"regularity", "conformance", "continuity", "partition"}


def curve_indices(msg):
    return {int(x) for x in re.findall(r"\bcurves? (\d+)", msg)} | \
        {int(x) for x in re.findall(r"\band curve (\d+)", msg)}


def run_case(args, case, cdir):
    inp = os.path.join(cdir, "input.json")
    res = {"backends": {}, "bugs": []}
    mu = case.get("mu")
    for b in args.backends:
        out = os.path.join(cdir, "mesh-%s.json" % b)
        st = os.path.join(cdir, "stats-%s.json" % b)
        rep = os.path.join(cdir, "report-%s.json" % b)
        before = set(os.listdir(cdir))
        cmd = [args.bin, "mesh", inp, "-o", out, "--backend", b, "--stats", st]
        if mu:
            cmd += ["--mu", mu]
        cmd += case.get("extra", [])
        rc, so, se, dt = run(cmd, args.timeout)
        r = {"cmd": " ".join(cmd), "rc": rc, "stderr": se.strip()[-2000:], "stdout": so.strip()[-500:],
             "seconds": round(dt, 3)}
        after = set(os.listdir(cdir))
        stray = sorted(after - before - {os.path.basename(out), os.path.basename(st)})
        stats = None
        if os.path.exists(st):
            try:
                with open(st) as f:
                    stats = json.load(f)
                r["failed_step"] = stats.get("failed_step")
                r["reason"] = stats.get("reason")
                r["domain"] = stats.get("domain")
            except Exception as e:  # noqa
                r["stats_error"] = str(e)
        res["backends"][b] = r

        def bug(kind, detail):
            res["bugs"].append({"backend": b, "kind": kind, "detail": detail, "cmd": r["cmd"]})

        if stray:
            bug("stray-files", "files left in the output directory: %s" % stray)
        if rc == "timeout":
            bug("timeout", "no exit within %ss" % args.timeout)
            if os.path.exists(out):
                bug("output-left", "mesh output exists after timeout")
            continue
        if rc < 0:
            bug("crash", "killed by signal %d; stderr: %s" % (-rc, se.strip()[-300:]))
        elif rc == 6:
            bug("internal-error", "exit 6: %s" % se.strip()[-500:])
        elif rc not in {0, 3, 4, 5}:
            bug("bad-exit", "exit %s: %s" % (rc, se.strip()[-300:]))
        if rc != 0 and os.path.exists(out):
            bug("output-left", "exit %s but %s exists" % (rc, out))
        if rc == 0 and not os.path.exists(out):
            bug("no-output", "exit 0 but no mesh file")
        exp = case["expect"]
        if rc == 0 and exp == "invalid":
            bug("accepted-invalid", "exit 0 on an invalid input (%s)" % case["variant"])
        if rc == 3 and exp == "valid":
            bug("refused-valid", "exit 3 on a certified valid input: %s" % se.strip()[-400:])
        if rc == 3 and exp == "invalid":
            off = case.get("offending")
            if not se.strip():
                bug("no-message", "exit 3 without a message")
            elif isinstance(off, list) and off:
                named = curve_indices(se)
                if not (named & set(off)):
                    bug("message-no-curve", "message names %s, offending curves %s: %s" % (
                        sorted(named), off, se.strip()[-300:]))
        if rc == 4:
            if not (r.get("failed_step") and r.get("reason")):
                bug("failure-unexplained", "exit 4 without failed_step/reason in stats")
            if b == "exact" and exp in ("valid", "unknown"):
                kind = "exact-budget" if "budget" in (r.get("reason") or "").lower() else "exact-failed"
                bug(kind, "exact exit 4 on a valid input: step %s: %s" % (r.get("failed_step"), r.get("reason")))
        if rc == 0 and os.path.exists(out):
            vcmd = [args.bin, "verify", out, "--curves", inp, "--report", rep]
            extra = case.get("extra", [])
            if "--domain" in extra:  # the mesh overrode the file's domain mode
                vcmd += ["--domain", extra[extra.index("--domain") + 1]]
            if b == "float" and not args.exact_conformance:
                vcmd += ["--conformance", "rounded"]  # float meshes: nearest doubles of the curves
            vrc, vso, vse, vdt = run(vcmd, args.timeout)
            r["verify"] = {"cmd": " ".join(vcmd), "rc": vrc, "seconds": round(vdt, 3)}
            codes = {}
            failed_checks = []
            if vrc == "timeout":
                bug("verify-timeout", "verify did not finish")
            elif vrc not in (0, 1):
                bug("verify-bad-exit", "verify exit %s: %s" % (vrc, (vse or vso).strip()[-300:]))
            if os.path.exists(rep):
                try:
                    with open(rep) as f:
                        report = json.load(f)
                    for chk in report.get("checks", []):
                        if chk.get("status") != "passed":
                            failed_checks.append(chk.get("name"))
                        for fd in chk.get("findings", []):
                            key = "%s/%s" % (chk.get("name"), fd.get("code"))
                            codes[key] = codes.get(key, 0) + 1
                except Exception as e:  # noqa
                    r["verify"]["report_error"] = str(e)
            r["verify"]["failed_checks"] = failed_checks
            r["verify"]["codes"] = codes
            if b == "exact" and vrc not in (0, "timeout"):
                bug("exact-not-certified", "verify exit %s, failed checks %s, findings %s" % (
                    vrc, failed_checks, codes))
            if b == "float" and vrc not in ("timeout",):
                must = set(FLOAT_MUST_PASS if args.exact_conformance else FLOAT_MUST_PASS_ROUNDED)
                if (r.get("domain") or "") == "bbox":
                    must.add("partition")
                bad = [c for c in failed_checks if c in must]
                if bad:
                    bug("float-" + "-".join(bad), "float mesh fails %s: %s" % (bad, codes))
    # acceptance must agree between backends
    rcs = {b: res["backends"][b]["rc"] for b in res["backends"]}
    if rcs.get("exact") == 0 and rcs.get("float") == 4:
        reason = res["backends"]["float"].get("reason") or ""
        if any(u in reason for u in UNREPRESENTABLE):
            res["unrepresentable"] = reason
        else:
            res["bugs"].append({"backend": "float", "kind": "float-only-failure",
                                "detail": "exact meshes, float exit 4: step %s: %s" % (
                                    res["backends"]["float"].get("failed_step"), reason),
                                "cmd": res["backends"]["float"]["cmd"]})
    if "exact" in rcs and "float" in rcs and (rcs["exact"] == 3) != (rcs["float"] == 3):
        res["bugs"].append({"backend": "both", "kind": "acceptance-mismatch",
                            "detail": "exact exit %s, float exit %s" % (rcs["exact"], rcs["float"]),
                            "cmd": res["backends"]["exact"]["cmd"]})
    return res


def outcome_key(r):
    rc = r["rc"]
    if rc == "timeout":
        return "timeout"
    if rc < 0:
        return "signal %d" % -rc
    if rc == 0:
        v = r.get("verify", {})
        if v.get("rc") == 0:
            return "success/certified"
        return "success/not-certified"
    if rc == 4:
        return "exit 4 (step %s)" % r.get("failed_step")
    return "exit %s" % rc


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                                  "build", "bin", "bguard"))
    ap.add_argument("--out", default="out/fuzz")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--backends", default="exact,float")
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--time-budget", type=float, default=0, help="seconds; 0 = unlimited")
    ap.add_argument("--keep-meshes", action="store_true")
    ap.add_argument("--bugs-dir", default=None)
    ap.add_argument("--start", type=int, default=0, help="first case number (to rerun a slice)")
    ap.add_argument("--moved", type=int, default=4,
                    help="moved / scaled copies of every valid input that exact meshes (0: none)")
    ap.add_argument("--exact-conformance", action="store_true",
                    help="verify float meshes in exact conformance mode (expect edge_not_on_curve findings)")
    args = ap.parse_args()
    args.backends = [b for b in args.backends.split(",") if b]
    fams = [f for f in args.families.split(",") if f]
    for f in fams:
        if f not in FAMILIES:
            ap.error("unknown family %s" % f)
    cases_dir = os.path.join(args.out, "cases")
    bugs_dir = args.bugs_dir or os.path.join(args.out, "bugs")
    os.makedirs(cases_dir, exist_ok=True)
    os.makedirs(bugs_dir, exist_ok=True)
    readme = os.path.join(bugs_dir, "README.md")
    t_start = time.time()
    summary = {"seed": args.seed, "count": 0, "families": {}, "outcomes": {}, "float_codes": {},
               "exact_codes": {}, "bugs": [], "generator_failures": [], "unrepresentable": []}
    for n in range(args.start, args.count):
        if args.time_budget and time.time() - t_start > args.time_budget:
            print("time budget reached after %d cases" % summary["count"])
            break
        family = fams[n % len(fams)]
        rng = random.Random("%d/%d" % (args.seed, n))
        rnd_global.seed("%d/%d/fmt" % (args.seed, n))
        try:
            case = generate(rng, family)
        except RuntimeError as e:
            summary["generator_failures"].append("%d %s: %s" % (n, family, e))
            print("[%04d] %-10s GENERATOR: %s" % (n, family, e))
            continue
        if rng.random() < 0.15:
            case["mu"] = rng.choice(["0.5", "1/3", "0.001", "0.9", "0.0001"])
        case["extra"] = []
        if rng.random() < 0.1:
            case["extra"] += ["--self-check", "always"]
        if case.get("closed") and case["expect"] == "valid" and rng.random() < 0.15:
            case["extra"] += ["--domain", "bbox"]
        def one(case, name, family):
            cdir = os.path.join(cases_dir, name)
            if os.path.exists(cdir):
                shutil.rmtree(cdir)
            os.makedirs(cdir)
            write_input(os.path.join(cdir, "input.json"), case["curves"], case["fmt"], case["domain"], case.get("raw"))
            meta = {k: case.get(k) for k in ("family", "variant", "fmt", "domain", "expect", "offending", "certificate",
                                              "mu", "extra")}
            res = run_case(args, case, cdir)
            meta["results"] = res
            if res.get("unrepresentable"):
                summary["unrepresentable"].append({"case": name, "reason": res["unrepresentable"]})
            with open(os.path.join(cdir, "meta.json"), "w") as f:
                json.dump(meta, f, indent=1, default=str)
            summary["count"] += 1
            fs = summary["families"].setdefault(family, {"inputs": 0, "expect": {}, "variants": {}})
            fs["inputs"] += 1
            fs["expect"][case["expect"]] = fs["expect"].get(case["expect"], 0) + 1
            vk = case["variant"].split(" ")[0]
            fs["variants"][vk] = fs["variants"].get(vk, 0) + 1
            line = []
            for b, r in res["backends"].items():
                k = outcome_key(r)
                o = summary["outcomes"].setdefault(b, {}).setdefault(family, {})
                o[k] = o.get(k, 0) + 1
                codes = r.get("verify", {}).get("codes", {})
                tgt = summary["float_codes" if b == "float" else "exact_codes"]
                for c, cnt in codes.items():
                    e = tgt.setdefault(c, {"cases": 0, "findings": 0})
                    e["cases"] += 1
                    e["findings"] += cnt
                line.append("%s:%s" % (b, k))
            if res["bugs"]:
                bdir = os.path.join(bugs_dir, name)
                if os.path.exists(bdir):
                    shutil.rmtree(bdir)
                shutil.copytree(cdir, bdir)
                with open(readme, "a") as f:
                    for bg in res["bugs"]:
                        f.write("- %s [%s/%s] %s (%s; expect %s): %s -- `%s`\n" % (
                            name, bg["backend"], bg["kind"], family, case["variant"], case["expect"],
                            bg["detail"].replace("\n", " ")[:400], bg["cmd"]))
                for bg in res["bugs"]:
                    summary["bugs"].append({"case": name, "input": os.path.join(bdir, "input.json"),
                                            "family": family, "variant": case["variant"], **bg})
            elif not args.keep_meshes:
                for b in args.backends:
                    p = os.path.join(cdir, "mesh-%s.json" % b)
                    if os.path.exists(p):
                        os.remove(p)
            print("[%04d] %-10s %-38s %-7s %s%s" % (n, family, case["variant"][:38], case["expect"], " ".join(line),
                                                   ("  BUG: " + ",".join(sorted({b["kind"] for b in res["bugs"]})))
                                                   if res["bugs"] else ""), flush=True)
            return res

        res = one(case, "%04d-%s" % (n, family), family)
        if args.moved and case["expect"] == "valid" and case.get("raw") is None and \
                res["backends"].get("exact", {}).get("rc") == 0:
            for k in range(args.moved):
                mc = moved_case(case, (n + k) % len(MOVES))
                if mc is not None:
                    one(mc, "%04d-%s-moved%d" % (n, family, k), family + "+moved")
    summary["seconds"] = round(time.time() - t_start, 1)
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1, default=str)
    print("\n== summary (%d inputs, %.0f s) ==" % (summary["count"], summary["seconds"]))
    for fam, fs in summary["families"].items():
        print("%-10s %4d inputs  expect=%s  variants=%s" % (fam, fs["inputs"], fs["expect"], fs["variants"]))
    for b, per in summary["outcomes"].items():
        tot = {}
        for fam, o in per.items():
            for k, c in o.items():
                tot[k] = tot.get(k, 0) + c
        print("backend %s: %s" % (b, dict(sorted(tot.items()))))
        for fam, o in per.items():
            print("    %-10s %s" % (fam, dict(sorted(o.items()))))
    print("float verify findings (check/code: cases, findings): %s" % summary["float_codes"])
    if summary["exact_codes"]:
        print("exact verify findings: %s" % summary["exact_codes"])
    kinds = {}
    for bg in summary["bugs"]:
        kinds[bg["kind"]] = kinds.get(bg["kind"], 0) + 1
    print("bugs: %d (%s); see %s" % (len(summary["bugs"]), kinds, readme))
    print("float-only failures of the unrepresentable kind: %d" % len(summary["unrepresentable"]))
    for u in summary["unrepresentable"]:
        print("    %s: %s" % (u["case"], u["reason"][:300]))
    if summary["generator_failures"]:
        print("generator failures: %d" % len(summary["generator_failures"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
