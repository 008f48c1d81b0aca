"""The rank of ``O_T`` on ring consensus networks before the wrap (docs/explanation/scale.md,
"Worst-case times on networks", Theorem R).

For ``A = I - ε Lap(C_n)`` measured at the agents ``{0, 1, 3}`` and reception times ``T`` with
``2 max T + 4 <= n``: ``rank O_T = 3|T| - #{t in T : t+1, t+2 in T}``, for every ``ε != 0``.
Checked exactly (ranks over Q of matrices built here by repeated multiplication), on random
``n``, ``ε`` and ``T``; and the hypothesis matters: past the wrap a reception set without
three consecutive times can lose rank.
"""

from __future__ import annotations

from fractions import Fraction

import flint
from hypothesis import given, settings
from hypothesis import strategies as st

from verify.systems.examples import ring_consensus

AGENTS = (0, 1, 3)


def _rank(n: int, eps: Fraction, times: set[int]) -> int:
    A = ring_consensus(n, eps, AGENTS).A
    rows, power = [], flint.fmpq_mat(n, n, [int(i == j) for i in range(n) for j in range(n)])
    for t in range(max(times) + 1):
        if t in times:
            rows.extend([power[a, j] for j in range(n)] for a in AGENTS)
        power = power * A
    return flint.fmpq_mat(rows).rank()


def _triples(times: set[int]) -> int:
    return sum(1 for t in times if t + 1 in times and t + 2 in times)


@st.composite
def _ring_before_the_wrap(draw):
    n = draw(st.integers(8, 36))
    eps = Fraction(draw(st.integers(-5, 5).filter(bool)), draw(st.integers(1, 9)))
    times = draw(st.sets(st.integers(0, (n - 4) // 2), min_size=1, max_size=(n - 4) // 2 + 1))
    return n, eps, times


@settings(max_examples=25, deadline=None)
@given(_ring_before_the_wrap())
def test_rank_before_the_wrap_is_three_per_reception_less_the_triples(case):
    n, eps, times = case
    assert _rank(n, eps, times) == 3 * len(times) - _triples(times)


def test_every_reception_is_worth_three_rows_without_triples():
    """Before the wrap, reception sets with no three consecutive times (the essential patterns
    of any ϖ >= 1) lose nothing: every gap pattern up to t = 10 on the 24-ring."""
    for mask in range(1, 1 << 11):
        times = {t for t in range(11) if mask >> t & 1}
        if _triples(times) == 0:
            assert _rank(24, Fraction(2, 7), times) == 3 * len(times), sorted(times)


def test_past_the_wrap_a_set_without_triples_can_lose_rank():
    """The hypothesis ``2 max T + 4 <= n`` is needed: on the 24-ring (ε = 2/7) the essential
    pattern with receptions at 2, 4, 6, 9, ..., 17 has 8 receptions and no triple, yet rank 23."""
    times = {2, 4, 6, 9, 11, 13, 15, 17}
    assert _triples(times) == 0 and 2 * max(times) + 4 > 24
    assert _rank(24, Fraction(2, 7), times) == 23 < 3 * len(times)
