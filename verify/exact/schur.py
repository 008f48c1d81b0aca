"""Exact Schur stability: are all roots of a rational polynomial in the open unit disk?

Layer: ``verify`` exact primitives (flint only).

The Schur-Cohn reduction decides it in rational arithmetic, with no singular case and no
tolerance.  For ``p(z) = a_0 + a_1 z + ... + a_d z^d`` (real, ``a_d ≠ 0``) let
``p*(z) = z^d p(1/z)`` (the reversed polynomial) and ``T p = (a_d p - a_0 p*) / z``, of degree
``d - 1`` with leading coefficient ``a_d^2 - a_0^2``.

**Theorem.** ``p`` is Schur stable iff ``|a_0| < |a_d|`` and ``T p`` is Schur stable (a nonzero
constant is Schur stable: it has no roots).

*Proof.* If ``|a_0| >= |a_d|`` the product of the roots has modulus ``|a_0 / a_d| >= 1``, so a
root lies outside the open disk.  Let ``|a_0| < |a_d|``.  On ``|z| = 1``, ``|p*(z)| = |p(z)|``.
If ``p`` is Schur stable it has no root on the circle, so ``|a_0 p*| < |a_d p|`` there and by
Rouché ``a_d p - a_0 p*`` has as many roots in the disk as ``p``, namely ``d``; one of them is
``z = 0`` (the constant term is ``a_d a_0 - a_0 a_d = 0``), so ``T p`` has its ``d - 1`` roots in
the disk.  Conversely ``(a_d^2 - a_0^2) p = a_d q + a_0 q*`` with ``q = z T p`` (expand), and if
``T p`` is Schur stable then ``q`` has its ``d`` roots in the disk and none on the circle, so
``|a_0 q*| < |a_d q|`` on the circle and by Rouché ``p`` has ``d`` roots in the disk.  ∎

Used by the detectability and stabilizability decisions (:mod:`verify.actuation.decide`) and
their independent checker (:mod:`verify.certify.actuation`): a restriction is Schur stable iff
its exact characteristic polynomial is.

Examples
--------
>>> import flint
>>> is_schur_stable(flint.fmpq_poly([flint.fmpq(1, 4), 0, 1]))     # z^2 + 1/4: roots ±i/2
True
>>> is_schur_stable(flint.fmpq_poly([-1, 1]))                       # z - 1: a root on the circle
False
>>> is_schur_matrix(flint.fmpq_mat([[flint.fmpq(1, 2), 5], [0, flint.fmpq(-9, 10)]]))
True

References
----------
I. Schur (1917), A. Cohn (1922); the Jury table is the same recursion.
"""

from __future__ import annotations

from typing import Any

import flint

from verify.runtime.errors import InputError

__all__ = ["is_schur_stable", "is_schur_stable_at", "is_schur_matrix"]


def is_schur_stable(p: flint.fmpq_poly | flint.fmpz_poly) -> bool:
    """True iff every root of the nonzero rational polynomial ``p`` has modulus ``< 1``.

    Exact (the Schur-Cohn recursion of the module docstring, rational arithmetic only).

    Examples
    --------
    >>> import flint
    >>> is_schur_stable(flint.fmpq_poly([2, -3, 1]))      # (z - 1)(z - 2)
    False
    >>> is_schur_stable(flint.fmpq_poly([flint.fmpq(-1, 6), flint.fmpq(-1, 6), 1]))  # roots 1/2, -1/3
    True
    >>> is_schur_stable(flint.fmpq_poly([3]))             # no roots
    True
    """
    p = flint.fmpq_poly(p)
    if p == 0:
        raise InputError("is_schur_stable: the zero polynomial has every number as a root")
    coeffs = [flint.fmpq(c) for c in p.coeffs()]
    while len(coeffs) > 1:
        a0, ad = coeffs[0], coeffs[-1]
        if abs(a0) >= abs(ad):
            return False
        rev = coeffs[::-1]
        q = [ad * c - a0 * r for c, r in zip(coeffs, rev)]
        coeffs = q[1:]          # q[0] = ad a0 - a0 ad = 0: divide by z
    return True


def is_schur_stable_at(coeffs: list, alpha: Any) -> bool:
    """True iff every root of ``Σ c_i(α) z^i`` has modulus ``< 1``, the ``c_i`` rational
    polynomials evaluated at the real algebraic number ``alpha`` (a
    :class:`~verify.exact.algebraic.RealAlgebraic`): the recursion of :func:`is_schur_stable` in
    ``Q(α)``, each comparison an exact sign (:meth:`~verify.exact.algebraic.RealAlgebraic.sign_of`).

    Examples
    --------
    >>> import flint
    >>> from verify.exact.algebraic import real_roots
    >>> r2 = real_roots(flint.fmpz_poly([-2, 0, 1]))[1]
    >>> x = flint.fmpq_poly([0, 1])
    >>> is_schur_stable_at([x - 1, 1], r2), is_schur_stable_at([-x, 1], r2)   # z + 1 - sqrt2, z - sqrt2
    (True, False)
    """
    mu = flint.fmpq_poly(alpha.minimal_polynomial)
    cs = [flint.fmpq_poly(c) % mu for c in coeffs]
    while cs and cs[-1].is_zero():
        cs.pop()
    if not cs:
        raise InputError("is_schur_stable_at: the zero polynomial has every number as a root")
    while len(cs) > 1:
        a0, ad = cs[0], cs[-1]
        if alpha.sign_of(ad * ad - a0 * a0) <= 0:
            return False
        rev = cs[::-1]
        cs = [(ad * c - a0 * r) % mu for c, r in zip(cs, rev)][1:]
    return True


def is_schur_matrix(M: flint.fmpq_mat) -> bool:
    """True iff the square rational matrix ``M`` has spectral radius ``< 1`` (exact; ``0 x 0``: True).

    Examples
    --------
    >>> import flint
    >>> is_schur_matrix(flint.fmpq_mat([[0, 1], [-1, 0]]))   # rotation by 90 degrees
    False
    """
    if M.nrows() != M.ncols():
        raise InputError(f"is_schur_matrix: expected a square matrix, got {M.nrows()}x{M.ncols()}")
    if M.nrows() == 0:
        return True
    return is_schur_stable(M.charpoly())
