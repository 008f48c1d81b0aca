"""Oracle: the memoised fact-3 search of ``verify.decide`` as it was before issue 16 (a frozen copy).

Layer: tests only.  Imports the exact primitives (:mod:`verify.subspaces`,
:mod:`verify.observability`, :mod:`verify.matrices`) and nothing of
:mod:`verify.scale` or :mod:`verify.primary`, so the fast paths are checked against
an independent implementation of the same theorem (DESIGN fact 3, proved in
:mod:`verify.decide`): for invertible ``A`` with valid period ``L`` the pair is not
observable under ``ϖ`` iff some ``R ⊆ Z_L`` with ``0 ∈ R`` and cyclic gaps
``<= ϖ + 1`` has ``∩_{a ∈ R} U_a ≠ {0}``, ``U_a = {x : A^a x ∈ N_L}``.

The search: depth first over ``R = {0 = r_0 < r_1 < ... < r_m}`` with
``r_{i+1} - r_i <= ϖ + 1``, closing when ``L - r_m <= ϖ + 1``, carrying
``V = ∩ U_{r_i}`` over Q (pruned when ``V = {0}``); failed ``(r_m, V)`` states are
memoised by the canonical RREF key of ``V``.  Kept as the baseline of
``tests/benchmarks/bench_scale.py`` and as the oracle of ``tests/test_scale.py``.

Examples
--------
>>> from oracles.memo_search import MemoSearch
>>> P = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]
>>> MemoSearch(P, [[1, 0, 0]], 3).find(0) is None, MemoSearch(P, [[1, 0, 0]], 3).find(1)[0]
(True, [0, 2])
"""

from __future__ import annotations

from verify.errors import BudgetExhausted
from verify.matrices import exact_matrix, identity
from verify.observability import unobservable_subspace
from verify.subspaces import Subspace

__all__ = ["MemoSearch", "memo_search_find"]


class MemoSearch:
    """Fact-3 search on an invertible pair, with ``U_a`` computed once (copy of ``verify.decide._Search``)."""

    def __init__(self, A, C, L: int):
        A = exact_matrix(A, name="A", square=True)
        C = exact_matrix(C, name="C", cols=A.nrows())
        self.L = L
        self.r = A.nrows()
        self.N_L = unobservable_subspace(A ** L, C)
        self.U: list[Subspace] = [self.N_L]
        if not self.N_L.is_zero():
            power = identity(self.r)
            for _ in range(1, L):
                power = power * A
                self.U.append(self.N_L.preimage(power))
        self.explored = 0

    def find(self, varpi: int, budget: int = 10**9) -> tuple[list[int], Subspace] | None:
        """``(R, ∩ U_a)`` with ``0 ∈ R``, cyclic gaps ``<= varpi + 1``, nonzero intersection; or None."""
        L, step = self.L, varpi + 1
        if self.N_L.is_zero():
            return None
        if step >= L:
            return [0], self.N_L
        failed: set[tuple[int, tuple]] = set()
        path = [0]
        spaces = [self.N_L]
        todo = [list(range(1, min(step, L - 1) + 1))]
        explored = 0
        while todo:
            a, V = path[-1], spaces[-1]
            if L - a <= step:
                self.explored += explored
                return list(path), V
            if not todo[-1]:
                failed.add((a, V.key))
                path.pop(); spaces.pop(); todo.pop()
                continue
            b = todo[-1].pop()
            W = V & self.U[b]
            if W.is_zero() or (b, W.key) in failed:
                continue
            explored += 1
            if explored > budget:
                self.explored += explored
                raise BudgetExhausted(f"oracle search exceeded its budget of {budget} states",
                                      {"states_explored": explored})
            path.append(b); spaces.append(W)
            todo.append(list(range(b + 1, min(b + step, L - 1) + 1)))
        self.explored += explored
        return None


def memo_search_find(A, C, L: int, varpi: int):
    """One-shot :meth:`MemoSearch.find` (``flint.fmpq_mat`` or nested lists)."""
    return MemoSearch(A, C, L).find(varpi)
