"""Oracles for the eigenvalue-ratio orders: the ratio polynomial, built two ways.

Layer: tests only.  This was the production algorithm of :mod:`verify.exact.periods` until the
enclosure-candidate method replaced it (the polynomial has degree ``r^2`` and took 43 s for a
random integer 40x40 matrix); replaced algorithms become oracles.  It imports nothing from
:mod:`verify.exact.periods`: its own squarefree part (gcd with the derivative), companion matrix
and primitive polynomial.

* :func:`ratio_orders_naive`: factor the characteristic polynomial of ``F ⊗ F^{-1}``
  (``F`` the companion matrix of the distinct nonzero eigenvalue polynomial), whose roots are
  all ratios ``λ_i/λ_j``; its cyclotomic factors ``Φ_m`` give the orders.
* :func:`ratio_orders_series`: the same, factor pair by factor pair, with the ratio
  polynomial of each pair of irreducible factors computed from power sums (exact power series).
"""

from __future__ import annotations

import math

import flint

__all__ = ["ratio_polynomial", "ratio_orders_naive", "ratio_orders_series", "ratio_poly_series",
           "kron", "primitive", "companion", "distinct_nonzero"]


def primitive(poly) -> flint.fmpz_poly:
    coeffs = [flint.fmpq(c) for c in poly.coeffs()]
    den = 1
    for c in coeffs:
        den = den * int(c.q) // math.gcd(den, int(c.q))
    ints = [int(c.p) * (den // int(c.q)) for c in coeffs]
    g = 0
    for c in ints:
        g = math.gcd(g, c)
    ints = [c // g for c in ints] if g else ints
    if ints and ints[-1] < 0:
        ints = [-c for c in ints]
    return flint.fmpz_poly(ints)


def distinct_nonzero(A: flint.fmpq_mat) -> flint.fmpz_poly:
    """Squarefree part of the characteristic polynomial without the factor x (gcd method)."""
    coeffs = [int(c) for c in primitive(A.charpoly()).coeffs()]
    shift = 0
    while shift < len(coeffs) and coeffs[shift] == 0:
        shift += 1
    f = flint.fmpz_poly(coeffs[shift:])
    if f.degree() <= 0:
        return flint.fmpz_poly([1])
    q, r = divmod(f, f.gcd(f.derivative()))
    if r != 0:
        raise ArithmeticError("f / gcd(f, f') is not exact")
    return primitive(flint.fmpq_poly(q))


def companion(f) -> flint.fmpq_mat:
    coeffs = [flint.fmpq(c) for c in f.coeffs()]
    d = len(coeffs) - 1
    M = flint.fmpq_mat(d, d)
    for i in range(1, d):
        M[i, i - 1] = 1
    for i in range(d):
        M[i, d - 1] = -coeffs[i] / coeffs[-1]
    return M


def kron(X: flint.fmpq_mat, Y: flint.fmpq_mat) -> flint.fmpq_mat:
    a, b = X.nrows(), Y.nrows()
    K = flint.fmpq_mat(a * b, a * b)
    for i in range(a):
        for j in range(a):
            x = X[i, j]
            if x == 0:
                continue
            for k in range(b):
                for l in range(b):
                    y = Y[k, l]
                    if y != 0:
                        K[i * b + k, j * b + l] = x * y
    return K


def ratio_polynomial(A: flint.fmpq_mat) -> flint.fmpz_poly:
    """Integer polynomial whose roots are all ratios of distinct nonzero eigenvalues (with 1)."""
    f = distinct_nonzero(A)
    if f.degree() < 1:
        return flint.fmpz_poly([1])
    F = companion(f)
    return primitive(kron(F, F.inv()).charpoly())


def _cyclotomic_orders(P: flint.fmpz_poly) -> set[int]:
    if P.degree() < 1:
        return set()
    _, factors = P.factor()
    return {int(m) for m in (factor.is_cyclotomic() for factor, _ in factors) if m >= 2}


def ratio_orders_naive(A: flint.fmpq_mat) -> list[int]:
    """Orders from the whole ratio polynomial (one Kronecker characteristic polynomial)."""
    return sorted(_cyclotomic_orders(ratio_polynomial(A)))


def _log_power_sums(coeffs: list, D: int) -> list:
    c0 = flint.fmpq(coeffs[0])
    series = flint.fmpq_series([flint.fmpq(c) / c0 for c in coeffs], prec=D + 1).log().coeffs()
    series = series + [flint.fmpq(0)] * (D + 1 - len(series))
    return [-k * series[k] for k in range(1, D + 1)]


def ratio_poly_series(g: flint.fmpz_poly, h: flint.fmpz_poly) -> flint.fmpz_poly:
    """Primitive polynomial with roots ``α/β`` (``g(α) = 0 = h(β)``) from power sums."""
    D = g.degree() * h.degree()
    old = flint.ctx.cap
    flint.ctx.cap = max(old, D + 2)   # fmpq_series truncates at ctx.cap (no work-cap manager)
    try:
        s_alpha = _log_power_sums(list(reversed(g.coeffs())), D)
        s_inv_beta = _log_power_sums(list(h.coeffs()), D)
        logs = [flint.fmpq(0)] + [-(a * b) / k for k, (a, b) in enumerate(zip(s_alpha, s_inv_beta), 1)]
        E = flint.fmpq_series(logs, prec=D + 1).exp().coeffs()
    finally:
        flint.ctx.cap = old
    E = E + [flint.fmpq(0)] * (D + 1 - len(E))
    return primitive(flint.fmpq_poly(list(reversed(E))))


def ratio_orders_series(A: flint.fmpq_mat) -> list[int]:
    """Orders factor pair by factor pair (the former ``verify.exact.periods.ratio_orders``)."""
    f = distinct_nonzero(A)
    if f.degree() < 1:
        return []
    _, factors = f.factor()
    irreducible = [primitive(flint.fmpq_poly(g)) for g, _ in factors if g.degree() >= 1]
    orders: set[int] = set()
    for i, g in enumerate(irreducible):
        for h in irreducible[i:]:
            if g.degree() == 1 and h.degree() == 1:
                a = flint.fmpq(-g.coeffs()[0], g.coeffs()[1])
                b = flint.fmpq(-h.coeffs()[0], h.coeffs()[1])
                orders |= {2} if a == -b else set()
                continue
            orders |= _cyclotomic_orders(ratio_poly_series(g, h))
    return sorted(orders)
