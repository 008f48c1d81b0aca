"""verify.exact.spectral: the exact classification of irreducible factors (Schur-Cohn, the
reversal, Chebyshev and Sturm for self-reciprocal ones) against root enclosures, and the
spectral subspaces against their definition."""

from __future__ import annotations

import flint
import pytest
from hypothesis import given, strategies as st

from verify.exact.spectral import MixedSpectrum, classify_factor, spectral_subspaces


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
