"""How far the returned boundary lies from the surface, for ``stats`` (the price of the
transition clamp, docs/tet-surface-mesher.md).

The *surface vertices* are the output's cut points and its vertices with ``f = 0`` after
warping (warped vertices and lattice vertices on the surface): the vertices of the
boundary faces, bar the rare ``f = 0`` vertex inside the domain (the surface touching the
lattice there), counted without sorting the faces. A vertex's *deviation* is its distance
to the cut point the root finder put on the surface along its own edge: 0 for the vertices
with ``f = 0`` and the unclamped cut points, the clamp's (or the remaining snap's)
displacement otherwise. It bounds the distance to the surface from above (the true cut
point lies on it)."""

from __future__ import annotations

import numpy as np

__all__ = ["boundary_accuracy"]


def boundary_accuracy(points, n_lattice, zero, true_cuts, lengths, unit, h_min) -> dict:
    """``boundary_vertices`` (surface vertices), ``boundary_off_surface`` (the fraction
    with a deviation > 0) and ``boundary_deviation`` (max and median over the off ones,
    in ``h_min`` units and as a fraction of the vertex's edge) of a mesh whose points are
    ``n_lattice`` lattice or warped vertices (``zero`` of them with ``f = 0``) followed by
    cut points (``true_cuts`` their positions on the surface, ``lengths`` their edges'
    lengths in units of ``unit``)."""
    dev = np.linalg.norm(points[n_lattice:] - true_cuts, axis=1)
    rel = dev / (lengths * unit)
    off = dev > 0
    n = int(zero) + dev.size
    med = (lambda a: float(np.median(a)) if a.size else 0.0)  # noqa: E731
    mx = (lambda a: float(a.max()) if a.size else 0.0)  # noqa: E731
    return dict(boundary_vertices=n,
                boundary_off_surface=float(off.sum() / n) if n else 0.0,
                boundary_deviation=dict(max_h_min=mx(dev) / h_min, median_h_min=med(dev[off]) / h_min,
                                        max_edge=mx(rel), median_edge=med(rel[off])))
