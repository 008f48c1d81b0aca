"""The stacks of rows ``C A^t`` stop at a time limit that has passed, between two products.

Before, they ran to the end: ``dosbench decide`` of a family at an algebraic point of degree 36
(its rational realization has dimension 108; the entries of ``C A^t`` grow with every power)
under ``--timeout 3`` ran 88 s and 3.6 GB in process before it exited 3.
"""

from __future__ import annotations

import time

import pytest
from hypothesis import given, strategies as st

from verify.exact.matrices import exact_matrix
from verify.observability.primitives import (generalized_observability_matrix, observability_matrix,
                                             sigma_observability_matrix, unobservable_subspace)
from verify.runtime.budget import time_limit
from verify.runtime.errors import BudgetExhausted

A = exact_matrix([[0, 1, 0], [0, 0, 1], [1, 0, 0]])          # ex:cycle, n = 3
C = exact_matrix([[1, 0, 0]])

STACKS = {
    "observability_matrix": lambda: observability_matrix(A, C, 5),
    "generalized_observability_matrix": lambda: generalized_observability_matrix(A, C, [1, 2, 4, 5]),
    "sigma_observability_matrix": lambda: sigma_observability_matrix(A, C, "01101"),
    "unobservable_subspace": lambda: unobservable_subspace(A, C),
}


@pytest.mark.parametrize("name", sorted(STACKS))
def test_a_passed_limit_stops_the_stack(name):
    with time_limit(1e-9, what="decide"):
        time.sleep(0.001)
        with pytest.raises(BudgetExhausted, match=r"time limit of 1e-09 s exhausted \(decide\)"):
            STACKS[name]()


@pytest.mark.parametrize("name", sorted(STACKS))
def test_a_limit_far_away_changes_nothing(name):
    plain = STACKS[name]()
    with time_limit(3600):
        assert STACKS[name]() == plain


ints = st.integers(-3, 3)


@st.composite
def pairs_and_exponents(draw):
    n = draw(st.integers(1, 4))
    p = draw(st.integers(1, 2))
    A = draw(st.lists(st.lists(ints, min_size=n, max_size=n), min_size=n, max_size=n))
    C = draw(st.lists(st.lists(ints, min_size=n, max_size=n), min_size=p, max_size=p))
    times = sorted(draw(st.sets(st.integers(0, 9), min_size=1, max_size=5)))
    return exact_matrix(A), exact_matrix(C), times


@given(pairs_and_exponents())
def test_the_stack_is_the_naive_one_under_a_limit(case):
    """Oracle: each block ``C A^(t - t_0)`` by its own power, no reuse."""
    A, C, times = case
    with time_limit(3600):
        got = generalized_observability_matrix(A, C, times)
    p = C.nrows()
    for i, t in enumerate(times):
        block = C * A ** (t - times[0])
        assert all(got[i * p + r, j] == block[r, j] for r in range(p) for j in range(A.ncols()))
