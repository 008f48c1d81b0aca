"""Re-check a 'dosbench decide --json' document exactly, without the decision search.

The document is read strictly (numbers exactly as written, so -1.00000000000000000001
and 1e-400 are not -1 and 0; duplicate keys, deep nesting and binary floats refused) and
validated against one schema: every key of the decide document is required, no other
key is allowed, each has one type (n: 4.0, outputs: true, max_varpi: null are
refused).  Then every derived field is recomputed: n, outputs, modes_coincide,
period, unobservable_dim_AL.

Not observable: the certificate sigma = prefix.cycle^omega, x0 is checked
(admissibility including runs across the wrap, zero received outputs forever by a
finite Cayley-Hamilton test, x0 != 0, A^n x0 != 0 in reconstructability mode).
Observable: an exhaustive enumeration of the residue sets mod L in layers (any
period L; not the search of 'dosbench decide').  The max_varpi claim (unless
--no-max-varpi): observable at max_varpi and not observable one above it.

Exit 0 every claim holds, 1 rejected (each reason is printed), 2 not a decide
document (malformed JSON, schema violation), 3 not checked: the --timeout (default
60 s) ran out before a verdict; nothing is ever reported valid that was not checked.
With --require-complete a valid family document whose exceptional set was not shown
complete is exit 1 too (3 when the time limit stopped that check).

A duration document ('dosbench decide --duration/--nu-d-threshold --json', recognised by
its key 'kind') is checked by the duration checker: the derived facts (unobservable_dim_AL,
the paper's eta and bounds, region_all_pairs), the threshold (a basis of V_R, every larger
residue set refuted by a search over the subspaces V_R, for any period L), the certificate
(admissible for every k by the periodic argument, zero received outputs by Cayley-Hamilton) or the worst time (attained, and no
admissible unresolved prefix of that length: closed received sets).

An automaton document ('decide --automaton FILE --json', key 'kind' = "automaton") is checked
by the automaton checker: the lasso is an infinite path of the (re-trimmed) automaton and hides
x0, or no admissible prefix of the claimed worst time is unresolved (layers of kernels).

A jsr document ('dosbench jsr FILE --json', key 'kind' = "jsr") is checked without any
search: the cycle is a closed walk of the automaton and the spectral radius of its product is
at least lower^length (exact characteristic polynomial, isolated roots); the upper bound's
certificate (quadratic functions: exact semidefiniteness of every inequality; polytope: every
vertex image is the stated combination; row sums) and the verdict follow.

An actuation document ('decide --mode reachability|controllability|detectability|
stabilizability --json', key 'kind' = "actuation") is checked without the search: the
loss pattern and the functional w (or the windows, or the lifted periodic pattern), or the
verdict re-decided by the checker's own methods, and the max_varpi claim; an actuation
worst-time document ('worst-time --mode reachability|controllability --json' under --varpi K,
--window, --periodic, --automaton FILE or --duration PI,NU with or without --frequency) by its
pattern (admissible under the document's DoS model, first reaching at the worst time) and the
layers of the recursion (every admissible prefix of that length has reached), or the
certificate of an infinite time (admissible, and it never reaches).
A detectability or stabilizability document under the duration bound ('decide --mode
detectability|stabilizability --duration PI,NU | --nu-d-threshold --json', key 'kind' =
"actuation_duration") is checked by its witness residue set (the periodic pattern receiving
there is unstable, nu* = 1 - (size of R)/L, and no larger set is), the loss pattern (admissible for
PI,NU and any frequency bound, unstable over one cycle) and the verdict against nu*; under an automaton ('decide
--mode detectability --automaton FILE --json', kind "actuation_automaton") by the lasso (a run
of the automaton hiding a trajectory that does not decay) or, for detectable, by the layers of
hidden states up to the stated depth; stabilizability under an automaton ('decide --mode
stabilizability --automaton FILE --json', kind "stabilizability_automaton") by the lasso (a run
of the automaton under which the inputs never reach the unstable part) or, for stabilizable,
by the reachable sets of every admissible prefix of the stated length.
An actuation threshold document ('decide --mode reachability --nu-d-threshold --json' for a
singular A) by its witness loss pattern (it never reaches and loses the claimed fraction of
packets), the absence of any cheaper such pattern, and the dual's threshold document.

A family document (the output of 'dosbench decide FAMILY --json', recognised by its key
'parameters') is checked by the family checker: its own schema, the generic answer at a
regular point (regularity proven by exact identities), every exceptional point's certificate
(the realization by restriction of scalars is recomputed), completeness with one parameter
(certify recomputes a candidate set with other algorithms and rejects a document that omits
an exceptional value), with several parameters the exceptional conditions (certify's own
candidate hypersurfaces: an unlisted one on which the answer differs rejects the document;
"complete" says whether every one was shown listed or harmless),
and random rational points.  --system SYSTEM then checks that the
family is SYSTEM's (--at is refused for a family document).  A family document of lost
control packets ('decide FAMILY --mode reachability|controllability') is checked through its
transposed family document and its point documents; one of 'decide FAMILY --nu-d-threshold'
by the regular point, its point documents and certify's own candidates and thresholds.
A partition document of one parameter ('decide FAMILY --mode detectability|stabilizability',
kind "asymptotic_family") by its pieces (ascending, covering the box, each sample inside its
piece, each certificate the family's plant there) and by the boundary values recomputed with
certify's own algorithms: an unlisted one where the verdict changes rejects the document (exit
1), one that cannot be decided is not checked (exit 3); --require-complete does not apply.

JSON keys (--json): file, valid, verdict, complete (family documents: the exceptional set
was shown complete; null for a single plant), complete_reason (why not, else null),
problems, notes (lists of strings; notes name checks that were not made).  Exit 3 with --json prints {"error",
"budget_exhausted": true, "stage", "seconds", ...} instead.
"""

from __future__ import annotations

from verify.runtime.budget import time_limit
from verify.certify.documents import check_document
from verify.certify.point import load_document
from dosbench.cli.commands._common import add_json_argument, add_timeout_argument, parse_timeout, print_json
from dosbench.cli.commands._params import add_at_argument, document_system_problems
from verify.runtime.errors import BudgetExhausted, InputError

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    parser.add_argument("document", metavar="CERT.json", help="output of 'dosbench decide --json' or 'dosbench jsr --json'")
    parser.add_argument("--no-max-varpi", action="store_true",
                        help="do not re-check the max_varpi claim (only the verdict)")
    parser.add_argument("--require-complete", action="store_true",
                        help="family document: exit 1 unless the exceptional set (one parameter: the "
                             "values; several: the conditions) was shown complete (3 if the time "
                             "limit stopped that check)")
    add_timeout_argument(parser)
    add_at_argument(parser, system_option=True)
    add_json_argument(parser)


#: The kinds of family documents (None: the sensor-channel decision under varpi).
_FAMILY_KINDS = (None, "actuation_family", "nu_d_threshold_family")


def run(args) -> int:
    timeout = parse_timeout(args.timeout)
    stats = {"stage": "reading the document"}
    notes: list[str] = []
    status: dict = {}
    try:
        with time_limit(timeout, what="certify", stats=lambda: dict(stats)):
            doc = load_document(args.document)
            stats["stage"] = "checking"
            family = isinstance(doc, dict) and "parameters" in doc and doc.get("kind") in _FAMILY_KINDS
            if family:
                from verify.certify import family as checks

                check = {None: checks.check_family_document,
                         "actuation_family": checks.check_actuation_family_document,
                         "nu_d_threshold_family": checks.check_threshold_family_document}[doc.get("kind")]
                problems = check(doc, check_max_varpi=not args.no_max_varpi, notes=notes, status=status)
            else:
                problems = check_document(doc, check_max_varpi=not args.no_max_varpi, notes=notes)
            problems += (_family_system_problems(args, doc) if family
                         else document_system_problems(args, doc))
    except BudgetExhausted as exc:
        raise BudgetExhausted(f"{args.document}: NOT CHECKED: {exc}", exc.stats) from None
    valid = not problems
    family = "parameters" in doc and doc.get("kind") in _FAMILY_KINDS
    verdict = doc["generic"].get("verdict") if family else doc.get("verdict")
    complete = (status.get("complete", False) and valid) if family else None
    reason = None if not family or complete else (status.get("complete_reason") or "not checked")
    if args.json:
        print_json({"file": args.document, "valid": valid, "verdict": verdict, "complete": complete,
                    "complete_reason": reason, "problems": problems, "notes": notes})
    elif valid and family:
        g = doc["generic"]
        several = len(doc["parameters"]) > 1
        shown = (("exceptional conditions complete" if several else "complete") if complete else
                 f"NOT shown complete: {reason}")
        if "nu_d_threshold" in g:
            question = f"nu_d*: generic {g['nu_d_threshold']}"
        elif doc["varpi"] is None:
            question = f"max_varpi: generic max_varpi = {g['max_varpi']}"
        else:
            question = f"varpi = {doc['varpi']}: generic {g['verdict']}"
        print(f"{args.document}: family claims verified ({doc.get('system')}, mode {doc.get('mode')}, "
              f"{question}, "
              + (f"{len(doc['exceptional_conditions'])} exceptional condition(s)" if several else
                 f"{len(doc['exceptional_points'])} exceptional value(s)")
              + f" of degree <= {doc['degree']}; {shown})")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") == "asymptotic_family":
        decided = len(doc["pieces"]) - doc["undecided"]
        print(f"{args.document}: partition claims verified ({doc.get('system')}, mode {doc['mode']}, "
              f"{'max_varpi' if doc['varpi'] is None else 'varpi = ' + str(doc['varpi'])}: the verdict of "
              f"{decided} of {len(doc['pieces'])} pieces at its sample, the boundary values recomputed; "
              f"{doc['undecided']} undecided)")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") == "jsr":
        print(f"{args.document}: jsr claims verified ({doc['name']}: {doc['lower']} <= CJSR <= "
              f"{doc['upper']}, {doc['verdict']}; {doc['certificate']['upper']['kind']} certificate)")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") == "stability":
        j = doc["jsr"]
        print(f"{args.document}: stability claims verified ({doc['system']}, {doc['channel']} channel: "
              f"{j['lower']} <= CJSR <= {j['upper']}, the loop is {doc['verdict']})")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") in ("duration", "nu_d_threshold", "automaton"):
        claim = (f"nu_d* = {doc['nu_d_threshold']}" if doc["kind"] == "nu_d_threshold" else
                 f"{doc['verdict']}" + (f", worst time {doc['worst_case_time']}"
                                         if doc["verdict"] == "observable" else "")
                 if doc["kind"] == "automaton" else
                 f"duration = {','.join(doc['duration'])}: {doc['verdict']}"
                 + (f", worst time {doc['worst_case_time']}" if doc["verdict"] == "observable" else ""))
        print(f"{args.document}: {doc['kind']} claims verified ({doc.get('system')}, mode "
              f"{doc.get('mode')}, {claim})")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") == "actuation_dual":
        inner = doc["dual"]
        what = (f"nu_d* = {inner['nu_d_threshold']}" if inner.get("kind") == "nu_d_threshold"
                else str(doc["verdict"]))
        which = ("(A^-T, B^T)" if doc.get("invertible_basis") is None
                 else "of the invertible part (A_I^-T, B_I^T)")
        print(f"{args.document}: {doc['mode']} claims verified on the dual {which} "
              f"({doc.get('system')}, {inner.get('kind')}: {what})")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") == "actuation_duration":
        claim = f"nu* = {doc['nu_d_threshold'] or 'none (holds under every pattern)'}"
        if doc["duration"] is not None:
            both = "" if doc["frequency"] is None else f", frequency = {','.join(doc['frequency'])}"
            claim += f", duration = {','.join(doc['duration'])}{both}: {doc['verdict']}"
        print(f"{args.document}: {doc['mode']} claims verified ({doc.get('system')}, {claim})")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") == "actuation_automaton":
        claim = (f"detectable, every admissible prefix of length {doc['depth']} leaves only decaying "
                 "hidden states" if doc["verdict"] == "detectable" else "not_detectable (lasso valid)")
        print(f"{args.document}: detectability under the automaton verified ({doc.get('system')}, {claim})")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") == "actuation_threshold":
        print(f"{args.document}: {doc['mode']} threshold verified ({doc.get('system')}, nu_d* = "
              f"{doc['nu_d_threshold']}" + (", included" if doc["threshold_included"] else "")
              + f", limited by {doc['limited_by'].replace('_', ' ')})")
    elif valid and doc.get("kind") == "stabilizability_automaton":
        claim = (f"stabilizable, every admissible prefix of length {doc['depth']} reaches the "
                 "unstable part" if doc["verdict"] == "stabilizable" else "not_stabilizable (lasso valid)")
        print(f"{args.document}: stabilizability under the automaton verified ({doc.get('system')}, {claim})")
        for note in notes:
            print(f"  note: {note}")
    elif valid and doc.get("kind") == "actuation_worst_time":
        claim = ("infinite (certificate valid)" if doc["worst_case_time"] is None
                 else str(doc["worst_case_time"]))
        model = (f"varpi = {doc['varpi']}" if doc["varpi"] is not None
                 else "under the document's DoS model")
        print(f"{args.document}: worst-case {doc['mode']} time verified ({doc.get('system')}, "
              f"{model}: {claim})")
        for note in notes:
            print(f"  note: {note}")
    elif valid:
        what = ("certificate valid" if doc.get("verdict") == "not_observable" or
                (doc.get("kind") == "actuation" and doc.get("certificate") is not None)
                else f"{doc.get('verdict') if doc.get('kind') == 'actuation' else 'observable'} "
                     "claim verified")
        print(f"{args.document}: {what} ({doc.get('system')}, mode {doc.get('mode')}, "
              f"varpi = {doc.get('varpi')}, max_varpi = {doc.get('max_varpi')})")
        for note in notes:
            print(f"  note: {note}")
    else:
        print(f"{args.document}: REJECTED")
        for problem in problems:
            print(f"  - {problem}")
        for note in notes:
            print(f"  note: {note}")
    if not valid:
        return 1
    if args.require_complete and family and not complete:
        if status.get("complete_budget"):
            raise BudgetExhausted(f"{args.document}: completeness NOT CHECKED (--require-complete): "
                                  f"{reason}", {"stage": "certify: completeness"})
        return 1
    return 0


def _family_system_problems(args, doc: dict) -> list[str]:
    """With ``--system``: problems if the family document's A, B, C are not SYSTEM's family."""
    if getattr(args, "at", None) is not None:
        raise InputError("argument --at: a family document describes the whole family (give --system only)")
    if getattr(args, "system", None) is None:
        return []
    from verify.certify.family import family_from_document
    from verify.systems.files import load_system

    system = load_system(args.system, allow_parameters=True)
    if not hasattr(system, "parameters"):
        return [f"{system.name} is not a parametric system, the document describes a family"]
    mine = family_from_document(doc)
    problems = []
    if list(mine.parameter_names) != list(system.parameter_names):
        problems.append(f"the document's parameters {list(mine.parameter_names)} are not those of "
                        f"{system.name} {list(system.parameter_names)}")
        return problems
    for key in ("A", "B", "C"):
        a, b = getattr(mine, key), getattr(system, key)
        if (a is None) != (b is None) or (a is not None and a != b):
            problems.append(f"document matrix {key} is not the matrix {key} of {system.name}")
    if [(p.min, p.max) for p in mine.parameters] != [(p.min, p.max) for p in system.parameters]:
        problems.append(f"the document's box is not the box of {system.name}")
    return problems
