"""Oracle: ``∏ (y - λ_i^d)`` as the characteristic polynomial of ``F^d`` (the replaced method).

Layer: tests only.  ``F`` is the companion matrix of ``f``; its eigenvalues are the roots of
``f`` (with multiplicity), so ``charpoly(F^d)`` has the roots ``λ_i^d``.  This was
``verify.exact.periods``' step 2 before :func:`verify.exact.periods.power_polynomial` (power sums):
exact, but the characteristic polynomial of a dense 257 × 257 rational matrix took about a
minute.  Imports flint only.
"""

from __future__ import annotations

import flint

__all__ = ["power_charpoly"]


def power_charpoly(f, d: int) -> flint.fmpq_poly:
    """Monic ``charpoly(companion(f)^d)``."""
    f = flint.fmpq_poly(f)
    c = f.coeffs()
    n = len(c) - 1
    F = flint.fmpq_mat(n, n)
    for i in range(n - 1):
        F[i + 1, i] = 1
    for i in range(n):
        F[i, n - 1] = -c[i] / c[-1]
    P = F ** d
    return flint.fmpq_poly(P.charpoly().coeffs())
