"""Detectability and stabilizability under both bounds with nu_f = 0 and nu_d < 1 (finitely many
losses): decided for every nu_d, checked against every admissible prefix followed by receptions
forever (the lasso oracles), and by certify."""

from __future__ import annotations

import itertools
import json
from fractions import Fraction

import pytest
from hypothesis import given, strategies as st

from oracles.actuation_brute import lasso_hides_unstable
from oracles.stabilizability_brute import lasso_never_stabilizes
from oracles.plants import actuated_plants
from verify.actuation.duration import actuation_duration_document, decide_actuation_duration
from verify.certify.actuation import check_actuation_duration_document
from verify.dos.models import DosConstraints
from verify.runtime.errors import InputError


def _fails_somewhere(A, B, mode, duration, frequency, length):
    model = DosConstraints(duration=duration, frequency=frequency)
    M = B.transpose() if mode == "detectability" else B
    test = lasso_hides_unstable if mode == "detectability" else lasso_never_stabilizes
    for k in range(length + 1):
        for bits in itertools.product("01", repeat=k):
            prefix = "".join(bits)
            if model.admits(prefix + "1") and test(A, M, prefix, "1"):
                return prefix
    return None


@given(actuated_plants(), st.sampled_from(["detectability", "stabilizability"]),
       st.sampled_from([(0, "1/2"), (2, "3/4"), (1, "99/100")]), st.integers(0, 2))
def test_nu_f_zero_agrees_with_every_prefix_then_receptions(plant, mode, duration, Pi_f):
    A, B = plant
    M = B.transpose() if mode == "detectability" else B
    frequency = (Pi_f, 0)
    try:
        d = decide_actuation_duration(A, M, *duration, mode, frequency=frequency)
    except InputError as exc:           # only a period beyond the enumerated ones may refuse
        assert "period L" in str(exc)
        return
    found = _fails_somewhere(A, B, mode, duration, frequency, 4)
    assert (found is None) == d.holds, (d.verdict, found)
    doc = actuation_duration_document(A, M, mode, duration=duration, frequency=frequency)
    assert check_actuation_duration_document(doc) == []


def test_circulant4_is_stabilizable_with_no_new_bursts_and_certify_checks_it():
    from verify.systems.files import load_system

    s = load_system("circulant4")
    doc = actuation_duration_document(s.A, s.B, "stabilizability", duration=(0, "1/2"), frequency=(2, 0))
    assert doc["verdict"] == "stabilizable" and doc["nu_d_threshold"] == "1/4"
    assert check_actuation_duration_document(doc) == []
    forged = json.loads(json.dumps(doc))
    forged["frequency"] = ["2", "1/4"]
    assert any("needs nu_d < nu*" in p for p in check_actuation_duration_document(forged))
    forged = json.loads(json.dumps(doc))
    forged["duration"] = ["0", "1"]
    assert any("needs nu_d < nu*" in p for p in check_actuation_duration_document(forged))


def test_other_frequency_cases_stay_refused():
    # nu* = 1/2 (L = 2), nu_d = 3/4 >= nu*, nu_f = 1/8 > 0: no periodic pattern of period 2 with
    # a loss has burst density <= 1/8, so the case stays refused (one line)
    with pytest.raises(InputError, match="not decided"):
        decide_actuation_duration([[0, 2], [2, 0]], [[1, 0]], 0, "3/4", "detectability",
                                  frequency=(0, "1/8"))
    # nu_d = 1 admits one infinite burst: the finite-losses rule does not apply
    with pytest.raises(InputError, match="not decided"):
        decide_actuation_duration([[0, 2], [2, 0]], [[1, 0]], 0, 1, "detectability", frequency=(0, 0))
