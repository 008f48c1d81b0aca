"""Exact decision of observability under at most ϖ consecutive losses, with certificates.

Decides (C2) -- observability (every admissible ``σ`` makes ``O_σ(k)`` of full column rank) or
reconstructability (``W_k = A^k ker O_σ(k)`` becomes ``{0}``) -- under at most ``ϖ``
consecutive losses (``assump:consecutiveDOS``, Section IV-B3), exactly, with a periodic
certificate when the answer is *not observable*: :func:`decide` (one ``ϖ``, a
:class:`Decision` with its :class:`Certificate`) and :func:`max_varpi` (the largest ``ϖ``, or
``"unbounded"``).  The theorem (proved on :doc:`/explanation/decision` (section "Theory implemented here")): for invertible ``A`` with
eigenvalue-ratio period ``L``, the pair is not observable under ``ϖ`` iff some residue set
``0 ∈ R ⊆ Z_L`` with every cyclic gap ``<= ϖ + 1`` has ``∩_{a ∈ R} U_a ≠ {0}``
(``U_a = {x : A^a x ∈ N_L}``, ``N_L`` the unobservable subspace of ``(C, A^L)``; proof by
Skolem-Mahler-Lech); a singular ``A`` is never observable for ``ϖ >= 1``, and it is
reconstructable iff its invertible part on ``Im A^n`` (Fitting decomposition) is observable.
The search over ``R`` is :mod:`verify.decision.scale`.

Layer: ``verify`` decision procedure, above :mod:`verify.decision.scale` (the search),
:mod:`verify.exact.primary`, :mod:`verify.observability.primitives`, :mod:`verify.exact.subspaces` and
:mod:`verify.exact.periods` (flint only; no numpy, scipy, python-control or matplotlib, so
``dosbench decide`` starts fast).

The proofs: :doc:`/explanation/decision` (sections "The theorem" and "Theory implemented here").

Examples
--------
>>> from verify.decision.decide import decide, max_varpi
>>> A = [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0]]   # ex:cycle, n = 4
>>> C = [[1, 0, 0, 0]]
>>> decide(A, C, 0).verdict
'observable'
>>> d = decide(A, C, 1)
>>> d.verdict, d.period, d.unobservable_dim_AL, d.certificate.cycle
('not_observable', 4, 3, '10')
>>> max_varpi(A, C), max_varpi([[2, 0], [0, -2]], [[1, 1]]), max_varpi([[1, 0], [0, 1]], [[1, 0]])
(0, 0, -1)

References
----------
``assump:consecutiveDOS`` and Section IV-B3 (``O_σ(k)``); ``ex:cycle``;
``eq:Obs_matrix_DoS``.  R. M. Jungers, A. Kundu, W. P. M. H. Heemels,
*Observability and controllability analysis of linear systems subject to data
losses*, IEEE TAC 63(10), 2018.
"""

from __future__ import annotations

import functools
import threading
from collections import OrderedDict
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from verify.dos.parameters import check_varpi
from verify.runtime.budget import checkpoint, time_limit, validate_max_states
from verify.exact.matrices import exact_matrix, identity, is_invertible, matrix_to_strings
from verify.exact.numbers import format_rational, primitive_integers
from verify.observability.primitives import Mode, unobservable_subspace, validate_mode
from verify.exact.matrices import check_pair
from verify.exact.periods import (distinct_nonzero_eigenvalue_polynomial, eigenvalue_ratio_period,
                                  symmetric_period_is_one)
from verify.exact.primary import restriction
from verify.decision.scale import ResidueSet, ScaleSearch, SearchCounter
from verify.exact.subspaces import Subspace, image, kernel

__all__ = [
    "DEFAULT_MAX_STATES",
    "Certificate",
    "Decision",
    "decide",
    "max_varpi",
    "decide_with_max_varpi",
    "decision_document",
]

#: Search states one call (or one ``dosbench decide`` run, binary search included) may expand.
DEFAULT_MAX_STATES = 200_000


@dataclass(frozen=True)
class Certificate:
    """A witness of *not observable*: ``σ = prefix · cycle^ω`` and an initial state ``x0``.

    Attributes
    ----------
    prefix, cycle : str
        Strings over ``{0, 1}`` (``1`` = received); ``cycle`` is non-empty.
    x0 : tuple of Fraction
        Every received output ``C A^j x0`` is zero forever; ``x0 ≠ 0`` and, in
        reconstructability mode, ``A^n x0 ≠ 0``.

    See Also
    --------
    Decision : carries it (``Decision.certificate``).
    verify.certify.certificate.check_certificate :
        re-checks it exactly, sharing nothing with the search.
    """

    prefix: str
    cycle: str
    x0: tuple[Fraction, ...]

    def sigma(self, k: int) -> int:
        """``σ(k)`` of the certificate's loss pattern."""
        if k < len(self.prefix):
            return int(self.prefix[k])
        return int(self.cycle[(k - len(self.prefix)) % len(self.cycle)])

    def to_json(self) -> dict[str, Any]:
        """``{"prefix", "cycle", "x0"}`` with ``x0`` as exact rational strings."""
        return {"prefix": self.prefix, "cycle": self.cycle,
                "x0": [format_rational(v) for v in self.x0]}


@dataclass(frozen=True)
class Decision:
    """Result of :func:`decide`.

    Attributes
    ----------
    verdict : str
        ``"observable"`` or ``"not_observable"`` (in reconstructability mode these
        mean reconstructable or not).
    mode : str
    varpi : int
    n, outputs : int
    period : int
        The eigenvalue-ratio period ``L`` of ``A`` (:func:`verify.exact.periods.eigenvalue_ratio_period`).
    unobservable_dim_AL : int
        Dimension of the unobservable subspace of ``(C, A^L)`` on the space the
        verdict is about: ``Q^n`` in observability mode, the invertible part
        ``Im A^n`` in reconstructability mode (the same when ``A`` is invertible).
    certificate : Certificate or None
        Present exactly when the verdict is ``"not_observable"``.
    modes_coincide : bool
        ``A`` is invertible, so both modes give the same verdict.
    reason : str
        The proof in words (which theorem, which data).
    states_explored : int
        Search states expanded (0 when a corollary decided).

    See Also
    --------
    decide : computes it.
    Certificate : the witness carried when not observable.
    verify.certify.certificate.check_certificate : re-checks that witness.
    """

    verdict: str
    mode: str
    varpi: int
    n: int
    outputs: int
    period: int
    unobservable_dim_AL: int
    certificate: Certificate | None
    modes_coincide: bool
    reason: str
    states_explored: int = 0

    @property
    def observable(self) -> bool:
        """True for the verdict ``"observable"``."""
        return self.verdict == "observable"

    def __repr__(self) -> str:
        cert = "" if self.certificate is None else \
            f", certificate sigma = {self.certificate.prefix}({self.certificate.cycle})^w"
        return (f"Decision({self.verdict} under varpi = {self.varpi}, {self.mode}, n = {self.n}, "
                f"period L = {self.period}{cert})")


# -- validation ---------------------------------------------------------------

def _pair(A: Any, C: Any) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C")
    check_pair(A, C)
    return A, C


# -- exact helpers ------------------------------------------------------------

def _vector(M: flint.fmpq_mat, column: int = 0) -> list[Fraction]:
    return [Fraction(int(M[i, column].p), int(M[i, column].q)) for i in range(M.nrows())]


def _primitive_vector(v: list[Fraction]) -> tuple[Fraction, ...]:
    """A nonzero rational vector as coprime integers, first nonzero entry positive."""
    return tuple(Fraction(c) for c in primitive_integers(v, sign="first"))


def _some_vector(U: Subspace) -> list[Fraction]:
    """A nonzero vector of a nonzero subspace (its first canonical basis vector)."""
    return _vector(U.basis_columns(), 0)


def _primitive_cycle(cycle: str) -> str:
    """Shortest ``w`` with ``cycle = w^k`` (same infinite repetition)."""
    c = len(cycle)
    for d in range(1, c + 1):
        if c % d == 0 and cycle[:d] * (c // d) == cycle:
            return cycle[:d]
    return cycle


@dataclass(frozen=True)
class _Part:
    """The invertible restriction ``(C_S, A_S)`` on ``S`` with basis ``T`` (columns)."""

    T: flint.fmpq_mat
    A: flint.fmpq_mat
    C: flint.fmpq_mat


def _invertible_part(A: flint.fmpq_mat, C: flint.fmpq_mat) -> _Part:
    """Restriction to ``S = Im A^n`` (Fitting decomposition), by :func:`verify.exact.primary.restriction`.

    ``T`` is the canonical (RREF) basis of ``S`` as columns and ``A T = T A_S`` exactly.
    """
    n = A.nrows()
    T, A_S = restriction(A, image(A ** n))
    return _Part(T, A_S, C * T)


def _state_budget(max_states: Any, progress: Any = None) -> SearchCounter:
    """Search states left for one call or one command run (all searches share the counter)."""
    return SearchCounter(validate_max_states(max_states), progress=progress)


@dataclass(frozen=True)
class _Prepared:
    """What ``decide`` and ``max_varpi`` both need: the period, invertibility, the invertible part."""

    period: int
    invertible: bool
    part: _Part

    @functools.cached_property
    def search(self) -> ScaleSearch:
        return ScaleSearch(self.part.A, self.part.C, self.period, known_invertible=True)


class _PairKey:
    """Cache key of a pair: exact equality, a cheap hash (shape, two diagonals, first row of C).

    Hashing every entry of a 64 x 64 rational matrix (flint hashes an ``fmpq`` through
    ``fractions.Fraction``) costs more than deciding a ring network; equal pairs have
    equal hashes, and collisions are resolved by the exact ``==`` of flint matrices.
    """

    __slots__ = ("A", "C", "_hash")

    def __init__(self, A: flint.fmpq_mat, C: flint.fmpq_mat):
        self.A, self.C = flint.fmpq_mat(A), flint.fmpq_mat(C)
        n = A.nrows()
        probe = [A[i, i] for i in range(n)] + [A[i, (i + 1) % n] for i in range(n)]
        probe += [C[0, j] for j in range(n)] if C.nrows() else []
        self._hash = hash((n, C.nrows(), tuple(str(x) for x in probe)))

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other) -> bool:
        return (isinstance(other, _PairKey) and self.A.nrows() == other.A.nrows()
                and self.C.nrows() == other.C.nrows() and self.A == other.A and self.C == other.C)


#: The cache of :func:`_prepared_from_key` keeps at most this many pairs ...
_CACHE_PAIRS = 16
#: ... of at most this total size, the sum of ``n²`` over the pairs kept (one pair of 1024
#: states, four of 512, sixteen of 256): a pair of 1024 states with its Krylov bases weighs
#: about 70 MiB, so that sixteen of them would stay in memory after a loop over networks.
_CACHE_ENTRIES = 1 << 20

_cache: OrderedDict = OrderedDict()
_cache_lock = threading.Lock()


def _prepared_from_key(key: _PairKey) -> _Prepared:
    """The preparation of ``key``'s pair, from a cache bounded by size (least recently used out).

    At most ``_CACHE_PAIRS`` pairs whose sizes ``n²`` add up to at most
    ``_CACHE_ENTRIES``; the pair just prepared is always kept (one larger pair stays alone),
    so the calls of one command on one pair reuse it however large it is.
    """
    with _cache_lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return hit
    prepared = _prepared_now(key)
    with _cache_lock:
        _cache[key] = prepared
        _cache.move_to_end(key)
        while len(_cache) > 1 and (len(_cache) > _CACHE_PAIRS or sum(
                k.A.nrows() ** 2 for k in _cache) > _CACHE_ENTRIES):
            _cache.popitem(last=False)
    return prepared


def _cache_clear() -> None:
    """Empty the cache of :func:`_prepared_from_key` (benchmarks: every round from scratch)."""
    with _cache_lock:
        _cache.clear()


_prepared_from_key.cache_clear = _cache_clear     # type: ignore[attr-defined]


def _prepared_now(key: _PairKey) -> _Prepared:
    A, C = key.A, key.C
    n = A.nrows()
    checkpoint({"stage": "period"})
    if symmetric_period_is_one(A):     # proves the period 1 and that A is invertible
        period, invertible = 1, True
    else:
        period = eigenvalue_ratio_period(A, f=distinct_nonzero_eigenvalue_polynomial(A))
        checkpoint({"stage": "invertible part", "period": period})
        invertible = is_invertible(A)
    part = _Part(identity(n), A, C) if invertible else _invertible_part(A, C)
    return _Prepared(period, invertible, part)


def _prepare(A: flint.fmpq_mat, C: flint.fmpq_mat) -> _Prepared:
    """Period, invertibility, Fitting restriction and search of ``(C, A)``, computed once.

    ``dosbench decide`` asks for ``max_varpi`` and then for the verdict on the same pair;
    the cache (keyed by the exact entries, :class:`_PairKey`) makes the second call reuse
    the period, the Krylov spaces and the primary components instead of recomputing
    them.  An interrupted computation (time limit) is not cached.
    """
    return _prepared_from_key(_PairKey(A, C))


def _certificate_from(part: _Part, found: ResidueSet) -> Certificate:
    """``σ`` = the residue set's cycle from time 0, ``x0 = T x`` (back from ``Im A^n``)."""
    x = part.T * flint.fmpq_mat(len(found.x), 1, [flint.fmpq(v.numerator, v.denominator) for v in found.x])
    return Certificate("", _primitive_cycle(found.cycle()), _primitive_vector(_vector(x)))


# -- public API ---------------------------------------------------------------

def decide(A: Any, C: Any = None, varpi: int | None = None, mode: Mode = "observability", *,
           max_states: int = DEFAULT_MAX_STATES, timeout: float | None = None,
           progress: Any = None) -> Decision:
    """Decide observability (or reconstructability) under at most ``varpi`` consecutive losses.

    Parameters
    ----------
    A, C : flint.fmpq_mat or anything :func:`verify.exact.matrices.exact_matrix` accepts
        ``n x n`` and ``p x n``, rational.  Or one system in the place of ``A``
        (:mod:`verify.systems.inputs`: a :class:`verify.systems.system.System`, a discrete-time
        ``control.StateSpace``), then ``decide(system, varpi)``.
    varpi : int
        ``ϖ >= 0``, the largest number of consecutive lost packets.
    mode : {"observability", "reconstructability"}
    max_states : int, keyword-only
        Largest number of search states to expand before giving up (``>= 1``).
    timeout : float or None, keyword-only
        Seconds for the whole call (period search and search included); ``None``: no limit
        of its own (an enclosing :func:`verify.runtime.budget.time_limit` still applies).
    progress : object with ``update(advance, **fields)``, optional
        A :class:`verify.runtime.progress.ProgressBar` (states, varpi, period).

    Returns
    -------
    Decision
        ``verdict`` (``"observable"`` or ``"not_observable"``), the period ``L`` of ``A``, the
        dimension of the unobservable subspace of ``(C, A^L)``, ``reason`` (which theorem
        decided) and, exactly when not observable, a :class:`Certificate`: the pattern
        ``σ = prefix · cycle^ω`` and the state ``x0`` whose received outputs are zero forever.

    Raises
    ------
    InputError, InvalidArgument, DimensionError, ParseError
        Bad ``varpi``, ``mode``, ``max_states``, ``timeout`` or matrices.
    BudgetExhausted
        The search expanded more than ``max_states`` states, or ``timeout`` (or the time limit
        of an enclosing :func:`verify.runtime.budget.time_limit`) passed.

    See Also
    --------
    max_varpi : the largest ``ϖ`` under which the verdict is observable.
    verify.worsttime.explore.worst_case_time :
        the worst first resolution time under the same DoS model.
    verify.certify.certificate.check_certificate :
        re-checks ``Decision.certificate`` with code that shares nothing with the search.
    verify.family.decide.decide_family :
        the same question for a parametric family (generic answer and exceptions).
    verify.observability.structure.eigenvalue_structure :
        the eigenvalue classes behind the period ``L``.

    References
    ----------
    ``assump:consecutiveDOS``; Section IV-B3 (``O_σ(k)``); ``ex:cycle``.

    Examples
    --------
    >>> d = decide([[0, 1], [0, 0]], [[1, 0]], 1)          # nilpotent: drop σ(0), x0 ∈ ker A
    >>> d.verdict, d.certificate.prefix, d.certificate.cycle, d.certificate.x0
    ('not_observable', '0', '1', (Fraction(1, 1), Fraction(0, 1)))
    >>> decide([[0, 1], [0, 0]], [[1, 0]], 1, mode="reconstructability").verdict
    'observable'
    >>> decide([["3/5", "-4/5"], ["4/5", "3/5"]], [[1, 0]], 1000).verdict   # irrational rotation
    'observable'
    >>> from verify.systems.files import load_system
    >>> decide(load_system("circulant4"), varpi=1)
    Decision(not_observable under varpi = 1, observability, n = 4, period L = 4, certificate sigma = (10)^w)
    """
    from verify.systems.inputs import system_question

    A, C, varpi = system_question(A, C, varpi)
    varpi = check_varpi(varpi)
    mode = validate_mode(mode)
    states = _state_budget(max_states, progress)
    with time_limit(timeout, what="decide"):
        return _decide(A, C, varpi, mode, states)


def _decide(A: flint.fmpq_mat, C: flint.fmpq_mat, varpi: int, mode: str,
            states: SearchCounter) -> Decision:
    n, p = A.nrows(), C.nrows()
    prepared = _prepare(A, C)
    period, invertible = prepared.period, prepared.invertible
    common = dict(mode=mode, varpi=varpi, n=n, outputs=p, period=period, modes_coincide=invertible)

    if mode == "observability" and not invertible:
        dim_AL = unobservable_subspace(A ** period, C).dim
        if varpi >= 1:
            x0 = _primitive_vector(_some_vector(kernel(A)))
            return Decision("not_observable", unobservable_dim_AL=dim_AL,
                            certificate=Certificate("0", "1", x0),
                            reason=("A is singular and varpi >= 1: lose the packet at time 0, then "
                                    "x0 in ker A gives C A^j x0 = 0 for every j >= 1"), **common)
        N = unobservable_subspace(A, C)
        if N.is_zero():
            return Decision("observable", unobservable_dim_AL=dim_AL, certificate=None,
                            reason="varpi = 0: every packet is received, and (C, A) is observable",
                            **common)
        return Decision("not_observable", unobservable_dim_AL=dim_AL,
                        certificate=Certificate("", "1", _primitive_vector(_some_vector(N))),
                        reason=(f"varpi = 0 and (C, A) is not observable: x0 in its {N.dim}-dimensional "
                                "unobservable subspace gives zero outputs at every time"), **common)

    part = prepared.part
    r = part.A.nrows()
    if r == 0:
        return Decision("observable", unobservable_dim_AL=0, certificate=None,
                        reason=("A is nilpotent: W_n = A^n(...) = {0}, the state is determined "
                                "by time n under every loss pattern"), **common)
    search = prepared.search
    where = "" if invertible else f" on the invertible part Im A^n (dim {r}, Fitting decomposition)"
    found = search.find(varpi, counter=states)
    stats = search.last_stats
    explored = stats["states"]
    dim_AL = search.unobservable_dim
    if found is None:
        if dim_AL == 0:
            why = (f"the unobservable subspace of (C, A^L) with L = {period} is {{0}}{where}, so the "
                   "pair is observable under every finite number of consecutive losses")
        elif varpi == 0:
            why = (f"varpi = 0: every packet is received, and (C, A){where} is observable "
                   f"(L = {period}, dim N_L = {dim_AL})")
        else:
            comps = stats.get("components", [])
            how = (f"proved modulo the prime(s) {stats['proved_modulo']}: full rank modulo p implies "
                   "full rank over Q" if stats.get("proved_modulo") else "exact search over Q")
            why = (f"L = {period}, the unobservable subspace N_L of (C, A^L){where} has dimension "
                   f"{dim_AL}; no progression dZ_L with d <= varpi + 1 = {varpi + 1} hides a state, and "
                   f"in each of the {len(comps)} primary component(s) of A^L (dimensions {comps}) no R "
                   f"containing 0 with cyclic gaps <= {varpi + 1} has a nonzero intersection of the "
                   f"U_a = {{x : A^a x in N_L}} (exhaustive gap search, {explored} states, {how})")
        return Decision("observable", unobservable_dim_AL=dim_AL, certificate=None, reason=why,
                        states_explored=explored, **common)
    cert = _certificate_from(part, found)
    shown = list(found.residues) if len(found.residues) <= 40 else "the residues of the cycle"
    why = (f"L = {period}; {found.method}{where}: x0 satisfies A^a x0 in N_L (unobservable subspace "
           f"of (C, A^L), dimension {dim_AL}) for every a in R = {shown}, whose cyclic gaps are "
           f"<= varpi + 1 = {varpi + 1}; receiving exactly at the times of the cycle keeps every "
           "received output of x0 zero forever")
    return Decision("not_observable", unobservable_dim_AL=dim_AL, certificate=cert, reason=why,
                    states_explored=explored, **common)


def max_varpi(A: Any, C: Any = None, mode: Mode = "observability", *,
              max_states: int = DEFAULT_MAX_STATES, timeout: float | None = None,
              progress: Any = None) -> int | str:
    """The largest ``ϖ`` under which the verdict is observable.

    Returns ``"unbounded"`` when every ``ϖ`` is (the unobservable subspace of
    ``(C, A^L)`` on the invertible part is ``{0}``, and ``A`` is invertible in
    observability mode), and ``-1`` when the pair is not observable (not
    reconstructable) even without losses.  The verdict is monotone in ``ϖ``
    (more losses allowed, more admissible ``σ``), and ``ϖ >= L - 1`` fails when
    ``N_L ≠ {0}``, so a binary search over ``[0, L - 2]`` is exact.  ``max_states`` bounds the
    states of the *whole* binary search, not of each of its searches, and ``timeout`` (seconds,
    ``None``: no limit of its own) its time, as in :func:`decide`.

    Parameters
    ----------
    A, C : flint.fmpq_mat or anything :func:`verify.exact.matrices.exact_matrix` accepts
        ``n x n`` and ``p x n``, rational (lists of rows, numpy arrays, SymPy matrices without
        symbols, ``"p/q"`` strings).  Or one system in the place of ``A``
        (:mod:`verify.systems.inputs`: a :class:`verify.systems.system.System`, a discrete-time
        ``control.StateSpace``), then ``max_varpi(system)``.
    mode : {"observability", "reconstructability"}, default "observability"
        Observability: the initial state ``x0`` is determined; reconstructability: the current
        state is (the two coincide when ``A`` is invertible).
    max_states : int, keyword-only, default 200000
        Search states the whole binary search may expand (``>= 1``).
    timeout : float or None, keyword-only
        Seconds for the whole call; ``None``: no limit of its own.
    progress : object with ``update(advance, **fields)``, optional
        A :class:`verify.runtime.progress.ProgressBar`.

    Returns
    -------
    int or "unbounded"
        The largest ``ϖ >= 0`` with an observable verdict; ``"unbounded"`` when every ``ϖ`` is;
        ``-1`` when the pair is not observable even without losses.

    Raises
    ------
    InputError, InvalidArgument, DimensionError, ParseError
        Bad ``mode``, ``max_states``, ``timeout`` or matrices.
    BudgetExhausted
        The binary search expanded more than ``max_states`` states or ran out of time.

    See Also
    --------
    decide : the verdict (and certificate) for one ``ϖ``.
    verify.worsttime.explore.worst_case_time :
        the worst first resolution time under at most ``ϖ`` consecutive losses.
    verify.certify.certificate.check_certificate :
        re-checks the certificate of ``decide`` at ``max_varpi + 1``.
    verify.family.decide.decide_family :
        ``max_varpi`` of a parametric family, generically and at its exceptions.

    References
    ----------
    ``assump:consecutiveDOS``; ``ex:cycle`` (circulants: 0).

    Examples
    --------
    >>> max_varpi([["3/5", "-4/5"], ["4/5", "3/5"]], [[1, 0]])
    'unbounded'
    >>> max_varpi([[1, 0], [0, 0]], [[1, 1]]), max_varpi([[1, 0], [0, 0]], [[1, 1]], "reconstructability")
    (0, 'unbounded')
    >>> from verify.systems.files import load_system
    >>> max_varpi(load_system("batch_reactor"))                   # one system: A, C from it
    'unbounded'
    """
    from verify.systems.inputs import system_question

    A, C, mode = system_question(A, C, mode, "observability", name="mode")
    mode = validate_mode(mode)
    states = _state_budget(max_states, progress)
    with time_limit(timeout, what="max_varpi"):
        return _max_varpi(A, C, mode, states)


def _max_varpi(A: flint.fmpq_mat, C: flint.fmpq_mat, mode: str, states: SearchCounter) -> int | str:
    prepared = _prepare(A, C)
    if mode == "observability" and not prepared.invertible:
        return 0 if unobservable_subspace(A, C).is_zero() else -1
    if prepared.part.A.nrows() == 0:
        return "unbounded"
    period = prepared.period
    search = prepared.search
    if search.find(period - 1, counter=states) is None:     # R = {0} fails: N_L = {0}
        return "unbounded"
    if search.find(0, counter=states) is not None:
        return -1
    lo, hi = 0, period - 1          # observable at lo, not observable at hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if search.find(mid, counter=states) is None:
            lo = mid
        else:
            hi = mid
    return lo


def decide_with_max_varpi(A: Any, C: Any, varpi: int | None = None, mode: Mode = "observability", *,
                          max_states: int = DEFAULT_MAX_STATES, timeout: float | None = None,
                          progress: Any = None
                          ) -> tuple[Decision, int | str]:
    """``max_varpi`` and a decision, all under *one* state cap ``max_states`` and one ``timeout``
    (what ``dosbench decide`` runs).

    With ``varpi`` given: the decision at ``varpi``.  Without: the decision at
    ``max_varpi + 1`` (verdict ``not_observable``, its certificate shows that ``max_varpi``
    is not larger), or at ``max(L - 1, 1)`` (verdict ``observable``) when ``max_varpi`` is
    ``"unbounded"``.

    Examples
    --------
    >>> d, best = decide_with_max_varpi([[0, 1], [1, 0]], [[1, 0]])
    >>> best, d.varpi, d.verdict, d.certificate.cycle
    (0, 1, 'not_observable', '10')
    """
    A, C = _pair(A, C)
    mode = validate_mode(mode)
    if varpi is not None:
        varpi = check_varpi(varpi)
    states = _state_budget(max_states, progress)
    with time_limit(timeout, what="decide"):
        best = _max_varpi(A, C, mode, states)
        if varpi is None:
            varpi = max(_prepare(A, C).period - 1, 1) if best == "unbounded" else best + 1
        return _decide(A, C, varpi, mode, states), best


def decision_document(decision: Decision, A: Any, C: Any, *, system: str | None = None,
                      max_varpi: int | str | None = None, seconds: float | None = None,
                      matrices: bool = True) -> dict:
    """The self-contained JSON document of ``dosbench decide --json`` (keys in documented order).

    ``max_varpi`` is computed (:func:`max_varpi`) when not given, so that every document
    carries the claim that ``dosbench certify`` checks.  ``matrices=False`` leaves out ``A``
    and ``C`` (a summary for the text output, which does not show them: writing the
    entries of a 1024-agent network costs about a second); only the full document is
    self-contained and checkable.

    Examples
    --------
    >>> d = decide([[0, 1], [1, 0]], [[1, 0]], 1)
    >>> doc = decision_document(d, [[0, 1], [1, 0]], [[1, 0]], system="swap", seconds=0.0)
    >>> doc["verdict"], doc["max_varpi"], doc["certificate"], doc["A"]
    ('not_observable', 0, {'prefix': '', 'cycle': '10', 'x0': ['0', '1']}, [['0', '1'], ['1', '0']])
    """
    A, C = _pair(A, C)
    if max_varpi is None:
        max_varpi = _max_varpi(A, C, decision.mode, _state_budget(DEFAULT_MAX_STATES))
    return {
        "system": system,
        "n": decision.n,
        "outputs": decision.outputs,
        "mode": decision.mode,
        "varpi": decision.varpi,
        "verdict": decision.verdict,
        "period": decision.period,
        "unobservable_dim_AL": decision.unobservable_dim_AL,
        "max_varpi": max_varpi,
        "certificate": None if decision.certificate is None else decision.certificate.to_json(),
        "seconds": seconds,
        **({"A": matrix_to_strings(A), "C": matrix_to_strings(C)} if matrices else {}),
        "modes_coincide": decision.modes_coincide,
        "reason": decision.reason,
    }
