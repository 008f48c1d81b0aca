"""A certified lower bound on the worst-case time under at most ϖ consecutive losses.

Layer: ``verify.decision``, above :mod:`verify.observability.primitives`,
:mod:`verify.systems.inputs` and :mod:`verify.exact.matrices`; imports python-flint only.  Used by
:func:`verify.worsttime.explore.worst_case_time`, which computes the bound before it explores
and reports it when the exploration runs out of its budget.

When the exact worst-time search is out of reach (every essential pattern of a ring consensus
network leaves a different subspace), the first resolution times of the periodic patterns
``P(a, j) = 0^a 1 (0^j 1)^ω`` (``0 ≤ a, j ≤ ϖ``: the rotations of ``(0^j 1)^ω`` and the
pattern that spends its losses first) are each an exact lower bound: :func:`periodic_lower_bound`
returns the largest with the pattern attaining it.

*Claim (a lower bound).*  If an admissible prefix ``w`` of length ``T - 1`` is unresolved over Q,
the worst time is at least ``T``: ``w 1^ω`` is admissible and unresolved after ``T - 1`` steps.
Every ``P(a, j)`` is admissible (its runs of losses are ``a`` and ``j``).

*Where it resolves.*  The prefix of ``P(a, j)`` with ``m`` receptions has the rows
``C A^{a + (j+1) t}``, ``t < m``.  For invertible ``A`` their rank over Q is that of the Krylov rows
``C B^t``, ``B = A^{j+1}`` (right multiplication by ``A^a``), so the number ``m*`` of receptions
that resolve does not depend on ``a``; ``a = ϖ`` is then the latest, ``T = ϖ + (j+1)(m* - 1) + 1``
(reconstructability coincides with observability).  The Krylov dimension increases strictly until
it is constant, so ``m* ≤ n`` or the pattern never resolves.

*Exactly, fast.*  An integer matrix has rank modulo ``p`` at most its rank over Q, so ``m*``
modulo ``p`` is at least ``m*`` over Q.  It is found modulo a prime, then the prefix with
``m* - 1`` receptions is confirmed unresolved over Q: by the row count when
``(m* - 1) rank C < n`` (the generic case), else by one kernel vector over Q (pivots modulo
``p``, an exact nonsingular solve, checked by exact multiplication on every row), else by the
exact rank; if it fails ``m*`` is searched downwards over Q.  The row-count value comes first
(no modular search; the stage ``"lower bound"``), then the modular search and the confirmations,
together under a limit of their own if asked (``exact_seconds``: worst-time gives them a quarter
of the time left; on a ring of 1024 agents the modular search alone takes tens of seconds).
Patterns that resolve modulo
neither prime are left out (a maximum over fewer patterns is still a lower bound).  Singular
``A`` in reconstructability mode (resolution may come at a loss there): the exact recursion
``W_{k+1} = A (W_k ∩ ker C)`` or ``A W_k`` along each pattern.  The proofs, with the
measurements on rings: :doc:`/explanation/scale` (section "When the exact search runs out: a
certified lower bound").

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> A = exact_matrix([[2, 0, 0], [0, 3, 0], [0, 0, 5]]); C = exact_matrix([[1, 1, 1]])
>>> b = periodic_lower_bound(A, C, 2)
>>> b.lower_bound, b.pattern, b.pattern_text(), b.certified_by     # generic: n (ϖ + 1)
(9, '001001001', '(001)^3', 'row count')
>>> P = exact_matrix([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0]])
>>> b2 = periodic_lower_bound(P, exact_matrix([[1, 0, 0, 0], [0, 1, 0, 0]]), 0)
>>> b2.lower_bound, b2.pattern_text(), b2.certified_by     # 2 receptions: 4 rows of rank 3
(3, '(1)^3', 'kernel vector over Q')
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import flint

from verify.dos.parameters import check_varpi
from verify.exact.matrices import is_invertible, nullspace, rank
from verify.observability.primitives import validate_mode
from verify.runtime.budget import checkpoint, remaining, time_limit
from verify.runtime.errors import BudgetExhausted
from verify.systems.inputs import plant_pair

__all__ = ["PeriodicLowerBound", "periodic_lower_bound", "power_text", "BOUND_PRIMES"]

#: Primes of the modular search, tried in order for a pattern that does not resolve modulo one.
BOUND_PRIMES = (2**61 - 1, 2**62 - 57)


@dataclass(frozen=True)
class PeriodicLowerBound:
    """A certified lower bound on the worst-case time, with the pattern attaining it.

    Attributes
    ----------
    lower_bound : int
        ``T``: the prefix of ``pattern`` of length ``T - 1`` is unresolved over Q, so the
        worst-case time is at least ``T``.
    pattern : str
        The first ``T`` bits of ``0^lead 1 (cycle)^ω`` (1 = received); it resolves at ``T``,
        except when the exact confirmations ran out of ``exact_seconds`` and the row count's
        value was kept (``certified_by == "row count"``): then only its prefix of length
        ``T - 1`` is known unresolved (it may resolve later than ``T``).
    lead, cycle : int, str
        The pattern ``0^lead 1 (cycle)^ω`` with ``cycle = 0^j 1``.
    certified_by : {"row count", "kernel vector over Q", "rank over Q", "subspaces over Q"}
        How the prefix of length ``T - 1`` was shown unresolved.
    seconds : float

    See Also
    --------
    periodic_lower_bound : computes it.
    verify.worsttime.explore.worst_case_time : the exact value, when its search finishes.
    """

    lower_bound: int
    pattern: str
    lead: int
    cycle: str
    certified_by: str
    seconds: float

    def pattern_text(self) -> str:
        """``pattern`` written with a power (:func:`power_text`)."""
        return power_text(self.pattern)

    def to_dict(self) -> dict:
        """JSON-ready dict: ``lower_bound``, ``lower_bound_pattern``, ``certified_by``, ``seconds``."""
        return {"lower_bound": self.lower_bound, "lower_bound_pattern": self.pattern,
                "lower_bound_text": self.pattern_text(), "certified_by": self.certified_by,
                "seconds": round(self.seconds, 6)}


def power_text(pattern: str) -> str:
    """A pattern ``0^a 1 (0^j 1)^r w`` written with a power: ``(001)^86``, ``01(1)^2``.

    >>> power_text("001001001"), power_text("0111"), power_text("0101100"), power_text("")
    ('(001)^3', '01(1)^2', '(01)^2·100', '(empty)')
    """
    if not pattern:
        return "(empty)"
    head = pattern[:pattern.find("1") + 1] if "1" in pattern else pattern
    rest = pattern[len(head):]
    cycle = rest[:rest.find("1") + 1] if "1" in rest else ""
    count = 0
    while cycle and rest.startswith(cycle):
        rest, count = rest[len(cycle):], count + 1
    tail = "·" + rest if rest and count else rest
    if cycle and head == cycle:
        return f"({cycle})^{count + 1}" + tail
    return head + (f"({cycle})^{count}" if count > 1 else cycle * count) + tail


def periodic_lower_bound(A: Any, C: Any, varpi: int, mode: str = "observability", *,
                         exact_seconds: float | None = None) -> PeriodicLowerBound | None:
    """The largest first resolution time of the patterns ``0^a 1 (0^j 1)^ω``, ``a, j ≤ ϖ``,
    exact: a lower bound on the worst-case time under at most ``ϖ`` consecutive losses.

    Parameters
    ----------
    A, C : matrices
        The plant, read exactly (:func:`verify.exact.matrices.exact_matrix`).
    varpi : int
        At most ``ϖ`` consecutive losses.
    mode : {"observability", "reconstructability"}
    exact_seconds : float, optional
        A time limit of its own for the work beyond the row count (the modular search, kernel
        vectors, exact ranks); when it passes, the row count's value (or the larger value
        confirmed so far) is returned.
        None: no limit of its own (an enclosing :func:`~verify.runtime.budget.time_limit`
        still applies, and raises).

    Returns
    -------
    PeriodicLowerBound or None
        None when no such pattern resolves (then the worst time may be infinite: the decision
        tells).  Calls :func:`verify.runtime.budget.checkpoint` between flint calls.

    See Also
    --------
    verify.worsttime.explore.worst_case_time : the exact worst time (reports this bound when
        its budget runs out).
    verify.decision.decide.decide : whether the worst time is finite.

    References
    ----------
    ``assump:consecutiveDOS``; Section IV-B3 (the rank of ``O_σ(k)``); ``sec:Lyap_stability``
    (the zoom-out time that the worst time bounds).

    Examples
    --------
    >>> b = periodic_lower_bound([[2, 0], [0, 3]], [[1, 1]], 2)
    >>> b.lower_bound, b.pattern, b.to_dict()["lower_bound_text"]
    (6, '001001', '(001)^2')
    >>> periodic_lower_bound([[0, 1], [0, 0]], [[0, 1]], 1, "reconstructability").pattern   # singular
    '01'
    """
    t0 = time.monotonic()
    A, C = plant_pair(A, C)
    varpi = check_varpi(varpi)
    mode = validate_mode(mode)
    n = A.nrows()
    if n == 0:
        return PeriodicLowerBound(0, "", varpi, "1", "row count", time.monotonic() - t0)
    if is_invertible(A):
        found = _invertible(A, C, varpi, exact_seconds)
    elif mode == "observability":
        found = _by_ranks(A, C, varpi, exact_seconds)
    else:
        found = _by_subspaces(A, C, varpi)
    if found is None:
        return None
    T, lead, j, how = found
    return PeriodicLowerBound(T, _word(T, lead, j), lead, "0" * j + "1", how, time.monotonic() - t0)


def _word(T: int, lead: int, j: int) -> str:
    """The first ``T`` bits of ``0^lead 1 (0^j 1)^ω``."""
    return ("0" * lead + "1" + ("0" * j + "1") * ((T - lead - 1) // (j + 1) + 1))[:T]


# -- the rows C A^e, modulo p and over Z ----------------------------------------------------


class _Rows:
    """``C' Z^e`` for the integer numerators ``A = Z / D``, ``C = C' / d`` (rows scaled by nonzero
    numbers: the same ranks), modulo ``p`` and over Z, computed once for every pattern."""

    def __init__(self, A: flint.fmpq_mat, C: flint.fmpq_mat):
        self.Z, _ = A.numer_denom()
        self.Cz, _ = C.numer_denom()
        self.n, self.q = A.nrows(), C.nrows()
        self.mod: dict[int, tuple[list, flint.nmod_mat]] = {}
        self.exact: list[flint.fmpz_mat] = [self.Cz]
        self.rank_C = rank(C)
        self.reduce_rate = 0.0                 # seconds per stacked row of a reduction modulo p

    def modular(self, p: int, e: int) -> flint.nmod_mat:
        if p not in self.mod:
            self.mod[p] = ([flint.nmod_mat(self.Cz, p)], flint.nmod_mat(self.Z, p))
        rows, Zp = self.mod[p]
        while len(rows) <= e:
            checkpoint()
            rows.append(rows[-1] * Zp)
        return rows[e]

    def integer(self, e: int) -> flint.fmpz_mat:
        while len(self.exact) <= e:
            checkpoint()
            self.exact.append(self.exact[-1] * self.Z)
        return self.exact[e]

    def stack(self, exponents: list[int], p: int | None) -> Any:
        size = (len(exponents) * self.q, self.n)
        if p:
            return flint.nmod_mat(*size, [x for e in exponents for x in self.modular(p, e).entries()], p)
        return flint.fmpz_mat(*size, [x for e in exponents for x in self.integer(e).entries()])


def _exponents(a: int, j: int, m: int) -> list[int]:
    return [a + (j + 1) * t for t in range(m)]


def _first_full_rank(rows: _Rows, a: int, j: int, p: int) -> int | None:
    """The least number of receptions of ``P(a, j)`` whose rows have rank ``n`` modulo ``p``.

    The pivots of the reduced transpose are the first independent rows in order (the row rank
    profile), so the ``n``-th of them says how many receptions reach rank ``n``; the rows are
    doubled from the row-count bound up to ``n`` receptions (the Krylov space is constant by then).
    """
    n, q = rows.n, rows.q
    if rows.rank_C == 0:
        return None
    m = -(-n // rows.rank_C)                   # fewer receptions: fewer than n independent rows
    while True:
        checkpoint()
        _fits(rows, m * q)
        stacked = rows.stack(_exponents(a, j, m), p).transpose()
        t0 = time.monotonic()
        independent = _pivots(stacked)
        rows.reduce_rate = max(rows.reduce_rate, (time.monotonic() - t0) / (m * q))
        if len(independent) == n:
            return independent[-1] // q + 1
        if m >= n:
            return None
        m = min(n, 2 * m)


def _fits(rows: _Rows, columns: int) -> None:
    """Raise :class:`BudgetExhausted` before a reduction modulo ``p`` (one call that cannot be
    interrupted) that would outlast the active limit: its time is about proportional to the
    stacked rows (``n`` pivots at most), at the slowest rate measured so far on this plant."""
    left = remaining()
    if left is not None and rows.reduce_rate * columns > left:
        raise BudgetExhausted("a reduction modulo p would outlast the time limit",
                              {"stage": "lower bound: modular search"})


def _unresolved_over_q(rows: _Rows, a: int, j: int, m: int) -> str | None:
    """How the prefix with ``m`` receptions is shown unresolved over Q (None: it is resolved)."""
    n = rows.n
    if m * rows.rank_C < n:
        return "row count"
    K = rows.stack(_exponents(a, j, m), None)
    if _kernel_vector(K, BOUND_PRIMES[0]):
        return "kernel vector over Q"
    checkpoint()
    return "rank over Q" if K.rank() < n else None


def _pivots(M: flint.nmod_mat) -> list[int]:
    R, r = M.rref()
    out, c = [], 0
    for i in range(r):
        while R[i, c] == 0:
            c += 1
        out.append(c)
    return out


def _kernel_vector(K: flint.fmpz_mat, p: int) -> bool:
    """Whether a nonzero ``x`` over Q with ``K x = 0`` is found (and checked exactly).

    Rows ``I`` and columns ``J`` that are bases modulo ``p`` give a submatrix ``K[I, J]``
    nonsingular modulo ``p``, hence over Q; a column ``f`` outside ``J`` and the exact solution
    of ``K[I, J] y = -K[I, f]`` give ``x`` (``x_J = y``, ``x_f = 1``), kept only if ``K x = 0``.
    """
    n = K.ncols()
    checkpoint()
    Kp = flint.nmod_mat(K, p)
    cols = _pivots(Kp)
    if len(cols) >= n:
        return False
    checkpoint()
    rows_ = _pivots(Kp.transpose())
    free = next(c for c in range(n) if c not in set(cols))
    r = len(cols)
    x = [flint.fmpq(0)] * n
    x[free] = flint.fmpq(1)
    if r:
        M = flint.fmpz_mat(r, r, [K[i, c] for i in rows_ for c in cols])
        b = flint.fmpz_mat(r, 1, [-K[i, free] for i in rows_])
        checkpoint()
        y = M.solve(b)
        for k, c in enumerate(cols):
            x[c] = y[k, 0]
    den = math.lcm(*(int(v.q) for v in x))
    xz = flint.fmpz_mat(n, 1, [int(v.p) * (den // int(v.q)) for v in x])
    checkpoint()
    return (K * xz).is_zero()


def _invertible(A: flint.fmpq_mat, C: flint.fmpq_mat, varpi: int, exact_seconds) -> tuple | None:
    """Invertible ``A``: per ``j``, ``m*`` of the Krylov rows ``C B^t`` (``a = 0`` rows, the same
    rank over Q as for any ``a``), reported for ``a = ϖ``."""
    return _bound(_Rows(A, C), [(varpi, 0, j) for j in range(varpi + 1)], exact_seconds)


def _by_ranks(A: flint.fmpq_mat, C: flint.fmpq_mat, varpi: int, exact_seconds) -> tuple | None:
    """Singular ``A``, observability: every ``a`` (the rows ``C A^a B^t`` depend on it)."""
    return _bound(_Rows(A, C), [(a, a, j) for a in range(varpi + 1) for j in range(varpi + 1)],
                  exact_seconds)


def _value(lead: int, j: int, m: int) -> int:
    """The time of the ``m``-th reception of ``0^lead 1 (0^j 1)^ω``, plus 1."""
    return lead + (j + 1) * (m - 1) + 1


def _stage(name: str, best: tuple) -> None:
    checkpoint({"stage": name, "lower_bound": best[0], "lower_bound_pattern": _word(*best[:3])})


def _bound(rows: _Rows, patterns: list, exact_seconds: float | None) -> tuple | None:
    """The largest value confirmed over Q among the patterns ``(lead, a, j)`` (``T_Q ≤ T_p``: the
    first one confirmed at its modular value is the maximum), each stepped down over Q when its
    confirmation fails.

    First the largest value a pattern has by the row count alone (``⌈n / rank C⌉ - 1``
    receptions leave fewer than ``n`` rows: unresolved, whatever the modular search finds, so
    a lower bound even for a pattern that never resolves), relayed as the stage
    ``"lower bound"`` so that a process killed inside a long exact call still reports it.  Once
    the modular search has finished, only the patterns it saw resolve count (a maximum over
    the patterns that resolve).  Then the modular search (stage
    ``"lower bound: modular search"``) and the
    exact confirmations (``"lower bound: confirmation over Q"``), together under a limit of
    ``exact_seconds`` of their own: when it passes (and the enclosing limit has not), the row
    count's value and the candidates confirmed so far are what is returned.  None when the
    modular search finished and no pattern resolved modulo either prime.
    """
    if rows.rank_C == 0:
        return None
    count_m = -(-rows.n // rows.rank_C)
    best = None
    for lead, _, j in patterns:                        # certified by the row count
        if best is None or _value(lead, j, count_m) > best[0]:
            best = (_value(lead, j, count_m), lead, j, "row count")
    _stage("lower bound", best)
    candidates: list = []
    searched = False
    try:
        with time_limit(exact_seconds):
            _stage("lower bound: modular search", best)
            for lead, a, j in patterns:
                for p in BOUND_PRIMES:
                    m = _first_full_rank(rows, a, j, p)
                    if m is not None:
                        candidates.append((_value(lead, j, m), lead, a, j, m))
                        break
            searched = True
            if candidates:                             # the row count over those that resolve
                best = None
                for _, lead, _, j, _ in candidates:
                    if best is None or _value(lead, j, count_m) > best[0]:
                        best = (_value(lead, j, count_m), lead, j, "row count")
            _stage("lower bound: confirmation over Q", best)
            for T, lead, a, j, m in sorted(candidates, key=lambda c: -c[0]):
                if T <= best[0]:
                    break
                # m receptions resolve over Q (rank over Q >= rank mod p): the largest unresolved
                while m > count_m:
                    how = _unresolved_over_q(rows, a, j, m - 1)
                    if how is not None:
                        break
                    m -= 1
                else:
                    how = "row count"
                if _value(lead, j, m) > best[0]:
                    best = (_value(lead, j, m), lead, j, how)
    except BudgetExhausted as exc:
        left = remaining()
        if left is not None and left <= 0:             # the enclosing limit: not ours
            exc.stats.setdefault("lower_bound", best[0])       # still certified
            exc.stats.setdefault("lower_bound_pattern", _word(*best[:3]))
            raise
    if searched and not candidates:
        return None
    return best


def _by_subspaces(A: flint.fmpq_mat, C: flint.fmpq_mat, varpi: int) -> tuple | None:
    """Singular ``A``, reconstructability: ``W_k = A^k N_k`` along each pattern, exactly.

    Unresolved after ``a + 1 + (j + 1)(n + 1)`` steps, it never resolves (left out): ``N_k``
    is constant after ``n`` receptions (the Krylov argument), and ``A^k N = 0`` for some ``k``
    iff for ``k = n`` (``ker A^k`` is constant from ``n`` on).
    """
    n = A.nrows()
    best = None
    for a in range(varpi + 1):
        for j in range(varpi + 1):
            word = "0" * a + "1" + ("0" * j + "1") * (n + 1)
            W = flint.fmpq_mat(n, n, [int(i == k) for i in range(n) for k in range(n)])
            for k, bit in enumerate(word):
                checkpoint()
                if bit == "1":
                    W = W * nullspace(C * W) if W.ncols() else W
                W = _column_basis(A * W)
                if W.ncols() == 0:
                    if best is None or k + 1 > best[0]:
                        best = (k + 1, a, j, "subspaces over Q")
                    break
    return best


def _column_basis(M: flint.fmpq_mat) -> flint.fmpq_mat:
    """A basis of the column space of ``M`` (``n x rank``)."""
    n = M.nrows()
    if M.ncols() == 0:
        return M
    R, r = M.transpose().rref()
    return flint.fmpq_mat(n, r, [R[i, c] for c in range(n) for i in range(r)])
