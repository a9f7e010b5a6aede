#!/usr/bin/env python3
"""Translate a certificate's JSON into a Coq file stating and proving its theorem.

Usage: ``python3 coq/gen.py CERTIFICATE.json OUT_DIR`` writes ``OUT_DIR/<name>.v`` (the
name is the file's stem with ``-`` and ``.`` as ``_``) and prints its path.

The translation is part of the trusted base, so it is literal: alpha, the threshold's
degrees and tangent, the all-zero policy, each configuration's triangle and edge lists,
and each case's three vertices (kind, point, warp edge or far end, and segment) are copied
as exact rationals ``p # q``, in the JSON's order; nothing is computed (each distinct
point and each distinct edge list is written once, as a named definition, which makes the
file several times faster for Coq to read).  Coq checks the case list as written: every
output triangle it derives from the configurations must be a listed case, and every
listed case's segments must be alpha's.  Other top-level keys (``sha256``, ``bound``,
``upper``, ...) are not read; the header quotes the sha256 as given.  Only the standard
model is translated (the stencil and quad rule of ``Spec.v``); any other model is
refused.  Standard library only.
"""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

FORMAT = "gradedmesh-certificate/1"
STENCIL = ("walk the background triangle's vertices counter-clockwise from the right-angle "
           "vertex; emit a vertex whose sign is <= 0, and the cut point of each edge whose "
           "end signs are strictly opposite; three points form the output triangle, fewer "
           "give none, four form a quadrilateral")
QUAD_RULE = ("+ at an acute vertex: join the right-angle vertex to the cut point on the "
             "hypotenuse; + at the right-angle vertex: join the vertex after it to the cut "
             "point of the edge from the vertex before it")
MODEL_KEYS = {"alpha", "balance", "all_zero", "stencil", "quad_rule"}
RATIONAL = re.compile(r"(-?[0-9]+)(?:/([1-9][0-9]*))?")


class Refused(Exception):
    """The certificate is not one this translation handles; the message says why."""


def q(s) -> str:
    """A rational string ``"p/q"`` or ``"p"`` as the Coq term ``(p # q)``."""
    m = RATIONAL.fullmatch(s) if isinstance(s, str) else None
    if m is None:
        raise Refused(f"{s!r} is not a rational string")
    return f"({m.group(1)} # {m.group(2) or 1})"


def pt(p) -> str:
    if not isinstance(p, list) or len(p) != 2:
        raise Refused(f"{p!r} is not a point")
    return f"({q(p[0])}, {q(p[1])})"


def named(table: dict, text: str, prefix: str) -> str:
    """The name of ``text`` in ``table`` (its Coq text to its name, in order of first
    use), ``prefix`` and a number for a text met for the first time."""
    return table.setdefault(text, f"{prefix}{len(table)}")


def config(c, lists: dict, points: dict) -> str:
    """``Config P_a P_b P_c E_i E_j E_k``; each distinct point is written once, as a
    definition ``P_n`` (``points``), and each distinct edge list of point names once, as
    ``E_n`` (``lists``)."""
    tri, edges = c["triangle"], c["edges"]
    if len(tri) != 3 or len(edges) != 3 or not all(isinstance(es, list) for es in edges):
        raise Refused(f"configuration {c.get('id')}: not three vertices with edge lists")
    names = [named(lists, "[" + "; ".join(named(points, pt(e), "P") for e in es) + "]", "E")
             for es in edges]
    return ("Config " + " ".join(named(points, pt(p), "P") for p in tri) + " "
            + " ".join(names))


KIND_KEYS = {"fixed": ("point",), "warp": ("point", "edge"), "cut": ("point", "to")}
KIND_NAMES = {"fixed": "LFixed", "warp": "LWarp", "cut": "LCut"}


def vertex(v, points: dict) -> str:
    """A case vertex as the certificate writes it: ``LFixed P S0 S1`` (its point),
    ``LWarp P E S0 S1`` (its point and warp edge) or ``LCut P Q S0 S1`` (the edge from
    its point to ``to``), then its segment's two ends; each point named as in
    :func:`config`."""
    kind = v.get("kind") if isinstance(v, dict) else None
    if kind not in KIND_KEYS:
        raise Refused(f"{v!r} is not a case vertex (kind fixed, warp or cut)")
    seg = v["segment"]
    if not isinstance(seg, list) or len(seg) != 2:
        raise Refused(f"{seg!r} is not a segment of two points")
    return (KIND_NAMES[kind] + " "
            + " ".join(named(points, pt(p), "P") for p in [v[k] for k in KIND_KEYS[kind]] + seg))


def case(k, points: dict) -> str:
    """``(vertex, vertex, vertex)``: a case's three vertices, in the JSON's order."""
    vs = k.get("vertices") if isinstance(k, dict) else None
    if not isinstance(vs, list) or len(vs) != 3:
        raise Refused(f"case {k.get('id') if isinstance(k, dict) else k!r}: not three vertices")
    return "(" + ", ".join(vertex(v, points) for v in vs) + ")"


def theorem_name(path: Path) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", path.stem)


def translate(cert: dict, name: str, source: str) -> str:
    if cert.get("format") != FORMAT:
        raise Refused(f"format is not {FORMAT!r}")
    model = cert["model"]
    extra = sorted(set(model) - MODEL_KEYS)
    if extra:
        raise Refused(f"model key(s) {', '.join(extra)} describe a variant model; only the "
                      f"standard model is translated to Coq")
    if model["stencil"] != STENCIL or model["quad_rule"] != QUAD_RULE:
        raise Refused("model: the stencil or quad rule is not the one Spec.v states")
    if model["all_zero"] not in ("drop", "keep"):
        raise Refused("model: all_zero is neither drop nor keep")
    keep = "true" if model["all_zero"] == "keep" else "false"
    lists: dict = {}
    points: dict = {}
    configs = ";\n  ".join(config(c, lists, points) for c in cert["configurations"])
    cases = ";\n  ".join(case(k, points) for k in cert["cases"])
    point_defs = "\n".join(f"Definition {n} : qpoint := {text}." for text, n in points.items())
    edge_lists = "\n".join(f"Definition {n} : list qpoint := {text}." for text, n in lists.items())
    return f"""(* Generated by coq/gen.py from {source} (sha256 {cert.get('sha256')}).
   The data below is the certificate's, copied literally; the theorem is stated with the
   definitions of Spec.v and proven by Check.check_sound. *)
From Coq Require Import Reals QArith List.
From GradedMesh Require Import Spec Check Tangent.
Import ListNotations.
Open Scope Q_scope.

Definition keep_all_zero : bool := {keep}.
Definition alpha : Q := {q(model["alpha"])}.
Definition theta : Q := {q(cert["threshold"]["degrees"])}.
Definition t : Q := {q(cert["threshold"]["tangent"])}.

{point_defs}

{edge_lists}

Definition configurations : list config := [
  {configs}].

Definition cases : list lcase := [
  {cases}].

Open Scope R_scope.

Lemma tangent : tan (Q2R theta * PI / 180) <= Q2R t.
Proof. apply tan_check_sound; vm_cast_no_check (eq_refl true). Qed.

Lemma checked : check keep_all_zero alpha theta t configurations cases = true.
Proof. vm_cast_no_check (eq_refl true). Qed.

(** For each configuration, each sign pattern, each output triangle of the stencil, each
    choice of warp edges, and all positions on the segments: counter-clockwise, and
    every angle at least theta degrees. *)
Theorem {name} :
  forall c, In c configurations ->
  forall s, In s (patterns keep_all_zero) ->
  forall ra rb rc, In (ra, rb, rc) (stencil keep_all_zero s) ->
  forall va vb vc, In va (kinds c s ra) -> In vb (kinds c s rb) -> In vc (kinds c s rc) ->
  forall xa xb xc, 0 <= xa <= 1 -> 0 <= xb <= 1 -> 0 <= xc <= 1 ->
  let A := position alpha va xa in
  let B := position alpha vb xb in
  let C := position alpha vc xc in
  cross A B C > 0 /\\
  angle A B C >= Q2R theta * PI / 180 /\\
  angle B C A >= Q2R theta * PI / 180 /\\
  angle C A B >= Q2R theta * PI / 180.
Proof. exact (check_sound keep_all_zero alpha theta t configurations cases checked tangent). Qed.

(** The same for every configuration the mesher meets, under the hypothesis that the
    list is complete (Spec.complete; not proven in Coq). *)
Corollary {name}_mesh (occurs : config -> Prop) :
  complete occurs configurations ->
  forall c, occurs c -> min_angle_theorem keep_all_zero alpha theta [c].
Proof.
  intros H c Hc c' [<- | []]; exact ({name} c (H c Hc)).
Qed.

Print Assumptions {name}.
"""


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print("usage: gen.py CERTIFICATE.json OUT_DIR", file=sys.stderr)
        return 2
    src, out = Path(args[0]), Path(args[1])
    try:
        cert = json.loads(src.read_text(encoding="utf-8"))
        name = theorem_name(src)
        text = translate(cert, name, src.name)
    except (OSError, ValueError) as exc:
        print(f"ERROR {src}: cannot read: {exc}", file=sys.stderr)
        return 2
    except (Refused, KeyError, TypeError) as exc:
        what = f"missing key {exc}" if isinstance(exc, KeyError) else str(exc)
        print(f"REFUSED {src}: {what}", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    target = out / f"{name}.v"
    target.write_text(text, encoding="utf-8")
    print(target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
