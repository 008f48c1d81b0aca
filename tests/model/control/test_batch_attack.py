"""Vectorized online attackers (model/control/batch_attackers.py) against the per-trajectory ones.

The oracles are the per-trajectory implementations: the exact slack automaton of
``verify.dos.models.DosConstraints`` (Fractions), ``model.control.attackers.AdmissibilityTracker`` and
``model.control.simulate.simulate`` with ``model.control.attackers.RuleAttacker`` / ``LookaheadAttacker``.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from model.control.batch_attackers import BatchAdmissibility, make_batch_attacker
from model.control.coders import ZoomOutSettings, make_coders
from model.control.attackers import AdmissibilityTracker, make_attacker
from model.control.plant import design_gains
from model.control.simulate import simulate, simulate_batch
from verify.dos.models import DosConstraints
from verify.runtime.errors import InputError, InvalidArgument
from verify.systems.files import load_system

_rates = st.fractions(min_value=0, max_value=1, max_denominator=12)


@st.composite
def _constraint_rows(draw):
    """Rows of constraints bounding the same quantities (random subset), each its own values."""
    kinds = draw(st.tuples(st.booleans(), st.booleans(), st.booleans()))
    rows = draw(st.integers(1, 5))
    out = []
    for _ in range(rows):
        out.append(DosConstraints(
            duration=(draw(st.fractions(0, 3, max_denominator=4)), draw(_rates)) if kinds[0] else None,
            frequency=(draw(st.fractions(0, 2, max_denominator=3)),
                       draw(st.fractions(0, Fraction(1, 2), max_denominator=10))) if kinds[1] else None,
            varpi=draw(st.integers(0, 4)) if kinds[2] else None))
    return out


@settings(max_examples=60, deadline=None)
@given(_constraint_rows(), st.integers(0, 2**32 - 1), st.integers(1, 40))
def test_batch_slack_automaton_is_the_exact_one(rows, seed, steps):
    rng = np.random.default_rng(seed)
    wants = rng.random((steps, len(rows))) < 0.7
    batch = BatchAdmissibility(rows, count=len(rows), steps=steps)
    single = [AdmissibilityTracker(c) for c in rows]
    for k in range(steps):
        got = batch.step(wants[k])
        for i, t in enumerate(single):
            assert got[i] == t.step(bool(wants[k, i]))
            assert batch.slack(i) == t.state, (k, i)


@settings(max_examples=40, deadline=None)
@given(_constraint_rows(), st.integers(0, 2**32 - 1), st.integers(0, 30), st.integers(1, 6))
def test_batch_sequences_allowed_is_the_trackers(rows, seed, prefix, h):
    rng = np.random.default_rng(seed)
    batch = BatchAdmissibility(rows, count=len(rows), steps=prefix + h)
    single = [AdmissibilityTracker(c) for c in rows]
    for _ in range(prefix):
        want = rng.random(len(rows)) < 0.6
        batch.step(want)
        for i, t in enumerate(single):
            t.step(bool(want[i]))
    seqs = ((np.arange(2**h)[:, None] >> np.arange(h)[None, :]) & 1)
    got = batch.sequences_allowed(seqs)
    for i, t in enumerate(single):
        np.testing.assert_array_equal(got[i], t.sequences_allowed(seqs))


def test_big_denominators_use_exact_integers():
    c = DosConstraints(duration=(Fraction(1, 3**30), Fraction(1, 3**31 + 2)))
    b = BatchAdmissibility(c, count=1, steps=10)
    assert b.duration.dtype is object
    t = AdmissibilityTracker(c)
    for _ in range(10):
        assert b.step(np.array([True]))[0] == t.step(True)
        assert b.slack(0) == t.state


def test_rows_must_bound_the_same_quantities():
    with pytest.raises(InputError, match="same quantities"):
        BatchAdmissibility([DosConstraints(duration=(1, 0)), DosConstraints(varpi=1)], 2, 5)
    with pytest.raises(InputError, match="2 constraints for 3"):
        BatchAdmissibility([DosConstraints(), DosConstraints()], 3, 5)
    with pytest.raises(InputError, match="no vectorized attacker 'random'"):
        make_batch_attacker("random")
    with pytest.raises(InvalidArgument, match="start"):
        make_batch_attacker("greedy").decide(None)


@pytest.fixture(scope="module")
def reactor():
    return design_gains(load_system("batch_reactor"))


@pytest.mark.parametrize("kind, options", [("rule18", {}), ("lookahead", {"horizon": 4}),
                                           ("greedy", {})])
def test_batch_attackers_are_bit_identical_to_the_loop(reactor, kind, options):
    """Per trajectory: the run simulate() gives with the matching per-trajectory attacker,
    every record bit for bit, with a different DoS bound on each trajectory (converging
    and diverging ones), both zoom-out modes of the batch simulator and an origin scheme."""
    rng = np.random.default_rng(11)
    steps, count = 150, 6
    for scheme, N, zoom in (("estimate-contractive", 71, ZoomOutSettings(mode="consecutive")),
                            ("estimate-general", 41, ZoomOutSettings(mode="redundant")),
                            ("origin-general", 2001, ZoomOutSettings(mode="consecutive"))):
        cfg = make_coders(reactor, scheme, N, zoom_out=zoom)
        x0s = rng.uniform(-1, 1, size=(count, 4))
        rows = [DosConstraints(duration=(2, nu), frequency=(1, "1/25"))
                for nu in ("0.05", "0.1", "0.2", "0.3", "1/3", "0.6")]
        b = simulate_batch(cfg, x0s, attacker=make_batch_attacker(kind, rows, **options), steps=steps)
        for i in range(count):
            r = simulate(cfg, x0s[i], make_attacker(kind, rows[i], **options), steps)
            for name in ("x", "xhat", "u", "E_R", "e_R_norm", "q", "sigma"):
                np.testing.assert_array_equal(getattr(b, name)[i][:r.steps], getattr(r, name),
                                              err_msg=f"{kind} {scheme} trajectory {i}: {name}")
            assert b.T1[i] == (r.T1 if r.T1 is not None else -1)
            assert (b.converged[i], b.diverged[i]) == (r.converged, r.diverged)
            assert rows[i].admits(b.sigma[i])


def test_simulate_batch_takes_patterns_or_an_attacker(reactor):
    cfg = make_coders(reactor, "estimate-contractive", 71)
    att = make_batch_attacker("rule18", DosConstraints(duration=(2, "0.1")))
    with pytest.raises(InvalidArgument, match="exactly one of sigma"):
        simulate_batch(cfg, [[0, 0.5, 0.5, 1]], sigma=[[1, 1]], attacker=att, steps=2)
    with pytest.raises(InvalidArgument, match="exactly one of sigma"):
        simulate_batch(cfg, [[0, 0.5, 0.5, 1]])
    with pytest.raises(InputError, match="steps must be an integer"):
        simulate_batch(cfg, [[0, 0.5, 0.5, 1]], attacker=att)
    b = simulate_batch(cfg, [[0, 0.5, 0.5, 1]], attacker=att, steps=150)
    r = simulate(cfg, [0, 0.5, 0.5, 1], make_attacker("rule18", DosConstraints(duration=(2, "0.1"))), 150)
    np.testing.assert_array_equal(b.E_R[0], r.E_R)
    assert b.converged[0] and r.T1 == 4
