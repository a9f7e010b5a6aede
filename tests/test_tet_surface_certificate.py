"""The committed certificates of the transition clamp rule (certificates/tet/surface/):
they are what the prover writes (families, claims, pinned uniform certificate), a sample
of their families re-proves on the stored boxes, and a moved claim or a changed beta
does not; Hypothesis over random graded meshes: no angle outside the certified bounds."""
from __future__ import annotations

import copy
import hashlib
import json
import os
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mesher.tet import mesh_surface_graded, shapes
from prover.tet.prove import ProofFailure
from prover.tet.surface.certificate import FORMAT, UNIFORM, recheck, tangent_at_least
from prover.tet.surface.certify import transition_families
from prover.tet.surface.relstars import tagged_tetrahedra

ROOT = Path(__file__).resolve().parent.parent
#: Labelle & Shewchuk's fill (x); the centred fill's certificate is tested below on its own.
CERTS = sorted(p for p in (ROOT / "certificates" / "tet" / "surface").glob("tclamp-*.json")
               if "centred" not in p.name)
CENTRED = ROOT / "certificates" / "tet" / "surface" / "tclamp-corner-centred-0.450000.json"
UA = (0.285112, 0.3, 0.398822)


@pytest.fixture(scope="module")
def certs():
    return {p.name: json.loads(p.read_text()) for p in CERTS}


@pytest.fixture(scope="module")
def tagged():
    return tagged_tetrahedra("corner")


#: name: (beta, claimed min) -- the least admissible beta (alpha_body, above 5.71 deg), three
#: round ones, the least on the 1e-6 grid reaching 8.5 deg, and edge balance at 23/50.
_CLAIMS = {"tclamp-corner-0.398822.json": ("199411/500000", "5.8300"),
           "tclamp-corner-0.400000.json": ("2/5", "5.8900"),
           "tclamp-corner-0.450000.json": ("9/20", "8.2200"),
           "tclamp-corner-0.455506.json": ("227753/500000", "8.5000"),
           "tclamp-corner-0.460000.json": ("23/50", "8.7200"),
           "tclamp-edge-0.460000.json": ("23/50", "8.7200")}


def test_the_certificates_with_their_claims(certs):
    assert sorted(certs) == sorted(_CLAIMS)
    ufile = ROOT / UNIFORM
    sha = hashlib.sha256(ufile.read_bytes()).hexdigest()
    sums = (ROOT / "certificates" / "tet" / "surface" / "SHA256SUMS").read_text().split()
    listed = dict(zip(sums[1::2], sums[0::2]))
    for name, c in certs.items():
        b, lo = _CLAIMS[name]
        assert listed[name] == hashlib.sha256((ROOT / "certificates" / "tet" / "surface" / name)
                                              .read_bytes()).hexdigest()
        assert c["format"] == FORMAT and c["model"]["beta"] == [b] * 3
        assert c["model"]["balance"] == name.split("-")[1]
        assert c["claim"]["min_dihedral_deg"] == lo and c["claim"]["max_dihedral_deg"] == "164.7381"
        assert c["relies_on"]["sha256"] == sha and c["relies_on"]["uniform_certificate"] == UNIFORM
        assert Fraction(c["claim"]["t_low"]) >= tangent_at_least(float(lo))
        assert c["enumeration"]["families"] == len(c["families"]) == 3360
        assert c["enumeration"]["transition_templates"] == {"bisected": 24, "half-pyramid": 24,
                                                           "quadrisected": 48}
    assert certs["tclamp-corner-0.400000.json"]["enumeration"]["octant_configurations"] == 310
    assert certs["tclamp-edge-0.460000.json"]["enumeration"]["octant_configurations"] == 2488
    # edge balance adds no transition template: the same families as corner balance
    assert certs["tclamp-edge-0.460000.json"]["families"] == certs["tclamp-corner-0.460000.json"]["families"]


def test_the_centred_certificate_with_its_claims():
    """The centred fill's T(9/20) certificate (docs/tet-surface-proof.md, section 4a):
    listed in SHA256SUMS, its claims, its 144 transition templates and 5,040 families, and
    a sample of its families re-proven on their boxes."""
    from prover.tet.surface.fills import fill_templates, transition_kinds
    c = json.loads(CENTRED.read_text())
    sums = (CENTRED.parent / "SHA256SUMS").read_text().split()
    assert dict(zip(sums[1::2], sums[0::2]))[CENTRED.name] == hashlib.sha256(
        CENTRED.read_bytes()).hexdigest()
    assert c["model"]["fill"].startswith("centred") and c["model"]["beta"] == ["9/20"] * 3
    assert c["claim"]["min_dihedral_deg"] == "8.6150" and c["claim"]["max_dihedral_deg"] == "164.7381"
    assert Fraction(c["claim"]["t_low"]) >= tangent_at_least(8.615)
    kinds = transition_kinds("centred")
    theirs = {v for v, k in fill_templates("corner", "centred").items() if k in kinds}
    assert {tuple(map(tuple, t["vertices"])) for t in c["templates"]} == theirs
    assert c["enumeration"]["families"] == len(c["families"]) == 5040
    sample = dict(c, families=c["families"][::250])
    assert recheck(sample) == len(sample["families"])
    edge = json.loads((CENTRED.parent / "tclamp-edge-centred-0.450000.json").read_text())
    assert edge["families"] == c["families"] and edge["enumeration"]["octant_configurations"] == 2488


def test_families_are_the_prover_enumeration(certs, tagged):
    """Every (transition template, output) of the enumeration is a family, and no other."""
    c = certs["tclamp-corner-0.460000.json"]
    trans = [t for t in tagged if t[0] != "bcc"]
    assert [t["vertices"] for t in c["templates"]] == [[list(p) for p in v] for _, v, _ in trans]
    mine = {(c["templates"][f["template"]]["kind"],
             tuple(tuple(p) for p in c["templates"][f["template"]]["vertices"]),
             tuple((d[0],) + tuple(tuple(p) for p in d[1:]) for d in f["vertices"])) for f in c["families"]}
    ref = {(tagged[ti][0], tagged[ti][1], o) for ti, o in transition_families(tagged)}
    assert mine == ref


def _sample(c, n, must=()):
    rng = np.random.default_rng(0)
    idx = sorted(set(rng.choice(len(c["families"]), n, replace=False).tolist()) | set(must))
    d = dict(c)
    d["families"] = [c["families"][i] for i in idx]
    return d


def _limiting(c):
    """Indices of the families that needed subdivision (the tight ones)."""
    return [i for i, f in enumerate(c["families"]) if f["boxes"]]


def _lowest(c):
    """Index of the family with the least dihedral at its box corners (float)."""
    from itertools import product

    from prover.tet.geometry import dihedrals
    b = float(Fraction(c["model"]["beta"][0]))
    best, arg = 1e9, None
    for i, f in enumerate(c["families"]):
        ends = []
        for d in f["vertices"]:
            if d[0] == "fix":
                ends.append([np.array(d[1], float)])
            else:
                u, v = np.array(d[1], float), np.array(d[2], float)
                ends.append([u + b * (v - u), u + (1 - b) * (v - u)])
        P = np.array([list(x) for x in product(*ends)])
        m = dihedrals(P).min()
        if m < best:
            best, arg = m, i
    return arg, best


def test_sample_rechecks_and_tampering_fails(certs):
    c = certs["tclamp-corner-0.460000.json"]
    tight = _limiting(c)
    assert tight                                 # the bound is tight somewhere
    low, angle = _lowest(c)
    assert angle == pytest.approx(8.72986, abs=1e-5)     # the screened minimum
    s = _sample(c, 40, tight[:3] + [low])
    assert recheck(s) >= len(s["families"])
    moved = copy.deepcopy(s)
    moved["claim"]["t_low"] = str(tangent_at_least(8.8))
    with pytest.raises(ProofFailure):
        recheck(moved)
    widened = copy.deepcopy(s)
    widened["model"]["beta"] = ["2/5"] * 3
    with pytest.raises(ProofFailure):
        recheck(widened)
    gap = copy.deepcopy(s)
    f = next(f for f in gap["families"] if f["boxes"])
    k = next(iter(f["boxes"]))
    f["boxes"][k] = f["boxes"][k][1:]
    with pytest.raises(ProofFailure, match="add up"):
        recheck(gap)


_BOUNDS = {0.398822: (5.83, 164.7381), 0.4: (5.89, 164.7381), 0.45: (8.22, 164.7381),
           0.455506: (8.5, 164.7381), 0.46: (8.72, 164.7381)}


@settings(max_examples=int(os.environ.get("FUZZ_EXAMPLES", "6")), deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(beta=st.sampled_from(sorted(_BOUNDS)), kind=st.sampled_from(["ball", "torus", "plane"]),
       c=st.tuples(*[st.floats(-0.2, 0.2)] * 3), r=st.floats(0.6, 1.0),
       p=st.lists(st.tuples(*[st.floats(-0.9, 0.9)] * 3), max_size=3),
       grade=st.floats(0.1, 0.8), snap=st.sampled_from([None, False, "cuts"]))
def test_random_graded_meshes_inside_the_certified_bounds(beta, kind, c, r, p, grade, snap):
    """Random balls, tori and planes, refined at random points, graded by a random size
    field, under T(beta), with or without the snap-back (default: verified warps and cut
    points): every dihedral angle inside the certificate's bounds."""
    if kind == "ball":
        s = shapes.ball(c, r)
        f, box = s, s.bbox
    elif kind == "torus":
        s = shapes.torus(c, r, 0.35)
        f, box = s, s.bbox
    else:
        n = np.array(c) + np.array([0.3, 0.2, 0.9])
        f = lambda x, y, z: (x - c[0]) * n[0] + (y - c[1]) * n[1] + (z - c[2]) * n[2]
        box = (-1, -1, -1, 1, 1, 1)
    pts = [q for q in p if all(box[i] <= q[i] <= box[i + 3] for i in range(3))] or None
    m = mesh_surface_graded(f, box, 0.1, alpha=UA, balance="corner", points=pts,
                            size=lambda x, y, z: 0.1 + grade * np.abs(x - c[0]),
                            transition_clamp=(beta,) * 3, snap=snap)
    lo, hi = _BOUNDS[beta]
    q = m.quality()
    assert q["min_dihedral"] >= lo and q["max_dihedral"] <= hi


def _balls_and_capsules(balls, caps):
    """Inside = the union of small balls (at the limiting half pyramid's negative vertices)
    and thin capsules (from a negative vertex to within 0.3 of an edge of a positive one):
    every cut point of that template lies within beta of the end the limit needs, so the
    clamp puts it exactly at the limit."""
    def f(x, y, z):
        X = np.stack([x, y, z], axis=-1)
        out = np.full(X.shape[:-1], np.inf)
        for c, r in balls:
            out = np.minimum(out, np.linalg.norm(X - np.array(c), axis=-1) - r)
        for a, b, r in caps:
            a, b = np.array(a), np.array(b)
            s = b - a
            t = np.clip(((X - a) @ s) / (s @ s), 0, 1)
            out = np.minimum(out, np.linalg.norm(X - (a + t[..., None] * s), axis=-1) - r)
        return out
    return f


_R = 0.016237976320958223          # 0.15 of the template's shortest edge (h_min 0.125)
_RHO = 0.0021650635094610966       # 0.02 of the capsule's edge
_TIGHT = {   # beta: (certified min, screened min, balls, capsules), found by construction
    0.4: (5.89, 5.890320, [((0.0, -0.125, 0.0), _R), ((0.125, -0.125, -0.125), _R)],
          [((0.125, -0.125, -0.125), (0.08125, -0.16875, -0.08125), _RHO)]),
    0.398822: (5.83, 5.839704, [((0.0, -0.125, 0.0), _R), ((0.125, -0.125, -0.125), _R)],
               [((0.125, -0.125, -0.125), (0.08125, -0.16875, -0.08125), _RHO)]),
    0.455506: (8.5, 8.500028, [((-0.125, -0.25, 0.0), _R), ((-0.125, -0.125, -0.125), _R)],
               [((-0.125, -0.125, -0.125), (-0.08125, -0.16875, -0.08125), _RHO)]),
    0.45: (8.22, 8.222135, [((-0.125, -0.25, 0.0), _R), ((-0.125, -0.125, -0.125), _R)],
           [((-0.125, -0.125, -0.125), (-0.08125, -0.16875, -0.08125), _RHO)]),
    0.46: (8.72, 8.729861, [((-0.125, -0.25, 0.0), _R), ((-0.125, -0.125, -0.125), _R)],
           [((-0.125, -0.125, -0.125), (-0.08125, -0.16875, -0.08125), _RHO)]),
}


@pytest.mark.parametrize("beta", sorted(_TIGHT))
def test_certified_minimum_is_tight(beta):
    """A real mesh (h_min 0.125, refined at one point, size 1) whose worst dihedral is the
    clamped limit of the certificate: within 0.01 deg above each certified minimum."""
    lo, screened, balls, caps = _TIGHT[beta]
    m = mesh_surface_graded(_balls_and_capsules(balls, caps), (-1, -1, -1, 1, 1, 1), 0.125, alpha=UA,
                            balance="corner", size=1.0, points=[[0.03, -0.16, 0.06]],
                            transition_clamp=(beta,) * 3, snap=False)
    q = m.quality()
    assert q["min_dihedral"] == pytest.approx(screened, abs=1e-5)
    assert lo <= q["min_dihedral"] < lo + 0.01


def test_bisection_finds_the_least_beta(tagged):
    """On the limiting half pyramid: the least beta on the 1e-6 grid reaching 8.5 deg is
    0.455506 (8.500028 deg; 8.499977 deg one grid step lower), and 5.71 deg is reached at
    alpha_body already (the lower end of the admissible betas)."""
    from prover.tet.surface.bisect import ALPHA_BODY, smallest_beta
    from prover.tet.surface.refinement import transition_screen
    trans = [t for t in tagged if t[0] != "bcc"]
    hp = [trans[transition_screen(trans, [0.455] * 3).lo.tet]]
    assert hp[0][0] == "half-pyramid"
    b, vb, va = smallest_beta(hp, 8.5, lo=Fraction(455, 1000), hi=Fraction(456, 1000))
    assert b == Fraction(227753, 500000)
    assert vb >= 8.5 > va
    b2, v2, below = smallest_beta(hp, 5.71, lo=Fraction(0))
    assert b2 == ALPHA_BODY and v2 >= 5.71 and below is None
