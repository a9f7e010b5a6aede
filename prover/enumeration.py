"""Every local configuration a background triangle can be in.

A *configuration* is a background triangle of the leaf ``L = [0, UNIT]^2`` together with,
at each of its three vertices, the set of all background edges incident to that vertex
(vectors from the vertex).  Those edges are exactly the directions and lengths along
which the vertex may warp, so the configuration fixes every case the proof must check.

Enumeration: every balanced neighbourhood of ``L`` (``neighbourhood.py``), every fill
state of ``L`` and of each neighbour touching a vertex of the triangle (``fill.py``),
every triangle of ``L``.  Neighbours contribute independently, so the stars at the three
vertices are the unions of per-neighbour contributions over the product of their states.
Configurations are canonicalised under the eight symmetries of the square.

Under the ``paper-long-edge`` warping rule (:mod:`prover.warping`) a configuration also
records, at each vertex, which of the triangle's own edges are half of a split leaf side
that starts at that vertex (``long``; every such edge at the vertex for the exploratory
``long-edge-any`` readings); under the standard rule ``long`` is empty.
"""
from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass

from . import fill
from .lattice import SYMMETRIES, UNIT, apply_point, apply_vector, det
from .neighbourhood import LEAF, Square, neighbourhoods
from .warping import STANDARD, check_warp


@dataclass(frozen=True, order=True)
class Configuration:
    """A background triangle (right-angle vertex first, counter-clockwise) and the
    sorted tuple of background edge vectors at each of its vertices, in lattice units;
    ``long`` (only under a long-edge reading of the warping rule) the sorted edges per
    vertex that are half of a split leaf side starting there."""

    triangle: tuple
    edges: tuple
    long: tuple = ()

    def transformed(self, sym) -> "Configuration":
        tri = [apply_point(sym, p) for p in self.triangle]
        eds = [tuple(sorted(apply_vector(sym, e) for e in es)) for es in self.edges]
        lng = [tuple(sorted(apply_vector(sym, e) for e in es)) for es in self.long]
        if det(sym) < 0:  # keep counter-clockwise order, right angle first
            tri = [tri[0], tri[2], tri[1]]
            eds = [eds[0], eds[2], eds[1]]
            lng = [lng[0], lng[2], lng[1]] if lng else lng
        return Configuration(tuple(tri), tuple(eds), tuple(lng))

    def canonical(self) -> "Configuration":
        return min(self.transformed(s) for s in SYMMETRIES)

    @property
    def kind(self) -> str:
        """``"leg"`` (legs are leaf sides), ``"side"`` (hypotenuse is a leaf side) or
        ``"half"`` (legs are half leaf sides), read off the hypotenuse length."""
        (x0, y0), (x1, y1), (x2, y2) = self.triangle
        h2 = (x1 - x2) ** 2 + (y1 - y2) ** 2
        return {2 * UNIT**2: "leg", UNIT**2: "side", UNIT**2 // 2: "half"}[h2]


def _contribution(q: Square, state: str, tri, known, warp: str) -> tuple:
    """What leaf ``q`` in ``state`` adds at the vertices of ``tri``: the edges per vertex,
    then (``paper-long-edge`` only) the long own edges per vertex."""
    out = tuple(fill.edges_at(q, state, v, known) for v in tri)
    scope = check_warp(warp).long
    if scope is None:
        return out
    targets = tri if scope == "own" else None
    return out + tuple(fill.long_edges_at(q, state, v, targets, known) for v in tri)


def _configurations_of(patch: tuple[Square, ...], mode: str, warp: str = STANDARD):
    leaf = Square(*LEAF)
    known = patch + (leaf,)
    for lstate in fill.states(leaf, known):
        for tri in fill.triangles(leaf, lstate, known):
            base = _contribution(leaf, lstate, tri, known, warp)
            options = []
            for q in patch:
                if not any(q.touches(Square(v[0], v[1], 0)) for v in tri):
                    continue
                contribs = {_contribution(q, st, tri, known, warp)
                            for st in fill.states(q, known)}
                contribs.discard((frozenset(),) * len(base))
                if contribs:
                    options.append(sorted(contribs, key=lambda c: [sorted(x) for x in c]))
            for choice in itertools.product(*options):
                stars = [set(b) for b in base]
                for contrib in choice:
                    for i in range(len(base)):
                        stars[i] |= contrib[i]
                stars = tuple(tuple(sorted(s)) for s in stars)
                yield Configuration(tri, stars[:3], stars[3:])


def enumerate_configurations(mode: str, warp: str = STANDARD) -> tuple[list[Configuration], dict]:
    """All canonical configurations under ``mode`` (and warping rule ``warp``), sorted,
    with counts per class."""
    check_warp(warp)
    seen = set()
    patches = 0
    for patch in neighbourhoods(mode):
        patches += 1
        seen.update(_configurations_of(patch, mode, warp))
    configs = sorted({c.canonical() for c in seen})
    stats = {"neighbourhoods": patches, "configurations": len(configs),
             "by_kind": dict(sorted(Counter(c.kind for c in configs).items()))}
    return configs, stats
