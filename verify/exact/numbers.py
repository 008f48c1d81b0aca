"""Exact rational numbers from user input.

Layer: bottom of ``verify`` (imports :mod:`verify.runtime.errors` and flint only).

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
regular expression of ASCII digits (``"١"``, fullwidth ``"１/２"`` and superscripts are
rejected, although Python's ``int()`` and ``\\d`` accept them); it is never passed to
``eval`` or ``sympify``.  Numbers whose numerator or denominator would have more than
:data:`MAX_DIGITS` decimal digits are rejected with one message (Python's own
``int()`` limit would raise a bare ``ValueError`` there), and so are exponents beyond
``±MAX_DIGITS``, before any big integer is built.

Examples
--------
>>> from verify.exact.numbers import parse_rational
>>> parse_rational("-0.2077")
Fraction(-2077, 10000)
>>> parse_rational(1.38)
Fraction(69, 50)
>>> parse_rational("3/-4")
Traceback (most recent call last):
...
verify.runtime.errors.ParseError: expected a number (integer, 'p/q' or decimal), got '3/-4'
>>> parse_rational("１/２")
Traceback (most recent call last):
...
verify.runtime.errors.ParseError: expected a number (integer, 'p/q' or decimal), got '１/２'
"""

from __future__ import annotations

import math
import numbers
import re
from decimal import Decimal
from fractions import Fraction
from typing import Any, Iterable

import flint

from verify.runtime.errors import InputError, ParseError
from verify.runtime.io import MAX_DIGITS

__all__ = ["parse_rational", "check_tolerance", "format_rational", "format_exact", "primitive_integers",
           "Location", "ASCII_SPACE", "to_float"]

#: The whitespace allowed around a number (ASCII only, like the digits).
ASCII_SPACE = " \t\r\n\f\v"
# ASCII digits only: Python's \d (and int()) also accept Arabic-Indic, fullwidth, ... digits.
_DECIMAL = re.compile(r"([+-]?)([0-9]*)(?:\.([0-9]*))?(?:[eE]([+-]?[0-9]+))?")
_RATIO = re.compile(r"([+-]?[0-9]+)/([0-9]+)")
_LIMIT = 10 ** MAX_DIGITS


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

    See Also
    --------
    verify.exact.matrices.exact_matrix : a whole matrix, entry by entry.
    verify.dos.models.DosConstraints : reads its bounds with it.

    Examples
    --------
    >>> parse_rational("1e-3")
    Fraction(1, 1000)
    >>> parse_rational("__import__('os').system('true')", "A[0,0]")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.ParseError: A[0,0]: expected a number (integer, 'p/q' or decimal), got "__import__('os').system('true')"
    >>> parse_rational(float("nan"))
    Traceback (most recent call last):
    ...
    verify.runtime.errors.ParseError: expected a finite number, got nan
    """
    if isinstance(value, bool):
        raise _fail(where, f"expected a number, got the boolean {value!r}")
    if isinstance(value, Fraction):
        return _checked(value, where, None)
    if isinstance(value, numbers.Integral):
        return _checked(Fraction(int(value)), where, None)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise _fail(where, f"expected a finite number, got {value!r}")
        return Fraction(repr(float(value)))  # float(): numpy.float64 reprs as np.float64(...)
    if isinstance(value, Decimal):
        # Decimal is what the strict JSON/TOML readers of verify.runtime.io give for a number literal
        # with a fraction or an exponent; check its size before Fraction builds the integer.
        if not value.is_finite():
            raise _fail(where, f"expected a finite number, got {_shown(value)}")
        _, digits, exponent = value.as_tuple()
        if len(digits) > MAX_DIGITS:
            raise _too_long(where, str(value))
        if abs(exponent) > 2 * MAX_DIGITS:
            raise _fail(where, f"exponent out of range in {_shown(str(value))} (|e| <= {MAX_DIGITS})")
        return _checked(Fraction(value), where, str(value))
    if isinstance(value, str):
        return _parse_text(value, where)
    kind = type(value).__name__
    if kind == "fmpq":
        return _checked(Fraction(int(value.p), int(value.q)), where, None)
    if kind == "fmpz":
        return _checked(Fraction(int(value)), where, None)
    if isinstance(value, numbers.Real) and hasattr(value, "__float__"):
        # numpy.float32 and friends: go through the float's shortest repr.
        return parse_rational(float(value), where)
    raise _fail(where, f"expected a number, got {kind} {_shown(value)}")


def check_tolerance(value: Any, name: str = "rtol", *, target_width: bool = False) -> Fraction:
    """A tolerance, read exactly and refused when it means nothing: the one check of a tolerance.

    Two kinds exist in the bench.  A *slack* (``target_width=False``; the ``rtol`` of the
    property checks of :mod:`properties.checks`) is how much rounding a float comparison
    forgives: any finite number ``>= 0`` (``0`` compares exactly).  A *target width*
    (``target_width=True``; ``tol`` of the certified joint spectral radius, ``--tol`` of
    ``dosbench jsr`` and ``dosbench stability``) is the relative width an interval must reach:
    in ``(0, 1)``.  A negative slack would turn every bound into a stricter one and report
    violations of a correct record; NaN would make every comparison false.

    Parameters
    ----------
    value : int, str, float, Fraction, ...
        The tolerance, read by :func:`parse_rational` (floats through their shortest repr).
    name : str
        The argument's name in messages (``"rtol"``, ``"argument --tol"``).
    target_width : bool
        Require ``0 < value < 1`` instead of ``value >= 0``.

    Returns
    -------
    Fraction
        The value, exactly.

    Raises
    ------
    ParseError
        ``value`` is no finite number (NaN, inf, a bool, None, a string that is no number).
    InputError
        ``value`` out of range.

    See Also
    --------
    parse_rational : how the value is read.

    Examples
    --------
    >>> check_tolerance(1e-9)
    Fraction(1, 1000000000)
    >>> check_tolerance(-1e-9)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: rtol must be >= 0, got -1e-09
    >>> check_tolerance(float("nan"))
    Traceback (most recent call last):
    ...
    verify.runtime.errors.ParseError: rtol: expected a finite number, got nan
    >>> check_tolerance("2", "argument --tol", target_width=True)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --tol must be in (0, 1), got '2'
    """
    tol = parse_rational(value, name)
    if target_width and not 0 < tol < 1:
        raise InputError(f"{name} must be in (0, 1), got {_shown(value)}")
    if tol < 0:
        raise InputError(f"{name} must be >= 0, got {_shown(value)}")
    return tol


def _too_long(where: Location | str | None, text: str | None) -> ParseError:
    shown = f" in {_shown(text)}" if text is not None else ""
    return _fail(where, f"number with more than {MAX_DIGITS} digits{shown}")


def _checked(value: Fraction, where: Location | str | None, text: str | None) -> Fraction:
    """``value`` unless its numerator or denominator has more than :data:`MAX_DIGITS` digits."""
    if abs(value.numerator) >= _LIMIT or value.denominator >= _LIMIT:
        raise _too_long(where, text)
    return value


def _parse_text(text: str, where: Location | str | None) -> Fraction:
    stripped = text.strip(ASCII_SPACE)
    if not stripped:
        raise _fail(where, "expected a number, got an empty string")
    match = _RATIO.fullmatch(stripped)
    if match:
        if len(match.group(1).lstrip("+-")) > MAX_DIGITS or len(match.group(2)) > MAX_DIGITS:
            raise _too_long(where, text)
        numerator, denominator = int(match.group(1)), int(match.group(2))
        if denominator == 0:
            raise _fail(where, f"zero denominator in {_shown(text)}")
        return Fraction(numerator, denominator)
    match = _DECIMAL.fullmatch(stripped)
    if match and (match.group(2) or match.group(3)):
        sign, whole, frac, exponent = match.groups()
        frac = frac or ""
        if len(whole) + len(frac) > MAX_DIGITS:
            raise _too_long(where, text)
        if exponent:
            digits = exponent.lstrip("+-")
            if len(digits) > len(str(MAX_DIGITS)) or int(digits) > MAX_DIGITS:
                raise _fail(where, f"exponent out of range in {_shown(text)} (|e| <= {MAX_DIGITS})")
        e = int(exponent or 0) - len(frac)
        mantissa = int(whole + frac or "0")
        value = Fraction(mantissa * 10 ** e) if e >= 0 else Fraction(mantissa, 10 ** -e)
        return _checked(-value if sign == "-" else value, where, text)
    lowered = stripped.lower().lstrip("+-")
    if lowered in {"nan", "inf", "infinity"}:
        raise _fail(where, f"expected a finite number, got {_shown(text)}")
    raise _fail(where, f"expected a number (integer, 'p/q' or decimal), got {_shown(text)}")


def format_rational(value: Fraction | Any) -> str:
    """Write an exact number as ``"p"`` or ``"p/q"`` (the inverse of :func:`parse_rational`).

    Examples
    --------
    >>> format_rational(Fraction(-3, 4)), format_rational(Fraction(5))
    ('-3/4', '5')
    """
    if not isinstance(value, Fraction):
        value = parse_rational(value)
    # flint's conversion has no digit limit: a computed result (an x0 of a certificate) may
    # be longer than any number accepted as input.
    numerator = str(flint.fmpz(value.numerator))
    if value.denominator == 1:
        return numerator
    return f"{numerator}/{flint.fmpz(value.denominator)}"


def format_exact(x: Fraction) -> str:
    """An exact rational as short text: a terminating decimal when one exists, else ``p/q``.

    Exact either way (the decimal is used up to 30 digits after the point); the one text form
    of system, design and ``--at`` output that people read.

    >>> format_exact(Fraction(71, 50)), format_exact(Fraction(1, 3)), format_exact(Fraction(-4))
    ('1.42', '1/3', '-4')
    """
    x = Fraction(x)
    if x.denominator == 1:
        return str(x.numerator)
    d = x.denominator
    twos = fives = 0
    while d % 2 == 0:
        d //= 2
        twos += 1
    while d % 5 == 0:
        d //= 5
        fives += 1
    digits = max(twos, fives)
    if d == 1 and digits <= 30:
        scaled = x * 10 ** digits
        sign = "-" if scaled < 0 else ""
        text = str(abs(scaled.numerator)).rjust(digits + 1, "0")
        return f"{sign}{text[:-digits]}.{text[-digits:]}"
    return f"{x.numerator}/{x.denominator}"


def primitive_integers(values: Iterable[Any], sign: str = "none") -> list[int]:
    """Scale exact numbers to coprime integers (the same ratios); all zeros stay zeros.

    The one definition behind the primitive polynomial of :mod:`verify.exact.periods` (``sign="last"``:
    leading coefficient positive), the primitive certificate vector of :mod:`verify.decision.decide`
    and the kernel witnesses of :mod:`verify.exact.cyclotomic` (``sign="first"``: first nonzero
    entry positive).

    Parameters
    ----------
    values : iterable of exact numbers (int, Fraction, flint.fmpq, flint.fmpz)
    sign : {"none", "first", "last"}
        Which nonzero entry is made positive (``"none"``: keep the signs).

    Examples
    --------
    >>> primitive_integers([Fraction(-1, 2), 0, Fraction(3, 4)], sign="first")
    [2, 0, -3]
    >>> primitive_integers([6, -4], sign="last"), primitive_integers([0, 0])
    ([-3, 2], [0, 0])
    """
    fractions = [v if isinstance(v, Fraction) else
                 Fraction(int(v.p), int(v.q)) if type(v).__name__ == "fmpq" else Fraction(int(v))
                 for v in values]
    den = 1
    for c in fractions:
        den = den * c.denominator // math.gcd(den, c.denominator)
    ints = [int(c * den) for c in fractions]
    g = 0
    for c in ints:
        g = math.gcd(g, c)
    if g == 0:
        return ints
    nonzero = [c for c in ints if c != 0]
    pivot = {"none": 1, "first": nonzero[0], "last": nonzero[-1]}[sign]
    if pivot < 0:
        g = -g
    return [c // g for c in ints]


def _shown_float(value: Any, exact: Fraction) -> str:
    if isinstance(value, str):
        text = repr(value)
        return text if len(text) <= 40 else text[:37] + "..."
    # the exponent from bit lengths: str() of a long integer may exceed Python's digit limit
    p, q = abs(exact.numerator), exact.denominator
    if p == 0:
        return "0"
    exponent = round((p.bit_length() - q.bit_length()) * math.log10(2))
    sign = "-" if exact < 0 else ""
    return f"{sign}about 1e{exponent}"


def to_float(value: Any, name: str) -> float:
    """``value`` (anything :func:`parse_rational` reads) as a finite float64: the one door from
    an exact number into the float side (:mod:`model.control.floats`; pure Python, so the command
    line reads a ``--timeout`` without importing numpy).

    Parameters
    ----------
    value : int, str, Fraction, Decimal, flint.fmpq, float, ...
    name : str
        What the value is, for the message (``"argument --rho"``, ``"A[2, 1]"``).

    Raises
    ------
    InputError
        Not a number, too large for a float64, or nonzero and rounding to 0.

    Examples
    --------
    >>> to_float(Fraction(1, 3), "x")
    0.3333333333333333
    >>> to_float(-10**400, "x")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: x = -about 1e400 does not fit in a float64 (|x| must be below 1.8e308)
    """
    if isinstance(value, float) and math.isfinite(value):
        return value
    exact = parse_rational(value, name)          # ParseError (an InputError) for non-numbers
    try:
        result = exact.numerator / exact.denominator     # correctly rounded, like float(Fraction)
    except OverflowError:
        result = math.inf
    if math.isinf(result):
        raise InputError(f"{name} = {_shown_float(value, exact)} does not fit in a float64 "
                         f"(|x| must be below 1.8e308)")
    if result == 0 and exact != 0:
        raise InputError(f"{name} = {_shown_float(value, exact)} is nonzero but below the float64 "
                         "range (it would become 0)")
    return result
