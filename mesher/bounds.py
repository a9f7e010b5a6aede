"""The certified minimum angle for a setting, read from the committed certificates.

The mesher verifies this bound on the points it returns (see :mod:`mesher.verify`).
Only the certificate's ``format``, ``model`` and ``bound`` members are read: the file
is scanned member by member from the start and the scan stops once both are found, so
a lookup costs milliseconds, not a full parse of a multi-megabyte file.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from pathlib import Path

__all__ = ["CertifiedBound", "certified_bound", "CERT_DIR"]

#: The committed certificates (a sibling package of ``mesher``).
CERT_DIR = Path(__file__).resolve().parent.parent / "certificates"
_FORMAT = "gradedmesh-certificate/"


@dataclass(frozen=True)
class CertifiedBound:
    """``degrees``: every angle of every mesh at these settings is at least this (exact)."""

    degrees: Fraction
    alpha: Fraction
    balance: str
    keep_all_zero: bool
    source: str


def _members(text: str, wanted: set):
    """The top-level members of the JSON object ``text`` named in ``wanted``."""
    dec = json.JSONDecoder()
    out: dict = {}
    i = text.index("{") + 1
    n = len(text)
    while len(out) < len(wanted):
        while i < n and text[i] in " \t\r\n,":
            i += 1
        if i >= n or text[i] == "}":
            break
        key, i = dec.raw_decode(text, i)
        i = text.index(":", i) + 1
        while text[i] in " \t\r\n":
            i += 1
        value, i = dec.raw_decode(text, i)
        if key in wanted:
            out[key] = value
    return out


@lru_cache(maxsize=32)
def certified_bound(alpha: float, balance: str, keep_all_zero: bool) -> CertifiedBound | None:
    """The committed certificate's bound for exactly these settings, or ``None``.

    ``alpha`` matches a certificate whose ``model.alpha`` rounds to the same float;
    other alphas have no committed bound (``python -m prover bound ALPHA`` certifies one).
    """
    policy = "keep" if keep_all_zero else "drop"
    path = CERT_DIR / f"{balance}-{policy}-alpha-{float(alpha):.6f}.json"
    if not path.is_file():
        return None
    m = _members(path.read_text(), {"format", "model", "bound"})
    try:
        fmt, model, bound = m["format"], m["model"], m["bound"]
        a = Fraction(model["alpha"])
        ok = (str(fmt).startswith(_FORMAT) and float(a) == float(alpha)
              and model["balance"] == balance and model["all_zero"] == policy)
        degrees = Fraction(bound["degrees"]) if ok and bound.get("degrees") is not None else None
    except (KeyError, TypeError, ValueError, ZeroDivisionError):
        return None
    if degrees is None or degrees <= 0:
        return None
    return CertifiedBound(degrees, a, balance, bool(keep_all_zero), path.name)
