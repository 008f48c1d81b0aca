"""certify's re-decision of detectability / stabilizability (the residue row bases shared by
every pattern of one period) agrees with the former pattern-by-pattern lifting
(oracles.lifted_patterns) on random plants with rotations (periods 1 to 12)."""

from __future__ import annotations

import flint
from hypothesis import given, settings, strategies as st

from oracles.lifted_patterns import naive_asymptotic_holds
from verify.certify.actuation import MAX_CHECKED_PERIOD, actuation_holds
from verify.exact.periods import eigenvalue_ratio_period

_BLOCKS = [[[0, -1], [1, 0]], [[0, -1], [1, -1]], [[1, 0], [0, -1]], [[0, 1], [1, 0]],
           [[1, -1], [1, 0]], [[2, 0], [0, 1]], [[1, 1], [0, 1]]]
_SCALES = [flint.fmpq(1), flint.fmpq(1, 2), flint.fmpq(2)]
_small = st.integers(-1, 1)


@st.composite
def rotating_plants(draw):
    """A = T (s1 D1 ⊕ s2 D2 ⊕ d) T^{-1} (n = 2 to 5) and one or two output rows."""
    parts = draw(st.lists(st.sampled_from(range(len(_BLOCKS))), min_size=1, max_size=2))
    extra = draw(st.sampled_from([None, -1, 0, flint.fmpq(1, 2), 2]))
    n = 2 * len(parts) + (extra is not None)
    D = flint.fmpq_mat(n, n)
    for b, j in enumerate(parts):
        s = draw(st.sampled_from(_SCALES))
        for i in range(2):
            for k in range(2):
                D[2 * b + i, 2 * b + k] = s * _BLOCKS[j][i][k]
    if extra is not None:
        D[n - 1, n - 1] = extra
    T = flint.fmpq_mat(n, n)
    for i in range(n):
        for k in range(n):
            T[i, k] = (1 if i == k else 0) + (draw(_small) if k > i else 0)
    A = T * D * T.inv()
    p = draw(st.integers(1, 2))
    C = flint.fmpq_mat(p, n, [draw(st.integers(-1, 2)) for _ in range(p * n)])
    return A, C


@settings(max_examples=40, deadline=None)
@given(rotating_plants(), st.integers(0, 3), st.sampled_from(["detectability", "stabilizability"]))
def test_shared_residue_bases_agree_with_the_pattern_by_pattern_lifting(plant, varpi, mode):
    A, C = plant
    M = C if mode == "detectability" else C.transpose()
    L = eigenvalue_ratio_period(A)
    if L > MAX_CHECKED_PERIOD:
        assert actuation_holds(A, M, varpi, mode) is None
        return
    assert actuation_holds(A, M, varpi, mode) == naive_asymptotic_holds(A, M, varpi, L, mode)
