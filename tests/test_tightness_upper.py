"""Tightness of the certified largest angle: a real mesh comes within 0.01 deg of it.

At the paper's alpha with all-zero triangles dropped (both balance modes) the largest
angle's limiting case is the half (LL, LR, UR) of an unsplit leaf with its right-angle
vertex LR outside and the cut points of its two legs at ``alpha`` from UR and from LR; its
angle at the first cut point is 180 - atan(alpha / (1 - alpha)) = 155.905157 deg.  It is
built here as a concrete input (a piecewise-linear cut function on the background
triangulation, as in ``test_tightness``), and the real mesher's largest angle comes
within 0.01 deg of the certified bound (in practice about 2e-7 deg).

The other certificates' limiting cases (best alpha; all-zero kept) are the side triangle
(centre, (0,0), (1,0)) of a split leaf with (0,0) warped along (-1,1) and (1,0) along
(1,1).  The prover enumerates both diagonal orientations of unsplit leaves, and there the
two directions are the two neighbours' diagonals; the mesher's single diagonal rule
cannot give both, and a big left neighbour (whose centre edge is (-1,1)) forbids the split
of the leaf's top side by 2:1 balance, so this mesher does not reach those bounds: they are
sound, not tight for it (see certificates/REPORT.md).
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from strategies import committed
from test_tightness import CERTS, Background


def _certificates():
    out = []
    for path in sorted(CERTS.glob("*-alpha-*.json")):
        cert = committed(path)
        if "upper" in cert:
            out.append((path.name, cert))
    return out


def _kind(cert) -> str:
    """Which family the certificate's largest-angle witness is."""
    case = next(k for k in cert["cases"] if k["id"] == cert["upper"]["witness"]["case"])
    kinds = tuple(sorted(v["kind"] for v in case["vertices"]))
    return {("cut", "cut", "fixed"): "legs", ("fixed", "warp", "warp"): "two warps",
            ("warp", "warp", "warp"): "all zero"}.get(kinds, "other")


LEGS = [(n, c) for n, c in _certificates() if _kind(c) == "legs"]


def realise_legs(alpha: float, balance: str, eps: float = 1e-9):
    """The half (LL, LR, UR) of an unsplit leaf: LR outside, the cut of LR-UR at
    ``alpha + eps`` from UR, the cut of LL-LR at ``alpha + eps`` from LR."""
    bg = Background((1.25, 0.25), alpha, balance)
    P = {tuple(p): n for n, p in enumerate(bg.P.tolist())}
    for t in bg.T:
        pts = sorted(bg.P[t].tolist())
        (x, y), (x2, y2), (x3, y3) = pts                 # LL, LR, UR after sorting by x, y
        if x2 == x3 and y == y2 and x2 - x == y3 - y2 and x < x2 and y2 < y3:
            break
    LL, LR, UR = P[(x, y)], P[(x2, y2)], P[(x3, y3)]
    f = alpha + eps
    values = -np.ones(len(bg.P))
    values[LR] = 1.0
    values[UR] = -f / (1 - f)                             # root at f from UR
    values[LL] = -(1 / f - 1)                             # root at f from LR
    return bg.mesh(values, keep=False)



@pytest.mark.parametrize("name,cert", LEGS, ids=[n for n, _ in LEGS])
def test_certified_largest_angle_is_approached(name, cert):
    alpha = float(Fraction(cert["model"]["alpha"]))
    bound = float(Fraction(cert["upper"]["degrees"]))
    m = realise_legs(alpha, cert["model"]["balance"])
    largest = float(m.angles().max())
    print(f"{name}: certified largest {bound:.6f} deg, mesher {largest:.9f}, "
          f"gap {bound - largest:.2e} deg")
    assert largest <= bound + 1e-9
    assert bound - largest < 0.01


def test_the_paper_alpha_is_limited_by_the_legs_case():
    names = {n for n, _ in LEGS}
    assert {"corner-drop-alpha-0.309017.json", "edge-drop-alpha-0.309017.json"} <= names
    for _, cert in LEGS:
        alpha = Fraction(cert["model"]["alpha"])
        exact = 180 - np.degrees(np.arctan(float(alpha / (1 - alpha))))
        lo, hi = (float(x) for x in cert["upper"]["max_angle_degrees"])
        assert lo - 1e-9 <= exact <= hi + 1e-9
