"""Brute-force oracles for stabilizability under loss patterns (the actuation channel).

Layer: tests only; the helpers of :mod:`oracles.actuation_brute` (exact ranks and bases, runs
of an automaton, Schur tests by enclosures), nothing of :mod:`verify.actuation`.

* :func:`lasso_never_stabilizes` runs the recursion ``S_{k+1} = A S_k + σ(k) Im B`` along
  ``prefix · cycle^ω`` and tests whether ``S_σ(k) + X_s`` ever spans ``Q^n`` (``X_s`` rational:
  the kernel of the product of the Schur factors of the characteristic polynomial).
* :func:`brute_stabilizability_lasso` tries every lasso of an automaton, by lengths.
* :func:`lasso_never_stabilizes_numerically` is the same test at 60 digits for plants whose
  stable subspace is not rational.
"""

from __future__ import annotations

import itertools

import flint

from oracles.actuation_brute import (_basis, _hcat, _is_run, _kernel_basis, _rank,
                                     schur_by_enclosure)
from verify.exact.matrices import exact_matrix

__all__ = ["lasso_never_stabilizes", "brute_stabilizability_lasso",
           "lasso_never_stabilizes_numerically"]


def _stable_subspace(A: flint.fmpq_mat) -> flint.fmpq_mat:
    """Columns spanning ``ker Π f(A)^e`` over the irreducible factors ``f`` of the characteristic
    polynomial whose roots all lie inside the circle (by enclosures): ``X_s`` when no factor has
    roots on both sides of the circle."""
    n = A.nrows()
    P = flint.fmpq_mat(n, n, [1 if i == j else 0 for i in range(n) for j in range(n)])
    _, factors = flint.fmpq_poly(A.charpoly()).factor()
    for f, e in factors:
        if schur_by_enclosure(flint.fmpq_poly(f)):
            for _ in range(e):
                V = flint.fmpq_mat(n, n)
                for c in reversed(flint.fmpq_poly(f).coeffs()):     # Horner: f(A)
                    V = V * A
                    for i in range(n):
                        V[i, i] += c
                P = P * V
    return _kernel_basis(P)


def lasso_never_stabilizes(A, B, prefix: str, cycle: str) -> bool:
    """Under ``prefix · cycle^ω`` the reachable set ``S_σ(k)`` (the recursion ``S_{k+1} = A S_k +
    σ(k) Im B``) never spans ``Q^n`` together with the stable subspace, checked up to
    ``k = p + n c + n`` (from there the invertible part's reachable span is saturated)."""
    A = exact_matrix(A, name="A", square=True)
    B = exact_matrix(B, name="B", rows=A.nrows())
    n = A.nrows()
    Xs = _stable_subspace(A)
    S = flint.fmpq_mat(n, 0)
    p, c = len(prefix), len(cycle)
    for k in range(p + n * c + n + 1):
        if _rank(_hcat(S, Xs)) == n:
            return False
        S = A * S
        if (prefix[k] if k < p else cycle[(k - p) % c]) == "1":
            S = _hcat(S, B)
        S = _basis(S)
    return _rank(_hcat(S, Xs)) < n


def brute_stabilizability_lasso(A, B, automaton: dict, max_prefix: int, max_cycle: int):
    """The first lasso (by lengths) of the automaton under which ``(A, B)`` is never
    stabilized, or None."""
    transitions = [(u, int(b), v) for u, b, v in automaton["transitions"]]
    for p in range(max_prefix + 1):
        for c in range(1, max_cycle + 1):
            for pre in itertools.product("01", repeat=p):
                for cyc in itertools.product("01", repeat=c):
                    prefix, cycle = "".join(pre), "".join(cyc)
                    if _is_run(transitions, automaton["start"], prefix, cycle) and \
                            lasso_never_stabilizes(A, B, prefix, cycle):
                        return prefix, cycle
    return None


def lasso_never_stabilizes_numerically(A, B, prefix: str, cycle: str) -> bool:
    """:func:`lasso_never_stabilizes` for plants whose stable subspace is not rational: the
    reachable set spans the space with ``X_s`` iff ``q_s(A) S`` has rank ``dim X_u`` (``q_s``
    the monic factor of the characteristic polynomial with the roots inside the circle, whose
    image is ``X_u`` and kernel ``X_s``), by 60-digit numerics (singular values below ``1e-25``
    count as zero; a root within ``1e-20`` of the circle counts as on it)."""
    import mpmath

    A = exact_matrix(A, name="A", square=True)
    B = exact_matrix(B, name="B", rows=A.nrows())
    n, p, c = A.nrows(), len(prefix), len(cycle)
    with mpmath.workdps(60):
        def mp(M):
            return mpmath.matrix([[mpmath.mpf(int(M[i, j].p)) / int(M[i, j].q) for j in range(M.ncols())]
                                  for i in range(M.nrows())])

        Am, Bm = mp(A), mp(B)
        roots = mpmath.eig(Am, left=False, right=False)
        Q, unstable = mpmath.eye(n), 0
        for z in roots:
            if abs(z) < 1 - mpmath.mpf("1e-20"):
                Q = (Am - z * mpmath.eye(n)) * Q
            else:
                unstable += 1
        S = None
        for k in range(p + n * c + n + 1):
            if unstable == 0:
                return False
            if S is not None:
                sv = mpmath.svd_c(Q * S, compute_uv=False)
                if sum(1 for x in sv if abs(x) > mpmath.mpf("1e-25")) == unstable:
                    return False
                S = Am * S
            if (prefix[k] if k < p else cycle[(k - p) % c]) == "1":
                S = Bm if S is None else _mp_hcat(S, Bm)
        return True


def _mp_hcat(X, Y):
    import mpmath

    out = mpmath.matrix(X.rows, X.cols + Y.cols)
    for i in range(X.rows):
        for j in range(X.cols):
            out[i, j] = X[i, j]
        for j in range(Y.cols):
            out[i, X.cols + j] = Y[i, j]
    return out
