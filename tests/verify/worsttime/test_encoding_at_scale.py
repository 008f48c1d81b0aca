"""The time-invariant encoding's fast start: the unobservable subspace from the modular Krylov
rows, and no power of an invertible ``A`` (:class:`verify.worsttime.explore_state.StateEncoding`)."""

from __future__ import annotations

from hypothesis import given, strategies as st

from verify.exact.matrices import exact_matrix
from verify.observability.primitives import unobservable_subspace
from verify.worsttime.explore_state import StateEncoding, _unobservable


@st.composite
def plants(draw):
    n = draw(st.integers(1, 5))
    p = draw(st.integers(0, 2))
    entries = st.integers(-2, 2)
    A = [[draw(entries) for _ in range(n)] for _ in range(n)]
    C = [[draw(entries) for _ in range(n)] for _ in range(max(p, 1))]
    if p == 0:
        C = [[0] * n]
    return exact_matrix(A), exact_matrix(C)


@given(plants())
def test_the_fast_unobservable_subspace_is_the_classical_one(plant):
    A, C = plant
    assert _unobservable(A, C) == unobservable_subspace(A, C)


def test_the_fast_path_at_the_modular_krylov_size():
    from verify.systems.examples import ring_consensus

    ring = ring_consensus(20, "1/3", (0, 10))       # symmetric: not observable from 0 and 10
    assert _unobservable(ring.A, ring.C) == unobservable_subspace(ring.A, ring.C)
    assert _unobservable(ring.A, ring.C).dim > 0
    enc = StateEncoding(ring.A, ring.C, "observability")
    assert enc.invertible and enc.m == 20 and enc.start.dim == 20 and enc.zdim == _unobservable(ring.A, ring.C).dim
