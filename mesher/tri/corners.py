"""Exact corners and boundary edge tags.

**Corners.** A domain's corners (a polygon's vertices, or points the caller names with
``corners=``) are cut off by the plain mesher: its boundary vertices are roots of f on
lattice edges, which meet a corner only by chance.  Here each corner is first given the
finest leaves (the quadtree is refined to ``h_min`` at it, then balanced as usual), and
after the mesh is built the nearest boundary vertex is moved exactly onto it.  A move is
kept only if every triangle around the moved vertex keeps every angle at least the
certified bound, decided exactly on the float64 coordinates
(:func:`mesher.tri.verify.failing_triangles`); otherwise the next nearest boundary vertex
(up to :data:`TRIES`) is tried; moves that fold the mesh as a whole (across a gap
thinner than a leaf) are undone.  Corners that no vertex can take are reported
(``mesh.stats["corners_missed"]`` and a :class:`CornerWarning`), never forced.  Moves are
vectorized over corners; corners whose moves would touch a common triangle wait for the
next round.

**Edge tags.** Every boundary edge of the mesh can carry a tag: the polygon edge it lies
on (``edge_<r>_<i>``: ring ``r``, edge ``i`` from vertex ``i`` to ``i + 1``, all 1-based)
and/or a name the caller gives with ``boundary_groups={"name": predicate}``, where
``predicate(x, y)`` is vectorized and true at the midpoints of the edges of that piece
(the first matching name wins over the polygon's tag).  The ``.msh`` writer turns tags
into physical curves beside ``boundary_k``; ``.node`` and ``.vtu`` get a per-vertex
marker.
"""

from __future__ import annotations

import warnings

import numpy as np

from .boundary import boundary_halfedges
from ..core.errors import MeshError
from .optimize import _floor_ok, _stars, _topology, fold_vertices

__all__ = ["check_corners", "snap_corners", "edge_tags", "CornerWarning", "TRIES", "MAX_TAG_SEGMENTS"]

#: Boundary vertices tried per corner, nearest first.
TRIES = 6
#: Polygons with more edges than this get no per-edge tags (the nearest-edge search is
#: brute force); their loops keep ``boundary_k``.
MAX_TAG_SEGMENTS = 5000


class CornerWarning(UserWarning):
    """Some corners could not be kept exactly without losing the certified floor."""


def check_corners(corners, f, box) -> np.ndarray | None:
    """Corners in the user's coordinates, ``(K, 2)`` inside the box, or ``None``.

    ``None`` means the polygon's vertices when ``f`` has polygon rings
    (:class:`mesher.tri.shapes.Shape`), else none; ``()`` turns corners off."""
    if corners is None:
        rings = getattr(f, "rings", ())
        if not rings:
            return None
        C = np.concatenate([np.asarray(r, dtype=np.float64).reshape(-1, 2) for r in rings])
    else:
        try:
            C = np.asarray(corners, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise MeshError(f"corners must be an array of shape (K, 2) ({exc})") from exc
        if C.size == 0:
            return None
        if C.ndim != 2 or C.shape[1] != 2:
            raise MeshError(f"corners must have shape (K, 2), got {C.shape}")
        if not np.isfinite(C).all():
            raise MeshError("corners must be finite")
    xmin, ymin, xmax, ymax = box
    inside = (C[:, 0] >= xmin) & (C[:, 0] <= xmax) & (C[:, 1] >= ymin) & (C[:, 1] <= ymax)
    C = np.unique(C[inside], axis=0)
    return C if C.shape[0] else None


def _near_pairs(corners: np.ndarray, verts: np.ndarray, pts: np.ndarray, cell: float):
    """Pairs (corner, boundary vertex) within the 3 x 3 cells of side ``cell`` around each
    corner, sorted by corner then distance (vectorized: a sort and ragged ranges)."""
    key_v = np.floor(pts[verts] / cell).astype(np.int64)
    kc = np.floor(corners / cell).astype(np.int64)
    lo = np.minimum(key_v.min(axis=0), kc.min(axis=0)) - 1
    span = np.maximum(key_v.max(axis=0), kc.max(axis=0)) - lo + 2
    flat_v = (key_v[:, 0] - lo[0]) * span[1] + (key_v[:, 1] - lo[1])
    order = np.argsort(flat_v, kind="stable")
    sv = flat_v[order]
    ci, vi = [], []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            q = (kc[:, 0] + dx - lo[0]) * span[1] + (kc[:, 1] + dy - lo[1])
            a, b = np.searchsorted(sv, q, "left"), np.searchsorted(sv, q, "right")
            cnt = b - a
            own = np.repeat(np.arange(corners.shape[0]), cnt)
            offs = np.arange(own.size) - np.repeat(np.cumsum(cnt) - cnt, cnt)
            ci.append(own)
            vi.append(verts[order[a[own] + offs]])
    ci, vi = np.concatenate(ci), np.concatenate(vi)
    d = np.hypot(*(pts[vi] - corners[ci]).T)
    o = np.lexsort((vi, d, ci))
    return ci[o], vi[o], d[o]


#: A corner move is kept only if both new boundary edges follow f = 0: ``|f|`` at their
#: midpoints at most this fraction of their length (a chord of a circle of radius R and
#: length L sags L / (8 R); a vertex taken from the wrong side of a corner gives more).
SAG = 0.02


def snap_corners(points: np.ndarray, triangles: np.ndarray, corners: np.ndarray, tan_bound: float,
                 h_min: float, evaluate=None, origin=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Move a boundary vertex exactly onto each corner where the floor allows it.

    ``corners`` are in the output coordinates, ``evaluate`` is f in the user's
    (``points + origin``).  Returns the new points, the vertex of each corner (``-1``
    where none could be moved) and a bool mask of the vertices that are now corners (to
    be kept fixed by later stages)."""
    pts = np.array(points, dtype=np.float64)
    n = pts.shape[0]
    top = _topology(triangles, n)
    bverts = np.flatnonzero(top.boundary & ~top.pinch)
    K = corners.shape[0]
    at = np.full(K, -1, dtype=np.int64)
    fixed = np.zeros(n, dtype=bool)
    if bverts.size == 0:
        return pts, at, fixed
    ci, vi, _ = _near_pairs(corners, bverts, pts, 2.0 * h_min)
    rank = np.arange(ci.size) - np.searchsorted(ci, ci, "left")
    for r in range(TRIES):
        todo = (at[ci] < 0) & (rank == r) & ~fixed[vi]
        c, v = ci[todo], vi[todo]
        if c.size == 0:
            continue
        # corners picking the same vertex, or vertices sharing a triangle: one per round
        for _ in range(8):
            if c.size == 0:
                break
            _, first = np.unique(v, return_index=True)
            c, v = c[first], v[first]
            ts, own = _stars(top, v)
            T = triangles[ts]
            P = pts[T]
            P[T == v[own][:, None]] = corners[c[own]]
            ok = np.ones(c.size, dtype=bool)
            ok[own[~_floor_ok(P, tan_bound)]] = False
            if evaluate is not None:
                ok &= _follows_boundary(pts, corners[c], top.prev[v], top.next[v], evaluate, origin)
            tri_owner = np.full(triangles.shape[0], np.iinfo(np.int64).max)
            np.minimum.at(tri_owner, ts[ok[own]], own[ok[own]])
            clash = np.zeros(c.size, dtype=bool)
            clash[own[ok[own] & (tri_owner[ts] != own)]] = True
            go = ok & ~clash
            pts[v[go]] = corners[c[go]]
            at[c[go]] = v[go]
            fixed[v[go]] = True
            c, v = c[clash], v[clash]
    return _undo_folds(np.asarray(points, dtype=np.float64), pts, triangles, at, fixed)


def _undo_folds(before, pts, triangles, at, fixed):
    """Moves that passed the floor locally can still fold the mesh across a gap thinner
    than a leaf (a spike's two sides pulled across each other): the moved vertices at a
    fold (:func:`mesher.tri.optimize.fold_vertices`) go back, their corners count as
    missed.  Each round undoes at least one move and the unmoved mesh has no fold, so
    this ends."""
    while True:
        bad = fold_vertices(before, pts, triangles)
        if bad.size == 0:
            return pts, at, fixed
        pts[bad] = before[bad]
        at[np.isin(at, bad)] = -1
        fixed[bad] = False


def _follows_boundary(pts, c, prev, nxt, evaluate, origin) -> np.ndarray:
    """Both boundary edges at the moved vertex, ``prev -> c`` and ``c -> next``, sag from
    f = 0 by at most :data:`SAG` of their length."""
    ok = np.ones(c.shape[0], dtype=bool)
    for q in (pts[prev], pts[nxt]):
        mid = 0.5 * (q + c) + np.asarray(origin)
        L = np.hypot(*(q - c).T)
        ok &= np.abs(evaluate(mid[:, 0], mid[:, 1])) <= SAG * L
    return ok


def report_missed(missed: np.ndarray, h_min: float) -> None:
    """One warning naming the corners that could not be kept exactly."""
    if missed.shape[0]:
        shown = ", ".join(f"({x:.6g}, {y:.6g})" for x, y in missed[:5].tolist())
        more = f" and {missed.shape[0] - 5} more" if missed.shape[0] > 5 else ""
        warnings.warn(f"{missed.shape[0]} corner(s) not kept exactly (no nearby boundary vertex can "
                      f"move there keeping the certified angle bound, following the boundary and folding nothing): {shown}{more}; "
                      f"a smaller h_min (now {h_min:g}) may keep them", CornerWarning, stacklevel=4)


def _segments(rings):
    A, B, names = [], [], []
    for r, ring in enumerate(rings):
        V = np.asarray(ring, dtype=np.float64).reshape(-1, 2)
        W = np.roll(V, -1, axis=0)
        keep = np.flatnonzero((V != W).any(axis=1))
        A.append(V[keep])
        B.append(W[keep])
        names += [f"edge_{r + 1}_{i + 1}" for i in keep.tolist()]
    return np.concatenate(A), np.concatenate(B), names


def edge_tags(world: np.ndarray, triangles: np.ndarray, rings=(), groups=None):
    """Tags of the boundary half-edges (:func:`mesher.tri.boundary.boundary_halfedges`
    order): returns ``(halfedges, tag, names)``, ``tag`` 0 for none, else ``k`` for
    ``names[k - 1]``; ``None`` when there is nothing to tag."""
    he = boundary_halfedges(triangles, world.shape[0])
    mid = 0.5 * (world[he[:, 0]] + world[he[:, 1]])
    raw = np.full(he.shape[0], -1, dtype=np.int64)
    all_names: list[str] = []
    seg_count = sum(len(r) for r in rings)
    if rings and seg_count <= MAX_TAG_SEGMENTS:
        A, B, seg_names = _segments(rings)
        E = B - A
        den = (E * E).sum(1)
        best = np.full(he.shape[0], np.inf)
        chunk = max(1, (1 << 22) // max(A.shape[0], 1))
        for lo in range(0, he.shape[0], chunk):
            m = mid[lo:lo + chunk]
            w = m[:, None, :] - A[None]
            t = np.clip((w * E[None]).sum(2) / den[None], 0.0, 1.0)
            d = w - t[..., None] * E[None]
            d2 = (d * d).sum(2)
            k = np.argmin(d2, axis=1)
            raw[lo:lo + chunk] = k
            best[lo:lo + chunk] = d2[np.arange(k.size), k]
        all_names = seg_names
    claimed = np.zeros(he.shape[0], dtype=bool)
    for name, pred in (groups or {}).items():
        if not isinstance(name, str) or not name or '"' in name:
            raise MeshError(f"boundary group names must be non-empty strings without quotes, not {name!r}")
        if not callable(pred):
            raise MeshError(f"boundary group {name!r}: needs a predicate(x, y), got {type(pred).__name__}")
        try:
            with np.errstate(all="ignore"):
                hit = np.asarray(pred(mid[:, 0].copy(), mid[:, 1].copy()), dtype=bool)
        except Exception as exc:  # the caller's predicate failed on arrays
            raise MeshError(f"boundary group {name!r}: predicate(x, y) failed on arrays ({exc})") from exc
        if hit.shape != (he.shape[0],):
            raise MeshError(f"boundary group {name!r}: predicate(x, y) must return one bool per point")
        hit &= ~claimed
        raw[hit] = len(all_names)
        claimed |= hit
        all_names.append(name)
    if not all_names:
        return None
    used = np.unique(raw[raw >= 0])
    names = [all_names[k] for k in used.tolist()]
    tag = np.zeros(he.shape[0], dtype=np.int64)
    tag[raw >= 0] = np.searchsorted(used, raw[raw >= 0]) + 1
    return he, tag, tuple(names)
