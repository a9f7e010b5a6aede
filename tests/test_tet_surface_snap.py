"""The snap-back after the transition clamp (``mesher/tet/surface/snap.py``, ``twarp.py``):
the default under a certified ``transition_clamp``, measured against the clamp alone, the
boundary accuracy in ``stats``, the largest feasible fraction, and bad input."""

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_tet_mesher import check_mesh

from mesher.core.errors import MeshError
from mesher.tet import mesh_surface_graded, shapes
from mesher.tet.surface.refine import TRANSITION
from mesher.tet.surface.snap import FRACTIONS, snap_back
from mesher.tet.verify import failing_tetrahedra

UA = (0.285112, 0.3, 0.398822)


def _size(x, y, z):
    return 0.05 + 0.5 * np.sqrt((x - 1.0) ** 2 + y ** 2 + z ** 2)


@pytest.fixture(scope="module")
def ball_meshes():
    b = shapes.ball()
    kw = dict(alpha=UA, balance="corner", size=_size, transition_clamp=(0.46,) * 3)
    return {sn: mesh_surface_graded(b, b.bbox, 0.05, snap=sn, **kw) for sn in (False, "cuts", None)}


def _sphere_distance(m):
    bv = m.boundary_vertices()
    return np.abs(np.linalg.norm(m.points[bv], axis=1) - 1.0)


def test_snap_default_brings_the_ball_boundary_onto_the_sphere(ball_meshes):
    """Graded ball, h_min 0.05, T(0.46): measured 83.8 % of the boundary vertices off the
    sphere under the clamp alone, 20.7 % after the cut-point snap, 0 % with the verified
    warps of transition vertices (the default); asserted with margin. Every mesh conforming,
    inside the certificate's bounds exactly."""
    clamp, cuts, default = (ball_meshes[k] for k in (False, "cuts", None))
    for m in (clamp, cuts, default):
        check_mesh(m)
        assert m.stats["certified"] and m.euler_characteristics() == [2]
    assert default.stats["snap"] == "all" and clamp.stats["snap"] is None
    fr = [m.stats["boundary_off_surface"] for m in (clamp, cuts, default)]
    assert fr[0] > 0.7 and fr[1] < 0.35 and fr[2] < 0.05
    # the stats agree with the exact distance to the sphere
    for m, f in zip((clamp, cuts, default), fr):
        d = _sphere_distance(m)
        assert abs((d > 1e-9).mean() - f) < 0.01
        assert d.max() <= m.stats["boundary_deviation"]["max_h_min"] * m.h + 1e-9
    dev = clamp.stats["boundary_deviation"]
    assert 0.4 < dev["max_edge"] <= 0.46 + 1e-12 and 0 < dev["median_edge"] < dev["max_edge"]
    assert cuts.stats["boundary_deviation"]["max_edge"] < 0.3
    # warped transition vertices lie on the surface (at a cut point); a warped vertex whose
    # templates keep no inside vertex outputs nothing (as in the uniform warping)
    trans = np.zeros(default.grid.shape[0], dtype=bool)
    trans[default.background[np.isin(default.stats["template_kind"], TRANSITION)].ravel()] = True
    warped = np.flatnonzero(default.point_kind == 1)
    tw = warped[trans[default.point_source[warped]]]
    assert 100 < tw.size <= default.stats["transition_warps"]    # (some leave no output)
    assert np.abs(np.linalg.norm(default.points[tw], axis=1) - 1.0).max() < 1e-9


def test_snap_back_takes_the_largest_passing_fraction():
    """One tetrahedron, one movable vertex whose target flattens it: it moves by the
    largest fraction of FRACTIONS whose tetrahedron passes the bounds, found one by one."""
    P = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 1.0]])
    T = np.array([[0, 1, 2, 3]])
    goal = np.array([[0.3, 0.3, 0.02]])
    new, there = snap_back(P, T, np.array([3]), goal, 10, 160, passes=1)
    want = None
    for f in FRACTIONS:
        Q = P.copy()
        Q[3] = goal[0] if f == 1.0 else P[3] + f * (goal[0] - P[3])
        if failing_tetrahedra(Q, T, 10, 160).size == 0:
            want = Q[3]
            break
    assert want is not None and not there[0]
    assert np.array_equal(new[3], want) and not np.array_equal(new[3], P[3])
    # a reachable target is reached exactly
    new, there = snap_back(P, T, np.array([3]), np.array([[0.3, 0.3, 0.8]]), 10, 160)
    assert there[0] and np.array_equal(new[3], [0.3, 0.3, 0.8])


@pytest.mark.parametrize("kwargs, match", [
    (dict(snap="yes"), "snap must be None, True, 'cuts' or False"),
    (dict(snap=False, snap_bounds=(9, 160)), "snap=False turns off"),
    (dict(transition_clamp=None, snap=True), "needs transition_clamp"),
    (dict(transition_clamp=(0.42,) * 3, snap=True), "no certificate covers"),
    (dict(snap_bounds=(8.0, 164.0)), "looser than the certified"),
    (dict(snap_bounds=(9.0, 165.0)), "looser than the certified"),
    (dict(snap_bounds=(9.0,)), r"snap_bounds must be \(min_deg, max_deg\)"),
    (dict(snap_bounds=(95.0, 100.0)), "0 <= min_deg <= 90 <= max_deg <= 180"),
])
def test_snap_bad_input(kwargs, match):
    b = shapes.ball()
    kw = dict(alpha=UA, balance="corner", transition_clamp=(0.46,) * 3)
    kw.update(kwargs)
    with pytest.raises(MeshError, match=match):
        mesh_surface_graded(b, b.bbox, 0.2, **kw)


def test_snap_without_certificate_uses_the_given_bounds():
    """No certificate at beta 0.42: the snap-back runs only when asked, with the caller's
    bounds, every moved point's tetrahedra inside them."""
    b = shapes.ball()
    kw = dict(alpha=UA, balance="corner", transition_clamp=(0.42,) * 3, size=_size)
    m0 = mesh_surface_graded(b, b.bbox, 0.1, **kw)
    m = mesh_surface_graded(b, b.bbox, 0.1, snap=True, snap_bounds=(5.0, 170.0), **kw)
    assert m0.stats["snap"] is None and m.stats["snap"] == "all" and not m.stats["certified"]
    assert m.stats["boundary_off_surface"] < m0.stats["boundary_off_surface"]
    q = m0.quality()
    lo, hi = min(5.0, q["min_dihedral"]), max(170.0, q["max_dihedral"])
    assert failing_tetrahedra(m.points, m.tetrahedra, lo - 1e-9, hi + 1e-9).size == 0


def test_rejected_warps_keep_the_clamp_and_warped_vertices_keep_the_bounds():
    """Bounds tighter than the certificate's, (15, 150): some transition warps are refused
    (measured 56 of 441 on this ball) and some boundary stays off; every tetrahedron at a
    warped transition vertex is inside (15, 150) exactly (the others inside the
    certificate's bounds, ``check_mesh``), and some cut points stay off their true
    position (by at most the clamp)."""
    b = shapes.ball()
    m = mesh_surface_graded(b, b.bbox, 0.05, alpha=UA, balance="corner", size=_size,
                            transition_clamp=(0.46,) * 3, snap_bounds=(15, 150))
    check_mesh(m)
    st = m.stats
    assert st["transition_warps"] > 100 and st["transition_warps_rejected"] > 10
    assert 0 < st["boundary_off_surface"] < 0.5
    trans = np.zeros(m.grid.shape[0], dtype=bool)
    trans[m.background[np.isin(st["template_kind"], TRANSITION)].ravel()] = True
    moved = np.zeros(m.points.shape[0], dtype=bool)
    w = np.flatnonzero(m.point_kind == 1)
    moved[w[trans[m.point_source[w]]]] = True
    sel = moved[m.tetrahedra].any(axis=1)
    assert sel.sum() > 500
    assert failing_tetrahedra(m.points, m.tetrahedra[sel], 15, 150).size == 0
    D = st["diagnostics"]
    cut = np.flatnonzero(m.point_kind == 2)
    e = D["cut_edges"][m.point_source[cut]]
    a = np.asarray(m.lattice_origin) + (m.h / 2) * m.grid[e[:, 0]]
    z = np.asarray(m.lattice_origin) + (m.h / 2) * m.grid[e[:, 1]]
    tt = np.linalg.norm(m.points[cut] - a, axis=1) / np.linalg.norm(z - a, axis=1)
    gap = np.abs(tt - D["t"][m.point_source[cut]])
    assert (gap > 1e-6).any() and (gap <= 0.46 + 1e-9).all()


@settings(max_examples=int(os.environ.get("FUZZ_EXAMPLES", "3")), deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(kind=st.sampled_from(["ball", "torus"]), c=st.tuples(*[st.floats(-0.2, 0.2)] * 3),
       r=st.floats(0.6, 1.0), grade=st.floats(0.1, 0.8), tighten=st.floats(0.0, 6.0),
       split=st.sampled_from(["x", "centred"]))
def test_random_snaps_keep_the_given_bounds(kind, c, r, grade, tighten, split):
    """Random balls and tori, graded, under a certified clamp (0.46, or 0.45 centred), the
    snap-back's bounds tightened by a random amount: the mesh inside the certificate's
    bounds and every tetrahedron at a warped transition vertex inside the tightened ones,
    exactly; no more boundary vertices off, and none further off, than under the clamp alone."""
    s = shapes.ball(c, r) if kind == "ball" else shapes.torus(c, r, 0.35)
    beta, lo = (0.46, 8.72) if split == "x" else (0.45, 8.615)
    bounds = (lo + tighten, 164.7381 - 2 * tighten)
    kw = dict(alpha=UA, balance="corner", split=split, size=lambda x, y, z: 0.1 + grade * np.abs(x - c[0]),
              transition_clamp=(beta,) * 3)
    m0 = mesh_surface_graded(s, s.bbox, 0.1, snap=False, **kw)
    m = mesh_surface_graded(s, s.bbox, 0.1, snap_bounds=bounds, **kw)
    assert failing_tetrahedra(m.points, m.tetrahedra, lo, 164.7381).size == 0
    trans = np.zeros(m.grid.shape[0], dtype=bool)
    trans[m.background[np.isin(m.stats["template_kind"], TRANSITION)].ravel()] = True
    w = np.flatnonzero(m.point_kind == 1)
    moved = np.zeros(m.points.shape[0], dtype=bool)
    moved[w[trans[m.point_source[w]]]] = True
    sel = moved[m.tetrahedra].any(axis=1)
    assert failing_tetrahedra(m.points, m.tetrahedra[sel], *bounds).size == 0
    off = [round(x.stats["boundary_off_surface"] * x.stats["boundary_vertices"]) for x in (m0, m)]
    assert off[1] <= off[0]
    assert m.stats["boundary_deviation"]["max_edge"] <= m0.stats["boundary_deviation"]["max_edge"] + 1e-12
