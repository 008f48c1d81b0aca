"""The observability primitives take what the other queries take (lists, numpy, a System).

Before, ``verify.is_observable([[1]], [[1]])`` raised ``AttributeError`` (a list has no
``nrows``); a plain wrong input must be the bench's :class:`InputError` instead.
"""

import numpy as np
import pytest
from hypothesis import given, strategies as st

import verify
from verify.exact.matrices import exact_matrix
from verify.runtime.errors import InputError

ints = st.integers(-3, 3)


@st.composite
def list_pairs(draw):
    n = draw(st.integers(1, 3))
    p = draw(st.integers(1, 2))
    A = draw(st.lists(st.lists(ints, min_size=n, max_size=n), min_size=n, max_size=n))
    C = draw(st.lists(st.lists(ints, min_size=n, max_size=n), min_size=p, max_size=p))
    return A, C


@given(list_pairs())
def test_lists_and_numpy_give_what_flint_matrices_give(pair):
    A, C = pair
    exact = exact_matrix(A), exact_matrix(C)
    for given_A, given_C in [(A, C), (np.array(A), np.array(C))]:
        assert verify.is_observable(given_A, given_C) == verify.is_observable(*exact)
        assert verify.unobservable_subspace(given_A, given_C) == verify.unobservable_subspace(*exact)
        assert (verify.generalized_observability_matrix(given_A, given_C, [0, 2])
                == verify.generalized_observability_matrix(*exact, [0, 2]))
        assert (verify.sigma_observability_matrix(given_A, given_C, "101")
                == verify.sigma_observability_matrix(*exact, "101"))
    if verify.is_observable(*exact):
        assert verify.observability_index(A, C) == verify.observability_index(*exact)


def test_a_system_in_the_place_of_A():
    s = verify.load_system("circulant4")
    assert verify.is_observable(s) == verify.is_observable(s.A, s.C)
    assert verify.unobservable_subspace(s) == verify.unobservable_subspace(s.A, s.C)
    assert verify.observability_index(s) == verify.observability_index(s.A, s.C)


@pytest.mark.parametrize("function", [verify.is_observable, verify.unobservable_subspace,
                                      verify.observability_index])
@pytest.mark.parametrize("A, C, match", [
    ("abc", [[1]], "A: expected a matrix"),
    (None, [[1]], "A: expected a matrix"),
    ([[1, 0], [0, 1]], None, "give the plant as A and C"),
    ([[1, 0], [0, 1]], "x", "C: expected a matrix"),
    ([[1, 0], [0, 1]], [[1, "y"]], "matrix C, row 1, column 2"),
    ([[1, 0]], [[1, 0]], "square"),
    ([[1, 0], [0, 1]], [[1, 0, 0]], "C must have n = 2 columns"),
])
def test_plain_wrong_input_is_an_input_error(function, A, C, match):
    with pytest.raises(InputError, match=match):
        function(A, C)


@pytest.mark.parametrize("call", [
    lambda: verify.generalized_observability_matrix("abc", [[1]], [0]),
    lambda: verify.generalized_observability_matrix([[1]], None, [0]),
    lambda: verify.sigma_observability_matrix([[1]], [[1, 2]], "1"),
    lambda: verify.sigma_observability_matrix(None, None, "1"),
])
def test_matrix_builders_refuse_plain_wrong_input(call):
    with pytest.raises(InputError):
        call()
