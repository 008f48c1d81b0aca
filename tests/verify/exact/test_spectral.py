"""verify.exact.spectral: the exact classification of irreducible factors (Schur-Cohn, the
reversal, Chebyshev and Sturm for self-reciprocal ones) against root enclosures, and the
spectral subspaces against their definition."""

from __future__ import annotations

import flint
import pytest
from hypothesis import given, strategies as st

from verify.exact.spectral import MixedSpectrum, SpectralTest, classify_factor, spectral_subspaces
from verify.exact.subspaces import Subspace


def classify_by_enclosures(f: flint.fmpq_poly) -> str:
    """Stable / unstable / mixed from arb root enclosures at 1024 bits: a root whose modulus
    enclosure contains 1 counts as on the circle (|z| >= 1)."""
    old = flint.ctx.prec
    try:
        flint.ctx.prec = 1024
        inside = [bool(abs(z) < 1) for z, _ in f.complex_roots()]
    finally:
        flint.ctx.prec = old
    return "stable" if all(inside) else "unstable" if not any(inside) else "mixed"


coefficients = st.lists(st.integers(-4, 4), min_size=2, max_size=6).filter(lambda c: c[-1] != 0)


@given(coefficients, st.booleans(), st.sampled_from([1, 2, 3]))
def test_every_factor_is_classified_as_its_roots_say(c, palindromic, scale):
    if palindromic:                       # self-reciprocal: the Chebyshev route
        c = c + c[-2::-1]
    f = flint.fmpq_poly(c) * flint.fmpq(1, scale)
    for g, _ in f.factor()[1]:
        g = flint.fmpq_poly(g)
        assert classify_factor(g) == classify_by_enclosures(g), g


@given(st.lists(st.integers(-3, 3), min_size=4, max_size=4), st.sampled_from([1, 2, 3]))
def test_the_subspaces_are_the_kernels_of_the_stable_and_unstable_parts(entries, d):
    A = flint.fmpq_mat(2, 2, entries) * flint.fmpq(1, d)
    try:
        Xs, Xu = spectral_subspaces(A)
    except MixedSpectrum:
        kinds = {classify_by_enclosures(flint.fmpq_poly(g)) for g, _ in
                 flint.fmpq_poly(A.charpoly()).factor()[1]}
        assert "mixed" in kinds
        return
    assert Xs.dim + Xu.dim == 2 and (Xs & Xu).is_zero()
    assert Xs.image(A).dim <= Xs.dim and (Xs.image(A) + Xs).dim == Xs.dim       # invariant
    assert (Xu.image(A) + Xu).dim == Xu.dim
    if not Xs.is_zero():                  # A restricted to X_s: every eigenvalue inside
        from verify.exact.primary import restriction
        from verify.exact.schur import is_schur_matrix

        assert is_schur_matrix(restriction(A, Xs)[1])


def test_known_classes():
    assert classify_factor(flint.fmpq_poly([1, -1, -1, -1, 1])) == "mixed"       # Salem, degree 4
    assert classify_factor(flint.fmpq_poly([1, flint.fmpq(-6, 5), 1])) == "unstable"
    with pytest.raises(MixedSpectrum):
        spectral_subspaces(flint.fmpq_mat([[3, -1], [1, 0]]))


def meets_by_mpmath(M: flint.fmpq_mat, U: flint.fmpq_mat, unstable: bool) -> bool:
    """``U ∩ X ≠ {0}`` from 60-digit numerics: ``q(M) U`` rank-deficient, ``q`` from the roots of
    ``M`` in the region (mpmath's eigenvalues), the smallest singular value below
    ``1e-25`` (the plants are small integer matrices: nonzero values are far above that)."""
    import mpmath

    with mpmath.workdps(60):
        n = M.nrows()
        Mm = mpmath.matrix([[mpmath.mpf(int(M[i, j].p)) / int(M[i, j].q) for j in range(n)]
                            for i in range(n)])
        roots = mpmath.eig(Mm, left=False, right=False)
        Q = mpmath.eye(n)
        for z in roots:                 # a root on the circle may come out 1e-30 inside it
            if (abs(z) >= 1 - mpmath.mpf("1e-20")) == unstable:
                Q = (Mm - z * mpmath.eye(n)) * Q
        Um = mpmath.matrix([[mpmath.mpf(int(U[i, j].p)) / int(U[i, j].q) for j in range(U.ncols())]
                            for i in range(n)])
        s = mpmath.svd_c(Q * Um, compute_uv=False)
        return min(abs(x) for x in s) < mpmath.mpf("1e-25")


@given(st.integers(2, 3), st.data(), st.booleans())
def test_the_algebraic_zero_test_agrees_with_high_precision_numerics(n, data, unstable):
    entries = data.draw(st.lists(st.integers(-3, 3), min_size=n * n, max_size=n * n))
    M = flint.fmpq_mat(n, n, entries) * flint.fmpq(1, data.draw(st.sampled_from([1, 2])))
    k = data.draw(st.integers(1, n))
    cols = data.draw(st.lists(st.lists(st.integers(-2, 2), min_size=n, max_size=n), min_size=k, max_size=k))
    U = Subspace.span(cols)
    try:
        t = SpectralTest(M, unstable)
    except MixedSpectrum:
        return
    if U.is_zero():
        assert not t.meets(U)
        return
    assert t.meets(U) == meets_by_mpmath(M, U.basis_columns(), unstable), (M, U.basis_columns())


def test_the_mixed_route_meets_where_the_dimensions_force_it():
    # diag(block with roots (3 ± √5)/2, 1/2): X_u is one irrational line
    M = flint.fmpq_mat([[3, -1, 0], [1, 0, 0], [0, 0, flint.fmpq(1, 2)]])
    t = SpectralTest(M, unstable=True)
    assert t.X is None                                      # not rational: the algebraic route
    assert not t.meets(Subspace.span([[1, 0, 0], [0, 0, 1]]))
    assert t.meets(Subspace.span([[1, 0, 0], [0, 1, 0]]))    # contains the plane of the block
    s = SpectralTest(M, unstable=False)                     # X_s: the other root's line + e3
    assert s.meets(Subspace.span([[0, 0, 1]])) and not s.meets(Subspace.span([[1, 1, 0]]))
