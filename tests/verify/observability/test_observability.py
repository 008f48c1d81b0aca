"""Observability primitives against SymPy, and the case that motivates exactness."""

import numpy as np
import pytest
import sympy
from hypothesis import given, strategies as st

from verify.runtime.errors import DimensionError, InputError, NotObservableError
from verify.exact.matrices import exact_matrix, matrix_to_numpy, matrix_to_sympy, rank
from verify.observability.primitives import (generalized_observability_matrix, is_observable,
                                  observability_index, observability_matrix,
                                  sigma_observability_matrix, unobservable_subspace)

ints = st.integers(-3, 3)


@st.composite
def pairs(draw):
    n = draw(st.integers(1, 4))
    p = draw(st.integers(1, 2))
    A = draw(st.lists(st.lists(ints, min_size=n, max_size=n), min_size=n, max_size=n))
    C = draw(st.lists(st.lists(ints, min_size=n, max_size=n), min_size=p, max_size=p))
    return exact_matrix(A), exact_matrix(C)


def sympy_O(A, C, exponents):
    SA, SC = matrix_to_sympy(A), matrix_to_sympy(C)
    return sympy.Matrix.vstack(*[SC * SA**e for e in exponents])


@given(pairs(), st.lists(st.integers(0, 9), min_size=1, max_size=5, unique=True))
def test_generalized_matrix_against_sympy(pair, times):
    A, C = pair
    times = sorted(times)
    O = generalized_observability_matrix(A, C, times)
    S = sympy_O(A, C, [t - times[0] for t in times])
    assert matrix_to_sympy(O) == S
    assert rank(O) == S.rank()


@given(pairs(), st.lists(st.sampled_from([0, 1]), min_size=1, max_size=7))
def test_sigma_matrix_against_generalized(pair, sigma):
    A, C = pair
    O = sigma_observability_matrix(A, C, sigma)
    received = [j for j, s in enumerate(sigma) if s]
    if received:
        # O_sigma(k) (from time 0) and O({s_m}) (from s_0) differ by the invertible-or-not
        # factor A^{s_0}; compare against the direct SymPy construction instead.
        S = sympy.Matrix.vstack(*[(matrix_to_sympy(C) * matrix_to_sympy(A) ** j) * s
                                  for j, s in enumerate(sigma)])
        assert matrix_to_sympy(O) == S
    else:
        assert rank(O) == 0


@given(pairs())
def test_index_unobservable_subspace_against_sympy(pair):
    A, C = pair
    n = A.nrows()
    S = sympy_O(A, C, range(n))
    assert is_observable(A, C) == (S.rank() == n)
    assert unobservable_subspace(A, C).dim == n - S.rank()
    if S.rank() == n:
        eta = observability_index(A, C)
        assert sympy_O(A, C, range(eta)).rank() == n
        assert eta == 1 or sympy_O(A, C, range(eta - 1)).rank() < n
    else:
        with pytest.raises(NotObservableError, match="not observable"):
            observability_index(A, C)


@pytest.mark.parametrize("n", [12, 16, 20])
def test_diag_vandermonde_exact_rank(n):
    A = exact_matrix([[i + 1 if i == j else 0 for j in range(n)] for i in range(n)])
    C = exact_matrix([[1] * n])
    O = observability_matrix(A, C)
    assert rank(O) == n
    if n == 16:
        # the float rank is wrong: this is why verdicts are exact
        assert np.linalg.matrix_rank(matrix_to_numpy(O)) < n


def test_example_cycle_attack_at_multiples_of_n():
    # ex:cycle: received times avoiding multiples of n never give full rank
    for n in range(3, 8):
        A = exact_matrix([[1 if j == (i + 1) % n else 0 for j in range(n)] for i in range(n)])
        C = exact_matrix([[1] + [0] * (n - 1)])
        assert is_observable(A, C)
        times = [t for t in range(1, 4 * n) if t % n]
        assert rank(generalized_observability_matrix(A, C, times)) == n - 1


def test_input_validation():
    A = exact_matrix([[1, 0], [0, 1]])
    with pytest.raises(InputError, match="strictly increasing"):
        generalized_observability_matrix(A, exact_matrix([[1, 0]]), [0, 2, 2])
    with pytest.raises(InputError, match=">= 0"):
        generalized_observability_matrix(A, exact_matrix([[1, 0]]), [-1, 2])
    with pytest.raises(DimensionError, match="C must have n = 2 columns"):
        observability_matrix(A, exact_matrix([[1, 0, 0]]))
    with pytest.raises(InputError, match="string over"):
        sigma_observability_matrix(A, exact_matrix([[1, 0]]), "10x")
