"""Shared Hypothesis strategies for the mesher tests.

A *domain* is a ``Domain(f, bbox, area, inside_box, label)``: a vectorized cut
function, a box, the exact area of ``{f < 0}`` when known (else ``None``), and
whether the domain lies strictly inside the box.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from pathlib import Path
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


def assert_conforming(m, oriented: bool = True) -> None:
    """Every edge in one or two triangles, no duplicate or unused points, CCW, positive area.

    ``oriented=False`` skips the orientation checks: for settings where the prover finds
    no positive bound, some configuration can invert and the mesher then inverts it."""
    P, T = np.asarray(m.points), np.asarray(m.triangles)
    assert P.dtype == np.float64 and P.ndim == 2 and P.shape[1] == 2
    assert T.dtype == np.int64 and T.ndim == 2 and T.shape[1] == 3
    assert T.min() >= 0 and T.max() < P.shape[0]
    assert np.unique(T).size == P.shape[0], "unused points"
    assert np.unique(P, axis=0).shape[0] == P.shape[0], "duplicate points"
    assert (np.sort(T, axis=1)[:, 1:] != np.sort(T, axis=1)[:, :-1]).all(), "repeated vertex"
    _, counts = m.edges()
    assert counts.max() <= 2, "an edge in more than two triangles"
    if not oriented:
        return
    assert (m.areas() > 0).all(), "a triangle is clockwise or flat"
    # directed edges: an interior edge appears once in each direction
    e = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    keys = e[:, 0] * P.shape[0] + e[:, 1]
    assert np.unique(keys).size == keys.size, "two triangles traverse an edge the same way"


def assert_boundary_on_zero_set(m, f, rtol=4e-12) -> None:
    """Boundary vertices are cut points, warped vertices or exact zeros; cut points bracket a root."""
    from mesher.tri.mesh import POINT_CUT, POINT_GRID, POINT_WARPED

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
    brackets = (np.sign(flo) * np.sign(fhi)) <= 0
    # two roots closer than the tolerance (a sliver of the domain thinner than 1e-12 of an
    # edge) need not bracket: then f at the point is tiny against f at the edge's ends
    scale = np.abs(m.values[e[:, 0]]) + np.abs(m.values[e[:, 1]])
    tiny = np.abs(f(p[:, 0], p[:, 1])) <= rtol * scale
    assert (brackets | tiny).all(), "a boundary point is not within tolerance of a root"


def assert_inside(m) -> None:
    """Unmoved output vertices are inside or on the boundary."""
    from mesher.tri.mesh import POINT_GRID

    g = m.point_kind == POINT_GRID
    assert (m.values[m.point_source[g]] <= 0).all()


# --------------------------------------------------------------------------- cross checks
#
# Strategies and checks shared by the tests that hold the mesher against the prover:
# every local configuration of a real mesh is in the prover's enumeration, and every
# angle of a real mesh is at least the certified bound.

CERT_DIR = Path(__file__).resolve().parent.parent / "certificates"

#: Angles are compared in floating point, within this many degrees of the exact bound.
ANGLE_TOL_DEG = 1e-9


@dataclass(frozen=True)
class Certified:
    """The model and bound of one committed certificate (rationals exact)."""

    name: str
    alpha: Fraction
    balance: str
    keep: bool
    degrees: Fraction
    upper: Optional[Fraction] = None      # certified largest angle, when stated
    upper_single_diagonal: Optional[Fraction] = None   # the same, the mesher's diagonal rule

    def __repr__(self):
        return f"Certified({self.name})"


@lru_cache(maxsize=None)
def committed(path: Path) -> dict:
    """A committed certificate's JSON, parsed once per test process (several modules
    choose their parameters from the same files; treat it as read-only)."""
    return json.loads(Path(path).read_text())


@lru_cache(maxsize=None)
def certificates() -> tuple:
    """Every ``certificates/*.json``, read by its ``model``, ``bound`` and ``upper`` keys
    only (once)."""
    out = []
    for path in sorted(CERT_DIR.glob("*.json")):
        obj = committed(path)
        model, bound = obj["model"], obj["bound"]
        out.append(Certified(path.name, Fraction(model["alpha"]), model["balance"],
                             model["all_zero"] == "keep", Fraction(bound["degrees"]),
                             *(Fraction(obj[k]["degrees"]) if k in obj else None
                               for k in ("upper", "upper_single_diagonal"))))
    return tuple(out)


_BOUNDS: dict = {}


def bound_degrees(alpha: float, balance: str, keep: bool) -> Optional[float]:
    """Certified bound in degrees for these settings (``None``: no positive bound).

    A committed certificate answers when its alpha is ``alpha``; otherwise
    ``prover.bound_for`` certifies it (about 1-3 s, so callers keep alphas few).
    """
    key = (float(alpha), balance, bool(keep))
    if key not in _BOUNDS:
        for c in certificates():
            if (float(c.alpha), c.balance, c.keep) == key:
                _BOUNDS[key] = float(c.degrees)
                break
        else:
            from prover import bound_for

            _BOUNDS[key] = bound_for(float(alpha), balance=balance, keep_all_zero=bool(keep)).degrees
    return _BOUNDS[key]


def upper_degrees(alpha: float, balance: str, keep: bool) -> Optional[float]:
    """The certified largest angle of a committed certificate for these settings, or
    ``None`` (no certificate at this alpha, or it states none)."""
    for c in certificates():
        if (float(c.alpha), c.balance, c.keep) == (float(alpha), balance, bool(keep)):
            return None if c.upper is None else float(c.upper)
    return None


def upper_single_diagonal_degrees(alpha: float, balance: str, keep: bool) -> Optional[float]:
    """The certified largest angle under the mesher's diagonal rule (key
    ``upper_single_diagonal``) of a committed certificate for these settings, or ``None``."""
    for c in certificates():
        if (float(c.alpha), c.balance, c.keep) == (float(alpha), balance, bool(keep)):
            return None if c.upper_single_diagonal is None else float(c.upper_single_diagonal)
    return None


def assert_angles_at_most(m, bound: float) -> float:
    """Every angle of ``m`` is <= ``bound`` degrees (within ``ANGLE_TOL_DEG``); returns the
    largest angle.  The message names the worst triangle's vertices."""
    ang = m.angles()
    k = int(np.argmax(ang.max(axis=1)))
    largest = float(ang[k].max())
    assert largest <= bound + ANGLE_TOL_DEG, (
        f"angle {largest!r} deg > certified largest angle {bound!r} deg (tolerance "
        f"{ANGLE_TOL_DEG} deg) in triangle {m.points[m.triangles[k]].tolist()}")
    return largest


class CoverageIndex:
    """The prover's enumeration for one balance mode, with a memo of verdicts."""

    _built: dict = {}

    def __init__(self, mode: str):
        from prover.tri.covers import Coverage
        from prover.pipeline import enumeration

        self.mode = mode
        self.coverage = Coverage(enumeration(mode)[0])
        self.verdicts: dict = {}

    @classmethod
    def of(cls, mode: str) -> "CoverageIndex":
        if mode not in cls._built:
            cls._built[mode] = cls(mode)
        return cls._built[mode]

    def uncovered(self, items) -> list:
        """The covers-format items that no enumerated configuration covers."""
        from prover.tri.covers import parse

        out = []
        for n, item in enumerate(items):
            c = parse(item, n)
            if c not in self.verdicts:
                self.verdicts[c] = self.coverage.covered(c)
            if not self.verdicts[c]:
                out.append(item)
        return out


def assert_configurations_covered(m) -> int:
    """Every background configuration of ``m`` is covered under ``m.balance``; returns
    how many were checked.  A miss is a hole in the proof: the message prints it."""
    import mesher

    items = mesher.configurations(m)
    missing = CoverageIndex.of(m.balance).uncovered(items)
    assert not missing, (
        f"{len(missing)} of {len(items)} configurations are not in the {m.balance} enumeration, "
        f"first: {json.dumps(missing[0])}"
    )
    return len(items)


def assert_angles_at_least(m, bound: float) -> float:
    """Every angle of ``m`` is >= ``bound`` degrees (within ``ANGLE_TOL_DEG``); returns the
    smallest angle.  The message names the worst triangle's vertices."""
    ang = m.angles()
    k = int(np.argmin(ang.min(axis=1)))
    smallest = float(ang[k].min())
    assert smallest >= bound - ANGLE_TOL_DEG, (
        f"angle {smallest!r} deg < certified bound {bound!r} deg (tolerance {ANGLE_TOL_DEG} deg) "
        f"in triangle {m.points[m.triangles[k]].tolist()} (background triangle "
        f"{int(m.triangle_source[k])})"
    )
    return smallest


@dataclass(frozen=True)
class MeshCase:
    """One call of :func:`mesher.mesh`: a domain, ``h_min``, the settings, and optional
    selected points (a tuple of ``(x, y)``; ``None`` refines on the whole zero set)."""

    dom: Domain
    h: float
    alpha: float
    balance: str
    keep: bool
    points: Optional[tuple] = None
    spacing: float = 1.0

    def run(self):
        """The mesh, or ``None`` when the domain has no inside vertex or part."""
        import mesher
        from mesher.core.errors import InvertedError, MeshError

        pts = None if self.points is None else np.array(self.points, dtype=np.float64).reshape(-1, 2)
        try:
            return mesher.mesh(self.dom.f, self.dom.bbox, self.h, alpha=self.alpha, points=pts,
                               balance=self.balance, keep_all_zero=self.keep,
                               point_spacing=self.spacing)
        except InvertedError:
            # the mesher refuses a folded mesh; that may only happen where the prover
            # certifies no positive bound (a cross-check of the certificates)
            assert bound_degrees(self.alpha, self.balance, self.keep) is None, (
                f"inverted triangle at certified settings {self.alpha}, {self.balance}, "
                f"keep_all_zero={self.keep}")
            return None
        except MeshError as exc:
            if "no inside point" in str(exc) or "mesh is empty" in str(exc):
                return None
            raise


def grid_points(h: float, box=BOX, max_size=6):
    """Selected points on the lattice of cell corners and centres (multiples of
    ``h / 2`` from the box's lower-left corner): points on shared sides and corners."""
    n = int(np.floor((box[2] - box[0]) / (h / 2)))
    m = int(np.floor((box[3] - box[1]) / (h / 2)))
    pair = st.tuples(st.integers(0, n), st.integers(0, m)).map(
        lambda ij: (box[0] + ij[0] * (h / 2), box[1] + ij[1] * (h / 2)))
    return st.lists(pair, min_size=1, max_size=max_size).map(tuple)


def point_sets(h: float):
    """``None`` (refine on the zero set) or selected points: random, dyadic or on cell corners."""
    return st.one_of(
        st.none(),
        selected_points().map(lambda p: tuple(map(tuple, p.tolist()))),
        grid_points(h),
    )


#: h_min values for trees refined at selected points only (cheap, so deeper).
point_h_mins = st.sampled_from([2 / 16, 2 / 32, 2 / 64, 2 / 128, 2 / 256, 2 / 24, 0.07])


@st.composite
def mesh_cases(draw, settings_strategy=None):
    """Random domain, tree and settings.  ``settings_strategy`` draws
    ``(alpha, balance, keep)``; by default any alpha from :data:`alphas`."""
    if settings_strategy is None:
        settings_strategy = st.tuples(alphas, balances, st.booleans())
    alpha, bal, keep = draw(settings_strategy)
    dom = draw(domains)
    if draw(st.booleans()):
        h = draw(h_mins)
        return MeshCase(dom, h, alpha, bal, keep, None, draw(st.sampled_from([1.0, 1.0, 3.0, 8.0])))
    h = draw(point_h_mins)
    return MeshCase(dom, h, alpha, bal, keep, draw(point_sets(h)))


# Background edge vectors at a vertex, in leaf sides: sides, diagonals, half sides and
# centre edges, in every direction.
_EDGE_DIRECTIONS = tuple(
    (sx * a, sy * b)
    for a, b in ((1, 0), (0, 1), (1, 1), (0.5, 0), (0, 0.5), (0.5, 0.5))
    for sx in (1, -1) for sy in (1, -1)
    if not ((a == 0 and sx < 0) or (b == 0 and sy < 0))
)


def halfplane(p0, normal, sign=1.0):
    """``sign * normal . (p - p0)``: a straight boundary through ``p0``."""
    (px, py), (nx, ny) = (float(p0[0]), float(p0[1])), (float(normal[0]), float(normal[1]))

    def f(x, y):
        return sign * (nx * (x - px) + ny * (y - py))

    return f


def circle(center, radius, sign=1.0):
    """``sign * (|p - c| - r)``: a disk (``sign = 1``) or its complement (``-1``)."""
    cx, cy, r = float(center[0]), float(center[1]), float(radius)

    def f(x, y):
        return sign * (np.hypot(x - cx, y - cy) - r)

    return f


#: Relative offsets from the warping threshold alpha * |e|: just inside, exactly on it,
#: just outside, and the vertex itself.
_THRESHOLD_OFFSETS = st.one_of(
    st.sampled_from([-1e-3, -1e-6, -1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-6, 1e-3, -1.0]),
    st.floats(-0.05, 0.05, allow_nan=False),
)


@st.composite
def threshold_pieces(draw, h: float, alpha: float, box=BOX):
    """A line or circle passing at distance ~ ``alpha * |e|`` from a grid vertex ``v``
    along a background edge direction ``e``, for a leaf of side ``h * 2**j``."""
    s = h * 2 ** draw(st.integers(0, 3))
    nx = int(np.floor((box[2] - box[0]) / s))
    ny = int(np.floor((box[3] - box[1]) / s))
    i, k = draw(st.integers(0, nx)), draw(st.integers(0, ny))
    off = draw(st.sampled_from([(0, 0), (0, 0), (0.5, 0.5), (0.5, 0), (0, 0.5)]))
    v = (box[0] + (i + off[0]) * s, box[1] + (k + off[1]) * s)
    e = draw(st.sampled_from(_EDGE_DIRECTIONS))
    rho = alpha * (1.0 + draw(_THRESHOLD_OFFSETS))
    p0 = (v[0] + rho * e[0] * s, v[1] + rho * e[1] * s)
    how = draw(st.sampled_from(["across", "angle", "any"]))
    if how == "across":
        th = float(np.arctan2(e[1], e[0]))
    elif how == "angle":
        th = draw(st.sampled_from([0.0, np.pi / 4, np.pi / 2, 3 * np.pi / 4, np.pi / 8]))
    else:
        th = draw(st.floats(0, 2 * np.pi, allow_nan=False))
    n = (float(np.cos(th)), float(np.sin(th)))
    sign = draw(st.sampled_from([1.0, -1.0]))
    if draw(st.booleans()):
        return halfplane(p0, n, sign), f"halfplane({p0}, {n}, {sign})"
    r = draw(coordinate(0.05, 1.5))
    c = (p0[0] + r * n[0], p0[1] + r * n[1])
    return circle(c, r, sign), f"circle({c}, {r}, {sign})"


@st.composite
def threshold_cases(draw, settings_strategy):
    """Domains whose boundary passes near the warping thresholds of grid vertices (one
    piece, or two joined by min or max, which makes corners), with mixed leaf sizes."""
    alpha, bal, keep = draw(settings_strategy)
    h = draw(st.sampled_from([2 / 8, 2 / 16, 2 / 32, 2 / 64]))
    f1, l1 = draw(threshold_pieces(h, alpha))
    join = draw(st.sampled_from([None, None, "union", "intersection"]))
    if join is None:
        f, label = f1, l1
    else:
        f2, l2 = draw(threshold_pieces(h, alpha))
        op = np.minimum if join == "union" else np.maximum
        f = (lambda x, y, f1=f1, f2=f2, op=op: op(f1(x, y), f2(x, y)))
        label = f"{join}({l1}, {l2})"
    dom = Domain(f, BOX, None, False, label)
    kind = draw(st.sampled_from(["boundary", "points", "spacing"]))
    if kind == "boundary":
        return MeshCase(dom, h, alpha, bal, keep)
    if kind == "spacing":
        return MeshCase(dom, h, alpha, bal, keep, None, draw(st.sampled_from([2.0, 4.0, 8.0])))
    return MeshCase(dom, h / draw(st.sampled_from([1, 2, 4])), alpha, bal, keep, draw(point_sets(h)))


def certified_settings():
    """``(alpha, balance, keep)`` of a committed certificate, alpha as a float."""
    return st.sampled_from([(float(c.alpha), c.balance, c.keep) for c in certificates()])


def _everywhere_inside(x, y):
    return np.full(np.shape(x), -1.0)


def piecewise_linear(points, triangles, values):
    """The continuous function linear on every background triangle with these vertex
    values (1 outside the triangulation): each cut point is where the values put it."""
    from matplotlib.tri import LinearTriInterpolator, Triangulation

    interp = LinearTriInterpolator(Triangulation(points[:, 0], points[:, 1], triangles), values)

    def f(x, y):
        return np.ma.filled(interp(np.asarray(x, float), np.asarray(y, float)), 1.0)

    return f


@st.composite
def vertex_value_cases(draw, settings_strategy):
    """A graded tree from selected points and a piecewise-linear cut function whose vertex
    values put cut points at the fraction ``alpha (1 + delta)`` of background edges (just
    inside, on, or just outside the warping threshold), at random fractions, or exactly on
    vertices (values 0)."""
    import mesher

    alpha, bal, keep = draw(settings_strategy)
    h = draw(st.sampled_from([2 / 8, 2 / 16, 2 / 32]))
    pts = draw(st.one_of(grid_points(h, max_size=3),
                         selected_points(max_size=3).map(lambda p: tuple(map(tuple, p.tolist())))))
    probe = mesher.mesh(_everywhere_inside, BOX, h, alpha=alpha, balance=bal,
                        points=np.array(pts, dtype=np.float64).reshape(-1, 2))
    P, T = np.asarray(probe.background_points), np.asarray(probe.background_triangles)
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    deltas = draw(st.lists(_THRESHOLD_OFFSETS.filter(lambda d: d > -1.0), min_size=1, max_size=3))
    # |a| / (|a| + 1) = alpha (1 + delta): a vertex of magnitude r next to one of magnitude 1
    ratios = [alpha * (1 + d) / (1 - alpha * (1 + d)) for d in deltas]
    mags = np.array([1.0] + ratios + [0.0])
    weights = np.array([1.0] + [draw(st.floats(0.2, 2.0)) for _ in ratios] + [draw(st.sampled_from([0.0, 0.05]))])
    mag = mags[rng.choice(mags.size, size=len(P), p=weights / weights.sum())]
    inside = rng.random(len(P)) < draw(st.floats(0.2, 0.8))
    values = np.where(inside, -mag, mag)
    if not (values < 0).any():
        values[0] = -1.0
    label = f"piecewise linear (seed {seed}, alpha {alpha}, deltas {deltas}, points {pts})"
    return MeshCase(Domain(piecewise_linear(P, T, values), BOX, None, False, label), h, alpha, bal, keep, pts)
