"""Small plant builders shared by the tests and benchmarks (plain integer lists)."""

import flint

__all__ = ["block_diag", "unimodular"]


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
