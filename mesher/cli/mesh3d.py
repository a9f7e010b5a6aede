"""``mesher mesh3d``: a tetrahedral mesh by isosurface stuffing, written and summarised.

Output paths are checked (extension, directory) and the input (expression, volume file)
is read before any work; files are written under temporary names and renamed at the end,
so a failure leaves nothing behind.  Bad input: one line on stderr, exit status 2.
"""

from __future__ import annotations

import argparse

from ..core.errors import MeshError

__all__ = ["add_parser", "run", "summary"]


def add_parser(sub) -> None:
    from .common import add_progress_argument
    from ..tet.api import DEFAULT_ALPHA_LONG, DEFAULT_ALPHA_SHORT
    from ..tet.shapes import BUILTIN3

    p = sub.add_parser("mesh3d", help="tetrahedral mesh of a 3D domain (isosurface stuffing)")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--shape", choices=sorted(BUILTIN3), help="a built-in domain")
    src.add_argument("--expr", metavar="TEXT",
                     help='a cut function of x, y and z, inside where it is < 0, e.g. '
                          '"x**2 + y**2 + z**2 - 1" (numbers, x, y, z, pi, e, + - * / ** %%, '
                          'sqrt sin cos exp log abs hypot atan2 min max ...); needs --bbox')
    src.add_argument("--volume", metavar="FILE.npy",
                     help="a 3-D array (planes, rows, columns) saved with numpy.save; inside "
                          "= voxels darker than --level")
    p.add_argument("--bbox", type=float, nargs=6, metavar=("X0", "Y0", "Z0", "X1", "Y1", "Z1"),
                   help="the box to mesh in (required with --expr; default: the shape's)")
    p.add_argument("--level", type=float, default=0.5,
                   help="volume threshold (default 0.5: inside are the False voxels of a boolean "
                        "array, the True ones with --invert)")
    p.add_argument("--invert", action="store_true", help="for volumes: inside = lighter than --level")
    p.add_argument("--h", type=float, default=None,
                   help="lattice cube side (default: the box's largest side / 32 for shapes and "
                        "expressions, 1 voxel for volumes)")
    p.add_argument("--alpha-long", type=float, default=DEFAULT_ALPHA_LONG,
                   help=f"warping parameter of long edges (default {DEFAULT_ALPHA_LONG})")
    p.add_argument("--alpha-short", type=float, default=DEFAULT_ALPHA_SHORT,
                   help=f"warping parameter of short edges (default {DEFAULT_ALPHA_SHORT})")
    p.add_argument("--all-zero", choices=("drop", "keep"), default="drop",
                   help="tetrahedra whose four vertices are on the surface (default drop)")
    p.add_argument("--graded", action="store_true",
                   help="interior grading: finest cubes along the surface, octree leaves inside")
    p.add_argument("--max-level", type=int, default=3,
                   help="with --graded: largest leaf side 2**LEVEL * h (default 3)")
    p.add_argument("--surface-graded", action="store_true",
                   help="an octree graded on the surface itself (mesher.tet.mesh_surface_graded; "
                        "--h is h_min; a dihedral bound is certified with --transition-clamp only)")
    p.add_argument("--surface-alpha", type=float, nargs=3, default=None, metavar=("AXIS", "FACE", "BODY"),
                   help="with --surface-graded: warping parameters of the three edge classes")
    p.add_argument("--surface-warp", choices=("own", "shortest", "clamped"), default=None,
                   help="with --surface-graded: the model's violation variant A, B or C (default own)")
    p.add_argument("--balance", choices=("edge", "corner"), default="edge",
                   help="with --surface-graded: 2:1 balance mode (default edge)")
    p.add_argument("--size", type=float, default=None,
                   help="with --surface-graded: wanted leaf side (the surface refined only to it)")
    p.add_argument("--h-max", type=float, default=None,
                   help="with --surface-graded: largest leaf side where the domain is")
    p.add_argument("--transition-clamp", type=float, default=None, metavar="BETA",
                   help="with --surface-graded: the transition clamp rule (transition vertices never warp, "
                        "their cut points at t >= BETA; the boundary leaves the surface there by at most "
                        "BETA of the edge, until --snap brings it back); certified for BETA 0.398822 0.4 "
                        "0.45 0.455506 0.46 with --balance corner (0.46 also edge); default alpha then "
                        "(0.285112, 0.3, 0.398822)")
    p.add_argument("--split", choices=("x", "centred"), default=None,
                   help="with --surface-graded: transition fill of a split face (default x, Labelle & "
                        "Shewchuk's; centred certified at BETA 0.45, corner and edge balance)")
    p.add_argument("--snap", action=argparse.BooleanOptionalAction, default=None,
                   help="with --transition-clamp: warp transition vertices onto the surface and move "
                        "clamped cut points back towards it wherever the certified bounds still hold "
                        "(each move checked exactly on the floats; on by default when a certificate "
                        "covers the settings, --no-snap keeps the clamped boundary)")
    p.add_argument("--max-vertices", type=int, default=None, help="lattice vertex budget")
    p.add_argument("-o", "--output", metavar="FILE", help="write the mesh (.msh .vtu .vtk)")
    add_progress_argument(p)
    p.set_defaults(run=run)


#: ``--transition-clamp``'s default alpha: the uniform certificate's (axis, -, body) that the
#: surface certificates rely on (the face value is unused by the rule).
CLAMP_ALPHA = (0.285112, 0.3, 0.398822)


def _bounds_text(m) -> str:
    lo, hi = m.stats["dihedral_bounds"]
    if lo == 0.0 and hi is None:
        return "dihedral bounds: none certified for these settings (orientation checked)"
    hi_text = f"{hi:.6f}°" if hi is not None else "180°"
    return f"certified dihedral bounds: [{lo:.6f}°, {hi_text}] (checked on the output)"


def summary(m) -> str:
    q = m.quality()
    return (f"tetrahedra: {q['tetrahedra']}  vertices: {q['vertices']}  "
            f"min dihedral: {q['min_dihedral']:.4f}°  max dihedral: {q['max_dihedral']:.4f}°  "
            f"volume: {q['volume']:.6g}  boundary components: {len(m.boundary_components())}  "
            f"{_bounds_text(m)}")


def _inputs(args):
    """Everything checkable before meshing: ``(f, box, volume)``."""
    if args.invert and args.volume is None:
        raise MeshError("--invert applies to --volume only")
    if args.expr is not None:
        from ..core.expr import parse_expr

        if args.bbox is None:
            raise MeshError("--expr needs --bbox X0 Y0 Z0 X1 Y1 Z1")
        return parse_expr(args.expr, variables=("x", "y", "z")), tuple(args.bbox), None
    if args.volume is not None:
        from ..tet.volume import load_volume

        if args.bbox is not None:
            raise MeshError("--bbox does not apply to --volume (the box is the volume's)")
        return None, None, load_volume(args.volume)
    from ..tet.shapes import BUILTIN3

    s = BUILTIN3[args.shape]()
    return s, tuple(args.bbox) if args.bbox is not None else s.bbox, None


def run(args) -> int:
    from ..core.progress import Ticker, wanted
    from ..tet.api import DEFAULT_MAX_VERTICES, mesh3d, mesh_volume
    from ..tet.io import check_path3

    out = check_path3(args.output) if args.output else None
    f, box, vol = _inputs(args)
    if not args.surface_graded:
        for name in ("surface_alpha", "surface_warp", "size", "h_max", "transition_clamp", "split"):
            if getattr(args, name) is not None:
                raise MeshError(f"--{name.replace('_', '-')} applies to --surface-graded only")
        if args.snap is not None:
            raise MeshError(f"--{'' if args.snap else 'no-'}snap applies to --surface-graded "
                            f"--transition-clamp only")
    elif args.graded:
        raise MeshError("--graded and --surface-graded exclude each other")
    if args.surface_graded:
        return _run_surface(args, out, f, box, vol)
    kw = dict(alpha_long=args.alpha_long, alpha_short=args.alpha_short, all_zero=args.all_zero,
              max_vertices=args.max_vertices if args.max_vertices is not None else DEFAULT_MAX_VERTICES,
              graded=args.graded, max_level=args.max_level)
    with Ticker(wanted(args.progress), phase="meshing") as tick:
        if vol is not None:
            h = args.h if args.h is not None else 1.0
            if args.invert:
                m = mesh_volume(-vol, -args.level, h=h, **kw)
            else:
                m = mesh_volume(vol, args.level, h=h, **kw)
        else:
            h = args.h if args.h is not None else max(box[3] - box[0], box[4] - box[1], box[5] - box[2]) / 32
            m = mesh3d(f, box, h, **kw)
        _write(m, out, tick)
    print(summary(m))
    return 0


def _run_surface(args, out, f, box, vol) -> int:
    """``--surface-graded``: :func:`mesher.tet.mesh_surface_graded` on the same inputs."""
    from ..core.progress import Ticker, wanted
    from ..tet.bounds import certified_surface_bounds
    from ..tet.surface import DEFAULT_ALPHA, mesh_surface_graded

    clamp = args.transition_clamp
    alpha = tuple(args.surface_alpha) if args.surface_alpha else (
        CLAMP_ALPHA if clamp is not None else DEFAULT_ALPHA)
    kw = dict(alpha=alpha, balance=args.balance, size=args.size, h_max=args.h_max,
              warp_rule=args.surface_warp or "own", split=args.split or "x")
    if clamp is not None:
        kw["transition_clamp"] = (clamp,) * 3
    if args.snap is not None:
        if clamp is None:
            raise MeshError(f"--{'' if args.snap else 'no-'}snap needs --transition-clamp")
        if args.snap and certified_surface_bounds(alpha[0], alpha[2], (clamp,) * 3, args.balance,
                                                  kw["split"]) is None:
            raise MeshError(f"--snap keeps a certified bound, and no certificate covers --transition-clamp "
                            f"{clamp} with alpha {alpha}, --balance {args.balance}, --split {kw['split']} "
                            f"(see certificates/tet/surface/)")
        kw["snap"] = args.snap                    # default (None): on when a certificate covers the settings
    if vol is not None:
        from ..tet.volume import VoxelFunction, dark_voxels, volume_box

        dark = dark_voxels(-vol, -args.level) if args.invert else dark_voxels(vol, args.level)
        f, box = VoxelFunction(dark), volume_box(dark.shape)
        h = args.h if args.h is not None else 1.0
    else:
        h = args.h if args.h is not None else max(box[3] - box[0], box[4] - box[1], box[5] - box[2]) / 32
    with Ticker(wanted(args.progress), phase="meshing") as tick:
        m = mesh_surface_graded(f, box, h, **kw)
        _write(m, out, tick)
    print(summary(m))
    print(boundary_text(m))
    return 0


def boundary_text(m) -> str:
    """The surface-graded boundary's accuracy (``stats["boundary_*"]``)."""
    st = m.stats
    d = st["boundary_deviation"]
    snap = {None: "off", "all": "warps and cut points", "cuts": "cut points"}[st["snap"]]
    return (f"boundary: {st['boundary_vertices']} vertices, {100 * st['boundary_off_surface']:.1f}% off the "
            f"surface (along their edges: max {d['max_edge']:.3f} |e| = {d['max_h_min']:.3f} h_min, median "
            f"of the off ones {d['median_edge']:.3f} |e|); snap-back: {snap} ({st['transition_warps']} "
            f"transition vertices warped, {st['snapped']} cut points snapped)")


def _write(m, out, tick) -> None:
    """Write ``m`` to ``out`` (if given) through a staged file, the ticker in its writing phase."""
    from ..core.atomic import Staged

    if out:
        tick.phase("writing")
        with Staged() as st:
            m.write(out, staged=st)
