"""verify.worsttime.duration (threshold nu_d*, the reception-tree search) against brute-force oracles,
the independent checker verify.certify.duration (forgeries rejected) and the CLI."""

import contextlib
import copy
import io
import json
import subprocess
import sys
from fractions import Fraction
from types import SimpleNamespace

import flint
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from tests.oracles.duration_brute import brute_duration_worst_time, brute_region_bad, brute_threshold
from tests.oracles.plants import small_plants
from verify.worsttime.documents import duration_document, threshold_document
from verify.worsttime.duration import deadline, duration_worst_time, nu_d_threshold
from verify.certify.duration import check_duration_document
from verify.runtime.errors import InputError
from verify.systems.files import load_system

NUS = ["0", "1/5", "1/4", "1/3", "1/2", "2/3", "1"]


def _system(name):
    return load_system(name)


def _doc(system, Pi, nu, mode="observability"):
    r = duration_worst_time(system.A, system.C, Pi, nu, mode)
    return json.loads(json.dumps(duration_document(system, r, mode, (Fraction(Pi), Fraction(nu)), 0.0))), r


# -- the values of the issue ---------------------------------------------------------------

def test_circulant4_threshold_and_worst_time():
    s = _system("circulant4")
    t = nu_d_threshold(s.A, s.C)
    assert t.value == Fraction(1, 4) and t.period == 4 and len(t.witness_residues) == 3
    r = duration_worst_time(s.A, s.C, 2, "1/5")
    assert r.resolved and r.worst_case_time == 44 and len(r.worst_case_pattern) == 44
    assert not duration_worst_time(s.A, s.C, 2, "1/4").resolved


def test_batch_reactor_threshold_and_worst_times():
    s = _system("batch_reactor")
    t = nu_d_threshold(s.A, s.C)
    assert t.value == 1 and t.period == 1 and t.unobservable_dim_AL == 0
    assert duration_worst_time(s.A, s.C, 2, "3/5").worst_case_time == 8
    assert duration_worst_time(s.A, s.C, 5, "9/10").worst_case_time == 61     # = the horizon-80 run
    assert not duration_worst_time(s.A, s.C, 5, 1).resolved                   # nu_d = 1: lose all


def test_deadlines_match_the_definition():
    for Pi, nu in [(Fraction(2), Fraction(3, 5)), (Fraction(0), Fraction(1, 4)), (Fraction(7, 2), Fraction(0))]:
        for j in range(6):
            b = deadline(Pi, nu, j)
            assert b - j <= Pi + nu * b and not (b + 1 - j <= Pi + nu * (b + 1))


def test_singular_and_nilpotent_thresholds():
    t = nu_d_threshold([[0, 1], [0, 0]], [[1, 0]])
    assert t.value == 0 and not t.included
    t = nu_d_threshold([[0, 1], [0, 0]], [[1, 0]], "reconstructability")
    assert t.value == 1 and t.included
    r = duration_worst_time([[0, 1], [0, 0]], [[1, 0]], 0, 1, "reconstructability")
    assert r.resolved and r.worst_case_time == 2


# -- oracles ---------------------------------------------------------------------------------

@settings(max_examples=120)
@given(small_plants(), st.sampled_from(["observability", "reconstructability"]))
def test_threshold_agrees_with_all_residue_masks(plant, mode):
    A, C = plant
    t = nu_d_threshold(A, C, mode)
    assert (t.value, t.included) == brute_threshold(A, C, mode)
    system = SimpleNamespace(name="p", n=A.nrows(), A=A, C=C)
    doc = json.loads(json.dumps(threshold_document(system, t, mode, 0.0)))
    assert check_duration_document(doc) == []


@settings(max_examples=70)
@given(small_plants(), st.integers(0, 2), st.sampled_from(NUS),
       st.sampled_from(["observability", "reconstructability"]))
def test_worst_time_agrees_with_every_prefix(plant, Pi, nu, mode):
    A, C = plant
    assume(A.nrows() <= 3)
    system = SimpleNamespace(name="p", n=A.nrows(), A=A, C=C)
    doc, r = _doc(system, Pi, nu, mode)
    assert check_duration_document(doc) == []
    if r.resolved:
        T = r.worst_case_time
        horizon = min(T + 1, 12)
        worst, prefix = brute_duration_worst_time(A, C, Pi, nu, mode, horizon)
        assert worst == (T if T <= horizon else None)
    else:
        worst, prefix = brute_duration_worst_time(A, C, Pi, nu, mode, 10)
        assert worst is None


@pytest.mark.slow
@settings(max_examples=250)
@given(small_plants(), st.integers(0, 3), st.sampled_from(NUS + ["3/4", "1/6"]),
       st.sampled_from(["observability", "reconstructability"]))
def test_worst_time_agrees_with_every_prefix_thorough(plant, Pi, nu, mode):
    A, C = plant
    system = SimpleNamespace(name="p", n=A.nrows(), A=A, C=C)
    doc, r = _doc(system, Pi, nu, mode)
    assert check_duration_document(doc) == []
    horizon = min(r.worst_case_time + 1, 13) if r.resolved else 11
    worst, _ = brute_duration_worst_time(A, C, Pi, nu, mode, horizon)
    assert worst == (r.worst_case_time if r.resolved and r.worst_case_time <= horizon else None)


@st.composite
def cycle_plants(draw):
    """Invertible plants with root-of-unity eigenvalue ratios (cycles, rotations), conjugated."""
    from tests.oracles.plants import block_diag, unimodular

    blocks, scales = [], iter([1, 2, 3, 5])
    for _ in range(draw(st.integers(1, 2))):
        lam = next(scales)
        kind = draw(st.sampled_from(["cycle", "rot", "scalar"]))
        if kind == "cycle":
            k = draw(st.integers(2, 4))
            blocks.append([[lam if j == (i + 1) % k else 0 for j in range(k)] for i in range(k)])
        elif kind == "rot":
            blocks.append([[0, -lam], [lam, 0]])
        else:
            blocks.append([[lam]])
    D = flint.fmpq_mat(block_diag(*blocks))
    n = D.nrows()
    U = unimodular(n, [(draw(st.integers(0, n - 1)), draw(st.integers(0, n - 1)), draw(st.sampled_from([-1, 1])))
                       for _ in range(draw(st.integers(0, 3)))])
    C = flint.fmpq_mat([[draw(st.integers(-1, 2)) for _ in range(n)] for _ in range(draw(st.integers(1, 2)))])
    return U * D * U.inv(), C


@settings(max_examples=40)
@given(st.one_of(small_plants(), cycle_plants(), cycle_plants()))
def test_frequency_region_agrees_with_every_pair_of_periodic_patterns(plant):
    from verify.observability.primitives import unobservable_subspace
    from verify.worsttime.region import frequency_region

    A, C = plant
    region = frequency_region(A, C)
    t = nu_d_threshold(A, C)
    if A.det() == 0 or not unobservable_subspace(A, C).is_zero():
        assert region.vertices == [] and not region.all_pairs
        return
    assert region.nu_d_at(Fraction(1, 2)) == t.value          # nu_f = 1/2 constrains nothing
    assert region.nu_d_at(Fraction(0)) == 1
    for nu_f in [Fraction(0), Fraction(1, 8), Fraction(1, 6), Fraction(1, 4), Fraction(1, 3), Fraction(1, 2)]:
        star = region.nu_d_at(nu_f)
        for k in range(13):
            nu_d = Fraction(k, 12)
            assert (nu_d < star) == (not brute_region_bad(A, C, nu_d, nu_f)), (nu_d, nu_f, star)
        assert brute_region_bad(A, C, star, nu_f)
    system = SimpleNamespace(name="p", n=A.nrows(), A=A, C=C)
    doc = json.loads(json.dumps(threshold_document(system, t, "observability", 0.0,
                                                   (Fraction(1), Fraction(1, 8)), region)))
    assert check_duration_document(doc) == []


def test_certify_rejects_a_forged_region():
    from verify.worsttime.region import frequency_region

    s = _system("circulant4")
    region = frequency_region(s.A, s.C)
    t = nu_d_threshold(s.A, s.C)
    good = json.loads(json.dumps(threshold_document(s, t, "observability", 0.0,
                                                    (Fraction(1), Fraction(1, 8)), region)))
    assert good["region"] == [["0", "0"], ["1", "0"], ["1/4", "1/4"], ["1/4", "1/2"], ["0", "1/2"]]
    assert good["nu_d_threshold_at_nu_f"] == "5/8" and check_duration_document(good) == []
    for forged in [_forged(good, region=[["0", "0"], ["1", "0"], ["1/3", "1/4"], ["1/4", "1/2"], ["0", "1/2"]]),
                   _forged(good, region=[["0", "0"], ["1", "0"], ["1", "1/2"], ["0", "1/2"]]),
                   _forged(good, nu_d_threshold_at_nu_f="3/4")]:
        assert check_duration_document(forged), forged


# -- forgeries ---------------------------------------------------------------------------------

def _forged(doc, **changes):
    d = copy.deepcopy(doc)
    for key, value in changes.items():
        if "." in key:
            a, b = key.split(".")
            d[a][b] = value
        else:
            d[key] = value
    return d


def test_certify_rejects_forged_duration_documents():
    s = _system("circulant4")
    good, _ = _doc(s, 2, "1/5")
    assert check_duration_document(good) == []
    forgeries = [
        _forged(good, worst_case_time=43, worst_case_pattern=good["worst_case_pattern"][:43]),
        _forged(good, worst_case_pattern="0" + good["worst_case_pattern"][1:]),
        _forged(good, nu_d_threshold="1/3"),
        _forged(good, witness_residues=[0, 1]),
        _forged(good, witness_basis=[["1", "0", "0", "0"]]),
        _forged(good, period=2),
        _forged(good, n=5),
    ]
    for forged in forgeries:
        assert check_duration_document(forged), forged
    bad, _ = _doc(s, 2, "1/4")
    assert bad["verdict"] == "not_observable" and check_duration_document(bad) == []
    for forged in [_forged(bad, **{"certificate.x0": ["1", "0", "0", "0"]}),
                   _forged(bad, **{"certificate.cycle": "1100"}),
                   _forged(bad, **{"certificate.x0": ["0", "0", "0", "0"]}),
                   _forged(bad, duration=["0", "1/5"])]:
        assert check_duration_document(forged), forged
    # the claim "observable" where a certificate exists
    lie = _forged(good, duration=["2", "1/4"])
    assert check_duration_document(lie)


def test_certify_rejects_forged_threshold_documents():
    s = _system("circulant4")
    t = nu_d_threshold(s.A, s.C)
    good = json.loads(json.dumps(threshold_document(s, t, "observability", 0.0)))
    assert check_duration_document(good) == []
    for forged in [_forged(good, nu_d_threshold="1/2", witness_residues=[0, 1]),
                   _forged(good, nu_d_threshold="0", witness_residues=[0, 1, 2, 3]),
                   _forged(good, threshold_included=True)]:
        assert check_duration_document(forged), forged


# -- the command line ---------------------------------------------------------------------------

def _run(*args):
    """The command in-process (what these tests are about is the logic, not the process)."""
    from dosbench.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as exc:                     # argparse's errors
            code = exc.code
    return subprocess.CompletedProcess(args, code, out.getvalue(), err.getvalue())


def _run_process(*args):
    return subprocess.run([sys.executable, "-m", "dosbench.cli", *args], capture_output=True, text=True)


@pytest.mark.parametrize("flag", ["--duration=2,3/2", "--duration=-1,1/2", "--duration=2,sqrt(2)",
                                  "--duration=2", "--duration=1,-1/5"])
def test_bad_duration_input_is_one_line_exit_2(flag):
    p = _run("decide", "circulant4", flag)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and not p.stdout


def test_bad_frequency_input_is_one_line_exit_2():
    # the console script itself: exit 2 and one line on stderr from a real process
    p = _run_process("worst-time", "circulant4", "--duration", "2,1/5", "--frequency", "1,3/5")
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1


def test_cli_threshold_duration_and_certify(tmp_path):
    p = _run("decide", "circulant4", "--nu-d-threshold", "--json")
    doc = json.loads(p.stdout)
    assert p.returncode == 0 and doc["nu_d_threshold"] == "1/4" and doc["period"] == 4
    assert doc["witness_residues"] == [0, 1, 2] and doc["paper"]["thm_DoS_duration"] == "1/4"
    out = tmp_path / "d.json"
    p = _run("decide", "circulant4", "--duration", "2,1/4", "-o", str(out))
    assert p.returncode == 1 and "NOT OBSERVABLE" in p.stdout
    assert _run("certify", str(out)).returncode == 0
    p = _run("worst-time", "batch_reactor", "--duration", "2,3/5", "--json")
    assert p.returncode == 0 and json.loads(p.stdout)["worst_case_time"] == 8
    p = _run("worst-time", "circulant4", "--duration", "1,1/4", "--json")
    data = json.loads(p.stdout)
    assert p.returncode == 1 and data["certificate"]["cycle"] and data["unresolved_reason"] == "cycle"


def test_duration_search_checks_its_bound_first():
    # the one check of (Pi_d, nu_d) (verify.dos.parameters): Pi_d = 10^9 is refused, not searched
    with pytest.raises(InputError, match=r"duration: Pi_d must lie in \[0, 1000000\], got 1000000000"):
        duration_worst_time([[2, 0], [0, 3]], [[1, 1]], 10**9, "1/10")
    with pytest.raises(InputError, match=r"duration: Pi_d must lie in \[0, 1000000\], got -1"):
        duration_worst_time([[2, 0], [0, 3]], [[1, 1]], -1, 0)
    with pytest.raises(InputError, match=r"duration: nu_d must lie in \[0, 1\], got -1/5"):
        duration_worst_time([[2, 0], [0, 3]], [[1, 1]], 0, "-1/5")


# -- duration and frequency (verify/worsttime/frequency.py) ---------------------------------------------

def _freq_doc(system, d, f, mode="observability"):
    from verify.worsttime.frequency import frequency_worst_time

    r = frequency_worst_time(system.A, system.C, d, f, mode)
    t = nu_d_threshold(system.A, system.C, mode)
    doc = duration_document(system, r, mode, tuple(Fraction(v) for v in d), 0.0, threshold=t,
                            frequency=tuple(Fraction(v) for v in f))
    return json.loads(json.dumps(doc)), r


@settings(max_examples=50)
@given(small_plants(), st.integers(0, 2), st.sampled_from(NUS), st.integers(0, 2),
       st.sampled_from(["0", "1/6", "1/4", "1/3", "1/2"]),
       st.sampled_from(["observability", "reconstructability"]))
def test_frequency_worst_time_agrees_with_every_prefix(plant, Pi, nu, Pf, nf, mode):
    from tests.oracles.admissibility import naive_admissible
    from tests.oracles.prefixes import naive_worst_time

    A, C = plant
    assume(A.nrows() <= 3)
    system = SimpleNamespace(name="p", n=A.nrows(), A=A, C=C)
    doc, r = _freq_doc(system, (Pi, nu), (Pf, nf), mode)
    assert check_duration_document(doc) == []
    adm = lambda w: naive_admissible(w, duration=(Pi, nu), frequency=(Pf, nf))   # noqa: E731
    horizon = min(r.worst_case_time + 1, 12) if r.resolved else 10
    worst, _ = naive_worst_time(A, C, adm, mode, horizon)
    assert worst == (r.worst_case_time if r.resolved and r.worst_case_time <= horizon else None)


def test_frequency_values_and_forgeries():
    c = _system("circulant4")
    good, r = _freq_doc(c, (2, "1/5"), (1, "1/10"))
    assert r.resolved and r.worst_case_time == 8 and check_duration_document(good) == []
    assert check_duration_document(_forged(good, worst_case_time=7, worst_case_pattern=good["worst_case_pattern"][:7]))
    assert check_duration_document(_forged(good, frequency=["1", "1/2"]))        # 8 is too small then
    bad, r = _freq_doc(c, (3, "1/4"), (2, "1/3"))
    assert not r.resolved and check_duration_document(bad) == []
    assert check_duration_document(_forged(bad, frequency=["0", "1/10"]))
    assert check_duration_document(_forged(bad, **{"certificate.cycle": "1010"}))


@settings(max_examples=40, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(st.one_of(cycle_plants(), small_plants()), st.integers(0, 6),
       st.sampled_from(NUS[:-1] + ["3/4", "9/10"]))
def test_modular_fast_path_agrees_with_the_exact_search(plant, Pi, nu):
    """Theorem 4' (verify/worsttime/duration_modp.py) against the exact reception-tree search."""
    from verify.worsttime.duration import _modular, _Search

    A, C = plant
    assume(A.det() != 0)
    t = nu_d_threshold(A, C)
    fast = _modular(A, C, Fraction(Pi), Fraction(nu), t, None)
    assume(fast is not None)
    kind, worst, word, _, depth = _Search(A, C, Fraction(Pi), Fraction(nu), "observability", t, None).run()
    assert kind == "resolved" and (fast[0], fast[2]) == (worst, depth)
