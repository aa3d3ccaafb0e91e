"""Numbers as the report pages print them: one helper for significant digits, SI prefixes and
pairs of values that must read differently.

* `fmt` -- ``digits`` significant digits, positional between 1e-4 and 1e6, else
  ``1.23×10⁻⁵``; integers as integers; NaN as a dash.
* `si` -- a value in a base unit with the SI prefix that puts it in [1, 1000):
  ``si(9.219e-2, "W")`` is ``92.19 mW``.
* `pair` -- two values with the fewest digits (at least ``digits``) that tell them
  apart, so a change is never printed as "from 0.1 to 0.1".
"""

from __future__ import annotations

import math

__all__ = ["fmt", "pair", "si"]

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_PREFIXES = [(1e-12, "p"), (1e-9, "n"), (1e-6, "µ"), (1e-3, "m"), (1.0, ""), (1e3, "k"),
             (1e6, "M"), (1e9, "G")]


def _real(value):
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def fmt(value, digits: int = 4, nan: str = "–") -> str:
    """``value`` with ``digits`` significant digits (an int or a non-number as it is).

    Positional between 1e-4 and 1e6, else ``1.23×10⁻⁵``; infinities as ``∞``.

    Parameters
    ----------
    value : object
        A number in any unit [ND]; an int, a bool or a non-number prints as it is.
    digits : int, default 4
        Significant digits [ND].
    nan : str, default "–"
        The text of NaN and None [ND].

    Returns
    -------
    str
        The text [ND].
    """
    if isinstance(value, bool) or value is None:
        return nan if value is None else str(value)
    if isinstance(value, int):
        return str(value)
    v = _real(value)
    if v is None:
        return str(value)
    if math.isnan(v):
        return nan
    if math.isinf(v):
        return "∞" if v > 0 else "−∞"
    if v == 0.0:
        return "0"
    if 1e-4 <= abs(v) < 1e6:
        text = f"{v:.{digits}g}"
        if "e" in text:  # .g switched to exponent form near the limits: write it out
            text = f"{v:.{max(digits - 1 - math.floor(math.log10(abs(v))), 0)}f}"
        return text
    mantissa, exponent = f"{v:.{digits - 1}e}".split("e")
    return f"{mantissa}×10{str(int(exponent)).translate(_SUPERSCRIPT)}"


def si(value, unit: str, digits: int = 4, nan: str = "–") -> str:
    """``value`` (in the base unit ``unit``) with the SI prefix that puts it in [1, 1000).

    Prefixes p ... G; a value below 1 p keeps p.

    Parameters
    ----------
    value : float
        The value in the base unit ``unit`` [SI].
    unit : str
        The base unit's symbol, e.g. "W" [ND].
    digits : int, default 4
        Significant digits [ND].
    nan : str, default "–"
        The text of NaN or a non-number [ND].

    Returns
    -------
    str
        The value and its prefixed unit, e.g. ``92.19 mW`` [ND].
    """
    v = _real(value)
    if v is None or math.isnan(v):
        return nan
    if v == 0.0:
        return f"0 {unit}"
    scale, prefix = _PREFIXES[0]
    for s, p in _PREFIXES:
        if abs(v) >= s * (1 - 1e-12):
            scale, prefix = s, p
    return f"{fmt(v / scale, digits)} {prefix}{unit}"


def pair(a, b, digits: int = 4) -> tuple[str, str]:
    """``a`` and ``b`` with the fewest significant digits (>= ``digits``, <= 15) that print
    them differently (equal values print alike).

    Parameters
    ----------
    a, b : float
        The two values, in one unit [ND].
    digits : int, default 4
        The fewest significant digits [ND].

    Returns
    -------
    tuple of (str, str)
        The texts of a and b [ND].
    """
    def show(v, d):  # trailing zeros kept, so both read to the same digit
        v = float(v)
        return f"{v:#.{d}g}".rstrip(".") if 1e-4 <= abs(v) < 1e6 else fmt(v, d)

    if float(a) == float(b):
        return fmt(a, digits), fmt(b, digits)
    for d in range(digits, 16):
        ta, tb = show(a, d), show(b, d)
        if ta != tb:
            return ta, tb
    return show(a, 15), show(b, 15)
