"""Benchmark: the unit disk refined everywhere on its boundary, against Triangle.

For each size the mesher meshes the unit disk (boundary refined to h_min
everywhere) and Triangle meshes the same disk given as a polygon with the same
boundary spacing (``pq30``).  Printed per size: output triangles, median wall
time over repeats, triangles per second, time per triangle relative to
Triangle's, and peak traced memory (tracemalloc, separate run) per output
triangle.

Usage: python scripts/bench.py [--quick] [--repeats N]
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import sys
import time
import tracemalloc

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # run from a checkout

import mesher
from mesher import shapes

SIZES = [5e-4, 2.5e-4, 1.25e-4, 6.25e-5]


def _median_time(fn, repeats):
    times = []
    out = None
    for _ in range(repeats):
        gc.collect()
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
        del out
    return statistics.median(times)


def _peak(fn):
    gc.collect()
    tracemalloc.start()
    try:
        out = fn()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return out, peak


def triangle_disk(h):
    import triangle

    n = max(16, int(round(2 * np.pi / h)))
    th = np.arange(n) * (2 * np.pi / n)
    v = np.stack([np.cos(th), np.sin(th)], axis=1)
    seg = np.stack([np.arange(n), (np.arange(n) + 1) % n], axis=1)
    return triangle.triangulate({"vertices": v, "segments": seg}, "pq30")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="two smallest sizes only")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    sizes = SIZES[:2] if args.quick else SIZES
    disk = shapes.disk((0.0, 0.0), 1.0)
    box = disk.bbox
    try:
        import triangle  # noqa: F401

        have_triangle = True
    except ImportError:
        have_triangle = False
        print("triangle is not installed: Triangle columns left empty (pip install triangle)")

    header = (
        f"{'h_min':>9} {'triangles':>10} {'time s':>8} {'tri/s':>10} {'min deg':>8} {'B/tri':>6} | "
        f"{'Triangle tris':>13} {'time s':>8} {'tri/s':>10} | {'ratio':>5}"
    )
    print(header)
    print("-" * len(header))
    for h in sizes:
        run = lambda: mesher.mesh(disk, box, h)  # noqa: E731
        m, peak = _peak(run)
        n = m.triangles.shape[0]
        min_angle = float(m.angles().min())
        del m
        t = _median_time(run, args.repeats)
        line = f"{h:9.3g} {n:10d} {t:8.3f} {n / t:10.0f} {min_angle:8.3f} {peak / n:6.0f} | "
        if have_triangle:
            r = triangle_disk(h)
            nt = r["triangles"].shape[0]
            del r
            tt = _median_time(lambda: triangle_disk(h), args.repeats)
            ratio = (t / n) / (tt / nt)
            line += f"{nt:13d} {tt:8.3f} {nt / tt:10.0f} | {ratio:5.2f}"
        print(line, flush=True)
    print("ratio = mesher time per triangle / Triangle time per triangle (target <= 2)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
