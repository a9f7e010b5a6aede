"""``mesher mesh``: mesh a built-in shape or an image, write it, print its quality."""

from __future__ import annotations

from .cli_common import add_domain_arguments, build_mesh, certified_bound


def add_parser(sub) -> None:
    p = sub.add_parser("mesh", help="mesh a domain and print a quality summary")
    add_domain_arguments(p)
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write the mesh (.vtu, .msh, .xdmf, .node/.ele)")
    p.add_argument("--png", metavar="FILE", help="write a picture of the mesh")
    p.set_defaults(run=run)


def summary(m, bound_text: str) -> str:
    q = m.quality()
    return (
        f"triangles: {q['triangles']}  vertices: {q['vertices']}  "
        f"min angle: {q['min_angle']:.4f}°  max angle: {q['max_angle']:.4f}°  {bound_text}"
    )


def run(args) -> int:
    m = build_mesh(args)
    if args.output:
        m.write(args.output)
    if args.png:
        from .figures import save_mesh_png

        save_mesh_png(m, args.png)
    text, _ = certified_bound(m.alpha, m.balance, m.keep_all_zero)
    print(summary(m, text))
    return 0
