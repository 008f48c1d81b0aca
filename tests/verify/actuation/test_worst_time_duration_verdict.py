"""The actuation worst time under the duration bound (with or without a frequency bound) carries
its verdict for every A, invertible ones included: the worst time agrees with the dual's layered
exploration (another exact route) and with the brute-force recursion, and a failing verdict's
certificate is admissible and checks."""

from __future__ import annotations

from hypothesis import assume, given, settings, strategies as st

from oracles.actuation_brute import brute_worst_time_model
from oracles.plants import actuated_plants
from verify.actuation.worst_time import worst_case_time_actuation
from verify.certify.actuation import _functional_problems, first_reaching_time
from verify.dos.models import DosConstraints
from verify.runtime.errors import BudgetExhausted

FEW = settings(max_examples=max(8, settings.default.max_examples // 3))
BOUNDS = st.tuples(st.sampled_from([0, 1, 2]), st.sampled_from(["0", "1/4", "1/3", "1/2", "1"]))
FREQUENCIES = st.sampled_from([None, (1, "1/4"), (0, "1/2")])
MODES = ("reachability", "controllability")


@st.composite
def invertible_actuated_plants(draw):
    """:func:`oracles.plants.actuated_plants` with ``A`` shifted by ``I`` when it is singular
    (most drawn plants are), so that the invertible route is the one exercised."""
    import flint

    A, B = draw(actuated_plants())
    if A.det() == 0:
        A = A + flint.fmpq_mat(A.nrows(), A.nrows(), [int(i == j) for i in range(A.nrows())
                                                        for j in range(A.nrows())])
    assume(A.det() != 0)
    return A, B


@FEW
@given(invertible_actuated_plants(), BOUNDS, FREQUENCIES, st.sampled_from(MODES))
def test_invertible_A_under_the_bounds_has_a_verdict_and_the_dual_layered_time(plant, bound,
                                                                               frequency, mode):
    from verify.worsttime.explore import worst_case_time

    A, B = plant
    model = DosConstraints(duration=bound, frequency=frequency)
    try:
        r = worst_case_time_actuation(A, B, model, mode, max_states=5_000)
        layered = worst_case_time(A.inv().transpose(), B.transpose(), model, "observability",
                                  horizon=4 * A.nrows() + 8, max_states=20_000)
    except BudgetExhausted:
        assume(False)
    d = r.decision
    assert d is not None and d.verdict in (("reachable", "not_reachable") if mode == "reachability"
                                           else ("controllable", "not_controllable"))
    if d.holds:
        assert d.certificate is None and model.admits(r.worst_case_pattern)
        assert first_reaching_time(A, B, r.worst_case_pattern, mode) == r.worst_case_time
        assert layered.worst_case_time == r.worst_case_time
        assert brute_worst_time_model(A, B, model, mode, r.worst_case_time + 1) == r.worst_case_time
    else:
        cert = d.certificate
        assert r.worst_case_time is None and cert.kind == "functional"
        assert model.admits(cert.prefix + cert.cycle * 4)
        assert _functional_problems(A, B, cert.prefix, cert.cycle, cert.to_dict()["w"]) == []
        assert brute_worst_time_model(A, B, model, mode, 4 * A.nrows() + 6) is None


def test_the_measured_cases():
    P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
    e1 = [[1], [0], [0], [0]]
    r = worst_case_time_actuation(P4, e1, DosConstraints(duration=(2, "1/5")), "reachability")
    assert (r.worst_case_time, r.decision.verdict, r.decision.certificate) == (44, "reachable", None)
    r = worst_case_time_actuation(P4, e1, DosConstraints(duration=(1, "1/2")), "controllability")
    assert (r.worst_case_time, r.decision.verdict) == (None, "not_controllable")
    # with varpi beside a bound the dual's exploration answers, without a verdict
    r = worst_case_time_actuation(P4, e1, DosConstraints(varpi=0, duration=(1, "1/2")),
                                  "reachability")
    assert (r.worst_case_time, r.decision) == (4, None)
