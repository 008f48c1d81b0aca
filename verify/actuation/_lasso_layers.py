"""The layered lasso search shared by theorems 6 and 11 (private to ``verify.actuation``).

:func:`verify.actuation.detect_automaton.detectability_automaton` and
:func:`verify.actuation.stab_automaton.stabilizability_automaton` explore the same layers of
*hidden current states* ``(Y, q)`` (``A (Y ∩ ker C)`` received, ``A Y`` lost) and run the same
periodic test; they differ only in the pair, in what *doomed* means and in their messages.  The
search and the result's fields are written once here.

Layer: ``verify.actuation`` (private), above :mod:`verify.worsttime.automaton` (its lasso search).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

from verify.exact.subspaces import Subspace
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted
from verify.worsttime.automaton import Automaton, _lasso

__all__: list[str] = []


@dataclass(frozen=True)
class _AutomatonLassoResult:
    """The fields of a verdict under an automaton: ``HOLDS`` names the verdict that holds."""

    HOLDS: ClassVar[str] = ""

    verdict: str
    depth: int | None
    certificate: tuple[str, str] | None
    period: int
    states: int
    reason: str

    @property
    def holds(self) -> bool:
        """True when the property holds (the verdict is ``HOLDS``)."""
        return self.verdict == self.HOLDS


@dataclass(frozen=True)
class _Found:
    """A lasso: after ``word`` a non-doomed state lies in ``V_R`` and ``stem · cycle^ω`` follows."""

    word: str
    R: frozenset
    stem: str
    cycle: str
    states: int


@dataclass(frozen=True)
class _Exhausted:
    """Every path is doomed by ``depth``."""

    depth: int
    states: int


def _lasso_layers(A: Any, kerC: Subspace, aut: Automaton, family: list, L: int, start: Subspace,
                  doomed: Callable[[Subspace], bool], stage: str,
                  max_states: int | None) -> _Found | _Exhausted:
    """Explore the layers of ``(Y, q)`` from ``(start, aut.start)``, dropping doomed states.

    At each state, the periodic test: some ``(R, V)`` of ``family`` with ``Y ∩ V`` not doomed
    and, from ``q``, a path receiving only at phases in ``R`` (:func:`_lasso`).
    """
    lassos: dict = {}
    layer = {(start.key, aut.start): (start, aut.start, "")}
    depth, states = 0, 1
    while True:
        nxt: dict = {}
        for Y, q, word in layer.values():
            checkpoint({"stage": stage, "depth": depth, "states": states})
            for R, V in family:
                if doomed(Y & V):
                    continue
                if (q, R) not in lassos:
                    lassos[(q, R)] = _lasso(aut, q, R, L)
                if lassos[(q, R)] is not None:
                    stem, cycle = lassos[(q, R)]
                    return _Found(word, R, stem, cycle, states)
            for b, v in aut.succ[q]:
                Y2 = (Y & kerC).image(A) if b else Y.image(A)
                if doomed(Y2) or (Y2.key, v) in nxt:
                    continue
                nxt[(Y2.key, v)] = (Y2, v, word + str(b))
                states += 1
                if max_states is not None and states > max_states:
                    raise BudgetExhausted(f"state budget exhausted: more than {max_states} states "
                                          f"(depth {depth})", {"states": states, "depth": depth})
        depth += 1
        if not nxt:
            return _Exhausted(depth, states)
        layer = nxt
