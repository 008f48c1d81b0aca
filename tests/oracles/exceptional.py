"""Brute-force oracle for generic ranks, gcds of minors and exceptional sets of matrix families.

Layer: tests only.  Imports SymPy and nothing from :mod:`verify.symbolic.exceptional` or
:mod:`verify.exact.algebraic`: matrices come in as ``sympy.Matrix`` of rational functions.

It follows the definitions literally:

* generic rank: SymPy ``DomainMatrix`` over the fraction field ``QQ(p)``;
* ``D_r``: *every* ``r x r`` minor of the matrix with the common denominator cleared
  (``sympy.Matrix.det``), then ``sympy.gcd`` of all of them -- no elimination theory;
* exceptional points (one parameter): SymPy's own real root isolation (``Poly.real_roots``)
  of that gcd, the poles (roots of the entry denominators) removed, each point's rank over
  ``QQ.algebraic_field(root)`` (SymPy's number-field matrices).

Exponential in the size; meant for matrices up to about 4 x 4.

Examples
--------
>>> import sympy
>>> from oracles.exceptional import brute_force_exceptional_points, brute_force_minors_gcd
>>> k = sympy.Symbol("k")
>>> M = sympy.Matrix([[1, 0], [-1, k]])
>>> brute_force_minors_gcd(M, [k])
(2, k)
>>> brute_force_exceptional_points(M, k)
[(0, 1)]
"""

from __future__ import annotations

import itertools
from typing import Any, Sequence

import flint
import sympy
from sympy import QQ
from sympy.polys.matrices import DomainMatrix

__all__ = [
    "brute_force_generic_rank",
    "brute_force_minors_gcd",
    "brute_force_exceptional_points",
    "rank_over_number_field",
    "flint_to_sympy",
]


def flint_to_sympy(f: Any, symbols: Sequence[sympy.Symbol]) -> sympy.Expr:
    """A python-flint polynomial (integer or rational coefficients) as a SymPy expression, from its
    terms (not from text): how the tests hand our answers to the oracle.

    >>> import flint, sympy
    >>> a, b = sympy.symbols("a b")
    >>> flint_to_sympy(flint.fmpz_mpoly_ctx.get(("a", "b"), "lex").from_dict({(2, 0): 3, (0, 1): -1}), [a, b])
    3*a**2 - b
    """
    def coefficient(c):
        return sympy.Rational(int(c.p), int(c.q)) if isinstance(c, flint.fmpq) else sympy.Integer(int(c))

    return sympy.Add(*[coefficient(c) * sympy.Mul(*[s**int(e) for s, e in zip(symbols, m)])
                       for m, c in zip(f.monoms(), f.coeffs())])


def _cleared(M: sympy.Matrix) -> tuple[sympy.Matrix, sympy.Expr]:
    """``(δ M, δ)`` with ``δ`` the lcm of the entry denominators."""
    dens = [sympy.fraction(sympy.cancel(e))[1] for e in M]
    delta = sympy.lcm_list(dens) if dens else sympy.Integer(1)
    return (M * delta).applyfunc(sympy.cancel), delta


def brute_force_generic_rank(M: sympy.Matrix, symbols: Sequence[sympy.Symbol]) -> int:
    """Rank over ``QQ(symbols)`` (SymPy's DomainMatrix over the fraction field)."""
    K = QQ.frac_field(*symbols)
    D = DomainMatrix([[K.from_sympy(sympy.cancel(e)) for e in M.row(i)] for i in range(M.rows)],
                     M.shape, K)
    return D.rank()


def brute_force_minors_gcd(M: sympy.Matrix, symbols: Sequence[sympy.Symbol]) -> tuple[int, sympy.Expr]:
    """``(r, D_r)``: the generic rank and the monic gcd of all ``r x r`` minors of ``δ M``."""
    r = brute_force_generic_rank(M, symbols)
    P, _ = _cleared(M)
    if r == 0:
        return 0, sympy.Integer(1)
    g = sympy.Integer(0)
    for I in itertools.combinations(range(P.rows), r):
        for J in itertools.combinations(range(P.cols), r):
            minor = sympy.expand(P.extract(list(I), list(J)).det(method="berkowitz"))
            g = sympy.gcd(g, minor)
    poly = sympy.Poly(g, *symbols, domain="QQ")
    return r, poly.monic().as_expr() if not poly.is_zero else sympy.Integer(0)


def rank_over_number_field(M: sympy.Matrix, symbol: sympy.Symbol, root: Any) -> int:
    """Rank of ``M(root)`` over ``QQ(root)`` (``root`` rational or a ``CRootOf``).

    Each entry of ``δ M`` (a polynomial in ``symbol``) is evaluated by Horner's rule in
    SymPy's number field ``QQ.algebraic_field(root)``, whose generator is ``root``.
    """
    if root.is_Rational:
        return M.subs(symbol, root).applyfunc(sympy.cancel).rank()
    K = QQ.algebraic_field(root)
    assert K.ext == root or sympy.simplify(K.ext.as_expr() - root) == 0
    gen = K([1, 0])
    P, delta = _cleared(M)

    def value(expr):
        coeffs = sympy.Poly(expr, symbol, domain="QQ").all_coeffs()
        acc = K.zero
        for c in coeffs:
            acc = acc * gen + K.convert(c, QQ)
        return acc

    assert value(delta) != K.zero
    rows = [[value(P[i, j]) for j in range(P.cols)] for i in range(P.rows)]
    return DomainMatrix(rows, P.shape, K).rank()


def brute_force_exceptional_points(M: sympy.Matrix, symbol: sympy.Symbol, lo: Any = None,
                                   hi: Any = None) -> list[tuple[Any, int]]:
    """``[(root, rank)]``, ascending: real ``k`` in ``[lo, hi]`` off the poles with ``rank M(k) < r``."""
    r, g = brute_force_minors_gcd(M, [symbol])
    if r == 0 or sympy.Poly(g, symbol).degree() < 1:
        return []
    poles = set()
    for e in M:
        den = sympy.fraction(sympy.cancel(e))[1]
        if sympy.Poly(den, symbol).degree() >= 1:
            poles.update(sympy.Poly(den, symbol).real_roots())
    out = []
    for root in sorted(set(sympy.Poly(g, symbol).real_roots()), key=lambda x: sympy.N(x, 50)):
        if root in poles:
            continue
        if lo is not None and root < lo:
            continue
        if hi is not None and root > hi:
            continue
        out.append((root, rank_over_number_field(M, symbol, root)))
    return out
