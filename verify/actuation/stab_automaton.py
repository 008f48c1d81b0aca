"""Stabilizability of ``(A, B)`` under a finite DoS automaton, exactly, with a lasso certificate.

**Theorem 11** (:doc:`/explanation/actuation`).  For one pattern ``σ``: ``(A, B)`` is
stabilizable under ``σ`` (for every ``x_0`` some inputs give ``x_k → 0``) iff the projected
pair on ``X_u`` along ``X_s`` is reached at a finite time, i.e. ``S_σ(k) + X_s = Q^n`` for
some ``k``.  On the invertible part, in the dual pair ``(C', A') = (B_I^T, A_I^{-T})``, the
functionals that still vanish on the reachable set after a prefix ``w`` are
``A'^{-1} (Y_w ∩ X')``, where ``Y_w`` are the *hidden current states* of the dual (``Y_ε =
Q^r``, ``A' (Y ∩ ker C')`` received, ``A' Y`` lost) and ``X' = X_s(A_I)^⊥``, the spectral
subspace of ``A'`` for ``|μ| <= 1``.  So the search of theorem 6 decides it with *doomed*
meaning ``Y ∩ X' = {0}`` (reached: every extension stays reached) and the periodic test
``Y ∩ V_R ∩ X' ≠ {0}`` with, from the automaton state, a path receiving only at phases in
``R``.  Both tests are exact (:class:`verify.exact.spectral.SpectralTest`: rational
intersections when ``X_s`` is rational, else an exact algebraic zero test); a plant with an
irreducible factor that has roots on the unit circle and on both sides of it is refused.

Layer: ``verify.actuation``, above :mod:`verify.worsttime.automaton` and
:mod:`verify.worsttime.duration`.  The independent checker is
:func:`verify.certify.actuation.check_stabilizability_automaton_document`.

Examples
--------
>>> from verify.worsttime.automaton import Automaton
>>> aut = Automaton.from_json({"states": [0, 1], "start": 0,
...                            "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]})    # varpi = 1
>>> stabilizability_automaton([[0, 1], [-1, 0]], [[0], [1]], aut).certificate    # 1(01)^w
('1', '01')
>>> r = stabilizability_automaton([[2, 0], [0, 3]], [[1], [1]], aut)
>>> r.verdict, r.depth
('stabilizable', 4)

References
----------
Jungers, Kundu, Heemels (2018); ``assump:consecutiveDOS`` (the automaton of bounded runs).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from verify.actuation._lasso_layers import _AutomatonLassoResult, _Found, _lasso_layers
from verify.actuation.decide import fitting
from verify.decision.decide import _prepare as _prepare_pair
from verify.exact.matrices import exact_matrix, matrix_to_strings
from verify.exact.spectral import MixedSpectrum, SpectralTest
from verify.exact.subspaces import Subspace, kernel
from verify.runtime.errors import InputError
from verify.worsttime.automaton import Automaton
from verify.worsttime.duration import closed_residue_sets, residue_equations

__all__ = ["AutomatonStabilizability", "stabilizability_automaton",
           "automaton_stabilizability_document"]


@dataclass(frozen=True)
class AutomatonStabilizability(_AutomatonLassoResult):
    """Result of :func:`stabilizability_automaton`.

    Attributes
    ----------
    verdict : {"stabilizable", "not_stabilizable"}
    depth : int or None
        Stabilizable: along every admissible prefix of this length the unstable part is reached.
    certificate : (prefix, cycle) or None
        Not stabilizable: ``prefix · cycle^ω`` is a path of the automaton from its start along
        which the unstable part is never reached.
    period : int
    states : int
        Search states ``(Y, q)`` created.
    reason : str
    """

    HOLDS: ClassVar[str] = "stabilizable"

    def to_dict(self) -> dict:
        """Plain data."""
        return {"verdict": self.verdict, "depth": self.depth,
                "certificate": None if self.certificate is None else list(self.certificate),
                "period": self.period, "states": self.states, "reason": self.reason}


def stabilizability_automaton(A: Any, B: Any, aut: Automaton, *,
                              max_states: int | None = None) -> AutomatonStabilizability:
    """Stabilizability of ``(A, B)`` under the finite DoS automaton ``aut`` (Theorem 11).

    Parameters
    ----------
    A, B : matrices
        Exact, ``n x n`` and ``n x m`` (``A`` may be singular).
    aut : verify.worsttime.automaton.Automaton
        Trimmed; ``1`` received, ``0`` lost (on the actuation channel).
    max_states : int, optional
        Search states before :class:`verify.runtime.errors.BudgetExhausted`.

    Returns
    -------
    AutomatonStabilizability

    Raises
    ------
    verify.runtime.errors.InputError
        When the stable subspace of the invertible part is not rational (a mixed factor).

    Examples
    --------
    >>> from verify.worsttime.automaton import Automaton
    >>> every = Automaton.from_json({"states": [0], "start": 0, "transitions": [[0, 0, 0], [0, 1, 0]]})
    >>> stabilizability_automaton([[2, 0], [0, "1/2"]], [[1], [0]], every).certificate
    ('', '0')
    >>> stabilizability_automaton([["1/2", 1], [0, "1/3"]], [[0], [0]], every).depth
    0
    """
    A = exact_matrix(A, name="A", square=True)
    B = exact_matrix(B, name="B", rows=A.nrows())
    F = fitting(A)
    _, B_I = F.split(B)
    r = F.r
    if r == 0:
        return AutomatonStabilizability("stabilizable", 0, None, 1, 1,
                                        "A is nilpotent: every trajectory reaches 0")
    try:            # X' = X_s(A_I)^⊥: the spectral subspace of A_I^T for |λ| >= 1
        Xd = SpectralTest(F.A_I.transpose(), unstable=True)
    except MixedSpectrum as exc:
        raise InputError(f"stabilizability under an automaton is not decided for this plant "
                         f"(no exact method for it yet): {exc}; --varpi, --max-varpi and "
                         "--duration decide it") from None
    Ad = F.A_I.inv().transpose()                        # A' = A_I^{-T}
    Cd = B_I.transpose()                                # C' = B_I^T
    L = _prepare_pair(Ad, Cd).period
    if Xd.X is not None and Xd.X.is_zero():
        return AutomatonStabilizability("stabilizable", 0, None, L, 1,
                                        "A is Schur stable: every trajectory decays")
    family = [(frozenset(R), Subspace.from_columns(V))
              for R, V in closed_residue_sets(residue_equations(Ad, Cd, L), r, L)]
    kerC = kernel(Cd)
    memo: dict = {}

    def doomed(Y: Subspace) -> bool:
        if Y.key not in memo:
            memo[Y.key] = not Xd.meets(Y)
        return memo[Y.key]

    found = _lasso_layers(Ad, kerC, aut, family, L, Subspace.full(r), doomed,
                          "stabilizability automaton", max_states)
    if isinstance(found, _Found):
        word, R = found.word, found.R
        return AutomatonStabilizability(
            "not_stabilizable", None, (word + found.stem, found.cycle), L, found.states,
            f"after {word or 'the empty prefix'!r} a functional that vanishes on every "
            f"received A^-t B and on the stable subspace lies in V_R, R = {sorted(R)} "
            f"(mod L = {L}) of the dual, and from the automaton state a path receives "
            "only at phases in R: the unstable part is never reached, and no inputs "
            "drive every initial state to 0")
    depth = found.depth
    return AutomatonStabilizability(
        "stabilizable", depth, None, L, found.states,
        f"along every admissible prefix of length {depth} the received inputs reach the "
        "unstable part (S_sigma(k) + X_s is the whole space): cancel it, then the state "
        "decays")


def automaton_stabilizability_document(A: Any, B: Any, aut: Automaton,
                                       result: AutomatonStabilizability, *,
                                       system: str | None = None,
                                       seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide --mode stabilizability --automaton FILE``
    (kind ``stabilizability_automaton``, schema ``decide-stabilizability-automaton``).

    >>> from verify.worsttime.automaton import Automaton
    >>> aut = Automaton.from_json({"states": [0], "start": 0, "transitions": [[0, 1, 0]]})
    >>> r = stabilizability_automaton([[2]], [[1]], aut)
    >>> automaton_stabilizability_document([[2]], [[1]], aut, r)["verdict"]
    'stabilizable'
    """
    A = exact_matrix(A, name="A", square=True)
    B = exact_matrix(B, name="B", rows=A.nrows())
    cert = result.certificate
    return {
        "kind": "stabilizability_automaton",
        "system": system,
        "n": A.nrows(),
        "inputs": B.ncols(),
        "mode": "stabilizability",
        "verdict": result.verdict,
        "period": result.period,
        "depth": result.depth,
        "certificate": None if cert is None else {"prefix": cert[0], "cycle": cert[1]},
        "states": result.states,
        "seconds": seconds,
        "automaton": aut.to_json(),
        "A": matrix_to_strings(A),
        "B": matrix_to_strings(B),
        "reason": result.reason,
    }
