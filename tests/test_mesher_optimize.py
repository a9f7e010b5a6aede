"""Optimisation above the certified floor, exact corners and boundary edge tags (issue 18).

The floor is checked on every optimised mesh (exactly, as the mesher's last stage does,
and in floating point against the certificate), with quality that only improves, the
boundary on f = 0 within the root bracketing's tolerance, triangles counter-clockwise,
boundary loops unchanged in count, area kept (exactly for interior moves and flips, and on
straight polygon sides), and a deterministic result.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mesher
from mesher import shapes
from mesher.tri.corners import CornerWarning
from mesher import MeshError
from mesher.tri.optimize import min_angles, optimize_mesh
from mesher.tri.verify import failing_triangles, tan_upper
from strategies import (
    PAPER_ALPHA,
    assert_angles_at_least,
    assert_conforming,
    bound_degrees,
    inside_domains,
    polygons,
)

FEW = settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
BOUND = bound_degrees(PAPER_ALPHA, "corner", False)


def _floor_exact(m):
    assert failing_triangles(m.points, m.triangles, tan_upper(m.stats["angle_bound"])).size == 0


def _on_zero_set(m, f, which):
    """Every listed vertex is within the bracketing tolerance of f = 0: f takes both signs
    (or is 0) on a circle of radius 1e-10 of the longest boundary edge around it."""
    e = m.boundary_edges()
    r = 1e-10 * float(np.hypot(*(m.points[e[:, 0]] - m.points[e[:, 1]]).T).max())
    th = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    p = m.points[which]
    x = p[:, :1] + r * np.cos(th)[None]
    y = p[:, 1:] + r * np.sin(th)[None]
    v = f(x.ravel(), y.ravel()).reshape(x.shape)
    ok = ((v <= 0).any(axis=1) & (v >= 0).any(axis=1)) | (f(p[:, 0], p[:, 1]) == 0)
    assert ok.all(), f"{(~ok).sum()} boundary vertices off f = 0, first {p[~ok][0].tolist()}"


@pytest.mark.parametrize("bal", ["corner", "edge"])
@FEW
@given(dom=inside_domains, h=st.sampled_from([2 / 16, 2 / 32, 0.07, 2 / 48]))
def test_optimised_meshes_keep_the_floor(bal, dom, h):
    """Over random shapes and sizes: the floor holds exactly, quality does not drop, the
    mesh stays conforming and counter-clockwise with as many boundary loops and
    triangles, the boundary stays on f = 0, and the area changes only by the boundary's
    chord error."""
    try:
        m0 = mesher.mesh(dom.f, dom.bbox, h, balance=bal)
    except MeshError as exc:
        assert "no inside point" in str(exc) or "mesh is empty" in str(exc)
        return
    m = mesher.mesh(dom.f, dom.bbox, h, balance=bal, optimize=True)
    bound = bound_degrees(PAPER_ALPHA, bal, False)
    assert m.stats["angle_bound"] == m0.stats["angle_bound"] == pytest.approx(bound, abs=1e-6)
    _floor_exact(m)
    assert_angles_at_least(m, bound)
    assert m.angles().min() >= m0.angles().min() - 1e-9
    assert_conforming(m)
    assert m.triangles.shape == m0.triangles.shape
    assert len(m.boundary_loops()) == len(m0.boundary_loops())
    b = m.boundary_vertices()
    moved = b[(m.points[b] != m0.points[b]).any(axis=1)]
    _on_zero_set(m, dom.f, moved)
    e = m0.boundary_edges()
    longest = float(np.hypot(*(m0.points[e[:, 0]] - m0.points[e[:, 1]]).T).max())
    assert abs(m.area() - m0.area()) <= e.shape[0] * longest**2


def test_quality_improves_and_is_deterministic():
    """On the disk and the annulus the smallest angle goes from about 12 deg to above 30,
    and two runs give the same arrays."""
    for s in (shapes.disk(), shapes.BUILTIN["annulus"]()):
        m0 = mesher.mesh(s, s.bbox, 0.05)
        m = mesher.mesh(s, s.bbox, 0.05, optimize=True)
        again = mesher.mesh(s, s.bbox, 0.05, optimize=True)
        assert np.array_equal(m.points, again.points) and np.array_equal(m.triangles, again.triangles)
        q0, q = m0.quality(), m.quality()
        assert q0["min_angle"] < 13 and q["min_angle"] > 30
        assert q["max_angle"] < q0["max_angle"]
        assert min_angles(m.points[m.triangles]).mean() > min_angles(m0.points[m0.triangles]).mean()
        st = m.stats["optimize"]
        assert st["moved_interior"] > 0 and st["moved_boundary"] > 0 and st["flips"] > 0
        _floor_exact(m)


@FEW
@given(dom=polygons(), h=st.sampled_from([2 / 16, 2 / 32, 0.07]))
def test_polygons_keep_area_and_corners(dom, h):
    """Random polygons: corners exact (or reported), area kept by the optimisation (their
    sides are straight, so sliding along them keeps it), floor exact."""
    with _no_fail():
        try:
            m0 = mesher.mesh(dom.f, dom.bbox, h)
        except MeshError as exc:
            assert "no inside point" in str(exc) or "mesh is empty" in str(exc)
            return
        m = mesher.mesh(dom.f, dom.bbox, h, optimize=True)
    for mm in (m0, m):
        _floor_exact(mm)
        at = mm.corner_vertices
        ring = dom.f.rings[0]
        hit = at >= 0
        assert len(mm.stats["corners_missed"]) == (~hit).sum()
        # every kept corner is exactly a vertex of the mesh
        P = {tuple(p) for p in mm.points[at[hit]].tolist()}
        assert P <= {tuple(p) for p in ring.tolist()}
        if hit.all():
            assert mm.area() == pytest.approx(dom.area, rel=1e-9)
    if (m0.corner_vertices >= 0).all():
        assert m.area() == pytest.approx(m0.area(), rel=1e-9)
    assert np.array_equal(m.points[m.corner_vertices[m.corner_vertices >= 0]],
                          m0.points[m0.corner_vertices[m0.corner_vertices >= 0]])


class _no_fail:
    """Corner warnings are allowed (they are the report); nothing else is raised."""

    def __enter__(self):
        import warnings

        self._w = warnings.catch_warnings()
        self._w.__enter__()
        warnings.simplefilter("ignore", CornerWarning)

    def __exit__(self, *exc):
        self._w.__exit__(*exc)
        return False


def test_unit_square_has_area_one():
    """Issue 18 reproducer: the unit square at h_min 0.1 had area 0.9975 (chamfered
    corners); now 1 to float precision, with each corner a vertex, optimised or not."""
    sq = shapes.polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    chamfered = mesher.mesh(sq, sq.bbox, 0.1, corners=())
    assert chamfered.area() == pytest.approx(0.9975, abs=1e-12)
    for opt in (False, True):
        m = mesher.mesh(sq, sq.bbox, 0.1, optimize=opt)
        assert m.area() == pytest.approx(1.0, abs=1e-13)
        assert sorted(map(tuple, m.points[m.corner_vertices].tolist())) == [(0, 0), (0, 1), (1, 0), (1, 1)]
        assert m.stats["corners_missed"] == []
        _floor_exact(m)


@pytest.mark.parametrize("box", [(-1.13, -1.07, 1.1, 1.1), (-1.1, -1.1, 1.1, 1.1)])
@pytest.mark.parametrize("h", [0.1, 0.07, 0.03])
def test_l_shape_reentrant_corner_is_exact(box, h):
    """Issue 18 reproducer: the L-shape's re-entrant corner was off by 0.006 where the
    grid does not align with it; now it is a vertex and the area is 3."""
    L = shapes.polygon([(-1, -1), (1, -1), (1, 0), (0, 0), (0, 1), (-1, 1)])
    off = mesher.mesh(L, box, h, corners=())
    for opt in (False, True):
        m = mesher.mesh(L, box, h, optimize=opt)
        assert (m.points == 0.0).all(axis=1).any()
        assert m.area() == pytest.approx(3.0, abs=1e-12)
        _floor_exact(m)
    if box[0] == -1.13 and h != 0.03:  # there the grid does not align: the corner was cut
        assert np.hypot(*off.points.T).min() > 1e-3


def test_named_corners_of_a_cut_function():
    """A cut function (the max of four half-planes) with its corners named: kept exactly."""
    f = lambda x, y: np.maximum(np.maximum(-x, x - 1), np.maximum(-y, y - 1))  # noqa: E731
    box = (-0.07, -0.11, 1.06, 1.05)
    assert mesher.mesh(f, box, 0.05).area() < 1 - 1e-4
    m = mesher.mesh(f, box, 0.05, corners=[(0, 0), (1, 0), (1, 1), (0, 1)], optimize=True)
    assert m.area() == pytest.approx(1.0, abs=1e-12)
    _floor_exact(m)


def test_a_corner_that_cannot_be_kept_is_reported():
    """A corner named away from any boundary vertex reachable under the floor: a
    CornerWarning names it, the mesh still has the floor."""
    d = shapes.disk()
    with pytest.warns(CornerWarning, match=r"1 corner\(s\) not kept exactly.*\(0, 0\)"):
        m = mesher.mesh(d, d.bbox, 0.1, corners=[(0.0, 0.0)])
    assert m.stats["corners_missed"] == [[0.0, 0.0]]
    _floor_exact(m)


SPIKE = [[0.375, 0.0], [0.3125, 6.874340878330811e-39], [0.3124999994179234, 1.9073486316282622e-05],
         [0.37499928474449007, 0.0007324214093388015], [0.02210537552115716, 0.311717183313767],
         [-0.130045886420982, 0.28415544588302555], [0.0886444329572582, -0.2996638358322308]]


def test_corner_moves_that_would_fold_a_thin_spike_are_refused():
    """Found by Hypothesis: a spike thinner than a leaf, whose corners pull boundary vertices
    across each other.  Each move passed the floor locally, the whole-mesh fold check then
    raised an internal error; the folding moves are now undone (the corners reported
    missed) and the mesh keeps the floor with no fold."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CornerWarning)
        m = mesher.mesh(shapes.polygon(SPIKE), (-1, -1, 1, 1), 0.015625, alpha=0.309017,
                        balance="corner", keep_all_zero=False)
    _floor_exact(m)
    assert len(m.stats["corners_missed"]) == 4   # the spike's four (measured)
    assert m.stats["corners"] == len(SPIKE)


def test_bad_arguments():
    d = shapes.disk()
    for kw, words in [(dict(optimize=-1), "optimize must be"), (dict(optimize="yes"), "optimize must be"),
                      (dict(corners=[1, 2, 3]), "corners must have shape"),
                      (dict(corners=[(np.nan, 0)]), "corners must be finite"),
                      (dict(boundary_groups={"": lambda x, y: x > 0}), "names must be non-empty"),
                      (dict(boundary_groups={"a": 3}), "needs a predicate"),
                      (dict(boundary_groups={"a": lambda x, y: True}), "one bool per point")]:
        with pytest.raises(MeshError, match=words):
            mesher.mesh(d, d.bbox, 0.2, **kw)


def test_optimize_mesh_refuses_nothing_and_moves_nothing_when_frozen():
    m = mesher.mesh(shapes.disk(), shapes.disk().bbox, 0.1)
    r = optimize_mesh(m.points, m.triangles, tan_upper(BOUND), fixed=np.ones(m.points.shape[0], bool))
    assert np.array_equal(r.points, m.points) and r.moved_interior == r.moved_boundary == 0


# ------------------------------------------------------------------------------- edge tags


def _msh_groups(path):
    """Physical curve names -> list of (tail, head) point indices, parsed from the file."""
    text = open(path).read().split("\n")
    i = text.index("$PhysicalNames")
    names = {}
    for line in text[i + 2:i + 2 + int(text[i + 1])]:
        d, t, name = line.split(" ", 2)
        if d == "1":
            names[int(t)] = name.strip('"')
    i = text.index("$Entities")
    npts, ncur, _, _ = map(int, text[i + 1].split())
    phys_of = {}
    for line in text[i + 2:i + 2 + ncur]:
        v = line.split()
        k = int(v[7])
        phys_of[int(v[0])] = [int(x) for x in v[8:8 + k]]
    i = text.index("$Elements")
    nb = int(text[i + 1].split()[0])
    j = i + 2
    groups = {}
    for _ in range(nb):
        dim, ent, _, cnt = map(int, text[j].split())
        rows = [list(map(int, r.split())) for r in text[j + 1:j + 1 + cnt]]
        if dim == 1:
            for p in phys_of[ent]:
                groups.setdefault(names[p], []).extend((r[1] - 1, r[2] - 1) for r in rows)
        j += 1 + cnt
    return groups


def test_polygon_edges_are_physical_groups(tmp_path):
    """Each side of an L-shape is its own physical curve (edge_1_i) beside boundary_1;
    its edges lie on that side; .node gets the tag per vertex, .vtu an edge_tag."""
    import meshio

    ring = [(-1, -1), (1, -1), (1, 0), (0, 0), (0, 1), (-1, 1)]
    L = shapes.polygon(ring)
    m = mesher.mesh(L, (-1.13, -1.07, 1.1, 1.1), 0.1, optimize=True)
    m.write(tmp_path / "L.msh")
    g = _msh_groups(tmp_path / "L.msh")
    assert sorted(g) == ["boundary_1"] + [f"edge_1_{i}" for i in range(1, 7)]
    assert sorted(g["boundary_1"]) == sorted(map(tuple, np.column_stack(
        [m.boundary_loops()[0], np.roll(m.boundary_loops()[0], -1)]).tolist()))
    R = np.array(ring, float)
    for i in range(6):
        a, b = R[i], R[(i + 1) % 6]
        e = np.array(g[f"edge_1_{i + 1}"])
        for end in (0, 1):
            p = m.points[e[:, end]]
            cross = (b[0] - a[0]) * (p[:, 1] - a[1]) - (b[1] - a[1]) * (p[:, 0] - a[0])
            assert np.abs(cross).max() < 1e-12
    assert sum(len(g[f"edge_1_{i}"]) for i in range(1, 7)) == len(g["boundary_1"])
    for name, edges in m.edge_groups().items():
        assert sorted(map(tuple, edges.tolist())) == sorted(g[name])
    m.write(tmp_path / "L.node")
    rows = [r.split() for r in open(tmp_path / "L.node").read().splitlines()[2:]]
    assert open(tmp_path / "L.node").readline().split() == [str(m.points.shape[0]), "2", "1", "1"]
    tag_col = np.array([int(r[3]) for r in rows])
    m.write(tmp_path / "L.vtu")
    r = meshio.read(tmp_path / "L.vtu")
    assert np.array_equal(r.point_data["edge_tag"], tag_col)
    b = m.boundary_vertices()
    assert (tag_col[b] > 0).all() and (np.delete(tag_col, b) == 0).all()


def test_user_named_boundary_pieces(tmp_path):
    """boundary_groups on a disk: 'inlet' (x < -0.5) and 'wall' (the rest) as physical
    curves; the first matching name wins."""
    d = shapes.disk()
    m = mesher.mesh(d, d.bbox, 0.1, boundary_groups={"inlet": lambda x, y: x < -0.5,
                                                      "wall": lambda x, y: x > -10})
    m.write(tmp_path / "d.msh")
    g = _msh_groups(tmp_path / "d.msh")
    assert sorted(g) == ["boundary_1", "inlet", "wall"]
    inlet = np.array(g["inlet"])
    mid = 0.5 * (m.points[inlet[:, 0]] + m.points[inlet[:, 1]])
    assert (mid[:, 0] < -0.5).all()
    wall = np.array(g["wall"])
    mid = 0.5 * (m.points[wall[:, 0]] + m.points[wall[:, 1]])
    assert (mid[:, 0] >= -0.5).all()
    assert len(inlet) + len(wall) == len(g["boundary_1"])


def test_gmsh_reads_edge_groups(tmp_path):
    gmsh = pytest.importorskip("gmsh")
    sq = shapes.polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    m = mesher.mesh(sq, sq.bbox, 0.1, optimize=True)
    path = str(tmp_path / "sq.msh")
    m.write(path)
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(path)
        names = {gmsh.model.getPhysicalName(d, t): (d, t) for d, t in gmsh.model.getPhysicalGroups()}
        count = {}
        for name, (d, t) in names.items():
            n = 0
            for c in gmsh.model.getEntitiesForPhysicalGroup(d, t):
                _, etags, _ = gmsh.model.mesh.getElements(d, int(c))
                n += sum(len(x) for x in etags)
            count[name] = n
    finally:
        gmsh.finalize()
    assert set(names) == {"domain", "boundary_1", "edge_1_1", "edge_1_2", "edge_1_3", "edge_1_4"}
    assert count["boundary_1"] == sum(count[f"edge_1_{i}"] for i in range(1, 5)) == len(m.boundary_edges())


# ------------------------------------------------------------------------------ command line


def test_cli_optimize_polygon(tmp_path, capsys):
    """``--optimize`` on a polygon file: the corners exact, the sides as .msh groups, the
    floor in the summary line."""
    from mesher.cli import main

    p = tmp_path / "sq.txt"
    p.write_text("0 0\n1 0\n1 1\n0 1\n")
    out = tmp_path / "sq.msh"
    assert main(["mesh", "--polygon", str(p), "--h-min", "0.1", "--optimize", "-o", str(out)]) == 0
    line = capsys.readouterr().out
    assert "corners exact: 4/4" in line and "certified bound: 5.659893" in line
    g = _msh_groups(out)
    assert sorted(g) == ["boundary_1", "edge_1_1", "edge_1_2", "edge_1_3", "edge_1_4"]
    pts, tri = mesher.tri.io.read(out)
    a = pts[tri]
    area = 0.5 * ((a[:, 1, 0] - a[:, 0, 0]) * (a[:, 2, 1] - a[:, 0, 1])
                  - (a[:, 1, 1] - a[:, 0, 1]) * (a[:, 2, 0] - a[:, 0, 0])).sum()
    assert area == pytest.approx(1.0, abs=1e-13)
    plain = tmp_path / "plain.msh"
    assert main(["mesh", "--polygon", str(p), "--h-min", "0.1", "-o", str(plain)]) == 0
    assert min_angles(pts[tri]).min() >= min_angles(mesher.tri.io.read(plain)[0][mesher.tri.io.read(plain)[1]]).min()


def test_optimised_image_stays_pixel_exact():
    """On an image at h_min = 1 the cells take the diagonal through their odd pixel, so
    every triangle is already right isosceles or half of one (angles 45 to 90 deg): there
    is nothing to improve, no move is made and the mesh stays pixel-exact."""
    from mesher.tri.image import covered_pixels

    img = np.full((40, 56), 255, dtype=np.uint8)
    ii, jj = np.mgrid[0:40, 0:56]
    img[(ii - 20) ** 2 + (jj - 26) ** 2 < 250] = 0
    img[(ii - 18) ** 2 + (jj - 30) ** 2 < 20] = 255
    img[3, 3] = img[4, 4] = 0
    m0 = mesher.mesh_image(img, 128)
    m = mesher.mesh_image(img, 128, optimize=True)
    assert np.array_equal(covered_pixels(m.points, m.triangles, img.shape), img < 128)
    assert m.angles().min() == m0.angles().min() == 45.0 and m.angles().max() == 90.0
    opt = m.stats["optimize"]
    assert opt["moved_interior"] + opt["moved_boundary"] + opt["flips"] == 0
    assert np.array_equal(m.points, m0.points)
    _floor_exact(m)


def test_optimize_with_an_origin_and_without_a_certificate():
    """With ``origin`` the slides evaluate f at ``points + origin``; at an alpha with no
    certificate the floor is 0 (counter-clockwise, non-degenerate) and still kept."""
    O = 1e6
    d = shapes.disk((O, O), 1.0)
    m = mesher.mesh(d, d.bbox, 0.1, origin=(O, O), optimize=True)
    b = m.boundary_vertices()
    assert m.stats["optimize"]["moved_boundary"] > 0
    assert np.abs(np.hypot(*m.points[b].T) - 1).max() < 1e-8
    _floor_exact(m)
    m = mesher.mesh(shapes.disk(), shapes.disk().bbox, 0.1, alpha=0.45, optimize=True)
    assert m.stats["angle_bound"] == 0.0 and (m.areas() > 0).all()
