"""verify.actuation.automaton.duration_actuation: reachability of a singular A under the
duration and frequency bounds together (the search that closes a lasso where a state repeats
an ancestor up to slack) against the brute-force recursion over admissible prefixes."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import given, settings, strategies as st

from oracles.actuation_brute import brute_worst_time_model
from oracles.plants import singular_actuated_plants
from verify.actuation.automaton import duration_actuation
from verify.certify.actuation import first_reaching_time
from verify.dos.models import DosConstraints

#: each example runs the search and the oracle: a quarter of the profile's examples
QUARTER = settings(max_examples=max(5, settings.default.max_examples // 4))

N2, E2 = [[0, 1], [0, 0]], [[0], [1]]


def _admissible(model: DosConstraints, word: str) -> bool:
    state = model.start
    for bit in word:
        state = model.step(state, int(bit))
        if state is None:
            return False
    return True


@QUARTER
@given(singular_actuated_plants(max_n=3), st.integers(0, 2), st.sampled_from(["1/3", "1/2", "2/3"]),
       st.integers(0, 1), st.sampled_from(["0", "1/4", "1/3", "1/2"]))
def test_reachability_under_both_bounds_is_the_oracles(plant, Pi_d, nu_d, Pi_f, nu_f):
    A, B = plant
    model = DosConstraints(duration=(Pi_d, nu_d), frequency=(Pi_f, nu_f))
    r = duration_actuation(A, B, Pi_d, nu_d, "reachability", frequency=(Pi_f, nu_f))
    if r.holds:
        assert brute_worst_time_model(A, B, model, "reachability", r.worst_case_time + 2) \
            == r.worst_case_time
        return
    c = r.certificate
    word = c.prefix + c.cycle * (2 * A.nrows() + 4)
    assert _admissible(model, word)
    if c.kind == "lasso":
        assert first_reaching_time(A, B, word, "reachability") is None
    assert brute_worst_time_model(A, B, model, "reachability", len(word)) is None


def test_two_slacks_where_one_alone_would_not_decide():
    # N2 reaches after two receptions in a row: (001)^w loses 2/3 and starts 1/3 bursts
    fails = duration_actuation(N2, E2, 1, "2/3", "reachability", frequency=(1, "1/3"))
    assert not fails.holds and fails.certificate.kind == "lasso"
    assert Fraction(fails.certificate.cycle.count("0"), len(fails.certificate.cycle)) == Fraction(2, 3)
    holds = duration_actuation(N2, E2, 1, "2/3", "reachability", frequency=(1, "1/4"))
    assert holds.holds
    model = DosConstraints(duration=(1, "2/3"), frequency=(1, "1/4"))
    assert brute_worst_time_model(N2, E2, model, "reachability", 40) == holds.worst_case_time == 23
    # the duration bound alone does not reach at nu_d = 2/3
    assert not duration_actuation(N2, E2, 1, "2/3", "reachability").holds
