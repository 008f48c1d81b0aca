"""The stable and unstable spectral subspaces of a rational matrix, when they are rational.

Layer: ``verify`` exact primitives (flint only).

``X_s`` (eigenvalues ``|λ| < 1``) and ``X_u`` (``|λ| >= 1``) are ``A``-invariant and
``Q^n ⊗ R = X_s ⊕ X_u``.  Factor the characteristic polynomial over Q, ``χ = Π f_i^{e_i}``.
The primary components ``ker f_i(A)^{e_i}`` are rational, so ``X_s`` and ``X_u`` are rational
exactly when no irreducible factor is *mixed* (roots on both sides of the unit circle): then
``X_s = ker Π_{f_i stable} f_i(A)^{e_i}`` and ``X_u = ker Π_{f_i unstable} f_i(A)^{e_i}``.

**Classifying an irreducible factor** ``f`` of degree ``d`` exactly.  (a) ``f`` Schur stable
(:func:`verify.exact.schur.is_schur_stable`): every root inside.  (b) The reversed polynomial
``f*(z) = z^d f(1/z)`` Schur stable: every root of ``f`` outside.  (c) Otherwise, if ``f`` had a
root ``ζ`` on the circle, ``1/ζ = conj(ζ)`` would be a root too (real coefficients), so the
irreducible ``f`` and ``f*`` would share a root and ``f* = ±f`` (*self-reciprocal*).  ``f = z ∓ 1``
is on the circle.  For ``d = 2m >= 2`` (an irreducible ``f`` with ``f* = -f`` vanishes at 1, and
one with odd ``d`` at -1, so neither has degree ``>= 2``), ``f(z) = z^m g(z + 1/z)`` with
``g = a_m + Σ_{k=1}^m a_{m+k} D_k`` (``D_0 = 2``, ``D_1 = x``, ``D_{k+1} = x D_k - D_{k-1}``,
``D_k(z + 1/z) = z^k + z^{-k}``); the roots of ``f`` are on the circle iff the ``m`` roots of
``g`` are real in ``[-2, 2]`` (``z + 1/z = 2 cos θ``), counted by Sturm
(:func:`verify.exact.algebraic.root_count`).  If they are not all there, the roots of ``f`` off
the circle come in pairs ``ζ, 1/ζ``: mixed.  If none of (a)-(c) holds, ``f`` has no root on the
circle and roots on both sides: mixed.

Examples
--------
>>> import flint
>>> classify_factor(flint.fmpq_poly([1, -1, 1]))          # z^2 - z + 1: primitive 6th roots of 1
'unstable'
>>> classify_factor(flint.fmpq_poly([1, -3, 1]))          # roots (3 ± √5)/2
'mixed'
>>> Xs, Xu = spectral_subspaces(flint.fmpq_mat([[2, 0], [0, flint.fmpq(1, 2)]]))
>>> Xs.dim, Xu.dim
(1, 1)

References
----------
I. Schur (1917), A. Cohn (1922); the Chebyshev substitution for self-reciprocal polynomials.
"""

from __future__ import annotations

import flint

from verify.exact.algebraic import root_count
from verify.exact.schur import is_schur_stable
from verify.exact.subspaces import Subspace, kernel

__all__ = ["MixedSpectrum", "classify_factor", "spectral_subspaces"]


class MixedSpectrum(ValueError):
    """An irreducible factor of the characteristic polynomial has roots on both sides of the
    unit circle: the stable spectral subspace is not rational."""


def _reversed(f: flint.fmpq_poly) -> flint.fmpq_poly:
    return flint.fmpq_poly(list(reversed(f.coeffs())))


def classify_factor(f: flint.fmpq_poly) -> str:
    """``"stable"`` (every root ``|z| < 1``), ``"unstable"`` (every root ``|z| >= 1``) or
    ``"mixed"``, for an irreducible rational polynomial ``f`` (exact; see the module docstring).

    >>> import flint
    >>> [classify_factor(flint.fmpq_poly(c)) for c in ([0, 1], [-2, 1], [1, 0, 1], [-1, 0, 4])]
    ['stable', 'unstable', 'unstable', 'stable']
    """
    d = f.degree()
    if f[0] == 0 or is_schur_stable(f):
        return "stable"             # f = z (irreducible with root 0), or every root inside
    if is_schur_stable(_reversed(f)):
        return "unstable"           # every root outside
    r = _reversed(f)
    if d == 1:
        return "unstable" if r == f or r == -f else "mixed"
    if d % 2 or r != f:
        return "mixed"              # no root on the circle, roots on both sides
    m = d // 2
    x = flint.fmpq_poly([0, 1])
    D = [flint.fmpq_poly([2]), x]
    while len(D) <= m:
        D.append(x * D[-1] - D[-2])
    g = flint.fmpq_poly([f[m]])
    for k in range(1, m + 1):
        g += f[m + k] * D[k]
    return "unstable" if root_count(g, -2, 2) == m else "mixed"


def _poly_at(g: flint.fmpq_poly, A: flint.fmpq_mat) -> flint.fmpq_mat:
    n = A.nrows()
    R = flint.fmpq_mat(n, n)
    for c in reversed(g.coeffs()):
        R = R * A
        for i in range(n):
            R[i, i] += c
    return R


def spectral_subspaces(A: flint.fmpq_mat) -> tuple[Subspace, Subspace]:
    """``(X_s, X_u)``: the spectral subspaces of ``A`` for ``|λ| < 1`` and ``|λ| >= 1``.

    Raises
    ------
    MixedSpectrum
        When an irreducible factor of the characteristic polynomial is mixed (then ``X_s`` is
        not rational).

    >>> import flint
    >>> Xs, Xu = spectral_subspaces(flint.fmpq_mat([[1, 1], [0, 1]]))
    >>> Xs.dim, Xu.dim
    (0, 2)
    >>> spectral_subspaces(flint.fmpq_mat([[3, -1], [1, 0]]))
    Traceback (most recent call last):
    ...
    verify.exact.spectral.MixedSpectrum: an irreducible factor of degree 2 of the characteristic polynomial of A has roots on both sides of the unit circle, so the stable subspace is not rational
    """
    n = A.nrows()
    ps, pu = flint.fmpq_poly([1]), flint.fmpq_poly([1])
    if n:
        _, factors = flint.fmpq_poly(A.charpoly()).factor()
        for f, e in factors:
            kind = classify_factor(flint.fmpq_poly(f))
            if kind == "mixed":
                raise MixedSpectrum(f"an irreducible factor of degree {f.degree()} of the "
                                    "characteristic polynomial of A has roots on both sides of the "
                                    "unit circle, so the stable subspace is not rational")
            if kind == "stable":
                ps *= flint.fmpq_poly(f) ** e
            else:
                pu *= flint.fmpq_poly(f) ** e
    return kernel(_poly_at(ps, A)), kernel(_poly_at(pu, A))
