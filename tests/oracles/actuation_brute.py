"""Brute-force oracles for the actuation channel (reachability, controllability, detectability,
stabilizability) under at most ϖ consecutive losses.

Layer: tests only.  Imports flint and :func:`verify.exact.matrices.exact_matrix` (input
conversion) and :func:`verify.exact.matrices.nullspace`; nothing of :mod:`verify.decision`, :mod:`verify.worsttime`, :mod:`verify.certify`,
:mod:`verify.exact.subspaces` or :mod:`verify.exact.schur`.

* :func:`brute_worst_time` follows the definition literally: it runs the recursion
  ``S_{k+1} = A S_k + σ(k) Im B`` over every admissible prefix, layer by layer (two prefixes of
  the same length with the same ``S``, the same trailing run of losses have the same future;
  exact RREF keys), and returns the largest first time at which ``S_σ(k) = Q^n``
  (reachability) or ``Im A^k ⊆ S_σ(k)`` (controllability), or ``None`` when some admissible
  prefix of length ``horizon`` has still not reached (evidence, not proof, of *fails*).
* :func:`brute_worst_time_model` is the same recursion over the admissible prefixes of any DoS
  model with ``start`` and ``successors(state)`` (a finite automaton, the duration and
  frequency slack states): the layers are keyed by ``(S, model state)``.
* :func:`brute_unstable_duration_cycle` does the same over the periodic patterns admissible
  under the duration bound ``Φ_d(k) <= Π_d + ν_d k``, counted literally on the first two
  periods (each further period adds ``|cycle| (loss fraction - ν_d)``, checked ``<= 0``), the
  all-lost cycle ``0`` included (then every trajectory is hidden / no input arrives).
* :func:`brute_automaton_lasso` tries every lasso ``prefix · cycle^ω`` (lengths bounded) that
  is a run of a DoS automaton from its start (sets of states, read literally from the JSON
  transitions) and tests whether it hides a non-decaying trajectory: the states hidden on the
  prefix whose ``A^{|prefix|}``-image is hidden by the lifted cycle, closed under ``A``, with a
  root of modulus ``>= 1`` (arb enclosures).
* :func:`brute_unstable_cycle` tries every admissible periodic pattern from time 0 of period
  ``<= max_period`` (runs counted across the wrap) and tests the one-period lifted pair with
  root enclosures (arb): the hidden subspace of ``(C, A)`` under the pattern, or the left
  uncontrollable subspace of ``(A, B)``, with a root of modulus ``>= 1``.  A root whose modulus
  enclosure still contains 1 at 1024 bits is taken to lie on the circle (the test plants have
  integer and half-integer entries, whose roots of modulus 1 are roots of unity).

Examples
--------
>>> from oracles.actuation_brute import brute_worst_time, brute_unstable_cycle
>>> P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
>>> brute_worst_time(P4, [[1], [0], [0], [0]], 0, "reachability", 10)
4
>>> brute_worst_time(P4, [[1], [0], [0], [0]], 1, "reachability", 10) is None
True
>>> brute_worst_time([[0, 1], [0, 0]], [[0], [1]], 3, "controllability", 10)
2
>>> brute_unstable_cycle([[0, 1], [-1, 0]], [[1, 0]], 1, "detectability", 4)
'01'
>>> brute_unstable_duration_cycle([[0, 2], [2, 0]], [[1, 0]], 0, "1/2", "detectability", 4)
'10'
>>> brute_unstable_duration_cycle([[0, 2], [2, 0]], [[1, 0]], 9, "2/5", "detectability", 6) is None
True
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import flint

from verify.exact.matrices import exact_matrix, nullspace

__all__ = ["brute_worst_time", "brute_worst_time_model", "brute_unstable_cycle", "admissible_cycles",
           "schur_by_enclosure", "duration_admissible_cycles", "brute_unstable_duration_cycle",
           "lasso_hides_unstable", "brute_automaton_lasso", "lasso_never_stabilizes",
           "brute_stabilizability_lasso", "lasso_never_stabilizes_numerically"]


def _rref_key(M: flint.fmpq_mat) -> tuple:
    """Canonical key of the column space of ``M``."""
    if M.ncols() == 0:
        return ()
    R, r = M.transpose().rref()
    return tuple(R.entries()[: r * M.nrows()])


def _rank(M: flint.fmpq_mat) -> int:
    return 0 if M.ncols() == 0 or M.nrows() == 0 else M.rank()


def _hcat(X: flint.fmpq_mat, Y: flint.fmpq_mat) -> flint.fmpq_mat:
    n = max(X.nrows(), Y.nrows())
    cols = X.ncols() + Y.ncols()
    out = flint.fmpq_mat(n, cols)
    for i in range(X.nrows()):
        for j in range(X.ncols()):
            out[i, j] = X[i, j]
    for i in range(Y.nrows()):
        for j in range(Y.ncols()):
            out[i, X.ncols() + j] = Y[i, j]
    return out


def _basis(M: flint.fmpq_mat) -> flint.fmpq_mat:
    """Independent columns spanning the column space of ``M``."""
    n = M.nrows()
    if M.ncols() == 0:
        return flint.fmpq_mat(n, 0)
    R, r = M.transpose().rref()
    return flint.fmpq_mat(r, n, R.entries()[: r * n]).transpose()


def brute_worst_time(A, B, varpi: int, mode: str, horizon: int) -> int | None:
    """Largest first reaching time over admissible patterns, or None if unresolved at ``horizon``."""
    A = exact_matrix(A, name="A", square=True)
    B = exact_matrix(B, name="B", rows=A.nrows())
    n = A.nrows()
    targets = [_rank(A ** k) for k in range(n + 1)]
    powers = [A ** k for k in range(n + 1)]

    def reached(S: flint.fmpq_mat, k: int) -> bool:
        if mode == "reachability":
            return _rank(S) == n
        target = powers[min(k, n)]
        return _rank(_hcat(S, target)) == _rank(S) if targets[min(k, n)] else True

    layer = {((), 0): flint.fmpq_mat(n, 0)}
    worst = 0
    for k in range(horizon):
        nxt: dict = {}
        for (_, run), S in layer.items():
            AS = A * S if S.ncols() else S
            for bit in (0, 1):
                nrun = 0 if bit else run + 1
                if nrun > varpi:
                    continue
                T = _basis(_hcat(AS, B)) if bit else _basis(AS)
                if reached(T, k + 1):
                    worst = k + 1
                    continue
                nxt[(_rref_key(T), nrun)] = T
        layer = nxt
        if not layer:
            return worst
    return None


def brute_worst_time_model(A, B, model, mode: str, horizon: int) -> int | None:
    """:func:`brute_worst_time` over the admissible prefixes of ``model`` (``start``,
    ``successors(state) -> ((bit, next), ...)``): None if unresolved at ``horizon``.

    >>> from verify.dos.models import DosConstraints
    >>> brute_worst_time_model([[1, 0], [0, 0]], [[1], [1]], DosConstraints(varpi=1), "reachability", 12)
    4
    """
    A = exact_matrix(A, name="A", square=True)
    B = exact_matrix(B, name="B", rows=A.nrows())
    n = A.nrows()
    powers = [A ** k for k in range(n + 1)]

    def reached(S: flint.fmpq_mat, k: int) -> bool:
        if mode == "reachability":
            return _rank(S) == n
        target = powers[min(k, n)]
        return _rank(_hcat(S, target)) == _rank(S) if _rank(target) else True

    layer = {((), model.start): flint.fmpq_mat(n, 0)}
    worst = 0
    for k in range(horizon):
        nxt: dict = {}
        for (_, q), S in layer.items():
            AS = A * S if S.ncols() else S
            for bit, v in model.successors(q):
                T = _basis(_hcat(AS, B)) if bit else _basis(AS)
                if reached(T, k + 1):
                    worst = max(worst, k + 1)
                    continue
                nxt[(_rref_key(T), v)] = T
        layer = nxt
        if not layer:
            return worst
    return None


def admissible_cycles(varpi: int, max_period: int):
    """Every primitive-or-not word of length ``1..max_period`` with a 1 and cyclic runs <= ϖ."""
    for length in range(1, max_period + 1):
        for bits in itertools.product("01", repeat=length):
            w = "".join(bits)
            if "1" not in w:
                continue
            if "0" * (varpi + 1) in w + w:
                continue
            yield w


def schur_by_enclosure(p: flint.fmpq_poly) -> bool:
    """All roots of ``p`` of modulus < 1, by arb enclosures (see the module docstring)."""
    if p.degree() < 1:
        return True
    old = flint.ctx.prec
    try:
        for prec in (64, 256, 1024):
            flint.ctx.prec = prec
            undecided = False
            for root, _ in p.complex_roots():
                a = abs(root)
                if a < 1:
                    continue
                if a >= 1:
                    return False
                undecided = True
            if not undecided:
                return True
        return False
    finally:
        flint.ctx.prec = old


def _kernel_basis(M: flint.fmpq_mat) -> flint.fmpq_mat:
    n = M.ncols()
    if M.nrows() == 0:
        return flint.fmpq_mat([[1 if i == j else 0 for j in range(n)] for i in range(n)]) if n else M
    return nullspace(M)


def _restricted_charpoly(F: flint.fmpq_mat, V: flint.fmpq_mat) -> flint.fmpq_poly:
    """Characteristic polynomial of ``F`` on the invariant column space of ``V`` (least squares
    over Q: ``V^+ F V`` with ``V^+ = (V^T V)^{-1} V^T``, exact)."""
    Vt = V.transpose()
    M = (Vt * V).inv() * Vt * F * V
    return M.charpoly()


def _unstable_under(A: flint.fmpq_mat, M: flint.fmpq_mat, cycle: str, mode: str) -> bool:
    n, c = A.nrows(), len(cycle)
    F = A ** c
    if "1" not in cycle:                # nothing received: every state hidden, no input arrives
        return not schur_by_enclosure(F.charpoly())
    if mode == "detectability":
        rows = [M * A ** o for o in range(c) if cycle[o] == "1"]
        H = rows[0]
        for r in rows[1:]:
            H = _hcat(H.transpose(), r.transpose()).transpose()
        blocks, cur = [], H
        for _ in range(n):
            blocks.append(cur)
            cur = cur * F
        O = blocks[0]
        for b in blocks[1:]:
            O = _hcat(O.transpose(), b.transpose()).transpose()
        V = _kernel_basis(O)
        G = F
    else:
        cols = [A ** (c - 1 - o) * M for o in range(c) if cycle[o] == "1"]
        Gm = cols[0]
        for x in cols[1:]:
            Gm = _hcat(Gm, x)
        blocks, cur = [], Gm.transpose()
        Ft = F.transpose()
        for _ in range(n):
            blocks.append(cur)
            cur = cur * Ft
        O = blocks[0]
        for b in blocks[1:]:
            O = _hcat(O.transpose(), b.transpose()).transpose()
        V = _kernel_basis(O)
        G = Ft
    if V.ncols() == 0:
        return False
    return not schur_by_enclosure(_restricted_charpoly(G, V))


def brute_unstable_cycle(A, M, varpi: int, mode: str, max_period: int) -> str | None:
    """The first admissible cycle (from time 0) that defeats detectability / stabilizability, or None."""
    A = exact_matrix(A, name="A", square=True)
    if mode == "detectability":
        M = exact_matrix(M, name="C", cols=A.nrows())
    else:
        M = exact_matrix(M, name="B", rows=A.nrows())
    for cycle in admissible_cycles(varpi, max_period):
        if _unstable_under(A, M, cycle, mode):
            return cycle
    return None


def duration_admissible_cycles(Pi_d, nu_d, max_period: int, frequency=None):
    """Every word ``w`` of length ``1..max_period`` with ``w^ω`` admissible under the duration
    bound (and the frequency bound ``(Π_f, ν_f)`` when given: DoS intervals counted literally)."""
    Pi, nu = Fraction(Pi_d), Fraction(nu_d)
    for length in range(1, max_period + 1):
        for bits in itertools.product("01", repeat=length):
            w = "".join(bits)
            if Fraction(w.count("0"), length) > nu:
                continue
            if frequency is not None:
                starts = sum(1 for t in range(length) if w[t] == "0" and w[t - 1] == "1")
                if Fraction(starts, length) > Fraction(frequency[1]):
                    continue
            lost, bursts, ok = 0, 0, True
            word = w + w + w[:1]
            for k, bit in enumerate(word, start=1):
                lost += bit == "0"
                bursts += bit == "0" and (k == 1 or word[k - 2] == "1")
                if lost > Pi + nu * k or (frequency is not None and
                                          bursts > Fraction(frequency[0]) + Fraction(frequency[1]) * k):
                    ok = False
                    break
            if ok:
                yield w


def brute_unstable_duration_cycle(A, M, Pi_d, nu_d, mode: str, max_period: int,
                                  frequency=None) -> str | None:
    """The first duration-admissible cycle (from time 0) defeating detectability / stabilizability."""
    A = exact_matrix(A, name="A", square=True)
    if mode == "detectability":
        M = exact_matrix(M, name="C", cols=A.nrows())
    else:
        M = exact_matrix(M, name="B", rows=A.nrows())
    for cycle in duration_admissible_cycles(Pi_d, nu_d, max_period, frequency):
        if _unstable_under(A, M, cycle, mode):
            return cycle
    return None


def _is_run(transitions, start, prefix: str, cycle: str) -> bool:
    """``prefix · cycle^ω`` is an infinite run from ``start`` (nondeterminism allowed)."""
    def read(states, word):
        for ch in word:
            states = {v for (u, b, v) in transitions if u in states and b == int(ch)}
        return states

    after = read({start}, prefix)
    nodes = {u for (u, _, _) in transitions} | {v for (_, _, v) in transitions}
    rel = {u: read({u}, cycle) for u in nodes}
    live = set(nodes)
    while True:
        keep = {u for u in live if rel[u] & live}
        if keep == live:
            return bool(after & live)
        live = keep


def lasso_hides_unstable(A, C, prefix: str, cycle: str) -> bool:
    """Some trajectory hidden by ``prefix · cycle^ω`` does not decay (from the definition)."""
    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C", cols=A.nrows())
    n, p, c = A.nrows(), len(prefix), len(cycle)
    rows = [C * A ** t for t in range(p) if prefix[t] == "1"]
    F = A ** c
    for o in range(c):
        if cycle[o] == "1":
            R = C * A ** (p + o)
            for _ in range(n):
                rows.append(R)
                R = R * F
    O = None
    for r in rows:
        O = r if O is None else _hcat(O.transpose(), r.transpose()).transpose()
    W = _kernel_basis(O) if O is not None else _kernel_basis(flint.fmpq_mat(0, n))
    if W.ncols() == 0:
        return False
    K = W                                   # close under A: span{A^i W}
    for _ in range(n):
        K = _basis(_hcat(K, A * K))
    return not schur_by_enclosure(_restricted_charpoly(A, K))


def brute_automaton_lasso(A, C, automaton: dict, max_prefix: int, max_cycle: int):
    """The first lasso (by lengths) of the automaton that hides a non-decaying trajectory, or None."""
    transitions = [(u, int(b), v) for u, b, v in automaton["transitions"]]
    for p in range(max_prefix + 1):
        for c in range(1, max_cycle + 1):
            for pre in itertools.product("01", repeat=p):
                for cyc in itertools.product("01", repeat=c):
                    prefix, cycle = "".join(pre), "".join(cyc)
                    if _is_run(transitions, automaton["start"], prefix, cycle) and \
                            lasso_hides_unstable(A, C, prefix, cycle):
                        return prefix, cycle
    return None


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
