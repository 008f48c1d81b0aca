"""``decide SYSTEM --automaton FILE`` and ``worst-time SYSTEM --automaton FILE`` (verify.worsttime.automaton).

FILE is a DoS automaton in JSON ({"states", "start", "transitions": [[u, sigma, v], ...]}) or
GraphML (graph attribute start, edge attribute sigma); every infinite path from the start is an
admissible pattern (states without an infinite future are dropped).  Exit 0: every admissible
pattern is resolved, with the exact worst time and a pattern; 1: a lasso certificate
prefix.cycle^omega and x0 (Theorem 6 of verify/worsttime/automaton.py: no horizon needed).  Examples of
the format: docs/automata/ (varpi, window and a duration model up to a counter bound).

decide JSON keys: system, kind ("automaton"), n, outputs, mode, automaton (the trimmed
automaton), period, verdict, worst_case_time, worst_case_pattern, certificate (null or
{prefix, cycle, x0}), states, seconds, A, C, modes_coincide, reason.  'dosbench certify'
re-checks it (verify.certify.automaton).
"""

from __future__ import annotations

import time

from verify.runtime.budget import time_limit
from dosbench.cli.commands._common import decide_limits, emit_document, pattern_lines, verdict_word
from verify.worsttime.documents import as_worst_case_result, automaton_document, certificate_json

__all__ = ["run_decide_automaton", "decide_automaton", "worst_time_automaton"]


def run_decide_automaton(args) -> int:
    """``decide --automaton FILE`` (called by dosbench.cli.commands.decide): reads the automaton
    and the system, then prints or writes what :func:`decide_automaton` finds."""
    from verify.worsttime.automaton import read_automaton
    from dosbench.cli.commands._params import load_system_arg

    max_states, timeout = decide_limits(args)
    start = time.perf_counter()
    stats = {"stage": "reading the automaton"}
    with time_limit(timeout, what="decide", stats=lambda: dict(stats)):
        aut = read_automaton(args.automaton)
        stats["stage"] = "reading the system"
        system = load_system_arg(args)
        doc, code, describe = decide_automaton(system, aut, args.mode, max_states, args.automaton,
                                               stats=stats, start=start)
    emit_document(args, doc, describe)
    return code


def decide_automaton(system, aut, mode: str, max_states: int | None, label: str, *,
                     stats: dict | None = None, start: float | None = None):
    """The answer of ``decide --automaton FILE`` for one system, printed by nobody.

    Parameters
    ----------
    system : verify.systems.system.System
    aut : verify.worsttime.automaton.Automaton
        As read by :func:`verify.worsttime.automaton.read_automaton`.
    mode : {"observability", "reconstructability"}
    max_states : int or None
        The state budget of the product exploration.
    label : str
        How the text names the automaton (the ``FILE`` given).
    stats : dict, optional
        Its ``"stage"`` follows the work (the partial statistics of the caller's time limit).
    start : float, optional
        ``time.perf_counter()`` when the command started (the document's ``seconds``).

    Returns
    -------
    tuple
        ``(document, exit code, text)``: the document of
        :func:`verify.worsttime.documents.automaton_document`, 0 (every admissible pattern is
        resolved) or 1, and a function of the document giving the text.

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> from verify.worsttime.automaton import Automaton
    >>> one_loss = Automaton.from_json({"states": [0, 1], "start": 0,
    ...                                 "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]}, "one_loss")
    >>> doc, code, text = decide_automaton(load_system("circulant4"), one_loss, "observability",
    ...                                    None, "one_loss")
    >>> doc["verdict"], code, doc["certificate"]["cycle"]
    ('not_observable', 1, '01')
    >>> text(doc).splitlines()[0]
    'circulant4: n = 4, mode observability, automaton one_loss (2 live states): NOT OBSERVABLE'
    """
    from verify.worsttime.automaton import automaton_worst_time
    from verify.exact.periods import eigenvalue_ratio_period

    start = time.perf_counter() if start is None else start
    stats = {} if stats is None else stats
    stats["stage"] = "product exploration"
    result = automaton_worst_time(system.A, system.C, aut, mode, max_states=max_states)
    period = eigenvalue_ratio_period(system.A)
    doc = automaton_document(system, aut, result, mode, period, round(time.perf_counter() - start, 6))

    def describe(doc: dict) -> str:
        lines = [f"{system.name}: n = {system.n}, mode {mode}, automaton {label} "
                 f"({len(aut.succ)} live states): {verdict_word(result.resolved, mode)}"]
        lines += pattern_lines(result.resolved, result.worst_case_time, result.worst_case_pattern,
                               doc["certificate"])
        return "\n".join(lines + [f"  reason: {result.reason}"])

    return doc, 0 if result.resolved else 1, describe


def worst_time_automaton(system, path, mode, max_states, timeout):
    """``(WorstCaseResult, extra JSON keys)`` for ``worst-time --automaton``."""
    from verify.worsttime.automaton import automaton_worst_time, read_automaton
    aut = read_automaton(path)
    r = automaton_worst_time(system.A, system.C, aut, mode, max_states=max_states, timeout=timeout)
    res = as_worst_case_result(
        r, mode, f"automaton({path})",
        "layers over Q of (subspace, automaton state) with the periodic lasso test "
        "(the exact search over the automaton)")
    return res, {"certificate": certificate_json(r.certificate)}
