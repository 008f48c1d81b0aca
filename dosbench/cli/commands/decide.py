"""Decide observability under at most VARPI consecutive lost packets, exactly, with a certificate.

assump:consecutiveDOS / Section IV-B3: sigma(k) = 1 received, 0 lost; sigma is
admissible when no run of more than VARPI zeros occurs (sigma(0) may be 0).
--mode observability (default): every admissible sigma makes O_sigma(k) full
column rank for some k.  --mode reconstructability: the current state becomes
determined.  Both coincide for invertible A.

--varpi K: the verdict for K.  Exit 0 observable, 1 not observable (a
certificate sigma = prefix.cycle^omega and x0 with zero received outputs forever
is printed), 2 bad input, 3 budget exhausted.  'max_varpi' is computed too.

Limits: --max-states STATES (also spelled --budget) bounds the search states of
the whole run (the max_varpi binary search and the final verdict together; at
least 1); --timeout SECONDS (default 60) bounds all the work: reading the system
(zero-order hold), the period, the subspaces and the searches.  Either gives
exit 3 and, with --json,
{"error", "budget_exhausted": true, "stage", "seconds", ...partial statistics}.
--progress draws a progress line on stderr.  -o FILE is checked for writability
before any work.

--max-varpi: the largest VARPI that is observable ('unbounded', or -1 when not
observable even without losses).  The JSON then describes VARPI = max_varpi + 1
with its certificate (proof that max_varpi is not larger), or varpi null when
unbounded.  Exit 0 when max_varpi >= 0 or unbounded, 1 when -1.

JSON keys: system, n, outputs, mode, varpi, verdict, period, unobservable_dim_AL,
max_varpi, certificate (null or {prefix, cycle, x0}), seconds, A, C,
modes_coincide, reason.  'dosbench certify' re-checks the document.

--automaton FILE: any finite DoS automaton (JSON or GraphML): the worst time, or a lasso
certificate when not observable.  --duration PI_D,NU_D and --nu-d-threshold: the paper's
duration bound (assump:duration), decided exactly: exit 0 observable (or the threshold),
1 not observable (certificate), 2, 3 as above.

--mode reachability|controllability|stabilizability (needs B) or detectability: a verdict and
certificate, also under --duration, --frequency, --nu-d-threshold and --automaton.

A parametric system without --at is a family: the generic answer and every exceptional value
(degree <= --degree D); detectability, stabilizability: the range in pieces, each with a verdict.
"""

from __future__ import annotations

import time

from verify.runtime.budget import stage_listener, time_limit
from dosbench.cli.commands._common import (add_json_argument, add_progress_argument, add_system_argument,
                                     add_timeout_argument, decide_limits, emit_document,
                                     verdict_word)
from verify.runtime.errors import InputError
from verify.decision.decide import DEFAULT_MAX_STATES, decide_with_max_varpi, decision_document
from verify.dos.parameters import read_varpi
from verify.observability.primitives import ACTUATION_MODES, MODES
from dosbench.cli.commands._options import add_output
from dosbench.cli.commands._params import add_at_argument, load_system_arg
from dosbench.cli.commands._family import add_degree_argument, is_family, run_family_decide
from verify.runtime.progress import ProgressBar, progress_enabled

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    add_system_argument(parser)
    add_at_argument(parser)
    add_degree_argument(parser)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--varpi", metavar="K",
                       help="largest number of consecutive lost packets (integer >= 0)")
    group.add_argument("--max-varpi", action="store_true",
                       help="compute the largest varpi that is still observable")
    group.add_argument("--duration", metavar="PI_D,NU_D",
                       help="decide under Phi_d(k) <= PI_D + NU_D k for every k (assump:duration, "
                            "exact numbers): worst time or certificate")
    group.add_argument("--automaton", metavar="FILE",
                       help="decide under a finite DoS automaton (JSON or GraphML): worst time or "
                            "a lasso certificate")
    group.add_argument("--nu-d-threshold", action="store_true",
                       help="the exact nu_d* below which (C2) holds for every Pi_d (a family "
                            "without --at: the generic nu_d* and every value where it differs; "
                            "--mode reachability or controllability: below which every loss "
                            "pattern reaches, or steers to zero, for every Pi_d)")
    parser.add_argument("--frequency", metavar="PI_F,NU_F",
                        help="with --nu-d-threshold: also the exact asymptotic (nu_d, nu_f) region "
                             "and nu_d*(NU_F) (assump:freq)")
    parser.add_argument("--mode", choices=MODES, default="observability",
                        help="observability (default) or reconstructability of (C, A) under sensor "
                             "losses; reachability, controllability (to zero) or stabilizability "
                             "of (A, B) under lost control packets (the system needs B); "
                             "detectability of (C, A); every mode also with --automaton "
                             "(stabilizability: exit 2 when a factor of the characteristic "
                             "polynomial has roots on the unit circle and on both sides of it); "
                             "a family without --at: every mode (detectability and "
                             "stabilizability of a one-parameter family: the parameter range "
                             "split into intervals and points, each with its verdict; exit 1 if "
                             "one fails, 3 if none fails but a boundary value is not decided)")
    parser.add_argument("--max-states", "--budget", dest="max_states", metavar="STATES",
                        default=str(DEFAULT_MAX_STATES),
                        help=f"search states of the whole run, max_varpi binary search included "
                             f"(default {DEFAULT_MAX_STATES}, at least 1; exit 3); --budget is "
                             f"the same flag")
    add_timeout_argument(parser)
    add_progress_argument(parser)
    add_output(parser, note="also the JSON document")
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
        lines.append(f"  varpi = {doc['varpi']}: {verdict_word(doc['verdict'] == 'observable', doc['mode'])}")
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
    if args.mode in ACTUATION_MODES:
        if is_family(args):
            if args.mode not in ("reachability", "controllability") and args.varpi is None \
                    and not args.max_varpi:
                raise InputError(f"mode {args.mode} of a family is decided with --varpi or --max-varpi "
                                 "(for --duration, --nu-d-threshold or --automaton give --at)")
            if args.nu_d_threshold and args.frequency is None:
                from dosbench.cli.commands._family import run_family_threshold

                return run_family_threshold(args)
            if args.varpi is None and not args.max_varpi:
                raise InputError(f"mode {args.mode} of a family is decided with --varpi, --max-varpi or "
                                 "--nu-d-threshold (for --duration, --frequency or --automaton give --at)")
            return run_family_decide(args)
        if args.frequency is not None and not (args.duration is not None or args.nu_d_threshold):
            raise InputError("argument --frequency needs --nu-d-threshold")
        from dosbench.cli.commands._actuation import run_decide_actuation

        return run_decide_actuation(args, *decide_limits(args))
    if args.frequency is not None and not (args.duration is not None or args.nu_d_threshold):
        raise InputError("argument --frequency needs --nu-d-threshold")
    if args.automaton is not None:
        if args.frequency is not None:
            raise InputError("argument --frequency needs --nu-d-threshold")
        if is_family(args):
            raise InputError("argument --automaton needs a system without parameters (or --at)")
        from dosbench.cli.commands._automaton import run_decide_automaton

        return run_decide_automaton(args)
    if args.duration is not None or args.nu_d_threshold:
        if is_family(args):
            if args.duration is not None or args.frequency is not None:
                raise InputError("arguments --duration and --frequency need a system without "
                                 "parameters (or --at); a family takes --nu-d-threshold alone")
            from dosbench.cli.commands._family import run_family_threshold

            return run_family_threshold(args)
        from dosbench.cli.commands._duration import run_decide

        return run_decide(args)
    if is_family(args):
        return run_family_decide(args)
    max_states, timeout = decide_limits(args)
    varpi = None if args.max_varpi else read_varpi(args.varpi, "argument --varpi")
    bar = ProgressBar("dosbench decide", progress_enabled(args.progress))
    bar.update(0, stage="reading the system", states=0, depth=0)
    start = time.perf_counter()
    stats = {"stage": "reading the system"}
    try:
        with stage_listener(bar.stage if bar.enabled else None), \
                time_limit(timeout, what="decide", stats=lambda: dict(stats)):
            system = load_system_arg(args)
            stats["stage"] = "period and search"
            stats["n"] = system.n
            d, best = decide_with_max_varpi(system.A, system.C, varpi, args.mode, max_states=max_states,
                                            progress=bar)
            code = (1 if best == -1 else 0) if args.max_varpi else (0 if d.observable else 1)
            seconds = time.perf_counter() - start
            doc = decision_document(d, system.A, system.C, system=system.name, max_varpi=best,
                                    seconds=round(seconds, 6),
                                    matrices=bool(args.json or getattr(args, "output", None)))
    finally:
        bar.close()
    if args.max_varpi and best == "unbounded":
        doc["varpi"] = None
    emit_document(args, doc, lambda d: _describe(d, max_run=args.max_varpi))
    return code
