"""The multi-start search (``model.design.search``)."""

from __future__ import annotations

import pytest

from model.design.objective import paper_value
from model.design.problem import design_problem
from model.design.search import run_search

N71 = 71


@pytest.mark.parametrize("method", ["hybrid", "lbfgsb-smooth", "differential-evolution"])
def test_every_method_runs_and_keeps_the_paper(reactor, method):
    p = design_problem(reactor, "estimate-contractive", N=N71)
    r = run_search(p, starts=1, method=method, max_evals=200)
    assert not r.complete and r.evaluations == 200
    assert r.candidates[0][0] >= paper_value(p)
