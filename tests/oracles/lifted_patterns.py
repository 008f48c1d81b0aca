"""The detectability / stabilizability re-decision of ``dosbench certify`` done pattern by pattern.

Layer: tests only.  This is the checker's former method, kept as the oracle of the shared one
(the residue row bases grown along the enumeration): for every set ``R ∋ 0`` of residues of
``Z_L`` whose cyclic gaps are at most ``varpi + 1`` (all subsets, filtered), the pattern of
length ``L`` with received steps ``R`` is lifted on its own, the whole observability stack
``[H; HG; ...; HG^{n-1}]`` of ``(H, G = A^L)`` is built and its kernel tested: the property
fails when the map restricted to that kernel is not Schur stable (Wakaiki, Cetinkaya, Ishii,
``thm:state_conv``'s periodic reduction).  Imports flint, :mod:`verify.exact.matrices` and
:func:`verify.exact.schur.is_schur_matrix`; nothing of :mod:`verify.certify`.

Examples
--------
>>> naive_asymptotic_holds([[0, 1], [-1, 0]], [[1, 0]], 1, 4, "detectability")
False
>>> naive_asymptotic_holds([[0, 1], [-1, 0]], [[1, 0]], 0, 4, "detectability")
True
"""

from __future__ import annotations

from itertools import combinations

from verify.exact.matrices import exact_matrix, hstack, nullspace, vstack
from verify.exact.schur import is_schur_matrix

__all__ = ["naive_lifted_unstable", "naive_asymptotic_holds"]


def naive_lifted_unstable(A, M, cycle: str, mode: str) -> bool:
    """``cycle^ω`` from time 0 defeats detectability (``M = C``) / stabilizability (``M = B``)."""
    n, c = A.nrows(), len(cycle)
    F = A ** c
    if mode == "detectability":
        H = vstack([M * A ** o for o in range(c) if cycle[o] == "1"], cols=n)
        G = F
    else:
        H = hstack([A ** (c - 1 - o) * M for o in range(c) if cycle[o] == "1"]).transpose()
        G = F.transpose()
    blocks, cur = [], H
    for _ in range(n):
        blocks.append(cur)
        cur = cur * G
    V = nullspace(vstack(blocks, cols=n))
    if V.ncols() == 0:
        return False
    Vt = V.transpose()
    return not is_schur_matrix((Vt * V).inv() * Vt * G * V)


def _patterns(L: int, step: int):
    for size in range(L):
        for rest in combinations(range(1, L), size):
            R = (0,) + rest
            gaps = [b - a for a, b in zip(R, R[1:])] + [L - R[-1]]
            if max(gaps) <= step:
                yield "".join("1" if o in R else "0" for o in range(L))


def naive_asymptotic_holds(A, M, varpi: int, L: int, mode: str) -> bool:
    """No admissible pattern of length ``L`` (the eigenvalue-ratio period) defeats ``mode``."""
    A = exact_matrix(A, square=True)
    M = exact_matrix(M)
    return not any(naive_lifted_unstable(A, M, p, mode) for p in _patterns(L, varpi + 1))
