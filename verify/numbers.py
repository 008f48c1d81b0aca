"""Exact rational numbers from user input.

Layer: bottom of ``verify`` (imports :mod:`verify.errors` only).

Every number a user gives us (in a system file, on the command line, from
Python) becomes a :class:`fractions.Fraction` here, exactly:

* integers (``int`` and any ``numbers.Integral``, e.g. ``numpy.int64``);
* strings ``"p/q"`` (``q`` nonzero), integer strings and decimal strings
  (``"-0.2077"``, ``"1e-3"``, ``".5"``) -- read as the decimal number written;
* :class:`fractions.Fraction`, :class:`decimal.Decimal` (finite), ``flint.fmpq``
  and ``flint.fmpz``;
* floats through their shortest ``repr``, so ``1.38`` means ``69/50`` and not the
  binary neighbour ``6214872870299187/4503599627370496``.

Rejected, with a message naming where the value was found: ``bool``, NaN, +-inf,
empty strings, and every other string.  Input text is matched against a strict
regular expression; it is never passed to ``eval`` or ``sympify``.

Examples
--------
>>> from verify.numbers import parse_rational
>>> parse_rational("-0.2077")
Fraction(-2077, 10000)
>>> parse_rational(1.38)
Fraction(69, 50)
>>> parse_rational("3/-4")
Traceback (most recent call last):
...
verify.errors.ParseError: expected a number (integer, 'p/q' or decimal), got '3/-4'
"""

from __future__ import annotations

import math
import numbers
import re
from decimal import Decimal
from fractions import Fraction
from typing import Any

from verify.errors import ParseError

__all__ = ["parse_rational", "format_rational", "Location"]

_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_RATIO = re.compile(r"([+-]?\d+)/(\d+)")
# Exponents beyond this are almost certainly typos, and Fraction('1e999999999')
# would try to build a gigantic integer.
_MAX_EXPONENT = 10_000


class Location:
    """Where a value came from, for error messages.

    Parameters
    ----------
    source : str, optional
        File name (or ``"argument --times"`` and the like).
    matrix : str, optional
        Matrix name (``"A"``, ``"C"``, ...).
    row, column : int, optional
        Zero-based position; printed one-based, as people count.

    Examples
    --------
    >>> str(Location("plant.toml", "A", 1, 2))
    'plant.toml: matrix A, row 2, column 3'
    """

    __slots__ = ("source", "matrix", "row", "column")

    def __init__(self, source: str | None = None, matrix: str | None = None,
                 row: int | None = None, column: int | None = None):
        self.source = source
        self.matrix = matrix
        self.row = row
        self.column = column

    def at(self, row: int | None = None, column: int | None = None) -> "Location":
        """Return a copy pointing at another entry."""
        return Location(self.source, self.matrix,
                        self.row if row is None else row,
                        self.column if column is None else column)

    def __str__(self) -> str:
        parts = []
        if self.matrix is not None:
            parts.append(f"matrix {self.matrix}")
        if self.row is not None:
            parts.append(f"row {self.row + 1}")
        if self.column is not None:
            parts.append(f"column {self.column + 1}")
        inner = ", ".join(parts)
        if self.source and inner:
            return f"{self.source}: {inner}"
        return self.source or inner


def _fail(where: Location | str | None, what: str) -> ParseError:
    prefix = str(where) if where is not None else ""
    return ParseError(f"{prefix}: {what}" if prefix else what)


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def parse_rational(value: Any, where: Location | str | None = None) -> Fraction:
    """Read one number exactly.

    Parameters
    ----------
    value : int, str, float, Fraction, Decimal, flint.fmpq or flint.fmpz
        The number.  See the module docstring for the accepted forms.
    where : Location or str, optional
        Named in the error message when ``value`` is rejected.

    Returns
    -------
    Fraction

    Raises
    ------
    ParseError
        For bool, NaN, infinities, empty or non-numeric strings, and any other type.

    Examples
    --------
    >>> parse_rational("1e-3")
    Fraction(1, 1000)
    >>> parse_rational("__import__('os').system('true')", "A[0,0]")
    Traceback (most recent call last):
    ...
    verify.errors.ParseError: A[0,0]: expected a number (integer, 'p/q' or decimal), got "__import__('os').system('true')"
    >>> parse_rational(float("nan"))
    Traceback (most recent call last):
    ...
    verify.errors.ParseError: expected a finite number, got nan
    """
    if isinstance(value, bool):
        raise _fail(where, f"expected a number, got the boolean {value!r}")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, numbers.Integral):
        return Fraction(int(value))
    if isinstance(value, float):
        if not math.isfinite(value):
            raise _fail(where, f"expected a finite number, got {value!r}")
        return Fraction(repr(float(value)))  # float(): numpy.float64 reprs as np.float64(...)
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise _fail(where, f"expected a finite number, got {value!r}")
        return Fraction(value)
    if isinstance(value, str):
        return _parse_text(value, where)
    kind = type(value).__name__
    if kind == "fmpq":
        return Fraction(int(value.p), int(value.q))
    if kind == "fmpz":
        return Fraction(int(value))
    if isinstance(value, numbers.Real) and hasattr(value, "__float__"):
        # numpy.float32 and friends: go through the float's shortest repr.
        return parse_rational(float(value), where)
    raise _fail(where, f"expected a number, got {kind} {_shown(value)}")


def _parse_text(text: str, where: Location | str | None) -> Fraction:
    stripped = text.strip()
    if not stripped:
        raise _fail(where, "expected a number, got an empty string")
    match = _RATIO.fullmatch(stripped)
    if match:
        numerator, denominator = int(match.group(1)), int(match.group(2))
        if denominator == 0:
            raise _fail(where, f"zero denominator in {text!r}")
        return Fraction(numerator, denominator)
    if _DECIMAL.fullmatch(stripped):
        mantissa, _, exponent = stripped.lower().partition("e")
        if exponent and abs(int(exponent)) > _MAX_EXPONENT:
            raise _fail(where, f"exponent out of range in {text!r} (|e| <= {_MAX_EXPONENT})")
        return Fraction(stripped)
    lowered = stripped.lower().lstrip("+-")
    if lowered in {"nan", "inf", "infinity"}:
        raise _fail(where, f"expected a finite number, got {text!r}")
    raise _fail(where, f"expected a number (integer, 'p/q' or decimal), got {_shown(text)}")


def format_rational(value: Fraction | Any) -> str:
    """Write an exact number as ``"p"`` or ``"p/q"`` (the inverse of :func:`parse_rational`).

    Examples
    --------
    >>> format_rational(Fraction(-3, 4)), format_rational(Fraction(5))
    ('-3/4', '5')
    """
    value = parse_rational(value)
    if value.denominator == 1:
        return str(value.numerator)
    return f"{value.numerator}/{value.denominator}"
