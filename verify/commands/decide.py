"""Decide observability under at most VARPI consecutive lost packets, exactly, with a certificate.

assump:consecutiveDOS / Section IV-B3: sigma(k) = 1 received, 0 lost; sigma is
admissible when no run of more than VARPI zeros occurs (sigma(0) may be 0).
--mode observability (default): every admissible sigma makes O_sigma(k) full
column rank for some k.  --mode reconstructability: the current state becomes
determined.  Both coincide for invertible A.

--varpi K: the verdict for K.  Exit 0 observable, 1 not observable (a
certificate sigma = prefix.cycle^omega and x0 with zero received outputs forever
is printed), 2 bad input, 3 budget exhausted.  'max_varpi' is computed too.

--max-varpi: the largest VARPI that is observable ('unbounded', or -1 when not
observable even without losses).  The JSON then describes VARPI = max_varpi + 1
with its certificate (proof that max_varpi is not larger), or varpi null when
unbounded.  Exit 0 when max_varpi >= 0 or unbounded, 1 when -1.

JSON keys: system, n, outputs, mode, varpi, verdict, period, unobservable_dim_AL,
max_varpi, certificate (null or {prefix, cycle, x0}), seconds, A, C,
modes_coincide, reason.  'dosbench certify' re-checks the document.
"""

from __future__ import annotations

import json
import time

from verify.commands._common import (add_json_argument, add_system_argument,
                                     parse_nonnegative_int, print_json)
from verify.io import write_atomic
from verify.decide import (DEFAULT_BUDGET, MAX_VARPI, _prepare, decide, decision_document,
                            max_varpi)
from verify.observability import MODES
from verify.commands._params import add_at_argument, load_system_arg

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    add_system_argument(parser)
    add_at_argument(parser)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--varpi", metavar="K",
                       help="largest number of consecutive lost packets (integer >= 0)")
    group.add_argument("--max-varpi", action="store_true",
                       help="compute the largest varpi that is still observable")
    parser.add_argument("--mode", choices=MODES, default="observability",
                        help="observability (default) or reconstructability")
    parser.add_argument("--budget", metavar="STATES", default=str(DEFAULT_BUDGET),
                        help=f"search states to expand before giving up (default {DEFAULT_BUDGET}; exit 3)")
    parser.add_argument("--output", "-o", metavar="FILE",
                        help="also write the JSON document to FILE (written atomically)")
    add_json_argument(parser)


def _describe(doc: dict, max_run: bool = False) -> str:
    name = doc["system"]
    lines = [f"{name}: n = {doc['n']}, {doc['outputs']} output(s), mode {doc['mode']}"]
    mv = doc["max_varpi"]
    if max_run and mv != "unbounded":
        lines.append(f"  max_varpi = {mv}" + (" (not observable even without losses)" if mv == -1 else "")
                     + f"; the certificate below shows varpi = {doc['varpi']} fails")
    if doc["varpi"] is None:
        lines.append("  observable under every finite varpi (max_varpi: unbounded)")
    else:
        word = "OBSERVABLE" if doc["verdict"] == "observable" else "NOT OBSERVABLE"
        if doc["mode"] == "reconstructability":
            word = word.replace("OBSERVABLE", "RECONSTRUCTABLE")
        lines.append(f"  varpi = {doc['varpi']}: {word}")
    lines.append(f"  period L = {doc['period']}, dim unobservable subspace of (C, A^L) = "
                 f"{doc['unobservable_dim_AL']}, max_varpi = {mv}, modes coincide: "
                 f"{'yes' if doc['modes_coincide'] else 'no (A singular)'}")
    cert = doc["certificate"]
    if cert is not None:
        lines.append(f"  certificate: sigma = '{cert['prefix']}' then '{cert['cycle']}' repeated "
                     f"(1 = received), x0 = [{', '.join(cert['x0'])}]")
    lines.append(f"  reason: {doc['reason']}")
    return "\n".join(lines)


def run(args) -> int:
    budget = parse_nonnegative_int(args.budget, "argument --budget", maximum=10**9)
    varpi = None if args.max_varpi else parse_nonnegative_int(args.varpi, "argument --varpi",
                                                              maximum=MAX_VARPI)
    system = load_system_arg(args)
    A, C = system.A, system.C
    start = time.perf_counter()
    best = max_varpi(A, C, args.mode, budget=max(budget, 1))
    if args.max_varpi:
        if best == "unbounded":
            # the period was computed (and cached) by max_varpi above
            d = decide(A, C, max(_prepare(A, C).L - 1, 1), args.mode, budget=max(budget, 1))
        else:
            d = decide(A, C, best + 1, args.mode, budget=max(budget, 1))
        code = 1 if best == -1 else 0
    else:
        d = decide(A, C, varpi, args.mode, budget=max(budget, 1))
        code = 0 if d.observable else 1
    seconds = time.perf_counter() - start
    doc = decision_document(d, A, C, system=system.name, max_varpi=best, seconds=round(seconds, 6))
    if args.max_varpi and best == "unbounded":
        doc["varpi"] = None
    if args.output:
        write_atomic(args.output, json.dumps(doc, indent=2) + "\n")
    if args.json:
        print_json(doc)
    else:
        print(_describe(doc, max_run=args.max_varpi))
    return code
