"""The layered exploration over Q of the states ``(G, q)``: plant subspace and DoS-model state.

The layered exploration over Q of the states ``(G, q)`` (plant subspace, DoS-model state),
merged by the canonical key of ``G``: layer ``d`` holds the unresolved states reached by an
admissible prefix of length ``d``.  It terminates without a horizon: if every admissible
``σ`` resolves, the unresolved states form a finite DAG (König's lemma) and the layers empty
at the worst time; otherwise a doomed state or a reachable cycle of unresolved states (or,
with a horizon, an unresolved last layer) proves *not resolved*.

Layer: ``verify``, above :mod:`verify.worsttime.explore_state` (the states, their keys,
the doom test, the cycle search, the budgets) and :mod:`verify.runtime.budget`.  Driven by
:func:`verify.worsttime.explore.worst_case_time`, which picks the DoS model to explore
(for bounded runs the essential receptions of :mod:`verify.worsttime.essential`).

The proofs: :doc:`/explanation/worst-time` (section "Termination").

References
----------
``assump:consecutiveDOS`` and Section IV-B3 (``O_σ(k)``); ``assump:duration``,
``assump:freq``.
"""

from __future__ import annotations

import time
from array import array
from typing import TYPE_CHECKING, Any, Hashable

from verify.dos.consecutive import ProgressCallback
from verify.exact.subspaces import Subspace
from verify.worsttime.explore_state import RESOLVED, StateEncoding, compact_key, find_cycle, state_budget
from verify.runtime.budget import checkpoint

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["LayeredExplorer"]


class LayeredExplorer:
    def __init__(self, enc: StateEncoding, model: Any, *, horizon: int | None, max_states: int | None,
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

    def node(self, G: Subspace, q: Hashable) -> int:
        if G.dim == 0:
            return RESOLVED
        key = (compact_key(G), q)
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
            state_budget(len(self.qstate), self.max_states, self.depth, self.stats)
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
        found = find_cycle(self.succ, self.dims, self.stats)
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
                if v != RESOLVED and v not in back:
                    back[v] = (u, bit)
                    queue.append(v)
        bits = []
        while target != 0:
            target, bit = back[target]
            bits.append(str(bit))
        return "".join(reversed(bits))

    def run(self) -> dict:
        start = self.node(self.enc.start, self.model.start)
        if start == RESOLVED:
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
                    if j == RESOLVED:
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
        import networkx as nx     # only here: the searches themselves never need it (start-up)

        G = nx.DiGraph(mode=self.enc_mode, model=self.model_name)
        G.add_node("resolved", dim=0, state="", resolved=True, first_depth=-1)
        for i, q in enumerate(self.qstate):
            G.add_node(i, dim=self.dims[i], state=_label(self.model, q), resolved=False,
                       doomed=self.doom[i], first_depth=self.first_depth[i])
        for i, out in enumerate(self.succ):
            if out is None:
                continue
            for bit, j in out:
                G.add_edge(i, "resolved" if j == RESOLVED else j, sigma=bit)
        return G


def _label(model: Any, q: Hashable) -> str:
    f = getattr(model, "state_label", None)
    return f(q) if f is not None else str(q)
