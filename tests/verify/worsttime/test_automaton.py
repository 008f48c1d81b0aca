"""verify.worsttime.automaton (any finite DoS automaton) against every admissible prefix, the
independent checker verify.certify.automaton (forgeries rejected) and the CLI."""

import contextlib
import copy
import io
import json
import subprocess
from pathlib import Path
from types import SimpleNamespace

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from tests.oracles.duration_brute import automaton_admissible
from tests.oracles.plants import small_plants
from tests.oracles.prefixes import naive_worst_time
from verify.worsttime.automaton import Automaton, automaton_worst_time, read_automaton
from verify.certify.automaton import check_automaton_document
from verify.worsttime.documents import automaton_document
from verify.runtime.errors import InputError
from verify.exact.periods import eigenvalue_ratio_period
from verify.systems.files import load_system

EXAMPLES = Path(__file__).resolve().parents[3] / "docs" / "automata"


@st.composite
def automata(draw):
    k = draw(st.integers(1, 4))
    trans = draw(st.lists(st.tuples(st.integers(0, k - 1), st.integers(0, 1), st.integers(0, k - 1)),
                          min_size=1, max_size=8, unique=True))
    data = {"states": list(range(k)), "start": 0, "transitions": [list(t) for t in trans]}
    try:
        return Automaton.from_json(data)
    except InputError:
        assume(False)


def _doc(A, C, aut, mode):
    r = automaton_worst_time(A, C, aut, mode)
    system = SimpleNamespace(name="p", n=A.nrows(), A=A, C=C)
    doc = json.loads(json.dumps(automaton_document(system, aut, r, mode, eigenvalue_ratio_period(A), 0.0)))
    return doc, r


@settings(max_examples=60)
@given(small_plants(), automata(), st.sampled_from(["observability", "reconstructability"]))
def test_automaton_worst_time_agrees_with_every_prefix(plant, aut, mode):
    A, C = plant
    assume(A.nrows() <= 3)
    doc, r = _doc(A, C, aut, mode)
    assert check_automaton_document(doc) == []
    admissible = automaton_admissible(aut.to_json())
    if r.resolved:
        horizon = min(r.worst_case_time + 1, 12)
        worst, _ = naive_worst_time(A, C, admissible, mode, horizon)
        assert worst == (r.worst_case_time if r.worst_case_time <= horizon else None)
    else:
        worst, _ = naive_worst_time(A, C, admissible, mode, 10)
        assert worst is None


@pytest.mark.parametrize("name", ["varpi2.json", "window_2_5.json", "duration_2_half_cap4.json",
                                  "varpi1.graphml"])
def test_shipped_examples_read_and_decide(name):
    aut = read_automaton(str(EXAMPLES / name))
    s, c = load_system("batch_reactor"), load_system("circulant4")
    assert automaton_worst_time(s.A, s.C, aut).resolved
    r = automaton_worst_time(c.A, c.C, aut)
    assert not r.resolved and r.certificate is not None


def test_varpi_example_matches_bounded_runs():
    from verify.dos.models import bounded_runs
    from verify.worsttime.explore import worst_case_time

    s = load_system("batch_reactor")
    aut = read_automaton(str(EXAMPLES / "varpi2.json"))
    assert automaton_worst_time(s.A, s.C, aut).worst_case_time == \
        worst_case_time(s.A, s.C, bounded_runs(2)).worst_case_time == 6


def test_certify_rejects_forged_automaton_documents():
    c = load_system("circulant4")
    aut = read_automaton(str(EXAMPLES / "varpi2.json"))
    bad, _ = _doc(c.A, c.C, aut, "observability")
    assert check_automaton_document(bad) == []
    for change in [("cycle", "0001"), ("x0", ["1", "0", "0", "0"]), ("x0", ["0", "0", "0", "0"])]:
        forged = copy.deepcopy(bad)
        forged["certificate"][change[0]] = change[1]
        assert check_automaton_document(forged), change
    s = load_system("batch_reactor")
    good, r = _doc(s.A, s.C, aut, "observability")
    assert check_automaton_document(good) == []
    forged = dict(good, worst_case_time=r.worst_case_time - 1,
                  worst_case_pattern=r.worst_case_pattern[:-1])
    assert check_automaton_document(forged)
    forged = dict(good, worst_case_pattern="000" + good["worst_case_pattern"][3:])
    assert check_automaton_document(forged)


def _run(*args):
    """The command in-process (the logic is under test here, not the process)."""
    from dosbench.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as exc:                     # argparse's errors
            code = exc.code
    return subprocess.CompletedProcess(args, code, out.getvalue(), err.getvalue())


def test_cli_automaton(tmp_path):
    out = tmp_path / "a.json"
    p = _run("decide", "circulant4", "--automaton", str(EXAMPLES / "varpi2.json"), "-o", str(out))
    assert p.returncode == 1 and "NOT OBSERVABLE" in p.stdout
    assert _run("certify", str(out)).returncode == 0
    p = _run("worst-time", "batch_reactor", "--automaton", str(EXAMPLES / "window_2_5.json"), "--json")
    assert p.returncode == 0 and json.loads(p.stdout)["worst_case_time"] == 4
    bad = tmp_path / "bad.json"
    bad.write_text('{"states": [0], "start": 0, "transitions": [[0, 2, 0]]}')
    p = _run("decide", "circulant4", "--automaton", str(bad))
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
