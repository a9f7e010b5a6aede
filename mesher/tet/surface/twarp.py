"""Verified warps of transition vertices after the transition clamp (docs/tet-surface-mesher.md).

Under ``T(beta)`` a transition vertex never warps and its cut points are clamped to
``t >= beta_k``, so near it the boundary leaves the surface. Here a transition vertex is
given the uniform model's warp back: where its nearest surviving cut point lies at
``t < alpha_k`` from it (``t = 0`` where ``f = 0`` there) it moves onto it, as a warp: its
sign becomes 0, the cut points on its edges are dropped, and every template containing it
is stencilled again. A warp is kept only where every output tetrahedron of those templates
is positively oriented with its dihedral angles in ``[lo, hi]``, decided exactly on the
floats (:func:`mesher.tet.verify.failing_tetrahedra`); a rejected vertex keeps the clamp.
(The reach ``alpha_k`` rather than ``beta_k`` was measured: the same meshes as the graded
mesher without the rule wherever every warp passes, with fewer rejections, larger angles
and closer boundary triangles; the clamped cut points between ``alpha_k`` and ``beta_k``
are then the cut-point snap's, ``snap.py``.)

Verified on the floats, not proven: a warped transition vertex is outside the
certificate's model (which has none), so the certificate says nothing about these
tetrahedra; the exact check does, and the caller checks the whole mesh again.

Vectorized in rounds: each round tries an independent set of candidates (no two in one
template, Luby's rule), so a failing template blames exactly one vertex."""

from __future__ import annotations

import numpy as np

from ..verify import failing_tetrahedra
from .snap import independent
from .stencils import apply_surface_stencils

__all__ = ["warp_transitions"]


def _candidates(V, trans_v, edges, t, lengths, kept, reach, tie):
    """The target edge (or -1) of each vertex: a transition vertex's nearest surviving cut
    point at ``t < reach`` from it, ties by ``tie`` (where ``f = 0`` at the vertex, its cut
    points are at ``t = 0``: the vertex itself)."""
    u, v = edges[:, 0], edges[:, 1]
    near_u = kept & trans_v[u] & (t < reach)
    near_v = kept & trans_v[v] & (1.0 - t < reach)
    idx = np.arange(edges.shape[0], dtype=np.int64)
    vert = np.concatenate([u[near_u], v[near_v]])
    dist = np.concatenate([(t * lengths)[near_u], ((1.0 - t) * lengths)[near_v]])
    eidx = np.concatenate([idx[near_u], idx[near_v]])
    tk = np.concatenate([tie[near_u, 0], tie[near_v, 1]])
    target = np.full(V, -1, dtype=np.int64)
    if vert.size:
        order = np.lexsort((tk, dist, vert))
        vs = vert[order]
        first = np.r_[True, vs[1:] != vs[:-1]]
        target[vs[first]] = eidx[order][first]
    return target


def warp_transitions(tets, grid, lattice, sign, trans_v, edges, t, lengths, kept,
                     cut_true, cut_out, reach, tie, lo, hi, face_rule, seed=0):
    """Warp what can be warped; returns ``(lattice points, sign, kept, warped mask, target
    edge per vertex or -1, rejected candidates)`` (the inputs are not changed).

    ``tets`` the templates (T, 4), ``grid`` their integer points, ``lattice`` and ``sign``
    the vertices after the uniform warping, ``edges``/``t``/``lengths``/``kept`` the cut
    edges (sorted keys), their parameters, lattice lengths and survival, ``cut_true`` and
    ``cut_out`` the true and the clamped cut points, ``reach`` each edge's warp test
    (``alpha_k``), ``tie``
    (E, 2) tie-break ranks from each end."""
    V = grid.shape[0]
    P = lattice.copy()
    S = sign.copy()
    K = kept.copy()
    warped = np.zeros(V, dtype=bool)
    target = _candidates(V, trans_v, edges, t, lengths, K, reach, tie)
    goal = P.copy()
    has = target >= 0
    goal[has] = cut_true[target[has]]
    pending = has.copy()
    rng = np.random.default_rng(seed)
    keys_all = edges[:, 0] * np.int64(V) + edges[:, 1]
    cut_ids_all = V + np.arange(edges.shape[0], dtype=np.int64)
    u, v = edges[:, 0], edges[:, 1]
    R = tets[pending[tets].any(axis=1)]              # the templates a candidate can change
    while pending.any():
        chosen = independent(pending, R, rng)
        pending &= ~chosen
        aff = R[chosen[R].any(axis=1)]
        S2 = S.copy()
        S2[chosen] = 0
        K2 = K & ~(chosen[u] | chosen[v])
        live = aff[(S2[aff] < 0).any(axis=1)]
        ok_v = chosen.copy()
        if live.shape[0]:
            out, src = apply_surface_stencils(live, S2, grid, keys_all[K2], cut_ids_all[K2], face_rule)
            if out.shape[0]:
                ids, loc = np.unique(out, return_inverse=True)
                lat = ids < V
                pos = np.empty((ids.size, 3))
                pos[lat] = np.where(chosen[ids[lat]][:, None], goal[ids[lat]], P[ids[lat]])
                pos[~lat] = cut_out[ids[~lat] - V]
                bad = failing_tetrahedra(pos, loc.reshape(out.shape), lo, hi)
                bt = live[src[bad]]
                ok_v[bt[chosen[bt]]] = False
        S[ok_v] = 0
        P[ok_v] = goal[ok_v]
        K &= ~(ok_v[u] | ok_v[v])
        warped |= ok_v
    return P, S, K, warped, np.where(warped, target, -1), int(has.sum() - warped.sum())
