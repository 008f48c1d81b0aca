"""certify's layered check of a worst time under the duration bound (the span and its key from
one reduction, kept per received bit) agrees with the literal recursion
(oracles.actuation_brute.brute_worst_time_model): the brute-force worst time T with a pattern
that first reaches at T certifies, and claiming T - 1 is refused as not reached by then."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import given, settings, strategies as st

from oracles.actuation_brute import brute_worst_time_model
from oracles.plants import actuated_plants
from verify.certify.actuation import first_reaching_time
from verify.certify.documents import check_document
from verify.dos.models import DosConstraints
from verify.exact.matrices import matrix_to_strings

_WORD = {"reachability": "reachable", "controllability": "controllable"}


def _worst_pattern(A, B, model, mode, T):
    """An admissible word of length T that first reaches at T (depth-first over the model)."""
    def go(word, q):
        if len(word) == T:
            return word if first_reaching_time(A, B, word, mode) == T else None
        for bit, v in model.successors(q):
            found = go(word + str(bit), v)
            if found is not None:
                return found
        return None
    return go("", model.start)


def _doc(A, B, mode, bound, T, pattern):
    return {"kind": "actuation_worst_time", "system": "test", "n": A.nrows(), "inputs": B.ncols(),
            "varpi": None, "mode": mode, "model": DosConstraints(duration=bound).describe(),
            "worst_case_time": T,
            "worst_case_pattern": pattern, "verdict": _WORD[mode], "certificate": None,
            "method": "test", "states": 0, "seconds": None, "A": matrix_to_strings(A),
            "B": matrix_to_strings(B), "duration": [str(b) for b in bound]}


@settings(max_examples=25, deadline=None)
@given(actuated_plants().filter(lambda p: p[0].det() != 0 and p[0].nrows() <= 3),
       st.sampled_from(["reachability", "controllability"]),
       st.sampled_from([(1, Fraction(1, 3)), (2, Fraction(1, 5)), (1, Fraction(1, 2))]))
def test_the_layered_check_agrees_with_the_recursion(plant, mode, bound):
    A, B = plant
    model = DosConstraints(duration=bound)
    T = brute_worst_time_model(A, B, model, mode, 12)
    if T is None or T == 0:
        return
    pattern = _worst_pattern(A, B, model, mode, T)
    assert pattern is not None
    assert check_document(_doc(A, B, mode, bound, T, pattern), notes=[]) == []
    short = check_document(_doc(A, B, mode, bound, T - 1, pattern[:-1]), notes=[])
    assert any(f"has not reached by time {T - 1}" in p for p in short), short
    # a claim of T - 1 whose own pattern does first reach at T - 1: only the exhaustive check of
    # every admissible pattern (the layers, with their subspace keys) can refuse it
    earlier = _worst_pattern(A, B, model, mode, T - 1) if T > 1 else None
    if earlier is not None:
        forged = check_document(_doc(A, B, mode, bound, T - 1, earlier), notes=[])
        assert any(f"has not reached by time {T - 1}" in p for p in forged), forged
