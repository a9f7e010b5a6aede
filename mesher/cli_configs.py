"""``mesher configs``: write the local configurations of a mesh's background triangles."""

from __future__ import annotations

import json

from .cli_common import add_domain_arguments, build_mesh


def add_parser(sub) -> None:
    p = sub.add_parser("configs", help="write the background triangle configurations as JSON")
    add_domain_arguments(p)
    p.add_argument("-o", "--output", metavar="FILE.json", required=True)
    p.set_defaults(run=run)


def run(args) -> int:
    from .configs import configurations

    m = build_mesh(args)
    cfg = configurations(m)
    with open(args.output, "w", encoding="utf-8") as fh:
        json.dump(cfg, fh, separators=(",", ":"))
        fh.write("\n")
    print(f"{len(cfg)} configurations written to {args.output}")
    return 0
