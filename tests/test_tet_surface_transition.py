"""The transition rules of the surface-graded model (docs/tet-surface-model.md, sections
9-10): the lemma behind the transition clamp (a vertex with only BCC templates has the
uniform star), the exact proof of the transition templates, and the mesher's
``transition_clamp``, ``transition_beta`` and ``edge_rule`` options on real meshes."""
from __future__ import annotations

from fractions import Fraction
from math import radians, tan

import numpy as np
import pytest
from test_tet_mesher import check_mesh

from mesher.core.errors import MeshError
from mesher.tet import mesh_surface_graded, shapes
from mesher.tet.surface.fill import BISECTED, HALF_PYRAMID, QUAD
from mesher.tet.surface.refine import bad_transitions
from prover.tet.prove import ProofFailure
from prover.tet.surface.certify import prove_transition, transition_families
from prover.tet.surface.octree import fill, leaves
from prover.tet.surface.refinement import bcc_uniform_screen, transition_screen
from prover.tet.surface.relstars import tagged_tetrahedra
from prover.tet.surface.stars import octant_configurations

UA = (0.285112, 0.3, 0.398822)


def graded_size(x, y, z):
    return 0.05 + 0.25 * (x + 1.2)


@pytest.fixture(scope="module")
def tagged():
    return tagged_tetrahedra("corner")


def test_only_bcc_templates_means_the_uniform_star():
    """Every leaf corner of every corner-balance octant configuration whose templates are
    all BCC has exactly the 14 uniform lattice vectors as its star (6 axis, 8 body, of
    one scale), and such corners occur next to transitions (some octant levels differ
    elsewhere in the block)."""
    seen = 0
    for levels, lev, v in octant_configurations("corner"):
        if lev is None:
            continue
        centres = {tuple(x[i] + 2 ** l for i in range(3)) for l, x in leaves(lev)}
        if v in centres:
            continue
        tets, _ = fill(lev, near=(v, 2 ** (max(levels) + 2)))
        mine = [(k, T) for k, T, _ in tets if v in T]
        if not mine or any(k != "bcc" for k, _ in mine):
            continue
        star = {tuple(a - b for a, b in zip(w, v)) for _, T in mine for w in T if w != v}
        L = max(max(abs(c) for c in w) for w in star if sum(1 for c in w if c) == 1)
        axis = {w for w in star if sum(1 for c in w if c) == 1}
        body = {w for w in star if sum(1 for c in w if c) == 3}
        assert len(star) == 14 and len(axis) == 6 and len(body) == 8
        assert all(max(abs(c) for c in w) == L for w in axis)
        assert all(abs(c) == L // 2 for w in body for c in w)
        seen += 1
    assert seen > 0


def test_bcc_part_is_the_uniform_model(tagged):
    """The BCC templates with uniform stars screen to the uniform certificate's extremes
    at (0.285112, 0.398822) (docs/tet-proof.md: 10.78451 / 164.73791)."""
    r = bcc_uniform_screen(tagged, 0.285112, 0.398822)
    assert r.lo.angle == pytest.approx(10.78451, abs=1e-5)
    assert r.hi.angle == pytest.approx(164.73791, abs=1e-5)


def test_transition_proof_and_a_false_claim(tagged):
    """The exact proof on the limiting half pyramid's outputs at beta = 9/20: 8.2 deg
    holds, 8.3 deg (above the screened 8.22213) fails."""
    r = transition_screen(tagged, [0.45] * 3)
    assert r.lo.angle == pytest.approx(8.22213, abs=1e-5)
    ti = r.lo.tet
    hp = [t for t in tagged if t[0] != "bcc"][ti]
    assert hp[0] == "half-pyramid"
    beta = (Fraction(9, 20),) * 3
    lo = Fraction(tan(radians(8.2))).limit_denominator(10 ** 6)
    up = Fraction(tan(radians(180 - 154.3))).limit_denominator(10 ** 6)
    res = prove_transition([hp], beta, lo, up)
    assert res["families"] == len(transition_families([hp])) > 0
    bad = Fraction(tan(radians(8.3))).limit_denominator(10 ** 6)
    with pytest.raises(ProofFailure, match="half-pyramid"):
        prove_transition([hp], beta, bad, up)


def _transition_vertices(m):
    kind = m.stats["template_kind"]
    trans = np.zeros(m.grid.shape[0], dtype=bool)
    trans[m.background[np.isin(kind, (BISECTED, QUAD, HALF_PYRAMID))].ravel()] = True
    return trans


@pytest.mark.parametrize("shape", [shapes.ball(), shapes.torus()])
def test_transition_clamp_meshes(shape):
    """``transition_clamp=(9/20,)*3``: no transition vertex moves, every surviving cut point
    lies at ``t >= beta`` from each transition end of its edge, and the measured angles lie
    inside the proven transition bound and the uniform certificate's (8.2, 164.7381)."""
    beta = 0.45
    m = mesh_surface_graded(shape, shape.bbox, 0.05, alpha=UA, balance="corner", size=graded_size,
                            transition_clamp=(beta,) * 3, snap=False)
    check_mesh(m)
    trans = _transition_vertices(m)
    moved = m.point_source[m.point_kind == 1]
    assert moved.size > 0 and not trans[moved].any()
    D = m.stats["diagnostics"]
    E, t = D["cut_edges"], D["t"]
    cut = np.flatnonzero(m.point_kind == 2)
    e = m.point_source[cut]
    unit = m.h / 2
    a = np.asarray(m.lattice_origin) + unit * m.grid[E[e, 0]]
    b = np.asarray(m.lattice_origin) + unit * m.grid[E[e, 1]]
    tt = np.linalg.norm(m.points[cut] - a, axis=1) / np.linalg.norm(b - a, axis=1)
    assert (tt[trans[E[e, 0]]] >= beta - 1e-9).all() and (tt[trans[E[e, 1]]] <= 1 - beta + 1e-9).all()
    assert (np.abs(tt - t[e]) > 1e-6).any()                 # some were clamped
    q = m.quality()
    assert q["min_dihedral"] >= 8.2 and q["max_dihedral"] <= 164.7381
    assert m.stats["transition_clamp"] == (beta,) * 3


def test_transition_refinement_terminates_with_no_bad_template():
    """``transition_beta``: the rounds end and the final mesh has no bad transition
    template (re-checked on its diagnostics); the rule costs tetrahedra."""
    b = shapes.ball()
    plain = mesh_surface_graded(b, b.bbox, 0.1, alpha=UA, balance="corner", size=0.4)
    m = mesh_surface_graded(b, b.bbox, 0.1, alpha=UA, balance="corner", size=0.4,
                            transition_beta=(0.3, 0.3, 0.4))
    check_mesh(m)
    assert m.stats["refinement_rounds"] >= 1
    D = m.stats["diagnostics"]
    E, t = D["cut_edges"], D["t"]
    sign_after = D["sign"].copy()
    sign_after[D["warp_target"] >= 0] = 0
    kept = ~((D["warp_target"][E[:, 0]] >= 0) | (D["warp_target"][E[:, 1]] >= 0))
    from mesher.tet.surface.api import edge_classes
    cls = edge_classes(m.grid[E[:, 1]] - m.grid[E[:, 0]])
    assert not bad_transitions(m.stats["template_kind"], m.background, sign_after, E, t, kept, cls,
                               (0.3, 0.3, 0.4)).any()
    assert m.tetrahedra.shape[0] > plain.tetrahedra.shape[0]


def test_edge_rule_preset_c_is_warp_rule_clamped():
    """The edge rule with variant C's values gives variant C's mesh; a clamp puts every
    surviving cut point at t in [clamp, 1 - clamp] and is reported as deviation."""
    b = shapes.torus()
    a = (0.21, 0.2, 0.305)
    c = mesh_surface_graded(b, b.bbox, 0.05, alpha=a, size=graded_size, warp_rule="clamped")
    h = tuple(x / 2 for x in a)
    r = mesh_surface_graded(b, b.bbox, 0.05, size=graded_size,
                            edge_rule=dict(test_own=a, test_big=a, warp_own=a, warp_big=h))
    assert c.tetrahedra.shape == r.tetrahedra.shape
    assert np.allclose(c.points, r.points, atol=1e-12) and (c.tetrahedra == r.tetrahedra).all()
    z = (0.0, 0.0, 0.0)
    k = mesh_surface_graded(b, b.bbox, 0.05, size=graded_size,
                            edge_rule=dict(test_own=z, test_big=z, warp_own=z, warp_big=z,
                                           clamp=(0.45, 0.45, 0.45)))
    check_mesh(k)
    assert k.stats["warped"] == 0 and k.stats["deviation"] == pytest.approx(0.45)
    assert k.quality()["min_dihedral"] >= 8.22213 - 1e-6      # the screened pure-clamp minimum


@pytest.mark.parametrize("kwargs, match", [
    (dict(transition_clamp=(0.6, 0.4, 0.4)), r"transition_clamp must be three numbers in \[0, 1/2\)"),
    (dict(transition_clamp=(0.4, 0.4)), "transition_clamp must be three numbers"),
    (dict(transition_clamp=(0.4,) * 3, warp_rule="shortest"), "uniform warping"),
    (dict(transition_beta="abc"), "transition_beta must be"),
    (dict(edge_rule=[0.1] * 14), "15 numbers"),
    (dict(edge_rule=dict(test_own=(0.1,) * 3)), "needs the keys"),
    (dict(edge_rule=[0.6] + [0.1] * 14), r"edge_rule.test_own must be three numbers in \[0, 1/2\)"),
])
def test_bad_transition_settings(kwargs, match):
    b = shapes.ball()
    with pytest.raises(MeshError, match=match):
        mesh_surface_graded(b, b.bbox, 0.1, **kwargs)


def test_bcc_stencils_are_the_uniform_models(tagged):
    """Step 4 of the argument (docs/tet-surface-proof.md, section 12): on every normalised
    BCC template and every sign pattern (0 vertices as placeholders), the surface model's
    stencil outputs equal the uniform model's (``prover/tet/rules.py``, parity face rule,
    no free prism) after mapping the template to the unit lattice."""
    from itertools import product

    from prover.tet.rules import stencil as uniform_stencil
    from prover.tet.surface.rules import stencil as surface_stencil
    n = 0
    for kind, verts, _ in tagged:
        if kind != "bcc":
            continue
        assert all(c % 4 == 0 for p in verts for c in p)
        unit = tuple(tuple(c // 4 for c in p) for p in verts)
        back = {u: v for u, v in zip(unit, verts)}

        def scaled(out):
            return sorted(tuple((d[0],) + tuple(back.get(p, tuple(4 * c for c in p)) for p in d[1:])
                                for d in t) for t in out)
        for sg in product((-1, 0, 1), repeat=4):
            mine = surface_stencil(verts, sg, "drop", "longest-parity")
            moved = [("zero", unit[i]) for i in range(4)]
            theirs = uniform_stencil(unit, sg, moved, "drop")
            assert sorted(mine) == scaled(theirs), (verts, sg)
            n += 1
    assert n == 12 * 81


def test_snap_back_keeps_the_bounds_and_brings_the_boundary_back():
    """The snap-back with caller's bounds tighter than the certificate's: cut points only
    (``snap="cuts"``) and with verified warps of transition vertices (the default): fewer
    boundary vertices off the sphere each time, the angles inside the given bounds."""
    b = shapes.ball()
    kw = dict(alpha=UA, balance="corner", size=graded_size, transition_clamp=(0.46,) * 3)
    ms = [mesh_surface_graded(b, b.bbox, 0.05, snap=False, **kw)]
    ms += [mesh_surface_graded(b, b.bbox, 0.05, snap=sn, snap_bounds=(8.8, 164.0), **kw)
           for sn in ("cuts", True)]
    for m in ms:
        check_mesh(m)
    off = [int(((m.point_kind > 0) & (np.abs(np.linalg.norm(m.points, axis=1) - 1) > 5e-8)).sum())
           for m in ms]
    assert ms[1].stats["snapped"] > 0 and off[1] < off[0] / 2
    assert ms[2].stats["transition_warps"] > 0 and off[2] < off[1] / 2
    for m in ms[1:]:
        q = m.quality()
        assert 8.8 <= q["min_dihedral"] and q["max_dihedral"] <= 164.0
    with pytest.raises(MeshError, match="needs transition_clamp"):
        mesh_surface_graded(b, b.bbox, 0.1, snap_bounds=(8.72, 164.7381))
