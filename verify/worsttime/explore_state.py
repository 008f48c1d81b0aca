"""The state of the worst-time explorations: a time-invariant subspace recursion, and its graph.

The time-invariant state of the worst-time explorations.  :class:`StateEncoding` encodes the
subspace of states still consistent with zero received outputs so that it does not depend on
the time: ``W_k = A^k ker O_σ(k)`` with the recursion ``W_{k+1} = A (W_k ∩ ker C)`` (received)
or ``A W_k`` (lost) for reconstructability, and the Fitting encoding ``G_k = {(A^k x, P x)}``
in ``Q^{n+s}`` for observability (exact for singular ``A`` too); a state is *doomed* when it
contains a nonzero direction no output ever sees.  The explored graphs are successor lists;
:func:`find_cycle` finds a reachable cycle of unresolved states ("not resolved": pump it) and
:func:`state_budget` enforces the state and memory budgets.

Layer: ``verify``, above :mod:`verify.exact.subspaces`, :mod:`verify.exact.matrices` and
:mod:`verify.observability.primitives`.  Used by the layered exploration
(:mod:`verify.worsttime.explore_layers`), the exploration modulo a prime
(:mod:`verify.worsttime.explore_modp`, its cycle search and budgets),
:mod:`verify.worsttime.automaton` and :mod:`verify.worsttime.frequency`.

The proofs: :doc:`/explanation/worst-time` (section "Time-invariant state (both modes)").

References
----------
``assump:consecutiveDOS`` and Section IV-B3 (``O_σ(k)``; Jungers, Kundu, Heemels 2018).

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> enc = StateEncoding(exact_matrix([[0, 1], [0, 0]]), exact_matrix([[1, 0]]), "observability")
>>> enc.m, enc.invertible, enc.start.dim        # the Fitting encoding: n + s coordinates
(4, False, 2)
>>> enc.step(enc.start.basis_columns(), 1).dim, enc.step(enc.start.basis_columns(), 0).dim
(1, 2)
"""

from __future__ import annotations

from typing import Sequence

import flint

from verify.decision.scale import observed_rows
from verify.exact.matrices import (hstack, identity, is_invertible, matrix_power, nullspace, rank, vstack,
                                   zero_matrix)
from verify.exact.subspaces import Subspace, image, kernel
from verify.observability.primitives import SENSOR_MODES as MODES
from verify.exact.matrices import check_pair
from verify.runtime.budget import check_memory, checkpoint
from verify.runtime.errors import BudgetExhausted, InputError

__all__ = [
    "StateEncoding",
    "RESOLVED",
    "MEMORY_EVERY",
    "state_budget",
    "find_cycle",
    "compact_key",
]

#: The successor id of a resolved state in the stored successor lists.
RESOLVED = -1

#: New states between two checks of the memory budget (:func:`verify.runtime.budget.check_memory`).
MEMORY_EVERY = 1024


class StateEncoding:
    """The time-invariant linear recursion for one mode (:doc:`/explanation/worst-time`)."""

    def __init__(self, A: flint.fmpq_mat, C: flint.fmpq_mat, mode: str):
        if mode not in MODES:
            raise InputError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        n = check_pair(A, C)
        p = C.nrows()
        self.n = n
        checkpoint({"stage": "time-invariant encoding", "n": n})
        if is_invertible(A):        # one determinant modulo a prime: Im A^n = Q^n, no power of A
            im_An, ker_An = Subspace.full(n), flint.fmpq_mat(n, 0)
        else:
            An = matrix_power(A, n)
            im_An = image(An)
            ker_An = nullspace(An)                   # n x s
        s = ker_An.ncols() if mode == "observability" else 0
        checkpoint({"stage": "time-invariant encoding: unobservable subspace", "n": n})
        N_uo = _unobservable(A, C)
        Z = N_uo & im_An
        self.invertible = ker_An.ncols() == 0
        if s == 0:
            self.T, self.Cx, self.m = A, C, n
            G0 = identity(n)
            Zcols = Z.basis_columns()
        else:
            U = im_An.basis_columns()                 # n x r
            S = hstack([U, ker_An]) if U.ncols() else ker_An
            P_full = S.inv()
            r = U.ncols()
            P = flint.fmpq_mat(s, n, [P_full[r + i, j] for i in range(s) for j in range(n)])
            self.m = n + s
            self.T = vstack([hstack([A, zero_matrix(n, s)]), hstack([zero_matrix(s, n), identity(s)])])
            self.Cx = hstack([C, zero_matrix(p, s)])
            G0 = vstack([identity(n), P])
            zc = Z.basis_columns()
            top = hstack([zc, zero_matrix(n, s)]) if zc.ncols() else zero_matrix(n, s)
            bottom = hstack([zero_matrix(s, zc.ncols()), identity(s)]) if zc.ncols() else identity(s)
            Zcols = vstack([top, bottom])
        self.start = Subspace.from_columns(G0)
        self.Z = Zcols if Zcols.ncols() else None
        self.zdim = Zcols.ncols()

    def step(self, B: flint.fmpq_mat, bit: int) -> Subspace:
        """Successor of the subspace spanned by the columns of ``B``."""
        if bit:
            K = nullspace(self.Cx * B)
            if K.ncols() == 0:
                return Subspace.zero(self.m)
            B = B * K
        return Subspace.from_columns(self.T * B)

    def doomed(self, G: Subspace) -> bool:
        if self.Z is None or G.dim == 0:
            return False
        return rank(hstack([G.basis_columns(), self.Z])) < G.dim + self.zdim



def _unobservable(A: flint.fmpq_mat, C: flint.fmpq_mat) -> Subspace:
    """The unobservable subspace of ``(C, A)`` as the annihilator of the Krylov rows of
    :func:`verify.decision.scale.observed_rows` (full rank modulo a prime proves ``{0}``;
    otherwise lifted and proved, or exact doubling), with checkpoints between its steps:
    the same subspace as :func:`verify.observability.primitives.unobservable_subspace`,
    whose ``n`` powers of ``A`` over Q took 14 s on a 512-agent ring."""
    n = A.nrows()
    rows = observed_rows(C, A)
    if rows.nrows() == n:
        return Subspace.zero(n)
    return kernel(flint.fmpq_mat(rows)) if rows.nrows() else Subspace.full(n)


def state_budget(states: int, max_states: int | None, depth: int, stats) -> None:
    """Called when the ``states``-th state is created: the state budget, and every
    :data:`MEMORY_EVERY` states the memory budget (:func:`verify.runtime.budget.check_memory`).

    Raises
    ------
    BudgetExhausted
        More than ``max_states`` states (``stats()`` as its statistics), or the memory budget.
    """
    if max_states is not None and states > max_states:
        raise BudgetExhausted(f"state budget exhausted: more than {max_states} states "
                              f"(depth {depth})", stats())
    if states % MEMORY_EVERY == 0:
        check_memory(stats)


def find_cycle(succ: list, dims: Sequence[int], stats) -> tuple[int, list] | None:
    """A cycle of expanded states along dimension-preserving edges: ``(first state, edge labels)``.

    Iterative three-colour depth-first search over the stored successor lists
    ``succ[u] = ((label, v), ...)`` (no graph copy).
    """
    colour = bytearray(len(succ))          # 0 new, 1 on the stack, 2 done
    for root in range(len(succ)):
        if colour[root] or succ[root] is None:
            continue
        checkpoint(stats)
        colour[root] = 1
        stack = [(root, 0)]
        while stack:
            u, k = stack[-1]
            out = succ[u] or ()
            if k == len(out):
                colour[u] = 2
                stack.pop()
                continue
            stack[-1] = (u, k + 1)
            _, v = out[k]
            if v == RESOLVED or dims[v] != dims[u] or succ[v] is None:
                continue
            if colour[v] == 1:
                nodes = [w for w, _ in stack]
                at = nodes.index(v)
                return v, [succ[w][kk - 1][0] for w, kk in stack[at:]]
            if colour[v] == 0:
                colour[v] = 1
                stack.append((v, 0))
    return None


def compact_key(G: Subspace) -> tuple:
    """The RREF basis as ``(denominator, integer entries)``: canonical like ``G.key``, cheaper to
    hash and about a quarter of its memory (small Python ints are shared)."""
    numer, den = G.basis.numer_denom()
    return (int(den), tuple(map(int, numer.entries())))
