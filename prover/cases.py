"""Cases: one output triangle whose vertices each range over a segment.

For a configuration and a sign pattern, every output vertex of the stencil is

* ``("fixed", P)`` — a background vertex with sign -1 or +1, at its lattice position;
* ``("warp", P, e)`` — a vertex with sign 0, anywhere on ``[P, P + alpha e]`` for one
  background edge ``e`` incident to ``P`` (the closed segment contains the half-open one
  the mesher uses, and ``P`` itself covers a vertex that was zero from the start);
* ``("cut", P, Q)`` — the cut point of edge ``PQ``, anywhere on ``[P + alpha (Q-P),
  P + (1-alpha)(Q-P)]``.

A case is the triple of such descriptors, rotated so that the smallest comes first.  Its
key does not depend on ``alpha``; only its segment endpoints do.  Many configurations
share a case, so the proof checks each distinct case once.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .lattice import UNIT
from .stencils import PATTERNS, stencil
from .warping import STANDARD, check_warp, same_edge_warps, warp_vectors


def canonical_rotation(descs):
    """The cyclic rotation of ``descs`` that is smallest (orientation is kept)."""
    a, b, c = descs
    best = (a, b, c)
    for r in ((b, c, a), (c, a, b)):
        if r < best:
            best = r
    return best


def _vertex_options(ref, signs, config):
    tri = config.triangle
    if ref[0] == "c":
        return [("cut", tri[ref[1]], tri[ref[2]])]
    i = ref[1]
    if signs[i] != 0:
        return [("fixed", tri[i])]
    return [("warp", tri[i], e) for e in warp_vectors(config, i)]


def _all_warp(key) -> bool:
    return all(d[0] == "warp" for d in key)


def case_keys(config, signs, keep_all_zero: bool, warp: str = STANDARD):
    """Every case key that ``config`` under sign pattern ``signs`` produces (under the
    ``paper-long-edge`` rule, long own edges warp twice as far and no two vertices warp
    along the same edge: :mod:`prover.warping`)."""
    out = []
    for tri_refs in stencil(signs, keep_all_zero):
        options = [_vertex_options(r, signs, config) for r in tri_refs]
        out.extend(map(canonical_rotation, itertools.product(*options)))
    if check_warp(warp).no_double:
        out = [k for k in out if not same_edge_warps(k)]
    return out


@dataclass
class CaseSet:
    """All distinct cases of an enumeration, and which cases each configuration uses."""

    keys: list            # sorted distinct case keys
    index: dict           # key -> position in ``keys``
    per_config: list      # per configuration: sorted array of case positions

    @classmethod
    def build(cls, configs, keep_all_zero: bool, warp: str = STANDARD) -> "CaseSet":
        return cls.build_both(configs, warp)[1 if keep_all_zero else 0]

    @classmethod
    def build_both(cls, configs, warp: str = STANDARD) -> tuple["CaseSet", "CaseSet"]:
        """The case sets for dropped and for kept all-zero triangles, in one pass: only
        the all-zero pattern yields cases whose three vertices all warp.

        The keys of one stencil triangle depend only on its vertices' option lists, which
        recur across configurations: each distinct tuple of option lists is expanded once
        (as provisional case numbers), and a configuration's cases are the union of those
        sets.  Under a rule with ``no_double`` (``paper-long-edge``) a key with two
        vertices warping along the edge between them is left out."""
        no_double = check_warp(warp).no_double
        kept: dict = {}          # case key -> not excluded (decided once per key)

        def keeps(k) -> bool:
            got = kept.get(k)
            if got is None:
                got = kept[k] = not same_edge_warps(k)
            return got
        templates = [(s, refs) for s in PATTERNS for refs in stencil(s, True)]
        number: dict = {}        # case key -> provisional number
        expanded: dict = {}      # tuple of option lists -> frozenset of numbers
        per = []
        for c in configs:
            mine = set()
            for signs, refs in templates:
                options = tuple(tuple(_vertex_options(r, signs, c)) for r in refs)
                got = expanded.get(options)
                if got is None:
                    got = expanded[options] = frozenset(
                        number.setdefault(k, len(number))
                        for k in map(canonical_rotation, itertools.product(*options))
                        if not no_double or keeps(k))
                mine |= got
            per.append(mine)
        keys = list(number)
        keep = cls._from(keys, per)
        all_warp = {n for n, k in enumerate(keys) if _all_warp(k)}
        drop = cls._from(keys, [ks - all_warp for ks in per])
        return drop, keep

    @classmethod
    def _from(cls, keys, per) -> "CaseSet":
        """From provisional numbers into ``keys``: the used keys sorted, and each
        configuration's sorted positions among them."""
        used = sorted(set().union(*per), key=keys.__getitem__)
        position = np.full(len(keys), -1, dtype=np.int64)
        position[used] = np.arange(len(used))
        sorted_keys = [keys[n] for n in used]
        index = {k: n for n, k in enumerate(sorted_keys)}
        per_config = [np.sort(position[np.fromiter(ks, np.int64, len(ks))]) for ks in per]
        return cls(sorted_keys, index, per_config)

    def affine_endpoints(self):
        """Arrays ``A, B`` of shape (cases, 3, 2 ends, 2) in leaf units with every segment
        endpoint equal to ``A + alpha * B``."""
        n = len(self.keys)
        A = np.zeros((n, 3, 2, 2))
        B = np.zeros((n, 3, 2, 2))
        for k, key in enumerate(self.keys):
            for v, d in enumerate(key):
                P = np.array(d[1], float) / UNIT
                A[k, v, :] = P
                if d[0] == "warp":
                    B[k, v, 1] = np.array(d[2], float) / UNIT
                elif d[0] == "cut":
                    Q = np.array(d[2], float) / UNIT
                    A[k, v, 1] = Q
                    B[k, v, 0] = Q - P
                    B[k, v, 1] = P - Q
        return A, B


def scaled_endpoints(key, alpha: Fraction):
    """Integer endpoints ``((x0, y0), (x1, y1))`` per vertex, over the common
    denominator ``alpha.denominator * UNIT`` (lattice units times ``q``)."""
    p, q = alpha.numerator, alpha.denominator
    out = []
    for d in key:
        P = d[1]
        base = (q * P[0], q * P[1])
        if d[0] == "fixed":
            out.append((base, base))
        elif d[0] == "warp":
            e = d[2]
            out.append((base, (base[0] + p * e[0], base[1] + p * e[1])))
        else:
            Q = d[2]
            dx, dy = Q[0] - P[0], Q[1] - P[1]
            out.append(((base[0] + p * dx, base[1] + p * dy),
                        (base[0] + (q - p) * dx, base[1] + (q - p) * dy)))
    return out


CORNERS = tuple(itertools.product((0, 1), repeat=3))
