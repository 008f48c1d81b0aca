"""Points of the parameter space: parsed and printed exactly, and a matrix over Q(p) evaluated,
realized over Q and ranked there.

Layer: ``verify.symbolic``, above :mod:`verify.symbolic.matrices` and :mod:`verify.exact.algebraic`
(real algebraic numbers, primitive elements, restriction of scalars).

A point gives every parameter a value, rational or real algebraic (``root:POLY:LO:HI``).  At an
irrational point the entries are evaluated in the number field the coordinates generate, through
one primitive element; the rank there is the rank of the restriction of scalars divided by the
degree (:func:`verify.exact.algebraic.field_rank`).

Examples
--------
>>> from verify.symbolic.matrices import symbolic_matrix
>>> point_text(parse_point("k=1/2", ["k"])), rank_at(symbolic_matrix([["k", 1]], ["k"]), "k=0")
('k=1/2', 1)

References
----------
``eq:Obs_matrix_DoS`` (the rank of ``O({s_m})`` at a point of the family).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Mapping, Sequence

import flint

from verify.exact.algebraic import RealAlgebraic, field_rank, parse_root, restrict_scalars
from verify.exact.expressions import format_polynomial
from verify.exact.numbers import parse_rational
from verify.runtime.errors import InputError
from verify.symbolic.matrices import SymbolicMatrix, symbolic_matrix
from verify.symbolic.parameters import Parameter, _parameters  # noqa: F401 (Parameter: the doctests)

__all__ = ["parse_point", "point_text", "evaluate_at", "realize_at", "rank_at"]


def _point_value(value: Any, name: str, where: str) -> RealAlgebraic:
    if isinstance(value, RealAlgebraic):
        return value
    if isinstance(value, str):
        text = value.strip()
        if text.startswith("root:"):
            return parse_root(text[len("root:"):], name, where=where)
        return RealAlgebraic.from_rational(parse_rational(text, where))
    if getattr(type(value), "__module__", "").startswith("sympy"):
        if getattr(value, "is_Rational", False):
            return RealAlgebraic.from_rational(Fraction(int(value.p), int(value.q)))
        raise InputError(f"{where}: give an algebraic point as 'root:POLY:LO:HI' or a RealAlgebraic, "
                         f"got the SymPy expression {value}")
    return RealAlgebraic.from_rational(parse_rational(value, where))


def parse_point(point: Any, parameters: Any, *, where: str = "argument --at") -> dict[str, RealAlgebraic]:
    """A point of the parameter space, validated exactly.

    ``point`` is text ``"a=1/3,b=root:b^2-2:1.41:1.42"`` (``NAME=VALUE`` separated by commas; a
    value is an exact number or ``root:POLY:LO:HI``), or a mapping ``{name: value}`` (values:
    numbers, such strings, :class:`RealAlgebraic`).  Every parameter must be given exactly once,
    no other name; the value must lie in the parameter's bounds.  Several irrational
    coordinates are evaluated in the field they generate, through one primitive element
    (:func:`verify.exact.algebraic.primitive_element`; the tensor product of two number fields
    need not be a field, their compositum inside R is).

    Examples
    --------
    >>> p = parse_point("k=root:k^2-2:1.41:1.42", ["k"])
    >>> p["k"].decimal()
    '1.4142135623730950488'
    >>> parse_point("k=1,q=2", ["k"])
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --at: unknown parameter 'q' (declared parameters: k)
    >>> parse_point("k=root:k^2-2:1:3", [Parameter("k", Fraction(0), Fraction(1))])
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --at: k = root:k^2-2:1:3 is outside the bounds k in [0, 1]
    """
    params = _parameters(parameters)
    names = [p.name for p in params]
    if isinstance(point, str):
        items = []
        for part in point.split(","):
            name, sep, value = part.partition("=")
            if not sep or not name.strip() or not value.strip():
                raise InputError(f"{where}: expected NAME=VALUE[,NAME=VALUE...], got {point!r}")
            items.append((name.strip(), value.strip()))
    elif isinstance(point, Mapping):
        items = list(point.items())
    else:
        raise InputError(f"{where}: expected 'NAME=VALUE,...' or a mapping, got {type(point).__name__}")
    out: dict[str, RealAlgebraic] = {}
    for name, value in items:
        name = str(name)
        if name not in names:
            raise InputError(f"{where}: unknown parameter {name!r} (declared parameters: {', '.join(names)})")
        if name in out:
            raise InputError(f"{where}: parameter {name!r} given twice")
        out[name] = _point_value(value, name, f"{where}: {name}")
    missing = [n for n in names if n not in out]
    if missing:
        raise InputError(f"{where}: give a value for every parameter; missing {', '.join(missing)}")
    for p in params:
        if not p.contains(out[p.name]):
            raise InputError(f"{where}: {p.name} = {out[p.name].value_text(p.name)} is outside the bounds "
                             f"{p.bounds_text()}")
    return {n: out[n] for n in names}


def point_text(point: Mapping[str, RealAlgebraic]) -> str:
    """``"a=1/3,b=root:b^2-2:1.41:1.42"`` (accepted back by :func:`parse_point`)."""
    return ",".join(f"{name}={value.value_text(name)}" for name, value in point.items())


def _split_point(point: Mapping[str, RealAlgebraic]) -> tuple[dict[str, Fraction], list[str]]:
    rational = {n: v.rational for n, v in point.items() if v.is_rational}
    irrational = [n for n, v in point.items() if not v.is_rational]
    return rational, irrational


_PRIMITIVE_CACHE: dict[tuple, tuple[RealAlgebraic, list]] = {}


def _primitive_of(point: Mapping[str, RealAlgebraic], names: list[str]) -> tuple[RealAlgebraic, list]:
    """``(γ, images)`` of :func:`verify.exact.algebraic.primitive_element` for the irrational ``names``."""
    from verify.exact.algebraic import primitive_element

    key = tuple((tuple(int(c) for c in point[n].minimal_polynomial.coeffs()), point[n].interval)
                for n in names)
    if key not in _PRIMITIVE_CACHE:
        if len(_PRIMITIVE_CACHE) > 64:
            _PRIMITIVE_CACHE.clear()
        _PRIMITIVE_CACHE[key] = primitive_element([point[n] for n in names])
    return _PRIMITIVE_CACHE[key]


def _value_in_field(f: flint.fmpq_mpoly, indices: list[int], images: list, g: flint.fmpq_poly) -> flint.fmpq_poly:
    """``f`` at the point: the irrational variables ``indices`` replaced by ``images`` (in ``Q(γ)``)."""
    total = flint.fmpq_poly(0)
    powers: dict[tuple[int, int], flint.fmpq_poly] = {}
    for monom, c in zip(f.monoms(), f.coeffs()):
        term = flint.fmpq_poly([c])
        for k, idx in enumerate(indices):
            e = int(monom[idx])
            if e:
                if (k, e) not in powers:
                    p = flint.fmpq_poly(1)
                    for _ in range(e):
                        p = (p * images[k]) % g
                    powers[(k, e)] = p
                term = (term * powers[(k, e)]) % g
        total = (total + term) % g
    return total


def evaluate_at(M: SymbolicMatrix, point: Any) -> tuple[list[list[Any]], RealAlgebraic | None, str | None]:
    """``M`` at a point: ``(rows, α, name)``.

    At a rational point ``rows`` holds ``flint.fmpq`` and ``α`` is None; with one irrational
    coordinate ``name = α`` the entries are elements of ``Q(α)`` as ``flint.fmpq_poly`` in ``α``
    of degree ``< deg α``; with several, ``α`` is a primitive element ``γ`` of the field
    they generate, the entries are in ``Q(γ)`` and ``name`` joins the names with ``+``.  Raises :class:`InputError` at a pole (an entry's denominator
    vanishes there).
    """
    point = parse_point(point, M.parameters) if not _is_point(point, M.parameters) else point
    rational, irrational = _split_point(point)
    subs = {n: flint.fmpq(q.numerator, q.denominator) for n, q in rational.items()}
    if irrational:
        return _evaluate_in_field(M, point, subs, irrational)
    rows = []
    for i, row in enumerate(M.row_lists()):
        out = []
        for j, e in enumerate(row):
            num = e.numerator.subs(subs) if subs else e.numerator
            den = e.denominator.subs(subs) if subs else e.denominator
            dv = den.coeffs()[0] if not den.is_zero() else flint.fmpq(0)
            if den.is_zero() or dv == 0:
                raise InputError(f"the family is undefined at {point_text(point)}: the denominator "
                                 f"{format_polynomial(e.denominator)} of entry ({i + 1}, {j + 1}) vanishes")
            nv = num.coeffs()[0] if not num.is_zero() else flint.fmpq(0)
            out.append(nv / dv)
        rows.append(out)
    return rows, None, None


def _evaluate_in_field(M: SymbolicMatrix, point, subs: dict, irrational: list[str]):
    """:func:`evaluate_at` at an irrational point: entries in ``Q(γ)``, ``γ`` the coordinate
    itself or, for several, a primitive element of the field they generate
    (:func:`verify.exact.algebraic.primitive_element`, which returns ``(α, [x])`` for one)."""
    from verify.exact.algebraic import inverse_mod

    gamma, images = _primitive_of(point, irrational)
    g = flint.fmpq_poly(gamma.minimal_polynomial)
    indices = [M.parameters.index(n) for n in irrational]
    rows = []
    for i, row in enumerate(M.row_lists()):
        out = []
        for j, e in enumerate(row):
            num = e.numerator.subs(subs) if subs else e.numerator
            den = e.denominator.subs(subs) if subs else e.denominator
            dv = _value_in_field(den, indices, images, g)
            if dv.is_zero():
                raise InputError(f"the family is undefined at {point_text(point)}: the denominator "
                                 f"{format_polynomial(e.denominator)} of entry ({i + 1}, {j + 1}) vanishes")
            out.append((_value_in_field(num, indices, images, g) * inverse_mod(dv, g)) % g)
        rows.append(out)
    return rows, gamma, "+".join(irrational)


def _is_point(point: Any, names: Sequence[str]) -> bool:
    return (isinstance(point, Mapping) and list(point) == list(names)
            and all(isinstance(v, RealAlgebraic) for v in point.values()))


def realize_at(M: SymbolicMatrix, point: Any) -> tuple[flint.fmpq_mat, int]:
    """``(R, d)``: the rational matrix of ``M`` at the point and the degree ``d`` of the point.

    At a rational point ``R = M(p)`` (``d = 1``); at an irrational point of degree ``d``, ``R`` is
    the restriction of scalars (:func:`verify.exact.algebraic.restrict_scalars`, ``md x nd``).

    >>> R, d = realize_at(symbolic_matrix([["k", 1]], ["k"]), "k=root:k^2-2:1.41:1.42")
    >>> d, R.nrows(), R.ncols()
    (2, 2, 4)
    """
    rows, alpha, _ = evaluate_at(M, point)
    if alpha is None:
        return flint.fmpq_mat(M.rows, M.cols, [v for r in rows for v in r]), 1
    return restrict_scalars(rows, flint.fmpq_poly(alpha.minimal_polynomial)), alpha.degree


def rank_at(M: Any, point: Any, parameters: Any = None) -> int:
    """The exact rank of ``M`` at a rational or real algebraic point (over C).

    >>> M = symbolic_matrix([["k", 2], [1, "k"]], ["k"])
    >>> rank_at(M, "k=3"), rank_at(M, "k=root:k^2-2:1.41:1.42")
    (2, 1)
    """
    M = M if isinstance(M, SymbolicMatrix) else symbolic_matrix(M, parameters)
    rows, alpha, _ = evaluate_at(M, point)
    if alpha is None:
        return flint.fmpq_mat(M.rows, M.cols, [v for r in rows for v in r]).rank()
    return field_rank(rows, flint.fmpq_poly(alpha.minimal_polynomial))
