"""Arguments shared by the subcommands that build a mesh."""

from __future__ import annotations

import argparse


__all__ = ["add_domain_arguments", "build_mesh", "certified_bound"]


def add_domain_arguments(p: argparse.ArgumentParser) -> None:
    from .shapes import BUILTIN

    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--shape", choices=sorted(BUILTIN), help="a built-in domain")
    src.add_argument("--image", metavar="FILE", help="an image file (inside = darker than --level)")
    p.add_argument("--level", type=float, default=128.0, help="image threshold (default 128)")
    p.add_argument("--h-min", type=float, default=None,
                   help="smallest leaf side (default: box size / 64 for shapes, 1 pixel for images)")
    p.add_argument("--alpha", type=float, default=0.309017, help="warping parameter in (0, 1/2)")
    p.add_argument("--balance", choices=("corner", "edge"), default="corner")
    p.add_argument("--keep-all-zero", action="store_true",
                   help="keep all-zero triangles whose centroid is inside")
    p.add_argument("--point-spacing", type=float, default=1.0,
                   help="refine with one boundary point per cell of about this many h_min")
    p.add_argument("--max-leaves", type=int, default=None, help="leaf budget")


def build_mesh(args):
    from .api import DEFAULT_MAX_LEAVES, mesh, mesh_image
    from .shapes import BUILTIN

    kw = dict(
        alpha=args.alpha,
        balance=args.balance,
        keep_all_zero=args.keep_all_zero,
        point_spacing=args.point_spacing,
        max_leaves=args.max_leaves if args.max_leaves is not None else DEFAULT_MAX_LEAVES,
    )
    if args.image is not None:
        return mesh_image(args.image, args.level, h_min=args.h_min if args.h_min is not None else 1.0, **kw)
    shape = BUILTIN[args.shape]()
    b = shape.bbox
    h = args.h_min if args.h_min is not None else max(b[2] - b[0], b[3] - b[1]) / 64
    return mesh(shape, b, h, **kw)


def certified_bound(alpha: float, balance: str, keep_all_zero: bool) -> tuple[str, float | None]:
    """The prover's certified minimum angle for these settings, as text and degrees."""
    try:
        from prover import bound_for
    except ImportError:
        return "bound: n/a", None
    try:
        b = bound_for(alpha, balance=balance, keep_all_zero=keep_all_zero)
    except NotImplementedError:
        return "bound: n/a", None
    if b is None or b.degrees is None:
        return "bound: none (no positive bound certified for this alpha)", None
    # theta has six decimals exactly; never print it rounded up
    return f"certified bound: {b.degrees:.6f}°", float(b.degrees)
