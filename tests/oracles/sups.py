"""Naive oracles for the coder-design certificates (``model.design.certified_bounds``).

Layer: tests only.  Plain :class:`fractions.Fraction` arithmetic on lists of rows, from
the definitions: the induced maximum norm is the largest absolute row sum (Notation of
the paper), and the sup of ``eq:normcond_all`` is approximated by brute force over many
``l`` (a lower bound of the sup, never a proof).  No eigenvalues, no tail bounds.
"""

from __future__ import annotations

from fractions import Fraction

__all__ = ["frac_matrix", "mat_mul", "inf_norm_fractions", "brute_force_sup"]


def frac_matrix(M) -> list[list[Fraction]]:
    """Rows of Fractions from a flint ``fmpq_mat`` or nested lists of exact numbers."""
    if hasattr(M, "nrows"):
        return [[Fraction(int(M[i, j].p), int(M[i, j].q)) for j in range(M.ncols())]
                for i in range(M.nrows())]
    return [[Fraction(v) for v in row] for row in M]


def mat_mul(A, B):
    return [[sum((A[i][k] * B[k][j] for k in range(len(B))), Fraction(0)) for j in range(len(B[0]))]
            for i in range(len(A))]


def inf_norm_fractions(M) -> Fraction:
    """``max_i sum_j |m_ij|`` of a real rational matrix."""
    return max(sum((abs(v) for v in row), Fraction(0)) for row in M)


def brute_force_sup(R, X, Y, rho: Fraction, terms: int) -> Fraction:
    """``max_{l < terms} ||R X^l Y||_inf / rho^l`` exactly (real rational matrices)."""
    R, X, Y = frac_matrix(R), frac_matrix(X), frac_matrix(Y)
    best = Fraction(-1)
    Z = Y
    power = Fraction(1)
    for _ in range(terms):
        best = max(best, inf_norm_fractions(mat_mul(R, Z)) / power)
        Z = mat_mul(X, Z)
        power *= rho
    return best
