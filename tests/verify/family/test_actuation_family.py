"""Families on the actuation channel (reachability, controllability): the Lemma (controllability
of (A, B) = reconstructability of (B^T, A^T)) on random plants, singular A included, the
completeness theorem against point decisions on a grid of rationals, bad input, the CLI."""

import json
from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st

from dosbench.cli import main
from oracles.actuation_brute import brute_worst_time
from verify.actuation.decide import decide_actuation_with_max_varpi
from verify.decision.decide import decide_with_max_varpi
from verify.family.actuation import decide_actuation_family, transposed_family
from verify.family.documents import actuation_family_document
from verify.runtime.errors import InputError
from verify.symbolic.parameters import Parameter
from verify.systems.parametric import ParametricSystem
from verify.systems.files import load_system
from verify.exact.algebraic import RealAlgebraic

import flint

_entries = st.integers(-2, 2)


def _matrix(draw, rows, cols, entry):
    return [[draw(entry) for _ in range(cols)] for _ in range(rows)]


@st.composite
def plants(draw):
    n = draw(st.integers(1, 3))
    m = draw(st.integers(1, 2))
    A = _matrix(draw, n, n, _entries)
    B = _matrix(draw, n, m, _entries)
    return A, B


@settings(max_examples=30)
@given(plants(), st.integers(0, 2))
def test_controllability_is_reconstructability_of_the_transposed_pair(plant, varpi):
    """The Lemma of verify.family.actuation, at one plant, singular A included; and where A is
    invertible reachability is controllability.  Plants where the brute force resolves every
    pattern within the horizon also agree with it (the answer holds)."""
    A, B = plant
    d, best = decide_actuation_with_max_varpi(A, B, varpi, "controllability")
    At = flint.fmpq_mat(A).transpose()
    Bt = flint.fmpq_mat(B).transpose()
    o, obest = decide_with_max_varpi(At, Bt, varpi, "reconstructability")
    assert (d.holds, best) == (o.verdict == "observable", obest)
    if flint.fmpq_mat(A).det() != 0:
        r, rbest = decide_actuation_with_max_varpi(A, B, varpi, "reachability")
        assert (r.holds, rbest) == (d.holds, best)
    if len(A) <= 2:                 # a worst time of the brute force proves that it holds
        assert brute_worst_time(A, B, varpi, "controllability", 12) is None or d.holds


def _family(A, B, box=(-4, 4)):
    return ParametricSystem("fam", (Parameter("k", Fraction(box[0]), Fraction(box[1])),),
                            [[str(e) for e in row] for row in A], [["1"] * len(A)],
                            B=[[str(e) for e in row] for row in B])


_GRID = sorted({Fraction(j, q) for q in (1, 2, 3) for j in range(-12, 13)} | {Fraction(7, 5)})

_linear = st.builds(lambda a, b: f"{a} + ({b})*k", st.integers(-2, 2), st.integers(-1, 1))


@st.composite
def linear_families(draw):
    """2 x 2 families with entries a + b k (a in -2..2, b in -1..1), one input."""
    A = _matrix(draw, 2, 2, _linear)
    B = _matrix(draw, 2, 1, st.sampled_from(["0", "1", "k", "1 - k"]))
    return A, B


def _answer(fam, value, varpi, mode):
    system = fam.at({"k": RealAlgebraic.from_rational(value) if isinstance(value, Fraction) else value})
    d, best = decide_actuation_with_max_varpi(system.A, system.B, varpi, mode)
    return best if varpi is None else d.verdict


def _check_complete(fam, varpi, mode):
    res = decide_actuation_family(fam, varpi, mode, degree=1)
    assert res.complete
    generic = res.generic.max_varpi if varpi is None else res.generic.verdict
    listed = {p.value.value_text("k"): (p.max_varpi if varpi is None else p.verdict) for p in res.points}
    for p in res.points:                                # every listed value differs, decided again
        assert listed[p.value.value_text("k")] == _answer(fam, p.value, varpi, mode) != generic
    poles = [f for f in fam.denominators()]
    for v in _GRID:
        if any(f(flint.fmpq(v.numerator, v.denominator)) == 0 for f in poles) or not fam.parameters[0].contains(v):
            continue
        expected = listed.get(RealAlgebraic.from_rational(v).value_text("k"), generic)
        assert _answer(fam, v, varpi, mode) == expected, (str(v), mode, varpi)
    return res


@settings(max_examples=6, deadline=None)
@given(linear_families(), st.sampled_from([None, 1]), st.sampled_from(["controllability", "reachability"]))
def test_the_exceptional_list_is_complete_on_a_grid(family, varpi, mode):
    """Completeness theorem: at every rational of the grid (outside the listed values) the point
    decision gives the generic answer, and every listed value differs."""
    A, B = family
    fam = _family(A, B)
    try:
        _check_complete(fam, varpi, mode)
    except InputError as exc:                        # reachability with det A identically 0
        assert mode == "reachability" and "singular for every parameter value" in str(exc)


def test_a_singular_value_changes_the_answer_and_is_listed():
    """A = [[0, 1], [k, 0]], B = e_2: eigenvalues ±sqrt(k), ratio -1, so generically max_varpi = 0;
    at k = 0 (det A = 0) A is nilpotent: controllable to zero under every ϖ (listed, decided at
    the point), reachable only without losses (not listed).  A = [[k, 1], [0, 0]] is singular for
    every k: controllability is decided, reachability refused."""
    fam = _family([["0", "1"], ["k", "0"]], [["0"], ["1"]])
    ctrl = _check_complete(fam, None, "controllability")
    assert ctrl.generic.max_varpi == 0 and [v.value.value_text("k") for v in ctrl.singular_values] == ["0"]
    assert [(p.value.value_text("k"), p.max_varpi, p.causes) for p in ctrl.points] == \
        [("0", "unbounded", ("singular A",))]
    reach = _check_complete(fam, None, "reachability")
    assert reach.generic.max_varpi == 0 and reach.points == []
    fam2 = _family([["k", "1"], ["0", "0"]], [["0"], ["1"]])
    res = _check_complete(fam2, None, "controllability")
    assert res.dual.structure.zero_multiplicity == 1 and res.generic.max_varpi == "unbounded"
    with pytest.raises(InputError, match="singular for every parameter value"):
        decide_actuation_family(fam2, 1, "reachability")
    fam3 = _family([["k", "1"], ["1", "1"]], [["0"], ["1"]])
    for mode in ("reachability", "controllability"):
        res = _check_complete(fam3, None, mode)
        assert [(p.value.value_text("k"), p.max_varpi) for p in res.points] == [("-1", 0)]


def test_the_oscillator_family_matches_its_transposed_observability():
    osc = load_system("oscillator_k", allow_parameters=True)
    res = decide_actuation_family(osc, None, "controllability", degree=2)
    assert res.generic.max_varpi == "unbounded"
    assert sorted((p.value.decimal(4), p.max_varpi) for p in res.points)[:3] == \
        [("-0.6180", 3), ("-1", 1), ("-1.414", 2)]
    doc = actuation_family_document(res)
    assert doc["kind"] == "actuation_family" and doc["transposed"]["mode"] == "reconstructability"
    assert {p["certificate"]["kind"] for p in doc["exceptional_points"]} == {"actuation"}


def test_bad_input():
    no_b = ParametricSystem("nob", ("k",), [["k"]], [["1"]])
    with pytest.raises(InputError, match="has no input matrix B"):
        decide_actuation_family(no_b, 1, "controllability")
    with pytest.raises(InputError, match="transposed|no input"):
        transposed_family(no_b)
    fam = _family([["k", "1"], ["0", "1"]], [["0"], ["1"]])
    for mode in ("detectability", "stabilizability"):
        with pytest.raises(InputError, match="decide_asymptotic_family"):
            decide_actuation_family(fam, 1, mode)
    with pytest.raises(InputError, match="mode must be one of"):
        decide_actuation_family(fam, 1, "observability")


def _cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_cli(capsys, tmp_path):
    code, out, err = _cli(capsys, "decide", "oscillator_k", "--mode", "reachability", "--varpi", "1",
                          "--degree", "1", "--json")
    doc = json.loads(out)
    assert code == 0 and doc["generic"]["verdict"] == "reachable"
    assert [(p["value"], p["verdict"]) for p in doc["exceptional_points"]] == [("0", "not_reachable")]
    code, out, err = _cli(capsys, "decide", "oscillator_k", "--mode", "controllability", "--varpi", "0",
                          "--degree", "1")
    assert code == 0 and "generic: varpi = 0: CONTROLLABLE" in out
    path = tmp_path / "nob.toml"
    path.write_text('name = "nob"\nparameters = ["k"]\nA = [["k"]]\nC = [["1"]]\n', encoding="utf-8")
    for argv, message in (((str(path), "--mode", "controllability", "--varpi", "1"), "no input matrix B"),
                          (("oscillator_k", "--mode", "detectability", "--duration", "1,1/2"), "--at"),
                          (("oscillator_k", "--mode", "stabilizability", "--nu-d-threshold"), "--at"),
                          (("oscillator_k", "--mode", "reachability", "--duration", "1,1/2"), "--at")):
        code, out, err = _cli(capsys, "decide", *argv)
        assert code == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1


# ----------------------------------------------------------------------------- certify

@pytest.fixture(scope="module")
def nil_document():
    fam = _family([["0", "1"], ["k", "0"]], [["0"], ["1"]], box=(-2, 2))
    return json.loads(json.dumps(actuation_family_document(decide_actuation_family(fam, None, "controllability",
                                                                                   degree=1))))


def test_certify_accepts_the_document_and_shows_it_complete(nil_document):
    from verify.certify.documents import check_document
    from verify.certify.family import check_actuation_family_document

    status = {}
    assert check_actuation_family_document(nil_document, status=status) == []
    assert status["complete"] is True and check_document(nil_document) == []


@pytest.mark.parametrize("forge, message", [
    (lambda d: d["generic"].update(max_varpi=1), "generic"),
    (lambda d: d.update(mode="reachability"), "another question"),
    (lambda d: d["exceptional_points"].clear(), "omits the exceptional value k = 0"),
    (lambda d: d["singular_values"].clear(), "singular_values are not the roots"),
    (lambda d: d["transposed"]["C"][0].reverse(), "transposed"),
    (lambda d: d["exceptional_points"][0].update(max_varpi=0), "verdict/max_varpi differ"),
    (lambda d: d["B"][0].__setitem__(0, "1"), "not the plant of the family"),
])
def test_certify_rejects_forged_documents(nil_document, forge, message):
    import copy

    from verify.certify.family import check_actuation_family_document

    doc = copy.deepcopy(nil_document)
    forge(doc)
    problems = check_actuation_family_document(doc)
    assert problems and any(message in p for p in problems), problems


def test_several_parameters_give_the_transposed_conditions_and_certify():
    from verify.certify.family import check_actuation_family_document

    diag = load_system("diag_ab", allow_parameters=True)
    res = decide_actuation_family(diag, 1, "controllability", degree=1)
    assert not res.complete and res.points == [] and res.conditions == res.dual.conditions
    doc = json.loads(json.dumps(actuation_family_document(res)))
    status = {}
    assert check_actuation_family_document(doc, status=status) == []
    doc["exceptional_conditions"].pop()
    assert any("exceptional_conditions differ" in p for p in check_actuation_family_document(doc))


def test_certify_cli(capsys, tmp_path):
    path = tmp_path / "fam.json"
    assert main(["decide", "oscillator_k", "--mode", "controllability", "--varpi", "1", "--degree", "1",
                 "-o", str(path)]) == 0
    capsys.readouterr()
    assert main(["certify", str(path), "--require-complete", "--system", "oscillator_k"]) == 0
    assert "family claims verified" in capsys.readouterr().out
    doc = json.loads(path.read_text(encoding="utf-8"))
    doc["generic"]["verdict"] = "not_controllable"
    path.write_text(json.dumps(doc), encoding="utf-8")
    assert main(["certify", str(path)]) == 1
    assert "REJECTED" in capsys.readouterr().out


def test_rational_entries_and_poles():
    """A = [[0, 1], [1/(k - 1), k/2]], B = (1, 1/(k + 1)): k = +-1 are poles (excluded, the grid
    skips them); the list is complete on the grid and certify accepts the document."""
    from verify.certify.family import check_actuation_family_document

    fam = _family([["0", "1"], ["1/(k-1)", "k/2"]], [["1"], ["1/(k+1)"]])
    for mode in ("reachability", "controllability"):
        res = _check_complete(fam, None, mode)
        assert [(p.value.value_text("k"), p.max_varpi) for p in res.points] == [("-2", 4), ("0", 0)]
    assert "k + 1 = 0 or k - 1 = 0" in res.reason
    assert check_actuation_family_document(json.loads(json.dumps(actuation_family_document(res)))) == []
