"""Interval layer over ``mpmath.iv``: exact conversions and a rigorous arctangent.

``mpmath.iv`` rounds ``+ - * /`` and ``sqrt`` outward; nothing else of it is used in a
certified step (its ``atan2`` is not an enclosure).  Endpoints are read back as exact
rationals from the mantissa/exponent pairs, never from printed decimals.  Every function
takes the context ``ctx`` explicitly; none changes global precision.
"""
from __future__ import annotations

from fractions import Fraction
from math import floor, ceil

import mpmath


def context(prec: int = 53):
    """A private interval context (its precision is not shared with other code)."""
    ctx = mpmath.iv.__class__()
    ctx.prec = prec
    return ctx


def exact(ctx, q: Fraction):
    """The tightest outward-rounded interval containing the rational ``q``."""
    q = Fraction(q)
    return ctx.mpf(q.numerator) / ctx.mpf(q.denominator)


def _mpf_to_fraction(t) -> Fraction:
    sign, man, exp, _ = t
    if man == 0:
        return Fraction(0)
    v = Fraction(man) * (Fraction(2) ** exp)
    return -v if sign else v


def endpoints(x) -> tuple[Fraction, Fraction]:
    """Exact rational endpoints ``(lo, hi)`` of an interval."""
    lo, hi = x._mpi_
    return _mpf_to_fraction(lo), _mpf_to_fraction(hi)


def positive(x) -> bool:
    """True when the whole interval is > 0, read off the sign and mantissa of its exact
    lower endpoint."""
    sign, man, _, _ = x._mpi_[0]
    return sign == 0 and man != 0


def nonnegative(x) -> bool:
    """True when the whole interval is >= 0."""
    sign, man, _, _ = x._mpi_[0]
    return sign == 0 or man == 0


def _atan_small(ctx, z, terms: int):
    """atan of an interval ``z`` within [0, 1/4]: alternating series plus remainder."""
    s = ctx.mpf(0)
    p = z
    z2 = z * z
    for k in range(terms):
        term = p / (2 * k + 1)
        s = s + term if k % 2 == 0 else s - term
        p = p * z2
    r = p / (2 * terms + 1)            # |remainder| <= next term (alternating, decreasing)
    return s + ctx.mpf([-1, 1]) * r


def atan_point(ctx, q: Fraction, terms: int = 40):
    """Rigorous enclosure of ``atan(q)`` for a rational ``q >= 0``."""
    if q < 0:
        raise ValueError("atan_point expects q >= 0")
    if q > 1:
        return pi(ctx) / 2 - atan_point(ctx, 1 / Fraction(q), terms)
    z = exact(ctx, q)
    # two argument halvings: atan z = 2 atan(z / (1 + sqrt(1 + z^2)))
    for _ in range(2):
        z = z / (1 + ctx.sqrt(1 + z * z))
    return 4 * _atan_small(ctx, z, terms)


_PI_CACHE: dict = {}


def pi(ctx):
    """pi by Machin's formula, 16 atan(1/5) - 4 atan(1/239), from the series above."""
    key = ctx.prec
    if key not in _PI_CACHE:
        a = _atan_small(ctx, exact(ctx, Fraction(1, 5)), 60)
        b = _atan_small(ctx, exact(ctx, Fraction(1, 239)), 30)
        _PI_CACHE[key] = 16 * a - 4 * b
    return _PI_CACHE[key]


def angle_degrees(ctx, cross: Fraction, dot: Fraction):
    """Enclosure, in degrees, of the angle between two vectors with the given exact
    cross product (> 0) and dot product."""
    if cross <= 0:
        raise ValueError("angle_degrees needs a positive cross product")
    if dot > 0:
        rad = atan_point(ctx, cross / dot)
    elif dot < 0:
        rad = pi(ctx) - atan_point(ctx, cross / -dot)
    else:
        rad = pi(ctx) / 2
    return rad * 180 / pi(ctx)


def tan_upper(ctx, degrees: Fraction, terms: int = 30) -> Fraction:
    """A rational upper bound of ``tan(degrees)`` for 0 < degrees < 45, from interval
    Taylor series of sin and cos with remainder terms."""
    if not 0 < degrees < 45:
        raise ValueError("tan_upper expects 0 < degrees < 45")
    x = exact(ctx, degrees) * pi(ctx) / 180
    s, c = ctx.mpf(0), ctx.mpf(1)
    p = x
    for k in range(terms):                      # sin: x - x^3/3! + ...
        s = s + p if k % 2 == 0 else s - p
        p = p * x * x / ((2 * k + 2) * (2 * k + 3))
    s = s + ctx.mpf([-1, 1]) * p
    p = x * x / 2
    for k in range(terms):                      # cos: 1 - x^2/2! + ...
        c = c - p if k % 2 == 0 else c + p
        p = p * x * x / ((2 * k + 3) * (2 * k + 4))
    c = c + ctx.mpf([-1, 1]) * p
    return endpoints(s / c)[1]


def round_down(q: Fraction, digits: int) -> Fraction:
    """Largest decimal with ``digits`` decimals that is <= q."""
    scale = 10 ** digits
    return Fraction(floor(q * scale), scale)


def round_up(q: Fraction, digits: int) -> Fraction:
    scale = 10 ** digits
    return Fraction(ceil(q * scale), scale)


def decimal(q: Fraction, digits: int) -> str:
    """An exact decimal string of a rational that is a multiple of 10**-digits."""
    scaled = q * 10 ** digits
    if scaled.denominator != 1:
        raise ValueError(f"{q} has more than {digits} decimals")
    n = scaled.numerator
    sign = "-" if n < 0 else ""
    n = abs(n)
    return f"{sign}{n // 10**digits}.{n % 10**digits:0{digits}d}"
