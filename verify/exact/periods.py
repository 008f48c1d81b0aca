"""Eigenvalue-ratio period of a rational matrix, exactly, in time that scales.

:func:`eigenvalue_ratio_period` computes, exactly, the least common multiple of the orders of
the root-of-unity ratios ``λ_i / λ_j`` of distinct nonzero eigenvalues of a rational ``A``
(1 when there are none): the least power ``L`` for which ``A^L`` is non-degenerate.  The
algorithm takes the candidate orders from rigorous ball enclosures (``φ(m) <= D`` bounds
them by ``m <= 2 D^2``), then proves exactly which occur: the pairs with ``λ_i^d = λ_j^d``
are counted from the squarefree factorization of :func:`power_polynomial` ``∏ (y - λ_i^d)``,
and Möbius inversion gives the pairs of order exactly ``m``.  The power-series ratio
polynomial it replaced is the oracle ``tests/oracles/ratio_polynomial.py``.

Layer: ``verify`` exact primitives (flint polynomials, matrices and balls; :mod:`verify.exact.numbers`,
:mod:`verify.runtime.budget`).  The single implementation shared by the decision procedure, the
certificate checks and the structure analysis (``thm:prime``, ``assump:diagonal``).

The algorithm and its proof: :doc:`/explanation/decision` (section "Eigenvalue-ratio period of a
rational matrix, exactly, in time that scales", "Algorithm and proof").

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> from verify.exact.periods import eigenvalue_ratio_period, ratio_orders
>>> A = exact_matrix([[2, 0, 0], [0, 0, -2], [0, 2, 0]])   # eigenvalues 2, 2i, -2i
>>> ratio_orders(A), eigenvalue_ratio_period(A)
([2, 4], 4)
>>> eigenvalue_ratio_period(exact_matrix([["3/5", "-4/5"], ["4/5", "3/5"]]))   # irrational angle
1
"""

from __future__ import annotations

import math
from fractions import Fraction

import flint

from verify.runtime.budget import checkpoint
from verify.runtime.errors import DimensionError
from verify.exact.numbers import primitive_integers

__all__ = [
    "primitive_polynomial",
    "distinct_nonzero_eigenvalue_polynomial",
    "candidate_orders",
    "pairs_of_order",
    "power_polynomial",
    "ratio_orders",
    "eigenvalue_ratio_period",
    "symmetric_period_is_one",
]

_MAX_PREC = 1 << 16


def primitive_polynomial(poly: flint.fmpq_poly | flint.fmpz_poly) -> flint.fmpz_poly:
    """Integer polynomial with the same roots: coprime coefficients, positive leading one.

    The one definition (structure analysis and periods both use it).

    Examples
    --------
    >>> primitive_polynomial(flint.fmpq_poly([1, flint.fmpq(-1, 2)]))     # 1 - x/2
    x + (-2)
    >>> primitive_polynomial(flint.fmpz_poly([-4, 0, -2]))
    x^2 + 2
    """
    coeffs = poly.coeffs()
    if not coeffs:
        return flint.fmpz_poly([])
    return flint.fmpz_poly(primitive_integers(coeffs, sign="last"))


def distinct_nonzero_eigenvalue_polynomial(A: flint.fmpq_mat, *, chi=None) -> flint.fmpz_poly:
    """Squarefree integer polynomial whose roots are the distinct nonzero eigenvalues of ``A``.

    The product of the squarefree factors of ``χ_A`` (pairwise coprime, so every root once),
    divided by ``x`` when ``0`` is an eigenvalue.  ``chi``: ``χ_A`` when the caller has it
    already (the characteristic polynomial of a 512 × 512 matrix takes over a second).

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> distinct_nonzero_eigenvalue_polynomial(exact_matrix([[0, 1, 0], [0, 0, 0], [0, 0, 2]]))
    x + (-2)
    """
    if A.nrows() != A.ncols():
        raise DimensionError(f"A must be square, got {A.nrows()}x{A.ncols()}")
    checkpoint({"stage": "period: characteristic polynomial", "n": A.nrows()})
    chi = primitive_polynomial(A.charpoly() if chi is None else chi)
    checkpoint({"stage": "period: squarefree factorization", "degree": chi.degree()})
    _, parts = chi.factor_squarefree()
    f = flint.fmpz_poly([1])
    for g, _ in parts:
        f *= g
    coeffs = f.coeffs()
    zeros = next(i for i, c in enumerate(coeffs) if c != 0)    # f squarefree: x divides it once
    return primitive_polynomial(flint.fmpz_poly(coeffs[zeros:]))


# -- step 1: candidates from rigorous enclosures -------------------------------------------

def _fraction(x: flint.arb) -> Fraction:
    man, exp = x.man_exp()
    man, exp = int(man), int(exp)
    return Fraction(man * 2**exp) if exp >= 0 else Fraction(man, 2**-exp)


def _bounds(x: flint.arb) -> tuple[Fraction, Fraction]:
    """Exact rational endpoints of the ball ``x``."""
    mid, rad = _fraction(x.mid()), _fraction(x.rad())
    return mid - rad, mid + rad


def _least_denominator(lo: Fraction, hi: Fraction, bound: int) -> int | None:
    """Least denominator of a fraction in ``[lo, hi]`` when it is ``<= bound``, else None.

    The simplest fraction of an interval is read off the continued fractions of its ends
    (Stern-Brocot descent): ``floor(lo)`` or ``floor(lo) + 1`` when an integer lies in the
    interval, else ``floor(lo) + 1/y`` with ``y`` the simplest fraction of
    ``[1/(hi - floor(lo)), 1/(lo - floor(lo))]``.  Denominators of the convergents only grow,
    so the walk stops as soon as one exceeds ``bound``.

    Examples
    --------
    >>> _least_denominator(Fraction(33, 100), Fraction(34, 100), 10)
    3
    >>> _least_denominator(Fraction(1, 3) + Fraction(1, 10**9), Fraction(1, 3) + Fraction(2, 10**9), 100)
    """
    terms: list[int] = []
    q_prev, q = 0, 1           # denominators of the last two convergents
    while True:
        checkpoint({"stage": "period: eigenvalue ratios"})
        fl = math.floor(lo)
        if fl == lo or fl + 1 <= hi:
            terms.append(fl if fl == lo else fl + 1)
            break
        terms.append(fl)
        if len(terms) > 1:
            q_prev, q = q, fl * q + q_prev
            if q > bound:
                return None
        lo, hi = 1 / (hi - fl), 1 / (lo - fl)
    value = Fraction(terms[-1])
    for t in reversed(terms[:-1]):
        value = t + 1 / value
    return value.denominator if value.denominator <= bound else None


def _turns(rho: flint.acb) -> flint.arb | None:
    """An enclosure of ``arg(ρ)/2π`` modulo 1, or None when ``ρ`` is too imprecise."""
    if rho.real > 0 or rho.imag > 0 or rho.imag < 0:
        angle = rho.arg()                     # the cut of arg (negative reals) is not met
    elif rho.real < 0:
        angle = (-rho).arg() + flint.arb.pi()
    else:
        return None
    return angle / (2 * flint.arb.pi())


def _degree_bound(dg: int, dh: int, same: bool) -> int:
    return dg * (dg - 1) if same else dg * dh


def candidate_orders(f: flint.fmpz_poly) -> set[int]:
    """A finite set of integers ``m >= 2`` containing every order of a root-of-unity ratio.

    Step 1 of the proof (:doc:`/explanation/decision`): ``f`` squarefree with ``f(0) != 0``.

    Examples
    --------
    >>> sorted(candidate_orders(flint.fmpz_poly([-1, 0, 0, 0, 1])))    # x^4 - 1: ±1, ±i
    [2, 4]
    >>> candidate_orders(flint.fmpz_poly([-2, 0, 1]))                  # ±sqrt 2: ratio -1
    {2}
    >>> candidate_orders(flint.fmpz_poly([5, -6, 5]))                  # (3 ± 4i)/5: irrational angle
    set()
    """
    checkpoint({"stage": "period: factorization", "degree": f.degree()})
    _, factors = f.factor()
    irreducible = [g for g, _ in factors if g.degree() >= 1]
    if sum(g.degree() for g in irreducible) < 2:
        return set()
    dmax = max(_degree_bound(g.degree(), h.degree(), g == h)
               for g in irreducible for h in irreducible)
    prec = 2 * (2 * dmax * dmax).bit_length() + 32
    while True:
        found = _candidates_at(irreducible, prec)
        if found is not None:
            return found
        prec *= 2
        if prec > _MAX_PREC:  # pragma: no cover (isolated roots always refine)
            raise ArithmeticError(f"eigenvalue ratios not resolved at {_MAX_PREC} bits")


def _candidates_at(irreducible: list[flint.fmpz_poly], prec: int) -> set[int] | None:
    """The candidate set at working precision ``prec``, or None if some interval is too wide."""
    with flint.ctx.workprec(prec):
        roots: list[tuple[flint.acb, int]] = []
        for index, g in enumerate(irreducible):
            checkpoint({"stage": "period: eigenvalue enclosures", "precision_bits": prec})
            roots.extend((z, index) for z, _ in g.complex_roots())
        moduli = [abs(z) for z, _ in roots]
        found: set[int] = set()
        for i in range(len(roots)):
            checkpoint({"stage": "period: eigenvalue ratios", "roots": len(roots)})
            zi, gi = roots[i]
            for j in range(i + 1, len(roots)):
                if not moduli[i].overlaps(moduli[j]):
                    continue
                zj, gj = roots[j]
                D = _degree_bound(irreducible[gi].degree(), irreducible[gj].degree(), gi == gj)
                M = 2 * D * D
                theta = _turns(zi / zj)
                if theta is None:
                    return None
                lo, hi = _bounds(theta)
                if (hi - lo) * M * M >= 1:
                    return None
                m = _least_denominator(lo, hi, M)
                if m is not None and m >= 2 and int(flint.fmpz(m).euler_phi()) <= D:
                    found.add(m)
        return found


# -- step 2: exact verification -------------------------------------------------------------

def power_polynomial(f, d: int) -> flint.fmpq_poly:
    """The monic ``∏ (y - λ_i^d)`` over the roots ``λ_i`` of ``f`` (with multiplicity).

    Exact, by power sums: with ``f = c ∏ (y - λ_i)`` (``f(0) ≠ 0``) and
    ``r(x) = x^n f(1/x)/c = ∏ (1 - λ_i x)``, ``log r(x) = -Σ_{m>=1} p_m x^m / m`` where
    ``p_m = Σ λ_i^m``.  The polynomial with roots ``λ_i^d`` has ``r_d(x) = ∏ (1 - λ_i^d x)``
    and ``log r_d(x) = -Σ_k p_{kd} x^k / k``, whose ``k``-th coefficient is ``d`` times the
    ``kd``-th coefficient of ``log r``.  So ``r_d = exp(d · (every d-th coefficient of
    log r))`` as a power series to order ``n + 1`` (``log r`` to order ``nd + 1``), computed
    in exact rational series arithmetic (``flint.fmpq_series``); reversing ``r_d`` gives the
    polynomial.  Cost ``Õ(nd)`` rational coefficient operations instead of the characteristic
    polynomial of the ``n × n`` matrix ``F^d`` (a 257 × 257 companion matrix squared took
    about a minute).

    Examples
    --------
    >>> power_polynomial(flint.fmpz_poly([-1, 0, 0, 0, 1]), 2)      # ±1, ±i squared: 1, 1, -1, -1
    x^4 + (-2)*x^2 + 1
    >>> power_polynomial(flint.fmpz_poly([1, 1, 1]), 3)             # primitive cube roots cubed
    x^2 + (-2)*x + 1
    >>> power_polynomial(flint.fmpz_poly([-2, 3]), 5)               # (2/3)^5
    x + (-32/243)
    """
    f = flint.fmpq_poly(f)
    n = int(f.degree())
    if d < 1:
        raise ValueError(f"the power must be >= 1, got {d!r}")
    coeffs = f.coeffs()
    if n < 1 or coeffs[0] == 0:
        raise ValueError("power_polynomial needs a nonconstant f with f(0) != 0")
    if d == 1:
        return f / coeffs[-1]
    lead = coeffs[-1]
    checkpoint({"stage": "period: exact verification", "degree": n, "power": d})
    cap = flint.ctx.cap                    # series are truncated at ctx.cap terms: raise it
    flint.ctx.cap = max(cap, n * d + 1)
    try:
        r = flint.fmpq_series([c / lead for c in reversed(coeffs)], prec=n * d + 1)
        L = r.log()
        if L.prec < n * d + 1:             # pragma: no cover (the cap was raised above)
            raise ArithmeticError("power series truncated")
        L = L.coeffs()
        L = L + [flint.fmpq(0)] * (n * d + 1 - len(L))
        Ld = [flint.fmpq(0)] + [d * L[k * d] for k in range(1, n + 1)]
        rd = flint.fmpq_series(Ld, prec=n + 1).exp()
        if rd.prec < n + 1:                # pragma: no cover
            raise ArithmeticError("power series truncated")
        rd = rd.coeffs()
    finally:
        flint.ctx.cap = cap
    rd = rd + [flint.fmpq(0)] * (n + 1 - len(rd))
    return flint.fmpq_poly(list(reversed(rd)))


def _merged_pairs(f, d: int) -> int:
    """``π(d)``: pairs of roots of ``f`` (all simple) with ``λ_i^d = λ_j^d``."""
    if d == 1:
        return 0
    G = primitive_polynomial(power_polynomial(f, d))
    _, parts = G.factor_squarefree()
    return sum(g.degree() * e * (e - 1) // 2 for g, e in parts)


def _prime_factors(m: int) -> list[int]:
    return [int(p) for p, _ in flint.fmpz(m).factor()] if m > 1 else []


def pairs_of_order(f: flint.fmpz_poly, m: int, _cache: dict | None = None) -> int:
    """``ν(m)``: the number of pairs of roots of ``f`` whose ratio has order exactly ``m``.

    Exact (step 2 of the proof, :doc:`/explanation/decision`): ``Σ_{d | m, m/d squarefree} μ(m/d) π(d)``.

    Examples
    --------
    >>> f = flint.fmpz_poly([-1, 0, 0, 0, 1])      # x^4 - 1: pairs {1,-1}, {i,-i} of order 2
    >>> pairs_of_order(f, 2), pairs_of_order(f, 4), pairs_of_order(f, 3)
    (2, 4, 0)
    """
    cache = {} if _cache is None else _cache
    primes = _prime_factors(m)
    total = 0
    for mask in range(1 << len(primes)):
        d, sign = m, 1
        for k, p in enumerate(primes):
            if mask >> k & 1:
                d //= p
                sign = -sign
        if d not in cache:
            cache[d] = _merged_pairs(f, d)
        total += sign * cache[d]
    return total


def ratio_orders(A: flint.fmpq_mat, *, f=None) -> list[int]:
    """Sorted orders ``m >= 2`` of the roots of unity among eigenvalue ratios of ``A``.

    ``f``: :func:`distinct_nonzero_eigenvalue_polynomial` of ``A`` when the caller has it.

    References
    ----------
    ``assump:diagonal`` (eigenvalue cycles ``λ_j e^{i 2π a/ζ_j}``) and Section IV-B3.
    """
    f = distinct_nonzero_eigenvalue_polynomial(A) if f is None else f
    if f.degree() < 2:
        return []
    candidates = candidate_orders(f)
    cache: dict = {}
    return sorted(m for m in candidates if pairs_of_order(f, m, cache) > 0)


#: The prime of :func:`symmetric_period_is_one` (below 2^63 for flint's ``nmod``).
SYMMETRIC_TEST_PRIME = 2**62 - 57


def symmetric_period_is_one(A: flint.fmpq_mat) -> bool:
    """True when ``A`` is symmetric and proved to have period 1 modulo a prime (no charpoly over Q).

    *Claim.*  Let ``A = Aᵀ`` be rational, ``Z = D A`` an integer matrix (``D`` a positive
    integer), ``χ`` the (monic, integer) characteristic polynomial of ``Z`` and ``m_p`` the
    minimal polynomial of ``Z mod p``.  If ``m_p(x)`` and ``m_p(-x)`` are coprime modulo a
    prime ``p``, then ``A`` is invertible and its eigenvalue-ratio period is ``1``.
    *Proof.*  The eigenvalues of a real symmetric matrix are real, so a root of unity
    ``λ/μ`` (``λ ≠ μ`` nonzero eigenvalues) is ``-1``: ``μ = -λ``.  Then ``Dλ`` is a common
    root of ``χ(x)`` and ``χ(-x)``, and so is ``0`` when ``A`` is singular; either way their
    resultant (an integer: both are monic up to sign) is ``0``, hence ``0`` modulo ``p``, and
    the reductions modulo ``p`` have a common root ``r`` in an extension of the field
    ``F_p`` (the reduction of ``χ`` is the characteristic polynomial of ``Z mod p``, monic, so
    the resultant reduces).  The minimal and the characteristic polynomial of a matrix
    over a field have the same roots, so ``r`` and ``-r`` are roots of ``m_p``: ``r`` is a
    common root of ``m_p(x)`` and ``m_p(-x)``.  ∎  False means nothing (not symmetric, a
    pair ``±λ``, or a bad prime): the exact computation decides.  Cost: one minimal
    polynomial modulo ``p`` (ring networks, n = 1024: about 0.9 s, half the time of the
    characteristic polynomial modulo ``p``; the one over Q took minutes).

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> symmetric_period_is_one(exact_matrix([[2, 1], [1, 3]]))
    True
    >>> symmetric_period_is_one(exact_matrix([[0, 1], [1, 0]]))        # eigenvalues ±1: L = 2
    False
    """
    n = A.nrows()
    if n == 0 or A != A.transpose():
        return False
    checkpoint({"stage": "period: minimal polynomial modulo p", "n": n})
    Z, _ = A.numer_denom()
    p = SYMMETRIC_TEST_PRIME
    m = flint.nmod_mat(Z, p).minpoly()
    coeffs = [int(c) for c in m.coeffs()]
    mirrored = flint.nmod_poly([c if k % 2 == 0 else (-c) % p for k, c in enumerate(coeffs)], p)
    return m.gcd(mirrored).degree() == 0


def eigenvalue_ratio_period(A: flint.fmpq_mat, *, f=None) -> int:
    """The lcm of the orders of root-of-unity ratios of distinct nonzero eigenvalues (1 if none).

    ``f``: :func:`distinct_nonzero_eigenvalue_polynomial` of ``A`` when the caller has it.

    A symmetric ``A`` whose period is 1 is recognised modulo a prime first
    (:func:`symmetric_period_is_one`: consensus on undirected networks).

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> eigenvalue_ratio_period(exact_matrix([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0]]))
    4
    >>> eigenvalue_ratio_period(exact_matrix([[2, 0], [0, -2]]))
    2
    >>> eigenvalue_ratio_period(exact_matrix([[0, 1], [0, 0]]))   # nilpotent: no nonzero eigenvalue
    1
    """
    if f is None and symmetric_period_is_one(A):
        return 1
    period = 1
    for m in ratio_orders(A, f=f):
        period = period * m // math.gcd(period, m)
    return period
