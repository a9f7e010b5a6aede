"""``bound_for``: the certified bound for any alpha, for the mesher and its users."""
from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from pathlib import Path

from .cases import CaseSet
from .certificate import keys_from
from .certify import certify
from .neighbourhood import BALANCE_MODES

CERT_DIR = Path(__file__).resolve().parent.parent / "certificates"


@dataclass(frozen=True)
class BoundInfo:
    """A certified bound (``degrees`` is ``None`` when no positive bound exists)."""

    alpha: Fraction
    balance: str
    keep_all_zero: bool
    theta: Fraction | None
    limiting: tuple = ()

    @property
    def degrees(self) -> float | None:
        return None if self.theta is None else float(self.theta)


def parse_alpha(value) -> Fraction:
    """``alpha`` as an exact rational in (0, 1/2); floats are taken by their decimal form."""
    if isinstance(value, bool):
        raise ValueError(f"alpha must be a number, got {value!r}")
    try:
        a = Fraction(str(value)) if isinstance(value, float) else Fraction(value)
    except (TypeError, ValueError, ZeroDivisionError):
        raise ValueError(f"alpha must be a number, got {value!r}") from None
    if not 0 < a < Fraction(1, 2):
        raise ValueError(f"alpha must lie strictly between 0 and 1/2, got {value!r}")
    return a


@lru_cache(maxsize=8)
def _cases(balance: str, keep: bool) -> CaseSet:
    policy = "keep" if keep else "drop"
    for path in sorted(CERT_DIR.glob(f"{balance}-{policy}-alpha-*.json")):
        keys = keys_from(json.loads(path.read_text()))
        return CaseSet(keys, {k: i for i, k in enumerate(keys)}, [])
    from .pipeline import case_set
    return case_set(balance, keep)


@lru_cache(maxsize=64)
def bound_for(alpha, balance: str = "corner", keep_all_zero: bool = False) -> BoundInfo:
    """Certify (exact angle tests, lemma checked) the bound at ``alpha``; the cases are
    read from a committed certificate of the same mode and policy when one exists (cases
    do not depend on alpha), else enumerated."""
    a = parse_alpha(alpha)
    if balance not in BALANCE_MODES:
        raise ValueError(f"unknown balance mode {balance!r}; expected one of {BALANCE_MODES}")
    cases = _cases(balance, bool(keep_all_zero))
    res = certify(cases, a, balance, bool(keep_all_zero), quiet=True)
    lim = tuple(cases.keys[k] for k in res.limiting)
    return BoundInfo(a, balance, bool(keep_all_zero), res.theta if res.certified else None, lim)
