"""Every local configuration a background triangle can be in.

A *configuration* is a background triangle of the leaf ``L = [0, UNIT]^2`` together with,
at each of its three vertices, the set of all background edges incident to that vertex
(vectors from the vertex).  Those edges are exactly the directions and lengths along
which the vertex may warp, so the configuration fixes every case the proof must check.

Enumeration: every balanced neighbourhood of ``L`` (``neighbourhood.py``), every fill
state of ``L`` and of each neighbour touching a vertex of the triangle (``fill.py``),
every triangle of ``L``.  Neighbours contribute independently, so the stars at the three
vertices are the unions of per-neighbour contributions over the product of their states.
Configurations are canonicalised under the four rotations of the square, the symmetries
that commute with the stencil (``lattice.ROTATIONS``): every output triangle of a real
configuration is then, rotated, literally an output triangle of a listed one.
"""
from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass
from functools import lru_cache

from . import fill
from .lattice import ROTATIONS, UNIT, apply_point, apply_vector, det
from .neighbourhood import LEAF, Square, neighbourhoods


@dataclass(frozen=True, order=True)
class Configuration:
    """A background triangle (right-angle vertex first, counter-clockwise) and the
    sorted tuple of background edge vectors at each of its vertices, in lattice units."""

    triangle: tuple
    edges: tuple

    def transformed(self, sym) -> "Configuration":
        return Configuration(*_image(self.triangle, self.edges, sym))

    def canonical(self) -> "Configuration":
        """The smallest image under the rotations (not the reflections: they do not
        commute with the stencil's quadrilateral rule)."""
        return Configuration(*_smallest_image(self.triangle, self.edges, ROTATIONS))

    @property
    def kind(self) -> str:
        """``"leg"`` (legs are leaf sides), ``"side"`` (hypotenuse is a leaf side) or
        ``"half"`` (legs are half leaf sides), read off the hypotenuse length."""
        (x0, y0), (x1, y1), (x2, y2) = self.triangle
        h2 = (x1 - x2) ** 2 + (y1 - y2) ** 2
        return {2 * UNIT**2: "leg", UNIT**2: "side", UNIT**2 // 2: "half"}[h2]


@lru_cache(maxsize=None)
def _point_image(sym, p):
    return apply_point(sym, p)


@lru_cache(maxsize=None)
def _edges_image(sym, es):
    return tuple(sorted(apply_vector(sym, e) for e in es))


def _image(triangle, edges, sym):
    """``(triangle, edges)`` of the image under ``sym`` (any lattice symmetry of the
    leaf), kept counter-clockwise with the right angle first; memoised per point and
    per edge star, which repeat across configurations."""
    tri = [_point_image(sym, p) for p in triangle]
    eds = [_edges_image(sym, es) for es in edges]
    if det(sym) < 0:
        tri = [tri[0], tri[2], tri[1]]
        eds = [eds[0], eds[2], eds[1]]
    return tuple(tri), tuple(eds)


def _smallest_image(triangle, edges, syms):
    """``min(_image(triangle, edges, s) for s in syms)``: images compare by triangle
    first, so the edge stars are mapped only under the symmetries whose triangle image
    is the smallest."""
    tris = [_triangle_image(triangle, s) for s in syms]
    low = min(tris)
    return min(_image(triangle, edges, s) for s, t in zip(syms, tris) if t == low)


def _triangle_image(triangle, sym):
    tri = [_point_image(sym, p) for p in triangle]
    return (tri[0], tri[2], tri[1]) if det(sym) < 0 else tuple(tri)


def _configurations_of(patch: tuple[Square, ...], mode: str):
    leaf = Square(*LEAF)
    known = patch + (leaf,)
    q_states = {q: fill.states(q, known) for q in patch}
    edges = {}          # (q, state, v) -> edges_at, shared by every triangle of L

    def edges_at(q, st, v):
        k = (q, st, v)
        if k not in edges:
            edges[k] = fill.edges_at(q, st, v, known)
        return edges[k]

    for lstate in fill.states(leaf, known):
        for tri in fill.triangles(leaf, lstate, known):
            base = [set(fill.edges_at(leaf, lstate, v, known)) for v in tri]
            options = []
            for q in patch:
                if not any(q.touches(Square(v[0], v[1], 0)) for v in tri):
                    continue
                contribs = {tuple(edges_at(q, st, v) for v in tri) for st in q_states[q]}
                contribs.discard((frozenset(),) * 3)
                if contribs:
                    options.append(sorted(contribs, key=lambda c: [sorted(x) for x in c]))
            for choice in itertools.product(*options):
                stars = [set(b) for b in base]
                for contrib in choice:
                    for i in range(3):
                        stars[i] |= contrib[i]
                yield Configuration(tri, tuple(tuple(sorted(s)) for s in stars))


def enumerate_configurations(mode: str) -> tuple[list[Configuration], dict]:
    """All canonical configurations under ``mode``, sorted, with counts per class."""
    seen = set()
    patches = 0
    for patch in neighbourhoods(mode):
        patches += 1
        seen.update(_configurations_of(patch, mode))
    configs = sorted({c.canonical() for c in seen})
    stats = {"neighbourhoods": patches, "configurations": len(configs),
             "by_kind": dict(sorted(Counter(c.kind for c in configs).items()))}
    return configs, stats
