"""Small plant builders shared by the tests and benchmarks (plain integer lists, a strategy)."""

import flint
from hypothesis import strategies as st

__all__ = ["block_diag", "unimodular", "small_plants", "actuated_plants", "singular_actuated_plants"]


def block_diag(*blocks):
    """Block-diagonal matrix (list of rows) from square blocks given as lists of rows."""
    n = sum(len(b) for b in blocks)
    M = [[0] * n for _ in range(n)]
    at = 0
    for b in blocks:
        for i, row in enumerate(b):
            for j, v in enumerate(row):
                M[at + i][at + j] = v
        at += len(b)
    return M


def unimodular(n, ops):
    """Product of elementary integer matrices ``I + k e_i e_j^T`` (det 1, integer inverse).

    ``ops`` is a sequence of ``(i, j, k)``; indices are taken mod ``n`` and ``i = j`` is skipped.
    """
    U = flint.fmpq_mat(n, n)
    for i in range(n):
        U[i, i] = 1
    for i, j, k in ops:
        if i % n != j % n:
            E = flint.fmpq_mat(n, n)
            for t in range(n):
                E[t, t] = 1
            E[i % n, j % n] = k
            U = U * E
    return U


def _blocks(draw, n):
    blocks, room = [], n
    while room > 0:
        lam = draw(st.sampled_from([1, -1, 2, -2, 3]))
        kinds = ["scalar", "random", "zero"] + (["rot90", "perm", "pm", "nilpotent"] if room >= 2 else [])
        kind = draw(st.sampled_from(kinds))
        if kind == "scalar":
            b = [[lam]]
        elif kind == "zero":
            b = [[0]]
        elif kind == "random":
            k = draw(st.integers(1, min(room, 2)))
            b = [[draw(st.integers(-2, 2)) for _ in range(k)] for _ in range(k)]
        elif kind == "rot90":
            b = [[0, -lam], [lam, 0]]
        elif kind == "perm":
            k = draw(st.integers(2, room))
            b = [[lam if j == (i + 1) % k else 0 for j in range(k)] for i in range(k)]
        elif kind == "pm":
            b = [[lam, 0], [0, -lam]]
        else:
            b = [[0, 1], [0, 0]]
        blocks.append(b)
        room -= len(b)
    return blocks


@st.composite
def small_plants(draw):
    """(A, C): block-diagonal eigenvalue cycles conjugated by a unimodular integer matrix."""
    n = draw(st.integers(1, 4))
    A = flint.fmpq_mat(block_diag(*_blocks(draw, n)))
    U = flint.fmpq_mat(block_diag(*[[[1]]] * n))
    for _ in range(draw(st.integers(0, 3))):
        if n < 2:
            break
        i, j = draw(st.permutations(range(n)))[:2]
        E = flint.fmpq_mat(block_diag(*[[[1]]] * n))
        E[i, j] = draw(st.sampled_from([-1, 1]))
        U = U * E
    A = U * A * U.inv()
    p = draw(st.integers(1, 2))
    C = flint.fmpq_mat([[draw(st.integers(-1, 1)) for _ in range(n)] for _ in range(p)])
    return A, C


@st.composite
def actuated_plants(draw):
    """(A, B): the small plants' A (singular ones included), halved half of the time (stable
    and unit-circle eigenvalues), and an integer B with one or two columns."""
    A, _ = draw(small_plants())
    if draw(st.booleans()):
        A = A * flint.fmpq(1, 2)
    n = A.nrows()
    m = draw(st.integers(1, 2))
    B = flint.fmpq_mat([[draw(st.integers(-1, 1)) for _ in range(m)] for _ in range(n)])
    return A, B


@st.composite
def singular_actuated_plants(draw, max_n: int = 4):
    """(A, B), n <= max_n, A singular: entries in {-1, 0, 1} (singular ones kept), or a
    nilpotent A (strictly upper triangular, rows and columns permuted alike); B with one or
    two columns in {-1, 0, 1}."""
    from hypothesis import assume

    n = draw(st.integers(1, max_n))
    if draw(st.booleans()):
        rows = [[draw(st.integers(0, 1)) if j > i else 0 for j in range(n)] for i in range(n)]
        perm = draw(st.permutations(range(n)))
        A = flint.fmpq_mat([[rows[perm[i]][perm[j]] for j in range(n)] for i in range(n)])
    else:
        A = flint.fmpq_mat([[draw(st.integers(-1, 1)) for _ in range(n)] for _ in range(n)])
        assume(A.det() == 0)
    k = draw(st.integers(1, 2))
    B = flint.fmpq_mat([[draw(st.integers(-1, 1)) for _ in range(k)] for _ in range(n)])
    return A, B
