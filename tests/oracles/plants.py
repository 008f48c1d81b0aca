"""Small plant builders shared by the tests and benchmarks (plain integer lists)."""

__all__ = ["block_diag"]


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
