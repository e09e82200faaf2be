"""`bguard verify MESH.msh` on gmsh's own high-order meshes (issue 14, acceptance 2).

gmsh's Python API builds four curved geometries (a disk, an annulus, a plate
with a circular hole, a closed-spline shape), meshes them and elevates the
mesh to orders 2-5 (gmsh.model.mesh.setOrder). `bguard verify` then gives a
certified verdict per element, compared with gmsh's own two Jacobian tools:

* AnalyseMeshQuality (JacobianDeterminant): min J / max J per element from
  Bezier coefficients of gmsh's *signed* Jacobian in doubles, subdivided up to
  1000 times (gmsh's Mesh/qualityMeasuresJacobian.cpp);
* getJacobians at the Gauss points of order 2n (what a solver evaluates).

Then copies with one high-order node moved so that an element folds inside
while its corner Jacobians stay positive (an interior node for orders 3-5,
whose basis function has zero gradient at the corners, so the corner
Jacobians stay *exactly* the same; an edge node for order 2). bguard must
certify the folded element irregular with a witness: a parametric point
(u, v) (gmsh's reference coordinates) and the exact value of det J there.
Which verdict is right is decided here independently: det J at the witness
is evaluated exactly with Python fractions from the file's node doubles and
gmsh's Lagrange basis (not from bguard's Bezier conversion).

Findings (asserted below, so they stay true): bguard and AnalyseMeshQuality
agree on every element of every mesh and every fold; getJacobians returns
|det J| for 2D elements (a clockwise copy of an element gives +det), so its
Gauss-point values never show a fold's sign: on every fold all of them are
positive and getJacobians "passes" the element, while |det J| at the witness
is what getJacobians reports there. And for a clockwise element
AnalyseMeshQuality reports 1 (its sign is relative to the element's own
corner triangle), bguard irregular (det J < 0 everywhere; bguard requires the
counter-clockwise orientation of its own meshes).

Every test skips with a message when gmsh is not installed
(scripts/setup.sh installs it from reports/requirements.txt)."""
import json
import math
import os
import subprocess
from fractions import Fraction

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
BGUARD = os.environ.get("BGUARD_BINARY") or os.path.join(HERE, "..", "..", "build", "bin", "bguard")
ORDERS = [2, 3, 4, 5]
GEOMETRIES = ["disk", "annulus", "plate_with_hole", "spline_shape"]
TABLE = {}  # (geometry, order) -> row of the agreement table (printed by test_zz_agreement_table)


def client(name):
    try:
        return __import__(name)
    except ImportError:
        pytest.skip(f"{name} is not installed (scripts/setup.sh installs it from reports/requirements.txt)")


def bguard(*args, expect=(0,)):
    r = subprocess.run([BGUARD, *map(str, args)], capture_output=True, text=True, timeout=300)
    assert r.returncode in expect, f"bguard {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}"
    return r


class Gmsh:
    def __init__(self, path=None):
        self.g = client("gmsh")
        self.g.initialize()
        self.g.option.setNumber("General.Terminal", 0)
        if path is not None:
            self.g.open(str(path))

    def __enter__(self):
        return self.g

    def __exit__(self, *exc):
        self.g.finalize()


# ------------------------------------------------------------ the geometries

def build_geometry(g, name):
    occ = g.model.occ
    if name == "disk":
        occ.addDisk(0, 0, 0, 1, 1)
        size = 0.45
    elif name == "annulus":
        outer, inner = occ.addDisk(0, 0, 0, 1, 1), occ.addDisk(0, 0, 0, 0.45, 0.45)
        occ.cut([(2, outer)], [(2, inner)])
        size = 0.3
    elif name == "plate_with_hole":
        plate, hole = occ.addRectangle(-1, -0.7, 0, 2, 1.4), occ.addDisk(0.15, 0.05, 0, 0.4, 0.4)
        occ.cut([(2, plate)], [(2, hole)])
        size = 0.35
    elif name == "spline_shape":
        xy = [(1, 0), (0.6, 0.55), (0.1, 0.8), (-0.5, 0.6), (-0.9, 0.1), (-0.6, -0.5), (0, -0.7), (0.7, -0.45)]
        pts = [occ.addPoint(x, y, 0) for x, y in xy]
        loop = occ.addCurveLoop([occ.addSpline(pts + [pts[0]])])
        occ.addPlaneSurface([loop])
        size = 0.35
    else:
        raise ValueError(name)
    occ.synchronize()
    g.option.setNumber("Mesh.MeshSizeMax", size)


@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    """(geometry, order) -> .msh written by gmsh (MSH 4.1 ASCII, gmsh's default)."""
    d = tmp_path_factory.mktemp("gmsh_meshes")
    out = {}
    with Gmsh() as g:
        for geo in GEOMETRIES:
            for n in ORDERS:
                g.clear()
                g.model.add(f"{geo}{n}")
                build_geometry(g, geo)
                g.model.mesh.generate(2)
                g.model.mesh.setOrder(n)
                path = d / f"{geo}_p{n}.msh"
                g.write(str(path))
                out[(geo, n)] = path
    return out


# ------------------------------------------- gmsh's side, read back from the file

def lattice_of(g, ttype, n):
    local = g.model.mesh.getElementProperties(ttype)[4]
    return [(round(local[2 * k] * n), round(local[2 * k + 1] * n)) for k in range(len(local) // 2)]


def read_back(path, n):
    """Everything gmsh says about the file's order-n triangles. gmsh is given
    the file itself (not its in-memory mesh: gmsh writes %.16g, which need not
    round-trip), so both tools see the same node doubles."""
    with Gmsh(path) as g:
        ttype = g.model.mesh.getElementType("Triangle", n)
        lat = lattice_of(g, ttype, n)
        tags, nodes = g.model.mesh.getElementsByType(ttype)
        m = len(lat)
        ntags, xyz, _ = g.model.mesh.getNodes()
        coord = {int(t): (xyz[3 * k], xyz[3 * k + 1]) for k, t in enumerate(ntags)}
        conn = {int(t): [int(nodes[e * m + k]) for k in range(m)] for e, t in enumerate(tags)}
        gauss, _ = g.model.mesh.getIntegrationPoints(ttype, f"Gauss{2 * n}")
        _, det, _ = g.model.mesh.getJacobians(ttype, gauss)
        ng = len(gauss) // 3
        gauss_min = {int(t): min(det[e * ng:(e + 1) * ng]) for e, t in enumerate(tags)}
        gauss_det = {int(t): list(det[e * ng:(e + 1) * ng]) for e, t in enumerate(tags)}
        g.plugin.setNumber("AnalyseMeshQuality", "JacobianDeterminant", 1)
        g.plugin.setNumber("AnalyseMeshQuality", "CreateView", 1)
        g.plugin.setNumber("AnalyseMeshQuality", "DimensionOfElements", 2)
        g.plugin.run("AnalyseMeshQuality")
        _, etags, data, _, _ = g.view.getModelData(g.view.getTags()[-1], 0)
        ratio = {int(t): float(v[0]) for t, v in zip(etags, data)}
    return {"lat": lat, "coord": coord, "conn": conn, "gauss": [tuple(gauss[3 * i:3 * i + 2]) for i in range(ng)],
            "gauss_min": gauss_min, "gauss_det": gauss_det, "ratio": ratio}


def verify_msh(path, tmp, expect=(0, 1)):
    rep_path = tmp / (path.stem + ".report.json")
    r = bguard("verify", path, "--report", rep_path, expect=expect)
    rep = json.loads(rep_path.read_text())
    return r, rep, {e["msh_element"]: e for e in rep["elements"]}


# --------------------------------------- exact det J from the nodes (Lagrange form)

def lagrange_value_and_gradient(n, i, j, u, v):
    """Silvester's product form of the Lagrange basis function of node (i/n, j/n)
    and its (d/du, d/dv), exact: prod over the three barycentric coordinates of
    prod_{r < m} (n lambda - r) / (r + 1)."""
    def factor(x, m):
        val, der = Fraction(1), Fraction(0)
        for r in range(m):
            t = (n * x - r) / Fraction(r + 1)
            der = der * t + val * Fraction(n, r + 1)
            val *= t
        return val, der
    fa, da = factor(1 - u - v, n - i - j)
    fu, du = factor(u, i)
    fv, dv = factor(v, j)
    return fa * fu * fv, -da * fu * fv + fa * du * fv, -da * fu * fv + fa * fu * dv


def exact_jacobian(n, lat, xy, u, v):
    """det d(x, y)/d(u, v) of the Lagrange element with node doubles xy at the
    exact reference point (u, v)."""
    u, v = Fraction(u), Fraction(v)
    xu = yu = xv = yv = Fraction(0)
    for (i, j), (x, y) in zip(lat, xy):
        _, gu, gv = lagrange_value_and_gradient(n, i, j, u, v)
        x, y = Fraction(x), Fraction(y)
        xu += gu * x
        yu += gu * y
        xv += gv * x
        yv += gv * y
    return xu * yv - xv * yu


def element_xy(side, tag):
    return [side["coord"][t] for t in side["conn"][tag]]


CORNERS = [(0, 0), (1, 0), (0, 1)]


# --------------------------------------------------- gmsh's meshes as they are

@pytest.mark.parametrize("n", ORDERS)
@pytest.mark.parametrize("geo", GEOMETRIES)
def test_bguard_and_gmsh_agree_on_gmshs_meshes(meshes, tmp_path, geo, n):
    path = meshes[(geo, n)]
    side = read_back(path, n)
    r, rep, per = verify_msh(path, tmp_path)
    assert rep["input"]["format"] == "msh" and rep["input"]["version"] == "4.1"
    assert set(per) == set(side["conn"]), "bguard reads every triangle of the file, by its tag"
    assert all(e["order"] == n for e in per.values())
    assert r.stdout.count("\n") == len(per), "one verdict line per element"
    agree = 0
    for tag, e in per.items():
        bguard_ok = e["status"] == "certified_regular"
        gmsh_ok = side["ratio"][tag] > 0
        assert e["status"] != "undecided", f"element {tag}"
        assert bguard_ok == gmsh_ok, f"element {tag}: bguard {e['status']}, gmsh min J / max J {side['ratio'][tag]}"
        agree += bguard_ok == gmsh_ok
        if bguard_ok:
            # bguard's certified lower bound is below every value gmsh samples
            # (gmsh's doubles: relative slack 1e-9).
            assert e["lower_bound"] > 0
            assert e["lower_bound"] <= side["gauss_min"][tag] * (1 + 1e-9), f"element {tag}"
    # The exact evaluator used below for the folds is gmsh's det J: it matches
    # getJacobians at the Gauss points to 1e-10 relative (gmsh evaluates in
    # doubles: 5e-14 absolute on a det J of 0.05 at order 5; regular elements:
    # det J = |det J|).
    for tag in sorted(per)[:6]:
        xy = element_xy(side, tag)
        for k, (u, v) in enumerate(side["gauss"][:5]):
            exact = exact_jacobian(n, side["lat"], xy, u, v)
            assert abs(float(exact) - side["gauss_det"][tag][k]) <= 1e-10 * abs(float(exact))
    regular = sum(e["status"] == "certified_regular" for e in per.values())
    assert (r.returncode == 0) == (regular == len(per))
    TABLE.setdefault((geo, n), {}).update(
        elements=len(per), bguard_regular=regular, gmsh_valid=sum(v > 0 for v in side["ratio"].values()),
        gauss_positive=sum(v > 0 for v in side["gauss_min"].values()), agree=agree)


# ------------------------------------------------------------------- the folds

def find_fold(side, n, shared):
    """find_fold_among() on the nodes of one element only, else (order 2: a
    curved boundary element may have none) on shared edge nodes too."""
    return find_fold_among(side, n, shared, 1) or find_fold_among(side, n, shared, 2)


def find_fold_among(side, n, shared, max_use):
    """A node, direction and distance that fold one element inside while its
    corner Jacobians stay positive, found in doubles (numpy) on a lattice of
    sample points: det J is affine in the distance t (moving one node by t d
    adds a rank-one term to J), det J(p, t) = det0(p) + t L(p). For orders >= 3
    only interior nodes are moved (corner Jacobians exactly unchanged); for
    order 2 edge nodes, and t stays below the first corner's zero."""
    np = client("numpy")
    S = max(4 * n, 16)
    grid = [(Fraction(i, S), Fraction(j, S)) for i in range(S + 1) for j in range(S + 1 - i)]
    corner_rows = [grid.index((Fraction(a), Fraction(b))) for a, b in CORNERS]
    lat = side["lat"]
    m = len(lat)
    gu = np.array([[float(lagrange_value_and_gradient(n, i, j, u, v)[1]) for i, j in lat] for u, v in grid])
    gv = np.array([[float(lagrange_value_and_gradient(n, i, j, u, v)[2]) for i, j in lat] for u, v in grid])
    first_interior = 3 * n  # gmsh's order: corners, 3 (n-1) edge nodes, then interior nodes
    movable = range(first_interior, m) if n >= 3 else range(3, m)
    best = None
    for tag in sorted(side["conn"]):
        X = np.array(element_xy(side, tag))
        xu, xv = gu @ X, gv @ X
        det0 = xu[:, 0] * xv[:, 1] - xu[:, 1] * xv[:, 0]
        size = math.sqrt(abs(det0[corner_rows[0]]))
        for k in movable:
            if shared[side["conn"][tag][k]] > max_use:
                continue  # preferably a node of one element only: the fold stays in that element
            for ang in np.linspace(0, 2 * math.pi, 48, endpoint=False):
                d = np.array([math.cos(ang), math.sin(ang)])
                L = d[0] * gu[:, k] * xv[:, 1] + xu[:, 0] * d[1] * gv[:, k] - d[1] * gu[:, k] * xv[:, 0] - xu[:, 1] * d[0] * gv[:, k]
                with np.errstate(divide="ignore", invalid="ignore"):
                    zero = np.where(L < 0, -det0 / L, np.inf)
                t_corner = zero[corner_rows].min()
                zero[corner_rows] = np.inf
                p_neg = int(np.argmin(zero))
                t_neg = zero[p_neg]
                if not t_neg < 0.9 * t_corner:
                    continue
                t = min(1.25 * t_neg, 0.5 * (t_neg + t_corner))
                if t > 1.5 * size:
                    continue  # a move far beyond the element: not a fold "inside"
                if best is None or t / size < best[0]:
                    best = (t / size, tag, k, d * t, grid[p_neg])
    return best[1:] if best else None


@pytest.fixture(scope="module")
def folds(meshes, tmp_path_factory):
    """(geometry, order) -> (path of the folded copy, element tag, node tag, moved by, sample point with det J < 0)."""
    d = tmp_path_factory.mktemp("gmsh_folds")
    out = {}
    for (geo, n), path in meshes.items():
        side = read_back(path, n)
        shared = {}
        for nodes in side["conn"].values():
            for t in nodes:
                shared[t] = shared.get(t, 0) + 1
        found = find_fold(side, n, shared)
        assert found, f"{geo} order {n}: no single-node fold with positive corners found"
        tag, k, delta, p_neg = found
        node = side["conn"][tag][k]
        x, y = side["coord"][node]
        copy = d / f"{geo}_p{n}_folded.msh"
        with Gmsh(path) as g:
            g.model.mesh.setNode(node, [x + float(delta[0]), y + float(delta[1]), 0.0], [])
            g.write(str(copy))
        out[(geo, n)] = (copy, tag, node, k, p_neg, side)
    return out


@pytest.mark.parametrize("n", ORDERS)
@pytest.mark.parametrize("geo", GEOMETRIES)
def test_folded_element_is_certified_irregular_with_an_exact_witness(folds, tmp_path, geo, n):
    copy, tag, node, k, p_neg, before = folds[(geo, n)]
    side = read_back(copy, n)
    lat = side["lat"]
    xy = element_xy(side, tag)
    # The copy differs from gmsh's mesh in that one node only.
    changed = [t for t in before["coord"] if before["coord"][t] != side["coord"][t]]
    assert changed == [node]
    # Exact facts about the folded element (from the file's doubles alone):
    corners = [exact_jacobian(n, lat, xy, u, v) for u, v in CORNERS]
    assert all(c > 0 for c in corners), "corner Jacobians stay positive"
    if n >= 3:  # an interior node: its basis function has zero gradient at the corners
        orig = element_xy(before, tag)
        assert corners == [exact_jacobian(n, lat, orig, u, v) for u, v in CORNERS]
    assert exact_jacobian(n, lat, xy, *p_neg) < 0, "the element folds inside"

    r, rep, per = verify_msh(copy, tmp_path, expect=(1,))
    e = per[tag]
    assert e["status"] == "certified_irregular"
    w = e["witness"]
    u, v = (Fraction(s) for s in w["uv"])
    la, lb, lc = (Fraction(s) for s in w["barycentric"])
    assert (lb, lc) == (u, v) and la + lb + lc == 1 and min(la, lb, lc) >= 0
    # Which is right: det J at bguard's witness, evaluated independently and
    # exactly (Lagrange form of the file's nodes), is bguard's value, < 0.
    exact = exact_jacobian(n, lat, xy, u, v)
    assert exact == Fraction(w["value"])
    assert exact < 0
    assert f"element {tag} (order {n}): IRREGULAR, det J = " in r.stdout
    # Every element without the moved node keeps its verdict (regular); on
    # every element of the copy bguard and AnalyseMeshQuality agree.
    for t, et in per.items():
        if node not in side["conn"][t]:
            assert et["status"] == "certified_regular", f"element {t}"
        assert (et["status"] == "certified_regular") == (side["ratio"][t] > 0), f"element {t}"
    sharing = [t for t in per if node in side["conn"][t]]

    # gmsh's side. AnalyseMeshQuality (signed Bezier bound) catches the fold:
    assert side["ratio"][tag] < 0
    # getJacobians does not: for 2D elements it returns |det J|, positive at
    # every Gauss point of the folded element, and at the witness it gives
    # |det J| (the magnitude of the exact negative value).
    assert side["gauss_min"][tag] > 0
    with Gmsh(copy) as g:
        ttype = g.model.mesh.getElementType("Triangle", n)
        tags, _ = g.model.mesh.getElementsByType(ttype)
        _, det, _ = g.model.mesh.getJacobians(ttype, [float(u), float(v), 0.0])
        at_witness = det[list(map(int, tags)).index(tag)]
    assert at_witness > 0
    assert abs(at_witness - abs(float(exact))) <= 1e-9 * max(abs(float(c)) for c in corners)
    TABLE.setdefault((geo, n), {}).update(
        fold=dict(element=tag, node=node, kind=("interior" if k >= 3 * n else "edge") + f" (in {len(sharing)})",
                  bguard=e["status"],
                  witness=(w["uv"][0], w["uv"][1]), det_at_witness=float(exact),
                  gmsh_ratio=side["ratio"][tag], gmsh_gauss_min=side["gauss_min"][tag],
                  gmsh_at_witness=at_witness))


# --------------------------------------------------- orientation, MSH 2.2, bad files

def write_two_triangles(path, version=4.1):
    """One order-3 triangle counter-clockwise and its mirror image clockwise (same nodes, corners 0 2 1)."""
    with Gmsh() as g:
        g.model.add("two")
        s = g.model.addDiscreteEntity(2)
        lat = [(0, 0), (3, 0), (0, 3), (1, 0), (2, 0), (2, 1), (1, 2), (0, 2), (0, 1), (1, 1)]
        pts = [(2 * i, j) for i, j in lat]  # the triangle (0,0), (6,0), (0,3): integer nodes, an exact affine map
        g.model.mesh.addNodes(2, s, list(range(1, 11)), [c for x, y in pts for c in (float(x), float(y), 0.0)])
        ccw = list(range(1, 11))
        # Clockwise: corners 0, 2, 1; edges 0->2 (reversed edge 2->0), 2->1, 1->0; same centre node.
        cw = [1, 3, 2, 9, 8, 7, 6, 5, 4, 10]
        g.model.mesh.addElementsByType(s, 21, [1, 2], ccw + cw)
        g.option.setNumber("Mesh.MshFileVersion", version)
        g.write(str(path))
    return Fraction(18)  # det J of the affine map (0,0),(6,0),(0,3)


def test_clockwise_element_gmsh_valid_bguard_irregular(tmp_path):
    path = tmp_path / "two.msh"
    det = write_two_triangles(path)
    side = read_back(path, 3)
    r, rep, per = verify_msh(path, tmp_path, expect=(1,))
    assert per[1]["status"] == "certified_regular" and 18 - 1e-12 <= per[1]["lower_bound"] <= 18
    assert per[2]["status"] == "certified_irregular"
    assert Fraction(per[2]["witness"]["value"]) == -det  # det J = -18 everywhere, exactly
    assert exact_jacobian(3, side["lat"], element_xy(side, 2), 0, 0) == -det
    # gmsh: both valid (its sign is relative to each element's own corner
    # triangle), and getJacobians gives +18 for both.
    # (min J / max J = 1 up to gmsh's doubles: 1 - 2.2e-14 here)
    assert set(side["ratio"]) == {1, 2} and all(abs(r - 1) < 1e-12 for r in side["ratio"].values())
    assert all(abs(v - 18) < 1e-12 for t in (1, 2) for v in side["gauss_det"][t])


def test_msh22_gives_the_same_verdicts(meshes, folds, tmp_path):
    copy = folds[("disk", 3)][0]
    old = tmp_path / "disk_p3_folded_v22.msh"
    with Gmsh(copy) as g:
        g.option.setNumber("Mesh.MshFileVersion", 2.2)
        g.write(str(old))
    assert old.read_text().startswith("$MeshFormat\n2.2")
    _, rep41, per41 = verify_msh(copy, tmp_path, expect=(1,))
    _, rep22, per22 = verify_msh(old, tmp_path, expect=(1,))
    assert rep22["input"]["version"] == "2.2" and rep41["input"]["version"] == "4.1"
    assert {t: e["status"] for t, e in per41.items()} == {t: e["status"] for t, e in per22.items()}
    assert sum(e["status"] == "certified_irregular" for e in per22.values()) == 1


MINIMAL = """$MeshFormat
4.1 0 8
$EndMeshFormat
$Nodes
1 3 1 3
2 1 0 3
1
2
3
0 0 0
1 0 0
0 1 0
$EndNodes
$Elements
1 1 1 1
2 1 2 1
1 1 2 3
$EndElements
"""


@pytest.mark.parametrize("name,text,expect,message", [
    ("ok", MINIMAL, 0, None),
    ("binary", MINIMAL.replace("4.1 0 8", "4.1 1 8"), 3, "line 2: binary MSH files are not supported"),
    ("v40", MINIMAL.replace("4.1 0 8", "4 0 8"), 3, "line 2: MSH format version 4 is not supported"),
    ("quad", MINIMAL.replace("2 1 2 1\n1 1 2 3", "2 1 3 1\n1 1 2 3 3"), 3,
     "line 17: element 1 (4-node quadrangle, type 3) is not supported"),
    ("missing_node", MINIMAL.replace("1 1 2 3\n", "1 1 2 4\n"), 3,
     "line 17: element 1 (order-1 triangle, type 2): node tag 4 is not in $Nodes"),
    ("duplicate_node", MINIMAL.replace("1\n2\n3\n", "1\n2\n2\n"), 3, "node tag 2 appears twice"),
    ("nan", MINIMAL.replace("1 0 0\n", "nan 0 0\n"), 3, "line 11: expected a coordinate (a finite number), found \"nan\""),
    ("truncated", MINIMAL[:MINIMAL.index("$Elements")], 3, "no $Elements section"),
    ("cut_in_block", MINIMAL[:MINIMAL.index("1 1 2 3")], 3, "line 17: unexpected end of file (expected an element tag)"),
    ("huge_count", MINIMAL.replace("1 3 1 3\n2 1 0 3", "1 3 1 3\n2 1 0 999999999999999999"), 3,
     'line 13: expected a node tag (a non-negative integer), found "$EndNodes"'),
    ("tilted", MINIMAL.replace("0 1 0\n", "0 1 0.5\n"), 3,
     "line 17: element 1: node 2 has z = 0.5, other nodes z = 0: bguard verifies planar meshes"),
    ("no_triangles", MINIMAL.replace("2 1 2 1\n1 1 2 3", "1 1 1 1\n1 1 2"), 3, "no triangle elements"),
    ("not_msh", "hello\n", 3, "line 1: expected a section"),
    ("no_format", MINIMAL[MINIMAL.index("$Nodes"):], 3, "the file does not start with $MeshFormat"),
])
def test_bad_msh_files_are_refused_with_file_line_element_and_reason(tmp_path, name, text, expect, message):
    path = tmp_path / f"{name}.msh"
    path.write_text(text)
    report = tmp_path / f"{name}.json"
    r = bguard("verify", path, "--report", report, expect=(expect,))
    if message:
        assert f"{path}: " in r.stderr and message in r.stderr, r.stderr
        assert not report.exists()
    else:
        assert 1 - 1e-15 <= json.loads(report.read_text())["elements"][0]["lower_bound"] <= 1


def test_msh_usage_errors(tmp_path):
    path = tmp_path / "one.msh"
    path.write_text(MINIMAL)
    r = bguard("verify", path, "--curves", path, expect=(2,))
    assert "--curves is not supported with an .msh mesh" in r.stderr
    r = bguard("verify", tmp_path / "missing.msh", expect=(5,))
    assert "missing.msh" in r.stderr


def test_zz_agreement_table():
    """Prints the per-geometry, per-order table (run with -s to see it)."""
    if not TABLE:
        pytest.skip("no rows (gmsh missing or the tests above did not run)")
    print("\n| geometry | order | elements | bguard regular | gmsh AnalyseMeshQuality valid | gmsh Gauss |det| > 0 | "
          "agree | fold: node | bguard | det J at witness (exact, as double) | gmsh min J/max J | gmsh Gauss min |det| |")
    for (geo, n), row in sorted(TABLE.items()):
        f = row.get("fold", {})
        print(f"| {geo} | {n} | {row.get('elements')} | {row.get('bguard_regular')} | {row.get('gmsh_valid')} | "
              f"{row.get('gauss_positive')} | {row.get('agree')} | {f.get('kind')} {f.get('node')} of {f.get('element')} | "
              f"{f.get('bguard')} at (u, v) = ({f.get('witness', ('', ''))[0]}, {f.get('witness', ('', ''))[1]}) | "
              f"{f.get('det_at_witness', float('nan')):.6g} | {f.get('gmsh_ratio', float('nan')):.4g} | "
              f"{f.get('gmsh_gauss_min', float('nan')):.4g} |")
