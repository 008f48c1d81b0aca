"""The decision first (verify.decision.first): sound certificates for every model, complete
for bounded runs, and worst-time at the decision's speed on a ring that is not observable."""

from __future__ import annotations

import json

import flint
from hypothesis import given, strategies as st

from oracles.admissibility import naive_admissible, naive_window
from verify.dos.models import DosConstraints, bounded_runs, periodic, sliding_window
from verify.exact.matrices import exact_matrix
from verify.worsttime.automaton import Automaton, automaton_worst_time
from verify.decision.first import decision_certificate
from verify.worsttime.explore import worst_case_time

small_int = st.integers(min_value=-2, max_value=2)


@st.composite
def small_systems(draw, max_n=3, max_p=2):
    n = draw(st.integers(1, max_n))
    p = draw(st.integers(1, max_p))
    A = exact_matrix(draw(st.lists(st.lists(small_int, min_size=n, max_size=n), min_size=n, max_size=n)))
    C = exact_matrix(draw(st.lists(st.lists(small_int, min_size=n, max_size=n), min_size=p, max_size=p)))
    return A, C


def hides(A, C, word: str, x0, mode: str) -> bool:
    """x0 is hidden by ``word``: nonzero (``A^n x0`` nonzero in reconstructability mode) and every
    received output on ``word`` is zero, by plain multiplication."""
    n = A.nrows()
    x = flint.fmpq_mat(n, 1, [flint.fmpq(v.numerator, v.denominator) for v in x0])
    y = x
    if mode == "reconstructability":
        for _ in range(n):
            y = A * y
    if all(e == 0 for e in y.entries()):
        return False
    for ch in word:
        if ch == "1" and any(e != 0 for e in (C * x).entries()):
            return False
        x = A * x
    return True


MODELS = [
    ("runs1", bounded_runs(1), lambda w: naive_admissible(w, varpi=1)),
    ("runs2", bounded_runs(2), lambda w: naive_admissible(w, varpi=2)),
    ("window1,3", sliding_window(1, 3), lambda w: naive_window(w, 1, 3)),
    ("periodic011", periodic("011"), lambda w: w == ("011" * len(w))[:len(w)]),
    ("periodic10", periodic("10"), lambda w: w == ("10" * len(w))[:len(w)]),
    ("duration", DosConstraints(duration=(1, "1/2")), lambda w: naive_admissible(w, duration=(1, "1/2"))),
    ("duration+freq", DosConstraints(duration=(1, "2/3"), frequency=(1, "1/3")),
     lambda w: naive_admissible(w, duration=(1, "2/3"), frequency=(1, "1/3"))),
]


@given(sys_=small_systems(), which=st.sampled_from(range(len(MODELS))),
       mode=st.sampled_from(["observability", "reconstructability"]))
def test_certificates_are_admissible_and_hide_x0(sys_, which, mode):
    A, C = sys_
    _, model, admissible = MODELS[which]
    cert = decision_certificate(A, C, model, mode)
    if cert is None:
        return
    prefix, cycle, x0 = cert
    word = prefix + cycle * (A.nrows() + 2 + 12 // len(cycle))
    assert admissible(word) and hides(A, C, word, x0, mode)


@given(sys_=small_systems(), varpi=st.integers(0, 3),
       mode=st.sampled_from(["observability", "reconstructability"]))
def test_bounded_runs_none_exactly_when_the_full_exploration_resolves(sys_, varpi, mode):
    A, C = sys_
    full = worst_case_time(A, C, bounded_runs(varpi), mode=mode, prune=False)   # no decision first
    cert = decision_certificate(A, C, bounded_runs(varpi), mode)
    assert (cert is None) == full.resolved
    fast = worst_case_time(A, C, bounded_runs(varpi), mode=mode)
    assert fast.resolved == full.resolved and fast.worst_case_time == full.worst_case_time


@given(sys_=small_systems(), mode=st.sampled_from(["observability", "reconstructability"]))
def test_automaton_search_verdict_unchanged(sys_, mode):
    A, C = sys_
    aut = Automaton.from_json({"states": [0, 1], "start": 0,
                               "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]})      # varpi = 1
    r = automaton_worst_time(A, C, aut, mode)
    full = worst_case_time(A, C, bounded_runs(1), mode=mode, prune=False)
    assert r.resolved == full.resolved and r.worst_case_time == full.worst_case_time
    if not r.resolved:
        prefix, cycle, x0 = r.certificate
        word = prefix + cycle * (A.nrows() + 4)
        assert naive_admissible(word, varpi=1) and hides(A, C, word, x0, mode)


def test_ring_not_observable_answers_at_the_decision_speed(tmp_path, capsys):
    """--ring 64,1/3,0+1 under varpi = 2: the exploration alone ran into its time limit; the
    decision answers.  The --timeout turns a regression into a failure (exit 3), not a hang."""
    from fractions import Fraction

    from dosbench.cli import main
    from verify.systems.files import load_system

    path = tmp_path / "ring64.toml"
    assert main(["systems", "--ring", "64,1/3,0+1", "-o", str(path)]) == 0
    capsys.readouterr()
    code = main(["worst-time", str(path), "--varpi", "2", "--timeout", "20", "--json"])
    out, err = capsys.readouterr()
    assert code == 1, err
    data = json.loads(out)
    assert data["worst_case_time"] is None and not data["resolved"] and data["states"] == 0
    cert = data["certificate"]
    system = load_system(path)
    word = cert["prefix"] + cert["cycle"] * 70
    assert naive_admissible(word, varpi=2)
    assert hides(system.A, system.C, word, [Fraction(v) for v in cert["x0"]], "observability")


def test_decide_automaton_asks_the_decision_without_networkx(tmp_path):
    """decide --automaton runs the decision first; the model object is used as it is (the generic
    model wrapper would import networkx, which the command does not need)."""
    import subprocess
    import sys

    aut = tmp_path / "aut.json"
    aut.write_text(json.dumps({"states": [0, 1], "start": 0,
                               "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]}), encoding="utf-8")
    code = ("import sys; from dosbench.cli import main; code = main(['decide', 'circulant4', '--automaton', "
            f"{str(aut)!r}, '--json']); heavy = [m for m in ('numpy', 'networkx', 'sympy', 'control') "
            "if m in sys.modules]; print(code, heavy, file=sys.stderr)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stderr.strip().splitlines()[-1] == "1 []"


def test_worst_time_without_a_graph_does_not_import_networkx():
    """The layered exploration imports networkx only to export its graph: worst-time under the
    duration bound or an automaton file (no networkx model) starts without it."""
    import subprocess
    import sys
    from pathlib import Path

    aut = Path(__file__).resolve().parents[3] / "docs" / "automata" / "varpi2.json"
    code = ("import sys, io, contextlib; from dosbench.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    codes = [main(['worst-time', 'circulant4', '--duration', '2,1/5']),\n"
            f"             main(['worst-time', 'batch_reactor', '--automaton', {str(aut)!r}])]\n"
            "print(codes, 'networkx' in sys.modules, file=sys.stderr)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stderr.strip().splitlines()[-1] == "[0, 0] False"
