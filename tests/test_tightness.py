"""Tightness: the certified bound is the algorithm's true worst case, not only a safe one.

From a certificate's limiting case we build a concrete input that the real mesher turns
into a triangle within 0.01 degrees of the certified bound (in practice within 1e-5).
Two constructions cover the limiting cases of all eight certificates.

The limiting case at the paper's alpha (and the improving family at the best alpha) is
a side triangle ``(centre, (0,0), (1,0))`` of a split leaf ``L = [0,1]^2`` whose left
neighbour is twice as large: vertex ``(0,0)`` warps along the big leaf's centre edge to
``(0,0) + (alpha - eps) (-1, 1)``, vertex ``(1,0)`` stays inside, the centre is outside and
the cut point of edge ``(1,0) -> centre`` lies at the fraction ``alpha`` from ``(1,0)``.

The quadtree is forced by one selected point; the cut function is the piecewise-linear
interpolant of chosen vertex values on the background triangulation (continuous, and
linear along every background edge, so each cut point is where the values put it).
"""
from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import mesher
from strategies import committed

CERTS = Path(__file__).resolve().parent.parent / "certificates"
LIMITING_KEY = [["cut", "1", "0", "1/2", "1/2"], ["warp", "0", "0", "-1", "1"], ["fixed", "1", "0"]]


def _rotations(key):
    return [key[k:] + key[:k] for k in range(3)]


_WITH: dict = {}


def certificates_with(key, pattern="*-alpha-*.json"):
    """``(name, certificate, case)`` for the certificates in which the case ``key`` is
    within 0.01 deg of the bound (it is the limiting case, or ties with it up to the
    alpha bisection's tolerance); read once per key and pattern."""
    memo = (json.dumps(key), pattern)
    if memo not in _WITH:
        _WITH[memo] = _certificates_with(key, pattern)
    return _WITH[memo]


def _certificates_with(key, pattern):
    out = []
    for path in sorted(CERTS.glob(pattern)):
        cert = committed(path)
        bound = Fraction(cert["bound"]["degrees"])
        for case in cert["cases"]:
            k = [[v["kind"], *v["point"], *(v.get("edge") or v.get("to") or [])]
                 for v in case["vertices"]]
            if any(r == key for r in _rotations(k)):
                if Fraction(case["witness"]["angle_degrees"][1]) - bound < Fraction(1, 100):
                    out.append((path.name, cert, case))
    return out


def _certificates_with_this_limit():
    return certificates_with(LIMITING_KEY)


def piecewise_linear(points, triangles, values):
    """The continuous function that is linear on every triangle with the given vertex
    values (positive outside the triangulation)."""
    from matplotlib.tri import LinearTriInterpolator, Triangulation

    interp = LinearTriInterpolator(Triangulation(points[:, 0], points[:, 1], triangles), values)

    def f(x, y):
        z = interp(np.asarray(x, float), np.asarray(y, float))
        return np.ma.filled(z, 1.0)

    return f


BOX, H_MIN = (-2.0, -2.0, 2.0, 2.0), 0.5


class Background:
    """The background triangulation that one selected point forces on the box (it does
    not depend on f when the points are given), with vertex look-up by position."""

    def __init__(self, point, alpha: float, balance: str):
        self.points = np.array([point])
        self.alpha, self.balance = alpha, balance
        probe = mesher.mesh(lambda x, y: np.full_like(np.asarray(x, float), -1.0), BOX, H_MIN,
                            alpha=alpha, points=self.points, balance=balance)
        self.P = np.asarray(probe.background_points)
        self.T = np.asarray(probe.background_triangles)

    def vid(self, x, y) -> int:
        hit = np.flatnonzero((self.P[:, 0] == x) & (self.P[:, 1] == y))
        assert hit.size == 1, f"no background vertex at {(x, y)}"
        return int(hit[0])

    def mesh(self, values, keep: bool, offset: float = 0.0, scale: float = 1.0):
        """The construction's mesh; with ``offset`` and ``scale`` the whole input is mapped
        by ``p -> offset + scale * p`` (box, h_min, selected point and cut function)."""
        f = piecewise_linear(self.P, self.T, values)
        if (offset, scale) != (0.0, 1.0):
            f = (lambda g: lambda x, y: g((x - offset) / scale, (y - offset) / scale))(f)
        return mesher.mesh(f, tuple(offset + scale * b for b in BOX), scale * H_MIN,
                           alpha=self.alpha, points=offset + scale * self.points,
                           balance=self.balance, keep_all_zero=keep)


def realise(alpha: float, eps: float = 1e-9, balance: str = "corner", keep: bool = False,
            offset: float = 0.0, scale: float = 1.0):
    """Mesh the construction for the cut-and-warp limiting case."""
    bg = Background((1.25, 0.25), alpha, balance)
    vid = bg.vid
    values = -np.ones(len(bg.P))
    a0 = -1.2
    values[vid(0.0, 0.0)] = a0
    values[vid(-1.0, 1.0)] = -a0 / (alpha - eps) + a0        # root at alpha - eps from (0,0)
    values[vid(0.5, 0.5)] = 1.0 / (alpha + eps) - 1.0        # root at alpha + eps from (1,0)
    return bg.mesh(values, keep, offset, scale)


def test_the_construction_has_the_intended_background():
    m = realise(0.309017)
    leaves = {(float(x), float(y), float(s)) for x, y, s in _leaf_boxes(m)}
    assert (0.0, 0.0, 1.0) in leaves and (-2.0, 0.0, 2.0) in leaves
    P = np.asarray(m.background_points)
    moved = np.asarray(m.warped)
    (k,) = np.flatnonzero((P[:, 0] == 0) & (P[:, 1] == 0))
    assert moved[k], "vertex (0,0) must warp along the big leaf's centre edge"
    np.testing.assert_allclose(m.warped_points[k], [-(0.309017 - 1e-9), 0.309017 - 1e-9],
                               atol=1e-9)


def _leaf_boxes(m):
    """Leaves as (x, y, side) in world units (see mesher.tri.quadtree for the indexing)."""
    t = m.tree
    side = t.unit * 2.0 ** (t.depth + 1 - np.asarray(t.level))
    x = t.origin[0] + np.asarray(t.i) * side
    y = t.origin[1] + np.asarray(t.j) * side
    return zip(x, y, side)


@pytest.mark.parametrize("name,cert,case", _certificates_with_this_limit(),
                         ids=lambda v: v if isinstance(v, str) else "")
def test_certified_bound_is_approached(name, cert, case):
    alpha = float(Fraction(cert["model"]["alpha"]))
    bound = float(Fraction(cert["bound"]["degrees"]))
    lo = float(case["witness"]["angle_degrees"][0])
    m = realise(alpha, balance=cert["model"]["balance"], keep=cert["model"]["all_zero"] == "keep")
    smallest = float(m.angles().min())
    print(f"{name}: certified {bound:.6f} deg, witness {lo:.9f}, mesher {smallest:.9f}, "
          f"gap {smallest - bound:.2e} deg")
    assert smallest >= bound - 1e-9
    assert smallest - bound < 0.01


def test_the_paper_alpha_is_limited_by_this_case():
    names = {name for name, _, _ in _certificates_with_this_limit()}
    assert {"corner-drop-alpha-0.309017.json", "edge-drop-alpha-0.309017.json"} <= names


# The all-zero limiting case with kept all-zero triangles (alpha 0.309017): the side triangle
# (centre, (0,0), (1,0)) of a split leaf with all three vertices warped — (0,0) up its
# unsplit left side, (1,0) along the unsplit right neighbour's diagonal (1,1), the centre
# towards (0,0).  Certificates list it mirrored, with the neighbour on the left; the mirror
# image is what the mesher's lower-left-to-upper-right diagonal rule can produce.
ALL_ZERO_KEY = [["warp", "0", "0", "-1", "1"], ["warp", "1", "0", "0", "1"],
                ["warp", "1/2", "1/2", "1/2", "-1/2"]]


def realise_all_zero(alpha: float, eps: float = 1e-9, balance: str = "corner",
                     offset: float = 0.0, scale: float = 1.0):
    """Mesh the construction for the all-zero limiting case (kept all-zero triangles)."""
    bg = Background((0.25, 1.25), alpha, balance)
    vid = bg.vid
    f = alpha - eps                                   # every intended cut: just inside alpha
    e = f / (1 - f)                                   # centre: root at f towards (0,0) = -1
    values = -np.ones(len(bg.P))
    for q in [(1.0, 1.0), (0.5, 1.0)]:                # other neighbours of the centre: no
        values[vid(*q)] = -0.5                        # competing candidate for it
    values[vid(0.5, 0.5)] = e
    values[vid(0.0, 1.0)] = 1 / f - 1                 # (0,0) warps up its left side
    a = -0.99                                         # (1,0): inside, not a candidate of the centre
    values[vid(1.0, 0.0)] = a
    values[vid(2.0, 1.0)] = -a / f + a                # (1,0) warps along the diagonal (1,1)
    assert e / (e - a) >= alpha                       # centre's edge to (1,0) does not compete
    return bg.mesh(values, True, offset, scale)


def _keep_certificates_with_all_zero_limit():
    return certificates_with(ALL_ZERO_KEY, "*-keep-alpha-*.json")


@pytest.mark.parametrize("name,cert,case", _keep_certificates_with_all_zero_limit(),
                         ids=lambda v: v if isinstance(v, str) else "")
def test_all_zero_bound_is_approached(name, cert, case):
    alpha = float(Fraction(cert["model"]["alpha"]))
    bound = float(Fraction(cert["bound"]["degrees"]))
    m = realise_all_zero(alpha, balance=cert["model"]["balance"])
    smallest = float(m.angles().min())
    print(f"{name}: certified {bound:.6f} deg, mesher {smallest:.9f}, gap {smallest - bound:.2e} deg")
    assert smallest >= bound - 1e-9
    assert smallest - bound < 0.01


def test_the_all_zero_limit_is_found():
    names = {name for name, _, _ in _keep_certificates_with_all_zero_limit()}
    assert {"corner-keep-alpha-0.309017.json", "edge-keep-alpha-0.309017.json"} <= names
