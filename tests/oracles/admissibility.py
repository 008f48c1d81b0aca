"""Naive admissibility of DoS patterns, recounted from the definitions for every prefix.

Independent of :mod:`verify.dos.models` (no slack recursion, no online state, no shared
parser): every bound is recomputed from scratch for ``k = 0, ..., len(σ)`` with
plain :class:`fractions.Fraction` arithmetic.  Convention: ``σ(k) = 1`` received,
``0`` lost.  Shared by ``tests/verify/dos/test_automata.py``, ``tests/verify/dos/test_dos.py``,
``tests/properties/test_strategies.py`` and ``tests/verify/observability/test_explore.py``.

* ``assump:duration``: ``#{j < k : σ(j) = 0} <= Π_d + ν_d k``;
* ``assump:freq``: the number of maximal runs of zeros that start before ``k``
  is at most ``Π_f + ν_f k``;
* ``assump:consecutiveDOS``: no ``ϖ + 1`` zeros in a row;
* sliding window: at most ``d`` zeros in any ``w`` consecutive steps;
* periodic: ``σ(k) = pattern[k mod p]``.
"""

from __future__ import annotations

from fractions import Fraction

__all__ = ["naive_admissible", "naive_window", "naive_periodic", "naive_consecutive_time"]


def _bits(sigma) -> list[int]:
    return [int(ch) for ch in sigma] if isinstance(sigma, str) else [int(s) for s in sigma]


def _holds_at(s: list[int], k: int, duration, frequency, varpi) -> bool:
    """Every given bound at the single prefix length ``k``, counted from scratch."""
    prefix = s[:k]
    lost = [j for j in range(k) if prefix[j] == 0]
    if duration is not None:
        Pi, nu = (Fraction(str(x)) for x in duration)
        if len(lost) > Pi + nu * k:
            return False
    if frequency is not None:
        Pi, nu = (Fraction(str(x)) for x in frequency)
        begun = [j for j in lost if j == 0 or prefix[j - 1] == 1]
        if len(begun) > Pi + nu * k:
            return False
    if varpi is not None and "0" * (varpi + 1) in "".join(map(str, prefix)):
        return False
    return True


def naive_admissible(sigma, duration=None, frequency=None, varpi=None) -> bool:
    """Whether ``σ`` satisfies the given bounds on every prefix (``None`` = no bound)."""
    s = _bits(sigma)
    return all(_holds_at(s, k, duration, frequency, varpi) for k in range(len(s) + 1))


def naive_window(sigma, d: int, w: int) -> bool:
    """At most ``d`` zeros in every window of ``w`` steps (windows cut at the end count too)."""
    word = "".join(map(str, _bits(sigma)))
    return all(word[i:i + w].count("0") <= d for i in range(len(word)))


def naive_periodic(sigma, pattern: str) -> bool:
    """``σ`` is a prefix of ``pattern pattern ...``."""
    return all(str(ch) == pattern[i % len(pattern)] for i, ch in enumerate(_bits(sigma)))


def naive_consecutive_time(eta: int, duration=None, frequency=None, varpi=None,
                           limit: int = 14) -> int | None:
    """Least ``T`` such that every admissible word of length ``T`` contains ``1^eta``
    (None if it exceeds ``limit``): breadth-first over explicit words.  A word joins the
    frontier when its parent did and the bounds hold at its own length (so every
    prefix bound is checked once, from scratch)."""
    frontier = [""]
    for k in range(limit + 1):
        if not frontier:
            return k
        frontier = [w + b for w in frontier for b in "01"
                    if "1" * eta not in w + b
                    and _holds_at(_bits(w + b), k + 1, duration, frequency, varpi)]
    return None
