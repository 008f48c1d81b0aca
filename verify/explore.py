"""Worst-case detection time under DoS: exact exploration of DoS automata.

Layer: ``verify``, above :mod:`verify.subspaces`, :mod:`verify.observability`,
:mod:`verify.dos` (the DoS models) and :mod:`verify.consecutive` (η consecutive
data, which bound the time under the averaged model).  Imports python-flint and
networkx; nothing heavy, and nothing from :mod:`verify.decide` (the exploration
terminates on its own).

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
canonical RREF basis of ``G`` (:attr:`verify.subspaces.Subspace.key`), so equal
states reached by different prefixes (or at different times) are merged.

Termination
-----------
*Layers.*  ``layer_d`` is the set of unresolved states reached by an admissible
prefix of length exactly ``d``; ``layer_{d+1}`` is the set of unresolved
successors.  If ``layer_d`` is nonempty and ``layer_{d+1}`` empty, the worst-case
time is ``d + 1`` (every admissible prefix extends to an admissible pattern:
:func:`verify.dos.trim`, or "append ones" for :class:`~verify.dos.DosConstraints`).

*Observable case: a finite DAG.*  If every admissible σ resolves, the tree of
unresolved admissible prefixes is finitely branching without infinite branch,
hence finite by König's lemma, of depth ``k_e - 1``; the reachable unresolved
states are therefore finitely many, and a cycle among them would give an
infinite unresolved admissible σ, so they form a DAG and the layers empty at
``d = k_e``.  No horizon is needed.

*A reachable cycle of unresolved states means not resolved* (pump it).  For
bounded runs the converse holds too, so the exploration also stops in the
unobservable case: by the DESIGN facts 3-4 (``verify.decide``), an unresolved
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

Examples
--------
>>> from verify.matrices import exact_matrix
>>> from verify.dos import bounded_runs
>>> R = exact_matrix([["3/5", "-4/5"], ["4/5", "3/5"]]); C = exact_matrix([[1, 0]])
>>> r = worst_case_time(R, C, bounded_runs(3))
>>> r.worst_case_time, r.worst_case_pattern, r.resolved
(8, '00010001', True)
>>> A = exact_matrix([[0, 1, 0], [0, 0, 1], [1, 0, 0]]); C3 = exact_matrix([[1, 0, 0]])
>>> s = worst_case_time(A, C3, bounded_runs(1))       # ex:cycle: attack at 0, 3, 6, ...
>>> s.resolved, s.unresolved_reason, s.unresolved_pattern, s.cycle_length
(False, 'cycle', '11011', 3)
"""

from __future__ import annotations

import time
from array import array
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Hashable, Sequence

import flint
import networkx as nx

from verify.consecutive import (ConsecutiveResult, ProgressCallback, check_budget_args,
                                consecutive_worst_time)
from verify.dos import DosConstraints, as_model
from verify.errors import BudgetExhausted, InputError, NotObservableError
from verify.matrices import hstack, identity, matrix_power, nullspace, rank, vstack, zero_matrix
from verify.observability import MODES, check_pair, observability_index, unobservable_subspace
from verify.subspaces import Subspace, image

__all__ = [
    "WorstCaseResult",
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
        Distinct ``(G, q)`` states created.
    depth : int
        Layers explored.
    seconds : float
    mode, model : str
    horizon : int or None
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
    graph: nx.DiGraph | None = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict:
        """JSON-ready dict (without the graph)."""
        return {
            "mode": self.mode, "model": self.model,
            "worst_case_time": self.worst_case_time, "worst_case_pattern": self.worst_case_pattern,
            "resolved": self.resolved, "unresolved_pattern": self.unresolved_pattern,
            "unresolved_reason": self.unresolved_reason, "cycle_length": self.cycle_length,
            "horizon": self.horizon, "states": self.states, "depth": self.depth,
            "seconds": round(self.seconds, 6),
        }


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


# -- the explorer ----------------------------------------------------------------------

_RESOLVED = -1


class _Explorer:
    def __init__(self, enc: _Encoding, model: Any, *, horizon: int | None, max_states: int | None,
                 timeout: float | None, progress: ProgressCallback | None, prune: bool):
        self.enc, self.model = enc, model
        self.horizon, self.max_states, self.timeout = horizon, max_states, timeout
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
        if self.timeout is not None and time.monotonic() - self.t0 > self.timeout:
            raise BudgetExhausted(f"time budget exhausted after {self.timeout} s "
                                  f"({len(self.qstate)} states, depth {self.depth})", self.stats())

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
            if self.timeout is not None:
                self._budget()
        return out

    def _subspace(self, i: int) -> Subspace:
        G = self.space[i]
        assert isinstance(G, Subspace)
        return G

    def prune_layer(self, layer: dict[int, tuple]) -> dict[int, tuple]:
        ids = sorted(layer, key=lambda i: -self.dims[i])
        kept: list[int] = []
        for i in ids:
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
        # dim G never increases along an edge, so a cycle uses dimension-preserving edges only;
        # iterative three-colour DFS over the stored successor lists (no graph copy).
        succ, dims = self.succ, self.dims
        colour = bytearray(len(succ))          # 0 new, 1 on the stack, 2 done
        for root in range(len(succ)):
            if colour[root] or succ[root] is None:
                continue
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
                bit, v = out[k]
                if v == _RESOLVED or dims[v] != dims[u] or succ[v] is None:
                    continue
                if colour[v] == 1:
                    nodes = [w for w, _ in stack]
                    at = nodes.index(v)
                    loop = "".join(str(succ[w][kk - 1][0]) for w, kk in stack[at:])
                    return self._route(v) + loop, len(loop)
                if colour[v] == 0:
                    colour[v] = 1
                    stack.append((v, 0))
        return None

    def _route(self, target: int) -> str:
        """Bits of a shortest path from the start (node 0) to ``target`` in the explored graph."""
        back: dict[int, tuple[int, int]] = {0: (-1, -1)}
        queue = [0]
        for u in queue:
            if u == target:
                break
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
            if self.timeout is not None:
                self._budget()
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


def _compact_key(G: Subspace) -> tuple:
    """The RREF basis as ``(denominator, integer entries)``: canonical like ``G.key``, cheaper to
    hash and about a quarter of its memory (small Python ints are shared)."""
    numer, den = G.basis.numer_denom()
    return (int(den), tuple(map(int, numer.entries())))


def _label(model: Any, q: Hashable) -> str:
    f = getattr(model, "state_label", None)
    return f(q) if f is not None else str(q)


def worst_case_time(A: flint.fmpq_mat, C: flint.fmpq_mat, model: Any, mode: str = "observability",
                    horizon: int | None = None, max_states: int | None = None,
                    timeout: float | None = None, progress: ProgressCallback | None = None,
                    keep_graph: bool = False, prune: bool | None = None) -> WorstCaseResult:
    """Exact worst-case first resolution time over the admissible patterns of a DoS model.

    Parameters
    ----------
    A, C : flint.fmpq_mat
        The plant (``n x n``, ``p x n``), exact.
    model : networkx.DiGraph or DosConstraints
        A DoS automaton or the slack automaton of :class:`~verify.dos.DosConstraints`
        (duration, frequency and consecutive bounds).
    mode : {"observability", "reconstructability"}
        Observability: ``O_σ(k)`` of full column rank.  Reconstructability:
        ``W_k = {0}`` (the current state is determined).
    horizon : int, optional
        Explore at most this many steps; needed for some unresolved answers
        outside bounded runs (see the module docstring).
    max_states, timeout : optional
        Budgets; exceeding one raises :class:`~verify.errors.BudgetExhausted`
        with ``stats`` = states seen, depth reached, seconds.
    progress : callable, optional
        ``progress(depth, states, layer_size)`` once per layer.
    keep_graph : bool
        Return the explored state graph in ``result.graph``.
    prune : bool, optional
        Drop, in each layer, states dominated by another (smaller subspace and a
        model state with less budget).  Default: on for :class:`~verify.dos.DosConstraints`
        with a duration or frequency bound (infinitely many slack states).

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
    >>> from verify.matrices import exact_matrix
    >>> from verify.dos import bounded_runs, periodic
    >>> A = exact_matrix([[2, 0], [0, 3]]); C = exact_matrix([[1, 1]])
    >>> worst_case_time(A, C, bounded_runs(2)).worst_case_time      # generic: n (ϖ + 1)
    6
    >>> worst_case_time(A, C, periodic("01")).worst_case_pattern
    '0101'
    """
    check_budget_args(horizon, max_states, timeout)
    enc = _Encoding(A, C, mode)
    m = as_model(model)
    if prune is None:
        prune = isinstance(m, DosConstraints) and (m.duration is not None
                                                   or m.frequency is not None)
    ex = _Explorer(enc, m, horizon=horizon, max_states=max_states, timeout=timeout,
                   progress=progress, prune=prune)
    ex.enc_mode, ex.model_name = mode, m.describe()
    out = ex.run()
    graph = ex.export_graph() if keep_graph else None
    return WorstCaseResult(
        worst_case_time=out.get("worst"), worst_case_pattern=out.get("pattern"),
        resolved=out["resolved"], unresolved_pattern=out.get("upattern"),
        unresolved_reason=out.get("reason"), cycle_length=out.get("cycle"),
        states=len(ex.qstate), depth=ex.depth, seconds=time.monotonic() - ex.t0,
        mode=mode, model=m.describe(), horizon=horizon, graph=graph)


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
    checked independently (:func:`verify.certificates.check_certificate`).  None for resolved
    results or the ``"horizon"`` case.

    Examples
    --------
    >>> from verify.matrices import exact_matrix
    >>> from verify.dos import bounded_runs
    >>> A = exact_matrix([[0, 1, 0], [0, 0, 1], [1, 0, 0]]); C = exact_matrix([[1, 0, 0]])
    >>> unresolved_certificate(A, C, worst_case_time(A, C, bounded_runs(1)))
    ('11', '011', [Fraction(0, 1), Fraction(0, 1), Fraction(-1, 1)])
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
    >>> from verify.matrices import exact_matrix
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
