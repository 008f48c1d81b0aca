"""Worst-case detection time under DoS: exact exploration of DoS automata.

Layer: ``verify``, above :mod:`verify.exact.subspaces`, :mod:`verify.observability.primitives`,
:mod:`verify.dos.models` (the DoS models), :mod:`verify.dos.consecutive` (η consecutive data,
which bound the time under the averaged model) and :mod:`verify.runtime.budget` (every long
loop calls :func:`~verify.runtime.budget.checkpoint`).  Imports python-flint and networkx;
nothing heavy, and nothing from :mod:`verify.observability.decide` (the exploration terminates on
its own).

Time convention
---------------
``worst_case_time`` is **the length of the shortest prefix after which the
property holds, maximized over admissible σ**: a value ``T`` means that after
``σ(0) .. σ(T-1)`` every admissible pattern is resolved and some admissible
pattern is not resolved after ``T - 1`` steps.  ``worst_case_pattern`` is a 0/1
string of length ``T`` attaining it.  The paper's "the decoder receives η
consecutive data by time ``k = k_e + 1``" (``thm:DoS_frequency_duration``) is, in
this convention, the bound ``k_e + 1``: the η data lie in ``σ(0) .. σ(k_e)``.

Time-invariant state (both modes)
---------------------------------
Let ``N_k = ker O_σ(k)`` (``O_σ(k) = [σ(0) C; ...; σ(k-1) C A^{k-1}]``), so
``N_{k+1} = N_k ∩ ker(C A^k)`` when ``σ(k) = 1`` and ``N_k`` otherwise.

*Reconstructability* (the current state is determined): ``W_k = A^k N_k``.  For
**any** ``A`` (singular too), ``W_0 = Q^n`` and ``W_{k+1} = A (W_k ∩ ker C)`` when
received, ``A W_k`` when lost.  Proof: if ``y = A^k x`` with ``x ∈ N_k`` and
``C y = 0``, then ``x ∈ N_k ∩ ker(C A^k) = N_{k+1}``, so
``W_k ∩ ker C = A^k N_{k+1}``.  Resolved when ``W_k = {0}``.

*Observability* (``O_σ(k)`` of full column rank, i.e. ``N_k = {0}``): ``A^k N_k``
forgets the part of ``N_k`` killed by ``A^k``, so it is wrong for singular ``A``.
Take the Fitting decomposition ``Q^n = Im A^n ⊕ ker A^n`` (``A`` invertible on the
first summand, nilpotent on the second), let ``P`` be the projection onto
``ker A^n`` along ``Im A^n`` written in a basis of ``ker A^n`` (``s x n``,
``s = dim ker A^n``), and ``Φ_k(x) = (A^k x, P x) ∈ Q^{n+s}``.  ``Φ_k`` is
injective (``P x = 0`` puts ``x`` in ``Im A^n``, where ``A^k`` is injective), and
``Φ_{k+1} = (A ⊕ I_s) Φ_k``.  Hence ``G_k = Φ_k(N_k)`` obeys the time-invariant
recursion ``G_0 = Im [I_n; P]``, ``G_{k+1} = (A ⊕ I)(G_k ∩ ker [C 0])`` when
received and ``(A ⊕ I) G_k`` when lost, and ``G_k = {0} ⇔ N_k = {0}``.  For
invertible ``A`` (``s = 0``) this is ``W_k`` and the two modes coincide.

The exploration state is ``(G, q)`` with ``q`` the DoS-model state, keyed by the
canonical RREF basis of ``G`` (:attr:`verify.exact.subspaces.Subspace.key`), so equal
states reached by different prefixes (or at different times) are merged.

Termination
-----------
*Layers.*  ``layer_d`` is the set of unresolved states reached by an admissible
prefix of length exactly ``d``; ``layer_{d+1}`` is the set of unresolved
successors.  If ``layer_d`` is nonempty and ``layer_{d+1}`` empty, the worst-case
time is ``d + 1`` (every admissible prefix extends to an admissible pattern:
:func:`verify.dos.models.trim`, or "append ones" for :class:`~verify.dos.models.DosConstraints`).

*Observable case: a finite DAG.*  If every admissible σ resolves, the tree of
unresolved admissible prefixes is finitely branching without infinite branch,
hence finite by König's lemma, of depth ``k_e - 1``; the reachable unresolved
states are therefore finitely many, and a cycle among them would give an
infinite unresolved admissible σ, so they form a DAG and the layers empty at
``d = k_e``.  No horizon is needed.

*A reachable cycle of unresolved states means not resolved* (pump it).  For
bounded runs the converse holds too, so the exploration also stops in the
unobservable case: by the DESIGN facts 3-4 (``verify.observability.decide``), an unresolved
plant has an unresolved admissible σ periodic from time 0 with some period
``p'`` (a multiple of the eigenvalue-ratio period).  Along it ``N_k`` stabilizes to
``N_∞ = {x : C A^j x = 0 for every received j}``, and ``A^{p'} N_∞ ⊆ N_∞``
(shift the received times), so ``W_{k+p'} ⊆ W_k``: the decreasing chain stops at
a nonzero ``W`` with ``W_{k+p'} = W_k`` -- a reachable cycle.  (For singular
``A`` in observability mode with ``ϖ >= 1`` the doom test below fires at depth
1.)  Cycles are looked for each time the explored graph has doubled and when a
layer brings no new state, so the extra work is linear in the graph.

*Doomed states.*  With ``N_uo`` the unobservable subspace of ``(C, A)`` put
``Z = N_uo ∩ Im A^n`` (reconstructability) or ``Z = (N_uo ∩ Im A^n) ⊕ Q^s``
(observability).  A nonzero ``g ∈ G ∩ Z`` satisfies ``[C 0] g = 0`` and stays
nonzero in ``Z`` under ``A ⊕ I``, so such a state is never resolved, whatever
follows: the exploration stops there.

For other models (sliding windows, periodic patterns, the averaged counter
model) a horizon may be needed when the answer is "not resolved"; the
exploration then reports a prefix still unresolved after ``H`` steps.

Dominance for bounded runs: essential receptions
-------------------------------------------------
The updates ``W ↦ A(W ∩ ker C)`` and ``W ↦ A W`` (and their Fitting versions) are
monotone, so a state ``(W, r)`` dominates ``(W', r')`` when ``W ⊇ W'`` and
``r <= r'`` (``r`` the current run of losses): every admissible continuation of
``(W', r')`` is admissible from ``(W, r)``, and along it the subspaces stay nested,
so ``(W, r)`` stays unresolved at least as long.  The exploration uses the rule in
the form that needs no comparison of subspaces.  Call a reception of an admissible
prefix *removable* when turning it into a loss leaves every run of losses
``<= ϖ`` (the trailing run included), and *essential* otherwise.

*Lemma 1 (dominated prefixes).*  If ``w'`` is ``w`` with a removable reception
turned into a loss, then ``w'`` is admissible, reaches ``(W', r')`` with
``W' ⊇ W`` (fewer rows in ``O_σ(k)``: ``ker O_{w'} ⊇ ker O_w``), and ``r' = r``
unless the removed reception was the last one.  So ``w`` is unresolved only if
``w'`` is, and the longest unresolved admissible prefixes include one, ``w*``,
without removable receptions (remove them one at a time: the length stays the
same and every step keeps it unresolved).  ∎

*The automaton.*  Let ``E`` be the set of admissible prefixes in which every
reception **except the last** is essential.  ``E`` is closed under prefixes (a
reception that is not the last of a prefix has the same runs before and after it
in the prefix as in the whole word) and contains ``w*``.  A reception followed by
another is essential iff its run before, ``a``, and its run after, ``b``, satisfy
``a + b + 1 > ϖ`` (the merged run would be ``a + 1 + b``; for the first
reception ``a`` is the run of leading losses).  So ``E`` is recognised by
:class:`EssentialReceptions`, with states ``(a, r)``: a loss is allowed when
``r < ϖ`` (to ``(a, r + 1)``), a reception when ``a + r + 1 > ϖ`` (to ``(r, 0)``:
the reception just made becomes the last); the start ``(ϖ, 0)`` allows the first
reception after any leading run.  Every state can continue forever (lose up to
``ϖ`` times, then receive: ``a + ϖ + 1 > ϖ``).

*Theorem 1.*  Exploring the product of the plant with :class:`EssentialReceptions`
instead of the bounded-runs automaton gives the same verdict and the same worst
time, and every reported pattern is an admissible pattern of the plant with the
stated property.  Proof: the explored prefixes are admissible prefixes, so a
pattern reported as attaining ``T``, a lasso or a doomed prefix is one of the plant
(the doom and cycle tests are properties of the plant's states ``(G, r)``, and a
cycle of ``(G, a, r)`` states is a cycle of ``(G, r)`` states).  By Lemma 1 the
longest unresolved admissible prefix has the same length in ``E``, so the layers
empty at the same depth, and an unresolved plant has unresolved prefixes of every
length in ``E``.  Termination when unresolved (the layers never empty): by DESIGN
facts 3-4 some residue set ``R ∋ 0`` with cyclic gaps ``<= ϖ + 1`` hides a nonzero
``x`` (of ``Im A^n`` in reconstructability mode): ``C A^{a + Lt} x = 0`` for
``a ∈ R``, ``t >= 0``.  Take a multiple ``L'`` of ``L`` with ``L' > ϖ + 1`` and
``R' = {a ∈ Z_{L'} : a mod L ∈ R}``, and remove residues from ``R'`` while its
cyclic gaps stay ``<= ϖ + 1``: ``x`` stays hidden (``C A^{a + L't} x = 0`` for every
remaining ``a``), a minimal set has at least two residues (one residue would leave
a gap ``L' > ϖ + 1``), and in it every residue is essential: removing it would merge
two gaps with ``g_1 + g_2 > ϖ + 1``, i.e. runs ``(g_1 - 1) + (g_2 - 1) + 1 > ϖ``.
Let ``σ_R`` receive at the times ``≡ R' mod L'`` and start it right after one of its
receptions ``a_0``: ``σ'(k) = σ_R(k + a_0 + 1)`` hides ``x' = A^{a_0 + 1} x ≠ 0``
(``A`` is invertible on the space ``x`` lives in).  Its leading run is a whole
cyclic run, so every reception of ``σ'`` that is followed by another is essential:
``σ'`` lies in ``E``.  It is periodic, so its states ``(a, r)`` are periodic after
the first reception, and the chain ``W_{k + L'} ⊆ W_k`` (see *Termination*) stops at
a nonzero ``W``: a reachable cycle of the explored graph.  (Singular ``A`` in observability mode with ``ϖ >= 1``
is doomed at depth 1 as before: the first loss is allowed in ``E``.)  ∎

In a generic single-output plant ``E`` keeps exactly the maximal states of every
layer of the bounded-runs exploration (``tests/benchmarks/bench_explore.py`` compares with
the pairwise filter "larger subspace, run not longer" on the full layers: the same states
in every layer for ``n = 4, 6``); for ``n = 8``, ``ϖ = 4`` the layered exploration of
``E`` has 16,475 states instead of 97,660, and the post-reception states below are 3,295.

Post-reception states modulo a prime (bounded runs, invertible ``A``)
---------------------------------------------------------------------
For invertible ``A`` a loss never resolves (``W ↦ A W`` keeps the dimension), so
only the states right after a reception, and the start, need to be stored: from
``(W, a)`` (``a`` the run before that reception; ``ϖ`` at the start) the next
reception after ``j`` losses (``max(0, ϖ - a) <= j <= ϖ``, essential receptions)
gives ``(A^{j+1}(W ∩ A^{-j} ker C), j)``, an edge of length ``j + 1``.  Let
``t_max`` be the largest time at which an unresolved such state is reached (0 for
the start).  *Claim:* the worst time is ``t_max + ϖ + 1``, attained by the path to
that state followed by ``ϖ`` losses and a reception.  The longest unresolved
prefix of ``E`` (by Theorem 1, of any admissible prefix) is the path to some
reached state (its last reception, or the start) followed by at most ``ϖ`` losses; from
every state ``ϖ`` losses and then a reception are allowed (``a + ϖ + 1 > ϖ``), and that
reception resolves, since otherwise it would reach an unresolved state later than
``t_max``.  ∎  The reached states are processed in increasing time (edges have length
``>= 1``), equal ``(W, a)`` merged; a cycle of them (found as in *Termination*)
means unresolved.  Over ``F_p`` below there are finitely many states, so the run
ends, with no state left to process or with a cycle.

*Arithmetic modulo a prime, with an exact confirmation.*  Scale ``A = A'/D`` and
``C = C'/E`` to integer matrices (same subspaces) and run the recursion over
``F_p`` with ``A' mod p`` invertible.  Over any field ``W_k = A'^k N_k`` with
``N_k = ker O'_σ(k)`` (the proof of *Time-invariant state* uses no property of Q),
so ``W_k^{(p)} = {0}`` iff ``rank_p O'_σ(k) = n``, which implies ``rank_Q = n``:
*every pattern resolves over Q no later than over F_p*, so the worst time over Q
is at most the one over F_p, ``T_p``.  The pattern ``w`` attaining ``T_p`` is then
checked over Q: if ``O_{w[:T_p - 1]}`` has rank ``< n`` over Q, the worst time over
Q is ``T_p`` and ``w`` attains it (it resolves by ``T_p`` over Q as every pattern
does).  Otherwise (``p`` divides some minor: a *bad prime*), or when the run over
``F_p`` finds a cycle, the next prime is tried and then the exact layered
exploration over Q decides.  Subspaces are kept as ``n x n`` canonical reduced row
echelon forms (zero rows below), hashed by a fixed random linear form and compared
exactly.  Used when ``A`` is invertible, ``(C, A)`` is observable (otherwise the
start is doomed), and no horizon, graph or ``prune=False`` is asked for.

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> from verify.dos.models import bounded_runs
>>> R = exact_matrix([["3/5", "-4/5"], ["4/5", "3/5"]]); C = exact_matrix([[1, 0]])
>>> r = worst_case_time(R, C, bounded_runs(3))
>>> r.worst_case_time, r.worst_case_pattern, r.resolved
(8, '00010001', True)
>>> A = exact_matrix([[0, 1, 0], [0, 0, 1], [1, 0, 0]]); C3 = exact_matrix([[1, 0, 0]])
>>> s = worst_case_time(A, C3, bounded_runs(1))       # ex:cycle: attack at 0, 3, 6, ...
>>> s.resolved, s.unresolved_reason, s.unresolved_pattern, s.cycle_length
(False, 'cycle', '011011', 3)
"""

from __future__ import annotations

import random
import time
from array import array
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Hashable, Sequence

import flint
import networkx as nx

from verify.runtime.budget import check_memory, checkpoint, memory_limit_bytes, time_limit
from verify.dos.consecutive import (ConsecutiveResult, ProgressCallback, check_budget_args,
                                consecutive_worst_time)
from verify.dos.models import DosConstraints, as_model
from verify.runtime.errors import BudgetExhausted, InputError, InvalidArgument, NotObservableError
from verify.exact.matrices import hstack, identity, matrix_power, nullspace, rank, vstack, zero_matrix
from verify.observability.primitives import (MODES, check_pair, observability_index, sigma_observability_matrix,
                                  unobservable_subspace)
from verify.exact.subspaces import Subspace, image

__all__ = [
    "PRIMES",
    "WorstCaseResult",
    "EssentialReceptions",
    "bounded_runs_varpi",
    "worst_case_time",
    "averaged_worst_case_time",
    "unresolved_certificate",
]


@dataclass(frozen=True)
class WorstCaseResult:
    """Outcome of :func:`worst_case_time`.

    Attributes
    ----------
    worst_case_time : int or None
        Length of the shortest prefix after which the property holds, maximized
        over admissible σ; None when some pattern is not resolved.
    worst_case_pattern : str or None
        A 0/1 prefix of that length attaining it.
    resolved : bool
        True when every admissible pattern is resolved.
    unresolved_pattern : str or None
        When not resolved: for ``"cycle"`` a prefix whose last ``cycle_length`` bits
        repeat forever without resolution; for ``"doomed"`` a prefix after which
        every admissible continuation stays unresolved; for ``"horizon"`` an
        admissible prefix of length ``horizon`` still unresolved.
    unresolved_reason : {"cycle", "doomed", "horizon"} or None
    cycle_length : int or None
    states : int
        Distinct states created: ``(G, q)`` of the layered exploration, or the
        post-reception states ``(W, a)`` of the exploration modulo a prime.
    depth : int
        Layers explored (the last time at which an unresolved prefix was seen).
    seconds : float
    mode, model : str
    horizon : int or None
    method : str
        How it was computed: ``"layers over Q"`` (with ``", essential receptions"``
        for bounded runs, ``", dominance"`` when layers were pruned) or
        ``"post-reception states modulo p = ..., confirmed over Q"``.
    graph : networkx.DiGraph or None
        The explored state graph when requested (``keep_graph=True``).
    """

    worst_case_time: int | None
    worst_case_pattern: str | None
    resolved: bool
    unresolved_pattern: str | None
    unresolved_reason: str | None
    cycle_length: int | None
    states: int
    depth: int
    seconds: float
    mode: str
    model: str
    horizon: int | None
    method: str = "layers over Q"
    graph: nx.DiGraph | None = field(default=None, compare=False, repr=False)

    def __repr__(self) -> str:
        if self.resolved:
            what = f"worst time {self.worst_case_time} by {self.worst_case_pattern}"
        else:
            what = f"unresolved ({self.unresolved_reason}: {self.unresolved_pattern})"
        return f"WorstCaseResult({what}, {self.mode}, {self.model})"

    def to_dict(self) -> dict:
        """JSON-ready dict (without the graph)."""
        return {
            "mode": self.mode, "model": self.model,
            "worst_case_time": self.worst_case_time, "worst_case_pattern": self.worst_case_pattern,
            "resolved": self.resolved, "unresolved_pattern": self.unresolved_pattern,
            "unresolved_reason": self.unresolved_reason, "cycle_length": self.cycle_length,
            "horizon": self.horizon, "states": self.states, "depth": self.depth,
            "method": self.method, "seconds": round(self.seconds, 6),
        }


# -- the essential-receptions automaton (dominance for bounded runs) -------------------


class EssentialReceptions:
    """At most ``ϖ`` consecutive losses, every reception but the last essential (module docstring).

    The sub-automaton of the bounded-runs automaton that :func:`worst_case_time`
    explores (Theorem 1): state ``(a, r)`` with ``r`` the current run of losses and
    ``a`` the run before the last reception (``ϖ`` before the first one).  It has the
    :class:`verify.dos.models.DosModel` interface, and its :meth:`describe` is that of
    :func:`verify.dos.models.bounded_runs`: the admissible patterns are the same.

    Examples
    --------
    >>> E = EssentialReceptions(2)
    >>> E.start, E.successors((2, 0)), E.successors((0, 1))    # after 1 0: receive again? no
    ((2, 0), ((0, (2, 1)), (1, (0, 0))), ((0, (0, 2)),))
    >>> E.dominates((2, 1), (1, 1)), E.dominates((2, 0), (2, 1))
    (True, False)

    References
    ----------
    ``assump:consecutiveDOS``; DESIGN wave-2 note "Dominance in worst-time exploration".
    """

    def __init__(self, varpi: int):
        if isinstance(varpi, bool) or not isinstance(varpi, int) or varpi < 0:
            raise InvalidArgument(f"varpi must be an int >= 0, got {varpi!r}")
        self.varpi = varpi
        self.start = (varpi, 0)

    def successors(self, state: tuple[int, int]) -> tuple[tuple[int, tuple[int, int]], ...]:
        """``((bit, next_state), ...)``, losses first."""
        a, r = state
        out = []
        if r < self.varpi:
            out.append((0, (a, r + 1)))
        if a + r + 1 > self.varpi:
            out.append((1, (r, 0)))
        return tuple(out)

    def dominates(self, s: tuple[int, int], t: tuple[int, int]) -> bool:
        """Same run, a run before the last reception at least as long: every continuation of ``t`` is one of ``s``."""
        return s[1] == t[1] and s[0] >= t[0]

    def describe(self) -> str:
        return f"bounded_runs(varpi={self.varpi})"

    def state_label(self, state: tuple[int, int]) -> str:
        return f"run {state[1]} (before the last reception {state[0]})"


def bounded_runs_varpi(model: Any) -> int | None:
    """``ϖ`` when ``model`` is the bounded-runs model (:func:`verify.dos.models.bounded_runs`, or
    :class:`~verify.dos.models.DosConstraints` with ``varpi`` only), else None.

    >>> from verify.dos.models import bounded_runs, sliding_window
    >>> bounded_runs_varpi(bounded_runs(3)), bounded_runs_varpi(DosConstraints(varpi=2))
    (3, 2)
    >>> bounded_runs_varpi(sliding_window(1, 3)) is None
    True
    """
    m = as_model(model)
    if isinstance(m, DosConstraints):
        return m.varpi if (m.duration is None and m.frequency is None) else None
    if isinstance(m, EssentialReceptions):
        return m.varpi
    graph = getattr(m, "graph", None)
    if graph is not None and graph.graph.get("kind") == "bounded_runs":
        return int(graph.graph["varpi"])
    return None


# -- encoding ------------------------------------------------------------------------


class _Encoding:
    """The time-invariant linear recursion of the module docstring for one mode."""

    def __init__(self, A: flint.fmpq_mat, C: flint.fmpq_mat, mode: str):
        if mode not in MODES:
            raise InputError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        n = check_pair(A, C)
        p = C.nrows()
        self.n = n
        An = matrix_power(A, n)
        im_An = image(An)
        ker_An = nullspace(An)                       # n x s
        s = ker_An.ncols() if mode == "observability" else 0
        N_uo = unobservable_subspace(A, C)
        Z = N_uo & im_An
        self.invertible = ker_An.ncols() == 0
        if s == 0:
            self.T, self.Cx, self.m = A, C, n
            G0 = identity(n)
            Zcols = Z.basis_columns()
        else:
            U = im_An.basis_columns()                 # n x r
            S = hstack([U, ker_An]) if U.ncols() else ker_An
            P_full = S.inv()
            r = U.ncols()
            P = flint.fmpq_mat(s, n, [P_full[r + i, j] for i in range(s) for j in range(n)])
            self.m = n + s
            self.T = vstack([hstack([A, zero_matrix(n, s)]), hstack([zero_matrix(s, n), identity(s)])])
            self.Cx = hstack([C, zero_matrix(p, s)])
            G0 = vstack([identity(n), P])
            zc = Z.basis_columns()
            top = hstack([zc, zero_matrix(n, s)]) if zc.ncols() else zero_matrix(n, s)
            bottom = hstack([zero_matrix(s, zc.ncols()), identity(s)]) if zc.ncols() else identity(s)
            Zcols = vstack([top, bottom])
        self.start = Subspace.from_columns(G0)
        self.Z = Zcols if Zcols.ncols() else None
        self.zdim = Zcols.ncols()

    def step(self, B: flint.fmpq_mat, bit: int) -> Subspace:
        """Successor of the subspace spanned by the columns of ``B``."""
        if bit:
            K = nullspace(self.Cx * B)
            if K.ncols() == 0:
                return Subspace.zero(self.m)
            B = B * K
        return Subspace.from_columns(self.T * B)

    def doomed(self, G: Subspace) -> bool:
        if self.Z is None or G.dim == 0:
            return False
        return rank(hstack([G.basis_columns(), self.Z])) < G.dim + self.zdim


# -- the layered explorer ---------------------------------------------------------------

_RESOLVED = -1

#: New states between two checks of the memory budget (:func:`verify.runtime.budget.check_memory`).
_MEMORY_EVERY = 1024


class _Explorer:
    def __init__(self, enc: _Encoding, model: Any, *, horizon: int | None, max_states: int | None,
                 progress: ProgressCallback | None, prune: bool):
        self.enc, self.model = enc, model
        self.horizon, self.max_states = horizon, max_states
        self.progress, self.prune = progress, prune
        self.ids: dict[tuple, int] = {}
        self.space: list[Any] = []   # basis (or Subspace when pruning); dropped once expanded
        self.qstate: list[Hashable] = []
        self.dims: list[int] = []
        self.doom: list[bool] = []
        self.succ: list[tuple | None] = []
        self.first_depth: list[int] = []
        self.t0 = time.monotonic()
        self.depth = 0
        self.expanded = 0

    def stats(self) -> dict:
        return {"states": len(self.qstate), "depth": self.depth,
                "seconds": round(time.monotonic() - self.t0, 6)}

    def _budget(self) -> None:
        if self.max_states is not None and len(self.qstate) > self.max_states:
            raise BudgetExhausted(f"state budget exhausted: more than {self.max_states} states "
                                  f"(depth {self.depth})", self.stats())
        if len(self.qstate) % _MEMORY_EVERY == 0:
            check_memory(self.stats)

    def node(self, G: Subspace, q: Hashable) -> int:
        if G.dim == 0:
            return _RESOLVED
        key = (_compact_key(G), q)
        i = self.ids.get(key)
        if i is None:
            i = len(self.qstate)
            self.first_depth.append(self.depth + 1 if i else 0)
            self.ids[key] = i
            # keep only the flint basis matrix (compact C storage) unless pruning needs the Subspace
            self.space.append(G if self.prune else G.basis_columns())
            self.qstate.append(q)
            self.dims.append(G.dim)
            self.doom.append(self.enc.doomed(G))
            self.succ.append(None)
            self._budget()
        return i

    def expand(self, i: int) -> tuple:
        out = self.succ[i]
        if out is None:
            checkpoint(self.stats)
            G, q = self.space[i], self.qstate[i]
            B = G.basis_columns() if isinstance(G, Subspace) else G
            cache: dict[int, Subspace] = {}
            out = []
            for bit, q2 in self.model.successors(q):
                if bit not in cache:
                    cache[bit] = self.enc.step(B, bit)
                out.append((bit, self.node(cache[bit], q2)))
            out = tuple(out)
            self.succ[i] = out
            self.expanded += 1
            if not self.prune:
                self.space[i] = None
        return out

    def _subspace(self, i: int) -> Subspace:
        G = self.space[i]
        assert isinstance(G, Subspace)
        return G

    def prune_layer(self, layer: dict[int, tuple]) -> dict[int, tuple]:
        """Drop the states dominated by a kept one (larger or equal subspace, dominating model state)."""
        ids = sorted(layer, key=lambda i: -self.dims[i])
        kept: list[int] = []
        for i in ids:
            checkpoint(self.stats)
            q = self.qstate[i]
            dominated = False
            for j in kept:
                if self.dims[j] >= self.dims[i] and self.model.dominates(self.qstate[j], q) \
                        and self._subspace(i) <= self._subspace(j):
                    dominated = True
                    break
            if not dominated:
                kept.append(i)
        return {i: layer[i] for i in kept}

    def path(self, parents: list, i: int, d: int) -> str:
        """Bits of a prefix of length ``d`` reaching ``i`` through the stored layers.

        ``parents[d]`` is a pair of aligned arrays (node ids of layer ``d``, their
        parents in layer ``d - 1``): 8 bytes per entry, where a dict costs about 100.
        """
        bits = []
        while d > 0:
            nodes, pars = parents[d]
            j = pars[nodes.index(i)]
            bits.append(str(next(b for b, v in self.succ[j] if v == i)))
            i, d = j, d - 1
        return "".join(reversed(bits))

    @staticmethod
    def _frozen_layer(layer: dict[int, tuple]) -> tuple[array, array]:
        return array("q", layer.keys()), array("q", (u for u, _ in layer.values()))

    def find_cycle(self) -> tuple[str, int] | None:
        # dim G never increases along an edge, so a cycle uses dimension-preserving edges only
        found = _find_cycle(self.succ, self.dims, self.stats)
        if found is None:
            return None
        start, loop = found
        bits = "".join(str(b) for b in loop)
        return self._route(start) + bits, len(bits)

    def _route(self, target: int) -> str:
        """Bits of a shortest path from the start (node 0) to ``target`` in the explored graph."""
        back: dict[int, tuple[int, int]] = {0: (-1, -1)}
        queue = [0]
        for u in queue:
            if u == target:
                break
            checkpoint(self.stats)
            for bit, v in self.succ[u] or ():
                if v != _RESOLVED and v not in back:
                    back[v] = (u, bit)
                    queue.append(v)
        bits = []
        while target != 0:
            target, bit = back[target]
            bits.append(str(bit))
        return "".join(reversed(bits))

    def run(self) -> dict:
        start = self.node(self.enc.start, self.model.start)
        if start == _RESOLVED:
            return dict(worst=0, pattern="", resolved=True)
        if self.doom[start]:
            return dict(resolved=False, reason="doomed", upattern="")
        layer: dict[int, tuple] = {start: ()}
        parents: list = [(array("q", [start]), array("q", [-1]))]
        checked_size = 0
        while True:
            checkpoint(self.stats)
            if self.progress is not None:
                self.progress(self.depth, len(self.qstate), len(layer))
            if self.horizon is not None and self.depth >= self.horizon:
                i = next(iter(layer))
                return dict(resolved=False, reason="horizon", upattern=self.path(parents, i, self.depth))
            nxt: dict[int, tuple] = {}
            all_old = True
            for i in layer:
                for bit, j in self.expand(i):
                    if j == _RESOLVED:
                        continue
                    if j not in nxt:
                        nxt[j] = (i, bit)
                        if self.succ[j] is None:
                            all_old = False
                    if self.doom[j]:
                        self.depth += 1
                        parents.append(self._frozen_layer(nxt))
                        return dict(resolved=False, reason="doomed",
                                    upattern=self.path(parents, j, self.depth))
            if not nxt:
                i = next(iter(layer))
                bit = self.succ[i][0][0]
                return dict(worst=self.depth + 1, pattern=self.path(parents, i, self.depth) + str(bit),
                            resolved=True)
            if self.prune:
                nxt = self.prune_layer(nxt)
            self.depth += 1
            parents.append(self._frozen_layer(nxt))
            layer = nxt
            # Look for a cycle when the expanded graph has doubled since the last look, and
            # when a layer holds only expanded states (then everything reachable from it is
            # expanded: a cycle is there now or never).  A layer deeper than the number of
            # states also proves a cycle (a path repeats a state), so the search cannot loop.
            expanded = self.expanded
            all_old = all_old and all(self.succ[j] is not None for j in nxt)
            if expanded >= 2 * max(checked_size, 8) or (all_old and expanded > checked_size) \
                    or self.depth > len(self.qstate):
                checked_size = expanded
                found = self.find_cycle()
                if found is not None:
                    return dict(resolved=False, reason="cycle", upattern=found[0], cycle=found[1])
                if self.depth > len(self.qstate):  # pragma: no cover - would contradict the above
                    raise AssertionError("a layer deeper than the state count without a cycle")

    def export_graph(self) -> nx.DiGraph:
        G = nx.DiGraph(mode=self.enc_mode, model=self.model_name)
        G.add_node("resolved", dim=0, state="", resolved=True, first_depth=-1)
        for i, q in enumerate(self.qstate):
            G.add_node(i, dim=self.dims[i], state=_label(self.model, q), resolved=False,
                       doomed=self.doom[i], first_depth=self.first_depth[i])
        for i, out in enumerate(self.succ):
            if out is None:
                continue
            for bit, j in out:
                G.add_edge(i, "resolved" if j == _RESOLVED else j, sigma=bit)
        return G


def _find_cycle(succ: list, dims: Sequence[int], stats) -> tuple[int, list] | None:
    """A cycle of expanded states along dimension-preserving edges: ``(first state, edge labels)``.

    Iterative three-colour depth-first search over the stored successor lists
    ``succ[u] = ((label, v), ...)`` (no graph copy).
    """
    colour = bytearray(len(succ))          # 0 new, 1 on the stack, 2 done
    for root in range(len(succ)):
        if colour[root] or succ[root] is None:
            continue
        checkpoint(stats)
        colour[root] = 1
        stack = [(root, 0)]
        while stack:
            u, k = stack[-1]
            out = succ[u] or ()
            if k == len(out):
                colour[u] = 2
                stack.pop()
                continue
            stack[-1] = (u, k + 1)
            _, v = out[k]
            if v == _RESOLVED or dims[v] != dims[u] or succ[v] is None:
                continue
            if colour[v] == 1:
                nodes = [w for w, _ in stack]
                at = nodes.index(v)
                return v, [succ[w][kk - 1][0] for w, kk in stack[at:]]
            if colour[v] == 0:
                colour[v] = 1
                stack.append((v, 0))
    return None


def _compact_key(G: Subspace) -> tuple:
    """The RREF basis as ``(denominator, integer entries)``: canonical like ``G.key``, cheaper to
    hash and about a quarter of its memory (small Python ints are shared)."""
    numer, den = G.basis.numer_denom()
    return (int(den), tuple(map(int, numer.entries())))


def _label(model: Any, q: Hashable) -> str:
    f = getattr(model, "state_label", None)
    return f(q) if f is not None else str(q)


# -- post-reception states modulo a prime (bounded runs, invertible A) ----------------------

#: Primes for the modular exploration, tried in order (then the layered exploration over Q).
PRIMES = (2**61 - 1, 2**62 - 57)


class _BadPrime(Exception):
    """The prime divides ``det A'`` (or the run over F_p is not conclusive)."""


class _RunsModP:
    """The post-reception exploration of the module docstring over ``F_p``.

    A state is ``(W, a)``: ``W`` as an ``n x n`` reduced row echelon form over ``F_p``
    (its rows span ``W``, zero rows below), ``a`` the run before its last reception.
    """

    def __init__(self, A: flint.fmpq_mat, C: flint.fmpq_mat, varpi: int, p: int, *,
                 max_states: int | None, progress: ProgressCallback | None):
        n = A.nrows()
        Tt = flint.nmod_mat(A.numer_denom()[0].transpose(), p)        # rows: v ↦ v A'^T
        if Tt.det() == 0:
            raise _BadPrime(p)
        Ct = flint.nmod_mat(C.numer_denom()[0].transpose(), p)
        self.n, self.p, self.varpi = n, p, varpi
        self.CT, self.P = [], []        # (C' A'^j)^T and (A'^{j+1})^T for j = 0..varpi
        power = flint.nmod_mat(n, n, [int(i == j) for i in range(n) for j in range(n)], p)
        for _ in range(varpi + 1):
            checkpoint()
            self.CT.append(power * Ct)
            power = power * Tt
            self.P.append(power)
        rng = random.Random(20261216)
        self.u = flint.nmod_mat(1, n, [rng.randrange(1, p) for _ in range(n)], p)
        self.v = flint.nmod_mat(n, 1, [rng.randrange(1, p) for _ in range(n)], p)
        self.max_states, self.progress = max_states, progress
        self.ids: dict[tuple[int, int], list[int]] = {}
        self.mats: list[flint.nmod_mat] = []
        self.before: array = array("i")       # runs are at most varpi <= 10**6
        self.dims: array = array("i")
        self.succ: list[tuple | None] = []
        self.t0 = time.monotonic()
        self.time = 0
        self.expanded = 0

    def stats(self) -> dict:
        return {"states": len(self.mats), "depth": self.time, "prime": self.p,
                "seconds": round(time.monotonic() - self.t0, 6)}

    def node(self, R: flint.nmod_mat, dim: int, a: int) -> int:
        h = int((self.u * R * self.v)[0, 0])
        bucket = self.ids.setdefault((a, h), [])
        for i in bucket:
            if self.mats[i] == R:
                return i
        i = len(self.mats)
        bucket.append(i)
        self.mats.append(R)
        self.before.append(a)
        self.dims.append(dim)
        self.succ.append(None)
        if self.max_states is not None and i + 1 > self.max_states:
            raise BudgetExhausted(f"state budget exhausted: more than {self.max_states} states "
                                  f"(depth {self.time})", self.stats())
        if (i + 1) % _MEMORY_EVERY == 0:
            check_memory(self.stats)
        return i

    def expand(self, i: int) -> tuple:
        out = self.succ[i]
        if out is None:
            checkpoint(self.stats)
            R, a = self.mats[i], self.before[i]
            kids = []
            for j in range(max(0, self.varpi - a), self.varpi + 1):
                # W ∩ A^{-j} ker C: combinations y R with y (R (C A^j)^T) = 0, then apply A^{j+1}
                X, nullity = (R * self.CT[j]).transpose().nullspace()
                S, dim = ((X.transpose() * R) * self.P[j]).rref()
                kids.append((j, _RESOLVED if dim == 0 else self.node(S, dim, j)))
            out = self.succ[i] = tuple(kids)
            self.expanded += 1
        return out

    def run(self) -> tuple[int, str] | None:
        """``(worst time, attaining pattern)`` over ``F_p``, or None when a cycle was found."""
        n, varpi = self.n, self.varpi
        start = self.node(flint.nmod_mat(n, n, [int(i == j) for i in range(n) for j in range(n)], self.p),
                          n, varpi)
        pending: dict[int, dict[int, tuple[int, int]]] = {0: {start: (-1, 0)}}
        done: dict[int, tuple[array, array, array]] = {}
        last = (0, start)
        checked = 0
        while pending:
            bucket = pending.pop(self.time, None)
            if bucket is not None:
                checkpoint(self.stats)
                if self.progress is not None:
                    self.progress(self.time, len(self.mats), len(bucket))
                last = (self.time, next(iter(bucket)))
                for i in bucket:
                    for j, child in self.expand(i):
                        if child != _RESOLVED:
                            pending.setdefault(self.time + j + 1, {}).setdefault(child, (i, j))
                done[self.time] = (array("q", bucket.keys()), array("q", (u for u, _ in bucket.values())),
                                   array("i", (j for _, j in bucket.values())))
                fresh = len(self.mats) - self.expanded
                if self.expanded >= 2 * max(checked, 8) or (fresh == 0 and self.expanded > checked) \
                        or self.time > (varpi + 1) * (len(self.mats) + 1):
                    checked = self.expanded
                    if _find_cycle(self.succ, self.dims, self.stats) is not None:
                        return None
                    if self.time > (varpi + 1) * (len(self.mats) + 1):  # pragma: no cover
                        raise AssertionError("a path longer than the state count without a cycle")
            self.time += 1
        t, i = last
        bits = []
        while t > 0:
            nodes, parents, runs = done[t]
            k = nodes.index(i)
            bits.append("0" * runs[k] + "1")
            i, t = parents[k], t - runs[k] - 1
        return last[0] + varpi + 1, "".join(reversed(bits)) + "0" * varpi + "1"


def _runs_modulo_primes(A, C, varpi, mode, model_name, *, max_states, progress, holder) -> WorstCaseResult | None:
    """The modular post-reception exploration, confirmed over Q; None when no prime was conclusive."""
    n = A.nrows()
    for p in PRIMES:
        try:
            ex = _RunsModP(A, C, varpi, p, max_states=max_states, progress=progress)
        except _BadPrime:
            continue
        holder["stats"] = ex.stats
        out = ex.run()
        if out is None:
            continue
        worst, pattern = out
        checkpoint(ex.stats)
        # exact confirmation: the prefix of length worst - 1 is unresolved over Q
        prefix = pattern[:worst - 1]
        if prefix and rank(sigma_observability_matrix(A, C, prefix)) >= n:
            continue
        return WorstCaseResult(
            worst_case_time=worst, worst_case_pattern=pattern, resolved=True, unresolved_pattern=None,
            unresolved_reason=None, cycle_length=None, states=len(ex.mats), depth=worst - 1,
            seconds=time.monotonic() - ex.t0, mode=mode, model=model_name, horizon=None,
            method=f"essential receptions, post-reception states modulo p = {p}, confirmed over Q")
    return None


def worst_case_time(A: Any, C: Any = None, model: Any = None, mode: str = "observability",
                    horizon: int | None = None, max_states: int | None = None,
                    timeout: float | None = None, progress: ProgressCallback | None = None,
                    keep_graph: bool = False, prune: bool | None = None) -> WorstCaseResult:
    """Exact worst-case first resolution time over the admissible patterns of a DoS model.

    Parameters
    ----------
    A, C : flint.fmpq_mat or anything :func:`verify.exact.matrices.exact_matrix` accepts
        The plant (``n x n``, ``p x n``), exact; or one system in the place of ``A``
        (:mod:`verify.systems.inputs`), then ``worst_case_time(system, model)``.
    model : networkx.DiGraph, DosConstraints or int
        A DoS automaton or the slack automaton of :class:`~verify.dos.models.DosConstraints`
        (duration, frequency and consecutive bounds); an integer ``ϖ`` means
        :func:`verify.dos.models.bounded_runs` ``(ϖ)``.
    mode : {"observability", "reconstructability"}
        Observability: ``O_σ(k)`` of full column rank.  Reconstructability:
        ``W_k = {0}`` (the current state is determined).
    horizon : int, optional
        Explore at most this many steps; needed for some unresolved answers
        outside bounded runs (see the module docstring).
    max_states, timeout : optional
        Budgets; exceeding one raises :class:`~verify.runtime.errors.BudgetExhausted`
        with ``stats`` = states seen, depth reached, seconds.  ``timeout`` runs the
        whole exploration under :func:`verify.runtime.budget.time_limit` (an enclosing
        limit also applies).
    progress : callable, optional
        ``progress(depth, states, layer_size)`` once per layer (a
        :class:`verify.runtime.progress.ProgressBar` is such a callable).
    keep_graph : bool
        Return the explored state graph in ``result.graph`` (layered exploration).
    prune : bool, optional
        Dominance.  Default (None): bounded runs explore the essential-receptions
        automaton (Theorem 1; post-reception states modulo a prime when ``A`` is
        invertible and ``(C, A)`` observable), :class:`~verify.dos.models.DosConstraints`
        with a duration or frequency bound drop, in each layer, the states dominated
        by another (smaller subspace and a model state with less budget).  ``True``
        also prunes the layers of the other models (bounded runs: as None; a pairwise
        filter there would void the termination proof of Theorem 1); ``False``
        explores every admissible state (the layered exploration of
        ``tests/oracles/layered_explore.py``).

    Returns
    -------
    WorstCaseResult

    References
    ----------
    ``assump:consecutiveDOS`` and Section IV-B3 (``O_σ(k)``; Jungers, Kundu,
    Heemels 2018); ``assump:duration``, ``assump:freq``; ``sec:Lyap_stability``
    (the bound ``T̄_1`` of the zoom-out stage).

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> from verify.dos.models import bounded_runs, periodic
    >>> A = exact_matrix([[2, 0], [0, 3]]); C = exact_matrix([[1, 1]])
    >>> r = worst_case_time(A, C, bounded_runs(2))
    >>> r.worst_case_time, r.worst_case_pattern, r.method        # generic: n (ϖ + 1)
    (6, '001001', 'essential receptions, post-reception states modulo p = 2305843009213693951, confirmed over Q')
    >>> r.states, worst_case_time(A, C, bounded_runs(2), prune=False).states   # post-reception vs all
    (4, 6)
    >>> worst_case_time(A, C, periodic("01")).worst_case_pattern
    '0101'
    >>> from verify.systems.files import load_system
    >>> worst_case_time(load_system("batch_reactor"), 3)          # one system, at most 3 losses
    WorstCaseResult(worst time 8 by 00010001, observability, bounded_runs(varpi=3))
    """
    from verify.dos.models import bounded_runs
    from verify.systems.inputs import system_question

    A, C, model = system_question(A, C, model, name="model")
    if model is None:
        raise InvalidArgument("worst_case_time needs a DoS model (an automaton, DosConstraints or "
                              "an integer varpi)")
    if isinstance(model, int) and not isinstance(model, bool):
        model = bounded_runs(model)
    check_budget_args(horizon, max_states, timeout)
    memory_limit_bytes()                         # a bad DOSBENCH_MAX_MEMORY is bad input now
    m = as_model(model)
    varpi = bounded_runs_varpi(m)
    holder: dict = {}

    def stats() -> dict:
        return holder["stats"]() if "stats" in holder else {"states": 0, "depth": 0}

    with time_limit(timeout, what="worst-time exploration", stats=stats):
        enc = _Encoding(A, C, mode)
        essential = varpi is not None and prune is not False
        if essential and horizon is None and not keep_graph and enc.invertible and enc.Z is None \
                and enc.n > 0:
            fast = _runs_modulo_primes(A, C, varpi, mode, m.describe(), max_states=max_states,
                                       progress=progress, holder=holder)
            if fast is not None:
                return fast
        explored = EssentialReceptions(varpi) if essential else m
        prune_layers = varpi is None and (prune is True or (
            prune is None and isinstance(m, DosConstraints)
            and (m.duration is not None or m.frequency is not None)))
        ex = _Explorer(enc, explored, horizon=horizon, max_states=max_states,
                       progress=progress, prune=prune_layers)
        holder["stats"] = ex.stats
        ex.enc_mode, ex.model_name = mode, m.describe()
        out = ex.run()
        graph = ex.export_graph() if keep_graph else None
    method = "layers over Q" + (", essential receptions" if essential else "") + \
        (", dominance" if prune_layers else "")
    return WorstCaseResult(
        worst_case_time=out.get("worst"), worst_case_pattern=out.get("pattern"),
        resolved=out["resolved"], unresolved_pattern=out.get("upattern"),
        unresolved_reason=out.get("reason"), cycle_length=out.get("cycle"),
        states=len(ex.qstate), depth=ex.depth, seconds=time.monotonic() - ex.t0,
        mode=mode, model=m.describe(), horizon=horizon, method=method, graph=graph)


def unresolved_certificate(A: flint.fmpq_mat, C: flint.fmpq_mat, result: WorstCaseResult
                           ) -> tuple[str, str, list[Fraction]] | None:
    """``(prefix, cycle, x0)`` for an unresolved result: ``σ = prefix · cycle^ω`` and an initial
    state whose received outputs all vanish (``x0 ≠ 0``; for reconstructability ``A^k x0 ≠ 0``
    for every ``k``).

    For ``"cycle"`` the lasso is the result's; for ``"doomed"`` the continuation is ``cycle = "1"``
    (every packet received), admissible after any prefix for bounded runs and sliding windows.
    ``x0`` is found from scratch, not from the exploration: the kernel of the received rows
    ``C A^j`` for ``j < |prefix| + (n + 1) |cycle|`` (after that the rows
    ``C A^{p + o} (A^{|cycle|})^t`` add nothing: Cayley-Hamilton), so the certificate can be
    checked independently (:func:`verify.certify.point.check_certificate`).  None for resolved
    results or the ``"horizon"`` case.

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> from verify.dos.models import bounded_runs
    >>> A = exact_matrix([[0, 1, 0], [0, 0, 1], [1, 0, 0]]); C = exact_matrix([[1, 0, 0]])
    >>> unresolved_certificate(A, C, worst_case_time(A, C, bounded_runs(1)))
    ('011', '011', [Fraction(-1, 1), Fraction(0, 1), Fraction(0, 1)])
    """
    if result.resolved or result.unresolved_reason not in ("cycle", "doomed"):
        return None
    if result.unresolved_reason == "cycle":
        prefix = result.unresolved_pattern[:-result.cycle_length]
        cycle = result.unresolved_pattern[-result.cycle_length:]
    else:
        prefix, cycle = result.unresolved_pattern, "1"
    n = check_pair(A, C)
    word = prefix + cycle * (n + 1)
    rows, CAj = [], flint.fmpq_mat(C)
    for j, ch in enumerate(word):
        checkpoint()
        if j:
            CAj = CAj * A
        if ch == "1":
            rows.append(CAj)
    K = nullspace(vstack(rows, cols=n)) if rows else identity(n)
    An = matrix_power(A, n)
    for c in range(K.ncols()):
        x = flint.fmpq_mat(n, 1, [K[i, c] for i in range(n)])
        if result.mode == "observability" or any(e != 0 for e in (An * x).entries()):
            return prefix, cycle, [Fraction(int(e.p), int(e.q)) for e in x.entries()]
    return None


# -- full rank under the duration/frequency constraints --------------------------------------------------


def averaged_worst_case_time(A: flint.fmpq_mat, C: flint.fmpq_mat, duration: Sequence[Any],
                             frequency: Sequence[Any] | None = None, mode: str = "observability",
                             horizon: int | None = None, max_states: int | None = None,
                             timeout: float | None = None, progress: ProgressCallback | None = None,
                             keep_graph: bool = False) -> tuple[WorstCaseResult, ConsecutiveResult | None]:
    """Worst-case time to full rank (or to ``W = {0}``) under duration (and frequency) bounds.

    Returns the exploration result and the η-consecutive-data result beside it
    (``η`` = observability index of ``(C, A)``; None when ``(C, A)`` is not
    observable).  When ``horizon`` is None, the exact consecutive-data worst time
    ``T_c`` is used as horizon, which is safe: η consecutive received data at
    ``s .. s+η-1`` give ``W_{s+η} = A^{s+η} ker(O A^s) = {0}`` (and ``N_{s+η} = {0}``
    when ``A`` is invertible), so every admissible σ is resolved by ``T_c``.  If no
    such horizon exists (observability of a singular ``A``, or no ``T_c``), a
    horizon must be given.

    References
    ----------
    ``thm:DoS_frequency_duration``, ``thm:DoS_duration``, ``eq:O_def``.

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> A = exact_matrix([[2, 0], [0, 3]]); C = exact_matrix([[1, 1]])
    >>> r, c = averaged_worst_case_time(A, C, (2, "1/10"))
    >>> r.worst_case_time, c.worst_case_time, c.paper_bound
    (4, 6, 7)
    """
    model = DosConstraints(duration=duration, frequency=frequency)
    try:
        eta = observability_index(A, C)
    except NotObservableError:
        eta = None
    consecutive = None
    if eta is not None:
        consecutive = consecutive_worst_time(eta, model.duration, model.frequency,
                                             max_states=max_states, timeout=timeout)
    if horizon is None:
        invertible = A.nrows() == 0 or A.det() != 0
        if consecutive is not None and consecutive.resolved and (mode == "reconstructability" or invertible):
            horizon = consecutive.worst_case_time
        else:
            raise InputError("a horizon is required here: no exact consecutive-data time bounds "
                             "the resolution time (pass --horizon H)")
    result = worst_case_time(A, C, model, mode=mode, horizon=horizon, max_states=max_states,
                             timeout=timeout, progress=progress, keep_graph=keep_graph)
    return result, consecutive
