"""Tests of the surface-graded transition checker ``certificates/check_tet_surface.py``:
its own enumeration and stencils against the prover's, VERIFIED on the committed
certificates, and tampering refused."""
from __future__ import annotations

import copy
import importlib.util
import json
import sys
from fractions import Fraction
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("certificate_check_tet_surface",
                                               ROOT / "certificates" / "check_tet_surface.py")
cs = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = cs
_spec.loader.exec_module(cs)

CERTS = sorted((ROOT / "certificates" / "tet" / "surface").glob("tclamp-*.json"))
BASE = ROOT / "certificates" / "tet" / "surface" / "tclamp-corner-0.450000.json"


@pytest.fixture(scope="module")
def cert():
    return json.loads(BASE.read_text())


@pytest.fixture
def quick(monkeypatch):
    """The checker's enumeration at least level 0 only (corners, the root's border and
    centres): its counts and templates are the same at every level (checked by the full
    enumeration in the slow tests and in ``make check-3d``); the tampering tests only need
    the certificate's part."""
    monkeypatch.setattr(cs, "LEVELS", {"corner": (0,), "edge": (0,)})
    monkeypatch.setattr(cs, "CENTRE_LEVELS", (0,))


def _check(obj, tmp_path):
    """Check ``obj`` (its relies_on read from this checkout)."""
    return cs.check_certificate(obj, str(tmp_path / "x.json"), root=str(ROOT))


def test_own_enumeration_matches_the_provers_templates(quick):
    """The checker's octant enumeration (written from the model) gives the prover's 96
    transition templates and 310 configurations (corner balance); its stencils are the
    prover's on every one, for every sign pattern in {-, +}."""
    from prover.tet.surface.fills import fill_templates
    from prover.tet.surface.rules import stencil
    trans, counts = cs.enumerate_templates("corner")
    theirs = {v: k for v, k in fill_templates("corner", "x").items() if k != "bcc"}
    assert counts["corner"] == 310 and trans == theirs
    import itertools
    for verts in trans:
        for sg in itertools.product((-1, 1), repeat=4):
            mine = sorted(cs.canon(o) for o in cs.stencil(verts, sg))
            prov = sorted(cs.canon(o) for o in stencil(verts, sg, "drop", "longest-parity"))
            assert mine == prov, (verts, sg)


@pytest.mark.slow
def test_own_enumeration_of_the_centred_fill_matches_the_provers():
    from prover.tet.surface.fills import fill_templates
    trans, counts = cs.enumerate_templates("corner", "centred")
    theirs = {v: k for v, k in fill_templates("corner", "centred").items() if k != "bcc"}
    assert counts["corner"] == 310 and set(trans) == set(theirs) and len(trans) == 144
    assert all(theirs[v].startswith(k) for v, k in trans.items())


@pytest.mark.slow
def test_edge_balance_enumeration_runs_and_contains_the_corner_templates():
    trans_c, _ = cs.enumerate_templates("corner")
    trans_e, counts = cs.enumerate_templates("edge")
    assert counts["corner"] == 2488 and set(trans_c) == set(trans_e)


@pytest.mark.parametrize("tamper, error", [
    (lambda c: c["families"].pop(7), "CaseMissing"),
    (lambda c: c["templates"].pop(), "CaseMissing"),
    (lambda c: c["families"].append(copy.deepcopy(c["families"][5])), "Duplicated"),
    (lambda c: c["families"][9].__setitem__("cases", c["families"][9]["cases"] + 1), "CountMismatch"),
    (lambda c: c["claim"].__setitem__("transition_min_dihedral_deg", "8.3"), "ClaimFailed"),
    (lambda c: c["model"].__setitem__("beta", ["1/5", "9/20", "9/20"]), "ClaimFailed"),
    (lambda c: c["relies_on"].__setitem__("sha256", "0" * 64), "ClaimFailed"),
    (lambda c: c["enumeration"].__setitem__("octant_configurations", 311), "CountMismatch"),
    (lambda c: c["claim"].__setitem__("min_dihedral_deg", "8.3"), "ClaimFailed"),
])
def test_tampering_is_refused_fast(cert, tmp_path, tamper, error, quick):
    bad = copy.deepcopy(cert)
    tamper(bad)
    with pytest.raises(cs.CheckError) as e:
        _check(bad, tmp_path)
    assert type(e.value).__name__ == error


def test_malformed_file_is_one_error_line(tmp_path, capsys):
    p = tmp_path / "x.json"
    p.write_text("{not json")
    assert cs.main([str(p)]) == 2
    assert capsys.readouterr().out.startswith("ERROR")


@pytest.mark.slow
@pytest.mark.parametrize("path", CERTS, ids=lambda p: p.name)
def test_committed_certificates_verify(path, capsys):
    assert cs.main([str(path)]) == 0
    assert capsys.readouterr().out.startswith("VERIFIED")


@pytest.mark.slow
@pytest.mark.parametrize("tamper", [
    lambda c: c["model"].__setitem__("beta", ["2/5", "2/5", "2/5"]),      # wider boxes
    lambda c: c["claim"].__setitem__("t_low", "3/20"),                     # 8.53 deg: too high
])
def test_tampered_bounds_fail_in_the_exact_check(cert, tmp_path, tamper):
    bad = copy.deepcopy(cert)
    tamper(bad)
    if bad["claim"]["t_low"] == "3/20":
        bad["claim"]["transition_min_dihedral_deg"] = "8.5"
        bad["claim"]["min_dihedral_deg"] = "8.5"
    with pytest.raises(cs.ClaimFailed):
        _check(bad, tmp_path)


def test_bcc_templates_are_the_uniform_models_and_the_check_can_fail(monkeypatch):
    """Every BCC template of the enumeration (every level and position) has the uniform
    model's stencil for all 81 sign patterns; with the parity tie replaced by the
    lexicographic one the check fails."""
    import itertools
    bcc = set()
    for v, lv in cs.octant_configurations("corner"):
        bcc |= {T for k, T in cs.octant_fill(v, lv) if k == "bcc"}
    assert len({cs.scale_of(T) for T in bcc}) == 2 and len(bcc) > 50
    for T in bcc:
        cs.check_bcc_is_uniform(T)
    orig = cs.greater

    def lex(p, a, b):
        la, lb = cs.len2(p, a), cs.len2(p, b)
        return la > lb if la != lb else a > b
    monkeypatch.setattr(cs, "greater", lex)
    with pytest.raises(cs.ModelError, match="differs from the uniform"):
        for T in bcc:
            cs.check_bcc_is_uniform(T)
    assert orig is not lex


# ------------------------------------------ the lemmas: centres, the root's border, levels

def test_enumeration_counts_at_level_0(quick):
    """At least level 0 (corner balance, fill x): 310 interior octant configurations, 188
    on the root's boundary, 384 face windows of a level-0 centre, and one assignment of a
    centre's cells without a transition template per position and border (64)."""
    _, counts = cs.enumerate_templates("corner")
    assert counts["levels"] == [(310, 188, 384, 64)]


@pytest.mark.slow
def test_enumeration_counts_are_the_documented_ones():
    """The counts the docs state (corner balance, fill x): 310 interior octant configurations
    and 188 on the root's boundary at every level 0..3, 39,360 face windows of a level-1
    leaf centre (384 at level 0), one assignment without a transition template per
    position and border (64), and every BCC template checked against the uniform model."""
    _, counts = cs.enumerate_templates("corner")
    assert counts["levels"] == [(310, 188, 384, 64), (310, 188, 39360, 64),
                                (310, 188, 0, 0), (310, 188, 0, 0)]
    assert (counts["corner"], counts["border"], counts["centre"]) == (310, 188, 39360)
    assert counts["bcc"] == 960


def _fresh(monkeypatch, levels=(0,)):
    """The uncached enumeration on ``levels`` only, centres at level 0 (the tampered runs
    fail there)."""
    return lambda mode, fill: cs._enumerate.__wrapped__(mode, fill, levels, (0,))


def _at_centre(faces, v):
    (l, lo), _, _ = faces[0]
    return v == tuple(x + 2 ** l for x in lo)


def test_a_centre_missing_a_bcc_template_fails(monkeypatch):
    """A fill that drops one BCC template at a leaf centre fails the centre lemma."""
    orig = cs.local_fill

    def drop(v, leaf_at, faces, fill="x"):
        out = orig(v, leaf_at, faces, fill)
        if _at_centre(faces, v) and [k for k, _ in out].count("bcc") == 4:
            out = out[1:]
        return out
    monkeypatch.setattr(cs, "local_fill", drop)
    with pytest.raises(cs.ClaimFailed, match="centre lemma fails"):
        _fresh(monkeypatch)("corner", "x")


def test_a_centre_with_a_bigger_neighbour_counted_plain_fails(monkeypatch):
    """A fill that labels the half pyramids and quadrisected templates at a centre BCC (a
    bigger or split neighbour not seen as a transition) fails: the centre is then in no
    transition template but not all its faces are plain."""
    orig = cs.local_fill

    def relabel(v, leaf_at, faces, fill="x"):
        out = orig(v, leaf_at, faces, fill)
        if _at_centre(faces, v):
            out = [("bcc" if k in cs.TRANSITION_KINDS else k, T) for k, T in out]
        return out
    monkeypatch.setattr(cs, "local_fill", relabel)
    monkeypatch.setattr(cs, "_record", lambda *a: None)
    with pytest.raises(cs.ClaimFailed, match="centre lemma fails.*not plain"):
        _fresh(monkeypatch)("corner", "x")


def test_a_non_uniform_centre_star_fails(monkeypatch):
    """A fill that moves a centre's same-level neighbour centre (a BCC template with a
    wrong vertex) fails the centre lemma's star check."""
    orig = cs.local_fill

    def move(v, leaf_at, faces, fill="x"):
        out = orig(v, leaf_at, faces, fill)
        if _at_centre(faces, v) and out and out[0][0] == "bcc":
            k, T = out[0]
            far = max(T, key=lambda w: cs.len2(w, v))
            out[0] = (k, tuple(sorted(w if w != far else tuple(x + 2 for x in w) for w in T)))
        return out
    monkeypatch.setattr(cs, "local_fill", move)
    monkeypatch.setattr(cs, "_record", lambda *a: None)
    with pytest.raises(cs.ClaimFailed, match="centre lemma fails"):
        _fresh(monkeypatch)("corner", "x")


def test_a_border_vertex_warping_along_the_root_face_fails(monkeypatch):
    """Boundary templates labelled BCC (so their face-diagonal edges on the root's face
    would count as warp directions of a BCC vertex) fail the border lemma."""
    orig = cs.local_fill

    def relabel(v, leaf_at, faces, fill="x"):
        return [("bcc" if k == "boundary" else k, T) for k, T in orig(v, leaf_at, faces, fill)]
    monkeypatch.setattr(cs, "local_fill", relabel)
    monkeypatch.setattr(cs, "_record", lambda *a: None)
    with pytest.raises(cs.ClaimFailed, match="border lemma fails"):
        _fresh(monkeypatch)("corner", "x")


def test_a_fill_reading_beyond_its_window_fails(monkeypatch):
    """Every lookup of the fill stays in its window: a fill that probes the far side of a
    cell (not the finest cube at the vertex) is refused with WindowError."""
    monkeypatch.setattr(cs, "_odd", lambda x, lo, hi: hi - 1 if (hi - lo) > 2 else lo + 1)
    with pytest.raises(cs.WindowError):
        _fresh(monkeypatch)("corner", "x")
    v = (16, 16, 16)
    lv = [(0, tuple(16 - 2 * (1 - o[i]) for i in range(3))) for o in cs.OCTANTS]
    with pytest.raises(cs.WindowError):
        cs.octant_lookup(v, lv)((19, 17, 17))


def test_levels_that_normalise_differently_fail(monkeypatch):
    """With a normalisation that translates but does not scale, the templates of level 1
    differ from level 0's, and the level check says so."""
    orig = cs.normalise

    def unscaled(T):
        N, f = orig(T)
        k = cs.scale_of(T)
        return tuple(tuple(k * x for x in p) for p in N), lambda p: tuple(k * x for x in f(p))
    monkeypatch.setattr(cs, "normalise", unscaled)
    with pytest.raises(cs.ModelError, match="level 1 differ"):
        _fresh(monkeypatch, (0, 1))("corner", "x")


def test_face_key_is_invariant_under_the_normalisation_maps():
    """The face rule reads a face only through face_key, which every map x -> c (x - t)
    (c a power of two, t a multiple of twice the face's parity scale) leaves unchanged: on
    every face of every template occurrence of the enumeration, for c in 1/4..8."""
    import itertools
    faces = set()
    for v, lv in cs.octant_configurations("corner"):
        for _, T in cs.octant_fill(v, lv):
            faces |= set(itertools.permutations(T, 3))
    assert len(faces) > 1000
    for F in sorted(faces)[::13]:
        s = cs.parity_scale(*F) or cs.scale_of(F)
        for j, t in itertools.product((-2, 0, 1, 3), ((0, 0, 0), (2 * s, -4 * s, 6 * s))):
            c = Fraction(2) ** j
            G = tuple(tuple(c * (x - y) for x, y in zip(p, t)) for p in F)
            if all(x.denominator == 1 for p in G for x in p):
                G = tuple(tuple(int(x) for x in p) for p in G)
                assert cs.face_key(*G) == cs.face_key(*F)
                assert cs.greater(*G) == cs.greater(*F)


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["corner", "edge"])
def test_levels_2_and_3_give_the_same_results(monkeypatch, mode):
    """The centre enumeration (and edge balance's corners) at levels 0..3, where the
    checker runs 0 and 1: the same counts and transition templates at every level."""
    trans, counts = cs._enumerate.__wrapped__(mode, "x", (0, 1, 2, 3), (0, 1, 2, 3))
    assert len({c[2:] for c in counts["levels"][1:]}) == 1 and counts["levels"][1][3] == 64
    assert len(trans) == 96


@pytest.mark.parametrize("mode, split", [("corner", "x"),
                                         pytest.param("edge", "centred", marks=pytest.mark.slow)])
def test_checker_fill_is_the_meshers_with_the_roots_border(mode, split):
    """The checker's fill (its leaf lookup on a whole octree) gives, at every vertex of the
    mesher's fill of a graded octree, exactly the mesher's templates containing it, kinds
    included: the BCC and transition templates and the root's boundary templates (the
    root's faces cross coarse leaves here, so every border case of the mesher's fill
    occurs)."""
    import numpy as np
    from mesher.tet.surface import build_octree, fill, size_rule3
    from mesher.tet.surface.fill import KINDS
    from mesher.tet.surface.octree import level_map
    D = 4
    t = build_octree(lambda x, y, z: np.sqrt(x * x + y * y + z * z) - 0.7, (-1.0,) * 3, 1.0 / 2 ** D, D,
                     balance_mode=mode, rule=size_rule3(2 / 16, None, lambda x, y, z: 0.05 + (x + 1) * 0.3))
    F = fill(t, split)
    lm = level_map(t)
    n = lm.shape[0]

    def leaf_at(q):
        idx = tuple((x - 1) // 2 for x in q)
        if not all(0 <= i < n for i in idx):
            return None
        fl = D - int(lm[idx])
        s = 2 ** (fl + 1)
        return fl, tuple((x // s) * s for x in q)
    faces_at = {}
    for lev, ijk in zip(t.level.tolist(), t.ijk.tolist()):
        fl = D - lev
        leaf = (fl, tuple(2 ** (fl + 1) * x for x in ijk))
        for d in range(3):
            for side in (0, 1):
                for p in cs._face_frame(leaf, d, side)[4]:
                    faces_at.setdefault(p, []).append((leaf, d, side))
    grid = [tuple(p) for p in F.grid.tolist()]
    theirs = {}
    for T, k in zip(F.tets.tolist(), F.kind.tolist()):
        pts = tuple(sorted(grid[i] for i in T))
        for p in pts:
            theirs.setdefault(p, set()).add((KINDS[k], pts))
    kinds = set()
    for v in grid:
        mine = set(cs.local_fill(v, leaf_at, faces_at.get(v, []), split))
        assert mine == theirs[v], v
        kinds |= {k for k, _ in mine}
    want = {"bcc", "bisected", "boundary", "boundary-bisected"}
    want |= {"quadrisected", "half-pyramid"} if split == "x" else {"centred-small", "centred-big"}
    assert kinds == want and len(grid) > 1000


def test_a_uniform_corner_in_a_transition_template_fails(monkeypatch):
    """The converse at corners: a fill that calls a BCC template at a corner with all
    octant leaves of one level bisected fails with its own message."""
    orig = cs.octant_fill

    def relabel(v, lv, fill="x"):
        out = orig(v, lv, fill)
        if len({L[0] for L in lv if L is not None}) == 1 and out and out[0][0] == "bcc":
            out[0] = ("bisected", out[0][1])
        return out
    monkeypatch.setattr(cs, "octant_fill", relabel)
    monkeypatch.setattr(cs, "_record", lambda *a: None)
    with pytest.raises(cs.ClaimFailed, match="all octant leaves have one level"):
        _fresh(monkeypatch)("corner", "x")


def test_an_empty_centre_join_fails():
    """The centre lemma is not vacuous: with no window free of transition templates (so
    no assignment of the centre's cells can be joined) it fails."""
    with pytest.raises(cs.ClaimFailed, match="no assignment without a transition"):
        cs._centre_lemma(1, {})
