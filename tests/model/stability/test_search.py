"""model.stability: the certified interval reaches the published values (relative width <= 1e-6,
with the attaining cycle) and always meets the brute-force bounds of tests/oracles/jsr_brute.py."""

from fractions import Fraction

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from model.stability.search import certified_jsr
from oracles.jsr_brute import brute_interval
from verify.certify.jsr import check_jsr_document
from verify.runtime.errors import DocumentError
from verify.runtime.io import json_text, parse_json
from verify.stability.problem import parse_switched_system

GOLDEN = (1 + 5 ** 0.5) / 2
DOS2 = {"states": [0, 1, 2], "transitions": [[0, "a", 0], [1, "a", 0], [2, "a", 0], [0, "b", 1], [1, "b", 2]]}

# name: (problem, published value, the modes of the attaining cycle up to rotation)
TARGETS = {
    # Ahmadi, Jungers, Parrilo, Roozbehani, SICON 52(1) 2014, Example 5.4
    "ajpr14_ex54": ({"modes": {"a": [[-1, -1], [-4, 0]], "b": [[3, 3], [-2, 1]]}}, 3.917384715148, "ab"),
    # Jungers, Cicone, Guglielmi, SIMAX 35 (2014), Example 6.3: the golden ratio
    "jcg14_ex63": ({"modes": {"a": [[0, 1, 1], [1, 0, 0], [0, -1, 0]], "b": [[0, 1, 0], [-1, 0, 1], [-1, 0, 0]]}},
                   GOLDEN, "ab"),
    # the classic pair whose JSR is the golden ratio, attained by their product
    "golden_pair": ({"modes": {"a": [[1, 1], [0, 1]], "b": [[1, 0], [1, 1]]}}, GOLDEN, "ab"),
    # a DoS-like constraint: at most 2 consecutive 'b' (lost packets); attained by a b b a b b a
    "dos_at_most_2_b": ({"modes": {"a": [["1/2", "1"], ["-1/4", "0"]], "b": [["1", "1"], ["-1/2", "1"]]},
                         "automaton": DOS2}, 0.9502066, "abbabba"),
}


def _same_cycle(word: str, expected: str) -> bool:
    return len(word) == len(expected) and any(word[i:] + word[:i] == expected for i in range(len(word)))


@pytest.mark.parametrize("name", list(TARGETS))
def test_published_targets_are_certified_to_1e_6(name):
    data, value, cycle = TARGETS[name]
    r = certified_jsr(parse_switched_system(data), timeout=30)
    doc = r.to_dict()
    lower, upper = Fraction(doc["lower"]), Fraction(doc["upper"])
    assert lower <= Fraction(value) * (1 + Fraction(1, 10 ** 11)) and Fraction(value) * (1 - Fraction(1, 10 ** 7)) <= upper
    assert (upper - lower) / lower <= Fraction(1, 10 ** 6) and doc["reached_tol"]
    assert _same_cycle("".join(t[1] for t in doc["certificate"]["lower"]["cycle"]), cycle)
    assert doc["verdict"] == ("stable" if value < 1 else "unstable")
    assert check_jsr_document(parse_json(json_text(doc))) == []


def test_quadratic_lifts_alone_give_a_certified_interval():
    data, value, _ = TARGETS["ajpr14_ex54"]
    r = certified_jsr(parse_switched_system(data), polytope=False, max_steps=2, tol=1e-3)
    doc = r.to_dict()
    assert doc["certificate"]["upper"]["kind"] == "quadratic"
    assert float(doc["lower"]) <= value <= float(doc["upper"]) <= value * 1.01
    assert check_jsr_document(parse_json(json_text(doc))) == []


matrix2 = st.lists(st.lists(st.integers(-2, 2), min_size=2, max_size=2), min_size=2, max_size=2)


@st.composite
def problems(draw):
    modes = draw(st.dictionaries(st.sampled_from("ab"), matrix2, min_size=1, max_size=2))
    if draw(st.booleans()):
        return {"modes": modes}
    states = list(range(draw(st.integers(1, 3))))
    transitions = draw(st.lists(st.tuples(st.sampled_from(states), st.sampled_from(sorted(modes)),
                                          st.sampled_from(states)).map(list), min_size=1, max_size=6))
    return {"modes": modes, "automaton": {"states": states, "transitions": transitions}}


@settings(max_examples=10)
@given(problems())
def test_certified_intervals_meet_the_brute_force_bounds(data):
    try:
        p = parse_switched_system(data)
    except DocumentError:
        assume(False)
    r = certified_jsr(p, tol=Fraction(1, 100), quadratic=False, max_cycle_length=6, max_vertices=60)
    lo, hi = brute_interval(data["modes"], data.get("automaton"), k=4)
    assert float(r.lower) <= hi + 1e-12
    assert float(r.upper) >= lo - 1e-12
    assert r.lower <= r.upper
    assert check_jsr_document(parse_json(json_text(r.to_dict()))) == []


@settings(max_examples=4)
@given(problems())
def test_quadratic_certificates_meet_the_brute_force_bounds(data):
    try:
        p = parse_switched_system(data)
    except DocumentError:
        assume(False)
    r = certified_jsr(p, tol=Fraction(1, 100), polytope=False, max_steps=1, max_cycle_length=4)
    lo, hi = brute_interval(data["modes"], data.get("automaton"), k=4)
    assert float(r.lower) <= hi + 1e-12 and float(r.upper) >= lo - 1e-12
    assert check_jsr_document(parse_json(json_text(r.to_dict()))) == []


def test_the_time_limit_returns_the_best_certified_interval():
    data, _, _ = TARGETS["ajpr14_ex54"]
    r = certified_jsr(parse_switched_system(data), timeout=1e-9)
    assert r.stats.get("budget_exhausted") and r.verdict in ("unstable", "undecided")
    assert check_jsr_document(parse_json(json_text(r.to_dict()))) == []


@pytest.mark.slow
def test_ten_states_and_4x4_modes_are_certified_to_1e_6():
    """A random 4x4 pair under 'at most 9 consecutive b' (10 states): 6 to 15 s on 2 busy cores."""
    import random

    rng = random.Random(1)
    modes = {m: [[f"{rng.randint(-9, 9)}/{s}" for _ in range(4)] for _ in range(4)] for m, s in (("a", 14), ("b", 9))}
    automaton = {"states": list(range(10)),
                 "transitions": [[q, "a", 0] for q in range(10)] + [[q, "b", q + 1] for q in range(9)]}
    r = certified_jsr(parse_switched_system({"modes": modes, "automaton": automaton}), timeout=120)
    assert r.reached_tol and r.verdict == "unstable"
    lo, hi = brute_interval(modes, automaton, k=6)
    assert float(r.lower) <= hi and float(r.upper) >= lo
    assert check_jsr_document(parse_json(json_text(r.to_dict()))) == []


@pytest.mark.slow
def test_a_time_limit_keeps_the_coarse_quadratic_bound():
    """A Jordan block in the lost mode: no polytope, slow quadratic lifts; within 4 s the coarse
    certified bound already proves stability."""
    data = {"modes": {"a": [["1/2", "1/4"], ["0", "1/2"]], "b": [["1", "1"], ["0", "1"]]}, "automaton": DOS2}
    r = certified_jsr(parse_switched_system(data), timeout=4)
    assert r.verdict == "stable" and r.to_dict()["certificate"]["upper"]["kind"] == "quadratic"
    assert check_jsr_document(parse_json(json_text(r.to_dict()))) == []


@pytest.mark.parametrize("tol, match", [(0, r"tol must be in \(0, 1\), got 0"),
                                        (-1e-6, r"tol must be in \(0, 1\)"),
                                        ("2", r"tol must be in \(0, 1\), got '2'"),
                                        (float("nan"), r"tol: expected a finite number")])
def test_a_target_width_outside_the_unit_interval_is_refused(tol, match):
    from verify.runtime.errors import InputError

    golden = parse_switched_system({"modes": {"a": [[1, 1], [0, 1]], "b": [[1, 0], [1, 1]]}})
    with pytest.raises(InputError, match=match):
        certified_jsr(golden, tol=tol)
