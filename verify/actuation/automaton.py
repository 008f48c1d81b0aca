"""Reachability and controllability of the actuation channel under a finite DoS automaton,
singular ``A`` included: the verdict, the exact worst time, or a certificate.

``S_σ(k) = span{A^{k-1-t} B : σ(t) = 1, t < k}`` and ``S_{k+1} = A S_k + σ(k) Im B``; the
admissible patterns are the labels of the infinite paths of the (trimmed) automaton from its
start.  The route (proofs: :doc:`/explanation/actuation`, theorem 5):

1. *The invertible part* ``(A_I, B_I)`` of the Fitting decomposition is decided on its dual
   ``(A_I^{-T}, B_I^T)`` by :func:`verify.worsttime.automaton.automaton_worst_time` (theorem 1
   holds pattern by pattern).  If the dual is not observable, its lasso ``prefix · cycle^ω``
   and ``z`` give the ``functional`` certificate ``w^T = [0, z^T] T^{-1}``: neither reachable
   nor controllable.  For invertible ``A`` the dual's worst time is the answer.
2. *Singular A, the invertible part reachable:* a memoised depth-first search over the states
   ``(S_k, q, min(k, n))`` (``q`` the automaton state; ``min(k, n)`` for controllability only).
   Every admissible prefix of length ``K + ν`` (``K`` the dual's worst time, ``ν`` the
   nilpotency index) has ``S_k ⊇ Im A^n``, and then ``S_k`` is fixed by the last ``ν``
   bits: the graph is finite.  A state repeated on the current path is a lasso whose pattern
   never reaches (certificate ``lasso``: ``S_p = S_{p+c}``); with no repetition the graph is
   a finite DAG and its depth is the worst time.

Layer: ``verify.actuation``, above :mod:`verify.worsttime.automaton` and
:mod:`verify.exact.subspaces`.  The independent checker is
:func:`verify.certify.actuation.check_worst_time_document`.

Examples
--------
>>> from verify.worsttime.automaton import Automaton
>>> one_loss = Automaton.from_json({"states": [0, 1], "start": 0,
...                                 "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]})
>>> r = automaton_actuation([[0, 1], [0, 0]], [[0], [1]], one_loss, "reachability")
>>> r.verdict, r.certificate.kind, r.certificate.prefix, r.certificate.cycle
('not_reachable', 'lasso', '01', '01')
>>> r = automaton_actuation([[0, 1], [0, 0]], [[0], [1]], one_loss, "controllability")
>>> r.verdict, r.worst_case_time, r.worst_case_pattern
('controllable', 2, '01')
>>> automaton_actuation([[1, 0], [0, 0]], [[1], [1]], one_loss, "reachability").worst_case_time
4

References
----------
Jungers, Kundu, Heemels (2018); the paper's conclusion (DoS on the actuation channel).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Any

from verify.actuation.decide import (VERDICTS, ActuationCertificate, _functional, _matrices,
                                       _prepare)
from verify.exact.subspaces import Subspace, image
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, InputError

__all__ = ["ActuationAutomatonResult", "automaton_actuation"]


@dataclass(frozen=True)
class ActuationAutomatonResult:
    """Result of :func:`automaton_actuation`.

    Attributes
    ----------
    mode : {"reachability", "controllability"}
    model : str
        ``automaton(NAME)``.
    verdict : str
    worst_case_time : int or None
        None exactly when the property fails.
    worst_case_pattern : str or None
    certificate : ActuationCertificate or None
        ``functional`` (the invertible part fails) or ``lasso`` (``S_p = S_{p+c}``, never
        reached); present exactly when the property fails.
    invertible : bool
    method, reason : str
    states : int
    """

    mode: str
    model: str
    verdict: str
    worst_case_time: int | None
    worst_case_pattern: str | None
    certificate: ActuationCertificate | None
    invertible: bool
    method: str
    states: int
    reason: str

    @property
    def holds(self) -> bool:
        """True when every admissible pattern reaches (or controls to zero)."""
        return self.verdict == VERDICTS[self.mode][0]

    def to_dict(self) -> dict[str, Any]:
        """The keys of :meth:`verify.actuation.worst_time.ActuationWorstTime.to_dict`."""
        return {"mode": self.mode, "model": self.model, "worst_case_time": self.worst_case_time,
                "worst_case_pattern": self.worst_case_pattern, "verdict": self.verdict,
                "certificate": None if self.certificate is None else self.certificate.to_dict(),
                "method": self.method, "states": self.states}


class _Lasso(Exception):
    def __init__(self, prefix: str, cycle: str):
        super().__init__(prefix, cycle)
        self.prefix, self.cycle = prefix, cycle


def _product_search(A, B, aut, mode: str, max_states: int | None) -> tuple[int, str, int]:
    """``(worst time, pattern, states)`` of the search over ``(S_k, q, min(k, n))``; raises
    :class:`_Lasso` on a state repeated along the current path."""
    n = A.nrows()
    imB = image(B)
    targets = [image(A ** k) for k in range(n + 1)]
    memo: dict = {}
    on_path: dict = {}
    bits_path: list[str] = []

    def reached(S: Subspace, k: int) -> bool:
        return S.is_full() if mode == "reachability" else S >= targets[min(k, n)]

    def worst(S: Subspace, q: Any, k: int) -> tuple[int, str]:
        key = (S.key, q, min(k, n) if mode == "controllability" else 0)
        if key in memo:
            return memo[key]
        if key in on_path:
            at = on_path[key]
            raise _Lasso("".join(bits_path[:at]), "".join(bits_path[at:]))
        if max_states is not None and len(memo) >= max_states:
            raise BudgetExhausted(f"actuation automaton search: more than {max_states} states",
                                  stats={"states": len(memo)})
        checkpoint({"stage": "actuation automaton search", "states": len(memo)})
        on_path[key] = len(bits_path)
        best = (-1, "")
        AS = S.image(A)
        for bit, v in aut.successors(q):
            T = AS + imB if bit else AS
            if reached(T, k + 1):
                cand = (1, str(bit))
            else:
                bits_path.append(str(bit))
                t, tail = worst(T, v, k + 1)
                bits_path.pop()
                cand = (t + 1, str(bit) + tail)
            if cand[0] > best[0]:
                best = cand
        del on_path[key]
        memo[key] = best
        return best

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 20_000))
    try:
        t, bits = worst(Subspace.zero(n), aut.start, 0)
    finally:
        sys.setrecursionlimit(limit)
    return t, bits, len(memo)


def automaton_actuation(A: Any, B: Any, aut: Any, mode: str = "controllability", *,
                        max_states: int | None = None) -> ActuationAutomatonResult:
    """Reachability or controllability of ``(A, B)`` under a DoS automaton, exactly.

    Parameters
    ----------
    A, B : matrices
        ``n x n`` and ``n x m``, exact; ``A`` may be singular.
    aut : verify.worsttime.automaton.Automaton
        A trimmed finite DoS automaton (:func:`verify.worsttime.automaton.read_automaton`).
    mode : {"reachability", "controllability"}
    max_states : int, optional
        State cap of each search (:class:`BudgetExhausted` beyond it).

    Returns
    -------
    ActuationAutomatonResult
        The worst time and a pattern attaining it, or the certificate.

    Examples
    --------
    >>> from verify.worsttime.automaton import Automaton
    >>> ring = Automaton.from_json({"states": [0, 1], "start": 0,
    ...                             "transitions": [[0, 1, 1], [1, 0, 0]]})      # (10)^w only
    >>> P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
    >>> r = automaton_actuation(P4, [[1], [0], [0], [0]], ring, "reachability")
    >>> r.verdict, r.certificate.to_dict()
    ('not_reachable', {'kind': 'functional', 'prefix': '', 'cycle': '10', 'w': ['0', '1', '0', '0']})
    """
    if mode not in ("reachability", "controllability"):
        raise InputError(f"mode {mode!r}: the automaton search decides reachability and "
                         "controllability")
    A, B = _matrices(A, B, mode)
    p = _prepare(A, B, mode)
    F = p.F
    holds, fails = VERDICTS[mode]
    model = f"automaton({aut.describe()})"
    common = dict(mode=mode, model=model, invertible=F.m == 0)
    states = 0
    K = 0
    if F.r > 0:
        from verify.worsttime.automaton import automaton_worst_time

        r = automaton_worst_time(*p.dual, aut, "observability", max_states=max_states)
        states = r.states
        part = "the dual (A^-T, B^T)" if F.m == 0 else "the dual of the invertible part Im A^n"
        if not r.resolved:
            prefix, cycle, z = r.certificate
            cert = ActuationCertificate("functional", prefix, cycle, _functional(F, tuple(z)))
            return ActuationAutomatonResult(
                verdict=fails, worst_case_time=None, worst_case_pattern=None, certificate=cert,
                method=f"{part}: the exact search over the automaton", states=states,
                reason=(f"{part} is not observable under the automaton: w^T D^t P B = 0 at every "
                        "received t, so w^T D^(k-1) vanishes on S_sigma(k) and not on Im A^k"),
                **common)
        if F.m == 0:
            return ActuationAutomatonResult(
                verdict=holds, worst_case_time=r.worst_case_time,
                worst_case_pattern=r.worst_case_pattern, certificate=None,
                method=f"{part}: the exact search over the automaton", states=states,
                reason=f"{part} is observable under the automaton (theorem 1, pattern by pattern)",
                **common)
        K = r.worst_case_time
    try:
        t, bits, more = _product_search(A, B, aut, mode, max_states)
    except _Lasso as lasso:
        return ActuationAutomatonResult(
            verdict=fails, worst_case_time=None, worst_case_pattern=None,
            certificate=ActuationCertificate("lasso", lasso.prefix, lasso.cycle),
            method="memoised search over (S_k, automaton state, min(k, n)) over Q",
            states=states, reason=(
                f"A is singular (dim ker A^n = {F.m}): the pattern prefix.cycle^omega is an "
                "infinite path of the automaton, S_sigma never reaches along prefix and one cycle "
                "and returns to the same subspace after it, so it never reaches"), **common)
    return ActuationAutomatonResult(
        verdict=holds, worst_case_time=t, worst_case_pattern=bits, certificate=None,
        method="memoised search over (S_k, automaton state, min(k, n)) over Q",
        states=states + more, reason=(
            f"A is singular (dim ker A^n = {F.m}); the invertible part is reached by time {K} on "
            "every admissible pattern, so the states (S_k, q) are finitely many and form a DAG "
            "without a repeated state on any path: every admissible pattern reaches"), **common)
