"""JSON Schemas (draft 2020-12) of every JSON document dosbench writes, and one validator.

Layer: bottom of ``verify`` beside :mod:`verify.exact` (imports only :mod:`verify.runtime.errors`;
``jsonschema`` is imported when a document is validated, so ``dosbench decide`` does not pay
for it).  The schemas are package data (``verify/schemas/*.json``), one file per document:

=====================  ================================================================
name                   document
=====================  ================================================================
``decide``             ``dosbench decide SYSTEM --varpi K | --max-varpi --json`` / ``-o``
``decide-family``      ``dosbench decide FAMILY --json`` (a parametric system, no --at)
``decide-family-``     ``dosbench decide FAMILY --mode reachability|controllability --json``
``actuation``
``decide-family-``     ``dosbench decide FAMILY --nu-d-threshold --json``
``threshold``
``decide-duration``    ``dosbench decide --duration PI_D,NU_D [--frequency ...] --json``
``decide-threshold``   ``dosbench decide --nu-d-threshold [--frequency ...] --json``
``decide-automaton``   ``dosbench decide --automaton FILE --json``
``decide-actuation``   ``dosbench decide --mode reachability|controllability|... --json``
``decide-dual``        ``dosbench decide --mode reachability --duration|--automaton ... --json``
``actuation-nu-d``     ``dosbench decide --mode reachability --nu-d-threshold --json`` (A singular)
``worst-time``         ``dosbench worst-time ... --json``
``reach-time``         ``dosbench worst-time --mode reachability|controllability ... --json``
``consecutive``        ``dosbench consecutive ... --json``
``design``             ``dosbench design ... --json``
``map``                ``map.json`` of ``dosbench map`` (also its ``--json``)
``report``             ``report.json`` of ``dosbench reproduce`` (also its ``--json``)
``obsv``               ``dosbench obsv SYSTEM --times ... --json`` (also a family, ``--at``)
``structure``          ``dosbench structure SYSTEM --json`` (a plant, or a family ``--at``)
``structure-family``   ``dosbench structure FAMILY --json`` (a parametric system, no --at)
``certify``            ``dosbench certify CERT.json --json``
``thresholds``         ``dosbench thresholds SYSTEM --scheme S --json``
``simulate``           ``dosbench simulate SYSTEM --scheme S --N N --json``
``check``              ``dosbench check SPEC --json``
``systems``            ``dosbench systems --json``
``system``             a JSON system file (``dosbench systems --ring ... --json`` / ``-o F.json``)
``vandermonde``        ``dosbench vandermonde --zeta M --a ... --b ... --json``
``jsr``                ``dosbench jsr FILE --json`` (a certified interval on the CJSR)
``budget``             any ``--json`` on exit 3: ``{"error", "budget_exhausted": true, ...}``
=====================  ================================================================

And ``decide-family-asymptotic`` (``dosbench decide FAMILY --mode
detectability|stabilizability --json``: the parameter's range split into intervals and points).
Two more: ``decide-actuation-duration`` (``dosbench decide --mode detectability|stabilizability
--duration ... | --nu-d-threshold --json``) and ``decide-actuation-automaton`` (``dosbench decide
--mode detectability --automaton FILE --json``), and ``decide-stabilizability-automaton``
(``dosbench decide --mode stabilizability --automaton FILE --json``).

``common.json`` holds the shared definitions (exact numbers, matrices, certificates).  Every
property has a ``description`` (the documentation's reference renders them).  A schema
describes the *shape*; what a document claims (ranks, periods, verdicts) is re-checked in
exact arithmetic by :mod:`verify.certify`.

Two conventions beyond the standard, both ignored by other validators: ``x-document`` names
the document in messages, and ``errorMessage`` (a string, or an object keyword -> string)
replaces the generic message of a failing keyword.  Types are strict: ``integer`` is a Python
``int`` (never ``True`` or ``4.0``), ``number`` is an ``int``, ``float`` or the exact
:class:`decimal.Decimal` of the strict reader (:func:`verify.runtime.io.parse_json`).

From the shell: ``python -m verify.schemas NAME FILE.json`` (exit 0 valid, 2 not, with one line
naming the JSON path of the first problem), or any draft 2020-12 validator given every file of
this folder: the ``$ref``s name the ``$id``s under ``https://dosbench.invalid/schemas/``,
which are never fetched (the certify how-to shows a ``jsonschema`` + ``referencing`` registry).

Examples
--------
>>> validate({"n": 1}, "decide")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
verify.runtime.errors.DocumentError: decide document lacks the key(s) system, outputs, mode, ... (expected the output of 'dosbench decide --json')
>>> sorted(SCHEMAS)[:3]
['actuation-nu-d', 'budget', 'certify']
"""

from __future__ import annotations

import heapq
import json
import re
from decimal import Decimal
from functools import lru_cache
from importlib import resources
from typing import Any

from verify.runtime.errors import DocumentError

__all__ = ["SCHEMAS", "BASE_URI", "load_schema", "validate", "schema_errors"]

#: The ``$id`` of every schema is ``BASE_URI + file`` (``.invalid``: never fetched, resolved here).
BASE_URI = "https://dosbench.invalid/schemas/"

#: Document name -> schema file (in this package).
SCHEMAS: dict[str, str] = {
    "decide": "decide.json",
    "decide-family": "decide-family.json",
    "decide-family-actuation": "decide-family-actuation.json",
    "decide-family-threshold": "decide-family-threshold.json",
    "decide-family-asymptotic": "decide-family-asymptotic.json",
    "decide-duration": "decide-duration.json",
    "decide-threshold": "decide-threshold.json",
    "decide-automaton": "decide-automaton.json",
    "decide-actuation": "decide-actuation.json",
    "decide-dual": "decide-dual.json",
    "actuation-nu-d": "actuation-nu-d.json",
    "decide-actuation-duration": "decide-actuation-duration.json",
    "decide-actuation-automaton": "decide-actuation-automaton.json",
    "decide-stabilizability-automaton": "decide-stabilizability-automaton.json",
    "worst-time": "worst-time.json",
    "reach-time": "reach-time.json",
    "consecutive": "consecutive.json",
    "design": "design.json",
    "map": "map.json",
    "report": "report.json",
    "obsv": "obsv.json",
    "structure": "structure.json",
    "structure-family": "structure-family.json",
    "certify": "certify.json",
    "thresholds": "thresholds.json",
    "simulate": "simulate.json",
    "check": "check.json",
    "systems": "systems.json",
    "system": "system.json",
    "vandermonde": "vandermonde.json",
    "jsr": "jsr.json",
    "stability": "stability.json",
    "stability-frontier": "stability-frontier.json",
    "budget": "budget.json",
}
_LIBRARY = ("common.json",)


def load_schema(name: str) -> dict:
    """The schema of document ``name`` (a key of :data:`SCHEMAS`, or ``"common"``) as a dict."""
    file = SCHEMAS.get(name, f"{name}.json")
    if file not in SCHEMAS.values() and file not in _LIBRARY:
        raise KeyError(f"no schema {name!r}; the schemas are {', '.join(SCHEMAS)}")
    return json.loads(_text(file))


@lru_cache(maxsize=None)
def _text(file: str) -> str:
    return resources.files(__name__).joinpath(file).read_text(encoding="utf-8")


def _is_integer(_checker, value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(_checker, value) -> bool:
    return isinstance(value, (int, float, Decimal)) and not isinstance(value, bool)


@lru_cache(maxsize=None)
def _validator_class():
    """The draft 2020-12 validator with our strict types, and the registry of every schema
    by its ``$id`` (built once for all documents)."""
    import jsonschema
    from referencing import Registry, Resource

    schemas = [json.loads(_text(f)) for f in (*SCHEMAS.values(), *_LIBRARY)]
    registry = Registry().with_resources((s["$id"], Resource.from_contents(s)) for s in schemas)
    checker = jsonschema.Draft202012Validator.TYPE_CHECKER.redefine_many(
        {"integer": _is_integer, "number": _is_number})
    return jsonschema.validators.extend(jsonschema.Draft202012Validator, type_checker=checker), registry


@lru_cache(maxsize=None)
def _validator(name: str):
    cls, registry = _validator_class()
    return cls(load_schema(name), registry=registry)


_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _path(parts) -> str:
    """A JSON path ``$.a[0].b`` with odd keys quoted (``$["a b"]``), always one printable line."""
    out = "$"
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        elif _IDENTIFIER.match(part):
            out += f".{part}"
        else:
            out += f"[{json.dumps(part)}]"
    return out


def _shown(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return json.dumps(value)
    if isinstance(value, int):
        shown = str(value) if value.bit_length() < 1000 else f"an integer of {value.bit_length()} bits"
    elif isinstance(value, (float, Decimal)):
        shown = str(value)
    elif isinstance(value, str):
        shown = json.dumps(value)
    elif isinstance(value, list):
        shown = "an array"
    elif isinstance(value, dict):
        shown = "an object"
    else:
        shown = type(value).__name__
    return shown if len(shown) <= 60 else shown[:57] + "..."


def _custom(error) -> str | None:
    message = error.schema.get("errorMessage") if isinstance(error.schema, dict) else None
    if isinstance(message, dict):
        message = message.get(error.validator)
    return message


def _pick(errors):
    """The first problem: the shallowest error, then into ``anyOf``/``oneOf`` (as
    :func:`jsonschema.exceptions.best_match`) unless the keyword has its own message."""
    from jsonschema.exceptions import relevance

    best = max(errors, key=relevance, default=None)
    while best is not None and best.context and _custom(best) is None:
        smallest = heapq.nsmallest(2, best.context, key=relevance)
        if len(smallest) == 2 and relevance(smallest[0]) == relevance(smallest[1]):
            break
        best = smallest[0]
    return best


def _message(error, schema: dict) -> str:
    what = schema.get("x-document", schema.get("title", "document"))
    at = _path(error.absolute_path)
    custom = _custom(error)
    if custom is not None:
        return f"{what}: {at}{' ' if custom.startswith('must ') else ': '}{custom}"
    if error.validator == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        shown = ", ".join(missing[:3]) + (", ..." if len(missing) > 3 else "")
        if at == "$":
            expected = schema.get("x-expected")
            return f"{what} lacks the key(s) {shown}" + (f" (expected {expected})" if expected else "")
        return f"{what}: {at} lacks the key(s) {shown}"
    if error.validator in ("additionalProperties", "unevaluatedProperties"):
        allowed = set(error.schema.get("properties", {}))
        unknown = sorted(str(k) for k in error.instance if k not in allowed)
        shown = ", ".join(repr(k if len(k) <= 30 else k[:27] + "...") for k in unknown[:5])
        return f"{what}: {at}: unknown key(s) {shown}"
    if error.validator == "type":
        wanted = error.validator_value
        wanted = " or ".join(wanted) if isinstance(wanted, list) else wanted
        return f"{what}: {at} must be {'an' if wanted[0] in 'aeiou' else 'a'} {wanted}, got {_shown(error.instance)}"
    text = error.message
    try:
        head = repr(error.instance)
    except ValueError:                      # an int beyond the str() digit limit
        head = ""
    if head and text.startswith(head):
        text = _shown(error.instance) + text[len(head):]
    return f"{what}: {at}: {' '.join(text.split())[:300]}"


def schema_errors(document: Any, name: str) -> str | None:
    """One line naming the first problem of ``document`` against schema ``name``, or None.

    Examples
    --------
    >>> schema_errors({"kind": "automaton"}, "decide-automaton")
    'automaton document lacks the key(s) system, n, outputs, ...'
    >>> schema_errors({"kind": "automaton", "x\\n": 1}, "decide-automaton") is None
    False
    """
    if not isinstance(document, dict):
        what = load_schema(name).get("x-document", name)
        return f"{what}: expected a JSON object, got {_shown(document)}"
    try:
        error = _pick(_validator(name).iter_errors(document))
    except ValueError:                      # jsonschema printing an int of more than 4300 digits
        return f"{load_schema(name).get('x-document', name)}: a number has more than 4300 digits"
    return None if error is None else _message(error, load_schema(name))


def validate(document: Any, name: str) -> Any:
    """Return ``document`` when it has the shape of schema ``name``, else raise.

    Raises
    ------
    DocumentError
        One line naming the document kind and the JSON path of the first problem (the CLI
        turns it into exit 2).
    KeyError
        ``name`` is not a schema.
    """
    problem = schema_errors(document, name)
    if problem is not None:
        raise DocumentError(problem)
    return document
