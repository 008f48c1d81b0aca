"""Eigenvalue-ratio period L against a naive oracle (distinct eigenvalue counts of A^k)."""

import math

import flint
import pytest
from hypothesis import given, strategies as st

from verify.matrices import exact_matrix, matrix_power
from oracles.plants import block_diag, unimodular
from verify.periods import (distinct_nonzero_eigenvalue_polynomial, eigenvalue_ratio_period,
                            ratio_orders)


def distinct_nonzero(A):
    """Number of distinct nonzero eigenvalues of A: degree of the squarefree part of chi_A / x^k."""
    return distinct_nonzero_eigenvalue_polynomial(A).degree()


def oracle_period(A, kmax=60):
    """Naive: the least k <= kmax at which A^k has the fewest distinct nonzero eigenvalues.

    Eigenvalue classes merge exactly at the multiples of each ratio order, so the minimum of
    the count over k is reached exactly at the multiples of L (valid when L <= kmax).
    Independent of the ratio-polynomial construction used by eigenvalue_ratio_period.
    """
    counts = {k: distinct_nonzero(matrix_power(A, k)) for k in range(1, kmax + 1)}
    best = min(counts.values())
    return min(k for k, c in counts.items() if c == best)


ROT90 = [[0, -1], [1, 0]]
CYCLE3 = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]
COMP_PHI5 = [[0, 0, 0, -1], [1, 0, 0, -1], [0, 1, 0, -1], [0, 0, 1, -1]]   # companion of Phi_5


@pytest.mark.parametrize("blocks, expected", [
    ([[[2]], [[0, -2], [2, 0]]], 4),          # 2, 2i, -2i: the mixed-order trap
    ([[[2]], [[-2]]], 2),
    ([[[1]], [[2]]], 1),
    ([ROT90], 2),                             # i, -i: ratio -1
    ([CYCLE3], 3),
    ([[[0, 1], [0, 0]], [[3]]], 1),           # zero eigenvalues are ignored
    ([[[0]], [[0]]], 1),
    ([COMP_PHI5], 5),
    ([CYCLE3, ROT90], 12),
    ([[[3, 1], [0, 3]], [[-3]]], 2),          # Jordan block: repeated eigenvalue counted once
    ([[["3/5", "-4/5"], ["4/5", "3/5"]]], 1),  # irrational angle
])
def test_known_periods(blocks, expected):
    A = exact_matrix(block_diag(*blocks))
    assert eigenvalue_ratio_period(A) == expected
    assert oracle_period(A) == expected


def test_orders_are_read_not_inferred():
    A = exact_matrix(block_diag([[2]], [[0, -2], [2, 0]]))
    assert ratio_orders(A) == [2, 4]


unimodular_steps = st.lists(st.tuples(st.integers(0, 3), st.integers(0, 3), st.integers(-2, 2)),
                            max_size=4)


def conjugate(M, steps):
    """U M U^{-1} for a product U of elementary integer matrices (det 1)."""
    U = unimodular(M.nrows(), steps)
    return U * M * U.inv()


@given(st.lists(st.sampled_from([[[1]], [[-1]], [[2]], [[-2]], [[3]], [[0]], ROT90, CYCLE3,
                                 [[0, -2], [2, 0]], [[0, 2], [-2, -2]]]),
                min_size=1, max_size=3),
       unimodular_steps)
def test_against_oracle(blocks, steps):
    A = exact_matrix(block_diag(*blocks))
    A = conjugate(A, steps)
    L = eigenvalue_ratio_period(A)
    assert L == oracle_period(A)
    # A^L is non-degenerate: no two distinct nonzero eigenvalues of A^L have a root-of-unity ratio
    assert eigenvalue_ratio_period(matrix_power(A, L)) == 1
    assert all(L % m == 0 for m in ratio_orders(A))
    assert L == math.lcm(1, *ratio_orders(A))


@given(st.lists(st.lists(st.integers(-4, 4), min_size=4, max_size=4), min_size=4, max_size=4),
       st.lists(st.sampled_from([[[1]], [[-1]], [[2]], ROT90, CYCLE3, [[0, 2], [-2, -2]]]), max_size=2))
def test_factor_pair_series_agrees_with_whole_kronecker(rows, blocks):
    """ratio_orders (factor pairs, power series) == ratio_orders_naive (one Kronecker charpoly)."""
    from verify.periods import ratio_orders_naive

    A = exact_matrix(block_diag(rows, *blocks))
    assert ratio_orders(A) == ratio_orders_naive(A)


def test_series_ratio_polynomial_matches_kronecker():
    from verify.periods import _ratio_poly_series, companion_matrix, _kron, _primitive

    g = flint.fmpz_poly([-28, -123, 43, 2, 1])
    h = flint.fmpz_poly([3, 0, 1])
    for a, b in [(g, g), (g, h), (h, g), (h, h)]:
        K = _kron(companion_matrix(a), companion_matrix(b).inv())
        assert _ratio_poly_series(a, b) == _primitive(K.charpoly())
