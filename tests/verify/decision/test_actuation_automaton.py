"""verify.actuation.detect_automaton (detectability under a finite DoS automaton) against the lasso brute
force, and its independent checker."""

from __future__ import annotations

import copy

import pytest
from hypothesis import assume, given, strategies as st

from oracles.actuation_brute import brute_automaton_lasso, lasso_hides_unstable
from oracles.plants import actuated_plants
from verify.actuation.detect_automaton import (automaton_detectability_document, detectability_automaton,
                                        krylov_closure)
from verify.actuation.decide import decide_actuation
from verify.certify.actuation import check_actuation_automaton_document
from verify.exact.subspaces import Subspace
from verify.runtime.errors import BudgetExhausted, InputError
from verify.worsttime.automaton import Automaton

VARPI1 = {"states": [0, 1], "start": 0, "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]}
#: Receive at time 0 only, then lose forever; or receive forever.
ONCE = {"states": ["a", "b", "c"], "start": "a",
        "transitions": [["a", 1, "b"], ["b", 0, "b"], ["a", 1, "c"], ["c", 1, "c"]]}


@st.composite
def automata(draw):
    k = draw(st.integers(1, 3))
    edges = draw(st.sets(st.tuples(st.integers(0, k - 1), st.integers(0, 1), st.integers(0, k - 1)),
                         min_size=1, max_size=6))
    data = {"states": list(range(k)), "start": 0, "transitions": [list(e) for e in sorted(edges)]}
    try:
        aut = Automaton.from_json(data)
    except InputError:
        assume(False)
    return data, aut


@given(actuated_plants(), automata())
def test_agrees_with_the_lasso_brute_force(plant, automaton):
    A, B = plant
    C = B.transpose()
    data, aut = automaton
    r = detectability_automaton(A, C, aut)
    found = brute_automaton_lasso(A, C, data, 2, 3)
    if r.holds:
        assert found is None, f"oracle found the lasso {found}"
    else:
        prefix, cycle = r.certificate
        assert lasso_hides_unstable(A, C, prefix, cycle)
        assert brute_automaton_lasso(A, C, data, len(prefix), len(cycle)) is not None


@given(actuated_plants(), st.integers(0, 2))
def test_the_bounded_runs_automaton_gives_the_varpi_verdict(plant, varpi):
    A, B = plant
    C = B.transpose()
    states = list(range(varpi + 1))
    trans = [[r, 1, 0] for r in states] + [[r, 0, r + 1] for r in states if r < varpi]
    aut = Automaton.from_json({"states": states, "start": 0, "transitions": trans})
    assert detectability_automaton(A, C, aut).holds == decide_actuation(A, C, varpi, "detectability").holds


def test_the_prefix_matters():
    # diag(2, 1/2), C = [1, 1]: observable, so receiving forever detects; receiving once and then
    # losing forever hides x0 = (1, -1), whose first component grows
    aut = Automaton.from_json(ONCE)
    r = detectability_automaton([[2, 0], [0, "1/2"]], [[1, 1]], aut)
    assert r.verdict == "not_detectable" and r.certificate == ("1", "0")
    r = detectability_automaton([[2, 0], [0, "1/2"]], [[1, 0]], aut)
    assert r.verdict == "detectable" and r.depth == 1


def test_krylov_closure_and_budget():
    A = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]
    import flint

    assert krylov_closure(flint.fmpq_mat(A), Subspace.span([[1, 1, 1]])).dim == 1
    with pytest.raises(BudgetExhausted):
        detectability_automaton([[2, 0], [0, 3]], [[1, 1]], Automaton.from_json(VARPI1), max_states=1)


# -- certify ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def documents():
    out = {}
    for name, (A, C, data) in {"fails": ([[0, 1], [-1, 0]], [[1, 0]], VARPI1),
                               "holds": ([[2, 0], [0, 3]], [[1, 1]], VARPI1),
                               "prefix": ([[2, 0], [0, "1/2"]], [[1, 1]], ONCE)}.items():
        aut = Automaton.from_json(data)
        out[name] = automaton_detectability_document(A, C, aut, detectability_automaton(A, C, aut))
    return out


def test_certify_accepts_genuine_documents(documents):
    for doc in documents.values():
        assert check_actuation_automaton_document(doc) == []


@pytest.mark.parametrize("which, change, message", [
    ("fails", {"verdict": "detectable", "certificate": None, "depth": 3}, "depth 3"),
    ("fails", {"certificate": {"prefix": "", "cycle": "00"}}, "not a run"),
    ("fails", {"certificate": {"prefix": "", "cycle": "1"}}, "decays"),
    ("holds", {"depth": 1}, "depth 1"),
    ("holds", {"verdict": "not_detectable", "depth": None, "certificate": {"prefix": "", "cycle": "1"}},
     "decays"),
    ("prefix", {"certificate": {"prefix": "", "cycle": "1"}}, "decays"),
    ("prefix", {"C": [["1", "0"]]}, "decays"),
    ("holds", {"period": 2}, "period"),
])
def test_certify_rejects_forged_documents(documents, which, change, message):
    doc = {**copy.deepcopy(documents[which]), **change}
    problems = check_actuation_automaton_document(doc)
    assert problems and any(message in p for p in problems), problems
