"""DoS constraints and attackers (model/dos.py) against brute-force counting."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, strategies as st

from model.dos import (AdmissibilityTracker, DosConstraints, LookaheadAttacker, Observation,
                       PatternAttacker, RandomAttacker, RuleAttacker, check_pattern,
                       greedy_pattern, make_attacker, random_admissible_patterns)
from model.coders import ZoomInConstants, next_bound
from verify.errors import InputError


def _brute_admissible(pattern, c: DosConstraints) -> bool:
    """Oracle: recount every prefix from scratch."""
    K = len(pattern)
    for k in range(K + 1):
        prefix = pattern[:k]
        if c.duration is not None:
            Pi, nu = c.duration
            if sum(prefix) > Pi + nu * k:
                return False
        if c.frequency is not None:
            Pi, nu = c.frequency
            starts = sum(1 for t in range(k) if prefix[t] == 1 and (t == 0 or prefix[t - 1] == 0))
            if starts > Pi + nu * k:
                return False
    if c.varpi is not None:
        for i in range(K):
            for j in range(i, K):
                if all(pattern[i:j + 1]) and j - i + 1 > c.varpi:
                    return False
    return True


fractions = st.fractions(min_value=0, max_value=3, max_denominator=12)
nu_d = st.fractions(min_value=0, max_value=1, max_denominator=20)
nu_f = st.fractions(min_value=0, max_value=Fraction(1, 2), max_denominator=20)


@st.composite
def constraints(draw):
    return DosConstraints(
        duration=draw(st.one_of(st.none(), st.tuples(fractions, nu_d))),
        frequency=draw(st.one_of(st.none(), st.tuples(fractions, nu_f))),
        varpi=draw(st.one_of(st.none(), st.integers(0, 4))))


@given(st.lists(st.integers(0, 1), max_size=30), constraints())
def test_checker_matches_brute_force(pattern, c):
    assert check_pattern(pattern, c).admissible == _brute_admissible(pattern, c)


@given(constraints(), st.integers(1, 40))
def test_greedy_and_random_patterns_are_admissible(c, steps):
    assert check_pattern(greedy_pattern(c, steps).tolist(), c).admissible
    for row in random_admissible_patterns(c, steps, 5, p=0.7, seed=3):
        assert check_pattern(row.tolist(), c).admissible


@given(st.tuples(fractions, nu_d), st.integers(1, 11))
def test_greedy_maximizes_duration_under_duration_only(dur, K):
    c = DosConstraints(duration=dur)
    best = max(sum(p) for p in itertools.product((0, 1), repeat=K)
               if _brute_admissible(list(p), c))
    assert int(greedy_pattern(c, K).sum()) == best


@given(constraints(), st.lists(st.integers(0, 1), max_size=12), st.integers(1, 5))
def test_sequences_allowed_matches_checker(c, history, h):
    t = AdmissibilityTracker(c)
    realized = [int(t.step(bool(a))) for a in history]
    seqs = np.array(list(itertools.product((0, 1), repeat=h)))
    ok = t.sequences_allowed(seqs)
    for s, flag in zip(seqs, ok):
        assert flag == check_pattern(realized + s.tolist(), c).admissible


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
    assert check_pattern([int(v) for v in runs[0]], c).admissible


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
    pred = att.predicted_log_E((a, first, plain), first_next)
    c = ZoomInConstants(scheme="estimate-general", a=a, first=first, plain=plain,
                        CR_inv_norm=1.0, R=np.eye(1))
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
    growth = (2.0, 1.5, 0.5)
    pred = att.predicted_log_E(growth, False)
    ok = att.tracker.sequences_allowed(att._seqs)
    best = att._seqs[int(np.argmax(np.where(ok, pred, -np.inf)))].tolist()
    assert sum(best) == 2 and best != [1, 1, 0, 0]
    pattern, last = [], False
    for k in range(8):
        last = att.decide(Observation(k=k, stage="zoom-in", x=None, xhat=None, y=None,
                                      growth=growth, first_next=last or k == 0))
        pattern.append(int(last))
    # uses its whole budget, never two attacks in a row
    assert check_pattern(pattern, c).admissible and sum(pattern) == 2
    assert "11" not in "".join(map(str, pattern))


def test_pattern_attacker_rejects_inadmissible_pattern():
    with pytest.raises(InputError, match=r"violates the duration constraint at k = 2"):
        PatternAttacker([1, 1, 0], DosConstraints(duration=(1, 0)))


@pytest.mark.parametrize("kwargs, match", [
    ({"duration": (-1, 0)}, r"duration: Pi must be >= 0"),
    ({"duration": (1, "1.5")}, r"duration: nu must lie in \[0, 1\]"),
    ({"frequency": (1, "0.51")}, r"frequency: nu must lie in \[0, 1/2\]"),
    ({"duration": (1,)}, r"duration must be a pair"),
    ({"duration": ("nan", 0)}, r"nan|NaN|not a"),
    ({"varpi": -1}, r"varpi must be an integer >= 0"),
])
def test_bad_constraints(kwargs, match):
    with pytest.raises(InputError, match=match):
        DosConstraints(**kwargs)


@pytest.mark.parametrize("kind, options, match", [
    ("nope", {}, r"unknown attacker 'nope'"),
    ("lookahead", {"horizon": 13}, r"horizon must lie in 1..12"),
    ("random", {"p": 1.5}, r"probability must lie in \[0, 1\]"),
    ("periodic", {"period": 0}, r"periodic attacker needs period >= 1"),
])
def test_bad_attackers(kind, options, match):
    with pytest.raises(InputError, match=match):
        make_attacker(kind, DosConstraints(), **options)
