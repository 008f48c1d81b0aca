"""The periodic lower bound on the worst-case time: against its naive oracle, below the exact
worst time, and equal to it on the rings where the exploration answers."""

from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from oracles.admissibility import naive_admissible
from oracles.periodic_bound import naive_periodic_bound
from oracles.plants import small_plants
from oracles.prefixes import naive_resolved
from verify.decision.periodic_bound import PeriodicLowerBound, periodic_lower_bound
from verify.exact.matrices import exact_matrix
from verify.runtime.budget import time_limit
from verify.runtime.errors import BudgetExhausted, InputError
from verify.systems.examples import ring_consensus
from verify.worsttime.explore import worst_case_time

from tests.verify.worsttime.explore_cases import small_systems

MODES = st.sampled_from(["observability", "reconstructability"])


def check_bound(A, C, varpi, mode):
    """Equal to the oracle; its pattern admissible, unresolved one step before its end, resolved
    at it; never above the exact worst time."""
    b = periodic_lower_bound(A, C, varpi, mode)
    naive = naive_periodic_bound(A, C, varpi, mode)
    assert (None if b is None else b.lower_bound) == (None if naive is None else naive[0]), (b, naive)
    exact = worst_case_time(A, C, varpi, mode=mode)
    if b is None:
        assert not exact.resolved           # observable under varpi: every pattern resolves
        return b
    p = b.pattern
    assert len(p) == b.lower_bound and naive_admissible(p + "1" * (varpi + 1), varpi=varpi)
    assert naive_resolved(A, C, p, mode) and (not p or not naive_resolved(A, C, p[:-1], mode))
    assert p == ("0" * b.lead + "1" + b.cycle * len(p))[:len(p)]
    if exact.resolved:
        assert b.lower_bound <= exact.worst_case_time
    return b


@settings(max_examples=40)
@given(plant=small_plants(), varpi=st.integers(0, 2), mode=MODES)
def test_small_plants_agree_with_the_oracle_and_stay_below_the_worst_time(plant, varpi, mode):
    check_bound(*plant, varpi, mode)


@settings(max_examples=30)
@given(plant=small_systems(max_n=3, max_p=2), varpi=st.integers(0, 2), mode=MODES)
def test_random_integer_plants_singular_ones_included(plant, varpi, mode):
    check_bound(*plant, varpi, mode)


@pytest.mark.parametrize("n, varpi", [(12, 1), (12, 2), (15, 2), (12, 3)])
def test_rings_the_bound_is_the_exact_worst_time(n, varpi):
    """(ϖ + 1) ceil(n / 3), by (0^ϖ 1)^ω, as the exploration finds (n = 24..48 on the scale page)."""
    s = ring_consensus(n, "2/7", [0, 1, 3])
    b = periodic_lower_bound(s.A, s.C, varpi)
    exact = worst_case_time(s, varpi)
    assert b.lower_bound == exact.worst_case_time == (varpi + 1) * -(-n // 3)
    assert b.pattern == ("0" * varpi + "1") * -(-n // 3) and b.certified_by == "row count"


def test_ring_varpi_1_the_bound_passes_the_row_count_by_a_kernel_vector():
    """Under ϖ = 1 the Krylov rows of A^2 need 10 receptions, not 8: the
    prefix with 9 (27 rows of rank 23) is confirmed by a kernel vector; the exact value is 20."""
    s = ring_consensus(24, "2/7", [0, 1, 3])
    b = periodic_lower_bound(s.A, s.C, 1)
    assert (b.lower_bound, b.pattern, b.certified_by) == (20, "01" * 10, "kernel vector over Q")
    assert worst_case_time(s, 1).worst_case_time == 20


def test_a_rank_deficient_prefix_is_confirmed_by_a_kernel_vector():
    P = exact_matrix([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0]])
    C = exact_matrix([[1, 0, 0, 0], [0, 1, 0, 0]])         # C, CP share a row: rank 3 of 4 rows
    b = check_bound(P, C, 0, "observability")
    assert (b.lower_bound, b.pattern, b.certified_by) == (3, "111", "kernel vector over Q")
    assert b.to_dict() == {"lower_bound": 3, "lower_bound_pattern": "111",
                           "lower_bound_text": "(1)^3", "certified_by": "kernel vector over Q",
                           "seconds": round(b.seconds, 6)}
    # under varpi = 1 the row count already proves 4, by (01)^2: no exact work is needed
    assert periodic_lower_bound(P, C, 1).certified_by == "row count"


def test_the_exact_confirmations_have_a_limit_of_their_own():
    """When it passes, the row-count value is returned (ring 24, varpi 1: 16 instead of 20)."""
    s = ring_consensus(24, "2/7", [0, 1, 3])
    b = periodic_lower_bound(s.A, s.C, 1, exact_seconds=1e-9)
    assert (b.lower_bound, b.pattern, b.certified_by) == (16, "01" * 8, "row count")
    # a witness, not an attaining pattern: its prefix one bit shorter is unresolved, but it does
    # not resolve at 16 (it does at 20), as the docstring of PeriodicLowerBound.pattern says
    assert not naive_resolved(s.A, s.C, b.pattern[:-1], "observability")
    assert not naive_resolved(s.A, s.C, b.pattern, "observability")
    assert naive_resolved(s.A, s.C, "01" * 10, "observability")
    with pytest.raises(BudgetExhausted):               # the enclosing limit still raises
        with time_limit(1e-9):
            periodic_lower_bound(s.A, s.C, 1, exact_seconds=60)


def test_a_bad_prime_is_corrected_over_q(monkeypatch):
    """Modulo 5 the rows of 1^ω reach rank 4 one reception late: the confirmation over Q finds
    the third reception's prefix resolved and steps the time down to the true one."""
    import verify.decision.periodic_bound as pb

    A = exact_matrix([[8, 0, 0, 0], [0, 6, 0, 0], [0, 0, 7, 0], [0, 0, 0, 4]])
    C = exact_matrix([[-2, -2, -3, 3], [2, 2, 3, 2]])
    rows = pb._Rows(A, C)
    assert (pb._first_full_rank(rows, 0, 0, 5), pb._first_full_rank(rows, 0, 0, 2**61 - 1)) == (4, 3)
    good = check_bound(A, C, 0, "observability")
    monkeypatch.setattr(pb, "BOUND_PRIMES", (5,))
    bad = periodic_lower_bound(A, C, 0)
    assert (bad.lower_bound, bad.pattern) == (good.lower_bound, good.pattern) == (3, "111")
    assert bad.certified_by == "kernel vector over Q"       # 2 receptions, 4 rows of rank 3


def test_a_kernel_vector_is_kept_only_when_it_is_one_over_q():
    import flint
    import verify.decision.periodic_bound as pb

    assert pb._kernel_vector(flint.fmpz_mat([[1, 2], [2, 4]]), 5) is True
    assert pb._kernel_vector(flint.fmpz_mat([[1, 0], [0, 5]]), 5) is False   # rank 1 modulo 5 only
    assert pb._kernel_vector(flint.fmpz_mat([[1, 0], [0, 1]]), 5) is False


def test_trivial_and_bad_inputs():
    assert periodic_lower_bound(exact_matrix([[1]]), exact_matrix([[0]]), 1) is None   # never resolves
    assert periodic_lower_bound([[2]], [[1]], 3).pattern_text() == "0001"
    assert isinstance(periodic_lower_bound([[2]], [[1]], 0), PeriodicLowerBound)
    with pytest.raises(InputError, match="varpi"):
        periodic_lower_bound([[2]], [[1]], -1)
    with pytest.raises(InputError, match="mode"):
        periodic_lower_bound([[2]], [[1]], 1, "obs")


def test_the_time_limit_holds():
    s = ring_consensus(96, "2/7", [0, 1, 3])
    with pytest.raises(BudgetExhausted):
        with time_limit(1e-6):
            periodic_lower_bound(s.A, s.C, 3)
