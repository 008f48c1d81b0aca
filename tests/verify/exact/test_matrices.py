"""Exact matrices: conversions, validation, nullspace against SymPy."""

from fractions import Fraction

import flint
import numpy as np
import pytest
import sympy
from hypothesis import given, strategies as st

from verify.runtime.errors import DimensionError, ParseError
from verify.exact.matrices import (exact_matrix, hstack, identity, is_zero_matrix, matrix_power,
                             matrix_to_fractions, matrix_to_numpy, matrix_to_strings,
                             matrix_to_sympy, nullspace, rank, statespace_matrices, vstack)

small_rationals = st.fractions(min_value=-5, max_value=5, max_denominator=5)


@st.composite
def rational_matrices(draw, max_rows=5, max_cols=5):
    r = draw(st.integers(1, max_rows))
    c = draw(st.integers(1, max_cols))
    rows = draw(st.lists(st.lists(small_rationals, min_size=c, max_size=c), min_size=r, max_size=r))
    # Low-rank matrices are the interesting ones: sometimes repeat combinations of rows.
    if draw(st.booleans()) and r > 1:
        k = draw(st.integers(0, r - 1))
        rows[k] = [2 * a - b for a, b in zip(rows[0], rows[-1])]
    return exact_matrix(rows)


def test_accepted_containers_agree():
    rows = [[1, "1/2"], [0.25, -3]]
    M = exact_matrix(rows)
    assert exact_matrix(np.array([[1, 0.5], [0.25, -3]])) == M
    assert exact_matrix(sympy.Matrix([[1, sympy.Rational(1, 2)], [sympy.Rational(1, 4), -3]])) == M
    assert exact_matrix(M) == M
    assert exact_matrix(flint.fmpz_mat([[1, 2]])) == exact_matrix([[1, 2]])
    assert exact_matrix([1, 2, 3]).nrows() == 1


@pytest.mark.parametrize("data, error, message", [
    ([], DimensionError, "non-empty"),
    ([[]], DimensionError, "non-empty"),
    ([[1, 2], [3]], DimensionError, r"row 2: has 1 entries, row 1 has 2"),
    ([[1, "x"]], ParseError, r"matrix M, row 1, column 2"),
    ([[1, float("nan")]], ParseError, r"row 1, column 2: expected a finite number"),
    ("1 2; 3 4", ParseError, "expected a matrix"),
    ([[1, [2]]], ParseError, r"column 2"),
    ([[sympy.sqrt(2)]], ParseError, "SymPy expression"),
])
def test_bad_matrices(data, error, message):
    with pytest.raises(error, match=message):
        exact_matrix(data, name="M")


def test_shape_checks():
    with pytest.raises(DimensionError, match="square"):
        exact_matrix([[1, 2]], name="A", square=True)
    with pytest.raises(DimensionError, match="expected 3 columns, got 2"):
        exact_matrix([[1, 2]], name="C", cols=3)
    with pytest.raises(DimensionError, match="expected 2 rows"):
        exact_matrix([[1, 2]], name="B", rows=2)


def test_conversions_roundtrip():
    M = exact_matrix([["1/3", -2], [0, "7/5"]])
    assert exact_matrix(matrix_to_strings(M)) == M
    assert exact_matrix(matrix_to_fractions(M)) == M
    assert matrix_to_sympy(M) == sympy.Matrix([[sympy.Rational(1, 3), -2], [0, sympy.Rational(7, 5)]])
    assert np.allclose(matrix_to_numpy(M), [[1 / 3, -2], [0, 1.4]])
    assert matrix_to_fractions(M)[0][0] == Fraction(1, 3)


def test_statespace_conversion():
    import control  # a runtime dependency: a missing install must fail, not skip
    sys = control.ss([[1.5, 0], [0, -2]], [[1], [0]], [[1, 1]], [[0]], 0.1)
    A, B, C, D = statespace_matrices(sys)
    assert A == exact_matrix([["3/2", 0], [0, -2]])
    assert C == exact_matrix([[1, 1]])


def test_stacking_and_powers():
    I2 = identity(2)
    assert vstack([I2, I2]).nrows() == 4
    assert hstack([I2, I2]).ncols() == 4
    A = exact_matrix([[1, 1], [0, 1]])
    assert matrix_power(A, 0) == I2
    assert matrix_power(A, 5) == exact_matrix([[1, 5], [0, 1]])
    with pytest.raises(DimensionError):
        vstack([I2, exact_matrix([[1, 2, 3]])])


@given(rational_matrices())
def test_nullspace_against_sympy(M):
    N = nullspace(M)
    assert N.nrows() == M.ncols()
    assert is_zero_matrix(M * N)
    assert rank(N) == N.ncols()  # independent columns
    S = matrix_to_sympy(M)
    assert N.ncols() == len(S.nullspace())
    assert rank(M) == S.rank()
