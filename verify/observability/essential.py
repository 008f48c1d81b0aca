"""Dominance for bounded runs: the essential-receptions automaton that the worst-time search explores.

Layer: ``verify``, above :mod:`verify.dos.models`.  Used by
:mod:`verify.observability.explore` (:func:`~verify.observability.explore.worst_case_time`)
and :mod:`verify.observability.explore_modp`; the states ``(W, r)`` and the recursions are
those of :mod:`verify.observability.explore_state`, the *Termination* argument that of
:mod:`verify.observability.explore_layers`.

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


References
----------
``assump:consecutiveDOS``; DESIGN wave-2 note "Dominance in worst-time exploration".
"""

from __future__ import annotations

from typing import Any

from verify.dos.models import DosConstraints, as_model
from verify.runtime.errors import InvalidArgument

__all__ = [
    "EssentialReceptions",
    "bounded_runs_varpi",
]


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
