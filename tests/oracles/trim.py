"""The replaced trim of DoS automata (quadratic), kept as the oracle of :func:`verify.dos.models.trim`.

Issue 11: ``verify.dos.models.trim`` computed the live nodes as the union of ``nx.ancestors`` of every
node on a cycle, quadratic in the size of the automaton (a 130,000-node ``--periodic`` pattern
took 12 minutes and ignored ``--timeout``).  The new trim removes sinks repeatedly (linear).
This is the old definition, written with networkx only: reachable from the start, and some path
into a strongly connected component with a cycle.  Shared by ``tests/verify/dos/test_dos.py`` and
``tests/benchmarks/bench_trim.py``.
"""

from __future__ import annotations

__all__ = ["live_nodes"]


def live_nodes(graph) -> set | None:
    """The nodes ``trim`` keeps, or None when the start has no infinite future."""
    import networkx as nx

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
    return live if start in live else None
