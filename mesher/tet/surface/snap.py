"""Snap-back after the transition clamp (docs/tet-surface-mesher.md): each clamped cut
point moves back along its edge towards its true cut point, by the largest fraction of
the remaining way (of ``FRACTIONS``) that keeps every output tetrahedron containing it
positively oriented with its dihedral angles inside ``[lo, hi]`` (the certified bounds of
the rule).

Verified on the floats, not proven: the certificate covers the clamped positions only; a
snapped mesh is inside the bounds because each move is checked exactly on the floats
(:func:`mesher.tet.verify.failing_tetrahedra`), and the caller checks the whole mesh
again. Vectorized in rounds: each round moves an independent set of points (no two in one
tetrahedron, chosen by random priorities, Luby's rule), so each tetrahedron sees at most
one moving vertex, and every fraction of a round is checked in one batch."""

from __future__ import annotations

import numpy as np

from ..verify import failing_tetrahedra

__all__ = ["snap_back", "independent", "FRACTIONS"]

#: The fractions of the remaining way tried at once for each point, largest first.
FRACTIONS = (1.0, 0.875, 0.75, 0.625, 0.5, 0.375, 0.25, 0.125)


def _ok(P, lo, hi):
    """True where the tetrahedron ``P[i]`` is positively oriented with every dihedral in
    ``[lo, hi]`` degrees, decided exactly on its float vertices."""
    m = P.shape[0]
    bad = failing_tetrahedra(P.reshape(-1, 3), np.arange(4 * m).reshape(m, 4), lo, hi)
    ok = np.ones(m, dtype=bool)
    ok[bad] = False
    return ok


def independent(pending, T, rng):
    """A mask of ``pending`` vertices no two of which share a row of ``T`` (each has the
    greatest random priority in every row it is in: Luby's rule; the priorities are a
    permutation, so no two are equal)."""
    n = pending.size
    pri = np.where(pending, rng.permutation(n), -1)
    tp = pri[T]
    best = tp.max(axis=1)
    lose = np.zeros(n, dtype=bool)
    r, c = np.nonzero(tp >= 0)
    lose[T[r, c][tp[r, c] < best[r]]] = True
    return pending & ~lose


def snap_back(points, tets, movable, target, lo, hi, seed=0, fractions=FRACTIONS, passes=2):
    """New points: ``points[movable]`` moved towards ``target`` (same rows) where allowed;
    returns ``(points, reached mask over movable)`` (reached: exactly at the target).

    Each pass tries every point once (rounds of independent sets); a point moves by the
    largest of ``fractions`` of its remaining way whose tetrahedra all pass (the fraction
    1 puts it exactly on its target); a later pass retries the points not yet there."""
    P = points.copy()
    n = P.shape[0]
    cand = np.zeros(n, dtype=bool)
    cand[movable] = True
    T = np.asarray(tets)
    T = T[cand[T].any(axis=1)]                     # the tetrahedra a move can change
    goal = np.zeros_like(P)
    goal[movable] = target
    there = np.zeros(n, dtype=bool)
    rng = np.random.default_rng(seed)
    fr = np.asarray(fractions, dtype=np.float64)
    K = fr.size
    for _ in range(passes):
        pending = cand & ~there
        moved_any = False
        while pending.any():
            chosen = independent(pending, T, rng)
            pending &= ~chosen                                      # tried in this pass
            sel = np.flatnonzero(chosen[T].any(axis=1))
            if sel.size == 0:
                continue
            ts = T[sel]
            slot = np.argmax(chosen[ts], axis=1)                    # the one moving vertex
            pv = ts[np.arange(sel.size), slot]
            base = P[ts]                                            # (s, 4, 3)
            step = goal[pv] - P[pv]
            trial = np.repeat(base[None], K, axis=0)                # (K, s, 4, 3)
            moved = P[pv][None] + fr[:, None, None] * step[None]
            moved[fr == 1.0] = goal[pv]                             # exactly on the target
            trial[:, np.arange(sel.size), slot] = moved
            good = _ok(trial.reshape(-1, 4, 3), lo, hi).reshape(K, sel.size)
            ids, first, loc = np.unique(pv, return_index=True, return_inverse=True)
            fails = np.zeros((K, ids.size), dtype=np.int64)
            jr, sr = np.nonzero(~good)
            np.add.at(fails, (jr, loc[sr]), 1)
            okj = fails == 0                                        # (K, chosen)
            has = okj.any(axis=0)
            j = np.argmax(okj, axis=0)
            acc, jj = ids[has], j[has]
            if acc.size == 0:
                continue
            moved_any = True
            P[acc] = moved[jj, first[has]]                          # the checked positions
            there[acc[fr[jj] == 1.0]] = True
        if not moved_any:
            break
    return P, there[movable]
