"""Reachability and controllability of the actuation channel under a finite DoS automaton,
singular ``A`` included: the verdict, the exact worst time, or a certificate.

``S_σ(k) = span{A^{k-1-t} B : σ(t) = 1, t < k}`` and ``S_{k+1} = A S_k + σ(k) Im B``; the
admissible patterns are the labels of the infinite paths of the (trimmed) automaton from its
start.  The route (proofs: :doc:`/explanation/actuation`, theorem 7):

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

__all__ = ["ActuationAutomatonResult", "automaton_actuation", "duration_actuation"]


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


def _slack_repeat(ancestor: Any, state: Any) -> bool:
    """``state = (s_d, s_f, run)`` repeats ``ancestor`` up to slack: the same run flag and
    slacks at least as large (theorem 10 of :doc:`/explanation/actuation`)."""
    return ancestor[2] == state[2] and all(a is None or b >= a
                                           for a, b in zip(ancestor[:2], state[:2]))


def _product_search(A, B, aut, mode: str, max_states: int | None,
                    repeats: Any = None) -> tuple[int, str, int]:
    """``(worst time, pattern, states)`` of the search over ``(S_k, q, min(k, n))``; raises
    :class:`_Lasso` on a state repeated along the current path (``repeats(ancestor_q, q)``
    with the same ``S_k``: ``q`` equal by default)."""
    n = A.nrows()
    imB = image(B)
    targets = [image(A ** k) for k in range(n + 1)]
    memo: dict = {}
    on_path: dict = {}
    by_base: dict = {}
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
        base = (key[0], key[2])
        if repeats is not None:
            for q_anc, at in by_base.get(base, ()):
                if repeats(q_anc, q):
                    raise _Lasso("".join(bits_path[:at]), "".join(bits_path[at:]))
        if max_states is not None and len(memo) >= max_states:
            raise BudgetExhausted(f"actuation automaton search: more than {max_states} states",
                                  stats={"states": len(memo)})
        checkpoint({"stage": "actuation automaton search", "states": len(memo)})
        on_path[key] = len(bits_path)
        by_base.setdefault(base, []).append((q, len(bits_path)))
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
        by_base[base].pop()
        memo[key] = best
        return best

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 20_000))
    try:
        t, bits = worst(Subspace.zero(n), aut.start, 0)
    finally:
        sys.setrecursionlimit(limit)
    return t, bits, len(memo)


class _CappedDuration:
    """The duration slack automaton with the slack capped at ``cap`` (``min(s, cap)`` after
    every step): every word it admits the real bound admits (theorem 8 of
    :doc:`/explanation/actuation`), and it has finitely many states."""

    def __init__(self, constraints: Any, cap: Any):
        self.constraints, self.cap = constraints, cap
        sd, sf, run = constraints.start
        self.start = (min(sd, cap), sf, run)

    def successors(self, state: Any) -> tuple:
        return tuple((bit, (min(nxt[0], self.cap),) + tuple(nxt[1:]))
                     for bit, nxt in self.constraints.successors(state))


def _search_route(A, B, mode: str, model: Any, capped: Any, max_states: int | None, common: dict,
                  states: int, K: int | None, m: int, repeats: Any = None
                  ) -> "ActuationAutomatonResult":
    """The memoised search of step 2: on ``capped`` (the verdict), then on ``model`` (the
    exact worst time; finite by König when the verdict holds; with ``repeats``, a lasso also
    where a state repeats an ancestor up to slack, which makes it finite either way)."""
    holds, fails = VERDICTS[mode]
    method = "memoised search over (S_k, DoS model state, min(k, n)) over Q"
    try:
        if capped is not None:
            _, _, first = _product_search(A, B, capped, mode, max_states)
            states += first
        t, bits, more = _product_search(A, B, model, mode, max_states, repeats)
    except _Lasso as lasso:
        return ActuationAutomatonResult(
            verdict=fails, worst_case_time=None, worst_case_pattern=None,
            certificate=ActuationCertificate("lasso", lasso.prefix, lasso.cycle),
            method=method, states=states, reason=(
                f"A is singular (dim ker A^n = {m}): the pattern prefix.cycle^omega is admissible, "
                "S_sigma never reaches along prefix and one cycle and returns to the same subspace "
                "after it, so it never reaches"), **common)
    return ActuationAutomatonResult(
        verdict=holds, worst_case_time=t, worst_case_pattern=bits, certificate=None,
        method=method, states=states + more, reason=(
            f"A is singular (dim ker A^n = {m}); "
            + ("A is nilpotent" if K is None else
               f"the invertible part is reached by time {K} on every admissible pattern")
            + ", and the search over (S_k, model state) has no repeated state on any path: "
            "every admissible pattern reaches"), **common)


def _invertible_part(p, mode: str, r, part_text: str, common: dict):
    """The answer from the dual of the invertible part when it decides alone, else None."""
    holds, fails = VERDICTS[mode]
    F = p.F
    part = "the dual (A^-T, B^T)" if F.m == 0 else "the dual of the invertible part Im A^n"
    if not r.resolved:
        prefix, cycle, z = r.certificate
        cert = ActuationCertificate("functional", prefix, cycle, _functional(F, tuple(z)))
        return ActuationAutomatonResult(
            verdict=fails, worst_case_time=None, worst_case_pattern=None, certificate=cert,
            method=f"{part}: {part_text}", states=r.states,
            reason=(f"{part} is not observable under the DoS model: w^T D^t P B = 0 at every "
                    "received t, so w^T D^(k-1) vanishes on S_sigma(k) and not on Im A^k"),
            **common)
    if F.m == 0:
        return ActuationAutomatonResult(
            verdict=holds, worst_case_time=r.worst_case_time,
            worst_case_pattern=r.worst_case_pattern, certificate=None,
            method=f"{part}: {part_text}", states=r.states,
            reason=f"{part} is observable under the DoS model (theorem 1, pattern by pattern)",
            **common)
    return None


def duration_actuation(A: Any, B: Any, Pi_d: Any, nu_d: Any, mode: str = "controllability", *,
                       frequency: Any = None,
                       max_states: int | None = None) -> "ActuationAutomatonResult":
    """Reachability or controllability of ``(A, B)`` under the duration bound
    ``Φ_d(k) <= Π_d + ν_d k`` (``assump:duration``), singular ``A`` included, also with a
    frequency bound ``frequency = (Π_f, ν_f)`` (``assump:freq``).

    The invertible part by its dual (:func:`verify.worsttime.duration.duration_worst_time`, or
    :func:`verify.worsttime.frequency.frequency_worst_time` with ``frequency``); then, for
    singular ``A``, the verdict of reachability by the search over the slack automaton capped
    at ``K + ν + 3 · 2^ν`` (theorem 8 of :doc:`/explanation/actuation`), and the worst time by
    the exact search (finite by König's lemma when the property holds).  With a frequency
    bound, reachability by one exact search that closes a lasso where a state repeats an
    ancestor on its path up to slack (same subspace, same run flag, both slacks at least as
    large): finite by Dickson's lemma (theorem 10).

    Raises
    ------
    InputError
        A bad bound or mode.

    See Also
    --------
    automaton_actuation, verify.actuation.worst_time.worst_case_time_actuation,
    verify.certify.actuation.check_worst_time_document

    References
    ----------
    ``assump:duration``, ``assump:freq``.

    Examples
    --------
    >>> N2, e2 = [[0, 1], [0, 0]], [[0], [1]]        # reached after two receptions in a row
    >>> [duration_actuation(N2, e2, 1, "1/3", "reachability").worst_case_time,
    ...  duration_actuation(N2, e2, 1, "1/2", "reachability").certificate.to_dict()]
    [8, {'kind': 'lasso', 'prefix': '001', 'cycle': '01', 'w': None}]
    >>> r = duration_actuation([[1, 0], [0, 0]], [[1], [1]], 1, "1/3", "reachability")
    >>> r.verdict, r.worst_case_time, r.worst_case_pattern
    ('reachable', 4, '0101')
    >>> duration_actuation([[1, 0], [0, 0]], [[1], [1]], 1, "1/2", "controllability",
    ...                    frequency=(1, "1/4")).worst_case_time
    4
    >>> r = duration_actuation(N2, e2, 1, "2/3", "reachability", frequency=(1, "1/3"))
    >>> r.verdict, r.certificate.prefix, r.certificate.cycle           # (001)^w: 2/3 lost, 1/3 bursts
    ('not_reachable', '000', '100')
    >>> duration_actuation(N2, e2, 1, "2/3", "reachability", frequency=(1, "1/4")).worst_case_time
    23
    """
    from fractions import Fraction

    from verify.dos.models import DosConstraints
    from verify.dos.parameters import check_duration

    if mode not in ("reachability", "controllability"):
        raise InputError(f"mode {mode!r}: the duration search decides reachability and "
                         "controllability")
    A, B = _matrices(A, B, mode)
    Pi, nu = check_duration(Pi_d, nu_d)
    model = DosConstraints(duration=(Pi, nu), frequency=frequency)
    p = _prepare(A, B, mode)
    F = p.F
    common = dict(mode=mode, model=model.describe(), invertible=F.m == 0)
    states, K = 0, None
    if F.r > 0:
        if model.frequency is None:
            from verify.worsttime.duration import duration_worst_time

            r = duration_worst_time(*p.dual, Pi, nu, "observability", max_states=max_states)
            how = "the reception-tree search under the duration bound"
        else:
            from verify.worsttime.frequency import frequency_worst_time

            r = frequency_worst_time(*p.dual, (Pi, nu), model.frequency, "observability",
                                     max_states=max_states)
            how = "the exact search under the duration and frequency bounds"
        done = _invertible_part(p, mode, r, how, common)
        if done is not None:
            return done
        states, K = r.states, r.worst_case_time
    if model.frequency is not None:      # theorem 10: a lasso where a state repeats up to slack
        repeats = _slack_repeat if mode == "reachability" else None
        return _search_route(A, B, mode, model, None, max_states, common, states, K, F.m, repeats)
    nu_index = F.nilpotency_index()
    cap = Fraction((K or 0) + nu_index + 3 * 2 ** nu_index)
    capped = _CappedDuration(model, cap) if mode == "reachability" else None
    return _search_route(A, B, mode, model, capped, max_states, common, states, K, F.m)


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

    See Also
    --------
    duration_actuation, verify.worsttime.automaton.automaton_worst_time,
    verify.certify.actuation.check_worst_time_document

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
    common = dict(mode=mode, model=f"automaton({aut.describe()})", invertible=F.m == 0)
    states, K = 0, None
    if F.r > 0:
        from verify.worsttime.automaton import automaton_worst_time

        r = automaton_worst_time(*p.dual, aut, "observability", max_states=max_states)
        done = _invertible_part(p, mode, r, "the exact search over the automaton", common)
        if done is not None:
            return done
        states, K = r.states, r.worst_case_time
    return _search_route(A, B, mode, aut, None, max_states, common, states, K, F.m)
