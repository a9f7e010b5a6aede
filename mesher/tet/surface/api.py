"""The public entry point :func:`mesh_surface_graded`: tetrahedra graded on the surface
itself (``docs/tet-surface-model.md``, violation variants A, B, C; ``docs/tet-surface-mesher.md``).

One call per stage::

    s    = check_surface_settings(...)        # all validation
    tree = build_octree(...)                  # 1. octree: surface, points, size, balance
    F    = fill(tree)                         # 2. templates (integer points, vertex ids)
    f at the fill's vertices only             # 3. values, cut points on every mesh edge
    warp                                      # 4. along any incident mesh edge, alpha per class
    stencils                                  # 5. the table on every template, longest-parity rule
    compact, verify                           # 6. checked exactly on the floats

A dihedral bound is certified under the transition clamp rule only (``transition_clamp``
with a committed certificate of ``certificates/tet/surface/`` for the exact settings,
:func:`mesher.tet.bounds.certified_surface_bounds`): ``stats["dihedral_bounds"]`` is then
the certificate's ``(min, max)``, checked exactly on the returned floats. Otherwise it is
``(0, None)`` (positive orientation only) and the measured angles are in ``mesh.quality()``.
"""

from __future__ import annotations

import numbers
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ...core.checks import real as _real
from ...core.errors import InvertedError, MeshError
from ...core.warping import Warp, apply_nearest
from ..api import check_box
from ..cuts import Clipped3, CutFunction3, find_roots
from ..bounds import certified_surface_bounds
from ..mesh import POINT_CUT, POINT_LATTICE, POINT_WARPED, TetMesh
from ..verify import failing_tetrahedra
from .fill import BOUNDARY, BOUNDARY_BISECTED, KINDS, SPLITS, fill
from .refine import TRANSITION, bad_transitions, split_bigger
from .accuracy import boundary_accuracy
from .snap import snap_back
from .twarp import warp_transitions
from .octree import GridField, build_octree, size_rule3
from .edgerule import EdgeRule, relations, warp_and_clamp_distances
from .stencils import FACE_RULES, apply_surface_stencils

__all__ = ["mesh_surface_graded", "check_surface_settings", "SurfaceSettings", "DEFAULT_ALPHA",
           "WARP_RULES", "shortest_incident", "shortest_incident2", "EdgeRule",
           "EDGE_CLASSES", "edge_classes"]

#: Edge direction classes (``docs/tet-surface-model.md``, section 2).
EDGE_CLASSES = ("axis", "face", "body")
#: Default ``(alpha_axis, alpha_face, alpha_body)``: the uniform mesher's long and short
#: edge parameters on the axis and body classes, the face class between them.  Not a
#: certified choice (no bound is certified for this variant).
DEFAULT_ALPHA = (0.24999, 0.3, 0.41189)
DEFAULT_MAX_LEAVES = 4_000_000
#: Violation and warp variants (``docs/tet-surface-model.md``, section 3: A, B, C).
WARP_RULES = ("own", "shortest", "clamped")


@dataclass(frozen=True, eq=False)
class SurfaceSettings:
    box: tuple
    h_min: float
    alpha: tuple
    balance: str
    points: object
    rule: object
    sample_depth: int
    max_leaves: int
    depth: int
    origin: tuple          # the root's low corner (world)
    face_rule: str = "longest-parity"
    warp_rule: str = "own"
    edge_rule: object = None
    beta: object = None
    tclamp: object = None
    split: str = "x"


def check_surface_settings(bbox, h_min, *, alpha=DEFAULT_ALPHA, balance="edge", points=None,
                           h_max=None, size=None, sample_depth=4,
                           max_leaves=DEFAULT_MAX_LEAVES, face_rule="longest-parity",
                           warp_rule="own", edge_rule=None, transition_beta=None,
                           transition_clamp=None, split="x") -> SurfaceSettings:
    """Every parameter of :func:`mesh_surface_graded` but ``f``, checked."""
    box, side = check_box(bbox)
    h = _real("h_min", h_min)
    if h <= 0 or h > side.max():
        raise MeshError(f"h_min must satisfy 0 < h_min <= the box's largest side, got {h_min!r}")
    try:
        a = tuple(_real("alpha", v) for v in alpha)
    except TypeError:
        raise MeshError(f"alpha must be three numbers (axis, face, body), got {alpha!r}") from None
    if len(a) != 3 or not all(0.0 < v < 0.5 for v in a):
        raise MeshError(f"alpha must be three numbers in (0, 1/2) (axis, face, body), got {alpha!r}")
    if balance not in ("edge", "corner"):
        raise MeshError(f"balance must be 'edge' or 'corner' (face balance lets a leaf edge carry "
                        f"more than its midpoint, which the templates do not cover), not {balance!r}")
    P = None
    if points is not None:
        try:
            P = np.asarray(points, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise MeshError(f"points must be an array of shape (P, 3) ({exc})") from exc
        if P.ndim != 2 or P.shape[1] != 3:
            raise MeshError(f"points must have shape (P, 3), got {P.shape}")
        if not np.isfinite(P).all():
            raise MeshError("points must be finite")
        lo, hi = np.array(box[:3]), np.array(box[3:])
        if ((P < lo) | (P > hi)).any():
            raise MeshError("points must lie in the box")
    for name, v, lo_, hi_ in (("sample_depth", sample_depth, 0, 7), ("max_leaves", max_leaves, 1, None)):
        if isinstance(v, bool) or not isinstance(v, numbers.Integral) or v < lo_ or (hi_ is not None and v > hi_):
            raise MeshError(f"{name} must be an integer >= {lo_}{f' and <= {hi_}' if hi_ else ''}, not {v!r}")
    if face_rule not in FACE_RULES:
        raise MeshError(f"face_rule must be one of {', '.join(FACE_RULES)}, not {face_rule!r}")
    if warp_rule not in WARP_RULES:
        raise MeshError(f"warp_rule must be one of {', '.join(WARP_RULES)}, not {warp_rule!r}")
    er = None if edge_rule is None else EdgeRule.checked(edge_rule)
    beta, tclamp = (_triple_or_none(name, v) for name, v in
                    (("transition_beta", transition_beta), ("transition_clamp", transition_clamp)))
    if tclamp is not None and (er is not None or warp_rule != "own"):
        raise MeshError("transition_clamp uses the uniform warping (warp_rule='own', no edge_rule)")
    if split not in SPLITS:
        raise MeshError(f"split must be one of {', '.join(SPLITS)}, not {split!r}")
    if split != "x" and er is not None:
        raise MeshError("split='centred' has edges outside the three classes, which edge_rule "
                        "does not cover: use alpha, warp_rule and transition_beta/transition_clamp")
    rule = size_rule3(h, h_max, size, box)
    # root: the box plus one finest cube on every side, side h_min * 2**depth
    need = float(side.max()) + 2 * h
    depth = max(1, int(np.ceil(np.log2(need / h) - 1e-12)))
    origin = tuple(float(v) - h for v in box[:3])
    return SurfaceSettings(box, h, a, balance, P, rule, int(sample_depth), int(max_leaves), depth, origin,
                           face_rule, warp_rule, er, beta, tclamp, split)


def _triple_or_none(name, v):
    if v is None:
        return None
    try:
        t = tuple(_real(name, x) for x in v)
    except TypeError:
        raise MeshError(f"{name} must be three numbers (axis, face, body), got {v!r}") from None
    if len(t) != 3 or not all(0.0 <= x < 0.5 for x in t):
        raise MeshError(f"{name} must be three numbers in [0, 1/2) (axis, face, body), got {v!r}")
    return t


def edge_classes(d: np.ndarray) -> np.ndarray:
    """Class index (0 axis, 1 face diagonal, 2 body diagonal, 3 any other direction: the
    ``centred`` fill's big-centre-to-quarter-centre edges) of non-zero integer edge
    vectors (n, 3)."""
    a = np.abs(d)
    nz = (a > 0).sum(axis=1)
    m = a.max(axis=1)
    if not (nz >= 1).all():
        raise RuntimeError("internal error: a zero mesh edge")
    pure = ((a == 0) | (a == m[:, None])).all(axis=1)
    return np.where(pure, nz - 1, 3)


def per_class(v) -> np.ndarray:
    """A per-class parameter (axis, face, body) extended to class 3 with the body's value
    (as the prover's screen does when no fourth value is given)."""
    v = np.asarray(v, dtype=np.float64)
    return np.r_[v, v[2]]


def _cut_edges(tets: np.ndarray, sign: np.ndarray) -> np.ndarray:
    """The mesh edges whose ends have strictly opposite signs, (E, 2) with ``u < v``,
    sorted (sorting, not hashing: much faster on int64 keys)."""
    V = np.int64(sign.size)
    pairs = tets[:, [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]].reshape(-1, 2)
    pairs = pairs[sign[pairs[:, 0]].astype(np.int64) * sign[pairs[:, 1]] < 0]
    keys = np.sort(pairs.min(axis=1) * V + pairs.max(axis=1))
    if keys.size:
        keys = keys[np.r_[True, keys[1:] != keys[:-1]]]
    return np.stack([keys // V, keys % V], axis=1)


def _lex_rank(d: np.ndarray) -> np.ndarray:
    """Rank of integer rows in lexicographic order (equal rows equal rank)."""
    if d.shape[0] == 0:
        return np.empty(0, dtype=np.int64)
    order = np.lexsort(d.T[::-1])
    ds = d[order]
    new = np.r_[True, (ds[1:] != ds[:-1]).any(axis=1)]
    rank = np.empty(d.shape[0], dtype=np.int64)
    rank[order] = np.cumsum(new) - 1
    return rank


def shortest_incident(tets: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """``r[v, k]``: the length (lattice units) of the shortest class-``k`` mesh edge at each
    vertex (``inf`` where it has none)."""
    V = grid.shape[0]
    r = np.full((V, 4), np.inf)          # class 3 (other directions): no local scale
    for i, j in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)):
        a, b = tets[:, i], tets[:, j]
        d = grid[b] - grid[a]
        k = edge_classes(d)
        L = np.sqrt((d * d).sum(axis=1).astype(np.float64))
        L[k == 3] = np.inf
        np.minimum.at(r, (a, k), L)
        np.minimum.at(r, (b, k), L)
    return r


def shortest_incident2(tets: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """As :func:`shortest_incident`, squared and exact: ``r2[v, k]`` the least squared
    integer length of a class-``k`` mesh edge at each vertex (int64 max where none)."""
    V = grid.shape[0]
    r2 = np.full((V, 3), np.iinfo(np.int64).max, dtype=np.int64)
    for i, j in ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)):
        a, b = tets[:, i], tets[:, j]
        d = (grid[b] - grid[a]).astype(np.int64)
        k = edge_classes(d)
        L2 = (d * d).sum(axis=1)
        np.minimum.at(r2, (a, k), L2)
        np.minimum.at(r2, (b, k), L2)
    return r2


def _snap_settings(snap, snap_bounds, tclamp, cert):
    """``(mode, lo, hi)``: the snap-back after the transition clamp, checked. ``mode`` is
    None (off), ``"all"`` or ``"cuts"``; the bounds are the certificate's, or tighter ones
    the caller gives, or the caller's when no certificate covers the settings."""
    if isinstance(snap, (bool, np.bool_)):
        snap = bool(snap)
    elif not (snap is None or (isinstance(snap, str) and snap == "cuts")):
        raise MeshError(f"snap must be None, True, 'cuts' or False, not {snap!r}")
    bounds = None
    if snap_bounds is not None:
        try:
            lo, hi = (float(x) for x in snap_bounds)
        except (TypeError, ValueError):
            raise MeshError(f"snap_bounds must be (min_deg, max_deg), got {snap_bounds!r}") from None
        if not 0 <= lo <= 90 <= hi <= 180:
            raise MeshError(f"snap_bounds must satisfy 0 <= min_deg <= 90 <= max_deg <= 180, got {snap_bounds!r}")
        bounds = (Fraction(str(lo)), Fraction(str(hi)))
    if snap is False:
        if bounds is not None:
            raise MeshError("snap_bounds applies to the snap-back, which snap=False turns off")
        return None, None, None
    if tclamp is None:
        if snap is not None or bounds is not None:
            raise MeshError("the snap-back (snap, snap_bounds) needs transition_clamp")
        return None, None, None
    if cert is not None:
        if bounds is not None and (bounds[0] < cert.lo or bounds[1] > cert.hi):
            raise MeshError(f"snap_bounds {snap_bounds!r} are looser than the certified "
                            f"[{float(cert.lo)}, {float(cert.hi)}] deg of {cert.source}: a snapped mesh "
                            f"stays inside the certificate's bounds (omit snap_bounds to use them)")
        lo, hi = bounds if bounds is not None else (cert.lo, cert.hi)
    elif bounds is None:
        if snap is None:
            return None, None, None
        raise MeshError("no certificate covers these transition_clamp settings: the snap-back needs "
                        "snap_bounds=(min_deg, max_deg) to check its moves against")
    else:
        lo, hi = bounds
    return ("cuts" if snap == "cuts" else "all"), lo, hi


def _stencilled(F, sign_after, sign_before) -> dict:
    """Template tetrahedra the surface reaches (a cut edge or a 0 vertex), per kind and
    fill level: ``{"kind/level": count}``."""
    sb = sign_before[F.tets]
    sa = sign_after[F.tets]
    hit = ((sb < 0).any(axis=1) & (sb > 0).any(axis=1)) | (sa == 0).any(axis=1)
    names = KINDS
    c = np.bincount(F.kind[hit].astype(np.int64) * 64 + F.level[hit], minlength=64 * 8)
    u = np.flatnonzero(c)
    c = c[u]
    return {f"{names[k // 64]}/{k % 64}": int(n) for k, n in zip(u.tolist(), c.tolist())}


def mesh_surface_graded(f, bbox, h_min, *, alpha=DEFAULT_ALPHA, balance="edge", points=None,
                        h_max=None, size=None, sample_depth=4,
                        max_leaves=DEFAULT_MAX_LEAVES, face_rule="longest-parity",
                        warp_rule="own", edge_rule=None, transition_beta=None,
                        transition_clamp=None, split="x", snap=None, snap_bounds=None) -> TetMesh:
    """Tetrahedral mesh of ``{f < 0}`` in ``bbox`` on an octree graded on the surface.

    Parameters
    ----------
    f : callable
        ``f(x, y, z)`` vectorized; inside is ``f < 0`` (outside the box ``max(f, distance)``).
    bbox : (x0, y0, z0, x1, y1, z1)
    h_min : float
        Side of the smallest leaves.
    alpha : (alpha_axis, alpha_face, alpha_body)
        Warping parameters of the three edge direction classes, each in ``(0, 1/2)``, as a
        fraction of the edge's own length.
    balance : {"edge", "corner"}
        2:1 balance between leaves sharing a face or an edge segment, or any point too.
    points : array (P, 3), optional
        Selected points: every leaf containing one is refined to ``h_min``.
    h_max, size :
        Size control as in 2D: a leaf meeting the domain is split while its side exceeds
        ``clamp(min of size at its 27 samples, h_min, h_max)``; with ``size`` the surface
        itself is refined only to that size (the grading on the surface); without it the
        surface is refined to ``h_min``.
    sample_depth : int
        Level of the uniform grid the surface is first detected on (0..7).
    max_leaves : int
        Refuse requests whose octree would have more leaves.
    face_rule : {"longest-parity", "longest-lexmax", "longest-lex"}
        The face diagonal rule (model section 5; the default is the model's).
    warp_rule : {"own", "shortest", "clamped"}
        The model's violation variants A, B, C (section 3): a cut point on ``e`` violates
        its end ``v`` within ``alpha_k |e|`` (own), within ``alpha_k min(|e|, r_k(v))``
        (shortest; ``r_k(v)`` the shortest class-``k`` mesh edge at ``v``), or within
        ``alpha_k |e|`` with the warp clamped to ``alpha_k min(|e|, r_k(v))`` (clamped: the
        vertex may stop short of the surface; it gets the value 0 either way).
    edge_rule : EdgeRule, dict or 15 numbers, optional
        The general edge rule (model section 8; overrides ``alpha`` and ``warp_rule``):
        violation test and warp distance per class and per relation of the edge to the
        vertex (own shortest edge or a bigger neighbour's), and a clamp moving every
        surviving cut point into ``t in [clamp, 1 - clamp]`` of its edge (the boundary
        then lies off the surface by up to ``stats["deviation"]`` of an edge's length).
    transition_beta : (beta_axis, beta_face, beta_body), optional
        The transition refinement rule (model section 9): while a transition template
        (bisected, quadrisected, half pyramid) has a 0 vertex or a surviving cut point at
        ``t < beta_k`` from an end of one of its edges, the biggest leaves touching it are
        split and the mesh rebuilt (``stats["refinement_rounds"]``).
    transition_clamp : (beta_axis, beta_face, beta_body), optional
        The transition clamp rule (model section 10): a *transition vertex* (a vertex of
        a bisected, quadrisected or half-pyramid template) is never warped, ``f = 0``
        there counts as outside, and a surviving cut point is moved to ``t >= beta_k``
        from each transition end of its edge; the other vertices warp as in the uniform
        model (``alpha``, ``warp_rule="own"``). The boundary lies off the surface only
        near transition vertices, by at most ``beta_k`` of the edge.
    snap : None, True, "cuts" or False
        The snap-back after ``transition_clamp`` (``snap.py``, ``twarp.py``): first each
        transition vertex whose nearest surviving cut point lies at ``t < alpha_k`` from it
        (the uniform warp test) warps onto it (its sign becomes 0, its templates are
        stencilled again), then each cut point still clamped moves back towards its true
        cut point by the largest passing fraction; a move is kept only where every output
        tetrahedron it changes stays positively oriented with its dihedral angles inside
        the bounds, decided exactly on the floats. Verified on the returned floats, outside
        the certificate's model (``stats["snap"]``, ``["transition_warps"]``,
        ``["transition_warps_rejected"]``, ``["snapped"]``).
        ``None`` (default): on when a certificate covers the settings (its bounds), off
        otherwise; ``True``: on (without a certificate ``snap_bounds`` is needed);
        ``"cuts"``: the cut points only; ``False``: off (the certificate's own model).
    snap_bounds : (min_deg, max_deg), optional
        The bounds the snap-back checks its moves against: at most as loose as the
        certificate's when one covers the settings (looser ones are refused), required
        without one. The boundary's accuracy is in ``stats["boundary_off_surface"]``
        (fraction of boundary vertices off the surface) and ``stats["boundary_deviation"]``
        (max and median, over the off ones, of the distance along its edge to the true cut
        point, in ``h_min`` and as a fraction of the edge).
    split : {"x", "centred"}
        The transition fill of a split face (model section 2a): Labelle & Shewchuk's
        quadrisected and half-pyramid templates, or the ``centred`` fill (each quarter's
        centre a vertex; its templates count as transition templates above, and its
        edges from a big leaf's centre to a quarter centre take the body's parameters).

    Returns
    -------
    TetMesh
        Positively oriented tetrahedra (checked exactly on the returned floats);
        ``stats["dihedral_bounds"]``: the certificate's ``(min, max)`` degrees under a
        certified transition clamp (``stats["certified"]``, ``stats["certificate"]``), else
        ``(0.0, None)``; ``alpha_long``/``alpha_short`` hold ``alpha_axis``/``alpha_body``,
        ``stats["alpha"]`` all three; ``stats["template_kind"]``, ``["template_level"]`` per
        row of ``background`` and ``stats["diagnostics"]`` (cut edges of the fill's vertices,
        their parameters, each vertex's warp edge or -1, the signs before warping).

    Raises
    ------
    MeshError
        Bad input, a domain missing the box, an empty mesh, a request over budget;
        :class:`InvertedError` when warping folds a tetrahedron (``err.mesh`` holds the
        refused mesh and ``err.failing`` the indices of its bad tetrahedra, for diagnosis).
    """
    t0 = time.perf_counter()
    s = check_surface_settings(bbox, h_min, alpha=alpha, balance=balance, points=points, h_max=h_max,
                               size=size, sample_depth=sample_depth, max_leaves=max_leaves,
                               face_rule=face_rule, warp_rule=warp_rule, edge_rule=edge_rule,
                               transition_beta=transition_beta, transition_clamp=transition_clamp,
                               split=split)
    cert = None
    if s.tclamp is not None and s.beta is None and s.face_rule == "longest-parity":
        cert = certified_surface_bounds(s.alpha[0], s.alpha[2], tuple(s.tclamp), s.balance, s.split)
    snap_mode, snap_lo, snap_hi = _snap_settings(snap, snap_bounds, s.tclamp, cert)
    user_f = CutFunction3(f)
    evaluate = Clipped3(user_f, s.box)
    unit = s.h_min / 2.0
    pu = None if s.points is None else (s.points - np.array(s.origin)) / unit
    field = GridField(evaluate, s.origin, unit, s.depth)
    tree = build_octree(field, s.origin, unit, s.depth, balance_mode=s.balance, rule=s.rule,
                        points_units=pu, surface=True, sample_depth=s.sample_depth,
                        max_leaves=s.max_leaves, border=True)
    evals_tree = user_f.evaluations
    t1 = time.perf_counter()
    rounds = 0
    while True:
        F = fill(tree, s.split)
        t2 = time.perf_counter()
        grid, tets = F.grid, F.tets
        V = grid.shape[0]
        world = np.asarray(s.origin) + unit * grid.astype(np.float64)
        values = field.at(grid)
        if not (values < 0).any():
            raise MeshError("no inside point found: f >= 0 at every mesh vertex (the domain misses the box "
                            "or is smaller than the octree resolves)")
        evals_values = user_f.evaluations
        sign = np.sign(values).astype(np.int8)
        trans_v = None
        if s.tclamp is not None:          # section 10: transition vertices never 0
            trans_v = np.zeros(V, dtype=bool)
            trans_v[tets[np.isin(F.kind, TRANSITION)].ravel()] = True
            sign[(sign == 0) & trans_v] = 1
        edges = _cut_edges(tets, sign)
        u, v = edges[:, 0], edges[:, 1]
        step = (grid[v] - grid[u]).astype(np.float64)
        if trans_v is None:
            t = find_roots(evaluate, world[u], world[v], values[u], values[v], direction=step * unit)
        else:                         # f = 0 at a (transition) end counted +: the root is that end
            t = np.where(values[u] == 0, 0.0, 1.0)
            both = (values[u] != 0) & (values[v] != 0)
            t[both] = find_roots(evaluate, world[u][both], world[v][both], values[u][both], values[v][both],
                                 direction=(step * unit)[both])
        cls = edge_classes(grid[v] - grid[u])
        lengths = np.sqrt((step * step).sum(axis=1))               # lattice lengths (units h_min / 2)
        a = per_class(s.alpha)[cls]
        cut_points = world[u] + step * (unit * t)[:, None]
        t3 = time.perf_counter()
        # warping: along any incident mesh edge, nearest violating cut point, ties by the
        # lexicographically least direction w - v
        er = s.edge_rule
        if er is not None:               # section 8: test and warp per class and relation
            r2 = shortest_incident2(tets, grid)
            l2 = ((grid[v] - grid[u]).astype(np.int64) ** 2).sum(axis=1)
            test_u, warp_u = warp_and_clamp_distances(er, cls, relations(l2, r2[u, cls]))
            test_v, warp_v = warp_and_clamp_distances(er, cls, relations(l2, r2[v, cls]))
            cu, cv = t < test_u, (1.0 - t) < test_v
            reach_u = np.minimum(test_u, warp_u) * lengths
            reach_v = np.minimum(test_v, warp_v) * lengths
        else:
            reach_u = reach_v = a * lengths                               # A: alpha_k |e|
            if s.warp_rule != "own":
                r = shortest_incident(tets, grid)
                reach_u = a * np.minimum(lengths, r[u, cls])                # B: alpha_k min(|e|, r_k)
                reach_v = a * np.minimum(lengths, r[v, cls])
            if s.warp_rule == "shortest":
                cu, cv = t * lengths < reach_u, (1.0 - t) * lengths < reach_v
            else:
                cu, cv = t < a, (1.0 - t) < a
                if trans_v is not None:           # transition vertices never warp
                    cu &= ~trans_v[u]
                    cv &= ~trans_v[v]
        idx = np.arange(edges.shape[0], dtype=np.int64)
        vert = np.concatenate([u[cu], v[cv]])
        other = np.concatenate([v[cu], u[cv]])
        dist = np.concatenate([(t * lengths)[cu], ((1.0 - t) * lengths)[cv]])
        eidx = np.concatenate([idx[cu], idx[cv]])
        tie = _lex_rank(grid[other] - grid[vert])
        w = apply_nearest(world, sign, u, v, cut_points, vert, dist, eidx, tie)
        if s.warp_rule == "clamped" or er is not None:     # C: move at most alpha_k min(|e|, r_k(v)) towards the cut point
            wv = np.flatnonzero(w.warped)
            e = w.target[wv]
            at_u = edges[e, 0] == wv
            full = np.where(at_u, t[e], 1.0 - t[e]) * lengths[e]
            cap = np.where(at_u, reach_u[e], reach_v[e])
            short = full > cap
            if short.any():
                vs, es = wv[short], e[short]
                far = np.where(at_u[short], edges[es, 1], edges[es, 0])
                frac = cap[short] / lengths[es]
                w.points[vs] = world[vs] + (grid[far] - grid[vs]).astype(np.float64) * (unit * frac)[:, None]
        if s.beta is None:
            break
        bad = bad_transitions(F.kind, tets, w.sign, edges, t, w.kept, cls, s.beta)
        if not bad.any():
            break
        rounds += 1
        tree = split_bigger(tree, grid, tets, bad, evaluate=field, rule=s.rule, max_leaves=s.max_leaves)
    out_cuts = cut_points
    if er is not None and max(er.clamp) > 0:     # surviving cut points into [clamp, 1 - clamp]
        beta = per_class(er.clamp)[cls]
        tc = np.clip(t, beta, 1.0 - beta)
        out_cuts = world[u] + step * (unit * tc)[:, None]
    if trans_v is not None:          # surviving cut points >= beta_k from a transition end
        bk = per_class(s.tclamp)[cls]
        tc = np.clip(t, np.where(trans_v[u], bk, 0.0), np.where(trans_v[v], 1.0 - bk, 1.0))
        out_cuts = world[u] + step * (unit * tc)[:, None]
    twarps = trejected = 0
    t3b = time.perf_counter()
    if snap_mode == "all":           # verified warps of transition vertices
        ends = np.concatenate([grid[v] - grid[u], grid[u] - grid[v]])
        tie = _lex_rank(ends).reshape(2, -1).T
        P2, S2, K2, tw, tt, trejected = warp_transitions(
            tets, grid, w.points, w.sign, trans_v, edges, t, lengths, w.kept, cut_points, out_cuts,
            per_class(s.alpha)[cls], tie, snap_lo, snap_hi, s.face_rule)
        twarps = int(tw.sum())
        w = Warp(P2, S2, w.warped | tw, np.where(tw, tt, w.target), K2)
    t4 = time.perf_counter()
    border = (F.kind == BOUNDARY) | (F.kind == BOUNDARY_BISECTED)
    if (w.sign[tets[border]] < 0).any():
        raise RuntimeError("internal error: a template on the root's boundary has an inside vertex")
    kept = np.flatnonzero(w.kept)
    keys = edges[kept, 0] * np.int64(V) + edges[kept, 1]
    cut_ids = V + np.arange(kept.size, dtype=np.int64)
    live = np.flatnonzero((w.sign[tets] < 0).any(axis=1))     # the others output nothing
    out, source = apply_surface_stencils(tets[live], w.sign, grid, keys, cut_ids, s.face_rule)
    source = live[source]
    if out.shape[0] == 0:
        raise MeshError("the mesh is empty: no template tetrahedron has an inside part")
    used = np.zeros(V + kept.size, dtype=bool)
    used[out.ravel()] = True
    new_id = np.cumsum(used) - 1
    ids = np.flatnonzero(used)
    lat_ids = ids[ids < V]
    cut_sel = ids[ids >= V] - V
    pts = np.concatenate([w.points[lat_ids], out_cuts[kept[cut_sel]]])
    kind = np.concatenate([np.where(w.warped[lat_ids], POINT_WARPED, POINT_LATTICE).astype(np.int8),
                           np.full(cut_sel.size, POINT_CUT, dtype=np.int8)])
    psource = np.concatenate([lat_ids, kept[cut_sel]])
    T = new_id[out]
    t4b = time.perf_counter()
    snapped = 0
    if snap_mode is not None:        # clamped cut points back towards their true positions
        ce = kept[cut_sel]
        clamped = np.flatnonzero(np.abs(tc[ce] - t[ce]) > 0)
        if clamped.size:
            pts, moved = snap_back(pts, T, lat_ids.size + clamped, cut_points[ce[clamped]],
                                   snap_lo, snap_hi)
            snapped = int(moved.sum())
    accuracy = boundary_accuracy(pts, lat_ids.size, (w.sign[lat_ids] == 0).sum(), cut_points[kept[cut_sel]],
                                 lengths[kept[cut_sel]], unit, s.h_min)
    t5 = time.perf_counter()
    lo, hi = (None, None) if cert is None else (cert.lo, cert.hi)
    bad = failing_tetrahedra(pts, T, lo, hi)
    t6 = time.perf_counter()
    lev = tree.fill_level
    stats = dict(
        octree_leaves={int(l): int((lev == l).sum()) for l in np.unique(lev)},
        template_tetrahedra={k: int((F.kind == i).sum()) for i, k in enumerate(
            ("bcc", "bisected", "quadrisected", "half-pyramid", "boundary", "boundary-bisected"))},
        vertices=int(V), cut_edges=int(edges.shape[0]), warped=int(w.warped.sum()),
        evaluations=user_f.evaluations, evaluations_octree=evals_tree,
        evaluations_values=evals_values, evaluations_roots=user_f.evaluations - evals_values,
        output_by_level={int(l): int(c) for l, c in enumerate(np.bincount(F.level[source])) if c},
        stencilled=_stencilled(F, w.sign, sign),
        dihedral_bounds=(0.0, None) if cert is None else (float(cert.lo), float(cert.hi)),
        certified=cert is not None, certificate=None if cert is None else cert.source, graded="surface", alpha=dict(zip(EDGE_CLASSES, s.alpha)),
        balance=s.balance, depth=s.depth, face_rule=s.face_rule, warp_rule=s.warp_rule,
        edge_rule=er, split=s.split, transition_beta=s.beta, transition_clamp=s.tclamp,
        snap=snap_mode, snapped=snapped, transition_warps=twarps,
        transition_warps_rejected=trejected, **accuracy, refinement_rounds=rounds, deviation=0.0 if er is None else er.deviation(), template_kind=F.kind, template_level=F.level,
        seconds={"octree": t1 - t0, "fill": t2 - t1, "cuts": t3 - t2, "warp": t3b - t3,
                 "stencils": t4b - t4, "snap": (t4 - t3b) + (t5 - t4b), "verify": t6 - t5},
        diagnostics=dict(cut_edges=edges, t=t, warp_target=w.target, sign=sign))
    m = TetMesh(points=pts, tetrahedra=T, point_kind=kind, point_source=psource, tet_source=source,
                   grid=grid, background=tets, lattice_origin=s.origin, bbox=s.box, h=s.h_min,
                   alpha_long=s.alpha[0], alpha_short=s.alpha[2], all_zero="drop", stats=stats)
    if bad.size and cert is not None:
        err = InvertedError(f"internal error: {bad.size} output tetrahedra outside the certified bounds "
                            f"[{float(cert.lo)}, {float(cert.hi)}] deg of {cert.source} (checked exactly on "
                            f"the returned floats); please report it with the input")
        err.mesh, err.failing = m, bad
        raise err
    if bad.size:
        err = InvertedError(f"{bad.size} output tetrahedra inverted or flat at alpha={s.alpha}, balance "
                            f"{s.balance}: no dihedral bound is certified for the surface-graded variant")
        err.mesh, err.failing = m, bad          # the refused mesh, for diagnosis only
        raise err
    return m
