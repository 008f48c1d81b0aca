"""Check the claims of a spec about a plant and its coder design (the CI gate).

SPEC is a TOML spec file or the name of an embedded spec (batch_reactor_pass,
batch_reactor_fail); its format is documented in properties.spec and in the
README.  Prints a table (claim | status | result), or JSON with --json, and
writes JUnit XML with --junit FILE.  A [design] R that is a design file
(dosbench design -o) brings its [design] K and L; a different K or L in the
spec is a bad spec (exit 2).  A failing claim prints its counterexample
(the DoS pattern, 1 = received, and the step).  Exit 0 when every claim holds,
1 when some claim fails or could not be evaluated (status "error", e.g. "claim
kind X unavailable"), 2 for a bad spec (one line on stderr).

JSON keys: spec, source, system, all_hold, counts {holds, fails, error},
claims [{name, kind, status, summary, value, counterexample, seconds}].
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from verify.commands._common import add_json_argument, print_json
from verify.io import write_atomic
from verify.errors import InputError

__all__ = ["add_arguments", "run", "junit_xml"]


def add_arguments(parser) -> None:
    parser.add_argument("spec", metavar="SPEC",
                        help="spec file (.toml) or embedded spec name (batch_reactor_pass, "
                             "batch_reactor_fail)")
    add_json_argument(parser)
    parser.add_argument("--junit", metavar="FILE",
                        help="also write the results as JUnit XML to FILE")
    parser.add_argument("--progress", action="store_true",
                        help="show progress on stderr (default: only when stderr is a terminal)")


def junit_xml(spec, results) -> str:
    """JUnit XML (one ``testsuite``, one ``testcase`` per claim) as a string."""
    failures = sum(r.status == "fails" for r in results)
    errors = sum(r.status == "error" for r in results)
    total = sum(r.seconds for r in results)
    suites = ET.Element("testsuites", name="dosbench check", tests=str(len(results)),
                        failures=str(failures), errors=str(errors), time=f"{total:.3f}")
    suite = ET.SubElement(suites, "testsuite", name=f"dosbench check {spec.name}",
                          tests=str(len(results)), failures=str(failures), errors=str(errors),
                          time=f"{total:.3f}")
    props = ET.SubElement(suite, "properties")
    ET.SubElement(props, "property", name="system", value=spec.system.name)
    ET.SubElement(props, "property", name="source", value=spec.source)
    for r in results:
        case = ET.SubElement(suite, "testcase", classname=f"dosbench.check.{spec.name}",
                             name=r.claim.name, time=f"{r.seconds:.3f}")
        if r.status == "fails":
            node = ET.SubElement(case, "failure", message=r.summary, type=r.claim.kind)
            node.text = _counterexample_text(r) or r.summary
        elif r.status == "error":
            node = ET.SubElement(case, "error", message=r.summary, type=r.claim.kind)
            node.text = r.summary
        else:
            ET.SubElement(case, "system-out").text = r.summary
    ET.indent(suites)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(suites, encoding="unicode") + "\n"


def _counterexample_text(r) -> str:
    c = r.counterexample
    if not c:
        return ""
    parts = [f"pattern (1 = received): {c.get('pattern')}"]
    if c.get("step") is not None:
        parts.append(f"step: {c['step']}")
    for key in ("x0", "violation", "values", "varpi", "note", "reason"):
        if key in c:
            parts.append(f"{key}: {c[key]}")
    return "; ".join(parts)


def _table(spec, results) -> str:
    rows = [(r.claim.name, r.status.upper() if r.status != "holds" else "holds", r.summary)
            for r in results]
    w0 = max(len("claim"), *(len(a) for a, _, _ in rows))
    w1 = max(len("status"), *(len(b) for _, b, _ in rows))
    lines = [f"dosbench check {spec.name}: system {spec.system.name} ({spec.source})",
             f"{'claim':<{w0}}  {'status':<{w1}}  result",
             f"{'-' * w0}  {'-' * w1}  {'-' * 6}"]
    for (a, b, c), r in zip(rows, results):
        lines.append(f"{a:<{w0}}  {b:<{w1}}  {c}")
        text = _counterexample_text(r)
        if text:
            lines.append(f"{'':<{w0}}  {'':<{w1}}  counterexample: {text}")
    holds = sum(r.status == "holds" for r in results)
    lines.append(f"{holds} of {len(results)} claims hold")
    return "\n".join(lines)


def _check_design_file(spec) -> None:
    """A ``[design]`` R that is a design file: its gains against the spec's, before any claim
    (a conflict is a bad spec, exit 2, not a claim error)."""
    d = spec.design
    if not d or d.get("R") is None:
        return
    path = Path(d["R"])
    if path.suffix in (".toml", ".json") and path.is_file():
        from model.design import resolve_coder

        resolve_coder(spec.system, d["scheme"], R=d["R"], K=d["K"], L=d["L"])


def run(args) -> int:
    from properties.spec import evaluate, load_spec

    if args.junit:
        directory = Path(args.junit).parent
        if str(directory) and not directory.is_dir():
            raise InputError(f"cannot write {args.junit}: directory {directory} does not exist")
    spec = load_spec(args.spec)
    _check_design_file(spec)
    show = args.progress or sys.stderr.isatty()

    def progress(i, total, claim):
        if show:
            sys.stderr.write(f"\r[{i + 1}/{total}] {claim.name[:60]:<60}")
            sys.stderr.flush()

    results = evaluate(spec, progress=progress)
    if show:
        sys.stderr.write("\r" + " " * 72 + "\r")
    all_hold = all(r.status == "holds" for r in results)
    if args.junit:
        write_atomic(args.junit, junit_xml(spec, results))
    if args.json:
        print_json({"spec": spec.name, "source": spec.source, "system": spec.system.name,
                    "all_hold": all_hold,
                    "counts": {s: sum(r.status == s for r in results)
                               for s in ("holds", "fails", "error")},
                    "claims": [r.to_json() for r in results]})
    else:
        print(_table(spec, results))
    return 0 if all_hold else 1
