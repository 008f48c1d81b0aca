"""Generic ranks and gcds of minors (verify.symbolic.elimination) against the brute-force oracle
``tests/oracles/exceptional.py`` (every minor expanded with SymPy) and SymPy's ``Matrix.rank``.
"""

import pytest
import sympy
from hypothesis import given, settings, strategies as st

from oracles.exceptional import brute_force_generic_rank, brute_force_minors_gcd, flint_to_sympy
from properties.strategies import parametric_matrices
from verify.symbolic.elimination import determinantal_divisor, generic_rank
from verify.symbolic.matrices import symbolic_matrix

k_, a_, b_ = sympy.symbols("k a b", real=True)


def _sympy_gcd_text(expr, symbols):
    """The oracle's monic gcd, as the primitive integer polynomial we print."""
    if expr == 1:
        return "1"
    poly = sympy.Poly(expr, *symbols, domain="QQ")
    _, prim = poly.clear_denoms(convert=True)
    prim = prim.primitive()[1]
    if prim.LC() < 0:
        prim = -prim
    return prim


def _ours_as_sympy(D, symbols):
    expr = sympy.Integer(1)
    for f, e in D.factors:
        expr *= flint_to_sympy(f, symbols) ** e
    return sympy.Poly(expr, *symbols, domain="QQ")


@given(st.integers(1, 4), st.integers(1, 3), st.one_of(st.none(), st.integers(0, 2)), st.data())
@settings(max_examples=40)
def test_generic_rank_and_minors_gcd_one_parameter(rows, cols, rank, data):
    M = data.draw(parametric_matrices(rows, cols, max_rank=rank, max_degree=2, denominators=True))
    S = M.to_sympy()
    assert generic_rank(M) == brute_force_generic_rank(S, [k_])
    D = determinantal_divisor(M)
    r, g = brute_force_minors_gcd(S, [k_])
    assert D.rank == r
    if r:
        ours = _ours_as_sympy(D, [k_])
        theirs = sympy.Poly(g, k_, domain="QQ")
        assert ours.monic() == theirs.monic()


@given(st.integers(1, 3), st.integers(1, 3), st.one_of(st.none(), st.integers(1, 2)), st.data())
@settings(max_examples=25)
def test_generic_rank_and_minors_gcd_two_parameters(rows, cols, rank, data):
    M = data.draw(parametric_matrices(rows, cols, parameters=("a", "b"), max_rank=rank, max_degree=1))
    S = M.to_sympy()
    assert generic_rank(M) == brute_force_generic_rank(S, [a_, b_])
    D = determinantal_divisor(M)
    r, g = brute_force_minors_gcd(S, [a_, b_])
    assert D.rank == r
    if r:
        assert _ours_as_sympy(D, [a_, b_]).monic() == sympy.Poly(g, a_, b_, domain="QQ").monic()


@pytest.mark.parametrize("entries, expected", [
    ([["k", 1], ["k^2", "k"]], 1),
    ([["k", 1], ["k^2", "k + 1"]], 2),
    ([["a", "b"], ["a^2", "a*b"]], 1),
    ([["0", "0"]], 0),
    ([["1/(k - 1)", "k"], ["1", "k^2 - k"]], 1),
])
def test_generic_rank_against_sympy_matrix_rank(entries, expected):
    M = symbolic_matrix(entries, sorted({c for row in entries for e in row for c in str(e)
                                         if c in "kab"}) or ["k"])
    assert generic_rank(M) == expected == M.to_sympy().rank(simplify=True)


def test_determinantal_divisor_is_not_a_single_minor():
    """Minors k^2, k(k-1), -k^3 of a 3x2 matrix: the gcd is k, with rank 1 on k = 0."""
    M = symbolic_matrix([["k", 0], [0, "k"], ["k^2", "k - 1"]], ["k"])
    D = determinantal_divisor(M)
    assert D.rank == 2 and D.text() == "k" and D.local_ranks == (1,)
    assert str(D.pivot_minor) != "k"        # the elimination's minor has more factors than D_r
