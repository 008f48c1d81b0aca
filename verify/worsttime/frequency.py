"""(C2) decided exactly under duration *and* frequency bounds (finite ``Π_d``, ``Π_f``).

Decides (C2) under finite duration *and* frequency budgets ``(Π_d, ν_d)``, ``(Π_f, ν_f)``.
Theorem 7 (exact and terminating): explore the states ``(G, q)`` (the subspace of
:mod:`verify.worsttime.explore_state`, the exact slack state ``q`` of
:class:`~verify.dos.models.DosConstraints`) layer by layer, keeping non-dominated states; a
doomed state or the *pumping test* (a closed residue set ``R`` with ``y ≠ 0`` in ``Y ∩ V_R``
and an infinite admissible continuation receiving only at phases of ``R``, decided by a
Karp-Miller search over ``(j mod L, q)``, finite by Dickson's and König's lemmas; residue sets
that cannot be pumped are skipped by Theorem 5 of :mod:`verify.worsttime.region`) proves
*not observable* with a lasso ``stem · cycle^ω``; the layers emptying proves observable, with
the worst time.

Layer: ``verify`` decision procedure beside :mod:`verify.worsttime.duration` (Theorem 1 there) and
:mod:`verify.worsttime.region` (Theorem 5, used to skip residue sets that cannot be pumped); it uses the
time-invariant encoding of :mod:`verify.worsttime.explore_state` and the slack automaton of
:class:`verify.dos.models.DosConstraints`.

The proof: :doc:`/explanation/duration-frequency` (section "(C2) decided exactly under duration
and frequency bounds").

Examples
--------
>>> A = [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0]]; C = [[1, 0, 0, 0]]
>>> r = frequency_worst_time(A, C, (2, "1/5"), (1, "1/10"))
>>> r.resolved, r.worst_case_time
(True, 8)
>>> frequency_worst_time(A, C, (2, "1/4"), (1, "1/4")).certificate[1]
'0111'
"""

from __future__ import annotations

import time
from typing import Any

from verify.runtime.budget import checkpoint, time_limit
from verify.runtime.errors import BudgetExhausted
from verify.exact.matrices import exact_matrix, matrix_power
from verify.exact.matrices import check_pair
from verify.observability.primitives import validate_mode
from verify.exact.subspaces import Subspace

__all__ = ["frequency_worst_time", "pumping_lasso"]


def pumping_lasso(constraints, q, R: frozenset, L: int, *, max_states: int = 200_000):
    """``(stem, cycle)``: an infinite admissible continuation from slack state ``q`` receiving
    only at relative phases in ``R``, or None (Karp-Miller search, Theorem 7).

    >>> from verify.dos.models import DosConstraints
    >>> c = DosConstraints(duration=(0, "1/4"), frequency=(0, "1/4"))
    >>> pumping_lasso(c, c.start, frozenset({0, 1, 2}), 4)
    ('1', '1101')
    >>> pumping_lasso(c, c.start, frozenset({0}), 4) is None
    True
    """
    failed: dict = {}                   # (phase, run bit) -> slack states known to fail
    path: list = []                     # [(phase, q)] on the current branch
    on_path: dict = {}                  # (phase, run bit) -> [(index in path, q)] of the branch
    branches: list = []                 # the successors of each node of ``path`` still to try
    bits: list = []                     # the bits along ``path`` (one fewer than its nodes)
    count = 0

    def dominated_by_failure(ph, st):
        return any(constraints.dominates(f, st) for f in failed.get((ph, st[2] > 0), ()))

    def enter(ph, st):
        """A lasso closing at ``(ph, st)``, else False (a known failure) or None (now on the path)."""
        nonlocal count
        count += 1
        if count > max_states:
            raise BudgetExhausted(f"pumping search: more than {max_states} states", {"states": count})
        checkpoint()
        key = (ph, st[2] > 0)
        for k, st0 in on_path.get(key, ()):          # in path order: the first k closes the lasso
            if constraints.dominates(st, st0):
                word = "".join(bits)
                return word[:k], word[k:]
        if dominated_by_failure(ph, st):
            return False
        on_path.setdefault(key, []).append((len(path), st))
        path.append((ph, st))
        branches.append(iter([(bit, nxt) for bit, nxt in constraints.successors(st)
                              if bit == 0 or ph in R]))
        return None

    # an explicit stack, not recursion: a branch is as long as the slack allows (Pi_d = 10^6)
    found = enter(0, q)
    if found is not None:
        return found or None
    while branches:
        step = next(branches[-1], None)
        if step is None:                 # every continuation of the top node fails
            branches.pop()
            ph, st = path.pop()
            on_path[(ph, st[2] > 0)].pop()
            failed.setdefault((ph, st[2] > 0), []).append(st)
            if bits:
                bits.pop()
            continue
        bit, nxt = step
        bits.append(str(bit))
        found = enter((path[-1][0] + 1) % L, nxt)
        if found:
            return found
        if found is False:
            bits.pop()
    return None


def frequency_worst_time(A: Any, C: Any, duration, frequency, mode: str = "observability", *,
                         max_states: int | None = None, timeout: float | None = None):
    """Exact worst time under ``(Π_d, ν_d)`` and ``(Π_f, ν_f)``, or a lasso certificate.

    Returns a :class:`verify.worsttime.automaton.AutomatonResult` (``certificate = (prefix, cycle, x0)``).
    """
    from verify.worsttime.automaton import AutomatonResult, _hidden_x0, hidden_residue_sets, residue_setup
    from verify.decision.first import DECISION_FIRST_REASON, decision_certificate
    from verify.decision.scale import reused_krylov_rows
    from verify.dos.models import DosConstraints
    from verify.worsttime.duration import closed_residue_sets
    from verify.worsttime.region import lower_chain, pattern_points, _phi

    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C")
    n = check_pair(A, C)
    mode = validate_mode(mode)
    cons = DosConstraints(duration=duration, frequency=frequency)
    nu_d, nu_f = cons.duration[1], cons.frequency[1]
    t0 = time.monotonic()
    # the decision and the state encoding share the Krylov rows of (C, A): one computation
    with time_limit(timeout, what="duration and frequency search"), reused_krylov_rows():
        first = decision_certificate(A, C, cons, mode)
        if first is not None:
            return AutomatonResult(False, None, None, first, 0, 0, time.monotonic() - t0,
                                   DECISION_FIRST_REASON)
        enc, L, invertible, H = residue_setup(A, C, mode)
        family = []
        for R, V in closed_residue_sets(H, n, L):
            if len(R) < L and _phi(lower_chain(pattern_points(R, L)), nu_f) > nu_d:
                continue                 # Theorem 5: R cannot be pumped at (nu_d, nu_f)
            family.append((frozenset(R), Subspace.from_columns(V)))
        An = matrix_power(A, n)

        def certificate(G, q, t):
            if enc.doomed(G):
                return "", "1"
            if not family or (not invertible and t < n):
                return None
            for R in hidden_residue_sets(G, family, An, mode):
                found = pumping_lasso(cons, q, R, L)
                if found is not None:
                    return found
            return None

        layer = {(enc.start.key, cons.start): (enc.start, cons.start, "")}
        depth, states = 0, 1
        while True:
            for G, q, word in layer.values():
                checkpoint()
                found = certificate(G, q, depth)
                if found is not None:
                    stem, cycle = found
                    x0 = _hidden_x0(A, C, word + stem, cycle, mode)
                    if x0 is None:                                   # pragma: no cover - soundness
                        raise AssertionError("pumping test without a hidden state")
                    return AutomatonResult(False, None, None, (word + stem, cycle, x0), states, depth,
                                           time.monotonic() - t0,
                                           "the lasso prefix.cycle^omega is admissible for every k "
                                           "(the cycle does not lose slack) and keeps every received "
                                           "output of x0 zero forever")
            nxt: dict = {}
            for G, q, word in layer.values():
                B = G.basis_columns()
                for bit, q2 in cons.successors(q):
                    G2 = enc.step(B, bit)
                    if G2.dim == 0:
                        continue
                    nxt.setdefault((G2.key, q2), (G2, q2, word + str(bit)))
            if not nxt:
                G, q, word = next(iter(layer.values()))
                bit = cons.successors(q)[0][0]
                return AutomatonResult(True, depth + 1, word + str(bit), None, states, depth,
                                       time.monotonic() - t0,
                                       f"every admissible prefix of length {depth + 1} is resolved")
            kept: list = []

            def contains(G, G2):          # equal dimensions: contained iff equal (cheap keys)
                return G.key == G2.key if G.dim == G2.dim else G2 <= G

            for entry in sorted(nxt.values(), key=lambda e: -e[0].dim):
                checkpoint()
                G2, q2, _ = entry
                if any(cons.dominates(k[1], q2) and contains(k[0], G2) for k in kept):
                    continue
                kept.append(entry)
            states += len(kept)
            if max_states is not None and states > max_states:
                raise BudgetExhausted(f"state budget exhausted: more than {max_states} states "
                                      f"(depth {depth})", {"states": states, "depth": depth})
            layer = {(e[0].key, e[1]): e for e in kept}
            depth += 1
