"""How far the returned boundary lies from the surface, for ``stats`` (the price of the
transition clamp, docs/tet-surface-mesher.md).

A boundary vertex is a vertex of a boundary face (a face of one output tetrahedron). Its
*deviation* is its distance to the cut point the root finder put on the surface along its
own edge: 0 for warped and lattice vertices (they lie on the surface, ``f = 0``) and for
unclamped cut points, the clamp's (or the remaining snap's) displacement otherwise. It
bounds the distance to the surface from above (the true cut point lies on it)."""

from __future__ import annotations

import numpy as np

from ..topology import boundary_faces

__all__ = ["boundary_accuracy"]


def boundary_accuracy(points, tets, n_lattice, true_cuts, lengths, unit, h_min) -> dict:
    """``boundary_vertices``, ``boundary_off_surface`` (fraction with a deviation > 0) and
    ``boundary_deviation`` (max and median over the off vertices, in ``h_min`` units and as
    a fraction of the vertex's edge) of a mesh whose points are ``n_lattice`` lattice or
    warped vertices followed by cut points (``true_cuts`` their positions on the surface,
    ``lengths`` their edges' lengths in units of ``unit``)."""
    bv = np.unique(boundary_faces(tets))
    cut = bv[bv >= n_lattice] - n_lattice
    dev = np.linalg.norm(points[n_lattice + cut] - true_cuts[cut], axis=1)
    rel = dev / (lengths[cut] * unit)
    off = dev > 0
    med = (lambda a: float(np.median(a)) if a.size else 0.0)  # noqa: E731
    mx = (lambda a: float(a.max()) if a.size else 0.0)  # noqa: E731
    return dict(boundary_vertices=int(bv.size),
                boundary_off_surface=float(off.sum() / bv.size) if bv.size else 0.0,
                boundary_deviation=dict(max_h_min=mx(dev) / h_min, median_h_min=med(dev[off]) / h_min,
                                        max_edge=mx(rel), median_edge=med(rel[off])))
