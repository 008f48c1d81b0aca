"""The parametric branch of ``dosbench decide`` and ``dosbench structure`` (a family without ``--at``).

Layer: :mod:`dosbench`, the top (command helpers).  ``decide FAMILY (--varpi K | --max-varpi)
[--degree d]`` runs :func:`verify.family.decide.decide_family`: the generic answer over ``Q(p)`` and,
with one parameter, every real value of algebraic degree ``<= d`` in the box where it differs
(complete: Theorem C of :mod:`verify.family.decide`), each with a certificate; with several
parameters the factored conditions.  ``structure FAMILY [--degree d]`` prints the generic
root-of-unity structure and the conditions ``R_m(p)``.

Exit codes of ``decide FAMILY``: 0 when the generic verdict is observable (``--max-varpi``:
generic ``max_varpi >= 0`` or unbounded), 1 when it is not -- the exceptional values do not change
the exit code; 2 bad input; 3 ``--timeout`` (default 60 s) or ``--max-states`` (search states of
*each* exact decision at a point) exhausted, with ``--json`` the partial results
(``{"error", "budget_exhausted": true, "stage", "generic", "exceptional_points", ...}``).
``structure FAMILY`` exits 0 (a description, no claim), 2 or 3.

``decide FAMILY --mode detectability|stabilizability`` (one parameter) answers with a partition
of the box (:mod:`verify.family.asymptotic`): exit 0 when every piece holds, 1 when some piece
fails (its certificate is in the document), 3 when none fails but some boundary value is not
decided (or a budget ran out), 2 bad input.
"""

from __future__ import annotations

import time
from typing import Any

from verify.runtime.errors import InputError

__all__ = ["add_degree_argument", "is_family", "run_family_decide", "run_family_threshold",
           "run_family_structure"]


def add_degree_argument(parser) -> None:
    """``--degree d`` (families without ``--at`` only)."""
    from verify.family.conditions import DEFAULT_DEGREE, MAX_DEGREE

    parser.add_argument("--degree", metavar="D",
                        help=f"family without --at: list every exceptional parameter value of algebraic "
                             f"degree <= D (default {DEFAULT_DEGREE}; 1 = rational values; at most "
                             f"{MAX_DEGREE})")


def is_family(args: Any) -> bool:
    """True for a parametric system without ``--at`` (the family branch).

    ``--degree`` anywhere else is bad input.  Only the raw file is read (no zero-order hold);
    a file that cannot be read is not a family here: the normal path reports the error.
    """
    family = getattr(args, "at", None) is None and _declares_parameters(args.system)
    if getattr(args, "degree", None) is not None and not family:
        what = "with --at" if getattr(args, "at", None) is not None else "for a numeric system"
        raise InputError(f"argument --degree applies to a parametric system without --at, not {what}")
    return family


def _declares_parameters(spec: str) -> bool:
    """True when the system file (or embedded system) has the key ``parameters``."""
    from importlib import resources
    from pathlib import Path

    from verify.runtime.io import path_exists, read_text_file
    from verify.systems.files import _read_json, _read_toml, embedded_systems

    try:
        path = Path(str(spec))
        if path.suffix.lower() in (".toml", ".json") or path_exists(path):
            text = read_text_file(path, "system file (.toml or .json)")
            if "parameters" not in text and "\\u" not in text and "\\U" not in text:
                # the key cannot be there, not even escaped: skip the parse (a 5 MB file
                # takes seconds to parse, and the loader parses it again)
                return False
            data = _read_json(text, str(spec)) if path.suffix.lower() == ".json" else _read_toml(text, str(spec))
        elif str(spec) in embedded_systems():
            entry = resources.files("verify.systems.data").joinpath(f"{spec}.toml")
            data = _read_toml(entry.read_text(encoding="utf-8"), f"{spec}.toml")
        else:
            return False
    except (ValueError, OSError):     # the command's own loader reports it
        return False
    return isinstance(data, dict) and "parameters" in data


def _degree(args) -> int:
    from dosbench.cli.commands._common import parse_nonnegative_int
    from verify.family.conditions import DEFAULT_DEGREE, MAX_DEGREE

    if getattr(args, "degree", None) is None:
        return DEFAULT_DEGREE
    return parse_nonnegative_int(args.degree, "argument --degree", maximum=MAX_DEGREE, minimum=1)


def _load(args):
    from verify.systems.files import load_system

    return load_system(args.system, allow_parameters=True)


def _value_line(name: str, p: dict) -> str:
    if p["minimal_polynomial"] is None:
        return f"{name} = {p['value']}"
    return f"{name} = {p['decimal']}... ({p['value']})"


def _describe(doc: dict) -> str:
    names = doc["parameters"]
    g = doc["generic"]
    mode = doc["mode"]
    word = "RECONSTRUCTABLE" if mode == "reconstructability" else "OBSERVABLE"
    lines = [f"{doc['system']} (parameters: {', '.join(names)}): family, n = {doc['n']}, "
             f"{doc['outputs']} output(s), mode {mode}"]
    where = ", ".join(f"{p['name']} = {p['value']}" for p in g["point"])
    if doc["varpi"] is None:
        lines.append(f"  generic: max_varpi = {g['max_varpi']} (period L = {g['period']}; decided at the "
                     f"regular point {where})")
    else:
        verdict = word if g["verdict"] == "observable" else f"NOT {word}"
        lines.append(f"  generic: varpi = {doc['varpi']}: {verdict} (max_varpi = {g['max_varpi']}, period "
                     f"L = {g['period']}; decided at the regular point {where})")
    def verdict(p: dict) -> str:
        return word.lower() if p["verdict"] == "observable" else f"not {word.lower()}"

    return _exceptional_text(doc, names, lines, verdict)


def run_family_decide(args) -> int:
    """``dosbench decide FAMILY ...`` without ``--at``."""
    from verify.runtime.budget import time_limit
    from dosbench.cli.commands._common import decide_limits, emit_document
    from verify.dos.parameters import read_varpi
    from verify.family.decide import decide_family
    from verify.family.documents import family_document
    from verify.runtime.progress import ProgressBar, progress_enabled

    max_states, timeout = decide_limits(args)
    varpi = None if args.max_varpi else read_varpi(args.varpi, "argument --varpi")
    degree = _degree(args)
    if args.mode in ("reachability", "controllability"):
        return _run_actuation_family(args, varpi, degree, max_states, timeout)
    if args.mode in ("detectability", "stabilizability"):
        return _run_asymptotic_family(args, varpi, degree, max_states, timeout)
    bar = ProgressBar("dosbench decide (family candidates)", progress_enabled(args.progress))
    partial: dict = {"stage": "reading the system"}
    start = time.perf_counter()
    try:
        with time_limit(timeout, what="decide (family)", stats=lambda: dict(partial)):
            family = _load(args)
            result = decide_family(family, varpi, args.mode, degree, max_states=max_states, progress=bar,
                                   partial=partial)
            doc = family_document(result, seconds=round(time.perf_counter() - start, 6))
    finally:
        bar.close()
    emit_document(args, doc, _describe)
    g = doc["generic"]
    if varpi is None:
        return 1 if g["max_varpi"] == -1 else 0
    return 0 if g["verdict"] == "observable" else 1


def _describe_actuation(doc: dict) -> str:
    names, g, mode = doc["parameters"], doc["generic"], doc["mode"]
    lines = [f"{doc['system']} (parameters: {', '.join(names)}): family, n = {doc['n']}, "
             f"{doc['inputs']} input(s), mode {mode}"]
    where = ", ".join(f"{p['name']} = {p['value']}" for p in g["point"])
    if doc["varpi"] is None:
        lines.append(f"  generic: max_varpi = {g['max_varpi']} (period L = {g['period']}; decided at the "
                     f"regular point {where})")
    else:
        lines.append(f"  generic: varpi = {doc['varpi']}: {g['verdict'].replace('_', ' ').upper()} "
                     f"(max_varpi = {g['max_varpi']}, period L = {g['period']}; decided at the regular "
                     f"point {where})")
    return _exceptional_text(doc, names, lines, lambda p: p["verdict"].replace("_", " "))


def _exceptional_text(doc: dict, names: list, lines: list[str], verdict) -> str:
    """The exceptional values (one parameter) or conditions (several) and the reason, after
    ``lines``; ``verdict(point)`` words a point's verdict."""
    if len(names) == 1:
        what = "max_varpi" if doc["varpi"] is None else "the verdict"
        pts = doc["exceptional_points"]
        lines.append(f"  exceptional values of {names[0]} (degree <= {doc['degree']}, where {what} differs; "
                     f"complete): {len(pts) if pts else 'none'}")
        for p in pts:
            lines.append(f"    {_value_line(names[0], p)}: max_varpi = {p['max_varpi']}, "
                         f"{verdict(p)} [{'; '.join(p['cause'])}]")
        higher = doc["higher_degree_candidates"]
        if higher:
            degrees = sorted({h["degree"] for h in higher})
            lines.append(f"  candidates of degree > {doc['degree']} (no verdict): {len(higher)} "
                         f"(degrees {', '.join(map(str, degrees))}; see --json)")
    else:
        lines.append("  conditions under which the answer can differ (hypersurfaces; not complete):")
        for c in doc["exceptional_conditions"]:
            lines.append(f"    {c['polynomial']} = 0  [{'; '.join(c['cause'])}]")
    lines.append(f"  reason: {doc['reason']}")
    return "\n".join(lines)


def _run_actuation_family(args, varpi, degree, max_states, timeout) -> int:
    """``decide FAMILY --mode reachability|controllability``: through the transposed family."""
    from dosbench.cli.commands._common import emit_document
    from verify.actuation.decide import VERDICTS
    from verify.family.actuation import decide_actuation_family
    from verify.family.documents import actuation_family_document
    from verify.runtime.budget import time_limit
    from verify.runtime.progress import ProgressBar, progress_enabled

    bar = ProgressBar("dosbench decide (family candidates)", progress_enabled(args.progress))
    partial: dict = {"stage": "reading the system"}
    start = time.perf_counter()
    try:
        with time_limit(timeout, what="decide (family)", stats=lambda: dict(partial)):
            family = _load(args)
            result = decide_actuation_family(family, varpi, args.mode, degree, max_states=max_states,
                                             progress=bar, partial=partial)
            doc = actuation_family_document(result, seconds=round(time.perf_counter() - start, 6))
    finally:
        bar.close()
    emit_document(args, doc, _describe_actuation)
    g = doc["generic"]
    if varpi is None:
        return 1 if g["max_varpi"] == -1 else 0
    return 0 if g["verdict"] == VERDICTS[args.mode][0] else 1


def _describe_asymptotic(doc: dict) -> str:
    name, mode = doc["parameters"][0], doc["mode"]
    what = "every piece's max_varpi" if doc["varpi"] is None else f"varpi = {doc['varpi']}"
    lines = [f"{doc['system']} (parameter: {name}): family, n = {doc['n']}, mode {mode}, {what}: "
             f"{len(doc['pieces'])} pieces ({len(doc['boundary'])} boundary values"
             + (f", {len(doc['poles'])} pole(s) excluded" if doc["poles"] else "") + ")"]
    for r in doc["regions"]:
        if r["verdict"] is None:
            answer = "NOT DECIDED"
        else:
            answer = r["verdict"].replace("_", " ")
            answer = f"{answer} (max_varpi = {r['max_varpi']})" if doc["varpi"] is None else answer
        lines.append(f"  {r['text']}: {answer}")
    for p in doc["pieces"]:
        if p["verdict"] is None:
            lines.append(f"  not decided at {_value_line(name, p['lo'])}: {p['reason']}")
    if doc["undecided"]:
        lines.append(f"  {doc['undecided']} boundary value(s) not decided (exit 3 unless a piece fails)")
    lines.append(f"  reason: {doc['reason']}")
    return "\n".join(lines)


def _run_asymptotic_family(args, varpi, degree, max_states, timeout) -> int:
    """``decide FAMILY --mode detectability|stabilizability``: a partition of the box."""
    from dosbench.cli.commands._common import emit_document
    from verify.family.asymptotic import asymptotic_family_document, decide_asymptotic_family
    from verify.runtime.budget import time_limit

    partial: dict = {"stage": "reading the system"}
    start = time.perf_counter()
    with time_limit(timeout, what="decide (family)", stats=lambda: dict(partial)):
        family = _load(args)
        partial["stage"] = "partition of the box"
        result = decide_asymptotic_family(family, varpi, args.mode, degree, max_states=max_states)
        doc = asymptotic_family_document(result, seconds=round(time.perf_counter() - start, 6))
    emit_document(args, doc, _describe_asymptotic)
    return result.exit_code()


def _describe_threshold(doc: dict) -> str:
    names, g = doc["parameters"], doc["generic"]

    holds = "(C2) holds" if doc["mode"] in ("observability", "reconstructability") else f"{doc['mode']} holds"

    def shown(entry: dict) -> str:
        return (f"nu_d* = {entry['nu_d_threshold']} ("
                + ("every nu_d <= nu_d* works" if entry["threshold_included"] else
                   f"{holds} for every Pi_d iff nu_d < nu_d*") + ")")

    where = ", ".join(f"{p['name']} = {p['value']}" for p in g["point"])
    lines = [f"{doc['system']} (parameters: {', '.join(names)}): family, n = {doc['n']}, mode {doc['mode']}",
             f"  generic: {shown(g)}; period L = {g['period']}; decided at the regular point {where}"]
    if len(names) == 1:
        pts = doc["exceptional_points"]
        lines.append(f"  exceptional values of {names[0]} (degree <= {doc['degree']}, where nu_d* differs; "
                     f"complete): {len(pts) if pts else 'none'}")
        lines.extend(f"    {_value_line(names[0], p)}: nu_d* = {p['nu_d_threshold']}"
                     f"{' (included)' if p['threshold_included'] else ''} [{'; '.join(p['cause'])}]"
                     for p in pts)
        lines.extend(f"    {_value_line(names[0], p)}: A is singular, no {doc['mode']} threshold"
                     for p in doc["singular_values"])
    else:
        lines.append("  conditions under which nu_d* can differ (hypersurfaces; not complete):")
        lines.extend(f"    {c['polynomial']} = 0  [{'; '.join(c['cause'])}]" for c in doc["exceptional_conditions"])
    lines.append(f"  reason: {doc['reason']}")
    return "\n".join(lines)


def run_family_threshold(args) -> int:
    """``dosbench decide FAMILY --nu-d-threshold [--degree d]``: exit 0 (a threshold, no verdict)."""
    from dosbench.cli.commands._common import emit_document, parse_timeout
    from verify.family.threshold import nu_d_threshold_family, threshold_family_document
    from verify.runtime.budget import time_limit

    if args.mode not in ("observability", "reconstructability", "reachability", "controllability"):
        raise InputError(f"--nu-d-threshold of a family is not decided in mode {args.mode}: give --at")
    if getattr(args, "output", None):
        from verify.runtime.io import check_output_path

        check_output_path(args.output)
    timeout = parse_timeout(args.timeout)
    degree = _degree(args)
    partial: dict = {"stage": "reading the system"}
    start = time.perf_counter()
    with time_limit(timeout, what="decide (family threshold)", stats=lambda: dict(partial)):
        family = _load(args)
        result = nu_d_threshold_family(family, args.mode, degree, partial=partial)
        doc = threshold_family_document(result, seconds=round(time.perf_counter() - start, 6))
    emit_document(args, doc, _describe_threshold)
    return 0


def run_family_structure(args) -> int:
    """``dosbench structure FAMILY [--degree d]``."""
    from verify.runtime.budget import time_limit
    from dosbench.cli.commands._common import parse_timeout, print_json
    from verify.family.documents import structure_document

    if getattr(args, "duration", None) is not None:
        raise InputError("argument --duration needs a numeric plant (give --at for a family)")
    timeout = parse_timeout(args.timeout)
    degree = _degree(args)
    stats = {"stage": "reading the system"}
    with time_limit(timeout, what="structure (family)", stats=lambda: dict(stats)):
        family = _load(args)
        stats["stage"] = "generic structure and conditions"
        doc = structure_document(family, degree)
    if args.json:
        print_json(doc)
        return 0
    names = doc["parameters"]
    print(f"{doc['system']} (parameters: {', '.join(names)}): family, n = {doc['n']}, characteristic "
          f"polynomial {doc['characteristic_polynomial']}")
    print(f"generic: {doc['distinct_nonzero_eigenvalues']} distinct nonzero eigenvalue(s), zero eigenvalue "
          f"of multiplicity {doc['zero_eigenvalues']}, root-of-unity ratio orders "
          f"{doc['orders'] or 'none'}, eigenvalue-ratio period L = {doc['period']}")
    print(f"conditions R_m (parameter values of degree <= {doc['degree']}):")
    for c in doc["conditions"]:
        line = f"  {c['cause']}: {c['polynomial']} = 0"
        if len(names) == 1:
            pts = c["points"]
            shown = ", ".join(p["value"] if p["minimal_polynomial"] is None else p["decimal"][:8] + "..."
                              for p in pts)
            line += f"  ->  {names[0]} in {{{shown}}}" if pts else "  (no real value of degree <= " \
                                                                f"{doc['degree']} in the box)"
        print(line)
    print(f"reason: {doc['reason']}")
    return 0
