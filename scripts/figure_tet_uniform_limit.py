"""Draw the configurations attaining a uniform 3D certificate's minimum and maximum dihedral
angle.

A certificate of ``certificates/tet/`` names, in ``limiting.min`` and ``limiting.max``, the
family, the edge and the box parameters where the float screen of its families found the
least and the largest dihedral angle (docs/tet-certificate-format.md).  For each, the figure
shows the BCC background tetrahedron the family's vertices are defined on (grey edges), each
moving vertex's segment (a cut point's ``t`` range on its edge, a warped vertex's ``s``
range along its lattice edge; thick, light), the output tetrahedron at those parameters
(red faces), and the edge of the extreme angle (thick black).  The angle in each title is
recomputed here from the vertices and must agree with the certificate's float value to
1e-5 degrees (else the script fails); the certified bounds are the claim's exact ones.

Usage: python scripts/figure_tet_uniform_limit.py CERTIFICATE.json OUT.png
"""

from __future__ import annotations

import json
import os
import sys
from fractions import Fraction
from itertools import combinations

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)  # run from a checkout


def placed(family: dict, params, alpha_long: Fraction, alpha_short: Fraction):
    """The family's four vertices at the box parameters ``params`` (one per moving vertex,
    in vertex order), and each vertex's segment ``(A, B)`` (``A == B`` when fixed)."""
    import numpy as np

    from prover.tet.geometry import segment

    segments, points, axis = [], [], 0
    for desc in family["vertices"]:
        a, b = (np.array([float(c) for c in end]) for end in segment(
            (desc[0], *(tuple(p) for p in desc[1:])), alpha_long, alpha_short))
        u = 0.0
        if desc[0] != "fix":
            u, axis = float(params[axis]), axis + 1
        segments.append((a, b))
        points.append(a + u * (b - a))
    if axis != len(params):
        raise SystemExit(f"family {family['id']}: {len(params)} parameters for {axis} moving vertices")
    return np.array(points), segments


def base_points(family: dict) -> list:
    """The lattice points the family's vertices are defined from: each vertex's point and
    a cut point's far end (the BCC tetrahedron of the case)."""
    out = []
    for desc in family["vertices"]:
        for p in (desc[1:] if desc[0] == "cut" else desc[1:2]):
            if tuple(p) not in out:
                out.append(tuple(p))
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        raise SystemExit(__doc__.strip().splitlines()[-1])
    path, out = argv
    with open(path, encoding="utf-8") as fh:
        cert = json.load(fh)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from prover.tet.geometry import EDGES, dihedrals

    al, as_ = (Fraction(cert["model"][k]) for k in ("alpha_long", "alpha_short"))
    families = {f["id"]: f for f in cert["families"]}
    claim = cert["claim"]
    fig = plt.figure(figsize=(8.4, 4.6))
    for k, which in enumerate(("min", "max")):
        lim = cert["limiting"][which]
        family = families[lim["family"]]
        P, segments = placed(family, lim["params"], al, as_)
        i, j = EDGES[lim["edge"]][:2]
        angle = float(dihedrals(P)[lim["edge"]])
        if abs(angle - lim["angle_deg_float"]) > 1e-5:
            raise SystemExit(f"{lim['family']}: the angle at edge {lim['edge']} is {angle:.6f} deg, "
                             f"not the certificate's {lim['angle_deg_float']}")
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        base = np.array(base_points(family), dtype=float)
        for a, b in combinations(range(len(base)), 2):
            ax.plot(*base[[a, b]].T, color="0.6", lw=0.9)
        ax.scatter(*base.T, color="0.35", s=18, depthshade=False)
        for desc, (a, b) in zip(family["vertices"], segments):
            if desc[0] != "fix":
                ax.plot(*np.array([a, b]).T, color={"cut": "tab:blue", "zero": "tab:green"}[desc[0]],
                        lw=4.0, alpha=0.45, solid_capstyle="butt")
        faces = [P[list(f)] for f in combinations(range(4), 3)]
        ax.add_collection3d(Poly3DCollection(faces, facecolor=(0.85, 0.2, 0.2, 0.3),
                                             edgecolor="tab:red", lw=1.0))
        ax.plot(*P[[i, j]].T, color="k", lw=2.6)
        for n, (desc, p) in enumerate(zip(family["vertices"], P)):
            ax.scatter(*p, color="tab:red", s=16, depthshade=False)
            ax.text(*p, f" {n}:{desc[0]}", fontsize=8)
        bound = claim["min_dihedral_deg"] if which == "min" else claim["max_dihedral_deg"]
        u = ", ".join(f"{x:g}" for x in lim["params"])
        ax.set_title(f"{which}imum: family {lim['family']}, u = ({u}), edge {i}{j}\n"
                     f"{angle:.4f}° here (certified {'≥' if which == 'min' else '≤'} {bound}°)",
                     fontsize=9)
        ax.set_axis_off()
        ax.view_init(elev=20, azim=-62)
    fig.suptitle(f"{os.path.basename(path)}: blue = cut point's range, green = warped vertex's "
                 "range, black = the extreme angle's edge", fontsize=8, y=0.99)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.84, wspace=0.0)
    fig.savefig(out, dpi=110, metadata={"Software": None})
    print(out)


if __name__ == "__main__":
    main()
