"""`bguard export` round trips through the real clients (gmsh's Python API,
VTK's Python package, meshio), on meshes made by `bguard mesh` from small
generated inputs: polynomial A-style loops of degree 1 to 10, BG Fig. 17
(boundary, interface and feature curves), rational RBG Fig. 8 (closed) and
RBG Fig. 7 (bbox); exact meshes, and float-backend ones of A3 and RBG Fig. 8. Each client test skips with a message when the client is
not installed (scripts/setup.sh installs all three from reports/requirements.txt).

The reference for every comparison is the exact Bezier map of the mesh JSON,
evaluated here with Python fractions (independently of bguard's C++ code)."""
import json
import math
import os
import subprocess
import xml.etree.ElementTree as ET
from fractions import Fraction

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
BGUARD = os.environ.get("BGUARD_BINARY") or os.path.join(HERE, "..", "..", "build", "bin", "bguard")
DEGREES = list(range(1, 11))


def client(name):
    try:
        return __import__(name)
    except ImportError:
        pytest.skip(f"{name} is not installed (scripts/setup.sh installs it from reports/requirements.txt)")


def bguard(*args, expect=0):
    r = subprocess.run([BGUARD, *map(str, args)], capture_output=True, text=True, timeout=300)
    assert r.returncode == expect, f"bguard {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}"
    return r


# ---------------------------------------------------------------- the meshes

@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """name -> (mesh JSON path, curves path, parsed mesh): every mesh certified by `bguard verify`."""
    d = tmp_path_factory.mktemp("export")
    cases = {}

    def add(name, curves, backend="exact"):
        mesh = d / f"{name}.mesh.json"
        bguard("mesh", curves, "-o", mesh, "--backend", backend)
        # Certified: regular, conforming (float: to the rounded curves), C0, partition.
        bguard("verify", mesh, "--curves", curves, *(["--conformance", "rounded"] if backend == "float" else []))
        cases[name] = (str(mesh), str(curves), load_mesh(mesh))

    for n in DEGREES:
        bguard("gen", "A", "--count", 1, "--degree", n, "--curves", 6, "--out", d / f"A{n}", "--quiet")
        add(f"A{n}", d / f"A{n}" / "A_0000.json")
    add("A3float", d / "A3" / "A_0000.json", backend="float")
    bguard("gen", "bg-fig17", "--out", d / "f17", "--quiet")
    add("fig17", d / "f17" / "bg-fig17.json")
    bguard("gen", "rbg-fig8", "--out", d / "r8", "--quiet")
    add("rbg8", d / "r8" / "rbg-fig8.json")
    add("rbg8float", d / "r8" / "rbg-fig8.json", backend="float")
    bguard("gen", "rbg-fig7", "--out", d / "r7", "--quiet")
    add("rbg7", d / "r7" / "rbg-fig7_w1221.json")
    return d, cases


def q(v):
    return Fraction(v)  # JSON numbers are exact doubles, strings "p/q" exact rationals


def load_mesh(path):
    doc = json.loads(open(path).read())
    n = doc["degree"]
    cps = [[(q(x), q(y)) for x, y in tri] for tri in doc["control_points"]]
    ws = [[q(w) for w in tri] for tri in doc["weights"]] if "weights" in doc else None
    return {"n": n, "cps": cps, "ws": ws, "doc": doc}


def bidx(n, i, j):
    return (n - i) * (n - i + 1) // 2 + (n - i - j)


def bernstein_values(n, lb, lc):
    """B_{IJK}(1-lb-lc, lb, lc) for every Bernstein index, in bguard's layout."""
    la = 1 - lb - lc
    out = [None] * ((n + 1) * (n + 2) // 2)
    for i in range(n, -1, -1):
        for j in range(n - i, -1, -1):
            k = n - i - j
            c = math.factorial(n) // (math.factorial(i) * math.factorial(j) * math.factorial(k))
            out[bidx(n, i, j)] = c * la**i * lb**j * lc**k
    return out


def map_at(mesh, t, basis):
    """The exact (rational) Bezier map of triangle t with precomputed Bernstein values."""
    cp = mesh["cps"][t]
    if mesh["ws"] is None:
        return (sum(b * p[0] for b, p in zip(basis, cp)), sum(b * p[1] for b, p in zip(basis, cp)))
    w = mesh["ws"][t]
    den = sum(b * wi for b, wi in zip(basis, w))
    return (sum(b * wi * p[0] for b, wi, p in zip(basis, w, cp)) / den,
            sum(b * wi * p[1] for b, wi, p in zip(basis, w, cp)) / den)


def mesh_size(mesh):
    xs = [p[0] for tri in mesh["cps"] for p in tri]
    ys = [p[1] for tri in mesh["cps"] for p in tri]
    return math.hypot(float(max(xs) - min(xs)), float(max(ys) - min(ys)))


def curve_point(curve, t):
    """Exact point of an input curve (bguard-curves or authors' form) at parameter t (de Casteljau)."""
    poles = [(q(x), q(y)) for x, y in curve["poles"]]
    w = [q(v) for v in curve.get("weights", curve.get("weigths", [1] * len(poles)))]
    h = [(wi * p[0], wi * p[1], wi) for p, wi in zip(poles, w)]
    while len(h) > 1:
        h = [tuple((1 - t) * a + t * b for a, b in zip(h[k], h[k + 1])) for k in range(len(h) - 1)]
    return h[0][0] / h[0][2], h[0][1] / h[0][2]


def input_curves(path):
    doc = json.loads(open(path).read())
    return doc["curves"] if isinstance(doc, dict) else doc


# ---------------------------------------------------------------- gmsh

class Gmsh:
    def __init__(self, path):
        self.g = client("gmsh")
        self.g.initialize()
        self.g.option.setNumber("General.Terminal", 0)
        self.g.open(str(path))

    def __enter__(self):
        return self.g

    def __exit__(self, *exc):
        self.g.finalize()


def export(work, name, to, *extra, expect=0):
    d, cases = work
    mesh, curves, _ = cases[name]
    out = d / f"{name}{'_'.join([''] + [e.strip('-') for e in extra if e.startswith('--')])}.{to}"
    r = bguard("export", mesh, "--to", to, "-o", out, "--curves", curves, *extra, expect=expect)
    return out, r


@pytest.mark.parametrize("name", [f"A{n}" for n in DEGREES] + ["fig17", "A3float"])
def test_gmsh_nodes_are_the_bezier_map_at_gmshs_reference_nodes(work, name):
    mesh = work[1][name][2]
    n = mesh["n"]
    out, _ = export(work, name, "msh")
    with Gmsh(out) as g:
        ttype = g.model.mesh.getElementType("Triangle", n)
        local = g.model.mesh.getElementProperties(ttype)[4]
        lattice = [(round(local[2 * k] * n), round(local[2 * k + 1] * n)) for k in range(len(local) // 2)]
        bases = [bernstein_values(n, Fraction(i, n), Fraction(j, n)) for i, j in lattice]
        tags, nodes = g.model.mesh.getElementsByType(ttype)
        assert len(tags) == len(mesh["cps"])
        m = len(lattice)
        for e, tag in enumerate(tags):
            t = int(tag) - 1  # element tag = triangle index + 1
            for k in range(m):
                x, y, z, *_ = g.model.mesh.getNode(int(nodes[e * m + k]))[0]
                ex, ey = map_at(mesh, t, bases[k])
                # The nearest doubles of the exact values: equal, not just close.
                assert (x, y, z) == (float(ex), float(ey), 0.0), f"triangle {t} node {k}"


def lagrange_basis(n, i, j, la, lb, lc):
    """Equispaced Lagrange basis function of node (n-i-j, i, j)/n (Silvester's product form), exact."""
    v = Fraction(1)
    for r in range(n - i - j):
        v *= (n * la - r) / (r + 1)
    for r in range(i):
        v *= (n * lb - r) / (r + 1)
    for r in range(j):
        v *= (n * lc - r) / (r + 1)
    return v


@pytest.mark.parametrize("name", [f"A{n}" for n in DEGREES] + ["fig17"])
def test_gmsh_evaluates_the_bezier_map_between_the_nodes(work, name):
    """Between the nodes: the exact Lagrange interpolant of the written nodes
    is bguard's map up to the nodes' rounding (a proven bound), and gmsh's own
    evaluation (getJacobians' coordinates) is within 1e-12 up to degree 6. Above,
    gmsh's double-precision Lagrange basis loses about a factor 8 per degree
    (measured on A10: 1.3e-11 from gmsh where the exact interpolant of the
    same nodes is within 8e-17), so its tolerance grows by that factor."""
    mesh = work[1][name][2]
    n = mesh["n"]
    size = mesh_size(mesh)
    out, _ = export(work, name, "msh")
    pts = [(0.2, 0.3), (1 / 7, 4 / 7), (0.05, 0.9), (0.61, 0.13)]
    bases = [bernstein_values(n, Fraction(u), Fraction(v)) for u, v in pts]
    with Gmsh(out) as g:
        ttype = g.model.mesh.getElementType("Triangle", n)
        local = g.model.mesh.getElementProperties(ttype)[4]
        lattice = [(round(local[2 * k] * n), round(local[2 * k + 1] * n)) for k in range(len(local) // 2)]
        tags, nodes = g.model.mesh.getElementsByType(ttype)
        _, _, coord = g.model.mesh.getJacobians(ttype, [c for u, v in pts for c in (u, v, 0.0)])
        xy = {int(t): c for t, c in zip(g.model.mesh.getNodes()[0], zip(*[iter(g.model.mesh.getNodes()[1])] * 3))}
    m = len(lattice)
    phis = [[lagrange_basis(n, i, j, 1 - Fraction(u) - Fraction(v), Fraction(u), Fraction(v)) for i, j in lattice]
            for u, v in pts]
    gmsh_dev = 0.0
    for e, tag in enumerate(tags[:40]):
        ids = [int(nodes[e * m + k]) for k in range(m)]
        # Each node is the nearest double of the exact value: off by at most
        # half an ulp, <= 2^-53 |coordinate| per coordinate.
        rounding = Fraction(max(abs(c) for i in ids for c in xy[i][:2])) / 2**53
        for k in range(len(pts)):
            ex, ey = map_at(mesh, int(tag) - 1, bases[k])
            ix = sum(f * Fraction(xy[i][0]) for f, i in zip(phis[k], ids))
            iy = sum(f * Fraction(xy[i][1]) for f, i in zip(phis[k], ids))
            # Exact interpolant of the written nodes vs the map: at most the
            # Lebesgue function sum |phi| times the nodes' rounding (exact test).
            bound = sum(abs(f) for f in phis[k]) * rounding
            assert abs(ix - ex) <= bound and abs(iy - ey) <= bound, f"element {tag} point {k}"
            x, y = coord[3 * (e * len(pts) + k)], coord[3 * (e * len(pts) + k) + 1]
            gmsh_dev = max(gmsh_dev, math.hypot(x - float(ex), y - float(ey)) / size)
    tol = 1e-12 * 8.0 ** max(0, n - 6)
    assert gmsh_dev <= tol, f"gmsh's evaluation: relative deviation {gmsh_dev:.3g} > {tol:.3g}"


@pytest.mark.parametrize("name", [f"A{n}" for n in DEGREES] + ["fig17"])
def test_gmsh_finds_no_nonpositive_jacobian_on_certified_meshes(work, name):
    mesh = work[1][name][2]
    n = mesh["n"]
    out, _ = export(work, name, "msh")
    with Gmsh(out) as g:
        ttype = g.model.mesh.getElementType("Triangle", n)
        # gmsh's integration points of order 2n (where a solver evaluates).
        local, _ = g.model.mesh.getIntegrationPoints(ttype, f"Gauss{2 * n}")
        _, det, _ = g.model.mesh.getJacobians(ttype, local)
        assert min(det) > 0
        # gmsh's certified bound (Bezier coefficients of the Jacobian,
        # AnalyseMeshQuality): min J / max J per element.
        g.plugin.setNumber("AnalyseMeshQuality", "JacobianDeterminant", 1)
        g.plugin.setNumber("AnalyseMeshQuality", "CreateView", 1)
        g.plugin.setNumber("AnalyseMeshQuality", "DimensionOfElements", 2)
        g.plugin.run("AnalyseMeshQuality")
        view = g.view.getTags()[-1]
        _, etags, data, _, _ = g.view.getModelData(view, 0)
        assert len(etags) == len(mesh["cps"])
        assert min(v[0] for v in data) > 0, "gmsh's minJ/maxJ"


@pytest.mark.parametrize("name", ["A3", "fig17", "rbg7"])
def test_gmsh_physical_groups_and_line_elements_on_the_input_curves(work, name):
    _, cases = work
    _, curves_path, mesh = cases[name]
    curves = input_curves(curves_path)
    n = mesh["n"]
    extra = ("--approximate",) if mesh["ws"] is not None else ()
    out, _ = export(work, name, "msh", *extra)
    # Expected groups: one per tagged curve (tag = position + 1) and per role.
    tagged = sorted({ce["curve"] for ce in mesh["doc"]["curve_edges"]})
    roles = sorted({curves[c].get("role", "boundary") for c in tagged})
    # Curve edges by their exact end points: (start, end) -> (curve, t0, t1).
    ends = {}
    for ce in mesh["doc"]["curve_edges"]:
        c, t0, t1 = ce["curve"], q(ce["t0"]), q(ce["t1"])
        a, b = curve_point(curves[c], t0), curve_point(curves[c], t1)
        key = (tuple(map(float, a)), tuple(map(float, b)))
        ends[key] = (c, t0, t1)
        ends[(key[1], key[0])] = (c, t1, t0)
    size = mesh_size(mesh)
    with Gmsh(out) as g:
        groups = {g.model.getPhysicalName(dim, tag): (dim, tag) for dim, tag in g.model.getPhysicalGroups()}
        assert groups["domain"] == (2, 1)
        for c in tagged:
            name_c = [k for k, v in groups.items() if v == (1, c + 1)]
            assert name_c and name_c[0].startswith(f"curve_{c}"), groups
        for r in roles:
            assert groups[r][0] == 1
        if mesh["doc"]["domain"]["mode"] == "bbox":
            assert "mesh_boundary" in groups
        ltype = g.model.mesh.getElementType("Line", n)
        xi = [-0.8, -0.31, 0.17, 0.66]
        worst = 0.0
        for c in tagged:
            ents = g.model.getEntitiesForPhysicalGroup(1, c + 1)
            assert list(ents) == [c + 1]
            for r in roles:  # the curve entity is in its role's group too
                if curves[c].get("role", "boundary") == r:
                    assert c + 1 in g.model.getEntitiesForPhysicalGroup(1, groups[r][1])
            etags, enodes = g.model.mesh.getElementsByType(ltype, c + 1)
            assert len(etags) > 0
            _, _, coord = g.model.mesh.getJacobians(ltype, [v for x in xi for v in (x, 0.0, 0.0)], c + 1)
            for e in range(len(etags)):
                a = tuple(g.model.mesh.getNode(int(enodes[e * (n + 1)]))[0][:2])
                b = tuple(g.model.mesh.getNode(int(enodes[e * (n + 1) + 1]))[0][:2])
                cc, t0, t1 = ends[(a, b)]
                assert cc == c
                for k, x in enumerate(xi):
                    # gmsh's line at xi is the curve at t0 + s (t1 - t0), s = (xi + 1) / 2.
                    px, py = curve_point(curves[c], t0 + (Fraction(x) + 1) / 2 * (t1 - t0))
                    gx, gy = coord[3 * (e * len(xi) + k)], coord[3 * (e * len(xi) + k) + 1]
                    worst = max(worst, math.hypot(gx - float(px), gy - float(py)) / size)
    if mesh["ws"] is None:
        assert worst <= 1e-12, f"relative deviation of the line elements from the curves {worst:.3g}"
    # (rational: interpolated conics; their error is measured in the rational test below)


def test_gmsh_catches_control_points_in_lagrange_slots(work, tmp_path):
    """The authors' export writes Bezier control points into the node slots.
    gmsh then evaluates a different element: the check above (gmsh's
    geometry against the curves) finds it off the curves and off the map."""
    name = "A3"
    mesh = work[1][name][2]
    n = mesh["n"]
    size = mesh_size(mesh)
    good, _ = export(work, name, "msh")
    wrong = tmp_path / "control_points_as_nodes.msh"
    with Gmsh(good) as g:
        ttype = g.model.mesh.getElementType("Triangle", n)
        local = g.model.mesh.getElementProperties(ttype)[4]
        lattice = [(round(local[2 * k] * n), round(local[2 * k + 1] * n)) for k in range(len(local) // 2)]
        tags, nodes = g.model.mesh.getElementsByType(ttype)
        m = len(lattice)
        for e, tag in enumerate(tags):
            for k, (i, j) in enumerate(lattice):
                x, y = mesh["cps"][int(tag) - 1][bidx(n, n - i - j, i)]  # the control point at that slot
                g.model.mesh.setNode(int(nodes[e * m + k]), [float(x), float(y), 0.0], [])
        g.write(str(wrong))

    def deviation(path):
        pts = [(0.2, 0.3), (0.5, 0.0), (0.0, 1 / 3)]  # inside, on edge a->b, on edge c->a
        bases = [bernstein_values(n, Fraction(u), Fraction(v)) for u, v in pts]
        with Gmsh(path) as g:
            ttype = g.model.mesh.getElementType("Triangle", n)
            tags, _ = g.model.mesh.getElementsByType(ttype)
            _, _, coord = g.model.mesh.getJacobians(ttype, [c for u, v in pts for c in (u, v, 0.0)])
        worst = 0.0
        for e, tag in enumerate(tags):
            for k in range(len(pts)):
                ex, ey = map_at(mesh, int(tag) - 1, bases[k])
                worst = max(worst, math.hypot(coord[3 * (e * len(pts) + k)] - float(ex),
                                              coord[3 * (e * len(pts) + k) + 1] - float(ey)) / size)
        return worst

    assert deviation(good) <= 1e-12
    assert deviation(wrong) > 1e-4  # caught: the written element is not bguard's


def test_rational_mesh_refused_by_msh_unless_approximated_and_the_error_is_what_gmsh_sees(work):
    d, cases = work
    mesh_path, curves, mesh = cases["rbg8"]
    n = mesh["n"]
    refused = d / "refused.msh"
    r = bguard("export", mesh_path, "--to", "msh", "-o", refused, expect=3)
    assert "rational" in r.stderr and "--approximate" in r.stderr and mesh_path in r.stderr
    assert not refused.exists()
    report = d / "rbg8_report.json"
    out, r = export(work, "rbg8", "msh", "--approximate", "--report", str(report))
    rep = json.loads(report.read_text())
    assert rep["approximated"] and rep["max_error"] > 0
    assert "max error" in r.stderr and "sampled, not a bound" in r.stderr
    # Recompute the error with gmsh's evaluation of the written elements on
    # the same grid (step 1/(4n)) against the exact rational map.
    s = 4 * n
    grid = [(Fraction(p, s), Fraction(k, s)) for p in range(s + 1) for k in range(s + 1 - p)]
    bases = [bernstein_values(n, u, v) for u, v in grid]
    with Gmsh(out) as g:
        ttype = g.model.mesh.getElementType("Triangle", n)
        tags, nodes = g.model.mesh.getElementsByType(ttype)
        _, _, coord = g.model.mesh.getJacobians(ttype, [float(c) for u, v in grid for c in (u, v, 0)])
        # The nodes themselves are the exact rational map's values, rounded once.
        local = g.model.mesh.getElementProperties(ttype)[4]
        lattice = [(round(local[2 * k] * n), round(local[2 * k + 1] * n)) for k in range(len(local) // 2)]
        m = len(lattice)
        for k, (i, j) in enumerate(lattice):
            ex, ey = map_at(mesh, int(tags[0]) - 1, bernstein_values(n, Fraction(i, n), Fraction(j, n)))
            assert tuple(g.model.mesh.getNode(int(nodes[k]))[0][:2]) == (float(ex), float(ey))
    worst = 0.0
    for e, tag in enumerate(tags):
        for k in range(len(grid)):
            ex, ey = map_at(mesh, int(tag) - 1, bases[k])
            worst = max(worst, math.hypot(coord[3 * (e * len(grid) + k)] - float(ex),
                                          coord[3 * (e * len(grid) + k) + 1] - float(ey)))
    assert worst == pytest.approx(rep["max_error"], rel=1e-9)
    assert rep["error_samples"] == len(grid) * len(tags)


# ---------------------------------------------------------------- VTK

def vtk_cells(path):
    vtk = client("vtk")
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    return vtk, r.GetOutput()


@pytest.mark.parametrize("name", [f"A{n}" for n in DEGREES] + ["fig17", "A3float", "rbg8", "rbg8float", "rbg7"])
def test_vtk_bezier_cells_evaluate_to_bguards_map(work, name):
    mesh = work[1][name][2]
    n = mesh["n"]
    size = mesh_size(mesh)
    out, _ = export(work, name, "vtu")
    vtk, ug = vtk_cells(out)
    T = len(mesh["cps"])
    types = [ug.GetCellType(i) for i in range(ug.GetNumberOfCells())]
    assert types[:T] == [76] * T and set(types[T:]) <= {75}
    degrees = ug.GetCellData().GetHigherOrderDegrees()
    assert degrees is not None and degrees.GetTuple3(0) == (n, n, 0)
    weights = ug.GetPointData().GetRationalWeights()
    assert (weights is not None) == (mesh["ws"] is not None)
    pts = [(0.2, 0.3), (1 / 3, 1 / 3), (0.7, 0.05), (0.0, 0.5), (0.1, 0.85)]
    bases = [bernstein_values(n, Fraction(u), Fraction(v)) for u, v in pts]
    worst = 0.0
    for t in range(T):
        cell = ug.GetCell(t)
        assert cell.GetClassName() == "vtkBezierTriangle"
        w = [0.0] * cell.GetNumberOfPoints()
        for k, (u, v) in enumerate(pts):
            x = [0.0, 0.0, 0.0]
            cell.EvaluateLocation(vtk.reference(0), [u, v, 0.0], x, w)
            ex, ey = map_at(mesh, t, bases[k])
            worst = max(worst, math.hypot(x[0] - float(ex), x[1] - float(ey)) / size)
    assert worst <= 1e-12, f"relative deviation {worst:.3g}"


def test_vtk_point_order_is_gmshs(work):
    """VTK's Bezier triangle parametric node positions are gmsh's node order (node_layout.hpp)."""
    vtk = client("vtk")
    gm = client("gmsh")
    gm.initialize()
    try:
        for n in DEGREES:
            local = gm.model.mesh.getElementProperties(gm.model.mesh.getElementType("Triangle", n))[4]
            cell = vtk.vtkBezierTriangle()
            m = (n + 1) * (n + 2) // 2
            cell.GetPointIds().SetNumberOfIds(m)
            cell.GetPoints().SetNumberOfPoints(m)
            for i in range(m):
                cell.GetPointIds().SetId(i, i)
            cell.Initialize()
            pc = cell.GetParametricCoords()
            assert [round(pc[3 * k] * n) for k in range(m)] == [round(local[2 * k] * n) for k in range(m)]
            assert [round(pc[3 * k + 1] * n) for k in range(m)] == [round(local[2 * k + 1] * n) for k in range(m)]
    finally:
        gm.finalize()


# ---------------------------------------------------------------- meshio

@pytest.mark.parametrize("name", ["A1", "A3", "A10", "fig17"])
def test_meshio_reads_msh_and_lagrange_vtu(work, name):
    meshio = client("meshio")
    mesh = work[1][name][2]
    n = mesh["n"]
    T = len(mesh["cps"])
    m = (n + 1) * (n + 2) // 2
    msh, _ = export(work, name, "msh")
    a = meshio.read(str(msh))
    tri = [c for c in a.cells if c.type.startswith("triangle")]
    assert sum(len(c.data) for c in tri) == T and tri[0].data.shape[1] == m
    assert "domain" in a.field_data
    vtu, _ = export(work, name, "vtu", "--vtk-cells", "lagrange")
    b = meshio.read(str(vtu))
    assert len(b.points) == len(a.points)
    assert sum(len(c.data) for c in b.cells if "TRIANGLE" in c.type) == T
    # The same nodes: the Lagrange vtu's points are the msh's.
    assert sorted(map(tuple, b.points.tolist())) == sorted(map(tuple, a.points.tolist()))


def test_meshio_on_bezier_vtu(work):
    """meshio 5.3.5 has no point counts for VTK's Bezier cells (KeyError
    'VTK_BEZIER_TRIANGLE'; nschloe/meshio PR #1389, open): the Bezier .vtu is
    for VTK / ParaView; meshio users take --vtk-cells lagrange (above)."""
    meshio = client("meshio")
    out, _ = export(work, "A3", "vtu")
    try:
        got = meshio.read(str(out))
    except KeyError as e:
        assert "VTK_BEZIER_TRIANGLE" in str(e)
        pytest.xfail("meshio cannot read VTK Bezier cells (nschloe/meshio PR #1389)")
    # A meshio that reads them must see the control points.
    assert len(got.points) == int(ET.parse(out).getroot().find(".//Piece").get("NumberOfPoints"))


# ---------------------------------------------------------------- SVG and bad input

def test_svg_has_one_path_per_element_and_curve(work):
    _, cases = work
    _, curves_path, mesh = cases["fig17"]
    out, r = export(work, "fig17", "svg", "--iso", "3")
    root = ET.parse(out).getroot()
    ns = {"s": "http://www.w3.org/2000/svg"}
    groups = {g.get("id"): g for g in root.findall("s:g", ns)}
    assert len(groups["elements"].findall("s:path", ns)) == len(mesh["cps"])
    assert len(groups["curves"].findall("s:path", ns)) == len(input_curves(curves_path))
    assert len(groups["iso"].findall("s:path", ns)) == len(mesh["cps"])
    # Degree 3 polynomial: every segment exact (L or C), none sampled.
    assert "0 sampled" in r.stderr


def test_bad_input_exit_codes_and_no_partial_output(work, tmp_path):
    d, cases = work
    mesh_path = cases["A3"][0]
    out = tmp_path / "x.msh"
    assert "usage" in bguard("export", mesh_path, "--to", "obj", "-o", out, expect=2).stderr
    bguard("export", mesh_path, "-o", tmp_path / "x.obj", expect=2)  # no --to, unknown ending
    assert "cannot open" in bguard("export", tmp_path / "missing.json", "-o", out, expect=5).stderr
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "bguard-mesh", "version": 2}')
    assert "version" in bguard("export", bad, "-o", out, expect=3).stderr
    bguard("export", mesh_path, "-o", tmp_path / "no_dir" / "x.msh", expect=5)
    assert not out.exists() and not (tmp_path / "no_dir").exists()
    assert [p.name for p in tmp_path.iterdir() if ".tmp." in p.name] == []
