"""Attackers (model/control/attackers.py): admissible by construction, checked against brute-force
counting (tests/oracles/admissibility.py) and against verify.dos.models.DosConstraints."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, strategies as st

from model.control.coders import ZoomInConstants, next_bound
from model.control.attackers import (AdmissibilityTracker, LookaheadAttacker, Observation, PatternAttacker,
                       RandomAttacker, RuleAttacker, greedy_pattern, make_attacker,
                       random_admissible_patterns)
from oracles.admissibility import naive_admissible
from verify.dos.models import DosConstraints
from verify.runtime.errors import InputError


def _brute_admissible(sigma, c: DosConstraints) -> bool:
    return naive_admissible(sigma, c.duration, c.frequency, c.varpi)


fractions = st.fractions(min_value=0, max_value=3, max_denominator=12)
nu_d = st.fractions(min_value=0, max_value=1, max_denominator=20)
nu_f = st.fractions(min_value=0, max_value=Fraction(1, 2), max_denominator=20)


@st.composite
def constraints(draw):
    return DosConstraints(
        duration=draw(st.one_of(st.none(), st.tuples(fractions, nu_d))),
        frequency=draw(st.one_of(st.none(), st.tuples(fractions, nu_f))),
        varpi=draw(st.one_of(st.none(), st.integers(0, 4))))


@given(constraints(), st.integers(1, 40))
def test_greedy_and_random_patterns_are_admissible(c, steps):
    sigma = greedy_pattern(c, steps)
    assert set(sigma.tolist()) <= {0, 1} and _brute_admissible(sigma, c)
    for row in random_admissible_patterns(c, steps, 5, p=0.7, seed=3):
        assert _brute_admissible(row, c) and c.admits(row)


@given(st.tuples(fractions, nu_d), st.integers(1, 11))
def test_greedy_maximizes_losses_under_duration_only(dur, K):
    c = DosConstraints(duration=dur)
    most = max(p.count(0) for p in itertools.product((0, 1), repeat=K) if _brute_admissible(p, c))
    assert int((greedy_pattern(c, K) == 0).sum()) == most


@given(constraints(), st.lists(st.integers(0, 1), max_size=12), st.integers(1, 5))
def test_sequences_allowed_matches_checker(c, history, h):
    t = AdmissibilityTracker(c)
    realized = [0 if t.step(bool(a)) else 1 for a in history]       # sigma so far
    attacks = np.array(list(itertools.product((0, 1), repeat=h)))
    ok = t.sequences_allowed(attacks)
    for a, flag in zip(attacks, ok):
        assert flag == _brute_admissible(realized + [1 - x for x in a.tolist()], c)


def test_integer_checks_stay_exact_for_huge_constants():
    # numerators beyond int64: the vectorized checks switch to exact Python integers
    # (Pi_d is at most 10^6, but its numerator and denominator may be as long as they like)
    c = DosConstraints(duration=("100000000000000000000001/300000000000000003", "1/99999999999999999999999"),
                       frequency=(1, "1/3"), varpi=3)
    assert all(c.admits(row) for row in random_admissible_patterns(c, 40, 6, seed=1))
    t = AdmissibilityTracker(c)
    for _ in range(5):
        t.step(True)
    attacks = np.array(list(itertools.product((0, 1), repeat=4)))
    realized = [0, 0, 0, 1, 0]
    assert t.sequences_allowed(attacks).tolist() == [
        c.admits(realized + [1 - x for x in a]) for a in attacks.tolist()]


def test_random_attacker_is_seeded():
    c = DosConstraints(duration=(2, "0.3"))
    obs = Observation(k=0, stage="zoom-in", x=None, xhat=None, y=None)
    runs = []
    for _ in range(2):
        a = RandomAttacker(c, p=0.5, seed=11)
        runs.append([a.decide(Observation(k=k, stage="zoom-in", x=None, xhat=None, y=None))
                     for k in range(50)])
    assert runs[0] == runs[1]
    a = RandomAttacker(c, p=0.5, seed=11)
    a.decide(obs)
    a.reset()
    assert [a.decide(Observation(k=k, stage="zoom-in", x=None, xhat=None, y=None))
            for k in range(50)] == runs[0]
    assert c.admits([0 if v else 1 for v in runs[0]])


def test_rule18_conditions():
    A = np.array([[2.0, 0.0], [0.0, 0.5]])
    base = dict(stage="zoom-in", y=np.array([1.0]), A=A, q_error_bound=1.0)
    att = RuleAttacker(DosConstraints())
    grow = dict(x=np.array([1.0, 0.0]), xhat=np.zeros(2))      # |Ae| = 2 > |e| = 1
    shrink = dict(x=np.array([0.0, 1.0]), xhat=np.zeros(2))    # |Ae| = 0.5
    assert att.wants(Observation(k=0, q=np.array([0.4]), **base, **grow))        # 0.6 > 0.5
    assert not att.wants(Observation(k=0, q=np.array([0.6]), **base, **grow))    # 0.4 <= 0.5
    assert not att.wants(Observation(k=0, q=np.array([0.4]), **base, **shrink))
    assert att.wants(Observation(k=0, stage="zoom-out", x=None, xhat=None, y=None))  # greedy


@given(st.integers(1, 8), st.booleans(), st.floats(1.1, 3), st.floats(0.3, 1.5), st.floats(0.2, 0.99))
def test_lookahead_prediction_matches_update_rule(h, first_next, a, first, plain):
    att = LookaheadAttacker(DosConstraints(), horizon=h)
    # theta = rho + Delta = plain, theta_0 = M0 rho + Delta = first
    rho = Delta = plain / 2
    c = ZoomInConstants(scheme="estimate-general", theta_a=a, M0=(first - Delta) / rho, rho=rho,
                        Delta=Delta, CR_inv_norm=1.0, R=np.eye(1))
    pred = att.predicted_log_E(c.rates, first_next)
    for seq, value in zip(att._seqs, pred):
        E, f = 1.0, first_next
        for s in list(seq) + [0]:          # the sequence, then one reception
            E = float(next_bound(E, bool(s), f, c))
            f = bool(s)
        assert value == pytest.approx(np.log(E), abs=1e-9)


def test_lookahead_prefers_contiguous_attacks_when_first_step_costs():
    # theta_0 > theta: after DoS the first reception is expensive, so under a
    # budget of two attacks in the horizon the attacker takes them apart
    c = DosConstraints(duration=(2, 0))
    att = LookaheadAttacker(c, horizon=4)
    rates = (2.0, 1.5, 0.5)
    pred = att.predicted_log_E(rates, False)
    ok = att.tracker.sequences_allowed(att._seqs)
    best = att._seqs[int(np.argmax(np.where(ok, pred, -np.inf)))].tolist()
    assert sum(best) == 2 and best != [1, 1, 0, 0]
    pattern, last = [], False
    for k in range(8):
        last = att.decide(Observation(k=k, stage="zoom-in", x=None, xhat=None, y=None,
                                      rates=rates, first_next=last or k == 0))
        pattern.append(0 if last else 1)
    # uses its whole budget, never two attacks in a row
    assert c.admits(pattern) and pattern.count(0) == 2
    assert "00" not in "".join(map(str, pattern))


def test_pattern_attacker_replays_sigma_and_rejects_inadmissible_patterns():
    with pytest.raises(InputError, match=r"violates assump:duration at k = 2"):
        PatternAttacker([0, 0, 1], DosConstraints(duration=(1, 0)))
    att = PatternAttacker("0110", DosConstraints(varpi=1))
    decisions = [att.decide(Observation(k=k, stage="zoom-in", x=None, xhat=None, y=None))
                 for k in range(6)]
    assert decisions == [True, False, False, True, False, False]   # then everything received


@pytest.mark.parametrize("kind, options, match", [
    ("nope", {}, r"unknown attacker 'nope'"),
    ("lookahead", {"horizon": 13}, r"horizon must lie in 1..12"),
    ("random", {"p": 1.5}, r"probability must lie in \[0, 1\]"),
    ("periodic", {"period": 0}, r"periodic attacker needs period >= 1"),
])
def test_bad_attackers(kind, options, match):
    with pytest.raises(InputError, match=match):
        make_attacker(kind, DosConstraints(), **options)


@given(st.text("01", max_size=40))
def test_count_profile_is_every_prefix_count(sigma):
    from verify.dos.models import count_profile, duration_count, frequency_count

    for count in (duration_count, frequency_count):
        assert count_profile(sigma, count) == [count(sigma, k) for k in range(len(sigma) + 1)]
    assert count_profile(sigma, lambda s, k: len(s[:k])) == list(range(len(sigma) + 1))
