"""Eigenvalue-ratio period ``L`` of a rational matrix, exactly.

Layer: ``verify`` exact primitives (flint polynomials and matrices only).  The
single implementation shared by the decision procedure and by the structure
analysis (``thm:prime``, ``assump:diagonal``).

Definition.  Let ``λ_1, ..., λ_r`` be the *distinct nonzero* eigenvalues of ``A``.
A ratio ``λ_i / λ_j`` (``i != j``) that is a root of unity has a finite order
``m >= 2``; ``L`` is the least common multiple of these orders (``L = 1`` when
there are none).  ``A^L`` then has no two distinct nonzero eigenvalues with a
root-of-unity ratio (it is *non-degenerate*), and ``L`` is the least such power.
Zero eigenvalues are ignored.

Algorithm (no float eigenvalue is ever computed).  Let ``f`` be the squarefree
part of the characteristic polynomial with the factor ``x`` removed, so the roots
of ``f`` are exactly ``λ_1, ..., λ_r``, each once.  With ``F`` the companion
matrix of ``f``, the eigenvalues of the Kronecker product ``F ⊗ F^{-1}`` are all
the ratios ``λ_i / λ_j`` (``r`` of them equal to 1, from ``i = j``; none other,
since the roots are distinct).  Its characteristic polynomial ``P`` is factored
over Q; an irreducible factor whose roots are roots of unity is a cyclotomic
polynomial ``Φ_m`` (flint's ``fmpz_poly.is_cyclotomic`` returns ``m``), and the
orders are exactly the ``m >= 2`` found.  This is why the mixed-order trap
``2, 2i, -2i`` (ratios ``±i`` of order 4 and ``-1`` of order 2) gives ``L = 4``:
every order is read off, none is inferred from divisibility.

Examples
--------
>>> from verify.matrices import exact_matrix
>>> from verify.periods import eigenvalue_ratio_period, ratio_orders
>>> A = exact_matrix([[2, 0, 0], [0, 0, -2], [0, 2, 0]])   # eigenvalues 2, 2i, -2i
>>> ratio_orders(A), eigenvalue_ratio_period(A)
([2, 4], 4)
>>> eigenvalue_ratio_period(exact_matrix([["3/5", "-4/5"], ["4/5", "3/5"]]))   # irrational angle
1
"""

from __future__ import annotations

import math

import flint

from verify.errors import DimensionError

__all__ = [
    "distinct_nonzero_eigenvalue_polynomial",
    "companion_matrix",
    "ratio_polynomial",
    "ratio_orders",
    "ratio_orders_naive",
    "eigenvalue_ratio_period",
]


def _primitive(poly: flint.fmpq_poly) -> flint.fmpz_poly:
    """Integer primitive polynomial with the same roots, positive leading coefficient."""
    coeffs = poly.coeffs()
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


def distinct_nonzero_eigenvalue_polynomial(A: flint.fmpq_mat) -> flint.fmpz_poly:
    """Squarefree integer polynomial whose roots are the distinct nonzero eigenvalues of ``A``.

    Examples
    --------
    >>> from verify.matrices import exact_matrix
    >>> distinct_nonzero_eigenvalue_polynomial(exact_matrix([[0, 1, 0], [0, 0, 0], [0, 0, 2]]))
    x + (-2)
    """
    if A.nrows() != A.ncols():
        raise DimensionError(f"A must be square, got {A.nrows()}x{A.ncols()}")
    chi = _primitive(A.charpoly())
    coeffs = [int(c) for c in chi.coeffs()]
    shift = 0
    while shift < len(coeffs) and coeffs[shift] == 0:
        shift += 1
    f = flint.fmpz_poly(coeffs[shift:])
    if f.degree() <= 0:
        return flint.fmpz_poly([1])
    g = f.gcd(f.derivative())
    q, r = divmod(f, g)
    assert r == 0
    return _primitive(flint.fmpq_poly(q))


def companion_matrix(f: flint.fmpz_poly | flint.fmpq_poly) -> flint.fmpq_mat:
    """Companion matrix of a polynomial of degree >= 1 (eigenvalues = roots of ``f``)."""
    coeffs = [flint.fmpq(c) for c in f.coeffs()]
    d = len(coeffs) - 1
    if d < 1:
        raise DimensionError("companion_matrix needs a polynomial of degree >= 1")
    lead = coeffs[-1]
    M = flint.fmpq_mat(d, d)
    for i in range(1, d):
        M[i, i - 1] = 1
    for i in range(d):
        M[i, d - 1] = -coeffs[i] / lead
    return M


def _kron(X: flint.fmpq_mat, Y: flint.fmpq_mat) -> flint.fmpq_mat:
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
    """Integer polynomial whose roots are all ratios ``λ_i/λ_j`` of distinct nonzero eigenvalues.

    Includes the ``r`` trivial ratios ``λ_i/λ_i = 1``.  (:func:`ratio_orders` does not build
    this whole polynomial: it works factor pair by factor pair, which is much cheaper when the
    characteristic polynomial splits.)
    """
    f = distinct_nonzero_eigenvalue_polynomial(A)
    if f.degree() < 1:
        return flint.fmpz_poly([1])
    F = companion_matrix(f)
    return _primitive(_kron(F, F.inv()).charpoly())


def _log_power_sums(coeffs: list, D: int) -> list:
    """Power sums ``s_1..s_D`` of the ``ρ`` with ``c_0 + c_1 t + ... = c_0 ∏ (1 - ρ t)``.

    ``log(F/c_0) = -Σ_k s_k t^k / k``; computed with flint's exact power series.
    """
    c0 = flint.fmpq(coeffs[0])
    series = flint.fmpq_series([flint.fmpq(c) / c0 for c in coeffs], prec=D + 1).log().coeffs()
    series = series + [flint.fmpq(0)] * (D + 1 - len(series))
    return [-k * series[k] for k in range(1, D + 1)]


def _ratio_poly_series(g: flint.fmpz_poly, h: flint.fmpz_poly) -> flint.fmpz_poly:
    """Primitive polynomial with roots ``α/β`` (``g(α) = 0 = h(β)``, ``h(0) != 0``), by power sums.

    The ratios have power sums ``p_k = s_k(α) s_{-k}(β)``; ``∏(1 - ρ t) = exp(-Σ p_k t^k / k)``.
    Same polynomial as the characteristic polynomial of ``G ⊗ H^{-1}`` (tested), about 10x
    cheaper at degree 100.
    """
    D = g.degree() * h.degree()
    old = flint.ctx.cap
    flint.ctx.cap = max(old, D + 2)   # fmpq_series truncates at ctx.cap
    try:
        s_alpha = _log_power_sums(list(reversed(g.coeffs())), D)   # t^deg g(1/t) = lc ∏(1 - α t)
        s_inv_beta = _log_power_sums(list(h.coeffs()), D)          # h(t) = h(0) ∏(1 - t/β)
        logs = [flint.fmpq(0)] + [-(a * b) / k for k, (a, b) in enumerate(zip(s_alpha, s_inv_beta), 1)]
        E = flint.fmpq_series(logs, prec=D + 1).exp().coeffs()
    finally:
        flint.ctx.cap = old
    E = E + [flint.fmpq(0)] * (D + 1 - len(E))
    return _primitive(flint.fmpq_poly(list(reversed(E))))


def _pair_orders(g: flint.fmpz_poly, h: flint.fmpz_poly) -> set[int]:
    """Orders ``m >= 2`` of roots of unity ``α/β`` with ``g(α) = 0 = h(β)`` (``g``, ``h`` irreducible)."""
    if g.degree() == 1 and h.degree() == 1:
        # rational eigenvalues a != b: a/b is a root of unity only as a/b = -1
        a = flint.fmpq(-g.coeffs()[0], g.coeffs()[1])
        b = flint.fmpq(-h.coeffs()[0], h.coeffs()[1])
        return {2} if a == -b else set()
    if g != h:
        # α/β a root of unity forces α^m = β^m, hence equal geometric means of |roots|:
        # |N(g)|^(1/deg g) = |N(h)|^(1/deg h), i.e. |c0(g)/lc(g)|^deg h = |c0(h)/lc(h)|^deg g.
        ng = abs(flint.fmpq(g.coeffs()[0], g.coeffs()[-1]))
        nh = abs(flint.fmpq(h.coeffs()[0], h.coeffs()[-1]))
        if ng ** h.degree() != nh ** g.degree():
            return set()
    _, factors = _ratio_poly_series(g, h).factor()
    return {int(m) for m in (factor.is_cyclotomic() for factor, _ in factors) if m >= 2}


def ratio_orders(A: flint.fmpq_mat) -> list[int]:
    """Sorted orders ``m >= 2`` of the roots of unity among eigenvalue ratios of ``A``.

    The squarefree nonzero part ``f`` is factored into irreducibles; for each pair of factors
    ``(g, h)`` the polynomial whose roots are the ratios of their roots (the characteristic
    polynomial of ``G ⊗ H^{-1}``, computed from power sums with exact power series) is
    factored, and its cyclotomic factors give the orders.
    Pairs of distinct factors whose roots have different geometric mean modulus are skipped
    (exact test on the constant coefficients).  Splitting by factors returns exactly the orders
    of the whole ratio polynomial (:func:`ratio_polynomial`), which the tests check.

    References
    ----------
    ``assump:diagonal`` (eigenvalue cycles ``λ_j e^{i 2π a/ζ_j}``) and Section IV-B3.
    """
    f = distinct_nonzero_eigenvalue_polynomial(A)
    if f.degree() < 1:
        return []
    _, factors = f.factor()
    # f is squarefree, so its irreducible factors are distinct
    irreducible = [_primitive(flint.fmpq_poly(g)) for g, _ in factors if g.degree() >= 1]
    orders: set[int] = set()
    for i, g in enumerate(irreducible):
        for h in irreducible[i:]:
            orders |= _pair_orders(g, h)
    return sorted(orders)


def ratio_orders_naive(A: flint.fmpq_mat) -> list[int]:
    """The same orders from the whole ratio polynomial (reference for :func:`ratio_orders`)."""
    P = ratio_polynomial(A)
    if P.degree() < 1:
        return []
    _, factors = P.factor()
    return sorted({int(m) for m in (factor.is_cyclotomic() for factor, _ in factors) if m >= 2})


def eigenvalue_ratio_period(A: flint.fmpq_mat) -> int:
    """``L``: lcm of the orders of root-of-unity ratios of distinct nonzero eigenvalues (1 if none).

    Examples
    --------
    >>> from verify.matrices import exact_matrix
    >>> eigenvalue_ratio_period(exact_matrix([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0]]))
    4
    >>> eigenvalue_ratio_period(exact_matrix([[2, 0], [0, -2]]))
    2
    >>> eigenvalue_ratio_period(exact_matrix([[0, 1], [0, 0]]))   # nilpotent: no nonzero eigenvalue
    1
    """
    L = 1
    for m in ratio_orders(A):
        L = L * m // math.gcd(L, m)
    return L
