"""Exact parsing of numbers: a table of good and bad inputs with the expected message."""

from decimal import Decimal
from fractions import Fraction

import flint
import numpy as np
import pytest
from hypothesis import given, strategies as st

from verify.runtime.errors import ParseError
from verify.exact.numbers import Location, format_rational, parse_rational

GOOD = [
    (3, Fraction(3)),
    (-7, Fraction(-7)),
    ("12", Fraction(12)),
    ("+5", Fraction(5)),
    ("3/4", Fraction(3, 4)),
    ("-3/4", Fraction(-3, 4)),
    (" 6/8 ", Fraction(3, 4)),
    ("-0.2077", Fraction(-2077, 10000)),
    ("1e-3", Fraction(1, 1000)),
    ("2.5E2", Fraction(250)),
    (".5", Fraction(1, 2)),
    ("5.", Fraction(5)),
    (1.38, Fraction(69, 50)),
    (0.1, Fraction(1, 10)),
    (-4.29, Fraction(-429, 100)),
    (1e-300, Fraction(1, 10**300)),
    (Fraction(2, 6), Fraction(1, 3)),
    (Decimal("0.125"), Fraction(1, 8)),
    (flint.fmpq(-2, 3), Fraction(-2, 3)),
    (flint.fmpz(9), Fraction(9)),
    (np.int64(4), Fraction(4)),
    (np.float64(0.2), Fraction(1, 5)),
]

BAD = [
    (True, "boolean"),
    (False, "boolean"),
    (float("nan"), "finite"),
    (float("inf"), "finite"),
    (-float("inf"), "finite"),
    ("nan", "finite"),
    ("-inf", "finite"),
    ("Infinity", "finite"),
    ("", "empty"),
    ("   ", "empty"),
    ("1/0", "zero denominator"),
    ("3/-4", "expected a number"),
    ("1/2/3", "expected a number"),
    ("0x10", "expected a number"),
    ("1_000", "expected a number"),
    ("2**10", "expected a number"),
    ("sqrt(2)", "expected a number"),
    ("__import__('os').system('true')", "expected a number"),
    ("1e99999", "exponent out of range"),
    ("1e10000", "exponent out of range"),
    ("1" * 5000, "more than 4300 digits"),
    ("1/" + "3" * 5000, "more than 4300 digits"),
    ("0." + "1" * 5000, "more than 4300 digits"),
    pytest.param(10 ** 5000, "more than 4300 digits", id="int-5000-digits"),
    (Decimal("1e-9000"), "exponent out of range|more than 4300 digits"),
    ("\u0661", "expected a number"),                # Arabic-Indic one
    ("\uff11/\uff12", "expected a number"),        # fullwidth 1/2
    ("\u00b2", "expected a number"),                # superscript two
    ("1\u00a0", "expected a number"),               # no-break space is not ASCII whitespace
    (None, "expected a number, got NoneType"),
    ([1], "expected a number, got list"),
    (1j, "expected a number, got complex"),
    (Decimal("NaN"), "finite"),
]


@pytest.mark.parametrize("value, expected", GOOD)
def test_good_inputs(value, expected):
    assert parse_rational(value) == expected
    assert isinstance(parse_rational(value), Fraction)


@pytest.mark.parametrize("value, message", BAD)
def test_bad_inputs(value, message):
    with pytest.raises(ParseError, match=message):
        parse_rational(value)


def test_error_names_file_matrix_row_column():
    where = Location("plant.toml", "A", 1, 2)
    with pytest.raises(ParseError, match=r"^plant\.toml: matrix A, row 2, column 3: expected a number"):
        parse_rational("x", where)


def test_no_eval_of_input(tmp_path, monkeypatch):
    marker = tmp_path / "pwned"
    with pytest.raises(ParseError):
        parse_rational(f"__import__('pathlib').Path({str(marker)!r}).touch()")
    assert not marker.exists()


@given(st.fractions())
def test_format_parse_roundtrip(q):
    assert parse_rational(format_rational(q)) == q


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_floats_through_shortest_repr(x):
    q = parse_rational(x)
    assert float(q) == x
    assert q == Fraction(repr(x))


def test_exact_beyond_floats():
    # the forged certificate of issue 11: a float would make these -1 and 0
    assert parse_rational("-1.00000000000000000001") == Fraction(-100000000000000000001, 10**20)
    assert parse_rational("1e-400") == Fraction(1, 10**400)
    assert parse_rational(Decimal("1e-400")) == Fraction(1, 10**400)


def test_primitive_integers():
    from verify.exact.numbers import primitive_integers

    assert primitive_integers([Fraction(1, 2), Fraction(-1, 3)]) == [3, -2]
    assert primitive_integers([0, -2, 4], sign="first") == [0, 1, -2]
    assert primitive_integers([flint.fmpq(2, 3), flint.fmpz(-4)], sign="last") == [-1, 6]


def test_format_rational_of_long_results():
    # computed results may be longer than any accepted input: no ValueError from int -> str
    assert format_rational(Fraction(10**5000, 3)).startswith("1000")
