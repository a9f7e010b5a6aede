#!/usr/bin/env python3
"""Translate a 3D certificate's JSON into a Coq file stating and proving its theorem.

Usage: ``python3 coq/tet/gen.py CERTIFICATE.json OUT_DIR [--families N]`` writes
``OUT_DIR/<name>.v`` (the name is the file's stem with every character but ASCII letters
and digits as ``_``) and prints its path.  ``--families N`` keeps the first ``N``
families only (the theorem then speaks of those; for small test files).

Two formats are read: the uniform certificates (``gradedmesh-tet-certificate/1``,
``certificates/tet/*.json``: the model's ``alpha_long``, ``alpha_short``; the claim's
``min_dihedral_deg``, ``max_dihedral_deg``, ``t_low``, ``t_up``) and the surface
certificates (``gradedmesh-tet-surface-certificate/1``, ``certificates/tet/surface/``:
the model's three ``beta``; the claim's ``transition_min_dihedral_deg``,
``transition_max_dihedral_deg``, ``t_low``, ``t_up``).  Of every family: ``sign`` and the
four ``vertices``.  Nothing else is read.

The translation is part of the trusted base, so it only transcribes, and writes only
numbers it makes itself: every rational is parsed from a string of the grammar
``-?[0-9]+(/[1-9][0-9]*)?`` (the degrees: an ASCII decimal ``-?[0-9]+(.[0-9]+)?``) and
written as ``Qmake p q`` from Python integers; every coordinate must be a JSON integer
(not a boolean) of at most 12 digits, every sign 1 or -1, every descriptor ``fix``,
``cut`` or (uniform) ``zero`` with the right number of points.  No string of the
certificate or of its path reaches the Coq file: the header names the SHA-256 of the
file's bytes, computed here.  A JSON object with a repeated key is refused, and so is a
leaf of ``boxes`` that is not one dyadic interval ``[k, j]`` per moving vertex.  The
leaves are transcribed as hints: Coq starts from the whole box and bisects where a
listed leaf lies inside, so they cannot widen what is proven (``Check3.chk``).  Coq computes
each family's box from the descriptors and the fractions itself (``Check3.seg``), the
polynomials, the tests and the tangent bounds; gen.py computes none of them.

Exit status: 0 written, 2 refused (one line ``gen.py: refused: <why>``).
Standard library only.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import re
import sys
from fractions import Fraction
from pathlib import Path

UNIFORM = "gradedmesh-tet-certificate/1"
SURFACE = "gradedmesh-tet-surface-certificate/1"
RATIONAL = re.compile(r"(-?[0-9]+)(?:/([1-9][0-9]*))?", re.ASCII)
DECIMAL = re.compile(r"-?[0-9]+(?:\.[0-9]+)?", re.ASCII)
NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*", re.ASCII)
CONDITIONS = ("T",) + tuple(f"lo{e}" for e in range(6)) + tuple(f"up{e}" for e in range(6))
MAX_DIGITS = 12
MAX_DEPTH = 150          # below Check3.chk's fuel (200)
CHUNK = 200


class Refused(Exception):
    """The certificate cannot be translated (malformed or unsupported)."""


def short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def rational(s, where: str) -> Fraction:
    m = RATIONAL.fullmatch(s) if isinstance(s, str) else None
    if m is None:
        raise Refused(f"{where}: {short(s)} is not a rational string p or p/q")
    return Fraction(int(m.group(1)), int(m.group(2) or 1))


def decimal(s, where: str) -> Fraction:
    if not (isinstance(s, str) and DECIMAL.fullmatch(s)):
        raise Refused(f"{where}: {short(s)} is not a decimal string")
    return Fraction(s)


def coq_q(x: Fraction) -> str:
    return f"(Qmake ({x.numerator}) {x.denominator})"


def obj(v, where: str) -> dict:
    if not isinstance(v, dict):
        raise Refused(f"{where} is not an object")
    return v


def point(v, where: str) -> str:
    if (not isinstance(v, list) or len(v) != 3
            or any(type(c) is not int or len(str(abs(c))) > MAX_DIGITS for c in v)):
        raise Refused(f"{where}: {short(v)} is not a point of three integers")
    return "(" + ", ".join(f"({c})" for c in v) + ")"


def descriptor(d, uniform: bool, where: str) -> str:
    if not isinstance(d, list) or not d or not isinstance(d[0], str):
        raise Refused(f"{where}: not a vertex descriptor")
    kind = d[0]
    if kind == "fix" and len(d) == 2:
        return f"(Fix {point(d[1], where)})"
    if kind == "cut" and len(d) == 3:
        return f"(Cut {point(d[1], where)} {point(d[2], where)})"
    if kind == "zero" and uniform and len(d) == 3:
        return f"(Warp {point(d[1], where)} {point(d[2], where)})"
    raise Refused(f"{where}: unknown vertex descriptor {short(kind)}")


def family(f, n: int, uniform: bool) -> str:
    where = f"families[{n}]"
    f = obj(f, where)
    sign = f.get("sign")
    if type(sign) is not int or sign not in (1, -1):
        raise Refused(f"{where}: sign must be 1 or -1")
    verts = f.get("vertices")
    if not isinstance(verts, list) or len(verts) != 4:
        raise Refused(f"{where}: four vertices expected")
    boxes = obj(f.get("boxes", {}), f"{where}.boxes")
    moving = sum(1 for d in verts if isinstance(d, list) and d and d[0] != "fix")
    hints = []
    for cond, leaves in boxes.items():
        if cond not in CONDITIONS:
            raise Refused(f"{where}: unknown condition {short(cond)} in boxes")
        if not isinstance(leaves, list) or not leaves:
            raise Refused(f"{where}: boxes[{cond}] must be a non-empty list of leaves")
        rows = []
        for leaf in leaves:
            if (not isinstance(leaf, list) or len(leaf) != moving
                    or not all(isinstance(iv, list) and len(iv) == 2
                               and all(type(x) is int for x in iv)
                               and 0 <= iv[0] <= MAX_DEPTH and 0 <= iv[1] < 2 ** iv[0]
                               for iv in leaf)):
                raise Refused(f"{where}: boxes[{cond}] has a leaf that is not {moving} "
                              f"dyadic intervals [k, j] (0 <= k <= {MAX_DEPTH}, 0 <= j < 2^k)")
            rows.append("[" + "; ".join(f"({k}%nat, {j})" for k, j in leaf) + "]")
        hints.append(f"({coq_cond(cond)}, [" + "; ".join(rows) + "])")
    ds = " ".join(descriptor(d, uniform, f"{where} vertex {k}") for k, d in enumerate(verts))
    return f"(Family ({sign}) {ds}, [" + "; ".join(hints) + "])"


def coq_cond(cond: str) -> str:
    if cond == "T":
        return "CT"
    return f"{'CLo' if cond[:2] == 'lo' else 'CUp'} {int(cond[2:])}%nat"


def _no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    if len(set(keys)) != len(keys):
        raise Refused("a JSON object repeats a key")
    return dict(pairs)


def load(data: bytes) -> tuple[dict, str]:
    try:
        cert = json.loads(data.decode("utf-8"), object_pairs_hook=_no_duplicates)
    except (UnicodeDecodeError, ValueError) as e:
        raise Refused(f"not JSON: {short(str(e))}") from None
    return obj(cert, "the certificate"), hashlib.sha256(data).hexdigest()


def theorem_name(path: Path) -> str:
    name = re.sub(r"[^A-Za-z0-9]", "_", path.stem, flags=re.ASCII)
    return name if NAME.fullmatch(name) else "c_" + name


def translate(cert: dict, name: str, digest: str, limit: int | None = None) -> str:
    """The Coq file of ``cert`` (module notes); ``name`` the theorem's identifier."""
    if not NAME.fullmatch(name):
        raise Refused(f"theorem name {short(name)} is not an identifier")
    if not re.fullmatch(r"[0-9a-f]{64}", digest, re.ASCII):
        raise Refused("the digest is not 64 lowercase hexadecimal digits")
    fmt = cert.get("format")
    if fmt not in (UNIFORM, SURFACE):
        raise Refused(f"format must be {UNIFORM!r} or {SURFACE!r}")
    uniform = fmt == UNIFORM
    model, claim = obj(cert.get("model"), "model"), obj(cert.get("claim"), "claim")
    if uniform:
        al = rational(model.get("alpha_long"), "model.alpha_long")
        ash = rational(model.get("alpha_short"), "model.alpha_short")
        fracs = (al, ash)
        frac = f"uniform_frac {coq_q(al)} {coq_q(ash)}"
        lo = decimal(claim.get("min_dihedral_deg"), "claim.min_dihedral_deg")
        hi = decimal(claim.get("max_dihedral_deg"), "claim.max_dihedral_deg")
    else:
        beta = model.get("beta")
        if not isinstance(beta, list) or len(beta) != 3:
            raise Refused("model.beta must be a list of three rationals")
        fracs = tuple(rational(b, f"model.beta[{k}]") for k, b in enumerate(beta))
        frac = "surface_frac " + " ".join(coq_q(b) for b in fracs)
        lo = decimal(claim.get("transition_min_dihedral_deg"), "claim.transition_min_dihedral_deg")
        hi = decimal(claim.get("transition_max_dihedral_deg"), "claim.transition_max_dihedral_deg")
    if not all(0 < a < Fraction(1, 2) for a in fracs):
        raise Refused("every alpha/beta must lie in (0, 1/2)")
    tl = rational(claim.get("t_low"), "claim.t_low")
    tu = rational(claim.get("t_up"), "claim.t_up")
    fams = cert.get("families")
    if not isinstance(fams, list) or not fams:
        raise Refused("families must be a non-empty list")
    if limit is not None:
        fams = fams[:limit]
    rows = [family(f, n, uniform) for n, f in enumerate(fams)]
    out = [f"(* Generated by coq/tet/gen.py from the certificate with SHA-256 {digest}"
           + (f", its first {len(rows)} families" if limit is not None else "") + ". *)",
           "From Coq Require Import Reals QArith ZArith List.",
           "From GradedMesh3 Require Import Spec3 Check3.",
           "Import ListNotations.", "Open Scope Z_scope.", "",
           f"Definition frac := {frac}.",
           f"Definition lo : Q := {coq_q(lo)}.", f"Definition hi : Q := {coq_q(hi)}.",
           f"Definition tl : Q := {coq_q(tl)}.", f"Definition tu : Q := {coq_q(tu)}.", ""]
    parts = []
    for c in range(0, len(rows), CHUNK):
        part = f"fams_{c // CHUNK}"
        parts.append(part)
        out.append(f"Definition {part} : list fdata := [\n  "
                   + ";\n  ".join(rows[c:c + CHUNK]) + "].")
    out += ["", "Definition data : list fdata := " + " ++ ".join(parts) + ".",
            "Definition fams : list family := map fst data.", "",
            "Lemma checked : check_cert frac lo hi tl tu data = true.",
            "Proof. vm_cast_no_check (eq_refl true). Qed.", "",
            f"Theorem {name} : cert_statement frac lo hi fams.",
            "Proof. exact (check_cert_statement frac lo hi tl tu data checked). Qed.", "",
            f"Print Assumptions {name}.", ""]
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("certificate")
    ap.add_argument("out_dir")
    ap.add_argument("--families", type=int, default=None)
    a = ap.parse_args(argv)
    path = Path(a.certificate)
    try:
        if a.families is not None and a.families < 1:
            raise Refused("--families must be at least 1")
        try:
            data = path.read_bytes()
        except OSError as e:
            raise Refused(f"cannot read {path}: {e.strerror}") from None
        cert, digest = load(data)
        name = theorem_name(path)
        text = translate(cert, name, digest, a.families)
    except Refused as e:
        print(f"gen.py: refused: {e}", file=sys.stderr)
        return 2
    out = Path(a.out_dir) / f"{name}.v"
    out.write_text(text, encoding="ascii")
    print(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
