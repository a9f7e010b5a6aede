"""Shared Hypothesis strategies for the mesher tests.

A *domain* is a ``Domain(f, bbox, area, inside_box, label)``: a vectorized cut
function, a box, the exact area of ``{f < 0}`` when known (else ``None``), and
whether the domain lies strictly inside the box.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
from hypothesis import strategies as st

from mesher import shapes

PAPER_ALPHA = 0.309017


@dataclass(frozen=True)
class Domain:
    f: Callable
    bbox: tuple
    area: Optional[float]
    inside_box: bool
    label: str

    def __repr__(self):
        return f"Domain({self.label})"


def dyadic(lo: float, hi: float, bits: int = 4):
    """Multiples of ``2**-bits`` in ``[lo, hi]``: they hit exact zeros and ties."""
    return st.integers(int(np.ceil(lo * 2**bits)), int(np.floor(hi * 2**bits))).map(lambda k: k / 2**bits)


def coordinate(lo, hi):
    return st.one_of(dyadic(lo, hi), st.floats(lo, hi, allow_nan=False, allow_infinity=False))


BOX = (-1.0, -1.0, 1.0, 1.0)

alphas = st.one_of(
    st.just(PAPER_ALPHA),
    dyadic(1 / 16, 7 / 16, bits=4),
    st.floats(0.01, 0.49, allow_nan=False),
)
balances = st.sampled_from(["corner", "edge"])
h_mins = st.sampled_from([2 / 8, 2 / 16, 2 / 32, 2 / 64, 2 / 24, 0.07])


@st.composite
def disks(draw):
    cx = draw(coordinate(-0.3, 0.3))
    cy = draw(coordinate(-0.3, 0.3))
    r = draw(coordinate(0.2, 0.65))
    return Domain(shapes.disk((cx, cy), r), BOX, np.pi * r * r, True, f"disk(({cx}, {cy}), {r})")


@st.composite
def ellipses(draw):
    cx = draw(coordinate(-0.2, 0.2))
    cy = draw(coordinate(-0.2, 0.2))
    a = draw(coordinate(0.25, 0.75))
    b = draw(coordinate(0.1, 0.75))
    th = draw(st.sampled_from([0.0, np.pi / 4, 0.3, 1.0]))
    return Domain(shapes.ellipse((cx, cy), a, b, th), BOX, np.pi * a * b, True,
                  f"ellipse(({cx}, {cy}), {a}, {b}, {th})")


@st.composite
def combinations(draw):
    d1 = draw(disks())
    d2 = draw(disks())
    kind = draw(st.sampled_from(["union", "difference", "intersection"]))
    op = {"union": shapes.union, "difference": shapes.difference, "intersection": shapes.intersection}[kind]
    s = op(d1.f, d2.f)
    return Domain(s, BOX, None, True, f"{kind}({d1.label}, {d2.label})")


@st.composite
def polygons(draw):
    n = draw(st.integers(3, 8))
    ang = np.sort(np.array(draw(st.lists(st.floats(0, 2 * np.pi, exclude_max=True), min_size=n, max_size=n,
                                         unique=True))))
    rad = np.array(draw(st.lists(coordinate(0.3, 0.8), min_size=n, max_size=n)))
    pts = np.stack([rad * np.cos(ang), rad * np.sin(ang)], axis=1)
    x, y = pts[:, 0], pts[:, 1]
    area = 0.5 * abs(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    if area < 0.05:
        pts = np.array([[-0.5, -0.5], [0.5, -0.5], [0.0, 0.5]])
        area = 0.5
    return Domain(shapes.polygon(pts), BOX, float(area), True, f"polygon({pts.tolist()})")


@st.composite
def smooth_functions(draw):
    """``c + sum a_k cos(u_k x + v_k y + p_k)``: random smooth functions, boundary anywhere."""
    m = draw(st.integers(1, 4))
    coef = draw(st.lists(st.tuples(st.floats(-1, 1), st.integers(-3, 3), st.integers(-3, 3),
                                   st.floats(0, 6.3)), min_size=m, max_size=m))
    c = draw(st.floats(-0.5, 0.5))

    def f(x, y, coef=tuple(coef), c=c):
        v = np.full(np.shape(x), c, dtype=np.float64)
        for a, u, w, p in coef:
            v = v + a * np.cos(u * x + w * y + p)
        return v

    return Domain(f, BOX, None, False, f"smooth({c}, {coef})")


domains = st.one_of(disks(), ellipses(), combinations(), polygons(), smooth_functions())
inside_domains = st.one_of(disks(), ellipses(), combinations(), polygons())


@st.composite
def images(draw, max_side=14):
    """Small random images (binary or grey), never constant."""
    h = draw(st.integers(2, max_side))
    w = draw(st.integers(2, max_side))
    binary = draw(st.booleans())
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    if binary:
        img = rng.random((h, w)) < draw(st.floats(0.2, 0.8))
        img[0, 0], img[-1, -1] = True, False
        return img, 0.5
    img = rng.integers(0, 256, size=(h, w)).astype(np.uint8)
    img[0, 0], img[-1, -1] = 0, 255
    level = draw(st.sampled_from([64, 127.5, 128, 200]))
    return img, level


@st.composite
def selected_points(draw, box=BOX, max_size=6):
    n = draw(st.integers(1, max_size))
    xs = draw(st.lists(coordinate(box[0], box[2]), min_size=n, max_size=n))
    ys = draw(st.lists(coordinate(box[1], box[3]), min_size=n, max_size=n))
    return np.stack([xs, ys], axis=1)


# --------------------------------------------------------------------------- checks


def assert_conforming(m) -> None:
    """Every edge in one or two triangles, no duplicate or unused points, CCW, positive area."""
    P, T = np.asarray(m.points), np.asarray(m.triangles)
    assert P.dtype == np.float64 and P.ndim == 2 and P.shape[1] == 2
    assert T.dtype == np.int64 and T.ndim == 2 and T.shape[1] == 3
    assert T.min() >= 0 and T.max() < P.shape[0]
    assert np.unique(T).size == P.shape[0], "unused points"
    assert np.unique(P, axis=0).shape[0] == P.shape[0], "duplicate points"
    assert (np.sort(T, axis=1)[:, 1:] != np.sort(T, axis=1)[:, :-1]).all(), "repeated vertex"
    assert (m.areas() > 0).all(), "a triangle is clockwise or flat"
    _, counts = m.edges()
    assert counts.max() <= 2, "an edge in more than two triangles"
    # directed edges: an interior edge appears once in each direction
    e = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    keys = e[:, 0] * P.shape[0] + e[:, 1]
    assert np.unique(keys).size == keys.size, "two triangles traverse an edge the same way"


def assert_boundary_on_zero_set(m, f, rtol=4e-12) -> None:
    """Boundary vertices are cut points, warped vertices or exact zeros; cut points bracket a root."""
    from mesher.mesh import POINT_CUT, POINT_GRID, POINT_WARPED

    b = np.unique(m.boundary_edges())
    kind, src = m.point_kind[b], m.point_source[b]
    grid = kind == POINT_GRID
    assert (m.values[src[grid]] == 0).all(), "an unmoved grid vertex on the boundary with f != 0"
    edge = np.where(kind == POINT_CUT, src, 0)
    edge[kind == POINT_WARPED] = m.warp_target[src[kind == POINT_WARPED]]
    moved = ~grid
    e = m.cut_edges[edge[moved]]
    pa, pb = m.background_points[e[:, 0]], m.background_points[e[:, 1]]
    p = m.points[b[moved]]
    d = pb - pa
    lo = p - rtol * d
    hi = p + rtol * d
    flo, fhi = f(lo[:, 0], lo[:, 1]), f(hi[:, 0], hi[:, 1])
    assert ((np.sign(flo) * np.sign(fhi)) <= 0).all(), "a boundary point is not within tolerance of a root"


def assert_inside(m) -> None:
    """Unmoved output vertices are inside or on the boundary."""
    from mesher.mesh import POINT_GRID

    g = m.point_kind == POINT_GRID
    assert (m.values[m.point_source[g]] <= 0).all()
