"""The duration-bound queries of ``dosbench decide`` and ``dosbench worst-time`` (verify.worsttime.duration).

``decide SYSTEM --nu-d-threshold``: the exact nu_d* (Theorem 2 of verify/worsttime/duration.py) with a
maximizing residue set R, a basis of V_R and the period L.  Exit 0.

``decide SYSTEM --duration PI_D,NU_D``: the verdict under Phi_d(k) <= PI_D + NU_D k for every k
(assump:duration), with the exact worst time and an attaining pattern (exit 0) or a
certificate sigma = prefix.cycle^omega, x0 (exit 1).  ``worst-time SYSTEM --duration ...``
without --horizon runs the same search (Theorem 4: no horizon needed).

``decide SYSTEM --nu-d-threshold --frequency PI_F,NU_F``: also the exact asymptotic
(nu_d, nu_f) region (Theorem 5 of verify/worsttime/region.py; PI_F does not matter asymptotically) and
nu_d*(NU_F).

JSON keys of both decide documents: system, kind ("nu_d_threshold" or "duration"), n, outputs,
mode, period, unobservable_dim_AL, nu_d_threshold, threshold_included, witness_residues,
witness_basis, then for "nu_d_threshold": frequency ([PI_F, NU_F] or null), region (null, or the
polygon's vertices [[nu_d, nu_f], ...]), region_all_pairs, nu_d_threshold_at_nu_f; for
"duration": duration ([PI_D, NU_D]), frequency ([PI_F, NU_F] or null: decide --duration
--frequency runs verify/worsttime/frequency.py, Theorem 7), verdict, worst_case_time, worst_case_pattern, certificate
(null or {prefix, cycle, x0}) and states; then paper, seconds, A, C, modes_coincide, reason.  'dosbench certify' re-checks both (verify.certify.duration).
"""

from __future__ import annotations

import time
from fractions import Fraction

from verify.runtime.budget import time_limit
from dosbench.cli.commands._common import decide_limits, emit_document, pattern_lines, verdict_word
from verify.dos.parameters import read_bound
from verify.worsttime.documents import duration_document, threshold_document

__all__ = ["region_lines", "run_decide", "decide_duration", "describe_threshold", "exact_lines"]


def describe_threshold(doc: dict) -> list[str]:
    """Text lines: the exact threshold beside the paper's sufficient conditions."""
    lines = []
    if doc["threshold_included"]:
        lines.append(f"  exact: (C2) holds for every Pi_d and every nu_d in [0, 1]")
    elif doc["nu_d_threshold"] == "0":
        lines.append("  exact: nu_d* = 0: no nu_d guarantees (C2) for every Pi_d")
    else:
        lines.append(f"  exact: (C2) holds for every Pi_d iff nu_d < nu_d* = {doc['nu_d_threshold']} "
                     f"(L = {doc['period']}, R = {doc['witness_residues']}, "
                     f"dim V_R = {len(doc['witness_basis'])})")
    p = doc["paper"]
    if p["eta"] is not None:
        lines.append(f"  paper: thm:DoS_duration needs nu_d < 1/eta = {p['thm_DoS_duration']} (eta = "
                     f"{p['eta']}); thm:DoS_frequency_duration needs {p['thm_DoS_frequency_duration']}")
    return lines


def region_lines(doc: dict) -> list[str]:
    """Text lines for the frequency region of a threshold document (verify/worsttime/region.py)."""
    if doc.get("region") is None:
        return []
    if doc["region_all_pairs"]:
        return ["  exact with a frequency bound: (C2) holds for every (nu_d, nu_f)"]
    if not doc["region"]:
        return ["  exact with a frequency bound: no (nu_d, nu_f) guarantees (C2) for every Pi_d, Pi_f"]
    shown = ", ".join(f"({d}, {f})" for d, f in doc["region"])
    nu_f = doc["frequency"][1]
    return [f"  exact with a frequency bound (the exact region): (C2) holds for every Pi_d, "
            f"Pi_f iff (nu_d, nu_f) lies in the polygon {shown} off its side nu_d = nu_d*(nu_f)",
            f"  at nu_f = {nu_f}: nu_d < nu_d*(nu_f) = {doc['nu_d_threshold_at_nu_f']}"]


def _describe(doc: dict) -> str:
    word = verdict_word(doc["verdict"] == "observable", doc["mode"])
    Pi, nu = doc["duration"]
    freq = "" if doc["frequency"] is None else f", Pi_f = {doc['frequency'][0]}, nu_f = {doc['frequency'][1]}"
    lines = [f"{doc['system']}: n = {doc['n']}, {doc['outputs']} output(s), mode {doc['mode']}",
             f"  Pi_d = {Pi}, nu_d = {nu}{freq}: {word}"]
    lines += pattern_lines(doc["verdict"] == "observable", doc.get("worst_case_time"),
                           doc.get("worst_case_pattern"), doc.get("certificate"))
    lines += describe_threshold(doc)
    lines.append(f"  reason: {doc['reason']}")
    return "\n".join(lines)


def run_decide(args) -> int:
    """``decide --nu-d-threshold`` or ``decide --duration`` (called by dosbench.cli.commands.decide):
    reads the options and the system, then prints or writes what :func:`decide_duration` finds."""
    from dosbench.cli.commands._params import load_system_arg

    duration = read_bound("duration", args.duration, "argument --duration", text=True)
    frequency = read_bound("frequency", args.frequency, "argument --frequency", text=True)
    max_states, timeout = decide_limits(args)
    start = time.perf_counter()
    stats = {"stage": "reading the system"}
    with time_limit(timeout, what="decide", stats=lambda: dict(stats)):
        system = load_system_arg(args)
        doc, code, text = decide_duration(system, args.mode, duration, frequency, max_states,
                                          stats=stats, start=start)
    emit_document(args, doc, text)
    return code


def decide_duration(system, mode: str, duration, frequency, max_states: int | None, *,
                    stats: dict | None = None, start: float | None = None):
    """The answer of ``decide --nu-d-threshold | --duration`` for one system, printed by nobody.

    Parameters
    ----------
    system : verify.systems.system.System
    mode : {"observability", "reconstructability"}
    duration, frequency : tuple of Fraction or None
        ``(PI_D, NU_D)`` and ``(PI_F, NU_F)`` as read by :func:`verify.dos.parameters.read_bound`;
        ``duration`` None: the threshold ``nu_d*`` (with the exact region when ``frequency``).
    max_states : int or None
        The state budget of the search.
    stats : dict, optional
        Its ``"stage"`` (and ``"n"``) follow the work, for the partial statistics of a time limit
        the caller runs this under.
    start : float, optional
        ``time.perf_counter()`` when the command started (the document's ``seconds``).

    Returns
    -------
    tuple
        ``(document, exit code, text)``: the document of
        :func:`verify.worsttime.documents.threshold_document` or
        :func:`verify.worsttime.documents.duration_document`, 0 or 1, and the text (a string, or
        a function of the document) that :func:`dosbench.cli.commands._common.emit_document`
        prints.

    Examples
    --------
    >>> from fractions import Fraction
    >>> from verify.systems.files import load_system
    >>> doc, code, text = decide_duration(load_system("circulant4"), "observability", None, None, None)
    >>> doc["kind"], doc["nu_d_threshold"], code
    ('nu_d_threshold', '1/4', 0)
    >>> doc, code, text = decide_duration(load_system("circulant4"), "observability",
    ...                                   (Fraction(1), Fraction(1, 2)), None, None)
    >>> doc["verdict"], code, text(doc).splitlines()[1]
    ('not_observable', 1, '  Pi_d = 1, nu_d = 1/2: NOT OBSERVABLE')
    """
    from verify.worsttime.duration import duration_worst_time, nu_d_threshold

    start = time.perf_counter() if start is None else start
    stats = {} if stats is None else stats
    stats.update(stage="threshold", n=system.n)
    th = nu_d_threshold(system.A, system.C, mode)
    if duration is None:
        region = None
        if frequency is not None:
            from verify.worsttime.region import frequency_region

            stats["stage"] = "frequency region"
            region = frequency_region(system.A, system.C, mode)
        doc = threshold_document(system, th, mode, round(time.perf_counter() - start, 6),
                                 frequency, region)
        text = "\n".join([f"{system.name}: n = {system.n}, mode {mode}, period L = {th.period}"]
                         + describe_threshold(doc) + region_lines(doc) + [f"  reason: {th.reason}"])
        return doc, 0, text
    if frequency is None:
        stats["stage"] = "reception-tree search"
        result = duration_worst_time(system.A, system.C, duration[0], duration[1], mode,
                                     max_states=max_states, threshold=th)
    else:
        from verify.worsttime.frequency import frequency_worst_time

        stats["stage"] = "duration and frequency search"
        result = frequency_worst_time(system.A, system.C, duration, frequency, mode,
                                      max_states=max_states)
    doc = duration_document(system, result, mode, duration, round(time.perf_counter() - start, 6),
                            threshold=th, frequency=frequency)
    return doc, 0 if result.resolved else 1, _describe


def exact_lines(exact: dict) -> list[str]:
    """Text lines for :func:`verify.worsttime.documents.exact_beside`."""
    if exact["threshold_included"]:
        head = "exact: (C2) holds for every Pi_d and every nu_d in [0, 1]"
    elif exact["nu_d_threshold"] == "0":
        head = "exact: nu_d* = 0, no nu_d guarantees (C2) for every Pi_d"
    else:
        head = (f"exact: (C2) holds for every Pi_d iff nu_d < nu_d* = "
                f"{exact['nu_d_threshold']} (L = {exact['period']}, R = {exact['witness_residues']})")
    lines = [head]
    if exact.get("region"):
        lines.append("  exact with a frequency bound (Theorem 5): (nu_d, nu_f) in the polygon "
                     + ", ".join(f"({d}, {f})" for d, f in exact["region"])
                     + " off its side nu_d = nu_d*(nu_f)")
    d = exact["duration"]
    if d is not None:
        if d["verdict"] == "observable":
            lines.append(f"  exact with these budgets: (C2) holds for every admissible pattern, worst "
                         f"time {d['worst_case_time']} (attained by {d['worst_case_pattern'] or '(empty)'})")
        else:
            c = d["certificate"]
            lines.append(f"  exact with these budgets: (C2) FAILS: sigma = '{c['prefix']}' then "
                         f"'{c['cycle']}' repeated hides x0 = [{', '.join(c['x0'])}]")
    return lines
