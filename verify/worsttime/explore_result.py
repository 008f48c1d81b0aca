"""The answer of a worst-case detection-time exploration: :class:`WorstCaseResult`.

Layer: ``verify``; names networkx only in a type (never imported at run time).  Built by
:mod:`verify.worsttime.explore` (:func:`~verify.worsttime.explore.worst_case_time`)
and :mod:`verify.worsttime.explore_modp`; the time convention is that of
:mod:`verify.worsttime.explore`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:      # the graph's type; networkx itself only when a graph is exported
    import networkx as nx

__all__ = ["WorstCaseResult"]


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
        for bounded runs, ``", dominance"`` when layers were pruned),
        ``"post-reception states modulo p = ..., confirmed over Q"``, or ``"the decision
        first: ..."`` (no exploration: ``states`` and ``depth`` are 0, ``certificate`` is set).
    graph : networkx.DiGraph or None
        The explored state graph when requested (``keep_graph=True``).
    certificate : tuple or None
        ``(prefix, cycle, x0)`` when the decision answered first
        (:mod:`verify.decision.first`): ``σ = prefix · cycle^ω`` is admissible and
        every received output of ``x0`` is zero.

    See Also
    --------
    verify.worsttime.explore.worst_case_time : computes it.
    verify.decision.decide.Decision : the verdict of :func:`~verify.decision.decide.decide`.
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
    certificate: tuple | None = field(default=None, compare=False, repr=False)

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
