"""The decision under at most ϖ consecutive losses at scale: fast exact paths.

:class:`ScaleSearch` finds a residue set ``R ∋ 0`` of ``Z_L`` with every cyclic gap
``<= ϖ + 1`` and ``V_R = ∩_{a ∈ R} U_a ≠ {0}`` (the certificate of the theorem of
:mod:`verify.decision.decide`), or returns ``None``, which is a proof that there is none.
It decides in three stages, each proved on the page: (1) *progression certificates*
``R = dZ_L`` for the divisibility-maximal divisors ``d <= ϖ + 1`` of ``L`` (one Krylov
computation each; complete for ``ϖ = 0`` and ``ϖ >= L - 1``); (2) the *primary
components* of ``A^L`` (:mod:`verify.exact.primary`: a certificate lives in one); (3) the
*gap search* over residue sets on one component, largest gap first, with free moves and a
memo of failed intersections (rotation, closing, free moves and memo are each sound and
complete), run modulo a prime (full rank mod ``p`` implies full rank over Q, so "none" is a
proof; a found set is confirmed by one exact kernel, the search over Q the fallback).  The
memoised search it replaced is the oracle ``tests/oracles/memo_search.py``.

Layer: ``verify`` decision procedure, below :mod:`verify.decision.decide` (which builds its
:class:`~verify.decision.decide.Decision` and :class:`~verify.decision.decide.Certificate` from a
:class:`ResidueSet`), above :mod:`verify.exact.primary`, :mod:`verify.exact.subspaces`,
:mod:`verify.observability.primitives` (flint only: ``dosbench decide`` stays free of heavy imports).

The proofs, and why minimal flats and plant automorphisms are not used:
:doc:`/explanation/scale` (section "The decision under at most ϖ consecutive losses at scale:
fast exact paths").

Examples
--------
>>> from verify.decision.scale import ScaleSearch
>>> P = [[1 if j == (i + 1) % 6 else 0 for j in range(6)] for i in range(6)]   # ex:cycle, n = 6
>>> found = ScaleSearch(P, [[1, 0, 0, 0, 0, 0]], 6).find(1)
>>> found.residues, found.method                      # 2Z_6 hides x0: a progression certificate
((0, 2, 4), 'progression d = 2')
>>> found.cycle()
'10'

References
----------
``assump:consecutiveDOS``, Section IV-B3 (``O_σ(k)``), ``ex:cycle``; the theorem on
:doc:`/explanation/decision` (sections "Theory implemented here" and "Primary decomposition of
A^L over Q"), the stages on :doc:`/explanation/scale`.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import random
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable, Iterator

import flint

from verify.runtime.budget import checkpoint, time_limit
from verify.dos.parameters import check_varpi
from verify.runtime.errors import BudgetExhausted, InvalidArgument
from verify.exact.matrices import exact_matrix, identity, is_invertible, nullspace
from verify.exact.numbers import primitive_integers
from verify.exact.matrices import check_pair
from verify.exact.primary import PrimaryComponent, primary_components
from verify.exact.subspaces import Subspace

__all__ = [
    "PRIMES",
    "ResidueSet",
    "ScaleSearch",
    "observed_rows",
    "reused_krylov_rows",
    "progression_divisors",
    "gap_search",
    "ModularArrangement",
    "RationalArrangement",
    "SearchCounter",
]

#: Primes (the three largest below 2^62) for the modular search; tried in order.
PRIMES = (2**62 - 57, 2**62 - 87, 2**62 - 117)
#: Smallest dimension at which :func:`observed_rows` first tries the full-rank test modulo p.
_MODULAR_KRYLOV_FROM = 16


@dataclass(frozen=True)
class ResidueSet:
    """A certificate of *not observable* in residue form (the contract of the search).

    Attributes
    ----------
    residues : tuple of int
        ``R ⊆ Z_period``, sorted, ``0 ∈ R``, every cyclic gap ``<= ϖ + 1``.
    period : int
        The period ``L`` the residues live in.
    cycle_length : int
        ``R`` is periodic with this period (it divides ``period``): ``d`` for a
        progression, the component's ``L_f`` for a component search.
    x : tuple of Fraction
        A nonzero integer vector with ``A^a x ∈ N_L`` for every ``a ∈ R``.
    method : str
        ``"progression d = ..."`` or ``"search in component i/m ..."``.
    """

    residues: tuple[int, ...]
    period: int
    cycle_length: int
    x: tuple[Fraction, ...]
    method: str

    def cycle(self) -> str:
        """The received/lost cycle over ``Z_cycle_length`` (``1`` = received)."""
        inside = {a % self.cycle_length for a in self.residues}
        return "".join("1" if a in inside else "0" for a in range(self.cycle_length))


# -- exact helpers --------------------------------------------------------------------

#: The pairs ``(C, M)`` whose Krylov rows :func:`observed_rows` has computed inside the active
#: :func:`reused_krylov_rows` scope, with the rows; None: no scope, nothing kept.
_krylov_memo: contextvars.ContextVar[list | None] = contextvars.ContextVar("dosbench_krylov_rows",
                                                                           default=None)
#: Pairs kept by one scope (the oldest is dropped first): a command asks for a handful.
_KRYLOV_MEMO_SIZE = 4


@contextlib.contextmanager
def reused_krylov_rows() -> Iterator[None]:
    """Inside the block, :func:`observed_rows` computes the rows of each exact pair once.

    One command may ask for the same Krylov rows twice: ``dosbench worst-time`` builds its
    state encoding from the unobservable subspace of ``(C, A)`` and then consults the
    decision, whose progression ``d = 1`` is the same subspace (the 1024-agent ring: two
    computations of about a second each).  The pairs are compared by exact equality of the
    matrices (copies are kept, so a caller that later changes its matrix cannot alter an
    answer); at most four of them are kept (the oldest is dropped first), and all are dropped
    when the outermost block ends, so nothing large outlives the command.  Nested blocks share the
    outer one's memo.  Outside any block :func:`observed_rows` keeps nothing.

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> C, M = exact_matrix([[1, 1]]), exact_matrix([[2, 0], [0, 3]])
    >>> with reused_krylov_rows():
    ...     first = observed_rows(C, M)
    ...     again = observed_rows(exact_matrix([[1, 1]]), exact_matrix([[2, 0], [0, 3]]))
    >>> first == again, first is again          # equal rows, each caller its own copy
    (True, False)
    """
    if _krylov_memo.get() is not None:
        yield
        return
    token = _krylov_memo.set([])
    try:
        yield
    finally:
        _krylov_memo.reset(token)


def observed_rows(C: flint.fmpq_mat, M: flint.fmpq_mat) -> flint.fmpz_mat:
    """Integer rows spanning the row space of ``[C; C M; C M^2; ...]`` (exact, by doubling).

    Its annihilator ``{x : W x = 0}`` is the unobservable subspace of ``(C, M)``.  With
    ``S_t`` the span of ``C M^i``, ``i < t``: ``S_{2t} = S_t + S_t M^t``, and
    ``S_1 ⊆ S_2 ⊆ ...`` is constant from the first ``t`` with ``S_{t+1} = S_t`` on
    (then ``S_t`` is ``M``-invariant), which happens for some ``t <= k``; since
    ``S_t ⊆ S_{t+1} ⊆ S_{2t}``, ``S_{2t} = S_t`` already proves it.  So at most
    ``log2 k + 1`` fraction-free row reductions are needed (``M`` is scaled to an integer
    matrix, which changes no span).

    *Observable shortcut.*  The same doubling modulo the prime ``PRIMES[0]`` first: the
    rank modulo ``p`` of integer rows is at most their rank over Q, so a Krylov space of
    full rank ``k`` modulo ``p`` proves ``S = Q^k`` (the identity rows are returned) without
    the rational reductions, whose entries grow with the powers of ``M`` (ring networks:
    ``n = 128`` took 5 s).  Otherwise the exact doubling decides.  Below ``k = 16`` the
    rational doubling is cheaper than the test and runs alone.  Inside a
    :func:`reused_krylov_rows` block a pair already seen is answered from its memo.

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> observed_rows(exact_matrix([[1, 0, 0]]), exact_matrix([[0, 1, 0], [0, 0, 0], [0, 0, 5]]))
    [1, 0, 0]
    [0, 1, 0]
    >>> observed_rows(exact_matrix([[1, 1]]), exact_matrix([[2, 0], [0, 3]]))
    [1, 0]
    [0, 1]
    """
    memo = _krylov_memo.get()
    if memo is None:
        return _observed_rows(C, M)
    for C0, M0, rows in memo:
        if C0.nrows() == C.nrows() and M0.nrows() == M.nrows() and C0 == C and M0 == M:
            return flint.fmpz_mat(rows)
    rows = _observed_rows(C, M)
    memo.append((flint.fmpq_mat(C), flint.fmpq_mat(M), flint.fmpz_mat(rows)))
    del memo[:-_KRYLOV_MEMO_SIZE]
    return rows


def _observed_rows(C: flint.fmpq_mat, M: flint.fmpq_mat) -> flint.fmpz_mat:
    """:func:`observed_rows` without the memo of :func:`reused_krylov_rows`."""
    k = M.ncols()
    C_int, M_int = C.numer_denom()[0], M.numer_denom()[0]
    if k >= _MODULAR_KRYLOV_FROM:
        rows_p, rank_p = _krylov_rref_modulo(C_int, M_int, PRIMES[0])
        if rank_p == k:
            rows = flint.fmpz_mat(k, k)
            for i in range(k):
                rows[i, i] = 1
            return rows
        lifted = _lifted_row_space(C, M, rows_p, rank_p, PRIMES[0])
        if lifted is not None:
            return lifted
    rows, rank = _integer_row_basis(C_int, k)
    power = M_int
    while 0 < rank < k:
        checkpoint()
        stacked = flint.fmpz_mat(2 * rank, k, rows.entries() + (rows * power).entries())
        new_rows, new_rank = _integer_row_basis(stacked, k)
        if new_rank == rank:
            break
        rows, rank = new_rows, new_rank
        power = power * power
    return rows


def _rational_reconstruction(a: int, m: int) -> Fraction | None:
    """The fraction ``r/s`` with ``r ≡ a s (mod m)``, ``|r|, s <= sqrt(m/2)``, or None (Wang)."""
    bound = math.isqrt(m // 2)
    r0, r1, s0, s1 = m, a % m, 0, 1
    while r1 > bound:
        q = r0 // r1
        r0, r1, s0, s1 = r1, r0 - q * r1, s1, s0 - q * s1
    if s1 == 0 or abs(s1) > bound:
        return None
    if s1 < 0:
        r1, s1 = -r1, -s1
    value = Fraction(r1, s1)
    return value if value.denominator == s1 else None


def _lifted_row_space(C: flint.fmpq_mat, M: flint.fmpq_mat, rows: flint.nmod_mat, rank: int,
                      p: int) -> flint.fmpz_mat | None:
    """The Krylov row space of :func:`observed_rows` from its RREF modulo ``p``, or None.

    The RREF ``R`` (rank ``r``) of the rows ``C M^i`` modulo ``p`` is lifted entrywise by
    rational reconstruction and then *proved*: with ``N`` the kernel of ``R`` (read off its
    free columns), ``C N = 0`` puts the rows of ``C`` in ``rowspace(R)`` and ``R M N = 0``
    makes ``rowspace(R)`` invariant under right multiplication by ``M``, so it contains the
    Krylov row space ``S``; and ``dim S >= r`` because the rank modulo ``p`` of integer rows
    is at most their rank over Q.  So ``rowspace(R) = S``.  When a lift fails or a check
    fails (a bad prime, or entries too large for one prime), None: the caller's exact
    doubling decides.  Ring networks: their RREF has entries ``0, ±1`` while the doubling's
    powers of ``M`` grow (n = 512: 29 s).
    """
    k = M.ncols()
    if rank == 0:
        return flint.fmpz_mat(0, k)
    entries = rows.entries()[: rank * k]
    lifted = []
    for e in entries:
        v = int(e)
        if v == 0:
            lifted.append(flint.fmpq(0))
            continue
        q = _rational_reconstruction(v, p)
        if q is None:
            return None
        lifted.append(flint.fmpq(q.numerator, q.denominator))
    checkpoint({"stage": "unobservable subspace: proving the lifted row space", "rank": rank})
    R = flint.fmpq_mat(rank, k, lifted)
    pivots = []
    for i in range(rank):
        j = next((j for j in range(k) if R[i, j] != 0), None)
        if j is None or R[i, j] != 1 or (pivots and j <= pivots[-1]):
            return None
        pivots.append(j)
    free = [j for j in range(k) if j not in set(pivots)]
    N = flint.fmpq_mat(k, len(free))
    for t, f in enumerate(free):
        N[f, t] = 1
        for i, j in enumerate(pivots):
            N[j, t] = -R[i, f]
    if N.ncols():
        if C * N != flint.fmpq_mat(C.nrows(), N.ncols()) or \
                (R * M) * N != flint.fmpq_mat(rank, N.ncols()):
            return None
    return R.numer_denom()[0] if rank else flint.fmpz_mat(0, k)


def _krylov_rref_modulo(C: flint.fmpz_mat, M: flint.fmpz_mat, p: int) -> tuple[flint.nmod_mat, int]:
    """RREF modulo ``p`` (rank rows first) of the rows ``C M^i``, ``i >= 0``, and the rank.

    The rows are made one block at a time, as ``(M^T)^i C^T`` (a thin product: ``k^2 q``
    operations, where the doubling's squarings of ``M`` cost ``k^3`` each), and reduced at
    checkpoints.  With ``S_t`` the span of ``C M^i``, ``i < t``: ``S_{t+1} = S_t`` makes
    ``S_t`` ``M``-invariant (``S_t M ⊆ S_{t+1}``), so ``dim S_t`` increases strictly until it is
    constant.  Hence two checkpoints ``t' < t`` with the same rank prove ``S_{t'}`` is the
    whole Krylov space; so does rank ``k``.  The next checkpoint is placed where the rank
    would reach ``k`` at the growth rate seen so far (ring networks: two or three reductions).
    """
    k, q = M.ncols(), C.nrows()
    if q == 0:
        return flint.nmod_mat(0, k, p), 0
    Mt = flint.nmod_mat(M, p).transpose()
    Y = flint.nmod_mat(C, p).transpose()
    top: list = []                      # entries of the RREF rows of the last checkpoint
    fresh: list = list(Y.transpose().entries())
    t, rank, t_prev, rank_prev = 1, 0, 0, 0
    target = max(1, -(-k // q))
    while True:
        while t < target:
            checkpoint({"stage": "unobservable subspace: Krylov rows modulo p", "block": t})
            Y = Mt * Y
            fresh.extend(Y.transpose().entries())
            t += 1
        checkpoint({"stage": "unobservable subspace: reduction modulo p", "block": t})
        stacked = flint.nmod_mat((len(top) + len(fresh)) // k, k, top + fresh, p)
        rows, rank = stacked.rref()
        if rank == k or rank == rank_prev:
            return rows, rank
        rate = max(1, (rank - rank_prev) // max(1, t - t_prev))
        top, fresh = rows.entries()[: rank * k], []
        t_prev, rank_prev = t, rank
        target = t + max(1, -(-(k - rank) // rate))


def _integer_row_basis(M: flint.fmpz_mat, k: int) -> tuple[flint.fmpz_mat, int]:
    """The RREF rows of ``M`` over Q scaled by one common denominator (same row space), and their number.

    (The fraction-free form of ``fmpz_mat.rref`` carries a huge common factor that would
    grow at every doubling step; the RREF over Q has small entries.)
    """
    if M.nrows() == 0:
        return flint.fmpz_mat(0, k), 0
    R, den, rank = M.rref()
    if rank == 0:
        return flint.fmpz_mat(0, k), 0
    top = flint.fmpq_mat(flint.fmpz_mat(rank, k, R.entries()[: rank * k])) / den
    return top.numer_denom()[0], rank


def _annihilated(rows: flint.fmpz_mat, k: int) -> flint.fmpq_mat:
    """Basis (columns) of ``{x : rows x = 0}``; ``rows`` linearly independent (a basis, as
    :func:`observed_rows` returns), so ``k`` of them leave ``{0}``."""
    if rows.nrows() == 0:
        return identity(k)
    if rows.nrows() == k:
        return flint.fmpq_mat(k, 0)
    return nullspace(flint.fmpq_mat(rows))


def progression_divisors(L: int, step: int) -> list[int]:
    """The divisibility-maximal divisors ``d`` of ``L`` with ``d <= step`` (Stage 1).

    >>> progression_divisors(12, 5), progression_divisors(210, 2), progression_divisors(7, 9)
    ([3, 4], [2], [7])
    """
    ds = [d for d in range(1, min(L, step) + 1) if L % d == 0]
    return [d for d in ds if not any(e != d and e % d == 0 for e in ds)]


def _primitive(v: list[Fraction]) -> tuple[Fraction, ...]:
    """Coprime integers, first nonzero entry positive (the normal form of certificate vectors)."""
    return tuple(Fraction(c) for c in primitive_integers(v, sign="first"))


def _column(M: flint.fmpq_mat | flint.fmpz_mat, j: int = 0) -> list[Fraction]:
    out = []
    for i in range(M.nrows()):
        e = M[i, j]
        out.append(Fraction(int(e.p), int(e.q)) if isinstance(e, flint.fmpq) else Fraction(int(e)))
    return out


def _fmpq_column(v) -> flint.fmpq_mat:
    return flint.fmpq_mat(len(v), 1, [flint.fmpq(c.numerator, c.denominator) for c in v])


def _kernel_vector(M: flint.fmpq_mat) -> list[Fraction] | None:
    K = nullspace(M)
    return None if K.ncols() == 0 else _column(K)


# -- Stage 3: the gap search over a field ------------------------------------------------

class SearchCounter:
    """Search states expanded (and memo hits, free moves) against one budget, shared by many searches.

    ``dosbench decide`` runs the whole ``max_varpi`` binary search and the final verdict
    through one counter, so ``--budget`` bounds the run, not each search.

    Parameters
    ----------
    budget : int, optional
        Largest number of states; the next one raises :class:`BudgetExhausted` whose
        ``stats["states_explored"]`` is the number expanded (``budget``).
    info : callable returning a dict
        Partial statistics of the current search (period, varpi, stage), evaluated only
        when reporting.
    progress : object with ``update(advance, **fields)``, optional
        A :class:`verify.runtime.progress.ProgressBar`: ``states``, ``depth`` (residues chosen),
        ``varpi`` and ``period`` every 16 states.

    Examples
    --------
    >>> c = SearchCounter(2)
    >>> c.tick(); c.tick(); c.tick()
    Traceback (most recent call last):
    ...
    verify.runtime.errors.BudgetExhausted: decision search exceeded its budget of 2 states
    """

    def __init__(self, budget: int | None = None, info: Callable[[], dict] = dict, progress: Any = None):
        self.states, self.budget, self.info, self.progress = 0, budget, info, progress
        self.memo_hits = self.free_moves = 0

    def _stats(self) -> dict:
        return dict(self.info(), stage="search", states_explored=self.states)

    def tick(self, depth: int = 0) -> None:
        """Count one state (``depth``: residues chosen so far, for the progress line)."""
        self.states += 1
        if self.budget is not None and self.states > self.budget:
            self.states -= 1
            raise BudgetExhausted(f"decision search exceeded its budget of {self.budget} states",
                                  self._stats())
        if self.progress is not None and self.states % 16 == 0:
            info = self.info()
            self.progress.update(0, states=self.states, depth=depth, varpi=info.get("varpi"),
                                 period=info.get("period"))
        checkpoint(self._stats)


class ModularArrangement:
    """The arrangement ``{ker(E_a mod p)}`` for :func:`gap_search` (Stage 3 over ``F_p``).

    States are canonical bases: the transposed RREF of a spanning set, a ``k x k`` matrix
    whose first ``dim`` columns are the basis and the rest zero.

    Parameters
    ----------
    equations : sequence of flint.fmpz_mat or flint.nmod_mat
        ``E_a`` for ``a = 0..L-1``, each ``c_a x k``.
    p : int
        A prime.
    """

    def __init__(self, equations, p: int):
        self.E = [E if isinstance(E, flint.nmod_mat) else flint.nmod_mat(E, p) for E in equations]
        k = self.E[0].ncols()
        rng = random.Random(20261215)
        self._w = flint.nmod_mat(1, k, [rng.randrange(p) for _ in range(k)], p)
        self._r = flint.nmod_mat(k, 1, [rng.randrange(p) for _ in range(k)], p)
        self.field = f"F_p, p = {p}"

    @classmethod
    def of_plant(cls, EN: flint.fmpz_mat, A_int: flint.fmpz_mat, L: int, p: int) -> "ModularArrangement":
        """``E_a = E_N A'^a mod p`` (powers taken mod p: no integer growth)."""
        Ap = flint.nmod_mat(A_int, p)
        E = [flint.nmod_mat(EN, p)]
        for _ in range(1, L):
            checkpoint()
            E.append(E[-1] * Ap)
        return cls(E, p)

    @staticmethod
    def _canonical(B):
        R, rank = B.transpose().rref()
        return R.transpose(), rank, R

    def start(self):
        X, nullity = self.E[0].nullspace()
        if nullity == 0:
            return None, 0, None
        return self._canonical(X)

    def rank_with(self, B, b):
        M = self.E[b] * B
        return M, M.rank()

    def meet(self, B, M):
        X, _ = M.nullspace()
        return self._canonical(B * X)

    def fingerprint(self, key) -> int:
        return int((self._w * key * self._r)[0, 0])


class RationalArrangement:
    """The arrangement ``{ker E_a}`` over Q for :func:`gap_search` (the fallback after bad primes).

    States are canonical bases with exactly ``dim`` columns (from :class:`Subspace`).

    Parameters
    ----------
    equations : sequence of flint.fmpz_mat or flint.fmpq_mat
        ``E_a`` for ``a = 0..L-1``.
    """

    def __init__(self, equations):
        self.E = [flint.fmpq_mat(E) for E in equations]
        self.field = "Q"

    @classmethod
    def of_plant(cls, EN: flint.fmpz_mat, A_int: flint.fmpz_mat, L: int) -> "RationalArrangement":
        """``E_a = E_N A'^a``."""
        A = flint.fmpq_mat(A_int)
        E = [flint.fmpq_mat(EN)]
        for _ in range(1, L):
            checkpoint()
            E.append(E[-1] * A)
        return cls(E)

    @staticmethod
    def _canonical(B):
        S = Subspace.from_columns(B)
        return S.basis_columns(), S.dim, S.basis

    def start(self):
        K = nullspace(self.E[0])
        if K.ncols() == 0:
            return None, 0, None
        return self._canonical(K)

    def rank_with(self, B, b):
        M = self.E[b] * B
        return M, M.rank()

    def meet(self, B, M):
        return self._canonical(B * nullspace(M))

    @staticmethod
    def fingerprint(key) -> int:
        return hash(tuple(key.entries()))


def gap_search(arrangement, L: int, step: int, counter: SearchCounter | None = None) -> list[int] | None:
    """Stage-3 search (rules 1-4 of :doc:`/explanation/scale`) in any arrangement ``{U_a = ker E_a}``.

    Contract, for an *arbitrary* arrangement of ``L`` subspaces (rules 2-4 use no
    rotation property): the result is a residue set ``R ∋ 0`` whose first gap
    ``r_1 - 0`` is its largest cyclic gap, that gap ``<= step``, with
    ``V_R = ∩_{a ∈ R} U_a ≠ {0}``, or ``[0]`` when ``step >= L`` and ``U_0 ≠ {0}``;
    ``None`` when no such set exists.  For the arrangement of a plant (rotation
    invariant, rule 1) that is every admissible ``R`` up to rotation.

    Parameters
    ----------
    arrangement : ModularArrangement or RationalArrangement
        Provides ``start()``, ``rank_with(B, b)``, ``meet(B, M)``, ``fingerprint(key)``.
    L, step : int
        Number of residues, largest allowed gap.
    counter : SearchCounter, optional
        Counts states against a budget (default: unlimited).

    Examples
    --------
    >>> E = [flint.fmpz_mat([[1, 0]]), flint.fmpz_mat([[0, 1]]), flint.fmpz_mat([[1, 0]])]
    >>> gap_search(RationalArrangement(E), 3, 2), gap_search(ModularArrangement(E, 7), 3, 1)
    ([0, 2], None)
    """
    counter = SearchCounter() if counter is None else counter
    B0, d0, K0 = arrangement.start()
    if d0 == 0:
        return None
    if step >= L:
        return [0]
    memo: dict[tuple[int, int], list] = {}        # (dim, fingerprint) -> failed canonical keys

    def failed(dim, key) -> bool:
        if any(other == key for other in memo.get((dim, arrangement.fingerprint(key)), ())):
            counter.memo_hits += 1
            return True
        return False

    def mark(dim, key) -> None:
        memo.setdefault((dim, arrangement.fingerprint(key)), []).append(key)

    def children(a, B, dim, G):
        kids = []
        for b in range(min(a + G, L - 1), a, -1):
            M, r = arrangement.rank_with(B, b)
            if r == 0:
                counter.free_moves += 1
                return [(b, None)]          # rule 3: the largest free move dominates
            if r < dim:
                kids.append((b, M))
        return kids

    for G in range(min(step, L - 1), 0, -1):       # rule 1: the first gap is the largest
        M, r = arrangement.rank_with(B0, G)
        if r == d0:
            continue
        B1, d1, K1 = (B0, d0, K0) if r == 0 else arrangement.meet(B0, M)
        path = [0, G]
        stack = [[G, B1, d1, K1, None, 0]]
        while stack:
            frame = stack[-1]
            a, B, dim, key, kids, at = frame
            if kids is None:
                counter.tick(len(path))
                if L - a <= G:                    # rule 2
                    return path
                if failed(dim, key):              # rule 4
                    stack.pop()
                    path.pop()
                    continue
                kids = frame[4] = children(a, B, dim, G)
            if at == len(kids):
                mark(dim, key)
                stack.pop()
                path.pop()
                continue
            frame[5] = at + 1
            b, Mb = kids[at]
            if Mb is None:
                stack.append([b, B, dim, key, None, 0])
            else:
                B2, d2, K2 = arrangement.meet(B, Mb)
                stack.append([b, B2, d2, K2, None, 0])
            path.append(b)
    return None


# -- one component ---------------------------------------------------------------------

@dataclass
class _Component:
    """A pair ``(C_f, A_f)`` with its period, integer equations and basis in the full space."""

    index: int
    count: int
    T: flint.fmpq_mat
    A: flint.fmpq_mat
    C: flint.fmpq_mat
    period: int
    EN: flint.fmpz_mat = field(init=False)
    A_int: flint.fmpz_mat = field(init=False)

    def __post_init__(self):
        self.EN = observed_rows(self.C, self.A ** self.period)
        self.A_int = self.A.numer_denom()[0]

    @property
    def dim(self) -> int:
        return self.A.nrows()

    @property
    def unobservable_dim(self) -> int:
        return self.dim - self.EN.nrows()

    def describe(self) -> str:
        return f"component {self.index}/{self.count} (dim {self.dim}, period {self.period})"

    def exact_vector(self, residues: list[int]) -> list[Fraction] | None:
        """A nonzero ``y`` with ``E_a y = 0`` for all ``a ∈ residues`` (over Q), or None."""
        rows, power, at = [], identity(self.dim).numer_denom()[0], 0
        for a in sorted(residues):
            checkpoint()
            while at < a:
                power, at = power * self.A_int, at + 1
            rows.extend((self.EN * power).entries())
        k = self.dim
        return _kernel_vector(flint.fmpq_mat(len(rows) // k, k, rows))


# -- the search object ---------------------------------------------------------------------

class ScaleSearch:
    """Fast exact search of the invertible pair ``(C, A)`` with period ``L``, reusable over ϖ.

    Parameters
    ----------
    A, C : matrices (anything :func:`verify.exact.matrices.exact_matrix` accepts)
        ``A`` invertible ``n x n``, ``C`` ``p x n``.
    period : int
        A valid period of ``A`` (normally :func:`verify.exact.periods.eigenvalue_ratio_period`).
    primes : sequence of int, keyword-only
        Primes for Stage 3 (default :data:`PRIMES`); an empty sequence searches over Q.
    known_invertible : bool, keyword-only, default False
        The caller has proved ``A`` invertible (the decision's period test does): the
        check, one determinant modulo a prime (n = 1024: about 0.3 s), is skipped.

    Attributes
    ----------
    explored : int
        Search states expanded by all :meth:`find` calls so far.
    last_stats : dict
        What the last :meth:`find` did (stage, components, primes, fallbacks, states).
    """

    def __init__(self, A: Any, C: Any, period: int, *, primes=PRIMES, known_invertible: bool = False):
        A = exact_matrix(A, name="A", square=True)
        C = exact_matrix(C, name="C")
        check_pair(A, C)
        if isinstance(period, bool) or not isinstance(period, int) or period < 1:
            raise InvalidArgument(f"period must be a positive integer, got {period!r}")
        if not known_invertible and not is_invertible(A):
            raise InvalidArgument("ScaleSearch needs an invertible A (restrict to Im A^n first)")
        self.A, self.C, self.period = A, C, period
        self.primes = tuple(primes)
        self.explored = 0
        self.last_stats: dict = {}
        self._progression: dict[int, flint.fmpq_mat] = {}
        self._components: list[_Component] | None = None

    # -- lazily computed data
    def unobservable_after(self, d: int) -> flint.fmpq_mat:
        """A basis (columns) of ``unobs(C, A^d)`` (cached): the annihilator of :func:`observed_rows`."""
        if d not in self._progression:
            n = self.A.nrows()
            self._progression[d] = _annihilated(observed_rows(self.C, self.A ** d), n)
        return self._progression[d]

    @property
    def components(self) -> list[_Component]:
        """Primary components of ``A^L`` as restricted pairs (Stage 2), computed once."""
        if self._components is None:
            parts: list[PrimaryComponent] = primary_components(self.A, self.period)
            self._components = [_Component(i + 1, len(parts), c.basis, c.A, self.C * c.basis, c.period)
                                for i, c in enumerate(parts)]
        return self._components

    @property
    def unobservable_dim(self) -> int:
        """``dim N_L``: from the components when they are known (Lemma of :mod:`verify.exact.primary`)."""
        if self._components is not None:
            return sum(c.unobservable_dim for c in self._components)
        return self.unobservable_after(self.period).ncols()

    # -- the decision
    def find(self, varpi: int, max_states: int | None = None, *, timeout: float | None = None,
             counter: SearchCounter | None = None) -> ResidueSet | None:
        """A residue certificate for ``varpi``, or None (a proof that none exists).

        Parameters
        ----------
        varpi : int
            ``ϖ >= 0``.
        max_states : int, optional
            Largest number of search states (Stage 3) of this call before
            :class:`BudgetExhausted`.
        timeout : float or None, keyword-only
            Seconds for this call (:class:`BudgetExhausted`); ``None``: no limit of its own.
        counter : SearchCounter, keyword-only, optional
            A counter shared with other calls (its state cap and progress line); ``max_states``
            is then ignored.  ``last_stats["states"]`` counts this call's states only.
        """
        with time_limit(timeout, what="residue search"):
            return self._find_within(varpi, max_states, counter)

    def _find_within(self, varpi: int, max_states: int | None,
                     counter: SearchCounter | None) -> ResidueSet | None:
        varpi = check_varpi(varpi)
        step, L = varpi + 1, self.period
        stats: dict = {"period": L, "varpi": varpi}
        self.last_stats = stats
        if counter is None:
            counter = SearchCounter(max_states)
        counter.info = lambda: {k: v for k, v in stats.items() if k in ("period", "varpi", "components")}
        before = (counter.states, counter.memo_hits, counter.free_moves)
        try:
            return self._find(step, L, stats, counter)
        finally:
            stats.update(states=counter.states - before[0], memo_hits=counter.memo_hits - before[1],
                         free_moves=counter.free_moves - before[2])
            self.explored += stats["states"]

    def _find(self, step, L, stats, counter) -> ResidueSet | None:
        for d in progression_divisors(L, step):                 # Stage 1
            checkpoint()
            U = self.unobservable_after(d)
            if U.ncols():
                stats["stage"] = "progression"
                x = _primitive(_column(U))
                return ResidueSet(tuple(range(0, L, d)), L, d, x, f"progression d = {d}")
        if step == 1:                                          # R = Z_L: the progression d = 1
            stats["stage"] = "varpi = 0"
            return None
        if self.unobservable_after(L).ncols() == 0:             # N_L = {0}: every varpi
            stats["stage"] = "N_L = 0"
            return None
        stats["stage"] = "components"
        stats["components"] = [c.dim for c in self.components]
        for comp in self.components:                             # Stage 2
            if comp.unobservable_dim == 0:
                continue
            found = self._search_component(comp, step, stats, counter)
            if found is not None:
                R_f, y = found
                x = _primitive(_column(comp.T * _fmpq_column(y)))
                inside = set(R_f)
                lifted = tuple(a for a in range(L) if a % comp.period in inside)
                return ResidueSet(lifted, L, comp.period, x,
                                  f"search in {comp.describe()}, R = {sorted(R_f)}")
        return None

    def _search_component(self, comp: _Component, step, stats, counter):
        """Stage 3 on one component: modular searches, then the rational one."""
        Lf = comp.period
        for p in self.primes:
            R = gap_search(ModularArrangement.of_plant(comp.EN, comp.A_int, Lf, p), Lf, step, counter)
            if R is None:
                stats.setdefault("proved_modulo", []).append(p)
                return None
            y = comp.exact_vector(R)
            if y is not None:
                return R, y
            stats.setdefault("bad_primes", []).append(p)
        stats["rational_search"] = True
        R = gap_search(RationalArrangement.of_plant(comp.EN, comp.A_int, Lf), Lf, step, counter)
        if R is None:
            return None
        y = comp.exact_vector(R)
        if y is None:
            raise AssertionError("the rational gap search returned a residue set with V_R = {0}")
        return R, y
