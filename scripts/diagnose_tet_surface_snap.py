"""Where the surface-graded boundary stays off the surface after the snap-back, and why.

For graded balls and tori under the transition clamp rule ``T(beta)`` (certified settings:
alpha (0.285112, 0.3, 0.398822), corner balance, ``size = h + 0.5 |x - p|``), with the
mesher's snap (``--snap`` to choose it, default the mesher's own default), each boundary
vertex's distance to the exact surface is measured (off when above ``1e-6 h_min``). Each
cut point still off is then moved alone the whole way to its true cut point on the
returned mesh, and the tetrahedra containing it are classified (float dihedrals): which
bound fails (orientation, min, max) and which template kind the failing tetrahedron comes
from; plus the edge class of the cut point and whether an end is a transition vertex.

Usage: python scripts/diagnose_tet_surface_snap.py [--inputs ball,torus] [--h 0.05,0.025]
       [--beta 0.46] [--snap default|off|on|cuts] [--snap-bounds LO HI]
"""

from __future__ import annotations

import argparse
import os
import sys
from collections import Counter

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)  # run from a checkout

UA = (0.285112, 0.3, 0.398822)


def exact_distance(name, P):
    if name == "ball":
        return np.abs(np.linalg.norm(P, axis=1) - 1.0)
    q = np.hypot(P[:, 0], P[:, 1]) - 1.0
    return np.abs(np.hypot(q, P[:, 2]) - 0.4)


def boundary_report(name, m):
    """``(boundary vertices, off, max and median distance in h_min, of |e|)`` where ``|e|``
    is the edge of the cut point (lattice and warped vertices: their own nearest edge is not
    needed, they are on the surface or counted with |e| = h_min)."""
    from mesher.tet.mesh import POINT_CUT

    bv = m.boundary_vertices()
    d = exact_distance(name, m.points[bv])
    off = d > 1e-6 * m.h
    e = m.stats["diagnostics"]["cut_edges"]
    g = m.grid
    L = np.full(bv.size, 2.0)           # lattice units (h_min / 2); h_min for non-cut points
    cut = m.point_kind[bv] == POINT_CUT
    src = m.point_source[bv][cut]
    L[cut] = np.linalg.norm((g[e[src, 1]] - g[e[src, 0]]).astype(float), axis=1)
    rel = d / (L * m.h / 2)
    dh = d / m.h
    med = lambda a: float(np.median(a)) if a.size else 0.0  # noqa: E731
    return dict(boundary=int(bv.size), off=int(off.sum()), frac=float(off.mean()),
                max_h=float(dh.max()), med_h=med(dh[off]), max_e=float(rel.max()), med_e=med(rel[off]))


def why(name, m, lo, hi):
    """Classify every cut point still off: its tetrahedra at its true cut point."""
    from mesher.tet.mesh import POINT_CUT
    from mesher.tet.surface.fill import KINDS
    from mesher.tet.surface.refine import TRANSITION
    from mesher.tet.verify import dihedral_angles, orientation6

    diag = m.stats["diagnostics"]
    e, t = diag["cut_edges"], diag["t"]
    g = m.grid
    world = np.asarray(m.lattice_origin) + (m.h / 2) * g.astype(float)
    kind_t = m.stats["template_kind"]
    trans_v = np.zeros(g.shape[0], dtype=bool)
    trans_v[m.background[np.isin(kind_t, TRANSITION)].ravel()] = True
    cut = np.flatnonzero(m.point_kind == POINT_CUT)
    src = m.point_source[cut]
    true = world[e[src, 0]] + (world[e[src, 1]] - world[e[src, 0]]) * t[src][:, None]
    off = np.linalg.norm(m.points[cut] - true, axis=1) > 1e-6 * m.h
    pts, tgt, srcs = cut[off], true[off], src[off]
    T = m.tetrahedra
    where = np.full(m.points.shape[0], -1)
    where[pts] = np.arange(pts.size)
    r, c = np.nonzero(where[T] >= 0)
    k = where[T[r, c]]
    P = m.points[T[r]]                                   # (rows, 4, 3)
    P[np.arange(r.size), c] = tgt[k]
    flat = P.reshape(-1, 3)
    ids = np.arange(4 * r.size).reshape(-1, 4)
    vol = orientation6(flat, ids)
    D = dihedral_angles(flat, ids)
    fail_o = vol <= 0
    fail_min = ~fail_o & (D.min(axis=1) < lo)
    fail_max = ~fail_o & (D.max(axis=1) > hi)
    bad = fail_o | fail_min | fail_max
    pt_bad = np.zeros(pts.size, dtype=bool)
    np.logical_or.at(pt_bad, k, bad)
    reason = Counter()
    for label, mask in (("orientation", fail_o), ("min", fail_min), ("max", fail_max)):
        reason[label] = int(np.unique(k[mask]).size)
    tk = Counter(KINDS[x] for x in kind_t[m.tet_source[r[bad]]])
    cls = np.abs(g[e[srcs, 1]] - g[e[srcs, 0]])
    cls = (cls > 0).sum(axis=1) - 1
    ends = trans_v[e[srcs, 0]].astype(int) + trans_v[e[srcs, 1]]
    return dict(off_cuts=int(pts.size), feasible_alone=int((~pt_bad).sum()), reasons=dict(reason),
                failing_tet_kinds=dict(tk.most_common()),
                edge_class=dict(Counter(("axis", "face", "body")[x] for x in cls[pt_bad]).most_common()),
                transition_ends=dict(Counter(int(x) for x in ends[pt_bad])))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--inputs", default="ball,torus")
    ap.add_argument("--h", default="0.05,0.025")
    ap.add_argument("--beta", type=float, default=0.46)
    ap.add_argument("--snap", choices=("default", "off", "on", "cuts"), default="default")
    ap.add_argument("--snap-bounds", type=float, nargs=2, default=None, metavar=("LO", "HI"),
                    help="bounds tighter than the certificate's for the snap-back's moves")
    args = ap.parse_args(argv)
    from mesher.tet import mesh_surface_graded, shapes

    for name in args.inputs.split(","):
        s = shapes.ball() if name == "ball" else shapes.torus(major=1.0, minor=0.4)
        p = np.array([1.0, 0, 0]) if name == "ball" else np.array([1.4, 0, 0])
        for h in (float(x) for x in args.h.split(",")):
            size = lambda x, y, z, p=p, h=h: h + 0.5 * np.sqrt(  # noqa: E731
                (x - p[0]) ** 2 + (y - p[1]) ** 2 + (z - p[2]) ** 2)
            kw = dict(alpha=UA, balance="corner", size=size, transition_clamp=(args.beta,) * 3)
            if args.snap != "default":
                kw["snap"] = "cuts" if args.snap == "cuts" else args.snap == "on"
            if args.snap_bounds:
                kw["snap_bounds"] = tuple(args.snap_bounds)
            m = mesh_surface_graded(s, s.bbox, h, **kw)
            lo, hi = args.snap_bounds or m.stats["dihedral_bounds"]
            q = m.quality()
            print(f"{name} h_min {h} beta {args.beta}: {q['tetrahedra']} tets, "
                  f"{q['min_dihedral']:.4f} / {q['max_dihedral']:.4f} deg, bounds [{lo}, {hi}]")
            print("  boundary:", boundary_report(name, m), "transition warps:",
                  m.stats.get("transition_warps"), "refused:", m.stats.get("transition_warps_rejected"))
            print("  still off, moved alone to the surface:", why(name, m, lo, hi))


if __name__ == "__main__":
    main()
