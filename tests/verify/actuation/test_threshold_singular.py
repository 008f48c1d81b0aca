"""verify.actuation.threshold: the exact ν_d* of reachability for a singular A (and of
controllability for a nilpotent A) against the brute-force window oracle and the residue-mask
threshold of the dual, and the verdicts under the duration bound at and below it."""

from __future__ import annotations

from fractions import Fraction

import flint
import pytest
from hypothesis import given, settings

from oracles.actuation_brute import (brute_reach_threshold, brute_window_threshold,
                                     brute_worst_time_model)
from oracles.plants import singular_actuated_plants
from verify.actuation.automaton import duration_actuation
from verify.actuation.decide import fitting
from verify.actuation.threshold import nu_d_threshold_actuation, window_threshold
from verify.certify.actuation import first_reaching_time
from verify.dos.models import DosConstraints
from verify.runtime.errors import BudgetExhausted, InputError

#: the verdict checks run two searches and the oracle: a quarter of the profile's examples
QUARTER = settings(max_examples=max(5, settings.default.max_examples // 4))


singular_plants = singular_actuated_plants


def _nilpotent(A) -> bool:
    return all(e == 0 for e in (A ** A.nrows()).entries())


@given(singular_plants())
def test_the_threshold_is_the_oracles(plant):
    A, B = plant
    t = nu_d_threshold_actuation(A, B, "reachability")
    assert t.value == brute_reach_threshold(A, B) and not t.included
    assert t.windows.value == brute_window_threshold(A, B)
    assert (t.dual is None) == _nilpotent(A)
    if _nilpotent(A):
        c = nu_d_threshold_actuation(A, B, "controllability")
        assert (c.value, c.included, c.limited_by) == (1, True, "none")


@given(singular_plants())
def test_the_witness_cycle_never_reaches_and_loses_the_threshold_fraction(plant):
    A, B = plant
    w = nu_d_threshold_actuation(A, B, "reachability").windows
    assert Fraction(w.cycle.count("0"), len(w.cycle)) == w.value
    word = w.cycle * (2 * A.nrows() // len(w.cycle) + 3)
    assert first_reaching_time(A, B, word, "reachability") is None


def _at_pi(t) -> int:
    """A Π_d at which the witness of each failure mode is admissible at ν_d = ν_d*."""
    return max(len(t.windows.cycle), 1 if t.dual is None else t.dual.period)


@QUARTER
@given(singular_plants())
def test_reachability_fails_at_the_threshold_and_holds_below(plant):
    A, B = plant
    t = nu_d_threshold_actuation(A, B, "reachability")
    Pi = _at_pi(t)
    at = DosConstraints(duration=(Pi, t.value))
    assert not duration_actuation(A, B, Pi, t.value, "reachability").holds
    assert brute_worst_time_model(A, B, at, "reachability", 3 * Pi + 12) is None
    if t.value == 0:
        return
    below = max(Fraction(0), t.value - Fraction(1, 8))
    for Pi in (0, 1):
        r = duration_actuation(A, B, Pi, below, "reachability")
        assert r.holds
        model = DosConstraints(duration=(Pi, below))
        assert brute_worst_time_model(A, B, model, "reachability", r.worst_case_time + 2) \
            == r.worst_case_time


def test_nilpotent_controllability_holds_at_every_nu_d():
    A, B = [[0, 1, 0], [0, 0, 1], [0, 0, 0]], [[0], [0], [1]]
    t = nu_d_threshold_actuation(A, B, "controllability")
    assert (t.value, t.included) == (1, True)
    assert duration_actuation(A, B, 3, 1, "controllability").worst_case_time == 3
    # reachability needs three receptions in a row: nu_d* = 1/3, witness (011)^w
    r = nu_d_threshold_actuation(A, B, "reachability")
    assert (r.value, sorted(r.windows.cycle)) == (Fraction(1, 3), ["0", "1", "1"])


def test_the_minimum_of_the_two_failure_modes():
    # diag(swap, N2): the swap's dual has nu_I* = 1/2, the windows of N2 1/2 as well
    A = [[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1], [0, 0, 0, 0]]
    t = nu_d_threshold_actuation(A, [[1], [0], [0], [1]], "reachability")
    assert (t.value, t.limited_by) == (Fraction(1, 2), "both")
    # diag(swap, N3) with e_3 + e_1: the windows need three in a row (1/3) < 1/2
    A = [[0, 1, 0, 0, 0], [1, 0, 0, 0, 0], [0, 0, 0, 1, 0], [0, 0, 0, 0, 1], [0, 0, 0, 0, 0]]
    t = nu_d_threshold_actuation(A, [[1], [0], [0], [0], [1]], "reachability")
    assert (t.value, t.limited_by, t.dual.value) == (Fraction(1, 3), "windows", Fraction(1, 2))


def test_refusals():
    with pytest.raises(InputError, match="invertible"):
        nu_d_threshold_actuation([[1, 0], [0, 2]], [[1], [1]], "reachability")
    with pytest.raises(InputError, match="not nilpotent"):
        nu_d_threshold_actuation([[1, 0], [0, 0]], [[1], [1]], "controllability")
    with pytest.raises(InputError, match="mode"):
        nu_d_threshold_actuation([[0, 1], [0, 0]], [[0], [1]], "detectability")
    F = fitting(flint.fmpq_mat([[2]]))
    with pytest.raises(InputError, match="no nilpotent windows"):
        window_threshold(F, flint.fmpq_mat(0, 1))


def test_too_many_windows_is_a_budget_error(monkeypatch):
    import verify.actuation.threshold as threshold

    monkeypatch.setattr(threshold, "MAX_WINDOWS", 6)
    A = [[0, 1, 0], [0, 0, 1], [0, 0, 0]]           # 7 bad windows
    with pytest.raises(BudgetExhausted, match="7 windows"):
        nu_d_threshold_actuation(A, [[0], [0], [1]], "reachability")
