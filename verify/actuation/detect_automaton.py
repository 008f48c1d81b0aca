"""Detectability of ``(C, A)`` under a finite DoS automaton, exactly, with a lasso certificate.

The automaton has a start state, so its language is not shift-invariant: a hidden unstable
direction must survive the prefix.  In time-invariant coordinates the *hidden current
states* after a prefix are ``Y_0 = Q^n``, ``Y_{k+1} = A (Y_k ∩ ker C)`` (received) or
``A Y_k`` (lost).  **Theorem 6** (:doc:`/explanation/actuation`): ``(C, A)`` is not detectable
under the automaton iff some admissible infinite ``σ`` keeps ``Y_k ⊄ X_s`` for every ``k``
(``X_s`` the stable spectral subspace); and ``Y ⊆ X_s`` iff ``A`` restricted to the Krylov
closure ``K(Y) = span{A^i Y}`` is Schur stable (exact).  The search explores the layers of
``(Y, q)``; a state with ``K(Y)`` Schur stable is *doomed* (every trajectory it can still hide
decays) and dropped; at every other state the *periodic test* looks for a closed residue set
``R`` with ``K(Y ∩ V_R)`` not Schur stable and, from ``q``, an infinite path receiving only at
phases in ``R`` (a reachable cycle of (state, phase mod ``L``)): then the lasso is the
certificate.  It is sound, complete (the zero sets of a hidden non-decaying trajectory), and
when the property holds every path is doomed by a uniform depth (König), so it terminates.

Layer: ``verify.actuation``, above :mod:`verify.worsttime.automaton` (the automaton, its lasso
search) and :mod:`verify.worsttime.duration` (the closed residue sets).  The independent
checker is :func:`verify.certify.actuation.check_actuation_automaton_document`.

Examples
--------
>>> from verify.worsttime.automaton import Automaton
>>> aut = Automaton.from_json({"states": [0, 1], "start": 0,
...                            "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]})    # varpi = 1
>>> detectability_automaton([[0, 1], [-1, 0]], [[1, 0]], aut).certificate    # 1(01)^w
('1', '01')
>>> r = detectability_automaton([[2, 0], [0, 3]], [[1, 1]], aut)
>>> r.verdict, r.depth
('detectable', 4)

References
----------
Jungers, Kundu, Heemels (2018); ``assump:consecutiveDOS`` (the automaton of bounded runs).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import flint

from verify.actuation._lasso_layers import _AutomatonLassoResult, _Found, _lasso_layers
from verify.decision.decide import _prepare as _prepare_pair
from verify.exact.matrices import check_pair, exact_matrix, matrix_to_strings
from verify.exact.primary import restriction
from verify.exact.schur import is_schur_matrix
from verify.exact.subspaces import Subspace, kernel
from verify.runtime.budget import checkpoint
from verify.worsttime.automaton import Automaton
from verify.worsttime.duration import closed_residue_sets, residue_equations

__all__ = ["AutomatonDetectability", "krylov_closure", "detectability_automaton",
           "automaton_detectability_document"]


@dataclass(frozen=True)
class AutomatonDetectability(_AutomatonLassoResult):
    """Result of :func:`detectability_automaton`.

    Attributes
    ----------
    verdict : {"detectable", "not_detectable"}
    depth : int or None
        Detectable: every admissible prefix of this length leaves only states that decay.
    certificate : (prefix, cycle) or None
        Not detectable: ``prefix · cycle^ω`` is a path of the automaton from its start and
        hides a trajectory that does not decay.
    period : int
    states : int
        Search states ``(Y, q)`` created.
    reason : str
    """

    HOLDS: ClassVar[str] = "detectable"


def krylov_closure(A: flint.fmpq_mat, Y: Subspace) -> Subspace:
    """``span{A^i Y : i >= 0}``, the smallest ``A``-invariant subspace containing ``Y``.

    >>> krylov_closure(flint.fmpq_mat([[0, 1], [1, 0]]), Subspace.span([[1, 0]])).dim
    2
    """
    W = Y
    while True:
        W2 = W + W.image(A)
        if W2.dim == W.dim:
            return W
        W = W2


def detectability_automaton(A: Any, C: Any, aut: Automaton, *,
                            max_states: int | None = None) -> AutomatonDetectability:
    """Detectability of ``(C, A)`` under the finite DoS automaton ``aut`` (Theorem 6).

    Parameters
    ----------
    A, C : matrices
        Exact, ``n x n`` and ``p x n`` (``A`` may be singular).
    aut : verify.worsttime.automaton.Automaton
        Trimmed; ``1`` received, ``0`` lost.
    max_states : int, optional
        Search states before :class:`verify.runtime.errors.BudgetExhausted`.

    Returns
    -------
    AutomatonDetectability

    See Also
    --------
    verify.actuation.decide.decide_actuation : under at most ``ϖ`` consecutive losses.
    verify.worsttime.automaton.automaton_worst_time : observability under the same automata.

    Examples
    --------
    >>> from verify.worsttime.automaton import Automaton
    >>> every = Automaton.from_json({"states": [0], "start": 0, "transitions": [[0, 0, 0], [0, 1, 0]]})
    >>> detectability_automaton([[2, 0], [0, "1/2"]], [[1, 0]], every).certificate
    ('', '0')
    >>> detectability_automaton([["1/2", 1], [0, "1/3"]], [[0, 0]], every).depth
    0
    """
    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C")
    n = check_pair(A, C)
    L = _prepare_pair(A, C).period
    family = [(frozenset(R), Subspace.from_columns(V))
              for R, V in closed_residue_sets(residue_equations(A, C, L), n, L)]
    kerC = kernel(C)
    stable_memo: dict = {}

    def stable(Y: Subspace) -> bool:
        if Y.key not in stable_memo:
            checkpoint({"stage": "detectability automaton: Schur test"})
            K = krylov_closure(A, Y)
            stable_memo[Y.key] = K.is_zero() or is_schur_matrix(restriction(A, K)[1])
        return stable_memo[Y.key]

    start = Subspace.full(n)
    if stable(start):
        return AutomatonDetectability("detectable", 0, None, L, 1,
                                      "A is Schur stable: every trajectory decays")
    found = _lasso_layers(A, kerC, aut, family, L, start, stable, "detectability automaton",
                          max_states)
    if isinstance(found, _Found):
        word, R = found.word, found.R
        return AutomatonDetectability(
            "not_detectable", None, (word + found.stem, found.cycle), L, found.states,
            f"after {word or 'the empty prefix'!r} a hidden state y outside the stable "
            f"subspace lies in V_R, R = {sorted(R)} (mod L = {L}), and from the automaton "
            "state a path receives only at phases in R: y stays hidden and does not decay")
    depth = found.depth
    return AutomatonDetectability(
        "detectable", depth, None, L, found.states,
        f"every admissible prefix of length {depth} leaves only hidden states in the stable "
        "subspace (their Krylov closures are Schur stable)")


def automaton_detectability_document(A: Any, C: Any, aut: Automaton, result: AutomatonDetectability,
                                     *, system: str | None = None, seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide --mode detectability --automaton FILE``
    (kind ``actuation_automaton``, schema ``decide-actuation-automaton``).

    >>> from verify.worsttime.automaton import Automaton
    >>> aut = Automaton.from_json({"states": [0], "start": 0, "transitions": [[0, 1, 0]]})
    >>> r = detectability_automaton([[2]], [[1]], aut)
    >>> automaton_detectability_document([[2]], [[1]], aut, r)["verdict"]
    'detectable'
    """
    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C")
    cert = result.certificate
    return {
        "kind": "actuation_automaton",
        "system": system,
        "n": A.nrows(),
        "outputs": C.nrows(),
        "mode": "detectability",
        "verdict": result.verdict,
        "period": result.period,
        "depth": result.depth,
        "certificate": None if cert is None else {"prefix": cert[0], "cycle": cert[1]},
        "states": result.states,
        "seconds": seconds,
        "automaton": aut.to_json(),
        "A": matrix_to_strings(A),
        "C": matrix_to_strings(C),
        "reason": result.reason,
    }
