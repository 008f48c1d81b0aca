"""Naive oracle of the periodic lower bound: every pattern ``0^a 1 (0^j 1)^ω`` (``a, j ≤ ϖ``)
walked one step at a time, each prefix decided from scratch by :func:`oracles.prefixes.naive_resolved`
(ranks over Q, no modular arithmetic, no Krylov argument, no invertibility shortcut).

A pattern still unresolved after ``a + 1 + (j + 1)(n + 1)`` steps never resolves: its rows
``C A^a (A^{j+1})^t`` span a constant space after ``n`` receptions, and after ``n`` steps
``A^k N`` is zero exactly when ``N ⊆ ker A^n``.
"""

from oracles.prefixes import naive_resolved

__all__ = ["naive_periodic_bound"]


def naive_periodic_bound(A, C, varpi, mode):
    """``(T, pattern)``, the largest first resolution time of the patterns, or None."""
    n = A.nrows()
    best = None
    for a in range(varpi + 1):
        for j in range(varpi + 1):
            word = "0" * a + "1" + ("0" * j + "1") * (n + 1)
            for k in range(len(word) + 1):
                if naive_resolved(A, C, word[:k], mode):
                    if best is None or k > best[0]:
                        best = (k, word[:k])
                    break
    return best
