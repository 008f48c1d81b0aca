"""The paper's controller without quantization under DoS, as an exact switched system.

Layer: ``verify.stability``, above :mod:`verify.stability.problem` (imports it, :mod:`verify.exact`
and :mod:`verify.runtime`; flint only, no numpy).

The controller of ``eq:controller`` with ``q_k = y_k`` (no quantization) and ``L_k`` of
``eq:L_def`` (``L`` when the output packet is received, 0 when it is lost), ``u_k = -K x̂_k``::

    x_{k+1}  = A x_k + a_k B u_k
    x̂_{k+1} = A x̂_k + B u_k + s_k L (C x_k − C x̂_k)

with ``s_k`` the sensor bit (1 received) and ``a_k`` the actuation bit (1: the control packet
arrives; 0: the plant applies ``u = 0``; without an actuation channel ``a_k = 1``).

* *Sensor channel* (``a = 1``): the error ``e = x − x̂`` obeys ``e_{k+1} = (A − s_k L C) e_k``
  and ``x_{k+1} = (A − BK) x_k + BK e_k``: in the coordinates ``(x, e)`` every mode is block
  triangular, so with ``A − BK`` Schur the loop is stable for every admissible ``σ`` iff the
  error system is (the proof: :doc:`/explanation/certified-cjsr`, section "The ideal loop").
  The modes are ``received = A − LC`` and ``lost = A`` on ``e`` (:func:`sensor_modes`).
* *Actuation* or *both* channels: the modes act on ``z = (x, x̂)``,
  ``M(s, a) = [[A, −a BK], [s LC, A − BK − s LC]]`` (:func:`loop_mode`), named ``"s1a1"``,
  ``"s1a0"``, ``"s0a1"``, ``"s0a0"``.  With ``actuation`` only ``s = 1``; with ``both`` each
  channel has its own DoS automaton and the loop's automaton is their product (a state is a
  pair of states, a step reads one bit of each).

The DoS automata are those of :mod:`verify.dos.models` (a ``networkx.DiGraph`` with the bit
``sigma`` on its edges and ``graph["start"]``) or an automaton file read by
:func:`verify.worsttime.automaton.read_automaton` (``start`` and ``succ``).  Only the states
reachable from the start are kept.

Examples
--------
>>> from verify.dos.models import bounded_runs
>>> p = loop_switched_system([[2]], [[1]], [[1]], [["3/2"]], [["3/2"]], "sensor", bounded_runs(1))
>>> p.mode_names, [str(M) for _, M in p.modes]
(('received', 'lost'), ['[1/2]', '[2]'])
>>> q = loop_switched_system([[2]], [[1]], [[1]], [["3/2"]], [["3/2"]], "both", bounded_runs(0),
...                          bounded_runs(1))
>>> q.mode_names, sorted(q.states)
(('s1a1', 's1a0'), ['0|0', '0|1'])
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from verify.dos.models import count_profile
from verify.exact.matrices import exact_matrix, matrix_to_strings
from verify.runtime.errors import DimensionError, DocumentError, InputError
from verify.stability.lower import decimal_text
from verify.stability.document import JsrResult
from verify.stability.problem import SwitchedSystem, parse_switched_system

__all__ = ["CHANNELS", "loop_mode", "sensor_modes", "loop_modes", "dos_edges", "product_edges",
           "loop_switched_system", "gain_matrices", "periodic_budget", "StabilityResult"]

#: The channels a DoS attacker may jam: the output packets, the control packets, or both.
CHANNELS = ("sensor", "actuation", "both")


def gain_matrices(A: Any, B: Any, C: Any, K: Any, L: Any) -> tuple:
    """``(A, B, C, K, L)`` as exact matrices of matching shapes (``A`` n×n, ``B`` n×m, ``C``
    p×n, ``K`` m×n, ``L`` n×p).

    Raises
    ------
    DimensionError
        A shape that does not fit; ``B`` missing (no input: no controller).
    """
    if B is None:
        raise DimensionError("the system has no input matrix B: the loop needs a controller u = -K x̂")
    A = exact_matrix(A, name="A", square=True)
    n = A.nrows()
    B = exact_matrix(B, name="B", rows=n)
    C = exact_matrix(C, name="C", cols=n)
    K = exact_matrix(K, name="K", rows=B.ncols(), cols=n)
    L = exact_matrix(L, name="L", rows=n, cols=C.nrows())
    return A, B, C, K, L


def sensor_modes(A: Any, C: Any, L: Any) -> dict:
    """The error modes of the sensor channel: ``received = A − LC``, ``lost = A``.

    >>> {m: str(M) for m, M in sensor_modes([[2]], [[1]], [["3/2"]]).items()}
    {'received': '[1/2]', 'lost': '[2]'}
    """
    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C", cols=A.nrows())
    L = exact_matrix(L, name="L", rows=A.nrows(), cols=C.nrows())
    return {"received": A - L * C, "lost": A}


def loop_mode(A: Any, B: Any, C: Any, K: Any, L: Any, s: int, a: int) -> flint.fmpq_mat:
    """``M(s, a) = [[A, −a BK], [s LC, A − BK − s LC]]`` on ``(x, x̂)``.

    >>> print(loop_mode([[2]], [[1]], [[1]], [[1]], [["1/2"]], 1, 0))
    [  2,    0]
    [1/2,  1/2]
    """
    A, B, C, K, L = gain_matrices(A, B, C, K, L)
    if s not in (0, 1) or a not in (0, 1):
        raise InputError(f"the channel bits s, a must be 0 or 1, got {s!r}, {a!r}")
    n = A.nrows()
    BK, LC = B * K, L * C
    blocks = [[A, -a * BK], [s * LC, A - BK - s * LC]]
    return flint.fmpq_mat(2 * n, 2 * n, [blocks[i // n][j // n][i % n, j % n]
                                         for i in range(2 * n) for j in range(2 * n)])


def loop_modes(A: Any, B: Any, C: Any, K: Any, L: Any, channel: str) -> dict:
    """The named modes of ``channel`` (``sensor``: :func:`sensor_modes`; else :func:`loop_mode`)."""
    if channel not in CHANNELS:
        raise InputError(f"channel must be one of {', '.join(CHANNELS)}, got {channel!r}")
    if channel == "sensor":
        return sensor_modes(A, C, L)
    bits = [(1, 1), (1, 0)] if channel == "actuation" else [(1, 1), (1, 0), (0, 1), (0, 0)]
    return {f"s{s}a{a}": loop_mode(A, B, C, K, L, s, a) for s, a in bits}


def dos_edges(automaton: Any) -> tuple:
    """``(start, states, edges)`` of a DoS automaton, restricted to the states reachable from
    the start; ``edges`` are ``(u, bit, v)`` with ``bit`` 1 received, 0 lost.

    ``automaton`` is a ``networkx.DiGraph`` of :mod:`verify.dos.models` or an automaton read
    by :func:`verify.worsttime.automaton.read_automaton` (attributes ``start``, ``succ``).

    >>> from verify.dos.models import bounded_runs
    >>> dos_edges(bounded_runs(1))
    (0, [0, 1], [(0, 0, 1), (0, 1, 0), (1, 1, 0)])
    """
    if hasattr(automaton, "succ") and hasattr(automaton, "start") and not hasattr(automaton, "graph"):
        start = automaton.start
        succ = {u: [(v, b) for b, v in out] for u, out in automaton.succ.items()}
    else:
        start = automaton.graph.get("start")
        if start not in automaton:
            raise DocumentError("the DoS automaton has no start state (graph['start'])")
        succ = {u: [(v, bit) for _, v, bit in automaton.out_edges(u, data="sigma")] for u in automaton.nodes}
    order, stack = [start], [start]
    seen = {start}
    while stack:
        u = stack.pop()
        for v, _ in succ.get(u, ()):
            if v not in seen:
                seen.add(v)
                order.append(v)
                stack.append(v)
    edges = []
    for u in order:
        for v, bit in succ.get(u, ()):
            if bit not in (0, 1) or isinstance(bit, bool):
                raise DocumentError(f"the DoS automaton's edge {u!r} -> {v!r} has no bit sigma 0 or 1")
            edges.append((u, bit, v))
    return start, order, edges


def product_edges(sensor: Any, actuation: Any) -> tuple:
    """``(start, states, edges)`` of the product of two DoS automata: a state is a pair, an edge
    ``((u, u'), (s, a), (v, v'))`` reads the sensor bit ``s`` on the first and the actuation
    bit ``a`` on the second; only the pairs reachable from the pair of starts are kept.

    >>> from verify.dos.models import bounded_runs
    >>> start, states, edges = product_edges(bounded_runs(0), bounded_runs(1))
    >>> start, states, len(edges)
    ((0, 0), [(0, 0), (0, 1)], 3)
    """
    s0, _, se = dos_edges(sensor)
    a0, _, ae = dos_edges(actuation)
    s_out: dict = {}
    a_out: dict = {}
    for u, b, v in se:
        s_out.setdefault(u, []).append((b, v))
    for u, b, v in ae:
        a_out.setdefault(u, []).append((b, v))
    start = (s0, a0)
    order, stack, seen, edges = [start], [start], {start}, []
    while stack:
        u = stack.pop()
        for bs, vs in s_out.get(u[0], ()):
            for ba, va in a_out.get(u[1], ()):
                v = (vs, va)
                edges.append((u, (bs, ba), v))
                if v not in seen:
                    seen.add(v)
                    order.append(v)
                    stack.append(v)
    return start, order, edges


def _names(states: list) -> dict:
    """JSON state names for product states: ``"u|v"``, or indices when two would coincide."""
    names = {q: f"{q[0]}|{q[1]}" for q in states}
    if len(set(names.values())) != len(names):
        names = {q: i for i, q in enumerate(states)}
    return names


def loop_switched_system(A: Any, B: Any, C: Any, K: Any, L: Any, channel: str, sensor: Any,
                         actuation: Any = None, name: str = "loop") -> SwitchedSystem:
    """The ideal loop under DoS as a :class:`~verify.stability.problem.SwitchedSystem`.

    Parameters
    ----------
    A, B, C, K, L : matrices (exact entries)
        The plant ``eq:plant`` and the gains of ``eq:controller`` (``u = −K x̂``, ``L`` in
        predictor form).
    channel : {"sensor", "actuation", "both"}
        Which packets the attacker jams (module docstring).
    sensor : DoS automaton
        The sensor channel's automaton (``sensor``, ``both``); with ``actuation`` it is the
        actuation channel's (one channel, one automaton).
    actuation : DoS automaton, optional
        The actuation channel's automaton with ``both`` (default: the same as ``sensor``).
    name : str

    Returns
    -------
    SwitchedSystem
        Modes ``received``/``lost`` on ``e`` (``sensor``) or ``s{s}a{a}`` on ``(x, x̂)`` (those
        some transition uses), and the (product) automaton, trimmed.  The same transitions as
        :func:`verify.stability.problem.dos_switched_system` for the sensor channel, from
        either kind of automaton.

    References
    ----------
    ``eq:controller``, ``eq:L_def``; ``assump:stabilizability_detectability``.
    """
    A, B, C, K, L = gain_matrices(A, B, C, K, L)
    modes = loop_modes(A, B, C, K, L, channel)
    if channel == "sensor":
        if actuation is not None:
            raise InputError("an actuation channel's DoS model needs --channel both")
        _, states, edges = dos_edges(sensor)
        names = {q: q for q in states}
        transitions = [[u, "received" if b == 1 else "lost", v] for u, b, v in edges]
    elif channel == "actuation":
        if actuation is not None:
            raise InputError("with --channel actuation the one DoS model is the actuation channel's")
        _, states, edges = dos_edges(sensor)
        names = {q: q for q in states}
        transitions = [[u, f"s1a{b}", v] for u, b, v in edges]
    else:
        _, states, pedges = product_edges(sensor, sensor if actuation is None else actuation)
        names = _names(states)
        transitions = [[names[u], f"s{b[0]}a{b[1]}", names[v]] for u, b, v in pedges]
    used = {t[1] for t in transitions}
    data = {"name": name, "modes": {m: matrix_to_strings(M) for m, M in modes.items() if m in used},
            "automaton": {"states": [names[q] for q in states], "transitions": transitions}}
    return parse_switched_system(data, name)


def _invertible(system: SwitchedSystem) -> bool:
    return all(M.det() != 0 for _, M in system.modes)


def periodic_budget(pattern: str, nu: Fraction, count) -> Fraction:
    """The least ``Π`` with ``count(σ, k) ≤ Π + ν k`` for every ``k``, ``σ = pattern^ω``, when the
    pattern's rate (``count`` per period over the period length) is at most ``ν`` (else None).

    At rate ``≤ ν`` the excess ``count(σ, k) − ν k`` does not grow from one period to the next
    after the first, so its supremum is a maximum over ``k ≤ 2·len(pattern)`` (exact).

    >>> from verify.dos.models import duration_count
    >>> periodic_budget("1100", Fraction(1, 2), duration_count), periodic_budget("0011", Fraction(1, 2), duration_count)
    (Fraction(0, 1), Fraction(1, 1))
    >>> periodic_budget("100", Fraction(1, 2), duration_count) is None
    True
    """
    p = len(pattern)
    counts = count_profile(pattern * 3, count)
    if Fraction(counts[2 * p] - counts[p]) > nu * p:
        return None
    return max(Fraction(counts[k]) - nu * k for k in range(2 * p + 1))


@dataclass(frozen=True)
class StabilityResult:
    """The ideal loop's certified CJSR under a DoS model, and what it proves about the loop.

    Attributes
    ----------
    name : str
        The plant.
    channel : str
        ``sensor``, ``actuation`` or ``both``.
    matrices : dict
        ``A, B, C, K, L`` (``flint.fmpq_mat``): the loop the certificate is about.
    gains : str
        Where ``K`` and ``L`` came from.
    dos : dict
        The DoS model(s), e.g. ``{"sensor": {"varpi": 2}}`` or ``{"sensor": {"duration": [..]}}``.
    jsr : JsrResult
        The certified interval on the loop's switched system (the error modes for ``sensor``).
    start : state or None
        The automaton state the loop starts in (None: arbitrary switching).
    periodic : dict or None
        For a duration/frequency model: the certified cycle read as a periodic pattern and the
        least budgets ``Π_d``, ``Π_f`` that admit it (:func:`periodic_budget`).
    """

    name: str
    channel: str
    matrices: dict
    gains: str
    dos: dict
    jsr: JsrResult
    start: Any = None
    periodic: dict | None = None

    def __repr__(self) -> str:
        models = "; ".join(f"{ch}: " + ", ".join(f"{k} = {v}" for k, v in m.items())
                           for ch, m in self.dos.items())
        return (f"StabilityResult({self.name}, {self.channel} channel, {models}: "
                f"{decimal_text(self.jsr.lower)} <= CJSR <= {decimal_text(self.jsr.upper)}, {self.verdict})")

    @property
    def unstable_from_start(self) -> bool:
        """An admissible σ from time 0 and an initial state whose trajectory does not tend to 0.

        The certified cycle ``w`` with ``ρ(A_w) ≥ 1`` is pumped from its first state: realised
        from time 0 when that state is the start (or a rotation of ``w`` passes through it);
        else through a prefix from the start, which maps some initial state onto an eigenvector
        of ``A_w`` when every mode is invertible.
        """
        if self.jsr.verdict != "unstable":
            return False
        cyc = self.jsr.lower_bound.cycle
        return self.jsr.system.arbitrary or any(t[0] == self.start for t in cyc) or _invertible(self.jsr.system)

    @property
    def verdict(self) -> str:
        """``stable``, ``unstable`` or ``undecided`` for the loop under the DoS model.

        ``stable``: the CJSR's upper bound is below 1 (``A − BK`` Schur, checked before).
        ``unstable``: the lower bound's cycle is at least 1 and realised from the start
        (:attr:`unstable_from_start`); under a duration/frequency model also its pattern fits
        the given budgets.  Anything else is ``undecided``.
        """
        if self.jsr.verdict == "stable":
            return "stable"
        if not self.unstable_from_start:
            return "undecided"
        if self.periodic is not None and not self.periodic["admissible"]:
            return "undecided"
        return "unstable"

    def to_dict(self) -> dict:
        """The ``stability`` document (schema ``verify/schemas/stability.json``)."""
        return {
            "kind": "stability", "system": self.name, "channel": self.channel,
            **{k: matrix_to_strings(self.matrices[k]) for k in ("A", "B", "C", "K", "L")},
            "gains": self.gains, "dos": self.dos, "start": self.start,
            "verdict": self.verdict, "periodic": self.periodic, "jsr": self.jsr.to_dict(),
        }
