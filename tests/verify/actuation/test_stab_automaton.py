"""verify.actuation.stab_automaton (stabilizability under a finite DoS automaton, theorem 11)
against the lasso brute force, the bounded-runs verdict of theorem 4, and its checker."""

from __future__ import annotations

import copy

import flint
import pytest
from hypothesis import assume, given, strategies as st

from oracles.stabilizability_brute import brute_stabilizability_lasso, lasso_never_stabilizes
from oracles.plants import actuated_plants
from verify.actuation.decide import decide_actuation
from verify.actuation.stab_automaton import automaton_stabilizability_document, stabilizability_automaton
from verify.certify.actuation import check_stabilizability_automaton_document
from verify.exact.spectral import MixedSpectrum, classify_factor, spectral_subspaces
from verify.runtime.errors import BudgetExhausted, InputError
from verify.worsttime.automaton import Automaton

VARPI1 = {"states": [0, 1], "start": 0, "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]}
#: Receive at time 0 only, then lose forever; or receive forever.
ONCE = {"states": ["a", "b", "c"], "start": "a",
        "transitions": [["a", 1, "b"], ["b", 0, "b"], ["a", 1, "c"], ["c", 1, "c"]]}
#: Lose at time 0, then receive at even times only (odd times lost).
EVEN = {"states": ["s", "e", "o"], "start": "s",
        "transitions": [["s", 0, "e"], ["e", 1, "o"], ["o", 0, "e"]]}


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


def _decide(A, B, aut):
    try:
        return stabilizability_automaton(A, B, aut)
    except InputError:          # a mixed factor: refused, checked separately
        assume(False)


@given(actuated_plants(), automata())
def test_agrees_with_the_lasso_brute_force(plant, automaton):
    A, B = plant
    data, aut = automaton
    r = _decide(A, B, aut)
    found = brute_stabilizability_lasso(A, B, data, 2, 3)
    if r.holds:
        assert found is None, f"oracle found the lasso {found}"
    else:
        prefix, cycle = r.certificate
        assert lasso_never_stabilizes(A, B, prefix, cycle)
    doc = automaton_stabilizability_document(A, B, aut, r)
    assert check_stabilizability_automaton_document(doc) == []


@given(actuated_plants(), st.integers(0, 2))
def test_the_bounded_runs_automaton_gives_the_varpi_verdict(plant, varpi):
    A, B = plant
    states = list(range(varpi + 1))
    trans = [[r, 1, 0] for r in states] + [[r, 0, r + 1] for r in states if r < varpi]
    aut = Automaton.from_json({"states": states, "start": 0, "transitions": trans})
    assert _decide(A, B, aut).holds == decide_actuation(A, B, varpi, "stabilizability").holds


def test_the_prefix_and_the_tail_matter():
    # diag(2, 1/2), B = e1: one reception reaches the unstable part
    aut = Automaton.from_json(ONCE)
    r = stabilizability_automaton([[2, 0], [0, "1/2"]], [[1], [0]], aut)
    assert r.verdict == "stabilizable" and r.depth == 1
    # diag(2, 3), B = (1, 1): one reception is not enough, and 'a' -> 'b' loses forever
    r = stabilizability_automaton([[2, 0], [0, 3]], [[1], [1]], aut)
    assert r.verdict == "not_stabilizable" and r.certificate == ("1", "0")
    # J_2(1) ⊕ J_2(-1), B = (0, 1, 0, 1): receiving at even times only never reaches (the
    # lifted pair over two steps has a Jordan block of A^2 at 1), whatever the prefix
    A = [[1, 1, 0, 0], [0, 1, 0, 0], [0, 0, -1, 1], [0, 0, 0, -1]]
    r = stabilizability_automaton(A, [[0], [1], [0], [1]], Automaton.from_json(EVEN))
    assert r.verdict == "not_stabilizable"
    assert lasso_never_stabilizes(A, [[0], [1], [0], [1]], *r.certificate)


def test_salem_factors_are_refused_and_the_classes():
    # roots (3 ± √5)/2: decided by the algebraic route (tests in test_stab_automaton_mixed.py)
    assert stabilizability_automaton([[3, -1], [1, 0]], [[1], [0]], Automaton.from_json(VARPI1)).holds
    with pytest.raises(MixedSpectrum):
        spectral_subspaces(flint.fmpq_mat([[0, 0, 0, -1], [1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]]))
    # z^4 - z^3 - z^2 - z + 1 (a Salem polynomial: two roots on the circle, 1.72..., 0.58...)
    assert classify_factor(flint.fmpq_poly([1, -1, -1, -1, 1])) == "mixed"
    # z^2 - (6/5) z + 1: roots on the circle, not roots of unity
    assert classify_factor(flint.fmpq_poly([1, flint.fmpq(-6, 5), 1])) == "unstable"
    assert classify_factor(flint.fmpq_poly([1, 0, 0, 0, 1])) == "unstable"        # z^4 + 1
    assert classify_factor(flint.fmpq_poly([2, 0, 0, 1])) == "unstable"            # z^3 + 2: all outside
    # z^2 + z - 1/2: roots (-1 ± √3)/2, one inside, one outside, not self-reciprocal
    assert classify_factor(flint.fmpq_poly([flint.fmpq(-1, 2), 1, 1])) == "mixed"


def test_budget():
    with pytest.raises(BudgetExhausted):
        stabilizability_automaton([[2, 0], [0, 3]], [[1], [1]], Automaton.from_json(VARPI1), max_states=1)


# -- certify ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def documents():
    out = {}
    for name, (A, B, data) in {"fails": ([[0, 1], [-1, 0]], [[0], [1]], VARPI1),
                               "holds": ([[2, 0], [0, 3]], [[1], [1]], VARPI1),
                               "prefix": ([[2, 0], [0, 3]], [[1], [1]], ONCE)}.items():
        aut = Automaton.from_json(data)
        out[name] = automaton_stabilizability_document(A, B, aut, stabilizability_automaton(A, B, aut))
    return out


def test_certify_accepts_genuine_documents(documents):
    for doc in documents.values():
        assert check_stabilizability_automaton_document(doc) == []


@pytest.mark.parametrize("which, change, message", [
    ("fails", {"verdict": "stabilizable", "certificate": None, "depth": 3}, "depth 3"),
    ("fails", {"certificate": {"prefix": "", "cycle": "00"}}, "not a run"),
    ("fails", {"certificate": {"prefix": "", "cycle": "1"}}, "stabilized"),
    ("holds", {"depth": 1}, "depth 1"),
    ("holds", {"verdict": "not_stabilizable", "depth": None, "certificate": {"prefix": "", "cycle": "1"}},
     "stabilized"),
    ("prefix", {"A": [["2", "0"], ["0", "1/2"]]}, "stabilized"),
    ("prefix", {"certificate": {"prefix": "", "cycle": "1"}}, "stabilized"),
    ("holds", {"period": 2}, "period"),
    ("holds", {"inputs": 2}, "inputs"),
])
def test_certify_rejects_forged_documents(documents, which, change, message):
    doc = {**copy.deepcopy(documents[which]), **change}
    problems = check_stabilizability_automaton_document(doc)
    assert problems and any(message in p for p in problems), problems
