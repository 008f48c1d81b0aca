"""Worst-case reachability and controllability times of the actuation channel, exactly.

The worst time is the largest first time ``k`` at which ``S_σ(k) = Q^n`` (reachability) or
``Im A^k ⊆ S_σ(k)`` (controllability to zero), over the admissible loss patterns ``σ`` of a DoS
model; ``S_σ(k) = span{A^{k-1-t} B : σ(t) = 1, t < k}``.  It is finite exactly when the
property holds (König's lemma: the prefixes that have not yet reached form a finitely
branching tree without an infinite path).

* Invertible ``A``: ``S_σ(k) = Q^n`` iff the dual ``(A^{-T}, B^T)`` is observable at ``k`` under
  the *same* ``σ`` (:doc:`/explanation/actuation`, theorem 1), for every DoS model: the worst
  time and its pattern are those of the dual (:func:`verify.worsttime.explore.worst_case_time`
  under ϖ and the other :class:`~verify.dos.models.DosConstraints`).
* Finite automata (a file's, ``--window``, ``--periodic``) and the duration bound (also with a
  frequency bound), every ``A``: :mod:`verify.actuation.automaton` (the verdict, the worst time
  or a certificate; for invertible ``A`` the dual's exact search under the same model,
  theorem 1; for singular ``A`` theorems 7, 8 and 10 of :doc:`/explanation/actuation`).
* Singular ``A`` (at most ϖ consecutive losses): a memoised search over the states
  ``(S_k, run of losses, min(k, n))`` of the recursion ``S_{k+1} = A S_k + σ(k) Im B`` with
  canonical subspace keys.  When the property holds this graph is a finite DAG (a repeated
  state would give an admissible pattern that never reaches), so the search terminates.

Layer: ``verify.actuation``, above :mod:`verify.actuation.decide` (the verdict first) and
:mod:`verify.worsttime.explore` (the dual's exploration).

Examples
--------
>>> from verify.actuation.worst_time import worst_case_time_actuation
>>> P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
>>> e1 = [[1], [0], [0], [0]]
>>> r = worst_case_time_actuation(P4, e1, 0, "reachability")
>>> r.worst_case_time, r.worst_case_pattern
(4, '1111')
>>> worst_case_time_actuation([[0, 1], [0, 0]], [[0], [1]], 3, "controllability").worst_case_time
2

References
----------
``assump:consecutiveDOS``, ``assump:duration``; Jungers, Kundu, Heemels (2018).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Any

import flint

from verify.actuation.decide import (VERDICTS, ActuationDecision, _matrices, _prepare,
                                       decide_actuation)
from verify.exact.subspaces import Subspace, image
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, InputError

__all__ = ["ActuationWorstTime", "worst_case_time_actuation", "actuation_facts", "control_channel_facts",
           "CHANNEL_WORST_TIME_STATES"]


@dataclass(frozen=True)
class ActuationWorstTime:
    """Result of :func:`worst_case_time_actuation`.

    Attributes
    ----------
    mode : {"reachability", "controllability"}
    model : str
        The DoS model, described.
    worst_case_time : int or None
        None when infinite (the property fails; ``decision`` then has a certificate).
    worst_case_pattern : str or None
        A pattern of that length whose first reaching time is the worst time.
    decision : ActuationDecision, ActuationAutomatonResult or None
        The verdict: under at most ϖ consecutive losses, or under a finite automaton (a file's,
        ``--window``, ``--periodic``: :func:`verify.actuation.automaton.automaton_actuation`) or
        the duration bound, with or without a frequency bound
        (:func:`verify.actuation.automaton.duration_actuation`); None for the other
        :class:`~verify.dos.models.DosConstraints` (with ``varpi`` beside a bound).
    method : str
    states : int
    """

    mode: str
    model: str
    worst_case_time: int | None
    worst_case_pattern: str | None
    decision: ActuationDecision | None
    method: str
    states: int

    def to_dict(self) -> dict[str, Any]:
        """Plain data (the decision as its verdict and certificate)."""
        d = self.decision
        return {"mode": self.mode, "model": self.model, "worst_case_time": self.worst_case_time,
                "worst_case_pattern": self.worst_case_pattern,
                "verdict": None if d is None else d.verdict,
                "certificate": None if d is None or d.certificate is None else d.certificate.to_dict(),
                "method": self.method, "states": self.states}


def _explore(A: flint.fmpq_mat, B: flint.fmpq_mat, varpi: int, mode: str,
             max_states: int | None) -> tuple[int, str, int]:
    n = A.nrows()
    imB = image(B)
    targets = [image(A ** k) for k in range(n + 1)]
    memo: dict = {}
    active: set = set()

    def reached(S: Subspace, k: int) -> bool:
        return S.is_full() if mode == "reachability" else S >= targets[min(k, n)]

    def worst(S: Subspace, run: int, k: int) -> tuple[int, str]:
        key = (S.key, run, min(k, n) if mode == "controllability" else 0)
        if key in memo:
            return memo[key]
        if key in active:  # pragma: no cover (the verdict said every pattern reaches)
            raise AssertionError("actuation worst time: a cycle of unreached states")
        if max_states is not None and len(memo) >= max_states:
            raise BudgetExhausted(f"actuation worst time: more than {max_states} states",
                                  stats={"states": len(memo)})
        checkpoint({"stage": "actuation worst time", "states": len(memo)})
        active.add(key)
        best = (-1, "")
        AS = S.image(A)
        for bit in (1, 0):
            nrun = 0 if bit else run + 1
            if nrun > varpi:
                continue
            T = AS + imB if bit else AS
            if reached(T, k + 1):
                cand = (1, str(bit))
            else:
                t, bits = worst(T, nrun, k + 1)
                cand = (t + 1, str(bit) + bits)
            if cand[0] > best[0]:
                best = cand
        active.discard(key)
        memo[key] = best
        return best

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 20_000))
    try:
        t, bits = worst(Subspace.zero(n), 0, 0)
    finally:
        sys.setrecursionlimit(limit)
    return t, bits, len(memo)


def _as_automaton(model: Any) -> Any:
    """The :class:`verify.worsttime.automaton.Automaton` of a finite automaton model (a file's
    automaton, a networkx DoS automaton such as ``--window`` or ``--periodic`` builds), else None
    (the duration and frequency constraints)."""
    from verify.dos.models import AutomatonModel, DosConstraints
    from verify.worsttime.automaton import Automaton

    if isinstance(model, Automaton):
        return model
    if isinstance(model, DosConstraints):
        return None
    try:
        import networkx as nx
    except ImportError:  # pragma: no cover (networkx is a dependency)
        return None
    if isinstance(model, nx.DiGraph):
        model = AutomatonModel(model)
    if isinstance(model, AutomatonModel):
        succ = {u: model.successors(u) for u in model.graph}
        return Automaton.from_json({"states": list(succ), "start": model.start,
                                    "transitions": [[u, b, v] for u in succ for b, v in succ[u]]},
                                   model.describe())
    return None


def worst_case_time_actuation(A: Any, B: Any, model: Any, mode: str = "controllability", *,
                              max_states: int | None = None) -> ActuationWorstTime:
    """Exact worst-case reachability (or controllability) time of ``(A, B)`` under a DoS model.

    Parameters
    ----------
    A, B : matrices
        ``n x n`` and ``n x m``, exact.
    model : int, DosConstraints or automaton
        An integer ``ϖ`` (at most ϖ consecutive losses; every ``A``), a finite automaton or the
        duration bound (with or without a frequency bound; every ``A``, with the verdict and a
        certificate when it fails), or any other model
        :func:`verify.worsttime.explore.worst_case_time` accepts (invertible ``A``: the dual's
        exploration under the same patterns, no verdict).
    mode : {"reachability", "controllability"}
    max_states : int, optional
        State cap of the singular search (:class:`BudgetExhausted` beyond it).

    Returns
    -------
    ActuationWorstTime
        ``worst_case_time`` None when the property fails.

    See Also
    --------
    verify.actuation.decide.decide_actuation, verify.worsttime.explore.worst_case_time

    Examples
    --------
    >>> r = worst_case_time_actuation([[0, 1], [0, 0]], [[0], [1]], 1, "reachability")
    >>> r.worst_case_time, r.decision.certificate.cycle
    (None, '01')
    >>> from verify.dos.models import DosConstraints
    >>> P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
    >>> worst_case_time_actuation(P4, [[1], [0], [0], [0]], DosConstraints(duration=(2, "1/5")),
    ...                           "reachability").worst_case_time
    44
    >>> r = worst_case_time_actuation(P4, [[1], [0], [0], [0]], DosConstraints(duration=(1, "1/2")),
    ...                               "reachability")
    >>> r.worst_case_time, r.decision.verdict, r.decision.certificate.kind
    (None, 'not_reachable', 'functional')
    """
    if mode not in ("reachability", "controllability"):
        raise InputError(f"worst-case times are defined for reachability and controllability, "
                         f"not {mode!r}")
    A, B = _matrices(A, B, mode)
    bounded = isinstance(model, int) and not isinstance(model, bool)
    p = _prepare(A, B, mode)
    aut = None if bounded else _as_automaton(model)
    if aut is not None:
        from verify.actuation.automaton import automaton_actuation

        r = automaton_actuation(A, B, aut, mode, max_states=max_states)
        return ActuationWorstTime(mode, r.model, r.worst_case_time, r.worst_case_pattern, r,
                                  r.method, r.states)
    if not bounded:
        from verify.dos.models import DosConstraints

        if isinstance(model, DosConstraints) and model.duration is not None \
                and model.varpi is None:
            from verify.actuation.automaton import duration_actuation

            r = duration_actuation(A, B, *model.duration, mode, frequency=model.frequency,
                                   max_states=max_states)
            return ActuationWorstTime(mode, r.model, r.worst_case_time, r.worst_case_pattern, r,
                                      r.method, r.states)
    if p.F.m == 0:
        from verify.worsttime.explore import worst_case_time

        decision = decide_actuation(A, B, model, mode) if bounded else None
        if decision is not None and not decision.holds:
            return ActuationWorstTime(mode, f"bounded_runs(varpi={model})", None, None, decision,
                                      "dual (A^-T, B^T), observability verdict", 0)
        Ap, Cp = p.dual
        r = worst_case_time(Ap, Cp, model, "observability", max_states=max_states)
        return ActuationWorstTime(mode, r.model, r.worst_case_time, r.worst_case_pattern, decision,
                                  f"dual (A^-T, B^T): {r.method}", r.states)
    if not bounded:
        raise InputError("for a singular A the actuation worst time is decided under at most varpi "
                         "consecutive losses, the duration bound (also with a frequency bound) "
                         "or a finite DoS automaton")
    decision = decide_actuation(A, B, model, mode)
    name = f"bounded_runs(varpi={model})"
    if not decision.holds:
        return ActuationWorstTime(mode, name, None, None, decision, "verdict: " +
                                  VERDICTS[mode][1], 0)
    t, bits, states = _explore(A, B, model, mode, max_states)
    return ActuationWorstTime(mode, name, t, bits, decision,
                              "memoised search over (S_k, run, min(k, n)) over Q", states)


def actuation_facts(A: Any, B: Any, C: Any) -> dict[str, Any]:
    """The actuation-channel facts of a plant beside its sensor channel (``dosbench structure``).

    ``max_varpi`` of every actuation mode (the control modes only with ``B``), the worst
    reachability time without losses and under one loss in a row (None when infinite), and
    the exact ``ν_d*`` of reachability under the duration bound
    (:func:`verify.actuation.threshold.channel_nu_d`, singular ``A`` included).

    Examples
    --------
    >>> P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
    >>> f = actuation_facts(P4, [[1], [0], [0], [0]], [[1, 0, 0, 0]])
    >>> f["max_varpi"]["reachability"], f["worst_time"], f["nu_d_threshold"]["value"]
    (0, {'varpi_0': 4, 'varpi_1': None}, '1/4')
    """
    from verify.actuation.decide import max_varpi_actuation

    modes = ["detectability"] + ([] if B is None else
                                 ["reachability", "controllability", "stabilizability"])
    facts: dict[str, Any] = {"max_varpi": {m: max_varpi_actuation(A, C if m == "detectability" else B, m)
                                           for m in modes},
                             "worst_time": None, "nu_d_threshold": None}
    if B is None:
        return facts
    facts["worst_time"] = {f"varpi_{v}": worst_case_time_actuation(A, B, v, "reachability").worst_case_time
                           for v in (0, 1)}
    from verify.actuation.threshold import channel_nu_d

    facts["nu_d_threshold"] = channel_nu_d(A, B, "reachability")
    return facts


#: the state cap of the worst time in :func:`control_channel_facts` (beyond it: not resolved)
CHANNEL_WORST_TIME_STATES = 10000


def control_channel_facts(A: Any, B: Any, mode: str = "controllability", varpi: int = 1, *,
                          max_states: int | None = None,
                          worst_time_states: int | None = CHANNEL_WORST_TIME_STATES) -> dict[str, Any]:
    """One actuation mode's facts beside the sensor channel (``dosbench thresholds``, ``reproduce``).

    Parameters
    ----------
    A, B : matrices
        ``n x n`` and ``n x m``, exact.
    mode : {"controllability", "reachability"}
    varpi : int
        The ``ϖ`` of the worst time.
    max_states : int, optional
        Search states of the verdicts (their defaults when None).
    worst_time_states : int or None, optional
        State cap of the worst-time search, so that a report stays cheap on a larger plant
        (its search can grow exponentially with ``n``); beyond it the worst time is reported
        not resolved.  None: no cap.

    Returns
    -------
    dict
        ``mode``; ``max_varpi`` (an integer, ``"unbounded"``, or ``-1``); ``worst_time``
        ``{"varpi", "value", "pattern", "resolved"}`` under at most ``varpi`` consecutive losses
        (``value`` None when the property fails there, or when ``resolved`` is False: the search
        passed ``worst_time_states``); ``nu_d_threshold`` ``{"value", "included"}``, the
        exact ``ν_d*`` of the duration bound (:func:`verify.actuation.threshold.channel_nu_d`, as
        ``dosbench decide --mode MODE --nu-d-threshold`` computes it), None when the window
        table of a singular ``A`` is too large.

    See Also
    --------
    actuation_facts : every mode's ``max_varpi`` (``dosbench structure``).

    References
    ----------
    ``assump:consecutiveDOS``, ``assump:duration``.

    Examples
    --------
    >>> P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
    >>> f = control_channel_facts(P4, [[1], [0], [0], [0]], "reachability", 0)
    >>> f["max_varpi"], f["worst_time"], f["nu_d_threshold"]
    (0, {'varpi': 0, 'value': 4, 'pattern': '1111', 'resolved': True}, {'value': '1/4', 'included': False})
    >>> control_channel_facts([[0, 1], [0, 0]], [[0], [1]])["nu_d_threshold"]    # nilpotent
    {'value': '1', 'included': True}
    """
    from verify.actuation.decide import max_varpi_actuation

    if mode not in ("reachability", "controllability"):
        raise InputError(f"mode must be reachability or controllability, got {mode!r}")
    A_, B_ = _matrices(A, B, mode)
    best = max_varpi_actuation(A_, B_, mode, **({} if max_states is None else {"max_states": max_states}))
    try:
        wt = worst_case_time_actuation(A_, B_, varpi, mode, max_states=worst_time_states)
        worst = {"varpi": varpi, "value": wt.worst_case_time, "pattern": wt.worst_case_pattern,
                 "resolved": True}
    except BudgetExhausted:
        checkpoint()                 # an enclosing time limit that passed is not swallowed
        worst = {"varpi": varpi, "value": None, "pattern": None, "resolved": False}
    facts: dict[str, Any] = {"mode": mode, "max_varpi": best, "worst_time": worst,
                             "nu_d_threshold": None}
    from verify.actuation.threshold import channel_nu_d

    facts["nu_d_threshold"] = channel_nu_d(A_, B_, mode)
    return facts
