"""verify.actuation.decide and verify.actuation.worst_time: DESIGN's measured facts, the
brute-force oracles (singular A included), the duality with observability, validation."""

from __future__ import annotations

from fractions import Fraction

import flint
import pytest
from hypothesis import assume, given, strategies as st

from oracles.actuation_brute import brute_unstable_cycle, brute_worst_time
from oracles.brute_force import brute_force_worst_time
from oracles.plants import actuated_plants
from verify.actuation.decide import (ActuationDecision, decide_actuation,
                                       decide_actuation_with_max_varpi, fitting,
                                       max_varpi_actuation)
from verify.decision.decide import max_varpi
from verify.dos.models import DosConstraints
from verify.exact.periods import eigenvalue_ratio_period
from verify.runtime.errors import InputError
from verify.systems.files import load_system
from verify.actuation.worst_time import worst_case_time_actuation

P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
E1 = [[1], [0], [0], [0]]
N2, E2 = [[0, 1], [0, 0]], [[0], [1]]


# -- DESIGN's measured facts ------------------------------------------------------------

def test_p4_reachable_in_4_without_losses_never_under_one_loss():
    r = worst_case_time_actuation(P4, E1, 0, "reachability")
    assert (r.worst_case_time, r.worst_case_pattern) == (4, "1111")
    assert decide_actuation(P4, E1, 1, "reachability").verdict == "not_reachable"
    assert max_varpi_actuation(P4, E1, "reachability") == 0
    assert worst_case_time_actuation(P4, E1, 1, "reachability").worst_case_time is None


def test_p4_duration_worst_time_is_44_as_circulant4():
    model = DosConstraints(duration=(2, "1/5"))
    assert worst_case_time_actuation(P4, E1, model, "reachability").worst_case_time == 44


def test_nilpotent_controllable_in_2_under_every_varpi_never_reachable_with_losses():
    for varpi in (0, 1, 2, 5, 40):
        r = worst_case_time_actuation(N2, E2, varpi, "controllability")
        assert r.worst_case_time == 2
        assert r.decision.verdict == "controllable"
        expected = "reachable" if varpi == 0 else "not_reachable"
        assert decide_actuation(N2, E2, varpi, "reachability").verdict == expected
    assert max_varpi_actuation(N2, E2, "reachability") == 0
    assert max_varpi_actuation(N2, E2, "controllability") == "unbounded"
    cert = decide_actuation(N2, E2, 1, "reachability").certificate
    assert cert.kind == "window" and cert.w is None


def test_singular_reachable_for_every_varpi():
    # A = diag(1, 0), B = (1, 1): any two receptions span Q^2
    A, B = [[1, 0], [0, 0]], [[1], [1]]
    assert max_varpi_actuation(A, B, "reachability") == "unbounded"
    assert brute_worst_time(A, B, 3, "reachability", 20) == worst_case_time_actuation(
        A, B, 3, "reachability").worst_case_time == 8


def test_batch_reactor_both_channels_unbounded():
    s = load_system("batch_reactor")
    for mode in ("reachability", "controllability", "stabilizability"):
        assert max_varpi_actuation(s.A, s.B, mode) == "unbounded"
    assert max_varpi_actuation(s.A, s.C, "detectability") == "unbounded"


def test_detectability_and_stabilizability_by_hand():
    # rotation by 90 degrees seen through its first coordinate: period 4, hidden under 1010...
    rot = [[0, -1], [1, 0]]
    assert decide_actuation(rot, [[1, 0]], 0, "detectability").verdict == "detectable"
    d = decide_actuation(rot, [[1, 0]], 1, "detectability")
    assert d.verdict == "not_detectable" and d.certificate.kind == "unstable_cycle"
    # the same with a contraction: hidden trajectories decay, detectable under every varpi
    half = [["0", "-1/2"], ["1/2", "0"]]
    assert max_varpi_actuation(half, [[1, 0]], "detectability") == "unbounded"
    # an unstable mode the input cannot reach: never stabilizable; a stable one: always
    assert max_varpi_actuation([[2, 0], [0, "1/2"]], [[0], [1]], "stabilizability") == -1
    assert max_varpi_actuation([[2, 0], [0, "1/2"]], [[1], [0]], "stabilizability") == "unbounded"
    assert max_varpi_actuation([[2, 0], [0, "1/2"]], [[1], [0]], "controllability") == -1


def test_validation():
    with pytest.raises(InputError, match="mode must be one of"):
        decide_actuation(P4, E1, 1, "observability")
    with pytest.raises(InputError, match="needs the matrix B"):
        decide_actuation(P4, None, 1, "controllability")
    with pytest.raises(InputError, match=r"varpi must be an integer in \[0, 1000000\]"):
        decide_actuation(P4, E1, -1, "reachability")
    with pytest.raises(InputError, match="reachability and controllability"):
        worst_case_time_actuation(P4, E1, 1, "detectability")
    # a singular A under both bounds is decided (theorem 10), not refused
    assert worst_case_time_actuation(N2, E2, DosConstraints(duration=(2, "1/5"), frequency=(1, 0)),
                                     "reachability").worst_case_time is not None


def test_with_max_varpi_reports_the_next_varpi():
    d, best = decide_actuation_with_max_varpi(P4, E1, None, "controllability")
    assert best == 0 and d.varpi == 1 and not d.holds
    d, best = decide_actuation_with_max_varpi(N2, E2, None, "controllability")
    assert best == "unbounded" and d.holds


def test_fitting_blocks():
    F = fitting(flint.fmpq_mat([[1, 1, 0], [0, 0, 1], [0, 0, 0]]))
    assert (F.m, F.r, F.nilpotency_index()) == (2, 1, 2)
    assert F.T * flint.fmpq_mat([[0, 1, 0], [0, 0, 0], [0, 0, 1]]) is not None


# -- the oracles ----------------------------------------------------------------------

@given(actuated_plants(), st.integers(0, 2), st.sampled_from(["reachability", "controllability"]))
def test_reach_and_control_agree_with_the_recursion_brute_force(plant, varpi, mode):
    A, B = plant
    n = A.nrows()
    r = worst_case_time_actuation(A, B, varpi, mode)
    if r.worst_case_time is not None:
        assert r.decision.holds
        assert brute_worst_time(A, B, varpi, mode, r.worst_case_time + 1) == r.worst_case_time
        assert len(r.worst_case_pattern) == r.worst_case_time
    else:
        assert not r.decision.holds
        assert brute_worst_time(A, B, varpi, mode, 3 * n * (varpi + 1) + 3) is None
    best = max_varpi_actuation(A, B, mode)
    holds = decide_actuation(A, B, varpi, mode).holds
    assert holds == (best == "unbounded" or best >= varpi)


@given(actuated_plants(), st.integers(0, 2), st.sampled_from(["detectability", "stabilizability"]))
def test_detect_and_stabilize_agree_with_periodic_brute_force(plant, varpi, mode):
    A, B = plant
    M = B.transpose() if mode == "detectability" else B
    L = eigenvalue_ratio_period(A)
    assume(L <= 6)
    d = decide_actuation(A, M, varpi, mode)
    found = brute_unstable_cycle(A, M, varpi, mode, L)
    if d.holds:
        assert found is None, f"oracle found the defeating cycle {found}"
    else:
        assert found is not None
        assert brute_unstable_cycle(A, M, varpi, mode, len(d.certificate.cycle)) is not None


@st.composite
def invertible_plants(draw):
    A, B = draw(actuated_plants())
    assume(A.det() != 0)
    return A, B


@given(invertible_plants(), st.integers(0, 2))
def test_duality_controllability_is_observability_of_the_dual(plant, varpi):
    A, B = plant
    Ad, Cd = A.inv().transpose(), B.transpose()
    assert max_varpi_actuation(A, B, "controllability") == max_varpi(Ad, Cd)
    assert max_varpi_actuation(A, B, "reachability") == max_varpi(Ad, Cd)
    n = A.nrows()
    horizon = 3 * n * (varpi + 1) + 3
    assert brute_worst_time(A, B, varpi, "controllability", horizon) == \
        brute_force_worst_time(Ad, Cd, varpi, "observability", horizon)
    r = worst_case_time_actuation(A, B, varpi, "controllability")
    if r.worst_case_time is not None:
        assert r.worst_case_time == brute_force_worst_time(Ad, Cd, varpi, "observability", horizon)


def test_decision_repr_and_fraction_w():
    d = decide_actuation([[2, 0], [0, 3]], [[1], [0]], 0, "reachability")
    assert isinstance(d, ActuationDecision) and "not_reachable" in repr(d)
    assert all(isinstance(v, Fraction) for v in d.certificate.w)
