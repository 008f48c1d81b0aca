"""DoS models as automata over received (1) / lost (0) packets, exactly.

Layer: ``verify`` exact primitives, beside :mod:`verify.observability`; imports
networkx and the standard library only (no matrices).  Used by
:mod:`verify.explore`.

Notation: a DoS pattern is a word ``σ(0) σ(1) ...`` over ``{0, 1}`` with
``σ(k) = 1`` when the packet sent at time ``k`` is received and ``0`` when it is
lost (the paper's ``σ`` of Section IV-B3).

Two kinds of model
------------------
*Finite automata* are :class:`networkx.DiGraph` objects: every edge carries the
attribute ``sigma`` (0 or 1), ``graph.graph["start"]`` names the start node and
``graph.graph["model"]`` describes the model.  A word is admissible when it labels
a path from the start node that can be continued forever (:func:`trim` removes the
nodes from which it cannot).  Builders:

* :func:`bounded_runs` -- at most ``ϖ`` consecutive losses (``assump:consecutiveDOS``);
* :func:`periodic` -- one fixed periodic pattern;
* :func:`sliding_window` -- at most ``d`` losses in any ``w`` consecutive steps.

The *averaged model* :class:`AveragedModel` is the paper's
``Φ_d(k) <= Π_d + ν_d k`` (``assump:duration``, ``eq:DOSduration``) and optionally
``Φ_f(k) <= Π_f + ν_f k`` (``assump:freq``, ``eq:DOSfrequency``) for **every**
``k >= 0``, with exact rationals.  ``Φ_d(k)`` counts the lost steps on ``[0, k)``
and ``Φ_f(k)`` the DoS intervals (maximal runs of losses) that *start* on
``[0, k)``.  It is an infinite-state counter automaton whose state is the
*slack* ``s_d(k) = Π_d + ν_d k - Φ_d(k)`` (and ``s_f(k)`` likewise) plus one bit
"the last step was lost" (a loss right after a loss starts no new interval).
The slack state is time-invariant: ``s_d(k+1) = s_d(k) + ν_d - [σ(k) = 0]``, and
``σ`` is admissible iff every slack stays ``>= 0``.  Because ``ν >= 0``, a
received step never hurts, so every admissible prefix extends to an admissible
infinite pattern (append ones).

Both kinds expose the same small interface (:func:`as_model`): ``start``,
``successors(state) -> ((bit, state), ...)`` and ``dominates(a, b)`` (``a`` allows
at least every continuation that ``b`` allows).

Examples
--------
>>> from verify.automata import bounded_runs, is_admissible, count_admissible, averaged
>>> G = bounded_runs(2)
>>> is_admissible(G, "1001001"), is_admissible(G, "10001")
(True, False)
>>> count_admissible(G, 4)      # words of length 4 without '000'
13
>>> M = averaged((2, "1/10"), (1, "1/10"))
>>> is_admissible(M, "1100111"), is_admissible(M, "11001110")
(True, False)
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Hashable, Protocol, Sequence

import networkx as nx

from verify.errors import InputError, InvalidArgument
from verify.numbers import format_rational, parse_rational

__all__ = [
    "DosModel",
    "AutomatonModel",
    "AveragedModel",
    "bounded_runs",
    "periodic",
    "sliding_window",
    "averaged",
    "trim",
    "as_model",
    "parse_pattern",
    "is_admissible",
    "count_admissible",
    "duration_count",
    "frequency_count",
    "MAX_WINDOW",
]

MAX_WINDOW = 20
"""Largest window ``w`` accepted by :func:`sliding_window` (it has up to ``2^(w-1)`` nodes)."""


class DosModel(Protocol):
    """What :mod:`verify.explore` needs from a DoS model."""

    start: Hashable

    def successors(self, state: Hashable) -> tuple[tuple[int, Hashable], ...]: ...

    def dominates(self, a: Hashable, b: Hashable) -> bool: ...

    def describe(self) -> str: ...


def parse_pattern(pattern: str | Sequence[int], name: str = "pattern") -> str:
    """A 0/1 word as a string (``"0110"``); lists of 0/1 are accepted.

    >>> parse_pattern([0, 1, 1])
    '011'
    """
    if isinstance(pattern, str):
        text = pattern.strip()
        if any(ch not in "01" for ch in text):
            raise InputError(f"{name} must be a string over {{0, 1}}, got {pattern!r}")
        return text
    out = []
    for bit in pattern:
        if isinstance(bit, bool) or bit not in (0, 1) or isinstance(bit, float):
            raise InputError(f"{name} entries must be 0 or 1, got {bit!r}")
        out.append(str(int(bit)))
    return "".join(out)


def _int_arg(value: Any, name: str, minimum: int = 0, maximum: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise InvalidArgument(f"{name} must be an int, got {value!r}")
    if value < minimum:
        raise InputError(f"{name} must be >= {minimum}, got {value}")
    if maximum is not None and value > maximum:
        raise InputError(f"{name} must be <= {maximum}, got {value}")
    return value


# -- finite automata --------------------------------------------------------------


def bounded_runs(varpi: int) -> nx.DiGraph:
    """At most ``varpi`` consecutive losses (``assump:consecutiveDOS``).

    Node ``r`` is the length of the current run of losses (``0 <= r <= varpi``);
    start ``0``.  ``σ(0)`` may be 0.

    Parameters
    ----------
    varpi : int
        ``ϖ >= 0``; ``ϖ = 0`` means every packet is received.

    Returns
    -------
    networkx.DiGraph
        Edges ``r -> 0`` (sigma 1) and ``r -> r + 1`` (sigma 0, when ``r < varpi``).

    References
    ----------
    ``assump:consecutiveDOS``.

    Examples
    --------
    >>> G = bounded_runs(1)
    >>> sorted(G.edges(data="sigma"))
    [(0, 0, 1), (0, 1, 0), (1, 0, 1)]
    >>> G.graph["start"], G.graph["model"]
    (0, 'bounded_runs(varpi=1)')
    """
    varpi = _int_arg(varpi, "varpi", 0, 10**6)
    G = nx.DiGraph(start=0, model=f"bounded_runs(varpi={varpi})", kind="bounded_runs", varpi=varpi)
    for r in range(varpi + 1):
        G.add_node(r, run=r)
    for r in range(varpi + 1):
        G.add_edge(r, 0, sigma=1)
        if r < varpi:
            G.add_edge(r, r + 1, sigma=0)
    return G


def periodic(pattern: str | Sequence[int]) -> nx.DiGraph:
    """The single periodic pattern ``pattern pattern pattern ...``.

    Node ``i`` is the phase ``k mod p``; start ``0``.

    Examples
    --------
    >>> G = periodic("110")
    >>> sorted(G.edges(data="sigma"))
    [(0, 1, 1), (1, 2, 1), (2, 0, 0)]
    """
    word = parse_pattern(pattern)
    if not word:
        raise InputError("periodic pattern must not be empty")
    p = len(word)
    G = nx.DiGraph(start=0, model=f"periodic({word})", kind="periodic", pattern=word)
    for i in range(p):
        G.add_node(i, phase=i)
    for i, ch in enumerate(word):
        G.add_edge(i, (i + 1) % p, sigma=int(ch))
    return G


def sliding_window(d: int, w: int) -> nx.DiGraph:
    """At most ``d`` losses in any ``w`` consecutive steps.

    A node is the string of the last ``max(w - 1, 1)`` bits, the time before 0
    padded with ones (ones cost nothing, so a prefix is admissible exactly when
    every window inside it, full or cut at time 0, holds at most ``d`` zeros).
    Only nodes reachable from the start ``"1" * max(w - 1, 1)`` are built.

    Parameters
    ----------
    d : int
        ``0 <= d``; ``d >= w`` means no constraint.
    w : int
        ``1 <= w <= MAX_WINDOW``.

    Examples
    --------
    >>> G = sliding_window(1, 3)      # at most one loss in any 3 steps
    >>> G.graph["start"], sorted(G.nodes)
    ('11', ['01', '10', '11'])
    """
    w = _int_arg(w, "w", 1, MAX_WINDOW)
    d = _int_arg(d, "d", 0, 10**6)
    m = max(w - 1, 1)
    start = "1" * m
    G = nx.DiGraph(start=start, model=f"sliding_window(d={d}, w={w})", kind="sliding_window",
                   d=d, w=w)
    G.add_node(start)
    stack = [start]
    while stack:
        u = stack.pop()
        for bit in "10":
            window = (u + bit)[-w:]
            if window.count("0") > d:
                continue
            v = (u + bit)[-m:]
            if v not in G:
                G.add_node(v)
                stack.append(v)
            G.add_edge(u, v, sigma=int(bit))
    return G


def trim(graph: nx.DiGraph) -> nx.DiGraph:
    """The sub-automaton of nodes reachable from the start that have an infinite future.

    A node is kept when some path from it reaches a cycle, so every word read on
    the trimmed graph continues forever (an *admissible prefix*).

    Raises
    ------
    InputError
        When the start node has no infinite future (no admissible pattern at all).

    Examples
    --------
    >>> import networkx as nx
    >>> G = nx.DiGraph(start="a"); G.add_edge("a", "a", sigma=1); G.add_edge("a", "dead", sigma=0)
    >>> sorted(trim(G).nodes)
    ['a']
    """
    _check_automaton(graph)
    start = graph.graph["start"]
    reach = nx.descendants(graph, start) | {start}
    H = graph.subgraph(reach)
    cyclic = set()
    for comp in nx.strongly_connected_components(H):
        if len(comp) > 1 or any(H.has_edge(u, u) for u in comp):
            cyclic |= comp
    live = set(cyclic)
    for u in cyclic:
        live |= nx.ancestors(H, u)
    if start not in live:
        raise InputError(f"DoS model {graph.graph.get('model', '?')}: no admissible infinite pattern")
    out = graph.subgraph(live).copy()
    out.graph.update(graph.graph)
    return out


def _check_automaton(graph: Any) -> None:
    if not isinstance(graph, nx.DiGraph) or graph.is_multigraph():
        raise InvalidArgument(f"a DoS automaton must be a networkx.DiGraph, got {type(graph).__name__}")
    if "start" not in graph.graph or graph.graph["start"] not in graph:
        raise InputError("DoS automaton: graph.graph['start'] must name a node")
    for u, v, bit in graph.edges(data="sigma"):
        if bit not in (0, 1) or isinstance(bit, bool):
            raise InputError(f"DoS automaton: edge {u!r} -> {v!r} has sigma={bit!r}, expected 0 or 1")


class AutomatonModel:
    """A trimmed finite automaton seen through the :class:`DosModel` interface.

    Examples
    --------
    >>> M = AutomatonModel(bounded_runs(1))
    >>> M.start, M.successors(0)
    (0, ((0, 1), (1, 0)))
    """

    def __init__(self, graph: nx.DiGraph):
        self.graph = trim(graph)
        self.start = self.graph.graph["start"]
        self._succ = {u: tuple(sorted(((bit, v) for _, v, bit in self.graph.out_edges(u, data="sigma")),
                                      key=lambda e: (e[0], str(e[1]))))
                      for u in self.graph}

    def successors(self, state: Hashable) -> tuple[tuple[int, Hashable], ...]:
        return self._succ[state]

    def dominates(self, a: Hashable, b: Hashable) -> bool:
        return a == b

    def describe(self) -> str:
        return str(self.graph.graph.get("model", "automaton"))

    def state_label(self, state: Hashable) -> str:
        return str(state)


# -- the averaged duration/frequency model ---------------------------------------------


def _pair(value: Any, name: str, nu_max: Fraction) -> tuple[Fraction, Fraction]:
    if isinstance(value, str) or not isinstance(value, Sequence) or len(value) != 2:
        raise InvalidArgument(f"{name} must be a pair (Pi, nu), got {value!r}")
    Pi = parse_rational(value[0], f"{name} Pi")
    nu = parse_rational(value[1], f"{name} nu")
    if Pi < 0:
        raise InputError(f"{name}: Pi must be >= 0, got {format_rational(Pi)}")
    if not 0 <= nu <= nu_max:
        raise InputError(f"{name}: nu must lie in [0, {format_rational(nu_max)}], got {format_rational(nu)}")
    return Pi, nu


@dataclass(frozen=True)
class AveragedModel:
    """``Φ_d(k) <= Π_d + ν_d k`` and optionally ``Φ_f(k) <= Π_f + ν_f k``, for every ``k``.

    State: ``(s_d, s_f, lost)`` -- the exact slacks (``s_f`` is None without a
    frequency bound) and whether the last step was lost.  The start state is
    ``(Π_d, Π_f, False)``: a loss at time 0 starts an interval.

    Dominance: ``a`` dominates ``b`` when both slacks are at least as large and
    ``a.lost >= b.lost`` (after a loss, another loss costs no frequency).  Every
    bit allowed from ``b`` is allowed from ``a`` and leads to a state dominating
    ``b``'s successor, so ``a``'s futures contain ``b``'s.

    Parameters
    ----------
    duration : (Pi_d, nu_d)
        ``Π_d >= 0``, ``ν_d ∈ [0, 1]`` (``assump:duration``).
    frequency : (Pi_f, nu_f) or None
        ``Π_f >= 0``, ``ν_f ∈ [0, 1/2]`` (``assump:freq``).

    References
    ----------
    ``assump:duration`` (``eq:DOSduration``), ``assump:freq`` (``eq:DOSfrequency``).
    """

    duration: tuple[Fraction, Fraction]
    frequency: tuple[Fraction, Fraction] | None = None

    @property
    def start(self) -> tuple:
        return (self.duration[0], None if self.frequency is None else self.frequency[0], False)

    def successors(self, state: tuple) -> tuple[tuple[int, tuple], ...]:
        sd, sf, lost = state
        nu_d = self.duration[1]
        nu_f = None if self.frequency is None else self.frequency[1]
        out = []
        sf1 = None if sf is None else sf + nu_f
        out_received = (1, (sd + nu_d, sf1, False))
        sd0 = sd + nu_d - 1
        if sd0 >= 0:
            sf0 = None if sf is None else sf + nu_f - (0 if lost else 1)
            if sf0 is None or sf0 >= 0:
                out.append((0, (sd0, sf0, True)))
        out.append(out_received)
        return tuple(out)

    def dominates(self, a: tuple, b: tuple) -> bool:
        if a[0] < b[0]:
            return False
        if a[1] is not None and a[1] < b[1]:
            return False
        return a[2] or not b[2]

    def describe(self) -> str:
        text = f"duration(Pi_d={format_rational(self.duration[0])}, nu_d={format_rational(self.duration[1])})"
        if self.frequency is not None:
            text += (f" frequency(Pi_f={format_rational(self.frequency[0])}, "
                     f"nu_f={format_rational(self.frequency[1])})")
        return text

    def state_label(self, state: tuple) -> str:
        sd, sf, lost = state
        parts = [f"s_d={format_rational(sd)}"]
        if sf is not None:
            parts.append(f"s_f={format_rational(sf)}")
        parts.append(f"lost={int(lost)}")
        return " ".join(parts)


def averaged(duration: Sequence[Any], frequency: Sequence[Any] | None = None) -> AveragedModel:
    """Build an :class:`AveragedModel` from exact inputs (ints, ``"p/q"``, decimal text).

    Examples
    --------
    >>> M = averaged((2, "1/10"))
    >>> M.start
    (Fraction(2, 1), None, False)
    >>> [bit for bit, _ in M.successors(M.start)]
    [0, 1]
    """
    d = _pair(duration, "duration", Fraction(1))
    f = None if frequency is None else _pair(frequency, "frequency", Fraction(1, 2))
    return AveragedModel(d, f)


def as_model(model: Any) -> Any:
    """A :class:`DosModel` from a DiGraph (trimmed), an :class:`AveragedModel` or a model."""
    if isinstance(model, nx.DiGraph):
        return AutomatonModel(model)
    if isinstance(model, (AveragedModel, AutomatonModel)):
        return model
    if all(hasattr(model, a) for a in ("start", "successors", "dominates")):
        return model
    raise InvalidArgument(f"expected a DoS model (networkx.DiGraph or AveragedModel), got {type(model).__name__}")


# -- words --------------------------------------------------------------------------


def duration_count(prefix: str | Sequence[int], k: int | None = None) -> int:
    """``Φ_d(k)``: lost steps on ``[0, k)`` (``k = len(prefix)`` by default).

    >>> duration_count("1001101"), duration_count("1001101", 3)
    (3, 2)
    """
    word = parse_pattern(prefix)
    k = len(word) if k is None else k
    return word[:k].count("0")


def frequency_count(prefix: str | Sequence[int], k: int | None = None) -> int:
    """``Φ_f(k)``: DoS intervals (maximal runs of losses) starting on ``[0, k)``.

    >>> frequency_count("0010011"), frequency_count("0010011", 1)
    (2, 1)
    """
    word = parse_pattern(prefix)
    k = len(word) if k is None else k
    return sum(1 for j in range(k) if word[j] == "0" and (j == 0 or word[j - 1] == "1"))


def is_admissible(model: Any, prefix: str | Sequence[int]) -> bool:
    """True when ``prefix`` is a prefix of some admissible infinite pattern.

    For the averaged model this checks ``Φ_d(k) <= Π_d + ν_d k`` (and the frequency
    bound) for every ``k = 0 .. len(prefix)``, counting from scratch (it does not
    use the slack recursion, so tests can compare the two).

    Examples
    --------
    >>> is_admissible(sliding_window(1, 3), "101101"), is_admissible(sliding_window(1, 3), "1001")
    (True, False)
    """
    word = parse_pattern(prefix)
    if isinstance(model, AveragedModel):
        Pi_d, nu_d = model.duration
        for k in range(len(word) + 1):
            if duration_count(word, k) > Pi_d + nu_d * k:
                return False
            if model.frequency is not None:
                Pi_f, nu_f = model.frequency
                if frequency_count(word, k) > Pi_f + nu_f * k:
                    return False
        return True
    m = as_model(model)
    current = {m.start}
    for ch in word:
        bit = int(ch)
        current = {v for u in current for b, v in m.successors(u) if b == bit}
        if not current:
            return False
    return True


def count_admissible(model: Any, length: int) -> int:
    """Number of admissible words of the given length (dynamic programming over states).

    >>> count_admissible(bounded_runs(0), 5), count_admissible(periodic("01"), 5)
    (1, 1)
    """
    length = _int_arg(length, "length", 0, 10**4)
    m = as_model(model)
    if isinstance(m, AveragedModel) or not isinstance(m, AutomatonModel):
        # words, not states, are counted: keep one entry per distinct word state
        # (the averaged model is deterministic, so state multiplicities add up).
        counts: dict[Hashable, int] = {m.start: 1}
        for _ in range(length):
            nxt: dict[Hashable, int] = {}
            for u, c in counts.items():
                for _, v in m.successors(u):
                    nxt[v] = nxt.get(v, 0) + c
            counts = nxt
        return sum(counts.values())
    # automata may be nondeterministic: count words via the subset construction.
    layer: dict[frozenset, int] = {frozenset([m.start]): 1}
    for _ in range(length):
        nxt2: dict[frozenset, int] = {}
        for S, c in layer.items():
            for bit in (0, 1):
                T = frozenset(v for u in S for b, v in m.successors(u) if b == bit)
                if T:
                    nxt2[T] = nxt2.get(T, 0) + c
        layer = nxt2
    return sum(layer.values())

