"""Surface-graded tetrahedra against the uniform and interior-graded meshes of the same h_min.

Inputs: the unit ball, a torus (R = 1, r = 0.4) and ``skimage.data.binary_blobs(64,
n_dim=3)`` (voxels, ``h`` in voxel units).  Meshers, in one process, side by side:

* ``uniform``: :func:`mesher.tet.mesh3d` (BCC lattice of cube side ``h_min``);
* ``interior``: ``mesh3d(graded=True)`` (surface at ``h_min``, graded inside; f on the whole
  finest lattice);
* ``surface``: :func:`mesher.tet.mesh_surface_graded` with the surface at ``h_min`` (f only at
  the octree's samples, the fill's vertices and the roots);
* ``surface-sized``: the same with ``size = h_min + g |x - p|`` (``p`` a point on the surface):
  the surface itself graded away from ``p``.

With ``--transition-clamp BETA`` the two surface-graded rows use the transition clamp rule
(``alpha`` then defaults to the certified (0.285112, 0.3, 0.398822), ``--balance`` corner
or edge, ``--split x|centred``), and a ``+ snap`` row is added; their bounds column is the
certificate's, checked exactly on each mesh.

Per row: tetrahedra, their ratio to ``uniform``, min/max dihedral (measured), the
certified bounds checked on the mesh (``-`` when none), f evaluations, median wall time of
``--repeats`` runs.

``--snap-table`` instead compares the snap-back variants under the certified ``T(beta)``
(``--betas``, corner balance, ``size = h + 0.5 |x - p|``): the clamp alone (``snap=False``),
the cut points snapped (``snap="cuts"``) and the default (verified warps of transition
vertices, then cut points): tetrahedra, dihedral angles, the boundary's accuracy from
``stats`` (off-surface fraction; max and median deviation of the off vertices along their
edges, of ``|e|`` and in ``h_min``), the exact distance to the surface for the ball and the
torus (boundary vertices, and the max over a 28-point barycentric grid of every boundary
triangle), median time; beside the graded mesh without any rule (same size field, no
bound) and the uniform-surface mesh at ``h_min`` and, for the same accuracy, at ``2, 4, 8
h_min``.

Usage: python scripts/bench_tet_surface.py [--repeats N] [--inputs ball,torus,blobs] [--h H] [--alpha A,F,B]
       [--warp-rule own|shortest|clamped] [--transition-clamp BETA [--balance B] [--split S]]
       python scripts/bench_tet_surface.py --snap-table [--inputs ...] [--hs 0.05,0.025] [--betas 0.4,0.46]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)  # run from a checkout


def _inputs(name, h):
    from mesher.tet import shapes

    if name == "ball":
        s = shapes.ball(radius=1.0)
        return s, s.bbox, h or 0.05, np.array([1.0, 0.0, 0.0]), 0.5
    if name == "torus":
        s = shapes.torus(major=1.0, minor=0.4)
        return s, s.bbox, h or 0.05, np.array([1.4, 0.0, 0.0]), 0.5
    if name == "blobs":
        from skimage.data import binary_blobs

        from mesher.tet.volume import VoxelFunction, volume_box

        vol = binary_blobs(64, n_dim=3, rng=0)
        dark = vol.astype(bool)
        f = VoxelFunction(dark)
        box = volume_box(dark.shape)
        # a surface point: the inside voxel nearest the volume's centre, moved to the surface
        idx = np.argwhere(dark)
        k = idx[np.argmin(((idx - 32) ** 2).sum(axis=1))]
        p = np.array([k[2] + 0.5, (dark.shape[1] - 1 - k[1]) + 0.5, k[0] + 0.5])
        return f, box, h or 1.0, p, 0.5
    raise SystemExit(f"unknown input {name!r}")


def _run(fn, repeats):
    times, m = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        m = fn()
        times.append(time.perf_counter() - t)
    return m, statistics.median(times)


UA = (0.285112, 0.3, 0.398822)


def _exact_distance(name, P):
    if name == "ball":
        return np.abs(np.linalg.norm(P, axis=1) - 1.0)
    if name == "torus":
        q = np.hypot(P[:, 0], P[:, 1]) - 1.0
        return np.abs(np.hypot(q, P[:, 2]) - 0.4)
    return None


def _surface_distance(name, m):
    """(max over boundary vertices, max over a barycentric grid of every boundary
    triangle) of the exact distance to the surface, or None without an exact distance."""
    tri = m.boundary_triangles()
    X = m.points[tri]
    bs = np.array([(i / 6, j / 6, 1 - i / 6 - j / 6) for i in range(7) for j in range(7 - i)])
    dv = _exact_distance(name, m.points[np.unique(tri)])
    if dv is None:
        return None
    S = np.einsum("bk,tkc->btc", bs, X).reshape(-1, 3)
    return float(dv.max()), float(_exact_distance(name, S).max())


def snap_table(args):
    from mesher.core.errors import InvertedError
    from mesher.tet import mesh_surface_graded

    print("| input | h_min | beta | mesher | tetrahedra | min / max dihedral | boundary vertices | off | "
          "deviation max / median (|e|) | (h_min) | distance: vertices / triangles (h_min) | median s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in args.inputs.split(","):
        hs = [None] if name == "blobs" else [float(x) for x in args.hs.split(",")]
        for h0 in hs:
            f, box, h, p, g = _inputs(name, h0)
            size = lambda x, y, z, p=p, g=g, h=h: h + g * np.sqrt(  # noqa: E731
                (x - p[0]) ** 2 + (y - p[1]) ** 2 + (z - p[2]) ** 2)
            runs = [(f"uniform surface at {k} h_min", None, 1,
                     lambda k=k: mesh_surface_graded(f, box, h * k, alpha=UA, balance="corner"))
                    for k in ((1, 2, 4, 8) if name != "blobs" else (1,))]
            runs.append(("graded, no rule (no bound certified)", None, args.repeats,
                         lambda: mesh_surface_graded(f, box, h, alpha=UA, balance="corner", size=size)))
            for beta in (float(x) for x in args.betas.split(",")):
                for label, sn in (("T(beta) clamp alone", False), ("+ snap cut points", "cuts"),
                                  ("+ snap, default (warps, cut points)", None)):
                    runs.append((label, beta, args.repeats, lambda beta=beta, sn=sn: mesh_surface_graded(
                        f, box, h, alpha=UA, balance="corner", size=size, transition_clamp=(beta,) * 3,
                        snap=sn)))
            for label, beta, reps, fn in runs:
                try:
                    m, sec = _run(fn, reps)
                except InvertedError as exc:
                    print(f"| {name} | {h} | - | {label} | refused: {exc.failing.size} inverted | | | | | | | |")
                    continue
                q = m.quality()
                st = m.stats
                d = st["boundary_deviation"]
                dist = _surface_distance(name, m)
                hh = m.h
                dtext = "-" if dist is None else f"{dist[0] / h:.3f} / {dist[1] / h:.3f}"
                print(f"| {name} | {h} | {'-' if beta is None else beta} | {label} | {q['tetrahedra']} | "
                      f"{q['min_dihedral']:.3f} / {q['max_dihedral']:.3f} | {st['boundary_vertices']} | "
                      f"{100 * st['boundary_off_surface']:.1f} % | {d['max_edge']:.3f} / {d['median_edge']:.3f} | "
                      f"{d['max_h_min'] * hh / h:.3f} / {d['median_h_min'] * hh / h:.3f} | {dtext} | {sec:.2f} |",
                      flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--inputs", default="ball,torus,blobs")
    ap.add_argument("--h", type=float, default=None)
    ap.add_argument("--alpha", default=None, help="alpha_axis,alpha_face,alpha_body of the surface-graded runs")
    ap.add_argument("--warp-rule", choices=("own", "shortest", "clamped"), default="own")
    ap.add_argument("--transition-clamp", type=float, default=None, metavar="BETA")
    ap.add_argument("--balance", choices=("edge", "corner"), default="edge")
    ap.add_argument("--split", choices=("x", "centred"), default="x")
    ap.add_argument("--snap-table", action="store_true", help="compare the snap-back variants (module notes)")
    ap.add_argument("--hs", default="0.05,0.025", help="with --snap-table: h_min of the ball and the torus")
    ap.add_argument("--betas", default="0.4,0.46", help="with --snap-table: certified betas")
    args = ap.parse_args(argv)
    if args.snap_table:
        return snap_table(args)
    from mesher.core.errors import InvertedError
    from mesher.tet import mesh3d, mesh_surface_graded
    from mesher.tet.surface import DEFAULT_ALPHA

    clamp = args.transition_clamp
    default = DEFAULT_ALPHA if clamp is None else (0.285112, 0.3, 0.398822)
    alpha = default if args.alpha is None else tuple(float(v) for v in args.alpha.split(","))
    wr = args.warp_rule
    sk = dict(alpha=alpha, warp_rule=wr, balance=args.balance, split=args.split)
    if clamp is not None:
        sk["transition_clamp"] = (clamp,) * 3
    print(f"surface-graded: {sk}")

    print("| input | h_min | mesher | tetrahedra | / uniform | min dihedral | max dihedral | bounds checked | "
          "f evaluations | median s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name in args.inputs.split(","):
        f, box, h, p, g = _inputs(name, args.h)
        size = lambda x, y, z, p=p, g=g, h=h: h + g * np.sqrt(  # noqa: E731
            (x - p[0]) ** 2 + (y - p[1]) ** 2 + (z - p[2]) ** 2)
        runs = [
            ("uniform", lambda: mesh3d(f, box, h)),
            ("interior", lambda: mesh3d(f, box, h, graded=True)),
            ("surface", lambda: mesh_surface_graded(f, box, h, **sk)),
            (f"surface-sized (size = h + {g} |x - p|)",
             lambda: mesh_surface_graded(f, box, h, size=size, **sk)),
        ]
        if clamp is not None:       # the default snaps back under a certified clamp
            runs[-1] = ("surface-sized, clamp alone (snap=False)", lambda: mesh_surface_graded(
                f, box, h, size=size, snap=False, **sk))
            runs.append(("surface-sized + snap (default)", lambda: mesh_surface_graded(
                f, box, h, size=size, **sk)))
        base = None
        for label, fn in runs:
            try:
                m, sec = _run(fn, args.repeats)
            except InvertedError as exc:
                print(f"| {name} | {h} | {label} | refused: {exc.failing.size} inverted tetrahedra "
                      f"(measured min {exc.mesh.quality()['min_dihedral']:.3f}) | | | | | |", flush=True)
                continue
            q = m.quality()
            n = q["tetrahedra"]
            base = base or n
            ev = m.stats["evaluations"]
            lo, hi = m.stats["dihedral_bounds"]
            bounds = "-" if lo == 0.0 and hi is None else f"[{lo}, {hi}]"
            print(f"| {name} | {h} | {label} | {n} | {n / base:.3f} | {q['min_dihedral']:.3f} | "
                  f"{q['max_dihedral']:.3f} | {bounds} | {ev} | {sec:.2f} |", flush=True)


if __name__ == "__main__":
    main()
