"""verify.decision.decide: the paper's cases, validation, and agreement with the brute-force oracle."""

from __future__ import annotations

import json
import subprocess
import sys
from fractions import Fraction

import flint
import pytest
from hypothesis import given, settings, strategies as st

from oracles.brute_force import brute_force_decide, brute_force_worst_time
from verify.certify.certificate import check_certificate, check_observable_claim
from verify.certify.documents import check_document
from dosbench.cli import main
from verify.decision.decide import Decision, decide, decision_document, max_varpi
from verify.runtime.errors import BudgetExhausted, DimensionError, InputError, InvalidArgument
from verify.systems.files import load_system
from oracles.plants import block_diag, small_plants

from verify.observability.primitives import SENSOR_MODES as MODES


def circulant(n):
    """ex:cycle: A = [[0, I_{n-1}], [1, 0]], C = e_1."""
    A = [[1 if j == i + 1 else 0 for j in range(n)] for i in range(n)]
    A[n - 1][0] = 1
    return A, [[1] + [0] * (n - 1)]


def assert_certificate(A, C, d: Decision):
    cert = d.certificate
    assert cert is not None
    assert check_certificate(A, C, d.varpi, d.mode, cert.prefix, cert.cycle, cert.x0) == []


# -- the paper's and the cases ----------------------------------------------------

@pytest.mark.parametrize("n", [3, 4, 5, 6, 7])
def test_ex_cycle_circulants(n):
    A, C = circulant(n)
    d0 = decide(A, C, 0)
    assert d0.verdict == "observable" and d0.certificate is None
    assert d0.period == n and d0.unobservable_dim_AL == n - 1
    d1 = decide(A, C, 1)
    assert d1.verdict == "not_observable"
    assert_certificate(A, C, d1)
    assert max_varpi(A, C) == 0
    # the paper's own attack: DoS at k = 0, n, 2n, ...; x0 = e_1 is never seen
    e1 = [1] + [0] * (n - 1)
    assert check_certificate(A, C, 1, "observability", "", "0" + "1" * (n - 1), e1) == []
    assert brute_force_decide(A, C, 1, "observability", 3 * n) == "unresolved"
    assert brute_force_worst_time(A, C, 0, "observability", 3 * n) == n


def test_diag_two_minus_two():
    A, C = [[2, 0], [0, -2]], [[1, 1]]
    assert max_varpi(A, C) == 0 and max_varpi(A, C, "reconstructability") == 0
    d = decide(A, C, 1)
    assert d.verdict == "not_observable" and d.period == 2 and d.unobservable_dim_AL == 1
    assert_certificate(A, C, d)


def test_irrational_rotation_is_unbounded():
    s = load_system("rotation")
    assert max_varpi(s.A, s.C) == "unbounded"
    for varpi in (0, 1, 5, 10**6):
        d = decide(s.A, s.C, varpi)
        assert d.verdict == "observable" and d.period == 1 and d.unobservable_dim_AL == 0


def test_identity_with_fewer_outputs():
    A = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    C = [[1, 0, 0], [0, 1, 1]]
    for mode in MODES:
        assert max_varpi(A, C, mode) == -1
        d = decide(A, C, 0, mode)
        assert d.verdict == "not_observable"
        assert_certificate(A, C, d)


def test_nilpotent():
    A = [[0, 1, 0], [0, 0, 1], [0, 0, 0]]
    C = [[1, 0, 0]]
    assert decide(A, C, 0).verdict == "observable"
    for varpi in (1, 2, 3):
        d = decide(A, C, varpi)
        assert d.verdict == "not_observable" and not d.modes_coincide
        assert d.certificate.prefix == "0"
        assert_certificate(A, C, d)
        assert decide(A, C, varpi, "reconstructability").verdict == "observable"
        # even with no output at all the state is known after n steps
        assert decide(A, [[0, 0, 0]], varpi, "reconstructability").verdict == "observable"
    assert max_varpi(A, C) == 0
    assert max_varpi(A, C, "reconstructability") == "unbounded"
    assert max_varpi(A, [[0, 0, 1]]) == -1


def test_singular_with_observable_A_L_is_not_unbounded():
    """(C, A^L) observable does NOT give 'unbounded' for singular A in observability mode."""
    A, C = [[1, 0], [0, 0]], [[1, 1]]
    d = decide(A, C, 1)
    assert d.unobservable_dim_AL == 0 and d.verdict == "not_observable"
    assert_certificate(A, C, d)
    assert max_varpi(A, C) == 0
    assert max_varpi(A, C, "reconstructability") == "unbounded"
    assert brute_force_decide(A, C, 1, "observability", 10) == "unresolved"
    assert brute_force_decide(A, C, 3, "reconstructability", 10) == "observable"


def test_mixed_order_trap():
    """Eigenvalues 2, 2i, -2i: ratio orders 2 and 4, so L = 4 (not 2)."""
    A = block_diag([[2]], [[0, -2], [2, 0]])
    for C in ([[1, 1, 0]], [[1, 1, 1]], [[0, 1, 0]]):
        for varpi in range(4):
            d = decide(A, C, varpi)
            assert d.period == 4
            oracle = brute_force_decide(A, C, varpi, "observability", 24)
            assert (oracle == "observable") == d.observable
            if not d.observable:
                assert_certificate(A, C, d)
    assert max_varpi(A, [[1, 1, 0]]) == 0
    assert max_varpi(A, [[0, 1, 0]]) == -1


def test_batch_reactor_zoh():
    s = load_system("batch_reactor")
    for mode in MODES:
        d = decide(s.A, s.C, 3, mode)
        assert d.verdict == "observable" and d.modes_coincide
        assert d.period == 1 and d.unobservable_dim_AL == 0
        assert max_varpi(s.A, s.C, mode) == "unbounded"
    assert brute_force_decide(s.A, s.C, 1, "observability", 8) == "observable"


def test_max_varpi_above_zero():
    """A 3-cycle ⊕ a fixed mode with C seeing both: one loss is tolerated, two are not."""
    A = block_diag([[0, 1, 0], [0, 0, 1], [1, 0, 0]])
    C = [[1, 1, 0]]
    m = max_varpi(A, C)
    for varpi in range(4):
        d = decide(A, C, varpi)
        assert d.observable == (m == "unbounded" or varpi <= m)
        assert (brute_force_decide(A, C, varpi, "observability", 20) == "observable") == d.observable


# -- validation -----------------------------------------------------------------------

@pytest.mark.parametrize("varpi, error, match", [
    (-1, InputError, r"varpi must be an integer in \[0, 1000000\], got -1"),
    (10**6 + 1, InputError, r"varpi must be an integer in \[0, 1000000\], got 1000001"),
    (True, InvalidArgument, "varpi must be an integer"),
    (1.5, InvalidArgument, "varpi must be an integer"),
    ("2", InvalidArgument, "varpi must be an integer"),
    (None, InvalidArgument, "varpi must be an integer"),
])
def test_bad_varpi(varpi, error, match):
    with pytest.raises(error, match=match):
        decide([[1]], [[1]], varpi)


def test_bad_mode_and_shapes():
    with pytest.raises(InputError, match="mode must be"):
        decide([[1]], [[1]], 0, mode="detectability")
    with pytest.raises(DimensionError, match="square"):
        decide([[1, 2]], [[1, 0]], 0)
    with pytest.raises(DimensionError, match="columns"):
        decide([[1, 0], [0, 1]], [[1, 0, 0]], 0)
    with pytest.raises(InputError, match="max_states must be a positive number"):
        decide([[1]], [[1]], 0, max_states=0)
    with pytest.raises(InvalidArgument, match="max_states"):
        decide([[1]], [[1]], 0, max_states="3")


def test_accepts_fmpq_mat_and_strings():
    A = flint.fmpq_mat([[0, 1], [1, 0]])
    assert decide(A, [["1", "0"]], 0).verdict == "observable"
    assert decide([["0", "1"], ["1", "0.0"]], flint.fmpq_mat([[1, 0]]), 1).verdict == "not_observable"


def test_budget_exhausted():
    A, C = circulant(7)          # varpi = 1 needs a gap search (7 is prime: no progression)
    with pytest.raises(BudgetExhausted) as info:
        decide(A, C, 1, max_states=1)
    assert info.value.stats["states_explored"] == 1 and info.value.stats["stage"] == "search"
    assert decide(A, C, 0, max_states=1).observable       # varpi = 0: a progression test, no state


def test_decision_is_frozen():
    d = decide([[1]], [[1]], 0)
    with pytest.raises(AttributeError):
        d.verdict = "not_observable"  # type: ignore[misc]


# -- differential: decide vs the brute-force oracle ------------------------------------

@settings(max_examples=max(300, settings().max_examples))
@given(small_plants(), st.integers(0, 3), st.sampled_from(MODES))
def test_agrees_with_brute_force(plant, varpi, mode):
    A, C = plant
    n = A.nrows()
    d = decide(A, C, varpi, mode)
    horizon = 3 * (n + 1) * (varpi + 1)
    worst = brute_force_worst_time(A, C, varpi, mode, horizon)
    # oracle "observable" is a proof; "unresolved" at this horizon is evidence
    assert (worst is not None) == d.observable, (d, worst)
    if d.observable:
        assert d.certificate is None
    else:
        assert_certificate(A, C, d)
    m = max_varpi(A, C, mode)
    assert d.observable == (m == "unbounded" or varpi <= m)
    if d.modes_coincide:
        other = "reconstructability" if mode == "observability" else "observability"
        assert decide(A, C, varpi, other).verdict == d.verdict


@settings(max_examples=max(80, settings().max_examples))
@given(small_plants(), st.integers(0, 3), st.sampled_from(MODES))
def test_agrees_with_independent_observable_check(plant, varpi, mode):
    A, C = plant
    d = decide(A, C, varpi, mode)
    assert (check_observable_claim(A, C, varpi, mode) == []) == d.observable
    doc = decision_document(d, A, C, system="h", max_varpi=max_varpi(A, C, mode), seconds=0.0)
    assert check_document(json.loads(json.dumps(doc))) == []


# -- CLI ------------------------------------------------------------------------------

def test_cli_decide_and_certify_roundtrip(tmp_path, capsys):
    out = tmp_path / "out.json"
    assert main(["decide", "circulant4", "--varpi", "1", "--json", "-o", str(out)]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc == json.loads(out.read_text())
    assert list(doc)[:13] == ["system", "n", "outputs", "mode", "varpi", "verdict", "period",
                              "unobservable_dim_AL", "max_varpi", "certificate", "seconds", "A", "C"]
    assert doc["verdict"] == "not_observable" and doc["max_varpi"] == 0 and doc["period"] == 4
    assert main(["certify", str(out)]) == 0
    assert "certificate valid" in capsys.readouterr().out
    # one bit flipped
    bad = dict(doc, certificate=dict(doc["certificate"], cycle="11"))
    (tmp_path / "bit.json").write_text(json.dumps(bad))
    assert main(["certify", str(tmp_path / "bit.json")]) == 1
    assert "received output at time 1" in capsys.readouterr().out
    # x0 changed
    bad = dict(doc, certificate=dict(doc["certificate"], x0=["1", "0", "0", "0"]))
    (tmp_path / "x0.json").write_text(json.dumps(bad))
    assert main(["certify", str(tmp_path / "x0.json")]) == 1
    assert "received output at time 0" in capsys.readouterr().out


def test_cli_max_varpi(capsys):
    assert main(["decide", "circulant3", "--max-varpi", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["max_varpi"] == 0 and doc["varpi"] == 1 and doc["verdict"] == "not_observable"
    assert check_document(doc) == []
    assert main(["decide", "rotation", "--max-varpi", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["max_varpi"] == "unbounded" and doc["varpi"] is None and doc["certificate"] is None
    assert check_document(doc) == []
    assert main(["decide", "batch_reactor", "--max-varpi", "--mode", "reconstructability"]) == 0
    assert "unbounded" in capsys.readouterr().out


def test_cli_text_output(capsys):
    assert main(["decide", "circulant5", "--varpi", "0"]) == 0
    text = capsys.readouterr().out
    assert "varpi = 0: OBSERVABLE" in text and "period L = 5" in text


@pytest.mark.parametrize("argv, match", [
    (["decide", "circulant4", "--varpi", "-1"], "--varpi"),
    (["decide", "circulant4", "--varpi", "1.5"], "--varpi"),
    (["decide", "circulant4", "--varpi", "two"], "--varpi"),
    (["decide", "circulant4", "--varpi", "10000001"], "must be an integer in [0, 1000000]"),
    (["decide", "no_such_system", "--varpi", "1"], "no_such_system"),
    (["decide", "circulant4"], "required"),
    (["decide", "circulant4", "--varpi", "1", "--max-varpi"], "not allowed"),
    (["decide", "circulant4", "--varpi", "1", "--mode", "x"], "invalid choice"),
])
def test_cli_bad_input(argv, match, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:      # argparse errors
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert match in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_cli_budget_exhausted(capsys):
    assert main(["decide", "circulant5", "--varpi", "0", "--budget", "1"]) == 3
    assert "budget" in capsys.readouterr().err


def test_process_pipeline_and_light_imports(tmp_path):
    """The README flow as real processes; `dosbench decide` imports no heavy library."""
    out = tmp_path / "c4.json"
    r = subprocess.run([sys.executable, "-m", "dosbench.cli", "decide", "circulant4", "--varpi", "1",
                        "--json"], capture_output=True, text=True)
    assert r.returncode == 1, r.stderr
    out.write_text(r.stdout)
    r = subprocess.run([sys.executable, "-m", "dosbench.cli", "certify", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    code = ("import sys, io, contextlib\nfrom dosbench.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    main(['decide', 'batch_reactor', '--varpi', '2'])\n"
            "print(sorted(m for m in ('control', 'matplotlib', 'scipy') if m in sys.modules))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"


def test_certificate_x0_is_exact_and_primitive():
    d = decide([[0, 1, 0], [0, 0, 1], [1, 0, 0]], [[1, 0, 0]], 1)
    assert all(isinstance(v, Fraction) and v.denominator == 1 for v in d.certificate.x0)


def test_package_level_api():
    import importlib

    import verify

    assert verify.decide([[0, 1], [1, 0]], [[1, 0]], 1).verdict == "not_observable"
    assert importlib.import_module("verify.decision.decide").max_varpi([[0, 1], [1, 0]], [[1, 0]]) == 0


def test_one_state_budget_covers_the_binary_search_and_progress_is_reported():
    from verify.decision.decide import decide_with_max_varpi

    A, C = circulant(23)          # prime: every varpi of the binary search needs a gap search

    class Recorder:
        def __init__(self):
            self.calls = []

        def update(self, advance, **fields):
            self.calls.append(fields)

    bar = Recorder()
    d, best = decide_with_max_varpi(A, C, None, max_states=10**6, progress=bar)
    assert best == 0 and d.varpi == 1 and d.verdict == "not_observable"
    assert bar.calls and {"states", "depth", "varpi", "period"} <= set(bar.calls[-1])
    total = bar.calls[-1]["states"]
    # the same run with a budget just below what the whole run needs stops (exit 3)
    with pytest.raises(BudgetExhausted):
        decide_with_max_varpi(A, C, None, max_states=total - 1)
    # while each search alone would fit
    assert decide(A, C, 0, max_states=total - 1).observable


def test_cli_timeout_partial_statistics(capsys):
    assert main(["decide", "circulant5", "--varpi", "1", "--timeout", "1e-9", "--json"]) == 3
    captured = capsys.readouterr()
    stats = json.loads(captured.out)
    assert stats["budget_exhausted"] is True and stats["stage"] and "seconds" in stats
    assert "time limit" in captured.err and len(captured.err.strip().splitlines()) == 1


# -- every decision path of verify.decision.scale yields documents that dosbench certify accepts ----

def _perm(k, lam=1):
    return [[lam if j == (i + 1) % k else 0 for j in range(k)] for i in range(k)]


PATHS = [
    # (id, A, C, varpi, mode, expected verdict, a word of the reason)
    ("progression", _perm(6), [[1, 0, 0, 0, 0, 0]], 1, "observability", "not_observable", "progression d = 2"),
    ("component-search", _perm(7), [[1, 0, 0, 0, 0, 0, 0]], 1, "observability", "not_observable",
     "search in component"),
    ("search-observable", _perm(6), [[1, 2, 0, 0, 0, 0], [0, 0, 1, 0, 3, 0]], 1, "observability",
     "observable", "exhaustive gap search"),
    ("N_L-zero", [["3/5", "-4/5"], ["4/5", "3/5"]], [[1, 0]], 3, "observability", "observable", "is {0}"),
    ("varpi-zero", _perm(5), [[1, 0, 0, 0, 0]], 0, "observability", "observable", "varpi = 0"),
    ("singular-drop-first", [[0, 1], [0, 0]], [[1, 0]], 1, "observability", "not_observable",
     "lose the packet at time 0"),
    ("singular-varpi-zero", [[1, 0], [0, 0]], [[1, 0]], 0, "observability", "not_observable",
     "unobservable subspace gives zero"),
    ("fitting-search", block_diag(_perm(5), [[0, 1], [0, 0]]), [[1, 0, 0, 0, 0, 1, 0]], 1,
     "reconstructability", "not_observable", "invertible part"),
    ("nilpotent", [[0, 1], [0, 0]], [[1, 0]], 1, "reconstructability", "observable", "nilpotent"),
    ("components", block_diag(_perm(3, 2), _perm(4)), [[1, 0, 0, 1, 2, 0, 0], [0, 1, 0, 0, 1, 0, 3]],
     2, "observability", None, "L = 12"),
]


@pytest.mark.parametrize("case", PATHS, ids=[c[0] for c in PATHS])
def test_every_path_certifies(case, tmp_path, capsys):
    _, A, C, varpi, mode, verdict, word = case
    d = decide(A, C, varpi, mode)
    if verdict is not None:
        assert d.verdict == verdict
    assert word in d.reason, d.reason
    if not d.observable:
        assert_certificate(A, C, d)
    doc = decision_document(d, A, C, system=case[0], seconds=0.0)
    assert check_document(json.loads(json.dumps(doc))) == []
    path = tmp_path / "doc.json"
    path.write_text(json.dumps(doc))
    assert main(["certify", str(path)]) == 0, capsys.readouterr()


def test_rational_fallback_path_certifies(monkeypatch):
    """2 P_5 is 0 mod 2: with the prime 2 alone the search falls back to Q; the documents still check."""
    from verify.decision.scale import ScaleSearch

    vd = sys.modules["verify.decision.decide"]      # (the package attribute verify.decision.decide is the function)

    monkeypatch.setattr(vd, "ScaleSearch", lambda A, C, period, **kw: ScaleSearch(A, C, period, primes=(2,), **kw))
    vd._prepared_from_key.cache_clear()
    A, C = _perm(5, 2), [[1, 2, 0, 1, 3], [0, 1, 1, 2, 0]]
    try:
        for varpi in (1, 2):
            d = vd.decide(A, C, varpi)
            search = vd._prepare(flint.fmpq_mat(A), flint.fmpq_mat(C)).search
            if varpi == 1:      # mod 2 'finds' a set that fails over Q; Q proves observable
                assert d.observable and search.last_stats["rational_search"]
            doc = decision_document(d, A, C, system="2P5", seconds=0.0)
            assert check_document(json.loads(json.dumps(doc))) == []
    finally:
        vd._prepared_from_key.cache_clear()


@settings(max_examples=60)
@given(small_plants(), st.integers(0, 3), st.sampled_from(MODES))
def test_agrees_with_the_frozen_memoised_decision(plant, varpi, mode):
    """verify.decision.decide (through verify.decision.scale) against the pre-issue-16 decision (tests/oracles/memo_search)."""
    from oracles.memo_search import memo_decide, memo_max_varpi

    A, C = plant
    d, old = decide(A, C, varpi, mode), memo_decide(A, C, varpi, mode)
    assert (d.verdict, d.period, d.unobservable_dim_AL, d.modes_coincide) == \
        (old.verdict, old.period, old.unobservable_dim_AL, old.modes_coincide)
    if not d.observable:
        assert_certificate(A, C, d)
    if varpi == 0:
        assert max_varpi(A, C, mode) == memo_max_varpi(A, C, mode)
