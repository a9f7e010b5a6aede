#!/usr/bin/env python3
"""Exact, independent checker of the minimum-angle proof certificates.

Usage::

    python certificates/check.py certificates/*.json

A certificate (``docs/certificate-format.md``) claims: for a warp parameter alpha, a
balance mode and an all-zero policy, every triangle the mesher can output from a
background triangle in any of the listed *configurations* is counter-clockwise and has
every angle >= theta degrees.  This file re-derives and re-checks that claim with exact
rational (in fact integer) arithmetic, using only the standard library and nothing of the
code that wrote the certificate.  It prints VERIFIED for a certificate only after every
check below has passed; any failed check stops that certificate with a message naming the
configuration, case or sign pattern at fault.

What is checked, and why it suffices
------------------------------------
1. *Covering.*  For every configuration (a background triangle, right-angle vertex first,
   counter-clockwise, and the background edges at each vertex) and every sign pattern,
   the stencil rule (implemented here, see :func:`stencil`) gives the output triangles.
   Each output vertex moves on a closed segment: a vertex of sign +-1 is fixed, a vertex
   of sign 0 may have warped along any one of its edges ``e`` (segment ``[P, P + alpha
   e]``, one case per choice), a cut point of edge ``PQ`` lies in ``[P + alpha (Q - P),
   P + (1 - alpha)(Q - P)]``.  Every triangle so derived must be a case of the
   certificate, whose segments are recomputed from alpha; no case may be unused or
   listed twice.  So every triangle the mesher can output is a point of some case's box
   of positions ``s in [0, 1]^3`` (``s_k`` the position of vertex ``k`` on its segment).
2. *Corners.*  At each of the 8 corners of that box the triangle is counter-clockwise
   (``cross > 0``) and at each vertex ``cross - t * dot >= 0`` (exact integers).
3. *Endpoint lemma.*  The orientation ``cross`` and the three angle tests are
   polynomials in ``s``.  If such a polynomial has degree <= 2 in each ``s_k`` and every
   monomial containing ``s_k^2`` is a non-positive constant times ``s_k^2`` alone, it is
   concave in each ``s_k`` when the others are fixed; moving one coordinate at a time to
   the better end of ``[0, 1]`` never increases it, so its minimum over the box is at a
   corner.  This hypothesis is checked per case by expanding the four polynomials
   exactly (:func:`lemma_polynomials`).  With 2, ``cross > 0`` and ``cross - t dot >= 0``
   hold on the whole box.
4. *Tangent.*  ``t >= tan(theta)``, shown as ``atan(t) >= theta * pi / 180`` with a lower
   bound of ``atan(t)`` and an upper bound of ``pi`` from alternating series (remainder
   bounded by the first omitted term) and Machin's formula, all in ``Fraction``.  Then at
   every vertex of every triangle: if ``dot <= 0`` the angle is >= 90 > theta degrees;
   otherwise ``cot(angle) = dot / cross <= 1 / t <= cot(theta)``, so the angle is >= theta.

1-4 prove the bound.  Also checked, so that the certificate's other statements are true:

5. each case's witness (corner, vertex) has the largest ``cot = dot / cross`` of its 24
   combinations (exact comparison), i.e. the smallest angle of the case, and its stated
   decimal enclosure contains a rigorous enclosure computed here; each configuration's
   ``worst_case`` is the smallest of its cases; ``limiting_cases`` and
   ``limiting_configurations`` are exactly those attaining the global minimum, and
   ``min_angle_degrees`` encloses it;
6. configuration and case ids match their content hashes, the counts match, and finally
   the SHA-256 of the canonical JSON matches.

7. *Model variant.*  A certificate whose ``model.warp`` is ``"paper-long-edge"`` (absent
   means the standard rule above) proves a reading of the paper's analysis, not the
   mesher's rule: each configuration also lists, per vertex, ``long_edges``, own edges of
   the triangle that are half of a split leaf side starting at that vertex; along such an
   edge ``h`` the vertex warps on ``[P, P + 2 alpha h]``, and no case has two vertices
   warping along the edge between them (one cut point per edge, and the two ends'
   thresholds ``2 alpha`` and ``alpha`` do not overlap when ``alpha < 1/3``, which is
   checked).  Claim 1 is re-derived with those segments.

Not checked here: that the list of configurations is complete (that is the enumeration
argument over balanced neighbourhoods, which this file takes as given), and that the
mesher places its vertices on the stated segments (that is the model the statement
describes).

Exit status: 0 when every certificate is VERIFIED, 1 when a check failed, 2 for a usage
error or an unreadable or malformed file.
"""
from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import re
import sys
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

FORMAT = "gradedmesh-certificate/1"
PATTERNS = tuple(itertools.product((-1, 0, 1), repeat=3))
STANDARD, LONG_EDGE = "standard", "paper-long-edge"
CORNERS = tuple(itertools.product((0, 1), repeat=3))


# --------------------------------------------------------------------------- errors

class CheckError(Exception):
    """A certificate does not hold; the message names where."""


class FormatError(CheckError):
    """The file is unreadable, not JSON, or not shaped as the format says (exit 2)."""


class HashMismatch(CheckError):
    """The SHA-256 of the canonical JSON is not the stated one."""


class IdMismatch(CheckError):
    """A configuration or case id is not the hash of its content."""


class CountMismatch(CheckError):
    """A stated count differs from the one counted."""


class CaseMissing(CheckError):
    """The stencil derives a triangle that is not a case of the certificate."""


class Duplicated(CheckError):
    """A case or configuration is listed twice."""


class CaseUnused(CheckError):
    """A case that no configuration produces."""


class ClaimFailed(CheckError):
    """An arithmetic claim (segment, orientation, angle, lemma, tangent, witness) fails."""


# --------------------------------------------------------------- exact arithmetic

def canonical_json(obj) -> bytes:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True).encode()


def short_hash(obj) -> str:
    return hashlib.sha256(canonical_json(obj)).hexdigest()[:12]


def fmt(q: Fraction) -> str:
    """The canonical string of a rational: ``"p/q"``, or ``"p"`` when integral."""
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def show(q: Fraction) -> str:
    """A rational as an exact decimal when it has one (up to 40 places), else ``p/q``."""
    for k in range(41):
        if 10 ** k % q.denominator == 0:
            n = abs(q.numerator) * (10 ** k // q.denominator)
            body = f"{n // 10 ** k}.{n % 10 ** k:0{k}d}" if k else str(n)
            return ("-" if q < 0 else "") + body
    return fmt(q)


def _gcd(a: int, b: int) -> int:
    while b:
        a, b = b, a % b
    return abs(a)


def _lcm(*ns: int) -> int:
    out = 1
    for n in ns:
        out = out * n // _gcd(out, n)
    return out


def atan_series(x: Fraction, digits: int) -> tuple[Fraction, Fraction]:
    """Bounds of ``atan(x)`` for ``0 <= x <= 1/2``: partial sums of
    ``x - x^3/3 + x^5/5 - ...``, whose terms alternate and decrease, so the error is at
    most the first omitted term; summed until that term is below ``10**-digits``."""
    if not 0 <= x <= Fraction(1, 2):
        raise ValueError("atan_series expects 0 <= x <= 1/2")
    eps = Fraction(1, 10 ** digits)
    total, power, x2, k = Fraction(0), x, x * x, 0
    while True:
        term = power / (2 * k + 1)
        if term < eps:
            return total - term, total + term
        total = total + term if k % 2 == 0 else total - term
        power *= x2
        k += 1


@lru_cache(maxsize=None)
def pi_bounds(digits: int = 40) -> tuple[Fraction, Fraction]:
    """Bounds of pi by Machin's formula ``16 atan(1/5) - 4 atan(1/239)``."""
    a_lo, a_hi = atan_series(Fraction(1, 5), digits + 2)     # the factor 16 costs
    b_lo, b_hi = atan_series(Fraction(1, 239), digits + 2)   # about 1.2 digits
    return 16 * a_lo - 4 * b_hi, 16 * a_hi - 4 * b_lo


@lru_cache(maxsize=None)
def _atan_eighths(j: int, digits: int) -> tuple[Fraction, Fraction]:
    """Bounds of ``atan(j/8)``, ``0 <= j <= 8``; for ``j >= 5`` by
    ``atan(c) = pi/4 - atan((1 - c)/(1 + c))``."""
    if j == 0:
        return Fraction(0), Fraction(0)
    p_lo, p_hi = pi_bounds(digits)
    if j == 8:
        return p_lo / 4, p_hi / 4
    if j <= 4:
        return atan_series(Fraction(j, 8), digits)
    lo, hi = atan_series(Fraction(8 - j, 8 + j), digits)
    return p_lo / 4 - hi, p_hi / 4 - lo


def _outward(lo: Fraction, hi: Fraction, digits: int) -> tuple[Fraction, Fraction]:
    """Round an interval outward to multiples of ``10**-(digits + 5)`` (keeps it small)."""
    s = 10 ** (digits + 5)
    return (Fraction(lo.numerator * s // lo.denominator, s),
            Fraction(-(-hi.numerator * s // hi.denominator), s))


def atan_bounds(x: Fraction, digits: int = 40) -> tuple[Fraction, Fraction]:
    """Rigorous bounds of ``atan(x)`` (radians) for any rational ``x``."""
    x = Fraction(x)
    if x < 0:
        lo, hi = atan_bounds(-x, digits)
        return -hi, -lo
    if x > 1:                                   # atan x = pi/2 - atan(1/x)
        p_lo, p_hi = pi_bounds(digits)
        lo, hi = atan_bounds(1 / x, digits)
        return p_lo / 2 - hi, p_hi / 2 - lo
    j = (16 * x.numerator + x.denominator) // (2 * x.denominator)  # nearest to 8x
    c = Fraction(j, 8)
    r = (x - c) / (1 + c * x)                   # atan x = atan c + atan r, |r| <= 1/16
    c_lo, c_hi = _atan_eighths(j, digits)
    r_lo, r_hi = atan_series(abs(r), digits)
    if r < 0:
        r_lo, r_hi = -r_hi, -r_lo
    return _outward(c_lo + r_lo, c_hi + r_hi, digits)


def tangent_covers(t: Fraction, degrees: Fraction, digits: int = 40) -> bool:
    """True when ``t >= tan(degrees)`` is shown, for ``0 < degrees < 90``:
    ``atan(t) >= degrees * pi / 180`` with a lower bound of atan and an upper one of pi."""
    if not 0 < degrees < 90 or t <= 0:
        return False
    return atan_bounds(t, digits)[0] >= degrees * pi_bounds(digits)[1] / 180


def _degrees(lo: Fraction, hi: Fraction, digits: int) -> tuple[Fraction, Fraction]:
    """``180 x / pi`` for ``x`` in ``[lo, hi]``, as an interval."""
    p_lo, p_hi = pi_bounds(digits)
    return (min(180 * lo / p_lo, 180 * lo / p_hi), max(180 * hi / p_lo, 180 * hi / p_hi))


@lru_cache(maxsize=None)
def angle_enclosure(cot: Fraction, digits: int = 20) -> tuple[Fraction, Fraction]:
    """Bounds in degrees of the angle ``a`` in ``(0, 180)`` with ``cot a = cot``: exact
    at 45, 90 and 135, else ``90 - atan(cot)`` in degrees with ``atan`` of an argument
    in ``(0, 1)`` (``atan(1/x) = 90 deg - atan(x)`` for ``x > 0``)."""
    exact = {Fraction(1): 45, Fraction(0): 90, Fraction(-1): 135}
    if cot in exact:
        return Fraction(exact[cot]), Fraction(exact[cot])
    q = abs(cot)
    lo, hi = _degrees(*atan_bounds(min(q, 1 / q), digits), digits)
    if cot > 1:
        return lo, hi                    # a = atan(1/cot)
    if cot > 0:
        return 90 - hi, 90 - lo          # a = 90 - atan(cot)
    if cot > -1:
        return 90 + lo, 90 + hi          # a = 90 + atan(-cot)
    return 180 - hi, 180 - lo            # a = 180 - atan(-1/cot)


# ---------------------------------------------------- a tiny exact polynomial ring

# A polynomial in s0, s1, s2 is a dict {(e0, e1, e2): nonzero coefficient}.

def _affine(c: int, d: int, k: int) -> dict:
    """``c + d * s_k``."""
    p = {(0, 0, 0): c} if c else {}
    if d:
        p[tuple(int(i == k) for i in range(3))] = d
    return p


def _accumulate(out: dict, mono, c) -> None:
    """``out[mono] += c``, keeping no zero coefficients."""
    v = out.get(mono, 0) + c
    if v:
        out[mono] = v
    else:
        out.pop(mono, None)


def _add(p: dict, q: dict, sign: int = 1) -> dict:
    out = dict(p)
    for m, c in q.items():
        _accumulate(out, m, sign * c)
    return out


def _mul(p: dict, q: dict) -> dict:
    out: dict = {}
    for (m, a), (n, b) in itertools.product(p.items(), q.items()):
        _accumulate(out, (m[0] + n[0], m[1] + n[1], m[2] + n[2]), a * b)
    return out


def _scale(p: dict, a: int) -> dict:
    return {m: a * c for m, c in p.items()} if a else {}


def lemma_polynomials(ends, t: Fraction) -> dict:
    """The orientation ``cross(B - A, C - A)`` and the angle tests
    ``den(t) * (cross - t * dot_k)`` at vertex ``k``, for vertex ``k`` at
    ``ends[k][0] + s_k (ends[k][1] - ends[k][0])`` (integer coordinates)."""
    P = [(_affine(a[0], b[0] - a[0], k), _affine(a[1], b[1] - a[1], k))
         for k, (a, b) in enumerate(ends)]

    def diff(i, j):
        return _add(P[i][0], P[j][0], -1), _add(P[i][1], P[j][1], -1)

    u, v = diff(1, 0), diff(2, 0)
    cross = _add(_mul(u[0], v[1]), _mul(u[1], v[0]), -1)
    out = {"orientation": cross}
    for a in range(3):
        u, v = diff((a + 1) % 3, a), diff((a + 2) % 3, a)
        dot = _add(_mul(u[0], v[0]), _mul(u[1], v[1]))
        out[f"angle test at vertex {a}"] = _add(_scale(cross, t.denominator),
                                                _scale(dot, t.numerator), -1)
    return out


def lemma_violation(poly: dict) -> str | None:
    """Why ``poly`` breaks the endpoint lemma's hypothesis, or None when it holds."""
    for mono, c in sorted(poly.items()):
        name = "*".join(f"s{k}" + (f"^{e}" if e > 1 else "") for k, e in enumerate(mono) if e)
        for k, e in enumerate(mono):
            if e > 2:
                return f"degree {e} in s{k} (monomial {name})"
            if e == 2 and any(mono[j] for j in range(3) if j != k):
                return f"monomial {name} multiplies s{k}^2 by another parameter"
            if e == 2 and c > 0:
                return f"positive coefficient of s{k}^2"
    return None


# ------------------------------------------------------------------------- stencil

def stencil(signs, keep_all_zero: bool) -> list[tuple]:
    """Output triangles of a background triangle with vertex signs ``signs``.

    ::

        2                 vertex 0 has the right angle; vertices counter-clockwise.
        | \\               walk i = 0, 1, 2: emit ("v", i) if sign_i <= 0, then the
        |   \\             cut point ("c", i, i+1 mod 3) if sign_i * sign_(i+1) < 0.
        0 ---- 1

    Three points form one triangle, fewer none; four (two ``-``, one ``+``) form a
    quadrilateral split by the diagonal from vertex 1 to the cut of edge (2, 0) when the
    ``+`` is at vertex 0, else from vertex 0 to the cut of edge (1, 2).  The all-zero
    pattern gives the whole triangle only when ``keep_all_zero``.
    """
    signs = tuple(signs)
    if signs == (0, 0, 0):
        return [(("v", 0), ("v", 1), ("v", 2))] if keep_all_zero else []
    pts = []
    for i in range(3):
        j = (i + 1) % 3
        if signs[i] <= 0:
            pts.append(("v", i))
        if signs[i] * signs[j] < 0:
            pts.append(("c", i, j))
    if len(pts) < 3:
        return []
    if len(pts) == 3:
        return [tuple(pts)]
    if len(pts) != 4:
        raise ValueError(f"stencil: {len(pts)} points for {signs}")
    diag = (("v", 1), ("c", 2, 0)) if signs[0] > 0 else (("v", 0), ("c", 1, 2))
    a, b = pts.index(diag[0]), pts.index(diag[1])
    if (b - a) % 4 != 2:
        raise ValueError(f"stencil: diagonal {diag} is not one for {signs}")
    return [(pts[a], pts[(a + 1) % 4], pts[b]), (pts[b], pts[(b + 1) % 4], pts[a])]


def pattern_name(signs) -> str:
    return "(" + ",".join("-0+"[s + 1] for s in signs) + ")"


# ------------------------------------------------------------------------- parsing

_RATIONAL = re.compile(r"-?(0|[1-9][0-9]*)(/[1-9][0-9]*)?")
_DECIMAL = re.compile(r"-?(0|[1-9][0-9]*)(\.[0-9]+)?")


@lru_cache(maxsize=None)
def _rational(s: str) -> Fraction | None:
    if not _RATIONAL.fullmatch(s) or s == "-0":
        return None
    p, _, q = s.partition("/")
    if q and (q == "1" or _gcd(int(p), int(q)) != 1):
        return None
    return Fraction(int(p), int(q or 1))


def rational(s, where: str) -> Fraction:
    """A canonical rational string ``"p/q"`` (lowest terms, ``q > 1``) or ``"p"``."""
    q = _rational(s) if isinstance(s, str) else None
    if q is None:
        raise FormatError(f"{where}: {s!r} is not a rational in lowest terms")
    return q


def decimal(s, where: str) -> Fraction:
    if not isinstance(s, str) or not _DECIMAL.fullmatch(s):
        raise FormatError(f"{where}: {s!r} is not a decimal string")
    whole, _, frac = s.partition(".")
    return Fraction(int(whole + frac), 10 ** len(frac))


def field(obj, key: str, kind, where: str):
    if not isinstance(obj, dict):
        raise FormatError(f"{where}: expected an object")
    if key not in obj:
        raise FormatError(f"{where}: missing {key!r}")
    value = obj[key]
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        raise FormatError(f"{where}: {key!r} is not of type {kind.__name__}")
    return value


def sized(value, n: int, where: str) -> list:
    if not isinstance(value, list) or len(value) != n:
        raise FormatError(f"{where}: expected a list of {n}")
    return value


def strings(value: list, where: str) -> list:
    if not all(isinstance(s, str) for s in value):
        raise FormatError(f"{where}: expected a list of strings")
    return value


def point(value, where: str) -> tuple[Fraction, Fraction]:
    x, y = sized(value, 2, where)
    return rational(x, where), rational(y, where)


@dataclass(frozen=True)
class Vertex:
    kind: str            # "fixed", "warp" or "cut"
    point: tuple         # P
    other: tuple | None  # the edge e (warp) or the point Q (cut)
    segment: tuple       # (start, end) as stated
    key: list            # [kind, x, y] or [kind, x, y, dx, dy], the strings of the id


@dataclass(frozen=True)
class Case:
    id: str
    vertices: tuple
    corner: tuple
    vertex: int
    enclosure: tuple


@dataclass(frozen=True)
class Config:
    id: str
    kind: str
    raw: dict
    triangle: tuple
    edges: tuple
    cases: int
    worst_case: str
    long: tuple | None = None   # long own edges per vertex (paper-long-edge only)


def parse_vertex(obj, where: str) -> Vertex:
    kind = field(obj, "kind", str, where)
    p_raw = field(obj, "point", list, where)
    extra = {"warp": "edge", "cut": "to"}.get(kind)
    if kind != "fixed" and extra is None:
        raise FormatError(f"{where}: unknown vertex kind {kind!r}")
    o_raw = field(obj, extra, list, where) if extra else []
    seg = sized(field(obj, "segment", list, where), 2, where)
    other = point(o_raw, where) if extra else None
    return Vertex(kind, point(p_raw, where), other,
                  (point(seg[0], where), point(seg[1], where)), [kind, *p_raw, *o_raw])


def parse_case(obj, n: int) -> Case:
    where = f"cases[{n}]"
    cid = field(obj, "id", str, where)
    where = f"case {cid}"
    verts = sized(field(obj, "vertices", list, where), 3, where)
    vertices = tuple(parse_vertex(v, f"{where} vertex {k}") for k, v in enumerate(verts))
    w = field(obj, "witness", dict, where)
    corner = sized(field(w, "corner", list, where), 3, where)
    vertex = field(w, "vertex", int, where)
    if any(c not in (0, 1) or isinstance(c, bool) for c in corner) or vertex not in (0, 1, 2):
        raise FormatError(f"{where}: witness corner/vertex out of range")
    lo, hi = (decimal(s, where) for s in sized(field(w, "angle_degrees", list, where), 2, where))
    return Case(cid, vertices, tuple(corner), vertex, (lo, hi))


def parse_config(obj, n: int) -> Config:
    where = f"configurations[{n}]"
    cid = field(obj, "id", str, where)
    where = f"configuration {cid}"
    kind = field(obj, "kind", str, where)
    tri_raw = sized(field(obj, "triangle", list, where), 3, where)
    edges_raw = sized(field(obj, "edges", list, where), 3, where)
    tri = tuple(point(p, where) for p in tri_raw)
    def vectors(lists):
        out = []
        for es in lists:
            if not isinstance(es, list):
                raise FormatError(f"{where}: edges must be lists of vectors")
            out.append(tuple(point(e, where) for e in es))
        return tuple(out)

    raw = {"edges": edges_raw, "triangle": tri_raw}
    long = None
    if "long_edges" in obj:
        raw["long_edges"] = sized(field(obj, "long_edges", list, where), 3, where)
        long = vectors(raw["long_edges"])
    return Config(cid, kind, raw, tri, vectors(edges_raw),
                  field(obj, "cases", int, where), field(obj, "worst_case", str, where), long)


def load(path: str):
    """Read and parse a certificate file; anything unreadable is a FormatError."""
    def no_duplicates(pairs):
        keys = [k for k, _ in pairs]
        if len(set(keys)) != len(keys):
            raise FormatError("duplicate key in a JSON object")
        return dict(pairs)

    def no_constants(name):
        raise FormatError(f"{name} is not allowed in a certificate")

    try:
        with open(path, "rb") as fh:
            text = fh.read().decode("utf-8")
        return json.loads(text, object_pairs_hook=no_duplicates, parse_constant=no_constants)
    except OSError as exc:
        raise FormatError(f"cannot read: {exc.strerror or exc}") from None
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise FormatError(f"not valid JSON: {exc}") from None


# ------------------------------------------------------------------------ checking

@dataclass(frozen=True)
class Certificate:
    """The parsed certificate (rationals exact, structure validated)."""
    raw: dict
    alpha: Fraction
    keep_all_zero: bool
    theta: Fraction
    t: Fraction
    min_angle: tuple
    limiting_cases: list
    limiting_configurations: list
    configurations: list
    cases: list
    warp: str = STANDARD


def parse(cert) -> Certificate:
    """Validate the shape of a certificate (FormatError) and read its numbers."""
    if field(cert, "format", str, "certificate") != FORMAT:
        raise FormatError(f"format is not {FORMAT!r}")
    field(cert, "sha256", str, "certificate")
    field(cert, "enumeration", dict, "certificate")
    model = field(cert, "model", dict, "certificate")
    alpha = rational(field(model, "alpha", str, "model"), "model.alpha")
    all_zero = field(model, "all_zero", str, "model")
    if all_zero not in ("drop", "keep") or field(model, "balance", str, "model") not in (
            "corner", "edge"):
        raise FormatError("model: all_zero must be drop or keep, balance corner or edge")
    warp = field(model, "warp", str, "model") if "warp" in model else STANDARD
    if warp != LONG_EDGE:
        if "warp" in model:
            raise FormatError(f"model: unknown warp rule {warp!r}")
    threshold = field(cert, "threshold", dict, "certificate")
    bound = field(cert, "bound", dict, "certificate")
    mins = sized(field(bound, "min_angle_degrees", list, "bound"), 2, "bound.min_angle_degrees")
    theta = rational(field(threshold, "degrees", str, "threshold"), "threshold.degrees")
    if rational(field(bound, "degrees", str, "bound"), "bound.degrees") != theta:
        raise ClaimFailed("bound: degrees differs from threshold.degrees")
    if "degrees_decimal" in bound and decimal(bound["degrees_decimal"], "bound") != theta:
        raise ClaimFailed("bound: degrees_decimal differs from degrees")
    return Certificate(
        cert, alpha, all_zero == "keep", theta,
        rational(field(threshold, "tangent", str, "threshold"), "threshold.tangent"),
        tuple(decimal(s, "bound.min_angle_degrees") for s in mins),
        strings(field(bound, "limiting_cases", list, "bound"), "bound.limiting_cases"),
        strings(field(bound, "limiting_configurations", list, "bound"),
                "bound.limiting_configurations"),
        [parse_config(c, n) for n, c in
         enumerate(field(cert, "configurations", list, "certificate"))],
        [parse_case(c, n) for n, c in enumerate(field(cert, "cases", list, "certificate"))],
        warp)


class Grid:
    """Integer coordinates: every point, edge and segment end times one common ``D``
    (exact, and much faster than Fractions)."""

    def __init__(self, cert: Certificate):
        den = cert.alpha.denominator
        for c in cert.configurations:
            for p in c.triangle + tuple(e for es in c.edges + (c.long or ()) for e in es):
                den = _lcm(den, p[0].denominator, p[1].denominator)
        for k in cert.cases:
            for v in k.vertices:
                for p in (v.point, v.other or v.point):
                    den = _lcm(den, p[0].denominator, p[1].denominator)
        self.D = den * cert.alpha.denominator   # segment ends P + alpha e are multiples

    def __call__(self, p) -> tuple[int, int]:
        D = self.D
        return p[0].numerator * (D // p[0].denominator), p[1].numerator * (D // p[1].denominator)

    def strings(self, key) -> list:
        """A key of integer vertex descriptors back as the id's lists of strings."""
        return [[d[0], *(fmt(Fraction(x, self.D)) for x in d[1:])] for d in key]


def expected_segment(v: Vertex, alpha: Fraction) -> tuple:
    P, O = v.point, v.other
    if v.kind == "fixed":
        return P, P
    if v.kind == "warp":
        return P, (P[0] + alpha * O[0], P[1] + alpha * O[1])
    d = (O[0] - P[0], O[1] - P[1])
    return ((P[0] + alpha * d[0], P[1] + alpha * d[1]),
            (P[0] + (1 - alpha) * d[0], P[1] + (1 - alpha) * d[1]))


def rotations(key: tuple) -> tuple:
    return key, key[1:] + key[:1], key[2:] + key[:2]


def index_cases(cert: Certificate, grid: Grid) -> dict:
    """Check each case's order, id and segments (claims 1, 6); map each rotation of each
    case's key to the case's position.  A key is the tuple of integer descriptors
    ``(kind, x, y[, dx, dy])``, which order exactly as the rationals do."""
    index: dict = {}
    for n, k in enumerate(cert.cases):
        where = f"case {k.id}"
        key = tuple((v.kind, *grid(v.point), *(grid(v.other) if v.other else ()))
                    for v in k.vertices)
        if key != min(rotations(key)):
            raise ClaimFailed(f"{where}: vertices are not in the canonical rotation")
        if k.id != "K" + short_hash([v.key for v in k.vertices]):
            raise IdMismatch(f"{where}: id is not the hash of its vertices")
        if key in index:
            raise Duplicated(f"{where} appears twice")
        index[key] = n
        for m, v in enumerate(k.vertices):
            if v.segment != expected_segment(v, cert.alpha):
                raise ClaimFailed(f"{where} vertex {m} ({v.kind}): segment is not the one "
                                  f"alpha and the vertex give")
    return {r: n for key, n in index.items() for r in rotations(key)}


def check_geometry(c: Config, grid: Grid, warp: str = STANDARD) -> None:
    """A right triangle, counter-clockwise, right angle at vertex 0; at each vertex the
    edges are sorted, distinct, non-zero and include the triangle's own two edges; long
    edges (exactly under ``paper-long-edge``) are sorted own edges."""
    T = [grid(p) for p in c.triangle]
    u = (T[1][0] - T[0][0], T[1][1] - T[0][1])
    w = (T[2][0] - T[0][0], T[2][1] - T[0][1])
    if u[0] * w[1] - u[1] * w[0] <= 0 or u[0] * w[0] + u[1] * w[1] != 0:
        raise ClaimFailed(f"configuration {c.id}: triangle is not counter-clockwise with "
                          f"its right angle at vertex 0")
    for i, es in enumerate(c.edges):
        es = [grid(e) for e in es]
        own = [(T[j][0] - T[i][0], T[j][1] - T[i][1]) for j in range(3) if j != i]
        if es != sorted(set(es)) or (0, 0) in es or any(e not in es for e in own):
            raise ClaimFailed(f"configuration {c.id}: edges at vertex {i} are not sorted, "
                              f"distinct, non-zero and including the triangle's own edges")
    if (c.long is not None) != (warp == LONG_EDGE):
        raise FormatError(f"configuration {c.id}: long_edges must be given exactly under "
                          f"the {LONG_EDGE} warp rule")
    for i, ls in enumerate(c.long or ()):
        ls = [grid(e) for e in ls]
        own = [(T[j][0] - T[i][0], T[j][1] - T[i][1]) for j in range(3) if j != i]
        if ls != sorted(set(ls)) or any(e not in own for e in ls):
            raise ClaimFailed(f"configuration {c.id}: long edges at vertex {i} are not "
                              f"sorted, distinct edges of the triangle")


def warps_towards_each_other(combo) -> bool:
    """Two warped vertices of ``combo`` move along the edge between them, each towards
    the other (excluded under ``paper-long-edge``)."""
    ws = [d for d in combo if d[0] == "warp"]
    for a, b in itertools.combinations(ws, 2):
        d = (b[1] - a[1], b[2] - a[2])
        ea, eb = (a[3], a[4]), (b[3], b[4])
        if (ea[0] * d[1] == ea[1] * d[0] and ea[0] * d[0] + ea[1] * d[1] > 0
                and eb[0] * d[1] == eb[1] * d[0] and eb[0] * d[0] + eb[1] * d[1] < 0):
            return True
    return False


def configuration_cases(c: Config, table: dict, index: dict, grid: Grid) -> set:
    """Positions of the cases ``c`` produces over all sign patterns (claim 1; claim 7:
    a long edge's warp vector is twice the edge)."""
    Ts = [grid(p) for p in c.triangle]
    Es = [[grid(e) for e in es] for es in c.edges]
    if c.long is not None:
        for i, ls in enumerate(c.long):
            long = {grid(e) for e in ls}
            Es[i] = [(2 * e[0], 2 * e[1]) if e in long else e for e in Es[i]]
    found = set()
    for signs, triangles in table.items():
        for refs in triangles:
            options = []
            for ref in refs:
                if ref[0] == "c":
                    options.append([("cut", *Ts[ref[1]], *Ts[ref[2]])])
                elif signs[ref[1]] != 0:
                    options.append([("fixed", *Ts[ref[1]])])
                else:
                    options.append([("warp", *Ts[ref[1]], *e) for e in Es[ref[1]]])
            for combo in itertools.product(*options):
                if c.long is not None and warps_towards_each_other(combo):
                    continue
                n = index.get(combo)
                if n is None:
                    strs = grid.strings(min(rotations(combo)))
                    raise CaseMissing(f"configuration {c.id}, sign pattern "
                                      f"{pattern_name(signs)}: triangle {strs} (case "
                                      f"K{short_hash(strs)}) is not in the certificate")
                found.add(n)
    return found


def corner_products(a, b, c):
    """``cross`` and the dot products at each vertex of the integer triangle ``abc``."""
    ab = (b[0] - a[0], b[1] - a[1])
    ac = (c[0] - a[0], c[1] - a[1])
    bc = (c[0] - b[0], c[1] - b[1])
    cross = ab[0] * ac[1] - ab[1] * ac[0]
    dots = (ab[0] * ac[0] + ab[1] * ac[1],
            -(bc[0] * ab[0] + bc[1] * ab[1]),
            ac[0] * bc[0] + ac[1] * bc[1])
    return cross, dots


def check_case(k: Case, cert: Certificate, grid: Grid) -> Fraction:
    """Claims 2, 3 and 5 for one case; returns the cot of its smallest angle."""
    where = f"case {k.id}"
    t = cert.t
    ends = [(grid(v.segment[0]), grid(v.segment[1])) for v in k.vertices]
    for name, poly in lemma_polynomials(ends, t).items():
        why = lemma_violation(poly)
        if why:
            raise ClaimFailed(f"{where}: endpoint lemma hypothesis fails for the {name}: {why}")
    best = None
    for corner in CORNERS:
        cross, dots = corner_products(*(ends[m][corner[m]] for m in range(3)))
        if cross <= 0:
            raise ClaimFailed(f"{where}, corner {list(corner)}: not counter-clockwise")
        for m, dot in enumerate(dots):
            if t.denominator * cross - t.numerator * dot < 0:
                raise ClaimFailed(f"{where}, corner {list(corner)}, vertex {m}: "
                                  f"cross - t * dot < 0, the angle is below the bound")
            if best is None or dot * best[0] > best[1] * cross:
                best = (cross, dot, corner, m)
    cross, dots = corner_products(*(ends[m][k.corner[m]] for m in range(3)))
    if dots[k.vertex] * best[0] != best[1] * cross:
        raise ClaimFailed(f"{where}: witness corner {list(k.corner)} vertex {k.vertex} is "
                          f"not its smallest angle (corner {list(best[2])} vertex "
                          f"{best[3]} is smaller)")
    cot = Fraction(dots[k.vertex], cross)
    if angle_enclosure(cot)[1] < cert.theta:
        raise ClaimFailed(f"{where}: its smallest angle is below the bound "
                          f"{show(cert.theta)} deg")
    if not encloses(k.enclosure, cot):
        raise ClaimFailed(f"{where}: witness enclosure [{show(k.enclosure[0])}, "
                          f"{show(k.enclosure[1])}] deg does not contain its angle")
    return cot


def encloses(stated: tuple, cot: Fraction) -> bool:
    """Whether ``[lo, hi]`` contains a rigorous enclosure of the angle with this cot
    (20 digits first, 60 if that is not tight enough)."""
    return any(stated[0] <= lo and hi <= stated[1]
               for lo, hi in (angle_enclosure(cot, d) for d in (20, 60)))


def check_extremes(cert: Certificate, found: list, cots: list) -> None:
    """Worst cases, limiting cases and configurations, the global enclosure (claim 5)."""
    by_id = {k.id: n for n, k in enumerate(cert.cases)}
    order = {q: r for r, q in enumerate(sorted(set(cots)))}   # compare ranks, not Fractions
    rank = [order[q] for q in cots]
    worst = [max(rank[n] for n in f) for f in found]
    for c, f, w in zip(cert.configurations, found, worst):
        n = by_id.get(c.worst_case)
        if n not in f or rank[n] != w:
            raise ClaimFailed(f"configuration {c.id}: worst_case {c.worst_case} is not its "
                              f"case with the smallest angle")
    top = len(order) - 1
    cases = {k.id for k, r in zip(cert.cases, rank) if r == top}
    configs = {c.id for c, w in zip(cert.configurations, worst) if w == top}
    for name, stated, true in (("limiting_cases", cert.limiting_cases, cases),
                               ("limiting_configurations", cert.limiting_configurations,
                                configs)):
        if len(set(stated)) != len(stated) or set(stated) != true:
            raise ClaimFailed(f"bound: {name} are not exactly those attaining the smallest "
                              f"angle ({len(true)} of them, e.g. {min(true)})")
    top = max(cots)
    if not encloses(cert.min_angle, top):
        raise ClaimFailed("bound: min_angle_degrees does not enclose the smallest angle")


def check_counts_and_hash(cert: Certificate) -> str:
    """Claim 6: the enumeration counts and the SHA-256; returns the hash."""
    enum = cert.raw["enumeration"]
    for name, value in (("configurations", len(cert.configurations)),
                        ("cases", len(cert.cases))):
        if field(enum, name, int, "enumeration") != value:
            raise CountMismatch(f"enumeration: {name} is not {value}")
    kinds: dict = {}
    for c in cert.configurations:
        kinds[c.kind] = kinds.get(c.kind, 0) + 1
    if field(enum, "by_kind", dict, "enumeration") != kinds:
        raise CountMismatch(f"enumeration: by_kind is not {kinds}")
    body = {key: value for key, value in cert.raw.items() if key != "sha256"}
    sha = hashlib.sha256(canonical_json(body)).hexdigest()
    if sha != cert.raw["sha256"]:
        raise HashMismatch(f"SHA-256 of the canonical JSON is {sha}, not the stated one")
    return sha


@dataclass(frozen=True)
class Summary:
    sha256: str
    configurations: int
    cases: int
    degrees: Fraction
    min_angle: tuple


def check_certificate(obj) -> Summary:
    """Check every claim of a certificate (the parsed JSON); raise a CheckError naming
    the first that fails, else return what was verified."""
    cert = parse(obj)
    if not cert.configurations or not cert.cases:
        raise ClaimFailed("the certificate lists no configurations or no cases")
    if not 0 < cert.alpha < Fraction(1, 2):
        raise ClaimFailed(f"model: alpha = {fmt(cert.alpha)} is not in (0, 1/2)")
    if cert.warp == LONG_EDGE and not 3 * cert.alpha < 1:
        raise ClaimFailed(f"model: the {LONG_EDGE} rule needs alpha < 1/3")
    grid = Grid(cert)
    index = index_cases(cert, grid)
    table = {s: stencil(s, cert.keep_all_zero) for s in PATTERNS
             if cert.keep_all_zero or s != (0, 0, 0)}
    found, used, ids = [], set(), set()
    for c in cert.configurations:
        if c.id != "C" + short_hash(c.raw):
            raise IdMismatch(f"configuration {c.id}: id is not the hash of its triangle "
                             f"and edges")
        if c.id in ids:
            raise Duplicated(f"configuration {c.id} appears twice")
        ids.add(c.id)
        check_geometry(c, grid, cert.warp)
        f = configuration_cases(c, table, index, grid)
        if len(f) != c.cases:
            raise CountMismatch(f"configuration {c.id}: produces {len(f)} cases, states "
                                f"{c.cases}")
        found.append(f)
        used |= f
    for n, k in enumerate(cert.cases):
        if n not in used:
            raise CaseUnused(f"case {k.id}: no configuration produces it")
    cots = [check_case(k, cert, grid) for k in cert.cases]
    check_extremes(cert, found, cots)
    if not tangent_covers(cert.t, cert.theta):
        raise ClaimFailed(f"threshold: tangent {fmt(cert.t)} is not shown to be >= "
                          f"tan({show(cert.theta)} deg)")
    sha = check_counts_and_hash(cert)
    return Summary(sha, len(cert.configurations), len(cert.cases), cert.theta, cert.min_angle)


def check_file(path: str) -> Summary:
    return check_certificate(load(path))


def report(path: str, s: Summary) -> str:
    return (f"VERIFIED {path} sha256 {s.sha256}: {s.configurations} configurations, "
            f"{s.cases} cases, min angle >= {show(s.degrees)} deg "
            f"(smallest angle in [{show(s.min_angle[0])}, {show(s.min_angle[1])}])")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="check.py", description="Re-verify minimum-angle proof certificates exactly.")
    parser.add_argument("certificates", nargs="+", metavar="CERTIFICATE.json")
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse has printed the usage message or the help
        return 0 if exc.code in (0, None) else 2
    status = 0
    for path in args.certificates:
        try:
            summary = check_file(path)
        except FormatError as exc:
            print(f"ERROR {path}: {exc}")
            status = 2
        except CheckError as exc:
            print(f"FAILED {path}: {exc}")
            status = max(status, 1)
        except (TypeError, ValueError, KeyError, IndexError, ArithmeticError) as exc:
            print(f"ERROR {path}: unexpected content ({type(exc).__name__}: {exc})")
            status = 2
        else:
            print(report(path, summary))
    return status


if __name__ == "__main__":
    sys.exit(main())
