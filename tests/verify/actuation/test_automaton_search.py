"""verify.actuation.automaton: reachability and controllability under a finite DoS automaton
(singular A included) against the brute-force recursion over admissible prefixes."""

from __future__ import annotations

import pytest
from hypothesis import assume, given, settings, strategies as st

from oracles.actuation_brute import brute_worst_time, brute_worst_time_model
from oracles.plants import actuated_plants
from verify.actuation.automaton import automaton_actuation
from verify.certify.actuation import check_actuation_certificate, first_reaching_time
from verify.dos.models import DosConstraints
from verify.runtime.errors import BudgetExhausted, InputError
from verify.worsttime.automaton import Automaton

MODES = ["reachability", "controllability"]
#: the heavier properties draw half the profile's examples (20 under ci)
HALF = settings(max_examples=max(10, settings.default.max_examples // 2))
N2, E2 = [[0, 1], [0, 0]], [[0], [1]]


def varpi_automaton(varpi: int) -> Automaton:
    """At most ``varpi`` consecutive losses, written as an automaton by hand."""
    tr = [[r, 1, 0] for r in range(varpi + 1)] + [[r, 0, r + 1] for r in range(varpi)]
    return Automaton.from_json({"states": list(range(varpi + 1)), "start": 0, "transitions": tr})


@st.composite
def small_automata(draw):
    """Nondeterministic automata with 1-3 states and random 0/1 edges (trimmed; at least one
    infinite path)."""
    k = draw(st.integers(1, 3))
    edges = draw(st.lists(st.tuples(st.integers(0, k - 1), st.integers(0, 1), st.integers(0, k - 1)),
                          min_size=1, max_size=6, unique=True))
    try:
        return Automaton.from_json({"states": list(range(k)), "start": 0,
                                    "transitions": [list(e) for e in edges]})
    except InputError:
        assume(False)


def test_the_automaton_of_bounded_runs_gives_the_varpi_answers():
    A, B = [[1, 0], [0, 0]], [[1], [1]]
    for varpi in (0, 1, 2):
        r = automaton_actuation(A, B, varpi_automaton(varpi), "reachability")
        assert r.holds and r.worst_case_time == brute_worst_time(A, B, varpi, "reachability", 20)
    r = automaton_actuation(N2, E2, varpi_automaton(1), "reachability")
    assert not r.holds and r.certificate.kind == "lasso"
    assert automaton_actuation(N2, E2, varpi_automaton(3), "controllability").worst_case_time == 2


def test_invertible_part_failing_gives_a_functional_certificate_on_a_singular_plant():
    # diag(P2 swap, 0): the swap loses half its packets under (10)^w
    A = [[0, 1, 0], [1, 0, 0], [0, 0, 0]]
    B = [[1], [0], [1]]
    ring = Automaton.from_json({"states": [0, 1], "start": 0, "transitions": [[0, 1, 1], [1, 0, 0]]})
    for mode in MODES:
        r = automaton_actuation(A, B, ring, mode)
        assert not r.holds and r.certificate.kind == "functional" and not r.invertible


@given(actuated_plants(), small_automata(), st.sampled_from(MODES))
def test_automaton_search_agrees_with_the_brute_force_recursion(plant, aut, mode):
    A, B = plant
    n = A.nrows()
    try:
        r = automaton_actuation(A, B, aut, mode, max_states=20_000)
    except BudgetExhausted:
        assume(False)
    if r.holds:
        assert r.certificate is None
        assert brute_worst_time_model(A, B, aut, mode, r.worst_case_time + 1) == r.worst_case_time
        assert first_reaching_time(A, B, r.worst_case_pattern, mode) == r.worst_case_time
    else:
        assert r.worst_case_time is None
        assert brute_worst_time_model(A, B, aut, mode, 4 * n + 6) is None


@given(actuated_plants(), st.integers(0, 2), st.sampled_from(MODES))
def test_automaton_of_varpi_agrees_with_the_varpi_route(plant, varpi, mode):
    from verify.actuation.worst_time import worst_case_time_actuation

    A, B = plant
    r = automaton_actuation(A, B, varpi_automaton(varpi), mode)
    v = worst_case_time_actuation(A, B, varpi, mode)
    assert r.holds == v.decision.holds
    assert r.worst_case_time == v.worst_case_time
    if r.certificate is not None and r.certificate.kind == "functional":
        assert check_actuation_certificate(A, B, varpi, mode, r.certificate.to_dict()) == []


def test_bad_mode_is_refused():
    with pytest.raises(InputError, match="reachability and controllability"):
        automaton_actuation(N2, E2, varpi_automaton(1), "detectability")


# -- the duration bound ------------------------------------------------------------------

DURATIONS = st.tuples(st.sampled_from([0, 1, 2, "3/2"]),
                      st.sampled_from([0, "1/4", "1/3", "1/2", "2/3", 1]))


@HALF
@given(actuated_plants(), DURATIONS, st.sampled_from(MODES))
def test_duration_search_agrees_with_the_brute_force_recursion(plant, bound, mode):
    from verify.actuation.automaton import duration_actuation
    from verify.dos.models import DosConstraints

    A, B = plant
    n = A.nrows()
    try:
        r = duration_actuation(A, B, *bound, mode, max_states=20_000)
    except BudgetExhausted:
        assume(False)
    model = DosConstraints(duration=bound)
    if r.holds:
        assert model.admits(r.worst_case_pattern)
        assert first_reaching_time(A, B, r.worst_case_pattern, mode) == r.worst_case_time
        assert brute_worst_time_model(A, B, model, mode, r.worst_case_time + 1) == r.worst_case_time
    else:
        assert brute_worst_time_model(A, B, model, mode, 4 * n + 6) is None
        cert = r.certificate
        assert model.admits(cert.prefix + cert.cycle * 4)


def test_duration_threshold_of_the_nilpotent_pair_is_one_half():
    from verify.actuation.automaton import duration_actuation

    for nu, holds in (("0", True), ("1/3", True), ("49/100", True), ("1/2", False), ("1", False)):
        for Pi in (0, 2):
            assert duration_actuation(N2, E2, Pi, nu, "reachability").holds is holds
            assert duration_actuation(N2, E2, Pi, nu, "controllability").worst_case_time == 2


# -- the independent checker ----------------------------------------------------------------

def _document(A, B, r, extra: dict) -> dict:
    from verify.exact.matrices import exact_matrix, matrix_to_strings

    A, B = exact_matrix(A, name="A", square=True), exact_matrix(B, name="B")
    return {"kind": "actuation_worst_time", "system": None, "n": A.nrows(), "inputs": B.ncols(),
            "varpi": None, **r.to_dict(), "seconds": None, "A": matrix_to_strings(A),
            "B": matrix_to_strings(B), **extra}


@HALF
@given(actuated_plants(), small_automata(), DURATIONS, st.sampled_from(MODES), st.booleans())
def test_checker_accepts_honest_documents_and_rejects_flipped_verdicts(plant, aut, bound, mode,
                                                                       use_automaton):
    from verify.actuation.automaton import duration_actuation
    from verify.certify.actuation import check_worst_time_document

    A, B = plant
    try:
        if use_automaton:
            r = automaton_actuation(A, B, aut, mode, max_states=20_000)
            extra = {"automaton": aut.to_json()}
        else:
            r = duration_actuation(A, B, *bound, mode, max_states=20_000)
            extra = {"duration": [str(v) for v in bound]}
    except BudgetExhausted:
        assume(False)
    doc = _document(A, B, r, extra)
    assert check_worst_time_document(doc) == []
    words = {"reachable": "not_reachable", "not_reachable": "reachable",
             "controllable": "not_controllable", "not_controllable": "controllable"}
    assert check_worst_time_document({**doc, "verdict": words[doc["verdict"]]}) != []
    if doc["worst_case_time"]:
        shorter = {**doc, "worst_case_time": doc["worst_case_time"] - 1,
                   "worst_case_pattern": doc["worst_case_pattern"][:-1]}
        assert check_worst_time_document(shorter) != []


@HALF
@given(actuated_plants(), DURATIONS, st.tuples(st.sampled_from([0, 1, 2]),
                                               st.sampled_from([0, "1/4", "1/3", "1/2"])))
def test_controllability_with_a_frequency_bound_agrees_with_the_brute_force(plant, bound, freq):
    from verify.actuation.automaton import duration_actuation
    from verify.certify.actuation import check_worst_time_document
    from verify.dos.models import DosConstraints

    A, B = plant
    try:
        r = duration_actuation(A, B, *bound, "controllability", frequency=freq, max_states=20_000)
    except BudgetExhausted:
        assume(False)
    model = DosConstraints(duration=bound, frequency=freq)
    if r.holds:
        assert brute_worst_time_model(A, B, model, "controllability",
                                      r.worst_case_time + 1) == r.worst_case_time
    else:
        assert brute_worst_time_model(A, B, model, "controllability", 4 * A.nrows() + 6) is None
    doc = _document(A, B, r, {"duration": [str(v) for v in bound], "frequency": [str(v) for v in freq]})
    assert check_worst_time_document(doc) == []


def test_reachability_of_a_singular_plant_with_a_frequency_bound_is_decided():
    from verify.actuation.automaton import duration_actuation

    # fewer losses allowed than with the duration bound alone: reachable, and its worst time
    r = duration_actuation(N2, E2, 1, "1/3", "reachability", frequency=(1, "1/4"))
    model = DosConstraints(duration=(1, "1/3"), frequency=(1, "1/4"))
    assert r.holds and r.worst_case_time == brute_worst_time_model(N2, E2, model, "reachability", 30)


@st.composite
def invertible_actuated(draw):
    A, B = draw(actuated_plants())
    assume(A.det() != 0)
    return A, B


@given(invertible_actuated(), st.sampled_from([(1, 3), (2, 4), (1, 2)]), st.sampled_from(MODES))
def test_window_automaton_route_equals_the_duals_exploration(plant, window, mode):
    from verify.actuation.decide import _prepare
    from verify.dos.models import sliding_window
    from verify.worsttime.explore import worst_case_time

    A, B = plant
    r = automaton_actuation(A, B, _window_automaton(*window), mode)
    dual = _prepare(A, B, mode).dual
    d = worst_case_time(*dual, sliding_window(*window), "observability")
    assert r.worst_case_time == d.worst_case_time


def _window_automaton(d, w):
    from verify.actuation.worst_time import _as_automaton
    from verify.dos.models import sliding_window

    return _as_automaton(sliding_window(d, w))
