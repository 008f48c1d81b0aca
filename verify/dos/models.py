"""DoS constraints, admissibility and DoS automata: the one definition in dosbench.

The one convention of dosbench: a DoS pattern ``σ`` has ``σ(k) = 1`` when the packet of time
``k`` is **received**, ``0`` when it is lost (attack patterns, ``attacks = 1 - σ``, appear
only where an attacker decides).  This module holds the counts on a pattern
(:func:`duration_count` ``Φ_d``, ``eq:DOSduration``; :func:`frequency_count` ``Φ_f``,
``eq:DOSfrequency``; :func:`longest_loss_run`, :func:`dos_intervals`), the constraints
:class:`DosConstraints` (bounded runs ``assump:consecutiveDOS``, duration
``assump:duration``, frequency ``assump:freq``, windows, any subset) with admissibility,
the slack automaton and its dominance (:meth:`DosConstraints.dominates`), and the finite DoS
automata (networkx graphs with ``sigma`` edge labels: builders such as
:func:`bounded_runs`, :func:`periodic`, :func:`trim`, reading and writing).  Every other
module uses these; none defines a constraint of its own.

Layer: ``verify`` exact primitives, beside :mod:`verify.observability.primitives`; imports
the standard library, :mod:`verify.exact.numbers` and :mod:`verify.runtime.budget` (no matrices, no numpy), and
networkx lazily, only where a finite automaton is built or read.
Used by :mod:`verify.worsttime.explore` and :mod:`verify.dos.consecutive` (exploration),
:mod:`model.control.attackers` (attackers), :mod:`model.control.simulate` and :mod:`properties`
(strategies and checks): none of them defines a constraint of its own.

The definitions in full: :doc:`/explanation/decision` (section "DoS constraints, admissibility
and DoS automata: the one definition in dosbench").

References
----------
``assump:duration`` (``eq:DOSduration``), ``assump:freq`` (``eq:DOSfrequency``),
``assump:consecutiveDOS``, Section IV-B3.

Examples
--------
>>> c = DosConstraints(duration=(2, "1/10"), frequency=(1, "1/10"))
>>> c.admits("1100111"), c.admits("11001110")
(True, False)
>>> c.first_violation("11001110")
Violation(name='assump:duration', step=8, values={'count': 3, 'bound': '14/5'})
>>> G = bounded_runs(2)
>>> is_admissible(G, "1001001"), is_admissible(G, "10001")
(True, False)
>>> count_admissible(G, 4)      # words of length 4 without '000'
13
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any, Hashable, Iterable, Protocol, Sequence

from verify.runtime.budget import checkpoint
from verify.runtime.errors import InputError, InvalidArgument
from verify.dos.parameters import check_varpi, check_window, read_bound
from verify.exact.numbers import format_rational

if TYPE_CHECKING:  # pragma: no cover
    import networkx as nx

__all__ = [
    "count_profile",
    "bounded_runs_varpi",
    "Violation",
    "live_states",
    "DosConstraints",
    "DosModel",
    "AutomatonModel",
    "as_sigma",
    "parse_times",
    "parse_pattern",
    "duration_count",
    "frequency_count",
    "longest_loss_run",
    "dos_intervals",
    "bounded_runs",
    "periodic",
    "sliding_window",
    "trim",
    "as_model",
    "is_admissible",
    "count_admissible",
]


# -- patterns ------------------------------------------------------------------------


def as_sigma(pattern: Iterable[Any] | str, name: str = "pattern") -> tuple[int, ...]:
    """A pattern ``σ`` (``1`` received, ``0`` lost) as a tuple of ints.

    Accepts a string over ``{0, 1}`` and sequences (lists, tuples, numpy arrays)
    of 0/1 ints or bools.

    Raises
    ------
    InputError
        An entry that is not 0 or 1.

    Examples
    --------
    >>> as_sigma([True, 0, 1]), as_sigma("0110")
    ((1, 0, 1), (0, 1, 1, 0))
    >>> as_sigma([1, 2])
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: pattern entry 1 must be 0 (lost) or 1 (received), got 2
    """
    if isinstance(pattern, str):
        text = pattern.strip()
        if any(ch not in "01" for ch in text):
            raise InputError(f"{name} must be a string over {{0, 1}}, got {pattern!r}")
        return tuple(int(ch) for ch in text)
    try:
        items = list(pattern)
    except TypeError:
        raise InvalidArgument(f"{name} must be a 0/1 string or sequence, got "
                              f"{type(pattern).__name__}") from None
    out = []
    for k, s in enumerate(items):
        if isinstance(s, float) or getattr(getattr(s, "dtype", None), "kind", "") == "f" \
                or s not in (0, 1):
            raise InputError(f"{name} entry {k} must be 0 (lost) or 1 (received), got {s!r}")
        out.append(int(s))
    return tuple(out)


def parse_times(times: Iterable[int]) -> list[int]:
    """Validate received times ``s_0 < s_1 < ...``: non-negative integers, strictly increasing, at
    least one (the receptions of ``O({s_m})``, ``eq:Obs_matrix_DoS``)."""
    if isinstance(times, (str, bytes)) or not isinstance(times, Iterable):
        raise InputError(f"times must be a sequence of integers, got {type(times).__name__}")
    result = []
    for t in times:
        if isinstance(t, bool) or not isinstance(t, int):
            raise InputError(f"times must be integers, got {t!r}")
        if t < 0:
            raise InputError(f"times must be >= 0, got {t}")
        if result and t <= result[-1]:
            raise InputError(f"times must be strictly increasing, got {result[-1]} then {t}")
        result.append(t)
    if not result:
        raise InputError("times must name at least one received time step")
    return result


def parse_pattern(pattern: str | Sequence[int], name: str = "pattern") -> str:
    """A pattern as a string over ``{0, 1}`` (the form the automata and explorers use).

    >>> parse_pattern([0, 1, 1])
    '011'
    """
    return "".join(map(str, as_sigma(pattern, name)))


def duration_count(sigma: str | Sequence[int], k: int | None = None) -> int:
    """``Φ_d(k)``: lost steps on ``[0, k)`` (``k = len(σ)`` by default; ``eq:DOSduration``).

    >>> duration_count("1001101"), duration_count("1001101", 3)
    (3, 2)
    """
    s = as_sigma(sigma)
    return s[:len(s) if k is None else k].count(0)


def frequency_count(sigma: str | Sequence[int], k: int | None = None) -> int:
    """``Φ_f(k)``: DoS intervals (maximal runs of losses) starting on ``[0, k)`` (``eq:DOSfrequency``).

    >>> frequency_count("0010011"), frequency_count("0010011", 1)
    (2, 1)
    """
    s = as_sigma(sigma)
    k = len(s) if k is None else min(k, len(s))
    return sum(1 for j in range(k) if s[j] == 0 and (j == 0 or s[j - 1] == 1))


def count_profile(sigma: str | Sequence[int], count) -> list[int]:
    """``[count(σ, 0), count(σ, 1), …, count(σ, len(σ))]`` in one pass over ``σ``.

    ``count`` is :func:`duration_count` (``Φ_d``) or :func:`frequency_count` (``Φ_f``); any other
    counting function is called once per prefix.  ``σ`` is validated once.

    >>> count_profile("1001101", duration_count), count_profile("0010011", frequency_count)
    ([0, 0, 1, 2, 2, 2, 3, 3], [0, 1, 1, 1, 2, 2, 2, 2])
    """
    s = as_sigma(sigma)
    if count is duration_count:
        out, c = [0], 0
        for bit in s:
            c += bit == 0
            out.append(c)
        return out
    if count is frequency_count:
        out, c = [0], 0
        for j, bit in enumerate(s):
            c += bit == 0 and (j == 0 or s[j - 1] == 1)
            out.append(c)
        return out
    return [count(s, k) for k in range(len(s) + 1)]


def longest_loss_run(sigma: str | Sequence[int]) -> int:
    """Length of the longest run of consecutive losses (``assump:consecutiveDOS``).

    >>> longest_loss_run([1, 0, 0, 1, 0])
    2
    """
    best = run = 0
    for s in as_sigma(sigma):
        run = 0 if s else run + 1
        best = max(best, run)
    return best


def dos_intervals(sigma: str | Sequence[int]) -> list[tuple[int, int]]:
    """The DoS intervals as ``(k_m, τ_m)``: start and length (proof of ``lem:ERk_conv``).

    >>> dos_intervals([0, 1, 0, 0, 1])
    [(0, 1), (2, 2)]
    """
    out: list[tuple[int, int]] = []
    s = as_sigma(sigma)
    for j, bit in enumerate(s):
        if not bit:
            if j > 0 and not s[j - 1]:
                out[-1] = (out[-1][0], out[-1][1] + 1)
            else:
                out.append((j, 1))
    return out


# -- constraints -----------------------------------------------------------------------


@dataclass(frozen=True)
class Violation:
    """One failed property: which one, at which time step, and the numbers involved.

    The DoS constraints name theirs by the assumption (``assump:duration``,
    ``assump:freq``, ``assump:consecutiveDOS``); the checks of
    :mod:`properties.checks` by the lemma or equation (``eq:eRk<ERk``, ...).

    Attributes
    ----------
    name : str
        Label of the property.
    step : int or None
        Time step ``k`` where it fails (``None`` when it is not about one step); for a
        pattern constraint, the prefix length ``k`` whose bound fails.
    values : dict
        The numbers that show the failure (left side, right side, ...).

    See Also
    --------
    DosConstraints.first_violation : the first prefix whose DoS bound fails.
    properties.checks.check_decision : one of the property checks that return it.
    """

    name: str
    step: int | None
    values: dict = field(default_factory=dict)

    def describe(self) -> str:
        """One line: ``name at k = step: key=value, ...``.

        >>> Violation("assump:duration", 2, {"count": 2, "bound": "1"}).describe()
        'assump:duration at k = 2: count=2, bound=1'
        """
        where = "" if self.step is None else f" at k = {self.step}"
        shown = ", ".join(f"{k}={v}" for k, v in self.values.items())
        return f"{self.name}{where}: {shown}" if shown else f"{self.name}{where}"


State = tuple  # (s_d or None, s_f or None, run)


@dataclass(frozen=True)
class DosConstraints:
    """Constraints on DoS patterns; ``None`` means "not constrained" (:doc:`/explanation/decision`).

    Parameters
    ----------
    duration : (Pi_d, nu_d), optional
        ``Φ_d(k) <= Π_d + ν_d k`` for all ``k`` (``assump:duration``); ``Π_d >= 0``,
        ``ν_d ∈ [0, 1]``.
    frequency : (Pi_f, nu_f), optional
        ``Φ_f(k) <= Π_f + ν_f k`` for all ``k`` (``assump:freq``); ``Π_f >= 0``,
        ``ν_f ∈ [0, 1/2]``.
    varpi : int, optional
        ``ϖ``: at most this many consecutive losses (``assump:consecutiveDOS``).
        Every number above is read exactly (ints, ``"p/q"``, decimal strings, floats by
        their shortest repr).

    Raises
    ------
    InvalidArgument
        A bound of the wrong kind (not a pair, ``varpi`` not an int).
    InputError
        A bound out of range or not a number.

    See Also
    --------
    verify.worsttime.explore.worst_case_time : the worst time under these constraints (``model=``).
    verify.decision.decide.decide : observability under at most ``varpi`` consecutive losses.
    verify.dos.models.bounded_runs : the automaton of at most ``ϖ`` consecutive losses.
    Violation : what :meth:`first_violation` returns.

    References
    ----------
    ``assump:duration``, ``assump:freq``, ``assump:consecutiveDOS``.

    Examples
    --------
    >>> DosConstraints(duration=(2, "0.1")).duration
    (Fraction(2, 1), Fraction(1, 10))
    >>> DosConstraints(frequency=(1, "0.6"))
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: frequency: nu_f must lie in [0, 1/2], got 3/5
    >>> c = DosConstraints(duration=(2, "1/10"))
    >>> c.start, [bit for bit, _ in c.successors(c.start)]
    ((Fraction(2, 1), None, 0), [0, 1])
    """

    duration: tuple[Fraction, Fraction] | None = None
    frequency: tuple[Fraction, Fraction] | None = None
    varpi: int | None = None

    def __post_init__(self):
        object.__setattr__(self, "duration", read_bound("duration", self.duration))
        object.__setattr__(self, "frequency", read_bound("frequency", self.frequency))
        object.__setattr__(self, "varpi", None if self.varpi is None else check_varpi(self.varpi))

    @property
    def constrained(self) -> bool:
        """Whether any bound is given."""
        return not (self.duration is None and self.frequency is None and self.varpi is None)

    # -- the definition: counts ----------------------------------------------------

    def first_violation(self, sigma: Iterable[Any] | str) -> Violation | None:
        """The first prefix length ``k`` whose bound fails, or ``None`` when admissible.

        Checked for ``k = 0, ..., len(σ)`` in increasing ``k`` by counting ``Φ_d``,
        ``Φ_f`` and the run from the definitions; at equal ``k`` the order is duration,
        frequency, consecutive.

        Examples
        --------
        >>> c = DosConstraints(duration=(1, "1/3"), frequency=(1, 0), varpi=2)
        >>> c.first_violation([0, 1, 1, 0])
        Violation(name='assump:freq', step=4, values={'count': 2, 'bound': '1'})
        >>> DosConstraints(varpi=1).first_violation("1001")
        Violation(name='assump:consecutiveDOS', step=3, values={'run': 2, 'bound': 1})
        """
        s = as_sigma(sigma)
        d = f = run = 0
        for k in range(len(s) + 1):
            if k > 0:
                if s[k - 1]:
                    run = 0
                else:
                    d += 1
                    f += run == 0
                    run += 1
            if self.duration is not None:
                Pi, nu = self.duration
                if d > Pi + nu * k:
                    return Violation("assump:duration", k,
                                     {"count": d, "bound": format_rational(Pi + nu * k)})
            if self.frequency is not None:
                Pi, nu = self.frequency
                if f > Pi + nu * k:
                    return Violation("assump:freq", k,
                                     {"count": f, "bound": format_rational(Pi + nu * k)})
            if self.varpi is not None and run > self.varpi:
                return Violation("assump:consecutiveDOS", k, {"run": run, "bound": self.varpi})
        return None

    def admits(self, sigma: Iterable[Any] | str) -> bool:
        """Whether ``σ`` satisfies every constraint for ``k = 0, ..., len(σ)``.

        >>> DosConstraints(duration=(1, "1/3")).admits([0, 1, 0, 1, 1, 1])
        True
        """
        return self.first_violation(sigma) is None

    # -- the slack automaton ---------------------------------------------------------

    @property
    def start(self) -> State:
        return (None if self.duration is None else self.duration[0],
                None if self.frequency is None else self.frequency[0], 0)

    def step(self, state: State, bit: int) -> State | None:
        """The successor of ``state`` on ``bit`` (1 received, 0 lost); ``None`` if not allowed.

        >>> c = DosConstraints(duration=(1, 0), varpi=1)
        >>> c.step(c.start, 0), c.step(c.step(c.start, 0), 0)
        ((Fraction(0, 1), None, 1), None)
        """
        sd, sf, run = state
        if bit:
            return (None if sd is None else sd + self.duration[1],
                    None if sf is None else sf + self.frequency[1], 0)
        if sd is not None:
            sd = sd + self.duration[1] - 1
            if sd < 0:
                return None
        if sf is not None:
            sf = sf + self.frequency[1] - (run == 0)
            if sf < 0:
                return None
        if self.varpi is None:
            return (sd, sf, 1)
        if run + 1 > self.varpi:
            return None
        return (sd, sf, run + 1)

    def allows_loss(self, state: State) -> bool:
        """Whether losing the next packet keeps the pattern admissible."""
        return self.step(state, 0) is not None

    def successors(self, state: State) -> tuple[tuple[int, State], ...]:
        """``((bit, next_state), ...)`` for the allowed bits, losses first."""
        lost = self.step(state, 0)
        received = (1, self.step(state, 1))
        return ((0, lost), received) if lost is not None else (received,)

    def dominates(self, a: State, b: State) -> bool:
        """Whether every continuation allowed from ``b`` is allowed from ``a`` (:doc:`/explanation/decision`)."""
        if a[0] is not None and a[0] < b[0]:
            return False
        if a[1] is not None and a[1] < b[1]:
            return False
        if self.varpi is not None and a[2] > b[2]:
            return False
        if self.frequency is not None and b[2] and not a[2]:
            return False
        return True

    # -- text --------------------------------------------------------------------------

    def describe(self) -> str:
        """``duration(Pi_d=2, nu_d=1/10) frequency(Pi_f=1, nu_f=0) bounded_runs(varpi=2)``."""
        parts = []
        if self.duration is not None:
            parts.append(f"duration(Pi_d={format_rational(self.duration[0])}, "
                         f"nu_d={format_rational(self.duration[1])})")
        if self.frequency is not None:
            parts.append(f"frequency(Pi_f={format_rational(self.frequency[0])}, "
                         f"nu_f={format_rational(self.frequency[1])})")
        if self.varpi is not None:
            parts.append(f"bounded_runs(varpi={self.varpi})")
        return " ".join(parts) if parts else "unconstrained"

    def state_label(self, state: State) -> str:
        sd, sf, run = state
        parts = [] if sd is None else [f"s_d={format_rational(sd)}"]
        if sf is not None:
            parts.append(f"s_f={format_rational(sf)}")
        parts.append(f"run={run}" if self.varpi is not None else f"lost={int(run > 0)}")
        return " ".join(parts)

    def to_json(self) -> dict:
        """Exact strings: ``{"duration": [Pi, nu] | None, "frequency": ..., "varpi": ...}``.

        >>> DosConstraints(duration=(2, "0.1"), varpi=3).to_json()
        {'duration': ['2', '1/10'], 'frequency': None, 'varpi': 3}
        """
        pair = (lambda p: None if p is None else [format_rational(p[0]), format_rational(p[1])])
        return {"duration": pair(self.duration), "frequency": pair(self.frequency),
                "varpi": self.varpi}


# -- the model interface ----------------------------------------------------------------


class DosModel(Protocol):
    """What :mod:`verify.worsttime.explore` needs from a DoS model."""

    start: Hashable

    def successors(self, state: Hashable) -> tuple[tuple[int, Hashable], ...]: ...

    def dominates(self, a: Hashable, b: Hashable) -> bool: ...

    def describe(self) -> str: ...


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
    """At most ``varpi`` consecutive losses (``assump:consecutiveDOS``), as a finite automaton.

    The slack automaton of ``DosConstraints(varpi=varpi)`` (:doc:`/explanation/decision`):
    node ``r`` is the length of the current run of losses (``0 <= r <= varpi``);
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
    import networkx as nx

    varpi = check_varpi(varpi)
    c = DosConstraints(varpi=varpi)
    G = nx.DiGraph(start=0, model=f"bounded_runs(varpi={varpi})", kind="bounded_runs", varpi=varpi)
    stack, seen = [c.start], {c.start}
    while stack:
        checkpoint(lambda: {"stage": "building the DoS automaton", "nodes": len(G)})
        u = stack.pop()
        G.add_node(u[2], run=u[2])
        for bit, v in c.successors(u):
            G.add_edge(u[2], v[2], sigma=bit)
            if v not in seen:
                seen.add(v)
                stack.append(v)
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
    import networkx as nx

    word = parse_pattern(pattern)
    if not word:
        raise InputError("periodic pattern must not be empty")
    p = len(word)
    G = nx.DiGraph(start=0, model=f"periodic({word})", kind="periodic", pattern=word)
    for i, ch in enumerate(word):
        checkpoint(lambda: {"stage": "building the DoS automaton", "nodes": len(G)})
        G.add_node(i, phase=i)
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
    import networkx as nx

    d, w = check_window(d, w)
    m = max(w - 1, 1)
    start = "1" * m
    G = nx.DiGraph(start=start, model=f"sliding_window(d={d}, w={w})", kind="sliding_window",
                   d=d, w=w)
    G.add_node(start)
    stack = [start]
    while stack:
        checkpoint(lambda: {"stage": "building the DoS automaton", "nodes": len(G)})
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
    the trimmed graph continues forever (an *admissible prefix*).  Linear in the size of
    the graph: one search forward from the start, then sinks are removed repeatedly (a node
    goes when all its successors have gone).  In a finite graph the nodes that remain are
    exactly those with an infinite path: a remaining node has a remaining successor, so
    it starts an infinite path; a removed node has only removed successors, so by induction
    on the removal order every path from it is finite.  Every loop calls
    :func:`verify.runtime.budget.checkpoint`, so a long automaton honours a time limit.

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

    def stats():
        return {"stage": "trimming the DoS automaton", "nodes": graph.number_of_nodes()}

    live = live_states(start, graph.succ, stats)
    if start not in live:
        raise InputError(f"DoS model {graph.graph.get('model', '?')}: no admissible infinite pattern")
    out = graph.copy() if len(live) == graph.number_of_nodes() else graph.subgraph(live).copy()
    out.graph.update(graph.graph)
    return out


def live_states(start: Any, succ: Any, stats: Any = None) -> set:
    """The states reachable from ``start`` that have an infinite future.

    One search forward from ``start``, then sinks are removed repeatedly: a state goes when
    all its successors have gone.  In a finite graph the states that remain are exactly those
    with an infinite path (the argument is in :func:`trim`).  Every loop calls
    :func:`verify.runtime.budget.checkpoint` (with ``stats`` for the progress line).

    Parameters
    ----------
    start : hashable
        The start state.
    succ : mapping
        ``succ[u]``: the successors of ``u`` (an iterable of states; repeats are allowed).
    stats : callable, optional
        Passed to :func:`~verify.runtime.budget.checkpoint`.

    Returns
    -------
    set
        The live states; ``start`` is among them exactly when some infinite path starts there.

    Examples
    --------
    >>> sorted(live_states("a", {"a": ["a", "dead"], "dead": []}))
    ['a']
    >>> live_states("a", {"a": ["b"], "b": []})
    set()
    """
    reach, stack = {start}, [start]
    while stack:
        checkpoint(stats)
        for v in succ[stack.pop()]:
            if v not in reach:
                reach.add(v)
                stack.append(v)
    pred: dict = {u: set() for u in reach}
    out_degree = {}
    for u in reach:
        targets = set(succ[u])
        out_degree[u] = len(targets)
        for v in targets:
            pred[v].add(u)
    sinks = [u for u, d in out_degree.items() if d == 0]
    live = set(reach)
    while sinks:
        checkpoint(stats)
        u = sinks.pop()
        live.discard(u)
        for w in pred[u]:
            if w in live:
                out_degree[w] -= 1
                if out_degree[w] == 0:
                    sinks.append(w)
    return live


def _check_automaton(graph: Any) -> None:
    import networkx as nx

    if not isinstance(graph, nx.DiGraph) or graph.is_multigraph():
        raise InvalidArgument(f"a DoS automaton must be a networkx.DiGraph, got {type(graph).__name__}")
    if "start" not in graph.graph or graph.graph["start"] not in graph:
        raise InputError("DoS automaton: graph.graph['start'] must name a node")
    from verify.dos.automata import is_label

    for u, v, bit in graph.edges(data="sigma"):
        if not is_label(bit):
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
        self._succ = {}
        for u in self.graph:
            checkpoint(lambda: {"stage": "indexing the DoS automaton", "nodes": len(self._succ)})
            self._succ[u] = tuple(sorted(((bit, v) for _, v, bit in self.graph.out_edges(u, data="sigma")),
                                         key=lambda e: (e[0], str(e[1]))))

    def successors(self, state: Hashable) -> tuple[tuple[int, Hashable], ...]:
        return self._succ[state]

    def dominates(self, a: Hashable, b: Hashable) -> bool:
        return a == b

    def describe(self) -> str:
        return str(self.graph.graph.get("model", "automaton"))

    def state_label(self, state: Hashable) -> str:
        return str(state)


def as_model(model: Any) -> Any:
    """A :class:`DosModel` from a DiGraph (trimmed), :class:`DosConstraints` or a model."""
    if isinstance(model, (DosConstraints, AutomatonModel)):
        return model
    if type(model).__module__.split(".")[0] == "networkx":     # networkx only when given a graph
        import networkx as nx

        if isinstance(model, nx.DiGraph):
            return AutomatonModel(model)
    if all(hasattr(model, a) for a in ("start", "successors", "dominates")):
        return model
    raise InvalidArgument(f"expected a DoS model (networkx.DiGraph or DosConstraints), "
                          f"got {type(model).__name__}")


# -- words --------------------------------------------------------------------------


def is_admissible(model: Any, prefix: str | Sequence[int]) -> bool:
    """True when ``prefix`` is a prefix of some admissible infinite pattern.

    For :class:`DosConstraints` this is :meth:`DosConstraints.admits` (counting
    from the definitions, not the slack recursion, so tests compare the two); for
    an automaton, a path from the start in the trimmed graph.

    Examples
    --------
    >>> is_admissible(sliding_window(1, 3), "101101"), is_admissible(sliding_window(1, 3), "1001")
    (True, False)
    """
    word = parse_pattern(prefix)
    if isinstance(model, DosConstraints):
        return model.admits(word)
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
    >>> count_admissible(DosConstraints(duration=(1, 0)), 3)   # at most one loss
    4
    """
    length = _int_arg(length, "length", 0, 10**4)
    m = as_model(model)
    if not isinstance(m, AutomatonModel):
        # deterministic models: one state per word, so state multiplicities add up.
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


def bounded_runs_varpi(model: Any) -> int | None:
    """``ϖ`` when ``model`` is the bounded-runs model (:func:`bounded_runs`, or
    :class:`DosConstraints` with ``varpi`` only), else None.

    >>> bounded_runs_varpi(bounded_runs(3)), bounded_runs_varpi(DosConstraints(varpi=2))
    (3, 2)
    >>> bounded_runs_varpi(sliding_window(1, 3)) is None
    True
    """
    m = as_model(model)
    if isinstance(m, DosConstraints):
        return m.varpi if (m.duration is None and m.frequency is None) else None
    graph = getattr(m, "graph", None)
    if graph is not None and graph.graph.get("kind") == "bounded_runs":
        return int(graph.graph["varpi"])
    return None
