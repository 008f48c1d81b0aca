"""Worst-time names each of its stages in order (progress line, time limit's statistics), the
lower bound keeps its row-count value when its share of the time runs out, and the decision's
cache of prepared pairs stays bounded."""

from __future__ import annotations

import pytest

import verify.decision.decide as decide_module
from verify.decision.decide import _PairKey, _prepared_from_key
from verify.decision.periodic_bound import periodic_lower_bound
from verify.exact.matrices import exact_matrix
from verify.runtime.budget import stage_listener, time_limit
from verify.runtime.errors import BudgetExhausted
from verify.runtime.progress import ProgressBar
from verify.systems.examples import ring_consensus
from verify.worsttime.explore import worst_case_time

RING = ring_consensus(24, "2/7", [0, 1, 3])      # worst time 24 by (001)^8, 294 states

ORDER = ["the decision first", "period", "lower bound", "lower bound: modular search",
         "lower bound: confirmation over Q", "exploration"]


def test_worst_time_names_its_stages_in_order_and_the_budget_says_the_last():
    seen = []
    with pytest.raises(BudgetExhausted) as info:
        with stage_listener(lambda s: seen.append(s["stage"])), time_limit(600):
            worst_case_time(RING, 2, max_states=20)
    at = [seen.index(name) for name in ORDER]          # each one, once it is reached
    assert at == sorted(at), seen
    assert seen[-1] == "exploration" and info.value.stats["stage"] == "exploration"
    assert info.value.stats["lower_bound"] == 24


def test_the_progress_line_draws_a_new_stage_at_once(capsys, monkeypatch):
    monkeypatch.setattr("sys.stderr.isatty", lambda: False, raising=False)
    bar = ProgressBar("x", enabled=True)
    bar.stage({"stage": "period"})
    bar.stage({"stage": "lower bound"})                # within the same tenth of a second
    bar.stage({"stage": "lower bound"})
    err = capsys.readouterr().err
    assert err.count("stage lower bound") == 1 and err.rindex("period") < err.rindex("lower bound")


def test_no_time_for_the_modular_search_keeps_the_row_count_value():
    b = periodic_lower_bound(RING.A, RING.C, 2, exact_seconds=1e-9)
    assert (b.lower_bound, b.certified_by, b.pattern) == (24, "row count", "001" * 8)
    full = periodic_lower_bound(RING.A, RING.C, 2)
    assert full.lower_bound >= b.lower_bound


def _pair(n: int, shift: int):
    A = exact_matrix([[j + 1 + shift if i == j else 0 for j in range(n)] for i in range(n)])
    return _PairKey(A, exact_matrix([[1] * n]))


def test_the_cache_of_prepared_pairs_is_bounded_in_count_and_size(monkeypatch):
    monkeypatch.setattr(decide_module, "_cache", type(decide_module._cache)())
    for shift in range(20):
        _prepared_from_key(_pair(2, shift))
    assert len(decide_module._cache) == 16                   # the oldest dropped first
    again = _prepared_from_key(_pair(2, 19))
    assert again is _prepared_from_key(_pair(2, 19))         # still reused
    monkeypatch.setattr(decide_module, "_CACHE_ENTRIES", 50)
    _prepared_from_key(_pair(4, 0))
    assert sum(k.A.nrows() ** 2 for k in decide_module._cache) <= 50
    _prepared_from_key(_pair(8, 0))                          # larger than the budget: kept alone
    assert [k.A.nrows() for k in decide_module._cache] == [8]
    _prepared_from_key.cache_clear()
    assert len(decide_module._cache) == 0


def test_a_reduction_that_would_outlast_the_limit_is_not_started():
    from verify.decision.periodic_bound import BOUND_PRIMES, _first_full_rank, _Rows

    rows = _Rows(RING.A, RING.C)
    rows.reduce_rate = 1.0                                   # 1 s per stacked row: 24 s > 10 s
    with time_limit(10), pytest.raises(BudgetExhausted):
        _first_full_rank(rows, 0, 2, BOUND_PRIMES[0])
    rows.reduce_rate = 0.0
    with time_limit(10):
        assert _first_full_rank(rows, 0, 2, BOUND_PRIMES[0]) == 8      # (001)^8: the row count
    assert rows.reduce_rate < 1.0                            # measured, not kept at 1 s


def test_the_enclosing_limit_running_out_in_the_search_still_carries_the_row_count_value(
        monkeypatch):
    import time

    import verify.decision.periodic_bound as periodic_bound
    from verify.runtime.budget import checkpoint

    def slow(*args):                                         # the limit passes inside the search
        time.sleep(0.03)
        checkpoint()

    monkeypatch.setattr(periodic_bound, "_first_full_rank", slow)
    rows = periodic_bound._Rows(RING.A, RING.C)
    with pytest.raises(BudgetExhausted) as info, time_limit(0.02):
        periodic_bound._bound(rows, [(2, 0, j) for j in range(3)], None)
    assert info.value.stats["lower_bound"] == 24
    assert info.value.stats["lower_bound_pattern"] == "001" * 8
