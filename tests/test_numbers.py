"""plectrum.presentation.numbers: the one way the pages print a number."""

from __future__ import annotations

import math

from plectrum.presentation.numbers import fmt, pair, si


def test_significant_digits_and_limits():
    assert fmt(0.046240292) == "0.04624"
    assert fmt(92190.0) == "92190"
    assert fmt(1.23e-5) == "1.230×10⁻⁵"
    assert fmt(1.2e7) == "1.200×10⁷"
    assert fmt(0.00012345) == "0.0001234"  # positional down to 1e-4
    assert fmt(3) == "3" and fmt(True) == "True" and fmt("every") == "every"
    assert fmt(math.nan) == "–" and fmt(None) == "–" and fmt(-math.inf) == "−∞"
    assert fmt(0.0) == "0"


def test_si_prefixes():
    assert si(9.219e-2, "W") == "92.19 mW"  # the report's 9.219e+04 µW, written as a reader
    assert si(3.3, "V") == "3.3 V"
    assert si(1.2e-7, "J") == "120 nJ"
    assert si(999.9e-6, "W") == "999.9 µW"
    assert si(2.5e3, "Ω") == "2.5 kΩ"
    assert si(0.0, "W") == "0 W" and si(math.nan, "W") == "–"


def test_pairs_that_differ_read_differently():
    assert pair(0.100001, 0.100042) == ("0.10000", "0.10004")  # not "from 0.1 to 0.1"
    assert pair(12.5, 13.1) == ("12.50", "13.10")
    assert pair(5.0, 5.0) == ("5", "5")
    a, b = pair(1.0, 1.0 + 1e-9)
    assert a != b and float(a) == 1.0
