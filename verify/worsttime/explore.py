"""Worst-case detection time under DoS: exact exploration of DoS automata.

Layer: ``verify``, above :mod:`verify.exact.subspaces`, :mod:`verify.observability.primitives`,
:mod:`verify.dos.models` (the DoS models), :mod:`verify.dos.consecutive` (η consecutive data,
which bound the time under the averaged model) and :mod:`verify.runtime.budget` (every long
loop calls :func:`~verify.runtime.budget.checkpoint`).  Imports python-flint and networkx;
nothing heavy, and nothing from :mod:`verify.decision.decide` (the exploration terminates on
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

The search is split by idea: :mod:`verify.worsttime.explore_state` (the time-invariant
state ``(G, q)``, the doom test, the cycle search), :mod:`verify.worsttime.essential`
(dominance for bounded runs: the essential-receptions automaton, Lemma 1 and Theorem 1),
:mod:`verify.worsttime.explore_layers` (the layered exploration over Q and its
termination), :mod:`verify.worsttime.explore_modp` (post-reception states modulo a
prime, confirmed over Q) and :mod:`verify.worsttime.explore_result`
(:class:`WorstCaseResult`).  This module chooses among them (:func:`worst_case_time`);
before any exploration it asks the decision (:mod:`verify.decision.first`), which
answers a not-observable query with a certificate at the decision's speed.

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> from verify.dos.models import bounded_runs
>>> R = exact_matrix([["3/5", "-4/5"], ["4/5", "3/5"]]); C = exact_matrix([[1, 0]])
>>> r = worst_case_time(R, C, bounded_runs(3))
>>> r.worst_case_time, r.worst_case_pattern, r.resolved
(8, '00010001', True)
>>> A = exact_matrix([[0, 1, 0], [0, 0, 1], [1, 0, 0]]); C3 = exact_matrix([[1, 0, 0]])
>>> s = worst_case_time(A, C3, bounded_runs(1))       # ex:cycle: attack at 1, 4, 7, ...
>>> s.resolved, s.unresolved_reason, s.unresolved_pattern, s.cycle_length
(False, 'cycle', '101', 3)
"""



from __future__ import annotations

import time
from fractions import Fraction
from typing import Any, Sequence

import flint

from verify.dos.consecutive import (ConsecutiveResult, ProgressCallback, check_budget_args,
                                    consecutive_worst_time)
from verify.dos.models import DosConstraints, as_model
from verify.exact.matrices import check_pair, identity, matrix_power, nullspace, vstack
from verify.decision.first import decision_certificate
from verify.decision.periodic_bound import periodic_lower_bound
from verify.decision.scale import reused_krylov_rows
from verify.worsttime.essential import EssentialReceptions, bounded_runs_varpi
from verify.worsttime.explore_layers import LayeredExplorer
from verify.worsttime.explore_modp import runs_modulo_primes
from verify.worsttime.explore_result import WorstCaseResult
from verify.worsttime.explore_state import StateEncoding
from verify.observability.primitives import observability_index
from verify.runtime.budget import checkpoint, memory_limit_bytes, remaining, time_limit
from verify.runtime.errors import BudgetExhausted, InputError, InvalidArgument, NotObservableError

__all__ = [
    "worst_case_time",
    "averaged_worst_case_time",
    "unresolved_certificate",
]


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
        ``worst_case_time`` (the first time the state is determined, maximized over the
        admissible patterns; ``None`` when some pattern never resolves) and the pattern
        ``worst_case_pattern`` attaining it, or ``unresolved_pattern`` with its reason;
        ``states``, ``depth``, ``seconds`` and ``method`` describe the search.
        When the decision shows that some admissible pattern never resolves
        (:func:`verify.decision.first.decision_certificate`: always found for
        bounded runs), that certificate, with no exploration (``states == 0``); not with
        ``keep_graph`` or ``prune=False``, which explore.

    Raises
    ------
    InputError, InvalidArgument, DimensionError, ParseError
        Bad matrices, ``model``, ``mode``, ``horizon``, ``max_states`` or ``timeout``.
    BudgetExhausted
        More than ``max_states`` states, or ``timeout`` passed; ``stats`` holds the states seen,
        the depth reached and the seconds, and for bounded runs ``lower_bound`` and
        ``lower_bound_pattern``: the certified lower bound of
        :func:`verify.decision.periodic_bound.periodic_lower_bound`, computed before exploring
        (the worst time is at least ``lower_bound``; the pattern's prefix one bit shorter is
        unresolved over Q).

    See Also
    --------
    verify.decision.decide.decide :
        whether every admissible pattern is resolved at all (``ϖ`` consecutive losses).
    verify.decision.decide.max_varpi : the largest ``ϖ`` for which the worst time is finite.
    WorstCaseResult : the fields of the result.
    verify.dos.models.DosConstraints :
        the duration, frequency and consecutive DoS bounds as a model.
    verify.decision.periodic_bound.periodic_lower_bound :
        the certified lower bound reported when the budget runs out.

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
        out = holder["stats"]() if "stats" in holder else {"states": 0, "depth": 0}
        return {"stage": holder["stage"], **out, **holder.get("bound", {})}

    def stage(name: str) -> None:          # on the progress line and in a time limit's stats
        holder["stage"] = name
        checkpoint({"stage": name, **holder.get("bound", {})})

    # The state encoding and the decision consulted first ask for the same Krylov rows: one
    # computation, kept for this call only.
    with time_limit(timeout, what="worst-time exploration", stats=stats), reused_krylov_rows():
        t0 = time.monotonic()
        holder["stage"] = "time-invariant encoding"
        enc = StateEncoding(A, C, mode)
        # With an unobservable direction (enc.Z) the start or depth 1 is doomed: the exploration
        # answers at once.  Otherwise the decision comes first (verify.decision.first).
        if enc.Z is None and prune is not False and not keep_graph:
            stage("the decision first")
            cert = decision_certificate(A, C, m, mode)
            if cert is not None:
                return _never_resolved(cert, mode, m.describe(), horizon, time.monotonic() - t0)
        bound = None
        if varpi is not None and horizon is None and enc.Z is None:
            # a certified lower bound first (verify.decision.periodic_bound: a few ranks modulo p,
            # well under a millisecond on small plants), reported if the exploration runs out
            holder["stage"] = "lower bound"     # relayed by periodic_lower_bound, with its value
            left = remaining()          # a quarter of what is left beyond the row count's value
            bound = periodic_lower_bound(A, C, varpi, mode,
                                         exact_seconds=None if left is None else max(left / 4, 1e-3))
            if bound is not None:
                holder["bound"] = {"lower_bound": bound.lower_bound,
                                   "lower_bound_pattern": bound.pattern}
        stage("exploration")
        try:
            result = _explore(A, C, m, mode, varpi, enc, horizon, max_states, progress, keep_graph,
                              prune, holder)
        except BudgetExhausted as exc:
            exc.stats.update(holder.get("bound", {}))
            exc.stats.setdefault("stage", holder["stage"])
            raise
    if bound is not None and result.resolved and result.worst_case_time < bound.lower_bound:
        raise AssertionError(f"the worst time {result.worst_case_time} is below the certified "
                             f"lower bound {bound.lower_bound} ({bound.pattern})")
    return result


def _explore(A, C, m, mode, varpi, enc, horizon, max_states, progress, keep_graph, prune,
             holder) -> WorstCaseResult:
    """The exploration :func:`worst_case_time` chooses (the decision has not answered)."""
    essential = varpi is not None and prune is not False
    if essential and horizon is None and not keep_graph and enc.invertible and enc.Z is None \
            and enc.n > 0:
        fast = runs_modulo_primes(A, C, varpi, mode, m.describe(), max_states=max_states,
                                   progress=progress, holder=holder)
        if fast is not None:
            return fast
    explored = EssentialReceptions(varpi) if essential else m
    prune_layers = varpi is None and (prune is True or (
        prune is None and isinstance(m, DosConstraints)
        and (m.duration is not None or m.frequency is not None)))
    ex = LayeredExplorer(enc, explored, horizon=horizon, max_states=max_states,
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


def _never_resolved(cert: tuple, mode: str, model: str, horizon: int | None,
                    seconds: float) -> WorstCaseResult:
    """The result of a query the decision answered (:mod:`verify.decision.first`)."""
    prefix, cycle, x0 = cert
    return WorstCaseResult(
        worst_case_time=None, worst_case_pattern=None, resolved=False,
        unresolved_pattern=prefix + cycle, unresolved_reason="cycle", cycle_length=len(cycle),
        states=0, depth=0, seconds=seconds, mode=mode, model=model, horizon=horizon,
        method="the decision first: a periodic certificate admissible in the DoS model "
               "(no exploration)", certificate=cert)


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
    checked independently (:func:`verify.certify.certificate.check_certificate`).  None for resolved
    results or the ``"horizon"`` case.

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> from verify.dos.models import bounded_runs
    >>> A = exact_matrix([[0, 1, 0], [0, 0, 1], [1, 0, 0]]); C = exact_matrix([[1, 0, 0]])
    >>> unresolved_certificate(A, C, worst_case_time(A, C, bounded_runs(1)))
    ('', '101', [Fraction(0, 1), Fraction(1, 1), Fraction(0, 1)])
    """
    if result.resolved or result.unresolved_reason not in ("cycle", "doomed"):
        return None
    if result.certificate is not None:
        prefix, cycle, x0 = result.certificate
        return prefix, cycle, list(x0)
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
