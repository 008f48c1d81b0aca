"""Independent re-check of a ``dosbench decide FAMILY --json`` document (``dosbench certify``).

Re-checks a family document (``dosbench certify``) without :mod:`verify.family.decide`:
(1) its schema (``verify/schemas/decide-family.json``); (2) the generic answer: the point
``p*`` is regular by independent tests (identically zero polynomials decided by evaluation on
a grid, the orders of root-of-unity ratios by the polynomials ``Q_m``, ranks by evaluation),
its embedded certificate is the family's plant at ``p*`` and passes
:func:`verify.certify.point.check_point_document`, so by Theorem B it is the answer over
``K``; (3) every exceptional point passes the check of its realization at the point
(restriction of scalars, recomputed) and differs from the generic answer; (4) with one
parameter, a candidate set containing every irregular point is recomputed by interpolation
and every root not listed is shown to have the generic answer, so a dropped point is
rejected; (5) a few random rational points have the generic answer.  The partition documents of
detectability and stabilizability: :func:`check_asymptotic_family_document`, with their boundary
recomputed by :func:`recomputed_boundary` (claim (4)'s candidate polynomials of the relevant pair,
of any degree, the circle polynomials by evaluation in the parameter, the poles).

Layer: ``verify.certify``, above :mod:`verify.certify.point` (which checks the single-plant
certificates embedded in the document), :mod:`verify.certify.shapes` (the document's shape),
:mod:`verify.certify.family_forms` (the generic data: evaluation, grids, ranks, orders, answers at
points) and :mod:`verify.certify.family_several` (claim (6)).  Nothing of :mod:`verify.family.decide` or of the
decision search of :mod:`verify.decision.decide` is imported: this module recomputes what it needs with
*other algorithms*, sharing only the exact primitives (the expression parser and polynomial
forms of :mod:`verify.symbolic.exceptional`, restriction of scalars and real roots of
:mod:`verify.exact.algebraic`, the period of :mod:`verify.exact.periods`, the residue-layer enumeration
and certificate checks of :mod:`verify.certify.certificate`).

What a document that passes has been shown to satisfy: :doc:`/explanation/certificates` (section
"Independent re-check of a dosbench decide FAMILY --json document").

Examples
--------
>>> from verify.systems.files import load_system
>>> from verify.family.decide import decide_family
>>> from verify.family.documents import family_document
>>> doc = family_document(decide_family(load_system("oscillator_k", allow_parameters=True), degree=1))
>>> check_family_document(doc)
[]
>>> del doc["exceptional_points"][1]                     # drop k = 0
>>> check_family_document(doc)
['the document omits the exceptional value k = 0 (max_varpi = 0 there, generic max_varpi = unbounded; cause: eigenvalue ratio of order 2)']
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import random
from fractions import Fraction
from typing import Any

import flint

from verify.certify.family_forms import (Checker, Irregular, TooLarge, answer_at, candidate_polynomials,
                                         candidate_roots, charpoly_coeffs, circle_polynomials, interpolate,
                                         ratio_factor_degree, realization, same_plant)
from verify.certify.family_several import several_completeness
from verify.certify.point import check_point_document
from verify.certify.shapes import validate_family_document
from verify.exact.algebraic import RealAlgebraic
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, DocumentError, InputError

__all__ = ["check_family_document", "check_actuation_family_document", "check_threshold_family_document",
           "check_asymptotic_family_document", "recomputed_boundary", "family_from_document", "RANDOM_POINTS",
           "MAX_REALIZED_DEGREE"]

#: Random rational points at which the generic claim is re-checked.
RANDOM_POINTS = 3


# ----------------------------------------------------------------------------- the family

def family_from_document(doc: dict):
    """The :class:`verify.systems.parametric.ParametricSystem` a family document describes (parsed strictly)."""
    from verify.systems.parametric import parse_parametric_system

    if sorted(doc["box"]) != sorted(doc["parameters"]):
        # Every family kind reads its parameters here: a box that does not name exactly the
        # parameters is bad input (exit 2), not a KeyError deep in the checker.
        raise DocumentError(f"family document: $.box must have exactly the keys "
                            f"{', '.join(map(str, doc['parameters']))} (the parameters)")
    params = {}
    for name in doc["parameters"]:
        bounds = doc["box"][name]
        params[name] = {k: v for k, v in bounds.items() if v is not None}
    data = {"name": doc["system"] or "family", "parameters": params, "A": doc["A"], "C": doc["C"]}
    if doc["B"] is not None:
        data["B"] = doc["B"]
    return parse_parametric_system(data, source="document")


def _key(entry: dict, varpi: int | None) -> Any:
    return entry["max_varpi"] if varpi is None else entry["verdict"]


# ----------------------------------------------------------------------------- the check

def check_family_document(doc: dict, *, notes: list[str] | None = None,
                          check_max_varpi: bool = True, status: dict | None = None) -> list[str]:
    """Problems with a family document (empty list = every checked claim holds).

    What is established: :doc:`/explanation/certificates`.  ``notes`` receives the claims that are
    informational or were not checked.  ``status`` (a dict) receives ``complete``: True when
    the exceptional set was shown complete -- one parameter: the document claims it and (4)
    checked it; several: (6) -- and ``complete_reason`` (why not, else None),
    ``complete_budget`` (True when only the time limit stopped (6)).

    Raises
    ------
    DocumentError, ParseError, DimensionError
        Not a family document (:func:`verify.certify.shapes.validate_family_document`).
    BudgetExhausted
        The time limit passed before a problem was found (the document is *not checked*), or
        the completeness check needs more than :data:`MAX_CERTIFY_CHAINS` chains.
    """
    doc = validate_family_document(doc)
    notes = [] if notes is None else notes
    status = {} if status is None else status
    status.update(complete=False, complete_reason="not checked", complete_budget=False)
    problems: list[str] = []

    def check_cert(cert: dict) -> list[str]:
        return check_point_document(cert, check_max_varpi=check_max_varpi)

    if not check_max_varpi:
        notes.append("max_varpi claims of the embedded certificates not checked (--no-max-varpi)")
    try:
        _check(doc, problems, notes, check_cert, status)
    except BudgetExhausted as exc:
        if not problems:
            raise
        notes.append(f"not all claims were checked: {exc}")
    several = len(doc["parameters"]) > 1
    notes.append(f"higher_degree_candidates, {'' if several else 'exceptional_conditions, '}statistics, "
                 "reason and seconds are informational (not checked)")
    if problems:
        status.update(complete=False, complete_reason="the document was rejected")
    return problems


def _check(doc: dict, problems: list[str], notes: list[str], check_document, status: dict) -> None:
    from verify.symbolic.points import parse_point

    family = family_from_document(doc)
    names = list(family.parameter_names)
    one = len(names) == 1
    mode, varpi, degree = doc["mode"], doc["varpi"], doc["degree"]
    if doc["n"] != family.n:
        problems.append(f"n = {doc['n']} but A is {family.n}x{family.n}")
    if doc["outputs"] != family.outputs:
        problems.append(f"outputs = {doc['outputs']} but C has {family.outputs} rows")
    if not one and doc["complete"]:
        problems.append("complete = true, but with several parameters the exceptional points are not "
                        "enumerated")
    if not one and doc["exceptional_points"]:
        problems.append("exceptional_points must be empty with several parameters")
    if one and not doc["complete"]:
        notes.append("the document does not claim completeness: the exceptional list was not "
                     "checked for omissions")

    # (2) the generic answer
    g = doc["generic"]
    gcert = g["certificate"]
    gpoint = parse_point(",".join(f"{p['name']}={p['value']}" for p in g["point"]), family.parameters,
                         where="generic point")
    if any(not v.is_rational for v in gpoint.values()):
        problems.append("the generic point must be rational")
        return
    pt = [gpoint[n].rational for n in names]
    try:
        Ag, Cg = realization(family, gpoint)
    except InputError as exc:
        problems.append(f"the generic point is not a point of the family: {exc}")
        return
    if not same_plant(gcert, Ag, Cg):
        problems.append("the generic certificate is not the plant of the family at the generic point")
    sub = check_document(gcert)
    problems += [f"generic certificate: {m}" for m in sub]
    if gcert["mode"] != mode or gcert["varpi"] != (varpi if varpi is not None else gcert["varpi"]):
        problems.append("the generic certificate answers another question (mode or varpi)")
    if (g["verdict"], g["max_varpi"]) != (gcert["verdict"], gcert["max_varpi"]):
        problems.append(f"generic verdict/max_varpi {g['verdict']}/{g['max_varpi']} differ from the "
                        f"certificate's {gcert['verdict']}/{gcert['max_varpi']}")
    regular = _regular_generic(family, mode, pt, g["period"], problems)
    if regular is None:
        return
    checker, z, period, generic_orders, mats = regular
    generic_key = _key(g, varpi)

    # (3) the exceptional points
    listed: dict[str, dict] = {}
    for i, p in enumerate(doc["exceptional_points"]):
        where = f"exceptional point {i + 1} ({p['name']} = {p['value']})"
        if p["name"] != names[0]:
            problems.append(f"{where}: unknown parameter {p['name']!r}")
            continue
        try:
            value = parse_point(f"{p['name']}={p['value']}", family.parameters, where=where)[names[0]]
        except InputError as exc:
            problems.append(f"{where}: {exc}")
            continue
        text = value.value_text(names[0])
        if text in listed:
            problems.append(f"{where}: listed twice")
            continue
        expected = value.to_json(names[0])
        for key in ("minimal_polynomial", "interval", "decimal"):
            if p[key] != expected[key]:
                problems.append(f"{where}: {key} = {p[key]!r} but the value has {expected[key]!r}")
        if p["degree"] != value.degree:
            problems.append(f"{where}: degree = {p['degree']} but the value has degree {value.degree}")
        if value.degree > degree:
            problems.append(f"{where}: degree {value.degree} > {degree}")
        try:
            Ap, Cp = realization(family, {names[0]: value})
        except InputError as exc:
            problems.append(f"{where}: not a point of the family: {exc}")
            continue
        cert = p["certificate"]
        if not same_plant(cert, Ap, Cp):
            problems.append(f"{where}: the certificate is not the plant of the family at the point "
                            "(restriction of scalars recomputed)")
        sub = check_document(cert)
        problems += [f"{where}: certificate: {m}" for m in sub]
        if cert["mode"] != mode:
            problems.append(f"{where}: the certificate is in mode {cert['mode']}")
        if varpi is not None and cert["varpi"] != varpi:
            problems.append(f"{where}: the certificate is about varpi = {cert['varpi']}, not {varpi}")
        if (p["verdict"], p["max_varpi"]) != (cert["verdict"], cert["max_varpi"]):
            problems.append(f"{where}: verdict/max_varpi differ from the certificate's")
        if _key(p, varpi) == generic_key:
            problems.append(f"{where}: its answer ({_key(p, varpi)}) is the generic one: not exceptional")
        listed[text] = p

    # (4) completeness, one parameter
    if one and doc["complete"]:
        before = len(problems)
        _completeness(doc, family, checker, z, period, generic_orders, mats, listed, generic_key,
                      problems, pt)
        if len(problems) == before:
            status.update(complete=True, complete_reason=None)
    elif one:
        status.update(complete=False, complete_reason="the document does not claim completeness")

    # (5) random points
    _random_points(doc, family, checker, z, generic_orders, mats, listed, generic_key, problems, notes)

    # (6) completeness of the exceptional conditions, several parameters
    if not one:
        try:
            reason = several_completeness(doc, family, checker, z, generic_orders, mats, generic_key,
                                           problems, notes)
        except BudgetExhausted as exc:
            if problems:
                raise
            reason = f"the time limit ran out first ({exc})"
            status["complete_budget"] = True
        status.update(complete=reason is None, complete_reason=reason)


def _regular_generic(family, mode: str, pt: list, claimed_period: int, problems: list) -> tuple | None:
    """(2) Regularity of the generic point ``pt`` by certify's own tests: ``(checker, z, period,
    generic_orders, mats)``, or None with a problem appended when it is not regular."""
    checker = Checker(family, mode)
    z = checker.zero_multiplicity()
    A0, _C0 = checker.ev.at(pt)
    coeffs = charpoly_coeffs(A0)
    zp = next(j for j, c in enumerate(coeffs) if c != 0)
    if zp != z:
        problems.append(f"the generic point is not regular: A has a zero eigenvalue of multiplicity {zp} "
                        f"there, {z} over Q(p)")
        return None
    from verify.exact.periods import ratio_orders

    generic_orders = {m for m in ratio_orders(A0) if checker.identically_zero_order(m, z)}
    if set(ratio_orders(A0)) != generic_orders:
        problems.append(f"the generic point is not regular: eigenvalue ratios of order "
                        f"{sorted(set(ratio_orders(A0)) - generic_orders)} there, not over Q(p)")
        return None
    period = 1
    for m in generic_orders:
        period = period * m // math.gcd(period, m)
    if claimed_period != period:
        problems.append(f"generic period = {claimed_period} but the eigenvalue-ratio period over Q(p) is {period}")
    try:
        mats = checker.matrices(z, period, pt)
    except Irregular as exc:
        problems.append(f"the generic point is not regular: {exc}")
        return None
    except TooLarge as exc:
        raise BudgetExhausted(f"not checked: {exc}", {"stage": "certify: chains"}) from None
    for M in mats:
        M.rank = checker.generic_rank(M)
        Ax, Cx = checker.ev.at(pt)
        r = M.build(Ax, Cx).rank()
        if r != M.rank:
            problems.append(f"the generic point is not regular: the rank of the {M.label} matrix is {r} "
                            f"there, {M.rank} over Q(p)")
            return None
    return checker, z, period, generic_orders, mats


def _completeness(doc, family, checker, z, period, generic_orders, mats, listed, generic_key,
                  problems, gpt, *, answer=None, mode=None, what=None) -> None:
    """Every real root of degree <= d of certify's own candidate polynomials is listed or generic.

    ``answer(point)`` (default: :func:`answer_at` of the document's question) gives the answer
    at a candidate value; ``mode`` overrides the document's mode for the candidate polynomials;
    ``what`` names the answer in the messages."""
    names = list(family.parameter_names)
    name = names[0]
    mode, varpi, d = mode or doc["mode"], doc.get("varpi"), doc["degree"]
    polys = candidate_polynomials(checker, z, generic_orders, mats, d, problems, mode=mode)
    candidates = candidate_roots(polys, family.parameters[0], name, max_degree=d)
    for text, (a, causes) in sorted(candidates.items()):
        checkpoint({"stage": "certify: candidates", "candidate": text})
        try:
            Ap, Cp = realization(family, {name: a})
        except InputError:
            continue                                   # a pole: not a point of the family
        if text in listed:
            continue
        key = answer_at(Ap, Cp, mode, varpi) if answer is None else answer({name: a})
        if key != generic_key:
            what = what or ("max_varpi" if varpi is None else f"verdict under varpi = {varpi}")
            shown = text if a.is_rational else f"{a.decimal()} ({text})"
            problems.append(f"the document omits the exceptional value {name} = {shown} ({what} = {key} there, "
                            f"generic {what} = {generic_key}; cause: {' or '.join(causes)})")
    for text in listed:
        if text not in candidates:
            problems.append(f"internal inconsistency: the listed value {name} = {text} is exceptional but not "
                            "a root of certify's candidate polynomials")


def _random_points(doc, family, checker, z, generic_orders, mats, listed, generic_key, problems, notes,
                   answer=None):
    from verify.exact.algebraic import RealAlgebraic
    from verify.exact.periods import ratio_orders

    names = list(family.parameter_names)
    seed = hashlib.sha256(json.dumps({k: doc[k] for k in ("A", "C", "parameters", "box", "mode")},
                                     sort_keys=True, default=str).encode()).hexdigest()
    rng = random.Random(seed)
    conditions = []
    if len(names) > 1:
        from verify.exact.expressions import parameter_context, parse_polynomial

        ctx = parameter_context(names)
        for c in doc["exceptional_conditions"]:
            try:
                conditions.append(parse_polynomial(c["polynomial"], ctx))
            except ValueError:
                notes.append(f"exceptional condition {c['polynomial'][:40]!r} is not a polynomial in "
                             f"{', '.join(names)} (ignored)")
    done = 0
    tries = 0
    while done < RANDOM_POINTS and tries < 50:
        tries += 1
        point = {}
        for p in family.parameters:
            u = Fraction(rng.randint(1, 996), 997)
            if p.min is not None and p.max is not None:
                v = p.min + (p.max - p.min) * u
            elif p.min is not None:
                v = p.min + Fraction(rng.randint(0, 999), rng.randint(1, 97))
            elif p.max is not None:
                v = p.max - Fraction(rng.randint(0, 999), rng.randint(1, 97))
            else:
                v = Fraction(rng.randint(-999, 999), rng.randint(1, 97))
            point[p.name] = RealAlgebraic.from_rational(v)
        if len(names) == 1 and point[names[0]].value_text(names[0]) in listed:
            continue
        vals = [flint.fmpq(point[n].rational.numerator, point[n].rational.denominator) for n in names]
        if conditions and any(c(*vals) == 0 for c in conditions):
            continue
        try:
            A, C = realization(family, point)
        except InputError:
            continue
        done += 1
        key = answer_at(A, C, doc["mode"], doc["varpi"]) if answer is None else answer(point)
        if key == generic_key:
            continue
        where = ",".join(f"{n}={point[n].value_text(n)}" for n in names)
        if len(names) == 1:
            problems.append(f"at the random point {where} the answer is {key}, not the generic {generic_key}, "
                            "and the point is not listed")
            continue
        pt = [point[n].rational for n in names]
        A0, _ = checker.ev.at(pt)
        coeffs = charpoly_coeffs(A0)
        regular = next(j for j, c in enumerate(coeffs) if c != 0) == z
        regular = regular and set(ratio_orders(A0)) == set(generic_orders)
        if regular:
            Ax, Cx = checker.ev.at(pt)
            regular = all(M.build(Ax, Cx).rank() == M.rank for M in mats)
        if regular:
            problems.append(f"at the random regular point {where} the answer is {key}, not the generic "
                            f"{generic_key}")
        else:
            notes.append(f"the random point {where} is irregular (answer {key}): on an exceptional set of "
                         "codimension >= 2 that is not listed")



# ----------------------------------------------------------------------------- actuation families

def _lowest_charpoly_coefficient(family) -> tuple[int, flint.fmpq_poly]:
    """``(z, c_z)`` of ``det(λI - P_A(k))`` for one parameter, by exact interpolation of every
    coefficient from ``n e + 1`` integer points (``e`` the degree of ``P_A``)."""
    from verify.certify.family_forms import Evaluator

    ev = Evaluator(family)
    n = family.n
    xs = list(range(n * ev.eA + 1))
    values = [charpoly_coeffs(ev.at([x])[0]) for x in xs]
    for j in range(n + 1):
        checkpoint({"stage": "certify: characteristic polynomial"})
        c = interpolate(0, [v[j] for v in values])
        if not c.is_zero():
            return j, c
    raise ArithmeticError("internal error: det(lambda I - A) vanished")          # pragma: no cover


def _univariate_q(f) -> flint.fmpz_poly:
    """A one-parameter ``fmpq_mpoly`` as a primitive integer polynomial."""
    d = f.to_dict()
    top = max((m[0] for m in d), default=0)
    q = flint.fmpq_poly([d.get((i,), 0) for i in range(top + 1)])
    p = q.numer()
    c = p.content()
    return p if c in (0, 1) else flint.fmpz_poly([a // c for a in p.coeffs()])


def _singular_roots(family, degree: int) -> list:
    """Real roots in the box of ``c_z`` of degree ``<= degree`` whose factor is not a pole factor."""
    from verify.exact.algebraic import real_roots

    _z, cz = _lowest_charpoly_coefficient(family)
    if cz.degree() <= 0:
        return []
    poles = {str(_univariate_q(f)) for f in family.denominators()}
    param = family.parameters[0]
    out = []
    _, factors = cz.numer().factor()
    for f, _e in factors:
        if f.degree() > degree or str(f) in poles or str(-f) in poles:
            continue
        out.extend(a for a in real_roots(f) if param.contains(a))
    return out


def _transposed_strings(M) -> list:
    rows = M.to_strings()
    return [list(col) for col in zip(*rows)] if rows else []


def check_actuation_family_document(doc: dict, *, notes: list[str] | None = None,
                                    check_max_varpi: bool = True, status: dict | None = None) -> list[str]:
    """Problems with a ``dosbench decide FAMILY --mode reachability|controllability --json``
    document (kind ``actuation_family``; empty list = every checked claim holds).

    Checked: the schema; the ``transposed`` document by :func:`check_family_document` and that
    its family is ``(B^T, A^T)`` (input ``C^T``) with the same box, ``varpi`` and degree, in
    reconstructability mode; every point document by
    :func:`verify.certify.actuation.check_actuation_document`, as the family's plant at its point,
    answering the document's question; the generic answer is the transposed family's (the
    Lemma of the families page) at the same point; ``singular_values`` are the real roots of
    degree ``<= degree`` in the box of the lowest coefficient of ``det(λI - A)``, recomputed
    here by interpolation; the exceptional list is exactly the transposed family's values off
    those roots and the roots whose answer differs.  ``status["complete"]`` is True when the
    transposed list was shown complete as well.

    >>> from verify.systems.files import load_system
    >>> from verify.family.actuation import decide_actuation_family
    >>> from verify.family.documents import actuation_family_document
    >>> fam = load_system("oscillator_k", allow_parameters=True)
    >>> doc = actuation_family_document(decide_actuation_family(fam, 1, "reachability", degree=1))
    >>> check_actuation_family_document(doc)
    []
    >>> doc["exceptional_points"] = []
    >>> check_actuation_family_document(doc)
    ['the document omits the exceptional value k = 0 (not_reachable there, generic reachable)']
    """
    from verify.certify.actuation import check_actuation_document
    from verify.schemas import validate

    validate(doc, "decide-family-actuation")
    notes = [] if notes is None else notes
    status = {} if status is None else status
    status.update(complete=False, complete_reason="not checked", complete_budget=False)
    problems: list[str] = []
    family = family_from_document(doc)
    tdoc = doc["transposed"]
    tstatus: dict = {}
    problems += [f"transposed: {m}" for m in check_family_document(tdoc, notes=[], status=tstatus,
                                                                   check_max_varpi=check_max_varpi)]
    tfam = family_from_document(tdoc)
    mode, varpi, degree = doc["mode"], doc["varpi"], doc["degree"]
    if (tdoc["A"], tdoc["C"], tdoc["B"]) != (_transposed_strings(family.A), _transposed_strings(family.B),
                                             _transposed_strings(family.C)) \
            or tfam.parameters != family.parameters:
        problems.append("the transposed family is not (B^T, A^T) (input C^T) of the family, on the same box")
    if (tdoc["mode"], tdoc["varpi"], tdoc["degree"]) != ("reconstructability", varpi, degree):
        problems.append("the transposed document answers another question (it must be "
                        "reconstructability, with the same varpi and degree)")
    if doc["n"] != family.n or doc["inputs"] != family.B.ncols():
        problems.append("n or inputs do not match A and B")
    holds, fails = {"reachability": ("reachable", "not_reachable"),
                    "controllability": ("controllable", "not_controllable")}[mode]

    def mapped(entry: dict) -> Any:
        if varpi is None:
            return entry["max_varpi"]
        return holds if entry["verdict"] == "observable" else fails

    def point_problems(entry: dict, point: dict, where: str) -> list[str]:
        cert = entry["certificate"]
        out = [f"{where}: {m}" for m in check_actuation_document(cert, check_max_varpi=check_max_varpi)]
        system = family.at(point)
        from verify.exact.matrices import exact_matrix

        if exact_matrix(cert["A"]) != system.A or exact_matrix(cert["B"]) != system.B:
            out.append(f"{where}: the certificate is not the plant of the family there")
        if cert["mode"] != mode or (varpi is not None and cert["varpi"] != varpi):
            out.append(f"{where}: the certificate answers another question (mode or varpi)")
        if (entry["verdict"], entry["max_varpi"]) != (cert["verdict"], cert["max_varpi"]):
            out.append(f"{where}: verdict/max_varpi differ from the certificate's")
        return out

    from verify.symbolic.points import parse_point

    def point_of(entry_points) -> dict:
        return parse_point(",".join(f"{p['name']}={p['value']}" for p in entry_points), family.parameters)

    g = doc["generic"]
    if g["point"] != tdoc["generic"]["point"] or g["period"] != tdoc["generic"]["period"]:
        problems.append("the generic point or period is not the transposed family's")
    problems += point_problems(g, point_of(g["point"]), "generic")
    generic_key = g["max_varpi"] if varpi is None else g["verdict"]
    if generic_key != mapped(tdoc["generic"]):
        problems.append(f"the generic answer {generic_key} is not the transposed family's "
                        f"({mapped(tdoc['generic'])})")
    if mode == "reachability" and not g["certificate"]["invertible"]:
        problems.append("reachability of a family needs det A not identically zero (A is singular at the "
                        "generic point)")
    names = list(family.parameter_names)
    if len(names) == 1:
        name = names[0]
        roots = {r.value_text(name) for r in _singular_roots(family, degree)}
        listed_singular = {}
        for s in doc["singular_values"]:
            listed_singular[s["value"]] = s["max_varpi"] if varpi is None else s["verdict"]
            problems += point_problems(s, point_of([s]), f"{name} = {s['value']}")
        if set(listed_singular) != roots:
            problems.append(f"singular_values are not the roots of the lowest coefficient of "
                            f"det(lambda I - A) of degree <= {degree} in the box: expected "
                            f"{sorted(roots) or 'none'}")
        expected = {p["value"]: mapped(p) for p in tdoc["exceptional_points"] if p["value"] not in roots}
        expected.update({v: key for v, key in listed_singular.items() if key != generic_key})
        listed = {}
        for p in doc["exceptional_points"]:
            listed[p["value"]] = p["max_varpi"] if varpi is None else p["verdict"]
            problems += point_problems(p, point_of([p]), f"{name} = {p['value']}")
        for v in sorted(set(expected) - set(listed)):
            problems.append(f"the document omits the exceptional value {name} = {v} ({expected[v]} there, "
                            f"generic {generic_key})")
        for v in sorted(set(listed) - set(expected)):
            problems.append(f"{name} = {v} is listed but its answer {listed[v]} is the generic one or it "
                            "is not a candidate")
        for v in sorted(set(listed) & set(expected)):
            if listed[v] != expected[v]:
                problems.append(f"{name} = {v}: answer {listed[v]}, expected {expected[v]}")
    elif doc["exceptional_points"] or doc["singular_values"]:
        problems.append("exceptional_points and singular_values must be empty with several parameters")
    if doc["exceptional_conditions"] != tdoc["exceptional_conditions"]:
        problems.append("exceptional_conditions differ from the transposed document's")
    if doc["complete"] != tdoc["complete"]:
        problems.append("complete differs from the transposed document's")
    complete = not problems and bool(tstatus.get("complete"))
    status.update(complete=complete, complete_reason=None if complete else
                  (tstatus.get("complete_reason") or "the document was rejected"))
    notes.append("the Lemma of the families page (controllability of (A, B) = reconstructability of "
                 "(B^T, A^T)) links the transposed family's answers to the actuation answers")
    return problems


# ----------------------------------------------------------------------------- threshold families

def _transposed_family(family):
    """``(B^T, A^T)`` with ``C^T`` as input, parsed from the transposed strings."""
    from verify.systems.parametric import parse_parametric_system

    params = {p.name: {k: v for k, v in (("min", p.min), ("max", p.max)) if v is not None}
              for p in family.parameters}
    params = {name: {k: str(v) for k, v in b.items()} for name, b in params.items()}
    return parse_parametric_system({"name": f"{family.name}_transposed", "parameters": params,
                                    "A": _transposed_strings(family.A), "C": _transposed_strings(family.B),
                                    "B": _transposed_strings(family.C)}, source="document")


def check_threshold_family_document(doc: dict, *, notes: list[str] | None = None,
                                    status: dict | None = None, check_max_varpi: bool = True) -> list[str]:
    """Problems with a ``dosbench decide FAMILY --nu-d-threshold --json`` document (kind
    ``nu_d_threshold_family``; empty list = every checked claim holds).

    Checked, without :mod:`verify.family` or :mod:`verify.worsttime`: the schema; the generic point
    is regular by certify's own tests (of the transposed family ``(B^T, A^T)`` in observability
    mode for an actuation mode) and its period is the generic one; every point document
    (``decide --nu-d-threshold``, of the dual ``(A^-T, B^T)`` in an actuation mode) passes
    :func:`verify.certify.duration.check_duration_document`, is the plant of the family there and
    carries the entry's threshold; listed values differ from the generic one, ``singular_values``
    are exactly where ``A`` is singular among them; with one parameter every root of degree
    ``<= degree`` of certify's own candidate polynomials is listed or has the generic threshold
    (:func:`verify.certify.duration.threshold_at`), and a few random points have it.

    >>> from verify.systems.files import load_system
    >>> from verify.family.threshold import nu_d_threshold_family, threshold_family_document
    >>> doc = threshold_family_document(nu_d_threshold_family(load_system("oscillator_k", allow_parameters=True), degree=1))
    >>> check_threshold_family_document(doc)
    []
    >>> del doc["exceptional_points"][1]
    >>> check_threshold_family_document(doc)
    ['the document omits the exceptional value k = 0 (nu_d* = 1/2 there, generic nu_d* = 1; cause: eigenvalue ratio of order 2)']
    """
    from fractions import Fraction

    from verify.certify.duration import check_duration_document, threshold_at
    from verify.exact.matrices import exact_matrix
    from verify.exact.numbers import format_rational, parse_rational
    from verify.schemas import validate
    from verify.symbolic.points import parse_point

    validate(doc, "decide-family-threshold")
    notes = [] if notes is None else notes
    status = {} if status is None else status
    status.update(complete=False, complete_reason="not checked", complete_budget=False)
    problems: list[str] = []
    family = family_from_document(doc)
    names = list(family.parameter_names)
    one = len(names) == 1
    mode, degree = doc["mode"], doc["degree"]
    actuation = mode in ("reachability", "controllability")
    if actuation and family.B is None:
        problems.append(f"mode {mode} needs B")
        return problems
    cond_family, cond_mode = (_transposed_family(family), "observability") if actuation else (family, mode)
    cert_mode = "observability" if actuation else mode
    if doc["n"] != family.n or doc["outputs"] != family.outputs:
        problems.append("n or outputs do not match A and C")

    def plant(point: dict):
        system = family.at(point)
        if not actuation:
            return system.A, system.C
        if system.A.det() == 0:
            return None
        return system.A.inv().transpose(), system.B.transpose()

    def shown(value: Fraction, included: bool) -> str:
        return format_rational(value) + (" (included)" if included else "")

    def answer(point: dict) -> str:
        pair = plant(point)
        return "singular" if pair is None else shown(*threshold_at(pair[0], pair[1], cert_mode))

    def key(entry: dict) -> str:
        return shown(parse_rational(entry["nu_d_threshold"], "nu_d_threshold"), entry["threshold_included"])

    def entry_problems(entry: dict, point: dict, where: str) -> list[str]:
        cert = entry["certificate"]
        out = [f"{where}: {m}" for m in check_duration_document(cert)]
        pair = plant(point)
        if pair is None:
            return out + [f"{where}: A is singular there: no {mode} threshold"]
        try:
            if exact_matrix(cert["A"]) != pair[0] or exact_matrix(cert["C"]) != pair[1]:
                out.append(f"{where}: the certificate is not the plant of the family there"
                           + (" (the dual (A^-T, B^T))" if actuation else ""))
        except ValueError:
            out.append(f"{where}: the certificate's matrices do not parse")
        if cert["mode"] != cert_mode:
            out.append(f"{where}: the certificate is in mode {cert['mode']}, not {cert_mode}")
        if (cert["nu_d_threshold"], cert["threshold_included"]) != (entry["nu_d_threshold"],
                                                                     entry["threshold_included"]):
            out.append(f"{where}: nu_d_threshold/threshold_included differ from the certificate's")
        return out

    g = doc["generic"]
    gpoint = parse_point(",".join(f"{p['name']}={p['value']}" for p in g["point"]), family.parameters,
                         where="generic point")
    if any(not v.is_rational for v in gpoint.values()):
        problems.append("the generic point must be rational")
        return problems
    pt = [gpoint[n].rational for n in names]
    problems += entry_problems(g, gpoint, "generic")
    if problems:
        return problems
    regular = _regular_generic(cond_family, cond_mode, pt, g["period"], problems)
    if regular is None:
        return problems
    checker, z, period, generic_orders, mats = regular
    generic_key = key(g)
    listed: dict[str, dict] = {}
    for p in doc["exceptional_points"]:
        where = f"{p['name']} = {p['value']}"
        value = parse_point(f"{p['name']}={p['value']}", family.parameters, where=where)[names[0]]
        if value.degree > degree or p["degree"] != value.degree:
            problems.append(f"{where}: degree {p['degree']} (the value has {value.degree}; at most {degree})")
        problems += entry_problems(p, {names[0]: value}, where)
        if key(p) == generic_key:
            problems.append(f"{where}: its nu_d* is the generic one: not exceptional")
        listed[value.value_text(names[0])] = p
    for p in doc["singular_values"]:
        where = f"{p['name']} = {p['value']}"
        value = parse_point(f"{p['name']}={p['value']}", family.parameters, where=where)[names[0]]
        if not actuation or plant({names[0]: value}) is not None:
            problems.append(f"{where} is listed as singular but A is invertible there (or the mode "
                            "has no singular values)")
        listed[value.value_text(names[0])] = p
    if one and doc["complete"]:
        before = len(problems)
        _completeness({**doc, "mode": cond_mode}, cond_family, checker, z, period, generic_orders, mats,
                      listed, generic_key, problems, pt, answer=answer, mode=cond_mode, what="nu_d*")
        if len(problems) == before:
            status.update(complete=True, complete_reason=None)
    elif one:
        status.update(complete=False, complete_reason="the document does not claim completeness")
    else:
        if doc["complete"]:
            problems.append("complete = true, but with several parameters the exceptional points are not "
                            "enumerated")
        status.update(complete=False, complete_reason="several parameters: the exceptional conditions "
                                                      "of a threshold family are not re-checked")
        notes.append("exceptional_conditions are informational (not checked)")
    _random_points(doc, family, checker, z, generic_orders, mats, listed, generic_key, problems, notes,
                   answer=answer)
    if actuation:
        notes.append("the thresholds of the actuation mode are those of the dual (A^-T, B^T) under the same "
                     "loss patterns; the candidates are the transposed family's")
    return problems


# ----------------------------------------------------------------------------- detectability, stabilizability

_ASYMPTOTIC_WORDS = {"detectability": ("detectable", "not_detectable"),
          "stabilizability": ("stabilizable", "not_stabilizable")}


def _piece_text(piece: dict, name: str) -> str:
    lo, hi = piece["lo"], piece["hi"]
    if piece["kind"] == "point":
        return f"{name} = {lo['value'] if lo else '?'}"
    left = f"{lo['value']} < " if lo else ""
    right = f" < {hi['value']}" if hi else ""
    return f"{left}{name}{right}"


def check_asymptotic_family_document(doc: dict, *, notes: list[str] | None = None,
                                     check_max_varpi: bool = True) -> list[str]:
    """Problems with a ``dosbench decide FAMILY --mode detectability|stabilizability --json``
    document (kind ``asymptotic_family``; empty list = every checked claim holds).

    Checked: the schema; the pieces are ascending, cover the box and meet end to end (two
    intervals only at a listed pole of the family); each sample lies in its piece; each
    certificate passes :func:`verify.certify.actuation.check_actuation_document`, is the
    family's plant (or rational realization) at the sample, answers the document's question
    and carries the piece's answer (at an irrational point: a realization that holds); a point
    decided by closedness (no certificate) fails next to a failing interval, one that holds
    with no certificate has ``A`` Schur stable there (recomputed in ``Q(α)``); ``undecided`` and
    ``holds``; the poles, recomputed.  The boundary: a set ``Z'`` containing the boundary
    values of the partition theorem (families page) is recomputed (:func:`recomputed_boundary`);
    each value of it is a point piece or a pole, or the answer on both sides of it and at it,
    decided here (:func:`verify.certify.actuation.actuation_holds`), is the piece's, so that
    the verdict is constant on each interval; an answer that cannot be decided there raises
    BudgetExhausted (not checked: the claim may be false there).  Not
    covered, said in ``notes``: the theorem's caveat on values of degree ``> degree``.

    >>> from verify.systems.parametric import ParametricSystem
    >>> from verify.family.asymptotic import asymptotic_family_document, decide_asymptotic_family
    >>> fam = ParametricSystem("scalar", ("p",), [["p"]], [["0"]])
    >>> doc = asymptotic_family_document(decide_asymptotic_family(fam, 1, "detectability"))
    >>> notes = []
    >>> check_asymptotic_family_document(doc, notes=notes), len(notes)
    ([], 1)
    >>> doc["pieces"][2]["verdict"] = "not_detectable"
    >>> check_asymptotic_family_document(doc)[0]
    'piece 3 (-1 < p < 0): verdict/max_varpi differ from its certificate'
    >>> doc = asymptotic_family_document(decide_asymptotic_family(fam, 1, "detectability"))
    >>> [_piece_text(p, "p") for p in doc["pieces"][4:]]
    ['0 < p < 1', 'p = 1', '1 < p']
    >>> doc["pieces"][4:] = [{**doc["pieces"][4], "hi": None}]     # p = 1 dropped, one interval
    >>> check_asymptotic_family_document(doc)
    ['the document omits the boundary value p = 1, where the verdict under varpi = 1 changes: detectable just below, not_detectable at it, not_detectable just above (piece 5 (0 < p) claims detectable; cause: the unit circle)']
    """
    from verify.certify.actuation import check_actuation_document
    from verify.exact.matrices import exact_matrix
    from verify.schemas import validate
    from verify.symbolic.points import parse_point

    validate(doc, "decide-family-asymptotic")
    notes = [] if notes is None else notes
    problems: list[str] = []
    family = family_from_document(doc)
    if len(family.parameters) != 1:
        raise InputError("an asymptotic_family document has exactly one parameter")
    param = family.parameters[0]
    name = param.name
    mode, varpi = doc["mode"], doc["varpi"]
    good, bad = _ASYMPTOTIC_WORDS[mode]
    if mode == "stabilizability" and family.B is None:
        problems.append("stabilizability needs B")
        return problems
    if doc["n"] != family.n:
        problems.append("n does not match A")

    parsed: dict = {}

    def value(entry: dict | None):
        # a boundary value is written up to five times (the ends of its neighbours, its own
        # point piece's ends and sample) and parsing an algebraic one (factoring, Sturm
        # counts) is the costly part: each text is parsed once
        if entry is None:
            return None
        text = entry["value"]
        if text not in parsed:
            parsed[text] = parse_point(f"{name}={text}", (param,))[name]
        return parsed[text]

    pieces = doc["pieces"]
    poles = [value(p) for p in doc["poles"]]
    pole_values = _poles_in_box(family)                    # recomputed: every real root, any degree
    for v in poles:
        if not any(v.compare(q) == 0 for q in pole_values):
            problems.append(f"{name} = {v} is listed as a pole but the family is defined there")
    for q in pole_values:
        if not any(q.compare(v) == 0 for v in poles):
            problems.append(f"the family has a pole at {name} = {q}, which the document does not list")
    # shape: ascending, covering, meeting end to end
    first, last = pieces[0], pieces[-1]
    lo0, hi1 = value(first["lo"]), value(last["hi"])
    if (param.min is None) != (first["kind"] == "interval" and lo0 is None) or \
            (param.min is not None and (first["kind"] != "point" or lo0.compare(param.min) != 0)):
        problems.append("the first piece does not start at the lower end of the box")
    if (param.max is None) != (last["kind"] == "interval" and hi1 is None) or \
            (param.max is not None and (last["kind"] != "point" or hi1.compare(param.max) != 0)):
        problems.append("the last piece does not end at the upper end of the box")
    for i, (p, q) in enumerate(zip(pieces, pieces[1:]), 1):
        a, b = value(p["hi"]), value(q["lo"])
        if a is None or b is None or not (a is b or a.compare(b) == 0):   # one text, one value
            problems.append(f"pieces {i} and {i + 1} do not meet end to end")
            continue
        if p["kind"] == "point" and q["kind"] == "point":
            problems.append(f"pieces {i} and {i + 1} are two points")
        if p["kind"] == "interval" and q["kind"] == "interval" and \
                not any(a.compare(v) == 0 for v in poles):
            problems.append(f"pieces {i} and {i + 1} meet at {name} = {a}, which is neither a piece nor a pole")
    undecided = 0
    for i, p in enumerate(pieces, 1):
        where = f"piece {i} ({_piece_text(p, name)})"
        lo, hi, s = value(p["lo"]), value(p["hi"]), value(p["sample"])
        if p["kind"] == "point":
            if lo is None or hi is None or not (lo is hi or lo.compare(hi) == 0) or \
                    not (s is lo or s.compare(lo) == 0):
                problems.append(f"{where}: a point whose ends or sample differ")
                continue
        elif (lo is not None and s.compare(lo) <= 0) or (hi is not None and s.compare(hi) >= 0) \
                or not s.is_rational:
            problems.append(f"{where}: the sample is not a rational inside the interval")
            continue
        if p["verdict"] is None:
            undecided += 1
            if p["certificate"] is not None:
                problems.append(f"{where}: no verdict but a certificate")
            continue
        cert = p["certificate"]
        if cert is None and p["kind"] == "point" and p["verdict"] == good:     # A(alpha) Schur stable
            if p["max_varpi"] != "unbounded" or not _schur_at_point(family, lo):
                problems.append(f"{where}: holds without a certificate, but A is not Schur stable there")
            continue
        if cert is None:                          # closedness: a point next to a failing interval
            near = [pieces[j] for j in (i - 2, i) if 0 <= j < len(pieces) and pieces[j]["kind"] == "interval"]
            ok = p["kind"] == "point" and p["verdict"] == bad and any(
                q["verdict"] == bad and (varpi is not None or q["max_varpi"] == p["max_varpi"]) for q in near)
            if not ok:
                problems.append(f"{where}: a verdict without a certificate that is not a failure next to a "
                                "failing interval")
            elif varpi is None:
                notes.append(f"{where}: max_varpi = {p['max_varpi']} by closedness; its lower bound (the "
                             "rational realization) is not re-checked")
            continue
        problems += [f"{where}: {m}" for m in check_actuation_document(cert, check_max_varpi=check_max_varpi)]
        system = family.at({name: s})
        M = system.C if mode == "detectability" else system.B
        key = "C" if mode == "detectability" else "B"
        if exact_matrix(cert["A"]) != system.A or exact_matrix(cert[key]) != M:
            problems.append(f"{where}: the certificate is not the family's plant at the sample")
        if cert["mode"] != mode or (varpi is not None and cert["varpi"] != varpi):
            problems.append(f"{where}: the certificate answers another question (mode or varpi)")
        if s.is_rational:
            if (p["verdict"], p["max_varpi"]) != (cert["verdict"], cert["max_varpi"]):
                problems.append(f"{where}: verdict/max_varpi differ from its certificate")
        elif not ((varpi is not None and cert["verdict"] == good == p["verdict"])
                  or cert["max_varpi"] == "unbounded" == p["max_varpi"]):
            problems.append(f"{where}: at an irrational point only a rational realization that holds "
                            "decides the piece")
    if doc["undecided"] != undecided:
        problems.append(f"undecided is {doc['undecided']}, the pieces have {undecided} without a verdict")
    fails = any(p["verdict"] is not None and (p["verdict"] == bad if varpi is not None else p["max_varpi"] == -1)
                for p in pieces)
    if doc["holds"] != (not fails and undecided == 0):
        problems.append("holds does not match the pieces")
    if problems:
        notes.append("the boundary values were not recomputed (the document is already rejected)")
        return problems
    ranges = [(value(p["lo"]), value(p["hi"]), value(p["sample"])) for p in pieces]
    _boundary_problems(family, mode, varpi, doc["degree"], pieces, ranges, problems, notes)
    notes.append(f"values of degree > {doc['degree']} where an eigenvalue ratio is a root of unity of an "
                 "order not searched are not covered (the caveat of the partition theorem)")
    return problems


# ----------------------------------------------------------------------------- the boundary, recomputed

#: Irrational boundary values of larger degree that the document does not list are not decided
#: through their rational realization (only by Schur stability or closedness).
MAX_REALIZED_DEGREE = 8


def _poles_in_box(family) -> list:
    """The real values in the box (any degree) where a denominator of the family vanishes."""
    from verify.exact.algebraic import real_roots

    param = family.parameters[0]
    out: list = []
    for f in family.denominators():
        u = _univariate_q(f)
        if u.degree() < 1:
            continue
        for g, _e in u.factor()[1]:
            for a in real_roots(g):
                if param.contains(a) and not any(a.compare(b) == 0 for b in out):
                    out.append(a)
    return out


def _generic_reconstructability(pair) -> tuple:
    """``(checker, z, generic_orders, mats)`` of the pair in reconstructability mode over
    ``Q(p)``, by certify's own tests (as for claim (2)): ``z`` on a grid, the generic orders
    those of a point with ``z`` zero eigenvalues whose ``Q_m`` vanish identically, the chain
    matrices of that period with their ranks over ``Q(p)``."""
    from verify.exact.periods import ratio_orders

    checker = Checker(pair, "reconstructability")
    z = checker.zero_multiplicity()
    zero_order: dict[int, bool] = {}
    for x in range(64):
        checkpoint({"stage": "certify: a regular point"})
        A0, _C0 = checker.ev.at([x])
        if next(j for j, c in enumerate(charpoly_coeffs(A0)) if c != 0) != z:
            continue
        orders = set()
        for m in ratio_orders(A0):
            if m not in zero_order:
                zero_order[m] = checker.identically_zero_order(m, z)
            if zero_order[m]:
                orders.add(m)
        period = 1
        for m in orders:
            period = period * m // math.gcd(period, m)
        try:
            mats = checker.matrices(z, period, [x])
        except Irregular:
            continue
        except TooLarge as exc:
            raise BudgetExhausted(f"not checked: {exc}", {"stage": "certify: boundary values"}) from None
        for M in mats:
            M.rank = checker.generic_rank(M)
        return checker, z, orders, mats
    raise BudgetExhausted("not checked: no integer point in 0..63 has the generic zero multiplicity "  # pragma: no cover
                          "and a basis of Im A^n", {"stage": "certify: boundary values"})


def recomputed_boundary(family, mode: str, degree: int, problems: list[str] | None = None) -> dict:
    """A finite set ``Z'`` of values of the box containing the boundary set ``Z`` of the
    partition theorem (families page), recomputed without :mod:`verify.family`:
    ``value text -> (value, causes)``, poles included.

    (a) The real roots, of any degree, of certify's candidate polynomials of the relevant pair
    (``(C, A)`` for detectability, ``(B^T, A^T)`` for stabilizability) in reconstructability
    mode (:func:`verify.certify.family_forms.candidate_polynomials`, the ratio orders bounded
    by ``degree`` times :func:`verify.certify.family_forms.ratio_factor_degree`, the rank
    conditions as gcds of two random compressions; ``c_z`` among them, which is (c)); (b) those of
    :func:`verify.certify.family_forms.circle_polynomials` (evaluation and interpolation in
    ``p``); (c) the poles and the ends of the box.

    >>> from verify.systems.parametric import ParametricSystem
    >>> fam = ParametricSystem("scalar", ("p",), [["p"]], [["0"]])
    >>> sorted(recomputed_boundary(fam, "detectability", 1))
    ['-1', '0', '1']
    """
    problems = [] if problems is None else problems
    pair = family if mode == "detectability" else _transposed_family(family)
    checker, z, orders, mats = _generic_reconstructability(pair)
    bound = degree * ratio_factor_degree(checker, z)
    polys = candidate_polynomials(checker, z, orders, mats, degree, problems, compressions=2,
                                  order_bound=bound)
    polys += circle_polynomials(family)
    name = family.parameter_names[0]
    out = candidate_roots(polys, family.parameters[0], name)
    for v in _poles_in_box(family):
        out.setdefault(v.value_text(name), (v, []))[1].append("pole")
    for end in (family.parameters[0].min, family.parameters[0].max):
        if end is not None:
            v = RealAlgebraic.from_rational(end)
            out.setdefault(v.value_text(name), (v, []))[1].append("end of the box")
    return out


def _simplest_between(x: Fraction, y: Fraction | None) -> Fraction:
    """The rational of least denominator strictly between ``x < y`` (``y`` None: infinity)."""
    if x < 0 and (y is None or y > 0):
        return Fraction(0)
    if y is not None and y <= 0:
        return -_simplest_between(-y, -x)
    n = math.floor(x)
    if y is None or n + 1 < y:
        return Fraction(n + 1)
    # n <= x < y <= n + 1: n + 1 / (the simplest rational in (1/(y - n), 1/(x - n)))
    inner = _simplest_between(1 / (y - n), None if x == n else 1 / (x - n))
    return n + 1 / inner


def _rational_between(a, b) -> Fraction:
    """A simple rational strictly between two real algebraic numbers (None: unbounded)."""
    if a is None and b is None:
        return Fraction(0)
    if a is None:
        return Fraction(math.floor(b.lo) - 1)
    if b is None:
        return Fraction(math.ceil(a.hi) + 1)
    width = Fraction(1)
    while True:
        a2, b2 = a.refined(width), b.refined(width)
        if a2.hi < b2.lo:
            return _simplest_between(a2.hi, b2.lo)
        width /= 2


def _asymptotic_answer(A, M, mode: str, varpi: int | None):
    """The verdict under ``varpi`` (or ``max_varpi``) at a rational plant, by
    :func:`verify.certify.actuation.actuation_holds` (None: its period is too large to check)."""
    from verify.certify.actuation import actuation_holds
    from verify.exact.periods import eigenvalue_ratio_period

    good, bad = _ASYMPTOTIC_WORDS[mode]
    cache: dict = {}

    def holds(v: int):
        if v not in cache:
            cache[v] = actuation_holds(A, M, v, mode)
        return cache[v]

    if varpi is not None:
        h = holds(varpi)
        return None if h is None else (good if h else bad)
    top = max(eigenvalue_ratio_period(A) - 1, 2 * A.nrows() + 2, 1)
    if holds(top):
        return "unbounded"
    if holds(top) is None or holds(0) is None:
        return None
    if not holds(0):
        return -1
    lo, hi = 0, top
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if holds(mid):
            lo = mid
        else:
            hi = mid
    return lo


def _answer_at(family, mode: str, varpi: int | None, v, left, right):
    """The answer at a boundary value ``v`` between two sub-intervals with answers ``left`` and
    ``right`` (None: not decided): exact at a rational ``v``; at an irrational one the document's
    own rules: ``A(v)`` Schur stable, or the rational realization holds, or failure next to a
    failing side (closed, Lemma 2), or for ``max_varpi`` the realization's lower bound equal to
    the smaller side's value."""
    name = family.parameter_names[0]
    good, bad = _ASYMPTOTIC_WORDS[mode]

    def plant(point):
        system = family.at({name: point})
        return system.A, (system.C if mode == "detectability" else system.B)

    if v.is_rational:
        return _asymptotic_answer(*plant(v), mode, varpi)
    if _schur_at_point(family, v):
        return good if varpi is not None else "unbounded"
    if varpi is not None and bad in (left, right):
        return bad
    if varpi is None and -1 in (left, right):
        return -1
    if v.degree > MAX_REALIZED_DEGREE:
        return None
    r = _asymptotic_answer(*plant(v), mode, varpi)      # the realization: all conjugates
    if r in (good, "unbounded"):
        return r
    if varpi is not None or r is None:
        return None
    finite = [x for x in (left, right) if x is not None and x != "unbounded"]
    return r if finite and r == min(finite) else None   # a lower bound met by closedness


def _boundary_problems(family, mode: str, varpi: int | None, degree: int, pieces: list, ranges: list,
                       problems: list[str], notes: list[str]) -> None:
    """Every recomputed boundary value (:func:`recomputed_boundary`) is a point piece or a pole;
    one inside an interval piece is a problem when the answer at it or on either side of it
    differs from the piece's; when none differs but one cannot be decided, BudgetExhausted (not
    checked).  ``ranges``: the parsed ``(lo, hi, sample)`` of each piece."""
    name = family.parameter_names[0]
    what = "max_varpi" if varpi is None else f"the verdict under varpi = {varpi}"
    values = recomputed_boundary(family, mode, degree, problems)

    def position(j: int, v) -> int:              # piece j below v (-1), containing it (0), above (1)
        lo, hi, _s = ranges[j]
        if pieces[j]["kind"] == "point":
            return lo.compare(v)
        if hi is not None and hi.compare(v) <= 0:
            return -1
        return 1 if lo is not None and lo.compare(v) >= 0 else 0

    inside: dict[int, list] = {}
    undecided: list[str] = []
    points = {ranges[j][0].value_text(name) for j, p in enumerate(pieces) if p["kind"] == "point"}
    ordered = sorted((entry for text, entry in values.items() if text not in points),
                     key=functools.cmp_to_key(lambda a, b: a[0].compare(b[0])))  # a listed text: that point
    j = 0
    for v, causes in ordered:                    # one pass: both lists ascend
        while j < len(pieces) and position(j, v) < 0:
            j += 1
        contained = j < len(pieces) and position(j, v) == 0
        if "pole" in causes:
            if contained:
                problems.append(f"the family has a pole at {name} = {v.value_text(name)}, inside piece "
                                f"{j + 1} ({_piece_text(pieces[j], name)})")
        elif not contained:                      # pragma: no cover (the shape was checked)
            problems.append(f"the boundary value {name} = {v.value_text(name)} lies in no piece")
        elif pieces[j]["kind"] == "interval":
            inside.setdefault(j, []).append((v, causes))
    for i, found in sorted(inside.items()):
        piece = pieces[i]
        where = f"piece {i + 1} ({_piece_text(piece, name)})"
        claim = piece["max_varpi"] if varpi is None else piece["verdict"]
        if piece["verdict"] is None:                   # pragma: no cover (intervals are decided)
            notes.append(f"{where} has no verdict: the boundary values inside it are not checked")
            continue
        lo, hi, sample = ranges[i]
        ends = [lo] + [v for v, _ in found] + [hi]
        sides = []
        for a, b in zip(ends, ends[1:]):
            checkpoint({"stage": "certify: boundary values"})
            if (a is None or a.compare(sample) < 0) and (b is None or sample.compare(b) < 0):
                sides.append(claim)                    # the checked certificate at the sample
                continue
            q = _rational_between(a, b)
            system = family.at({name: RealAlgebraic.from_rational(q)})
            sides.append(_asymptotic_answer(system.A, system.C if mode == "detectability" else system.B,
                                            mode, varpi))
        for j, (v, causes) in enumerate(found):
            left, right = sides[j], sides[j + 1]
            at = _answer_at(family, mode, varpi, v, left, right)
            shown = v.value_text(name) if v.is_rational else f"{v.decimal(6)} ({v.value_text(name)})"
            answers = (left, at, right)
            if any(x is not None and x != claim for x in answers):
                said = ["not decided" if x is None else str(x) for x in answers]
                problems.append(f"the document omits the boundary value {name} = {shown}, where {what} "
                                f"changes: {said[0]} just below, {said[1]} at it, {said[2]} just above ({where} "
                                f"claims {claim}; cause: {' or '.join(causes)})")
            elif None in answers:
                undecided.append(f"the boundary value {name} = {shown} inside {where} is not listed and "
                                 f"{what} there (or next to it) could not be decided")
    if undecided and not problems:
        # the piece's claim is not verified there (it may be false): not checked, never exit 0
        raise BudgetExhausted("not checked: " + "; ".join(undecided), {"stage": "certify: boundary values"})


def _schur_at_point(family, alpha) -> bool:
    """``A(α)`` Schur stable, recomputed: the entries as elements of ``Q(α)``, the characteristic
    polynomial by Faddeev-LeVerrier there, the recursion of
    :func:`verify.exact.schur.is_schur_stable_at`."""
    import flint

    from verify.exact.algebraic import inverse_mod
    from verify.exact.schur import is_schur_stable_at

    mu = flint.fmpq_poly(alpha.minimal_polynomial)

    def value(f) -> flint.fmpq_poly:
        coeffs: dict[int, Any] = {}
        for monom, c in f.to_dict().items():
            coeffs[int(monom[0]) if monom else 0] = c
        top = max(coeffs, default=0)
        return flint.fmpq_poly([coeffs.get(i, 0) for i in range(top + 1)]) % mu

    A = family.A
    n = A.nrows()
    M = [[(value(e.numerator) * inverse_mod(value(e.denominator), mu)) % mu
          for e in A.entries[i * n:(i + 1) * n]] for i in range(n)]

    def mul(X, Y):
        return [[sum((X[i][k] * Y[k][j] for k in range(n)), flint.fmpq_poly([])) % mu for j in range(n)]
                for i in range(n)]

    coeffs = [flint.fmpq_poly([1])]              # c_n = 1, then c_{n-1}, ..., c_0
    Mk = [[flint.fmpq_poly([0])] * n for _ in range(n)]
    for k in range(1, n + 1):                    # Faddeev-LeVerrier: M_k = A M_{k-1} + c_{n-k+1} I
        Mk = [[Mk[i][j] + (coeffs[-1] if i == j else 0) for j in range(n)] for i in range(n)]
        AM = mul(M, Mk)
        trace = sum((AM[i][i] for i in range(n)), flint.fmpq_poly([]))
        coeffs.append((-trace / k) % mu)
        Mk = AM
    return is_schur_stable_at(coeffs[::-1], alpha)
