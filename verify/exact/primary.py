"""Primary decomposition of ``A^L`` over Q, and the splitting of the decision along it.

Layer: ``verify`` exact primitives, above :mod:`verify.exact.matrices`,
:mod:`verify.exact.subspaces` and :mod:`verify.exact.periods` (flint only).

Notation as in :mod:`verify.observability.decide`: ``A`` is an invertible rational ``n x n``
matrix, ``L`` a *valid period* (``A^L`` non-degenerate: no two distinct
eigenvalues of ``A^L`` have a root-of-unity ratio; the eigenvalue-ratio period of
:func:`verify.exact.periods.eigenvalue_ratio_period` and each of its multiples are
valid), ``N_L`` the unobservable subspace of ``(C, A^L)`` and
``U_a = {x : A^a x ∈ N_L}``, ``R(x) = {a ∈ Z_L : x ∈ U_a}``.

The decomposition (what :func:`primary_components` computes)
------------------------------------------------------------
Factor the minimal polynomial ``μ_A = ∏_g g^{k_g}`` over Q into distinct monic
irreducibles (the same ``g`` as in ``χ_A``; ``ker g(A)^k`` is the same for every
``k >= k_g``, and the smaller exponent keeps ``g(A)^k`` cheap).  For a factor
``g`` with a root ``α`` let ``f_g`` be the minimal polynomial of ``α^L`` (the same
for every root: the roots of ``g`` are Galois conjugate, and so are their ``L``-th
powers); it is the squarefree part of ``charpoly(F_g^L)``, ``F_g`` the companion
matrix of ``g`` (whose eigenvalues are the roots of ``g``, each once).  Group the
factors by ``f_g`` and put ``E_f = ⊕_{g : f_g = f} ker g(A)^{k_g}``.

*Claim 1.*  The ``E_f`` are exactly the primary components ``ker f(A^L)^n`` of
``A^L`` over Q, ``Q^n = ⊕_f E_f``, and each ``E_f`` is ``A``-invariant.
Over C, ``ker g(A)^{k_g}`` is the sum of the generalized eigenspaces ``G_α`` of
``A`` at the roots ``α`` of ``g``, and the generalized eigenspace of ``A^L`` at
``ν`` is ``⊕_{α^L = ν} G_α`` (``A^L`` acts on ``G_α`` with the single eigenvalue
``α^L``).  So ``E_f ⊗ C = ⊕_{α : f(α^L) = 0} G_α = ⊕_{ν : f(ν) = 0} (gen.
eigenspace of A^L at ν) = ker f(A^L)^n ⊗ C``.  The primary decomposition of ``A``
gives the direct sum; a kernel of a polynomial in ``A`` is ``A``-invariant.  ∎

*Claim 2 (splitting).*  Every ``A^L``-invariant subspace ``W`` is
``⊕_f (W ∩ E_f)``: the projection ``π_f`` onto ``E_f`` along the other components
is a polynomial in ``A^L`` (Chinese remainder theorem on the coprime
``f(x)^n``), so ``w = Σ_f π_f w`` with ``π_f w ∈ W ∩ E_f``.  ``N_L`` is
``A^L``-invariant, and so is every ``U_a = A^{-a} N_L`` (``A^L`` commutes with
``A^{-a}``).  Hence for ``x = Σ_f x_f`` (``x_f ∈ E_f``): ``x ∈ U_a`` iff every
``x_f ∈ U_a``, that is ``R(x) = ∩_{f : x_f ≠ 0} R(x_f)``.  ∎

*Claim 3 (a certificate lives in one component).*  If ``x ≠ 0`` has ``R(x)``
non-empty with every cyclic gap ``<= ϖ + 1``, pick ``f`` with ``x_f ≠ 0``: by
Claim 2 ``R(x_f) ⊇ R(x)``, and a superset of such a residue set has the same
property.  So *the pair is not observable under ϖ iff some component is*, where
component ``f`` is the pair ``(C T_f, A_f)`` with ``T_f`` a basis of ``E_f``
(columns) and ``A T_f = T_f A_f``: for ``x = T_f y``, ``C A^k x = (C T_f) A_f^k y``,
so ``U_a ∩ E_f`` is ``T_f`` times the ``U_a`` of the restricted pair, and its
unobservable subspace of ``(C T_f, A_f^L)`` is ``T_f^{-1}(N_L ∩ E_f)``.  ∎

*Claim 4 (each component may use its own, smaller period).*  ``A_f`` is invertible
and its eigenvalues are some of those of ``A``, so its eigenvalue-ratio period
``L_f`` divides ``L`` (every order it takes the lcm of divides ``L``).  The
decision theorem of :mod:`verify.observability.decide` holds for any valid period, so the
component can be decided with ``L_f``; a residue set ``R_f ⊆ Z_{L_f}`` lifts to
``{a ∈ Z_L : a mod L_f ∈ R_f}`` with the same cyclic gaps and the same vector.
Moreover ``unobs(C_f, A_f^L) = unobs(C_f, A_f^{L_f})`` (Lemma below), so ``dim N_L = Σ_f dim unobs(C T_f, A_f^{L_f})``.

*Lemma (non-degenerate powers).*  If ``M`` is invertible and non-degenerate, then
``M ∈ Q[M^k]`` for every ``k >= 1``; hence ``M^k``-invariant subspaces are
``M``-invariant and ``unobs(C, M^k) = unobs(C, M)`` (each is the largest invariant
subspace inside ``ker C``).  Proof: the eigenvalues ``μ_i`` of ``M`` have distinct
``k``-th powers (``μ_i^k = μ_j^k`` makes ``μ_i/μ_j`` a root of unity), so the
generalized eigenspaces ``G_i`` of ``M`` are those of ``M^k``.  On ``G_i``,
``M = μ_i (I + N_i)`` with ``N_i`` nilpotent and ``M^k = μ_i^k (I + N_i')`` with
``N_i' = (I + N_i)^k - I`` nilpotent; ``I + N_i = (I + N_i')^{1/k}`` is a finite
binomial series, a polynomial in ``M^k|G_i``.  Hermite interpolation glues these
into one complex polynomial ``q`` with ``q(M^k) = M``; the linear system
"``q`` of degree ``< n`` with ``q(M^k) = M``" has rational coefficients and a
complex solution, hence a rational one.  ∎  (Applied with ``M = A_f^{L_f}``, which
is non-degenerate, and ``k = L / L_f``.)

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> from verify.exact.primary import primary_components
>>> A = exact_matrix([[0, 2, 0, 0, 0], [0, 0, 2, 0, 0], [2, 0, 0, 0, 0],
...                   [0, 0, 0, 0, 1], [0, 0, 0, 1, 0]])      # 2·(3-cycle) ⊕ (2-cycle), L = 6
>>> [(c.dim, c.period, str(c.factor)) for c in primary_components(A, 6)]
[(2, 2, 'x + (-1)'), (3, 3, 'x + (-64)')]

References
----------
``assump:diagonal`` (eigenvalue cycles), Section IV-B3; DESIGN wave-2 note
"Primary decomposition".
"""

from __future__ import annotations

from dataclasses import dataclass

import flint

from verify.runtime.budget import checkpoint
from verify.runtime.errors import DimensionError, InvalidArgument
from verify.exact.matrices import identity
from verify.exact.periods import eigenvalue_ratio_period, power_polynomial
from verify.exact.subspaces import Subspace, kernel

__all__ = [
    "PrimaryComponent",
    "primary_components",
    "power_minimal_polynomial",
    "restriction",
]


@dataclass(frozen=True)
class PrimaryComponent:
    """One primary component ``E_f`` of ``A^L`` and the restricted pair on it.

    Attributes
    ----------
    basis : flint.fmpq_mat
        ``n x k`` matrix ``T`` whose columns are the canonical (RREF) basis of ``E_f``.
    A : flint.fmpq_mat
        ``k x k`` restriction: ``A_full T = T A``.
    factor : flint.fmpq_poly
        The monic irreducible ``f`` with ``A^L|E_f`` having characteristic
        polynomial ``f^m``.
    factors_of_A : tuple of flint.fmpq_poly
        The irreducible factors ``g`` of ``χ_A`` (and ``μ_A``) grouped into this component.
    period : int
        Eigenvalue-ratio period ``L_f`` of the restriction (divides ``L``).
    """

    basis: flint.fmpq_mat
    A: flint.fmpq_mat
    factor: flint.fmpq_poly
    factors_of_A: tuple
    period: int

    @property
    def dim(self) -> int:
        """``k = dim E_f``."""
        return self.A.nrows()


def _monic(f: flint.fmpq_poly) -> flint.fmpq_poly:
    return f / f.leading_coefficient()


def power_minimal_polynomial(g: flint.fmpq_poly, L: int) -> flint.fmpq_poly:
    """Monic minimal polynomial of ``α^L`` for a root ``α`` of the irreducible ``g``.

    The squarefree part of ``∏ (y - α_i^L)`` (:func:`verify.exact.periods.power_polynomial`, which
    is ``charpoly(F^L)`` for the companion matrix ``F`` of ``g``): its roots are the ``α_i^L``,
    and it is a power of the minimal polynomial.

    Examples
    --------
    >>> power_minimal_polynomial(flint.fmpq_poly([1, 0, 1]), 2)     # ±i squared
    x + 1
    >>> power_minimal_polynomial(flint.fmpq_poly([-2, 0, 1]), 3)    # (±√2)^3 = ±2√2
    x^2 + (-8)
    """
    if L < 1:
        raise InvalidArgument(f"the power must be >= 1, got {L!r}")
    chi = power_polynomial(g, L)
    squarefree = chi / chi.gcd(chi.derivative())
    return _monic(squarefree)


def _poly_at(g: flint.fmpq_poly, A: flint.fmpq_mat) -> flint.fmpq_mat:
    """``g(A)`` by Horner's rule (over Q: reduced fractions stay smaller than a scaled integer form)."""
    coeffs = g.coeffs()
    n = A.nrows()
    G = identity(n) * coeffs[-1]
    for c in reversed(coeffs[:-1]):
        checkpoint()
        G = G * A + identity(n) * c
    return G


def _pivots(rows: flint.fmpq_mat) -> list[int]:
    pivots = []
    for i in range(rows.nrows()):
        j = 0
        while rows[i, j] == 0:
            j += 1
        pivots.append(j)
    return pivots


def restriction(A: flint.fmpq_mat, S: Subspace) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
    """``(T, A_S)`` for an ``A``-invariant subspace ``S``: ``T`` its canonical basis (columns), ``A T = T A_S``.

    The rows of ``T`` at the pivot positions of the RREF basis form the identity, so
    ``A_S = (A T)[pivots, :]`` solves ``A T = T A_S`` exactly (checked: a subspace
    that is not invariant raises :class:`DimensionError`).

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> T, B = restriction(exact_matrix([[1, 1], [0, 2]]), Subspace.span([[1, 0]]))
    >>> B
    [1]
    """
    T = S.basis_columns()
    k = S.dim
    if k == 0:
        return T, flint.fmpq_mat(0, 0)
    AT = A * T
    piv = _pivots(S.basis)
    A_S = flint.fmpq_mat(k, k, [AT[i, j] for i in piv for j in range(k)])
    if T * A_S != AT:
        raise DimensionError("restriction: the subspace is not invariant under the matrix")
    return T, A_S


def primary_components(A: flint.fmpq_mat, L: int) -> list[PrimaryComponent]:
    """The primary components of ``A^L`` over Q with the restrictions of ``A`` (Claims 1-4).

    Parameters
    ----------
    A : flint.fmpq_mat
        Invertible ``n x n`` rational matrix.
    L : int
        A valid period of ``A`` (e.g. :func:`verify.exact.periods.eigenvalue_ratio_period`).

    Returns
    -------
    list of PrimaryComponent
        Ordered by dimension (smallest first), then by the factor's coefficients; one
        component with ``basis = I`` when ``A^L`` is primary.  Each carries its own
        eigenvalue-ratio period.

    Raises
    ------
    InvalidArgument
        ``A`` is singular (the decision works on the invertible part) or ``L < 1``.
    """
    n = A.nrows()
    if isinstance(L, bool) or not isinstance(L, int) or L < 1:
        raise InvalidArgument(f"L must be a positive integer, got {L!r}")
    if n == 0:
        return []
    if A.det() == 0:
        raise InvalidArgument("primary_components needs an invertible A (restrict to Im A^n first)")
    _, factors = A.minpoly().factor()       # exponents: the smallest with the same kernels
    groups: dict[tuple, list[tuple[flint.fmpq_poly, int]]] = {}
    minimal: dict[tuple, flint.fmpq_poly] = {}
    for g, k in factors:
        checkpoint()
        g = _monic(g)
        f = power_minimal_polynomial(g, L)
        key = tuple(f.coeffs())
        groups.setdefault(key, []).append((g, k))
        minimal[key] = f
    if len(groups) == 1:
        (key, members), = groups.items()
        return [PrimaryComponent(identity(n), A, minimal[key], tuple(g for g, _ in members), L)]
    out = []
    for key, members in groups.items():
        space = Subspace.zero(n)
        for g, k in members:
            checkpoint()
            space = space + kernel(_poly_at(g, A) ** k)
        T, A_f = restriction(A, space)
        out.append(PrimaryComponent(T, A_f, minimal[key], tuple(g for g, _ in members),
                                    eigenvalue_ratio_period(A_f)))
    if sum(c.dim for c in out) != n:
        raise AssertionError("primary components do not add up to the whole space")
    out.sort(key=lambda c: (c.dim, [str(x) for x in c.factor.coeffs()]))
    return out

