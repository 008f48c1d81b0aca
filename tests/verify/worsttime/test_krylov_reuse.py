"""Worst-time computes the Krylov rows of ``(C, A)`` once: the state encoding and the decision it
consults first share them (:func:`verify.decision.scale.reused_krylov_rows`).

Before, ``dosbench worst-time`` of the 1024-agent ring computed them twice (about a second each):
once for the encoding's unobservable subspace, once for the decision's progression ``d = 1``.
"""

from __future__ import annotations

import contextlib
from fractions import Fraction

import flint
from hypothesis import given, strategies as st

import verify.decision.decide as decide_module
import verify.decision.scale as scale
import verify.worsttime.explore as explore
from verify.decision.scale import observed_rows, reused_krylov_rows
from verify.exact.matrices import exact_matrix
from verify.systems.examples import ring_consensus
from verify.worsttime.explore import worst_case_time


def _counting(monkeypatch) -> list:
    calls: list = []
    compute = scale._observed_rows
    monkeypatch.setattr(scale, "_observed_rows", lambda C, M: calls.append(M.nrows()) or compute(C, M))
    return calls


def test_worst_time_of_a_ring_computes_its_krylov_rows_once(monkeypatch):
    ring = ring_consensus(16, Fraction(2, 7), (0, 1, 3))         # period 1: d = 1 is (C, A) itself
    calls = _counting(monkeypatch)
    decide_module._prepared_from_key.cache_clear()               # no decision of an earlier test
    shared = worst_case_time(ring.A, ring.C, 1)
    assert calls == [16]
    # the same call without the shared rows computes them twice, and answers the same
    calls.clear()
    decide_module._prepared_from_key.cache_clear()
    monkeypatch.setattr(explore, "reused_krylov_rows", contextlib.nullcontext)
    alone = worst_case_time(ring.A, ring.C, 1)
    assert calls == [16, 16]
    assert (alone.worst_case_time, alone.worst_case_pattern) == (shared.worst_case_time,
                                                                 shared.worst_case_pattern) == (12, "010101010101")


def test_the_duration_and_frequency_search_of_a_ring_computes_them_once(monkeypatch):
    from verify.worsttime.frequency import frequency_worst_time

    ring = ring_consensus(8, Fraction(2, 7), (0, 1, 3))
    bounds = (2, Fraction(1, 5)), (2, Fraction(1, 5))
    calls = _counting(monkeypatch)
    decide_module._prepared_from_key.cache_clear()
    shared = frequency_worst_time(ring.A, ring.C, *bounds)
    assert calls == [8]
    calls.clear()
    decide_module._prepared_from_key.cache_clear()
    monkeypatch.setattr(scale, "reused_krylov_rows", contextlib.nullcontext)
    alone = frequency_worst_time(ring.A, ring.C, *bounds)
    assert calls == [8, 8]
    assert alone.worst_case_time == shared.worst_case_time == 6


def test_nothing_is_kept_outside_the_block(monkeypatch):
    C, M = exact_matrix([[1, 1]]), exact_matrix([[2, 0], [0, 3]])
    calls = _counting(monkeypatch)
    with reused_krylov_rows():
        with reused_krylov_rows():                   # nested: the outer block's memo
            observed_rows(C, M)
        observed_rows(C, M)
    assert calls == [2] and scale._krylov_memo.get() is None
    observed_rows(C, M)
    observed_rows(C, M)
    assert calls == [2, 2, 2]


def test_a_matrix_changed_after_the_call_is_a_new_pair():
    C, M = exact_matrix([[1, 0]]), exact_matrix([[0, 0], [0, 1]])
    with reused_krylov_rows():
        first = observed_rows(C, M)
        M[0, 1] = 1                                  # the memo kept a copy of the old M
        second = observed_rows(C, M)
        first[0, 0] = 7                              # and hands out copies of its rows
        third = observed_rows(C, exact_matrix([[0, 0], [0, 1]]))
    assert (first.nrows(), second.nrows(), third.nrows()) == (1, 2, 1)
    assert third == flint.fmpz_mat([[1, 0]])


ints = st.integers(-2, 2)


@st.composite
def pair_sequences(draw):
    """A few small pairs, repeats likely, of one or two sizes."""
    pool = []
    for _ in range(draw(st.integers(1, 3))):
        n = draw(st.integers(1, 3))
        p = draw(st.integers(1, 2))
        M = [[draw(ints) for _ in range(n)] for _ in range(n)]
        C = [[draw(ints) for _ in range(n)] for _ in range(p)]
        pool.append((exact_matrix(C), exact_matrix(M)))
    return [pool[i] for i in draw(st.lists(st.integers(0, len(pool) - 1), min_size=1, max_size=8))]


@given(pair_sequences())
def test_the_memo_answers_what_the_computation_answers(pairs):
    """Oracle: the rows computed afresh for every pair, outside any block."""
    with reused_krylov_rows():
        got = [observed_rows(C, M) for C, M in pairs]
    assert got == [scale._observed_rows(C, M) for C, M in pairs]
