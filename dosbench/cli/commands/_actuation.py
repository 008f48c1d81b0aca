"""The actuation-channel branch of ``dosbench decide`` and ``dosbench worst-time``
(``--mode reachability | controllability | detectability | stabilizability``).

Thin: reads the system (``B`` for the control modes, ``C`` for detectability), calls one
query of :mod:`verify.actuation.decide` or :mod:`verify.actuation.worst_time`, prints, maps the
verdict to the exit code (0 holds, 1 fails, 2 bad input, 3 budget or time limit).
"""

from __future__ import annotations

import time

from dosbench.cli.commands._common import emit_document, print_json
from dosbench.cli.commands._params import load_system_arg
from verify.runtime.budget import time_limit
from verify.runtime.errors import InputError

__all__ = ["run_decide_actuation", "run_decide_automaton_detectability",
           "run_decide_automaton_stabilizability", "run_decide_dual",
           "run_decide_duration_actuation",
           "run_worst_time_actuation", "system_matrix"]


def system_matrix(system, mode: str):
    """``B`` (control modes) or ``C`` (detectability) of ``system``; no ``B``: one clear error."""
    if mode == "detectability":
        return system.C
    if system.B is None:
        raise InputError(f"system {system.name} has no input matrix B: mode {mode} is about the "
                         "actuation channel and needs B (add B to the system file)")
    return system.B


def _describe(doc: dict, max_run: bool) -> str:
    lines = [f"{doc['system']}: n = {doc['n']}, mode {doc['mode']}"]
    mv = doc["max_varpi"]
    if doc["varpi"] is None:
        lines.append(f"  {doc['verdict']} under every finite varpi (max_varpi: unbounded)")
    else:
        lines.append(f"  varpi = {doc['varpi']}: {doc['verdict'].replace('_', ' ').upper()}")
    lines.append(f"  max_varpi = {mv}" + (" (fails even without losses)" if mv == -1 else "")
                 + f", period L = {doc['period']}, A {'invertible' if doc['invertible'] else 'singular'}")
    cert = doc["certificate"]
    if cert is not None:
        w = "" if cert["w"] is None else f", w = [{', '.join(cert['w'])}]"
        lines.append(f"  certificate ({cert['kind']}): sigma = '{cert['prefix']}' then "
                     f"'{cert['cycle']}' repeated (1 = received){w}")
    lines.append(f"  reason: {doc['reason']}")
    return "\n".join(lines)


def run_decide_dual(args, max_states: int | None = None, timeout: float | None = None) -> int:
    """``decide --mode reachability|controllability --duration | --nu-d-threshold | --automaton``:
    the sensor-channel decision of the dual ``(A^-T, B^T)`` under the same patterns (invertible
    ``A``; :doc:`/explanation/actuation`, theorem 1), wrapped in a document of kind
    ``actuation_dual`` that ``certify`` checks (the inner document, and that it is the dual).
    Singular ``A`` under ``--duration`` or ``--automaton``: the search of
    :mod:`verify.actuation.automaton`, a worst-time document (theorems 7, 8 and 10)."""
    from verify.actuation.decide import VERDICTS
    from verify.exact.matrices import matrix_to_strings
    from verify.runtime.io import json_text, write_atomic
    from verify.systems.system import System

    if args.mode == "detectability" and args.automaton is not None:
        return run_decide_automaton_detectability(args)
    if args.mode == "stabilizability" and args.automaton is not None:
        return run_decide_automaton_stabilizability(args)
    if args.mode not in ("reachability", "controllability"):
        return run_decide_duration_actuation(args)
    if getattr(args, "output", None):
        from verify.runtime.io import check_output_path

        check_output_path(args.output)
    system = load_system_arg(args)
    B = system_matrix(system, args.mode)
    basis = None
    if system.A.det() == 0:
        if args.mode == "reachability" and args.frequency is not None and args.nu_d_threshold:
            raise InputError(f"mode {args.mode} under --nu-d-threshold with --frequency needs an "
                             f"invertible A (that of {system.name} is singular); use "
                             "--nu-d-threshold alone, or --duration with --frequency")
        if not args.nu_d_threshold:
            return _run_singular(args, system, B, max_states, timeout)
        from verify.actuation.decide import _prepare

        prepared = _prepare(system.A, B, args.mode)
        if args.mode == "reachability" or prepared.F.r == 0:
            if args.frequency is not None:
                raise InputError(f"A of {system.name} is nilpotent: --nu-d-threshold with "
                                 "--frequency is not decided for it (use --nu-d-threshold alone)")
            return _run_threshold(args, system, B, prepared, timeout)
        Ad, Cd = prepared.dual                 # theorem 7 (i): the dual of the invertible part
        basis = matrix_to_strings(_columns_of(prepared.F.T, prepared.F.m))
    else:
        Ad, Cd = system.A.inv().transpose(), B.transpose()
    dual = System(f"{system.name}_dual", "discrete", Ad, Cd)
    inner, code, describe = _decide_on_dual(args, dual, max_states, timeout)
    holds, fails = VERDICTS[args.mode]
    verdict = inner.get("verdict")
    verdict = None if verdict is None else (holds if verdict == "observable" else fails)
    doc = {"kind": "actuation_dual", "system": system.name, "mode": args.mode, "verdict": verdict,
           "A": matrix_to_strings(system.A), "B": matrix_to_strings(B), "dual": inner}
    if basis is not None:
        doc["invertible_basis"] = basis
    if getattr(args, "output", None):
        write_atomic(args.output, json_text(doc) + "\n")
    if args.json:
        print_json(doc)
    else:
        what = "" if verdict is None else f": {verdict.replace('_', ' ').upper()}"
        which = "(A^-T, B^T)" if basis is None else "of the invertible part (A_I^-T, B_I^T)"
        print(f"{system.name}: mode {args.mode}, decided on the dual {which} under the same "
              f"loss patterns{what}")
        shown = describe(inner) if callable(describe) else describe
        print("\n".join("  " + line for line in shown.rstrip("\n").splitlines()))
    return code


def _decide_on_dual(args, dual, max_states: int | None, timeout: float | None):
    """``(document, exit code, text)`` of the sensor-channel decision of ``dual`` in mode
    observability under the patterns of ``args`` (``--automaton FILE``, or ``--duration`` /
    ``--nu-d-threshold`` with ``--frequency``): the same computation as ``decide`` of that
    system, on the system in memory."""
    start = time.perf_counter()
    if args.automaton is not None:
        from dosbench.cli.commands._automaton import decide_automaton
        from verify.worsttime.automaton import read_automaton

        stats = {"stage": "reading the automaton"}
        with time_limit(timeout, what="decide", stats=lambda: dict(stats)):
            aut = read_automaton(args.automaton)
            return decide_automaton(dual, aut, "observability", max_states, args.automaton,
                                    stats=stats, start=start)
    from dosbench.cli.commands._duration import decide_duration
    from verify.dos.parameters import read_bound

    duration = read_bound("duration", args.duration, "argument --duration", text=True)
    frequency = read_bound("frequency", args.frequency, "argument --frequency", text=True)
    stats = {"stage": "threshold"}
    with time_limit(timeout, what="decide", stats=lambda: dict(stats)):
        return decide_duration(dual, "observability", duration, frequency, max_states,
                               stats=stats, start=start)


def _run_threshold(args, system, B, prepared, timeout) -> int:
    """``decide --mode reachability --nu-d-threshold`` of a singular ``A``, and
    ``--mode controllability --nu-d-threshold`` of a nilpotent ``A`` (theorem 9): a document of
    kind ``actuation_threshold`` with the windows' witness cycle and the dual's threshold
    document."""
    from verify.actuation.threshold import nu_d_threshold_actuation
    from verify.exact.matrices import matrix_to_strings
    from verify.exact.numbers import format_rational
    from verify.systems.system import System
    from verify.worsttime.documents import threshold_document

    start = time.perf_counter()
    with time_limit(timeout, what="decide", stats=lambda: {"stage": f"mode {args.mode} threshold"}):
        th = nu_d_threshold_actuation(system.A, B, args.mode)
        dual = basis = None
        if th.dual is not None:
            dual_system = System(f"{system.name}_dual", "discrete", *prepared.dual)
            dual = threshold_document(dual_system, th.dual, "observability", None)
            basis = matrix_to_strings(_columns_of(prepared.F.T, prepared.F.m))
    doc = {"kind": "actuation_threshold", "system": system.name, "mode": args.mode,
           "n": system.n, "inputs": B.ncols(), "nu_d_threshold": format_rational(th.value),
           "threshold_included": th.included, "limited_by": th.limited_by,
           "windows": None if th.windows is None else th.windows.to_dict(),
           "dual": dual, "invertible_basis": basis,
           "seconds": round(time.perf_counter() - start, 6),
           "A": matrix_to_strings(system.A), "B": matrix_to_strings(B), "reason": th.reason}

    def describe(doc: dict) -> str:
        head = f"{system.name}: n = {system.n}, mode {args.mode}, A singular"
        if doc["threshold_included"]:
            line = f"  exact: {args.mode} holds for every Pi_d and every nu_d in [0, 1]"
        elif doc["nu_d_threshold"] == "0":
            line = f"  exact: nu_d* = 0: no nu_d guarantees {args.mode} for every Pi_d"
        else:
            line = (f"  exact: {args.mode} holds for every Pi_d iff nu_d < nu_d* = "
                    f"{doc['nu_d_threshold']} (limited by: {doc['limited_by'].replace('_', ' ')})")
        lines = [head, line]
        if doc["windows"] is not None and doc["limited_by"] in ("windows", "both"):
            w = doc["windows"]
            lines.append(f"  witness: the loss pattern '{w['cycle']}' repeated from time 0 never "
                         f"reaches and loses a fraction {w['threshold']} of the packets")
        lines.append(f"  reason: {doc['reason']}")
        return "\n".join(lines)

    emit_document(args, doc, describe)
    return 0
def _describe_duration(doc: dict) -> str:
    lines = [f"{doc['system']}: n = {doc['n']}, mode {doc['mode']}, period L = {doc['period']}"]
    nu = doc["nu_d_threshold"]
    if nu is None:
        lines.append(f"  {doc['mode']} under every loss pattern (no threshold): A is Schur stable "
                     "or nilpotent")
    else:
        lines.append(f"  exact: {doc['mode']} under the duration bound, for every Pi_d, iff "
                     f"nu_d < nu* = {nu} (R = {doc['witness_residues']})")
    if doc["duration"] is not None:
        both = "" if doc["frequency"] is None else f", frequency = {','.join(doc['frequency'])}"
        lines.append(f"  duration = {','.join(doc['duration'])}{both}: "
                     f"{doc['verdict'].replace('_', ' ').upper()}")
    cert = doc["certificate"]
    if cert is not None:
        where = "for every Pi_d" if doc["frequency"] is None else "under both bounds"
        lines.append(f"  certificate ({cert['kind']}): sigma = '{cert['cycle']}' repeated from "
                     f"time 0 (1 = received), admissible {where}")
    lines.append(f"  reason: {doc['reason']}")
    return "\n".join(lines)


def run_decide_duration_actuation(args) -> int:
    """``decide --mode detectability|stabilizability --duration PI,NU [--frequency PI_F,NU_F] |
    --nu-d-threshold``: exact under the duration bound (theorem 5 of
    :doc:`/explanation/actuation`); with both bounds, decided when the duration bound alone
    proves it or a periodic pattern satisfies both, else refused (automata: theorems 6 and 11)."""
    from dosbench.cli.commands._common import decide_limits
    from verify.actuation.duration import actuation_duration_document
    from verify.dos.parameters import read_bound

    if args.frequency is not None and args.duration is None:
        raise InputError(f"mode {args.mode} is not decided under --frequency with --nu-d-threshold "
                         "(no exact method for it yet); use --duration (with or without "
                         "--frequency), --nu-d-threshold, --automaton, --varpi or --max-varpi")
    duration = read_bound("duration", args.duration, "argument --duration", text=True)
    frequency = read_bound("frequency", args.frequency, "argument --frequency", text=True)
    _, timeout = decide_limits(args)        # -o FILE checked writable before any work
    start = time.perf_counter()
    with time_limit(timeout, what="decide", stats=lambda: {"stage": f"mode {args.mode}, duration"}):
        system = load_system_arg(args)
        M = system_matrix(system, args.mode)
        doc = actuation_duration_document(system.A, M, args.mode, duration=duration,
                                          frequency=frequency, system=system.name)
    doc["seconds"] = round(time.perf_counter() - start, 6)
    emit_document(args, doc, _describe_duration)
    return 0 if doc["verdict"] is None or not doc["verdict"].startswith("not_") else 1


def run_decide_automaton_detectability(args) -> int:
    """``decide --mode detectability --automaton FILE``: exact (theorem 6 of
    :doc:`/explanation/actuation`), the depth by which every admissible prefix leaves only
    decaying hidden states, or a lasso certificate."""
    from dosbench.cli.commands._common import decide_limits
    from verify.actuation.detect_automaton import automaton_detectability_document, detectability_automaton
    from verify.worsttime.automaton import read_automaton

    max_states, timeout = decide_limits(args)
    start = time.perf_counter()
    with time_limit(timeout, what="decide", stats=lambda: {"stage": "detectability, automaton"}):
        aut = read_automaton(args.automaton)
        system = load_system_arg(args)
        result = detectability_automaton(system.A, system.C, aut, max_states=max_states)
        doc = automaton_detectability_document(system.A, system.C, aut, result, system=system.name,
                                               seconds=round(time.perf_counter() - start, 6))

    def describe(d: dict) -> str:
        lines = [f"{d['system']}: n = {d['n']}, mode detectability, automaton {args.automaton}, "
                 f"period L = {d['period']}", f"  {d['verdict'].replace('_', ' ').upper()}"]
        if d["certificate"] is not None:
            lines.append(f"  certificate: sigma = '{d['certificate']['prefix']}' then "
                         f"'{d['certificate']['cycle']}' repeated (1 = received), a run of the automaton")
        lines.append(f"  reason: {d['reason']}")
        return "\n".join(lines)

    emit_document(args, doc, describe)
    return 0 if result.holds else 1


def run_decide_automaton_stabilizability(args) -> int:
    """``decide --mode stabilizability --automaton FILE``: exact (theorem 11 of
    :doc:`/explanation/actuation`), the depth by which every admissible prefix has reached the
    unstable part, or a lasso certificate; refused (exit 2) when a factor of the characteristic
    polynomial has roots on the unit circle and on both sides of it."""
    from dosbench.cli.commands._common import decide_limits
    from verify.actuation.stab_automaton import automaton_stabilizability_document, stabilizability_automaton
    from verify.worsttime.automaton import read_automaton

    max_states, timeout = decide_limits(args)
    start = time.perf_counter()
    with time_limit(timeout, what="decide", stats=lambda: {"stage": "stabilizability, automaton"}):
        aut = read_automaton(args.automaton)
        system = load_system_arg(args)
        B = system_matrix(system, args.mode)
        result = stabilizability_automaton(system.A, B, aut, max_states=max_states)
        doc = automaton_stabilizability_document(system.A, B, aut, result, system=system.name,
                                                 seconds=round(time.perf_counter() - start, 6))

    def describe(d: dict) -> str:
        lines = [f"{d['system']}: n = {d['n']}, mode stabilizability, automaton {args.automaton}, "
                 f"period L = {d['period']}", f"  {d['verdict'].replace('_', ' ').upper()}"]
        if d["certificate"] is not None:
            lines.append(f"  certificate: sigma = '{d['certificate']['prefix']}' then "
                         f"'{d['certificate']['cycle']}' repeated (1 = received), a run of the automaton")
        lines.append(f"  reason: {d['reason']}")
        return "\n".join(lines)

    emit_document(args, doc, describe)
    return 0 if result.holds else 1


def run_decide_actuation(args, max_states: int, timeout: float | None) -> int:
    """``dosbench decide SYSTEM --mode MODE --varpi K | --max-varpi``."""
    from verify.actuation.decide import actuation_document, decide_actuation_with_max_varpi
    from verify.dos.parameters import read_varpi

    if args.varpi is None and not args.max_varpi:
        return run_decide_dual(args, max_states, timeout)
    varpi = None if args.max_varpi else read_varpi(args.varpi, "argument --varpi")
    start = time.perf_counter()
    with time_limit(timeout, what="decide", stats=lambda: {"stage": f"mode {args.mode}"}):
        system = load_system_arg(args)
        M = system_matrix(system, args.mode)
        d, best = decide_actuation_with_max_varpi(system.A, M, varpi, args.mode,
                                                   max_states=max_states)
        doc = actuation_document(d, system.A, M, system=system.name, max_varpi=best,
                                 seconds=round(time.perf_counter() - start, 6))
    if args.max_varpi and best == "unbounded":
        doc["varpi"] = None
    code = (1 if best == -1 else 0) if args.max_varpi else (0 if d.holds else 1)
    emit_document(args, doc, lambda x: _describe(x, args.max_varpi))
    return code


def _columns_of(T, first: int):
    """The columns ``first, first + 1, ...`` of ``T`` (the basis of ``Im A^n`` in the Fitting
    basis ``T = [T_N | T_I]``)."""
    import flint

    n = T.nrows()
    return flint.fmpq_mat(n, T.ncols() - first, [T[i, j] for i in range(n)
                                                 for j in range(first, T.ncols())])


def _worst_time_doc(system, B, r, model, aut, seconds: float) -> dict:
    """The reach-time document of one actuation worst time (``worst-time`` and the singular
    ``decide`` routes): the automaton, or the duration bound (and the frequency bound) when a
    verdict came with the time, included for ``certify``."""
    from verify.dos.models import DosConstraints
    from verify.exact.matrices import matrix_to_strings
    from verify.exact.numbers import format_rational

    doc = {"kind": "actuation_worst_time", "system": system.name, "n": system.n,
           "inputs": B.ncols(), "varpi": model if isinstance(model, int) else None,
           **r.to_dict(), "seconds": seconds,
           "A": matrix_to_strings(system.A), "B": matrix_to_strings(B)}
    if aut is None and not isinstance(model, (int, DosConstraints)) and r.decision is not None:
        from verify.actuation.worst_time import _as_automaton

        aut = _as_automaton(model)          # --window, --periodic: the automaton they build
    if aut is not None:
        doc["automaton"] = aut.to_json()
    if isinstance(model, DosConstraints) and model.varpi is None \
            and model.duration is not None and r.decision is not None:
        doc["duration"] = [format_rational(v) for v in model.duration]
        if model.frequency is not None:
            doc["frequency"] = [format_rational(v) for v in model.frequency]
    return doc


def _describe_worst_time(doc: dict, mode: str) -> str:
    if doc["worst_case_time"] is not None:
        return (f"{doc['system']}: worst-case {mode} time {doc['worst_case_time']} under "
                f"{doc['model']}, attained by {doc['worst_case_pattern'] or '(empty)'} "
                f"({doc['method']})")
    cert = doc["certificate"]
    extra = "" if cert is None else (f"; certificate ({cert['kind']}): sigma = "
                                     f"'{cert['prefix']}' then '{cert['cycle']}' repeated")
    return (f"{doc['system']}: {doc['verdict'] or 'not resolved'} under {doc['model']}: the worst "
            f"time is infinite{extra}")


def _run_singular(args, system, B, max_states, timeout) -> int:
    """``decide --mode reachability|controllability --duration | --automaton`` for singular ``A``."""
    from verify.actuation.worst_time import worst_case_time_actuation

    start = time.perf_counter()
    aut = None
    with time_limit(timeout, what="decide", stats=lambda: {"stage": f"mode {args.mode}"}):
        if args.automaton is not None:
            from verify.worsttime.automaton import read_automaton

            aut = model = read_automaton(args.automaton)
        else:
            from verify.dos.models import DosConstraints
            from verify.dos.parameters import read_bound

            frequency = None if args.frequency is None else \
                read_bound("frequency", args.frequency, "argument --frequency", text=True)
            model = DosConstraints(duration=read_bound("duration", args.duration,
                                                       "argument --duration", text=True),
                                   frequency=frequency)
        r = worst_case_time_actuation(system.A, B, model, args.mode, max_states=max_states)
    doc = _worst_time_doc(system, B, r, model, aut, round(time.perf_counter() - start, 6))

    def describe(doc: dict) -> str:
        word = doc["verdict"].replace("_", " ").upper()
        return "\n".join([f"{system.name}: n = {system.n}, mode {args.mode}, A singular, under "
                          f"{doc['model']}: {word}",
                          "  " + _describe_worst_time(doc, args.mode).split(": ", 1)[1],
                          f"  reason: {r.decision.reason}"])

    emit_document(args, doc, describe)
    return 0 if r.worst_case_time is not None else 1


def run_worst_time_actuation(args, build, max_states: int | None, timeout: float | None) -> int:
    """``dosbench worst-time SYSTEM --mode reachability|controllability`` under one DoS model."""
    from verify.actuation.worst_time import worst_case_time_actuation

    if args.mode not in ("reachability", "controllability"):
        raise InputError(f"mode {args.mode} is asymptotic and has no worst-case time; ask "
                         f"'dosbench decide --mode {args.mode}' for its verdict")
    if args.horizon is not None or args.graph is not None:
        raise InputError("arguments --horizon and --graph are not used with an actuation mode")
    start = time.perf_counter()
    aut = None
    with time_limit(timeout, what="worst-time", stats=lambda: {"stage": f"mode {args.mode}"}):
        if args.automaton is not None:
            from verify.worsttime.automaton import read_automaton

            aut = model = read_automaton(args.automaton)
        system = load_system_arg(args)
        B = system_matrix(system, args.mode)
        if aut is not None:
            pass
        elif build is None:
            from verify.dos.models import DosConstraints
            from verify.dos.parameters import read_bound

            frequency = None if args.frequency is None else \
                read_bound("frequency", args.frequency, "argument --frequency", text=True)
            model = DosConstraints(duration=read_bound("duration", args.duration,
                                                       "argument --duration", text=True),
                                   frequency=frequency)
        elif args.varpi is not None:
            from verify.dos.parameters import read_varpi

            model = read_varpi(args.varpi, "argument --varpi")
        else:
            model = build()
        r = worst_case_time_actuation(system.A, B, model, args.mode, max_states=max_states)
    doc = _worst_time_doc(system, B, r, model, aut, round(time.perf_counter() - start, 6))
    if args.json:
        print_json(doc)
    else:
        print(_describe_worst_time(doc, args.mode))
    return 0 if r.worst_case_time is not None else 1
