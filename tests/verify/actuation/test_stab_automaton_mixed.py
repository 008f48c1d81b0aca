"""Stabilizability under a finite DoS automaton for plants whose stable subspace is not rational
(an irreducible factor with roots on both sides of the unit circle): the exact algebraic route
of verify.exact.spectral against a 60-digit lasso oracle, and certify."""

from __future__ import annotations

import itertools

import flint
from hypothesis import assume, given, strategies as st

from oracles.actuation_brute import _is_run
from oracles.stabilizability_brute import lasso_never_stabilizes_numerically
from verify.actuation.stab_automaton import automaton_stabilizability_document, stabilizability_automaton
from verify.certify.actuation import check_stabilizability_automaton_document
from verify.exact.spectral import classify_factor
from verify.runtime.errors import InputError
from verify.worsttime.automaton import Automaton


@st.composite
def mixed_plants(draw):
    """A companion block of z^2 - a z + b with roots on both sides of the circle, and at most one
    more eigenvalue; B with entries in {-1, 0, 1}."""
    a, b = draw(st.sampled_from([(3, 1), (-3, 1), (1, -1), (2, -1), (1, flint.fmpq(-1, 2)), (4, 2)]))
    assume(classify_factor(flint.fmpq_poly([b, -a, 1])) == "mixed")
    extra = draw(st.sampled_from([None, 0, flint.fmpq(1, 2), 1, 2]))
    n = 2 if extra is None else 3
    A = flint.fmpq_mat(n, n)
    A[0, 0], A[0, 1], A[1, 0] = a, -b, 1
    if extra is not None:
        A[2, 2] = extra
        if draw(st.booleans()):
            A[1, 2] = 1
    B = flint.fmpq_mat([[draw(st.integers(-1, 1))] for _ in range(n)])
    return A, B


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


def _numeric_lasso(A, B, data, max_prefix, max_cycle):
    transitions = [(u, int(b), v) for u, b, v in data["transitions"]]
    for p in range(max_prefix + 1):
        for c in range(1, max_cycle + 1):
            for pre in itertools.product("01", repeat=p):
                for cyc in itertools.product("01", repeat=c):
                    prefix, cycle = "".join(pre), "".join(cyc)
                    if _is_run(transitions, data["start"], prefix, cycle) and \
                            lasso_never_stabilizes_numerically(A, B, prefix, cycle):
                        return prefix, cycle
    return None


@given(mixed_plants(), automata())
def test_mixed_spectra_agree_with_the_numeric_lasso_oracle(plant, automaton):
    A, B = plant
    data, aut = automaton
    r = stabilizability_automaton(A, B, aut)
    if r.holds:
        assert _numeric_lasso(A, B, data, 2, 2) is None
    else:
        assert lasso_never_stabilizes_numerically(A, B, *r.certificate)
    assert check_stabilizability_automaton_document(automaton_stabilizability_document(A, B, aut, r)) == []


def test_a_salem_factor_is_refused_in_one_line():
    import pytest

    # companion matrix of z^4 - z^3 - z^2 - z + 1: roots 1.72..., 0.58... and two on the circle
    A = [[0, 0, 0, -1], [1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]]
    aut = Automaton.from_json({"states": [0], "start": 0, "transitions": [[0, 1, 0]]})
    with pytest.raises(InputError, match="on the unit circle and on both sides"):
        stabilizability_automaton(A, [[1], [0], [0], [0]], aut)
