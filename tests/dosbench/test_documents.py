"""The documents the commands print are the ones verify builds for a Python user
(:mod:`verify.worsttime.documents`): same keys, same values, only the ``seconds`` differ."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest

from dosbench.cli import main
from verify.systems.files import load_system
from verify.worsttime import documents
from verify.worsttime.automaton import automaton_worst_time, read_automaton
from verify.worsttime.duration import duration_worst_time, nu_d_threshold
from verify.exact.periods import eigenvalue_ratio_period

AUTOMATON = "docs/automata/varpi2.json"


def _printed(capsys, argv):
    rc = main(argv + ["--json"])
    return rc, json.loads(capsys.readouterr().out)


def _timeless(doc):
    if isinstance(doc, dict):
        return {k: _timeless(v) for k, v in doc.items() if k != "seconds"}
    return [_timeless(v) for v in doc] if isinstance(doc, list) else doc


def _same(built: dict, printed: dict) -> None:
    assert _timeless(json.loads(json.dumps(built))) == _timeless(printed)


@pytest.mark.parametrize("nu, rc", [("1/5", 0), ("1/3", 1)])
def test_decide_duration_document(capsys, nu, rc):
    s = load_system("circulant4")
    code, printed = _printed(capsys, ["decide", "circulant4", "--duration", f"2,{nu}"])
    duration = (Fraction(2), Fraction(nu))
    th = nu_d_threshold(s.A, s.C)
    r = duration_worst_time(s.A, s.C, *duration, threshold=th)
    assert code == rc
    _same(documents.duration_document(s, r, "observability", duration, 0.0, threshold=th), printed)


def test_decide_threshold_document(capsys):
    s = load_system("circulant4")
    code, printed = _printed(capsys, ["decide", "circulant4", "--nu-d-threshold"])
    doc = documents.threshold_document(s, nu_d_threshold(s.A, s.C), "observability", 0.0)
    assert code == 0 and printed["nu_d_threshold"] == "1/4"
    _same(doc, printed)


def test_decide_automaton_document(capsys):
    s = load_system("circulant4")
    code, printed = _printed(capsys, ["decide", "circulant4", "--automaton", AUTOMATON])
    aut = read_automaton(AUTOMATON)
    r = automaton_worst_time(s.A, s.C, aut, "observability")
    doc = documents.automaton_document(s, aut, r, "observability", eigenvalue_ratio_period(s.A), 0.0)
    assert code == (0 if r.resolved else 1)
    _same(doc, printed)


@pytest.mark.parametrize("extra", [[], ["--frequency", "1,1/10"]])
def test_worst_time_duration_document(capsys, extra):
    s = load_system("circulant4")
    code, printed = _printed(capsys, ["worst-time", "circulant4", "--duration", "2,1/5"] + extra)
    frequency = None if not extra else (Fraction(1), Fraction(1, 10))
    result, consecutive, exact = documents.duration_worst_time_query(
        s.A, s.C, (Fraction(2), Fraction(1, 5)), frequency)
    doc = documents.worst_time_document(s, result, dos_bounds=True, consecutive=consecutive,
                                        extra=exact)
    assert code == (0 if result.resolved else 1)
    _same(doc, printed)


@pytest.mark.parametrize("argv, kwargs", [
    (["circulant4"], {}),
    (["circulant4", "--duration", "2,1/10"], {"duration": (2, "1/10")}),
    (["batch_reactor", "--duration", "2,3/5"], {"duration": ("2", "3/5")}),
])
def test_structure_document_is_the_printed_one(capsys, argv, kwargs):
    import dosbench

    code, printed = _printed(capsys, ["structure"] + argv)
    built = dosbench.structure_document(load_system(argv[0]), **kwargs)
    _same(built, printed)
    assert code == (0 if built["assumption_diagonal"] else 1)
    assert built["actuation"] is not None and built["bounds"]["exact"] is not None


def test_structure_document_from_matrices_names_the_plant(capsys):
    import verify

    s = load_system("circulant4")
    code, printed = _printed(capsys, ["structure", "circulant4"])
    built = verify.structure_document(s.A, s.C, B=s.B, name="circulant4")
    _same(built, printed)
    assert verify.structure_document(s.A, s.C)["system"] == "plant"
