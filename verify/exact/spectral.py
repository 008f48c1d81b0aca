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

import itertools
import math

import flint

from verify.exact.algebraic import root_count
from verify.exact.schur import is_schur_stable
from verify.exact.subspaces import Subspace, kernel
from verify.runtime.budget import checkpoint

__all__ = ["MixedSpectrum", "classify_factor", "spectral_subspaces", "SpectralTest"]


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
    if d == 1:
        return "unstable" if _circle_roots(f) else "mixed"
    return "unstable" if _circle_roots(f) == d else "mixed"


def _circle_roots(f: flint.fmpq_poly) -> int:
    """Roots of the irreducible ``f`` on the unit circle: 0 unless ``f`` is self-reciprocal of
    even degree ``2m``, then twice the real roots of ``g`` in ``[-2, 2]`` (module docstring);
    ``f = z ∓ 1``: 1."""
    d, r = f.degree(), _reversed(f)
    if d == 1:
        return 1 if r == f or r == -f else 0
    if d % 2 or r != f:
        return 0
    m = d // 2
    x = flint.fmpq_poly([0, 1])
    D = [flint.fmpq_poly([2]), x]
    while len(D) <= m:
        D.append(x * D[-1] - D[-2])
    g = flint.fmpq_poly([f[m]])
    for k in range(1, m + 1):
        g += f[m + k] * D[k]
    return 2 * root_count(g, -2, 2)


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


def _lcm(values) -> int:
    out = 1
    for v in values:
        out = out * v // math.gcd(out, v)
    return out


def _integer_columns(B: flint.fmpq_mat) -> flint.fmpq_mat:
    """The columns of ``B``, each scaled by a positive integer to integer entries."""
    out = flint.fmpq_mat(B)
    for j in range(B.ncols()):
        d = _lcm(int(B[i, j].q) for i in range(B.nrows()))
        for i in range(B.nrows()):
            out[i, j] = B[i, j] * d
    return out


class SpectralTest:
    """Does a rational subspace ``U`` meet the spectral subspace ``X`` of ``M`` for ``|λ| >= 1``
    (``unstable=True``) or ``|λ| < 1`` nontrivially?  Exact, also when ``X`` is not rational.

    Rational ``X`` (no mixed factor): an intersection of rational subspaces.  Otherwise
    ``U ∩ X ≠ {0}`` iff ``Q = q(M) U`` (``q`` the monic real factor of the characteristic
    polynomial with the roots in the region, ``U`` a basis) has a kernel, iff ``D = det(Q^T Q) = 0``
    (``Q`` is real).  Scale ``M`` to the integer matrix ``δ M`` and ``U`` to integer columns: the
    roots ``δ λ`` are algebraic integers, ``q`` becomes a product of factors ``δ M - δ λ`` and
    ``D`` an algebraic integer.  The polynomial ``P(x) = Π (x - D')``, the product over every
    choice of as many roots of each mixed factor (the pure ones fixed), is invariant under the
    permutations of the roots of each rational factor, so its coefficients are symmetric integer
    polynomials in those roots: rational algebraic integers, integers.  Enclosures (arb) of
    width below 1 give ``P`` exactly; with ``P = x^k P_1``, every root of ``P_1`` has modulus at
    least ``β = |a_0| / (|a_0| + max |a_i|)`` (``a_i`` its coefficients; Cauchy's bound for the
    reversed polynomial), so ``D = 0`` iff an enclosure of ``D`` lies in ``|x| < β``.  The
    precision doubles until every enclosure decides (it does: the exact values exist, and no
    root of a mixed factor is on the circle).  A mixed factor with roots on the circle as well
    (a Salem-like factor) is refused (:class:`MixedSpectrum`): enclosures cannot tell which.

    >>> import flint
    >>> t = SpectralTest(flint.fmpq_mat([[3, -1], [1, 0]]), unstable=True)   # roots (3 ± √5)/2
    >>> t.meets(Subspace.span([[1, 0]])), t.meets(Subspace.full(2))
    (False, True)
    >>> SpectralTest(flint.fmpq_mat([[0, flint.fmpq(1, 2)], [1, -1]]), unstable=False).meets(
    ...     Subspace.span([[1, 1]]))
    False
    """

    def __init__(self, M: flint.fmpq_mat, unstable: bool):
        n = M.nrows()
        self.n, self.unstable = n, unstable
        self.delta = _lcm(int(M[i, j].q) for i in range(n) for j in range(n)) if n else 1
        self.Mi = M * self.delta
        inside = flint.fmpq_poly([1])
        self.pure: list[tuple[flint.fmpq_poly, int]] = []
        self.mixed: list[tuple[flint.fmpq_poly, int]] = []
        if n:
            for f, e in flint.fmpq_poly(M.charpoly()).factor()[1]:
                f = flint.fmpq_poly(f)
                kind = classify_factor(f)
                if kind == "mixed":
                    if _circle_roots(f):
                        raise MixedSpectrum(f"an irreducible factor of degree {f.degree()} of the "
                                            "characteristic polynomial of A has roots on the unit "
                                            "circle and on both sides of it")
                    self.mixed.append((f, e))
                elif (kind == "unstable") == unstable:
                    inside *= f ** e
                    self.pure.append((f, e))
        self.X = kernel(_poly_at(inside, M)) if not self.mixed else None
        if self.mixed:                 # q restricted to the pure factors, scaled: an integer matrix
            F = flint.fmpq_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])
            d = self.delta
            for f, e in self.pure:
                g = flint.fmpq_poly([f[i] * d ** (f.degree() - i) for i in range(f.degree() + 1)])
                g = g / g[g.degree()]                        # monic, roots δλ: integer coefficients
                F = F * _poly_at(g, self.Mi) ** e
            self.F = F

    def meets(self, U: Subspace) -> bool:
        """``U ∩ X ≠ {0}``."""
        if U.is_zero():
            return False
        if self.X is not None:
            return not (U & self.X).is_zero()
        Ub = self.F * _integer_columns(U.basis_columns())
        old = flint.ctx.prec
        try:
            prec = 128
            while True:
                checkpoint({"stage": "spectral test: algebraic zero test", "precision": prec})
                flint.ctx.prec = prec
                found = self._decide(Ub)
                if found is not None:
                    return found
                prec *= 2
        finally:
            flint.ctx.prec = old

    def _decide(self, Ub: flint.fmpq_mat) -> bool | None:
        n, d = self.n, self.delta
        Mi = flint.acb_mat(self.Mi)
        blocks = []                                  # per mixed factor: its scaled roots, target
        for f, e in self.mixed:
            roots = [z * d for z, _ in f.complex_roots()]
            side = []
            for z in roots:
                a = abs(z)
                if a > d:
                    side.append(True)
                elif a < d:
                    side.append(False)
                else:
                    return None                      # not yet separated from the circle
            target = tuple(i for i, s in enumerate(side) if s == self.unstable)
            blocks.append((roots, e, target))
        eye = flint.acb_mat(flint.fmpq_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)]))
        U = flint.acb_mat(Ub)

        def gram(choice) -> flint.acb:
            Q = U
            for (roots, e, _), idx in zip(blocks, choice):
                for i in idx:
                    step = Mi - eye * roots[i]
                    for _ in range(e):
                        Q = step * Q
            return (Q.transpose() * Q).det()

        choices = list(itertools.product(*[itertools.combinations(range(len(r)), len(t))
                                           for r, _, t in blocks]))
        values = [gram(c) for c in choices]
        P = flint.acb_poly.from_roots(values).unique_fmpz_poly()
        if P is None:
            return None
        coeffs = [int(c) for c in P.coeffs()]
        k = next(i for i, c in enumerate(coeffs) if c != 0)
        rest = coeffs[k:]
        D = values[choices.index(tuple(t for _, _, t in blocks))]
        if len(rest) == 1:                           # P = x^k: every D' is 0
            return True
        a0, top = abs(rest[0]), max(abs(c) for c in rest[1:])
        beta = flint.arb(a0) / (a0 + top)
        if D.abs_upper() < beta:
            return True
        if D.abs_lower() > 0:
            return False
        return None
