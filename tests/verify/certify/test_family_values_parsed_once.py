"""certify parses each value text of an asymptotic_family document once (a value written as
the ends of its neighbours and its own point piece is one object): the same value under
another isolating interval still meets, and a piece whose end or sample is another value is
still refused."""

from __future__ import annotations

import copy
import json
from fractions import Fraction

import pytest

from verify.certify.documents import check_document
from verify.family.asymptotic import asymptotic_family_document, decide_asymptotic_family
from verify.systems.files import load_system


@pytest.fixture(scope="module")
def doc() -> dict:
    fam = load_system("oscillator_k", allow_parameters=True)
    return json.loads(json.dumps(asymptotic_family_document(
        decide_asymptotic_family(fam, 1, "detectability", 1))))


def _algebraic_point(doc: dict) -> int:
    return next(i for i, p in enumerate(doc["pieces"])
                if p["kind"] == "point" and p["lo"]["value"].startswith("root:"))


def test_the_honest_document_certifies(doc):
    assert check_document(doc, notes=[]) == []


def test_one_value_under_two_isolating_intervals_still_meets(doc):
    i = _algebraic_point(doc)
    d = copy.deepcopy(doc)
    poly, lo, hi = d["pieces"][i]["lo"]["value"][len("root:"):].split(":")
    w = Fraction(hi) - Fraction(lo)
    d["pieces"][i - 1]["hi"]["value"] = f"root:{poly}:{Fraction(lo) - w / 1000}:{hi}"
    assert d["pieces"][i - 1]["hi"]["value"] != d["pieces"][i]["lo"]["value"]
    assert check_document(d, notes=[]) == []


def test_a_different_end_or_sample_is_refused(doc):
    i = _algebraic_point(doc)
    d = copy.deepcopy(doc)
    d["pieces"][i - 1]["hi"] = copy.deepcopy(d["pieces"][i - 1]["sample"])
    assert any(f"pieces {i} and {i + 1} do not meet end to end" in p for p in check_document(d))
    e = copy.deepcopy(doc)
    e["pieces"][i]["sample"] = copy.deepcopy(e["pieces"][i - 1]["sample"])
    assert any("a point whose ends or sample differ" in p for p in check_document(e))
