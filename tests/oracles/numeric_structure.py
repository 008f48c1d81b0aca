"""Oracle: the root-of-unity structure of a matrix over Q(α) from high-precision numerics.

Layer: tests only; shares nothing with :mod:`verify.observability.structure` (no flint, no
restriction of scalars, no exact factorization).  The entries ``Σ c_t α^t`` are
evaluated at a 120-digit value of the real algebraic ``α`` (mpmath), the eigenvalues
are the roots of the characteristic polynomial (mpmath ``polyroots``), eigenvalues that
agree to 40 digits are one eigenvalue (its multiplicity the count), and ``μ/ν`` is
declared a root of unity of order ``m`` when ``|(μ/ν)^m − 1| < 10^-40`` for the least
``m ≤ 240``.  A heuristic, not a proof: good as an independent check on small plants with
well-separated eigenvalues, which is what the tests feed it.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath

__all__ = ["numeric_structure"]

_DPS = 120
_SAME = mpmath.mpf(10) ** -40
_MAX_ORDER = 240


def _alpha_value(minpoly: list[int], lo: Fraction, hi: Fraction) -> mpmath.mpf:
    def f(x):
        return mpmath.polyval(list(reversed(minpoly)), x)
    return mpmath.findroot(f, (mpmath.mpf(lo.numerator) / lo.denominator,
                               mpmath.mpf(hi.numerator) / hi.denominator), solver="anderson")


def numeric_structure(A_coeffs: list[list[list[Fraction]]], minpoly: list[int],
                      interval: tuple[Fraction, Fraction]) -> dict:
    """``{"period", "simple", "zero", "classes": sorted [(size, zeta)]}`` of ``A(α)``.

    ``A_coeffs[i][j]`` lists the coefficients (low to high) of entry ``(i, j)`` in ``α``;
    ``minpoly`` the integer minimal polynomial of ``α`` (low to high), ``interval`` isolates it.
    """
    with mpmath.workdps(_DPS):
        a = _alpha_value(minpoly, *interval)
        n = len(A_coeffs)
        A = mpmath.matrix(n, n)
        for i in range(n):
            for j in range(n):
                A[i, j] = sum((mpmath.mpf(c.numerator) / c.denominator) * a ** t
                              for t, c in enumerate(A_coeffs[i][j]))
        # characteristic polynomial by Faddeev-LeVerrier in mpmath
        c = [mpmath.mpf(0)] * (n + 1)
        c[n] = mpmath.mpf(1)
        M = mpmath.zeros(n, n)
        for k in range(1, n + 1):
            M = A * M + c[n - k + 1] * mpmath.eye(n)
            c[n - k] = -sum((A * M)[i, i] for i in range(n)) / k
        roots = mpmath.polyroots(list(reversed(c)), maxsteps=400, extraprec=800)
        distinct: list[list] = []
        for z in roots:
            for group in distinct:
                if abs(group[0] - z) < _SAME * max(1, abs(z)) * 10 ** 20:
                    group.append(z)
                    break
            else:
                distinct.append([z])
        zero = any(abs(g[0]) < _SAME for g in distinct)
        nonzero = [g for g in distinct if abs(g[0]) >= _SAME]

        def order(r) -> int | None:
            if abs(abs(r) - 1) > _SAME:
                return None
            for m in range(1, _MAX_ORDER + 1):
                if abs(r ** m - 1) < _SAME:
                    return m
            return None

        parent = list(range(len(nonzero)))

        def find(i):
            while parent[i] != i:
                i = parent[i]
            return i

        orders = {}
        for i in range(len(nonzero)):
            for j in range(i + 1, len(nonzero)):
                m = order(nonzero[i][0] / nonzero[j][0])
                if m is not None:
                    orders[(i, j)] = m
                    parent[find(i)] = find(j)
        classes: dict[int, list[int]] = {}
        for i in range(len(nonzero)):
            classes.setdefault(find(i), []).append(i)
        out = []
        period = 1
        for members in classes.values():
            zeta = 1
            for u in members:
                for v in members:
                    if u < v:
                        m = orders[(u, v)]
                        zeta = zeta * m // math.gcd(zeta, m)
            period = period * zeta // math.gcd(period, zeta)
            out.append((len(members), zeta))
        return {"period": period, "simple": all(len(g) == 1 for g in distinct),
                "zero": zero, "classes": sorted(out)}
