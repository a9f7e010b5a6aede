"""P1 finite elements on the unit disk: -Δu = 1, u = 0 on the boundary.

The exact solution is u = (1 - r²) / 4.  The mesher's boundary vertices lie on the
circle (cut points and warped vertices are roots of f), so the mesh is an inscribed
polygon Ω_h ⊂ Ω whose boundary is at most about h_b²/8 inside the circle (h_b: boundary
edge length); u is about that much / 2 on ∂Ω_h, so the geometric error is O(h²), the same
order as the P1 error: rate 2 is reachable.  Errors are measured on Ω_h:
the L2 norm of u - u_h by quadrature with u evaluated exactly at the quadrature points,
and the largest nodal error; "gap" is how far the boundary edges' midpoints are inside
the circle (the geometric error; u is about gap / 2 there).

Needs scikit-fem (``pip install -e ".[fem]"``).  Run: ``python examples/poisson_disk.py``.
"""

from __future__ import annotations

import math
import sys

import numpy as np

import mesher
from mesher import shapes


def exact(x, y):
    return (1.0 - x**2 - y**2) / 4.0


def solve(h_min: float, h_max=None) -> dict:
    """Mesh the unit disk, solve, and return sizes and errors."""
    from skfem import Basis, BilinearForm, ElementTriP1, Functional, LinearForm, MeshTri, condense
    from skfem import solve as fem_solve
    from skfem.helpers import dot, grad

    disk = shapes.disk((0.0, 0.0), 1.0)
    m = mesher.mesh(disk, disk.bbox, h_min, h_max=h_max)
    fm = MeshTri(np.ascontiguousarray(m.points.T), np.ascontiguousarray(m.triangles.T))
    basis = Basis(fm, ElementTriP1(), intorder=4)

    @BilinearForm
    def laplace(u, v, w):
        return dot(grad(u), grad(v))

    @LinearForm
    def one(v, w):
        return 1.0 * v

    @Functional
    def sq_error(w):
        return (w["uh"] - exact(w.x[0], w.x[1])) ** 2

    A, b = laplace.assemble(basis), one.assemble(basis)
    uh = fem_solve(*condense(A, b, D=fm.boundary_nodes()))
    l2 = math.sqrt(sq_error.assemble(basis, uh=basis.interpolate(uh)))
    nodal = float(np.abs(uh - exact(m.points[:, 0], m.points[:, 1])).max())
    # the largest leaf that carries an output triangle (leaves outside the disk are left coarse)
    side = m.tree.size[m.background_leaf[m.triangle_source]] * m.tree.unit
    # geometric error: how far inside the circle the boundary edges' midpoints are
    # (max |u| on the mesh boundary is about half of it, and bounds its effect on u_h)
    e = m.boundary_edges()
    mid = 0.5 * (m.points[e[:, 0]] + m.points[e[:, 1]])
    gap = float((1.0 - np.hypot(mid[:, 0], mid[:, 1])).max())
    return {
        "h_min": h_min,
        "gap": gap,
        "h_max": h_max,
        "triangles": int(m.triangles.shape[0]),
        "largest_leaf": float(side.max()),
        "l2": l2,
        "nodal": nodal,
        "min_angle": float(m.angles().min()),
    }


def rates(rows) -> list:
    """Observed L2 rates between consecutive rows, log(e1/e2) / log(h1/h2)."""
    return [math.log(a["l2"] / b["l2"]) / math.log(a["h_min"] / b["h_min"]) for a, b in zip(rows, rows[1:])]


def table(h_mins, ratio=None) -> list:
    """Rows for h_max = ratio * h_min (``None``: no size control)."""
    return [solve(h, None if ratio is None else ratio * h) for h in h_mins]


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    n = int(args[0]) if args else 5
    h_mins = [0.1 / 2**k for k in range(n)]
    for ratio in (None, 4):
        rows = table(h_mins, ratio)
        r = rates(rows)
        print(f"h_max = {'None (boundary grading only)' if ratio is None else f'{ratio} h_min'}")
        print(f"{'h_min':>9} {'largest leaf':>12} {'triangles':>9} {'L2 error':>10} {'rate':>5} "
              f"{'nodal max':>10} {'gap':>9} {'min angle':>9}")
        for k, row in enumerate(rows):
            rate = f"{r[k - 1]:5.2f}" if k else "    -"
            print(f"{row['h_min']:9.6f} {row['largest_leaf']:12.6f} {row['triangles']:9d} "
                  f"{row['l2']:10.3e} {rate} {row['nodal']:10.3e} {row['gap']:9.2e} {row['min_angle']:9.4f}")
        print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
