"""The public entry points :func:`mesh` and :func:`mesh_image`."""

from __future__ import annotations

import numbers
import time

import numpy as np

from .cuts import CutFunction, crossing_edges, find_roots, signs
from .errors import BudgetError, InvertedError, MeshError
from .fill import fill
from .mesh import POINT_CUT, POINT_GRID, POINT_WARPED, Mesh
from .quadtree import Quadtree, root_depth, split_from_function, split_from_points
from .sizing import refine_and_balance, size_rule
from .stencils import apply_stencils
from .warp import warp

__all__ = ["mesh", "mesh_image", "DEFAULT_ALPHA", "DEFAULT_MAX_LEAVES"]

#: The paper's warping parameter.
DEFAULT_ALPHA = 0.309017
#: Default leaf budget: about 1 KB of working memory per leaf.
DEFAULT_MAX_LEAVES = 4_000_000


def _real(name, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise MeshError(f"{name} must be a real number, not {value!r}")
    v = float(value)
    if not np.isfinite(v):
        raise MeshError(f"{name} must be finite, not {value!r}")
    return v


def check_alpha(alpha) -> float:
    """``alpha`` as a float in ``(0, 1/2)`` or :class:`MeshError`."""
    a = _real("alpha", alpha)
    if not 0.0 < a < 0.5:
        raise MeshError(f"alpha must satisfy 0 < alpha < 1/2, got {alpha!r}")
    return a


def _check_bbox(bbox) -> tuple[float, float, float, float]:
    try:
        vals = [v for v in bbox]
    except TypeError:
        raise MeshError(f"bbox must be (xmin, ymin, xmax, ymax), got {bbox!r}") from None
    if len(vals) != 4:
        raise MeshError(f"bbox must have 4 numbers (xmin, ymin, xmax, ymax), got {len(vals)}")
    xmin, ymin, xmax, ymax = (_real("bbox", v) for v in vals)
    if not (xmax > xmin and ymax > ymin):
        raise MeshError(f"bbox {tuple(vals)} is empty or degenerate: need xmax > xmin and ymax > ymin")
    return xmin, ymin, xmax, ymax


class _Clipped:
    """``f`` inside the closed box; ``max(f, distance to the box)`` outside (so > 0)."""

    def __init__(self, f: CutFunction, bbox):
        self.f = f
        self.bbox = bbox

    def __call__(self, x, y):
        v = self.f(x, y)
        xmin, ymin, xmax, ymax = self.bbox
        d = np.maximum(np.maximum(xmin - x, x - xmax), np.maximum(ymin - y, y - ymax))
        out = d > 0
        if out.any():
            v = np.where(out, np.maximum(v, d), v)
        return v


def mesh(
    f,
    bbox,
    h_min,
    *,
    alpha=DEFAULT_ALPHA,
    points=None,
    balance="corner",
    keep_all_zero=False,
    h_max=None,
    size=None,
    point_spacing=1.0,
    sample_depth=7,
    max_leaves=DEFAULT_MAX_LEAVES,
) -> Mesh:
    """Triangle mesh of ``{(x, y) : f(x, y) < 0}`` inside ``bbox``.

    Parameters
    ----------
    f : callable
        Cut function ``f(x, y)`` vectorized over float arrays of one shape;
        inside is ``f < 0``.  Outside the box it is replaced by
        ``max(f, distance to the box)``, so the mesh stays in the box.
    bbox : (xmin, ymin, xmax, ymax)
        The box.  The quadtree's root square has the lower-left corner
        ``(xmin, ymin)`` and the side ``h_min * 2**k``, the smallest such side
        ``>= max(xmax - xmin, ymax - ymin)``.
    h_min : float
        Side of the smallest leaves, ``0 < h_min <= max(width, height)``.
    alpha : float
        Warping parameter, ``0 < alpha < 1/2`` (default 0.309017, the paper's).
    points : array (P, 2), optional
        Selected points refining the quadtree.  Default: points everywhere on the
        zero set of f (found top-down, see :func:`mesher.quadtree.split_from_function`).
    balance : {"corner", "edge"}
        2:1 balance between leaves sharing a side or a corner, or a side only.
    keep_all_zero : bool
        Keep background triangles whose three vertices are 0 when f at their
        centroid is negative (default: drop them all).
    h_max : float, optional
        Largest leaf side (``>= h_min``) where the domain is.  ``None`` (default)
        keeps the boundary grading: interior leaves as large as balance allows.
    size : callable, optional
        Wanted leaf side ``size(x, y)``, vectorized like ``f``, finite and
        positive.  A leaf meeting the domain is split while its side exceeds the
        smallest value at its 3 x 3 samples, clamped to ``[h_min, h_max]`` (see
        :mod:`mesher.sizing`).  The tree is 2:1 balanced afterwards, so the
        certified angle bounds hold.
    point_spacing : float
        With the default points: take one point per cell of side about
        ``point_spacing * h_min`` instead of refining everywhere (>= 1).
    sample_depth : int
        Level of the uniform grid the zero set is first looked for on.
    max_leaves : int
        Refuse requests whose quadtree would have more leaves (estimated
        before anything big is allocated).

    Returns
    -------
    Mesh

    Raises
    ------
    MeshError
        For bad input, a domain missing the box or a request over budget.
    """
    t0 = time.perf_counter()
    a = check_alpha(alpha)
    xmin, ymin, xmax, ymax = _check_bbox(bbox)
    h = _real("h_min", h_min)
    if h <= 0:
        raise MeshError(f"h_min must be positive, got {h_min!r}")
    width, height = xmax - xmin, ymax - ymin
    if h > max(width, height):
        raise MeshError(f"h_min={h_min!r} is larger than the box ({width!r} x {height!r})")
    if balance not in ("corner", "edge"):
        raise MeshError(f"balance must be 'corner' or 'edge', not {balance!r}")
    if isinstance(max_leaves, bool) or not isinstance(max_leaves, numbers.Integral) or max_leaves < 1:
        raise MeshError(f"max_leaves must be a positive integer, not {max_leaves!r}")
    if isinstance(sample_depth, bool) or not isinstance(sample_depth, numbers.Integral) or sample_depth < 0:
        raise MeshError(f"sample_depth must be a non-negative integer, not {sample_depth!r}")
    ps = _real("point_spacing", point_spacing)
    if ps < 1.0:
        raise MeshError(f"point_spacing must be >= 1 (a multiple of h_min), got {point_spacing!r}")

    user_f = CutFunction(f)
    box = (xmin, ymin, xmax, ymax)
    sizing = size_rule(h, h_max, size, box)
    evaluate = _Clipped(user_f, box)
    probe_x = np.array([xmin, 0.5 * (xmin + xmax), xmax])
    probe_y = np.array([ymin, 0.5 * (ymin + ymax), ymax])
    evaluate(probe_x, probe_y)

    depth = root_depth(width, height, h)
    unit = h / 2.0
    origin = (xmin, ymin)
    stats: dict = {"depth": depth}

    if points is not None:
        try:
            P = np.asarray(points, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise MeshError(f"points must be an array of shape (P, 2) ({exc})") from exc
        if P.ndim != 2 or P.shape[1] != 2:
            raise MeshError(f"points must have shape (P, 2), got {P.shape}")
        if not np.isfinite(P).all():
            raise MeshError("points must be finite")
        inside = (P[:, 0] >= xmin) & (P[:, 0] <= xmax) & (P[:, 1] >= ymin) & (P[:, 1] <= ymax)
        if not inside.all():
            k = int(np.flatnonzero(~inside)[0])
            raise MeshError(f"point {P[k].tolist()} lies outside the box {box}")
        Pu = (P - np.array(origin)) / unit
        split = split_from_points(Pu, depth, max_leaves)
    else:
        split = split_from_function(
            evaluate,
            origin,
            unit,
            depth,
            sample_depth=int(sample_depth),
            point_spacing=ps,
            max_leaves=int(max_leaves),
            root_finder=find_roots,
        )
    t1 = time.perf_counter()
    split = refine_and_balance(split, depth, balance, sizing, evaluate, origin, unit, int(max_leaves))
    n_leaves = 1 + 3 * sum(int(s.size) for s in split)
    if n_leaves > max_leaves:
        raise BudgetError(
            f"the balanced quadtree would have {n_leaves} leaves, more than "
            f"max_leaves={max_leaves}; raise max_leaves or h_min"
        )
    tree = Quadtree.from_split(origin, unit, depth, split)
    t2 = time.perf_counter()

    grid, btri, bleaf = fill(tree)
    bpts = np.empty(grid.shape, dtype=np.float64)
    np.multiply(grid, unit, out=bpts)
    bpts += np.array(origin)
    t3 = time.perf_counter()

    values = evaluate(bpts[:, 0], bpts[:, 1])
    if not (values < 0).any():
        raise MeshError(
            "no inside point found: f >= 0 at every background vertex (the domain misses the box "
            "or is smaller than the grid)"
        )
    sign = signs(values)
    edges = crossing_edges(btri, sign)
    u, v = edges[:, 0], edges[:, 1]
    pa, pb = bpts[u], bpts[v]
    t = find_roots(evaluate, pa, pb, values[u], values[v])
    cut = pa + t[:, None] * (pb - pa)
    # f is positive outside the box, so every root is in the box: projecting onto
    # the box moves a cut point closer to its root (roots on the box's sides).
    np.clip(cut[:, 0], xmin, xmax, out=cut[:, 0])
    np.clip(cut[:, 1], ymin, ymax, out=cut[:, 1])
    t4 = time.perf_counter()

    w = warp(bpts, sign, edges, t, cut, a)
    t5 = time.perf_counter()

    V = np.int64(bpts.shape[0])
    kept = np.flatnonzero(w.kept)
    keys = u[kept] * V + v[kept]
    cut_ids = V + np.arange(kept.size, dtype=np.int64)
    keep_zero = None
    if keep_all_zero:
        st = w.sign[btri]
        z = np.flatnonzero((st == 0).all(axis=1))
        if z.size:
            cen = w.points[btri[z]].mean(axis=1)
            keep_zero = evaluate(cen[:, 0], cen[:, 1]) < 0
    tris, source = apply_stencils(btri, w.sign, keys, cut_ids, keep_zero)
    if tris.shape[0] == 0:
        raise MeshError("the mesh is empty: no background triangle has an inside part")

    used = np.zeros(int(V) + kept.size, dtype=bool)
    used[tris.ravel()] = True
    new_id = np.cumsum(used) - 1
    ids = np.flatnonzero(used)
    grid_ids = ids[ids < V]
    cut_sel = ids[ids >= V] - V
    out_points = np.concatenate([w.points[grid_ids], cut[kept[cut_sel]]])
    out_tris = new_id[tris]
    kind = np.concatenate(
        [
            np.where(w.warped[grid_ids], POINT_WARPED, POINT_GRID).astype(np.int8),
            np.full(cut_sel.size, POINT_CUT, dtype=np.int8),
        ]
    )
    src = np.concatenate([grid_ids, kept[cut_sel]])
    _refuse_inverted(out_points, out_tris, a, balance, keep_all_zero)
    t6 = time.perf_counter()
    stats.update(
        leaves=tree.n_leaves,
        background_vertices=int(V),
        background_triangles=int(btri.shape[0]),
        cut_edges=int(edges.shape[0]),
        evaluations=user_f.evaluations,
        seconds={
            "quadtree": t1 - t0,
            "balance": t2 - t1,
            "fill": t3 - t2,
            "cuts": t4 - t3,
            "warp": t5 - t4,
            "stencils": t6 - t5,
        },
    )
    return Mesh(
        points=out_points,
        triangles=out_tris,
        point_kind=kind,
        point_source=src,
        triangle_source=source,
        tree=tree,
        grid=grid,
        background_points=bpts,
        background_triangles=btri,
        background_leaf=bleaf,
        values=values,
        cut_edges=edges,
        cut_t=t,
        cut_points=cut,
        cut_kept=w.kept,
        warped_points=w.points,
        warped_sign=w.sign,
        warped=w.warped,
        warp_target=w.target,
        bbox=box,
        alpha=a,
        h_min=h,
        balance=balance,
        keep_all_zero=bool(keep_all_zero),
        stats=stats,
    )


def _refuse_inverted(points, tris, alpha, balance, keep_all_zero):
    """Raise :class:`InvertedError` when an output triangle is clockwise or degenerate
    (in chunks, so that the check adds little to the peak memory)."""
    bad = 0
    for lo in range(0, tris.shape[0], 1 << 16):
        p = points[tris[lo:lo + (1 << 16)]]
        area2 = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                 - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
        bad += int(np.count_nonzero(area2 <= 0))
    if bad:
        policy = "kept" if keep_all_zero else "dropped"
        raise InvertedError(
            f"{bad} output triangle(s) inverted or degenerate at alpha={alpha} (balance "
            f"{balance}, all-zero triangles {policy}): no positive angle bound is certified "
            f"for these settings (see 'python -m prover bound ALPHA'); the default "
            f"alpha=0.309017 is certified")


def mesh_image(image, level, *, h_min=1.0, **kwargs) -> Mesh:
    """Triangle mesh of the pixels darker than ``level`` in a grey, colour or binary image.

    Parameters
    ----------
    image : array (H, W) or (H, W, 3|4), or path
        Pixel values (bool, integer or float), or an image file read with
        Pillow; colour, from an array or a file alike, becomes grey by the
        ITU-R 601-2 luma weights (:func:`mesher.image.luma`).
    level : float
        Threshold; a pixel is inside when its grey value is ``< level``.
    h_min : float
        Smallest leaf side in pixels.
    **kwargs
        Passed to :func:`mesh` (``alpha``, ``balance``, ``h_max``, ``size``,
        ``points``, ``point_spacing``, ...).

    Notes
    -----
    Pixel ``(row i, column j)`` of an ``H x W`` image has its centre at
    ``x = j + 0.5``, ``y = (H - 1 - i) + 0.5``: ``y`` points up, so the mesh looks
    like the image.  The cut function is ``-1`` at dark pixel centres and ``+1``
    at the others, linear in between (:class:`mesher.image.PixelFunction`); the
    selected points are the centres of the pixel-centre cells whose corners
    differ (:func:`mesher.image.crossed_cells`), unless ``points`` is given.  At
    ``h_min = 1`` (or ``1/2, 1/4, ...``) the centre of every dark pixel is a mesh
    vertex or inside a mesh triangle, and no light pixel centre is.  The box is
    :func:`mesher.image.image_box`; the mesh lies in ``[0, W] x [0, H]``.
    """
    from .image import PixelFunction, dark_pixels, image_box, load_image, pixel_points

    img = load_image(image)
    dark = dark_pixels(img, level)
    if kwargs.get("points") is None:
        kwargs["points"] = pixel_points(dark, h_min, kwargs.get("point_spacing", 1.0))
    return mesh(PixelFunction(dark), image_box(img.shape), h_min, **kwargs)
