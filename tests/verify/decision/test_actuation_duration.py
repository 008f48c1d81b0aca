"""verify.actuation.duration (detectability and stabilizability under the duration bound) against
the periodic brute force, and its independent checker verify.certify.actuation."""

from __future__ import annotations

import copy
import re
from fractions import Fraction

import pytest
from hypothesis import assume, given, settings, strategies as st

from oracles.actuation_brute import brute_unstable_duration_cycle, duration_admissible_cycles
from oracles.plants import actuated_plants
from verify.actuation.decide import decide_actuation
from verify.actuation.duration import (actuation_duration_document, actuation_nu_d_threshold,
                                       decide_actuation_duration, least_excess_rotation)
from verify.certify.actuation import check_actuation_duration_document
from verify.dos.models import DosConstraints
from verify.exact.periods import eigenvalue_ratio_period
from verify.runtime.errors import DocumentError, InputError
from verify.systems.files import load_system

NUS = [Fraction(0), Fraction(1, 4), Fraction(1, 3), Fraction(1, 2), Fraction(2, 3), Fraction(3, 4),
       Fraction(1)]
MODES = ["detectability", "stabilizability"]


def _matrix(plant, mode):
    A, B = plant
    return A, (B.transpose() if mode == "detectability" else B)


@given(actuated_plants(), st.integers(0, 2), st.sampled_from(NUS), st.sampled_from(MODES))
def test_duration_verdict_agrees_with_the_periodic_brute_force(plant, Pi_d, nu_d, mode):
    A, M = _matrix(plant, mode)
    L = eigenvalue_ratio_period(A)
    assume(L <= 4)
    d = decide_actuation_duration(A, M, Pi_d, nu_d, mode)
    found = brute_unstable_duration_cycle(A, M, Pi_d, nu_d, mode, max(L, 4))
    if d.holds:
        assert found is None, f"oracle found the defeating cycle {found}"
    else:
        assert found is not None
        cycle = d.certificate.cycle
        assert cycle in set(duration_admissible_cycles(Pi_d, nu_d, len(cycle)))
        assert brute_unstable_duration_cycle(A, M, Pi_d, nu_d, mode, len(cycle)) is not None


@given(actuated_plants(), st.sampled_from(NUS[1:]), st.integers(0, 1),
       st.sampled_from([Fraction(1, 10), Fraction(1, 4), Fraction(1, 2)]), st.sampled_from(MODES))
def test_with_a_frequency_bound_decided_cases_agree_with_the_brute_force(plant, nu_d, Pi_f, nu_f, mode):
    A, M = _matrix(plant, mode)
    L = eigenvalue_ratio_period(A)
    assume(L <= 4)
    try:
        d = decide_actuation_duration(A, M, 0, nu_d, mode, frequency=(Pi_f, nu_f))
    except InputError as exc:
        assert "not decided exactly" in str(exc)
        assert not decide_actuation_duration(A, M, 0, nu_d, mode).holds
        return
    found = brute_unstable_duration_cycle(A, M, 0, nu_d, mode, max(L, 4), (Pi_f, nu_f))
    if d.holds:
        assert found is None, f"oracle found the defeating cycle {found}"
    else:
        cycle = d.certificate.cycle
        assert DosConstraints(duration=(0, nu_d), frequency=(Pi_f, nu_f)).admits(cycle * 4)
        assert brute_unstable_duration_cycle(A, M, 0, nu_d, mode, len(cycle), (Pi_f, nu_f))


@settings(max_examples=15)
@given(actuated_plants(), st.sampled_from(MODES))
def test_the_threshold_separates_and_does_not_depend_on_pi_d(plant, mode):
    A, M = _matrix(plant, mode)
    t = actuation_nu_d_threshold(A, M, mode)
    if t.value is None:
        assert decide_actuation_duration(A, M, 0, 1, mode).holds
        return
    assert t.value == 1 - Fraction(len(t.witness_residues), t.period)
    for Pi_d in (0, 3):
        assert not decide_actuation_duration(A, M, Pi_d, t.value, mode).holds
        if t.value > 0:
            below = t.value - Fraction(1, 10 * t.period)
            assert decide_actuation_duration(A, M, Pi_d, below, mode).holds


@settings(max_examples=15)
@given(actuated_plants(), st.sampled_from(MODES))
def test_varpi_and_duration_agree_where_they_must(plant, mode):
    # receiving at every L-th step (loss fraction 1 - 1/L) is admissible under varpi = L - 1
    A, M = _matrix(plant, mode)
    t = actuation_nu_d_threshold(A, M, mode)
    if t.value is None:
        assert decide_actuation(A, M, 3, mode).holds
    elif not decide_actuation(A, M, 0, mode).holds:
        assert t.value == 0          # fails without losses: any loss fraction defeats it


@given(st.text("01", min_size=1, max_size=8), st.sampled_from(NUS[1:]))
def test_the_rotation_is_admissible_for_pi_d_zero(cycle, nu_d):
    assume(Fraction(cycle.count("0"), len(cycle)) <= nu_d)
    rotated = least_excess_rotation(cycle, nu_d)
    assert sorted(rotated) == sorted(cycle)
    assert DosConstraints(duration=(0, nu_d)).admits(rotated * 3)


def test_examples_of_the_explanation_page():
    c4 = load_system("circulant4")
    t = actuation_nu_d_threshold(c4, mode="detectability")
    assert (str(t.value), t.witness_residues) == ("1/4", (0, 1, 2))
    d = decide_actuation_duration(c4.A, c4.B, 0, "1/2", "stabilizability")
    assert d.verdict == "not_stabilizable" and d.certificate.cycle == "1011"
    br = load_system("batch_reactor")
    assert str(actuation_nu_d_threshold(br.A, br.C, "detectability").value) == "1"


def test_bad_input_is_refused_with_one_clear_line():
    with pytest.raises(InputError, match="dual observability"):
        decide_actuation_duration([[2]], [[1]], 0, "1/2", "controllability")
    with pytest.raises(InputError, match="nu_d must lie in"):
        decide_actuation_duration([[2]], [[1]], 0, 2, "detectability")
    with pytest.raises(InputError, match="no rotation is admissible"):
        least_excess_rotation("00", Fraction(1, 2))


# -- certify ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def documents():
    c4 = load_system("circulant4")
    return {"fails": actuation_duration_document(c4.A, c4.B, "stabilizability", duration=(0, "1/2")),
            "holds": actuation_duration_document(c4.A, c4.C, "detectability", duration=(5, "1/5")),
            "threshold": actuation_duration_document(c4.A, c4.C, "detectability"),
            "stable": actuation_duration_document([["1/2", 1], [0, "-1/3"]], [[0, 0]], "detectability",
                                                  duration=(1, 1)),
            "both": actuation_duration_document(c4.A, c4.C, "detectability", duration=(0, "1/2"),
                                                frequency=(0, "1/2"))}


def test_certify_accepts_genuine_documents(documents):
    for doc in documents.values():
        assert check_actuation_duration_document(doc) == []
    assert documents["stable"]["nu_d_threshold"] is None and documents["stable"]["verdict"] == "detectable"


#: circulant4's A halved: the same period 4, Schur stable (no pattern defeats it).
HALF_P4 = [["0", "0", "0", "1/2"], ["1/2", "0", "0", "0"], ["0", "1/2", "0", "0"], ["0", "0", "1/2", "0"]]

FORGERIES = [
    ("fails", {"verdict": "stabilizable", "certificate": None}, "needs nu_d < nu"),
    ("fails", {"duration": ["0", "1/5"]}, "needs nu_d >= nu"),
    ("fails", {"certificate": {"kind": "unstable_cycle", "prefix": "", "cycle": "0111", "w": None}},
     "packets on"),
    ("fails", {"certificate": {"kind": "unstable_cycle", "prefix": "", "cycle": "1111", "w": None}},
     "every unreached mode is stable"),
    ("fails", {"A": HALF_P4}, "every unreached mode is stable"),
    ("holds", {"nu_d_threshold": "1/2", "witness_residues": [0, 2]}, "too large"),
    ("holds", {"verdict": "not_detectable"}, "needs a certificate"),
    ("threshold", {"A": HALF_P4}, "not unstable"),
    ("threshold", {"nu_d_threshold": None, "witness_residues": None}, "not Schur stable|it is not"),
    ("threshold", {"period": 2}, "eigenvalue-ratio period"),
    ("both", {"frequency": ["0", "1/10"]}, "DoS interval"),
    ("both", {"frequency": ["0", "1"]}, "out of range"),
    ("threshold", {"frequency": ["0", "1/10"]}, "no frequency bound"),
    ("stable", {"verdict": "not_detectable",
                "certificate": {"kind": "unstable_cycle", "prefix": "", "cycle": "0", "w": None}},
     "needs nu_d >= nu"),
]


@pytest.mark.parametrize("which, change, message", FORGERIES)
def test_certify_rejects_forged_documents(documents, which, change, message):
    doc = {**copy.deepcopy(documents[which]), **change}
    problems = check_actuation_duration_document(doc)
    assert problems and any(re.search(message, p) for p in problems), problems


def test_certify_refuses_a_document_of_the_wrong_shape(documents):
    doc = {**documents["fails"], "mode": "reachability"}
    with pytest.raises(DocumentError):
        check_actuation_duration_document(doc)
