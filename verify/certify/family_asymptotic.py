"""Checking a ``dosbench decide FAMILY --mode detectability|stabilizability --json`` document
(kind ``asymptotic_family``): the partition's shape and every piece's verdict at its sample.

What is checked: the schema; the pieces are ascending, cover the box, and meet end to end
(two intervals meet only at a listed pole, which must be a pole of the family); each sample
lies in its piece; each certificate is re-checked by
:func:`verify.certify.actuation.check_actuation_document`, is the family's plant (or rational
realization) at the sample, answers the document's question, and carries the piece's answer
(at an irrational point: a realization that holds); a point decided by closedness (no
certificate) fails and is next to a failing interval; ``undecided`` and ``holds``.  What is
**not** checked, and said in ``notes``: that the boundary values are all of them, so that the
verdict is constant on each interval (the partition theorem of the families page) -- only the
verdict at each sample is re-established.

Layer: ``verify.certify``; it imports nothing of the decision search or of the family
decisions.

Examples
--------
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

References
----------
``assump:consecutiveDOS``; the partition theorem of the families page.
"""

from __future__ import annotations

from typing import Any

from verify.runtime.errors import InputError

__all__ = ["check_asymptotic_family_document"]

_WORDS = {"detectability": ("detectable", "not_detectable"),
          "stabilizability": ("stabilizable", "not_stabilizable")}


def _text(piece: dict, name: str) -> str:
    lo, hi = piece["lo"], piece["hi"]
    if piece["kind"] == "point":
        return f"{name} = {lo['value'] if lo else '?'}"
    left = f"{lo['value']} < " if lo else ""
    right = f" < {hi['value']}" if hi else ""
    return f"{left}{name}{right}"


def check_asymptotic_family_document(doc: dict, *, notes: list[str] | None = None,
                                     check_max_varpi: bool = True) -> list[str]:
    """Problems with an ``asymptotic_family`` document (empty list = every checked claim holds).

    ``notes`` receives the claims that were not checked (the completeness of the boundary).
    """
    from verify.certify.actuation import check_actuation_document
    from verify.certify.family import family_from_document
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
    good, bad = _WORDS[mode]
    if mode == "stabilizability" and family.B is None:
        problems.append("stabilizability needs B")
        return problems
    if doc["n"] != family.n:
        problems.append("n does not match A")

    def value(entry: dict | None):
        if entry is None:
            return None
        return parse_point(f"{name}={entry['value']}", (param,))[name]

    pieces = doc["pieces"]
    poles = [value(p) for p in doc["poles"]]
    for v in poles:
        if v.is_rational and not any(f(v.rational) == 0 for f in _denominators(family)):
            problems.append(f"{name} = {v} is listed as a pole but the family is defined there")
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
        if a is None or b is None or a.compare(b) != 0:
            problems.append(f"pieces {i} and {i + 1} do not meet end to end")
            continue
        if p["kind"] == "point" and q["kind"] == "point":
            problems.append(f"pieces {i} and {i + 1} are two points")
        if p["kind"] == "interval" and q["kind"] == "interval" and \
                not any(a.compare(v) == 0 for v in poles):
            problems.append(f"pieces {i} and {i + 1} meet at {name} = {a}, which is neither a piece nor a pole")
    undecided = 0
    for i, p in enumerate(pieces, 1):
        where = f"piece {i} ({_text(p, name)})"
        lo, hi, s = value(p["lo"]), value(p["hi"]), value(p["sample"])
        if p["kind"] == "point":
            if lo is None or hi is None or lo.compare(hi) != 0 or s.compare(lo) != 0:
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
    notes.append("the boundary values are not recomputed: that the verdict is constant on each open "
                 "interval (the partition theorem) is not checked, only the verdict at each sample")
    return problems


def _denominators(family) -> list[Any]:
    import flint

    out = []
    for f in family.denominators():
        out.append(lambda x, f=f: f(flint.fmpq(x.numerator, x.denominator)))
    return out
