"""(C2) decided exactly under any finite DoS automaton, with a lasso certificate.

Decides (C2) under any finite DoS automaton (Jungers, Kundu, Heemels 2018; JSON or GraphML
files, trimmed by :func:`trim_automaton`): the worst-case time, or a lasso certificate (a
prefix, a cycle of the automaton and ``x0`` whose received outputs vanish forever).
Theorem 6 (exact and terminating): explore the layers of ``(G, q)`` along the automaton,
testing at every state *doom* and the *periodic test* (a closed residue set ``R`` with
``y ≠ 0`` in ``Y ∩ V_R`` and, from the automaton state, an infinite path that receives only
at phases in ``R``: a reachable cycle of the graph of (state, phase mod ``L``)); sound, and
complete by Theorem 1 of :mod:`verify.worsttime.duration` (the depth is finite but not
bounded a priori: the Skolem problem).

Layer: ``verify`` decision procedure beside :mod:`verify.worsttime.duration` (it uses the
time-invariant encoding of :mod:`verify.worsttime.explore_state` and the closed residue sets of
:mod:`verify.worsttime.duration`).  Files are read here; the independent checker is
:mod:`verify.certify.automaton`.

The proof and the file formats: :doc:`/explanation/worst-time` (section "(C2) decided exactly
under any finite DoS automaton, with a lasso certificate").

Examples
--------
>>> aut = Automaton.from_json({"states": [0, 1], "start": 0,
...                            "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]})    # varpi = 1
>>> A = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]; C = [[1, 0, 0]]
>>> r = automaton_worst_time(A, C, aut)
>>> r.resolved, r.certificate[:2]
(False, ('', '101'))
>>> automaton_worst_time([[2, 0], [0, 3]], [[1, 1]], aut).worst_case_time
4
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import flint

from verify.runtime.budget import checkpoint, time_limit
from verify.runtime.errors import BudgetExhausted, InputError
from verify.exact.matrices import exact_matrix, identity, matrix_power, nullspace, vstack
from verify.dos.automata import graphml_automaton, read_automaton_data, validate_automaton
from verify.dos.models import live_states
from verify.exact.matrices import check_pair
from verify.observability.primitives import validate_mode
from verify.exact.subspaces import Subspace
from verify.decision.first import DECISION_FIRST_REASON, decision_certificate
from verify.decision.scale import reused_krylov_rows

__all__ = ["Automaton", "AutomatonResult", "read_automaton", "automaton_worst_time"]


@dataclass(frozen=True)
class Automaton:
    """A finite DoS automaton: ``start`` and ``succ[state] = ((bit, next), ...)`` (trimmed)."""

    start: Any
    succ: dict
    name: str = "automaton"

    @classmethod
    def from_json(cls, data: Any, name: str = "automaton") -> "Automaton":
        """The automaton of a JSON object, checked by :func:`verify.dos.automata.validate_automaton`."""
        start, succ = validate_automaton(data, name)
        return cls._trimmed(start, succ, name)

    @classmethod
    def from_graphml(cls, text: str, name: str = "automaton") -> "Automaton":
        """The automaton of a GraphML text (:func:`verify.dos.automata.graphml_automaton`, then
        the same validator as JSON)."""
        return cls.from_json(graphml_automaton(text, name), name)

    @classmethod
    def _trimmed(cls, start, succ, name) -> "Automaton":
        live = trim_automaton(start, succ)
        if start not in live:
            raise InputError(f"{name}: no infinite path from the start (no admissible pattern)")
        out = {u: tuple(sorted(((b, v) for b, v in succ[u] if v in live), key=lambda e: (e[0], str(e[1]))))
               for u in live}
        return cls(start, out, name)

    def successors(self, state: Any) -> tuple:
        """``((bit, next), ...)`` (the :class:`verify.dos.models.DosModel` interface)."""
        return self.succ[state]

    def dominates(self, a: Any, b: Any) -> bool:
        """Equal states only (no order on the states of a general automaton)."""
        return a == b

    def describe(self) -> str:
        return self.name

    def to_json(self) -> dict:
        """The trimmed automaton as JSON (state names as given)."""
        states = sorted(self.succ, key=str)
        return {"states": states, "start": self.start,
                "transitions": [[u, b, v] for u in states for b, v in self.succ[u]]}


def residue_setup(A, C, mode: str):
    """What the automaton and the duration/frequency searches start from.

    Returns ``(enc, L, invertible, H)``: the exploration's state encoding, the period ``L``
    of the decision (:func:`verify.decision.decide.decide`), whether ``A`` is
    invertible, and the residue equations ``H[a] = C A^a``
    (:func:`verify.worsttime.duration.residue_equations`).
    """
    from verify.decision.decide import _prepare
    from verify.worsttime.duration import residue_equations
    from verify.worsttime.explore_state import StateEncoding

    L = _prepare(A, C).period
    return StateEncoding(A, C, mode), L, A.det() != 0, residue_equations(A, C, L)


def hidden_residue_sets(G, family, An, mode: str):
    """The residue sets ``R`` of ``family`` whose subspace meets ``G`` in a hidden state.

    ``family`` holds the pairs ``(R, V)`` of the closed residue sets (:func:`verify.observability.
    duration.closed_residue_sets`); ``R`` is yielded when ``G ∩ V`` is not zero and, in
    reconstructability mode, not killed by ``A^n`` (``An``): a pattern that pumps ``R`` keeps
    such a state hidden.
    """
    n = An.nrows()
    B = G.basis_columns()
    Y = Subspace.from_columns(flint.fmpq_mat(n, B.ncols(), [B[i, j] for i in range(n)
                                                            for j in range(B.ncols())]))
    for R, V in family:
        X = (Y & V).basis_columns()
        if X.ncols() == 0 or (mode == "reconstructability"
                              and all(e == 0 for e in (An * X).entries())):
            continue
        yield R


def trim_automaton(start, succ: dict) -> set:
    """States reachable from ``start`` with an infinite future (:func:`verify.dos.models.live_states`)."""
    targets: dict = {start: []}
    for u, edges in succ.items():
        targets.setdefault(u, []).extend(v for _, v in edges)
        for _, v in edges:
            targets.setdefault(v, [])
    return live_states(start, targets)


def read_automaton(path: str) -> Automaton:
    """An automaton file: JSON (``.json``) or GraphML (``.graphml``); one-line errors
    (:func:`verify.dos.automata.read_automaton_data`, one validator for both)."""
    return Automaton.from_json(read_automaton_data(path), str(path))


@dataclass(frozen=True)
class AutomatonResult:
    """Worst time (resolved) or a lasso certificate ``(prefix, cycle, x0)`` (Theorem 6)."""

    resolved: bool
    worst_case_time: int | None
    worst_case_pattern: str | None
    certificate: tuple | None
    states: int
    depth: int
    seconds: float
    reason: str


def _lasso(aut: Automaton, q, R: frozenset | None, L: int, phase: int = 0):
    """``(stem, cycle)`` of an infinite path from ``q`` receiving only at phases in ``R``
    (all phases when ``R`` is None), the cycle returning to the same (state, phase)."""
    startv = (q, phase)
    colour: dict = {startv: 1}
    stack = [(startv, iter(aut.succ[q]))]
    bits: list = []
    while stack:
        checkpoint()
        (u, ph), it = stack[-1]
        for b, v in it:
            if b == 1 and R is not None and ph not in R:
                continue
            w = (v, (ph + 1) % L)
            c = colour.get(w, 0)
            if c == 1:
                nodes = [s for s, _ in stack]
                at = nodes.index(w)
                word = "".join(bits) + str(b)
                return word[:at], word[at:]
            if c == 0:
                colour[w] = 1
                bits.append(str(b))
                stack.append((w, iter(aut.succ[v])))
                break
        else:
            colour[(u, ph)] = 2
            stack.pop()
            if bits:
                bits.pop()
    return None


def _hidden_x0(A, C, prefix: str, cycle: str, mode: str) -> tuple | None:
    """A state hidden by ``prefix · cycle^ω``, found from scratch (kernel of the received rows)."""
    from verify.worsttime.duration import _col, _primitive

    n = A.nrows()
    rows, P = [], identity(n)
    for ch in prefix + cycle * (n + 1):
        if ch == "1":
            rows.append(C * P)
        P = P * A
    K = nullspace(vstack(rows, cols=n)) if rows else identity(n)
    An = matrix_power(A, n)
    for j in range(K.ncols()):
        x = _col(K, j)
        if mode == "observability" or any(e != 0 for e in (An * x).entries()):
            return _primitive(x)
    return None


def automaton_worst_time(A: Any, C: Any, aut: Automaton, mode: str = "observability", *,
                         max_states: int | None = None, timeout: float | None = None) -> AutomatonResult:
    """The exact worst time under the automaton, or a lasso certificate (Theorem 6)."""
    from verify.worsttime.duration import closed_residue_sets

    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C")
    n = check_pair(A, C)
    mode = validate_mode(mode)
    t0 = time.monotonic()
    # the decision and the state encoding share the Krylov rows of (C, A): one computation
    with time_limit(timeout, what="automaton search"), reused_krylov_rows():
        first = decision_certificate(A, C, aut, mode)
        if first is not None:
            return AutomatonResult(False, None, None, first, 0, 0, time.monotonic() - t0,
                                   DECISION_FIRST_REASON)
        enc, L, invertible, H = residue_setup(A, C, mode)
        family = [(frozenset(R), Subspace.from_columns(V)) for R, V in closed_residue_sets(H, n, L)]
        An = matrix_power(A, n)
        lassos: dict = {}

        def certificate(prefix, q, G, t):
            if enc.doomed(G):
                stem, cycle = _lasso(aut, q, None, 1)
                return prefix + stem, cycle
            if not invertible and t < n:
                return None
            for R in hidden_residue_sets(G, family, An, mode):
                key = (q, R)
                if key not in lassos:
                    lassos[key] = _lasso(aut, q, R, L)
                if lassos[key] is not None:
                    stem, cycle = lassos[key]
                    return prefix + stem, cycle
            return None

        layer = {(enc.start.key, aut.start): (enc.start, "")}
        depth, states = 0, 1
        if enc.start.dim == 0:
            return AutomatonResult(True, 0, "", None, 1, 0, time.monotonic() - t0, "nothing to resolve")
        while True:
            nxt: dict = {}
            for (key, q), (G, word) in layer.items():
                checkpoint()
                found = certificate(word, q, G, depth)
                if found is not None:
                    prefix, cycle = found
                    x0 = _hidden_x0(A, C, prefix, cycle, mode)
                    if x0 is None:                                   # pragma: no cover - soundness
                        raise AssertionError("periodic test without a hidden state")
                    return AutomatonResult(False, None, None, (prefix, cycle, x0), states, depth,
                                           time.monotonic() - t0,
                                           "prefix.cycle^omega is an infinite path of the automaton "
                                           "and keeps every received output of x0 zero forever")
                B = G.basis_columns()
                for b, v in aut.succ[q]:
                    G2 = enc.step(B, b)
                    if G2.dim == 0:
                        continue
                    k2 = (G2.key, v)
                    if k2 not in nxt:
                        nxt[k2] = (G2, word + str(b))
                        states += 1
                        if max_states is not None and states > max_states:
                            raise BudgetExhausted(f"state budget exhausted: more than {max_states} "
                                                  f"states (depth {depth})", {"states": states,
                                                                              "depth": depth})
            if not nxt:
                (key, q), (G, word) = next(iter(layer.items()))
                b = aut.succ[q][0][0]
                return AutomatonResult(True, depth + 1, word + str(b), None, states, depth,
                                       time.monotonic() - t0,
                                       f"every admissible prefix of length {depth + 1} is resolved "
                                       "(the layers of unresolved states are empty)")
            layer = nxt
            depth += 1
