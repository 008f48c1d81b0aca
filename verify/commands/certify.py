"""Re-check a 'dosbench decide --json' document exactly, without the decision search.

Not observable: the certificate sigma = prefix.cycle^omega, x0 is checked
(admissibility including runs across the wrap, zero received outputs forever by a
finite Cayley-Hamilton test, x0 != 0, A^n x0 != 0 in reconstructability mode).
Observable: an exhaustive enumeration over the sets of residues mod L.  Also
recomputed: n, outputs, period, unobservable_dim_AL and (unless
--no-max-varpi) the max_varpi claim.

Exit 0 valid, 1 rejected (each reason is printed), 2 bad input (not a decide
document), 3 period too large for the independent check.

JSON keys (--json): file, valid, verdict, problems, notes (lists of strings;
notes name checks skipped because L is too large).
"""

from __future__ import annotations

from verify.certificates import check_document, load_document
from verify.commands._common import add_json_argument, print_json
from verify.commands._params import add_at_argument, document_system_problems

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    parser.add_argument("document", metavar="CERT.json", help="output of 'dosbench decide --json'")
    parser.add_argument("--no-max-varpi", action="store_true",
                        help="do not re-check the max_varpi claim (only the verdict)")
    add_at_argument(parser, system_option=True)
    add_json_argument(parser)


def run(args) -> int:
    doc = load_document(args.document)
    notes: list[str] = []
    problems = check_document(doc, check_max_varpi=not args.no_max_varpi, notes=notes)
    problems += document_system_problems(args, doc)
    valid = not problems
    if args.json:
        print_json({"file": args.document, "valid": valid, "verdict": doc.get("verdict"),
                    "problems": problems, "notes": notes})
    elif valid:
        what = ("certificate valid" if doc.get("verdict") == "not_observable"
                else "observable claim verified")
        print(f"{args.document}: {what} ({doc.get('system')}, mode {doc.get('mode')}, "
              f"varpi = {doc.get('varpi')}, max_varpi = {doc.get('max_varpi')})")
        for note in notes:
            print(f"  note: {note}")
    else:
        print(f"{args.document}: REJECTED")
        for problem in problems:
            print(f"  - {problem}")
    return 0 if valid else 1
