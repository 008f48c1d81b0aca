"""Subspace algebra laws (Hypothesis) and the canonical, hashable basis."""

import pytest
from hypothesis import given, strategies as st

from verify.runtime.errors import DimensionError
from verify.exact.matrices import exact_matrix, identity, matrix_to_sympy
from verify.exact.subspaces import Subspace, image, kernel

N = 4
entries = st.integers(-3, 3)


@st.composite
def subspaces(draw, n=N):
    k = draw(st.integers(0, n + 1))
    vectors = draw(st.lists(st.lists(entries, min_size=n, max_size=n), min_size=k, max_size=k))
    return Subspace.span(vectors, n=n)


@st.composite
def square_matrices(draw, n=N):
    return exact_matrix(draw(st.lists(st.lists(entries, min_size=n, max_size=n), min_size=n, max_size=n)))


@given(subspaces(), subspaces())
def test_dimension_formula(U, V):
    assert (U + V).dim + (U & V).dim == U.dim + V.dim


@given(subspaces(), subspaces())
def test_lattice_laws(U, V):
    S, I = U + V, U & V
    assert U <= S and V <= S
    assert I <= U and I <= V
    assert (U <= V) == (U & V == U) == (U + V == V)
    assert U + V == V + U and U & V == V & U


@given(subspaces(), subspaces(), subspaces())
def test_modular_law(U, V, W):
    # U <= W  implies  U + (V & W) == (U + V) & W
    if U <= W:
        assert U + (V & W) == (U + V) & W


@given(subspaces())
def test_canonical_basis_is_unique(U):
    # the same subspace spanned by another basis gets the same key and hash
    B = U.basis
    if U.dim >= 2:
        rows = [[B[0, j] + B[1, j] for j in range(N)], [B[1, j] for j in range(N)]]
        rows += [[B[i, j] for j in range(N)] for i in range(2, U.dim)]
        other = Subspace.span(rows, n=N)
    else:
        other = Subspace.span([[2 * B[i, j] for j in range(N)] for i in range(U.dim)], n=N)
    assert other == U and hash(other) == hash(U)
    assert {U: 1}[other] == 1


@given(subspaces(), square_matrices())
def test_image_and_preimage(U, M):
    img = U.image(M)
    assert img.dim <= U.dim
    pre = img.preimage(M)
    assert U <= pre
    assert pre.image(M) <= img
    # preimage of U contains the kernel of M
    assert kernel(M) <= U.preimage(M)


@given(square_matrices())
def test_kernel_image_against_sympy(M):
    S = matrix_to_sympy(M)
    assert kernel(M).dim == len(S.nullspace())
    assert image(M).dim == S.rank()
    assert kernel(M).dim + image(M).dim == N


@given(subspaces())
def test_equations_describe_the_subspace(U):
    E = U.equations()
    assert E.nrows() == N - U.dim
    assert kernel(E) == U if E.nrows() else U.is_full()


def test_contains_vector_and_errors():
    U = Subspace.span([[1, 1, 0]])
    assert U.contains_vector([2, 2, 0]) and not U.contains_vector([1, 0, 0])
    assert Subspace.full(3).contains_vector([5, 6, 7])
    with pytest.raises(DimensionError):
        U + Subspace.zero(2)
    with pytest.raises(DimensionError):
        U.image(identity(2))
    assert Subspace.zero(3).is_zero() and Subspace.full(3).is_full()
    assert "dim=1" in repr(U)
